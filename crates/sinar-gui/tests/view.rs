//! Headless tests of what the window shows and how it is steered: zoom, pan, fit and follow,
//! the run's keys, trails in long runs, the status line and its highlights, the "trapped"
//! flag, and the layout of small windows.

use egui::{Event, Key, Modifiers, PointerButton, Pos2, Rect, pos2, vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sensorimotor::{Command, Controller, SensorFrame};
use sinar_gui::camera::Camera;
use sinar_gui::doc::Doc;
use sinar_gui::paint::ViewTransform;
use sinar_gui::panels::view_menu::trail_length_label;
use sinar_gui::sim::RunState;
use sinar_gui::sim::{Brain, Sim};
use sinar_gui::status::{LINE_SECONDS, Subject};
use sinar_gui::view_state::{TRAIL_LENGTHS, TrailLength};
use sinar_gui::{Options, SinarApp};
use sinar_world::{Environment, Pose, Vec2};

mod common;
use common::{diverse, harness};

fn screen(h: &Harness<'_, SinarApp>, x: f64, y: f64) -> Pos2 {
    h.state().view.transform.to_screen(Vec2::new(x, y))
}

fn world(h: &Harness<'_, SinarApp>, p: Pos2) -> Vec2 {
    h.state().view.transform.to_world(p)
}

fn steps(h: &mut Harness<'_, SinarApp>, n: usize) {
    for _ in 0..n {
        h.step();
    }
}

/// Presses `button` at `a`, moves through a few points to `b` and releases, a frame each.
fn drag_with(h: &mut Harness<'_, SinarApp>, button: PointerButton, a: Pos2, b: Pos2) {
    let press = |pos, pressed| Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: Modifiers::NONE,
    };
    h.hover_at(a);
    h.step();
    h.event(press(a, true));
    h.step();
    for k in 1..=4 {
        h.hover_at(a + (b - a) * (k as f32 / 4.0));
        h.step();
    }
    h.event(press(b, false));
    h.step();
    h.step();
}

fn wheel(h: &mut Harness<'_, SinarApp>, at: Pos2, points: f32) {
    h.hover_at(at);
    h.step();
    h.event(Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: vec2(0.0, points),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
        modifiers: Modifiers::NONE,
    });
    // The wheel is smoothed over a few frames.
    steps(h, 12);
}

fn key(h: &mut Harness<'_, SinarApp>, key: Key) {
    h.key_press(key);
    h.step();
    h.step();
}

#[test]
fn the_wheel_zooms_around_the_cursor_and_a_drag_pans() {
    let mut h = harness(diverse());
    steps(&mut h, 2);
    let fitted = h.state().view.transform;
    let cursor = screen(&h, 150.0, 88.0);
    let under = world(&h, cursor);
    wheel(&mut h, cursor, 200.0);
    let zoomed = h.state().view.transform;
    assert!(
        zoomed.scale > 1.5 * fitted.scale,
        "{fitted:?} -> {zoomed:?}"
    );
    let now = world(&h, cursor);
    assert!(
        (now - under).length() * zoomed.scale as f64 <= 1.0,
        "the point under the cursor stays: {under:?} -> {now:?}"
    );
    // Wheel down zooms back out.
    wheel(&mut h, cursor, -100.0);
    assert!(h.state().view.transform.scale < zoomed.scale);

    // A middle drag pans: the world point pressed stays under the pointer.
    let (a, b) = (
        screen(&h, 100.0, 100.0),
        screen(&h, 100.0, 100.0) + vec2(80.0, 40.0),
    );
    let pressed = world(&h, a);
    drag_with(&mut h, PointerButton::Middle, a, b);
    let after = world(&h, b);
    assert!((after - pressed).length() < 0.5, "{pressed:?} -> {after:?}");
    // So does a left drag on the empty floor with the Select tool; the objects stay where
    // they are.
    let objects = h.state().editor.doc.objects.clone();
    let a = screen(&h, 115.0, 85.0);
    let pressed = world(&h, a);
    drag_with(&mut h, PointerButton::Primary, a, a + vec2(-60.0, 30.0));
    let after = world(&h, a + vec2(-60.0, 30.0));
    assert!((after - pressed).length() < 0.5, "{pressed:?} -> {after:?}");
    assert_eq!(h.state().editor.doc.objects, objects, "a pan moves nothing");
    assert_eq!(h.state().editor.selection, None);

    // Home fits the room again.
    key(&mut h, Key::Home);
    assert!(h.state().view.camera.is_fitted());
    assert_eq!(h.state().view.transform, fitted);
}

