//! What a run's events come to: the thesis's metrics ([`metrics`]: contacts, captures,
//! monotonies per phase, the event and trajectory files), statistics ([`stats`]: descriptions,
//! rank tests, p-values), summaries of experiments against the thesis's figures ([`summary`]),
//! and the pictures: the learning evolution graphic ([`learning_plot`]) and a sweep's box plots
//! ([`box_plot`]), both drawn through [`chart`].
//!
//! Everything here reads the `sinar_session::RunEvent`s a session reported: plain data, no
//! world or controller.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod box_plot;
pub mod chart;
pub mod learning_plot;
pub mod metrics;
pub mod stats;
pub mod summary;

#[cfg(test)]
pub(crate) mod test_dir {
    use std::fs;
    use std::path::PathBuf;

    /// A fresh, empty directory under the system temp dir for one test.
    pub(crate) fn scratch_dir(test: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("sinar-analysis-{}-{test}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }
}
