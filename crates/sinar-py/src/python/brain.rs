//! `sinar.Conar`: the neural controller, stepped from Python.

use super::errors::{sinar_error, value_error};
use super::seam::{Command, frame_from};
use conar::{ConarParams, Variant};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sensorimotor::{Command as ProtoCommand, SensorFrame};
use std::path::PathBuf;

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Conar>()
}

fn json_to_py<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// A Python value of a parameter dict as TOML, or what is wrong with it, at `path`.
fn toml_value(value: &Bound<'_, PyAny>, path: &str) -> Result<toml::Value, String> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyString, PyTuple};
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(
            value.extract().map_err(|e: PyErr| e.to_string())?,
        ));
    }
    if value.is_instance_of::<PyInt>() {
        return value
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| format!("{path}: {value} is too large a number"));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(
            value.extract().map_err(|e: PyErr| e.to_string())?,
        ));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(
            value.extract().map_err(|e: PyErr| e.to_string())?,
        ));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        return toml_table(dict, path).map(toml::Value::Table);
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value
            .try_iter()
            .map_err(|e| e.to_string())?
            .enumerate()
            .map(|(i, item)| {
                let item = item.map_err(|e| e.to_string())?;
                toml_value(&item, &format!("{path}[{i}]"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(toml::Value::Array(items));
    }
    let kind = value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    Err(format!(
        "{path}: expected a number, a bool, a string, a list or a dict, got {kind}"
    ))
}

/// A dict of parameter overrides as a TOML table; errors name the key's path (`actuator.
/// learning_rate`).
fn toml_table(dict: &Bound<'_, PyDict>, prefix: &str) -> Result<toml::Table, String> {
    let mut table = toml::Table::new();
    for (key, value) in dict.iter() {
        let key: String = key
            .extract()
            .map_err(|_| format!("{prefix}: the keys must be strings, not {key}"))?;
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        table.insert(key, toml_value(&value, &path)?);
    }
    Ok(table)
}

/// Every leaf's path in `table` (`actuator.learning_rate`, ...).
fn leaf_paths(table: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            toml::Value::Table(inner) => leaf_paths(inner, &path, out),
            _ => out.push(path),
        }
    }
}

/// Why overridden parameters are refused beyond what `ConarParams::validate` checks: a value
/// outside the range the editors hold it to ([`conar::Bounded`]: learning rates and their
/// decays in [0, 1], the initial degrees of activity within their bounds), or a turn below 0.
/// λ(0) may lie below λ's bounds, as experiments set it on purpose (λ is clamped at its first
/// growth).
fn out_of_bounds(params: &ConarParams, overridden: &[String]) -> Vec<String> {
    let given = |path: &str| {
        overridden
            .iter()
            .any(|o| o == path || path.starts_with(&format!("{o}.")))
    };
    let mut problems: Vec<String> = params
        .out_of_bounds()
        .into_iter()
        .filter(|b| b.path != "monotony.lambda_initial" && given(b.path))
        .map(|b| b.to_string())
        .collect();
    for (path, value) in [
        ("actuator.max_turn_deg", params.actuator.max_turn_deg),
        (
            "reflex.random_extra_max_deg",
            params.reflex.random_extra_max_deg,
        ),
    ] {
        if given(path) && value < 0.0 {
            problems.push(format!(
                "{path} = {value} is a turn, and may not be negative"
            ));
        }
    }
    problems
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
    let Ok(dict) = params.cast::<PyDict>() else {
        return Err(value_error(
            "params must be None, a dict of overrides or a parameter file's path",
        ));
    };
    let overrides = toml_table(dict, "").map_err(|e| value_error(format!("params: {e}")))?;
    let params = base
        .with_overrides(&overrides, "", "params")
        .map_err(|e| match e {
            conar::ParamError::Field(toml_locate::LocatedError { field, message, .. }) => {
                value_error(format!("params: {field}: {message}"))
            }
            other => value_error(other.to_string()),
        })?;
    let mut overridden = Vec::new();
    leaf_paths(&overrides, "", &mut overridden);
    let problems = out_of_bounds(&params, &overridden);
    if !problems.is_empty() {
        return Err(value_error(format!("params: {}", problems.join("; "))));
    }
    Ok(params)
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
