//! The seam between SINAR (the simulator) and CONAR (the controller).
//!
//! The thesis's two programs meet only at the robot's senses and motors (appendix B, fig. B.1):
//! the simulator sends a [`SensorFrame`] (distances, colours, contact) and receives a [`Command`]
//! (direction adjustment, velocity adjustment). Anything that can turn frames into commands is a
//! [`Controller`]: the neural controller in-process, a TCP client, a scripted test double. A
//! simulation session steps the controllers of all its robots together, as a
//! [`ControllerGroup`], so that remote ones can be asked all at once.
//!
//! This crate has no dependency on either side, so both can evolve independently.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

/// Number of sensor positions of the thesis's robot (ch. 3.2): 67 over −90°..+90°.
pub const THESIS_SENSOR_COUNT: usize = 67;

/// Whether a touched object attracts (a target) or repels (an obstacle, a wall, another robot).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactKind {
    /// A target: the robot is to approach it.
    Attractive,
    /// An obstacle, a wall or another robot: the robot is to avoid it.
    Repulsive,
}

/// A touch registered by the robot in one iteration (ch. 3.5: "only the sensor closest to the
/// point of the contact detects it").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Contact {
    /// Whether the touched object attracts or repels.
    pub kind: ContactKind,
    /// Index of the contact sensor nearest the contact's bearing, or `None` for a contact behind
    /// the robot (|bearing| > 90°), which no contact sensor detects: the sensors cover −90°..+90°
    /// (ch. 3.2).
    pub sensor: Option<usize>,
}

/// What one robot senses at the end of an iteration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorFrame {
    /// The iteration this frame closes (0 for the observation before the first step).
    pub iteration: u64,
    /// Normalised distance readings in [0, 1], one per ray, ray 0 on the robot's right (−90°).
    /// A ray that hits nothing within range reads 1.
    pub distances: Vec<f64>,
    /// Colour readings in [0, 1]: the hue of the object hit divided by 360; 0 when nothing is hit.
    pub colours: Vec<f64>,
    /// The contact registered in this iteration, if any.
    pub contact: Option<Contact>,
}

impl SensorFrame {
    /// A frame of `sensors` rays that see nothing and touch nothing.
    pub fn empty(sensors: usize) -> Self {
        Self {
            iteration: 0,
            distances: vec![1.0; sensors],
            colours: vec![0.0; sensors],
            contact: None,
        }
    }

    /// Number of rays (and of distance, colour and contact sensors).
    pub fn sensor_count(&self) -> usize {
        self.distances.len()
    }

    /// Checks the invariants a controller relies on: equal lengths, readings in [0, 1] and not NaN,
    /// a contact sensor index within range. Used on frames that cross a process boundary.
    pub fn validate(&self) -> Result<(), FrameError> {
        if self.colours.len() != self.distances.len() {
            return Err(FrameError::LengthMismatch {
                distances: self.distances.len(),
                colours: self.colours.len(),
            });
        }
        for (field, values) in [("distances", &self.distances), ("colours", &self.colours)] {
            if let Some(index) = values.iter().position(|v| !(0.0..=1.0).contains(v)) {
                return Err(FrameError::OutOfRange {
                    field,
                    index,
                    value: values[index],
                });
            }
        }
        if let Some(Contact {
            sensor: Some(sensor),
            ..
        }) = self.contact
            && sensor >= self.distances.len()
        {
            return Err(FrameError::ContactSensor {
                sensor,
                sensors: self.distances.len(),
            });
        }
        Ok(())
    }
}

/// Why a [`SensorFrame`] is not well formed.
#[derive(Clone, Debug, PartialEq)]
pub enum FrameError {
    /// The frame has not as many colour readings as distance readings.
    LengthMismatch {
        /// Number of distance readings.
        distances: usize,
        /// Number of colour readings.
        colours: usize,
    },
    /// A reading is NaN or outside [0, 1].
    OutOfRange {
        /// The field that holds it: `"distances"` or `"colours"`.
        field: &'static str,
        /// The sensor whose reading it is.
        index: usize,
        /// The reading.
        value: f64,
    },
    /// The contact names a sensor the frame does not have.
    ContactSensor {
        /// The contact's sensor index.
        sensor: usize,
        /// Number of sensors of the frame.
        sensors: usize,
    },
}

