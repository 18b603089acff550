//! The batch runner: SINAR's "sophisticated mode" (appendix B.2).
//!
//! Runs every replicate of a [`Script`] (in parallel, each replicate on one thread, so the
//! results do not depend on the number of threads), phase after phase with the same
//! controllers, and writes per run `events.csv`, `trajectory.csv`, `final.png`, `learning.png`,
//! `controller.json` (and one per phase), and `summary.json`; then the experiment's summaries.
//!
//! `summary.json` is written last: a run directory without it is unfinished, and `--resume`
//! recomputes exactly those.

use crate::atomic::write_atomic;
use crate::metrics::{EventKind, RunEvent, TrajectoryWriter, run_metrics, write_events_file};
use crate::plot::{LearningPlotOptions, write_learning_png};
use crate::script::Script;
use crate::summary::{ExperimentSummary, RunSummary};
use conar::{Conar, ConarParams, Variant};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use sinar_proto::{Command, ControllerGroup};
use sinar_render::{ContactMark, RenderOptions, Scene};
use sinar_world::{Environment, EventKind as WorldEvent, Pose, World};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// How to run an experiment.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Outputs go to `out_dir/<experiment>/`.
    pub out_dir: PathBuf,
    /// Where environment files named by scripts are looked for after the script's own folder.
    pub environments_dir: PathBuf,
    /// Replicates run at once (0: one per core).
    pub jobs: usize,
    /// Skip runs whose `summary.json` already exists.
    pub resume: bool,
    /// No progress bar.
    pub quiet: bool,
    /// Draw `final.png` and `learning.png` (tests may turn it off for speed).
    pub pictures: bool,
}

/// What a finished experiment produced.
#[derive(Debug)]
pub struct ExperimentOutcome {
    pub summary: ExperimentSummary,
    pub dir: PathBuf,
    /// Runs taken from an earlier, interrupted invocation (`--resume`).
    pub resumed: usize,
    pub wall_seconds: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Script(#[from] crate::script::ScriptError),
    #[error("{path}: {message}")]
    Environment { path: String, message: String },
    #[error("{script}: phase `{phase}`: controller parameters: {message}")]
    Params {
        script: String,
        phase: String,
        message: String,
    },
    #[error("{script}: phase `{phase}`: start pose `{pose}` is not in {environment}")]
    NoSuchPose {
        script: String,
        phase: String,
        pose: String,
        environment: String,
    },
    #[error("run {run}: {message}")]
    Run { run: String, message: String },
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("interrupted")]
    Interrupted,
}

/// Everything a replicate needs, resolved and validated once before any run starts.
struct Plan<'a> {
    script: &'a Script,
    environments: Vec<Environment>,
    params: Vec<ConarParams>,
    controllers: usize,
    dir: PathBuf,
    pictures: bool,
}

/// Set by a signal handler (or a test) to stop between iterations; finished runs stay intact.
pub static STOP: AtomicBool = AtomicBool::new(false);

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Runs every replicate of `script` and writes the summaries.
pub fn run_experiment(
    script: &Script,
    options: &RunOptions,
) -> Result<ExperimentOutcome, RunError> {
    let started = std::time::Instant::now();
    let plan = Plan::new(script, options)?;
    std::fs::create_dir_all(&plan.dir).map_err(io_error(&plan.dir))?;
    let total = script.replicates as u64 * script.total_iterations() * plan.controllers as u64;
    let bar = progress_bar(&script.name, total, options.quiet);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .build()
        .map_err(|e| RunError::Run {
            run: script.name.clone(),
            message: e.to_string(),
        })?;
    let results: Vec<Result<(RunSummary, bool), RunError>> = pool.install(|| {
        (0..script.replicates)
            .into_par_iter()
            .map(|replicate| {
                let summary_path = plan
                    .dir
                    .join(Script::run_name(replicate))
                    .join("summary.json");
                if options.resume
                    && let Ok(done) = RunSummary::read(&summary_path)
                {
                    bar.inc(script.total_iterations() * plan.controllers as u64);
                    return Ok((done, true));
                }
                plan.run_replicate(replicate, &bar).map(|s| (s, false))
            })
            .collect()
    });
    bar.finish_and_clear();
    let mut runs = Vec::with_capacity(results.len());
    let mut resumed = 0;
    for result in results {
        let (summary, was_resumed) = result?;
        resumed += usize::from(was_resumed);
        runs.push(summary);
    }
    let summary = ExperimentSummary::from_script(script, &runs);
    summary.write_all(&plan.dir).map_err(io_error(&plan.dir))?;
    Ok(ExperimentOutcome {
        summary,
        dir: plan.dir,
        resumed,
        wall_seconds: started.elapsed().as_secs_f64(),
    })
}

