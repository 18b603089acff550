//! Files: opening and saving environments (the file box, the file dialogs, the recent files,
//! the live world), and the prompts that stand before work is lost. Open, Reset and closing
//! the window ask first when they would drop unsaved edits or a run whose controllers have
//! learnt; Save asks before writing over a file other than the document's own.
//!
//! [`Files`] is handed the editor and the run for each request; what is left for the app to do
//! (the robots' set-ups after an Open, a Reset, closing the window) comes back as an
//! [`Effect`].

use crate::dialogs::{FileDialogs, NoDialogs};
use crate::doc::{self, Doc};
use crate::editor::Editor;
use crate::recent::RecentFiles;
use crate::run_control::RunControl;
use crate::sim::{Brain, Sim};
use crate::status::Status;
use sinar_world::{Environment, Vec2};
use std::path::{Path, PathBuf};

/// What the file menu, the file box or a recent file asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum FileRequest {
    /// Open this file (the file box's Open, a recent file).
    Open(PathBuf),
    /// Choose a file to open in a dialog.
    OpenDialog,
    /// Save at the file box's path.
    Save,
    /// Choose where to save in a dialog.
    SaveAsDialog,
    /// Save the running world, objects where they are now, as a new file.
    SaveLive,
    /// Empty the recent-files list.
    ClearRecent,
}

/// An action that would drop the document or the run.
#[derive(Clone, Debug, PartialEq)]
pub enum Guarded {
    /// Open the environment at this path.
    Open(PathBuf),
    /// Back to the editor (the document stays; the run goes).
    Reset,
    /// Close the window.
    Close,
    /// Load an experiment script (its first phase's environment replaces the document).
    LoadScript(PathBuf),
}

/// A question the app waits on.
#[derive(Clone, Debug, PartialEq)]
pub enum Prompt {
    /// `action` would lose work: the document's `unsaved` edits, a run of `trained`
    /// iterations, the parameter drafts of the robots in `drafts`, not applied. `note`: why
    /// the last answer did not go through (a failed save).
    Discard {
        /// The action asked for.
        action: Guarded,
        /// The document has edits not saved.
        unsaved: bool,
        /// The run's iterations, when a run would be lost.
        trained: Option<u64>,
        /// The robots whose parameter drafts are not applied.
        drafts: Vec<usize>,
        /// Why the last answer did not go through.
        note: Option<String>,
    },
    /// Save would write over `path`, which is not the document's file.
    Overwrite {
        /// The file Save would write over.
        path: PathBuf,
    },
}

/// The user's answer to a [`Prompt`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Answer {
    /// Save the edits, then go on.
    Save,
    /// Go on without saving.
    Discard,
    /// Do nothing.
    Cancel,
    /// Write over the file.
    Overwrite,
}

/// What the app carries out once a request went through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    /// Another document is open (its run and script dropped).
    Opened,
    /// Back to the editor: the run was dropped.
    Reset,
    /// The window closes.
    Close,
}

/// Said when a dialog is asked for where there is none (tests, headless).
pub const NO_DIALOG: &str = "no file dialog here: type the path in the file box, then Open or Save";

/// Said when a dialog is asked for where there is none, and why.
pub fn no_dialog_message(why: &str) -> String {
    format!("{why}: type the path in the file box, then Open or Save")
}

/// The files part of the app.
pub struct Files {
    /// The file dialogs: native ones, the page's, or none.
    pub dialogs: Box<dyn FileDialogs>,
    /// The recently opened files.
    pub recent: RecentFiles,
    /// The question the app waits on, if any.
    pub prompt: Option<Prompt>,
    /// The window may close without asking: the user said so, or the app closes itself after
    /// a set time (`--exit-after`, `--measure-fps`).
    pub close_confirmed: bool,
    /// The app is to close the window at its next frame.
    close_pending: bool,
    /// A dialog was asked for where there is none: the file box takes the keyboard.
    focus_file_box: bool,
}

impl Files {
    /// No dialogs yet (the window sets its own); the recent files kept in `recent_store`.
    pub fn new(recent_store: Option<PathBuf>, unattended: bool) -> Self {
        Self {
            dialogs: Box::new(NoDialogs),
            recent: RecentFiles::load(recent_store),
            prompt: None,
            close_confirmed: unattended,
            close_pending: false,
            focus_file_box: false,
        }
    }

    /// Whether the file box is to take the keyboard now (once).
    pub fn take_focus_file_box(&mut self) -> bool {
        std::mem::take(&mut self.focus_file_box)
    }

    /// Whether the app is to close the window now (once).
    pub fn take_close(&mut self) -> bool {
        std::mem::take(&mut self.close_pending)
    }