impl std::fmt::Display for FrameError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::LengthMismatch { distances, colours } => write!(
                f,
                "frame has {distances} distance readings but {colours} colour readings"
            ),
            Self::OutOfRange {
                field,
                index,
                value,
            } => write!(f, "{field}[{index}] = {value} is outside [0, 1]"),
            Self::ContactSensor { sensor, sensors } => write!(
                f,
                "contact sensor {sensor} does not exist (the frame has {sensors} sensors)"
            ),
        }
    }
}

impl std::error::Error for FrameError {}

/// What a controller tells its robot to do next (appendix B.3: "direction adjustment and
/// velocity adjustment").
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// Direction adjustment in degrees, counter-clockwise positive (a left turn).
    pub direction_deg: f64,
    /// Velocity adjustment in distance units per iteration, added to the robot's current speed.
    /// The thesis's robot moves at constant speed, so CONAR always sends 0.
    pub velocity_delta: f64,
    /// The controller detected a monotony in this iteration (ch. 4.2). SINAR logs it with the
    /// contacts and captures, as the thesis's event files did.
    #[serde(default)]
    pub monotony: bool,
}

impl Command {
    /// Turn by `direction_deg`, keep the speed, no monotony.
    pub fn turn(direction_deg: f64) -> Self {
        Self {
            direction_deg,
            ..Self::default()
        }
    }

    /// The part of the command the robot's motors act on.
    pub fn motors(&self) -> MotorCommand {
        MotorCommand {
            direction_deg: self.direction_deg,
            velocity_delta: self.velocity_delta,
        }
    }
}

/// What a robot's motors are told in one iteration: a [`Command`] without what the controller
/// reports about itself (the monotony flag goes to the event log, not to the world).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MotorCommand {
    /// Direction adjustment in degrees, counter-clockwise positive (a left turn).
    pub direction_deg: f64,
    /// Velocity adjustment in distance units per iteration, added to the robot's current speed.
    pub velocity_delta: f64,
}

impl MotorCommand {
    /// Turn by `direction_deg`, keep the speed.
    pub fn turn(direction_deg: f64) -> Self {
        Self {
            direction_deg,
            velocity_delta: 0.0,
        }
    }
}

impl From<Command> for MotorCommand {
    fn from(command: Command) -> Self {
        command.motors()
    }
}

/// Anything that maps a robot's senses to a motor command, one iteration at a time.
///
/// The neural controller, a TCP client talking to a remote process, and test doubles all
/// implement it, so in-process and networked runs execute the same loop.
pub trait Controller {
    /// Reason (and learn) on one frame and answer with the next command.
    fn step(&mut self, frame: &SensorFrame) -> Command;
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        (**self).step(frame)
    }
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        (**self).step(frame)
    }
}

/// The controllers of every robot of one world, stepped together once per iteration.
///
/// The simulator hands over every robot's frame at once and takes every robot's command back.
/// That is the seam for controllers in other processes: a group of them can send every frame
/// first and then gather every command under one deadline, instead of one round trip after the
/// other. A `Vec` of [`Controller`]s is a group whose members answer one after the other.
pub trait ControllerGroup {
    /// Number of robots the group drives.
    fn robots(&self) -> usize;

    /// Answers every robot's frame: `commands[slot]` for `frames[slot]`, both
    /// [`ControllerGroup::robots`] long. `Break` says the run cannot go on (a remote controller
    /// failed and the run is to end); the simulator then does not make the iteration.
    fn answer_all(&mut self, frames: &[SensorFrame], commands: &mut [Command]) -> ControlFlow<()>;
}

impl<C: Controller> ControllerGroup for Vec<C> {
    fn robots(&self) -> usize {
        self.len()
    }

    fn answer_all(&mut self, frames: &[SensorFrame], commands: &mut [Command]) -> ControlFlow<()> {
        for ((controller, frame), command) in self.iter_mut().zip(frames).zip(commands) {
            *command = controller.step(frame);
        }
        ControlFlow::Continue(())
    }
}

/// A controller that always sends the same command; useful in tests and as a baseline.
#[derive(Clone, Copy, Debug, Default)]
pub struct Constant(pub Command);

impl Controller for Constant {
    fn step(&mut self, _frame: &SensorFrame) -> Command {
        self.0
    }
}

