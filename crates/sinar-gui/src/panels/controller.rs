//! The controller panel (B.3, fig. B.4) of the selected robot: who drives it, and for a local
//! CONAR controller its variant, seed, output switches, state file, live values and every
//! parameter.

use crate::a11y::Named;
use crate::field;
use crate::panels::param_tree;
#[cfg(not(target_arch = "wasm32"))]
use crate::panels::remote_robots;
use crate::robot_config::RobotConfig;
use crate::run_control::RunControl;
use crate::sim::Brain;
use crate::status::Status;
use conar::{Conar, Variant};
use egui::{Color32, Ui};

/// The panel of the selected robot among `robots` (chosen in it).
// In a page, where no robot is remote, `status` is only the remote panel's.
#[cfg_attr(target_arch = "wasm32", allow(unused_variables))]
pub fn show(
    ui: &mut Ui,
    run: &mut RunControl,
    robots: usize,
    selected_robot: &mut usize,
    status: &mut Status,
) {
    if robots == 0 {
        ui.label("No robot: add one with the Robot tool.");
        return;
    }
    robot_choice(ui, robots, selected_robot);
    let i = (*selected_robot).min(robots - 1);
    let brain = run.sim.as_ref().and_then(|s| s.brain(i));
    if let Some(b) = brain {
        ui.label(format!("Driven by {}", b.label()));
    }
    let external = brain.is_some_and(|b| matches!(b, Brain::External { .. }));
    #[cfg(not(target_arch = "wasm32"))]
    if run.remote_of(i).is_some() {
        remote_robots::robot_panel(ui, run, robots, i, selected_robot, status);
        return;
    }
    if external {
        ui.label("An external controller: no parameters or neural views here.");
        return;
    }
    let running = run.sim.is_some();
    let live = run
        .sim
        .as_mut()
        .and_then(|s| s.brain_mut(i))
        .and_then(Brain::conar_mut);
    if let Some(cfg) = run.configs.get_mut(i) {
        config(ui, i, cfg, live, running);
    }
}

fn robot_choice(ui: &mut Ui, robots: usize, selected_robot: &mut usize) {
    ui.horizontal(|ui| {
        ui.label("Controller of");
        egui::ComboBox::from_id_salt("robot")
            .selected_text(format!("robot {selected_robot}"))
            .show_ui(ui, |ui| {
                for i in 0..robots {
                    ui.selectable_value(selected_robot, i, format!("robot {i}"));
                }
            })
            .response
            .named("Controller of robot");
    });
}

/// Robot `robot`'s local controller set-up, and `live`, the running controller, while
/// `running`.
fn config(
    ui: &mut Ui,
    robot: usize,
    cfg: &mut RobotConfig,
    mut live: Option<&mut Conar>,
    running: bool,
) {
    variant_and_seed(ui, robot, cfg, live.as_deref_mut(), running);
    switches(ui, cfg, live.as_deref_mut());
    state_file(ui, robot, cfg, live.as_deref_mut());
    if let Some(m) = &cfg.message {
        match m {
            Ok(t) => ui.label(t),
            Err(e) => ui.colored_label(Color32::from_rgb(200, 0, 0), e),
        };
    }
    if let Some(c) = live.as_deref() {
        live_values(ui, c);
    }
    ui.separator();
    parameters(ui, robot, cfg, live, running);
}

/// Variant and seed: they take effect when the controller is built (a variant also at once,
/// where the network's shape allows).
fn variant_and_seed(
    ui: &mut Ui,
    robot: usize,
    cfg: &mut RobotConfig,
    live: Option<&mut Conar>,
    running: bool,
) {
    ui.horizontal(|ui| {
        ui.label("Variant");
        let current = cfg.params.variant;
        let mut chosen = current;
        egui::ComboBox::from_id_salt("variant")
            .selected_text(current.name())
            .show_ui(ui, |ui| {
                for v in Variant::ALL {
                    if ui.selectable_label(current == v, v.name()).clicked() {
                        chosen = v;
                    }
                }
            })
            .response
            .named("Controller variant");
        if chosen != current {
            cfg.choose_variant(chosen, live);
        }
        ui.label("seed");
        let seed = egui::DragValue::new(&mut cfg.seed);
        let key = ("controller seed", robot);
        field::add_enabled(ui, !running, key, "Controller seed", seed);
    });
}

