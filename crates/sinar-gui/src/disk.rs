//! Where environment files are read and written: the file system natively; in the page, which
//! has none, files kept in memory for the session: the bundled environments (`environments/`,
//! built in), the files the user opens through the page's file input, and what the app saves,
//! which the browser also downloads. The file box, Open, Save, Save live world and the recent
//! files then work the same on both.

#[cfg(not(target_arch = "wasm32"))]
use std::io;
#[cfg(not(target_arch = "wasm32"))]
use std::path::Path;

#[cfg(not(target_arch = "wasm32"))]
/// The file's text.
pub fn read_to_string(path: &Path) -> io::Result<String> {
    std::fs::read_to_string(path)
}

#[cfg(not(target_arch = "wasm32"))]
/// Writes `bytes` to `path` atomically (beside it, then renamed).
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    atomic_file::write_atomic(path, bytes)
}

#[cfg(not(target_arch = "wasm32"))]
/// Whether `path` is a file.
pub fn is_file(path: &Path) -> bool {
    path.is_file()
}

#[cfg(not(target_arch = "wasm32"))]
/// Whether anything is at `path`.
pub fn exists(path: &Path) -> bool {
    path.exists()
}

/// The repository's environments, as `environments/NAME.toml`: the page's own files (built in
/// natively too, where a test checks the list against the folder).
pub const BUNDLED: &[(&str, &str)] = &[
    (
        "environments/corridor.toml",
        include_str!("../../../environments/corridor.toml"),
    ),
    (
        "environments/diverse-inner.toml",
        include_str!("../../../environments/diverse-inner.toml"),
    ),
    (
        "environments/diverse.toml",
        include_str!("../../../environments/diverse.toml"),
    ),
    (
        "environments/dynamic.toml",
        include_str!("../../../environments/dynamic.toml"),
    ),
    (
        "environments/maze.toml",
        include_str!("../../../environments/maze.toml"),
    ),
    (
        "environments/multi.toml",
        include_str!("../../../environments/multi.toml"),
    ),
    (
        "environments/simple.toml",
        include_str!("../../../environments/simple.toml"),
    ),
];

#[cfg(target_arch = "wasm32")]
pub use page::*;

#[cfg(target_arch = "wasm32")]
mod page {
    use std::cell::RefCell;
    use std::collections::BTreeMap;
    use std::io;
    use std::path::{Path, PathBuf};

    thread_local! {
        static FILES: RefCell<BTreeMap<PathBuf, String>> = RefCell::new(
            super::BUNDLED.iter().map(|(p, t)| (PathBuf::from(p), t.to_string())).collect()
        );
    }

    /// Keeps `text` as the file `path` (a file the user opened in the page).
    pub fn insert(path: &Path, text: String) {
        FILES.with(|f| f.borrow_mut().insert(path.to_path_buf(), text));
    }

    pub fn read_to_string(path: &Path) -> io::Result<String> {
        FILES
            .with(|f| f.borrow().get(path).cloned())
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file in the page"))
    }

    /// Keeps the file and hands it to the browser as a download of its file name.
    pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
        let text = String::from_utf8_lossy(bytes).into_owned();
        let name = path.file_name().map_or_else(
            || "environment.toml".into(),
            |n| n.to_string_lossy().into_owned(),
        );
        crate::web::download(&name, &text).map_err(io::Error::other)?;
        insert(path, text);
        Ok(())
    }

    pub fn is_file(path: &Path) -> bool {
        FILES.with(|f| f.borrow().contains_key(path))
    }

    pub fn exists(path: &Path) -> bool {
        is_file(path)
    }
}

#[cfg(test)]
mod tests {
    use super::BUNDLED;

    #[test]
    fn every_environment_of_the_repository_is_bundled_as_it_is() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../environments");
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".toml"))
            .map(|n| format!("environments/{n}"))
            .collect();
        names.sort();
        let bundled: Vec<&str> = BUNDLED.iter().map(|(p, _)| *p).collect();
        assert_eq!(bundled, names);
        for (path, text) in BUNDLED {
            let on_disk = std::fs::read_to_string(format!("{dir}/../{path}")).unwrap();
            assert_eq!(*text, on_disk, "{path}");
        }
    }
}
