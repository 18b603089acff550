//! Snapshot tests (feature `snapshots`): the app rendered with wgpu, headless, compared with the
//! images in `tests/snapshots/`. Mesa's software adapters work (no GPU needed):
//!
//! ```sh
//! cargo test -p sinar-gui --features snapshots --test snapshots
//! UPDATE_SNAPSHOTS=1 cargo test -p sinar-gui --features snapshots --test snapshots  # rewrite
//! ```
//!
//! The runs are deterministic: the world advances by `Step` (one iteration each), never by
//! wall-clock time, and the redraw rate is hidden from the status bar.
#![cfg(feature = "snapshots")]

use egui_kittest::Harness;
use sinar_gui::SinarApp;
use sinar_gui::view_state::RightTab;

mod common;

fn harness() -> Harness<'static, SinarApp> {
    let mut app = SinarApp::new(common::diverse());
    app.view.show_frame_rate = false;
    // The file box shows the path as given; keep it the same on every machine.
    app.editor.file_path = "environments/diverse.toml".into();
    // So does the message that says it was opened.
    app.status.say("opened environments/diverse.toml".into());
    let mut h = common::builder()
        .wgpu()
        .build_ui_state(|ui, app: &mut SinarApp| app.show(ui), app);
    // The desktop app's look (`sinar gui` sets light visuals at start-up).
    h.ctx.set_visuals(egui::Visuals::light());
    h.step();
    h.step();
    h
}

/// Steps the world `n` iterations, as the Step button does.
fn step_world(h: &mut Harness<'_, SinarApp>, n: usize) {
    for _ in 0..n {
        h.state_mut().step();
    }
    h.step();
    h.step();
}

#[test]
fn editor_with_the_diverse_environment() {
    let mut h = harness();
    h.snapshot("editor_diverse");
}

#[test]
fn live_run_with_the_controller_panel() {
    let mut h = harness();
    step_world(&mut h, 3000);
    assert_eq!(h.state().run.iteration(), 3000);
    h.snapshot("run_diverse_controller_panel");
}

#[test]
fn live_run_with_the_neural_views() {
    let mut h = harness();
    step_world(&mut h, 3000);
    h.state_mut().view.right_tab = RightTab::Neural;
    h.step();
    h.step();
    h.snapshot("run_diverse_neural_views");
}

/// Says which adapter rendered the snapshots (run with `--nocapture`): with no GPU, Mesa's
/// llvmpipe through wgpu's GL backend (EGL), or lavapipe if Mesa's Vulkan drivers are installed.
/// And that this adapter draws the app: the image the harness renders has the window's size in
/// physical pixels, and the light theme's panels and the world's objects in it (many colours,
/// not one cleared background).
#[test]
fn the_adapter_is_reported_and_draws_the_window() {
    let state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        Default::default(),
    );
    let info = state.adapter.get_info();
    eprintln!(
        "snapshot adapter: {} ({:?}, {:?}, driver {} {})",
        info.name, info.backend, info.device_type, info.driver, info.driver_info
    );
    let mut h = harness();
    let image = h.render().expect("the adapter renders the window");
    let points = h.ctx.content_rect().size();
    let ppp = h.ctx.pixels_per_point();
    assert_eq!(
        (image.width(), image.height()),
        (
            (points.x * ppp).round() as u32,
            (points.y * ppp).round() as u32
        )
    );
    let colours: std::collections::HashSet<[u8; 4]> = image.pixels().map(|p| p.0).collect();
    assert!(colours.len() > 16, "{} colours", colours.len());
}

/// A 1024 × 768 window in a run: the plots, their titles and axes clear of the world view.
#[test]
fn live_run_in_a_1024_by_768_window() {
    let mut app = SinarApp::new(common::diverse());
    app.view.show_frame_rate = false;
    app.editor.file_path = "environments/diverse.toml".into();
    // So does the message that says it was opened.
    app.status.say("opened environments/diverse.toml".into());
    let mut h = common::builder()
        .with_size(egui::vec2(1024.0, 768.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut SinarApp| app.show(ui), app);
    h.ctx.set_visuals(egui::Visuals::light());
    h.step();
    step_world(&mut h, 3000);
    h.snapshot("run_diverse_1024x768");
}
