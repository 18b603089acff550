//! SINAR's world: a pure, seeded state machine of coloured solid objects and disc robots with
//! ray sensors (Antonelo 2006, ch. 3.2, 3.6, 6.5, 6.6, appendix B).
//!
//! * [`Environment`]: a parsed and validated environment file (TOML, see `docs/environments.md`).
//! * [`World`]: the simulation. [`World::step`] takes one [`MotorCommand`] per robot and returns one
//!   [`SensorFrame`] per robot; [`World::events`] lists the contacts and captures of that step.
//!
//! Conventions: world coordinates with y up, angles in degrees counter-clockwise from +x, ray 0
//! on the robot's right. Two shapes closer than [`CONTACT_EPS`] count as touching, and touching
//! counts as overlapping: a robot's disc always ends an iteration at least `CONTACT_EPS` away
//! from every object and robot.
//!
//! The modules, from the bottom up: the elementary functions (`math`), plain geometry (`geometry`, `shapes`, `pose`, `palette`),
//! the environment file (`environment`), the bodies' state (`bodies`, `events`), the spatial
//! indices (`cells`, `grid`, `robot_cells`), sensing (`sensors`, `fan`), motion and contacts
//! (`motion`), the target rules (`targets`), and the world that steps them all (`world`). Each
//! module uses only modules below it; this root only declares and re-exports them.
//!
//! The feature `portable-math` computes the elementary functions with the `libm` crate instead
//! of the system's C library ([`math`]), as the `wasm32` build always does.
//!
//! The feature `reference` builds the slow reference casts (`World::cast_brute_force`,
//! `World::scan_per_ray`) that the tests compare the fast paths with.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bodies;
mod cells;
pub mod environment;
pub mod events;
pub mod geometry;
pub mod math;
mod motion;
mod noise;
pub mod palette;
pub mod pose;
pub mod ray;
mod readings;
mod robot_cells;
pub mod shapes;
mod targets;
#[cfg(test)]
mod test_rng;
pub mod world;

pub use bodies::{ObjectRef, ObjectState, Presence, RobotState};
pub use environment::{
    Environment, EnvironmentError, Motion, ObjectClass, ObjectDef, RobotParams, ShapeDef,
    StartPose, TargetRemoval, WALL_NAMES,
};
pub use events::{Event, EventKind};
pub use geometry::Vec2;
pub use palette::Colour;
pub use pose::Pose;
pub use ray::{RayCast, RayHit, RayReport};
pub use sensorimotor::{Command, Contact, ContactKind, MotorCommand, SensorFrame};
pub use shapes::{CONTACT_EPS, Shape};
pub use world::{World, WorldError};