#[test]
fn a_left_drag_on_an_object_still_moves_it_and_keys_zoom() {
    let mut h = harness(diverse());
    steps(&mut h, 2);
    let before = h.state().view.transform;
    let (a, b) = (screen(&h, 100.0, 20.0), screen(&h, 90.0, 20.0));
    drag_with(&mut h, PointerButton::Primary, a, b);
    assert_eq!(h.state().view.transform, before, "no pan");
    let moved = &h.state().editor.doc.objects[0].shape;
    assert_eq!(moved.to_shape().centre(), Vec2::new(90.0, 20.0));
    key(&mut h, Key::Plus);
    assert!(h.state().view.camera.zoom > 1.2);
    key(&mut h, Key::Minus);
    key(&mut h, Key::Minus);
    assert!(h.state().view.camera.zoom < 1.0);
}

#[test]
fn the_view_follows_the_selected_robot() {
    let mut h = harness(diverse());
    steps(&mut h, 2);
    key(&mut h, Key::F);
    let camera: &Camera = &h.state().view.camera;
    assert!(camera.follow && camera.zoom >= 3.0);
    key(&mut h, Key::Space);
    let rect = h.state().view.world_rect;
    for _ in 0..40 {
        h.step();
        let app = h.state();
        let p = app.run.sim.as_ref().unwrap().world().robots()[0]
            .pose
            .position();
        assert!(
            rect.contains(app.view.transform.to_screen(p)),
            "robot 0 in view"
        );
    }
    assert!(h.state().run.iteration() > 100);
    key(&mut h, Key::F);
    assert!(!h.state().view.camera.follow);
}

#[test]
fn space_starts_and_pauses_and_period_steps() {
    let mut h = harness(diverse());
    steps(&mut h, 2);
    key(&mut h, Key::Space);
    assert_eq!(h.state().run.state(), Some(RunState::Running));
    steps(&mut h, 3);
    key(&mut h, Key::Space);
    assert_eq!(h.state().run.state(), Some(RunState::Paused));
    let paused = h.state().run.iteration();
    steps(&mut h, 3);
    assert_eq!(h.state().run.iteration(), paused);
    key(&mut h, Key::Period);
    assert_eq!(h.state().run.iteration(), paused + 1);
    key(&mut h, Key::Space);
    assert_eq!(h.state().run.state(), Some(RunState::Running));
    // The buttons say their keys.
    h.get_by_label("Start").hover();
    steps(&mut h, 4);
    h.get_by_label_contains("(Space)");

    // Keys typed into a text box stay there.
    let mut h = harness(diverse());
    steps(&mut h, 2);
    h.get_by_label("Stop at iteration").focus();
    h.step();
    h.get_by_label("Stop at iteration").type_text(" ");
    key(&mut h, Key::Space);
    assert_eq!(h.state().run.state(), None, "still editing");
}

#[test]
fn the_trail_length_is_picked_in_the_view_menu() {
    let mut h = harness(diverse());
    steps(&mut h, 2);
    assert_eq!(h.state().view.trails.length, TrailLength::Automatic);
    // Every choice by a click, the default last, each from the menu opened anew.
    for choice in TRAIL_LENGTHS.into_iter().rev() {
        h.get_by_label("View").click();
        steps(&mut h, 2);
        h.get_by_label(&trail_length_label(choice)).click();
        steps(&mut h, 2);
        assert_eq!(h.state().view.trails.length, choice);
    }
}

#[test]
fn trails_keep_their_length_and_clear() {
    let mut h = harness(diverse());
    steps(&mut h, 2);
    h.state_mut().view.trails.length = TrailLength::Last(5_000);
    // The run is built by the first step; the next frame hands it the length.
    h.state_mut().step();
    h.step();
    for _ in 1..20_000 {
        h.state_mut().step();
    }
    h.step();
    let app = h.state();
    let now = app.run.iteration();
    assert_eq!(now, 20_000);
    let sim = app.run.sim.as_ref().unwrap();
    for r in &sim.robots {
        let oldest = r.trail_iterations[0];
        assert!(oldest + 7_500 >= now, "trail from {oldest} at {now}");
        assert!(r.marks.iter().all(|m| m.iteration + 7_500 >= now));
        assert!(r.trail.len() > 100, "a trail is kept");
    }
    // T hides them (the floor is drawn plain), T shows them again.
    key(&mut h, Key::T);
    assert!(!h.state().view.trails.shown);
    key(&mut h, Key::T);
    assert!(h.state().view.trails.shown);
    // View ▸ Clear trails.
    h.get_by_label("View").click();
    steps(&mut h, 2);
    h.get_by_label("Clear trails").click();
    steps(&mut h, 2);
    let sim = h.state().run.sim.as_ref().unwrap();
    assert!(
        sim.robots
            .iter()
            .all(|r| r.trail.len() <= 1 && r.marks.is_empty())
    );
}

