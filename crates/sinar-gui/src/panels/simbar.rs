//! The second bar: Start, Pause, Step, Finish and Reset, the pace, the counters, and the status
//! line under it.

use crate::a11y::Named;
use crate::run::RunControl;
use crate::sim::RunState;
use crate::status::Status;
use egui::{Color32, Ui};

/// What a button of the bar asks of the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunCommand {
    Start,
    Pause,
    Step,
    Finish,
    /// Back to the editor.
    Reset,
}

/// The buttons, enabled as the run's `state` allows (none: editing); the one clicked.
pub fn buttons(ui: &mut Ui, state: Option<RunState>) -> Option<RunCommand> {
    let finished = state == Some(RunState::Finished);
    let running = state == Some(RunState::Running);
    let mut clicked = None;
    for (command, label, enabled) in [
        (RunCommand::Start, "Start", !running && !finished),
        (RunCommand::Pause, "Pause", running),
        (RunCommand::Step, "Step", !finished),
        (RunCommand::Finish, "Finish", state.is_some() && !finished),
        (RunCommand::Reset, "Reset", state.is_some()),
    ] {
        if ui.add_enabled(enabled, egui::Button::new(label)).clicked() {
            clicked = Some(command);
        }
    }
    clicked
}

/// Max speed or iterations per second, and the iteration to stop at.
pub fn pace(ui: &mut Ui, run: &mut RunControl) {
    ui.checkbox(&mut run.speed_max, "Max speed");
    ui.add_enabled(
        !run.speed_max,
        egui::Slider::new(&mut run.speed_rate, 0.5..=20000.0)
            .logarithmic(true)
            .text("it/s"),
    )
    .named("Iterations per second");
    ui.label("stop at");
    let r = ui
        .add(egui::TextEdit::singleline(&mut run.limit_text).desired_width(60.0))
        .named("Stop at iteration");
    if r.changed() {
        run.limit_changed();
    }
}

/// The run's counters, its state with `frame_rate` (when shown), and the script's phase.
pub fn counters(ui: &mut Ui, run: &RunControl, frame_rate: Option<String>) {
    let (col, cap, mono) = run.sim.as_ref().map_or((0, 0, 0), |s| {
        s.robots.iter().fold((0, 0, 0), |a, r| {
            (
                a.0 + r.collisions + r.rear_contacts,
                a.1 + r.captures,
                a.2 + r.monotonies,
            )
        })
    });
    ui.label(format!("Iterations: {}", run.iteration()));
    ui.label(format!("Collisions: {col}"));
    ui.label(format!("Captures: {cap}"));
    ui.label(format!("Monotonies: {mono}"));
    let state = match run.state() {
        None => "editing",
        Some(RunState::Ready) => "ready",
        Some(RunState::Running) => "running",
        Some(RunState::Paused) => "paused",
        Some(RunState::Finished) => "finished",
    };
    match frame_rate {
        Some(rate) => ui.label(format!("[{state}] {rate}")),
        None => ui.label(format!("[{state}]")),
    };
    if let Some(script) = &run.script {
        ui.label(format!(
            "script {} phase {}/{} `{}`",
            script.script.name,
            script.phase + 1,
            script.script.phases.len(),
            script.script.phases[script.phase].name
        ));
    }
}

/// The error in red, or else the last thing done.
pub fn status_line(ui: &mut Ui, status: &Status) {
    if let Some(e) = &status.error {
        ui.colored_label(Color32::from_rgb(200, 0, 0), e);
    } else if !status.line.is_empty() {
        ui.label(&status.line);
    }
}