fn progress_bar(name: &str, total: u64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix:>12} [{bar:30}] {percent:>3}% {human_pos}/{human_len} it · {per_sec} · ETA {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix(name.to_string());
    bar
}

/// The controller variant a script names.
pub fn variant_of(script: &Script) -> Variant {
    script
        .variant
        .to_string()
        .parse()
        .expect("the script's variants are the controller's")
}

impl<'a> Plan<'a> {
    fn new(script: &'a Script, options: &RunOptions) -> Result<Self, RunError> {
        let mut environments = Vec::new();
        let mut params = Vec::new();
        let base = ConarParams::for_variant(variant_of(script));
        let source = script.source.display().to_string();
        for (index, phase) in script.phases.iter().enumerate() {
            let path = script.resolve_environment(index, &options.environments_dir)?;
            let env = Environment::load(&path).map_err(|e| RunError::Environment {
                path: path.display().to_string(),
                message: e.to_string(),
            })?;
            for pose in &phase.start_poses {
                if env.start_pose(pose).is_none() {
                    return Err(RunError::NoSuchPose {
                        script: source.clone(),
                        phase: phase.name.clone(),
                        pose: pose.clone(),
                        environment: path.display().to_string(),
                    });
                }
            }
            let p = base
                .with_overrides(&script.controller_overrides(index), "", &source)
                .map_err(|e| RunError::Params {
                    script: source.clone(),
                    phase: phase.name.clone(),
                    message: e.to_string(),
                })?;
            if p.sensors != env.robot_params().rays {
                return Err(RunError::Params {
                    script: source.clone(),
                    phase: phase.name.clone(),
                    message: format!(
                        "the controller reads {} sensors but the robots of {} have {} rays",
                        p.sensors,
                        path.display(),
                        env.robot_params().rays
                    ),
                });
            }
            environments.push(env);
            params.push(p);
        }
        Ok(Self {
            script,
            environments,
            params,
            controllers: script.controllers(),
            dir: options.out_dir.join(&script.name),
            pictures: options.pictures,
        })
    }

