//! The live simulation: a [`World`] and one driver per robot, stepped on the UI thread within a
//! time budget per frame, with the counters, trails and histories the views draw.
//!
//! Robots are driven through [`Brain`]: a local CONAR controller (with its neural views and
//! parameter panel) or any other [`Controller`] behind a `Box<dyn Controller>`. The second is the
//! seam for remote robots over TCP: a networked client only has to implement `Controller`.

use conar::Conar;
use egui_plot::PlotPoint;
use sinar_proto::{Command, Controller};
use sinar_world::{Environment, EventKind, Pose, World};
use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// Who drives a robot.
pub enum Brain {
    /// The in-process neural controller.
    Conar(Box<Conar>),
    /// Anything else that maps frames to commands (e.g. a remote controller over TCP).
    External {
        label: String,
        controller: Box<dyn Controller>,
    },
}

impl Brain {
    pub fn conar(&self) -> Option<&Conar> {
        match self {
            Brain::Conar(c) => Some(c),
            Brain::External { .. } => None,
        }
    }

    pub fn conar_mut(&mut self) -> Option<&mut Conar> {
        match self {
            Brain::Conar(c) => Some(c),
            Brain::External { .. } => None,
        }
    }

    pub fn label(&self) -> String {
        match self {
            Brain::Conar(c) => format!("CONAR ({})", c.params().variant),
            Brain::External { label, .. } => label.clone(),
        }
    }
}

impl Controller for Brain {
    fn step(&mut self, frame: &sinar_proto::SensorFrame) -> Command {
        match self {
            Brain::Conar(c) => c.step(frame),
            Brain::External { controller, .. } => controller.step(frame),
        }
    }
}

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
    pub brain: Brain,
    pub collisions: u64,
    pub rear_contacts: u64,
    pub attractive: u64,
    pub captures: u64,
    pub monotonies: u64,
    /// Trajectory in world coordinates (a point every 1.5 units moved).
    pub trail: Vec<[f32; 2]>,
    pub marks: VecDeque<Mark>,
    /// Learning evolution: accumulated repulsive and attractive contacts over iterations.
    pub evolution_repulsive: Vec<PlotPoint>,
    pub evolution_attractive: Vec<PlotPoint>,
    pub monotony_iterations: Vec<f64>,
    /// PI winner outputs per column, newest last.
    pub winners: VecDeque<Vec<f64>>,
    pub last_command: Command,
}

impl RobotRun {
    pub fn new(brain: Brain) -> Self {
        Self {
            brain,
            collisions: 0,
            rear_contacts: 0,
            attractive: 0,
            captures: 0,
            monotonies: 0,
            trail: Vec::new(),
            marks: VecDeque::new(),
            evolution_repulsive: vec![PlotPoint::new(0.0, 0.0)],
            evolution_attractive: vec![PlotPoint::new(0.0, 0.0)],
            monotony_iterations: Vec::new(),
            winners: VecDeque::new(),
            last_command: Command::default(),
        }
    }
}

/// How fast the world runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Speed {
    /// Iterations per second (slow motion up to a few thousand).
    PerSecond(f64),
    /// As fast as the machine goes, within a time budget per displayed frame.
    Max,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunState {
    /// Built, not started (or reset).
    Ready,
    Running,
    Paused,
    /// Finished: frozen until reset.
    Finished,
}

/// The live run.
pub struct Sim {
    pub world: World,
    pub robots: Vec<RobotRun>,
    pub state: RunState,
    pub speed: Speed,
    /// Finish automatically at this iteration.
    pub limit: Option<u64>,
    /// Wall-clock budget for stepping per frame at `Speed::Max`.
    pub budget: Duration,
    pending: f64,
    commands: Vec<Command>,
    /// Iterations made in the last frame (for the status line).
    pub last_batch: u64,
    /// Offset added to world iterations (script phases count on).
    pub iteration_offset: u64,
}

impl Sim {
    /// A world of `env` with one robot per pose.
    pub fn new(
        env: &Environment,
        poses: &[Pose],
        brains: Vec<Brain>,
        seed: u64,
    ) -> Result<Self, String> {
        let mut world = World::new(env, poses, seed).map_err(|e| e.to_string())?;
        world.observe();
        let n = brains.len();
        Ok(Self {
            world,
            robots: brains.into_iter().map(RobotRun::new).collect(),
            state: RunState::Ready,
            speed: Speed::Max,
            limit: None,
            budget: Duration::from_millis(8),
            pending: 0.0,
            commands: vec![Command::default(); n],
            last_batch: 0,
            iteration_offset: 0,
        })
    }

