//! The modal prompt that stands before lost work: Save first / Discard / Cancel before an Open,
//! a Reset or closing the window would drop unsaved edits or a trained run; Overwrite / Cancel
//! before Save writes over another file. Escape or a click beside it cancels.

use crate::files::{Answer, Guarded, Prompt};
use crate::naming;
use egui::{Color32, Ui};

/// The prompt over the window; the answer given this frame.
pub fn show(ctx: &egui::Context, prompt: &Prompt, document: &str) -> Option<Answer> {
    let modal = egui::Modal::new(egui::Id::unique("file-prompt")).show(ctx, |ui| {
        ui.set_max_width(440.0);
        match prompt {
            Prompt::Discard {
                action,
                unsaved,
                trained,
                drafts,
                note,
            } => {
                let losses = Losses {
                    unsaved: *unsaved,
                    trained: *trained,
                    drafts,
                };
                discard(ui, action, &losses, note.as_deref(), document)
            }
            Prompt::Overwrite { path } => overwrite(ui, &path.display().to_string()),
        }
    });
    if modal.inner.is_none() && modal.should_close() {
        return Some(Answer::Cancel);
    }
    modal.inner
}

/// What an action would lose.
struct Losses<'a> {
    unsaved: bool,
    trained: Option<u64>,
    drafts: &'a [usize],
}

fn discard(
    ui: &mut Ui,
    action: &Guarded,
    losses: &Losses,
    note: Option<&str>,
    document: &str,
) -> Option<Answer> {
    let unsaved = losses.unsaved;
    ui.heading(match action {
        Guarded::Open(_) => "Open another environment?",
        Guarded::Reset => "Reset the run?",
        Guarded::Close => "Close SINAR?",
        Guarded::LoadScript(_) => "Load the script?",
    });
    match action {
        Guarded::Open(path) => {
            ui.label(format!("Open {}", path.display()));
        }
        Guarded::LoadScript(path) => {
            ui.label(format!(
                "Load {}: its first phase's environment replaces this one",
                path.display()
            ));
        }
        Guarded::Reset | Guarded::Close => {}
    }
    if unsaved {
        ui.label(format!(
            "The environment `{document}` has edits that are not saved."
        ));
    }
    if let Some(n) = losses.trained {
        ui.label(format!(
            "The run will be dropped: {}, with controllers that have learnt (Save state in the controller panel keeps a controller).",
            naming::count(n, "iteration", "iterations")
        ));
    }
    if !losses.drafts.is_empty() {
        ui.label(unapplied_drafts(losses.drafts));
    }
    if let Some(note) = note {
        ui.colored_label(Color32::from_rgb(200, 0, 0), note);
    }
    let mut answer = None;
    ui.horizontal(|ui| {
        if unsaved
            && ui
                .button("Save first")
                .on_hover_text("Save the edits to the environment's file, then go on")
                .clicked()
        {
            answer = Some(Answer::Save);
        }
        if ui.button("Discard").clicked() {
            answer = Some(Answer::Discard);
        }
        if ui.button("Cancel").clicked() {
            answer = Some(Answer::Cancel);
        }
    });
    answer
}

fn overwrite(ui: &mut Ui, path: &str) -> Option<Answer> {
    ui.heading("Overwrite another file?");
    ui.label(format!(
        "{path} exists and is not the file this environment was opened from or saved to."
    ));
    let mut answer = None;
    ui.horizontal(|ui| {
        if ui.button("Overwrite").clicked() {
            answer = Some(Answer::Overwrite);
        }
        if ui.button("Cancel").clicked() {
            answer = Some(Answer::Cancel);
        }
    });
    answer
}

/// "The parameter draft of robot 0 is not applied: ...".
fn unapplied_drafts(robots: &[usize]) -> String {
    let names: Vec<String> = robots.iter().map(|i| format!("robot {i}")).collect();
    let whose = match names.as_slice() {
        [one] => format!("The parameter draft of {one} is not applied"),
        _ => format!(
            "The parameter drafts of {} are not applied",
            names.join(", ")
        ),
    };
    format!("{whose}: it will be lost (Cancel, then Apply in the controller panel, keeps it).")
}