#[test]
fn a_refused_move_names_things_and_the_message_goes() {
    let mut h = harness(diverse());
    steps(&mut h, 2);
    key(&mut h, Key::Period);
    // Drag robot "east" (150, 88) into the barrier (100, 20).
    let p = h.state().run.sim.as_ref().unwrap().world().robots()[0]
        .pose
        .position();
    let (a, b) = (screen(&h, p.x, p.y), screen(&h, 100.0, 20.0));
    drag_with(&mut h, PointerButton::Primary, a, b);
    let status = &h.state().status;
    let line = status.line.clone();
    assert!(line.starts_with("robot \"east\" cannot go to ("), "{line}");
    assert!(
        line.ends_with("it would touch obstacle \"barrier\""),
        "{line}"
    );
    let digits = line.split(|c: char| !c.is_ascii_digit() && c != '.');
    assert!(
        digits.clone().all(|n| n.len() <= 6),
        "coordinates rounded: {line}"
    );
    assert_eq!(status.subjects, vec![Subject::Robot(0), Subject::Object(0)]);
    h.get_by_label_contains("robot \"east\" cannot go to");
    // A line of news goes after a while (a frame is a quarter of a second here).
    steps(&mut h, (LINE_SECONDS * 4.0) as usize + 2);
    assert!(h.state().status.line.is_empty());
    assert!(h.state().status.subjects.is_empty());
    // An error stays until dismissed.
    h.state_mut()
        .status
        .fail_about("something failed".into(), vec![Subject::Object(1)]);
    steps(&mut h, (LINE_SECONDS * 4.0) as usize + 2);
    assert!(h.state().status.error.is_some());
    h.get_by_label("Dismiss message").click();
    steps(&mut h, 2);
    assert!(h.state().status.is_empty() && h.state().status.subjects.is_empty());
}

#[test]
fn an_edited_document_says_what_is_wrong_without_file_lines() {
    let mut h = harness(diverse());
    steps(&mut h, 2);
    // Put robot "north-west" into the barrier by its side-panel fields.
    h.state_mut().editor.doc.starts[1].x = 100.0;
    h.state_mut().editor.doc.starts[1].y = 20.0;
    steps(&mut h, 2);
    h.get_by_label_contains("Not valid yet: robot \"north-west\"");
    h.get_by_label_contains("inside or against obstacle \"barrier\"");
    assert!(
        h.query_by_label_contains(".toml:").is_none(),
        "no file line"
    );
    let problem = sinar_gui::naming::document_problem(&h.state().editor.doc).unwrap();
    assert_eq!(
        problem.subjects,
        vec![Subject::Robot(1), Subject::Object(0)]
    );
}

/// A controller that never turns: its robot drives into the wall and stays pressed there.
struct Straight;

impl Controller for Straight {
    fn step(&mut self, _frame: &SensorFrame) -> Command {
        Command::default()
    }
}

#[test]
fn a_robot_that_keeps_colliding_is_flagged_trapped() {
    let text = "name = \"box\"\nsize = [20, 20]\n\n[[start]]\nname = \"boxed\"\nx = 10\ny = 10\nheading_deg = 0\n";
    let env = Environment::from_toml_str(text, "box.toml").unwrap();
    let poses: Vec<Pose> = env.start_poses().iter().map(|s| s.pose()).collect();
    let brain = Brain::External {
        label: "straight ahead".into(),
        controller: Box::new(Straight),
    };
    let sim = Sim::new(&env, &poses, vec![brain], 1).unwrap();
    let mut h = harness(Options::default());
    h.state_mut().editor.doc = Doc::new(env, None);
    h.state_mut().run.sim = Some(sim);
    steps(&mut h, 2);
    for _ in 0..600 {
        h.state_mut().step();
    }
    h.step();
    assert!(!h.state().run.sim.as_ref().unwrap().robots[0].is_trapped());
    for _ in 0..600 {
        h.state_mut().step();
    }
    steps(&mut h, 2);
    let r = &h.state().run.sim.as_ref().unwrap().robots[0];
    assert!(
        r.is_trapped(),
        "{} of 1000",
        r.recent_collisions.collisions()
    );
    // In the robot list and the top bar.
    h.get_by_label("trapped");
    h.get_by_label("1 trapped");

    // The diverse room's CONAR robots are not trapped after 3,000 iterations.
    let mut h = harness(diverse());
    steps(&mut h, 2);
    for _ in 0..3000 {
        h.state_mut().step();
    }
    steps(&mut h, 2);
    let sim = h.state().run.sim.as_ref().unwrap();
    assert!(sim.robots.iter().all(|r| !r.is_trapped()));
    assert!(h.query_by_label("trapped").is_none());
}

