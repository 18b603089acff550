//! `sinar serve ENV [--robots N] [--bind ADDR] [--iterations N] [--out DIR] ...`: SINAR in
//! networked mode. Waits for one controller per robot (see `docs/protocol.md`), runs the world in
//! lockstep with them as a lab session, and writes the per-run outputs of `sinar run` into
//! `--out`: events.csv, trajectory.csv, final.png, learning.png, summary.json, plus serve.json
//! (who drove which robot, faults, counters).

use anyhow::{Context, Result, anyhow, bail, ensure};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use sinar_lab::metrics::MetricConfig;
use sinar_lab::runner::WorldRun;
use sinar_lab::session::{EnvironmentRun, Session};
use sinar_net::server::{DisconnectPolicy, RemoteController, RunInfo, Server, ServerConfig};
use sinar_net::{Counters, Encoding, PhaseEvent, stderr_logger};
use sinar_proto::{Command, Controller, ControllerGroup, SensorFrame};
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// What to do when a controller disconnects or does not answer in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OnDisconnect {
    /// Its robot stops (speed 0) and stays in the world; the others go on.
    StopRobot,
    /// The run ends; every output describes the iterations completed.
    EndRun,
}

#[derive(clap::Args)]
pub struct Args {
    /// Environment file (TOML).
    pub env: PathBuf,
    /// Robots, one remote controller each.
    #[arg(long, default_value_t = 1)]
    pub robots: usize,
    /// Address to listen on. Loopback by default: pass e.g. 0.0.0.0:7878 to accept controllers
    /// from other machines. Port 0 picks a free port (printed on stderr).
    #[arg(long, default_value = "127.0.0.1:7878")]
    pub bind: String,
    /// Lockstep iterations.
    #[arg(long, default_value_t = 10_000)]
    pub iterations: u64,
    /// Output directory (the run's files go straight into it).
    #[arg(short, long, default_value = "out/serve")]
    pub out: PathBuf,
    /// Experiment seed: the world's seed and the controller seeds suggested in the welcomes are
    /// derived from it exactly as `sinar run` derives them for replicate 0.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Phase name (default: the environment file's stem); it names the world's random stream,
    /// as a script's phase name does.
    #[arg(long)]
    pub phase: Option<String>,
    /// Start poses by name, robot i taking the (i mod count)-th (default: the file's, in order).
    #[arg(long = "start-pose", num_args = 1..)]
    pub start_poses: Vec<String>,
    /// How long a controller may take to answer one frame, milliseconds.
    #[arg(long, default_value_t = 5000)]
    pub timeout_ms: u64,
    /// How long to wait for all controllers to connect, milliseconds.
    #[arg(long, default_value_t = 120_000)]
    pub accept_timeout_ms: u64,
    /// How long a new connection may take to say hello, milliseconds.
    #[arg(long, default_value_t = 5000)]
    pub handshake_timeout_ms: u64,
    #[arg(long, value_enum, default_value_t = OnDisconnect::StopRobot)]
    pub on_disconnect: OnDisconnect,
    /// Largest message accepted from a controller, bytes.
    #[arg(long, default_value_t = sinar_net::DEFAULT_MAX_FRAME)]
    pub max_message: usize,
    /// Refuse the binary encoding (controllers asking for it get JSON).
    #[arg(long)]
    pub json_only: bool,
    /// Keep every k-th iteration in trajectory.csv.
    #[arg(long, default_value_t = 10)]
    pub trajectory_stride: u64,
    /// Do not ask the controllers to save their state into --out at the end.
    #[arg(long)]
    pub no_save: bool,
    /// Skip final.png and learning.png.
    #[arg(long)]
    pub no_pictures: bool,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// `serve.json`: the networked run's own record.
#[derive(Serialize)]
struct ServeRecord {
    environment: String,
    seed: u64,
    phase: String,
    iterations_requested: u64,
    iterations_run: u64,
    ended_early: bool,
    wall_seconds: f64,
    robots: Vec<RobotRecord>,
}

#[derive(Serialize)]
struct RobotRecord {
    robot: usize,
    client: String,
    peer: String,
    encoding: Encoding,
    /// `ok`, `disconnected` or `timeout`.
    status: String,
    /// The first iteration computed without this controller.
    fault_iteration: Option<u64>,
    fault: Option<String>,
    saved: Option<String>,
    counters: Option<Counters>,
}

pub fn run(args: Args) -> Result<()> {
    ensure!(args.robots >= 1, "--robots must be at least 1");
    ensure!(args.iterations >= 1, "--iterations must be at least 1");
    ensure!(
        args.trajectory_stride >= 1,
        "--trajectory-stride must be at least 1"
    );
    let env = super::load_environment(&args.env)?;
    let phase = match &args.phase {
        Some(p) => p.clone(),
        None => args
            .env
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned(),
    };
    let source = args.env.display().to_string();
    let plan = EnvironmentRun::new(
        &env,
        &source,
        &phase,
        args.seed,
        &args.start_poses,
        args.robots,
    )
    .map_err(|e| anyhow!(e))?;
    let world = plan.world(&env).with_context(|| source.clone())?;
    let params = world.robot_params().clone();
    let info = RunInfo {
        angles_deg: world.sensor_angles_deg().to_vec(),
        range: params.range,
        radius: params.radius,
        seeds: plan.controller_seeds(),
        iterations: args.iterations,
    };
    let config = ServerConfig {
        robots: args.robots,
        accept_timeout: Duration::from_millis(args.accept_timeout_ms),
        handshake_timeout: Duration::from_millis(args.handshake_timeout_ms),
        step_timeout: Duration::from_millis(args.timeout_ms),
        control_timeout: Duration::from_millis(args.timeout_ms.max(30_000)),
        max_message: args.max_message,
        on_disconnect: match args.on_disconnect {
            OnDisconnect::StopRobot => DisconnectPolicy::StopRobot,
            OnDisconnect::EndRun => DisconnectPolicy::EndRun,
        },
        allow_binary: !args.json_only,
        log: stderr_logger("sinar serve: "),
    };
    let server = Server::bind(args.bind.as_str(), config, info)
        .with_context(|| format!("binding {}", args.bind))?;
    // Always printed (also with --quiet): scripts and tests read the port from it.
    eprintln!(
        "sinar serve: listening on {}; waiting up to {} s for {} controller(s)",
        server.local_addr(),
        args.accept_timeout_ms / 1000,
        args.robots
    );
    let mut controllers = server.wait_for_controllers()?;
    let started = Instant::now();
    for c in &mut controllers {
        // A failure here shows up as a fault at the first step.
        let _ = c.phase(&phase, PhaseEvent::Start);
    }
    let bar = progress_bar(args.iterations * args.robots as u64, args.quiet);
    let spec = WorldRun {
        experiment: "serve".into(),
        run: phase.clone(),
        phase: phase.clone(),
        seed: args.seed,
        iterations: args.iterations,
        trajectory_stride: args.trajectory_stride,
        metrics: MetricConfig::default(),
        dir: args.out.clone(),
        pictures: !args.no_pictures,
        title: format!("sinar serve {} ({} robots)", env.name(), args.robots),
    };
    let robots = RemoteRobots {
        controllers,
        abort: server.abort_flag(),
    };
    let mut session = Session::with_world(world, robots)?;
    let outcome = spec.run(&mut session, &bar);
    bar.finish_and_clear();
    let (
        _,
        RemoteRobots {
            mut controllers, ..
        },
    ) = session.into_parts();
    let outcome = match outcome {
        Ok(outcome) => outcome,
        Err(e) => {
            for c in &mut controllers {
                c.shutdown(&format!("the server failed: {e}"));
            }
            return Err(e).context("running the networked simulation");
        }
    };
    let ended_early = outcome.iterations < args.iterations;
    let mut robots = Vec::new();
    for c in &mut controllers {
        let _ = c.phase(&phase, PhaseEvent::End);
        let saved = if args.no_save || c.fault().is_some() {
            None
        } else {
            let path =
                std::path::absolute(args.out.join(format!("controller-{}.json", c.robot())))?;
            match c.save(&path.display().to_string()) {
                Ok(p) => Some(p),
                Err(e) => {
                    eprintln!("sinar serve: robot {}: state not saved: {e}", c.robot());
                    None
                }
            }
        };
        let counters = c.report().ok();
        c.shutdown(&format!(
            "run complete after {} iterations",
            outcome.iterations
        ));
        let fault = c.fault();
        robots.push(RobotRecord {
            robot: c.robot(),
            client: c.client().to_string(),
            peer: c.peer().to_string(),
            encoding: c.encoding(),
            status: fault.map_or("ok".to_string(), |f| f.kind.to_string()),
            fault_iteration: fault.map(|f| f.iteration),
            fault: fault.map(|f| f.message.clone()),
            saved,
            counters,
        });
    }
    server.finish();
    let record = ServeRecord {
        environment: args.env.display().to_string(),
        seed: args.seed,
        phase,
        iterations_requested: args.iterations,
        iterations_run: outcome.iterations,
        ended_early,
        wall_seconds: started.elapsed().as_secs_f64(),
        robots,
    };
    let record_path = args.out.join("serve.json");
    let text = serde_json::to_string_pretty(&record)? + "\n";
    sinar_lab::atomic::write_atomic(&record_path, text.as_bytes())
        .with_context(|| format!("writing {}", record_path.display()))?;
    let rate = outcome.iterations as f64 / record.wall_seconds.max(1e-9);
    if !args.quiet {
        eprintln!(
            "sinar serve: {} iterations in {:.1} s ({rate:.0} it/s); outputs in {}",
            outcome.iterations,
            record.wall_seconds,
            args.out.display()
        );
    }
    let faults: Vec<String> = record
        .robots
        .iter()
        .filter_map(|r| {
            r.fault
                .as_ref()
                .map(|f| format!("robot {} ({}): {f}", r.robot, r.status))
        })
        .collect();
    for f in &faults {
        eprintln!("sinar serve: fault: {f}");
    }
    if ended_early {
        bail!(
            "the run ended early, after {} of {} iterations (outputs in {} describe those)",
            outcome.iterations,
            args.iterations,
            args.out.display()
        );
    }
    Ok(())
}

/// The remote controllers of the run, one per robot, as the session's controller group.
///
/// They answer one after the other, each within `--timeout-ms`. This is the seam for a
/// concurrent exchange (every frame sent first, then every command gathered under one
/// deadline): it replaces the loop in [`RemoteRobots::answer_all`] and nothing else.
struct RemoteRobots {
    controllers: Vec<RemoteController>,
    /// Raised by the server when a controller failed under `--on-disconnect end-run`, or when
    /// none is left.
    abort: Arc<AtomicBool>,
}

impl ControllerGroup for RemoteRobots {
    fn robots(&self) -> usize {
        self.controllers.len()
    }

    fn answer_all(&mut self, frames: &[SensorFrame], commands: &mut [Command]) -> ControlFlow<()> {
        for ((controller, frame), command) in self.controllers.iter_mut().zip(frames).zip(commands)
        {
            *command = controller.step(frame);
        }
        if self.abort.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

fn progress_bar(total: u64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{prefix:>12} [{bar:30}] {percent:>3}% {human_pos}/{human_len} it · {per_sec} · ETA {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix("serve");
    bar
}
