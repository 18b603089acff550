//! The controller panel (B.3, fig. B.4), the neural views (figs. B.5-B.7) and the plots (fig. B.3
//! and the learning evolution graphic).

use crate::a11y::{self, Named};
use crate::app::{RobotConfig, SinarApp};
use crate::robot_run::RobotRun;
use crate::sim::Brain;
use crate::view;
use conar::{Conar, ConarParams, Variant};
use egui::{Color32, Sense, Stroke};
use egui_plot::{Legend, Line, Plot, PlotPoints, Points, VLine};

/// The left panel's *Remote robots* section: listen / stop, the robots driven remotely, the log.
pub fn remote_section(app: &mut SinarApp, ui: &mut egui::Ui) {
    ui.heading("Remote robots");
    match app.remote_addr() {
        Some(addr) => {
            ui.label(format!(
                "Listening on {addr}: `sinar connect {addr}` (or any client of docs/protocol.md) drives the first robot without a remote controller."
            ));
            if ui.button("Stop listening").clicked() {
                app.stop_listening();
            }
        }
        None => {
            ui.horizontal(|ui| {
                ui.add(egui::TextEdit::singleline(&mut app.remote.address).desired_width(130.0))
                    .named("Remote listen address");
                if ui.button("Listen").clicked() {
                    let addr = app.remote.address.clone();
                    match app.listen(&addr) {
                        Ok(_) => app.error = None,
                        Err(e) => app.error = Some(e),
                    }
                }
            });
        }
    }
    for i in 0..app.robot_count() {
        let Some(link) = app.remote_of(i) else {
            continue;
        };
        let colour = if link.is_connected() {
            Color32::from_rgb(0, 110, 0)
        } else {
            Color32::from_rgb(200, 0, 0)
        };
        let text = format!("robot {i}: `{}`: {}", link.client(), link.status());
        if ui
            .add(egui::Label::new(egui::RichText::new(text).color(colour)).sense(Sense::click()))
            .clicked()
        {
            app.selected_robot = i;
        }
    }
    if !app.remote.log.is_empty() {
        egui::CollapsingHeader::new("Network log")
            .default_open(false)
            .show(ui, |ui| {
                for line in app.remote.log.iter().rev().take(12) {
                    ui.label(egui::RichText::new(line).small());
                }
            });
    }
}

/// The controller panel of a robot driven by a remote controller.
fn remote_panel(app: &mut SinarApp, ui: &mut egui::Ui, i: usize) {
    let n = app.robot_count();
    let Some(link) = app.remote_of(i) else {
        return;
    };
    ui.label(format!(
        "Client `{}` at {}, {} encoding",
        link.client(),
        link.peer(),
        link.encoding()
    ));
    let (colour, status) = if link.is_connected() {
        (Color32::from_rgb(0, 110, 0), link.status())
    } else {
        (
            Color32::from_rgb(200, 0, 0),
            format!("Disconnected: {}", link.status()),
        )
    };
    ui.colored_label(colour, format!("Status: {status}"));
    let connected = link.is_connected();
    if let Some(sim) = &app.sim
        && let Some(r) = sim.robots.get(i)
    {
        ui.label(format!(
            "Frames answered {}, collisions {}, attractive contacts {}, captures {}, monotonies {}; last turn {:.2}°",
            sim.brain(i).and_then(Brain::remote).map_or(0, |l| l.frames),
            r.collisions + r.rear_contacts,
            r.attractive,
            r.captures,
            r.monotonies,
            r.last_command.direction_deg
        ));
    } else {
        ui.label("Waiting for Start: it drives this robot when the simulation runs.");
    }
    ui.horizontal(|ui| {
        if ui
            .add_enabled(
                connected && app.sim.is_some(),
                egui::Button::new("Ask for counters"),
            )
            .clicked()
            && let Some(l) = app
                .sim
                .as_mut()
                .and_then(|s| s.brain_mut(i))
                .and_then(Brain::remote_mut)
        {
            l.ask_counters();
        }
        if ui.button("Drive locally").clicked() {
            app.drive_locally(i);
        }
    });
    if n > 1 {
        let mut target = i;
        ui.horizontal(|ui| {
            ui.label("Move to");
            egui::ComboBox::from_id_salt("remote-move")
                .selected_text(format!("robot {i}"))
                .show_ui(ui, |ui| {
                    for k in 0..n {
                        ui.selectable_value(&mut target, k, format!("robot {k}"));
                    }
                })
                .response
                .named("Move the remote controller to robot");
        });
        if target != i {
            app.swap_drivers(i, target);
            return;
        }
    }
    let counters = app.remote_of(i).and_then(|l| l.counters.clone());
    match counters {
        Some(Ok(c)) => {
            egui::Grid::new("remote-counters")
                .num_columns(2)
                .show(ui, |ui| {
                    for (k, v) in &c {
                        ui.label(k);
                        ui.label(v.to_string());
                        ui.end_row();
                    }
                });
        }
        Some(Err(e)) => {
            ui.colored_label(Color32::from_rgb(200, 0, 0), e);
        }
        None => {}
    }
}

