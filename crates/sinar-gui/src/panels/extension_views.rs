//! The neural views of the extensions (docs/model.md section 17), under the thesis's own views:
//! the evolved reasoning control's Θ_k, ϕ_k and its best individual per column, the declarative
//! memory's stored patterns and what it recognised, and the count of mirrored learning events.

use crate::a11y;
use conar::Conar;
use conar::evolution::EvolvedControl;
use conar::memory::DeclarativeMemory;
use egui::{Color32, Rect, Sense, Stroke, Ui, pos2, vec2};
use egui_plot::{Legend, Line, Plot, PlotPoints};

const THETA: Color32 = Color32::from_rgb(30, 90, 200);
const PHI: Color32 = Color32::from_rgb(200, 90, 30);

/// The views of the extensions `brain` has on; nothing when none is.
pub fn show(ui: &mut Ui, brain: &Conar) {
    let extensions = &brain.params().extensions;
    if !extensions.any() {
        return;
    }
    let counts = brain.diagnostics().extensions.clone().unwrap_or_default();
    ui.add_space(6.0);
    ui.separator();
    if extensions.symmetric_learning.enabled {
        ui.label(format!(
            "Symmetric learning: {} mirrored learning events ({} frontal contacts not mirrored)",
            counts.symmetric_events, counts.frontal_contacts_not_mirrored
        ));
    }
    if let Some(evolved) = brain.evolved_control() {
        evolved_control(ui, evolved, extensions.evolved_control.population);
    }
    if let Some(memory) = brain.memory() {
        let capacity = extensions.monotony_memory.capacity;
        let needed = extensions.monotony_memory.revisits_for_cycle;
        ui.strong(format!(
            "Declarative memory: {} of {capacity} patterns, {} of {needed} revisits",
            memory.patterns.len(),
            memory.revisits,
        ));
        ui.label(format!(
            "Monotonies: {} by the memory, {} by the timer",
            counts.monotonies_by_memory, counts.monotonies_by_timer
        ));
        memory_patterns(ui, memory, brain.params().sensors);
    }
}

fn evolved_control(ui: &mut Ui, evolved: &EvolvedControl, population: usize) {
    let in_force = evolved
        .in_force()
        .map_or("none".to_string(), |i| format!("{} of {population}", i + 1));
    ui.strong(format!(
        "Evolved reasoning control: generation {}, individual in force {in_force}",
        evolved.generation
    ));
    ui.label("Acceptance (blue) and dispersion (orange) per column: in force above, the best genes below");
    let now: Vec<[f64; 2]> = evolved
        .acceptance
        .iter()
        .zip(&evolved.dispersion)
        .map(|(&t, &d)| [t, d])
        .collect();
    column_pairs(
        ui,
        &now,
        "Evolved control: acceptance and dispersion in force per column",
    );
    match &evolved.best {
        Some((best, fitness)) => {
            column_pairs(ui, &best.genes, "Evolved control: best genes per column");
            ui.label(format!("best fitness {fitness:.2}° (mean |Δ direction|)"));
        }
        None => {
            ui.label("No generation has ended yet.");
        }
    }
    if evolved.history.len() >= 2 {
        fitness_plot(ui, evolved);
    }
}

/// Two bars per column, Θ_k and ϕ_k, each scaled to its own maximum of 0.63 and 0.4 (Θ̂, ϕ̂).
fn column_pairs(ui: &mut Ui, pairs: &[[f64; 2]], name: &str) {
    let q = pairs.len().max(1);
    let cell = ((ui.available_width() - 8.0) / q as f32).clamp(6.0, 16.0);
    let height = 36.0;
    let (rect, response) = ui.allocate_exact_size(vec2(cell * q as f32, height), Sense::hover());
    a11y::describe(&response, egui::Role::Image, name);
    let painter = ui.painter_at(rect);
    painter.rect_stroke(
        rect,
        0.0,
        Stroke::new(0.5, Color32::GRAY),
        egui::StrokeKind::Inside,
    );
    for (k, [theta, phi]) in pairs.iter().enumerate() {
        for (slot, (value, top, colour)) in [(theta, 0.63, THETA), (phi, 0.4, PHI)]
            .into_iter()
            .enumerate()
        {
            let share = (value / top).clamp(0.0, 1.0) as f32;
            let x = rect.min.x + k as f32 * cell + cell * (0.1 + 0.42 * slot as f32);
            let bar = Rect::from_min_max(
                pos2(x, rect.max.y - share * (height - 2.0)),
                pos2(x + cell * 0.38, rect.max.y),
            );
            painter.rect_filled(bar, 0.0, colour);
        }
    }
}

fn fitness_plot(ui: &mut Ui, evolved: &EvolvedControl) {
    let best: PlotPoints = evolved
        .history
        .iter()
        .map(|g| [g.generation as f64, g.best_fitness])
        .collect();
    let mean: PlotPoints = evolved
        .history
        .iter()
        .map(|g| [g.generation as f64, g.mean_fitness])
        .collect();
    let plot = Plot::new("evolved-fitness")
        .height(120.0)
        .legend(Legend::default().position(egui_plot::Corner::LeftTop))
        .x_axis_label("generation")
        .y_axis_label("fitness, °")
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(Line::new("best", best).color(THETA));
            plot.line(Line::new("mean", mean).color(PHI));
        });
    a11y::describe(
        &plot.response,
        egui::Role::Figure,
        "Evolved control: fitness per generation",
    );
}

