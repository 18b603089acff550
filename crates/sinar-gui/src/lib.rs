//! The SINAR desktop app (thesis appendix B.2-B.3): an environment editor, the live simulation
//! ("ordinary mode") with counters and plots, and CONAR's controller panel and neural views.
//!
//! * [`app::SinarApp`] holds the app's parts and lays out the frame; [`app::SinarApp::show`]
//!   draws it into any `egui::Ui`, so the tests drive it headless with `egui_kittest`. The
//!   parts: [`editor::Editor`] (the document [`doc::Doc`], the tools and their [`gesture`]s),
//!   [`run_control::RunControl`] (the simulation, the robots' [`robot_config::RobotConfig`]s, the
//!   [`remote_robots::RemoteRobots`], the [`script`]), [`view_state::ViewState`] (what is
//!   shown), [`status::Status`] and [`frames::FrameClock`].
//! * [`panels`]: one module per panel, each handed the parts it shows.
//! * [`sim::Sim`] steps a session (`sinar_session::Session`) on the UI thread within a
//!   time budget per frame tied to a redraw target, so the display redraws at its own rate while
//!   the world runs ahead; remote controllers answer on threads of their own and are waited for
//!   only within that budget. [`robot_history::RobotHistory`] keeps each robot's counters and histories.
//! * [`layer::TrailLayer`] keeps the trajectories and contact marks as one cached raster layer;
//!   [`paint`] paints shapes and robots.
//! * Robots are driven through [`sim::Brain`]: a local [`conar::Conar`], a remote controller over
//!   TCP ([`remote_link`]: the listener and [`remote_link::RemoteLink`], on `sinar_net`'s handshake), or
//!   any `Box<dyn sensorimotor::Controller>`.
//! * [`a11y`]: accessible names for widgets without a visible label of their own; [`field`]:
//!   editable fields with ids from what they edit, so that they keep the keyboard.
//!
//! `sinar gui [ENV]` opens it; see `docs/gui.md`.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod a11y;
pub mod app;
pub mod bundled;
pub mod camera;
pub mod dialogs;
pub mod disk;
pub mod doc;
pub mod editor;
pub mod env_file;
pub mod field;
pub mod files;
pub mod fingerprint;
pub mod frames;
pub mod gesture;
pub mod layer;
pub mod live_drag;
pub mod measure;
pub mod naming;
pub mod options;
pub mod paint;
pub mod panels;
pub mod recent;
#[cfg(not(target_arch = "wasm32"))]
pub mod remote_link;
#[cfg(not(target_arch = "wasm32"))]
pub mod remote_robots;
pub mod robot_config;
pub mod robot_history;
pub mod run_control;
pub mod script;
pub mod shortcuts;
pub mod sim;
pub mod status;
pub mod view_state;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::SinarApp;
pub use options::Options;

/// The smallest window, in points.
pub const MIN_WINDOW: [f32; 2] = [640.0, 480.0];

/// Opens the window and runs the app until it is closed (glow backend: OpenGL, works with
/// Mesa's software renderer under Xvfb).
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(options: Options) -> anyhow::Result<()> {
    let size = options.window_size.unwrap_or([1400.0, 900.0]);
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("SINAR")
            .with_inner_size(size)
            // Below this the bars would wrap and the world view vanish; from here down to
            // it, the panels collapse to keep the world view (`view_state::Panels`).
            .with_min_inner_size(MIN_WINDOW),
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
            let mut app = SinarApp::new(options);
            app.files.dialogs = Box::new(dialogs::NativeDialogs::probe());
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("cannot open the window: {}", window_error(&e.to_string())))
}

/// The windowing library's error as the user should read it: winit prefixes its own with the
/// place in its source it came from (`os error at /.../winit-0.30/src/...rs:78: ...`), a path
/// inside the build's dependencies that means nothing to the user.
pub fn window_error(error: &str) -> String {
    let Some(at) = error.find("os error at ") else {
        return error.to_string();
    };
    let after = &error[at + "os error at ".len()..];
    // The place ends with `:LINE: `; the message follows.
    let message = after
        .match_indices(": ")
        .find(|(i, _)| {
            let place = &after[..*i];
            place
                .rsplit(':')
                .next()
                .is_some_and(|line| !line.is_empty() && line.chars().all(|c| c.is_ascii_digit()))
        })
        .map_or(after, |(i, sep)| &after[i + sep.len()..]);
    format!("{}{message}", &error[..at])
}

#[cfg(test)]
mod tests {
    use super::window_error;

    #[test]
    fn the_window_error_names_no_source_file_of_a_dependency() {
        let winit = "failed to initialize the event loop: os error at /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/winit-0.30.12/src/platform_impl/linux/mod.rs:764: neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set.";
        assert_eq!(
            window_error(winit),
            "failed to initialize the event loop: neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set."
        );
        assert_eq!(window_error("no GL context"), "no GL context");
    }
}
