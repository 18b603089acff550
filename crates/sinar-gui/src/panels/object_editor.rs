//! The side panel's editor of one object: name, class, colour, touches to capture, motion and
//! the shape's numbers. Each field is keyed by the object and its name, so that it keeps the
//! keyboard however the panel above it changes.

use crate::a11y::{self, Named};
use crate::field;
use crate::paint;
use egui::{Sense, Ui};
use sinar_world::{Colour, Motion, ObjectClass, ObjectDef, ShapeDef};

/// Edits `obj`, object number `index`, in place.
pub fn show(ui: &mut Ui, index: usize, obj: &mut ObjectDef) {
    let f = Fields(index);
    name_and_class(ui, f, obj);
    colour(ui, f, obj);
    touches(ui, f, obj);
    motion(ui, f, obj);
    ui.separator();
    shape(ui, f, &mut obj.shape);
}

/// The fields of one object.
#[derive(Clone, Copy)]
struct Fields(usize);

impl Fields {
    /// Adds the field `name` of this object.
    fn add(self, ui: &mut Ui, name: &str, widget: impl egui::Widget) -> egui::Response {
        field::add(ui, ("object", self.0, name), name, widget)
    }
}

fn name_and_class(ui: &mut Ui, f: Fields, obj: &mut ObjectDef) {
    let mut name = obj.name.clone().unwrap_or_default();
    ui.horizontal(|ui| {
        ui.label("Name");
        f.add(ui, "Object name", egui::TextEdit::singleline(&mut name));
    });
    obj.name = (!name.is_empty()).then_some(name);
    ui.horizontal(|ui| {
        ui.label("Class");
        ui.selectable_value(&mut obj.class, ObjectClass::Repulsive, "obstacle");
        ui.selectable_value(&mut obj.class, ObjectClass::Attractive, "target");
    });
}

/// A palette name or a hue, with a swatch.
fn colour(ui: &mut Ui, f: Fields, obj: &mut ObjectDef) {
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
        let drag = egui::DragValue::new(&mut hue)
            .range(0.0..=359.0)
            .suffix("°");
        if f.add(ui, "Hue", drag).changed() {
            obj.colour = Colour::Hue(hue.round());
        }
        let (r, swatch) = ui.allocate_exact_size(egui::vec2(16.0, 16.0), Sense::hover());
        a11y::describe(&swatch, egui::Role::Image, "Colour swatch");
        ui.painter()
            .rect_filled(r, 2.0, paint::hue_colour(obj.hue()));
    });
}

/// Touches to capture: targets only (an obstacle is never captured).
fn touches(ui: &mut Ui, f: Fields, obj: &mut ObjectDef) {
    ui.add_enabled_ui(obj.class == ObjectClass::Attractive, |ui| {
        ui.horizontal(|ui| {
            ui.label("Touches to capture");
            let drag = egui::DragValue::new(&mut obj.touches_to_capture).range(1..=100);
            f.add(ui, "Touches to capture", drag);
        });
    });
    if obj.class == ObjectClass::Repulsive {
        obj.touches_to_capture = 1;
    }
}

fn motion(ui: &mut Ui, f: Fields, obj: &mut ObjectDef) {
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
        f.add(
            ui,
            "Velocity x",
            egui::DragValue::new(&mut m.velocity[0]).speed(0.01),
        );
        f.add(
            ui,
            "Velocity y",
            egui::DragValue::new(&mut m.velocity[1]).speed(0.01),
        );
    });
    ui.checkbox(&mut m.bounce, "Bounce (else stop when blocked)");
}

fn shape(ui: &mut Ui, f: Fields, shape: &mut ShapeDef) {
    match shape {
        ShapeDef::Rectangle {
            centre,
            size,
            rotation_deg,
        } => {
            ui.label("Rectangle");
            xy(ui, f, "Centre", centre);
            xy(ui, f, "Size", size);
            rotation(ui, f, rotation_deg);
        }
        ShapeDef::Disc { centre, radius } => {
            ui.label("Disc");
            xy(ui, f, "Centre", centre);
            ui.horizontal(|ui| radius_field(ui, f, radius));
        }
        ShapeDef::Regular {
            centre,
            radius,
            sides,
            rotation_deg,
        } => {
            ui.label("Regular polygon");
            xy(ui, f, "Centre", centre);
            ui.horizontal(|ui| {
                radius_field(ui, f, radius);
                ui.label("Sides");
                f.add(ui, "Sides", egui::DragValue::new(sides).range(3..=64));
            });
            rotation(ui, f, rotation_deg);
        }
        ShapeDef::Polygon { vertices } => {
            ui.label(format!("Polygon of {} vertices", vertices.len()));
        }
    }
}

fn radius_field(ui: &mut Ui, f: Fields, radius: &mut f64) {
    ui.label("Radius");
    f.add(
        ui,
        "Radius",
        egui::DragValue::new(radius).speed(0.2).range(0.1..=1000.0),
    );
}

fn rotation(ui: &mut Ui, f: Fields, rotation_deg: &mut f64) {
    ui.horizontal(|ui| {
        ui.label("Rotation");
        let drag = egui::DragValue::new(rotation_deg).speed(1.0).suffix("°");
        f.add(ui, "Rotation", drag);
    });
}

fn xy(ui: &mut Ui, f: Fields, label: &str, v: &mut [f64; 2]) {
    ui.horizontal(|ui| {
        ui.label(label);
        f.add(
            ui,
            &format!("{label} x"),
            egui::DragValue::new(&mut v[0]).speed(0.5),
        );
        f.add(
            ui,
            &format!("{label} y"),
            egui::DragValue::new(&mut v[1]).speed(0.5),
        );
    });
}
