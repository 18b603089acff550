//! The page: the same app in a browser canvas (eframe's web runner, WebGL through glow),
//! stepped on the page's one thread within the same per-frame budget as the window's
//! ([`crate::sim::Sim::adapt_budget`]).
//!
//! What differs from the window is only what a page has instead of a desktop: files are kept
//! in memory ([`crate::disk`]); Open… clicks the page's file input (`#sinar-open`), whose file
//! is read here and opened; saves are downloads; the room being edited is kept in the
//! address's fragment (`#room=`, its TOML deflated, in base64url), so that a link opens it.
//! `#env=NAME` opens a bundled environment instead.
//!
//! A few functions are exported to the page's JavaScript (`window.sinar` in `index.html`) so
//! that a test in a browser can read the app: the iteration, the frames drawn, the document's
//! name and the status line.

use crate::app::SinarApp;
use crate::dialogs::FileDialogs;
use crate::files::FileRequest;
use crate::options::Options;
use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// The ids of the page's canvas and file input (`index.html`).
const CANVAS: &str = "sinar-canvas";
const FILE_INPUT: &str = "sinar-open";
/// The room of a link is opened under this file name.
const LINKED_ROOM: &str = "linked-room.toml";
/// The room's text in a fragment inflates to this much at most (a malformed or hostile link
/// must not exhaust the page's memory).
const FRAGMENT_LIMIT: usize = 1 << 20;
/// The environment opened without a fragment.
const DEFAULT_ENVIRONMENT: &str = "environments/diverse.toml";

/// What the page's JavaScript can read of the app, as of the last frame.
#[derive(Clone, Default)]
struct Probe {
    iteration: u64,
    frames: u64,
    rate: f64,
    document: String,
    status: String,
}

thread_local! {
    /// Files picked in the file input, read and waiting for the next frame to open them.
    static PICKED: RefCell<Vec<(String, Result<String, String>)>> = const { RefCell::new(Vec::new()) };
    static CONTEXT: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
    static PROBE: RefCell<Option<Probe>> = const { RefCell::new(None) };
}

fn probe<T>(read: impl FnOnce(&Probe) -> T) -> Option<T> {
    PROBE.with(|p| p.borrow().as_ref().map(read))
}

/// The run's iteration (0 without a run; -1 before the app's first frame).
#[wasm_bindgen]
pub fn sinar_iteration() -> f64 {
    probe(|p| p.iteration as f64).unwrap_or(-1.0)
}

/// Frames drawn since the page opened.
#[wasm_bindgen]
pub fn sinar_frames() -> f64 {
    probe(|p| p.frames as f64).unwrap_or(0.0)
}

/// Iterations per second, as the simulation bar shows it.
#[wasm_bindgen]
pub fn sinar_rate() -> f64 {
    probe(|p| p.rate).unwrap_or(0.0)
}

/// The document's environment name.
#[wasm_bindgen]
pub fn sinar_document() -> String {
    probe(|p| p.document.clone()).unwrap_or_default()
}

/// The status line: the error shown, or else the last line of news.
#[wasm_bindgen]
pub fn sinar_status() -> String {
    probe(|p| p.status.clone()).unwrap_or_default()
}

/// The fingerprint of the app's run of the page's file `environment` (a bundled one is
/// `environments/NAME.toml`) after `iterations` ([`crate::fingerprint`]); it runs at once, on
/// the page's thread.
#[wasm_bindgen]
pub fn sinar_fingerprint(environment: &str, iterations: f64) -> Result<String, JsValue> {
    crate::fingerprint::of_run(Path::new(environment), iterations as u64)
        .map_err(|e| JsValue::from_str(&e))
}

/// Starts the app in the page's canvas once the module is loaded.
#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    listen_to_file_input()?;
    wasm_bindgen_futures::spawn_local(async {
        if let Err(e) = run().await {
            web_sys::console::error_1(&e);
        }
    });
    Ok(())
}

fn document() -> Result<web_sys::Document, JsValue> {
    web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| JsValue::from_str("no document"))
}

async fn run() -> Result<(), JsValue> {
    let canvas: web_sys::HtmlCanvasElement = document()?
        .get_element_by_id(CANVAS)
        .ok_or_else(|| JsValue::from_str("the page has no canvas #sinar-canvas"))?
        .dyn_into()?;
    let options = eframe::WebOptions {
        // As in the window: no gradients to smooth, and noise costs at every pixel.
        dithering: false,
        ..Default::default()
    };
    eframe::WebRunner::new()
        .start(
            canvas,
            options,
            Box::new(|cc| {
                cc.egui_ctx.set_visuals(egui::Visuals::light());
                CONTEXT.with(|c| *c.borrow_mut() = Some(cc.egui_ctx.clone()));
                Ok(Box::new(PageApp::new()))
            }),
        )
        .await
}

/// The app with what the page adds around it.
struct PageApp {
    app: SinarApp,
    frames: u64,
    /// The room last written into the address's fragment, and when (the UI's clock).
    fragment: String,
    fragment_at: f64,
}

impl PageApp {
    fn new() -> Self {
        let hash = web_sys::window()
            .and_then(|w| w.location().hash().ok())
            .unwrap_or_default();
        let (environment, problem) = match initial_room(&hash) {
            Ok(path) => (path, None),
            Err(e) => (PathBuf::from(DEFAULT_ENVIRONMENT), Some(e)),
        };
        let mut app = SinarApp::new(Options {
            environment: Some(environment),
            environments_dir: PathBuf::from("environments"),
            ..Default::default()
        });
        app.files.dialogs = Box::new(PageDialogs);
        if let Some(e) = problem {
            app.status.fail(e);
        }
        Self {
            app,
            frames: 0,
            fragment: hash,
            fragment_at: f64::NEG_INFINITY,
        }
    }

