//! `sinar serve ENV [--robots N] [--bind ADDR] [--iterations N] [--out DIR] ...`: SINAR in
//! networked mode. Waits for one controller per robot (see `docs/protocol.md`), runs the world in
//! lockstep with them as a session, and writes the per-run outputs of `sinar run` into
//! `--out`: events.csv, trajectory.csv, final.png, learning.png, summary.json, plus serve.json
//! (who drove which robot, faults, counters).

use anyhow::{Context, Result, anyhow, bail, ensure};
use sinar_lab::progress::{self, Counting};
use sinar_lab::runner::WorldRun;
use sinar_net::record::{RunEnd, RunRecord};
use sinar_net::server::{DisconnectPolicy, RemoteGroup, RunInfo, Server, ServerConfig};
use sinar_net::{PhaseEvent, stderr_logger};
use sinar_script::MetricConfig;
use sinar_session::{EnvironmentRun, Session};
use sinar_world::{Environment, World};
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

pub fn run(args: Args) -> Result<()> {
    check_args(&args)?;
    let env = super::load_environment(&args.env)?;
    let phase = match &args.phase {
        Some(p) => p.clone(),
        None => EnvironmentRun::default_phase(&args.env.to_string_lossy()),
    };
    let (world, info) = plan_world(&args, &env, &phase)?;
    let server = Server::bind(args.bind.as_str(), server_config(&args), info)
        .with_context(|| format!("binding {}", args.bind))?;
    // Always printed (also with --quiet): scripts and tests read the port from it.
    eprintln!(
        "sinar serve: listening on {}; waiting up to {} s for {} controller(s)",
        server.local_addr(),
        args.accept_timeout_ms / 1000,
        args.robots
    );
    let group = RemoteGroup::new(server.wait_for_controllers()?);
    let started = Instant::now();
    let (iterations_run, group) = run_session(&args, &env, &phase, world, group)?;
    let record = end_run(&args, group, phase, iterations_run, started)?;
    server.finish();
    write_record(&args.out, &record)?;
    report(&args, &record)
}

/// The controllers' last messages (phase end, save, report, shutdown), and the run's record.
fn end_run(
    args: &Args,
    mut group: RemoteGroup,
    phase: String,
    iterations_run: u64,
    started: Instant,
) -> Result<RunRecord> {
    let end = RunEnd {
        phase: phase.clone(),
        iterations_requested: args.iterations,
        iterations_run,
        save_dir: (!args.no_save)
            .then(|| std::path::absolute(&args.out))
            .transpose()?,
    };
    let robots = group.end_run(&end, &stderr_logger("sinar serve: "));
    Ok(RunRecord {
        environment: args.env.display().to_string(),
        seed: args.seed,
        phase,
        iterations_requested: args.iterations,
        iterations_run,
        ended_early: iterations_run < args.iterations,
        wall_seconds: started.elapsed().as_secs_f64(),
        robots,
    })
}

/// Refuses arguments no run can take, before anything is bound or read.
fn check_args(args: &Args) -> Result<()> {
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
    Ok(())
}

/// The world of the run, seeded as `sinar run` seeds replicate 0, and what the controllers'
/// welcomes tell them of it.
fn plan_world(args: &Args, env: &Environment, phase: &str) -> Result<(World, RunInfo)> {
    let source = args.env.display().to_string();
    let plan = EnvironmentRun::new(
        env,
        &source,
        phase,
        args.seed,
        &args.start_poses,
        args.robots,
    )
    .map_err(|e| anyhow!(e))?;
    let world = plan.world(env).with_context(|| source.clone())?;
    let params = world.robot_params();
    let info = RunInfo {
        angles_deg: world.sensor_angles_deg().to_vec(),
        range: params.range,
        radius: params.radius,
        seeds: plan.controller_seeds(),
        iterations: args.iterations,
    };
    Ok((world, info))
}

fn server_config(args: &Args) -> ServerConfig {
    ServerConfig {
        robots: args.robots,
        accept_timeout: Duration::from_millis(args.accept_timeout_ms),
        handshake_timeout: Duration::from_millis(args.handshake_timeout_ms),
        step_timeout: Duration::from_millis(args.timeout_ms),
        // Saves and reports may take longer than one answer: at least 30 s.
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
    }
}

/// Runs the world in lockstep with the controllers, writing `sinar run`'s per-run outputs;
/// returns the iterations made and the controllers for their last messages. When the run
/// fails, the controllers are told why before the error returns.
fn run_session(
    args: &Args,
    env: &Environment,
    phase: &str,
    world: World,
    mut group: RemoteGroup,
) -> Result<(u64, RemoteGroup)> {
    group.phase_all(phase, PhaseEvent::Start);
    let bar = progress::bar(
        "serve",
        args.iterations * args.robots as u64,
        Counting::Iterations,
        args.quiet,
    );
    let spec = WorldRun {
        experiment: "serve".into(),
        run: phase.to_string(),
        phase: phase.to_string(),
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
    match outcome {
        Ok(outcome) => Ok((outcome.iterations, group)),
        Err(e) => {
            group.shutdown_all(|_| format!("the server failed: {e}"));
            Err(e).context("running the networked simulation")
        }
    }
}

fn write_record(out: &std::path::Path, record: &RunRecord) -> Result<()> {
    let record_path = out.join("serve.json");
    let text = serde_json::to_string_pretty(record)? + "\n";
    sinar_lab::atomic::write_atomic(&record_path, text.as_bytes())
        .with_context(|| format!("writing {}", record_path.display()))
}

/// The run's rate and faults on stderr; an error when the run ended early.
fn report(args: &Args, record: &RunRecord) -> Result<()> {
    let iterations = record.iterations_run;
    let rate = iterations as f64 / record.wall_seconds.max(1e-9);
    if !args.quiet {
        eprintln!(
            "sinar serve: {iterations} iterations in {:.1} s ({rate:.0} it/s); outputs in {}",
            record.wall_seconds,
            args.out.display()
        );
    }
    for f in record.faults() {
        eprintln!("sinar serve: fault: {f}");
    }
    if record.ended_early {
        bail!(
            "the run ended early, after {iterations} of {} iterations (outputs in {} describe \
             those)",
            args.iterations,
            args.out.display()
        );
    }
    Ok(())
}
