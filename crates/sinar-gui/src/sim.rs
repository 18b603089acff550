//! The live simulation: a [`World`] and one driver per robot, stepped on the UI thread within a
//! time budget per frame, with the counters, trails and histories the views draw.
//!
//! Robots are driven through [`Brain`]: a local CONAR controller (with its neural views and
//! parameter panel), a remote controller over TCP ([`crate::remote::RemoteLink`]), or any other
//! [`Controller`] behind a `Box<dyn Controller>`.

use crate::remote::RemoteLink;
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
    /// A controller in another process, over TCP (`sinar connect`, the Python example...).
    Remote(Box<RemoteLink>),
    /// Anything else that maps frames to commands.
    External {
        label: String,
        controller: Box<dyn Controller>,
    },
}

impl Brain {
    pub fn conar(&self) -> Option<&Conar> {
        match self {
            Brain::Conar(c) => Some(c),
            _ => None,
        }
    }

    pub fn conar_mut(&mut self) -> Option<&mut Conar> {
        match self {
            Brain::Conar(c) => Some(c),
            _ => None,
        }
    }

    pub fn remote(&self) -> Option<&RemoteLink> {
        match self {
            Brain::Remote(r) => Some(r),
            _ => None,
        }
    }

    pub fn remote_mut(&mut self) -> Option<&mut RemoteLink> {
        match self {
            Brain::Remote(r) => Some(r),
            _ => None,
        }
    }

    /// A remote controller still connected.
    pub fn is_live_remote(&self) -> bool {
        self.remote().is_some_and(RemoteLink::is_connected)
    }

    pub fn label(&self) -> String {
        match self {
            Brain::Conar(c) => format!("CONAR ({})", c.params().variant),
            Brain::Remote(r) => format!(
                "remote `{}` at {}{}",
                r.client(),
                r.peer(),
                if r.is_connected() {
                    ""
                } else {
                    " (disconnected)"
                }
            ),
            Brain::External { label, .. } => label.clone(),
        }
    }
}

