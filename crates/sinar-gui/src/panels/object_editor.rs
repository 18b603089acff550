//! The side panel's editor of one object: name, class, colour, touches to capture, motion and
//! the shape's numbers.

use crate::a11y::{self, Named};
use crate::view;
use egui::{Sense, Ui};
use sinar_world::{Colour, Motion, ObjectClass, ObjectDef, ShapeDef};

/// Edits `obj` in place.
pub fn show(ui: &mut Ui, obj: &mut ObjectDef) {
    name_and_class(ui, obj);
    colour(ui, obj);
    touches(ui, obj);
    motion(ui, obj);
    ui.separator();
    shape(ui, &mut obj.shape);
}

fn name_and_class(ui: &mut Ui, obj: &mut ObjectDef) {
    let mut name = obj.name.clone().unwrap_or_default();
    ui.horizontal(|ui| {
        ui.label("Name");
        ui.text_edit_singleline(&mut name).named("Object name");
    });
    obj.name = (!name.is_empty()).then_some(name);
    ui.horizontal(|ui| {
        ui.label("Class");
        ui.selectable_value(&mut obj.class, ObjectClass::Repulsive, "obstacle");
        ui.selectable_value(&mut obj.class, ObjectClass::Attractive, "target");
    });
}

/// A palette name or a hue, with a swatch.
fn colour(ui: &mut Ui, obj: &mut ObjectDef) {
    ui.horizontal(|ui| {
        ui.label("Colour");
        let current = match &obj.colour {
            Colour::Named(n) => n.clone(),
            Colour::Hue(h) => format!("hue {h}"),
        };
        egui::ComboBox::from_id_salt("colour")
            .selected_text(current)
            .show_ui(ui, |ui| {
                for (name, _) in sinar_world::palette::PALETTE {
                    if ui.selectable_label(false, *name).clicked() {
                        obj.colour = Colour::Named((*name).into());
                    }
                }
            })
            .response
            .named("Colour name");
        let mut hue = obj.hue();
        if ui
            .add(
                egui::DragValue::new(&mut hue)
                    .range(0.0..=359.0)
                    .suffix("°"),
            )
            .named("Hue")
            .changed()
        {
            obj.colour = Colour::Hue(hue.round());
        }
        let (r, swatch) = ui.allocate_exact_size(egui::vec2(16.0, 16.0), Sense::hover());
        a11y::describe(&swatch, egui::Role::Image, "Colour swatch");
        ui.painter()
            .rect_filled(r, 2.0, view::hue_colour(obj.hue()));
    });
}

/// Touches to capture: targets only (an obstacle is never captured).
fn touches(ui: &mut Ui, obj: &mut ObjectDef) {
    ui.add_enabled_ui(obj.class == ObjectClass::Attractive, |ui| {
        ui.horizontal(|ui| {
            ui.label("Touches to capture");
            ui.add(egui::DragValue::new(&mut obj.touches_to_capture).range(1..=100))
                .named("Touches to capture");
        });
    });
    if obj.class == ObjectClass::Repulsive {
        obj.touches_to_capture = 1;
    }
}

fn motion(ui: &mut Ui, obj: &mut ObjectDef) {
    let mut moves = obj.motion.is_some();
    ui.checkbox(&mut moves, "Moves");
    if !moves {
        obj.motion = None;
        return;
    }
    let m = obj.motion.get_or_insert(Motion {
        velocity: [0.1, 0.0],
        bounce: true,
    });
    ui.horizontal(|ui| {
        ui.label("Velocity");
        ui.add(egui::DragValue::new(&mut m.velocity[0]).speed(0.01))
            .named("Velocity x");
        ui.add(egui::DragValue::new(&mut m.velocity[1]).speed(0.01))
            .named("Velocity y");
    });
    ui.checkbox(&mut m.bounce, "Bounce (else stop when blocked)");
}

fn shape(ui: &mut Ui, shape: &mut ShapeDef) {
    match shape {
        ShapeDef::Rectangle {
            centre,
            size,
            rotation_deg,
        } => {
            ui.label("Rectangle");
            xy(ui, "Centre", centre);
            xy(ui, "Size", size);
            rotation(ui, rotation_deg);
        }
        ShapeDef::Disc { centre, radius } => {
            ui.label("Disc");
            xy(ui, "Centre", centre);
            ui.horizontal(|ui| radius_field(ui, radius));
        }
        ShapeDef::Regular {
            centre,
            radius,
            sides,
            rotation_deg,
        } => {
            ui.label("Regular polygon");
            xy(ui, "Centre", centre);
            ui.horizontal(|ui| {
                radius_field(ui, radius);
                ui.label("Sides");
                ui.add(egui::DragValue::new(sides).range(3..=64))
                    .named("Sides");
            });
            rotation(ui, rotation_deg);
        }
        ShapeDef::Polygon { vertices } => {
            ui.label(format!("Polygon of {} vertices", vertices.len()));
        }
    }
}

fn radius_field(ui: &mut Ui, radius: &mut f64) {
    ui.label("Radius");
    ui.add(egui::DragValue::new(radius).speed(0.2).range(0.1..=1000.0))
        .named("Radius");
}

fn rotation(ui: &mut Ui, rotation_deg: &mut f64) {
    ui.horizontal(|ui| {
        ui.label("Rotation");
        ui.add(egui::DragValue::new(rotation_deg).speed(1.0).suffix("°"))
            .named("Rotation");
    });
}

fn xy(ui: &mut Ui, label: &str, v: &mut [f64; 2]) {
    ui.horizontal(|ui| {
        ui.label(label);
        ui.add(egui::DragValue::new(&mut v[0]).speed(0.5))
            .named(&format!("{label} x"));
        ui.add(egui::DragValue::new(&mut v[1]).speed(0.5))
            .named(&format!("{label} y"));
    });
}
