//! Speed measurements of SINAR (world) and CONAR (controller), for `sinar bench`, against the
//! speed targets of docs/performance.md.
//!
//! Every figure is a rate measured with [`std::time::Instant`] on one thread: world-only steps,
//! controller-only steps on recorded frames, the whole loop with 1, 10 and 100 robots in one
//! world, and a full 150,000-iteration run. [`scaling`] adds the cost per step against the number
//! of polygon edges, of rays and of robots (docs/performance.md).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use conar::{Conar, ConarParams, Variant};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sensorimotor::{Controller, MotorCommand, SensorFrame};
use serde::Serialize;
use sinar_session::Session;
use sinar_world::{Environment, Pose, World};
use std::path::Path;
use std::time::Instant;

/// How long each measurement runs.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// Iterations of each world-only and controller-only measurement.
    pub iterations: u64,
    /// Robot-iterations of each whole-loop measurement.
    pub robot_iterations: u64,
    /// Iterations of the "full run" (150,000 outside smoke mode).
    pub full_run: u64,
    /// Repetitions of each measurement; the median is reported.
    pub repeats: usize,
}

impl Budget {
    /// A real measurement: a few seconds per figure.
    pub fn full() -> Self {
        Budget {
            iterations: 100_000,
            robot_iterations: 200_000,
            full_run: 150_000,
            repeats: 3,
        }
    }

    /// A few thousand iterations, so CI can check that the command still works.
    pub fn smoke() -> Self {
        Budget {
            iterations: 2_000,
            robot_iterations: 2_000,
            full_run: 2_000,
            repeats: 1,
        }
    }
}

/// One environment's figures.
#[derive(Clone, Debug, Serialize)]
pub struct EnvFigures {
    /// The environment's name (`simple`, `diverse` or `maze`).
    pub environment: String,
    /// Polygon edges in the world (objects and walls).
    pub edges: usize,
    /// World steps per second: 1 robot, 67 noisy rays, a fixed turning pattern.
    pub world_iterations_per_s: f64,
    /// Controller steps per second on recorded frames, per variant (original, punishment, full).
    pub controller_iterations_per_s: Vec<(String, f64)>,
    /// Whole loop (world + `full` controller): robot-iterations per second, per robot count.
    pub loop_robot_iterations_per_s: Vec<(usize, f64)>,
}

/// Everything `sinar bench` measures.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The host name of the machine measured.
    pub machine: String,
    /// The short commit the bench was built from, if `git` answered at the build.
    pub commit: Option<String>,
    /// Number of cores available to the process (every figure uses one thread).
    pub cores: usize,
    /// Measured with [`Budget::smoke`]: a check that the command works, not a measurement.
    pub smoke: bool,
    /// The figures of `simple`, `diverse` and `maze`, in that order.
    pub environments: Vec<EnvFigures>,
    /// Iterations of the full run ([`Budget::full_run`]).
    pub full_run_iterations: u64,
    /// Wall time of one `full` run in `diverse` of `full_run_iterations` iterations, seconds
    /// (the median of `repeats` runs).
    pub full_run_seconds: f64,
    /// Controller steps per second of `full` with each extension on (docs/model.md section
    /// 17), on the frames of `diverse`: `full`, then each extension, then all three.
    pub extension_iterations_per_s: Vec<(String, f64)>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median over `repeats` of `f()`, which returns a rate.
fn repeat(repeats: usize, mut f: impl FnMut() -> f64) -> f64 {
    median((0..repeats.max(1)).map(|_| f()).collect())
}

/// A fixed, seeded turning pattern: what a controller might send, without a controller.
pub fn turning_pattern(n: usize) -> Vec<MotorCommand> {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    (0..n)
        .map(|_| MotorCommand::turn(rng.random_range(-10.0..10.0)))
        .collect()
}

/// Number of polygon edges of a world's objects and walls.
pub fn edge_count(world: &World) -> usize {
    world
        .objects()
        .iter()
        .chain(world.walls())
        .map(|o| match o.shape() {
            sinar_world::Shape::Polygon { vertices } => vertices.len(),
            sinar_world::Shape::Disc { .. } => 0,
        })
        .sum()
}