    /// Carries out `request`, or asks first.
    pub fn request(
        &mut self,
        request: FileRequest,
        editor: &mut Editor,
        run: &mut RunControl,
        status: &mut Status,
    ) -> Option<Effect> {
        match request {
            FileRequest::Open(path) => return self.guard(Guarded::Open(path), editor, run, status),
            FileRequest::OpenDialog => {
                if self.no_dialog(status) {
                    return None;
                }
                let dir = document_dir(&editor.doc);
                if let Some(path) = self.dialogs.open_environment(dir.as_deref()) {
                    return self.guard(Guarded::Open(path), editor, run, status);
                }
            }
            FileRequest::Save => self.save_file_box(editor, status),
            FileRequest::SaveAsDialog => {
                if self.no_dialog(status) {
                    return None;
                }
                let dir = document_dir(&editor.doc);
                let name = editor
                    .doc
                    .path
                    .as_deref()
                    .and_then(Path::file_name)
                    .map_or_else(
                        || format!("{}.toml", file_stem(editor.doc.name())),
                        |n| n.to_string_lossy().into_owned(),
                    );
                if let Some(path) = self.dialogs.save_environment(dir.as_deref(), &name) {
                    self.save(editor, &path, status);
                }
            }
            FileRequest::SaveLive => self.save_live(editor, run, status),
            FileRequest::ClearRecent => {
                if let Err(e) = self.recent.clear() {
                    status.fail(e);
                }
            }
        }
        None
    }

    /// Whether there is no dialog: then the status says why and the file box takes over.
    fn no_dialog(&mut self, status: &mut Status) -> bool {
        let Some(why) = self.dialogs.unavailable() else {
            return false;
        };
        status.fail(no_dialog_message(why));
        self.focus_file_box = true;
        true
    }

    /// `action` at once if it loses nothing; otherwise the prompt asks first.
    pub fn guard(
        &mut self,
        action: Guarded,
        editor: &mut Editor,
        run: &mut RunControl,
        status: &mut Status,
    ) -> Option<Effect> {
        if let Guarded::Open(path) | Guarded::LoadScript(path) = &action
            && !crate::disk::is_file(path)
        {
            // Nothing would be opened, so nothing is at stake: no question first.
            status.fail(format!("{}: no such file", path.display()));
            return None;
        }
        // Reset keeps the document and the robots' set-ups, drafts included.
        let keeps_settings = action == Guarded::Reset;
        let unsaved = !keeps_settings && editor.doc.is_modified();
        let trained = trained_run(run.sim.as_ref());
        let drafts = match keeps_settings {
            true => Vec::new(),
            false => run.unapplied_drafts(),
        };
        if !unsaved && trained.is_none() && drafts.is_empty() {
            return self.perform(action, editor, run, status);
        }
        self.prompt = Some(Prompt::Discard {
            action,
            unsaved,
            trained,
            drafts,
            note: None,
        });
        None
    }

    fn perform(
        &mut self,
        action: Guarded,
        editor: &mut Editor,
        run: &mut RunControl,
        status: &mut Status,
    ) -> Option<Effect> {
        match action {
            Guarded::Open(path) => {
                if !editor.open(&path, status) {
                    return None;
                }
                run.forget();
                self.remember(&path, status);
                Some(Effect::Opened)
            }
            Guarded::Reset => Some(Effect::Reset),
            Guarded::LoadScript(path) => {
                run.load_script(&path, &mut editor.doc, status);
                Some(Effect::Opened)
            }
            Guarded::Close => {
                self.close_confirmed = true;
                self.close_pending = true;
                Some(Effect::Close)
            }
        }
    }

    /// The user answered the prompt.
    pub fn answer(
        &mut self,
        answer: Answer,
        editor: &mut Editor,
        run: &mut RunControl,
        status: &mut Status,
    ) -> Option<Effect> {
        let prompt = self.prompt.take()?;
        match (prompt, answer) {
            (
                Prompt::Discard {
                    action: Guarded::Open(_),
                    ..
                },
                Answer::Cancel,
            ) => {
                // The path typed for the Open not made must not become the next Save's.
                editor.file_path = editor.document_file();
                None
            }
            (_, Answer::Cancel) => None,
            (Prompt::Overwrite { path }, Answer::Overwrite) => {
                self.save(editor, &path, status);
                None
            }
            (Prompt::Discard { action, .. }, Answer::Discard) => {
                self.perform(action, editor, run, status)
            }
            (
                Prompt::Discard {
                    action,
                    unsaved,
                    trained,
                    drafts,
                    ..
                },
                Answer::Save,
            ) => match self.save_document(editor, status) {
                Ok(()) => self.perform(action, editor, run, status),
                Err(note) => {
                    self.prompt = Some(Prompt::Discard {
                        action,
                        unsaved,
                        trained,
                        drafts,
                        note: Some(note),
                    });
                    None
                }
            },
            (prompt, _) => {
                self.prompt = Some(prompt);
                None
            }
        }
    }

