//! The recent-files list: the environments last opened or saved, newest first, kept in a small
//! text file (one path a line) under the user's configuration directory, written atomically.
//! Where it is kept is given (`Options::recent_files`): without a place, the list lives only as
//! long as the app, which is what tests get.

use std::path::{Path, PathBuf};

/// How many files the list keeps.
pub const RECENT_MAX: usize = 10;

/// The recent environments, newest first.
#[derive(Debug, Default)]
pub struct RecentFiles {
    /// The file the list is kept in; none: not kept.
    store: Option<PathBuf>,
    paths: Vec<PathBuf>,
}

/// Where `sinar gui` keeps the list: `recent-files.txt` in the `sinar` folder of the user's
/// configuration directory (`$XDG_CONFIG_HOME`, `~/.config` on Linux).
#[cfg(not(target_arch = "wasm32"))]
pub fn default_store() -> Option<PathBuf> {
    dirs::config_dir().map(|d| d.join("sinar").join("recent-files.txt"))
}

impl RecentFiles {
    /// The list kept in `store` (empty if it is missing or unreadable: a lost list of recent
    /// files is no reason to refuse to start).
    pub fn load(store: Option<PathBuf>) -> Self {
        let paths = store
            .as_deref()
            .and_then(|s| std::fs::read_to_string(s).ok())
            .map(|text| {
                text.lines()
                    .filter(|l| !l.trim().is_empty())
                    .map(PathBuf::from)
                    .take(RECENT_MAX)
                    .collect()
            })
            .unwrap_or_default();
        Self { store, paths }
    }

    /// The recent files, newest first.
    pub fn paths(&self) -> &[PathBuf] {
        &self.paths
    }

    /// `path` goes to the top of the list (as an absolute path), which is then kept.
    pub fn add(&mut self, path: &Path) -> Result<(), String> {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        self.paths.retain(|p| *p != path);
        self.paths.insert(0, path);
        self.paths.truncate(RECENT_MAX);
        self.keep()
    }

    /// Empties the list and keeps it so.
    pub fn clear(&mut self) -> Result<(), String> {
        self.paths.clear();
        self.keep()
    }

    fn keep(&self) -> Result<(), String> {
        let Some(store) = &self.store else {
            return Ok(());
        };
        let mut text = String::new();
        for p in &self.paths {
            // A path with a line break cannot be kept one a line; it stays for this session.
            let line = p.display().to_string();
            if !line.contains('\n') {
                text.push_str(&line);
                text.push('\n');
            }
        }
        atomic_file::write_atomic(store, text.as_bytes())
            .map_err(|e| format!("{}: cannot keep the recent files: {e}", store.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_is_kept_newest_first_without_duplicates() {
        let dir = std::env::temp_dir().join(format!("sinar-recent-{}", std::process::id()));
        let store = dir.join("config").join("recent-files.txt");
        let mut recent = RecentFiles::load(Some(store.clone()));
        assert!(recent.paths().is_empty());
        for name in ["a.toml", "b.toml", "a.toml"] {
            recent.add(&dir.join(name)).unwrap();
        }
        let again = RecentFiles::load(Some(store.clone()));
        assert_eq!(again.paths(), [dir.join("a.toml"), dir.join("b.toml")]);
        for k in 0..RECENT_MAX + 3 {
            recent.add(&dir.join(format!("{k}.toml"))).unwrap();
        }
        assert_eq!(recent.paths().len(), RECENT_MAX);
        recent.clear().unwrap();
        assert!(RecentFiles::load(Some(store)).paths().is_empty());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn without_a_store_nothing_is_written() {
        let mut recent = RecentFiles::load(None);
        recent.add(Path::new("x.toml")).unwrap();
        assert_eq!(recent.paths().len(), 1);
    }
}
