//! The reproduction across rooms drawn from the text (`sinar reproduce --rooms N`).
//!
//! The thesis's figures are lost, so each bundled room is one drawing of what its figure's text
//! describes. Here every experiment runs again in N rooms of each family (`sinar-rooms`): room k
//! of every family a script names stands in for that family's bundled room, so a chapter 6
//! experiment trains in rich room k and is tested in, say, corridor room k. Each room gets the
//! same replicates with the same seeds (a paired design across rooms), and each claim is judged
//! room by room with the thresholds of [`crate::verdicts::verdicts`].

use crate::runner::RunOptions;
use crate::runner::{RunError, run_experiment};
use crate::stats::{mean, quantile};
use crate::verdicts::{Reproduced, Verdict, mean as run_mean, values, verdicts};
use sinar_script::Metric;
use sinar_script::script::Script;
use sinar_world::Environment;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// How many rooms, drawn how, and how many runs in each.
#[derive(Clone, Debug)]
pub struct RoomOptions {
    /// Rooms per family (room k of every family is used together).
    pub count: usize,
    /// The families' seed. The calibration study draws its training rooms from other seeds, so
    /// the rooms of the report are held out from it.
    pub seed: u64,
    /// Runs per room and experiment (the script's first replicates, with its seeds).
    pub replicates: usize,
}

/// The experiments of one generated room.
pub struct RoomOutcome {
    /// The room's index within each family, from 0.
    pub index: usize,
    /// Every experiment run in that room, in the report's order.
    pub experiments: Vec<Reproduced>,
}

/// Every room's outcome and the files the rooms were written to.
pub struct AcrossRooms {
    /// How the rooms were drawn and run.
    pub options: RoomOptions,
    /// Each room's outcome, by index.
    pub rooms: Vec<RoomOutcome>,
    /// Family name → its rooms' names, by index.
    pub families: BTreeMap<String, Vec<String>>,
}

/// The family standing in for each phase's room, or None when a phase's room has none.
fn families_of(script: &Script) -> Option<Vec<&'static str>> {
    script
        .phases
        .iter()
        .map(|p| {
            let file = Path::new(&p.environment)
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            sinar_rooms::family_for_environment(&file)
        })
        .collect()
}

/// A family's rooms, drawn once per invocation.
type Drawn = BTreeMap<String, Vec<sinar_rooms::GeneratedRoom>>;

/// Draws `count` rooms of `family`, and writes them as drawn under `dir` for the record (the
/// same files for the same seed).
fn draw_family(
    family: &str,
    options: &RoomOptions,
    dir: &Path,
) -> Result<Vec<sinar_rooms::GeneratedRoom>, RunError> {
    let rooms_error = |e: sinar_rooms::RoomsError| RunError::Run {
        run: format!("rooms {family}"),
        message: e.to_string(),
    };
    let spec = sinar_rooms::Family::bundled(family).ok_or_else(|| RunError::Run {
        run: family.to_string(),
        message: "no such room family".into(),
    })?;
    let folder = dir.join(format!("{family}-s{}", options.seed));
    std::fs::create_dir_all(&folder).map_err(|source| RunError::Io {
        path: folder.display().to_string(),
        source,
    })?;
    (0..options.count)
        .map(|index| {
            let room = spec.generate(options.seed, index).map_err(rooms_error)?;
            sinar_rooms::write_room(&room, &folder).map_err(rooms_error)?;
            Ok(room)
        })
        .collect()
}

/// Each phase's bundled room as the script reads it: its robot and target removal are what a
/// drawn room standing in for it takes over.
fn bundled_rooms(
    script: &Script,
    environments_dir: &Path,
) -> Result<Vec<(String, Environment)>, RunError> {
    (0..script.phases.len())
        .map(|phase| {
            let path = script.resolve_environment(phase, environments_dir)?;
            let environment =
                Environment::load_with_readings(&path, script.readings).map_err(|e| {
                    RunError::Run {
                        run: script.name.clone(),
                        message: e.to_string(),
                    }
                })?;
            // Named by file, never by folder, so that the drawn rooms' bytes do not depend on
            // where the command runs (`--resume` compares them).
            let file = path
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            Ok((file, environment))
        })
        .collect()
}

