//! Run control: the live simulation built from the document (or a script's phase), the robots'
//! controller set-ups, its pace, and who drives each robot (local CONAR or remote controllers).
//!
//! The document belongs to the editor; the operations that build a run from it, or show a
//! script's phase in it, are handed it.

use crate::doc::Doc;
use crate::options::Options;
#[cfg(not(target_arch = "wasm32"))]
use crate::remote_link::{Incoming, RemoteLink};
#[cfg(not(target_arch = "wasm32"))]
use crate::remote_robots::RemoteRobots;
use crate::robot_config::RobotConfig;
use crate::script::ScriptRun;
use crate::sim::{Brain, RunState, Sim, Speed};
use crate::status::Status;
use conar::{Conar, Variant};
#[cfg(not(target_arch = "wasm32"))]
use sinar_net::server::RunInfo;
use sinar_world::{Pose, StartPose};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The seed of robot `i`'s first controller.
fn default_seed(i: usize) -> u64 {
    1000 + i as u64
}

/// The simulation and everything it is built from.
pub struct RunControl {
    /// The live simulation; none while editing.
    pub sim: Option<Sim>,
    /// One per robot of the document (at least one).
    pub configs: Vec<RobotConfig>,
    /// The loaded experiment script, if any.
    pub script: Option<ScriptRun>,
    /// The script file box.
    pub script_path: String,
    /// The remote controllers (a page has no sockets: docs/gui.md, "In the browser").
    #[cfg(not(target_arch = "wasm32"))]
    pub remote: RemoteRobots,
    /// Run as fast as the machine goes (else at `speed_rate`).
    pub speed_max: bool,
    /// Iterations per second without `speed_max`.
    pub speed_rate: f64,
    /// The *stop at* box: the iteration the run finishes at.
    pub limit_text: String,
    /// The world's seed for the next run.
    pub world_seed: u64,
    /// Where script phases look for their environments.
    environments_dir: PathBuf,
}

impl RunControl {
    /// The run control of a new app, with the command line's script path.
    pub fn new(options: &Options) -> Self {
        Self {
            sim: None,
            configs: Vec::new(),
            script: None,
            script_path: options
                .script
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            #[cfg(not(target_arch = "wasm32"))]
            remote: RemoteRobots::default(),
            speed_max: true,
            speed_rate: 200.0,
            limit_text: String::new(),
            world_seed: 1,
            environments_dir: options.environments_dir.clone(),
        }
    }

    /// The robots: the run's, or the document's while editing.
    pub fn robot_count(&self, doc: &Doc) -> usize {
        match &self.sim {
            Some(s) => s.robots.len(),
            None => doc.starts.len(),
        }
    }

    /// The run's iteration (0 while editing).
    pub fn iteration(&self) -> u64 {
        self.sim.as_ref().map_or(0, Sim::iteration)
    }

    /// The run's state; none while editing.
    pub fn state(&self) -> Option<RunState> {
        self.sim.as_ref().map(|s| s.state)
    }

    /// Whether the run is running (not paused, finished or absent).
    pub fn is_running(&self) -> bool {
        self.state() == Some(RunState::Running)
    }

    /// One controller set-up per robot of the document; the selection stays among them.
    pub fn sync_configs(&mut self, doc: &Doc, selected_robot: &mut usize) {
        let n = self.robot_count(doc);
        while self.configs.len() < n {
            let seed = default_seed(self.configs.len());
            self.configs.push(RobotConfig::new(Variant::Full, seed));
        }
        self.configs.truncate(n.max(1));
        #[cfg(not(target_arch = "wasm32"))]
        if self.sim.is_none() {
            // Remote controllers of robots deleted from the document are let go.
            self.remote.waiting.truncate(n);
        }
        *selected_robot = (*selected_robot).min(self.configs.len().saturating_sub(1));
    }

