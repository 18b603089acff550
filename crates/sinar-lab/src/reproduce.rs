//! `sinar reproduce`: every experiment of the thesis, and `docs/reproduction.md`.
//!
//! Runs the scripts of `experiments/` in the thesis's order, then writes a report with each
//! table beside ours, the pictures of the best and the worst run, and a plain verdict on each of
//! the thesis's central claims, stated as a threshold our runs must pass. The verdicts are
//! computed, never typed.

use crate::across_rooms::{
    AcrossRooms, RoomOptions, report_section, run_across_rooms, write_box_plots,
};
use crate::atomic::write_atomic;
use crate::runner::{RunError, RunOptions, run_experiment};
use crate::summary::{ExperimentSummary, resolved_figure};
use crate::verdicts::{PRINTED, Reproduced, Verdict, under_reading, verdicts};
use crate::verdicts::{main_phase, metric};
use sinar_script::Metric;
use sinar_script::script::{Readings, Script};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The scripts, in the thesis's order.
pub const EXPERIMENTS: [&str; 12] = [
    "ch3.7-corridor",
    "ch3.7-diverse",
    "table-4.1",
    "table-5.1",
    "table-5.2",
    "table-6.1",
    "table-6.2",
    "table-6.3",
    "table-6.4",
    "table-6.5",
    "table-6.6",
    "table-6.7",
];

/// What to reproduce and where the report goes.
#[derive(Clone, Debug)]
pub struct ReproduceOptions {
    /// How each experiment is run.
    pub run: RunOptions,
    /// The folder of the experiment scripts (`experiments/`).
    pub experiments_dir: PathBuf,
    /// Multiplies every phase's iterations (1 = the thesis's lengths).
    pub scale: f64,
    /// The report (`docs/reproduction.md`); its pictures go to a folder beside it.
    pub report: PathBuf,
    /// The command line, for the report's header.
    pub command: String,
    /// Only these experiments (all when empty).
    pub only: Vec<String>,
    /// Also run every experiment in rooms drawn from the text (`sinar-rooms`).
    pub rooms: Option<RoomOptions>,
    /// Run the experiments again under the printed readings, for the report's second verdicts.
    pub printed: bool,
    /// Controller parameter overrides merged into every script's `[controller]` (a phase's own
    /// overrides still apply over them): the thesis reproduced with a change of one's own.
    pub controller: toml::Table,
    /// Only the runs in the drawn rooms (`rooms` must be set): no bundled-room or printed
    /// pass, and a report of the rooms' section alone.
    pub rooms_only: bool,
}

/// Runs the experiments and writes the report. Returns the outcomes in order.
pub fn reproduce(options: &ReproduceOptions) -> Result<Vec<Reproduced>, RunError> {
    let started = std::time::Instant::now();
    let main_scripts = EXPERIMENTS.map(|name| options.experiments_dir.join(format!("{name}.toml")));
    if options.rooms_only {
        return reproduce_in_rooms_only(load_scripts(&main_scripts, options)?, options);
    }
    let done = run_scripts(load_scripts(&main_scripts, options)?, options, "")?;
    let printed: Vec<Script> = if options.printed {
        done.iter()
            .filter(|r| r.script.readings != Readings::Printed)
            .map(|r| {
                let mut script = r.script.clone();
                script.readings = Readings::Printed;
                script.name = format!("{}{PRINTED}", script.name);
                script
            })
            .collect()
    } else {
        Vec::new()
    };
    let mut readings = run_scripts(printed, options, " (printed readings)")?;
    let alternatives = load_scripts(&reading_scripts(&options.experiments_dir), options)?;
    readings.extend(run_scripts(alternatives, options, " (reading)")?);
    let across = match &options.rooms {
        Some(rooms) => {
            let scripts: Vec<&Script> = done.iter().map(|r| &r.script).collect();
            Some(run_across_rooms(&scripts, &options.run, rooms)?)
        }
        None => None,
    };
    let wall = started.elapsed().as_secs_f64();
    let report = write_report(&done, &readings, across.as_ref(), options, wall)?;
    write_atomic(&options.report, report.as_bytes()).map_err(|source| RunError::Io {
        path: options.report.display().to_string(),
        source,
    })?;
    Ok(done)
}