impl Controller for Brain {
    fn step(&mut self, frame: &sinar_proto::SensorFrame) -> Command {
        match self {
            Brain::Conar(c) => c.step(frame),
            Brain::Remote(r) => r.step(frame),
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
    /// The local controller set aside while a remote one drives the robot.
    pub local: Option<Box<Conar>>,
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

impl RobotRun {
    pub fn new(brain: Brain) -> Self {
        Self {
            brain,
            local: None,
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

/// The redraw interval the stepping budget aims at, at full speed (about 36 redraws per
/// second: a margin over the 30 the view must keep).
pub const FRAME_TARGET: Duration = Duration::from_millis(28);
/// The stepping budget per frame at full speed is kept within these bounds.
pub const BUDGET_MAX: Duration = Duration::from_millis(8);
pub const BUDGET_MIN: Duration = Duration::from_millis(1);

static NEXT_SIM_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// The live run.
pub struct Sim {
    pub world: World,
    pub robots: Vec<RobotRun>,
    pub state: RunState,
    pub speed: Speed,
    /// Finish automatically at this iteration.
    pub limit: Option<u64>,
    /// Wall-clock budget for stepping per frame at `Speed::Max` (see [`Sim::adapt_budget`]).
    pub budget: Duration,
    /// Time spent stepping in the last frame.
    pub last_advance: Duration,
    id: u64,
    pending: f64,
    commands: Vec<Command>,
    /// Iterations made in the last frame (for the status line).
    pub last_batch: u64,
    /// Offset added to world iterations (script phases count on).
    pub iteration_offset: u64,
    /// Robots whose next command brings their speed back to the start speed (a new controller
    /// took over a robot a departed remote controller had stopped).
    restart: Vec<bool>,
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
            budget: BUDGET_MAX,
            last_advance: Duration::ZERO,
            id: NEXT_SIM_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            pending: 0.0,
            commands: vec![Command::default(); n],
            last_batch: 0,
            iteration_offset: 0,
            restart: vec![false; n],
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
            r.trail_generation += 1;
            r.marks.clear();
        }
        self.commands = vec![Command::default(); self.robots.len()];
        self.restart = vec![false; self.robots.len()];
        self.world = world;
        self.iteration_offset = offset;
    }

    pub fn iteration(&self) -> u64 {
        self.iteration_offset + self.world.iteration()
    }

    /// Unique per simulation built in this process (caches key on it).
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Ties the stepping budget at full speed to the redraw target: `interval` is the time
    /// between the last two frames, of which [`Sim::last_advance`] went to stepping; the rest
    /// (building the UI, tessellating, rasterising, presenting) is what the display costs.
    /// The budget is what is left of [`FRAME_TARGET`] after that cost, within [`BUDGET_MIN`]
    /// and [`BUDGET_MAX`], smoothed over a few frames. On a fast display the world gets the
    /// full 8 ms per frame; where the display itself is slow (software rendering), the world
    /// yields time to it so that the view stays smooth.
    pub fn adapt_budget(&mut self, interval: Duration) {
        let display = interval
            .saturating_sub(self.last_advance)
            .min(Duration::from_millis(200));
        let wanted = FRAME_TARGET
            .saturating_sub(display)
            .clamp(BUDGET_MIN, BUDGET_MAX);
        let smoothed = self.budget.as_secs_f64() * 0.75 + wanted.as_secs_f64() * 0.25;
        self.budget = Duration::from_secs_f64(smoothed).clamp(BUDGET_MIN, BUDGET_MAX);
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

    /// Hands robot `slot` to a new driver: its next command also brings its speed back to the
    /// start speed (a robot whose remote controller went away was stopped).
    pub fn restart_robot(&mut self, slot: usize) {
        let departed = self
            .robots
            .get(slot)
            .and_then(|r| r.brain.remote())
            .is_some_and(|r| !r.is_connected());
        if let Some(r) = self.restart.get_mut(slot) {
            *r = !departed;
        }
    }

    /// Swaps the drivers (brain and set-aside local controller) of two robots; their bodies and
    /// counters stay where they are.
    pub fn swap_drivers(&mut self, a: usize, b: usize) {
        if a == b || a >= self.robots.len() || b >= self.robots.len() {
            return;
        }
        let (lo, hi) = (a.min(b), a.max(b));
        let (left, right) = self.robots.split_at_mut(hi);
        std::mem::swap(&mut left[lo].brain, &mut right[0].brain);
        std::mem::swap(&mut left[lo].local, &mut right[0].local);
        self.restart_robot(a);
        self.restart_robot(b);
    }

    /// One iteration: every controller answers its frame, then the world steps.
    pub fn step_once(&mut self) {
        if self.state == RunState::Finished {
            return;
        }
        let start_speed = self.world.robot_params().speed;
        for (slot, robot) in self.robots.iter_mut().enumerate() {
            let mut c = robot.brain.step(&self.world.frames()[slot]);
            if std::mem::take(&mut self.restart[slot]) {
                c.velocity_delta = start_speed - self.world.robots()[slot].speed;
            }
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
                        r,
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
                        r,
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
                    r.trail_halvings += 1;
                }
                r.trail.push(p);
            }
            if let Some(c) = r.brain.conar() {
                // Once the history is full, the oldest row is reused: no allocation per step.
                let mut row = if r.winners.len() >= WINNER_HISTORY {
                    r.winners.pop_front().unwrap_or_default()
                } else {
                    Vec::new()
                };
                row.clear();
                row.extend_from_slice(c.proximity().outputs());
                r.winners.push_back(row);
            }
        }
        if self.limit.is_some_and(|l| self.iteration() >= l) {
            self.state = RunState::Finished;
        }
    }

    /// Runs the iterations due in a frame `dt` seconds long. Returns how many ran.
    pub fn advance(&mut self, dt: f64) -> u64 {
        self.last_advance = Duration::ZERO;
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
        self.last_advance = started.elapsed();
        n
    }
}

fn push_mark(r: &mut RobotRun, m: Mark) {
    if r.marks.len() >= MARK_CAP {
        r.marks.pop_front();
    }
    r.marks.push_back(m);
    r.marks_pushed += 1;
}
