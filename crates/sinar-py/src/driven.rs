//! A world stepped by commands from outside, through the lab's [`Session`]: what
//! `sinar.World` is. Its robots stand and its random stream is seeded as `sinar serve` does it
//! ([`EnvironmentRun`]), so a Python loop of CONAR controllers seeded with
//! [`DrivenWorld::controller_seeds`] runs what `sinar serve` runs.

use crate::given::{CommandError, Given, Order};
use sensorimotor::Command;
use serde::{Deserialize, Serialize};
use sinar_session::RunEvent;
use sinar_session::{EnvironmentRun, Session};
use sinar_world::Environment;
use std::path::Path;

/// The name errors and the phase give an environment passed as TOML text.
pub const TEXT_SOURCE: &str = "<string>";

/// Where an environment came from: the name errors give it (its path, or [`TEXT_SOURCE`]) and
/// its text, from which [`EnvironmentSource::environment`] rebuilds it exactly (a pickled world
/// carries its room with it, and does not need the file where it is unpickled).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnvironmentSource {
    /// The environment file's path, or [`TEXT_SOURCE`] for text given directly.
    pub name: String,
    /// The environment file's TOML text.
    pub text: String,
}

impl EnvironmentSource {
    /// The environment, read as [`Environment::load`] reads its file.
    pub fn environment(&self) -> Result<Environment, String> {
        Environment::from_toml_str(&self.text, &self.name)
            .map_err(|e| format!("invalid environment file: {e}"))
    }
}

/// Reads an environment from a file, or from TOML text when `spec` holds a line break or an
/// `=` (a file name has neither). The message is the CLI's (`sinar validate`): the file, line,
/// column and field of the fault.
pub fn load_environment(spec: &str) -> Result<(Environment, EnvironmentSource), String> {
    if spec.contains('\n') || spec.contains('=') {
        let source = EnvironmentSource {
            name: TEXT_SOURCE.to_string(),
            text: spec.to_string(),
        };
        return Ok((source.environment()?, source));
    }
    let env =
        Environment::load(Path::new(spec)).map_err(|e| format!("invalid environment file: {e}"))?;
    let text = std::fs::read_to_string(spec)
        .map_err(|e| format!("invalid environment file: {spec}: cannot read the file: {e}"))?;
    let source = EnvironmentSource {
        name: spec.to_string(),
        text,
    };
    Ok((env, source))
}

/// One world, its robots driven by commands given before each step. It keeps what it was made
/// from and the commands since its last reset, which is its whole state: [`DrivenWorld::state`]
/// and [`DrivenWorld::restore`] (the pickling of `sinar.World`) replay them, and the world is
/// deterministic, so the restored world goes on bit for bit as this one would.
pub struct DrivenWorld {
    env: Environment,
    source: EnvironmentSource,
    run: EnvironmentRun,
    session: Session<Given>,
    made: Made,
    /// The commands of every iteration since the last reset, robot after robot.
    commands: Vec<Command>,
}

/// How a [`DrivenWorld`] was made, and the seed of its last reset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Made {
    phase: String,
    seed: u64,
    start_poses: Vec<String>,
    robots: usize,
    reset_seed: Option<u64>,
}

/// A [`DrivenWorld`]'s state: what it was made from and the commands since its last reset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DrivenState {
    source: EnvironmentSource,
    made: Made,
    commands: Vec<Command>,
}

impl DrivenWorld {
    /// `robots` robots of `env` at the start poses named `start_poses` (the file's, in turn,
    /// when empty), the world seeded from `seed` as `sinar serve --seed` seeds it.
    pub fn new(
        env: Environment,
        source: &EnvironmentSource,
        phase: &str,
        seed: u64,
        start_poses: &[String],
        robots: usize,
    ) -> Result<Self, String> {
        if robots == 0 {
            return Err("a world needs at least one robot".into());
        }
        let run = EnvironmentRun::new(&env, &source.name, phase, seed, start_poses, robots)?;
        let session = build_session(&env, &source.name, &run)?;
        Ok(Self {
            env,
            source: source.clone(),
            run,
            session,
            made: Made {
                phase: phase.to_string(),
                seed,
                start_poses: start_poses.to_vec(),
                robots,
                reset_seed: None,
            },
            commands: Vec::new(),
        })
    }

    /// Back to iteration 0 at the start poses; with `seed`, the world's stream is derived from
    /// it (otherwise from the seed it was made with).
    pub fn reset(&mut self, seed: Option<u64>) -> Result<(), String> {
        if let Some(seed) = seed {
            self.run.seeds = sinar_session::Seeds::new(seed, 0);
            self.made.reset_seed = Some(seed);
        }
        self.session = build_session(&self.env, &self.source.name, &self.run)?;
        self.commands.clear();
        Ok(())
    }

    /// One iteration with `commands`, one per robot; refused commands change nothing.
    pub fn step(&mut self, commands: &[Command]) -> Result<&[RunEvent], CommandError> {
        self.session.controllers_mut().set(commands)?;
        self.advance()
    }

