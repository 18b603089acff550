//! One robot of the live run as the views see it: its counters, its trajectory, its contact
//! marks and the histories the plots draw, kept bounded however long the run.

use conar::Conar;
use egui_plot::PlotPoint;
use sinar_lab::metrics::EventKind;
use sinar_proto::Command;
use std::collections::VecDeque;

/// A contact mark on the world (thesis: repulsive green circle, attractive red circle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mark {
    pub position: [f32; 2],
    pub repulsive: bool,
}

/// Iterations of winner outputs kept for the "winners over time" view.
pub const WINNER_HISTORY: usize = 400;
const TRAIL_CAP: usize = 30_000;
/// A trajectory point is kept every this many world units moved.
const TRAIL_STEP: f32 = 1.5;
const MARK_CAP: usize = 20_000;

/// One robot of the live run, with its counters and histories.
pub struct RobotRun {
    pub collisions: u64,
    pub rear_contacts: u64,
    pub attractive: u64,
    pub captures: u64,
    pub monotonies: u64,
    /// Trajectory in world coordinates (a point every 1.5 units moved).
    pub trail: Vec<[f32; 2]>,
    /// Bumped whenever `trail` is cleared (a new script phase).
    pub trail_generation: u64,
    /// Times `trail` was halved at its cap (every second point kept: those at odd indices).
    pub trail_halvings: u64,
    /// The newest contact marks (at most 20,000).
    pub marks: VecDeque<Mark>,
    /// Marks pushed so far (the ones in `marks` are the newest of them).
    pub marks_pushed: u64,
    /// Learning evolution: accumulated repulsive and attractive contacts over iterations.
    pub evolution_repulsive: Vec<PlotPoint>,
    pub evolution_attractive: Vec<PlotPoint>,
    pub monotony_iterations: Vec<f64>,
    /// PI winner outputs per column, newest last.
    pub winners: VecDeque<Vec<f64>>,
    pub last_command: Command,
}

impl Default for RobotRun {
    fn default() -> Self {
        Self {
            collisions: 0,
            rear_contacts: 0,
            attractive: 0,
            captures: 0,
            monotonies: 0,
            trail: Vec::new(),
            trail_generation: 0,
            trail_halvings: 0,
            marks: VecDeque::new(),
            marks_pushed: 0,
            evolution_repulsive: vec![PlotPoint::new(0.0, 0.0)],
            evolution_attractive: vec![PlotPoint::new(0.0, 0.0)],
            monotony_iterations: Vec::new(),
            winners: VecDeque::new(),
            last_command: Command::default(),
        }
    }
}

impl RobotRun {
    /// Counts one of the session's events and marks contacts on the world.
    pub(crate) fn count(&mut self, kind: EventKind, iteration: f64, position: [f32; 2]) {
        match kind {
            EventKind::Repulsive | EventKind::Rear => {
                if kind == EventKind::Rear {
                    self.rear_contacts += 1;
                } else {
                    self.collisions += 1;
                }
                self.evolution_repulsive.push(PlotPoint::new(
                    iteration,
                    (self.collisions + self.rear_contacts) as f64,
                ));
                self.push_mark(Mark {
                    position,
                    repulsive: true,
                });
            }
            EventKind::Attractive => {
                self.attractive += 1;
                self.evolution_attractive
                    .push(PlotPoint::new(iteration, self.attractive as f64));
                self.push_mark(Mark {
                    position,
                    repulsive: false,
                });
            }
            EventKind::Capture => self.captures += 1,
            EventKind::Monotony => {
                self.monotonies += 1;
                self.monotony_iterations.push(iteration);
            }
        }
    }

    fn push_mark(&mut self, m: Mark) {
        if self.marks.len() >= MARK_CAP {
            self.marks.pop_front();
        }
        self.marks.push_back(m);
        self.marks_pushed += 1;
    }

    /// Extends the trail to `p` when it is far enough from the last point.
    pub(crate) fn follow(&mut self, p: [f32; 2]) {
        let far = self
            .trail
            .last()
            .is_none_or(|q| (q[0] - p[0]).hypot(q[1] - p[1]) >= TRAIL_STEP);
        if !far {
            return;
        }
        if self.trail.len() >= TRAIL_CAP {
            // Keep the whole path at half the resolution.
            let mut k = 0;
            self.trail.retain(|_| {
                k += 1;
                k % 2 == 0
            });
            self.trail_halvings += 1;
        }
        self.trail.push(p);
    }

    /// Keeps the controller's PI winner outputs of this iteration.
    pub(crate) fn remember_winners(&mut self, c: &Conar) {
        // Once the history is full, the oldest row is reused: no allocation per step.
        let mut row = if self.winners.len() >= WINNER_HISTORY {
            self.winners.pop_front().unwrap_or_default()
        } else {
            Vec::new()
        };
        row.clear();
        row.extend_from_slice(c.proximity().outputs());
        self.winners.push_back(row);
    }
}
