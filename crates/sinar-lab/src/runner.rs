//! The batch runner: SINAR's "sophisticated mode" (appendix B.2).
//!
//! Runs every replicate of a [`Script`] (in parallel, each replicate on one thread, so the
//! results do not depend on the number of threads), phase after phase with the same
//! controllers, and writes per run `events.csv`, `trajectory.csv`, `final.png`, `learning.png`,
//! `controller.json` (and one per phase), and `summary.json`; then the experiment's summaries.
//!
//! `summary.json` is written last: a run directory without it is unfinished, and `--resume`
//! recomputes exactly those. Just before it, `settings.json` records what made the run
//! ([`RunSettings`]); `--resume` keeps a finished run only if this invocation would make it
//! with the same settings, and otherwise refuses before running anything.

use crate::atomic::write_atomic;
use crate::learning_plot::{LearningPlotOptions, write_learning_png};
use crate::metrics::{TrajectoryWriter, run_metrics, write_events_file};
use crate::probe::{FiringProbe, PhaseRecord, phase_diagnostics};
use crate::progress::{self, Counting};
use crate::settings::{RunSettings, SETTINGS_FILE};
use crate::summary::{ExperimentSummary, RunSummary};
use conar::{Conar, Diagnostics};
use indicatif::ProgressBar;
use rayon::prelude::*;
use sensorimotor::ControllerGroup;
use sinar_render::{ContactMark, RenderOptions, Scene};
use sinar_script::plan::{PlanError, ScriptPlan};
use sinar_script::script::{Phase, Script};
use sinar_session::{ControllersEndedRun, Session};
use sinar_session::{EventKind, RunEvent};
use sinar_world::{Pose, World};
use std::collections::BTreeMap;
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
    /// Keep the runs an earlier invocation finished (those with a `summary.json`), after
    /// checking that they were made with this invocation's settings ([`RunSettings`]).
    pub resume: bool,
    /// No progress bar.
    pub quiet: bool,
    /// Draw `final.png` and `learning.png` (tests may turn it off for speed).
    pub pictures: bool,
}

/// What a finished experiment produced.
#[derive(Debug)]
pub struct ExperimentOutcome {
    /// The experiment's summary over every replicate, as written to `summary.json`.
    pub summary: ExperimentSummary,
    /// The experiment's output folder, `out_dir/<experiment>/`.
    pub dir: PathBuf,
    /// Runs taken from an earlier, interrupted invocation (`--resume`).
    pub resumed: usize,
    /// Wall time of the whole invocation, seconds.
    pub wall_seconds: f64,
}

/// Why an experiment (or a batch of them) could not be run to the end.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The script cannot be run: an environment, a start pose or parameters are wrong.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A run, or a step of the batch around it, failed.
    #[error("run {run}: {message}")]
    Run {
        /// What failed: a run, an experiment or a room family.
        run: String,
        /// Why.
        message: String,
    },
    /// An output file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error of the read or the write.
        #[source]
        source: std::io::Error,
    },
    /// [`STOP`] was set: the runs stopped between iterations; finished runs are intact.
    #[error("interrupted")]
    Interrupted,
    /// `--resume` found a finished run made with other settings.
    #[error("{0}")]
    Mismatch(String),
}

impl From<sinar_script::script::ScriptError> for RunError {
    fn from(e: sinar_script::script::ScriptError) -> Self {
        RunError::Plan(e.into())
    }
}

/// Everything a replicate needs, resolved and validated once before any run starts.
struct PreparedScript {
    plan: ScriptPlan,
    dir: PathBuf,
    pictures: bool,
    /// The bytes of each phase's environment file, for [`RunSettings`].
    environments: Vec<Vec<u8>>,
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
    let all: Vec<usize> = (0..script.replicates).collect();
    let results = run_replicates(script, options, &all)?;
    let resumed = results
        .iter()
        .filter(|(_, was_resumed)| *was_resumed)
        .count();
    let runs: Vec<RunSummary> = results.into_iter().map(|(summary, _)| summary).collect();
    let dir = options.out_dir.join(&script.name);
    let summary = ExperimentSummary::from_script(script, &runs);
    summary.write_all(&dir).map_err(io_error(&dir))?;
    Ok(ExperimentOutcome {
        summary,
        dir,
        resumed,
        wall_seconds: started.elapsed().as_secs_f64(),
    })
}

