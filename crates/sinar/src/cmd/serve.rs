//! `sinar serve ENV [--robots N] [--bind ADDR] [--iterations N] [--out DIR] ...`: SINAR in
//! networked mode. Waits for one controller per robot (see `docs/protocol.md`), runs the world in
//! lockstep with them as a session, and writes the per-run outputs of `sinar run` into
//! `--out`: events.csv, trajectory.csv, final.png, learning.png, summary.json, plus serve.json
//! (who drove which robot, faults, counters).

use anyhow::{Context, Result, anyhow, bail, ensure};
use serde::Serialize;
use sinar_lab::progress::{self, Counting};
use sinar_lab::runner::WorldRun;
use sinar_net::server::{
    DisconnectPolicy, Fault, FaultKind, RemoteGroup, RunInfo, Server, ServerConfig,
};
use sinar_net::{Counters, Encoding, NetError, PhaseEvent, stderr_logger};
use sinar_script::MetricConfig;
use sinar_session::{EnvironmentRun, Session};
use std::path::PathBuf;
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
    /// How long one message to a controller may take to leave, milliseconds: a controller that
    /// stops reading is faulted after this wait, as one that stops answering is.
    #[arg(long, default_value_t = 2000)]
    pub write_timeout_ms: u64,
    /// Messages other than the answer awaited a controller may send while one answer is
    /// awaited; one more faults it.
    #[arg(long, default_value_t = 16)]
    pub max_rejected: usize,
    /// Connections held at once (controllers and handshakes in progress); beyond it new ones
    /// are refused at once.
    #[arg(long, default_value_t = 256)]
    pub max_connections: usize,
    /// Handshakes in progress at once; beyond it a new connection takes the place of the oldest
    /// one that has sent no hello for --hello-grace-ms, or is refused at once (`busy`).
    #[arg(long, default_value_t = 32)]
    pub max_pending: usize,
    /// How long a handshake without a hello keeps its place against newcomers once
    /// --max-pending are in progress, milliseconds.
    #[arg(long, default_value_t = 250)]
    pub hello_grace_ms: u64,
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

/// How a robot's controller finished the run: `ok`, or the kind of its fault (`disconnected`,
/// `timeout`, `protocol`, as the network crate names them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum RobotStatus {
    Ok,
    Faulted(FaultKind),
}

impl RobotStatus {
    fn of(fault: Option<&Fault>) -> RobotStatus {
        fault.map_or(RobotStatus::Ok, |f| RobotStatus::Faulted(f.kind))
    }
}

impl std::fmt::Display for RobotStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RobotStatus::Ok => f.write_str("ok"),
            RobotStatus::Faulted(kind) => kind.fmt(f),
        }
    }
}

