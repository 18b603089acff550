//! File dialogs behind a trait: the app asks [`FileDialogs`] for a path, the window uses the
//! desktop's own dialogs ([`NativeDialogs`], the `rfd` crate through the XDG desktop portal, or
//! zenity), and tests and headless runs use [`NoDialogs`] or a stand-in of their own (a dialog
//! cannot be driven in a test; the file box does the same without one).
//!
//! `rfd` answers "cancelled" both when the user cancels and when no dialog could be shown, so
//! the desktop is probed first ([`probe`]): without a portal to ask and without zenity, the app
//! says so and points to the file box instead of a click that does nothing.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// Asks the user for a file.
pub trait FileDialogs {
    /// An environment to open, starting in `dir`; none if the user cancelled or there is no
    /// dialog.
    fn open_environment(&mut self, dir: Option<&Path>) -> Option<PathBuf>;
    /// Where to save an environment, starting in `dir` with the file name `name`; the dialog
    /// confirms overwriting an existing file itself.
    fn save_environment(&mut self, dir: Option<&Path>, name: &str) -> Option<PathBuf>;
    /// Why there is no dialog, if there is none (the app then says to use the file box).
    fn unavailable(&self) -> Option<&str> {
        None
    }
}

/// No dialogs: tests and the headless app, where only the file box works.
pub struct NoDialogs;

impl FileDialogs for NoDialogs {
    fn open_environment(&mut self, _dir: Option<&Path>) -> Option<PathBuf> {
        None
    }

    fn save_environment(&mut self, _dir: Option<&Path>, _name: &str) -> Option<PathBuf> {
        None
    }

    fn unavailable(&self) -> Option<&str> {
        Some("no file dialog here")
    }
}

/// The desktop's dialogs (`rfd`): the XDG desktop portal over D-Bus (libdbus is loaded at run
/// time), or zenity where no portal answers. The frame waits while a dialog is open.
#[cfg(not(target_arch = "wasm32"))]
pub struct NativeDialogs {
    /// Why no dialog can open on this desktop, found when the window opened.
    missing: Option<String>,
}

#[cfg(not(target_arch = "wasm32"))]
impl NativeDialogs {
    /// The dialogs of this desktop, probed in the process's environment.
    pub fn probe() -> Self {
        let fs = |p: &Path| p.exists();
        Self {
            missing: probe(|k| std::env::var_os(k), fs).err(),
        }
    }
}

/// The D-Bus name the portal's file chooser answers on, and its activation file.
const PORTAL_SERVICE: &str = "dbus-1/services/org.freedesktop.portal.Desktop.service";

/// Whether a file dialog can open, from the environment `var` and the files that `exists`:
/// the XDG desktop portal (a session bus and the portal's service registered on it) or zenity
/// on the `PATH`. The error says what is missing.
pub fn probe(
    var: impl Fn(&str) -> Option<OsString>,
    exists: impl Fn(&Path) -> bool,
) -> Result<(), String> {
    let portal = session_bus(&var, &exists) && portal_registered(&var, &exists);
    let zenity = var("PATH")
        .is_some_and(|path| std::env::split_paths(&path).any(|dir| exists(&dir.join("zenity"))));
    if portal || zenity {
        return Ok(());
    }
    let bus = if session_bus(&var, &exists) {
        "no XDG desktop portal on the session bus"
    } else {
        "no D-Bus session bus for the XDG desktop portal"
    };
    Err(format!(
        "no file dialog on this desktop ({bus}, and no zenity)"
    ))
}

fn session_bus(var: &impl Fn(&str) -> Option<OsString>, exists: &impl Fn(&Path) -> bool) -> bool {
    var("DBUS_SESSION_BUS_ADDRESS").is_some_and(|a| !a.is_empty())
        || var("XDG_RUNTIME_DIR").is_some_and(|d| exists(&Path::new(&d).join("bus")))
}

/// Whether D-Bus can start the portal: its service file in one of the XDG data folders.
fn portal_registered(
    var: &impl Fn(&str) -> Option<OsString>,
    exists: &impl Fn(&Path) -> bool,
) -> bool {
    let system = var("XDG_DATA_DIRS")
        .filter(|d| !d.is_empty())
        .unwrap_or_else(|| "/usr/local/share:/usr/share".into());
    let home = var("XDG_DATA_HOME")
        .or_else(|| var("HOME").map(|h| Path::new(&h).join(".local/share").into_os_string()));
    let mut dirs: Vec<PathBuf> = std::env::split_paths(&system).collect();
    dirs.extend(home.map(PathBuf::from));
    dirs.iter().any(|d| exists(&d.join(PORTAL_SERVICE)))
}

#[cfg(not(target_arch = "wasm32"))]
fn toml_dialog(dir: Option<&Path>) -> rfd::FileDialog {
    let dialog = rfd::FileDialog::new().add_filter("SINAR environment", &["toml"]);
    match dir {
        Some(d) if d.is_dir() => dialog.set_directory(d),
        _ => dialog,
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl FileDialogs for NativeDialogs {
    fn open_environment(&mut self, dir: Option<&Path>) -> Option<PathBuf> {
        toml_dialog(dir)
            .set_title("Open an environment")
            .pick_file()
    }

    fn save_environment(&mut self, dir: Option<&Path>, name: &str) -> Option<PathBuf> {
        toml_dialog(dir)
            .set_title("Save the environment")
            .set_file_name(name)
            .save_file()
    }

    fn unavailable(&self) -> Option<&str> {
        self.missing.as_deref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn probed(vars: &[(&str, &str)], files: &[&str]) -> Result<(), String> {
        let vars: HashMap<String, OsString> = vars
            .iter()
            .map(|(k, v)| (k.to_string(), OsString::from(v)))
            .collect();
        let files: Vec<PathBuf> = files.iter().map(PathBuf::from).collect();
        probe(|k| vars.get(k).cloned(), |p| files.iter().any(|f| f == p))
    }

    #[test]
    fn without_a_bus_or_zenity_there_is_no_dialog() {
        let e = probed(&[("PATH", "/usr/bin:/bin")], &[]).unwrap_err();
        assert!(
            e.contains("no D-Bus session bus") && e.contains("no zenity"),
            "{e}"
        );
    }

    #[test]
    fn a_bus_without_the_portal_is_no_dialog_either() {
        let vars = [
            ("PATH", "/usr/bin"),
            ("DBUS_SESSION_BUS_ADDRESS", "unix:path=/b"),
        ];
        let e = probed(&vars, &[]).unwrap_err();
        assert!(
            e.contains("no XDG desktop portal on the session bus"),
            "{e}"
        );
    }

    #[test]
    fn the_portal_or_zenity_is_a_dialog() {
        let bus = ("XDG_RUNTIME_DIR", "/run/user/1");
        let portal = "/usr/share/dbus-1/services/org.freedesktop.portal.Desktop.service";
        assert!(probed(&[bus], &["/run/user/1/bus", portal]).is_ok());
        assert!(probed(&[("PATH", "/opt/z:/usr/bin")], &["/opt/z/zenity"]).is_ok());
        let home = [bus, ("HOME", "/home/u")];
        let user_portal =
            "/home/u/.local/share/dbus-1/services/org.freedesktop.portal.Desktop.service";
        assert!(probed(&home, &["/run/user/1/bus", user_portal]).is_ok());
    }
}
