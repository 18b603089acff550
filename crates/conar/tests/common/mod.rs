//! Synthetic sensor frames for behavioural tests: no simulator needed.
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sensorimotor::{Contact, ContactKind, SensorFrame};

pub const SENSORS: usize = 67;
pub const BLUE: f64 = 240.0 / 360.0;
pub const YELLOW: f64 = 60.0 / 360.0;

/// A frame that sees one object spanning `sensors` at normalised distance `distance` with
/// `colour`, and nothing elsewhere.
pub fn object_frame(sensors: std::ops::Range<usize>, distance: f64, colour: f64) -> SensorFrame {
    let mut frame = SensorFrame::empty(SENSORS);
    for i in sensors {
        frame.distances[i] = distance;
        frame.colours[i] = colour;
    }
    frame
}

pub fn with_contact(mut frame: SensorFrame, kind: ContactKind, sensor: usize) -> SensorFrame {
    frame.contact = Some(Contact {
        kind,
        sensor: Some(sensor),
    });
    frame
}

/// An endless stream of plausible frames: a wall somewhere in view at a varying distance,
/// sometimes a target, and a contact now and then.
pub struct RandomFrames {
    rng: ChaCha8Rng,
    iteration: u64,
}

impl RandomFrames {
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            iteration: 0,
        }
    }

    pub fn next_frame(&mut self) -> SensorFrame {
        self.iteration += 1;
        let mut frame = SensorFrame::empty(SENSORS);
        frame.iteration = self.iteration;
        let centre = self.rng.random_range(0..SENSORS) as f64;
        let near = self.rng.random_range(0.0..0.8);
        let colour = if self.rng.random_bool(0.2) {
            YELLOW
        } else {
            BLUE
        };
        for i in 0..SENSORS {
            let d = near + ((i as f64 - centre) / 20.0).powi(2);
            if d < 1.0 {
                frame.distances[i] = d;
                frame.colours[i] = colour;
            }
        }
        if self.rng.random_bool(0.02) {
            let sensor = self.rng.random_range(0..SENSORS);
            let kind = if colour == YELLOW {
                ContactKind::Attractive
            } else {
                ContactKind::Repulsive
            };
            frame.contact = Some(Contact {
                kind,
                sensor: if self.rng.random_bool(0.05) {
                    None
                } else {
                    Some(sensor)
                },
            });
        }
        frame
    }
}