impl Serialize for RobotStatus {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

#[derive(Serialize)]
struct RobotRecord {
    robot: usize,
    client: String,
    peer: String,
    encoding: Encoding,
    status: RobotStatus,
    /// The first iteration computed without this controller (`iterations_run + 1` for a fault
    /// after the last iteration, while the control messages were exchanged).
    fault_iteration: Option<u64>,
    fault: Option<String>,
    /// Where the server asked the controller to save its state (a path on the controller's
    /// machine).
    save_requested: Option<String>,
    /// Where the controller says it saved it: its claim, unchecked (the file is on its
    /// machine), without control characters and at most [`MAX_CLAIM`] characters.
    saved_by_client: Option<String>,
    counters: Option<Counters>,
}

/// The longest client claim `serve.json` keeps, in characters.
const MAX_CLAIM: usize = 4096;

/// A client's text as `serve.json` keeps it: control characters dropped, at most
/// [`MAX_CLAIM`] characters.
fn claim(text: &str) -> String {
    text.chars()
        .filter(|c| !c.is_control())
        .take(MAX_CLAIM)
        .collect()
}

pub fn run(args: Args) -> Result<()> {
    ensure!(args.robots >= 1, "--robots must be at least 1");
    ensure!(args.iterations >= 1, "--iterations must be at least 1");
    ensure!(
        args.max_connections > args.robots,
        "--max-connections ({}) must exceed --robots ({})",
        args.max_connections,
        args.robots
    );
    ensure!(args.max_pending >= 1, "--max-pending must be at least 1");
    ensure!(
        args.trajectory_stride >= 1,
        "--trajectory-stride must be at least 1"
    );
    let env = super::load_environment(&args.env)?;
    let phase = match &args.phase {
        Some(p) => p.clone(),
        None => EnvironmentRun::default_phase(&args.env.to_string_lossy()),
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
        write_timeout: Duration::from_millis(args.write_timeout_ms),
        max_rejected: args.max_rejected,
        max_connections: args.max_connections,
        max_pending: args.max_pending,
        hello_grace: Duration::from_millis(args.hello_grace_ms),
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
    let mut group = RemoteGroup::new(server.wait_for_controllers()?);
    let started = Instant::now();
    group.phase_all(&phase, PhaseEvent::Start);
    let bar = progress::bar(
        "serve",
        args.iterations * args.robots as u64,
        Counting::Iterations,
        args.quiet,
    );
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
    let mut session = Session::with_world(world, group)?;
    let outcome = spec.run(&mut session, &bar);
    bar.finish_and_clear();
    let (_, mut group) = session.into_parts();
    let outcome = match outcome {
        Ok(outcome) => outcome,
        Err(e) => {
            group.shutdown_all(|_| format!("the server failed: {e}"));
            return Err(e).context("running the networked simulation");
        }
    };
    let ended_early = outcome.iterations < args.iterations;
    let robots = end_sessions(&mut group, &args, &phase, outcome.iterations)?;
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

/// The control messages after the run, to every controller at once (one control timeout in
/// all, not one per robot): phase end, save (unless `--no-save`), report, then shutdown with the
/// run's outcome. Returns each robot's record.
fn end_sessions(
    group: &mut RemoteGroup,
    args: &Args,
    phase: &str,
    iterations_run: u64,
) -> Result<Vec<RobotRecord>> {
    group.phase_all(phase, PhaseEvent::End);
    let requested: Vec<Option<String>>;
    let saves: Vec<Option<String>> = if args.no_save {
        requested = vec![None; args.robots];
        vec![None; args.robots]
    } else {
        let dir = std::path::absolute(&args.out)?;
        let path = |robot| {
            dir.join(format!("controller-{robot}.json"))
                .display()
                .to_string()
        };
        requested = (0..args.robots).map(|robot| Some(path(robot))).collect();
        let saved = group.save_all(path).into_iter().enumerate();
        saved
            .map(|(robot, saved)| match saved {
                Ok(p) => Some(claim(&p)),
                Err(NetError::Stopped(_)) => None,
                Err(e) => {
                    eprintln!("sinar serve: robot {robot}: state not saved: {e}");
                    None
                }
            })
            .collect()
    };
    let counters = group.report_all();
    let reason = if iterations_run < args.iterations {
        let faulted: Vec<String> = group
            .controllers()
            .iter()
            .filter_map(|c| c.fault())
            .map(|f| format!("robot {}: {}", f.robot, f.kind))
            .collect();
        format!(
            "the run ended early, after {iterations_run} of {} iterations ({})",
            args.iterations,
            faulted.join(", ")
        )
    } else {
        format!("run complete after {iterations_run} iterations")
    };
    group.shutdown_all(|_| reason.clone());
    let controllers = group.controllers().iter();
    let records = controllers
        .zip(saves.into_iter().zip(requested))
        .zip(counters)
        .map(|((c, (saved, save_requested)), counters)| {
            let fault = c.fault();
            RobotRecord {
                robot: c.robot(),
                client: c.client().to_string(),
                peer: c.peer().to_string(),
                encoding: c.encoding(),
                status: RobotStatus::of(fault),
                fault_iteration: fault.map(|f| f.iteration),
                fault: fault.map(|f| f.message.clone()),
                save_requested,
                saved_by_client: saved,
                counters: counters.ok(),
            }
        });
    Ok(records.collect())
}
