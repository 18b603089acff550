//! The fingerprint of the app's own run of an environment: the run Start makes (the robots'
//! default controllers and seeds), stepped a given number of iterations without drawing, and
//! hashed ([`crate::sim::Sim::fingerprint`]). The page computes it in the browser
//! (`sinar_fingerprint` in the `web` module) and the `fingerprint` example natively, so that a
//! test can check that the page runs bit for bit as the desktop app does.

use crate::app::SinarApp;
use crate::options::Options;
use std::path::Path;

/// The fingerprint, in hexadecimal, of the app's run of `environment` after `iterations`.
pub fn of_run(environment: &Path, iterations: u64) -> Result<String, String> {
    let mut app = SinarApp::new(Options {
        environment: Some(environment.to_path_buf()),
        ..Default::default()
    });
    if let Some(e) = app.status.error.take() {
        return Err(e);
    }
    // As the Step button: the run is built, then makes its first iteration.
    app.step();
    let Some(sim) = app.run.sim.as_mut() else {
        return Err(app.status.error.unwrap_or_else(|| "no run".into()));
    };
    while sim.iteration() < iterations && sim.step_once() {}
    Ok(format!("{:016x}", sim.fingerprint()))
}
