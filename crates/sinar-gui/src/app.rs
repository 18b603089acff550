//! The application: editor, simulation control, counters, plots and the controller panel.

use crate::a11y::{self, Named};
use crate::doc::{self, Doc, Selection};
use crate::layer::TrailLayer;
use crate::panels;
use crate::remote::{Incoming, Listener, RemoteLink};
use crate::script::ScriptRun;
use crate::sim::{Brain, RunState, Sim, Speed};
use crate::view::{self, ViewTransform};
use conar::{Conar, ConarParams, OutputSwitches, Variant};
use egui::{Color32, Key, Pos2, Sense, Stroke, StrokeKind};
use sinar_net::server::RunInfo;
use sinar_world::{Motion, ObjectClass, ObjectDef, Pose, ShapeDef, StartPose, Vec2};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// What a click or drag in the world view does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    /// Select, move (drag the body), resize (square handle) and rotate (round handle).
    Select,
    Rectangle,
    /// Click point by point; click the first point, double-click or press Enter to close.
    Polygon,
    Disc,
    /// Place a robot (a start pose); drag to set its heading.
    Robot,
}

/// A drag in progress.
#[derive(Clone, Debug)]
enum Drag {
    Move {
        sel: Selection,
        press: Vec2,
        origin_shape: Option<ShapeDef>,
        origin_pose: Option<Pose>,
    },
    Resize {
        index: usize,
        press: Vec2,
        origin: ShapeDef,
    },
    Rotate {
        sel: Selection,
        press: Vec2,
        origin_shape: Option<ShapeDef>,
        origin_pose: Option<Pose>,
    },
    Create {
        press: Vec2,
    },
}

/// A robot's controller set-up, used when the simulation is (re)built.
pub struct RobotConfig {
    pub params: ConarParams,
    pub seed: u64,
    pub switches: OutputSwitches,
    /// A loaded controller state, used instead of a fresh controller.
    pub loaded: Option<Conar>,
    /// The parameter editor's draft (a JSON tree of `ConarParams`).
    pub draft: serde_json::Value,
    pub message: Option<Result<String, String>>,
    pub state_path: String,
}

impl RobotConfig {
    pub fn new(variant: Variant, seed: u64) -> Self {
        let params = ConarParams::for_variant(variant);
        Self {
            draft: serde_json::to_value(&params).expect("parameters serialise"),
            params,
            seed,
            switches: OutputSwitches::default(),
            loaded: None,
            message: None,
            state_path: format!("controller-{seed}.json"),
        }
    }
}

/// Frame timing, to check that the view stays smooth.
#[derive(Default)]
pub struct FrameStats {
    last: Option<Instant>,
    /// Intervals between frames, seconds.
    pub intervals: VecDeque<f64>,
    /// Time spent in one frame's update (stepping + building the UI), seconds.
    pub work: VecDeque<f64>,
    /// All intervals while the simulation was running (for `--frame-stats`).
    pub running_intervals: Vec<f64>,
    pub running_work: Vec<f64>,
    pub iterations_running: u64,
}

impl FrameStats {
    pub fn fps(&self) -> f64 {
        let n = self.intervals.len();
        if n == 0 {
            return 0.0;
        }
        n as f64 / self.intervals.iter().sum::<f64>().max(1e-9)
    }

    /// A one-line summary of the frames while running: count, mean fps, percentiles.
    pub fn summary(&self) -> String {
        summarise(
            &self.running_intervals,
            &self.running_work,
            self.iterations_running,
        )
    }
}

pub fn summarise(intervals: &[f64], work: &[f64], iterations: u64) -> String {
    if intervals.is_empty() {
        return "no frames while running".into();
    }
    let pct = |v: &[f64], q: f64| {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        s[((s.len() - 1) as f64 * q).round() as usize] * 1000.0
    };
    let total: f64 = intervals.iter().sum();
    format!(
        "{} frames in {:.1} s while running: {:.1} redraws/s; frame interval median {:.1} ms, p95 {:.1} ms, max {:.1} ms; update work median {:.1} ms, p95 {:.1} ms; {} iterations ({:.0}/s)",
        intervals.len(),
        total,
        intervals.len() as f64 / total.max(1e-9),
        pct(intervals, 0.5),
        pct(intervals, 0.95),
        pct(intervals, 1.0),
        pct(work, 0.5),
        pct(work, 0.95),
        iterations,
        iterations as f64 / total.max(1e-9),
    )
}

/// Which tab of the right panel is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RightTab {
    Controller,
    Neural,
}

/// Options from the command line.
#[derive(Clone, Debug, Default)]
pub struct Options {
    pub environment: Option<PathBuf>,
    pub script: Option<PathBuf>,
    /// Start the simulation at once.
    pub run: bool,
    /// Close the window after this many seconds (for screenshots and measurements).
    pub exit_after: Option<f64>,
    /// Print frame statistics on exit.
    pub frame_stats: bool,
    /// Directory of the repository's environments (to resolve script phases).
    pub environments_dir: PathBuf,
    /// At `exit_after`, save a screenshot of the window here (PNG), then close.
    pub screenshot: Option<PathBuf>,
    /// Listen for remote controllers on this address from the start (`127.0.0.1:7878`).
    pub listen: Option<String>,
    /// The window's inner size in points (default 1400 × 900).
    pub window_size: Option<[f32; 2]>,
    /// Measure redraws per second at full speed for this many seconds (after a 2 s warm-up),
    /// print the figures and close (`sinar gui --measure-fps`).
    pub measure_fps: Option<f64>,
}

/// The warm-up before `--measure-fps` starts counting (first frames compile shaders, upload
/// the font atlas...).
pub const MEASURE_WARMUP: f64 = 2.0;

/// Frames of a `--measure-fps` run.
#[derive(Default)]
pub struct Measurement {
    pub intervals: Vec<f64>,
    pub work: Vec<f64>,
    pub stepping: Vec<f64>,
    pub iterations: u64,
    pub done: bool,
}

impl Measurement {
    /// The report `--measure-fps` prints.
    pub fn report(&self, window: egui::Vec2, environment: &str) -> String {
        if self.intervals.is_empty() {
            return "measure-fps: no frames while running".into();
        }
        let median = |v: &[f64]| percentile(v, 0.5) * 1e3;
        let p95 = |v: &[f64]| percentile(v, 0.95) * 1e3;
        let total: f64 = self.intervals.iter().sum();
        let ui: Vec<f64> = self
            .work
            .iter()
            .zip(&self.stepping)
            .map(|(w, s)| (w - s).max(0.0))
            .collect();
        let display: Vec<f64> = self
            .intervals
            .iter()
            .zip(&self.work)
            .map(|(i, w)| (i - w).max(0.0))
            .collect();
        format!(
            "measure-fps: {environment}, {:.0}x{:.0} window, full speed, {:.1} s after a {MEASURE_WARMUP:.0} s warm-up\n\
             redraws: {:.1}/s ({} frames; interval median {:.1} ms, p95 {:.1} ms, max {:.1} ms)\n\
             app work per frame: median {:.1} ms, p95 {:.1} ms = stepping the world median {:.1} ms + building the UI median {:.1} ms (p95 {:.1} ms)\n\
             outside the app (tessellation, rasterisation, present): median {:.1} ms, p95 {:.1} ms\n\
             world: {} iterations, {:.0}/s\n\
             load average: {}",
            window.x,
            window.y,
            total,
            self.intervals.len() as f64 / total.max(1e-9),
            self.intervals.len(),
            median(&self.intervals),
            p95(&self.intervals),
            percentile(&self.intervals, 1.0) * 1e3,
            median(&self.work),
            p95(&self.work),
            median(&self.stepping),
            median(&ui),
            p95(&ui),
            median(&display),
            p95(&display),
            self.iterations,
            self.iterations as f64 / total.max(1e-9),
            load_average(),
        )
    }
}

fn percentile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[((s.len() - 1) as f64 * q).round() as usize]
}

/// `/proc/loadavg`'s first three fields, or "unknown".
pub fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|t| t.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".into())
}