/// World steps per second with one robot at the environment's first start pose.
pub fn world_only(env: &Environment, iterations: u64) -> f64 {
    let mut w = World::new(env, &[env.start_poses()[0].pose()], 1).expect("start pose is free");
    let commands = turning_pattern(1024);
    w.observe();
    let t = Instant::now();
    for i in 0..iterations as usize {
        w.step(std::slice::from_ref(&commands[i % commands.len()]));
    }
    iterations as f64 / t.elapsed().as_secs_f64()
}

/// Frames of a world + `full` controller run, to replay to controllers.
pub fn record_frames(env: &Environment, iterations: u64) -> Vec<SensorFrame> {
    let brain = Conar::new(ConarParams::for_variant(Variant::Full), 2).expect("defaults");
    let mut session = Session::new(env, &[env.start_poses()[0].pose()], vec![brain], 2)
        .expect("start pose is free")
        .without_log();
    let mut frames = Vec::with_capacity(iterations as usize);
    for _ in 0..iterations {
        frames.push(session.world().frames()[0].clone());
        session
            .step()
            .expect("an in-process controller never ends a run");
    }
    frames
}

/// Controller steps per second of `variant` on `frames` (replayed cyclically).
pub fn controller_only(variant: Variant, frames: &[SensorFrame], iterations: u64) -> f64 {
    controller_only_with(ConarParams::for_variant(variant), frames, iterations)
}

/// `full` with each extension on, and with all three: the parameter sets the bench times.
pub fn extension_params() -> Vec<(String, ConarParams)> {
    let on = |set: fn(&mut conar::params::ExtensionParams)| {
        let mut p = ConarParams::full();
        set(&mut p.extensions);
        p
    };
    vec![
        ("full".into(), ConarParams::full()),
        (
            "symmetric".into(),
            on(|x| x.symmetric_learning.enabled = true),
        ),
        ("memory".into(), on(|x| x.monotony_memory.enabled = true)),
        ("evolved".into(), on(|x| x.evolved_control.enabled = true)),
        (
            "all three".into(),
            on(|x| {
                x.symmetric_learning.enabled = true;
                x.monotony_memory.enabled = true;
                x.evolved_control.enabled = true;
            }),
        ),
    ]
}

/// Controller steps per second with `params` on `frames` (replayed cyclically).
pub fn controller_only_with(params: ConarParams, frames: &[SensorFrame], iterations: u64) -> f64 {
    let mut brain = Conar::new(params, 3).expect("valid parameters");
    let mut sink = 0.0;
    let t = Instant::now();
    for i in 0..iterations as usize {
        sink += brain.step(&frames[i % frames.len()]).direction_deg;
    }
    let rate = iterations as f64 / t.elapsed().as_secs_f64();
    std::hint::black_box(sink);
    rate
}

/// The environment's first start pose plus `robots − 1` random free poses (seeded), each
/// accepted by [`World::new`].
pub fn random_poses(env: &Environment, robots: usize, seed: u64) -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut poses = vec![env.start_poses()[0].pose()];
    let [w, h] = env.size();
    let r = env.robot_params().radius;
    let mut tries = 0;
    while poses.len() < robots {
        tries += 1;
        assert!(tries < 1_000_000, "no room for {robots} robots");
        let p = Pose::new(
            rng.random_range(r..w - r),
            rng.random_range(r..h - r),
            rng.random_range(0.0..360.0),
        );
        // The same pose must also be clear of the others by a little, or the robots start
        // pressed together.
        if poses
            .iter()
            .any(|q| (q.position() - p.position()).length() < 2.0 * r + 1.0)
        {
            continue;
        }
        poses.push(p);
        if World::new(env, &poses, 0).is_err() {
            poses.pop();
        }
    }
    poses
}

/// The session the whole-loop figures step: in-process `full` controllers, as the batch runner
/// runs them.
pub type LoopSession = Session<Vec<Conar>>;

/// A world of `robots` robots (see [`random_poses`]) with one `full` controller each.
pub fn loop_setup(env: &Environment, robots: usize) -> LoopSession {
    let poses = random_poses(env, robots, 7);
    let brains = (0..robots)
        .map(|i| Conar::new(ConarParams::for_variant(Variant::Full), 100 + i as u64).unwrap())
        .collect();
    Session::new(env, &poses, brains, 7).expect("poses were checked")
}