/// The output switches, applied at once to the live controller.
fn switches(ui: &mut Ui, cfg: &mut RobotConfig, live: Option<&mut Conar>) {
    ui.horizontal(|ui| {
        ui.label("Outputs:");
        let before = live.as_deref().map_or(cfg.switches, Conar::switches);
        let mut s = before;
        ui.checkbox(&mut s.proximity, "PI");
        ui.checkbox(&mut s.color, "CI");
        ui.checkbox(&mut s.repulsion, "RR");
        ui.checkbox(&mut s.attraction, "AR");
        if s != before {
            cfg.set_switches(s, live);
        }
    });
}

/// The state file box, Save state and Load state.
fn state_file(ui: &mut Ui, robot: usize, cfg: &mut RobotConfig, live: Option<&mut Conar>) {
    ui.horizontal(|ui| {
        ui.label("State file");
        let edit = egui::TextEdit::singleline(&mut cfg.state_path).desired_width(140.0);
        let key = ("controller state file", robot);
        field::add(ui, key, "Controller state file", edit);
    });
    ui.horizontal(|ui| {
        if ui
            .add_enabled(live.is_some(), egui::Button::new("Save state"))
            .clicked()
            && let Some(c) = live.as_deref()
        {
            cfg.save_state(c);
        }
        if ui.button("Load state").clicked() {
            cfg.load_state(live);
        }
    });
}

/// What the running controller is doing.
fn live_values(ui: &mut Ui, c: &Conar) {
    let d = c.introspect();
    egui::Grid::new("diag").num_columns(4).show(ui, |ui| {
        ui.label("lambda");
        ui.label(format!("{:.0}", d.lambda));
        ui.label("since contact");
        ui.label(d.since_contact.to_string());
        ui.end_row();
        ui.label("phi");
        ui.label(format!("{:.3}", d.dispersion));
        ui.label("Theta");
        ui.label(format!("{:.3}", d.acceptance));
        ui.end_row();
        ui.label("beta RR");
        ui.label(format!("{:.3}", d.rr_beta));
        ui.label("psi, v");
        ui.label(format!("{}, {}", d.psi, d.v));
        ui.end_row();
        ui.label("turn");
        ui.label(format!("{:.2}°", d.direction_deg));
        ui.label("mean act. w");
        ui.label(format!("{:.3}", d.actuator_mean_weight));
        ui.end_row();
    });
}

/// The parameter tree with Apply and Revert.
fn parameters(
    ui: &mut Ui,
    robot: usize,
    cfg: &mut RobotConfig,
    mut live: Option<&mut Conar>,
    running: bool,
) {
    ui.horizontal(|ui| {
        ui.strong("Parameters");
        if ui.button("Apply").clicked() {
            cfg.message = Some(cfg.apply_draft(live.as_deref_mut()));
        }
        if ui.button("Revert").clicked() {
            cfg.revert_draft(live.as_deref());
        }
    });
    ui.label(if running {
        "Applied between iterations; the network's shape (sensors, columns, neurons, wiring, actuator neurons) is fixed."
    } else {
        "Used when the simulation starts."
    });
    ui.label(cfg.parameters_in_use(live.as_deref()));
    if cfg.draft_pending(live.as_deref()) {
        ui.colored_label(
            Color32::from_rgb(160, 90, 0),
            if running {
                "Edited draft, not applied: Apply hands it to the running controller."
            } else {
                "Edited draft, not applied: Apply makes it the next Start's."
            },
        );
    }
    let outside = cfg.draft_out_of_bounds();
    param_tree::show(ui, robot, "params", &mut cfg.draft, &outside);
}