    /// Saves the document to its own file (or one chosen in the dialog, if it has none).
    fn save_document(&mut self, editor: &mut Editor, status: &mut Status) -> Result<(), String> {
        let path = match editor.doc.path.clone() {
            Some(p) => p,
            None => {
                let name = format!("{}.toml", file_stem(editor.doc.name()));
                let dialog = match self.dialogs.unavailable() {
                    None => self.dialogs.save_environment(None, &name),
                    Some(_) => None,
                };
                dialog.ok_or(
                    "the environment has no file yet: choose one with Save as…, or type it in the file box and Save",
                )?
            }
        };
        if self.save(editor, &path, status) {
            Ok(())
        } else {
            Err(status.error.clone().unwrap_or_else(|| "not saved".into()))
        }
    }

    /// Save at the file box's path, asking first if that is another existing file.
    fn save_file_box(&mut self, editor: &mut Editor, status: &mut Status) {
        let path = editor.file_box_path();
        if crate::disk::exists(&path)
            && !editor
                .doc
                .path
                .as_deref()
                .is_some_and(|d| same_file(d, &path))
        {
            self.prompt = Some(Prompt::Overwrite { path });
        } else {
            self.save(editor, &path, status);
        }
    }

    /// Saves the document at `path`; whether it was saved.
    fn save(&mut self, editor: &mut Editor, path: &Path, status: &mut Status) -> bool {
        let saved = editor.save_to(path, status);
        if saved {
            self.remember(path, status);
        }
        saved
    }

    /// The running world, objects where they are now, as `NAME-live-ITERATION.toml` (where
    /// the dialog says, or beside the document's file without a dialog).
    fn save_live(&mut self, editor: &Editor, run: &RunControl, status: &mut Status) {
        let Some(sim) = &run.sim else {
            status.fail("no run: Save live world saves the world of a run".into());
            return;
        };
        let env = match live_environment(&editor.doc, sim) {
            Ok(env) => env,
            Err(e) => {
                status.fail(format!("live world not saved: {e}"));
                return;
            }
        };
        let name = format!("{}-live-{}.toml", file_stem(env.name()), sim.iteration());
        let dir = document_dir(&editor.doc);
        let path = if self.dialogs.unavailable().is_none() {
            match self.dialogs.save_environment(dir.as_deref(), &name) {
                Some(p) => p,
                None => return,
            }
        } else {
            let path = dir.unwrap_or_default().join(&name);
            if crate::disk::exists(&path) {
                status.fail(format!("live world not saved: {} exists", path.display()));
                return;
            }
            path
        };
        match editor.doc.write(&env, &path) {
            Ok(_) => {
                status.done(format!(
                    "saved the live world of iteration {} to {}",
                    sim.iteration(),
                    path.display()
                ));
                self.remember(&path, status);
            }
            Err(e) => status.fail(format!("live world not saved: {e}")),
        }
    }

    fn remember(&mut self, path: &Path, status: &mut Status) {
        if let Err(e) = self.recent.add(path) {
            status.fail(e);
        }
    }
}

/// The iterations of `sim` if it holds controllers that have learnt (a local CONAR that ran).
pub fn trained_run(sim: Option<&Sim>) -> Option<u64> {
    let sim = sim.filter(|s| s.iteration() > 0)?;
    let local = (0..sim.robots.len()).any(|i| sim.brain(i).and_then(Brain::conar).is_some());
    local.then(|| sim.iteration())
}

/// The environment of the run with its objects where they are now (moved by hand or by their
/// motion; captured targets stay, as designed). The start poses are the document's.
pub fn live_environment(doc: &Doc, sim: &Sim) -> Result<Environment, String> {
    let mut env = doc.build()?;
    let now = sim.world().objects();
    for (def, live) in env.objects_mut().iter_mut().zip(now) {
        let from = def.shape.to_shape().centre();
        let to = live.shape().centre();
        def.shape = doc::moved(&def.shape, Vec2::new(to.x - from.x, to.y - from.y), 0.0);
    }
    env.check().map_err(|e| e.to_string())?;
    Ok(env)
}

/// The folder of the document's file.
fn document_dir(doc: &Doc) -> Option<PathBuf> {
    doc.path
        .as_deref()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
}

/// A name fit for a file: letters, digits, `-`, `_` and `.`; anything else becomes `-`.
fn file_stem(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect();
    if stem.is_empty() {
        "untitled".into()
    } else {
        stem
    }
}

/// Whether two paths name the same file.
fn same_file(a: &Path, b: &Path) -> bool {
    a == b
        || matches!(
            (std::fs::canonicalize(a), std::fs::canonicalize(b)),
            (Ok(x), Ok(y)) if x == y
        )
}