    /// One replicate: all phases with the same controllers, then its files.
    fn run_replicate(&self, replicate: usize, bar: &ProgressBar) -> Result<RunSummary, RunError> {
        let script = self.script;
        let run = Script::run_name(replicate);
        let dir = self.dir.join(&run);
        std::fs::create_dir_all(&dir).map_err(io_error(&dir))?;
        let run_error = |message: String| RunError::Run {
            run: format!("{}/{run}", script.name),
            message,
        };
        let mut brains = (0..self.controllers)
            .map(|i| {
                Conar::new(
                    self.params[0].clone(),
                    script.seed_for(replicate, &format!("controller/{i}")),
                )
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| run_error(e.to_string()))?;
        let mut log =
            RunLog::new(script.trajectory_stride).map_err(|e| run_error(e.to_string()))?;
        let spans = script.phase_spans();
        for (index, phase) in script.phases.iter().enumerate() {
            for brain in &mut brains {
                brain
                    .set_params(self.params[index].clone())
                    .map_err(|e| run_error(e.to_string()))?;
            }
            let offset = spans[index].first - 1;
            let env = &self.environments[index];
            let groups: Vec<Vec<usize>> = if phase.robots == 1 {
                (0..self.controllers).map(|i| vec![i]).collect()
            } else {
                vec![(0..self.controllers).collect()]
            };
            for group in groups {
                let poses: Vec<Pose> = group
                    .iter()
                    .enumerate()
                    .map(|(slot, &robot)| {
                        let name = script.start_pose(
                            index,
                            replicate,
                            if phase.robots == 1 { robot } else { slot },
                        );
                        env.start_pose(name).expect("poses were checked")
                    })
                    .collect();
                let stream = format!("world/{}/{}", phase.name, group[0]);
                let mut world = World::new(env, &poses, script.seed_for(replicate, &stream))
                    .map_err(|e| run_error(format!("phase `{}`: {e}", phase.name)))?;
                let marks_from = log.events.len();
                let trail_from = log.trail_len();
                let mut members: Vec<&mut Conar> = Vec::new();
                for (i, brain) in brains.iter_mut().enumerate() {
                    if group.contains(&i) {
                        members.push(brain);
                    }
                }
                simulate(
                    &mut world,
                    &mut members,
                    &group,
                    phase.iterations,
                    offset,
                    &mut log,
                    bar,
                )?;
                if self.pictures {
                    let suffix = if phase.robots == 1 && self.controllers > 1 {
                        format!("{}-{}", phase.name, group[0])
                    } else {
                        phase.name.clone()
                    };
                    let mut pictures = vec![dir.join(format!("final-{suffix}.png"))];
                    if index == script.reference_phase() && group[0] == 0 {
                        pictures.push(dir.join("final.png"));
                    }
                    draw_final(&world, &log, marks_from, trail_from, &group, &pictures)
                        .map_err(run_error)?;
                }
            }
            for (i, brain) in brains.iter().enumerate() {
                let name = if self.controllers > 1 {
                    format!("controller-{}-{i}.json", phase.name)
                } else {
                    format!("controller-{}.json", phase.name)
                };
                write_atomic(&dir.join(&name), brain.to_json().as_bytes())
                    .map_err(io_error(&dir))?;
            }
        }
        // controller.json: the state after the last phase (robot 0's when there are several).
        write_atomic(&dir.join("controller.json"), brains[0].to_json().as_bytes())
            .map_err(io_error(&dir))?;
        log.events.sort_by_key(|e| (e.iteration, e.robot));
        let events_path = dir.join("events.csv");
        write_events_file(&events_path, &log.events).map_err(io_error(&events_path))?;
        let trajectory_path = dir.join("trajectory.csv");
        let trajectory = log
            .trajectory
            .finish()
            .map_err(io_error(&trajectory_path))?;
        write_atomic(&trajectory_path, &trajectory).map_err(io_error(&trajectory_path))?;
        if self.pictures {
            self.draw_learning(&dir, &log.events)?;
        }
        let summary = RunSummary {
            experiment: script.name.clone(),
            run: run.clone(),
            replicate,
            seed: script.seed_for(replicate, "controller/0"),
            phases: run_metrics(&log.events, &spans, self.controllers, &script.metrics),
        };
        let summary_path = dir.join("summary.json");
        summary
            .write(&summary_path)
            .map_err(io_error(&summary_path))?;
        Ok(summary)
    }

    fn draw_learning(&self, dir: &Path, events: &[RunEvent]) -> Result<(), RunError> {
        let script = self.script;
        let spans = script.phase_spans();
        let last = spans.last().expect("a script has phases").last;
        let mut options = LearningPlotOptions::new(
            format!(
                "{} ({}) {}",
                script.name,
                script.variant,
                dir.file_name().unwrap_or_default().to_string_lossy()
            ),
            1,
            last,
            self.controllers,
        );
        options.phase_starts = spans
            .iter()
            .skip(1)
            .map(|s| (s.first, s.name.clone()))
            .collect();
        let path = dir.join("learning.png");
        write_learning_png(&path, events, &options).map_err(|e| RunError::Run {
            run: dir.display().to_string(),
            message: e.to_string(),
        })?;
        if spans.len() > 1 {
            for span in &spans {
                let mut options = options.clone();
                options.first_iteration = span.first;
                options.last_iteration = span.last;
                options.phase_starts.clear();
                options.title = format!("{}: phase {}", options.title, span.name);
                let inside: Vec<RunEvent> = events
                    .iter()
                    .filter(|e| span.contains(e.iteration))
                    .cloned()
                    .collect();
                let path = dir.join(format!("learning-{}.png", span.name));
                write_learning_png(&path, &inside, &options).map_err(|e| RunError::Run {
                    run: dir.display().to_string(),
                    message: e.to_string(),
                })?;
            }
        }
        Ok(())
    }
}

/// Events, the trajectory file being written, and the trail of positions for pictures.
struct RunLog {
    events: Vec<RunEvent>,
    trajectory: TrajectoryWriter<Vec<u8>>,
    /// Per robot, every `stride`-th position.
    trail: Vec<Vec<(f64, f64)>>,
}

impl RunLog {
    fn new(stride: u64) -> std::io::Result<Self> {
        Ok(Self {
            events: Vec::new(),
            trajectory: TrajectoryWriter::new(Vec::new(), stride)?,
            trail: Vec::new(),
        })
    }

    fn trail_len(&self) -> Vec<usize> {
        self.trail.iter().map(Vec::len).collect()
    }

