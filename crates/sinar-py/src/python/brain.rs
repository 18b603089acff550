//! `sinar.Conar`: the neural controller, stepped from Python.

use super::errors::{sinar_error, value_error};
use super::seam::{Command, frame_from};
use conar::{ConarParams, Variant};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sinar_proto::{Command as ProtoCommand, SensorFrame};
use std::path::PathBuf;

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Conar>()
}

fn json_to_py<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// The parameters of `variant` with `params` laid over them: None, a dict of overrides (nested
/// as in a parameter file), or the path of a parameter file (which names its own variant).
fn params_from(variant: &str, params: Option<&Bound<'_, PyAny>>) -> PyResult<ConarParams> {
    let variant: Variant = variant.parse().map_err(value_error)?;
    let base = ConarParams::for_variant(variant);
    let Some(params) = params.filter(|p| !p.is_none()) else {
        return Ok(base);
    };
    if let Ok(path) = params.extract::<PathBuf>() {
        return ConarParams::load(&path).map_err(|e| sinar_error(e.to_string()));
    }
    if params.cast::<PyDict>().is_err() {
        return Err(value_error(
            "params must be None, a dict of overrides or a parameter file's path",
        ));
    }
    let json: String = params
        .py()
        .import("json")?
        .call_method1("dumps", (params,))?
        .extract()?;
    let overrides: toml::Table =
        serde_json::from_str(&json).map_err(|e| value_error(format!("params: {e}")))?;
    base.with_overrides(&overrides, "", "params")
        .map_err(|e| value_error(e.to_string()))
}

/// CONAR, the hierarchical neural controller (all three generations of the thesis): it
/// answers each frame of its robot with a command, learning as it goes.
///
/// `variant` is "original" (ch. 3), "punishment" (ch. 4) or "full" (ch. 5); `params` a dict of
/// overrides or a parameter file (docs/model.md); `seed` its random stream (`World.
/// controller_seeds` gives the one `sinar serve` offers).
#[pyclass(module = "sinar._sinar")]
pub struct Conar {
    brain: conar::Conar,
}

impl Conar {
    /// The controller's answer to `frame`.
    pub(crate) fn answer(&mut self, frame: &SensorFrame) -> Result<ProtoCommand, String> {
        self.brain.try_step(frame).map_err(|e| e.to_string())
    }
}

#[pymethods]
impl Conar {
    #[new]
    #[pyo3(signature = (variant="full", params=None, seed=0))]
    fn new(variant: &str, params: Option<&Bound<'_, PyAny>>, seed: u64) -> PyResult<Self> {
        let params = params_from(variant, params)?;
        let brain = conar::Conar::new(params, seed).map_err(|e| value_error(e.to_string()))?;
        Ok(Self { brain })
    }

    /// One iteration: the command for `frame` (a `sinar.Frame`, e.g. `World.frame(i)`, or a
    /// dict with `distances`, `colours` and `contact`). A malformed frame raises ValueError
    /// and teaches the controller nothing.
    fn step(&mut self, frame: &Bound<'_, PyAny>) -> PyResult<Command> {
        let frame = frame_from(frame)?;
        let inner = self.answer(&frame).map_err(value_error)?;
        Ok(Command { inner })
    }

    /// Everything the views show after the last step (winners, outputs, potentials, the
    /// reasoning control's figures, the run diagnostics), as a dict.
    fn introspect<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.brain.introspect())
            .map_err(|e| value_error(e.to_string()))?;
        json_to_py(py, &text)
    }

    /// The parameters in force, as a dict (the layout of a parameter file).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text =
            serde_json::to_string(self.brain.params()).map_err(|e| value_error(e.to_string()))?;
        json_to_py(py, &text)
    }

    /// Iterations stepped so far.
    #[getter]
    fn steps(&self) -> u64 {
        self.brain.steps()
    }

    /// Writes the whole state (weights, random stream, parameters) to `path`, atomically, in
    /// the format of `sinar connect --save`.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.brain
            .save(&path)
            .map_err(|e| sinar_error(e.to_string()))
    }

    /// A controller from a state file written by `save` (or `sinar connect --save`, or a
    /// run's `controller.json`); it goes on exactly as the saved one would have.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let brain = conar::Conar::load(&path).map_err(|e| sinar_error(e.to_string()))?;
        Ok(Self { brain })
    }

    /// The state as JSON text (what `save` writes).
    fn to_json(&self) -> String {
        self.brain.to_json()
    }

    /// A controller from `to_json`'s text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let brain =
            conar::Conar::from_json(text, "<string>").map_err(|e| sinar_error(e.to_string()))?;
        Ok(Self { brain })
    }

    /// Pickling and copying, through `to_json`'s state (what `save` writes).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let state = slf.borrow().brain.to_json();
        Ok((slf.get_type().getattr("from_json")?, (state,)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Conar(variant={:?}, steps={})",
            self.brain.params().variant.name(),
            self.brain.steps()
        )
    }
}