/// Checks everything a run of `script` needs (environments, start poses, controller parameters
/// and sensor counts) without running it, so a batch of experiments can fail before the first.
pub fn check_experiment(script: &Script, options: &RunOptions) -> Result<(), RunError> {
    PreparedScript::new(script, options).map(|_| ())
}

/// The summary of replicate `replicate` of `script` if an earlier invocation finished it in
/// `options.out_dir` (`None` if not), as `--resume` keeps it: a run made with other settings
/// than `script` and `options` would make it with is refused ([`RunError::Mismatch`]).
pub fn kept_run(
    script: &Script,
    options: &RunOptions,
    replicate: usize,
) -> Result<Option<RunSummary>, RunError> {
    PreparedScript::new(script, options)?.kept_run(replicate)
}

/// Runs the listed replicates of `script` in parallel (each on one thread) into
/// `out_dir/<experiment>/run-NNN/`, and returns their summaries in the order listed, each with
/// whether it was taken from an earlier invocation (`resume`). Writes no experiment summary: a
/// sweep's shard runs a slice of the replicates this way.
pub fn run_replicates(
    script: &Script,
    options: &RunOptions,
    replicates: &[usize],
) -> Result<Vec<(RunSummary, bool)>, RunError> {
    let plan = PreparedScript::new(script, options)?;
    let kept: Vec<Option<RunSummary>> = replicates
        .iter()
        .map(|&replicate| {
            if options.resume {
                plan.kept_run(replicate)
            } else {
                Ok(None)
            }
        })
        .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(&plan.dir).map_err(io_error(&plan.dir))?;
    let per_run = script
        .total_iterations()
        .saturating_mul(plan.plan.controllers() as u64);
    let bar = progress::bar(
        &script.name,
        (replicates.len() as u64).saturating_mul(per_run),
        Counting::Iterations,
        options.quiet,
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .build()
        .map_err(|e| RunError::Run {
            run: script.name.clone(),
            message: e.to_string(),
        })?;
    let results: Vec<Result<(RunSummary, bool), RunError>> = pool.install(|| {
        replicates
            .par_iter()
            .zip(kept)
            .map(|(&replicate, kept)| {
                if let Some(done) = kept {
                    bar.inc(per_run);
                    return Ok((done, true));
                }
                plan.run_replicate(replicate, &bar).map(|s| (s, false))
            })
            .collect()
    });
    bar.finish_and_clear();
    results.into_iter().collect()
}

impl PreparedScript {
    fn new(script: &Script, options: &RunOptions) -> Result<Self, RunError> {
        let plan = ScriptPlan::new(script, &options.environments_dir)?;
        let environments = (0..script.phases.len())
            .map(|phase| {
                let path = script.resolve_environment(phase, &options.environments_dir)?;
                std::fs::read(&path).map_err(io_error(&path))
            })
            .collect::<Result<_, RunError>>()?;
        Ok(Self {
            plan,
            dir: options.out_dir.join(&script.name),
            pictures: options.pictures,
            environments,
        })
    }

    fn settings(&self, replicate: usize) -> RunSettings {
        RunSettings::new(self.plan.script(), &self.environments, replicate)
    }

    /// The summary of replicate `replicate` if an earlier invocation finished it (`None` if
    /// not), refusing a run made with other settings than this invocation's.
    fn kept_run(&self, replicate: usize) -> Result<Option<RunSummary>, RunError> {
        let dir = self.dir.join(Script::run_name(replicate));
        let Ok(summary) = RunSummary::read(&dir.join("summary.json")) else {
            return Ok(None);
        };
        let refuse = |why: String| {
            RunError::Mismatch(format!(
                "{}: cannot resume: {why}; resuming would mix runs of different settings in one \
                 experiment. Run into a new folder (another -o), or remove {} to start again",
                dir.display(),
                self.dir.display()
            ))
        };
        let settings = dir.join(SETTINGS_FILE);
        let difference = if settings.is_file() {
            RunSettings::read(&settings)
                .map_err(refuse)?
                .first_difference(&self.settings(replicate))
        } else {
            self.legacy_difference(&summary, replicate)
        };
        match difference {
            None => Ok(Some(summary)),
            Some(difference) => Err(refuse(format!("it differs in {difference}"))),
        }
    }

    /// For a run made before runs recorded their settings (no `settings.json`): the first
    /// difference in what its `summary.json` does record (experiment, replicate, seed, each
    /// phase's name and iterations), the rest being beyond checking.
    fn legacy_difference(&self, kept: &RunSummary, replicate: usize) -> Option<String> {
        let script = self.plan.script();
        let seed = self.plan.seeds(replicate).controller(0);
        let differs = |what: &str, kept: String, now: String| {
            (kept != now).then(|| format!("{what}: {kept} in the kept run, {now} now"))
        };
        let spans = script.phase_spans();
        differs("experiment", kept.experiment.clone(), script.name.clone())
            .or_else(|| {
                differs(
                    "replicate",
                    kept.replicate.to_string(),
                    replicate.to_string(),
                )
            })
            .or_else(|| {
                differs(
                    "seed of controller 0",
                    kept.seed.to_string(),
                    seed.to_string(),
                )
            })
            .or_else(|| {
                differs(
                    "phases",
                    kept.phases.len().to_string(),
                    spans.len().to_string(),
                )
            })
            .or_else(|| {
                kept.phases.iter().zip(&spans).find_map(|(kept, span)| {
                    differs(
                        "phase name",
                        format!("`{}`", kept.phase),
                        format!("`{}`", span.name),
                    )
                    .or_else(|| {
                        differs(
                            &format!("iterations of phase `{}`", span.name),
                            (kept.last_iteration + 1)
                                .saturating_sub(kept.first_iteration)
                                .to_string(),
                            (span.last + 1 - span.first).to_string(),
                        )
                    })
                })
            })
    }

    /// One replicate: all phases with the same controllers, then its files.
    fn run_replicate(&self, replicate: usize, bar: &ProgressBar) -> Result<RunSummary, RunError> {
        let run = ReplicateRun::new(self, replicate, bar)?;
        let script = self.plan.script();
        let mut brains = (0..self.plan.controllers())
            .map(|i| self.plan.new_controller(0, replicate, i))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| run.error(e.to_string()))?;
        let mut log =
            RunLog::new(script.trajectory_stride).map_err(|e| run.error(e.to_string()))?;
        let mut diagnostics = Vec::with_capacity(script.phases.len());
        for (index, phase) in script.phases.iter().enumerate() {
            diagnostics.push(run.run_phase(index, phase, &mut brains, &mut log)?);
            run.write_phase_controllers(phase, &brains)?;
        }
        let events = run.write_records(&brains[0], log)?;
        if self.pictures {
            self.draw_learning(&run.dir, &events)?;
        }
        run.write_summary(&events, diagnostics)
    }

    fn draw_learning(&self, dir: &Path, events: &[RunEvent]) -> Result<(), RunError> {
        let script = self.plan.script();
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
            self.plan.controllers(),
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

/// One replicate being run: its folder `run-NNN`, and the progress bar its iterations count on.
struct ReplicateRun<'a> {
    prepared: &'a PreparedScript,
    replicate: usize,
    run: String,
    dir: PathBuf,
    bar: &'a ProgressBar,
}

impl<'a> ReplicateRun<'a> {
    /// Replicate `replicate` of `prepared`, its folder created.
    fn new(
        prepared: &'a PreparedScript,
        replicate: usize,
        bar: &'a ProgressBar,
    ) -> Result<Self, RunError> {
        let run = Script::run_name(replicate);
        let dir = prepared.dir.join(&run);
        std::fs::create_dir_all(&dir).map_err(io_error(&dir))?;
        Ok(Self {
            prepared,
            replicate,
            run,
            dir,
            bar,
        })
    }

    /// A failure of this run, named by the experiment and the run.
    fn error(&self, message: String) -> RunError {
        RunError::Run {
            run: format!("{}/{}", self.prepared.plan.script().name, self.run),
            message,
        }
    }

    /// Phase `index`: the phase's parameters given to every controller, then each group of
    /// robots that shares a world run in a session of its own, one group after the other.
    /// Returns the phase's controller diagnostics, pooled over the robots.
    fn run_phase(
        &self,
        index: usize,
        phase: &Phase,
        brains: &mut [Conar],
        log: &mut RunLog,
    ) -> Result<BTreeMap<String, f64>, RunError> {
        let plan = &self.prepared.plan;
        for brain in brains.iter_mut() {
            brain
                .set_params(plan.params(index).clone())
                .map_err(|e| self.error(e.to_string()))?;
        }
        let starts: Vec<Diagnostics> = brains.iter().map(|b| b.diagnostics().clone()).collect();
        let mut probes = vec![FiringProbe::default(); brains.len()];
        for group in plan.groups(index) {
            self.run_group(index, phase, &group, brains, &mut probes, log)?;
        }
        let records: Vec<PhaseRecord> = (0..brains.len())
            .map(|i| PhaseRecord {
                start: &starts[i],
                end: &brains[i],
                probe: &probes[i],
            })
            .collect();
        Ok(phase_diagnostics(&records))
    }

    /// The robots of `group` in one world of phase `index` for the phase's iterations, their
    /// firings watched by `probes`, their steps and events kept in `log`; then the picture of
    /// that world as the phase ends.
    fn run_group(
        &self,
        index: usize,
        phase: &Phase,
        group: &[usize],
        brains: &mut [Conar],
        probes: &mut [FiringProbe],
        log: &mut RunLog,
    ) -> Result<(), RunError> {
        let members: Vec<&mut Conar> = brains
            .iter_mut()
            .enumerate()
            .filter(|(i, _)| group.contains(i))
            .map(|(_, brain)| brain)
            .collect();
        let mut session = self
            .prepared
            .plan
            .session(index, self.replicate, group, members)
            .map_err(|e| self.error(format!("phase `{}`: {e}", phase.name)))?;
        let marks_from = log.events.len();
        let trail_from = log.trail_len();
        let mut observer = Probes {
            probes,
            robots: group,
        };
        drive(&mut session, phase.iterations, log, self.bar, &mut observer)?;
        if self.prepared.pictures {
            let pictures = self.final_pictures(index, phase, group);
            draw_final(
                session.world(),
                log,
                marks_from,
                trail_from,
                group,
                &pictures,
            )
            .map_err(|e| self.error(e))?;
        }
        Ok(())
    }

    /// Where the picture of `group`'s world at the end of phase `index` goes: `final-PHASE.png`
    /// (`final-PHASE-I.png` when each of several robots has a world of its own), and
    /// `final.png` too for robot 0 in the reference phase.
    fn final_pictures(&self, index: usize, phase: &Phase, group: &[usize]) -> Vec<PathBuf> {
        let plan = &self.prepared.plan;
        let suffix = if phase.robots == 1 && plan.controllers() > 1 {
            format!("{}-{}", phase.name, group[0])
        } else {
            phase.name.clone()
        };
        let mut pictures = vec![self.dir.join(format!("final-{suffix}.png"))];
        if index == plan.script().reference_phase() && group[0] == 0 {
            pictures.push(self.dir.join("final.png"));
        }
        pictures
    }

    /// Each controller as `phase` ends: `controller-PHASE.json`, or `controller-PHASE-I.json`
    /// for robot I when there are several.
    fn write_phase_controllers(&self, phase: &Phase, brains: &[Conar]) -> Result<(), RunError> {
        for (i, brain) in brains.iter().enumerate() {
            let name = if brains.len() > 1 {
                format!("controller-{}-{i}.json", phase.name)
            } else {
                format!("controller-{}.json", phase.name)
            };
            write_atomic(&self.dir.join(&name), brain.to_json().as_bytes())
                .map_err(io_error(&self.dir))?;
        }
        Ok(())
    }

    /// `controller.json` (the `last` state, robot 0's when there are several), the events in
    /// order of iteration and robot, and the trajectory; returns the events so ordered.
    fn write_records(&self, last: &Conar, log: RunLog) -> Result<Vec<RunEvent>, RunError> {
        write_atomic(&self.dir.join("controller.json"), last.to_json().as_bytes())
            .map_err(io_error(&self.dir))?;
        let RunLog {
            mut events,
            trajectory,
            ..
        } = log;
        events.sort_by_key(|e| (e.iteration, e.robot));
        let events_path = self.dir.join("events.csv");
        write_events_file(&events_path, &events).map_err(io_error(&events_path))?;
        let trajectory_path = self.dir.join("trajectory.csv");
        let trajectory = trajectory.finish().map_err(io_error(&trajectory_path))?;
        write_atomic(&trajectory_path, &trajectory).map_err(io_error(&trajectory_path))?;
        Ok(events)
    }

    /// The run's metrics per phase, with the phases' controller `diagnostics`; writes
    /// `settings.json`, then `summary.json`, last, as the mark of a finished run.
    fn write_summary(
        &self,
        events: &[RunEvent],
        diagnostics: Vec<BTreeMap<String, f64>>,
    ) -> Result<RunSummary, RunError> {
        let plan = &self.prepared.plan;
        let script = plan.script();
        let mut summary = RunSummary {
            experiment: script.name.clone(),
            run: self.run.clone(),
            replicate: self.replicate,
            seed: plan.seeds(self.replicate).controller(0),
            phases: run_metrics(
                events,
                &script.phase_spans(),
                plan.controllers(),
                &script.metrics,
            ),
        };
        for (phase, figures) in summary.phases.iter_mut().zip(diagnostics) {
            phase.diagnostics = figures;
        }
        let settings_path = self.dir.join(SETTINGS_FILE);
        write_atomic(
            &settings_path,
            self.prepared.settings(self.replicate).to_json().as_bytes(),
        )
        .map_err(io_error(&settings_path))?;
        let summary_path = self.dir.join("summary.json");
        summary
            .write(&summary_path)
            .map_err(io_error(&summary_path))?;
        Ok(summary)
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

    /// The positions of the session's robots at its current iteration.
    fn record_positions<C>(&mut self, session: &Session<C>) -> std::io::Result<()> {
        let iteration = session.iteration();
        for (slot, robot) in session.world().robots().iter().enumerate() {
            self.record_position(iteration, session.robot_id(slot), robot.pose)?;
        }
        Ok(())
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

/// Watches a session's steps: the run diagnostics of in-process controllers.
trait StepObserver<C> {
    fn before_step(&mut self, _session: &Session<C>) {}
    fn after_step(&mut self, _session: &Session<C>) {}
}

/// Remote controllers are not looked into.
impl<C> StepObserver<C> for () {}

/// The firing probes of a session's CONAR controllers; `robots[slot]` is the run-wide robot of
/// the session's robot `slot`, and so the index of its probe.
struct Probes<'a> {
    probes: &'a mut [FiringProbe],
    robots: &'a [usize],
}

impl StepObserver<Vec<&mut Conar>> for Probes<'_> {
    fn before_step(&mut self, session: &Session<Vec<&mut Conar>>) {
        for (slot, &robot) in self.robots.iter().enumerate() {
            self.probes[robot].before_step(session.world(), slot);
        }
    }

    fn after_step(&mut self, session: &Session<Vec<&mut Conar>>) {
        for (slot, &robot) in self.robots.iter().enumerate() {
            let brain: &Conar = session.controllers()[slot];
            self.probes[robot].after_step(session.world(), slot, brain);
        }
    }
}

/// Steps `session` `iterations` times, recording its robots' positions and, at the end, its
/// events into `log`. Returns the iterations made: fewer when the controllers ended the run.
fn drive<C: ControllerGroup>(
    session: &mut Session<C>,
    iterations: u64,
    log: &mut RunLog,
    bar: &ProgressBar,
    observer: &mut impl StepObserver<C>,
) -> Result<u64, RunError> {
    let robots = session.robot_ids().len() as u64;
    let made = record_steps(session, iterations, log, bar, observer);
    log.events.append(&mut session.take_log());
    let made = made?;
    bar.inc((made % PROGRESS_CHUNK) * robots);
    Ok(made)
}

/// Iterations between two progress updates (and checks of [`STOP`]).
const PROGRESS_CHUNK: u64 = 4096;

fn record_steps<C: ControllerGroup>(
    session: &mut Session<C>,
    iterations: u64,
    log: &mut RunLog,
    bar: &ProgressBar,
    observer: &mut impl StepObserver<C>,
) -> Result<u64, RunError> {
    let io = |e: std::io::Error| RunError::Run {
        run: "trajectory".into(),
        message: e.to_string(),
    };
    let robots = session.robot_ids().len() as u64;
    log.record_positions(session).map_err(io)?;
    for n in 1..=iterations {
        observer.before_step(session);
        if let Err(ControllersEndedRun) = session.step() {
            return Ok(n - 1);
        }
        observer.after_step(session);
        log.record_positions(session).map_err(io)?;
        if n % PROGRESS_CHUNK == 0 {
            bar.inc(PROGRESS_CHUNK * robots);
            if STOP.load(Ordering::Relaxed) {
                return Err(RunError::Interrupted);
            }
        }
    }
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

/// One session driven by any controllers, in-process or remote, with the per-run files of
/// [`run_experiment`] (`events.csv`, `trajectory.csv`, `final.png`, `learning.png`,
/// `summary.json`) written straight into `dir`. `sinar serve` uses it: it has an environment and
/// remote controllers rather than a script and CONAR brains, but must produce the same outputs
/// from the same [`Session`].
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
    /// Iterations to step the session.
    pub iterations: u64,
    /// Keep every k-th iteration in `trajectory.csv`.
    pub trajectory_stride: u64,
    /// How the metrics are counted.
    pub metrics: sinar_script::MetricConfig,
    /// The folder the run's files are written to.
    pub dir: PathBuf,
    /// Draw `final.png` and `learning.png`.
    pub pictures: bool,
    /// Title of `learning.png`.
    pub title: String,
}

/// What [`WorldRun::run`] produced.
#[derive(Debug)]
pub struct WorldRunOutcome {
    /// The run's summary, as written to `summary.json`.
    pub summary: RunSummary,
    /// Iterations completed: fewer than asked when the controllers ended the run early.
    pub iterations: u64,
}

impl WorldRun {
    /// Steps `session` for [`WorldRun::iterations`], then writes the files. When the controllers
    /// end the run early, the files describe the iterations completed (and are valid).
    pub fn run<C: ControllerGroup>(
        &self,
        session: &mut Session<C>,
        bar: &ProgressBar,
    ) -> Result<WorldRunOutcome, RunError> {
        let dir = &self.dir;
        std::fs::create_dir_all(dir).map_err(io_error(dir))?;
        let run_error = |message: String| RunError::Run {
            run: dir.display().to_string(),
            message,
        };
        let mut log = RunLog::new(self.trajectory_stride).map_err(|e| run_error(e.to_string()))?;
        let robots = session.robot_ids().to_vec();
        let done = drive(session, self.iterations, &mut log, bar, &mut ())?;
        log.events.sort_by_key(|e| (e.iteration, e.robot));
        let events_path = dir.join("events.csv");
        write_events_file(&events_path, &log.events).map_err(io_error(&events_path))?;
        // A run aborted before its first iteration still gets a (one-iteration, empty) span.
        let spans = sinar_script::PhaseSpan::sequence([(self.phase.as_str(), done.max(1))]);
        if self.pictures {
            draw_final(
                session.world(),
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
