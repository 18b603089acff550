//! The live simulation: a lab [`Session`] of the world and one driver per robot, stepped on the
//! UI thread within a time budget per frame, with the counters, trails and histories the views
//! draw.
//!
//! Robots are driven through [`Brain`]: a local CONAR controller (with its neural views and
//! parameter panel), a remote controller over TCP ([`crate::remote_link::RemoteLink`]), or any other
//! [`Controller`] behind a `Box<dyn Controller>`. Remote controllers answer on threads of their
//! own: an iteration is made once every one of them has answered, and a frame in between waits
//! for them only within its stepping budget.

#[cfg(not(target_arch = "wasm32"))]
use crate::remote_link::RemoteLink;
use crate::robot_history::RobotHistory;
use conar::Conar;
use sensorimotor::{Command, Controller, ControllerGroup, SensorFrame};
use sinar_session::Session;
use sinar_world::{Environment, Pose, World};
use std::hash::{DefaultHasher, Hasher};
use std::ops::ControlFlow;
use std::time::Duration;
use web_time::Instant;

/// Who drives a robot.
pub enum Brain {
    /// The in-process neural controller.
    Conar(Box<Conar>),
    /// A controller in another process, over TCP (`sinar connect`, the Python example...).
    /// Not in a page, which has no sockets.
    #[cfg(not(target_arch = "wasm32"))]
    Remote(Box<RemoteLink>),
    /// Anything else that maps frames to commands.
    External {
        /// What the panels call it.
        label: String,
        /// The controller.
        controller: Box<dyn Controller>,
    },
}

impl Brain {
    /// The CONAR controller, if this is one.
    pub fn conar(&self) -> Option<&Conar> {
        match self {
            Brain::Conar(c) => Some(c),
            _ => None,
        }
    }