/// Which reading of the thesis a controller's parameters and a world's defaults start from,
/// where the text is ambiguous, misprinted or silent (docs/model.md lists each reading,
/// docs/readings-study.md how the set was chosen). Shared so that the controller and the
/// simulator agree on one name without depending on each other.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Readings {
    /// The set the readings study chose. Controller: eq. (14) gated by the innate repertoire,
    /// ȳ_a = ȳ_b = 0.04, 3 sensors per column, PI weights drawn in [0, 0.07], AR's β = 1.01.
    /// World: sensors reaching 70 units with noise σ = 6, a captured target removed after the
    /// capturing frame. The printed readings elsewhere.
    #[default]
    Study,
    /// The text's literal readings (and the project's first guesses where it is silent).
    Printed,
}

impl Readings {
    /// Every reading set, the default first.
    pub const ALL: [Readings; 2] = [Readings::Study, Readings::Printed];

    /// The set's name in parameter files, scripts and command lines: `study` or `printed`.
    pub fn name(self) -> &'static str {
        match self {
            Readings::Study => "study",
            Readings::Printed => "printed",
        }
    }
}

impl std::str::FromStr for Readings {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Readings::ALL
            .into_iter()
            .find(|r| r.name() == s)
            .ok_or_else(|| format!("unknown reading set `{s}` (expected study or printed)"))
    }
}

impl std::fmt::Display for Readings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_frame_is_valid_and_sees_nothing() {
        let frame = SensorFrame::empty(THESIS_SENSOR_COUNT);
        assert_eq!(frame.sensor_count(), 67);
        assert!(frame.validate().is_ok());
        assert!(frame.distances.iter().all(|&d| d == 1.0));
    }

    #[test]
    fn validate_names_the_bad_field() {
        let mut frame = SensorFrame::empty(3);
        frame.colours[2] = 1.5;
        assert_eq!(
            frame.validate(),
            Err(FrameError::OutOfRange {
                field: "colours",
                index: 2,
                value: 1.5
            })
        );
        frame.colours[2] = 0.5;
        frame.distances[0] = f64::NAN;
        assert!(matches!(
            frame.validate(),
            Err(FrameError::OutOfRange {
                field: "distances",
                index: 0,
                ..
            })
        ));
        frame.distances[0] = 0.0;
        frame.contact = Some(Contact {
            kind: ContactKind::Repulsive,
            sensor: Some(3),
        });
        assert!(matches!(
            frame.validate(),
            Err(FrameError::ContactSensor { .. })
        ));
        frame.colours.pop();
        assert!(matches!(
            frame.validate(),
            Err(FrameError::LengthMismatch { .. })
        ));
    }

    #[test]
    fn frames_and_commands_round_trip_through_json() {
        let mut frame = SensorFrame::empty(4);
        frame.iteration = 9;
        frame.contact = Some(Contact {
            kind: ContactKind::Attractive,
            sensor: None,
        });
        let text = serde_json::to_string(&frame).unwrap();
        assert!(text.contains("\"attractive\""));
        assert_eq!(serde_json::from_str::<SensorFrame>(&text).unwrap(), frame);

        let command = Command {
            direction_deg: -12.5,
            velocity_delta: 0.0,
            monotony: true,
        };
        let text = serde_json::to_string(&command).unwrap();
        assert_eq!(serde_json::from_str::<Command>(&text).unwrap(), command);
        // `monotony` may be omitted by simple clients.
        let bare: Command =
            serde_json::from_str(r#"{"direction_deg":3,"velocity_delta":0}"#).unwrap();
        assert_eq!(bare, Command::turn(3.0));
    }

    #[test]
    fn a_vec_of_controllers_answers_each_robot_with_its_own() {
        let mut group = vec![Constant(Command::turn(1.0)), Constant(Command::turn(-2.0))];
        let frames = vec![SensorFrame::empty(1); 2];
        let mut commands = [Command::default(); 2];
        assert_eq!(group.robots(), 2);
        assert!(group.answer_all(&frames, &mut commands).is_continue());
        assert_eq!(commands, [Command::turn(1.0), Command::turn(-2.0)]);
    }

    #[test]
    fn motors_drop_the_monotony_flag_only() {
        let command = Command {
            direction_deg: 4.0,
            velocity_delta: -1.0,
            monotony: true,
        };
        assert_eq!(
            MotorCommand::from(command),
            MotorCommand {
                direction_deg: 4.0,
                velocity_delta: -1.0
            }
        );
    }

    #[test]
    fn boxed_controllers_are_controllers() {
        let mut boxed: Box<dyn Controller> = Box::new(Constant(Command::turn(5.0)));
        assert_eq!(boxed.step(&SensorFrame::empty(1)), Command::turn(5.0));
    }
}
