//! Accessibility: every input widget has an accessible name (AccessKit), in every part of the
//! app, and the key controls are found by theirs.

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use sinar_gui::SinarApp;
use sinar_gui::doc::Selection;
use sinar_gui::view_state::RightTab;

mod common;

fn harness() -> Harness<'static, SinarApp> {
    common::harness(common::diverse())
}

fn settle(h: &mut Harness<'_, SinarApp>) {
    h.step();
    h.step();
}

#[test]
fn every_input_widget_has_a_name() {
    let mut h = harness();
    settle(&mut h);
    let mut unnamed = Vec::new();
    let mut check = |h: &Harness<'_, SinarApp>, state: &str| {
        for w in h.unnamed_widgets() {
            unnamed.push(format!("{state}: {w}"));
        }
    };
    check(&h, "editor");
    h.state_mut().editor.selection = Some(Selection::Object(1));
    settle(&mut h);
    check(&h, "object selected");
    h.state_mut().editor.selection = Some(Selection::Start(0));
    settle(&mut h);
    check(&h, "robot selected");
    h.state_mut().step();
    settle(&mut h);
    check(&h, "paused run, controller panel");
    // Every section of the parameter tree, open (one header a frame: each opens others).
    for _ in 0..200 {
        {
            let root = h.root();
            let Some(closed) = root
                .children_recursive()
                .find(|n| n.accesskit_node().data().is_expanded() == Some(false))
            else {
                break;
            };
            closed.scroll_to_me();
            closed.click();
        }
        settle(&mut h);
    }
    assert!(
        h.root()
            .children_recursive()
            .all(|n| n.accesskit_node().data().is_expanded() != Some(false)),
        "every section open"
    );
    check(&h, "parameter tree open");
    h.state_mut().view.right_tab = RightTab::Neural;
    settle(&mut h);
    check(&h, "neural views");
    assert!(
        unnamed.is_empty(),
        "{} unnamed:\n{}",
        unnamed.len(),
        unnamed.join("\n")
    );
}

#[test]
fn key_controls_are_found_and_used_by_their_names() {
    let mut h = harness();
    settle(&mut h);
    for name in [
        "World view",
        "Environment file",
        "Grid size",
        "Room width",
        "Room height",
        "Script file",
        "Remote listen address",
        "Controller of robot",
        "Controller variant",
        "Controller seed",
        "Controller state file",
        "Iterations per second",
    ] {
        h.get_by_label(name);
    }
    assert_eq!(
        h.get_by_label("World view").accesskit_node().role(),
        egui::Role::Canvas
    );
    assert_eq!(
        h.get_by_label("Controller seed").accesskit_node().role(),
        egui::Role::SpinButton
    );
    assert_eq!(
        h.get_by_label("Controller seed").value().as_deref(),
        Some("1000")
    );

    // Typed by name: the iteration to stop at.
    let stop = h.get_by_label("Stop at iteration");
    stop.focus();
    stop.type_text("25");
    settle(&mut h);
    assert_eq!(h.state().run.limit_text, "25");
    // Set by name, the AccessKit way (a screen reader's "set value").
    h.get_by_label("Room width").set_value_accesskit(180.0);
    settle(&mut h);
    assert_eq!(h.state().editor.doc.size[0], 180.0);
    h.state_mut().editor.doc.undo();

    // Running: the plots, the networks and a parameter of the tree by its path.
    h.get_by_label("Step").click();
    settle(&mut h);
    for name in [
        "Learning evolution plot",
        "Distance readings plot",
        "Colour readings plot",
    ] {
        assert_eq!(
            h.get_by_label(name).accesskit_node().role(),
            egui::Role::Figure
        );
    }
    h.get_by_label("monotony").click();
    settle(&mut h);
    h.get_by_label("monotony.lambda_initial");
    h.get_by_label("Neural views").click();
    settle(&mut h);
    for name in [
        "PI grid: 22 columns of 12 neurons",
        "AR neurons",
        "RR neurons",
        "Actuator neurons",
    ] {
        assert_eq!(
            h.get_by_label(name).accesskit_node().role(),
            egui::Role::Image
        );
    }
    assert_eq!(
        h.get_by_label("PI winner outputs over time")
            .accesskit_node()
            .role(),
        egui::Role::Figure
    );
}
