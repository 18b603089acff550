//! Episodes for reinforcement learning: a world whose robots are driven by an agent's actions,
//! rewarded for captures and punished for collisions, cut off after a fixed number of steps
//! (the thesis's runs have no end, so an episode is never terminated, only truncated). The
//! Gymnasium environments step one [`Episode`]; the vectorised one steps many with
//! [`step_all`], in parallel, inside one call; the PettingZoo one steps an episode of several
//! robots.

use crate::given::{CommandError, Given};
use crate::observation::{CHANNELS, write_observation};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use sensorimotor::Command;
use serde::{Deserialize, Serialize};
use sinar_session::EventKind;
use sinar_session::Session;
use sinar_world::{Environment, Pose, World};
use std::sync::Arc;

/// What each event of a step is worth to the robot it happened to.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rewards {
    /// A target removed after enough touches.
    pub capture: f64,
    /// A repulsive contact, in front or behind (the thesis's "collision").
    pub collision: f64,
    /// A touch of a target.
    pub attractive: f64,
    /// Every step.
    pub step: f64,
}

impl Default for Rewards {
    fn default() -> Self {
        Self {
            capture: 1.0,
            collision: -1.0,
            attractive: 0.0,
            step: 0.0,
        }
    }
}

/// A key of the Python environments' `rewards` dict: which of [`Rewards`]' values it sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RewardKey {
    /// [`Rewards::capture`].
    Capture,
    /// [`Rewards::collision`].
    Collision,
    /// [`Rewards::attractive`].
    Attractive,
    /// [`Rewards::step`].
    Step,
}

impl RewardKey {
    /// Every key, in the order an unknown key's error lists them.
    pub const ALL: [RewardKey; 4] = [
        RewardKey::Capture,
        RewardKey::Collision,
        RewardKey::Attractive,
        RewardKey::Step,
    ];

    /// The key as the dict spells it.
    pub fn name(self) -> &'static str {
        match self {
            RewardKey::Capture => "capture",
            RewardKey::Collision => "collision",
            RewardKey::Attractive => "attractive",
            RewardKey::Step => "step",
        }
    }
}

impl std::str::FromStr for RewardKey {
    type Err = String;

    /// The key named `name`; an unknown name's error lists the known ones.
    fn from_str(name: &str) -> Result<Self, String> {
        if let Some(key) = Self::ALL.into_iter().find(|k| k.name() == name) {
            return Ok(key);
        }
        let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
        let (last, rest) = names.split_last().expect("there are keys");
        Err(format!(
            "unknown reward `{name}` (expected {} or {last})",
            rest.join(", ")
        ))
    }
}

impl Rewards {
    /// The value `key` sets.
    pub fn value_mut(&mut self, key: RewardKey) -> &mut f64 {
        match key {
            RewardKey::Capture => &mut self.capture,
            RewardKey::Collision => &mut self.collision,
            RewardKey::Attractive => &mut self.attractive,
            RewardKey::Step => &mut self.step,
        }
    }

    fn of(&self, kind: EventKind) -> f64 {
        match kind {
            EventKind::Capture => self.capture,
            EventKind::Repulsive | EventKind::Rear => self.collision,
            EventKind::Attractive => self.attractive,
            EventKind::Monotony => 0.0,
        }
    }
}

/// How episodes are made and ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeConfig {
    /// Robots in each episode's world.
    pub robots: usize,
    /// Steps after which an episode is truncated.
    pub max_steps: u64,
    /// The reward of each event and of every step.
    pub rewards: Rewards,
    /// The start poses an episode's robots take, by name (the environment's when empty): each
    /// episode draws where in this list robot 0 starts; robot i takes the i-th pose after it.
    pub start_poses: Vec<String>,
    /// Direction adjustments are clipped to ±this, degrees.
    pub max_turn_deg: f64,
    /// Velocity adjustments are clipped to ±this, distance units per iteration.
    pub max_velocity_delta: f64,
}

/// One agent action: direction adjustment (degrees), velocity adjustment.
pub type Action = [f64; 2];

/// A world stepped by actions, with its episode's step count and random stream. It keeps the
/// episode stream as it was when the episode began and the actions since, which is its whole
/// state ([`Episode::state`], [`Episode::restore`]: the pickling of the Python environments).
pub struct Episode {
    env: Arc<Environment>,
    config: Arc<EpisodeConfig>,
    candidates: Vec<Pose>,
    rng: ChaCha8Rng,
    /// `rng` before this episode's start was drawn from it.
    start: ChaCha8Rng,
    /// Every step's actions since the episode began, robot after robot.
    actions: Vec<Action>,
    session: Session<Given>,
    steps: u64,
    commands: Vec<Command>,
}