    /// Builds the simulation: the script's first phase (shown in `doc`), or `doc` with the
    /// robots' set-ups. Waiting remote controllers take their robots.
    // In a page only the remote controllers use `sim` and `status` here.
    #[cfg_attr(target_arch = "wasm32", allow(unused_variables))]
    fn build_sim(
        &mut self,
        doc: &mut Doc,
        selected_robot: &mut usize,
        status: &mut Status,
    ) -> Result<(), String> {
        let sim = match &mut self.script {
            Some(script) => {
                let sim = script.build_phase(0)?;
                *doc = Doc::new(script.environment(0).clone(), None);
                sim
            }
            None => self.sim_of(doc, selected_robot)?,
        };
        let sim = self.sim.insert(sim);
        #[cfg(not(target_arch = "wasm32"))]
        self.remote.hand_waiting_to(sim, status);
        // What the panels said about the last run's controllers is not about this one.
        self.configs.iter_mut().for_each(|c| c.message = None);
        Ok(())
    }

    /// The robots whose parameter draft is edited but not applied (to the running controller,
    /// or to the next Start's).
    pub fn unapplied_drafts(&self) -> Vec<usize> {
        let live = |i| self.sim.as_ref()?.brain(i)?.conar();
        let local = |i: &usize| self.remote_connection(*i).is_none();
        (0..self.configs.len())
            .filter(local)
            .filter(|&i| self.configs[i].draft_pending(live(i)))
            .collect()
    }

    /// The simulation of `doc` with local CONAR controllers.
    fn sim_of(&mut self, doc: &Doc, selected_robot: &mut usize) -> Result<Sim, String> {
        let env = doc.build()?;
        self.sync_configs(doc, selected_robot);
        let poses: Vec<Pose> = env.start_poses().iter().map(StartPose::pose).collect();
        let rays = env.robot_params().rays;
        let brains = (0..poses.len().min(self.configs.len()))
            .map(|i| Ok(Brain::Conar(Box::new(self.local_controller(i, rays)?))))
            .collect::<Result<Vec<_>, String>>()?;
        let mut sim = Sim::new(&env, &poses, brains, self.world_seed)?;
        sim.limit = self.limit();
        Ok(sim)
    }

    /// The *stop at* box's iteration, if it holds one.
    fn limit(&self) -> Option<u64> {
        self.limit_text.trim().parse().ok()
    }

    /// The *stop at* box changed: the run finishes there.
    pub fn limit_changed(&mut self) {
        let limit = self.limit();
        if let Some(s) = &mut self.sim {
            s.limit = limit;
        }
    }

    /// Robot `i`'s local CONAR controller as its set-up says.
    fn local_controller(&self, i: usize, rays: usize) -> Result<Conar, String> {
        self.configs
            .get(i)
            .ok_or_else(|| format!("robot {i} has no controller set-up"))?
            .controller(i, rays)
    }

    /// A simulation to start or step: the one there is, or a new one. Whether there is one.
    fn ensure_sim(
        &mut self,
        doc: &mut Doc,
        selected_robot: &mut usize,
        status: &mut Status,
    ) -> bool {
        if self.sim.is_none() {
            if let Err(e) = self.build_sim(doc, selected_robot, status) {
                status.fail(e);
                return false;
            }
            status.error = None;
        }
        true
    }

    /// Starts the run, building it first if there is none.
    pub fn start(&mut self, doc: &mut Doc, selected_robot: &mut usize, status: &mut Status) {
        if self.ensure_sim(doc, selected_robot, status) {
            self.apply_speed();
            if let Some(s) = &mut self.sim {
                s.start();
            }
        }
    }

    /// Pauses the run.
    pub fn pause(&mut self) {
        if let Some(s) = &mut self.sim {
            s.pause();
        }
    }

    /// One iteration, pausing the run.
    pub fn step(&mut self, doc: &mut Doc, selected_robot: &mut usize, status: &mut Status) {
        if self.ensure_sim(doc, selected_robot, status)
            && let Some(s) = &mut self.sim
        {
            if s.state == RunState::Running || s.state == RunState::Ready {
                s.state = RunState::Paused;
            }
            s.step_once();
            self.after_iterations(doc, status);
        }
    }

    /// Finishes the run: it stays as it is until reset.
    pub fn finish(&mut self) {
        if let Some(s) = &mut self.sim {
            s.finish();
        }
    }

    /// Back to the editor: the world is rebuilt from the document on the next start.
    pub fn reset(&mut self, doc: &mut Doc, selected_robot: &mut usize) {
        self.drop_sim();
        if let Some(script) = &mut self.script {
            script.phase = 0;
            *doc = Doc::new(script.environment(0).clone(), None);
        }
        self.sync_configs(doc, selected_robot);
    }

