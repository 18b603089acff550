//! `sinar.World`.

use super::brain::Conar;
use super::errors::{sinar_error, value_error};
use super::seam::{Command, Frame, contact_row};
use crate::driven::{DrivenState, DrivenWorld, load_environment};
use crate::given::{Asked, Order};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sensorimotor::{Command as ProtoCommand, SensorFrame};
use sinar_session::EnvironmentRun;
use sinar_session::RunEvent;
use std::path::PathBuf;

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<World>()
}

/// An environment file's path or its TOML text.
pub(super) fn environment_spec(env: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(path) = env.extract::<PathBuf>() {
        return Ok(path.to_string_lossy().into_owned());
    }
    env.extract::<String>()
        .map_err(|_| value_error("env must be a path or the TOML text of an environment"))
}

/// A `sinar.Conar` passed to `World.step`, asked by the session for its robot's command.
struct AskedConar(Py<Conar>);

impl Asked for AskedConar {
    fn answer(&mut self, frame: &SensorFrame) -> Result<ProtoCommand, String> {
        Python::attach(|py| {
            let mut brain = self
                .0
                .bind(py)
                .try_borrow_mut()
                .map_err(|e| e.to_string())?;
            brain.answer(frame)
        })
    }
}

/// What one item of `World.step`'s commands asks for.
fn order(item: &Bound<'_, PyAny>, robot: usize) -> PyResult<Order> {
    if let Ok(brain) = item.cast::<Conar>() {
        return Ok(Order::Asked(Box::new(AskedConar(brain.clone().unbind()))));
    }
    if let Ok(command) = item.cast::<Command>() {
        return Ok(Order::Given(command.get().inner));
    }
    if let Ok(direction) = item.extract::<f64>() {
        return Ok(Order::Given(ProtoCommand::turn(direction)));
    }
    if let Ok((direction, velocity)) = item.extract::<(f64, f64)>() {
        return Ok(Order::Given(ProtoCommand {
            direction_deg: direction,
            velocity_delta: velocity,
            monotony: false,
        }));
    }
    if let Ok(pair) = item.extract::<Vec<f64>>()
        && let [direction, velocity] = pair[..]
    {
        return Ok(Order::Given(ProtoCommand {
            direction_deg: direction,
            velocity_delta: velocity,
            monotony: false,
        }));
    }
    Err(value_error(format!(
        "command {robot}: expected a sinar.Command, a sinar.Conar, a direction in degrees or \
         (direction, velocity), got {}",
        item.get_type().name()?
    )))
}

/// Refuses a controller given for two robots (or in use elsewhere), as borrowing every one at
/// once does, before anything moves: the session asks them one after another, and would
/// otherwise step such a controller twice in one iteration.
fn each_controller_once(items: &[Bound<'_, PyAny>]) -> PyResult<()> {
    let _held = items
        .iter()
        .filter_map(|item| item.cast::<Conar>().ok())
        .map(|brain| brain.try_borrow_mut())
        .collect::<Result<Vec<_>, _>>()?;
    Ok(())
}

pub(super) fn events_list<'py>(
    py: Python<'py>,
    events: &[RunEvent],
) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for e in events {
        let d = PyDict::new(py);
        d.set_item("iteration", e.iteration)?;
        d.set_item("robot", e.robot)?;
        d.set_item("kind", e.kind.as_str())?;
        d.set_item("x", e.x)?;
        d.set_item("y", e.y)?;
        list.append(d)?;
    }
    Ok(list)
}

pub(super) fn rgb_array<'py>(
    py: Python<'py>,
    world: &sinar_world::World,
    scale: f64,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let (h, w, bytes) = crate::render::rgb(world, scale).map_err(value_error)?;
    bytes.into_pyarray(py).reshape([h, w, 3])
}

/// A SINAR world whose robots you drive: each `step` takes one command per robot (or a
/// `sinar.Conar`, which answers its robot's frame), and the world moves them, senses, and
/// reports the iteration's events, through the same session as `sinar run`.
///
/// The robots stand at the environment's start poses in turn (or those named), and the world's
/// random stream is derived from `seed` as `sinar serve --seed` derives it, with the phase name
/// the file's stem unless `phase` names it.
#[pyclass(module = "sinar._sinar")]
pub struct World {
    driven: DrivenWorld,
}

#[pymethods]
impl World {
    #[new]
    #[pyo3(signature = (env, seed=1, robots=1, start_poses=None, phase=None))]
    fn new(
        env: &Bound<'_, PyAny>,
        seed: u64,
        robots: usize,
        start_poses: Option<Vec<String>>,
        phase: Option<String>,
    ) -> PyResult<Self> {
        let spec = environment_spec(env)?;
        let (environment, source) = load_environment(&spec).map_err(sinar_error)?;
        let phase = phase.unwrap_or_else(|| EnvironmentRun::default_phase(&source.name));
        let driven = DrivenWorld::new(
            environment,
            &source,
            &phase,
            seed,
            &start_poses.unwrap_or_default(),
            robots,
        )
        .map_err(sinar_error)?;
        Ok(Self { driven })
    }

    /// Back to iteration 0 at the start poses, the random stream from `seed` (or the first).
    #[pyo3(signature = (seed=None))]
    fn reset(&mut self, seed: Option<u64>) -> PyResult<()> {
        self.driven.reset(seed).map_err(sinar_error)
    }