    /// One iteration with `orders`, one per robot: the session asks the controllers among them
    /// for their robots' commands, as it asks its own. Refused orders change nothing; a
    /// controller's failure leaves the world as it was (the controllers asked before it have
    /// answered).
    pub fn step_orders(&mut self, orders: Vec<Order>) -> Result<&[RunEvent], CommandError> {
        self.session.controllers_mut().set_orders(orders)?;
        self.advance()
    }

    /// The session's step with the orders set, its commands kept for the replay: the asked
    /// controllers' answers too, so that a restored world needs no controller.
    fn advance(&mut self) -> Result<&[RunEvent], CommandError> {
        if self.session.step().is_err() {
            return Err(self
                .session
                .controllers_mut()
                .take_failure()
                .expect("only an asked controller's failure ends a driven run"));
        }
        self.commands.extend_from_slice(self.session.commands());
        Ok(self.session.events())
    }

    /// The whole state, for [`DrivenWorld::restore`].
    pub fn state(&self) -> DrivenState {
        DrivenState {
            source: self.source.clone(),
            made: self.made.clone(),
            commands: self.commands.clone(),
        }
    }

    /// The world `state` was taken from, as it was then: made again, reset as it was, and the
    /// iterations since replayed.
    pub fn restore(state: &DrivenState) -> Result<Self, String> {
        let m = &state.made;
        let mut world = DrivenWorld::new(
            state.source.environment()?,
            &state.source,
            &m.phase,
            m.seed,
            &m.start_poses,
            m.robots,
        )?;
        if m.reset_seed.is_some() {
            world.reset(m.reset_seed)?;
        }
        for commands in state.commands.chunks(m.robots) {
            world
                .step(commands)
                .map_err(|e| format!("the saved state replays a refused step: {e}"))?;
        }
        Ok(world)
    }

    /// The session that steps the world with the commands given.
    pub fn session(&self) -> &Session<Given> {
        &self.session
    }

    /// The environment the world was made from.
    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// The seed a controller of each robot is offered (as `sinar serve` offers it).
    pub fn controller_seeds(&self) -> Vec<u64> {
        self.run.controller_seeds()
    }
}

fn build_session(
    env: &Environment,
    source: &str,
    run: &EnvironmentRun,
) -> Result<Session<Given>, String> {
    let world = run.world(env).map_err(|e| format!("{source}: {e}"))?;
    crate::given::session_of(world)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROOM: &str =
        "size = [60, 40]\n[[start]]\nname = \"west\"\nx = 8\ny = 20\nheading_deg = 180\n";

    #[test]
    fn text_errors_name_the_line_and_field() {
        let err = load_environment("size = [60, -4]\n").unwrap_err();
        assert!(
            err.starts_with("invalid environment file: <string>:1:"),
            "{err}"
        );
        assert!(err.contains("field `size`"), "{err}");
        let err = load_environment("no/such/room.toml").unwrap_err();
        assert!(err.contains("no/such/room.toml"), "{err}");
    }

    #[test]
    fn a_restored_state_goes_on_as_the_world() {
        let (env, source) = load_environment(ROOM).unwrap();
        let mut world = DrivenWorld::new(env, &source, "room", 3, &[], 1).unwrap();
        world.reset(Some(9)).unwrap();
        let turn = |i: usize| [Command::turn((i % 7) as f64 * 4.0 - 12.0)];
        for i in 0..30 {
            world.step(&turn(i)).unwrap();
        }
        let text = serde_json::to_string(&world.state()).unwrap();
        let mut copy = DrivenWorld::restore(&serde_json::from_str(&text).unwrap()).unwrap();
        assert_eq!(copy.session().iteration(), 30);
        for i in 30..90 {
            let a = world.step(&turn(i)).unwrap().to_vec();
            let b = copy.step(&turn(i)).unwrap().to_vec();
            assert_eq!(a, b);
            assert_eq!(
                world.session().world().frames(),
                copy.session().world().frames()
            );
        }
    }

    #[test]
    fn a_refused_step_leaves_the_world_and_a_reset_replays_it() {
        let (env, source) = load_environment(ROOM).unwrap();
        let mut world = DrivenWorld::new(env, &source, "room", 3, &[], 1).unwrap();
        let bad = [Command::turn(f64::NAN)];
        assert!(world.step(&bad).is_err());
        assert_eq!(world.session().iteration(), 0);
        let mut kinds = Vec::new();
        for _ in 0..40 {
            kinds.extend(
                world
                    .step(&[Command::default()])
                    .unwrap()
                    .iter()
                    .map(|e| e.kind),
            );
        }
        let after = world.session().world().frames().to_vec();
        assert!(!kinds.is_empty(), "the robot drives into the west wall");
        world.reset(None).unwrap();
        for _ in 0..40 {
            world.step(&[Command::default()]).unwrap();
        }
        assert_eq!(world.session().world().frames(), after.as_slice());
    }
}
