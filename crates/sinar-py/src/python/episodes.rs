//! The Rust side of `sinar.gym` and `sinar.pettingzoo`: one episode (`Episode`), and many
//! one-robot episodes stepped in parallel in one call (`VecEpisodes`), without the
//! interpreter's lock.

use super::errors::{sinar_error, value_error};
use super::world::{environment_spec, rgb_array};
use crate::driven::{EnvironmentSource, load_environment};
use crate::episode::{self, Action, EpisodeConfig, EpisodeState, RewardKey, Rewards, StepOutputs};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::{Deserialize, Serialize};
use sinar_world::Environment;
use std::sync::Arc;

/// The pickled state of an `Episode` (or, with several, of a `VecEpisodes`): the environment's
/// text, the configuration, and each episode's stream and actions since it began.
#[derive(Serialize, Deserialize)]
struct EpisodesState {
    source: EnvironmentSource,
    config: EpisodeConfig,
    episodes: Vec<EpisodeState>,
    ended: Vec<bool>,
}

impl EpisodesState {
    fn of(source: &EnvironmentSource, episodes: &[episode::Episode], ended: &[bool]) -> Self {
        Self {
            source: source.clone(),
            config: episodes[0].config().as_ref().clone(),
            episodes: episodes.iter().map(episode::Episode::state).collect(),
            ended: ended.to_vec(),
        }
    }

    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(self).map_err(|e| value_error(e.to_string()))
    }

    /// The episodes the state was taken from, as they were then.
    fn restore(text: &str) -> PyResult<(EnvironmentSource, Vec<episode::Episode>, Vec<bool>)> {
        let state: EpisodesState = serde_json::from_str(text)
            .map_err(|e| value_error(format!("not a sinar episode's state: {e}")))?;
        let env = Arc::new(state.source.environment().map_err(sinar_error)?);
        let config = Arc::new(state.config);
        let episodes = state
            .episodes
            .iter()
            .map(|s| episode::Episode::restore(env.clone(), config.clone(), s))
            .collect::<Result<Vec<_>, _>>()
            .map_err(sinar_error)?;
        if episodes.is_empty() || state.ended.len() != episodes.len() {
            return Err(value_error("not a sinar episode's state: no episodes"));
        }
        Ok((state.source, episodes, state.ended))
    }
}

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Episode>()?;
    m.add_class::<VecEpisodes>()?;
    m.add_function(pyo3::wrap_pyfunction!(start_pose_names, m)?)?;
    Ok(())
}

/// The names of an environment's start poses, in the file's order.
#[pyfunction]
fn start_pose_names(env: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    let (environment, _) = load_environment(&environment_spec(env)?).map_err(sinar_error)?;
    Ok(environment
        .start_poses()
        .iter()
        .map(|s| s.name.clone())
        .collect())
}

fn rewards_from(rewards: Option<&Bound<'_, PyDict>>) -> PyResult<Rewards> {
    let mut r = Rewards::default();
    let Some(rewards) = rewards else {
        return Ok(r);
    };
    for (key, value) in rewards.iter() {
        let key: String = key.extract()?;
        let value: f64 = value.extract()?;
        if !value.is_finite() {
            return Err(value_error(format!(
                "reward `{key}` is {value}, not a finite number"
            )));
        }
        let key: RewardKey = key.parse().map_err(value_error)?;
        *r.value_mut(key) = value;
    }
    Ok(r)
}

#[allow(clippy::too_many_arguments)]
fn setup(
    env: &Bound<'_, PyAny>,
    robots: usize,
    max_steps: u64,
    rewards: Option<&Bound<'_, PyDict>>,
    start_poses: Option<Vec<String>>,
    max_turn_deg: f64,
    max_velocity_delta: f64,
) -> PyResult<(Arc<Environment>, Arc<EpisodeConfig>, EnvironmentSource)> {
    if max_steps == 0 {
        return Err(value_error("max_steps must be at least 1"));
    }
    for (name, v) in [
        ("max_turn_deg", max_turn_deg),
        ("max_velocity_delta", max_velocity_delta),
    ] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(value_error(format!(
                "{name} must be a non-negative number, not {v}"
            )));
        }
    }
    let (environment, source) = load_environment(&environment_spec(env)?).map_err(sinar_error)?;
    let config = EpisodeConfig {
        robots,
        max_steps,
        rewards: rewards_from(rewards)?,
        start_poses: start_poses.unwrap_or_default(),
        max_turn_deg,
        max_velocity_delta,
    };
    Ok((Arc::new(environment), Arc::new(config), source))
}

/// Actions as rows of (direction, velocity); a one-column array is directions alone.
fn actions_from(actions: &PyReadonlyArray2<'_, f64>, rows: usize) -> PyResult<Vec<Action>> {
    let shape = actions.shape();
    if shape[0] != rows || !(shape[1] == 1 || shape[1] == 2) {
        return Err(value_error(format!(
            "actions must have shape ({rows}, 1) or ({rows}, 2), not {shape:?}"
        )));
    }
    let view = actions.as_array();
    Ok(view
        .rows()
        .into_iter()
        .map(|row| [row[0], if row.len() > 1 { row[1] } else { 0.0 }])
        .collect())
}