    fn record_position(&mut self, iteration: u64, robot: usize, pose: Pose) -> std::io::Result<()> {
        if self.trajectory.keeps(iteration) {
            self.trajectory
                .record(iteration, robot, pose.x, pose.y, pose.heading_deg)?;
            if self.trail.len() <= robot {
                self.trail.resize_with(robot + 1, Vec::new);
            }
            self.trail[robot].push((pose.x, pose.y));
        }
        Ok(())
    }
}

/// The lockstep loop of the batch runner, for CONAR controllers in-process.
fn simulate(
    world: &mut World,
    brains: &mut [&mut Conar],
    robots: &[usize],
    iterations: u64,
    offset: u64,
    log: &mut RunLog,
    bar: &ProgressBar,
) -> Result<(), RunError> {
    lockstep(world, brains, robots, iterations, offset, log, bar, &|| {
        false
    })
    .map(|_| ())
}

/// The lockstep loop: every controller answers its robot's frame, then the world steps.
/// `robots[slot]` is the run-wide robot index of the world's robot `slot`.
///
/// Generic over [`ControllerGroup`] so that in-process brains (a slice, stepped one after
/// another) and remote ones (`sinar serve`'s group, which sends every frame before it awaits
/// any command) run exactly the same loop. `abort` is asked after the controllers answered and
/// before the world steps: when it says yes the iteration is not made (a remote controller
/// failed and the run is to end), and the number of iterations completed is returned.
#[allow(clippy::too_many_arguments)]
fn lockstep<G: ControllerGroup + ?Sized>(
    world: &mut World,
    brains: &mut G,
    robots: &[usize],
    iterations: u64,
    offset: u64,
    log: &mut RunLog,
    bar: &ProgressBar,
    abort: &dyn Fn() -> bool,
) -> Result<u64, RunError> {
    let io = |e: std::io::Error| RunError::Run {
        run: "trajectory".into(),
        message: e.to_string(),
    };
    let mut commands = vec![Command::default(); brains.robots()];
    world.observe();
    for (slot, &robot) in robots.iter().enumerate() {
        log.record_position(offset, robot, world.robots()[slot].pose)
            .map_err(io)?;
    }
    const CHUNK: u64 = 4096;
    for n in 1..=iterations {
        brains.step_all(world.frames(), &mut commands);
        if abort() {
            bar.inc((n - 1) % CHUNK * brains.robots() as u64);
            return Ok(n - 1);
        }
        world.step(&commands);
        let iteration = offset + n;
        for event in world.events() {
            let kind = match event.kind {
                WorldEvent::RepulsiveContact { sensor: Some(_) } => EventKind::Repulsive,
                WorldEvent::RepulsiveContact { sensor: None } => EventKind::Rear,
                WorldEvent::AttractiveContact { .. } => EventKind::Attractive,
                WorldEvent::Capture => EventKind::Capture,
            };
            log.events.push(RunEvent {
                iteration,
                robot: robots[event.robot],
                kind,
                x: event.position.0,
                y: event.position.1,
            });
        }
        for (slot, command) in commands.iter().enumerate() {
            let pose = world.robots()[slot].pose;
            if command.monotony {
                log.events.push(RunEvent {
                    iteration,
                    robot: robots[slot],
                    kind: EventKind::Monotony,
                    x: pose.x,
                    y: pose.y,
                });
            }
            log.record_position(iteration, robots[slot], pose)
                .map_err(io)?;
        }
        if n % CHUNK == 0 {
            bar.inc(CHUNK * brains.robots() as u64);
            if STOP.load(Ordering::Relaxed) {
                return Err(RunError::Interrupted);
            }
        }
    }
    bar.inc((iterations % CHUNK) * brains.robots() as u64);
    Ok(iterations)
}

/// `final.png`: the world at the last iteration with this phase's trajectory and contact marks,
/// rendered once and written (atomically) to each of `paths`.
fn draw_final(
    world: &World,
    log: &RunLog,
    marks_from: usize,
    trail_from: Vec<usize>,
    robots: &[usize],
    paths: &[PathBuf],
) -> Result<(), String> {
    let mut scene = Scene::for_world(world, RenderOptions::default()).map_err(|e| e.to_string())?;
    scene.draw_world(world);
    for &robot in robots {
        let start = trail_from.get(robot).copied().unwrap_or(0);
        if let Some(trail) = log.trail.get(robot) {
            scene.draw_trajectory(&trail[start..]);
        }
    }
    let marks: Vec<(f64, f64, ContactMark)> = log.events[marks_from..]
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Repulsive | EventKind::Rear => Some((e.x, e.y, ContactMark::Repulsive)),
            EventKind::Attractive => Some((e.x, e.y, ContactMark::Attractive)),
            _ => None,
        })
        .collect();
    scene.draw_contacts(&marks);
    let png = scene.encode_png().map_err(|e| e.to_string())?;
    for path in paths {
        write_atomic(path, &png).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// Reads the counts of every finished run of an experiment directory, in run order.
pub fn finished_runs(dir: &Path) -> Vec<RunSummary> {
    let mut runs: Vec<RunSummary> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|entry| RunSummary::read(&entry.path().join("summary.json")).ok())
        .collect();
    runs.sort_by_key(|r| r.replicate);
    runs
}