/// Variant, output switches, every parameter, controller state files.
pub fn controller_panel(app: &mut SinarApp, ui: &mut egui::Ui) {
    let n = app.robot_count();
    if n == 0 {
        ui.label("No robot: add one with the Robot tool.");
        return;
    }
    ui.horizontal(|ui| {
        ui.label("Controller of");
        egui::ComboBox::from_id_salt("robot")
            .selected_text(format!("robot {}", app.selected_robot))
            .show_ui(ui, |ui| {
                for i in 0..n {
                    ui.selectable_value(&mut app.selected_robot, i, format!("robot {i}"));
                }
            })
            .response
            .named("Controller of robot");
    });
    let i = app.selected_robot.min(n - 1);
    let running = app.sim.is_some();
    let brain_label = app.sim.as_ref().and_then(|s| s.brain(i)).map(Brain::label);
    if let Some(l) = &brain_label {
        ui.label(format!("Driven by {l}"));
    }
    if app.remote_of(i).is_some() {
        remote_panel(app, ui, i);
        return;
    }
    let external = app
        .sim
        .as_ref()
        .and_then(|s| s.brain(i))
        .is_some_and(|b| matches!(b, Brain::External { .. }));
    if external {
        ui.label("An external controller: no parameters or neural views here.");
        return;
    }
    if app.configs.len() <= i {
        return;
    }
    let live: Option<&mut Conar> = app
        .sim
        .as_mut()
        .and_then(|s| s.brain_mut(i))
        .and_then(Brain::conar_mut);
    let cfg = &mut app.configs[i];
    controller_config(ui, cfg, live, running);
}

