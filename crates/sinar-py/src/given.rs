//! Commands decided outside the session: by Python code, or by a controller handed over for one
//! iteration ([`Asked`], a `sinar.Conar` given to `World.step`), which the session asks for its
//! robot's command as it asks its own. The session runs the iteration (the controllers'
//! answers, the world's step, the events' kinds), so Python steps the same loop as `sinar run`.

use sensorimotor::{Command, ControllerGroup, SensorFrame};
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
    /// A controller asked for its robot's command failed (its frame was malformed); the robots
    /// of the slots before it were answered, but the world did not step.
    #[error("controller of robot {robot}: {message}")]
    Controller {
        /// The robot (0-based) whose controller failed.
        robot: usize,
        /// What the controller said.
        message: String,
    },
}

/// A controller asked for one robot's command in the next iteration only (a `sinar.Conar`
/// passed to `World.step`): the session asks it with the robot's frame, as it asks its own
/// controllers.
pub trait Asked: Send + Sync {
    /// The command for `frame`, or why the controller cannot answer it.
    fn answer(&mut self, frame: &SensorFrame) -> Result<Command, String>;
}

/// What one robot does in the next iteration: a command given, or a controller's answer.
pub enum Order {
    /// This command.
    Given(Command),
    /// Whatever this controller answers the robot's frame.
    Asked(Box<dyn Asked>),
}

/// The next iteration's commands, one per robot, set before [`sinar_session::Session::step`],
/// and the controllers to ask for the others' in that iteration.
pub struct Given {
    commands: Vec<Command>,
    /// Slots whose command a controller answers in the next iteration, in slot order.
    asked: Vec<(usize, Box<dyn Asked>)>,
    /// Why the last iteration was not made: an asked controller's failure.
    failure: Option<CommandError>,
}

impl Given {
    /// Straight ahead at constant speed for `robots` robots until told otherwise.
    pub fn new(robots: usize) -> Self {
        Self {
            commands: vec![Command::default(); robots],
            asked: Vec::new(),
            failure: None,
        }
    }

    /// Takes `commands` for the next iteration, all or none: a wrong count or a number that is
    /// not finite changes nothing.
    pub fn set(&mut self, commands: &[Command]) -> Result<(), CommandError> {
        check(commands, self.commands.len())?;
        self.commands.copy_from_slice(commands);
        self.asked.clear();
        Ok(())
    }

    /// Takes `orders` for the next iteration, all or none, as [`Given::set`] takes commands.
    /// The given commands are checked here, before any controller is asked, so that a bad
    /// command beside a controller teaches the controller nothing.
    pub fn set_orders(&mut self, orders: Vec<Order>) -> Result<(), CommandError> {
        let commands: Vec<Command> = orders
            .iter()
            .map(|order| match order {
                Order::Given(command) => *command,
                Order::Asked(_) => Command::default(),
            })
            .collect();
        self.set(&commands)?;
        self.asked = orders
            .into_iter()
            .enumerate()
            .filter_map(|(slot, order)| match order {
                Order::Asked(controller) => Some((slot, controller)),
                Order::Given(_) => None,
            })
            .collect();
        Ok(())
    }

    /// Why the session's last step was not made, once (an asked controller failed).
    pub fn take_failure(&mut self) -> Option<CommandError> {
        self.failure.take()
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

    fn answer_all(&mut self, frames: &[SensorFrame], commands: &mut [Command]) -> ControlFlow<()> {
        commands.copy_from_slice(&self.commands);
        // Asked for one iteration only: the next is given anew.
        for (slot, mut controller) in std::mem::take(&mut self.asked) {
            match controller.answer(&frames[slot]) {
                Ok(command) => commands[slot] = command,
                Err(message) => {
                    self.failure = Some(CommandError::Controller {
                        robot: slot,
                        message,
                    });
                    return ControlFlow::Break(());
                }
            }
        }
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

    /// Answers a fixed turn, or fails when the frame has no rays.
    struct Turner(f64);

    impl Asked for Turner {
        fn answer(&mut self, frame: &SensorFrame) -> Result<Command, String> {
            if frame.distances.is_empty() {
                return Err("no rays".into());
            }
            Ok(Command::turn(self.0))
        }
    }

    #[test]
    fn asked_controllers_answer_their_slot_for_one_iteration() {
        let mut given = Given::new(2);
        let orders = vec![
            Order::Asked(Box::new(Turner(7.0))),
            Order::Given(Command::turn(-3.0)),
        ];
        given.set_orders(orders).unwrap();
        let frame = SensorFrame {
            iteration: 0,
            distances: vec![1.0],
            colours: vec![0.0],
            contact: None,
        };
        let frames = [frame.clone(), frame];
        let mut out = [Command::default(); 2];
        assert!(given.answer_all(&frames, &mut out).is_continue());
        assert_eq!(out, [Command::turn(7.0), Command::turn(-3.0)]);
        assert!(given.answer_all(&frames, &mut out).is_continue());
        assert_eq!(out, [Command::default(), Command::turn(-3.0)]);

        let refused = vec![
            Order::Asked(Box::new(Turner(7.0))),
            Order::Given(Command::turn(f64::NAN)),
        ];
        assert!(given.set_orders(refused).is_err());
        given
            .set_orders(vec![
                Order::Given(Command::default()),
                Order::Asked(Box::new(Turner(1.0))),
            ])
            .unwrap();
        let blind = SensorFrame {
            iteration: 0,
            distances: Vec::new(),
            colours: Vec::new(),
            contact: None,
        };
        assert!(
            given
                .answer_all(&[blind.clone(), blind], &mut out)
                .is_break()
        );
        assert_eq!(
            given.take_failure().map(|e| e.to_string()),
            Some("controller of robot 1: no rays".into())
        );
    }
}