/// Remote robots: the listener, its log, and the controllers waiting for the next start.
pub struct RemoteState {
    pub listener: Option<Listener>,
    /// The address the *Listen* button binds.
    pub address: String,
    /// Log lines of the networked mode, newest last.
    pub log: VecDeque<String>,
    /// Remote controllers of the document's robots while no simulation exists (by robot).
    pub waiting: Vec<Option<Box<RemoteLink>>>,
}

impl RemoteState {
    fn push_log(&mut self, line: String) {
        if self.log.len() >= 50 {
            self.log.pop_front();
        }
        self.log.push_back(line);
    }
}

/// The whole app.
pub struct SinarApp {
    pub doc: Doc,
    pub tool: Tool,
    pub insert_class: ObjectClass,
    pub snap: bool,
    pub grid: f64,
    pub selection: Option<Selection>,
    drag: Option<Drag>,
    pub polygon_points: Vec<Vec2>,
    /// The world view's transform in the last frame (tests use it to aim the mouse).
    pub view: ViewTransform,
    pub sim: Option<Sim>,
    pub configs: Vec<RobotConfig>,
    pub selected_robot: usize,
    pub status: String,
    pub error: Option<String>,
    pub file_path: String,
    pub script_path: String,
    pub script: Option<ScriptRun>,
    pub stats: FrameStats,
    pub right_tab: RightTab,
    pub show_rays: bool,
    pub speed_rate: f64,
    pub speed_max: bool,
    pub limit_text: String,
    inspector_gesture: bool,
    pub options: Options,
    started_at: Instant,
    pub world_seed: u64,
    screenshot_requested: bool,
    pub remote: RemoteState,
    /// The trajectories and contact marks, cached as a raster layer.
    pub layer: TrailLayer,
    /// `--measure-fps` in progress.
    pub measurement: Option<Measurement>,
    /// Show the redraw rate in the status bar (snapshot tests turn it off: it varies).
    pub show_frame_rate: bool,
}