    /// Another document was opened: no run, no script, and the robots' controller set-ups
    /// (variant, seed, switches, parameters, loaded states) start again from the defaults,
    /// since they belonged to the other environment's runs.
    pub fn forget(&mut self) {
        self.drop_sim();
        self.script = None;
        self.configs.clear();
    }

    fn apply_speed(&mut self) {
        if let Some(s) = &mut self.sim {
            s.speed = if self.speed_max {
                Speed::Max
            } else {
                Speed::PerSecond(self.speed_rate)
            };
        }
    }

    /// Runs the iterations due in a frame `dt` seconds after the last; how many ran.
    pub fn advance(&mut self, dt: f64) -> u64 {
        self.apply_speed();
        let Some(s) = &mut self.sim else {
            return 0;
        };
        let running = s.state == RunState::Running;
        #[cfg(not(target_arch = "wasm32"))]
        s.poll_remotes();
        if s.speed == Speed::Max && running {
            s.adapt_budget(Duration::from_secs_f64(dt));
        }
        s.advance(dt)
    }

    /// Asks for the next frame as soon as the run needs it.
    pub fn request_repaint(&self, ctx: &egui::Context) {
        match self.sim.as_ref().map(|s| s.speed) {
            Some(Speed::PerSecond(r)) if r < 30.0 => {
                ctx.request_repaint_after(Duration::from_secs_f64(0.5 / r.max(0.1)))
            }
            _ => ctx.request_repaint(),
        }
    }

    /// After iterations: a script's next phase when one ends (shown in `doc`), and what
    /// remote controllers went away.
    pub fn after_iterations(&mut self, doc: &mut Doc, status: &mut Status) {
        self.next_phase_when_due(doc, status);
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(sim) = &mut self.sim {
            self.remote.report_faults(sim, status);
        }
    }

    fn next_phase_when_due(&mut self, doc: &mut Doc, status: &mut Status) {
        let (Some(script), Some(sim)) = (&mut self.script, &mut self.sim) else {
            return;
        };
        let phase_done = sim.limit.is_some_and(|l| sim.iteration() >= l);
        if sim.state == RunState::Finished
            && phase_done
            && script.phase + 1 < script.script.phases.len()
        {
            match script.next_phase(sim) {
                Ok(()) => {
                    *doc = Doc::new(script.environment(script.phase).clone(), None);
                    sim.state = RunState::Running;
                }
                Err(e) => status.fail(e),
            }
        }
    }

    /// Loads a script; `doc` shows its first phase's environment.
    pub fn load_script(&mut self, path: &Path, doc: &mut Doc, status: &mut Status) {
        match ScriptRun::load(path, &self.environments_dir) {
            Ok(run) => {
                *doc = Doc::new(run.environment(0).clone(), None);
                status.done(format!(
                    "script {}: {} phases, watching replicate 0",
                    run.script.name,
                    run.script.phases.len()
                ));
                self.script = Some(run);
                self.drop_sim();
            }
            Err(e) => status.fail(e),
        }
    }

    /// Unloads the experiment script, and drops its run.
    pub fn close_script(&mut self) {
        self.script = None;
        self.drop_sim();
    }

    /// Drops the simulation; connected remote controllers wait for the next start.
    fn drop_sim(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(sim) = self.sim.take() {
            self.remote.keep_from(sim);
        }
        self.sim = None;
    }

    /// Robot `i`'s remote controller, running or waiting for the start: `Some(whether it is
    /// connected)`, or none. Never one in a page.
    pub fn remote_connection(&self, i: usize) -> Option<bool> {
        #[cfg(not(target_arch = "wasm32"))]
        return self.remote_of(i).map(RemoteLink::is_connected);
        #[cfg(target_arch = "wasm32")]
        {
            let _ = i;
            None
        }
    }
}

/// The run's remote robots: who drives each robot, the welcomes and the hand-overs (not in a
/// page, which has no sockets).
#[cfg(not(target_arch = "wasm32"))]
impl RunControl {
    /// The remote controller of robot `i`, if it has one (running or waiting for the start).
    pub fn remote_of(&self, i: usize) -> Option<&RemoteLink> {
        self.remote.of(self.sim.as_ref(), i)
    }