    /// Opens the files picked in the file input since the last frame.
    fn open_picked(&mut self) {
        for (name, text) in PICKED.with(|p| std::mem::take(&mut *p.borrow_mut())) {
            match text {
                Ok(text) => {
                    let path = PathBuf::from(name);
                    crate::disk::insert(&path, text);
                    self.app.file_request(FileRequest::Open(path));
                }
                Err(e) => self.app.status.fail(format!("not opened: {name}: {e}")),
            }
        }
    }

    /// Keeps the document's room in the address's fragment (once a second at most: it is
    /// written out and deflated).
    fn keep_room_in_address(&mut self, now: f64) {
        if now - self.fragment_at < 1.0 {
            return;
        }
        self.fragment_at = now;
        let Ok(env) = self.app.editor.doc.build() else {
            return;
        };
        let fragment = room_fragment(&env.to_toml_string());
        if fragment == self.fragment {
            return;
        }
        let replaced = web_sys::window()
            .and_then(|w| w.history().ok())
            .map(|h| h.replace_state_with_url(&JsValue::NULL, "", Some(&fragment)));
        if matches!(replaced, Some(Ok(()))) {
            self.fragment = fragment;
        }
    }

    fn publish(&self) {
        let app = &self.app;
        let sim = app.run.sim.as_ref();
        let probe = Probe {
            iteration: sim.map_or(0, |s| s.iteration()),
            frames: self.frames,
            rate: sim.map_or(0.0, |s| s.rate),
            document: app.editor.doc.name().to_string(),
            status: app
                .status
                .error
                .clone()
                .unwrap_or_else(|| app.status.line.clone()),
        };
        PROBE.with(|p| *p.borrow_mut() = Some(probe));
    }
}

impl eframe::App for PageApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.open_picked();
        self.app.show(ui);
        self.frames += 1;
        let now = ui.input(|i| i.time);
        self.keep_room_in_address(now);
        self.publish();
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        eframe::App::clear_color(&self.app, visuals)
    }
}

/// The page's "dialogs": Open… clicks the file input (its file arrives in a later frame);
/// Save as… downloads under the name the app proposes, the browser asking where if it is set
/// to.
struct PageDialogs;

impl FileDialogs for PageDialogs {
    fn open_environment(&mut self, _dir: Option<&Path>) -> Option<PathBuf> {
        let input = document()
            .ok()
            .and_then(|d| d.get_element_by_id(FILE_INPUT))
            .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok());
        if let Some(input) = input {
            input.click();
        }
        None
    }

    fn save_environment(&mut self, _dir: Option<&Path>, name: &str) -> Option<PathBuf> {
        Some(PathBuf::from(name))
    }
}

/// Reads each file picked in the file input and hands it to the next frame.
fn listen_to_file_input() -> Result<(), JsValue> {
    let Some(element) = document()?.get_element_by_id(FILE_INPUT) else {
        return Ok(());
    };
    let input: web_sys::HtmlInputElement = element.dyn_into()?;
    let picked = input.clone();
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(file) = picked.files().and_then(|f| f.get(0)) else {
            return;
        };
        // Picking the same file again is a change too.
        picked.set_value("");
        wasm_bindgen_futures::spawn_local(async move {
            let text = wasm_bindgen_futures::JsFuture::from(file.text())
                .await
                .map_err(|e| format!("cannot read the file: {e:?}"))
                .and_then(|t| t.as_string().ok_or_else(|| "not a text file".to_string()));
            PICKED.with(|p| p.borrow_mut().push((file.name(), text)));
            CONTEXT.with(|c| {
                if let Some(ctx) = c.borrow().as_ref() {
                    ctx.request_repaint();
                }
            });
        });
    });
    input.add_event_listener_with_callback("change", on_change.as_ref().unchecked_ref())?;
    // The listener lives as long as the page.
    on_change.forget();
    Ok(())
}

/// The file the page opens first: the room in the fragment (`#room=`), a bundled environment
/// (`#env=NAME`), or the default one. A fragment that cannot be read is said, and the default
/// opened.
fn initial_room(hash: &str) -> Result<PathBuf, String> {
    let hash = hash.trim_start_matches('#');
    if let Some(name) = hash.strip_prefix("env=") {
        let path = PathBuf::from(format!("environments/{name}.toml"));
        return match crate::disk::is_file(&path) {
            true => Ok(path),
            false => Err(format!("the link names no bundled environment `{name}`")),
        };
    }
    let Some(code) = hash.strip_prefix("room=") else {
        return Ok(PathBuf::from(DEFAULT_ENVIRONMENT));
    };
    let text = room_from_fragment(code).map_err(|e| format!("the link's room: {e}"))?;
    let path = PathBuf::from(LINKED_ROOM);
    crate::disk::insert(&path, text);
    Ok(path)
}

/// `#room=` and the room's TOML, deflated, in base64url.
pub fn room_fragment(toml: &str) -> String {
    let deflated = miniz_oxide::deflate::compress_to_vec(toml.as_bytes(), 9);
    format!("#room={}", URL_SAFE_NO_PAD.encode(deflated))
}

/// The room's TOML from the code after `#room=`.
pub fn room_from_fragment(code: &str) -> Result<String, String> {
    let deflated = URL_SAFE_NO_PAD
        .decode(code.trim())
        .map_err(|e| format!("not base64url: {e}"))?;
    let bytes = miniz_oxide::inflate::decompress_to_vec_with_limit(&deflated, FRAGMENT_LIMIT)
        .map_err(|e| format!("cannot inflate it: {e}"))?;
    String::from_utf8(bytes).map_err(|_| "not UTF-8 text".to_string())
}