fn observations<'py>(
    py: Python<'py>,
    rows: usize,
    len: usize,
    data: Vec<f32>,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    Ok(Array2::from_shape_vec((rows, len), data)
        .map_err(|e| value_error(e.to_string()))?
        .into_pyarray(py))
}

/// What `Episode.step` returns: observations, rewards, truncated.
type EpisodeStep<'py> = (Bound<'py, PyArray2<f32>>, Bound<'py, PyArray1<f64>>, bool);

/// One episode of one or several robots (the single Gymnasium environment, the PettingZoo
/// one).
#[pyclass(module = "sinar._sinar")]
pub struct Episode {
    episode: episode::Episode,
    source: EnvironmentSource,
}

#[pymethods]
impl Episode {
    #[new]
    #[pyo3(signature = (env, seed=0, robots=1, max_steps=1000, rewards=None, start_poses=None, max_turn_deg=15.0, max_velocity_delta=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        env: &Bound<'_, PyAny>,
        seed: u64,
        robots: usize,
        max_steps: u64,
        rewards: Option<&Bound<'_, PyDict>>,
        start_poses: Option<Vec<String>>,
        max_turn_deg: f64,
        max_velocity_delta: f64,
    ) -> PyResult<Self> {
        let (env, config, source) = setup(
            env,
            robots,
            max_steps,
            rewards,
            start_poses,
            max_turn_deg,
            max_velocity_delta,
        )?;
        let episode = episode::Episode::new(env, config, seed).map_err(sinar_error)?;
        Ok(Self { episode, source })
    }

    /// Pickling and copying: the episode's state, which `_from_state` replays.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let this = slf.borrow();
        let state = EpisodesState::of(&this.source, std::slice::from_ref(&this.episode), &[false]);
        Ok((slf.get_type().getattr("_from_state")?, (state.to_json()?,)))
    }

    /// The episode `__reduce__`'s state was taken from, as it was then.
    #[staticmethod]
    fn _from_state(state: &str) -> PyResult<Self> {
        let (source, mut episodes, _) = EpisodesState::restore(state)?;
        if episodes.len() != 1 {
            return Err(value_error("not a sinar.Episode's state: several episodes"));
        }
        Ok(Self {
            episode: episodes.remove(0),
            source,
        })
    }

    /// Readings in one robot's observation.
    #[getter]
    fn observation_len(&self) -> usize {
        self.episode.observation_len()
    }

    #[getter]
    fn robots(&self) -> usize {
        self.episode.session().world().robots().len()
    }

    #[getter]
    fn steps(&self) -> u64 {
        self.episode.steps()
    }

    /// A new episode (from `seed`, or the episode stream so far); the robots' observations.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.episode.reset(seed).map_err(sinar_error)?;
        self.observe(py)
    }

    /// Every robot's observation (robots × readings).
    fn observe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (rows, len) = (self.robots(), self.observation_len());
        let mut data = vec![0.0f32; rows * len];
        for (robot, chunk) in data.chunks_mut(len).enumerate() {
            self.episode.observe(robot, chunk);
        }
        observations(py, rows, len, data)
    }

    /// One step with one action row per robot; returns (observations, rewards, truncated).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<EpisodeStep<'py>> {
        let rows = self.robots();
        let actions = actions_from(&actions, rows)?;
        let mut rewards = vec![0.0; rows];
        let truncated = self
            .episode
            .step(&actions, &mut rewards)
            .map_err(|e| value_error(e.to_string()))?;
        Ok((self.observe(py)?, rewards.into_pyarray(py), truncated))
    }

    /// The last step's events.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyList>> {
        super::world::events_list(py, self.episode.session().events())
    }

    /// Robots × 3: x, y, heading in degrees.
    #[getter]
    fn poses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let robots = self.episode.session().world().robots();
        let flat: Vec<f64> = robots
            .iter()
            .flat_map(|r| [r.pose.x, r.pose.y, r.pose.heading_deg])
            .collect();
        Ok(Array2::from_shape_vec((robots.len(), 3), flat)
            .map_err(|e| value_error(e.to_string()))?
            .into_pyarray(py))
    }

    #[pyo3(signature = (scale=3.0))]
    fn render<'py>(&self, py: Python<'py>, scale: f64) -> PyResult<Bound<'py, PyArray3<u8>>> {
        rgb_array(py, self.episode.session().world(), scale)
    }
}

/// Many one-robot episodes, stepped in parallel inside one call.
#[pyclass(module = "sinar._sinar")]
pub struct VecEpisodes {
    episodes: Vec<episode::Episode>,
    ended: Vec<bool>,
    len: usize,
    source: EnvironmentSource,
}

