//! Experiment scripts: the TOML files of `experiments/` that say what to run (the thesis's
//! "sophisticated mode" C++ script, appendix B.2, as data). See `docs/experiments.md`.
//!
//! Every error names the file, the line (and column) and the field. Fields are spelt
//! `phase[2].iterations` with 1-based array indices, as a person counts `[[phase]]` blocks.

use crate::metric::Metric;
use crate::span::{MetricConfig, PhaseSpan};
use serde::{Deserialize, Serialize};
use sinar_session::seeds::derive_seed;
use std::path::{Path, PathBuf};
use toml::Spanned;
use toml_locate::{Indices, LocatedError, Locator};

/// Which reading set of the thesis a script's controllers and worlds start from.
pub use conar::Readings;
/// Which controller of the thesis a script runs: the controller's own variants.
pub use conar::Variant;

/// How a phase's start poses are handed to replicates (and to robots within a world).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Assign {
    /// Replicate r, robot i starts at pose (r + i) mod n: poses are used equally often.
    RoundRobin,
    /// A pose drawn from the replicate's seed (stream `pose/<phase>/<robot>`).
    Random,
    /// Robot i always starts at pose i mod n, whatever the replicate.
    Fixed,
}

/// One figure of a thesis table: what it printed for one metric.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceFigure {
    /// The mean over the thesis's runs.
    pub mean: Option<f64>,
    /// The standard deviation over the thesis's runs, as printed.
    pub sd: Option<f64>,
    /// The largest value of any run.
    pub max: Option<f64>,
    /// The smallest value of any run.
    pub min: Option<f64>,
    /// Per-run values where the thesis lists them (Tables 6.6 and 6.7).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<f64>,
}

/// The thesis's figures for the table a script reproduces.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// The table's number, e.g. `"4.1"`, or a section such as `"3.7"`.
    pub table: String,
    /// The phase the figures describe; the last phase if absent.
    pub phase: Option<String>,
    /// Runs and iterations per run as the thesis states them.
    pub runs: Option<usize>,
    /// Iterations per run as the thesis states them.
    pub iterations: Option<u64>,
    /// Anything a reader of the comparison needs (e.g. "captures* are attractive contacts").
    pub notes: Option<String>,
    /// Claims made in the text, in the thesis's words, for the report's verdicts.
    #[serde(default)]
    pub claims: Vec<String>,
    /// The figure for [`Metric::Collisions`].
    pub collisions: Option<ReferenceFigure>,
    /// The figure for [`Metric::CollisionEpisodes`].
    pub collision_episodes: Option<ReferenceFigure>,
    /// The figure for [`Metric::RearContacts`].
    pub rear_contacts: Option<ReferenceFigure>,
    /// The figure for [`Metric::AttractiveContacts`].
    pub attractive_contacts: Option<ReferenceFigure>,
    /// The figure for [`Metric::Captures`].
    pub captures: Option<ReferenceFigure>,
    /// The figure for [`Metric::Monotonies`].
    pub monotonies: Option<ReferenceFigure>,
    /// Share of runs whose collisions stabilised, in [0, 1] (e.g. 0.85 for ch. 5's "in 85% of
    /// the cases").
    pub stabilised_share: Option<f64>,
    /// Share of runs whose captures continued, in [0, 1].
    pub captures_continued_share: Option<f64>,
}

impl Reference {
    /// The thesis's figure for `metric`, if the table gives one.
    pub fn figure(&self, metric: Metric) -> Option<&ReferenceFigure> {
        match metric {
            Metric::Collisions => self.collisions.as_ref(),
            Metric::CollisionEpisodes => self.collision_episodes.as_ref(),
            Metric::RearContacts => self.rear_contacts.as_ref(),
            Metric::AttractiveContacts => self.attractive_contacts.as_ref(),
            Metric::Captures => self.captures.as_ref(),
            Metric::Monotonies => self.monotonies.as_ref(),
        }
    }
}

