//! Sweeps end to end on tiny scripts: the factorial expansion, bad sweep files, results.csv,
//! resuming, materialised scripts that `sinar run` reproduces, and shards that merge to the
//! bytes of an unsharded run.

mod common;

use common::{repo, scratch};

use sinar_lab::runner::{RunOptions, run_experiment};
use sinar_lab::sweep::materialise::Lengths;
use sinar_lab::sweep::{Shard, Sweep, SweepError, SweepOptions, merge, run_sweep};
use sinar_script::script::Script;
use std::path::{Path, PathBuf};

const TINY_CORRIDOR: &str = r#"# A few hundred iterations in the corridor.
name = "tiny-corridor"
seed = 41
replicates = 3
variant = "punishment"

[controller.monotony]
lambda_initial = 8000 # as ch. 6

[[phase]]
name = "corridor"
environment = "corridor.toml"
iterations = 300
start_poses = ["left", "centre", "right"]

[reference]
table = "4.1"
runs = 30

[reference.collisions]
mean = 72.16

[reference.captures]
mean = 47.8
"#;

const TINY_SIMPLE: &str = r#"name = "tiny-simple"
seed = 62
replicates = 2
variant = "full"

[[phase]]
name = "simple"
environment = "simple.toml"
iterations = 250
start_poses = ["centre"]

[phase.controller.monotony]
lambda_initial = 8000
"#;

/// A folder with the two tiny scripts, a variant of the simple room, and `sweep` as `sweep.toml`.
fn setup(name: &str, sweep: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::create_dir_all(dir.join("experiments")).unwrap();
    std::fs::write(dir.join("experiments/tiny-corridor.toml"), TINY_CORRIDOR).unwrap();
    std::fs::write(dir.join("experiments/tiny-simple.toml"), TINY_SIMPLE).unwrap();
    let simple = std::fs::read_to_string(repo().join("environments/simple.toml")).unwrap();
    std::fs::write(
        dir.join("simple-far.toml"),
        simple.replace("x = 75\n", "x = 60\n"),
    )
    .unwrap();
    std::fs::write(dir.join("sweep.toml"), sweep).unwrap();
    dir
}

const SWEEP: &str = r#"name = "tiny"
description = "A tiny sweep for the tests."
scripts = ["experiments/tiny-corridor.toml", "experiments/tiny-simple.toml"]
replicates = 2
baseline = "printed"

[[condition]]
name = "printed"

[[condition]]
name = "far-room"
environments = { "simple.toml" = "simple-far.toml" }
environment = { robot = { range = 30 } }

[[axis]]
name = "beta"
param = "repulsion.beta"
levels = [1.1]

[[axis]]
name = "lambda"
param = "monotony.lambda_initial"
levels = [2000, 8000]
"#;

fn options(out: &Path, shard: Shard, resume: bool) -> SweepOptions {
    SweepOptions {
        out_dir: out.to_path_buf(),
        environments_dir: repo().join("environments"),
        jobs: 2,
        resume,
        quiet: true,
        pictures: false,
        lengths: Lengths::default(),
        shard,
    }
}

/// Every file under `dir`, relative path → bytes.
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                out.push((
                    path.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&path).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

fn error_of(sweep: &str) -> String {
    let dir = setup("bad", sweep);
    let err = Sweep::load(&dir.join("sweep.toml")).unwrap_err();
    let text = err.to_string();
    std::fs::remove_dir_all(dir).unwrap();
    text.split("sweep.toml:")
        .nth(1)
        .unwrap_or(&text)
        .to_string()
}

#[test]
fn the_factorial_expands_in_axis_order_after_the_listed_conditions() {
    let dir = setup("expand", SWEEP);
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    let names: Vec<&str> = sweep.conditions.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "printed",
            "far-room",
            "beta=1.1,lambda=2000",
            "beta=1.1,lambda=8000"
        ]
    );
    assert_eq!(sweep.axes, ["beta", "lambda"]);
    assert!(sweep.listed_column);
    let c = &sweep.conditions[2];
    assert_eq!(
        c.levels,
        [
            ("beta".to_string(), "1.1".to_string()),
            ("lambda".to_string(), "2000".to_string())
        ]
    );
    assert_eq!(
        c.settings.controller["repulsion"]["beta"].as_float(),
        Some(1.1)
    );
    assert_eq!(
        c.settings.controller["monotony"]["lambda_initial"].as_integer(),
        Some(2000)
    );

    // Crossed: every listed condition with every combination, the levels laid over it.
    let crossed = SWEEP.replace("baseline = \"printed\"", "combine = \"cross\"");
    std::fs::write(dir.join("sweep.toml"), crossed).unwrap();
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    let names: Vec<&str> = sweep.conditions.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names.len(), 4);
    assert_eq!(names[3], "far-room,beta=1.1,lambda=8000");
    assert_eq!(sweep.baseline, "printed,beta=1.1,lambda=2000");
    let last = &sweep.conditions[3];
    assert_eq!(last.listed.as_deref(), Some("far-room"));
    assert!(last.settings.environments.contains_key("simple.toml"));
    assert_eq!(
        last.settings.environment["robot"]["range"].as_integer(),
        Some(30)
    );

    // Table levels, and value levels of an environment parameter.
    let tables = r#"name = "t"
