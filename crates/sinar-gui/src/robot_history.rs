//! One robot of the live run as the views see it: its counters, its trajectory, its contact
//! marks and the histories the plots draw, kept bounded however long the run.

use conar::Conar;
use egui_plot::PlotPoint;
use sensorimotor::Command;
use sinar_session::EventKind;
use std::collections::VecDeque;

/// A contact mark on the world (thesis: repulsive green circle, attractive red circle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mark {
    /// Where the contact was, in world coordinates.
    pub position: [f32; 2],
    /// Whether the touched object repels (else it attracts).
    pub repulsive: bool,
    /// The iteration of the contact (a trail length limit drops the older ones).
    pub iteration: u64,
}

/// Iterations of winner outputs kept for the "winners over time" view.
pub const WINNER_HISTORY: usize = 400;
const TRAIL_CAP: usize = 30_000;
/// A trajectory point is kept every this many world units moved.
const TRAIL_STEP: f32 = 1.5;
const MARK_CAP: usize = 20_000;

/// The iterations over which a robot's collisions are counted to call it trapped.
pub const TRAPPED_WINDOW: usize = 1000;

/// Which of the last [`TRAPPED_WINDOW`] iterations had a collision (repulsive or rear
/// contact): a ring of bits and their count, a few instructions per iteration.
#[derive(Clone, Debug, Default)]
pub struct CollisionWindow {
    bits: [u64; TRAPPED_WINDOW.div_ceil(64)],
    /// The bit of the next iteration.
    at: usize,
    /// Iterations with a collision among the last `seen`.
    count: usize,
    /// Iterations recorded, up to the window.
    seen: usize,
}

impl CollisionWindow {
    /// One more iteration, with a collision or not.
    pub fn record(&mut self, collided: bool) {
        let (word, bit) = (self.at / 64, 1u64 << (self.at % 64));
        let was = self.bits[word] & bit != 0;
        if was != collided {
            self.bits[word] ^= bit;
            if collided {
                self.count += 1;
            } else {
                self.count -= 1;
            }
        }
        self.at = (self.at + 1) % TRAPPED_WINDOW;
        self.seen = (self.seen + 1).min(TRAPPED_WINDOW);
    }

    /// Iterations with a collision among the last [`TRAPPED_WINDOW`] (or fewer, early on).
    pub fn collisions(&self) -> usize {
        self.count
    }

    /// Trapped: a collision on most of the last [`TRAPPED_WINDOW`] iterations.
    pub fn trapped(&self) -> bool {
        self.seen == TRAPPED_WINDOW && 2 * self.count > TRAPPED_WINDOW
    }
}

/// One robot of the live run, with its counters and histories.
pub struct RobotHistory {
    /// Collisions so far (contacts with repulsive objects).
    pub collisions: u64,
    /// Contacts of the robot's rear sensors.
    pub rear_contacts: u64,
    /// Contacts with attractive objects.
    pub attractive: u64,
    /// Targets captured.
    pub captures: u64,
    /// Monotonies detected.
    pub monotonies: u64,
    /// Trajectory in world coordinates (a point every 1.5 units moved).
    pub trail: Vec<[f32; 2]>,
    /// The iteration of each point of `trail`.
    pub trail_iterations: Vec<u64>,
    /// Bumped whenever `trail` or `marks` lose points other than by halving (a new script
    /// phase, Clear trails, a trail length limit).
    pub trail_generation: u64,
    /// Times `trail` was halved at its cap (every second point kept: those at odd indices).
    pub trail_halvings: u64,
    /// The newest contact marks (at most 20,000).
    pub marks: VecDeque<Mark>,
    /// Marks pushed so far (the ones in `marks` are the newest of them).
    pub marks_pushed: u64,
    /// Learning evolution: accumulated repulsive and attractive contacts over iterations.
    pub evolution_repulsive: Vec<PlotPoint>,
    /// The same for attractive contacts.
    pub evolution_attractive: Vec<PlotPoint>,
    /// The iterations at which monotony was detected.
    pub monotony_iterations: Vec<f64>,
    /// PI winner outputs per column, newest last.
    pub winners: VecDeque<Vec<f64>>,
    /// The command the robot was given last.
    pub last_command: Command,
    /// Collisions over the last iterations (the "trapped" flag).
    pub recent_collisions: CollisionWindow,
    /// A collision in the iteration being counted.
    collided: bool,
}

impl Default for RobotHistory {
    fn default() -> Self {
        Self {
            collisions: 0,
            rear_contacts: 0,
            attractive: 0,
            captures: 0,
            monotonies: 0,
            trail: Vec::new(),
            trail_iterations: Vec::new(),
            trail_generation: 0,
            trail_halvings: 0,
            marks: VecDeque::new(),
            marks_pushed: 0,
            evolution_repulsive: vec![PlotPoint::new(0.0, 0.0)],
            evolution_attractive: vec![PlotPoint::new(0.0, 0.0)],
            monotony_iterations: Vec::new(),
            winners: VecDeque::new(),
            last_command: Command::default(),
            recent_collisions: CollisionWindow::default(),
            collided: false,
        }
    }
}