/// Loads and scales each script that `options.only` admits (all when it is empty).
fn load_scripts(paths: &[PathBuf], options: &ReproduceOptions) -> Result<Vec<Script>, RunError> {
    let mut out = Vec::new();
    for path in paths {
        let mut script = Script::load(path)?;
        if !options.only.is_empty() && !options.only.contains(&script.name) {
            continue;
        }
        crate::sweep::design::merge_overrides(&mut script.controller, &options.controller);
        out.push(if options.scale == 1.0 {
            script
        } else {
            script.scaled(options.scale)
        });
    }
    Ok(out)
}

/// The experiments in the drawn rooms alone, and a report of that section.
fn reproduce_in_rooms_only(
    scripts: Vec<Script>,
    options: &ReproduceOptions,
) -> Result<Vec<Reproduced>, RunError> {
    let rooms = options.rooms.as_ref().ok_or_else(|| RunError::Run {
        run: "reproduce".into(),
        message: "rooms only needs rooms to run in".into(),
    })?;
    let refs: Vec<&Script> = scripts.iter().collect();
    let across = run_across_rooms(&refs, &options.run, rooms)?;
    let report = format!(
        "# In rooms drawn from the text\n\n`{}`: the experiments in the drawn rooms only (no \
         bundled-room runs, so no bundled column).\n{}",
        options.command,
        crate::across_rooms::report_section(&across, &[], &[])
    );
    write_atomic(&options.report, report.as_bytes()).map_err(|source| RunError::Io {
        path: options.report.display().to_string(),
        source,
    })?;
    Ok(Vec::new())
}

/// Runs each script; `label` tells the progress lines which pass it is.
fn run_scripts(
    scripts: Vec<Script>,
    options: &ReproduceOptions,
    label: &str,
) -> Result<Vec<Reproduced>, RunError> {
    let mut out = Vec::new();
    for script in scripts {
        let name = script.name.clone();
        if !options.run.quiet {
            eprintln!(
                "{name}{label}: {} runs x {} iterations",
                script.replicates,
                script.total_iterations()
            );
        }
        let outcome = run_experiment(&script, &options.run)?;
        out.push(Reproduced {
            name,
            script,
            outcome,
        });
    }
    Ok(out)
}