impl SinarApp {
    pub fn new(options: Options) -> Self {
        let mut error = None;
        let doc = match &options.environment {
            Some(p) => Doc::open(p).unwrap_or_else(|e| {
                error = Some(e);
                Doc::empty()
            }),
            None => Doc::empty(),
        };
        let file_path = doc
            .path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "untitled.toml".into());
        let mut app = Self {
            doc,
            tool: Tool::Select,
            insert_class: ObjectClass::Repulsive,
            snap: true,
            grid: 5.0,
            selection: None,
            drag: None,
            polygon_points: Vec::new(),
            view: ViewTransform::default(),
            sim: None,
            configs: Vec::new(),
            selected_robot: 0,
            status: String::new(),
            error,
            file_path,
            script_path: options
                .script
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            script: None,
            stats: FrameStats::default(),
            right_tab: RightTab::Controller,
            show_rays: false,
            speed_rate: 200.0,
            speed_max: true,
            limit_text: String::new(),
            inspector_gesture: false,
            started_at: Instant::now(),
            options,
            world_seed: 1,
            screenshot_requested: false,
            remote: RemoteState {
                listener: None,
                address: "127.0.0.1:7878".into(),
                log: VecDeque::new(),
                waiting: Vec::new(),
            },
            layer: TrailLayer::default(),
            measurement: None,
            show_frame_rate: true,
        };
        if app.options.measure_fps.is_some() {
            app.measurement = Some(Measurement::default());
            app.options.run = true;
            app.speed_max = true;
        }
        app.sync_configs();
        if let Some(addr) = app.options.listen.clone() {
            app.remote.address = addr.clone();
            if let Err(e) = app.listen(&addr) {
                app.error = Some(e);
            }
        }
        if let Some(p) = app.options.script.clone() {
            app.load_script(&p);
        }
        if app.options.run {
            app.start();
        }
        app
    }

    /// One config per robot (start pose).
    fn sync_configs(&mut self) {
        let n = self.robot_count();
        while self.configs.len() < n {
            let seed = 1000 + self.configs.len() as u64;
            self.configs.push(RobotConfig::new(Variant::Full, seed));
        }
        self.configs.truncate(n.max(1));
        if self.sim.is_none() {
            // Remote controllers of robots deleted from the document are let go.
            self.remote.waiting.truncate(n);
        }
        self.selected_robot = self
            .selected_robot
            .min(self.configs.len().saturating_sub(1));
    }

    pub fn robot_count(&self) -> usize {
        match &self.sim {
            Some(s) => s.robots.len(),
            None => self.doc.starts.len(),
        }
    }

    pub fn iteration(&self) -> u64 {
        self.sim.as_ref().map_or(0, Sim::iteration)
    }

    // ----- simulation control -----

    /// Builds the simulation from the document and the configs.
    pub fn build_sim(&mut self) -> Result<(), String> {
        if let Some(script) = &mut self.script {
            let sim = script.build_phase(0)?;
            self.doc = Doc::new(script.environment(0).clone(), None);
            self.sim = Some(sim);
            self.attach_waiting();
            return Ok(());
        }
        let env = self.doc.build()?;
        self.sync_configs();
        let poses: Vec<Pose> = env.start_poses().iter().map(StartPose::pose).collect();
        let mut brains = Vec::new();
        for i in 0..poses.len().min(self.configs.len()) {
            let c = self.local_controller(i, env.robot_params().rays)?;
            brains.push(Brain::Conar(Box::new(c)));
        }
        let mut sim = Sim::new(&env, &poses, brains, self.world_seed)?;
        sim.limit = self.limit_text.trim().parse().ok();
        self.sim = Some(sim);
        self.attach_waiting();
        Ok(())
    }

    /// Robot `i`'s local CONAR controller as its config says (a loaded state or a new network).
    fn local_controller(&self, i: usize, rays: usize) -> Result<Conar, String> {
        let cfg = self
            .configs
            .get(i)
            .ok_or_else(|| format!("robot {i} has no controller set-up"))?;
        let mut c = match &cfg.loaded {
            Some(c) => c.clone(),
            None => {
                Conar::new(cfg.params.clone(), cfg.seed).map_err(|e| format!("robot {i}: {e}"))?
            }
        };
        if c.params().sensors != rays {
            return Err(format!(
                "robot {i}: the controller reads {} sensors but the robots have {rays} rays",
                c.params().sensors
            ));
        }
        c.set_switches(cfg.switches);
        Ok(c)
    }

    // ----- remote robots -----

    /// Starts listening for remote controllers (in the background).
    pub fn listen(&mut self, addr: &str) -> Result<std::net::SocketAddr, String> {
        self.remote.listener = None;
        let listener = Listener::bind(addr)?;
        let bound = listener.local_addr();
        self.remote.listener = Some(listener);
        let line = format!(
            "listening for remote controllers on {bound} (sinar connect {bound}); each drives the first robot without one"
        );
        self.remote.push_log(line.clone());
        self.status = line;
        Ok(bound)
    }

    /// Stops accepting connections (connected controllers stay).
    pub fn stop_listening(&mut self) {
        if self.remote.listener.take().is_some() {
            self.remote.push_log("stopped listening".into());
        }
    }

    /// Where the listener listens.
    pub fn remote_addr(&self) -> Option<std::net::SocketAddr> {
        self.remote.listener.as_ref().map(Listener::local_addr)
    }

    /// The remote controller of robot `i`, if it has one (running or waiting for the start).
    pub fn remote_of(&self, i: usize) -> Option<&RemoteLink> {
        match &self.sim {
            Some(sim) => sim.brain(i).and_then(Brain::remote),
            None => self.remote.waiting.get(i).and_then(|w| w.as_deref()),
        }
    }

    /// The first robot without a connected remote controller.
    fn free_robot(&self) -> Result<usize, String> {
        let n = self.robot_count();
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
    fn remote_run_info(&self) -> Result<RunInfo, String> {
        let n = self.robot_count();
        let seeds = (0..n)
            .map(|i| self.configs.get(i).map_or(1000 + i as u64, |c| c.seed))
            .collect();
        let limit = self.limit_text.trim().parse().unwrap_or(0);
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
                let env = self
                    .doc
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

    /// Answers the connections that arrived: a welcome and a robot, or a refusal.
    fn poll_remote(&mut self, ctx: &egui::Context) {
        let Some(listener) = &self.remote.listener else {
            return;
        };
        listener.set_waker(ctx);
        for incoming in listener.poll() {
            match incoming {
                Incoming::Log(line) => self.remote.push_log(line),
                Incoming::Hello(handshake) => {
                    let decision = self
                        .free_robot()
                        .and_then(|i| Ok((i, self.remote_run_info()?)));
                    let Some(listener) = &self.remote.listener else {
                        return;
                    };
                    let (i, info) = match decision {
                        Ok(d) => d,
                        Err(reason) => {
                            listener.refuse(handshake, reason);
                            continue;
                        }
                    };
                    let (client, peer) = (handshake.client(), handshake.peer());
                    match handshake.welcome(i, &info, listener.config()) {
                        Ok(c) => {
                            let link = listener.link(c, info.sensors());
                            self.attach_remote(i, Box::new(link));
                            self.selected_robot = i;
                            let line = format!(
                                "robot {i}: remote controller `{client}` connected from {peer}"
                            );
                            self.remote.push_log(line.clone());
                            self.status = line;
                        }
                        Err(e) => self
                            .remote
                            .push_log(format!("{peer} went away during the handshake: {e}")),
                    }
                }
            }
        }
    }

    /// Robot `i` is driven by `link` from now on (its local controller is set aside; a previous
    /// remote controller is let go).
    pub fn attach_remote(&mut self, i: usize, link: Box<RemoteLink>) {
        match &mut self.sim {
            Some(sim) => {
                let Some(driver) = sim.drivers_mut().get_mut(i) else {
                    return;
                };
                let old = std::mem::replace(&mut driver.brain, Brain::Remote(link));
                if let Brain::Conar(c) = old
                    && driver.local.is_none()
                {
                    driver.local = Some(c);
                }
                sim.restart_robot(i);
            }
            None => {
                if self.remote.waiting.len() <= i {
                    self.remote.waiting.resize_with(i + 1, || None);
                }
                self.remote.waiting[i] = Some(link);
            }
        }
    }

    /// Robot `i` goes back to its local CONAR controller; its remote controller is let go.
    pub fn drive_locally(&mut self, i: usize) {
        let Some(sim) = &self.sim else {
            if let Some(w) = self.remote.waiting.get_mut(i) {
                *w = None;
            }
            return;
        };
        let Some(driver) = sim.drivers().get(i) else {
            return;
        };
        // The controller set aside when the remote one took over, or a new one.
        let fresh = match driver.local {
            Some(_) => None,
            None => match self.local_controller(i, sim.world().robot_params().rays) {
                Ok(c) => Some(Box::new(c)),
                Err(e) => {
                    self.error = Some(e);
                    return;
                }
            },
        };
        let Some(sim) = &mut self.sim else { return };
        let driver = &mut sim.drivers_mut()[i];
        if let Some(c) = driver.local.take().or(fresh) {
            // The remote controller is dropped here: it gets a shutdown.
            driver.brain = Brain::Conar(c);
            sim.restart_robot(i);
            self.status = format!("robot {i}: driven by its local CONAR controller");
        }
    }

    /// Swaps the controllers of robots `a` and `b` (to give a remote controller another robot).
    pub fn swap_drivers(&mut self, a: usize, b: usize) {
        match &mut self.sim {
            Some(sim) => sim.swap_drivers(a, b),
            None => {
                let n = a.max(b) + 1;
                if self.remote.waiting.len() < n {
                    self.remote.waiting.resize_with(n, || None);
                }
                self.remote.waiting.swap(a, b);
            }
        }
        self.selected_robot = b;
    }

    /// Remote controllers waiting in the editor take their robots in a new simulation.
    fn attach_waiting(&mut self) {
        let Some(sim) = &self.sim else { return };
        let (n, rays) = (sim.robots.len(), sim.world().robot_params().rays);
        for i in 0..n.min(self.remote.waiting.len()) {
            let Some(link) = self.remote.waiting[i].take() else {
                continue;
            };
            if link.sensors != rays {
                let line = format!(
                    "robot {i}: remote controller `{}` was welcomed with {} sensors but the robots now have {rays} rays; let go",
                    link.client(),
                    link.sensors
                );
                self.remote.push_log(line.clone());
                self.status = line;
                continue;
            }
            self.attach_remote(i, link);
        }
    }

    /// Drops the simulation; connected remote controllers wait for the next start.
    fn drop_sim(&mut self) {
        let Some(mut sim) = self.sim.take() else {
            return;
        };
        for (i, driver) in sim.take_drivers().0.into_iter().enumerate() {
            if let Brain::Remote(mut link) = driver.brain
                && link.is_connected()
            {
                link.detach();
                if self.remote.waiting.len() <= i {
                    self.remote.waiting.resize_with(i + 1, || None);
                }
                self.remote.waiting[i] = Some(link);
            }
        }
    }

    /// Says once, per robot, that its remote controller went away.
    fn report_faults(&mut self) {
        let Some(sim) = &mut self.sim else { return };
        let mut lines = Vec::new();
        for (i, driver) in sim.drivers_mut().iter_mut().enumerate() {
            if let Some(link) = driver.brain.remote_mut()
                && let Some(f) = link.take_new_fault()
            {
                lines.push(format!(
                    "robot {i}: remote controller `{}` {} at iteration {} ({}); the robot stops. Give it a controller (Drive locally, a new connection) or Reset.",
                    link.client(),
                    f.kind,
                    f.iteration,
                    f.message
                ));
            }
        }
        for line in lines {
            self.remote.push_log(line.clone());
            self.status = line;
        }
    }

    fn ensure_sim(&mut self) -> bool {
        if self.sim.is_none() {
            self.drag = None;
            self.polygon_points.clear();
            if let Err(e) = self.build_sim() {
                self.error = Some(e);
                return false;
            }
            self.error = None;
        }
        true
    }

    pub fn start(&mut self) {
        if self.ensure_sim() {
            self.apply_speed();
            if let Some(s) = &mut self.sim {
                s.start();
            }
        }
    }

    pub fn pause(&mut self) {
        if let Some(s) = &mut self.sim {
            s.pause();
        }
    }

    pub fn step(&mut self) {
        if self.ensure_sim()
            && let Some(s) = &mut self.sim
        {
            if s.state == RunState::Running || s.state == RunState::Ready {
                s.state = RunState::Paused;
            }
            s.step_once();
            self.after_steps();
            self.report_faults();
        }
    }

    pub fn finish(&mut self) {
        if let Some(s) = &mut self.sim {
            s.finish();
        }
    }

    /// Back to the editor: the world is rebuilt from the document on the next start.
    pub fn reset(&mut self) {
        self.drop_sim();
        if let Some(script) = &mut self.script {
            script.phase = 0;
            self.doc = Doc::new(script.environment(0).clone(), None);
        }
        self.sync_configs();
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

    /// Script phases: when one ends, go on with the next.
    fn after_steps(&mut self) {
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
                    self.doc = Doc::new(script.environment(script.phase).clone(), None);
                    sim.state = RunState::Running;
                }
                Err(e) => self.error = Some(e),
            }
        }
    }

    pub fn load_script(&mut self, path: &std::path::Path) {
        match ScriptRun::load(path, &self.options.environments_dir) {
            Ok(run) => {
                self.doc = Doc::new(run.environment(0).clone(), None);
                self.status = format!(
                    "script {}: {} phases, watching replicate 0",
                    run.script.name,
                    run.script.phases.len()
                );
                self.script = Some(run);
                self.drop_sim();
                self.error = None;
            }
            Err(e) => self.error = Some(e),
        }
    }

    // ----- the frame -----

    /// Builds the whole UI into `ui` (the eframe app and the tests call this).
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let work_start = Instant::now();
        let now = Instant::now();
        let dt = self
            .stats
            .last
            .map_or(1.0 / 60.0, |l| (now - l).as_secs_f64());
        self.stats.last = Some(now);
        let running = self
            .sim
            .as_ref()
            .is_some_and(|s| s.state == RunState::Running);
        if self.stats.intervals.len() >= 120 {
            self.stats.intervals.pop_front();
        }
        self.stats.intervals.push_back(dt);

        self.poll_remote(ui.ctx());
        // Step the world ahead of the display.
        self.apply_speed();
        let mut ran = 0;
        if let Some(s) = &mut self.sim {
            s.poll_remotes();
            if s.speed == Speed::Max && running {
                s.adapt_budget(Duration::from_secs_f64(dt));
            }
            ran = s.advance(dt);
        }
        if ran > 0 {
            self.after_steps();
            self.report_faults();
        }

        self.keyboard(ui.ctx());
        // Panels are not filled: the window is cleared to the panel colour (see
        // `eframe::App::clear_color` below), and a software rasteriser pays for every pixel
        // painted, so a fill per panel would paint the whole window once more each frame.
        let bare = egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT);
        egui::Panel::top("toolbar")
            .frame(bare)
            .show(ui, |ui| self.toolbar(ui));
        egui::Panel::top("simbar")
            .frame(bare)
            .show(ui, |ui| self.simbar(ui));
        egui::Panel::left("inspector")
            .frame(bare)
            .default_size(250.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.inspector(ui));
            });
        egui::Panel::right("controller")
            .frame(bare)
            .default_size(330.0)
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.selectable_value(&mut self.right_tab, RightTab::Controller, "Controller");
                    ui.selectable_value(&mut self.right_tab, RightTab::Neural, "Neural views");
                });
                ui.separator();
                egui::ScrollArea::vertical().show(ui, |ui| match self.right_tab {
                    RightTab::Controller => panels::controller_panel(self, ui),
                    RightTab::Neural => panels::neural_views(self, ui),
                });
            });
        egui::Panel::bottom("plots")
            .frame(bare)
            .exact_size(panels::PLOT_HEIGHT + 20.0)
            .resizable(false)
            .show(ui, |ui| panels::plots(self, ui));
        egui::CentralPanel::default()
            .frame(egui::Frame::central_panel(ui.style()).fill(Color32::TRANSPARENT))
            .show(ui, |ui| self.world_view(ui));

        let running_now = self
            .sim
            .as_ref()
            .is_some_and(|s| s.state == RunState::Running);
        if running_now {
            match self.sim.as_ref().map(|s| s.speed) {
                Some(Speed::PerSecond(r)) if r < 30.0 => ui
                    .ctx()
                    .request_repaint_after(Duration::from_secs_f64(0.5 / r.max(0.1))),
                _ => ui.ctx().request_repaint(),
            }
        }
        let work = work_start.elapsed().as_secs_f64();
        if self.stats.work.len() >= 120 {
            self.stats.work.pop_front();
        }
        self.stats.work.push_back(work);
        if running && running_now {
            self.stats.running_intervals.push(dt);
            self.stats.running_work.push(work);
            self.stats.iterations_running += ran;
        }
        self.measure_frame(ui.ctx(), running && running_now, dt, work, ran);
        if let Some(t) = self.options.exit_after
            && self.started_at.elapsed().as_secs_f64() > t
        {
            match self.options.screenshot.clone() {
                Some(path) if !self.screenshot_requested => {
                    self.screenshot_requested = true;
                    let ctx = ui.ctx().clone();
                    ui.ctx().request_screenshot(move |image| {
                        if let Err(e) = save_png(&image, &path) {
                            eprintln!("error: {e}");
                        } else {
                            eprintln!("screenshot saved to {}", path.display());
                        }
                        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                        ctx.request_repaint();
                    });
                }
                Some(_) => {}
                None => ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close),
            }
        }
        if self.options.exit_after.is_some() {
            ui.ctx().request_repaint();
        }
    }

    /// `--measure-fps`: counts frames after the warm-up, then prints the report and closes.
    fn measure_frame(&mut self, ctx: &egui::Context, running: bool, dt: f64, work: f64, ran: u64) {
        let (Some(m), Some(seconds)) = (&mut self.measurement, self.options.measure_fps) else {
            return;
        };
        ctx.request_repaint();
        if m.done {
            return;
        }
        let t = self.started_at.elapsed().as_secs_f64();
        if running && t > MEASURE_WARMUP {
            m.intervals.push(dt);
            m.work.push(work);
            m.stepping.push(
                self.sim
                    .as_ref()
                    .map_or(0.0, |s| s.last_advance.as_secs_f64()),
            );
            m.iterations += ran;
        }
        if t > MEASURE_WARMUP + seconds {
            m.done = true;
            let window = ctx.content_rect().size();
            println!("{}", m.report(window, self.doc.name()));
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    fn keyboard(&mut self, ctx: &egui::Context) {
        if ctx.memory(|m| m.focused().is_some()) {
            return;
        }
        let (undo, redo, delete, enter, escape) = ctx.input(|i| {
            let cmd = i.modifiers.command;
            (
                cmd && !i.modifiers.shift && i.key_pressed(Key::Z),
                cmd && (i.key_pressed(Key::Y) || (i.modifiers.shift && i.key_pressed(Key::Z))),
                i.key_pressed(Key::Delete) || i.key_pressed(Key::Backspace),
                i.key_pressed(Key::Enter),
                i.key_pressed(Key::Escape),
            )
        });
        if self.sim.is_some() {
            return;
        }
        if undo {
            self.doc.undo();
            self.selection = None;
        }
        if redo {
            self.doc.redo();
            self.selection = None;
        }
        if delete && let Some(sel) = self.selection.take() {
            self.doc.delete(sel);
            self.sync_configs();
        }
        if enter {
            self.close_polygon();
        }
        if escape {
            self.polygon_points.clear();
            self.drag = None;
        }
    }

    fn toolbar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label("File:");
            ui.add(egui::TextEdit::singleline(&mut self.file_path).desired_width(200.0))
                .named("Environment file");
            if ui.button("Open").clicked() {
                let p = PathBuf::from(self.file_path.trim());
                match Doc::open(&p) {
                    Ok(d) => {
                        self.doc = d;
                        self.drop_sim();
                        self.script = None;
                        self.selection = None;
                        self.sync_configs();
                        self.status = format!("opened {}", p.display());
                        self.error = None;
                    }
                    Err(e) => self.error = Some(e),
                }
            }
            if ui.button("Save").clicked() {
                let p = PathBuf::from(self.file_path.trim());
                match self.doc.save(&p) {
                    Ok(()) => {
                        self.status = format!("saved {}", p.display());
                        self.error = None;
                    }
                    Err(e) => self.error = Some(e),
                }
            }
            ui.separator();
            let editing = self.sim.is_none();
            if ui
                .add_enabled(editing && self.doc.can_undo(), egui::Button::new("Undo"))
                .clicked()
            {
                self.doc.undo();
                self.selection = None;
                self.sync_configs();
            }
            if ui
                .add_enabled(editing && self.doc.can_redo(), egui::Button::new("Redo"))
                .clicked()
            {
                self.doc.redo();
                self.selection = None;
                self.sync_configs();
            }
            ui.separator();
            ui.add_enabled_ui(editing, |ui| {
                for (tool, label) in [
                    (Tool::Select, "Select"),
                    (Tool::Rectangle, "Rectangle"),
                    (Tool::Polygon, "Polygon"),
                    (Tool::Disc, "Disc"),
                    (Tool::Robot, "Robot"),
                ] {
                    if ui.selectable_label(self.tool == tool, label).clicked() {
                        self.tool = tool;
                        self.polygon_points.clear();
                    }
                }
                ui.label("as");
                ui.selectable_value(&mut self.insert_class, ObjectClass::Repulsive, "Obstacle");
                ui.selectable_value(&mut self.insert_class, ObjectClass::Attractive, "Target");
            });
            ui.separator();
            ui.checkbox(&mut self.snap, "Snap");
            ui.add(
                egui::DragValue::new(&mut self.grid)
                    .range(0.5..=50.0)
                    .speed(0.5)
                    .suffix(" grid"),
            )
            .named("Grid size");
            ui.checkbox(&mut self.show_rays, "Rays");
        });
    }

    fn simbar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let state = self.sim.as_ref().map(|s| s.state);
            let can_start = !matches!(state, Some(RunState::Running) | Some(RunState::Finished));
            if ui
                .add_enabled(can_start, egui::Button::new("Start"))
                .clicked()
            {
                self.start();
            }
            if ui
                .add_enabled(state == Some(RunState::Running), egui::Button::new("Pause"))
                .clicked()
            {
                self.pause();
            }
            if ui
                .add_enabled(state != Some(RunState::Finished), egui::Button::new("Step"))
                .clicked()
            {
                self.step();
            }
            if ui
                .add_enabled(
                    state.is_some() && state != Some(RunState::Finished),
                    egui::Button::new("Finish"),
                )
                .clicked()
            {
                self.finish();
            }
            if ui
                .add_enabled(state.is_some(), egui::Button::new("Reset"))
                .clicked()
            {
                self.reset();
            }
            ui.separator();
            ui.checkbox(&mut self.speed_max, "Max speed");
            ui.add_enabled(
                !self.speed_max,
                egui::Slider::new(&mut self.speed_rate, 0.5..=20000.0)
                    .logarithmic(true)
                    .text("it/s"),
            )
            .named("Iterations per second");
            ui.label("stop at");
            let r = ui
                .add(egui::TextEdit::singleline(&mut self.limit_text).desired_width(60.0))
                .named("Stop at iteration");
            if r.changed()
                && let Some(s) = &mut self.sim
            {
                s.limit = self.limit_text.trim().parse().ok();
            }
            ui.separator();
            let (col, cap, mono) = self.sim.as_ref().map_or((0, 0, 0), |s| {
                s.robots.iter().fold((0, 0, 0), |a, r| {
                    (
                        a.0 + r.collisions + r.rear_contacts,
                        a.1 + r.captures,
                        a.2 + r.monotonies,
                    )
                })
            });
            ui.label(format!("Iterations: {}", self.iteration()));
            ui.label(format!("Collisions: {col}"));
            ui.label(format!("Captures: {cap}"));
            ui.label(format!("Monotonies: {mono}"));
            let state_text = match state {
                None => "editing",
                Some(RunState::Ready) => "ready",
                Some(RunState::Running) => "running",
                Some(RunState::Paused) => "paused",
                Some(RunState::Finished) => "finished",
            };
            if self.show_frame_rate {
                ui.label(format!(
                    "[{state_text}] {:.0} fps, {:.1} ms/frame",
                    self.stats.fps(),
                    self.stats.work.back().copied().unwrap_or(0.0) * 1000.0
                ));
            } else {
                ui.label(format!("[{state_text}]"));
            }
            if let Some(script) = &self.script {
                ui.label(format!(
                    "script {} phase {}/{} `{}`",
                    script.script.name,
                    script.phase + 1,
                    script.script.phases.len(),
                    script.script.phases[script.phase].name
                ));
            }
        });
        if let Some(e) = &self.error {
            ui.colored_label(Color32::from_rgb(200, 0, 0), e);
        } else if !self.status.is_empty() {
            ui.label(&self.status);
        }
    }

    // ----- inspector -----

    fn inspector(&mut self, ui: &mut egui::Ui) {
        ui.heading("Environment");
        ui.label(format!(
            "{}{}",
            self.doc.name(),
            if self.doc.dirty { " (modified)" } else { "" }
        ));
        let editing = self.sim.is_none();
        if !editing {
            ui.label("Running: drag objects and robots in the world; edits to the file take effect on Reset.");
        }
        let gesture_over =
            ui.ctx().input(|i| !i.pointer.any_down()) && ui.ctx().memory(|m| m.focused().is_none());
        if gesture_over {
            self.inspector_gesture = false;
        }
        let mut size = self.doc.size;
        ui.horizontal(|ui| {
            ui.label("Room");
            ui.add(egui::DragValue::new(&mut size[0]).range(10.0..=5000.0))
                .named("Room width");
            ui.label("×");
            ui.add(egui::DragValue::new(&mut size[1]).range(10.0..=5000.0))
                .named("Room height");
        });
        if size != self.doc.size && editing {
            self.begin_inspector_edit();
            self.doc.size = size;
        }
        ui.label(format!(
            "{} objects, {} robots",
            self.doc.objects.len(),
            self.doc.starts.len()
        ));
        ui.separator();
        match self.selection {
            Some(Selection::Object(i)) if i < self.doc.objects.len() => {
                let mut obj = self.doc.objects[i].clone();
                ui.heading(format!("Object {i}"));
                ui.add_enabled_ui(editing, |ui| object_editor(ui, &mut obj));
                if obj != self.doc.objects[i] && editing {
                    self.begin_inspector_edit();
                    self.doc.objects[i] = obj;
                }
                if editing && ui.button("Delete object").clicked() {
                    self.doc.delete(Selection::Object(i));
                    self.selection = None;
                }
            }
            Some(Selection::Start(i)) if i < self.doc.starts.len() => {
                let mut s = self.doc.starts[i].clone();
                ui.heading(format!("Robot {i}"));
                ui.add_enabled_ui(editing, |ui| {
                    ui.horizontal(|ui| {
                        ui.label("Name");
                        ui.text_edit_singleline(&mut s.name).named("Robot name");
                    });
                    ui.horizontal(|ui| {
                        ui.label("x");
                        ui.add(egui::DragValue::new(&mut s.x).speed(0.5))
                            .named("Robot x");
                        ui.label("y");
                        ui.add(egui::DragValue::new(&mut s.y).speed(0.5))
                            .named("Robot y");
                    });
                    ui.horizontal(|ui| {
                        ui.label("Heading");
                        ui.add(
                            egui::DragValue::new(&mut s.heading_deg)
                                .speed(1.0)
                                .suffix("°"),
                        )
                        .named("Robot heading");
                    });
                });
                if s != self.doc.starts[i] && editing {
                    self.begin_inspector_edit();
                    self.doc.starts[i] = s;
                }
                if editing && ui.button("Delete robot").clicked() {
                    self.doc.delete(Selection::Start(i));
                    self.selection = None;
                    self.sync_configs();
                }
            }
            _ => {
                ui.label("Nothing selected. Select tool: click an object or robot; drag its body to move it, the square handle to resize, the round handle to rotate. Delete removes it; Ctrl+Z / Ctrl+Y undo and redo.");
            }
        }
        if editing && let Err(e) = self.doc.build() {
            ui.separator();
            ui.colored_label(Color32::from_rgb(200, 0, 0), format!("Not valid yet: {e}"));
        }
        ui.separator();
        ui.heading("Experiment script");
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.script_path).desired_width(150.0))
                .named("Script file");
            if ui.button("Load script").clicked() {
                let p = PathBuf::from(self.script_path.trim());
                self.load_script(&p);
            }
        });
        if self.script.is_some() {
            ui.label("Start runs replicate 0 phase by phase in the live view.");
            if ui.button("Close script").clicked() {
                self.script = None;
                self.drop_sim();
            }
        }
        ui.separator();
        panels::remote_section(self, ui);
    }

    fn begin_inspector_edit(&mut self) {
        if !self.inspector_gesture {
            self.doc.checkpoint();
            self.inspector_gesture = true;
        } else {
            self.doc.dirty = true;
        }
    }

    // ----- world view -----

    fn world_view(&mut self, ui: &mut egui::Ui) {
        let size = ui.available_size();
        let (response, painter) = ui.allocate_painter(size, Sense::click_and_drag());
        a11y::describe(&response, egui::Role::Canvas, "World view");
        let room = self
            .sim
            .as_ref()
            .map_or(self.doc.size, |s| s.world().size());
        let t = ViewTransform::fit(response.rect, room, 6.0);
        self.view = t;
        let room_rect = egui::Rect::from_two_pos(
            t.to_screen(Vec2::new(0.0, 0.0)),
            t.to_screen(Vec2::new(room[0], room[1])),
        );
        // Each pixel is painted as few times as possible: grey only around the walls, the walls
        // as a stroke, the room's floor once (white, or the trail layer, which is white too).
        let wall = 4.0 * t.scale;
        view::fill_around(
            &painter,
            response.rect,
            room_rect.expand(wall),
            Color32::from_gray(235),
        );
        match &self.sim {
            Some(sim) => {
                let mark_r = (1.2 * t.scale).max(2.0);
                self.layer
                    .paint(ui.ctx(), &painter, &t, room_rect, mark_r, sim);
            }
            None => {
                painter.rect_filled(room_rect, 0.0, Color32::WHITE);
            }
        }
        painter.rect_stroke(
            room_rect.expand(wall / 2.0),
            0.0,
            Stroke::new(wall, view::OBSTACLE_BLUE),
            StrokeKind::Middle,
        );
        let editing = self.sim.is_none();
        if editing && self.snap && self.grid * t.scale as f64 >= 4.0 {
            let stroke = Stroke::new(0.5, Color32::from_gray(225));
            let mut x = 0.0;
            while x <= room[0] {
                painter.line_segment(
                    [
                        t.to_screen(Vec2::new(x, 0.0)),
                        t.to_screen(Vec2::new(x, room[1])),
                    ],
                    stroke,
                );
                x += self.grid;
            }
            let mut y = 0.0;
            while y <= room[1] {
                painter.line_segment(
                    [
                        t.to_screen(Vec2::new(0.0, y)),
                        t.to_screen(Vec2::new(room[0], y)),
                    ],
                    stroke,
                );
                y += self.grid;
            }
        }
        let outline = Stroke::new(1.0, Color32::from_gray(40));
        if let Some(sim) = &self.sim {
            for o in sim.world().objects() {
                let fill = view::hue_colour(o.hue());
                if o.is_present() {
                    view::paint_shape(&painter, &t, o.shape(), fill, outline);
                } else {
                    view::paint_shape(
                        &painter,
                        &t,
                        o.shape(),
                        Color32::TRANSPARENT,
                        Stroke::new(1.0, fill),
                    );
                }
            }
            let params = sim.world().robot_params();
            for (i, rs) in sim.world().robots().iter().enumerate() {
                if self.show_rays && i == self.selected_robot {
                    let frame = &sim.world().frames()[i];
                    for (k, a) in sim.world().sensor_angles_deg().iter().enumerate() {
                        let d = frame.distances.get(k).copied().unwrap_or(1.0);
                        let len = rs.radius + d * params.range;
                        let dir = Vec2::from_angle_deg(rs.pose.heading_deg + a);
                        let col = if d < 1.0 {
                            Color32::from_rgba_unmultiplied(255, 80, 0, 90)
                        } else {
                            Color32::from_rgba_unmultiplied(120, 120, 120, 40)
                        };
                        painter.line_segment(
                            [
                                t.to_screen(rs.pose.position()),
                                t.to_screen(rs.pose.position() + dir * len),
                            ],
                            Stroke::new(1.0, col),
                        );
                    }
                }
                view::paint_robot(
                    &painter,
                    &t,
                    rs.pose.x,
                    rs.pose.y,
                    rs.pose.heading_deg,
                    rs.radius,
                    i == self.selected_robot,
                );
                if let Some(link) = sim.brain(i).and_then(Brain::remote) {
                    view::paint_remote_label(
                        &painter,
                        &t,
                        rs.pose.position(),
                        rs.radius,
                        link.is_connected(),
                    );
                }
            }
        } else {
            for o in &self.doc.objects {
                view::paint_shape(
                    &painter,
                    &t,
                    &o.shape.to_shape(),
                    view::hue_colour(o.hue()),
                    outline,
                );
            }
            let radius = self.robot_radius();
            for (i, s) in self.doc.starts.iter().enumerate() {
                view::paint_robot(
                    &painter,
                    &t,
                    s.x,
                    s.y,
                    s.heading_deg,
                    radius,
                    i == self.selected_robot,
                );
                if let Some(link) = self.remote.waiting.get(i).and_then(|w| w.as_deref()) {
                    view::paint_remote_label(
                        &painter,
                        &t,
                        Vec2::new(s.x, s.y),
                        radius,
                        link.is_connected(),
                    );
                }
            }
        }
        self.selection_overlay(&painter, &t);
        self.interact(&response, &painter, &t);
    }

    fn robot_radius(&self) -> f64 {
        self.sim
            .as_ref()
            .map_or(3.0, |s| s.world().robot_params().radius)
            .max(if self.sim.is_none() {
                self.doc_robot_radius()
            } else {
                0.0
            })
    }

    fn doc_robot_radius(&self) -> f64 {
        self.doc.build().map_or(3.0, |e| e.robot_params().radius)
    }

    fn selection_overlay(&self, painter: &egui::Painter, t: &ViewTransform) {
        let sel_stroke = Stroke::new(2.0, Color32::from_rgb(255, 120, 0));
        if self.sim.is_none()
            && let Some(Selection::Object(i)) = self.selection
            && let Some(o) = self.doc.objects.get(i)
        {
            view::paint_shape(
                painter,
                t,
                &o.shape.to_shape(),
                Color32::TRANSPARENT,
                sel_stroke,
            );
            let h = t.to_screen(doc::resize_handle(&o.shape));
            painter.rect(
                egui::Rect::from_center_size(h, egui::vec2(8.0, 8.0)),
                0.0,
                Color32::WHITE,
                sel_stroke,
                StrokeKind::Middle,
            );
            if let Some(r) = doc::rotate_handle(&o.shape) {
                let r = t.to_screen(r);
                painter.line_segment(
                    [t.to_screen(doc::centre(&o.shape)), r],
                    Stroke::new(1.0, Color32::from_rgb(255, 120, 0)),
                );
                painter.circle(r, 5.0, Color32::WHITE, sel_stroke);
            }
        }
        if self.sim.is_none()
            && let Some(Selection::Start(i)) = self.selection
            && let Some(s) = self.doc.starts.get(i)
        {
            let r = self.doc_robot_radius();
            let h = Vec2::new(s.x, s.y) + Vec2::from_angle_deg(s.heading_deg) * (r + 6.0);
            painter.line_segment(
                [t.to_screen(Vec2::new(s.x, s.y)), t.to_screen(h)],
                sel_stroke,
            );
            painter.circle(t.to_screen(h), 5.0, Color32::WHITE, sel_stroke);
        }
        if !self.polygon_points.is_empty() {
            let pts: Vec<Pos2> = self
                .polygon_points
                .iter()
                .map(|&p| t.to_screen(p))
                .collect();
            painter.add(egui::Shape::line(pts.clone(), sel_stroke));
            for p in pts {
                painter.circle_filled(p, 3.0, Color32::from_rgb(255, 120, 0));
            }
        }
    }

    fn handle_hit(&self, screen: Pos2, t: &ViewTransform) -> Option<Drag> {
        let near = |p: Vec2| (t.to_screen(p) - screen).length() <= 8.0;
        let press = t.to_world(screen);
        match self.selection? {
            Selection::Object(i) => {
                let o = self.doc.objects.get(i)?;
                if near(doc::resize_handle(&o.shape)) {
                    return Some(Drag::Resize {
                        index: i,
                        press,
                        origin: o.shape.clone(),
                    });
                }
                if doc::rotate_handle(&o.shape).is_some_and(near) {
                    return Some(Drag::Rotate {
                        sel: Selection::Object(i),
                        press,
                        origin_shape: Some(o.shape.clone()),
                        origin_pose: None,
                    });
                }
                None
            }
            Selection::Start(i) => {
                let s = self.doc.starts.get(i)?;
                let r = self.doc_robot_radius();
                let h = Vec2::new(s.x, s.y) + Vec2::from_angle_deg(s.heading_deg) * (r + 6.0);
                near(h).then(|| Drag::Rotate {
                    sel: Selection::Start(i),
                    press,
                    origin_shape: None,
                    origin_pose: Some(s.pose()),
                })
            }
        }
    }

    fn grid_step(&self) -> f64 {
        if self.snap { self.grid } else { 0.0 }
    }

    fn interact(&mut self, response: &egui::Response, painter: &egui::Painter, t: &ViewTransform) {
        let pointer = response.interact_pointer_pos().or(response.hover_pos());
        let Some(screen) = pointer else { return };
        let p = t.to_world(screen);
        let grid = self.grid_step();
        let press_screen = response
            .ctx
            .input(|i| i.pointer.press_origin())
            .unwrap_or(screen);
        if self.sim.is_some() {
            let press = t.to_world(press_screen);
            self.interact_live(response, p, press);
            return;
        }
        match self.tool {
            Tool::Select => {
                if response.drag_started() {
                    let press = t.to_world(press_screen);
                    self.drag = self.handle_hit(press_screen, t).or_else(|| {
                        let sel = self.doc.pick(press, self.doc_robot_radius())?;
                        self.selection = Some(sel);
                        Some(match sel {
                            Selection::Object(i) => Drag::Move {
                                sel,
                                press,
                                origin_shape: Some(self.doc.objects[i].shape.clone()),
                                origin_pose: None,
                            },
                            Selection::Start(i) => Drag::Move {
                                sel,
                                press,
                                origin_shape: None,
                                origin_pose: Some(self.doc.starts[i].pose()),
                            },
                        })
                    });
                    if self.drag.is_some() {
                        self.doc.checkpoint();
                    }
                }
                if response.dragged()
                    && let Some(d) = self.drag.clone()
                {
                    self.apply_drag(&d, p, grid);
                }
                if response.drag_stopped() && self.drag.take().is_some() {
                    self.doc.discard_unchanged_checkpoint();
                }
                if response.clicked() {
                    self.selection = self.doc.pick(p, self.doc_robot_radius());
                    if let Some(Selection::Start(i)) = self.selection {
                        self.selected_robot = i;
                    }
                }
            }
            Tool::Rectangle | Tool::Disc => {
                if response.drag_started() {
                    let press = doc::snap_point(t.to_world(press_screen), grid);
                    self.drag = Some(Drag::Create { press });
                }
                if let Some(Drag::Create { press }) = self.drag.clone() {
                    let q = doc::snap_point(p, grid);
                    let shape = self.creation_shape(press, q);
                    if response.drag_stopped() {
                        self.drag = None;
                        if let Some(shape) = shape {
                            self.doc.checkpoint();
                            self.doc
                                .objects
                                .push(doc::new_object(shape, self.insert_class));
                            self.selection = Some(Selection::Object(self.doc.objects.len() - 1));
                        }
                    } else if let Some(shape) = shape {
                        let fill = match self.insert_class {
                            ObjectClass::Repulsive => {
                                Color32::from_rgba_unmultiplied(40, 60, 220, 120)
                            }
                            ObjectClass::Attractive => {
                                Color32::from_rgba_unmultiplied(230, 200, 0, 120)
                            }
                        };
                        view::paint_shape(
                            painter,
                            t,
                            &shape.to_shape(),
                            fill,
                            Stroke::new(1.0, Color32::BLACK),
                        );
                    }
                }
            }
            Tool::Polygon => {
                if response.double_clicked() {
                    self.close_polygon();
                } else if response.clicked() {
                    let q = doc::snap_point(p, grid);
                    let closes = self.polygon_points.len() >= 3
                        && (t.to_screen(self.polygon_points[0]) - t.to_screen(q)).length() <= 8.0;
                    if closes {
                        self.close_polygon();
                    } else if self.polygon_points.last() != Some(&q) {
                        self.polygon_points.push(q);
                    }
                }
                if let Some(&last) = self.polygon_points.last() {
                    painter
                        .line_segment([t.to_screen(last), screen], Stroke::new(1.0, Color32::GRAY));
                }
            }
            Tool::Robot => {
                if response.clicked() || response.drag_started() {
                    let press = doc::snap_point(t.to_world(press_screen), grid);
                    self.doc.checkpoint();
                    let name = self.doc.fresh_start_name();
                    self.doc.starts.push(StartPose {
                        name,
                        x: press.x,
                        y: press.y,
                        heading_deg: 0.0,
                    });
                    let i = self.doc.starts.len() - 1;
                    self.selection = Some(Selection::Start(i));
                    self.selected_robot = i;
                    self.sync_configs();
                    if response.drag_started() {
                        self.drag = Some(Drag::Rotate {
                            sel: Selection::Start(i),
                            press,
                            origin_shape: None,
                            origin_pose: Some(Pose::new(press.x, press.y, 0.0)),
                        });
                    }
                }
                if response.dragged()
                    && let Some(d) = self.drag.clone()
                {
                    self.apply_drag(&d, p, grid);
                }
                if response.drag_stopped() {
                    self.drag = None;
                }
            }
        }
    }

    fn creation_shape(&self, a: Vec2, b: Vec2) -> Option<ShapeDef> {
        match self.tool {
            Tool::Rectangle => {
                let size = [(b.x - a.x).abs(), (b.y - a.y).abs()];
                (size[0] >= 0.5 && size[1] >= 0.5).then(|| ShapeDef::Rectangle {
                    centre: [doc::tidy((a.x + b.x) / 2.0), doc::tidy((a.y + b.y) / 2.0)],
                    size: [doc::tidy(size[0]), doc::tidy(size[1])],
                    rotation_deg: 0.0,
                })
            }
            Tool::Disc => {
                let r = (b - a).length();
                (r >= 0.5).then(|| ShapeDef::Disc {
                    centre: [a.x, a.y],
                    radius: doc::tidy(r),
                })
            }
            _ => None,
        }
    }

    /// Finishes the polygon being drawn.
    pub fn close_polygon(&mut self) {
        if self.polygon_points.len() >= 3 {
            let vertices = self.polygon_points.iter().map(|p| [p.x, p.y]).collect();
            self.doc.checkpoint();
            self.doc.objects.push(doc::new_object(
                ShapeDef::Polygon { vertices },
                self.insert_class,
            ));
            self.selection = Some(Selection::Object(self.doc.objects.len() - 1));
        }
        self.polygon_points.clear();
    }

    fn apply_drag(&mut self, d: &Drag, p: Vec2, grid: f64) {
        match d {
            Drag::Move {
                sel,
                press,
                origin_shape,
                origin_pose,
            } => match sel {
                Selection::Object(i) => {
                    if let (Some(o), Some(obj)) = (origin_shape, self.doc.objects.get_mut(*i)) {
                        obj.shape = doc::moved(o, p - *press, grid);
                    }
                }
                Selection::Start(i) => {
                    if let (Some(o), Some(s)) = (origin_pose, self.doc.starts.get_mut(*i)) {
                        let q = doc::snap_point(o.position() + (p - *press), grid);
                        s.x = q.x;
                        s.y = q.y;
                    }
                }
            },
            Drag::Resize {
                index,
                press,
                origin,
            } => {
                if let Some(obj) = self.doc.objects.get_mut(*index) {
                    let q = if grid > 0.0 {
                        doc::snap_point(p, grid / 2.0)
                    } else {
                        p
                    };
                    obj.shape = doc::resized(origin, q, *press);
                }
            }
            Drag::Rotate {
                sel,
                press,
                origin_shape,
                origin_pose,
            } => match sel {
                Selection::Object(i) => {
                    if let (Some(o), Some(obj)) = (origin_shape, self.doc.objects.get_mut(*i)) {
                        let c = doc::centre(o);
                        let mut a = (p - c).angle_deg() - (*press - c).angle_deg();
                        if grid > 0.0 {
                            a = (a / 15.0).round() * 15.0;
                        }
                        obj.shape = doc::rotated(o, a);
                    }
                }
                Selection::Start(i) => {
                    if let (Some(o), Some(s)) = (origin_pose, self.doc.starts.get_mut(*i)) {
                        let v = p - o.position();
                        if v.length() > 0.5 {
                            let mut a = v.angle_deg();
                            if grid > 0.0 {
                                a = (a / 15.0).round() * 15.0;
                            }
                            s.heading_deg = doc::tidy(a.rem_euclid(360.0));
                        }
                    }
                }
            },
            Drag::Create { .. } => {}
        }
    }

    /// Ordinary mode (B.2): drag objects and robots of the running world.
    fn interact_live(&mut self, response: &egui::Response, p: Vec2, press: Vec2) {
        let Some(sim) = &mut self.sim else { return };
        if response.drag_started() {
            let robot = sim
                .world()
                .robots()
                .iter()
                .position(|r| (r.pose.position() - press).length() <= r.radius + 0.5);
            self.drag = if let Some(i) = robot {
                self.selected_robot = i;
                Some(Drag::Move {
                    sel: Selection::Start(i),
                    press,
                    origin_shape: None,
                    origin_pose: Some(sim.world().robots()[i].pose),
                })
            } else {
                sim.world()
                    .objects()
                    .iter()
                    .rposition(|o| o.is_present() && o.shape().contains(press))
                    .map(|i| Drag::Move {
                        sel: Selection::Object(i),
                        press,
                        origin_shape: None,
                        origin_pose: None,
                    })
            };
        }
        if response.dragged()
            && let Some(Drag::Move {
                sel,
                press,
                origin_pose,
                ..
            }) = &mut self.drag
        {
            let res = match *sel {
                Selection::Object(i) => {
                    let d = p - *press;
                    let r = sim.world_mut().move_object(i, d.x, d.y);
                    if r.is_ok() {
                        *press = p;
                    }
                    r
                }
                Selection::Start(i) => {
                    let o = origin_pose.unwrap_or_default();
                    let q = o.position() + (p - *press);
                    let heading = sim.world().robots()[i].pose.heading_deg;
                    sim.world_mut()
                        .set_robot_pose(i, Pose::new(q.x, q.y, heading))
                }
            };
            if let Err(e) = res {
                self.status = e.to_string();
            }
        }
        if response.drag_stopped() {
            self.drag = None;
        }
        if response.clicked()
            && let Some(i) = sim
                .world()
                .robots()
                .iter()
                .position(|r| (r.pose.position() - p).length() <= r.radius + 0.5)
        {
            self.selected_robot = i;
        }
    }
}

