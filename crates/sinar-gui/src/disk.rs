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

#[cfg(target_arch = "wasm32")]
pub use page::*;

#[cfg(target_arch = "wasm32")]
mod page {
    use std::cell::RefCell;
    use std::collections::BTreeMap;
    use std::io;
    use std::path::{Path, PathBuf};
    use wasm_bindgen::{JsCast, JsValue};

    thread_local! {
        static FILES: RefCell<BTreeMap<PathBuf, String>> = RefCell::new(
            crate::bundled::BUNDLED.iter().map(|(p, t)| (PathBuf::from(p), t.to_string())).collect()
        );
    }

    /// Keeps `text` as the file `path` (a file the user opened in the page).
    pub fn insert(path: &Path, text: String) {
        FILES.with(|f| f.borrow_mut().insert(path.to_path_buf(), text));
    }

    /// The text of a file the page keeps.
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
        download(&name, &text).map_err(io::Error::other)?;
        insert(path, text);
        Ok(())
    }

    /// Whether the page keeps a file at `path`.
    pub fn is_file(path: &Path) -> bool {
        FILES.with(|f| f.borrow().contains_key(path))
    }

    /// Whether anything is at `path`: the page keeps files only.
    pub fn exists(path: &Path) -> bool {
        is_file(path)
    }

    /// Hands `text` to the browser as a download named `name`.
    fn download(name: &str, text: &str) -> Result<(), String> {
        let js = |e: JsValue| format!("cannot download {name}: {e:?}");
        let parts = js_sys::Array::of1(&JsValue::from_str(text));
        let kind = web_sys::BlobPropertyBag::new();
        kind.set_type("application/toml");
        let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &kind).map_err(js)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js)?;
        let anchor: web_sys::HtmlAnchorElement = web_sys::window()
            .and_then(|w| w.document())
            .ok_or_else(|| format!("cannot download {name}: no document"))?
            .create_element("a")
            .map_err(js)?
            .dyn_into()
            .map_err(|_| format!("cannot download {name}: no anchor"))?;
        anchor.set_href(&url);
        anchor.set_download(name);
        anchor.click();
        web_sys::Url::revoke_object_url(&url).map_err(js)
    }
}