/// Runs `iterations` of the lockstep loop (every controller answers its frame, then the world
/// steps), as the batch runner does.
pub fn run_loop(session: &mut LoopSession, iterations: u64) {
    for _ in 0..iterations {
        session
            .step()
            .expect("in-process controllers never end a run");
    }
}

/// Robot-iterations per second of world + `full` controllers with `robots` robots in one world.
pub fn whole_loop(env: &Environment, robots: usize, robot_iterations: u64) -> f64 {
    let mut session = loop_setup(env, robots);
    let iterations = (robot_iterations / robots as u64).max(10);
    let t = Instant::now();
    run_loop(&mut session, iterations);
    (iterations * robots as u64) as f64 / t.elapsed().as_secs_f64()
}

/// Wall time in seconds of one run of `iterations` iterations, 1 robot, `full` controller.
pub fn full_run(env: &Environment, iterations: u64) -> f64 {
    let t = Instant::now();
    let mut session = loop_setup(env, 1);
    run_loop(&mut session, iterations);
    t.elapsed().as_secs_f64()
}

/// Loads `name.toml` from `dir`.
pub fn load_env(dir: &Path, name: &str) -> Result<Environment, String> {
    let path = dir.join(format!("{name}.toml"));
    Environment::load(&path).map_err(|e| format!("{}: {e}", path.display()))
}

/// The host name, the short commit the bench was built from (if `git` answered at the build)
/// and the number of cores.
pub fn machine() -> (String, Option<String>, usize) {
    let name = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .or_else(|_| std::env::var("HOSTNAME"))
        .unwrap_or_else(|_| "unknown".into());
    let commit = option_env!("SINAR_BENCH_COMMIT").map(str::to_string);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (name, commit, cores)
}

/// Every figure of `sinar bench` for `simple`, `diverse` and `maze` in `dir`.
pub fn run(dir: &Path, budget: Budget, smoke: bool) -> Result<Report, String> {
    let (machine, commit, cores) = machine();
    let mut environments = Vec::new();
    for name in ["simple", "diverse", "maze"] {
        let env = load_env(dir, name)?;
        let edges = edge_count(&World::new(&env, &[env.start_poses()[0].pose()], 0).unwrap());
        let world = repeat(budget.repeats, || world_only(&env, budget.iterations));
        let frames = record_frames(&env, budget.iterations.min(20_000));
        let controller = Variant::ALL
            .iter()
            .map(|&v| {
                let rate = repeat(budget.repeats, || {
                    controller_only(v, &frames, budget.iterations)
                });
                (v.name().to_string(), rate)
            })
            .collect();
        let loops = [1, 10, 100]
            .iter()
            .map(|&n| {
                let rate = repeat(budget.repeats, || {
                    whole_loop(&env, n, budget.robot_iterations)
                });
                (n, rate)
            })
            .collect();
        environments.push(EnvFigures {
            environment: name.into(),
            edges,
            world_iterations_per_s: world,
            controller_iterations_per_s: controller,
            loop_robot_iterations_per_s: loops,
        });
    }
    let diverse = load_env(dir, "diverse")?;
    let full_run_seconds = repeat(budget.repeats, || full_run(&diverse, budget.full_run));
    let frames = record_frames(&diverse, budget.iterations.min(20_000));
    let extension_iterations_per_s = extension_params()
        .into_iter()
        .map(|(name, params)| {
            let rate = repeat(budget.repeats, || {
                controller_only_with(params.clone(), &frames, budget.iterations)
            });
            (name, rate)
        })
        .collect();
    Ok(Report {
        machine,
        commit,
        cores,
        smoke,
        environments,
        full_run_iterations: budget.full_run,
        full_run_seconds,
        extension_iterations_per_s,
    })
}

