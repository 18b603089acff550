//! Headless tests of files and lost work: the prompts before Open, Reset and closing the window
//! drop edits or a trained run, a failed Open that leaves Save alone, Save over another file,
//! saves that keep the file's comments, a file with a robot inside an object opened to be
//! fixed, the live world saved, the recent files; and the controller panel's settings, which
//! belong to their environment, and its refusal of values outside their bounds.

use egui::{ViewportCommand, ViewportEvent, ViewportId};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sinar_gui::dialogs::FileDialogs;
use sinar_gui::doc::Selection;
use sinar_gui::files::{Guarded, Prompt};
use sinar_gui::{Options, SinarApp};
use sinar_world::{Environment, ShapeDef};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

mod common;
use common::{harness, repo};

fn click(h: &mut Harness<'_, SinarApp>, label: &str) {
    h.get_by_label(label).click();
    h.step();
    h.step();
}

/// A fresh folder for one test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinar-gui-files-{test}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A copy of the repository's environment `name` in `dir`.
fn copy_env(dir: &Path, name: &str) -> PathBuf {
    let to = dir.join(name);
    std::fs::copy(repo().join("environments").join(name), &to).unwrap();
    to
}

fn opening(path: &Path) -> Options {
    Options {
        environment: Some(path.to_path_buf()),
        environments_dir: repo().join("environments"),
        ..Options::default()
    }
}

/// An edit the document remembers as unsaved (object 0 deleted).
fn edit(h: &mut Harness<'_, SinarApp>) {
    h.state_mut().editor.doc.delete(Selection::Object(0));
    h.step();
    assert!(h.state().editor.doc.is_modified());
}

/// Types `path` into the file box and clicks Open.
fn open_by_box(h: &mut Harness<'_, SinarApp>, path: &Path) {
    h.state_mut().editor.file_path = path.display().to_string();
    click(h, "Open");
}

fn run_a_while(h: &mut Harness<'_, SinarApp>) {
    click(h, "Start");
    for _ in 0..4 {
        h.step();
    }
    assert!(h.state().run.iteration() > 0);
}

fn prompt_action(h: &Harness<'_, SinarApp>) -> Option<Guarded> {
    match &h.state().files.prompt {
        Some(Prompt::Discard { action, .. }) => Some(action.clone()),
        _ => None,
    }
}

fn commands(h: &Harness<'_, SinarApp>) -> Vec<ViewportCommand> {
    h.output().viewport_output[&ViewportId::ROOT]
        .commands
        .clone()
}

/// The window's close button, as the backend reports it; the commands of that frame.
fn request_close(h: &mut Harness<'_, SinarApp>) -> Vec<ViewportCommand> {
    let root = h.input_mut().viewports.entry(ViewportId::ROOT).or_default();
    root.events.push(ViewportEvent::Close);
    h.step();
    let answer = commands(h);
    h.step();
    answer
}

fn open_file_menu(h: &mut Harness<'_, SinarApp>) {
    h.get_by_label("File").click();
    h.step();
    h.step();
}