/// One world driven by any controllers, in-process or remote, with the per-run files of
/// [`run_experiment`] (`events.csv`, `trajectory.csv`, `final.png`, `learning.png`,
/// `summary.json`) written straight into `dir`. `sinar serve` uses it: it has an environment and
/// remote controllers rather than a script and CONAR brains, but must produce the same outputs
/// through the same [`lockstep`] loop.
#[derive(Clone, Debug)]
pub struct WorldRun {
    /// `summary.json`'s experiment name.
    pub experiment: String,
    /// `summary.json`'s run name.
    pub run: String,
    /// The phase name in `summary.json` and on the pictures.
    pub phase: String,
    /// Recorded in `summary.json`.
    pub seed: u64,
    pub iterations: u64,
    /// Keep every k-th iteration in `trajectory.csv`.
    pub trajectory_stride: u64,
    pub metrics: crate::metrics::MetricConfig,
    pub dir: PathBuf,
    /// Draw `final.png` and `learning.png`.
    pub pictures: bool,
    /// Title of `learning.png`.
    pub title: String,
}

/// What [`WorldRun::run`] produced.
#[derive(Debug)]
pub struct WorldRunOutcome {
    pub summary: RunSummary,
    /// Iterations completed: fewer than asked when `abort` ended the run early.
    pub iterations: u64,
}

impl WorldRun {
    /// Runs `world` with the group's slot `slot` driving robot `slot`, then writes the files.
    /// When `abort` ends the run early, the files describe the iterations completed (and are
    /// valid).
    pub fn run<G: ControllerGroup + ?Sized>(
        &self,
        world: &mut World,
        controllers: &mut G,
        bar: &ProgressBar,
        abort: &dyn Fn() -> bool,
    ) -> Result<WorldRunOutcome, RunError> {
        let dir = &self.dir;
        std::fs::create_dir_all(dir).map_err(io_error(dir))?;
        let run_error = |message: String| RunError::Run {
            run: dir.display().to_string(),
            message,
        };
        let mut log = RunLog::new(self.trajectory_stride).map_err(|e| run_error(e.to_string()))?;
        let robots: Vec<usize> = (0..controllers.robots()).collect();
        let done = lockstep(
            world,
            controllers,
            &robots,
            self.iterations,
            0,
            &mut log,
            bar,
            abort,
        )?;
        log.events.sort_by_key(|e| (e.iteration, e.robot));
        let events_path = dir.join("events.csv");
        write_events_file(&events_path, &log.events).map_err(io_error(&events_path))?;
        // A run aborted before its first iteration still gets a (one-iteration, empty) span.
        let spans = crate::metrics::PhaseSpan::sequence([(self.phase.as_str(), done.max(1))]);
        if self.pictures {
            draw_final(
                world,
                &log,
                0,
                Vec::new(),
                &robots,
                &[dir.join("final.png")],
            )
            .map_err(run_error)?;
            let options =
                LearningPlotOptions::new(self.title.clone(), 1, done.max(1), robots.len());
            write_learning_png(&dir.join("learning.png"), &log.events, &options)
                .map_err(|e| run_error(e.to_string()))?;
        }
        let trajectory_path = dir.join("trajectory.csv");
        let trajectory = log
            .trajectory
            .finish()
            .map_err(io_error(&trajectory_path))?;
        write_atomic(&trajectory_path, &trajectory).map_err(io_error(&trajectory_path))?;
        let summary = RunSummary {
            experiment: self.experiment.clone(),
            run: self.run.clone(),
            replicate: 0,
            seed: self.seed,
            phases: run_metrics(&log.events, &spans, robots.len(), &self.metrics),
        };
        let summary_path = dir.join("summary.json");
        summary
            .write(&summary_path)
            .map_err(io_error(&summary_path))?;
        Ok(WorldRunOutcome {
            summary,
            iterations: done,
        })
    }
}