/// The scripts of `experiments/readings/`: the thesis's experiments under alternative readings
/// of the text (docs/model.md), run after the main ones and reported beside them.
pub fn reading_scripts(experiments_dir: &Path) -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(experiments_dir.join("readings"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    paths
}

fn format_figure(mean: Option<f64>, sd: Option<f64>, min: Option<f64>, max: Option<f64>) -> String {
    match mean {
        None => "—".into(),
        Some(m) => {
            let mut s = format!("{m:.2}");
            if let Some(sd) = sd {
                let _ = write!(s, " ± {sd:.2}");
            }
            if let (Some(lo), Some(hi)) = (min, max) {
                let _ = write!(s, " [{lo:.0}, {hi:.0}]");
            }
            s
        }
    }
}

fn table(r: &Reproduced) -> String {
    let mut s = String::new();
    let Some(phase) = main_phase(r) else {
        return s;
    };
    let _ = writeln!(
        s,
        "| metric | ours: mean ± sd [min, max] | thesis: mean ± sd [min, max] |"
    );
    let _ = writeln!(s, "|---|---|---|");
    for m in &phase.metrics {
        let d = &m.describe;
        let ours = format_figure(d.mean, d.sd, d.min, d.max);
        let thesis = m
            .reference
            .as_ref()
            .map(resolved_figure)
            .map(|f| format_figure(f.mean, f.sd, f.min, f.max))
            .unwrap_or_else(|| "—".into());
        let _ = writeln!(s, "| {} | {ours} | {thesis} |", m.metric.replace('_', " "));
    }
    let share = |count: usize, of: usize| {
        format!(
            "{count}/{of} ({:.0}%)",
            100.0 * count as f64 / of.max(1) as f64
        )
    };
    let thesis_share = |x: Option<f64>| x.map_or("—".into(), |v| format!("{:.0}%", v * 100.0));
    let _ = writeln!(
        s,
        "| runs with collisions stabilised | {} | {} |",
        share(phase.stabilised.count, phase.stabilised.of),
        thesis_share(phase.reference_stabilised_share)
    );
    let _ = writeln!(
        s,
        "| runs with captures continuing | {} | {} |",
        share(phase.captures_continued.count, phase.captures_continued.of),
        thesis_share(phase.reference_captures_continued_share)
    );
    s
}

/// Copies the best and the worst run's pictures (fewest and most collisions in the reference
/// phase) next to the report; returns Markdown for them.
fn pictures(r: &Reproduced, report: &Path) -> Result<String, RunError> {
    let Some(m) = metric(r, Metric::Collisions) else {
        return Ok(String::new());
    };
    if m.values.is_empty() {
        return Ok(String::new());
    }
    let order: Vec<usize> = {
        let mut idx: Vec<usize> = (0..m.values.len()).collect();
        idx.sort_by(|&a, &b| m.values[a].total_cmp(&m.values[b]).then(a.cmp(&b)));
        idx
    };
    let (folder, folder_name) = pictures_folder(report)?;
    let runs = &r.outcome.summary.runs;
    let mut s = String::new();
    for (label, index) in [
        ("best", order[0]),
        ("worst", *order.last().expect("non-empty")),
    ] {
        let run = runs
            .get(index)
            .cloned()
            .unwrap_or_else(|| Script::run_name(index));
        let _ = write!(s, "**{label}** ({run}, {} collisions): ", m.values[index]);
        for picture in ["final.png", "learning.png"] {
            let from = r.outcome.dir.join(&run).join(picture);
            if let Ok(bytes) = std::fs::read(&from) {
                let name = format!("{}-{label}-{picture}", r.name);
                write_atomic(&folder.join(&name), &bytes).map_err(|source| RunError::Io {
                    path: name.clone(),
                    source,
                })?;
                let _ = write!(s, "![{} {label} {picture}]({folder_name}/{name}) ", r.name);
            }
        }
        s.push_str("\n\n");
    }
    Ok(s)
}

/// The folder beside the report that holds its pictures (created), and its name.
fn pictures_folder(report: &Path) -> Result<(PathBuf, String), RunError> {
    let folder_name = report
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "reproduction".into());
    let folder = report.parent().unwrap_or(Path::new(".")).join(&folder_name);
    std::fs::create_dir_all(&folder).map_err(|source| RunError::Io {
        path: folder.display().to_string(),
        source,
    })?;
    Ok((folder, folder_name))
}

