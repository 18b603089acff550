//! The SINAR desktop app (thesis appendix B.2-B.3): an environment editor, the live simulation
//! ("ordinary mode") with counters and plots, and CONAR's controller panel and neural views.
//!
//! * [`app::SinarApp`] is the whole app; [`app::SinarApp::show`] draws it into any `egui::Ui`,
//!   so the tests drive it headless with `egui_kittest`.
//! * [`sim::Sim`] steps a lab session (`sinar_lab::session::Session`) on the UI thread within a
//!   time budget per frame tied to a redraw target, so the display redraws at its own rate while
//!   the world runs ahead; remote controllers answer on threads of their own and are waited for
//!   only within that budget.
//! * [`layer::TrailLayer`] keeps the trajectories and contact marks as one cached raster layer.
//! * Robots are driven through [`sim::Brain`]: a local [`conar::Conar`], a remote controller over
//!   TCP ([`remote`]: the listener and [`remote::RemoteLink`], on `sinar_net`'s handshake), or
//!   any `Box<dyn sinar_proto::Controller>`.
//! * [`a11y`]: accessible names for widgets without a visible label of their own.
//!
//! `sinar gui [ENV]` opens it; see `docs/gui.md`.

#![forbid(unsafe_code)]

pub mod a11y;
pub mod app;
pub mod doc;
pub mod layer;
pub mod panels;
pub mod remote;
pub mod robot_run;
pub mod script;
pub mod sim;
pub mod view;

pub use app::{Options, SinarApp};

/// Opens the window and runs the app until it is closed (glow backend: OpenGL, works with
/// Mesa's software renderer under Xvfb).
pub fn run_native(options: Options) -> anyhow::Result<()> {
    let size = options.window_size.unwrap_or([1400.0, 900.0]);
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("SINAR")
            .with_inner_size(size),
        renderer: eframe::Renderer::Glow,
        // Dithering adds noise to every fragment; the app has no gradients to smooth, and a
        // software rasteriser pays for it at every pixel of every frame.
        dithering: false,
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