#[test]
fn open_asks_before_dropping_unsaved_edits() {
    let dir = temp_dir("open-edits");
    let diverse = copy_env(&dir, "diverse.toml");
    let simple = copy_env(&dir, "simple.toml");
    let mut h = harness(opening(&diverse));
    h.step();
    let objects = h.state().editor.doc.objects.len();
    edit(&mut h);
    open_by_box(&mut h, &simple);
    assert_eq!(prompt_action(&h), Some(Guarded::Open(simple.clone())));
    h.get_by_label_contains("has edits that are not saved");
    click(&mut h, "Cancel");
    assert!(h.state().files.prompt.is_none());
    assert_eq!(
        h.state().editor.doc.objects.len(),
        objects - 1,
        "edits kept"
    );
    assert_eq!(
        h.state().editor.doc.path.as_deref(),
        Some(diverse.as_path())
    );

    open_by_box(&mut h, &simple);
    click(&mut h, "Discard");
    assert_eq!(h.state().editor.doc.name(), "simple");
    assert_eq!(h.state().status.error, None);

    // Save first: the edits go to the document's own file, then the other one opens.
    let before = std::fs::read_to_string(&simple).unwrap();
    edit(&mut h);
    open_by_box(&mut h, &diverse);
    click(&mut h, "Save first");
    assert_eq!(h.state().editor.doc.name(), "diverse");
    assert!(!h.state().editor.doc.is_modified());
    let saved = Environment::load(&simple).unwrap();
    assert_eq!(
        saved.objects().len(),
        1,
        "simple saved without its first target"
    );
    assert_ne!(std::fs::read_to_string(&simple).unwrap(), before);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn open_and_reset_ask_before_dropping_a_trained_run() {
    let dir = temp_dir("trained");
    let simple = copy_env(&dir, "simple.toml");
    let mut h = harness(common::diverse());
    h.step();
    run_a_while(&mut h);
    // Reset: Cancel keeps the run, Discard drops it.
    click(&mut h, "Reset");
    assert_eq!(prompt_action(&h), Some(Guarded::Reset));
    h.get_by_label_contains("controllers that have learnt");
    click(&mut h, "Cancel");
    assert!(h.state().run.sim.is_some(), "the run goes on");
    click(&mut h, "Reset");
    click(&mut h, "Discard");
    assert!(h.state().run.sim.is_none());
    // Open, with no edits to lose but the run.
    run_a_while(&mut h);
    open_by_box(&mut h, &simple);
    assert!(matches!(
        &h.state().files.prompt,
        Some(Prompt::Discard { trained: Some(n), unsaved: false, .. }) if *n > 0
    ));
    click(&mut h, "Discard");
    assert!(h.state().run.sim.is_none());
    assert_eq!(h.state().editor.doc.name(), "simple");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn closing_the_window_asks_before_losing_work() {
    // Nothing to lose: the window closes.
    let mut h = harness(common::diverse());
    h.step();
    assert!(!request_close(&mut h).contains(&ViewportCommand::CancelClose));
    assert!(h.state().files.prompt.is_none());

    // Unsaved edits: the close is cancelled and the prompt asks.
    let mut h = harness(common::diverse());
    h.step();
    edit(&mut h);
    assert!(request_close(&mut h).contains(&ViewportCommand::CancelClose));
    assert_eq!(prompt_action(&h), Some(Guarded::Close));
    click(&mut h, "Cancel");
    assert!(!commands(&h).contains(&ViewportCommand::Close));
    // A trained run, too; Discard closes.
    run_a_while(&mut h);
    assert!(request_close(&mut h).contains(&ViewportCommand::CancelClose));
    assert!(matches!(
        &h.state().files.prompt,
        Some(Prompt::Discard {
            action: Guarded::Close,
            unsaved: true,
            trained: Some(_),
            ..
        })
    ));
    h.get_by_label("Discard").click();
    h.step();
    h.step();
    assert!(
        commands(&h).contains(&ViewportCommand::Close),
        "{:?}",
        commands(&h)
    );
    assert!(!request_close(&mut h).contains(&ViewportCommand::CancelClose));
}

#[test]
fn a_failed_open_keeps_the_file_and_save_does_not_overwrite_the_broken_one() {
    let dir = temp_dir("failed-open");
    let diverse = copy_env(&dir, "diverse.toml");
    let broken = dir.join("broken.toml");
    let broken_text = "name = \"broken\"\nsize = [150, 100\n";
    std::fs::write(&broken, broken_text).unwrap();
    let mut h = harness(opening(&diverse));
    h.step();
    open_by_box(&mut h, &broken);
    let error = h.state().status.error.clone().unwrap();
    assert!(error.contains("broken.toml"), "{error}");
    assert_eq!(h.state().editor.file_path, diverse.display().to_string());
    assert_eq!(
        h.state().editor.doc.path.as_deref(),
        Some(diverse.as_path())
    );
    edit(&mut h);
    click(&mut h, "Save");
    assert_eq!(h.state().status.error, None);
    assert_eq!(std::fs::read_to_string(&broken).unwrap(), broken_text);
    let saved = Environment::load(&diverse).unwrap();
    assert_eq!(saved.objects(), h.state().editor.doc.objects.as_slice());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn save_asks_before_overwriting_another_file() {
    let dir = temp_dir("overwrite");
    let diverse = copy_env(&dir, "diverse.toml");
    let other = copy_env(&dir, "simple.toml");
    let other_text = std::fs::read_to_string(&other).unwrap();
    let mut h = harness(opening(&diverse));
    h.step();
    h.state_mut().editor.file_path = other.display().to_string();
    click(&mut h, "Save");
    assert_eq!(
        h.state().files.prompt,
        Some(Prompt::Overwrite {
            path: other.clone()
        })
    );
    click(&mut h, "Cancel");
    assert_eq!(std::fs::read_to_string(&other).unwrap(), other_text);
    assert_eq!(
        h.state().editor.doc.path.as_deref(),
        Some(diverse.as_path())
    );
    click(&mut h, "Save");
    click(&mut h, "Overwrite");
    let saved = Environment::load(&other).unwrap();
    assert_eq!(saved.name(), "diverse");
    assert_eq!(h.state().editor.doc.path.as_deref(), Some(other.as_path()));
    // A new file and the document's own file are saved without asking.
    h.state_mut().editor.file_path = dir.join("new.toml").display().to_string();
    click(&mut h, "Save");
    click(&mut h, "Save");
    assert!(h.state().files.prompt.is_none());
    assert!(dir.join("new.toml").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn save_keeps_the_files_comments_and_round_trips() {
    let dir = temp_dir("comments");
    let simple = copy_env(&dir, "simple.toml");
    let original = std::fs::read_to_string(&simple).unwrap();
    let mut h = harness(opening(&simple));
    h.step();
    // Move the right target 10 units down (as a drag does).
    {
        let doc = &mut h.state_mut().editor.doc;
        doc.checkpoint();
        doc.objects[1].shape.translate([0.0, -10.0]);
    }
    click(&mut h, "Save");
    assert_eq!(h.state().status.error, None);
    let text = std::fs::read_to_string(&simple).unwrap();
    let comment = original.lines().next().unwrap();
    assert!(comment.starts_with('#'));
    assert!(text.starts_with(comment), "{text}");
    assert!(text.contains("centre = [138, 40]"), "{text}");
    // Only the moved value changed; no defaults were written.
    let changed: Vec<(&str, &str)> = original
        .lines()
        .zip(text.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(changed, [("centre = [138, 50]", "centre = [138, 40]")]);
    assert_eq!(original.lines().count(), text.lines().count());
    let saved = Environment::load(&simple).unwrap();
    let built = h.state().editor.doc.build().unwrap();
    assert_eq!(saved.to_toml_string(), built.to_toml_string());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_robot_inside_an_object_opens_in_the_editor_with_the_problem_selected() {
    let dir = temp_dir("inside");
    let path = dir.join("inside.toml");
    std::fs::write(
        &path,
        "name = \"inside\"\nsize = [100, 80]\n\n[[start]]\nname = \"free\"\nx = 10\ny = 10\n\n\
         [[start]]\nname = \"stuck\"\nx = 50\ny = 40\n\n[[object]]\nshape = \"disc\"\n\
         centre = [50, 40]\nradius = 8\n",
    )
    .unwrap();
    let mut h = harness(opening(&path));
    h.step();
    h.step();
    let app = h.state();
    assert_eq!(app.editor.doc.starts.len(), 2);
    assert_eq!(app.editor.doc.path.as_deref(), Some(path.as_path()));
    assert_eq!(app.editor.selection, Some(Selection::Start(1)));
    assert_eq!(app.view.selected_robot, 1);
    let error = app.status.error.clone().unwrap();
    assert!(
        error.contains("inside.toml:11:5: field `start[1]`") && error.contains("object[0]"),
        "{error}"
    );
    h.get_by_label_contains("Not valid yet");
    // Start is refused until it is fixed; moved out, it runs.
    click(&mut h, "Start");
    assert!(h.state().run.sim.is_none());
    h.state_mut().editor.doc.starts[1].x = 80.0;
    click(&mut h, "Start");
    assert!(h.state().run.sim.is_some(), "{:?}", h.state().status.error);
    std::fs::remove_dir_all(&dir).ok();
}

/// A file dialog that answers with the paths it is given and notes the names it suggested.
#[derive(Clone, Default)]
struct StandIn {
    answer: Option<PathBuf>,
    suggested: Arc<Mutex<Vec<String>>>,
}

impl FileDialogs for StandIn {
    fn open_environment(&mut self, _dir: Option<&Path>) -> Option<PathBuf> {
        self.answer.clone()
    }

    fn save_environment(&mut self, _dir: Option<&Path>, name: &str) -> Option<PathBuf> {
        self.suggested.lock().unwrap().push(name.to_string());
        self.answer.clone()
    }
}

#[test]
fn the_live_world_is_saved_with_objects_where_they_are() {
    let dir = temp_dir("live");
    let diverse = copy_env(&dir, "diverse.toml");
    let mut h = harness(opening(&diverse));
    h.step();
    // One iteration, not a timed stretch of full speed, so that the robots are where the move
    // below leaves room for them whatever the machine's load.
    click(&mut h, "Step");
    assert_eq!(h.state().run.iteration(), 1);
    h.state_mut()
        .run
        .sim
        .as_mut()
        .unwrap()
        .world_mut()
        .move_object(0, -10.0, 0.0)
        .unwrap();
    let live_path = dir.join("live.toml");
    let dialog = StandIn {
        answer: Some(live_path.clone()),
        ..StandIn::default()
    };
    h.state_mut().files.dialogs = Box::new(dialog.clone());
    open_file_menu(&mut h);
    click(&mut h, "Save live world…");
    assert_eq!(h.state().status.error, None);
    let iteration = h.state().run.iteration();
    assert_eq!(
        *dialog.suggested.lock().unwrap(),
        [format!("diverse-live-{iteration}.toml")]
    );
    let live = Environment::load(&live_path).unwrap();
    let original = Environment::load(&diverse).unwrap();
    let centre = |e: &Environment| e.objects()[0].shape.to_shape().centre();
    assert!((centre(&live).x - (centre(&original).x - 10.0)).abs() < 1e-9);
    assert_eq!(live.objects()[1..], original.objects()[1..]);
    assert!(
        !h.state().editor.doc.is_modified(),
        "the document is left as it was"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dialogs_and_recent_files_open_and_save() {
    let dir = temp_dir("recent");
    let diverse = copy_env(&dir, "diverse.toml");
    let simple = copy_env(&dir, "simple.toml");
    let store = dir.join("config").join("recent-files.txt");
    let mut h = harness(Options {
        recent_files: Some(store.clone()),
        ..opening(&diverse)
    });
    h.step();
    // Open… through the dialog.
    h.state_mut().files.dialogs = Box::new(StandIn {
        answer: Some(simple.clone()),
        ..StandIn::default()
    });
    open_file_menu(&mut h);
    click(&mut h, "Open…");
    assert_eq!(h.state().editor.doc.name(), "simple");
    // Save as… through the dialog.
    let copy = dir.join("copy.toml");
    h.state_mut().files.dialogs = Box::new(StandIn {
        answer: Some(copy.clone()),
        ..StandIn::default()
    });
    open_file_menu(&mut h);
    click(&mut h, "Save as…");
    assert_eq!(Environment::load(&copy).unwrap().name(), "simple");
    assert_eq!(h.state().editor.file_path, copy.display().to_string());
    let kept = std::fs::read_to_string(&store).unwrap();
    let kept: Vec<&str> = kept.lines().collect();
    let names = [&copy, &simple, &diverse].map(|p| p.display().to_string());
    assert_eq!(
        kept, names,
        "newest first, the file opened at the start last"
    );
    // A recent file opens from the menu.
    open_file_menu(&mut h);
    click(&mut h, "simple.toml");
    assert_eq!(h.state().editor.doc.path.as_deref(), Some(simple.as_path()));
    // Without a dialog, the file box is the way.
    h.state_mut().files.dialogs = Box::new(sinar_gui::dialogs::NoDialogs);
    open_file_menu(&mut h);
    click(&mut h, "Open…");
    assert_eq!(
        h.state().status.error.as_deref(),
        Some(sinar_gui::files::NO_DIALOG)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn controller_settings_do_not_follow_into_another_environment() {
    let dir = temp_dir("settings");
    let simple = copy_env(&dir, "simple.toml");
    let mut h = harness(common::diverse());
    h.step();
    h.get_by_label("At the next Start: defaults of variant full.");
    click(&mut h, "RR");
    h.state_mut().run.configs[0].draft["monotony"]["lambda_initial"] = serde_json::json!(3000.0);
    h.step();
    h.get_by_label_contains("Edited draft, not applied");
    click(&mut h, "Apply");
    h.get_by_label("At the next Start: edited parameters (from variant full).");
    assert!(!h.state().run.configs[0].switches.repulsion);
    open_by_box(&mut h, &simple);
    assert_eq!(h.state().editor.doc.name(), "simple");
    let config = &h.state().run.configs[0];
    assert!(config.switches.repulsion, "switches back to their defaults");
    assert_eq!(config.params.monotony.lambda_initial, 2300.0);
    assert!(config.message.is_none());
    h.get_by_label("At the next Start: defaults of variant full.");
    assert!(h.query_by_label_contains("Edited draft").is_none());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn parameters_outside_their_bounds_are_refused_with_the_bound() {
    let mut h = harness(common::diverse());
    h.step();
    h.state_mut().run.configs[0].draft["monotony"]["lambda_initial"] = serde_json::json!(99999.0);
    h.step();
    h.step();
    h.get_by_label("must lie in [2300, 8000] (monotony.lambda_bounds)");
    click(&mut h, "Apply");
    let config = &h.state().run.configs[0];
    let message = config.message.clone().unwrap().unwrap_err();
    assert!(
        message.contains("monotony.lambda_initial = 99999 lies outside [2300, 8000]"),
        "{message}"
    );
    assert_eq!(
        config.params.monotony.lambda_initial, 2300.0,
        "nothing changed"
    );
    // Within the bounds it applies, during a run too.
    click(&mut h, "Start");
    h.state_mut().run.configs[0].draft["monotony"]["lambda_initial"] = serde_json::json!(99999.0);
    click(&mut h, "Apply");
    let live = |h: &Harness<'_, SinarApp>| {
        let sim = h.state().run.sim.as_ref().unwrap();
        sim.brain(0)
            .unwrap()
            .conar()
            .unwrap()
            .params()
            .monotony
            .lambda_initial
    };
    assert_eq!(live(&h), 2300.0);
    h.state_mut().run.configs[0].draft["monotony"]["lambda_initial"] = serde_json::json!(8000.0);
    click(&mut h, "Apply");
    assert_eq!(live(&h), 8000.0);
    assert!(h.query_by_label_contains("must lie in").is_none());
}

#[test]
fn shapes_keep_their_place_in_the_file_when_one_is_deleted() {
    let dir = temp_dir("delete");
    let diverse = copy_env(&dir, "diverse.toml");
    let original = std::fs::read_to_string(&diverse).unwrap();
    let mut h = harness(opening(&diverse));
    h.step();
    edit(&mut h);
    click(&mut h, "Save");
    let text = std::fs::read_to_string(&diverse).unwrap();
    assert!(text.len() < original.len());
    let saved = Environment::load(&diverse).unwrap();
    assert_eq!(saved.objects(), h.state().editor.doc.objects.as_slice());
    // Every line left is one of the original's: nothing rewritten, one table gone.
    for line in text.lines() {
        assert!(original.lines().any(|l| l == line), "{line}");
    }
    assert!(matches!(
        saved.objects()[0].shape,
        ShapeDef::Rectangle { .. }
            | ShapeDef::Polygon { .. }
            | ShapeDef::Disc { .. }
            | ShapeDef::Regular { .. }
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn loading_a_script_asks_before_dropping_a_trained_run() {
    let mut h = harness(common::diverse());
    h.step();
    run_a_while(&mut h);
    let script = repo().join("experiments/table-4.1.toml");
    h.state_mut().run.script_path = script.display().to_string();
    click(&mut h, "Load script");
    assert_eq!(prompt_action(&h), Some(Guarded::LoadScript(script)));
    h.get_by_label_contains("controllers that have learnt");
    click(&mut h, "Cancel");
    assert!(h.state().run.sim.is_some(), "the run goes on");
    assert!(h.state().run.script.is_none());
    click(&mut h, "Load script");
    click(&mut h, "Discard");
    assert!(h.state().run.sim.is_none());
    assert!(h.state().run.script.is_some(), "the script is loaded");
}

#[test]
fn keys_reach_only_the_prompt_while_it_asks() {
    let mut h = harness(common::diverse());
    h.step();
    edit(&mut h);
    let objects = h.state().editor.doc.objects.len();
    h.state_mut().editor.selection = Some(Selection::Object(0));
    h.state_mut().editor.file_path = repo()
        .join("environments/simple.toml")
        .display()
        .to_string();
    click(&mut h, "Open");
    assert!(h.state().files.prompt.is_some());
    for key in [egui::Key::Delete, egui::Key::Space] {
        h.key_press(key);
        h.step();
    }
    assert_eq!(
        h.state().editor.doc.objects.len(),
        objects,
        "Delete reached the editor"
    );
    assert!(h.state().run.sim.is_none(), "Space started a run");
    h.key_press(egui::Key::Escape);
    h.step();
    assert!(
        h.state().files.prompt.is_none(),
        "Escape cancels the prompt"
    );
    assert_eq!(h.state().editor.doc.name(), "diverse");
}

#[test]
fn opening_a_missing_file_says_so_without_asking() {
    let mut h = harness(common::diverse());
    h.step();
    edit(&mut h);
    open_by_box(&mut h, &repo().join("environments/no-such-room.toml"));
    assert!(h.state().files.prompt.is_none());
    h.get_by_label_contains("no-such-room.toml: no such file");
    assert!(
        h.state().editor.doc.is_modified(),
        "the edits are still there"
    );
    assert_eq!(h.state().editor.doc.name(), "diverse");
}

#[test]
fn undoing_every_edit_leaves_nothing_to_save() {
    let dir = temp_dir("undo-all");
    let diverse = copy_env(&dir, "diverse.toml");
    let simple = copy_env(&dir, "simple.toml");
    let mut h = harness(opening(&diverse));
    h.step();
    h.get_by_label("Room width").set_value_accesskit(180.0);
    h.step();
    h.step();
    h.get_by_label("diverse (modified)");
    click(&mut h, "Undo");
    assert!(h.query_by_label("diverse (modified)").is_none());
    h.get_by_label("diverse");
    open_by_box(&mut h, &simple);
    assert_eq!(
        h.state().files.prompt,
        None,
        "nothing to lose, nothing asked"
    );
    assert_eq!(h.state().editor.doc.name(), "simple");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_cancelled_open_leaves_the_file_box_on_the_documents_file() {
    let dir = temp_dir("cancelled-open");
    let diverse = copy_env(&dir, "diverse.toml");
    let simple = copy_env(&dir, "simple.toml");
    let mut h = harness(opening(&diverse));
    h.step();
    edit(&mut h);
    open_by_box(&mut h, &simple);
    click(&mut h, "Cancel");
    assert_eq!(h.state().editor.file_path, diverse.display().to_string());
    // So Save goes to the document's own file, without asking.
    click(&mut h, "Save");
    assert_eq!(h.state().files.prompt, None);
    assert!(!h.state().editor.doc.is_modified());
    assert_eq!(Environment::load(&simple).unwrap().name(), "simple");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn closing_names_a_parameter_draft_not_applied() {
    let mut h = harness(common::diverse());
    h.step();
    h.state_mut().run.configs[0].draft["monotony"]["lambda_growth"] = 0.45.into();
    h.step();
    assert!(request_close(&mut h).contains(&ViewportCommand::CancelClose));
    assert!(matches!(
        &h.state().files.prompt,
        Some(Prompt::Discard { action: Guarded::Close, drafts, .. }) if drafts == &[0]
    ));
    h.get_by_label_contains("The parameter draft of robot 0 is not applied");
    click(&mut h, "Cancel");
    // Applied, it is no longer at stake.
    click(&mut h, "Apply");
    assert!(request_close(&mut h).contains(&ViewportCommand::Close));
}

#[test]
fn the_prompt_counts_one_iteration_as_one() {
    let mut h = harness(common::diverse());
    h.step();
    click(&mut h, "Step");
    click(&mut h, "Reset");
    h.get_by_label_contains("The run will be dropped: 1 iteration, with controllers");
}

#[test]
fn ctrl_s_saves_and_ctrl_o_opens_or_says_to_use_the_file_box() {
    let dir = temp_dir("keys");
    let diverse = copy_env(&dir, "diverse.toml");
    let simple = copy_env(&dir, "simple.toml");
    let mut h = harness(opening(&diverse));
    h.step();
    edit(&mut h);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.step();
    h.step();
    assert!(!h.state().editor.doc.is_modified(), "saved");
    assert_eq!(
        Environment::load(&diverse).unwrap().objects().len(),
        h.state().editor.doc.objects.len()
    );
    // Ctrl+O without a dialog: the message, and the file box takes the keyboard.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.step();
    h.step();
    assert_eq!(
        h.state().status.error.as_deref(),
        Some(sinar_gui::files::NO_DIALOG)
    );
    assert!(h.get_by_label("Environment file").is_focused());
    // With one, Ctrl+O opens what it answers.
    h.state_mut().files.dialogs = Box::new(StandIn {
        answer: Some(simple.clone()),
        ..StandIn::default()
    });
    h.get_by_label("World view").click();
    h.step();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.step();
    h.step();
    assert_eq!(h.state().editor.doc.name(), "simple");
    std::fs::remove_dir_all(&dir).ok();
}

/// A desktop whose dialogs cannot open: the app says why and points to the file box.
struct Missing;

impl FileDialogs for Missing {
    fn open_environment(&mut self, _dir: Option<&Path>) -> Option<PathBuf> {
        panic!("no dialog is asked for where none can open")
    }

    fn save_environment(&mut self, _dir: Option<&Path>, _name: &str) -> Option<PathBuf> {
        panic!("no dialog is asked for where none can open")
    }

    fn unavailable(&self) -> Option<&str> {
        Some("no file dialog on this desktop (no D-Bus session bus, and no zenity)")
    }
}

#[test]
fn a_desktop_without_dialogs_is_told_to_use_the_file_box() {
    let mut h = harness(common::diverse());
    h.step();
    h.state_mut().files.dialogs = Box::new(Missing);
    for item in ["Open…", "Save as…"] {
        open_file_menu(&mut h);
        click(&mut h, item);
        let error = h.state().status.error.clone().unwrap_or_default();
        assert_eq!(
            error,
            "no file dialog on this desktop (no D-Bus session bus, and no zenity): type the path in the file box, then Open or Save"
        );
        assert!(h.get_by_label("Environment file").is_focused());
        h.state_mut().status.dismiss();
    }
}
