//! An editor for a JSON tree (the controller's parameters): numbers, booleans, strings and
//! arrays of them, objects as collapsible sections. A value outside its documented bounds is
//! marked in red with the bound. Each value's field is keyed by the robot and the value's path,
//! so that it keeps the keyboard when a note appears above it.

use crate::field;
use conar::Bounded;
use egui::{Color32, Ui};
use serde_json::Value;

/// Robot `robot`'s tree `v`, its sections named after `id` and their keys; `outside` are the
/// values to mark (their sections open).
pub fn show(ui: &mut Ui, robot: usize, id: &str, v: &mut Value, outside: &[Bounded]) {
    match v {
        Value::Object(map) => {
            for (k, child) in map.iter_mut() {
                let child_id = format!("{id}.{k}");
                if matches!(child, Value::Object(_)) {
                    let path = child_id.strip_prefix("params.").unwrap_or(&child_id);
                    let marked = outside.iter().any(|b| b.path.starts_with(path));
                    let mut header = egui::CollapsingHeader::new(k.as_str()).id_salt(&child_id);
                    if marked {
                        header = header.open(Some(true));
                    }
                    header.show(ui, |ui| show(ui, robot, &child_id, child, outside));
                } else {
                    ui.horizontal(|ui| {
                        ui.label(k.as_str());
                        leaf(ui, robot, &child_id, child, outside);
                    });
                }
            }
        }
        other => leaf(ui, robot, id, other, outside),
    }
}

/// One value of the tree; its accessible name is its path (`monotony.lambda_initial`).
fn leaf(ui: &mut Ui, robot: usize, id: &str, v: &mut Value, outside: &[Bounded]) {
    let name = id.strip_prefix("params.").unwrap_or(id);
    let key = ("parameter", robot, name);
    match v {
        Value::Bool(b) => {
            field::add(ui, key, name, egui::Checkbox::without_text(b));
        }
        Value::Number(n) => {
            if let Some(x) = number(ui, key, name, n) {
                *v = x;
            }
        }
        Value::String(s) => {
            let edit = egui::TextEdit::singleline(s).desired_width(100.0);
            field::add(ui, key, name, edit);
        }
        Value::Array(items) => {
            for (k, item) in items.iter_mut().enumerate() {
                leaf(ui, robot, &format!("{id}[{k}]"), item, outside);
            }
        }
        Value::Null => {
            ui.label("none");
        }
        Value::Object(_) => show(ui, robot, id, v, outside),
    }
    if let Some(b) = outside.iter().find(|b| b.path == name) {
        let [lo, hi] = b.range;
        ui.colored_label(
            Color32::from_rgb(200, 0, 0),
            format!("must lie in [{lo}, {hi}] ({})", b.origin),
        )
        .on_hover_text(b.to_string());
    }
}

/// A number's field (a whole number stays whole); the new value if it was changed.
fn number(
    ui: &mut Ui,
    key: impl egui::AsIdSalt,
    name: &str,
    n: &serde_json::Number,
) -> Option<Value> {
    if let Some(i) = n.as_u64() {
        let mut x = i;
        let changed = field::add(ui, key, name, egui::DragValue::new(&mut x)).changed();
        return changed.then(|| Value::from(x));
    }
    let mut x = n.as_f64().unwrap_or(0.0);
    let speed = (x.abs() * 0.01).max(0.001);
    let drag = egui::DragValue::new(&mut x).speed(speed).max_decimals(6);
    let changed = field::add(ui, key, name, drag).changed();
    if changed {
        serde_json::Number::from_f64(x).map(Value::Number)
    } else {
        None
    }
}