fn controller_config(
    ui: &mut egui::Ui,
    cfg: &mut RobotConfig,
    mut live: Option<&mut Conar>,
    running: bool,
) {
    // Variant and seed (take effect when the controller is built).
    ui.horizontal(|ui| {
        ui.label("Variant");
        let current = cfg.params.variant;
        egui::ComboBox::from_id_salt("variant")
            .selected_text(current.name())
            .show_ui(ui, |ui| {
                for v in Variant::ALL {
                    if ui.selectable_label(current == v, v.name()).clicked() && v != current {
                        let p = ConarParams::for_variant(v);
                        cfg.draft = serde_json::to_value(&p).expect("parameters serialise");
                        if let Some(c) = live.as_deref_mut() {
                            match c.set_params(p.clone()) {
                                Ok(()) => cfg.message = Some(Ok(format!("variant {v} applied"))),
                                Err(e) => {
                                    cfg.message = Some(Err(format!(
                                        "{e}; the new variant takes effect on Reset"
                                    )))
                                }
                            }
                        }
                        cfg.params = p;
                        cfg.loaded = None;
                    }
                }
            })
            .response
            .named("Controller variant");
        ui.label("seed");
        ui.add_enabled(!running, egui::DragValue::new(&mut cfg.seed))
            .named("Controller seed");
    });
    // Output switches (applied at once to the live controller).
    ui.horizontal(|ui| {
        ui.label("Outputs:");
        let mut s = live.as_deref().map_or(cfg.switches, Conar::switches);
        let before = s;
        ui.checkbox(&mut s.proximity, "PI");
        ui.checkbox(&mut s.color, "CI");
        ui.checkbox(&mut s.repulsion, "RR");
        ui.checkbox(&mut s.attraction, "AR");
        if s != before {
            cfg.switches = s;
            if let Some(c) = live.as_deref_mut() {
                c.set_switches(s);
            }
        }
    });
    // Controller state.
    ui.horizontal(|ui| {
        ui.label("State file");
        ui.add(egui::TextEdit::singleline(&mut cfg.state_path).desired_width(140.0))
            .named("Controller state file");
    });
    ui.horizontal(|ui| {
        if ui
            .add_enabled(live.is_some(), egui::Button::new("Save state"))
            .clicked()
            && let Some(c) = live.as_deref()
        {
            let path = std::path::PathBuf::from(cfg.state_path.trim());
            cfg.message = Some(
                c.save(&path)
                    .map(|()| format!("saved {}", path.display()))
                    .map_err(|e| e.to_string()),
            );
        }
        if ui.button("Load state").clicked() {
            let path = std::path::PathBuf::from(cfg.state_path.trim());
            match Conar::load(&path) {
                Ok(c) => {
                    cfg.params = c.params().clone();
                    cfg.draft = serde_json::to_value(c.params()).expect("parameters serialise");
                    cfg.switches = c.switches();
                    if let Some(l) = live.as_deref_mut() {
                        if l.params().sensors == c.params().sensors {
                            *l = c.clone();
                            cfg.message = Some(Ok(format!(
                                "loaded {} into the running robot",
                                path.display()
                            )));
                        } else {
                            cfg.message =
                                Some(Err("the state has another number of sensors".into()));
                        }
                    } else {
                        cfg.message = Some(Ok(format!("loaded {}; used on Start", path.display())));
                    }
                    cfg.loaded = Some(c);
                }
                Err(e) => cfg.message = Some(Err(e.to_string())),
            }
        }
    });
    if let Some(m) = &cfg.message {
        match m {
            Ok(t) => ui.label(t),
            Err(e) => ui.colored_label(Color32::from_rgb(200, 0, 0), e),
        };
    }
    if let Some(c) = live.as_deref() {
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
    ui.separator();
    ui.horizontal(|ui| {
        ui.strong("Parameters");
        if ui.button("Apply").clicked() {
            cfg.message = Some(apply_draft(cfg, live.as_deref_mut()));
        }
        if ui.button("Revert").clicked() {
            let p = live.as_deref().map_or(&cfg.params, Conar::params);
            cfg.draft = serde_json::to_value(p).expect("parameters serialise");
        }
    });
    ui.label(if running {
        "Applied between iterations; the network's shape (sensors, columns, neurons, wiring, actuator neurons) is fixed."
    } else {
        "Used when the simulation starts."
    });
    value_tree(ui, "params", &mut cfg.draft);
}

/// Applies the parameter draft: validated, then `Conar::set_params` between iterations.
pub fn apply_draft(cfg: &mut RobotConfig, live: Option<&mut Conar>) -> Result<String, String> {
    let p: ConarParams = serde_json::from_value(cfg.draft.clone()).map_err(|e| e.to_string())?;
    p.validate()?;
    if let Some(c) = live {
        c.set_params(p.clone()).map_err(|e| e.to_string())?;
        cfg.params = p;
        Ok("applied to the running controller".into())
    } else {
        cfg.params = p;
        cfg.loaded = None;
        Ok("parameters set".into())
    }
}

/// An editor for a JSON tree: numbers, booleans, strings and arrays of them.
fn value_tree(ui: &mut egui::Ui, id: &str, v: &mut serde_json::Value) {
    use serde_json::Value;
    match v {
        Value::Object(map) => {
            for (k, child) in map.iter_mut() {
                let child_id = format!("{id}.{k}");
                if matches!(child, Value::Object(_)) {
                    egui::CollapsingHeader::new(k.as_str())
                        .id_salt(&child_id)
                        .show(ui, |ui| value_tree(ui, &child_id, child));
                } else {
                    ui.horizontal(|ui| {
                        ui.label(k.as_str());
                        leaf(ui, &child_id, child);
                    });
                }
            }
        }
        other => leaf(ui, id, other),
    }
}

/// One value of the parameter tree; its accessible name is its path (`monotony.lambda_initial`).
fn leaf(ui: &mut egui::Ui, id: &str, v: &mut serde_json::Value) {
    use serde_json::Value;
    let name = id.strip_prefix("params.").unwrap_or(id);
    match v {
        Value::Bool(b) => {
            ui.checkbox(b, "").named(name);
        }
        Value::Number(n) => {
            if let Some(i) = n.as_u64() {
                let mut x = i;
                if ui.add(egui::DragValue::new(&mut x)).named(name).changed() {
                    *v = Value::from(x);
                }
            } else {
                let mut x = n.as_f64().unwrap_or(0.0);
                let speed = (x.abs() * 0.01).max(0.001);
                if ui
                    .add(egui::DragValue::new(&mut x).speed(speed).max_decimals(6))
                    .named(name)
                    .changed()
                    && let Some(num) = serde_json::Number::from_f64(x)
                {
                    *v = Value::Number(num);
                }
            }
        }
        Value::String(s) => {
            ui.add(egui::TextEdit::singleline(s).desired_width(100.0))
                .named(name);
        }
        Value::Array(items) => {
            for (k, item) in items.iter_mut().enumerate() {
                leaf(ui, &format!("{id}[{k}]"), item);
            }
        }
        Value::Null => {
            ui.label("none");
        }
        Value::Object(_) => value_tree(ui, id, v),
    }
}

fn grey(output: f64) -> Color32 {
    let g = (255.0 * (1.0 - output.clamp(0.0, 1.0))) as u8;
    Color32::from_gray(g)
}

/// Figs. B.5-B.7: PI grid, AR/RR/actuator neurons, winners over time.
pub fn neural_views(app: &mut SinarApp, ui: &mut egui::Ui) {
    let i = app.selected_robot;
    let Some(sim) = app.sim.as_ref() else {
        ui.label("Start or step the simulation to see the networks.");
        return;
    };
    let (Some(robot), Some(brain)) = (sim.robots.get(i), sim.brain(i)) else {
        ui.label("Start or step the simulation to see the networks.");
        return;
    };
    let Some(c) = brain.conar() else {
        ui.label("An external controller: no neural views.");
        return;
    };
    let pi = c.proximity();
    let (q, l) = (pi.columns(), pi.neurons());
    ui.strong(format!(
        "PI: {q} columns × {l} neurons (darker = stronger output, red = proud)"
    ));
    let cell = ((ui.available_width() - 8.0) / q as f32).clamp(6.0, 16.0);
    let (rect, grid) =
        ui.allocate_exact_size(egui::vec2(cell * q as f32, cell * l as f32), Sense::hover());
    a11y::describe(
        &grid,
        egui::Role::Image,
        &format!("PI grid: {q} columns of {l} neurons"),
    );
    let painter = ui.painter_at(rect);
    for k in 0..q {
        let winner = pi.winners()[k];
        let out = pi.outputs()[k];
        let proud = pi.proud(k);
        for j in 0..l {
            let centre = rect.min + egui::vec2((k as f32 + 0.5) * cell, (j as f32 + 0.5) * cell);
            let o = if winner == Some(j) { out } else { 0.0 };
            painter.circle(
                centre,
                cell * 0.42,
                grey(o),
                Stroke::new(0.5, Color32::DARK_GRAY),
            );
            if proud.get(j).copied().unwrap_or(false) {
                painter.rect_filled(
                    egui::Rect::from_center_size(centre, egui::vec2(cell * 0.3, cell * 0.3)),
                    0.0,
                    Color32::RED,
                );
            }
        }
    }
    ui.add_space(6.0);
    neuron_row(ui, "AR", c.attraction().outputs(), None);
    let bounds = c.params().repulsion_activity.bounds;
    neuron_row(
        ui,
        "RR",
        c.repulsion().outputs(),
        Some((c.repulsion_activity(), bounds)),
    );
    neuron_row(ui, "Actuator", c.actuator().activation(), None);
    ui.add_space(6.0);
    ui.strong("PI winner outputs per column over time (fig. B.7)");
    winners_plot(ui, robot, q);
}

/// A row of neurons; with `activity`, a thick bar under each showing its degree of activity.
fn neuron_row(
    ui: &mut egui::Ui,
    label: &str,
    outputs: &[f64],
    activity: Option<(&[f64], [f64; 2])>,
) {
    ui.label(label);
    let n = outputs.len().max(1);
    let cell = ((ui.available_width() - 8.0) / n as f32).clamp(5.0, 16.0);
    let h = cell + if activity.is_some() { 8.0 } else { 0.0 };
    let (rect, row) = ui.allocate_exact_size(egui::vec2(cell * n as f32, h), Sense::hover());
    a11y::describe(&row, egui::Role::Image, &format!("{label} neurons"));
    let painter = ui.painter_at(rect);
    for (k, &o) in outputs.iter().enumerate() {
        let centre = rect.min + egui::vec2((k as f32 + 0.5) * cell, cell * 0.5);
        painter.circle(
            centre,
            cell * 0.42,
            grey(o),
            Stroke::new(0.5, Color32::DARK_GRAY),
        );
        if let Some((act, [lo, hi])) = activity {
            let e = act.get(k).copied().unwrap_or(0.0);
            let f = if hi > lo {
                ((e - lo) / (hi - lo)).clamp(0.0, 1.0)
            } else {
                0.0
            } as f32;
            let y = rect.min.y + cell + 4.0;
            let x0 = centre.x - cell * 0.45;
            painter.line_segment(
                [egui::pos2(x0, y), egui::pos2(x0 + cell * 0.9 * f, y)],
                Stroke::new(3.0, Color32::from_rgb(200, 60, 0)),
            );
        }
    }
}

fn winners_plot(ui: &mut egui::Ui, robot: &RobotRun, q: usize) {
    let history = &robot.winners;
    let plot = Plot::new("winners")
        .height(220.0)
        .show_axes([false, true])
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .include_y(0.0)
        .include_y(q as f64)
        .show(ui, |plot| {
            for k in 0..q {
                let pts: PlotPoints = history
                    .iter()
                    .enumerate()
                    .map(|(t, outs)| {
                        [
                            t as f64,
                            k as f64 + 0.9 * outs.get(k).copied().unwrap_or(0.0),
                        ]
                    })
                    .collect();
                plot.line(
                    Line::new(format!("column {k}"), pts)
                        .color(Color32::BLACK)
                        .width(1.0),
                );
            }
        });
    a11y::describe(
        &plot.response,
        egui::Role::Figure,
        "PI winner outputs over time",
    );
}

/// Points drawn per learning-evolution curve: a few per horizontal pixel of the plot.
pub const EVOLUTION_POINTS: usize = 1024;

/// At most about `max` points of a curve: every k-th, the first and the last. The learning
/// evolution curves are accumulated counts (monotone), so at the plot's resolution the thinned
/// curve is the same line; it costs the same to draw however long the run.
pub fn decimate(points: &[egui_plot::PlotPoint], max: usize) -> Vec<egui_plot::PlotPoint> {
    if points.len() <= max {
        return points.to_vec();
    }
    let step = points.len().div_ceil(max.max(2) - 1);
    let mut out: Vec<_> = points.iter().step_by(step).copied().collect();
    if let Some(&last) = points.last()
        && out.last() != Some(&last)
    {
        out.push(last);
    }
    out
}

/// Height of the bottom panel's plots.
pub const PLOT_HEIGHT: f32 = 190.0;

/// The bottom panel: learning evolution, distance and colour readings.
pub fn plots(app: &mut SinarApp, ui: &mut egui::Ui) {
    let i = app.selected_robot;
    let Some(sim) = app.sim.as_ref() else {
        ui.label("Learning evolution and sensor readings appear here when the simulation runs.");
        return;
    };
    let Some(robot) = sim.robots.get(i) else {
        return;
    };
    let frame = sim.world().frames().get(i);
    let h = PLOT_HEIGHT;
    let w = (ui.available_width() / 3.0 - 8.0).max(100.0);
    let it = sim.iteration() as f64;
    ui.horizontal(|ui| {
        ui.vertical(|ui| {
            ui.set_width(w);
            ui.label(format!(
                "Learning evolution, robot {i}: {} collisions, {} attractive, {} captures, {} monotonies",
                robot.collisions + robot.rear_contacts,
                robot.attractive,
                robot.captures,
                robot.monotonies
            ));
            let plot = Plot::new("evolution")
                .height(h - 20.0)
                .width(w)
                .legend(Legend::default())
                .include_x(0.0)
                .include_x(it.max(1.0))
                .include_y(0.0)
                .show(ui, |plot| {
                    let shown = 400;
                    let skip = robot.monotony_iterations.len().saturating_sub(shown);
                    for &m in &robot.monotony_iterations[skip..] {
                        plot.vline(VLine::new("monotony", m).color(view::EVOLUTION_MONOTONY).width(1.0));
                    }
                    let mut rep = decimate(&robot.evolution_repulsive, EVOLUTION_POINTS);
                    rep.push(egui_plot::PlotPoint::new(it, rep.last().map_or(0.0, |p| p.y)));
                    let mut att = decimate(&robot.evolution_attractive, EVOLUTION_POINTS);
                    att.push(egui_plot::PlotPoint::new(it, att.last().map_or(0.0, |p| p.y)));
                    plot.line(Line::new("repulsive", PlotPoints::Owned(rep)).color(view::EVOLUTION_REPULSIVE)
                            .allow_band(false).width(2.0));
                    plot.line(Line::new("attractive", PlotPoints::Owned(att)).color(view::EVOLUTION_ATTRACTIVE)
                            .allow_band(false).width(2.0));
                });
            a11y::describe(&plot.response, egui::Role::Figure, "Learning evolution plot");
        });
        if let Some(frame) = frame {
            for (title, values, colour, id) in [
                ("Distance readings", &frame.distances, Color32::from_rgb(40, 60, 200), "distances"),
                ("Colour readings", &frame.colours, Color32::from_rgb(200, 120, 0), "colours"),
            ] {
                ui.vertical(|ui| {
                    ui.set_width(w);
                    ui.label(format!("{title} (sensor 0 = right)"));
                    let pts: Vec<[f64; 2]> = values.iter().enumerate().map(|(k, &v)| [k as f64, v]).collect();
                    let plot = Plot::new(id)
                        .height(h - 20.0)
                        .width(w)
                        .include_y(0.0)
                        .include_y(1.0)
                        .include_x(0.0)
                        .include_x(values.len().saturating_sub(1) as f64)
                        .allow_drag(false)
                        .allow_zoom(false)
                        .allow_scroll(false)
                        .show(ui, |plot| {
                            plot.line(Line::new(title, PlotPoints::new(pts.clone())).color(colour));
                            plot.points(Points::new(title, PlotPoints::new(pts)).color(colour).radius(1.5));
                        });
                    a11y::describe(&plot.response, egui::Role::Figure, &format!("{title} plot"));
                });
            }
        }
    });
}