impl RobotHistory {
    /// Counts one of the session's events and marks contacts on the world.
    pub(crate) fn count(&mut self, kind: EventKind, iteration: u64, position: [f32; 2]) {
        let at = iteration as f64;
        match kind {
            EventKind::Repulsive | EventKind::Rear => {
                self.collided = true;
                if kind == EventKind::Rear {
                    self.rear_contacts += 1;
                } else {
                    self.collisions += 1;
                }
                self.evolution_repulsive.push(PlotPoint::new(
                    at,
                    (self.collisions + self.rear_contacts) as f64,
                ));
                self.push_mark(Mark {
                    position,
                    repulsive: true,
                    iteration,
                });
            }
            EventKind::Attractive => {
                self.attractive += 1;
                self.evolution_attractive
                    .push(PlotPoint::new(at, self.attractive as f64));
                self.push_mark(Mark {
                    position,
                    repulsive: false,
                    iteration,
                });
            }
            EventKind::Capture => self.captures += 1,
            EventKind::Monotony => {
                self.monotonies += 1;
                self.monotony_iterations.push(at);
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

    /// The iteration is over: whether it had a collision goes into the trapped window.
    pub(crate) fn end_iteration(&mut self) {
        self.recent_collisions
            .record(std::mem::take(&mut self.collided));
    }

    /// Whether the robot collided on most of the last iterations.
    pub fn is_trapped(&self) -> bool {
        self.recent_collisions.trapped()
    }

    /// Drops the trajectory and the marks (Clear trails, a new phase).
    pub fn clear_trail(&mut self) {
        self.trail.clear();
        self.trail_iterations.clear();
        self.marks.clear();
        self.trail_generation += 1;
    }

    /// Keeps about the last `length` iterations of trajectory and marks at iteration `now`:
    /// once the oldest kept is half a length too old, those older than `length` go (so the
    /// trail layer is redrawn once every half length, not at every iteration).
    pub(crate) fn limit_trail(&mut self, now: u64, length: u64) {
        let too_old = now.saturating_sub(length + length / 2);
        let oldest_point = self.trail_iterations.first().copied();
        let oldest_mark = self.marks.front().map(|m| m.iteration);
        let due = [oldest_point, oldest_mark]
            .into_iter()
            .flatten()
            .any(|i| i < too_old);
        if !due {
            return;
        }
        let keep_from = now.saturating_sub(length);
        let cut = self.trail_iterations.partition_point(|&i| i < keep_from);
        self.trail.drain(..cut);
        self.trail_iterations.drain(..cut);
        while self.marks.front().is_some_and(|m| m.iteration < keep_from) {
            self.marks.pop_front();
        }
        self.trail_generation += 1;
    }

    /// Extends the trail to `p` at `iteration` when it is far enough from the last point.
    pub(crate) fn follow(&mut self, p: [f32; 2], iteration: u64) {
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
            let mut k = 0;
            self.trail_iterations.retain(|_| {
                k += 1;
                k % 2 == 0
            });
            self.trail_halvings += 1;
        }
        self.trail.push(p);
        self.trail_iterations.push(iteration);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_counts_the_last_thousand_iterations() {
        let mut w = CollisionWindow::default();
        for _ in 0..TRAPPED_WINDOW - 1 {
            w.record(true);
        }
        assert!(!w.trapped(), "not a full window yet");
        w.record(true);
        assert!(w.trapped());
        assert_eq!(w.collisions(), TRAPPED_WINDOW);
        // Free again: after 500 free iterations, 500 of 1000 had a collision, not most.
        for _ in 0..TRAPPED_WINDOW / 2 - 1 {
            w.record(false);
        }
        assert!(w.trapped());
        w.record(false);
        assert!(!w.trapped());
        assert_eq!(w.collisions(), TRAPPED_WINDOW / 2);
        for _ in 0..3 * TRAPPED_WINDOW {
            w.record(false);
        }
        assert_eq!(w.collisions(), 0);
    }

    #[test]
    fn a_trail_limit_keeps_the_last_iterations() {
        let mut r = RobotHistory::default();
        for i in 0..1000u64 {
            r.follow([i as f32 * 2.0, 0.0], i);
            if i % 10 == 0 {
                r.count(EventKind::Repulsive, i, [0.0, 0.0]);
            }
            r.limit_trail(i, 100);
        }
        let oldest = r.trail_iterations[0];
        assert!((999 - 150..=999 - 100).contains(&oldest), "{oldest}");
        assert_eq!(r.trail.len(), r.trail_iterations.len());
        assert!(r.marks.front().unwrap().iteration >= oldest);
        assert!(r.trail_generation > 0);
        r.clear_trail();
        assert!(r.trail.is_empty() && r.marks.is_empty());
    }
}