/// One strip per stored pattern, oldest on top: a column per ray, a row per unit, dark for +1;
/// the pattern the last look recognised or stored outlined in red, its recognitions on the right.
fn memory_patterns(ui: &mut Ui, memory: &DeclarativeMemory, rays: usize) {
    let Some(first) = memory.patterns.first() else {
        ui.label("No pattern stored yet.");
        return;
    };
    let per_ray = (first.units.len() / rays.max(1)).max(1);
    let cell_w = ((ui.available_width() - 60.0) / rays as f32).clamp(1.5, 6.0);
    let cell_h = 2.0;
    let strip = per_ray as f32 * cell_h + 2.0;
    let size = vec2(
        cell_w * rays as f32 + 50.0,
        strip * memory.patterns.len() as f32,
    );
    let (rect, response) = ui.allocate_exact_size(size, Sense::hover());
    a11y::describe(
        &response,
        egui::Role::Image,
        &format!(
            "Declarative memory: {} stored patterns",
            memory.patterns.len()
        ),
    );
    let painter = ui.painter_at(rect);
    let last = conar::memory::current(memory.last_look);
    for (row, pattern) in memory.patterns.iter().enumerate() {
        let top = rect.min.y + row as f32 * strip;
        for (unit, &sign) in pattern.units.iter().enumerate() {
            if sign < 0 {
                continue;
            }
            let (ray, level) = (unit / per_ray, unit % per_ray);
            let min = pos2(
                rect.min.x + ray as f32 * cell_w,
                top + level as f32 * cell_h,
            );
            painter.rect_filled(
                Rect::from_min_size(min, vec2(cell_w, cell_h)),
                0.0,
                Color32::BLACK,
            );
        }
        let width = cell_w * rays as f32;
        let outline = Rect::from_min_size(pos2(rect.min.x, top), vec2(width, strip - 2.0));
        let stroke = if last == Some(pattern.id) {
            Stroke::new(1.5, Color32::RED)
        } else {
            Stroke::new(0.5, Color32::LIGHT_GRAY)
        };
        painter.rect_stroke(outline, 0.0, stroke, egui::StrokeKind::Outside);
        painter.text(
            pos2(rect.min.x + width + 6.0, top),
            egui::Align2::LEFT_TOP,
            pattern.recognitions.to_string(),
            egui::FontId::proportional(9.0),
            ui.visuals().text_color(),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use conar::ConarParams;
    use egui_kittest::Harness;
    use egui_kittest::kittest::Queryable;
    use sensorimotor::{Contact, ContactKind, Controller, SensorFrame};

    /// A controller with every extension on, after frames that store patterns and make
    /// contacts.
    fn brain(extensions: bool) -> Conar {
        let mut p = ConarParams::full();
        p.extensions.symmetric_learning.enabled = extensions;
        p.extensions.monotony_memory.enabled = extensions;
        p.extensions.evolved_control.enabled = extensions;
        let mut brain = Conar::new(p, 1).unwrap();
        for n in 0..400u64 {
            let mut frame = SensorFrame::empty(67);
            frame.iteration = n + 1;
            let near = (n / 50) as usize * 8 % 60;
            for i in near..near + 7 {
                frame.distances[i] = 0.1;
                frame.colours[i] = 0.66;
            }
            if n % 97 == 0 {
                frame.contact = Some(Contact {
                    kind: ContactKind::Repulsive,
                    sensor: Some(near + 3),
                });
            }
            brain.step(&frame);
        }
        brain
    }

    #[test]
    fn each_extension_on_shows_its_state() {
        let brain = brain(true);
        assert!(!brain.memory().unwrap().patterns.is_empty());
        let harness = Harness::new_ui(|ui| show(ui, &brain));
        // Contacts at iterations 1, 98, 195, 292 and 389, at sensors 3, 11, 27, 43 and 59: five
        // mirrored, none at the frontal sensor.
        harness.get_by_label_contains(
            "Symmetric learning: 5 mirrored learning events (0 frontal contacts not mirrored)",
        );
        harness.get_by_label("Evolved control: acceptance and dispersion in force per column");
        harness.get_by_label_contains("patterns, 0 of 12 revisits");
        let stored = brain.memory().unwrap().patterns.len();
        harness.get_by_label(&format!("Declarative memory: {stored} stored patterns"));
    }

    #[test]
    fn nothing_is_shown_without_an_extension() {
        let brain = brain(false);
        let harness = Harness::new_ui(|ui| show(ui, &brain));
        assert!(
            harness
                .query_by_label_contains("Declarative memory")
                .is_none()
        );
        assert!(harness.query_by_label_contains("Evolved").is_none());
    }
}