    /// Swaps in a new world (the next phase of a script), keeping the controllers and the
    /// counters; `brains` are added for robots the old world did not have.
    pub fn replace_world(&mut self, mut world: World, brains: Vec<Brain>, offset: u64) {
        world.observe();
        for b in brains {
            self.robots.push(RobotRun::new(b));
        }
        self.robots.truncate(world.robots().len());
        for r in &mut self.robots {
            r.trail.clear();
            r.marks.clear();
        }
        self.commands = vec![Command::default(); self.robots.len()];
        self.world = world;
        self.iteration_offset = offset;
    }

    pub fn iteration(&self) -> u64 {
        self.iteration_offset + self.world.iteration()
    }

    pub fn start(&mut self) {
        if self.state != RunState::Finished {
            self.state = RunState::Running;
        }
    }

    pub fn pause(&mut self) {
        if self.state == RunState::Running {
            self.state = RunState::Paused;
        }
    }

    pub fn finish(&mut self) {
        self.state = RunState::Finished;
    }

    /// One iteration: every controller answers its frame, then the world steps.
    pub fn step_once(&mut self) {
        if self.state == RunState::Finished {
            return;
        }
        for (slot, robot) in self.robots.iter_mut().enumerate() {
            let c = robot.brain.step(&self.world.frames()[slot]);
            self.commands[slot] = c;
            robot.last_command = c;
        }
        self.world.step(&self.commands);
        let it = self.iteration() as f64;
        for e in self.world.events() {
            let Some(r) = self.robots.get_mut(e.robot) else {
                continue;
            };
            let pos = [e.position.0 as f32, e.position.1 as f32];
            match e.kind {
                EventKind::RepulsiveContact { sensor } => {
                    if sensor.is_some() {
                        r.collisions += 1;
                    } else {
                        r.rear_contacts += 1;
                    }
                    r.evolution_repulsive
                        .push(PlotPoint::new(it, (r.collisions + r.rear_contacts) as f64));
                    push_mark(
                        &mut r.marks,
                        Mark {
                            position: pos,
                            repulsive: true,
                        },
                    );
                }
                EventKind::AttractiveContact { .. } => {
                    r.attractive += 1;
                    r.evolution_attractive
                        .push(PlotPoint::new(it, r.attractive as f64));
                    push_mark(
                        &mut r.marks,
                        Mark {
                            position: pos,
                            repulsive: false,
                        },
                    );
                }
                EventKind::Capture => r.captures += 1,
            }
        }
        for (slot, r) in self.robots.iter_mut().enumerate() {
            if self.commands[slot].monotony {
                r.monotonies += 1;
                r.monotony_iterations.push(it);
            }
            let pose = self.world.robots()[slot].pose;
            let p = [pose.x as f32, pose.y as f32];
            let far = r
                .trail
                .last()
                .is_none_or(|q| (q[0] - p[0]).hypot(q[1] - p[1]) >= TRAIL_STEP);
            if far {
                if r.trail.len() >= TRAIL_CAP {
                    // Keep the whole path at half the resolution.
                    let mut k = 0;
                    r.trail.retain(|_| {
                        k += 1;
                        k % 2 == 0
                    });
                }
                r.trail.push(p);
            }
            if let Some(c) = r.brain.conar() {
                if r.winners.len() >= WINNER_HISTORY {
                    r.winners.pop_front();
                }
                r.winners.push_back(c.proximity().outputs().to_vec());
            }
        }
        if self.limit.is_some_and(|l| self.iteration() >= l) {
            self.state = RunState::Finished;
        }
    }

    /// Runs the iterations due in a frame `dt` seconds long. Returns how many ran.
    pub fn advance(&mut self, dt: f64) -> u64 {
        if self.state != RunState::Running {
            self.last_batch = 0;
            return 0;
        }
        let started = Instant::now();
        let mut n = 0;
        match self.speed {
            Speed::Max => {
                while self.state == RunState::Running && started.elapsed() < self.budget {
                    for _ in 0..16 {
                        self.step_once();
                        n += 1;
                        if self.state != RunState::Running {
                            break;
                        }
                    }
                }
            }
            Speed::PerSecond(rate) => {
                self.pending += rate * dt.clamp(0.0, 0.25);
                while self.pending >= 1.0
                    && self.state == RunState::Running
                    && started.elapsed() < self.budget
                {
                    self.pending -= 1.0;
                    self.step_once();
                    n += 1;
                }
                self.pending = self.pending.min(rate.max(1.0));
            }
        }
        self.last_batch = n;
        n
    }
}

fn push_mark(marks: &mut VecDeque<Mark>, m: Mark) {
    if marks.len() >= MARK_CAP {
        marks.pop_front();
    }
    marks.push_back(m);
}