fn write_report(
    done: &[Reproduced],
    readings: &[Reproduced],
    across: Option<&AcrossRooms>,
    options: &ReproduceOptions,
    wall: f64,
) -> Result<String, RunError> {
    let mut s = String::new();
    let _ = writeln!(s, "# Reproduction of Antonelo (2006)\n");
    let _ = writeln!(
        s,
        "Generated by `{}` (scale {}, {} parallel jobs) in {:.0} s of wall time on this project's 2-core machine. \
         Every figure below comes from that run; the verdicts are computed from it. Seeds are fixed in the \
         scripts of `experiments/`, so the same command reproduces this file byte for byte except for the wall time.\n",
        options.command,
        options.scale,
        if options.run.jobs == 0 {
            "all".to_string()
        } else {
            options.run.jobs.to_string()
        },
        wall
    );
    let in_rooms: Vec<&Reproduced> = across
        .iter()
        .flat_map(|a| a.rooms.iter().flat_map(|room| &room.experiments))
        .collect();
    let every = || done.iter().chain(readings).chain(in_rooms.iter().copied());
    let resumed: usize = every().map(|r| r.outcome.resumed).sum();
    let runs: usize = every().map(|r| r.outcome.summary.runs.len()).sum();
    if resumed > 0 {
        let _ = writeln!(
            s,
            "{resumed} of the {runs} runs were finished by an earlier invocation of the same command (`--resume`); the wall time above counts only this one.\n"
        );
    }
    let _ = writeln!(s, "## Verdicts\n");
    let defaults: Vec<&Reproduced> = done.iter().collect();
    write_verdicts(&mut s, &verdicts(&defaults));
    let printed = under_reading(done, readings, PRINTED);
    if readings.iter().any(|r| r.name.ends_with(PRINTED)) {
        let _ = writeln!(
            s,
            "\nUnder the printed readings (`readings = \"printed\"`: the text's literal readings, in the same rooms; docs/readings-study.md):\n"
        );
        write_verdicts(&mut s, &verdicts(&printed));
    }
    let analysis = options.experiments_dir.join("analysis.md");
    if let Ok(text) = std::fs::read_to_string(&analysis) {
        let _ = writeln!(s, "\n{}", text.trim_end());
    }
    if let Some(across) = across {
        let (folder, folder_name) = pictures_folder(&options.report)?;
        let pictures: Vec<(String, String)> = write_box_plots(across, &defaults, &folder)?
            .into_iter()
            .map(|(experiment, name)| (experiment, format!("{folder_name}/{name}")))
            .collect();
        s.push_str(&report_section(across, &defaults, &pictures));
    }
    for r in done {
        experiment_section(&mut s, r, options, "##")?;
    }
    let (printed, alternatives): (Vec<&Reproduced>, Vec<&Reproduced>) =
        readings.iter().partition(|r| r.name.ends_with(PRINTED));
    if !printed.is_empty() {
        let _ = writeln!(
            s,
            "\n## Under the printed readings\n\nThe same experiments with `readings = \"printed\"`: the controller's and the world's literal readings of the text (docs/model.md), in the same rooms.\n"
        );
        for r in printed {
            experiment_section(&mut s, r, options, "###")?;
        }
    }
    if !alternatives.is_empty() {
        let _ = writeln!(
            s,
            "\n## Alternative readings\n\nThe scripts of `experiments/readings/`: the thesis's experiments with one reading of the text changed (each script's description says which; docs/model.md explains them). They are not the defaults; they show which reading moves a result.\n"
        );
        for r in alternatives {
            experiment_section(&mut s, r, options, "###")?;
        }
    }
    Ok(s)
}

fn write_verdicts(s: &mut String, verdicts: &[Verdict]) {
    for v in verdicts {
        let mark = match v.holds {
            Some(true) => "**holds**",
            Some(false) => "**does not hold**",
            None => "not checked",
        };
        let _ = writeln!(s, "- {mark}: {} ({})", v.claim, v.evidence);
    }
}

/// One experiment: what ran, its table beside the thesis's, its best and worst runs.
fn experiment_section(
    s: &mut String,
    r: &Reproduced,
    options: &ReproduceOptions,
    level: &str,
) -> Result<(), RunError> {
    let summary: &ExperimentSummary = &r.outcome.summary;
    let _ = writeln!(s, "\n{level} {}\n", r.name);
    let _ = writeln!(s, "{}\n", summary.description);
    let _ = writeln!(
        s,
        "`{}` variant, {} runs, phases: {}. Outputs: `{}`.\n",
        summary.variant,
        summary.runs.len(),
        r.script
            .phases
            .iter()
            .map(|p| format!(
                "{} ({} iterations in {})",
                p.name, p.iterations, p.environment
            ))
            .collect::<Vec<_>>()
            .join(", "),
        r.outcome.dir.display()
    );
    s.push_str(&table(r));
    s.push('\n');
    s.push_str(&pictures(r, &options.report)?);
    Ok(())
}
