//! The SINAR desktop app (thesis appendix B.2-B.3): an environment editor, the live simulation
//! ("ordinary mode") with counters and plots, and CONAR's controller panel and neural views.
//!
//! * [`app::SinarApp`] is the whole app; [`app::SinarApp::show`] draws it into any `egui::Ui`,
//!   so the tests drive it headless with `egui_kittest`.
//! * [`sim::Sim`] steps the world on the UI thread within a time budget per frame, so the display
//!   redraws at its own rate while the world runs ahead.
//! * Robots are driven through [`sim::Brain`]: a local [`conar::Conar`] or any
//!   `Box<dyn sinar_proto::Controller>` (the seam for remote robots over TCP).
//!
//! `sinar gui [ENV]` opens it; see `docs/gui.md`.

#![forbid(unsafe_code)]

pub mod app;
pub mod doc;
pub mod panels;
pub mod script;
pub mod sim;
pub mod view;

pub use app::{Options, SinarApp};

/// Opens the window and runs the app until it is closed (glow backend: OpenGL, works with
/// Mesa's software renderer under Xvfb).
pub fn run_native(options: Options) -> anyhow::Result<()> {
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("SINAR")
            .with_inner_size([1400.0, 900.0]),
        renderer: eframe::Renderer::Glow,
        ..Default::default()
    };
    eframe::run_native(
        "SINAR",
        native,
        Box::new(move |cc| {
            cc.egui_ctx.set_visuals(egui::Visuals::light());
            Ok(Box::new(SinarApp::new(options)))
        }),
    )
    .map_err(|e| anyhow::anyhow!("cannot open the window: {e}"))
}