    /// Answers the connections that arrived: a welcome and a robot (then selected), or a
    /// refusal.
    pub fn answer_remote_hellos(
        &mut self,
        ctx: &egui::Context,
        doc: &Doc,
        selected_robot: &mut usize,
        status: &mut Status,
    ) {
        for incoming in self.remote.arrivals(ctx) {
            let handshake = match incoming {
                Incoming::Log(line) => {
                    self.remote.push_log(line);
                    continue;
                }
                Incoming::Hello(handshake) => handshake,
            };
            let decision = self
                .free_robot(doc)
                .and_then(|i| Ok((i, self.welcome_info(doc)?)));
            match decision {
                Ok((i, info)) => {
                    if let Some(link) = self.remote.welcome(handshake, i, &info, status) {
                        self.attach_remote(i, link);
                        *selected_robot = i;
                    }
                }
                Err(reason) => self.remote.refuse(handshake, reason),
            }
        }
    }

    /// The first robot without a connected remote controller.
    fn free_robot(&self, doc: &Doc) -> Result<usize, String> {
        let n = self.robot_count(doc);
        (0..n)
            .find(|&i| !self.remote_of(i).is_some_and(RemoteLink::is_connected))
            .ok_or_else(|| {
                if n == 0 {
                    "full: this world has no robot yet".to_string()
                } else {
                    format!("full: all {n} robots of this world already have remote controllers")
                }
            })
    }

    /// What a welcome says: the world's sensor layout, a seed per robot.
    fn welcome_info(&self, doc: &Doc) -> Result<RunInfo, String> {
        let seeds = (0..self.robot_count(doc))
            .map(|i| self.configs.get(i).map_or(default_seed(i), |c| c.seed))
            .collect();
        let limit = self.limit().unwrap_or(0);
        Ok(match &self.sim {
            Some(sim) => {
                let p = sim.world().robot_params();
                RunInfo {
                    angles_deg: sim.world().sensor_angles_deg().to_vec(),
                    range: p.range,
                    radius: p.radius,
                    seeds,
                    iterations: sim.limit.unwrap_or(limit),
                }
            }
            None => {
                let env = doc
                    .build()
                    .map_err(|e| format!("the environment is not valid yet: {e}"))?;
                let p = env.robot_params();
                RunInfo {
                    angles_deg: p.sensor_angles_deg(),
                    range: p.range,
                    radius: p.radius,
                    seeds,
                    iterations: limit,
                }
            }
        })
    }

    /// Robot `i` is driven by `link` from now on (its local controller is set aside; a previous
    /// remote controller is let go).
    pub fn attach_remote(&mut self, i: usize, link: Box<RemoteLink>) {
        self.remote.attach(self.sim.as_mut(), i, link);
    }

    /// Robot `i` goes back to its local CONAR controller (the one set aside when the remote
    /// one took over, or a new one); its remote controller is let go with a shutdown.
    pub fn drive_locally(&mut self, i: usize, status: &mut Status) {
        let Some(sim) = &self.sim else {
            if let Some(w) = self.remote.waiting.get_mut(i) {
                *w = None;
            }
            return;
        };
        let Some(driver) = sim.drivers().get(i) else {
            return;
        };
        let fresh = match driver.local {
            Some(_) => None,
            None => match self.local_controller(i, sim.world().robot_params().rays) {
                Ok(c) => Some(Box::new(c)),
                Err(e) => {
                    status.fail(e);
                    return;
                }
            },
        };
        let Some(sim) = &mut self.sim else { return };
        let driver = &mut sim.drivers_mut()[i];
        if let Some(c) = driver.local.take().or(fresh) {
            driver.brain = Brain::Conar(c);
            sim.restart_robot(i);
            status.say(format!("robot {i}: driven by its local CONAR controller"));
        }
    }

    /// Swaps the controllers of robots `a` and `b` (to give a remote controller another
    /// robot); `b` is selected.
    pub fn swap_drivers(&mut self, a: usize, b: usize, selected_robot: &mut usize) {
        match &mut self.sim {
            Some(sim) => sim.swap_drivers(a, b),
            None => self.remote.swap_waiting(a, b),
        }
        *selected_robot = b;
    }
}