    /// One iteration: `commands` holds one entry per robot, each a `Command`, a direction in
    /// degrees, a (direction, velocity) pair, or a `Conar` that answers its robot's frame (a
    /// 1-D or N×2 array works too). Returns the iteration's events. Bad commands raise
    /// ValueError before anything moves or any controller learns.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        commands: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyList>> {
        let items: Vec<Bound<'py, PyAny>> = commands
            .try_iter()
            .map_err(|_| value_error("commands must be a sequence, one per robot"))?
            .collect::<PyResult<_>>()?;
        let orders: Vec<Order> = items
            .iter()
            .enumerate()
            .map(|(i, item)| order(item, i))
            .collect::<PyResult<_>>()?;
        each_controller_once(&items)?;
        let events = self
            .driven
            .step_orders(orders)
            .map_err(|e| value_error(e.to_string()))?;
        events_list(py, events)
    }

    /// The latest frames as arrays: `distances`, `colours` (robots × rays, floats in [0, 1]),
    /// `contacts` (robots × rays: +1 a target's touch, −1 a collision, 0 none), `pose`
    /// (robots × 3: x, y, heading in degrees) and `iteration`.
    #[getter]
    fn frames<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let world = self.driven.session().world();
        let frames = world.frames();
        let (r, n) = (frames.len(), world.robot_params().rays);
        let flat = |f: &dyn Fn(&SensorFrame) -> &[f64]| -> Vec<f64> {
            frames.iter().flat_map(|fr| f(fr).iter().copied()).collect()
        };
        let to2 = |v: Vec<f64>, cols: usize| -> PyResult<Bound<'py, PyArray2<f64>>> {
            Ok(Array2::from_shape_vec((r, cols), v)
                .map_err(|e| value_error(e.to_string()))?
                .into_pyarray(py))
        };
        let d = PyDict::new(py);
        d.set_item("distances", to2(flat(&|f| &f.distances), n)?)?;
        d.set_item("colours", to2(flat(&|f| &f.colours), n)?)?;
        let contacts: Vec<i8> = frames.iter().flat_map(contact_row).collect();
        d.set_item(
            "contacts",
            Array2::from_shape_vec((r, n), contacts)
                .map_err(|e| value_error(e.to_string()))?
                .into_pyarray(py),
        )?;
        let poses: Vec<f64> = world
            .robots()
            .iter()
            .flat_map(|rb| [rb.pose.x, rb.pose.y, rb.pose.heading_deg])
            .collect();
        d.set_item("pose", to2(poses, 3)?)?;
        d.set_item("iteration", world.iteration())?;
        Ok(d)
    }

    /// Robot `robot`'s latest frame, for a controller (`Conar.step`).
    fn frame(&self, robot: usize) -> PyResult<Frame> {
        self.driven
            .session()
            .world()
            .frames()
            .get(robot)
            .map(|f| Frame { inner: f.clone() })
            .ok_or_else(|| value_error(format!("there is no robot {robot}")))
    }

    /// The last iteration's events (contacts, captures, monotonies), as `step` returned them.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        events_list(py, self.driven.session().events())
    }

    /// The world as it is now, as an RGB picture (height × width × 3, uint8).
    #[pyo3(signature = (scale=3.0))]
    fn render<'py>(&self, py: Python<'py>, scale: f64) -> PyResult<Bound<'py, PyArray3<u8>>> {
        rgb_array(py, self.driven.session().world(), scale)
    }

    /// Iterations made since the start (or the last reset).
    #[getter]
    fn iteration(&self) -> u64 {
        self.driven.session().iteration()
    }

    /// The number of robots.
    #[getter]
    fn robots(&self) -> usize {
        self.driven.session().world().robots().len()
    }

    /// The rays' angles relative to the heading, degrees, ray 0 first (on the right).
    #[getter]
    fn sensor_angles_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.driven.session().world().sensor_angles_deg())
    }

    /// The room's width and height.
    #[getter]
    fn size(&self) -> (f64, f64) {
        let [w, h] = self.driven.session().world().size();
        (w, h)
    }

    /// The seed `sinar serve` offers each robot's controller for this world's seed.
    #[getter]
    fn controller_seeds(&self) -> Vec<u64> {
        self.driven.controller_seeds()
    }

    /// The environment's name.
    #[getter]
    fn name(&self) -> String {
        self.driven.environment().name().to_string()
    }

    /// Pickling and copying: the world's state (its environment's text, how it was made, the
    /// commands since its last reset), which `_from_state` replays into the same world.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let state = serde_json::to_string(&slf.borrow().driven.state())
            .map_err(|e| value_error(e.to_string()))?;
        Ok((slf.get_type().getattr("_from_state")?, (state,)))
    }

    /// The world `__reduce__`'s state was taken from, as it was then.
    #[staticmethod]
    fn _from_state(state: &str) -> PyResult<Self> {
        let state: DrivenState = serde_json::from_str(state)
            .map_err(|e| value_error(format!("not a sinar.World's state: {e}")))?;
        let driven = DrivenWorld::restore(&state).map_err(sinar_error)?;
        Ok(Self { driven })
    }

    fn __repr__(&self) -> String {
        let world = self.driven.session().world();
        format!(
            "World({:?}, robots={}, iteration={})",
            self.driven.environment().name(),
            world.robots().len(),
            world.iteration()
        )
    }
}
