//! The redraw rate of a window that draws almost nothing, with the desktop app's renderer
//! options (glow, no dithering): what the display itself costs a frame, apart from what the
//! app draws. Under Xvfb with Mesa's llvmpipe that is the floor under `sinar gui`'s frame.
//!
//! ```sh
//! cargo run --release -p sinar-gui --example blank_frames -- [SECONDS] [WxH] [blank|layer]
//! ```
//!
//! `blank` draws one line of text on the cleared window; `layer` also draws a texture the size
//! of the app's world view (788 × 562 points in a 1400 × 900 window), uploaded once, as the app
//! draws its trail layer. Counts redraws for SECONDS (default 10) after a 2 s warm-up, prints
//! the redraws per second and the intervals, and closes.

use sinar_gui::measure::{MEASURE_WARMUP, load_average, percentile};
use std::time::Instant;

/// The world view's size in a 1400 × 900 window, in points.
const LAYER: [usize; 2] = [788, 562];

struct Blank {
    started: Instant,
    last: Option<Instant>,
    seconds: f64,
    layer: bool,
    texture: Option<egui::TextureHandle>,
    intervals: Vec<f64>,
    work: Vec<f64>,
    /// The report is printed (the window closes a frame or two later).
    done: bool,
}

impl eframe::App for Blank {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let begun = Instant::now();
        let t = (begun - self.started).as_secs_f64();
        let interval = self.last.map(|l| (begun - l).as_secs_f64());
        self.last = Some(begun);
        ui.label(format!("{} frames", self.intervals.len()));
        if self.layer {
            let ctx = ui.ctx().clone();
            let texture = self.texture.get_or_insert_with(|| {
                let image = egui::ColorImage::filled(LAYER, egui::Color32::WHITE);
                ctx.load_texture("layer", image, egui::TextureOptions::LINEAR)
            });
            let size = egui::vec2(LAYER[0] as f32, LAYER[1] as f32);
            ui.image((texture.id(), size));
        }
        if let Some(interval) = interval
            && t > MEASURE_WARMUP
            && !self.done
        {
            self.intervals.push(interval);
            self.work.push(begun.elapsed().as_secs_f64());
        }
        if t > MEASURE_WARMUP + self.seconds && !self.done {
            self.done = true;
            let ms = |v: &[f64], q: f64| percentile(v, q) * 1e3;
            let total: f64 = self.intervals.iter().sum();
            let size = ui.ctx().content_rect().size();
            println!(
                "blank-frames: {}, {:.0}x{:.0} window, {:.1} s after a {MEASURE_WARMUP:.0} s warm-up\n\
                 redraws: {:.1}/s ({} frames; interval median {:.1} ms, p95 {:.1} ms, max {:.1} ms)\n\
                 app work per frame: median {:.2} ms\n\
                 load average: {}",
                if self.layer { "layer" } else { "blank" },
                size.x,
                size.y,
                total,
                self.intervals.len() as f64 / total.max(1e-9),
                self.intervals.len(),
                ms(&self.intervals, 0.5),
                ms(&self.intervals, 0.95),
                ms(&self.intervals, 1.0),
                ms(&self.work, 0.5),
                load_average(),
            );
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
        ui.ctx().request_repaint();
    }
}

fn main() -> eframe::Result {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds = args.first().and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let size = args
        .get(1)
        .and_then(|s| s.split_once('x'))
        .and_then(|(w, h)| Some([w.parse().ok()?, h.parse().ok()?]))
        .unwrap_or([1400.0, 900.0]);
    let layer = args.get(2).is_some_and(|m| m == "layer");
    // The desktop app's options (`sinar_gui::run_native`).
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("blank frames")
            .with_inner_size(size),
        renderer: eframe::Renderer::Glow,
        dithering: false,
        ..Default::default()
    };
    eframe::run_native(
        "blank frames",
        native,
        Box::new(move |cc| {
            cc.egui_ctx.set_visuals(egui::Visuals::light());
            Ok(Box::new(Blank {
                started: Instant::now(),
                last: None,
                seconds,
                layer,
                texture: None,
                intervals: Vec::new(),
                work: Vec::new(),
                done: false,
            }))
        }),
    )
}