/// An [`Episode`]'s state: its episode stream where the episode began and the actions since.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeState {
    /// The ChaCha8 stream: seed, stream number and word position (as text: JSON has no
    /// 128-bit numbers).
    seed: [u8; 32],
    stream: u64,
    word_pos: String,
    actions: Vec<Action>,
}

impl Episode {
    /// An episode of `env`, reset with `seed`.
    pub fn new(
        env: Arc<Environment>,
        config: Arc<EpisodeConfig>,
        seed: u64,
    ) -> Result<Self, String> {
        if config.robots == 0 {
            return Err("an episode needs at least one robot".into());
        }
        let names: Vec<String> = if config.start_poses.is_empty() {
            env.start_poses().iter().map(|s| s.name.clone()).collect()
        } else {
            config.start_poses.clone()
        };
        if names.is_empty() {
            return Err(format!(
                "{} has no start poses; name one with start_poses",
                env.source_name()
            ));
        }
        let candidates = names
            .iter()
            .map(|name| {
                env.start_pose(name)
                    .ok_or_else(|| format!("start pose `{name}` is not in {}", env.source_name()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if config.robots > candidates.len() {
            return Err(format!(
                "{} has {} start pose{} ({}), one per robot, so an episode holds at most {} \
                 robot{}, not {}",
                env.source_name(),
                names.len(),
                if names.len() == 1 { "" } else { "s" },
                names.join(", "),
                names.len(),
                if names.len() == 1 { "" } else { "s" },
                config.robots
            ));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let start = rng.clone();
        let session = new_session(&env, &config, &candidates, &mut rng)?;
        Ok(Self {
            commands: vec![Command::default(); config.robots],
            env,
            config,
            candidates,
            rng,
            start,
            actions: Vec::new(),
            session,
            steps: 0,
        })
    }

    /// A new episode: drawn from `seed` when given, otherwise from the episode stream so far.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<(), String> {
        if let Some(seed) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(seed);
        }
        self.start = self.rng.clone();
        self.session = new_session(&self.env, &self.config, &self.candidates, &mut self.rng)?;
        self.steps = 0;
        self.actions.clear();
        Ok(())
    }

    /// The whole state, for [`Episode::restore`].
    pub fn state(&self) -> EpisodeState {
        EpisodeState {
            seed: self.start.get_seed(),
            stream: self.start.get_stream(),
            word_pos: self.start.get_word_pos().to_string(),
            actions: self.actions.clone(),
        }
    }

    /// The episode `state` was taken from, as it was then: its start drawn again from the same
    /// stream and its steps replayed.
    pub fn restore(
        env: Arc<Environment>,
        config: Arc<EpisodeConfig>,
        state: &EpisodeState,
    ) -> Result<Self, String> {
        let robots = config.robots;
        let mut episode = Episode::new(env, config, 0)?;
        let mut rng = ChaCha8Rng::from_seed(state.seed);
        rng.set_stream(state.stream);
        rng.set_word_pos(
            state
                .word_pos
                .parse()
                .map_err(|e| format!("the saved state's word_pos: {e}"))?,
        );
        episode.rng = rng;
        episode.reset(None)?;
        let mut rewards = vec![0.0; robots];
        for actions in state.actions.chunks(robots) {
            episode
                .step(actions, &mut rewards)
                .map_err(|e| format!("the saved state replays a refused step: {e}"))?;
        }
        Ok(episode)
    }

    /// One step with one action per robot, clipped to the action bounds; each robot's reward
    /// goes to `rewards`. Returns whether the episode is truncated. Actions that are not finite
    /// are refused and change nothing.
    pub fn step(&mut self, actions: &[Action], rewards: &mut [f64]) -> Result<bool, CommandError> {
        let c = &self.config;
        if actions.len() != c.robots {
            return Err(CommandError::Count {
                robots: c.robots,
                given: actions.len(),
            });
        }
        for (command, action) in self.commands.iter_mut().zip(actions) {
            *command = Command {
                direction_deg: action[0],
                velocity_delta: action[1],
                monotony: false,
            };
        }
        crate::given::check(&self.commands, c.robots)?;
        for command in &mut self.commands {
            command.direction_deg = command.direction_deg.clamp(-c.max_turn_deg, c.max_turn_deg);
            command.velocity_delta = command
                .velocity_delta
                .clamp(-c.max_velocity_delta, c.max_velocity_delta);
        }
        self.session.controllers_mut().set(&self.commands)?;
        self.actions.extend_from_slice(actions);
        rewards.fill(c.rewards.step);
        for event in self
            .session
            .step()
            .expect("given commands never end the run")
        {
            rewards[event.robot] += c.rewards.of(event.kind);
        }
        self.steps += 1;
        Ok(self.steps >= c.max_steps)
    }

    /// Robot `robot`'s observation ([`CHANNELS`] × rays readings).
    pub fn observe(&self, robot: usize, out: &mut [f32]) {
        write_observation(&self.session.world().frames()[robot], out);
    }

    /// The session of the current episode.
    pub fn session(&self) -> &Session<Given> {
        &self.session
    }

    /// How episodes are made and ended.
    pub fn config(&self) -> &Arc<EpisodeConfig> {
        &self.config
    }

    /// The environment every episode starts from.
    pub fn environment(&self) -> &Arc<Environment> {
        &self.env
    }

    /// Steps taken in the current episode.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Readings in one robot's observation.
    pub fn observation_len(&self) -> usize {
        CHANNELS * self.env.robot_params().rays
    }
}

fn new_session(
    env: &Environment,
    config: &EpisodeConfig,
    candidates: &[Pose],
    rng: &mut ChaCha8Rng,
) -> Result<Session<Given>, String> {
    let first = rng.random_range(0..candidates.len());
    let poses: Vec<Pose> = (0..config.robots)
        .map(|i| candidates[(first + i) % candidates.len()])
        .collect();
    let world =
        World::new(env, &poses, rng.random()).map_err(|e| format!("{}: {e}", env.source_name()))?;
    crate::given::session_of(world)
}

/// Where [`step_all`] writes, for episodes of one robot each: `observations` holds
/// `episodes × observation_len` readings, the rest one entry per episode.
pub struct StepOutputs<'a> {
    /// Each episode's observation after its step (or its reset), episode after episode.
    pub observations: &'a mut [f32],
    /// Each episode's reward for the step.
    pub rewards: &'a mut [f64],
    /// Whether each episode ended in a terminal state: always false (the runs have no end).
    pub terminated: &'a mut [bool],
    /// Whether each episode was cut at `max_steps`.
    pub truncated: &'a mut [bool],
}

/// Steps every one-robot episode with its action, in parallel (each episode is stepped by one
/// thread, so the results do not depend on the number of threads). An episode that ended on
/// the previous call is reset instead of stepped, with reward 0 (Gymnasium's "next step"
/// autoreset); `ended` says which, and is updated. Refuses the whole call, stepping nothing,
/// when an action is not finite.
pub fn step_all(
    episodes: &mut [Episode],
    ended: &mut [bool],
    actions: &[Action],
    out: StepOutputs<'_>,
) -> Result<(), String> {
    let n = episodes.len();
    assert!(actions.len() == n && ended.len() == n && out.rewards.len() == n);
    for (i, action) in actions.iter().enumerate() {
        if let Some(value) = action.iter().find(|v| !v.is_finite()) {
            return Err(format!("action {i} holds {value}, not a finite number"));
        }
    }
    let len = out.observations.len() / n.max(1);
    episodes
        .par_iter_mut()
        .zip(ended.par_iter_mut())
        .zip(actions.par_iter())
        .zip(out.observations.par_chunks_mut(len.max(1)))
        .zip(out.rewards.par_iter_mut())
        .zip(
            out.terminated
                .par_iter_mut()
                .zip(out.truncated.par_iter_mut()),
        )
        // A world's step takes about a microsecond: a few per task keep the overhead small.
        .with_min_len(4)
        .try_for_each(
            |(((((episode, ended), action), obs), reward), (terminated, truncated))| {
                *terminated = false;
                if *ended {
                    episode.reset(None)?;
                    *reward = 0.0;
                    *truncated = false;
                } else {
                    let mut r = [0.0];
                    *truncated = episode
                        .step(std::slice::from_ref(action), &mut r)
                        .map_err(|e| e.to_string())?;
                    *reward = r[0];
                }
                *ended = *truncated;
                episode.observe(0, obs);
                Ok(())
            },
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROOM: &str = r#"
size = [60, 40]
[[start]]
name = "west"
x = 8
y = 20
heading_deg = 180
[[start]]
name = "east"
x = 50
y = 20
heading_deg = 0
"#;

    fn config(robots: usize, max_steps: u64) -> Arc<EpisodeConfig> {
        Arc::new(EpisodeConfig {
            robots,
            max_steps,
            rewards: Rewards::default(),
            start_poses: Vec::new(),
            max_turn_deg: 15.0,
            max_velocity_delta: 0.1,
        })
    }

    fn room() -> Arc<Environment> {
        Arc::new(Environment::from_toml_str(ROOM, "room.toml").unwrap())
    }

    #[test]
    fn reward_keys_parse_and_an_unknown_one_names_the_known() {
        let mut rewards = Rewards::default();
        for key in RewardKey::ALL {
            assert_eq!(key.name().parse::<RewardKey>(), Ok(key));
            *rewards.value_mut(key) = 5.0;
        }
        assert_eq!(
            rewards,
            Rewards {
                capture: 5.0,
                collision: 5.0,
                attractive: 5.0,
                step: 5.0
            }
        );
        assert_eq!(
            "bonus".parse::<RewardKey>(),
            Err("unknown reward `bonus` (expected capture, collision, attractive or step)".into())
        );
    }

    #[test]
    fn driving_into_a_wall_costs_and_the_episode_is_truncated() {
        let mut episode = Episode::new(room(), config(1, 60), 7).unwrap();
        let mut total = 0.0;
        let mut rewards = [0.0];
        let mut truncated = false;
        for _ in 0..60 {
            truncated = episode.step(&[[0.0, 0.0]], &mut rewards).unwrap();
            total += rewards[0];
        }
        assert!(truncated);
        assert!(total < 0.0, "straight ahead from either pose hits a wall");
        assert!(episode.step(&[[f64::NAN, 0.0]], &mut rewards).is_err());
        assert_eq!(
            episode.session().iteration(),
            60,
            "a refused step is not made"
        );
    }

    #[test]
    fn the_same_seed_gives_the_same_episode_whatever_the_threads() {
        let make = || -> Vec<Episode> {
            (0..6)
                .map(|i| Episode::new(room(), config(1, 25), i).unwrap())
                .collect()
        };
        let run = |threads: usize| -> Vec<f32> {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut episodes = make();
            let mut ended = vec![false; 6];
            let len = episodes[0].observation_len();
            let mut observations = vec![0.0f32; 6 * len];
            let mut trace = Vec::new();
            for step in 0..60 {
                let actions: Vec<Action> = (0..6)
                    .map(|i| [(step * i % 11) as f64 - 5.0, 0.0])
                    .collect();
                let (mut r, mut te, mut tr) = (vec![0.0; 6], vec![false; 6], vec![false; 6]);
                pool.install(|| {
                    step_all(
                        &mut episodes,
                        &mut ended,
                        &actions,
                        StepOutputs {
                            observations: &mut observations,
                            rewards: &mut r,
                            terminated: &mut te,
                            truncated: &mut tr,
                        },
                    )
                })
                .unwrap();
                trace.extend_from_slice(&observations);
                trace.extend(r.iter().map(|&x| x as f32));
            }
            trace
        };
        assert_eq!(run(1), run(2));
    }

    #[test]
    fn a_restored_state_goes_on_as_the_episode() {
        let mut episode = Episode::new(room(), config(2, 40), 5).unwrap();
        let mut rewards = [0.0; 2];
        let act = |i: usize| [[(i % 5) as f64 * 6.0 - 12.0, 0.0], [20.0, 0.0]];
        for i in 0..50 {
            if episode.step(&act(i), &mut rewards).unwrap() {
                episode.reset(None).unwrap();
            }
        }
        let text = serde_json::to_string(&episode.state()).unwrap();
        let state = serde_json::from_str(&text).unwrap();
        let mut copy = Episode::restore(room(), config(2, 40), &state).unwrap();
        assert_eq!(copy.steps(), episode.steps());
        let mut copied = [0.0; 2];
        for i in 50..120 {
            let a = episode.step(&act(i), &mut rewards).unwrap();
            let b = copy.step(&act(i), &mut copied).unwrap();
            assert_eq!((a, rewards), (b, copied));
            assert_eq!(
                episode.session().world().frames(),
                copy.session().world().frames()
            );
            if a {
                episode.reset(None).unwrap();
                copy.reset(None).unwrap();
            }
        }
    }

    #[test]
    fn an_ended_episode_restarts_on_the_next_call() {
        let mut episodes = vec![Episode::new(room(), config(1, 2), 1).unwrap()];
        let len = episodes[0].observation_len();
        let mut ended = vec![false];
        let mut obs = vec![0.0f32; len];
        let (mut r, mut te, mut tr) = (vec![0.0], vec![false], vec![false]);
        let mut truncations = Vec::new();
        for _ in 0..3 {
            step_all(
                &mut episodes,
                &mut ended,
                &[[0.0, 0.0]],
                StepOutputs {
                    observations: &mut obs,
                    rewards: &mut r,
                    terminated: &mut te,
                    truncated: &mut tr,
                },
            )
            .unwrap();
            truncations.push(tr[0]);
        }
        assert_eq!(truncations, [false, true, false]);
        assert_eq!(episodes[0].steps(), 0, "reset on the third call");
        let refused = step_all(
            &mut episodes,
            &mut ended,
            &[[f64::INFINITY, 0.0]],
            StepOutputs {
                observations: &mut obs,
                rewards: &mut r,
                terminated: &mut te,
                truncated: &mut tr,
            },
        );
        assert!(refused.is_err());
        assert_eq!(episodes[0].steps(), 0);
    }
}