/// The side-panel editor of one object: colour, class, touches to capture, motion, shape.
fn object_editor(ui: &mut egui::Ui, obj: &mut ObjectDef) {
    let mut name = obj.name.clone().unwrap_or_default();
    ui.horizontal(|ui| {
        ui.label("Name");
        ui.text_edit_singleline(&mut name).named("Object name");
    });
    obj.name = (!name.is_empty()).then_some(name);
    ui.horizontal(|ui| {
        ui.label("Class");
        ui.selectable_value(&mut obj.class, ObjectClass::Repulsive, "obstacle");
        ui.selectable_value(&mut obj.class, ObjectClass::Attractive, "target");
    });
    ui.horizontal(|ui| {
        ui.label("Colour");
        let current = match &obj.colour {
            sinar_world::Colour::Named(n) => n.clone(),
            sinar_world::Colour::Hue(h) => format!("hue {h}"),
        };
        egui::ComboBox::from_id_salt("colour")
            .selected_text(current)
            .show_ui(ui, |ui| {
                for (name, _) in sinar_world::palette::PALETTE {
                    if ui.selectable_label(false, *name).clicked() {
                        obj.colour = sinar_world::Colour::Named((*name).into());
                    }
                }
            })
            .response
            .named("Colour name");
        let mut hue = obj.hue();
        if ui
            .add(
                egui::DragValue::new(&mut hue)
                    .range(0.0..=359.0)
                    .suffix("°"),
            )
            .named("Hue")
            .changed()
        {
            obj.colour = sinar_world::Colour::Hue(hue.round());
        }
        let (r, swatch) = ui.allocate_exact_size(egui::vec2(16.0, 16.0), Sense::hover());
        a11y::describe(&swatch, egui::Role::Image, "Colour swatch");
        ui.painter()
            .rect_filled(r, 2.0, view::hue_colour(obj.hue()));
    });
    ui.add_enabled_ui(obj.class == ObjectClass::Attractive, |ui| {
        ui.horizontal(|ui| {
            ui.label("Touches to capture");
            ui.add(egui::DragValue::new(&mut obj.touches_to_capture).range(1..=100))
                .named("Touches to capture");
        });
    });
    if obj.class == ObjectClass::Repulsive {
        obj.touches_to_capture = 1;
    }
    let mut moves = obj.motion.is_some();
    ui.checkbox(&mut moves, "Moves");
    if moves {
        let m = obj.motion.get_or_insert(Motion {
            velocity: [0.1, 0.0],
            bounce: true,
        });
        ui.horizontal(|ui| {
            ui.label("Velocity");
            ui.add(egui::DragValue::new(&mut m.velocity[0]).speed(0.01))
                .named("Velocity x");
            ui.add(egui::DragValue::new(&mut m.velocity[1]).speed(0.01))
                .named("Velocity y");
        });
        ui.checkbox(&mut m.bounce, "Bounce (else stop when blocked)");
    } else {
        obj.motion = None;
    }
    ui.separator();
    match &mut obj.shape {
        ShapeDef::Rectangle {
            centre,
            size,
            rotation_deg,
        } => {
            ui.label("Rectangle");
            xy(ui, "Centre", centre);
            xy(ui, "Size", size);
            ui.horizontal(|ui| {
                ui.label("Rotation");
                ui.add(egui::DragValue::new(rotation_deg).speed(1.0).suffix("°"))
                    .named("Rotation");
            });
        }
        ShapeDef::Disc { centre, radius } => {
            ui.label("Disc");
            xy(ui, "Centre", centre);
            ui.horizontal(|ui| {
                ui.label("Radius");
                ui.add(egui::DragValue::new(radius).speed(0.2).range(0.1..=1000.0))
                    .named("Radius");
            });
        }
        ShapeDef::Regular {
            centre,
            radius,
            sides,
            rotation_deg,
        } => {
            ui.label("Regular polygon");
            xy(ui, "Centre", centre);
            ui.horizontal(|ui| {
                ui.label("Radius");
                ui.add(egui::DragValue::new(radius).speed(0.2).range(0.1..=1000.0))
                    .named("Radius");
                ui.label("Sides");
                ui.add(egui::DragValue::new(sides).range(3..=64))
                    .named("Sides");
            });
            ui.horizontal(|ui| {
                ui.label("Rotation");
                ui.add(egui::DragValue::new(rotation_deg).speed(1.0).suffix("°"))
                    .named("Rotation");
            });
        }
        ShapeDef::Polygon { vertices } => {
            ui.label(format!("Polygon of {} vertices", vertices.len()));
        }
    }
}