#[pymethods]
impl VecEpisodes {
    /// `count` episodes of `env`; episode i is first reset with seed `seed + i`.
    #[new]
    #[pyo3(signature = (env, count, seed=0, max_steps=1000, rewards=None, start_poses=None, max_turn_deg=15.0, max_velocity_delta=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        env: &Bound<'_, PyAny>,
        count: usize,
        seed: u64,
        max_steps: u64,
        rewards: Option<&Bound<'_, PyDict>>,
        start_poses: Option<Vec<String>>,
        max_turn_deg: f64,
        max_velocity_delta: f64,
    ) -> PyResult<Self> {
        if count == 0 {
            return Err(value_error("count must be at least 1"));
        }
        let (env, config, source) = setup(
            env,
            1,
            max_steps,
            rewards,
            start_poses,
            max_turn_deg,
            max_velocity_delta,
        )?;
        let episodes = (0..count as u64)
            .map(|i| episode::Episode::new(env.clone(), config.clone(), seed.wrapping_add(i)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(sinar_error)?;
        let len = episodes[0].observation_len();
        Ok(Self {
            episodes,
            ended: vec![false; count],
            len,
            source,
        })
    }

    /// Pickling and copying: every episode's state and which ended, which `_from_state`
    /// replays.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let this = slf.borrow();
        let state = EpisodesState::of(&this.source, &this.episodes, &this.ended);
        Ok((slf.get_type().getattr("_from_state")?, (state.to_json()?,)))
    }

    /// The episodes `__reduce__`'s state was taken from, as they were then.
    #[staticmethod]
    fn _from_state(state: &str) -> PyResult<Self> {
        let (source, episodes, ended) = EpisodesState::restore(state)?;
        let len = episodes[0].observation_len();
        Ok(Self {
            episodes,
            ended,
            len,
            source,
        })
    }

    #[getter]
    fn count(&self) -> usize {
        self.episodes.len()
    }

    #[getter]
    fn observation_len(&self) -> usize {
        self.len
    }

    /// Resets every episode (episode i from `seeds[i]` when given) and returns the
    /// observations (count × readings).
    #[pyo3(signature = (seeds=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Option<Vec<Option<u64>>>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let n = self.episodes.len();
        let seeds = seeds.unwrap_or_else(|| vec![None; n]);
        if seeds.len() != n {
            return Err(value_error(format!(
                "expected {n} seeds, got {}",
                seeds.len()
            )));
        }
        for (episode, seed) in self.episodes.iter_mut().zip(seeds) {
            episode.reset(seed).map_err(sinar_error)?;
        }
        self.ended.fill(false);
        let mut data = vec![0.0f32; n * self.len];
        for (episode, chunk) in self.episodes.iter().zip(data.chunks_mut(self.len)) {
            episode.observe(0, chunk);
        }
        observations(py, n, self.len, data)
    }

    /// One step of every episode (an episode that ended on the previous call is reset
    /// instead, with reward 0); returns (observations, rewards, terminated, truncated).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f32>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let n = self.episodes.len();
        let actions = actions_from(&actions, n)?;
        let mut obs = vec![0.0f32; n * self.len];
        let mut rewards = vec![0.0; n];
        let mut terminated = vec![false; n];
        let mut truncated = vec![false; n];
        let (episodes, ended) = (&mut self.episodes, &mut self.ended);
        py.detach(|| {
            episode::step_all(
                episodes,
                ended,
                &actions,
                StepOutputs {
                    observations: &mut obs,
                    rewards: &mut rewards,
                    terminated: &mut terminated,
                    truncated: &mut truncated,
                },
            )
        })
        .map_err(value_error)?;
        Ok((
            observations(py, n, self.len, obs)?,
            rewards.into_pyarray(py),
            terminated.into_pyarray(py),
            truncated.into_pyarray(py),
        ))
    }

    /// What the environments' `info` holds after the last `step` or `reset`, as Gymnasium's
    /// vector environments give it: every episode's step count (`iteration`), the last step's
    /// events of each episode that stepped (None where it was reset instead), and which
    /// stepped (the mask of `events`).
    #[allow(clippy::type_complexity)]
    fn infos<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<Py<PyAny>>>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let iterations: Vec<i64> = self.episodes.iter().map(|e| e.steps() as i64).collect();
        let stepped: Vec<bool> = self.episodes.iter().map(|e| e.steps() > 0).collect();
        let events = self
            .episodes
            .iter()
            .zip(&stepped)
            .map(|(e, &stepped)| {
                Ok(if stepped {
                    super::world::events_list(py, e.session().events())?
                        .into_any()
                        .unbind()
                } else {
                    py.None()
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok((
            iterations.into_pyarray(py),
            PyArray1::from_vec(py, events),
            stepped.into_pyarray(py),
        ))
    }

    /// Episode `index`'s world as an RGB picture.
    #[pyo3(signature = (index=0, scale=3.0))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        index: usize,
        scale: f64,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let episode = self
            .episodes
            .get(index)
            .ok_or_else(|| value_error(format!("there is no episode {index}")))?;
        rgb_array(py, episode.session().world(), scale)
    }
}