/// One stage of a run: the same controllers, a new environment (ch. 6: train, then test).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Phase {
    /// Unique within the script; names the phase's files (`controller-<name>.json`).
    pub name: String,
    /// As written in the script; see [`Script::resolve_environment`].
    pub environment: String,
    /// Length of the phase, 1 to [`MAX_ITERATIONS`].
    pub iterations: u64,
    /// Names of start poses of the environment, at least as many as `robots`.
    pub start_poses: Vec<String>,
    /// How the start poses go to replicates and robots.
    pub assign: Assign,
    /// Robots in one world. See [`Script::controllers`] for how robots map to controllers.
    pub robots: usize,
    /// Controller parameter overrides for this phase only (e.g. `monotony.lambda_initial = 8000`).
    pub controller: toml::Table,
    /// Line of the `environment` field, for errors raised after loading.
    #[serde(skip)]
    environment_line: usize,
}

/// A validated experiment script.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Script {
    /// The file it came from (for messages, and to resolve environments).
    pub source: PathBuf,
    /// The experiment's name: its output directory, so only letters, digits, `-`, `_`, `.`.
    pub name: String,
    /// One line for people, printed at the top of `summary.md`.
    pub description: String,
    /// The experiment seed, from which every random stream of every replicate is derived
    /// ([`Script::seed_for`]).
    pub seed: u64,
    /// Runs of the whole phase sequence, 1 to [`MAX_REPLICATES`].
    pub replicates: usize,
    /// The controller of ch. 3, 4 or 5 whose parameters the overrides start from.
    pub variant: Variant,
    /// The reading set (`readings`, default `study`): the controllers' base parameters and
    /// what the environment files leave out (the robot's range and noise, target removal).
    pub readings: Readings,
    /// Controller parameter overrides for every phase, passed to the controller unchanged.
    pub controller: toml::Table,
    /// Keep every k-th iteration in `trajectory.csv`.
    pub trajectory_stride: u64,
    /// How metrics are counted (`[metrics]`: `episode_gap`, `tail_fraction`).
    pub metrics: MetricConfig,
    /// The phases, at least one, run in order by the same controllers.
    pub phases: Vec<Phase>,
    /// The thesis's figures for the reports, if the script reproduces a table.
    pub reference: Option<Reference>,
    /// The factor [`Script::scaled`] applied to the iterations (1 for the script as written):
    /// recorded with each run, so that a resume can tell runs of another scale.
    pub scale: f64,
}