/// Writes a screenshot as PNG.
pub fn save_png(image: &egui::ColorImage, path: &std::path::Path) -> Result<(), String> {
    let [w, h] = image.size;
    let data: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    let size = tiny_skia::IntSize::from_wh(w as u32, h as u32).ok_or("empty screenshot")?;
    let pixmap = tiny_skia::Pixmap::from_vec(data, size).ok_or("bad screenshot size")?;
    let png = pixmap.encode_png().map_err(|e| e.to_string())?;
    std::fs::write(path, png).map_err(|e| format!("{}: {e}", path.display()))
}

fn xy(ui: &mut egui::Ui, label: &str, v: &mut [f64; 2]) {
    ui.horizontal(|ui| {
        ui.label(label);
        ui.add(egui::DragValue::new(&mut v[0]).speed(0.5))
            .named(&format!("{label} x"));
        ui.add(egui::DragValue::new(&mut v[1]).speed(0.5))
            .named(&format!("{label} y"));
    });
}

impl eframe::App for SinarApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }

    /// The panels' colour: the panels themselves are not filled (see [`SinarApp::show`]).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        if self.options.frame_stats {
            eprintln!("frame stats: {}", self.stats.summary());
            eprintln!(
                "last {} frames: {:.1} redraws/s",
                self.stats.intervals.len(),
                self.stats.fps()
            );
        }
    }
}