/// Script `script` moved into room `index`: each phase's room replaced by its family's room
/// `index`, written into `dir` with the robot and the target removal of the `bundled` room it
/// stands in for (so a reading of the robot, the script's or a sweep condition's, carries
/// over); `replicates` runs, and a name of its own for its outputs.
fn in_room(
    script: &Script,
    families: &[&str],
    bundled: &[(String, Environment)],
    drawn: &Drawn,
    index: usize,
    replicates: usize,
    dir: &Path,
) -> Result<Script, RunError> {
    let mut moved = script.with_replicates(replicates.min(script.replicates));
    moved.name = format!("{}.room-{index:02}", script.name);
    let folder = dir.join(&moved.name);
    std::fs::create_dir_all(&folder).map_err(|source| RunError::Io {
        path: folder.display().to_string(),
        source,
    })?;
    for (phase, (family, (replaced, bundled))) in families.iter().zip(bundled).enumerate() {
        let room = &drawn[*family][index];
        let mut environment = room.environment.clone();
        *environment.robot_params_mut() = bundled.robot_params().clone();
        environment.set_target_removal(bundled.target_removal());
        let path = folder.join(format!("{}.toml", moved.phases[phase].name));
        let text = format!(
            "# {} in place of {replaced} for {}: the drawn room, the replaced room's robot.\n{}",
            room.name,
            script.name,
            environment.to_toml_string()
        );
        crate::atomic::write_atomic(&path, text.as_bytes()).map_err(|source| RunError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let absolute = std::path::absolute(&path).map_err(|source| RunError::Io {
            path: path.display().to_string(),
            source,
        })?;
        moved.phases[phase].environment = absolute.display().to_string();
    }
    Ok(moved)
}

/// Runs `scripts` (already loaded and scaled) in every generated room.
pub fn run_across_rooms(
    scripts: &[&Script],
    run: &RunOptions,
    rooms: &RoomOptions,
) -> Result<AcrossRooms, RunError> {
    let dir = run.out_dir.join("rooms");
    let mut drawn = Drawn::new();
    let mut placed = Vec::new();
    for &script in scripts {
        if let Some(families) = families_of(script) {
            let bundled = bundled_rooms(script, &run.environments_dir)?;
            placed.push((script, families, bundled));
        }
    }
    for (_, names, _) in &placed {
        for name in names {
            if !drawn.contains_key(*name) {
                drawn.insert(name.to_string(), draw_family(name, rooms, &dir)?);
            }
        }
    }
    let mut out = Vec::with_capacity(rooms.count);
    for index in 0..rooms.count {
        let mut experiments = Vec::with_capacity(placed.len());
        for (script, names, bundled) in &placed {
            let moved = in_room(
                script,
                names,
                bundled,
                &drawn,
                index,
                rooms.replicates,
                &dir,
            )?;
            if !run.quiet {
                eprintln!(
                    "{} (room {index}): {} runs x {} iterations",
                    script.name,
                    moved.replicates,
                    moved.total_iterations()
                );
            }
            let outcome = run_experiment(&moved, run)?;
            experiments.push(Reproduced {
                name: script.name.clone(),
                script: moved,
                outcome,
            });
        }
        out.push(RoomOutcome { index, experiments });
    }
    let families = drawn
        .into_iter()
        .map(|(name, rooms)| (name, rooms.into_iter().map(|r| r.name).collect()))
        .collect();
    Ok(AcrossRooms {
        options: rooms.clone(),
        rooms: out,
        families,
    })
}

/// A claim's standing across rooms.
pub struct ClaimAcrossRooms {
    /// The claim, as [`Verdict::claim`] words it.
    pub claim: String,
    /// Rooms in which it holds.
    pub holds: usize,
    /// Rooms in which it was checked (it holds or fails there).
    pub checked: usize,
    /// The rooms in which it does not hold.
    pub failing: Vec<usize>,
}

impl ClaimAcrossRooms {
    /// Share of the rooms checked in which the claim holds, in [0, 1] (0 when none was).
    pub fn share(&self) -> f64 {
        self.holds as f64 / self.checked.max(1) as f64
    }
}

/// Each claim of [`verdicts`], judged room by room.
pub fn claims_across_rooms(across: &AcrossRooms) -> Vec<ClaimAcrossRooms> {
    let per_room: Vec<Vec<Verdict>> = across
        .rooms
        .iter()
        .map(|room| verdicts(&room.experiments.iter().collect::<Vec<_>>()))
        .collect();
    let Some(first) = per_room.first() else {
        return Vec::new();
    };
    (0..first.len())
        .map(|i| {
            let mut claim = ClaimAcrossRooms {
                claim: first[i].claim.clone(),
                holds: 0,
                checked: 0,
                failing: Vec::new(),
            };
            for (room, verdicts) in across.rooms.iter().zip(&per_room) {
                match verdicts[i].holds {
                    Some(true) => {
                        claim.holds += 1;
                        claim.checked += 1;
                    }
                    Some(false) => {
                        claim.checked += 1;
                        claim.failing.push(room.index);
                    }
                    None => {}
                }
            }
            claim
        })
        .collect()
}

/// One metric of one table across rooms: each room's mean over its runs.
pub struct MetricAcrossRooms {
    /// The metric.
    pub metric: Metric,
    /// Each room's mean over its runs, for the rooms that have one.
    pub per_room: Vec<f64>,
    /// The thesis's mean, if its table gives one.
    pub thesis: Option<f64>,
}

impl MetricAcrossRooms {
    /// The median of the rooms' means (`None` without rooms).
    pub fn median(&self) -> Option<f64> {
        quantile(&self.per_room, 0.5)
    }
    /// The first and third quartiles of the rooms' means, linearly interpolated.
    pub fn quartiles(&self) -> Option<(f64, f64)> {
        Some((
            quantile(&self.per_room, 0.25)?,
            quantile(&self.per_room, 0.75)?,
        ))
    }
    /// The mean of the rooms' means (`None` without rooms).
    pub fn mean(&self) -> Option<f64> {
        mean(&self.per_room)
    }
}

/// A table of the thesis across rooms.
pub struct TableAcrossRooms {
    /// The experiment that reproduces it.
    pub experiment: String,
    /// The table's number, e.g. `"4.1"`.
    pub table: String,
    /// The table's metrics that the thesis gives a figure for.
    pub metrics: Vec<MetricAcrossRooms>,
}

/// The metrics the thesis's tables give: collisions, captures (or attractive contacts, the
/// "captures*" of Tables 5.1 and 5.2) and monotonies.
const TABLE_METRICS: [Metric; 4] = [
    Metric::Collisions,
    Metric::Captures,
    Metric::AttractiveContacts,
    Metric::Monotonies,
];

/// Per experiment with a thesis table, each room's means of the table's metrics.
pub fn tables_across_rooms(across: &AcrossRooms) -> Vec<TableAcrossRooms> {
    let Some(first) = across.rooms.first() else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (e, template) in first.experiments.iter().enumerate() {
        let Some(reference) = template.script.reference.as_ref() else {
            continue;
        };
        let mut metrics = Vec::new();
        for name in TABLE_METRICS {
            let Some(thesis_figure) = reference.figure(name) else {
                continue;
            };
            let per_room: Vec<f64> = across
                .rooms
                .iter()
                .filter_map(|room| run_mean(room.experiments.get(e)?, name))
                .collect();
            metrics.push(MetricAcrossRooms {
                metric: name,
                per_room,
                thesis: crate::summary::resolved_figure(thesis_figure).mean,
            });
        }
        out.push(TableAcrossRooms {
            experiment: template.name.clone(),
            table: reference.table.clone(),
            metrics,
        });
    }
    out
}

/// Per table, box plots of collisions and of captures (or attractive contacts): the bundled
/// room's runs beside the generated rooms' means, with the thesis's mean. Returns each
/// picture's file name under `folder` (named by the experiment).
pub fn write_box_plots(
    across: &AcrossRooms,
    bundled: &[&Reproduced],
    folder: &Path,
) -> Result<Vec<(String, String)>, RunError> {
    use sinar_analysis::box_plot::{ATTRACTIVE, COLLISIONS, Panel, box_plots_png};
    let mut written = Vec::new();
    for t in tables_across_rooms(across) {
        let runs_of = |metric: Metric| {
            named(bundled, &t.experiment)
                .map(|r| values(r, metric))
                .unwrap_or_default()
        };
        let panels: Vec<Panel> = t
            .metrics
            .iter()
            .filter(|m| m.metric != Metric::Monotonies)
            .map(|m| Panel {
                metric: m.metric.label(),
                thesis: m.thesis,
                colour: if m.metric == Metric::Collisions {
                    COLLISIONS
                } else {
                    ATTRACTIVE
                },
                boxes: vec![
                    ("bundled room: runs".to_string(), runs_of(m.metric)),
                    (
                        format!("{} generated rooms: means", m.per_room.len()),
                        m.per_room.clone(),
                    ),
                ],
            })
            .collect();
        let title = format!("Table {} ({}) across rooms", t.table, t.experiment);
        let png = box_plots_png(&title, &panels).map_err(|message| RunError::Run {
            run: t.experiment.clone(),
            message,
        })?;
        let name = format!("rooms-{}.png", t.experiment);
        let path = folder.join(&name);
        crate::atomic::write_atomic(&path, &png).map_err(|source| RunError::Io {
            path: path.display().to_string(),
            source,
        })?;
        written.push((t.experiment.clone(), name));
    }
    Ok(written)
}

/// The report's section on the generated rooms. `bundled` holds the same experiments in the
/// bundled rooms, for the column beside; `pictures` the box plots' paths, by experiment.
pub fn report_section(
    across: &AcrossRooms,
    bundled: &[&Reproduced],
    pictures: &[(String, String)],
) -> String {
    let o = &across.options;
    let mut s = String::new();
    let _ = writeln!(s, "\n## Across generated rooms\n");
    let _ = writeln!(
        s,
        "Every experiment again in {} rooms of each family of `rooms/` (seed {}), drawn by \
         `sinar rooms` from each figure's description in the text (docs/environments.md, \"Rooms \
         drawn from the text\"), with the script's first {} runs in each room (the same seeds in \
         every room). Room k of every family is used together: the chapter 6 experiments train \
         in rich room k and are tested in room k of the test's family. The rooms of seed 1 \
         trained the calibration study (docs/readings-study.md, section 9); no other seed's \
         were used to choose a reading.\n",
        o.count, o.seed, o.replicates
    );
    let _ = writeln!(s, "Rooms: {}.\n", families_line(across));
    let _ = writeln!(
        s,
        "| claim | rooms where it holds | share | rooms where it fails |"
    );
    let _ = writeln!(s, "|---|---:|---:|---|");
    for (i, c) in claims_across_rooms(across).iter().enumerate() {
        if c.checked == 0 {
            let _ = writeln!(s, "| {}. {} | not run | — | — |", i + 1, c.claim);
            continue;
        }
        let _ = writeln!(
            s,
            "| {}. {} | {} of {} | {:.0}% | {} |",
            i + 1,
            c.claim,
            c.holds,
            c.checked,
            100.0 * c.share(),
            if c.failing.is_empty() {
                "—".to_string()
            } else {
                c.failing
                    .iter()
                    .map(|k| k.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        );
    }
    let _ = writeln!(
        s,
        "\nPer table, each room's mean over its runs; the median and quartiles across rooms, \
         their mean, the bundled room's mean (the runs of the sections above) and the thesis's. \
         \"Within 2×\" compares the mean across rooms with the thesis's mean.\n"
    );
    let _ = writeln!(
        s,
        "| table | metric | median [Q1, Q3] across rooms | mean across rooms | bundled room | thesis | within 2× |"
    );
    let _ = writeln!(s, "|---|---|---|---:|---:|---:|---|");
    for t in tables_across_rooms(across) {
        for m in &t.metrics {
            let (Some(median), Some((q1, q3)), Some(mean)) = (m.median(), m.quartiles(), m.mean())
            else {
                continue;
            };
            let in_bundled = named(bundled, &t.experiment).and_then(|r| run_mean(r, m.metric));
            let within = m.thesis.map(|th| within_factor(mean, th, 2.0));
            let _ = writeln!(
                s,
                "| {} | {} | {median:.1} [{q1:.1}, {q3:.1}] | {mean:.1} | {} | {} | {} |",
                t.table,
                m.metric.label(),
                in_bundled.map_or("—".into(), |v| format!("{v:.1}")),
                m.thesis.map_or("—".into(), |v| format!("{v:.2}")),
                match within {
                    Some(true) => "yes",
                    Some(false) => "no",
                    None => "—",
                }
            );
        }
    }
    if !pictures.is_empty() {
        let _ = writeln!(
            s,
            "\nEach table's bundled-room runs beside the generated rooms' means (red: the thesis's mean):\n"
        );
        for (experiment, path) in pictures {
            let _ = writeln!(s, "![{experiment} across rooms]({path})\n");
        }
    }
    s
}

/// The experiment called `name` among `bundled`.
fn named<'a>(bundled: &[&'a Reproduced], name: &str) -> Option<&'a Reproduced> {
    bundled.iter().find(|r| r.name == name).copied()
}

fn families_line(across: &AcrossRooms) -> String {
    across
        .families
        .iter()
        .map(|(name, files)| format!("{name} ({} rooms)", files.len()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether `ours` is within a factor `factor` of `thesis` either way (the readings study's
/// measure: 82.6 against 72.2 is, 56.5 against 8.3 is not).
pub fn within_factor(ours: f64, thesis: f64, factor: f64) -> bool {
    if thesis <= 0.0 {
        return ours <= 0.0;
    }
    let ratio = ours / thesis;
    ratio <= factor && ratio >= 1.0 / factor
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_a_factor_two_either_way() {
        assert!(within_factor(144.0, 72.0, 2.0));
        assert!(!within_factor(145.0, 72.0, 2.0));
        assert!(within_factor(36.0, 72.0, 2.0));
        assert!(!within_factor(35.9, 72.0, 2.0));
        assert!(within_factor(0.0, 0.0, 2.0));
        assert!(!within_factor(1.0, 0.0, 2.0));
    }
}