/// The app in a window of `size`, running diverse for 500 iterations.
fn small_window(size: [f32; 2]) -> Harness<'static, SinarApp> {
    let mut app = SinarApp::new(diverse());
    app.view.show_frame_rate = false;
    let mut h = common::builder()
        .with_size(vec2(size[0], size[1]))
        .build_ui_state(|ui, app: &mut SinarApp| app.show(ui), app);
    h.step();
    for _ in 0..500 {
        h.state_mut().step();
    }
    // A long message, which must not push the layout down.
    h.state_mut()
        .status
        .say("a message long enough to need more than a line in a small window: ".repeat(4));
    steps(&mut h, 3);
    h
}

fn rect_of(h: &Harness<'_, SinarApp>, label: &str) -> Rect {
    h.get_by_label(label).rect()
}

/// The rows the widgets labelled `labels` stand on.
fn rows(h: &Harness<'_, SinarApp>, labels: &[&str]) -> usize {
    let mut tops: Vec<f32> = labels.iter().map(|l| rect_of(h, l).center().y).collect();
    tops.sort_by(f32::total_cmp);
    tops.dedup_by(|a, b| (*a - *b).abs() < 8.0);
    tops.len()
}

fn assert_apart(h: &Harness<'_, SinarApp>, a: &str, b: &str) {
    let (ra, rb) = (rect_of(h, a), rect_of(h, b));
    assert!(!ra.intersects(rb), "{a} {ra:?} overlaps {b} {rb:?}");
}

const TOOLBAR: [&str; 8] = [
    "Undo",
    "Redo",
    "Select",
    "Rectangle",
    "Robot",
    "Target",
    "Grid size",
    "View",
];

#[test]
fn at_1024_by_768_nothing_overlaps() {
    let h = small_window([1024.0, 768.0]);
    let window = Rect::from_min_size(Pos2::ZERO, vec2(1024.0, 768.0));
    let world = rect_of(&h, "World view");
    assert!(
        world.width() >= 300.0 && world.height() >= 240.0,
        "{world:?}"
    );
    let plots = [
        "Learning evolution plot",
        "Distance readings plot",
        "Colour readings plot",
    ];
    for p in plots {
        let r = rect_of(&h, p);
        assert!(window.contains_rect(r), "{p} {r:?} inside the window");
        assert_apart(&h, p, "World view");
    }
    assert_apart(&h, plots[0], plots[1]);
    assert_apart(&h, plots[1], plots[2]);
    // The titles over the plots, below the world view.
    for title in ["Robot 0: ", "Distance readings (sensor"] {
        let r = h.get_by_label_contains(title).rect();
        assert!(
            r.min.y >= world.max.y,
            "{title} {r:?} under the world view {world:?}"
        );
    }
    for t in TOOLBAR {
        assert!(!rect_of(&h, t).intersects(world), "{t} over the world view");
    }
    // The toolbar: on two rows at most (one once the file box is a menu).
    assert!(rows(&h, &TOOLBAR) <= 2);
    assert_eq!(
        rows(&h, &["Start", "Reset", "Max speed", "Stop at iteration"]),
        1
    );
    assert_apart(&h, "Controller of robot", "World view");
    // The message line is one line high: the world view starts where it would without it.
    let mut quiet = small_window([1024.0, 768.0]);
    quiet.state_mut().status.dismiss();
    steps(&mut quiet, 2);
    assert_eq!(rect_of(&quiet, "World view"), world);
}

#[test]
fn at_900_by_600_the_bars_stay_short_and_panels_collapse() {
    let h = small_window([900.0, 600.0]);
    assert!(rows(&h, &TOOLBAR) <= 2, "the toolbar on at most two rows");
    let bar = ["Start", "Reset", "Max speed", "Stop at iteration"];
    assert!(rows(&h, &bar) <= 2);
    let world = rect_of(&h, "World view");
    assert!(
        world.width() >= 400.0 && world.height() >= 200.0,
        "{world:?}"
    );
    // The controller panel collapsed (the View menu brings it back); the plots stay.
    assert!(h.query_by_label("Controller of robot").is_none());
    assert_apart(&h, "Learning evolution plot", "World view");
    let window = Rect::from_min_size(Pos2::ZERO, vec2(900.0, 600.0));
    assert!(window.contains_rect(rect_of(&h, "Colour readings plot")));
    // Panels asked for by hand stay, whatever the size.
    let mut h = h;
    h.state_mut().view.panels.right = Some(true);
    steps(&mut h, 2);
    h.get_by_label("Controller of robot");
}

#[test]
fn the_fitted_camera_matches_the_views_fit() {
    let rect = Rect::from_min_size(pos2(250.0, 80.0), vec2(820.0, 600.0));
    let c = Camera::default();
    assert_eq!(
        c.transform(rect, [200.0, 150.0]),
        ViewTransform::fit(rect, [200.0, 150.0], sinar_gui::camera::MARGIN)
    );
}
