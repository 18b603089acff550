//! Atomic output files (see the `atomic-file` crate): a killed run must never leave a
//! half-written file where a finished one is expected (`--resume` trusts what it finds).

pub use atomic_file::{AtomicFile, write_atomic};

#[cfg(test)]
pub(crate) mod tests {
    use std::fs;
    use std::path::PathBuf;

    /// A fresh, empty directory under the system temp dir for one test.
    pub(crate) fn scratch_dir(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sinar-lab-{}-{test}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }
}
