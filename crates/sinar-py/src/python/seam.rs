//! `sinar.Command` and `sinar.Frame`: what crosses the seam between a world and a controller.

use super::errors::value_error;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sensorimotor::{Command as ProtoCommand, Contact, ContactKind, SensorFrame};

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Frame>()?;
    m.add_class::<Command>()?;
    Ok(())
}

/// What a robot's controller tells it: a direction adjustment in degrees (counter-clockwise,
/// a left turn, positive), a velocity adjustment, and whether it detected a monotony.
#[pyclass(module = "sinar._sinar", frozen, eq, from_py_object)]
#[derive(Clone, Copy, PartialEq)]
pub struct Command {
    pub(crate) inner: ProtoCommand,
}

#[pymethods]
impl Command {
    #[new]
    #[pyo3(signature = (direction_deg=0.0, velocity_delta=0.0, monotony=false))]
    fn new(direction_deg: f64, velocity_delta: f64, monotony: bool) -> Self {
        Self {
            inner: ProtoCommand {
                direction_deg,
                velocity_delta,
                monotony,
            },
        }
    }

    #[getter]
    fn direction_deg(&self) -> f64 {
        self.inner.direction_deg
    }

    #[getter]
    fn velocity_delta(&self) -> f64 {
        self.inner.velocity_delta
    }

    #[getter]
    fn monotony(&self) -> bool {
        self.inner.monotony
    }

    fn __repr__(&self) -> String {
        format!(
            "Command(direction_deg={}, velocity_delta={}, monotony={})",
            self.inner.direction_deg,
            self.inner.velocity_delta,
            if self.inner.monotony { "True" } else { "False" }
        )
    }
}

/// What one robot senses at the end of an iteration: distance and colour readings in [0, 1],
/// one per ray (ray 0 on the robot's right), and the contact, if any.
#[pyclass(module = "sinar._sinar", frozen)]
pub struct Frame {
    pub(crate) inner: SensorFrame,
}

#[pymethods]
impl Frame {
    /// A frame from readings (for a controller fed from elsewhere); `contact` is None or
    /// (kind, sensor) with kind "attractive" or "repulsive" and sensor an index or None.
    #[new]
    #[pyo3(signature = (distances, colours, contact=None, iteration=0))]
    fn new(
        distances: Vec<f64>,
        colours: Vec<f64>,
        contact: Option<(String, Option<usize>)>,
        iteration: u64,
    ) -> PyResult<Self> {
        let contact = match contact {
            None => None,
            Some((kind, sensor)) => Some(Contact {
                kind: match kind.as_str() {
                    "attractive" => ContactKind::Attractive,
                    "repulsive" => ContactKind::Repulsive,
                    other => {
                        return Err(value_error(format!(
                            "contact kind `{other}` is neither attractive nor repulsive"
                        )));
                    }
                },
                sensor,
            }),
        };
        let inner = SensorFrame {
            iteration,
            distances,
            colours,
            contact,
        };
        inner.validate().map_err(|e| value_error(e.to_string()))?;
        Ok(Self { inner })
    }

    #[getter]
    fn iteration(&self) -> u64 {
        self.inner.iteration
    }

    #[getter]
    fn distances<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.distances)
    }

    #[getter]
    fn colours<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.colours)
    }

    /// None, or (kind, sensor): "attractive" or "repulsive", and the contact sensor (None
    /// behind the robot).
    #[getter]
    fn contact(&self) -> Option<(&'static str, Option<usize>)> {
        self.inner.contact.map(|c| (kind_name(c.kind), c.sensor))
    }

    /// The contact sensors' readings: +1 where a target is touched, −1 where a collision is
    /// felt, 0 elsewhere.
    #[getter]
    fn contacts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i8>> {
        contact_row(&self.inner).into_pyarray(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "Frame(iteration={}, sensors={}, contact={:?})",
            self.inner.iteration,
            self.inner.sensor_count(),
            self.contact()
        )
    }
}

fn kind_name(kind: ContactKind) -> &'static str {
    match kind {
        ContactKind::Attractive => "attractive",
        ContactKind::Repulsive => "repulsive",
    }
}

pub(super) fn contact_row(frame: &SensorFrame) -> Vec<i8> {
    (0..frame.sensor_count())
        .map(|s| crate::observation::contact_reading(frame.contact, s) as i8)
        .collect()
}

/// A frame from a `Frame` or a mapping with `distances`, `colours` and optionally `contact`
/// and `iteration`.
pub(super) fn frame_from(obj: &Bound<'_, PyAny>) -> PyResult<SensorFrame> {
    if let Ok(frame) = obj.cast::<Frame>() {
        return Ok(frame.get().inner.clone());
    }
    let dict = obj.cast::<PyDict>().map_err(|_| {
        value_error("a frame is a sinar.Frame or a dict with distances and colours")
    })?;
    let field = |name: &str| -> PyResult<Bound<'_, PyAny>> {
        dict.get_item(name)?
            .ok_or_else(|| value_error(format!("the frame has no `{name}`")))
    };
    let contact = match dict.get_item("contact")? {
        Some(c) if !c.is_none() => Some(c.extract::<(String, Option<usize>)>()?),
        _ => None,
    };
    let iteration = match dict.get_item("iteration")? {
        Some(i) => i.extract()?,
        None => 0,
    };
    let frame = Frame::new(
        field("distances")?.extract()?,
        field("colours")?.extract()?,
        contact,
        iteration,
    )?;
    Ok(frame.inner)
}
