//! What the GUI's integration tests share: the repository's paths, the diverse room, and a
//! kittest harness of the whole app.
#![allow(dead_code)] // each test file uses a part of it

use egui::vec2;
use egui_kittest::{Harness, HarnessBuilder};
use sinar_gui::{Options, SinarApp};
use std::path::PathBuf;

/// The window the tests run in, in points.
pub const SIZE: [f32; 2] = [1400.0, 900.0];

/// The repository's root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The app opened on the diverse environment.
pub fn diverse() -> Options {
    Options {
        environment: Some(repo().join("environments/diverse.toml")),
        environments_dir: repo().join("environments"),
        ..Options::default()
    }
}

/// A harness builder with the tests' window size and step limit.
pub fn builder<State>() -> HarnessBuilder<State> {
    Harness::builder()
        .with_size(vec2(SIZE[0], SIZE[1]))
        .with_max_steps(20)
        .with_accessibility_check(false)
}

/// The whole app with `options`, headless.
pub fn harness(options: Options) -> Harness<'static, SinarApp> {
    builder().build_ui_state(
        |ui, app: &mut SinarApp| app.show(ui),
        SinarApp::new(options),
    )
}