scripts = ["experiments/tiny-simple.toml"]
[[axis]]
name = "reading"
levels = [{ name = "printed" }, { name = "cc", controller = { actuator = { learning_inputs = "contact_column" } } }]
[[axis]]
name = "range"
param = "environment.robot.range"
levels = [30, 50.5]
"#;
    std::fs::write(dir.join("sweep.toml"), tables).unwrap();
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    let names: Vec<&str> = sweep.conditions.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "reading=printed,range=30",
            "reading=printed,range=50.5",
            "reading=cc,range=30",
            "reading=cc,range=50.5"
        ]
    );
    assert!(!sweep.listed_column);
    assert_eq!(
        sweep.conditions[3].settings.environment["robot"]["range"].as_float(),
        Some(50.5)
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_sweep_files_name_the_line_column_and_field() {
    let line_of =
        |text: &str, needle: &str| text.lines().position(|l| l.contains(needle)).unwrap() + 1;

    let text = SWEEP.replace(
        "environments = { \"simple.toml\"",
        "controller = { repulsion = { betta = 1.1 } }\nenvironments = { \"simple.toml\"",
    );
    let err = error_of(&text);
    let line = line_of(&text, "betta");
    assert!(
        err.starts_with(&format!(
            "{line}:30: field `condition[2].controller.repulsion.betta`: unknown parameter"
        )),
        "{err}"
    );

    let text = SWEEP.replace("param = \"repulsion.beta\"", "param = \"repulsion.betta\"");
    let err = error_of(&text);
    let line = line_of(&text, "repulsion.betta");
    assert!(
        err.starts_with(&format!(
            "{line}:1: field `axis[1].param`: `repulsion.betta`: unknown parameter"
        )),
        "{err}"
    );

    let text = SWEEP.replace("levels = [2000, 8000]", "levels = [2000, \"many\"]");
    let err = error_of(&text);
    assert!(
        err.contains("field `axis[2].levels[2]`: expected float"),
        "{err}"
    );

    let text = SWEEP.replace("baseline = \"printed\"", "baseline = \"printd\"");
    let err = error_of(&text);
    assert!(
        err.starts_with("5:12: field `baseline`: no condition is named `printd`"),
        "{err}"
    );

    let text = SWEEP.replace("replicates = 2", "replicate = 2");
    let err = error_of(&text);
    assert!(
        err.starts_with("4:1: field `replicate`: unknown field"),
        "{err}"
    );

    let text = SWEEP.replace("name = \"far-room\"", "nme = \"far-room\"");
    let err = error_of(&text);
    assert!(
        err.contains("field `condition[2].nme`: unknown field"),
        "{err}"
    );

    let text = SWEEP.replace("\"simple.toml\" = ", "\"simpel.toml\" = ");
    let err = error_of(&text);
    assert!(
        err.contains("field `condition[2].environments.\"simpel.toml\"`: no phase of the scripts uses `simpel.toml`"),
        "{err}"
    );

    let text = SWEEP.replace("tiny-simple.toml\"]", "tiny-missing.toml\"]");
    let err = error_of(&text);
    assert!(err.starts_with("3:46: field `scripts[2]`:"), "{err}");

    let text = SWEEP.replace("name = \"far-room\"", "name = \"printed\"");
    let err = error_of(&text);
    assert!(
        err.contains("a second condition is named `printed`"),
        "{err}"
    );

    let text = SWEEP.replace("name = \"far-room\"", "name = \"far room\"");
    assert!(error_of(&text).contains("field `condition[2].name`"));

    let text = SWEEP.replace("name = \"lambda\"", "name = \"metric\"");
    assert!(error_of(&text).contains("field `axis[2].name`"));

    let text = SWEEP.replace("[2000, 8000]", "[]");
    assert!(error_of(&text).contains("field `axis[2].levels`: list at least one level"));

    let text = "name = \"x\"\nscripts = [\"experiments/tiny-simple.toml\"]\n";
    assert!(error_of(text).contains("at least one [[condition]] or [[axis]]"));

    // A value that is wrong only once combined with a script is found before any run, at the
    // condition that set it.
    let dir = setup(
        "combined",
        &SWEEP.replace(
            "environment = { robot = { range = 30 } }",
            "environment = { robot = { rays = 5 } }",
        ),
    );
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    let err = run_sweep(&sweep, &options(&dir.join("out"), Shard::ALL, false))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("sweep.toml:10:1: field `condition[2]`: with script `tiny-corridor`"),
        "{err}"
    );
    assert!(err.contains("sensors"), "{err}");
    assert!(
        !dir.join("out/tiny/printed/tiny-corridor/run-000").exists(),
        "nothing may run"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn materialised_scripts_carry_the_settings_and_run_alone_to_the_same_runs() {
    let dir = setup("materialise", SWEEP);
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    let out = dir.join("out");
    let outcome = run_sweep(&sweep, &options(&out, Shard::ALL, false)).unwrap();
    assert_eq!(outcome.units, 4 * 2 * 2);
    assert_eq!(outcome.report.finished, 16);
    let sweep_dir = out.join("tiny");

    // The condition wins over the script's own [controller] and [phase.controller].
    let beta = Script::load(&sweep_dir.join("beta=1.1,lambda=2000/tiny-simple.toml")).unwrap();
    let overrides = beta.controller_overrides(0);
    assert_eq!(
        overrides["monotony"]["lambda_initial"].as_integer(),
        Some(2000)
    );
    assert_eq!(overrides["repulsion"]["beta"].as_float(), Some(1.1));
    assert_eq!(beta.seed, 62, "seeds are never varied");
    assert_eq!(beta.replicates, 2);
    let corridor =
        std::fs::read_to_string(sweep_dir.join("beta=1.1,lambda=2000/tiny-corridor.toml")).unwrap();
    assert!(
        corridor.contains("lambda_initial = 2000 # as ch. 6"),
        "comments survive:\n{corridor}"
    );
    assert!(corridor.contains("# A few hundred iterations in the corridor."));

    // Environment substitution and overrides, merged into the file's own text.
    let far =
        std::fs::read_to_string(sweep_dir.join("far-room/environments/simple-far.toml")).unwrap();
    assert!(far.contains("x = 60"), "{far}");
    assert!(far.contains("# The simple environment of ch. 6.2"), "{far}");
    assert_eq!(
        sinar_world::Environment::from_toml_str(&far, "far")
            .unwrap()
            .robot_params()
            .range,
        30.0
    );
    let printed_env = std::fs::read(sweep_dir.join("printed/environments/simple.toml")).unwrap();
    assert_eq!(
        printed_env,
        std::fs::read(repo().join("environments/simple.toml")).unwrap()
    );

    // `sinar run` on a materialised script gives the condition's runs, byte for byte; and the
    // baseline's runs are those of the script itself.
    for (condition, script) in [
        ("beta=1.1,lambda=2000", "tiny-simple"),
        ("far-room", "tiny-simple"),
        ("printed", "tiny-corridor"),
    ] {
        let alone = dir.join(format!("alone-{condition}"));
        let path = sweep_dir.join(condition).join(format!("{script}.toml"));
        let s = Script::load(&path).unwrap();
        let o = RunOptions {
            out_dir: alone.clone(),
            environments_dir: dir.join("nowhere"),
            jobs: 2,
            resume: false,
            quiet: true,
            pictures: false,
        };
        run_experiment(&s, &o).unwrap();
        assert_eq!(
            tree(&alone.join(script)),
            tree(&sweep_dir.join(condition).join(script)),
            "{condition}/{script}"
        );
    }
    let original = Script::load(&dir.join("experiments/tiny-corridor.toml"))
        .unwrap()
        .with_replicates(2);
    let o = RunOptions {
        out_dir: dir.join("original"),
        environments_dir: repo().join("environments"),
        jobs: 2,
        resume: false,
        quiet: true,
        pictures: false,
    };
    run_experiment(&original, &o).unwrap();
    assert_eq!(
        tree(&dir.join("original/tiny-corridor")),
        tree(&sweep_dir.join("printed/tiny-corridor"))
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn results_csv_has_one_row_per_run_and_metric() {
    let dir = setup("csv", SWEEP);
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    run_sweep(&sweep, &options(&dir.join("out"), Shard::ALL, false)).unwrap();
    let mut reader = csv::Reader::from_path(dir.join("out/tiny/results.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        [
            "sweep",
            "condition",
            "listed",
            "beta",
            "lambda",
            "script",
            "table",
            "phase",
            "replicate",
            "run",
            "metric",
            "value"
        ]
    );
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    // 4 conditions × 2 scripts × 2 replicates, each with the 10 thesis measures once and its
    // controller's diagnostics (which depend on the variant) once.
    let mut runs: std::collections::BTreeMap<(&str, &str, &str), Vec<&str>> = Default::default();
    for r in &rows {
        runs.entry((&r[1], &r[5], &r[8])).or_default().push(&r[10]);
    }
    assert_eq!(runs.len(), 16);
    for (run, metrics) in &runs {
        let unique: std::collections::BTreeSet<&&str> = metrics.iter().collect();
        assert_eq!(unique.len(), metrics.len(), "{run:?} repeats a metric");
        let thesis = metrics.iter().filter(|m| !m.starts_with("diagnostic."));
        assert_eq!(thesis.count(), 10, "{run:?}: {metrics:?}");
    }
    let row = rows
        .iter()
        .find(|r| {
            &r[1] == "beta=1.1,lambda=8000" && &r[5] == "tiny-corridor" && &r[10] == "captures"
        })
        .expect("the factorial condition's row, its comma quoted");
    assert_eq!((&row[2], &row[3], &row[4]), ("", "1.1", "8000"));
    assert_eq!(
        (&row[6], &row[7], &row[8], &row[9]),
        ("4.1", "corridor", "0", "run-000")
    );
    let listed = rows.iter().find(|r| &r[1] == "far-room").unwrap();
    assert_eq!(
        (&listed[2], &listed[3], &listed[6]),
        ("far-room", "", "4.1")
    );
    let simple = rows.iter().find(|r| &r[5] == "tiny-simple").unwrap();
    assert_eq!(&simple[6], "", "no reference, no table");
    for r in &rows {
        let value: f64 = r[11].parse().unwrap();
        assert!(value.is_finite() && value >= 0.0, "{r:?}");
        if !r[10].starts_with("diagnostic.") {
            assert!(value.fract() == 0.0, "thesis measures are counts: {r:?}");
        }
    }
    let flags: Vec<&csv::StringRecord> = rows
        .iter()
        .filter(|r| &r[10] == "collisions_stabilised")
        .collect();
    assert_eq!(flags.len(), 16);
    assert!(flags.iter().all(|r| &r[11] == "0" || &r[11] == "1"));

    let md = std::fs::read_to_string(dir.join("out/tiny/sweep.md")).unwrap();
    assert!(
        md.contains("## Table 4.1: `tiny-corridor` (phase `corridor`, 300 iterations per run)"),
        "{md}"
    );
    assert!(
        md.contains("| | thesis (mean) | 30 | | 72.16 | | — | | 47.8 | |"),
        "{md}"
    );
    assert!(md.contains("`printed` (baseline) | 2 |"), "{md}");
    assert!(
        md.contains("d = Σ_m |ln((median_m + 1) / (thesis mean_m + 1))|"),
        "{md}"
    );
    assert!(md.contains("](tiny-corridor.png)"), "{md}");
    assert!(!md.contains(&dir.display().to_string()), "no machine paths");
    let png = std::fs::read(dir.join("out/tiny/tiny-corridor.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(
        dir.join("out/tiny/printed/tiny-corridor/summary.md")
            .is_file()
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn resume_keeps_finished_runs_and_refuses_a_changed_design() {
    let dir = setup("resume", SWEEP);
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    let out = dir.join("out");
    run_sweep(&sweep, &options(&out, Shard::ALL, false)).unwrap();
    let before = tree(&out.join("tiny"));
    let kept = out.join("tiny/far-room/tiny-simple/run-001/events.csv");
    let redone = out.join("tiny/printed/tiny-corridor/run-000");
    let kept_bytes = std::fs::read(&kept).unwrap();
    std::fs::write(&kept, "marker").unwrap();
    std::fs::remove_file(redone.join("summary.json")).unwrap();
    std::fs::remove_file(redone.join("events.csv")).unwrap();
    let outcome = run_sweep(&sweep, &options(&out, Shard::ALL, true)).unwrap();
    assert_eq!(outcome.resumed, 15);
    assert_eq!(
        std::fs::read_to_string(&kept).unwrap(),
        "marker",
        "a finished run is kept"
    );
    std::fs::write(&kept, kept_bytes).unwrap();
    assert_eq!(
        tree(&out.join("tiny")),
        before,
        "the unfinished run is redone to the same bytes"
    );

    let mut longer = options(&out, Shard::ALL, true);
    longer.lengths.scale = Some(2.0);
    let err = run_sweep(&sweep, &longer).unwrap_err();
    assert!(matches!(err, SweepError::Mismatch(_)), "{err}");
    assert!(
        err.to_string()
            .contains("the sweep changed since its runs were made"),
        "{err}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn shards_merge_to_the_bytes_of_an_unsharded_run() {
    let dir = setup("shards", SWEEP);
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    run_sweep(&sweep, &options(&dir.join("whole"), Shard::ALL, false)).unwrap();
    let mut shard_dirs = Vec::new();
    for index in 0..3 {
        let shard_dir = dir.join(format!("shard-{index}"));
        let outcome = run_sweep(
            &sweep,
            &options(&shard_dir, Shard { index, count: 3 }, false),
        )
        .unwrap();
        assert!(outcome.shard_units == 5 || outcome.shard_units == 6);
        assert_eq!(outcome.report.finished, outcome.shard_units);
        shard_dirs.push(shard_dir);
    }
    // Without every shard the merge says what is missing (and merges the rest).
    let err = merge(&dir.join("partial"), &shard_dirs[..2])
        .unwrap_err()
        .to_string();
    assert!(err.contains("runs are in none of the shards"), "{err}");

    let merged = merge(&dir.join("merged"), &shard_dirs).unwrap();
    assert_eq!(merged.len(), 1);
    assert_eq!(merged[0].report.finished, 16);
    let whole = tree(&dir.join("whole/tiny"));
    let joined = tree(&dir.join("merged/tiny"));
    let names = |t: &[(PathBuf, Vec<u8>)]| t.iter().map(|(p, _)| p.clone()).collect::<Vec<_>>();
    assert_eq!(names(&joined), names(&whole));
    for ((path, a), (_, b)) in whole.iter().zip(&joined) {
        assert!(a == b, "{} differs", path.display());
    }

    // Shards of another design are refused.
    let other = SWEEP.replace("levels = [1.1]", "levels = [1.2]");
    std::fs::write(dir.join("sweep.toml"), other).unwrap();
    let changed = Sweep::load(&dir.join("sweep.toml")).unwrap();
    run_sweep(
        &changed,
        &options(&dir.join("other"), Shard { index: 0, count: 3 }, false),
    )
    .unwrap();
    let err = merge(
        &dir.join("mixed"),
        &[shard_dirs[0].clone(), dir.join("other")],
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("shards of different designs"), "{err}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_documented_and_bundled_example_sweeps_parse() {
    let doc = std::fs::read_to_string(repo().join("docs/experiments.md")).unwrap();
    let block = doc
        .split("```toml sweep\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("docs/experiments.md has a sweep example");
    let documented = Sweep::from_str(block, &repo().join("sweeps/documented.toml")).unwrap();
    let bundled = Sweep::load(&repo().join("sweeps/readings-example.toml")).unwrap();
    for sweep in [&documented, &bundled] {
        let names: Vec<&str> = sweep.conditions.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "printed",
                "range-30",
                "beta=1.01,inputs=all",
                "beta=1.01,inputs=contact_column",
                "beta=1.1,inputs=all",
                "beta=1.1,inputs=contact_column"
            ]
        );
        assert_eq!(sweep.scripts.len(), 3);
        assert_eq!(sweep.replicates, Some(10));
    }
    assert_eq!(documented.record(), bundled.record());
}