/// Why a script could not be loaded or used.
#[derive(Debug, thiserror::Error)]
pub enum ScriptError {
    /// The script file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Io {
        /// The script file.
        file: PathBuf,
        /// The error of the read.
        #[source]
        source: std::io::Error,
    },
    /// The script says something wrong, at a place in it.
    #[error(transparent)]
    Invalid(#[from] LocatedError),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScript {
    name: Spanned<String>,
    #[serde(default)]
    description: String,
    seed: u64,
    replicates: Spanned<i64>,
    variant: Variant,
    #[serde(default)]
    readings: Readings,
    #[serde(default)]
    controller: toml::Table,
    trajectory_stride: Option<Spanned<i64>>,
    #[serde(default)]
    metrics: MetricConfig,
    #[serde(rename = "phase", default)]
    phases: Vec<RawPhase>,
    reference: Option<Spanned<Reference>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPhase {
    name: Spanned<String>,
    environment: Spanned<String>,
    iterations: Spanned<i64>,
    start_poses: Spanned<Vec<String>>,
    #[serde(default = "default_assign")]
    assign: Assign,
    robots: Option<Spanned<i64>>,
    #[serde(default)]
    controller: toml::Table,
}

fn default_assign() -> Assign {
    Assign::RoundRobin
}

/// Default for `trajectory_stride`.
pub const DEFAULT_TRAJECTORY_STRIDE: u64 = 10;

/// The most replicates a script may have (run folders are named `run-000` to `run-99999`).
pub const MAX_REPLICATES: usize = 100_000;

/// The most iterations a phase may last: a trillion, months at the world's fastest, and far
/// enough from `u64::MAX` that the iterations of every phase, replicate and robot add up
/// without overflow.
pub const MAX_ITERATIONS: u64 = 1_000_000_000_000;

fn is_safe_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

impl Script {
    /// Reads and validates the script at `path`.
    pub fn load(path: &Path) -> Result<Script, ScriptError> {
        let text = toml_locate::read_text(path).map_err(|source| ScriptError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        Script::from_str(&text, path)
    }

    /// Parses and validates script text; `source` names it in errors and anchors relative
    /// environment paths.
    pub fn from_str(text: &str, source: &Path) -> Result<Script, ScriptError> {
        let file = source.display().to_string();
        // `[[phase]]` blocks count from 1, as a person counts them.
        let locator = Locator::new(text, Indices::FromOne).in_file(&file);
        let raw: RawScript = toml::from_str(text).map_err(|e| locator.toml_error(&e))?;
        let name = raw.name.get_ref().clone();
        if !is_safe_name(&name) {
            return Err(locator.error_at(
                raw.name.span(),
                "name",
                format!("`{name}` must be letters, digits, `-`, `_` or `.` (it names the output directory)"),
            ));
        }
        let replicates = bounded(
            &locator,
            &raw.replicates,
            "replicates",
            MAX_REPLICATES as u64,
        )? as usize;
        let trajectory_stride = match &raw.trajectory_stride {
            Some(stride) => bounded(&locator, stride, "trajectory_stride", MAX_ITERATIONS)?,
            None => DEFAULT_TRAJECTORY_STRIDE,
        };
        check_metrics(&locator, &raw.metrics)?;
        let phases = read_phases(&locator, raw.phases)?;
        let reference = read_reference(&locator, raw.reference, &phases)?;
        Ok(Script {
            source: source.to_path_buf(),
            name,
            description: raw.description,
            seed: raw.seed,
            replicates,
            variant: raw.variant,
            readings: raw.readings,
            controller: raw.controller,
            trajectory_stride,
            metrics: raw.metrics,
            phases,
            reference,
            scale: 1.0,
        })
    }

    /// A copy with every phase shortened (or lengthened) by `factor`, at least 1 iteration each
    /// and at most [`MAX_ITERATIONS`] (`sinar reproduce --scale F`).
    pub fn scaled(&self, factor: f64) -> Script {
        let mut script = self.clone();
        for phase in &mut script.phases {
            phase.iterations =
                ((phase.iterations as f64 * factor).round() as u64).clamp(1, MAX_ITERATIONS);
        }
        script.scale *= factor;
        script
    }

    /// A copy with `replicates` runs (`--replicates N`; at least 1, at most [`MAX_REPLICATES`]).
    pub fn with_replicates(&self, replicates: usize) -> Script {
        let mut script = self.clone();
        script.replicates = replicates.clamp(1, MAX_REPLICATES);
        script
    }

    /// A copy where every phase lasts `iterations` (`--iterations N`; at least 1, at most
    /// [`MAX_ITERATIONS`]).
    pub fn with_iterations(&self, iterations: u64) -> Script {
        let mut script = self.clone();
        for phase in &mut script.phases {
            phase.iterations = iterations.clamp(1, MAX_ITERATIONS);
        }
        script
    }

    /// Controllers per run: the largest `robots` of any phase.
    ///
    /// A run keeps the same controllers through all its phases. In a phase with one robot per
    /// world, each controller drives its own robot in its own copy of the environment (so each is
    /// trained on its own); in a phase with `robots = N`, all N robots share one world. This is
    /// ch. 6.6: "each robot is trained in a previous environment", then they are placed together.
    pub fn controllers(&self) -> usize {
        self.phases.iter().map(|p| p.robots).max().unwrap_or(1)
    }

    /// Total iterations of a run.
    pub fn total_iterations(&self) -> u64 {
        self.phases
            .iter()
            .fold(0u64, |sum, p| sum.saturating_add(p.iterations))
    }

    /// The run-wide iteration ranges of the phases (iterations count on across phases).
    pub fn phase_spans(&self) -> Vec<PhaseSpan> {
        PhaseSpan::sequence(self.phases.iter().map(|p| (p.name.as_str(), p.iterations)))
    }

    /// Index of the phase the reference figures describe (the last phase by default).
    pub fn reference_phase(&self) -> usize {
        self.reference
            .as_ref()
            .and_then(|r| r.phase.as_ref())
            .and_then(|name| self.phases.iter().position(|p| &p.name == name))
            .unwrap_or(self.phases.len() - 1)
    }

    /// Directory name of a run: `run-000`, `run-001`, ... (sorts in order up to 1000 runs).
    pub fn run_name(replicate: usize) -> String {
        format!("run-{replicate:03}")
    }

    /// The seed of one stream (`"world/train"`, `"controller/0"`, ...) of one replicate.
    pub fn seed_for(&self, replicate: usize, stream: &str) -> u64 {
        derive_seed(self.seed, replicate as u64, stream)
    }

    /// The start pose of `robot` in phase `phase` of replicate `replicate` (see [`Assign`]).
    pub fn start_pose(&self, phase: usize, replicate: usize, robot: usize) -> &str {
        let p = &self.phases[phase];
        let n = p.start_poses.len();
        let index = match p.assign {
            Assign::RoundRobin => (replicate + robot) % n,
            Assign::Fixed => robot % n,
            Assign::Random => {
                let stream = format!("pose/{}/{robot}", p.name);
                (self.seed_for(replicate, &stream) % n as u64) as usize
            }
        };
        &p.start_poses[index]
    }

    /// The controller overrides of a phase: the script's `[controller]` with the phase's
    /// `[phase.controller]` merged over it (nested tables merge key by key).
    pub fn controller_overrides(&self, phase: usize) -> toml::Table {
        let mut merged = self.controller.clone();
        merge_tables(&mut merged, &self.phases[phase].controller);
        merged
    }

    /// Finds a phase's environment file: relative to the script's directory first, then to
    /// `environments_dir` (the repository's `environments/`); absolute paths are used as they are.
    pub fn resolve_environment(
        &self,
        phase: usize,
        environments_dir: &Path,
    ) -> Result<PathBuf, ScriptError> {
        let p = &self.phases[phase];
        let written = Path::new(&p.environment);
        let script_dir = self.source.parent().unwrap_or(Path::new("."));
        let candidates: Vec<PathBuf> = if written.is_absolute() {
            vec![written.to_path_buf()]
        } else {
            vec![script_dir.join(written), environments_dir.join(written)]
        };
        candidates
            .iter()
            .find(|c| c.is_file())
            .cloned()
            .ok_or_else(|| LocatedError {
                file: self.source.display().to_string(),
                line: p.environment_line,
                column: 1,
                field: format!("phase[{}].environment", phase + 1),
                message: format!(
                    "no such file; looked at {}",
                    candidates
                        .iter()
                        .map(|c| c.display().to_string())
                        .collect::<Vec<_>>()
                        .join(" and ")
                ),
            })
            .map_err(ScriptError::from)
    }
}

/// Refuses metric settings no summary can use: an episode gap of 0, a tail fraction outside
/// [0, 1].
fn check_metrics(locator: &Locator, metrics: &MetricConfig) -> Result<(), ScriptError> {
    let bad_metric = if metrics.episode_gap == 0 {
        Some(("episode_gap", "must be at least 1"))
    } else if !(0.0..=1.0).contains(&metrics.tail_fraction) {
        Some(("tail_fraction", "must be within 0..=1"))
    } else {
        None
    };
    let Some((key, message)) = bad_metric else {
        return Ok(());
    };
    // MetricConfig is plain data shared with the runner, without spans of its own.
    let span = locator.key_span(&["metrics", key]).unwrap_or(0..0);
    Err(locator.error_at(span, format!("metrics.{key}"), message))
}

/// The `[[phase]]` blocks, at least one, each named once, and robots per world that the run's
/// controllers can fill.
fn read_phases(locator: &Locator, raw: Vec<RawPhase>) -> Result<Vec<Phase>, ScriptError> {
    if raw.is_empty() {
        return Err(locator.error_at(0..0, "phase", "a script needs at least one [[phase]]"));
    }
    let mut phases: Vec<Phase> = Vec::with_capacity(raw.len());
    for (index, phase) in raw.into_iter().enumerate() {
        let phase = read_phase(locator, index, phase, &phases)?;
        phases.push(phase);
    }
    check_robots(locator, &phases)?;
    Ok(phases)
}

/// Phase block `index` (from 0), checked, its name not among the `earlier` phases'.
fn read_phase(
    locator: &Locator,
    index: usize,
    phase: RawPhase,
    earlier: &[Phase],
) -> Result<Phase, ScriptError> {
    let field = |f: &str| format!("phase[{}].{f}", index + 1);
    let phase_name = phase.name.get_ref().clone();
    if !is_safe_name(&phase_name) {
        return Err(locator.error_at(
            phase.name.span(),
            field("name"),
            format!("`{phase_name}` must be letters, digits, `-`, `_` or `.` (it names files)"),
        ));
    }
    if earlier.iter().any(|p| p.name == phase_name) {
        return Err(locator.error_at(
            phase.name.span(),
            field("name"),
            format!("phase name `{phase_name}` is used twice"),
        ));
    }
    if phase.environment.get_ref().trim().is_empty() {
        return Err(locator.error_at(
            phase.environment.span(),
            field("environment"),
            "must not be empty",
        ));
    }
    let iterations = bounded(
        locator,
        &phase.iterations,
        &field("iterations"),
        MAX_ITERATIONS,
    )?;
    let robots = match &phase.robots {
        Some(r) => positive(locator, r, &field("robots"))? as usize,
        None => 1,
    };
    let poses = phase.start_poses.get_ref();
    if poses.is_empty() {
        return Err(locator.error_at(
            phase.start_poses.span(),
            field("start_poses"),
            "list at least one start pose of the environment",
        ));
    }
    if poses.len() < robots {
        return Err(locator.error_at(
            phase.start_poses.span(),
            field("start_poses"),
            format!(
                "{robots} robots share this world but only {} start poses are listed",
                poses.len()
            ),
        ));
    }
    Ok(Phase {
        name: phase_name,
        environment: phase.environment.get_ref().clone(),
        iterations,
        start_poses: poses.clone(),
        assign: phase.assign,
        robots,
        controller: phase.controller,
        environment_line: locator.line_column(phase.environment.span().start).0,
    })
}

/// Robots per world must be 1 or the run's controller count (see [`Script::controllers`]).
fn check_robots(locator: &Locator, phases: &[Phase]) -> Result<(), ScriptError> {
    let controllers = phases.iter().map(|p| p.robots).max().unwrap_or(1);
    let Some((index, phase)) = phases
        .iter()
        .enumerate()
        .find(|(_, p)| p.robots != 1 && p.robots != controllers)
    else {
        return Ok(());
    };
    let span = locator.element_span("phase", index).unwrap_or(0..0);
    Err(locator.error_at(
        span,
        format!("phase[{}].robots", index + 1),
        format!(
            "{} robots: every phase must have 1 robot or the run's largest count ({controllers})",
            phase.robots
        ),
    ))
}

/// The thesis reference, whose phase, when it names one, must be one of the script's.
fn read_reference(
    locator: &Locator,
    raw: Option<Spanned<Reference>>,
    phases: &[Phase],
) -> Result<Option<Reference>, ScriptError> {
    let Some(spanned) = raw else {
        return Ok(None);
    };
    let span = spanned.span();
    let reference = spanned.into_inner();
    if let Some(phase) = &reference.phase
        && !phases.iter().any(|p| &p.name == phase)
    {
        return Err(locator.error_at(
            span,
            "reference.phase",
            format!("no phase is named `{phase}`"),
        ));
    }
    Ok(Some(reference))
}

/// A count in [1, `max`].
fn bounded(
    locator: &Locator,
    value: &Spanned<i64>,
    field: &str,
    max: u64,
) -> Result<u64, ScriptError> {
    let v = positive(locator, value, field)?;
    if v > max {
        return Err(locator.error_at(
            value.span(),
            field,
            format!("must be at most {max}, found {v}"),
        ));
    }
    Ok(v)
}

fn positive(locator: &Locator, value: &Spanned<i64>, field: &str) -> Result<u64, ScriptError> {
    let v = *value.get_ref();
    if v < 1 {
        return Err(locator.error_at(
            value.span(),
            field,
            format!("must be at least 1, found {v}"),
        ));
    }
    Ok(v as u64)
}

/// Merges `overlay` into `base`: scalars and arrays replace, tables merge recursively.
fn merge_tables(base: &mut toml::Table, overlay: &toml::Table) {
    for (key, value) in overlay {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o),
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE_4_1: &str = r#"
name = "table-4.1"
description = "Punishment variant in the large corridor"
seed = 41
replicates = 30
variant = "punishment"
trajectory_stride = 20

[controller]
columns = 22
actuator = { weights = "symmetric" }

[[phase]]
name = "corridor"
environment = "corridor.toml"
iterations = 150000
start_poses = ["left", "middle", "right"]
assign = "round-robin"

[phase.controller]
lambda_initial = 8000
actuator = { eta = 0.4 }

[reference]
table = "4.1"
runs = 30
iterations = 150000
claims = ["punishment solves endless cyclic trajectories"]

[reference.collisions]
mean = 72.16
sd = 40.14
max = 168
min = 15
"#;

    fn parse(text: &str) -> Result<Script, ScriptError> {
        Script::from_str(text, Path::new("experiments/test.toml"))
    }

    fn error_of(text: &str) -> (usize, String, String) {
        match parse(text).unwrap_err() {
            ScriptError::Invalid(LocatedError {
                line,
                field,
                message,
                ..
            }) => (line, field, message),
            other => panic!("unexpected {other}"),
        }
    }

    #[test]
    fn parses_a_full_script() {
        let s = parse(TABLE_4_1).unwrap();
        assert_eq!(s.name, "table-4.1");
        assert_eq!(s.seed, 41);
        assert_eq!(s.replicates, 30);
        assert_eq!(s.variant, Variant::Punishment);
        assert_eq!(s.trajectory_stride, 20);
        assert_eq!(s.metrics, MetricConfig::default());
        assert_eq!(s.phases.len(), 1);
        let p = &s.phases[0];
        assert_eq!(
            (p.name.as_str(), p.iterations, p.robots),
            ("corridor", 150_000, 1)
        );
        assert_eq!(p.assign, Assign::RoundRobin);
        let r = s.reference.as_ref().unwrap();
        assert_eq!(r.table, "4.1");
        assert_eq!(r.collisions.as_ref().unwrap().mean, Some(72.16));
        assert_eq!(r.figure(Metric::Collisions).unwrap().min, Some(15.0));
        assert!(r.figure(Metric::Captures).is_none());
        assert_eq!(s.reference_phase(), 0);
        assert_eq!(s.controllers(), 1);
        assert_eq!(s.total_iterations(), 150_000);
    }

    #[test]
    fn controller_overrides_merge_phase_over_script() {
        let s = parse(TABLE_4_1).unwrap();
        let merged = s.controller_overrides(0);
        assert_eq!(merged["columns"].as_integer(), Some(22));
        assert_eq!(merged["lambda_initial"].as_integer(), Some(8000));
        let actuator = merged["actuator"].as_table().unwrap();
        assert_eq!(actuator["weights"].as_str(), Some("symmetric"));
        assert_eq!(actuator["eta"].as_float(), Some(0.4));
    }

    #[test]
    fn defaults_apply() {
        let s = parse(
            r#"name = "x"
seed = 1
replicates = 2
variant = "full"
[[phase]]
name = "a"
environment = "simple.toml"
iterations = 10
start_poses = ["p"]
"#,
        )
        .unwrap();
        assert_eq!(s.trajectory_stride, DEFAULT_TRAJECTORY_STRIDE);
        assert_eq!(s.phases[0].assign, Assign::RoundRobin);
        assert_eq!(s.phases[0].robots, 1);
        assert!(s.controller.is_empty());
        assert!(s.reference.is_none());
        assert_eq!(s.description, "");
    }

    #[test]
    fn errors_name_file_line_and_field() {
        // Unknown field inside the second phase.
        let text = TABLE_4_1.replace(
            "[reference]",
            "[[phase]]\nname = \"test\"\nenvironment = \"maze.toml\"\niterations = 5\nstart_poses = [\"a\"]\nrobtos = 2\n\n[reference]",
        );
        let (line, field, message) = error_of(&text);
        assert_eq!(
            line,
            text.lines().position(|l| l.starts_with("robtos")).unwrap() + 1
        );
        assert_eq!(field, "phase[2].robtos");
        assert!(message.contains("unknown field `robtos`"), "{message}");

        // Wrong type.
        let text = TABLE_4_1.replace("seed = 41", "seed = \"forty-one\"");
        let (line, field, _) = error_of(&text);
        assert_eq!((line, field.as_str()), (4, "seed"));

        // Unknown variant.
        let text = TABLE_4_1.replace("\"punishment\"", "\"punish\"");
        let (line, field, message) = error_of(&text);
        assert_eq!((line, field.as_str()), (6, "variant"));
        assert!(message.contains("punish"), "{message}");

        // Validation after parsing.
        let text = TABLE_4_1.replace("iterations = 150000\nstart", "iterations = 0\nstart");
        let (line, field, message) = error_of(&text);
        assert_eq!(field, "phase[1].iterations");
        assert_eq!(
            line,
            text.lines().position(|l| l == "iterations = 0").unwrap() + 1
        );
        assert_eq!(message, "must be at least 1, found 0");

        let text = TABLE_4_1.replace("replicates = 30", "replicates = -1");
        assert_eq!(error_of(&text).1, "replicates");
        let text = TABLE_4_1.replace("replicates = 30", "replicates = 9223372036854775807");
        let (_, field, message) = error_of(&text);
        assert_eq!(field, "replicates");
        assert!(message.contains("at most 100000"), "{message}");
        let text = TABLE_4_1.replace(
            "iterations = 150000\nstart",
            "iterations = 9223372036854775807\nstart",
        );
        let (_, field, message) = error_of(&text);
        assert_eq!(field, "phase[1].iterations");
        assert!(message.contains("at most 1000000000000"), "{message}");

        let text = TABLE_4_1.replace("[\"left\", \"middle\", \"right\"]", "[]");
        assert_eq!(error_of(&text).1, "phase[1].start_poses");

        let text = TABLE_4_1.replace("name = \"table-4.1\"", "name = \"../escape\"");
        assert_eq!(error_of(&text).1, "name");

        let text = TABLE_4_1.replace("table = \"4.1\"", "table = \"4.1\"\nphase = \"nope\"");
        assert_eq!(error_of(&text).1, "reference.phase");

        let text = TABLE_4_1.replace("mean = 72.16", "mena = 72.16");
        let (_, field, _) = error_of(&text);
        assert_eq!(field, "reference.collisions.mena");

        // Missing fields are named with their table.
        let (_, field, _) = error_of(&TABLE_4_1.replace("seed = 41\n", ""));
        assert_eq!(field, "seed");
        let (line, field, _) = error_of(&TABLE_4_1.replace("iterations = 150000\nstart", "start"));
        assert_eq!((line, field.as_str()), (13, "phase[1].iterations"));

        let text = TABLE_4_1.replace(
            "[controller]",
            "[metrics]\ntail_fraction = 1.5\n\n[controller]",
        );
        let (line, field, _) = error_of(&text);
        assert_eq!((line, field.as_str()), (10, "metrics.tail_fraction"));

        // The message reads as a whole.
        let err = parse(&TABLE_4_1.replace("seed = 41", "seed = true"))
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("experiments/test.toml:4:8: field `seed`: "),
            "{err}"
        );
    }

    #[test]
    fn missing_phase_and_robot_counts_are_checked() {
        let head = "name = \"x\"\nseed = 1\nreplicates = 1\nvariant = \"full\"\n";
        assert_eq!(error_of(head).1, "phase");
        let phase = |name: &str, robots: usize, poses: &str| {
            format!(
                "[[phase]]\nname = \"{name}\"\nenvironment = \"e\"\niterations = 5\nstart_poses = {poses}\nrobots = {robots}\n"
            )
        };
        let text = format!(
            "{head}{}{}",
            phase("a", 1, "[\"p\"]"),
            phase("b", 2, "[\"p\"]")
        );
        let (_, field, message) = error_of(&text);
        assert_eq!(field, "phase[2].start_poses");
        assert!(message.contains("2 robots"));
        let text = format!(
            "{head}{}{}{}",
            phase("a", 2, "[\"p\", \"q\"]"),
            phase("b", 4, "[\"p\", \"q\", \"r\", \"s\"]"),
            phase("c", 1, "[\"p\"]")
        );
        assert_eq!(error_of(&text).1, "phase[1].robots");
        let text = format!(
            "{head}{}{}",
            phase("a", 1, "[\"p\"]"),
            phase("a", 1, "[\"p\"]")
        );
        assert!(error_of(&text).2.contains("used twice"));
        let text = format!(
            "{head}{}{}",
            phase("train", 1, "[\"p\"]"),
            phase("multi", 4, "[\"p\", \"q\", \"r\", \"s\"]")
        );
        let s = parse(&text).unwrap();
        assert_eq!(s.controllers(), 4);
        let spans = s.phase_spans();
        assert_eq!((spans[1].first, spans[1].last), (6, 10));
    }

    #[test]
    fn scaling_and_overrides() {
        let s = parse(TABLE_4_1).unwrap();
        assert_eq!(s.scaled(0.1).phases[0].iterations, 15_000);
        assert_eq!(s.scaled(1e-9).phases[0].iterations, 1);
        assert_eq!(s.scaled(1e300).phases[0].iterations, MAX_ITERATIONS);
        assert_eq!(
            s.with_iterations(u64::MAX).phases[0].iterations,
            MAX_ITERATIONS
        );
        assert_eq!(s.with_replicates(usize::MAX).replicates, MAX_REPLICATES);
        assert_eq!(s.with_iterations(2000).phases[0].iterations, 2000);
        assert_eq!(s.with_replicates(3).replicates, 3);
        assert_eq!(s.with_replicates(0).replicates, 1);
        // The original is untouched.
        assert_eq!(s.phases[0].iterations, 150_000);
    }

    #[test]
    fn start_poses_follow_the_assignment() {
        let mut s = parse(TABLE_4_1).unwrap();
        let poses: Vec<&str> = (0..4).map(|r| s.start_pose(0, r, 0)).collect();
        assert_eq!(poses, ["left", "middle", "right", "left"]);
        assert_eq!(s.start_pose(0, 0, 1), "middle");
        s.phases[0].assign = Assign::Fixed;
        assert_eq!(s.start_pose(0, 7, 0), "left");
        assert_eq!(s.start_pose(0, 7, 2), "right");
        s.phases[0].assign = Assign::Random;
        let drawn: Vec<&str> = (0..30).map(|r| s.start_pose(0, r, 0)).collect();
        assert_eq!(
            drawn,
            (0..30).map(|r| s.start_pose(0, r, 0)).collect::<Vec<_>>()
        );
        for pose in ["left", "middle", "right"] {
            assert!(drawn.contains(&pose), "30 draws should use every pose");
        }
    }

    #[test]
    fn resolves_environments_next_to_the_script_then_in_environments() {
        let dir = std::env::temp_dir().join(format!("sinar-script-{}-env", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("experiments")).unwrap();
        std::fs::create_dir_all(dir.join("environments")).unwrap();
        std::fs::write(dir.join("environments/corridor.toml"), "").unwrap();
        let script_path = dir.join("experiments/t.toml");
        std::fs::write(&script_path, TABLE_4_1).unwrap();
        let s = Script::load(&script_path).unwrap();
        let envs = dir.join("environments");
        assert_eq!(
            s.resolve_environment(0, &envs).unwrap(),
            envs.join("corridor.toml")
        );
        std::fs::write(dir.join("experiments/corridor.toml"), "").unwrap();
        assert_eq!(
            s.resolve_environment(0, &envs).unwrap(),
            dir.join("experiments/corridor.toml")
        );
        std::fs::remove_file(dir.join("experiments/corridor.toml")).unwrap();
        let err = s
            .resolve_environment(0, &dir.join("nowhere"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(":15:1: field `phase[1].environment`: no such file"),
            "{err}"
        );
        assert!(matches!(
            Script::load(&dir.join("missing.toml")),
            Err(ScriptError::Io { .. })
        ));
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// The examples in docs/experiments.md must stay valid scripts.
    #[test]
    fn documented_examples_parse() {
        let doc = include_str!("../../../docs/experiments.md");
        let blocks: Vec<&str> = doc
            .split("```toml\n")
            .skip(1)
            .map(|b| b.split("```").next().unwrap())
            .collect();
        assert_eq!(blocks.len(), 2);
        let s = parse(blocks[0]).unwrap();
        assert_eq!(s.name, "table-6.6");
        assert_eq!(s.controllers(), 2);
        assert_eq!(s.reference_phase(), 1);
        assert_eq!(s.start_pose(1, 1, 1), "north-east");
        assert_eq!(
            s.controller_overrides(1)["monotony"]["lambda_initial"].as_integer(),
            Some(8000)
        );
        assert!(s.controller_overrides(0).get("monotony").is_none());
        assert_eq!(
            s.reference
                .as_ref()
                .unwrap()
                .figure(Metric::Captures)
                .unwrap()
                .values,
            vec![115.0, 94.0]
        );
        // The second block is a [reference] fragment: it completes the first one's head.
        let head = blocks[0].split("[reference]").next().unwrap();
        let s = parse(&format!("{head}{}", blocks[1])).unwrap();
        assert_eq!(s.reference.unwrap().monotonies.unwrap().mean, Some(5.66));
    }
}