    /// The CONAR controller, if this is one, to change.
    pub fn conar_mut(&mut self) -> Option<&mut Conar> {
        match self {
            Brain::Conar(c) => Some(c),
            _ => None,
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    /// The remote controller, if this is one.
    pub fn remote(&self) -> Option<&RemoteLink> {
        match self {
            Brain::Remote(r) => Some(r),
            _ => None,
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    /// The remote controller, if this is one, to change.
    pub fn remote_mut(&mut self) -> Option<&mut RemoteLink> {
        match self {
            Brain::Remote(r) => Some(r),
            _ => None,
        }
    }

    /// A remote controller: `Some(whether it is connected)`; none for the others.
    pub fn remote_connection(&self) -> Option<bool> {
        match self {
            #[cfg(not(target_arch = "wasm32"))]
            Brain::Remote(r) => Some(r.is_connected()),
            _ => None,
        }
    }

    /// Who drives, in words (the controller panel's "Driven by").
    pub fn label(&self) -> String {
        match self {
            Brain::Conar(c) => format!("CONAR ({})", c.params().variant),
            #[cfg(not(target_arch = "wasm32"))]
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

/// A robot's driver: the brain that drives it now, and the local controller set aside while a
/// remote one does.
pub struct Driver {
    /// Who drives the robot now.
    pub brain: Brain,
    /// The local controller set aside while a remote one drives.
    pub local: Option<Box<Conar>>,
    /// The velocity adjustment that replaces the brain's in its next command: it brings the
    /// robot back to the start speed after a new driver took over (a robot whose remote
    /// controller went away was stopped).
    restart: Option<f64>,
}

impl Driver {
    /// A driver with `brain` and nothing set aside.
    pub fn new(brain: Brain) -> Self {
        Self {
            brain,
            local: None,
            restart: None,
        }
    }
}

/// Every robot's driver, by robot: the live session's controller group.
#[derive(Default)]
pub struct Drivers(pub Vec<Driver>);

impl Drivers {
    /// Sends every remote controller the frame it is to answer next (once per iteration), then
    /// waits for their commands until `deadline` at most. Whether all are back (or gone).
    #[cfg(not(target_arch = "wasm32"))]
    fn fetch_remote_answers(&mut self, frames: &[SensorFrame], deadline: Instant) -> bool {
        for (driver, frame) in self.0.iter_mut().zip(frames) {
            if let Brain::Remote(link) = &mut driver.brain {
                link.ask(frame);
            }
        }
        let mut all = true;
        for driver in &mut self.0 {
            if let Brain::Remote(link) = &mut driver.brain {
                all &= link.wait_answer(deadline);
            }
        }
        all
    }
}

impl ControllerGroup for Drivers {
    fn robots(&self) -> usize {
        self.0.len()
    }

    fn answer_all(&mut self, frames: &[SensorFrame], commands: &mut [Command]) -> ControlFlow<()> {
        for ((driver, frame), command) in self.0.iter_mut().zip(frames).zip(commands) {
            let mut c = match &mut driver.brain {
                Brain::Conar(c) => c.step(frame),
                #[cfg(not(target_arch = "wasm32"))]
                Brain::Remote(r) => r.step(frame),
                Brain::External { controller, .. } => controller.step(frame),
            };
            if let Some(delta) = driver.restart.take() {
                c.velocity_delta = delta;
            }
            *command = c;
        }
        ControlFlow::Continue(())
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
/// Where the run is.
pub enum RunState {
    /// Built, not started (or reset).
    Ready,
    /// Stepping.
    Running,
    /// Stopped for now; Start goes on.
    Paused,
    /// Finished: frozen until reset.
    Finished,
}

/// The redraw interval the stepping budget aims at, at full speed: 19 ms, so that the rate
/// stays at or above 50 redraws per second, a margin over the 30 the view must keep (the world
/// takes what the display leaves of it). Intervals scatter a millisecond or two around the aim
/// (frame pacing, the smoothing of the budget), so aiming at exactly 20 ms gave 48.8 a second
/// under software rendering.
pub const FRAME_TARGET: Duration = Duration::from_millis(19);
/// The stepping budget per frame at full speed is kept within these bounds.
pub const BUDGET_MAX: Duration = Duration::from_millis(8);
/// The stepping budget's lower bound (see [`BUDGET_MAX`]).
pub const BUDGET_MIN: Duration = Duration::from_millis(1);

static NEXT_SIM_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// The live run.
pub struct Sim {
    session: Session<Drivers>,
    /// Every robot's counters and histories, by robot.
    pub robots: Vec<RobotHistory>,
    /// Where the run is.
    pub state: RunState,
    /// How fast it steps.
    pub speed: Speed,
    /// Finish automatically at this iteration.
    pub limit: Option<u64>,
    /// Wall-clock budget for stepping per frame at `Speed::Max` (see [`Sim::adapt_budget`]).
    pub budget: Duration,
    /// Time spent stepping in the last frame.
    pub last_advance: Duration,
    id: u64,
    pending: f64,
    /// Iterations made in the last frame (for the status line).
    pub last_batch: u64,
    /// An iteration asked for by [`Sim::step_once`] while remote controllers were still
    /// thinking: the next frames make it.
    step_requested: bool,
    /// Keep only the last this many iterations of trajectory and marks (none: all).
    pub trail_length: Option<u64>,
    /// Wall-clock time spent running (pauses left out).
    pub running_for: Duration,
    /// Iterations per second of wall-clock time, smoothed over the last frames.
    pub rate: f64,
    /// Every event of the run so far, folded (see [`Sim::fingerprint`]).
    events: DefaultHasher,
}

impl Sim {
    /// A world of `env` with one robot per pose.
    pub fn new(
        env: &Environment,
        poses: &[Pose],
        brains: Vec<Brain>,
        seed: u64,
    ) -> Result<Self, String> {
        let drivers = Drivers(brains.into_iter().map(Driver::new).collect());
        let session = Session::new(env, poses, drivers, seed).map_err(|e| e.to_string())?;
        Ok(Self::from_session(session))
    }

    /// The live run of `session` (which keeps no event log: the views keep their own, bounded,
    /// histories).
    pub fn from_session(session: Session<Drivers>) -> Self {
        let n = session.robot_ids().len();
        Self {
            session: session.without_log(),
            robots: (0..n).map(|_| RobotHistory::default()).collect(),
            state: RunState::Ready,
            speed: Speed::Max,
            limit: None,
            budget: BUDGET_MAX,
            last_advance: Duration::ZERO,
            id: NEXT_SIM_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            pending: 0.0,
            last_batch: 0,
            step_requested: false,
            trail_length: None,
            running_for: Duration::ZERO,
            rate: 0.0,
            events: DefaultHasher::new(),
        }
    }

    /// Swaps in the session of the next phase of a script, keeping the counters of the robots
    /// that stay (the trails and marks start anew).
    pub fn replace_session(&mut self, session: Session<Drivers>) {
        let n = session.robot_ids().len();
        self.robots.resize_with(n, RobotHistory::default);
        for r in &mut self.robots {
            r.clear_trail();
        }
        self.session = session.without_log();
        self.step_requested = false;
    }

    /// The drivers, taken out of the session (which is left without any): to build the next
    /// phase's session with them, or to keep the remote ones when the run ends.
    pub fn take_drivers(&mut self) -> Drivers {
        std::mem::take(self.session.controllers_mut())
    }

    /// The session that steps the world and the drivers.
    pub fn session(&self) -> &Session<Drivers> {
        &self.session
    }

    /// The world.
    pub fn world(&self) -> &World {
        self.session.world()
    }

    /// The world, to move its objects and robots by hand.
    pub fn world_mut(&mut self) -> &mut World {
        self.session.world_mut()
    }

    /// Every robot's driver, by robot.
    pub fn drivers(&self) -> &[Driver] {
        &self.session.controllers().0
    }

    /// Every robot's driver, to change.
    pub fn drivers_mut(&mut self) -> &mut [Driver] {
        &mut self.session.controllers_mut().0
    }

    /// Who drives robot `i`.
    pub fn brain(&self, i: usize) -> Option<&Brain> {
        self.drivers().get(i).map(|d| &d.brain)
    }

    /// Who drives robot `i`, to change.
    pub fn brain_mut(&mut self, i: usize) -> Option<&mut Brain> {
        self.drivers_mut().get_mut(i).map(|d| &mut d.brain)
    }

    /// The iterations made.
    pub fn iteration(&self) -> u64 {
        self.session.iteration()
    }

    /// The run's fingerprint: every event so far (iteration, robot, kind, place, to the bit)
    /// and the robots' poses and speeds now, hashed. The same environment and seeds give the
    /// same fingerprint natively and in the page ([`crate::fingerprint`]).
    pub fn fingerprint(&self) -> u64 {
        let mut h = self.events.clone();
        h.write_u64(self.iteration());
        for r in self.world().robots() {
            for v in [r.pose.x, r.pose.y, r.pose.heading_deg, r.speed] {
                h.write_u64(v.to_bits());
            }
        }
        h.finish()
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

    /// Runs (from ready or paused; a finished run stays finished).
    pub fn start(&mut self) {
        if self.state != RunState::Finished {
            self.state = RunState::Running;
        }
    }

    /// Pauses a running run.
    pub fn pause(&mut self) {
        if self.state == RunState::Running {
            self.state = RunState::Paused;
        }
    }

    /// Finishes the run: frozen until reset.
    pub fn finish(&mut self) {
        self.state = RunState::Finished;
        self.step_requested = false;
    }

    /// Hands robot `slot` to a new driver: its next command also brings its speed back to the
    /// start speed (a robot whose remote controller went away was stopped).
    pub fn restart_robot(&mut self, slot: usize) {
        let world = self.session.world();
        let Some(robot) = world.robots().get(slot) else {
            return;
        };
        let delta = world.robot_params().speed - robot.speed;
        if let Some(driver) = self.drivers_mut().get_mut(slot) {
            let departed = driver.brain.remote_connection() == Some(false);
            driver.restart = (!departed).then_some(delta);
        }
    }

    /// Swaps the drivers (brain and set-aside local controller) of two robots; their bodies and
    /// counters stay where they are.
    pub fn swap_drivers(&mut self, a: usize, b: usize) {
        let drivers = self.drivers_mut();
        if a == b || a >= drivers.len() || b >= drivers.len() {
            return;
        }
        let (lo, hi) = (a.min(b), a.max(b));
        let (left, right) = drivers.split_at_mut(hi);
        std::mem::swap(&mut left[lo].brain, &mut right[0].brain);
        std::mem::swap(&mut left[lo].local, &mut right[0].local);
        self.restart_robot(a);
        self.restart_robot(b);
    }

    /// Whether every remote controller has answered the current frames, waiting for them
    /// until `deadline` at most (it asks those not asked yet).
    fn remote_answers_ready(&mut self, deadline: Instant) -> bool {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let (drivers, world) = self.session.controllers_and_world();
            drivers.fetch_remote_answers(world.frames(), deadline)
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = deadline;
            true
        }
    }

    /// Takes what remote controllers sent since the last frame (counters, commands, faults)
    /// without waiting.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn poll_remotes(&mut self) {
        for driver in self.drivers_mut() {
            if let Brain::Remote(link) = &mut driver.brain {
                link.poll();
            }
        }
    }

    /// One iteration: every controller answers its frame, then the world steps. While a
    /// remote controller has not answered yet, the iteration is asked for and left to the
    /// next frames ([`Sim::advance`] makes it); returns whether it was made now.
    pub fn step_once(&mut self) -> bool {
        if self.state == RunState::Finished {
            return false;
        }
        if !self.remote_answers_ready(Instant::now()) {
            self.step_requested = true;
            return false;
        }
        self.step_requested = false;
        self.make_step();
        true
    }

    /// The iteration, once every controller can answer at once.
    fn make_step(&mut self) {
        let events = self
            .session
            .step()
            .expect("the live run's drivers never end a run");
        for e in events {
            // Only fixed-width integers go in, so that the page (32-bit) folds the same.
            for word in [
                e.iteration,
                e.robot as u64,
                e.kind as u64,
                e.x.to_bits(),
                e.y.to_bits(),
            ] {
                self.events.write_u64(word);
            }
            if let Some(r) = self.robots.get_mut(e.robot) {
                r.count(e.kind, e.iteration, [e.x as f32, e.y as f32]);
            }
        }
        let world = self.session.world();
        let drivers = &self.session.controllers().0;
        let commands = self.session.commands();
        let iteration = self.session.iteration();
        for (slot, r) in self.robots.iter_mut().enumerate() {
            r.last_command = commands[slot];
            r.end_iteration();
            let pose = world.robots()[slot].pose;
            r.follow([pose.x as f32, pose.y as f32], iteration);
            if let Some(length) = self.trail_length {
                r.limit_trail(iteration, length);
            }
            if let Some(c) = drivers[slot].brain.conar() {
                r.remember_winners(c);
            }
        }
        if self.limit.is_some_and(|l| self.iteration() >= l) {
            self.finish();
        }
    }

    /// Runs the iterations due in a frame `dt` seconds long (and an iteration asked for while
    /// paused). Returns how many ran. Waiting for remote controllers counts against the
    /// budget: a stalled one holds up the world, not the frame.
    pub fn advance(&mut self, dt: f64) -> u64 {
        let was_running = self.state == RunState::Running;
        let n = self.advance_within_budget(dt);
        if was_running {
            // A frame after a long pause or a stall counts for a quarter of a second at most.
            let dt = dt.clamp(0.0, 0.25);
            self.running_for += Duration::from_secs_f64(dt);
            if dt > 0.0 {
                self.rate = 0.9 * self.rate + 0.1 * (n as f64 / dt);
            }
        }
        n
    }

    fn advance_within_budget(&mut self, dt: f64) -> u64 {
        self.last_advance = Duration::ZERO;
        let started = Instant::now();
        let deadline = started + self.budget;
        let mut n = 0;
        if self.step_requested && self.state != RunState::Running {
            if self.remote_answers_ready(deadline) {
                self.step_once();
                n += 1;
            }
            self.last_batch = n;
            self.last_advance = started.elapsed();
            return n;
        }
        if self.state != RunState::Running {
            self.last_batch = 0;
            return 0;
        }
        match self.speed {
            Speed::Max => {
                'budget: while self.state == RunState::Running && Instant::now() < deadline {
                    for _ in 0..16 {
                        if !self.remote_answers_ready(deadline) {
                            break 'budget;
                        }
                        self.make_step();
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
                    && Instant::now() < deadline
                {
                    if !self.remote_answers_ready(deadline) {
                        break;
                    }
                    self.pending -= 1.0;
                    self.make_step();
                    n += 1;
                }
                self.pending = self.pending.min(rate.max(1.0));
            }
        }
        self.step_requested = false;
        self.last_batch = n;
        self.last_advance = started.elapsed();
        n
    }
}
