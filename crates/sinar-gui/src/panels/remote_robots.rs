//! Remote robots in the panels: the left panel's *Remote robots* section (listen, the robots
//! driven remotely, the network log) and the controller panel of a remotely driven robot.

use crate::a11y::Named;
use crate::run_control::RunControl;
use crate::sim::Brain;
use crate::status::Status;
use egui::{Color32, Sense, Ui};

const CONNECTED: Color32 = Color32::from_rgb(0, 110, 0);
/// A controller gone, or an error.
const RED: Color32 = Color32::from_rgb(200, 0, 0);

/// Network log lines shown, newest first.
const LOG_SHOWN: usize = 12;

/// The *Remote robots* section of the `robots` robots: clicking one selects it.
pub fn section(
    ui: &mut Ui,
    run: &mut RunControl,
    robots: usize,
    selected_robot: &mut usize,
    status: &mut Status,
) {
    ui.heading("Remote robots");
    listening(ui, run, status);
    for i in 0..robots {
        let Some(link) = run.remote_of(i) else {
            continue;
        };
        let colour = if link.is_connected() { CONNECTED } else { RED };
        let text = format!("robot {i}: `{}`: {}", link.client(), link.status());
        if ui
            .add(egui::Label::new(egui::RichText::new(text).color(colour)).sense(Sense::click()))
            .clicked()
        {
            *selected_robot = i;
        }
    }
    if !run.remote.log.is_empty() {
        egui::CollapsingHeader::new("Network log")
            .default_open(false)
            .show(ui, |ui| {
                for line in run.remote.log.iter().rev().take(LOG_SHOWN) {
                    ui.label(egui::RichText::new(line).small());
                }
            });
    }
}

/// Where the app listens, with Stop listening; or the address box with Listen.
fn listening(ui: &mut Ui, run: &mut RunControl, status: &mut Status) {
    let remote = &mut run.remote;
    if let Some(addr) = remote.local_addr() {
        ui.label(format!(
            "Listening on {addr}: `sinar connect {addr}` (or any client of docs/protocol.md) drives the first robot without a remote controller."
        ));
        if ui.button("Stop listening").clicked() {
            remote.stop_listening();
        }
        return;
    }
    ui.horizontal(|ui| {
        let edit = egui::TextEdit::singleline(&mut remote.address).desired_width(130.0);
        crate::field::add_named(ui, "Remote listen address", edit);
        if ui.button("Listen").clicked() {
            let addr = remote.address.clone();
            match remote.listen(&addr, status) {
                Ok(_) => status.error = None,
                Err(e) => status.fail(e),
            }
        }
    });
}

/// The controller panel of robot `i` (of `robots`), driven by a remote controller.
pub fn robot_panel(
    ui: &mut Ui,
    run: &mut RunControl,
    robots: usize,
    i: usize,
    selected_robot: &mut usize,
    status: &mut Status,
) {
    let Some(connected) = link_state(ui, run, i) else {
        return;
    };
    ui.horizontal(|ui| {
        if ui
            .add_enabled(
                connected && run.sim.is_some(),
                egui::Button::new("Ask for counters"),
            )
            .clicked()
            && let Some(l) = run
                .sim
                .as_mut()
                .and_then(|s| s.brain_mut(i))
                .and_then(Brain::remote_mut)
        {
            l.ask_counters();
        }
        if ui.button("Drive locally").clicked() {
            run.drive_locally(i, status);
        }
    });
    if robots > 1 && move_to(ui, run, robots, i, selected_robot) {
        return;
    }
    counters_answered(ui, run, i);
}

/// Who the client is, its status and the robot's counters; whether it is connected (none if
/// robot `i` has no remote controller).
fn link_state(ui: &mut Ui, run: &RunControl, i: usize) -> Option<bool> {
    let link = run.remote_of(i)?;
    ui.label(format!(
        "Client `{}` at {}, {} encoding",
        link.client(),
        link.peer(),
        link.encoding()
    ));
    let (colour, status) = if link.is_connected() {
        (CONNECTED, link.status())
    } else {
        (RED, format!("Disconnected: {}", link.status()))
    };
    ui.colored_label(colour, format!("Status: {status}"));
    match run.sim.as_ref().map(|s| (s, s.robots.get(i))) {
        Some((sim, Some(r))) => {
            ui.label(format!(
                "Frames answered {}, collisions {}, attractive contacts {}, captures {}, monotonies {}; last turn {:.2}°",
                sim.brain(i).and_then(Brain::remote).map_or(0, |l| l.frames),
                r.collisions + r.rear_contacts,
                r.attractive,
                r.captures,
                r.monotonies,
                r.last_command.direction_deg
            ));
        }
        _ => {
            ui.label("Waiting for Start: it drives this robot when the simulation runs.");
        }
    }
    Some(link.is_connected())
}

/// *Move to*: gives robot `i`'s remote controller another robot; whether it did.
fn move_to(
    ui: &mut Ui,
    run: &mut RunControl,
    robots: usize,
    i: usize,
    selected_robot: &mut usize,
) -> bool {
    let mut target = i;
    ui.horizontal(|ui| {
        ui.label("Move to");
        egui::ComboBox::from_id_salt("remote-move")
            .selected_text(format!("robot {i}"))
            .show_ui(ui, |ui| {
                for k in 0..robots {
                    ui.selectable_value(&mut target, k, format!("robot {k}"));
                }
            })
            .response
            .named("Move the remote controller to robot");
    });
    if target == i {
        return false;
    }
    run.swap_drivers(i, target, selected_robot);
    true
}

/// The counters the client sent when asked (or why it could not).
fn counters_answered(ui: &mut Ui, run: &RunControl, i: usize) {
    match run.remote_of(i).and_then(|l| l.counters.as_ref()) {
        Some(Ok(c)) => {
            egui::Grid::new("remote-counters")
                .num_columns(2)
                .show(ui, |ui| {
                    for (k, v) in c {
                        ui.label(k);
                        ui.label(v.to_string());
                        ui.end_row();
                    }
                });
        }
        Some(Err(e)) => {
            ui.colored_label(RED, e);
        }
        None => {}
    }
}