/// The report as a plain-text table.
pub fn table(r: &Report) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "machine {} ({} cores), commit {}{}",
        r.machine,
        r.cores,
        r.commit.as_deref().unwrap_or("unknown"),
        if r.smoke {
            ", SMOKE (not a measurement)"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "{:<8} {:>6} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "env",
        "edges",
        "world it/s",
        "original",
        "punishment",
        "full",
        "loop x1",
        "loop x10",
        "loop x100"
    );
    for e in &r.environments {
        let _ = write!(
            s,
            "{:<8} {:>6} {:>12.0}",
            e.environment, e.edges, e.world_iterations_per_s
        );
        for (_, v) in &e.controller_iterations_per_s {
            let _ = write!(s, " {v:>12.0}");
        }
        for (_, v) in &e.loop_robot_iterations_per_s {
            let _ = write!(s, " {v:>12.0}");
        }
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "controller columns: controller-only it/s; loop: world + full controller, robot-it/s"
    );
    let _ = writeln!(
        s,
        "full run: {} iterations of `full` in diverse, 1 robot: {:.3} s",
        r.full_run_iterations, r.full_run_seconds
    );
    let extensions: Vec<String> = r
        .extension_iterations_per_s
        .iter()
        .map(|(name, v)| format!("{name} {v:.0}"))
        .collect();
    let _ = writeln!(
        s,
        "controller-only it/s in diverse, full with each extension: {}",
        extensions.join(", ")
    );
    s
}

/// A square room of `side` units with `obstacles` small regular octagons (8 edges each) on a
/// lattice, and a start pose in a gap of the lattice: the worlds of the edge-count scaling.
pub fn many_obstacles_env(obstacles: usize) -> Environment {
    let side = 400.0;
    let per_row = (obstacles as f64).sqrt().ceil().max(1.0) as usize;
    let spacing = side / per_row as f64;
    let mut text = format!(
        "size = [{side}, {side}]\n[[start]]\nname = \"a\"\nx = {}\ny = {}\nheading_deg = 30\n",
        spacing.min(side / 4.0),
        spacing.min(side / 4.0)
    );
    for k in 0..obstacles {
        let (i, j) = (k % per_row, k / per_row);
        let (cx, cy) = ((i as f64 + 0.5) * spacing, (j as f64 + 0.5) * spacing);
        let radius = (spacing * 0.2).min(20.0);
        text.push_str(&format!(
            "[[object]]\nshape = \"regular\"\ncentre = [{cx}, {cy}]\nradius = {radius}\nsides = 8\nrotation_deg = {}\n",
            (k * 7) % 45
        ));
    }
    Environment::from_toml_str(&text, "generated.toml").expect("generated environment is valid")
}

/// One point of a scaling curve.
#[derive(Clone, Debug, Serialize)]
pub struct ScalePoint {
    /// The quantity varied: polygon edges, rays per robot or robots in the world.
    pub x: usize,
    /// Cost of one robot's step at that `x`, nanoseconds.
    pub ns_per_robot_iteration: f64,
}

/// Cost per step against edges (world only), rays (world only, `diverse`) and robots (whole
/// loop, `diverse`).
#[derive(Clone, Debug, Serialize)]
pub struct Scaling {
    /// World-only steps against the number of polygon edges (rooms of octagons), ascending.
    pub edges: Vec<ScalePoint>,
    /// World-only steps in `diverse` against the number of rays: 17, 67, 267.
    pub rays: Vec<ScalePoint>,
    /// Whole-loop steps in `diverse` against the number of robots: 1, 10, 100.
    pub robots: Vec<ScalePoint>,
}

/// Measures the scaling curves (medians of `repeats`).
pub fn scaling(dir: &Path, iterations: u64, repeats: usize) -> Result<Scaling, String> {
    let mut edges = Vec::new();
    for n in [0, 10, 40, 125, 400, 1250] {
        let env = many_obstacles_env(n);
        let e = edge_count(&World::new(&env, &[env.start_poses()[0].pose()], 0).unwrap());
        let rate = repeat(repeats, || world_only(&env, iterations));
        edges.push(ScalePoint {
            x: e,
            ns_per_robot_iteration: 1e9 / rate,
        });
    }
    let diverse = load_env(dir, "diverse")?;
    let mut rays = Vec::new();
    for n in [17, 67, 267] {
        let mut env = diverse.clone();
        env.robot_params_mut().rays = n;
        let rate = repeat(repeats, || world_only(&env, iterations));
        rays.push(ScalePoint {
            x: n,
            ns_per_robot_iteration: 1e9 / rate,
        });
    }
    let mut robots = Vec::new();
    for n in [1, 10, 100] {
        let rate = repeat(repeats, || whole_loop(&diverse, n, iterations));
        robots.push(ScalePoint {
            x: n,
            ns_per_robot_iteration: 1e9 / rate,
        });
    }
    Ok(Scaling {
        edges,
        rays,
        robots,
    })
}
