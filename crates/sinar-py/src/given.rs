//! Commands decided outside the session: by Python code, or by a CONAR controller that Python
//! asked for its robot's frame. The session still runs the iteration (the controllers' answers,
//! the world's step, the events' kinds), so Python steps the same loop as `sinar run`.

use sinar_proto::{Command, ControllerGroup, SensorFrame};
use sinar_session::Session;
use sinar_world::World;
use std::ops::ControlFlow;

/// Why commands were refused; the world is left as it was.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CommandError {
    /// Not one command per robot.
    #[error("expected {robots} commands (one per robot), got {given}")]
    Count {
        /// Robots in the world.
        robots: usize,
        /// Commands given.
        given: usize,
    },
    /// A command holds NaN or an infinity.
    #[error("command {robot}: {field} is {value}, not a finite number")]
    NotFinite {
        /// The robot (0-based) whose command it is.
        robot: usize,
        /// The field: `direction_deg` or `velocity_delta`.
        field: &'static str,
        /// The value given.
        value: f64,
    },
}

/// The next iteration's commands, one per robot, set before [`sinar_session::Session::step`].
#[derive(Clone, Debug)]
pub struct Given {
    commands: Vec<Command>,
}

impl Given {
    /// Straight ahead at constant speed for `robots` robots until told otherwise.
    pub fn new(robots: usize) -> Self {
        Self {
            commands: vec![Command::default(); robots],
        }
    }

    /// Takes `commands` for the next iteration, all or none: a wrong count or a number that is
    /// not finite changes nothing.
    pub fn set(&mut self, commands: &[Command]) -> Result<(), CommandError> {
        check(commands, self.commands.len())?;
        self.commands.copy_from_slice(commands);
        Ok(())
    }
}

/// The session that steps `world` with commands given from outside, one [`Given`] per robot,
/// keeping no event log (the caller reads each step's events).
pub fn session_of(world: World) -> Result<Session<Given>, String> {
    let robots = world.robots().len();
    Session::with_world(world, Given::new(robots))
        .map(Session::without_log)
        .map_err(|e| e.to_string())
}

/// Checks that there are `robots` commands of finite numbers.
pub fn check(commands: &[Command], robots: usize) -> Result<(), CommandError> {
    if commands.len() != robots {
        return Err(CommandError::Count {
            robots,
            given: commands.len(),
        });
    }
    for (robot, command) in commands.iter().enumerate() {
        for (field, value) in [
            ("direction_deg", command.direction_deg),
            ("velocity_delta", command.velocity_delta),
        ] {
            if !value.is_finite() {
                return Err(CommandError::NotFinite {
                    robot,
                    field,
                    value,
                });
            }
        }
    }
    Ok(())
}

impl ControllerGroup for Given {
    fn robots(&self) -> usize {
        self.commands.len()
    }

    fn answer_all(&mut self, _frames: &[SensorFrame], commands: &mut [Command]) -> ControlFlow<()> {
        commands.copy_from_slice(&self.commands);
        ControlFlow::Continue(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refused_commands_leave_the_last_ones() {
        let mut given = Given::new(2);
        let turn = [Command::turn(5.0), Command::turn(-5.0)];
        given.set(&turn).unwrap();
        assert_eq!(
            given.set(&[Command::turn(1.0)]),
            Err(CommandError::Count {
                robots: 2,
                given: 1
            })
        );
        let nan = [Command::turn(1.0), Command::turn(f64::NAN)];
        let err = given.set(&nan).unwrap_err();
        assert_eq!(
            err.to_string(),
            "command 1: direction_deg is NaN, not a finite number"
        );
        let mut out = [Command::default(); 2];
        let _ = given.answer_all(&[], &mut out);
        assert_eq!(out, turn);
    }
}
