//! The second bar: Start, Pause, Step, Finish and Reset, the pace, the counters, and the status
//! line under it.

use crate::a11y::Named;
use crate::field;
use crate::naming::count;
use crate::panels::plots::short_number;
use crate::panels::robots;
use crate::run_control::RunControl;
use crate::shortcuts::{self, tip};
use crate::sim::RunState;
use crate::status::Status;
use egui::{Color32, Ui};
use sinar_world::StartPose;
use std::time::Duration;

/// What a button of the bar asks of the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunCommand {
    /// Start or resume the run.
    Start,
    /// Pause it.
    Pause,
    /// One iteration.
    Step,
    /// Finish it: frozen until reset.
    Finish,
    /// Back to the editor.
    Reset,
}

/// The buttons, enabled as the run's `state` allows (none: editing); the one clicked.
pub fn buttons(ui: &mut Ui, state: Option<RunState>) -> Option<RunCommand> {
    let finished = state == Some(RunState::Finished);
    let running = state == Some(RunState::Running);
    let mut clicked = None;
    let ctx = ui.ctx().clone();
    let start_pause = tip(&ctx, "Start or resume; pause", &shortcuts::START_PAUSE);
    let step = tip(&ctx, "One iteration (pauses the run)", &shortcuts::STEP);
    for (command, label, enabled, hint) in [
        (
            RunCommand::Start,
            "Start",
            !running && !finished,
            start_pause.as_str(),
        ),
        (RunCommand::Pause, "Pause", running, start_pause.as_str()),
        (RunCommand::Step, "Step", !finished, step.as_str()),
        (
            RunCommand::Finish,
            "Finish",
            state.is_some() && !finished,
            "Freeze the run where it is",
        ),
        (
            RunCommand::Reset,
            "Reset",
            state.is_some(),
            "Back to the editor: the world is rebuilt from the document at the next start",
        ),
    ] {
        let button = ui.add_enabled(enabled, egui::Button::new(label));
        if button
            .on_hover_text(hint)
            .on_disabled_hover_text(hint)
            .clicked()
        {
            clicked = Some(command);
        }
    }
    clicked
}

/// Max speed or iterations per second, and the iteration to stop at.
pub fn pace(ui: &mut Ui, run: &mut RunControl) {
    ui.checkbox(&mut run.speed_max, "Max speed");
    // A short slider: the bar stays on one or two rows in a small window.
    ui.spacing_mut().slider_width = 90.0;
    let rate = egui::Slider::new(&mut run.speed_rate, 0.5..=20000.0)
        .logarithmic(true)
        .text("it/s");
    let name = "Iterations per second";
    field::add_wrapping(ui, !run.speed_max, name, name, rate);
    ui.label("stop at");
    let r = ui
        .add(
            // Its own id, so that it keeps the keyboard; not a scope (`field`), which would
            // keep the bar from wrapping before it.
            egui::TextEdit::singleline(&mut run.limit_text)
                .id(egui::Id::unique("Stop at iteration"))
                .desired_width(60.0),
        )
        .named("Stop at iteration");
    if r.changed() {
        run.limit_changed();
    }
}

/// `d` as `1 h 02 min`, `3 min 05 s` or `12.3 s`.
pub fn duration(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s >= 3600.0 {
        format!(
            "{} h {:02} min",
            (s / 3600.0) as u64,
            ((s % 3600.0) / 60.0) as u64
        )
    } else if s >= 60.0 {
        format!("{} min {:02} s", (s / 60.0) as u64, (s % 60.0) as u64)
    } else {
        format!("{s:.1} s")
    }
}

/// The counters' line: iterations, the run's state with `frame_rate` (when shown), the robots
/// trapped, the pace and the totals over every robot (robots named by `names`; each robot's
/// in the tooltip). One line whatever the numbers (cut with "…" when too long): the layout
/// under it never moves, and the world view's trail layer is not redrawn as digits grow.
pub fn counters(ui: &mut Ui, run: &RunControl, names: &[StartPose], frame_rate: Option<String>) {
    let state = match run.state() {
        None => "editing",
        Some(RunState::Ready) => "ready",
        Some(RunState::Running) => "running",
        Some(RunState::Paused) => "paused",
        Some(RunState::Finished) => "finished",
    };
    ui.horizontal(|ui| {
        ui.label(format!("Iterations: {}", run.iteration()))
            .on_hover_text(
                "Simulated iterations. The thesis gives no duration to an iteration (a robot moves 0.28 units in one), so the simulated time is this count.",
            );
        match frame_rate {
            Some(rate) => ui.label(format!("[{state}] {rate}")),
            None => ui.label(format!("[{state}]")),
        };
        let Some(sim) = &run.sim else {
            return;
        };
        let trapped = sim.robots.iter().filter(|r| r.is_trapped()).count();
        if trapped > 0 {
            ui.colored_label(robots::TRAPPED, format!("{trapped} trapped"));
        }
        let [col, cap, mono] = robots::totals(sim);
        let text = format!(
            "({} it/s, run {}) All robots: {}, {}, {}",
            short_number(sim.rate.round()),
            duration(sim.running_for),
            count(col, "collision", "collisions"),
            count(cap, "capture", "captures"),
            count(mono, "monotony", "monotonies"),
        );
        ui.add(egui::Label::new(text).truncate()).on_hover_ui(|ui| {
            ui.label(
                "Iterations per second of wall-clock time, and the wall-clock time spent running (pauses left out). Collisions count every iteration in contact, rear contacts included.",
            );
            robots::table(ui, sim, names, None);
        });
    });
}

/// The script's phase, if a script runs.
pub fn script_phase(ui: &mut Ui, run: &RunControl) {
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

/// The error in red, or else the last thing done, on one line that keeps its height when
/// empty (the layout under it does not move) and is cut with "…" when too long (whole on
/// hover); × dismisses it.
pub fn status_line(ui: &mut Ui, status: &mut Status) {
    let height = ui.text_style_height(&egui::TextStyle::Body) + 4.0;
    ui.horizontal(|ui| {
        ui.set_min_height(height);
        ui.set_max_height(height);
        let (text, colour) = match &status.error {
            Some(e) => (e.clone(), Some(Color32::from_rgb(200, 0, 0))),
            None => (status.line.clone(), None),
        };
        if text.is_empty() {
            return;
        }
        if ui
            .small_button("×")
            .named("Dismiss message")
            .on_hover_text("Dismiss the message")
            .clicked()
        {
            status.dismiss();
            return;
        }
        let mut rich = egui::RichText::new(text.clone());
        if let Some(c) = colour {
            rich = rich.color(c);
        }
        ui.add(egui::Label::new(rich).truncate())
            .on_hover_text(text);
    });
}
