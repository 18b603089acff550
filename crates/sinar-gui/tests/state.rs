//! What the app says about its state is true: a refusal goes with the draft it refused, a
//! message does not move the world view, the view fits a room of another size, and a redraw
//! rate is shown only while the run runs.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sinar_gui::SinarApp;

mod common;

fn settle(h: &mut Harness<'_, SinarApp>) {
    h.step();
    h.step();
}

fn click(h: &mut Harness<'_, SinarApp>, label: &str) {
    h.get_by_label(label).click();
    settle(h);
}

/// Robot 0's draft with λ(0) far outside its bounds, applied: refused.
fn refuse_a_draft(h: &mut Harness<'_, SinarApp>) {
    h.state_mut().run.configs[0].draft["monotony"]["lambda_initial"] = 1e9.into();
    settle(h);
    click(h, "Apply");
    let message = h.state().run.configs[0].message.clone();
    assert!(
        matches!(&message, Some(Err(e)) if e.starts_with("refused")),
        "{message:?}"
    );
}

#[test]
fn a_refusal_goes_with_revert_and_with_a_new_run() {
    let mut h = common::harness(common::diverse());
    settle(&mut h);
    click(&mut h, "Step");
    refuse_a_draft(&mut h);
    click(&mut h, "Revert");
    assert_eq!(h.state().run.configs[0].message, None);
    refuse_a_draft(&mut h);
    click(&mut h, "Reset");
    click(&mut h, "Discard");
    click(&mut h, "Step");
    assert_eq!(h.state().run.configs[0].message, None, "a new run");
}

#[test]
fn a_red_message_does_not_move_the_world_view() {
    let mut h = common::harness(common::diverse());
    settle(&mut h);
    click(&mut h, "Step");
    let before = h.state().view.world_rect;
    refuse_a_draft(&mut h);
    settle(&mut h);
    assert_eq!(h.state().view.world_rect, before);
    // Nor does the bound marked in the tree, with its section open.
    click(&mut h, "monotony");
    settle(&mut h);
    assert_eq!(h.state().view.world_rect, before);
}

#[test]
fn a_room_of_another_size_is_fitted() {
    let mut h = common::harness(common::diverse());
    settle(&mut h);
    h.state_mut().view.camera.zoom = 3.0;
    settle(&mut h);
    h.get_by_label("Room width").set_value_accesskit(400.0);
    settle(&mut h);
    assert_eq!(h.state().editor.doc.size[0], 400.0);
    assert!(h.state().view.camera.is_fitted());
}

#[test]
fn the_redraw_rate_shows_only_while_running() {
    let mut h = common::harness(common::diverse());
    settle(&mut h);
    h.get_by_label("[editing]");
    click(&mut h, "Step");
    h.get_by_label("[paused]");
    click(&mut h, "Start");
    h.get_by_label_contains("[running] ");
    h.get_by_label_contains(" fps, ");
}
