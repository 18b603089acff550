//! Typing goes where the user types: a value typed into a field stays in that field whole,
//! even when the first key changes what the panel shows above it, and none of the app's keys
//! (Space, period, T, F...) acts while a text field has the keyboard.

use egui::{Event, Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use serde_json::Value;
use sinar_gui::SinarApp;

mod common;

fn settle(h: &mut Harness<'_, SinarApp>) {
    h.step();
    h.step();
}

/// The key that types `c` (digits, the point and the minus sign).
fn key_of(c: char) -> Key {
    match c {
        '.' => Key::Period,
        '-' => Key::Minus,
        d => Key::from_name(&d.to_string()).expect("a digit"),
    }
}

/// Types `text` as a keyboard does, one key a frame: each key is pressed, its text sent and
/// released, so that a shortcut would see the key if the field lost the keyboard.
fn type_keys(h: &mut Harness<'_, SinarApp>, text: &str) {
    for c in text.chars() {
        let key = key_of(c);
        let event = |pressed| Event::Key {
            key,
            physical_key: Some(key),
            pressed,
            repeat: false,
            modifiers: Modifiers::NONE,
        };
        h.event(event(true));
        h.event(Event::Text(c.to_string()));
        h.event(event(false));
        settle(h);
    }
}

/// The path (`monotony.lambda_growth`) and value of the first number of each section of the
/// parameter tree, with the headers to open on the way (`["monotony"]`).
fn first_number_of_each_section(draft: &Value) -> Vec<(Vec<String>, String, Value)> {
    fn first(v: &Value, path: &str, headers: Vec<String>) -> Option<(Vec<String>, String, Value)> {
        let Value::Object(map) = v else {
            return None;
        };
        for (k, child) in map {
            let child_path = format!("{path}.{k}");
            match child {
                Value::Number(_) => return Some((headers, child_path, child.clone())),
                Value::Object(_) => {
                    let mut deeper = headers.clone();
                    deeper.push(k.clone());
                    if let Some(found) = first(child, &child_path, deeper) {
                        return Some(found);
                    }
                }
                _ => {}
            }
        }
        None
    }
    let Value::Object(map) = draft else {
        panic!("the draft is a tree");
    };
    map.iter()
        .filter(|(_, v)| v.is_object())
        .filter_map(|(k, v)| first(v, k, vec![k.clone()]))
        .collect()
}

/// A value to type into a field holding `now`: another one of the same kind.
fn another_value(now: &Value) -> String {
    match now.as_u64() {
        Some(n) => (n + 3).to_string(),
        None if now.as_f64() == Some(0.45) => "0.55".into(),
        None => "0.45".into(),
    }
}

fn open_header(h: &mut Harness<'_, SinarApp>, name: &str) {
    {
        let header = h
            .query_all_by_label(name)
            .find(|n| n.accesskit_node().data().is_expanded() == Some(false))
            .unwrap_or_else(|| panic!("a closed section {name}"));
        header.scroll_to_me();
    }
    settle(h);
    h.query_all_by_label(name)
        .find(|n| n.accesskit_node().data().is_expanded() == Some(false))
        .unwrap_or_else(|| panic!("a closed section {name}"))
        .click();
    settle(h);
}

fn click_field(h: &mut Harness<'_, SinarApp>, name: &str) {
    h.get_by_label(name).scroll_to_me();
    // Scrolling is animated: the field is where it stays after a few frames.
    for _ in 0..10 {
        h.step();
    }
    h.get_by_label(name).click();
    settle(h);
    let field = h.get_by_label(name);
    assert!(
        field.is_focused(),
        "{name} has the keyboard, at {:?}",
        field.rect()
    );
}

/// The value at `path` (`monotony.lambda_growth`) of the selected robot's draft.
fn draft_value(app: &SinarApp, path: &str) -> Value {
    let mut v = &app.run.configs[0].draft;
    for key in path.split('.') {
        v = &v[key];
    }
    v.clone()
}

#[test]
fn a_value_typed_into_a_fresh_draft_stays_whole_in_every_section() {
    let draft = common::harness(common::diverse()).state().run.configs[0]
        .draft
        .clone();
    let fields = first_number_of_each_section(&draft);
    assert!(fields.len() >= 10, "the tree's sections: {fields:?}");
    let mut wrong = Vec::new();
    for (headers, path, now) in fields {
        let mut h = common::harness(common::diverse());
        settle(&mut h);
        for header in &headers {
            open_header(&mut h, header);
        }
        click_field(&mut h, &path);
        let typed = another_value(&now);
        type_keys(&mut h, &typed);
        h.key_press(Key::Enter);
        settle(&mut h);
        let app = h.state();
        let value = draft_value(app, &path);
        let expected: f64 = typed.parse().unwrap();
        if value.as_f64() != Some(expected) {
            wrong.push(format!("{path}: typed {typed}, the draft holds {value}"));
        }
        if app.run.sim.is_some() {
            wrong.push(format!("{path}: a key started or stepped the run"));
        }
        if !app.view.trails.shown || !app.view.camera.is_fitted() {
            wrong.push(format!("{path}: a key changed the view"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn no_app_key_acts_while_a_text_box_has_the_keyboard() {
    let mut h = common::harness(common::diverse());
    settle(&mut h);
    click_field(&mut h, "Controller state file");
    for key in [
        Key::Space,
        Key::Period,
        Key::T,
        Key::F,
        Key::Home,
        Key::Minus,
    ] {
        h.key_press(key);
        settle(&mut h);
    }
    let app = h.state();
    assert!(app.run.sim.is_none(), "no run started or stepped");
    assert!(app.view.trails.shown && app.view.camera.is_fitted());
}

/// The number box of the iteration-rate slider: the slider's own, beside it on its row.
fn click_rate_box(h: &mut Harness<'_, SinarApp>) {
    let slider = h.get_by_label("Iterations per second").rect();
    let rate_box = h
        .query_all_by_role(egui::accesskit::Role::SpinButton)
        .filter(|n| n.rect().left() >= slider.right() && n.rect().center().y < slider.bottom())
        .filter(|n| n.rect().center().y > slider.top())
        .min_by(|a, b| a.rect().left().total_cmp(&b.rect().left()))
        .expect("the slider's number box");
    rate_box.click();
    settle(h);
}

#[test]
fn a_value_typed_into_the_grid_size_or_the_iteration_rate_stays_whole() {
    let mut h = common::harness(common::diverse());
    settle(&mut h);
    click_field(&mut h, "Grid size");
    // The period steps the run, if the field lost the keyboard.
    type_keys(&mut h, "2.5");
    h.key_press(Key::Enter);
    settle(&mut h);
    assert_eq!(h.state().editor.grid, 2.5, "the grid size typed");

    h.get_by_label("Max speed").click();
    settle(&mut h);
    assert!(!h.state().run.speed_max, "the rate is the slider's");
    click_rate_box(&mut h);
    type_keys(&mut h, "12.5");
    h.key_press(Key::Enter);
    settle(&mut h);
    let app = h.state();
    assert_eq!(app.run.speed_rate, 12.5, "the iteration rate typed");
    assert!(app.run.sim.is_none(), "no key started or stepped the run");
    assert!(app.view.trails.shown && app.view.camera.is_fitted());
}
