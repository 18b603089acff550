//! The batch runner end to end: every bundled script runs; results do not depend on the
//! number of threads; `--resume` recomputes only unfinished runs.

mod common;

use common::{repo, scratch};

use sinar_lab::runner::{RunOptions, run_experiment};
use sinar_script::script::Script;
use std::path::{Path, PathBuf};

fn options(out: &Path, jobs: usize, resume: bool, pictures: bool) -> RunOptions {
    RunOptions {
        out_dir: out.to_path_buf(),
        environments_dir: repo().join("environments"),
        jobs,
        resume,
        quiet: true,
        pictures,
    }
}

fn script(name: &str) -> Script {
    Script::load(&repo().join("experiments").join(format!("{name}.toml"))).unwrap()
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

#[test]
fn every_bundled_script_runs_briefly() {
    let out = scratch("all");
    let mut names: Vec<PathBuf> = std::fs::read_dir(repo().join("experiments"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .chain(sinar_lab::reproduce::reading_scripts(
            &repo().join("experiments"),
        ))
        .collect();
    names.sort();
    assert!(names.len() >= 12, "{names:?}");
    for path in names {
        let script = Script::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let script = script.with_replicates(3).with_iterations(2_000);
        let outcome = run_experiment(&script, &options(&out, 2, false, true))
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(outcome.summary.runs.len(), 3);
        for run in &outcome.summary.runs {
            let dir = outcome.dir.join(run);
            for file in [
                "events.csv",
                "trajectory.csv",
                "final.png",
                "learning.png",
                "controller.json",
                "summary.json",
            ] {
                assert!(
                    dir.join(file).is_file(),
                    "{}: missing {file}",
                    dir.display()
                );
            }
        }
        for file in ["summary.md", "summary.csv", "summary.json"] {
            assert!(
                outcome.dir.join(file).is_file(),
                "{}: missing {file}",
                outcome.dir.display()
            );
        }
    }
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn outputs_are_identical_with_one_or_two_threads() {
    let one = scratch("jobs1");
    let two = scratch("jobs2");
    // Two robots trained apart, then together: every path of the runner.
    let s = script("table-6.6")
        .with_replicates(3)
        .with_iterations(3_000);
    run_experiment(&s, &options(&one, 1, false, true)).unwrap();
    run_experiment(&s, &options(&two, 2, false, true)).unwrap();
    let (a, b) = (tree(&one), tree(&two));
    assert_eq!(a.len(), b.len());
    for ((pa, ba), (pb, bb)) in a.iter().zip(&b) {
        assert_eq!(pa, pb);
        assert!(
            ba == bb,
            "{} differs between --jobs 1 and --jobs 2",
            pa.display()
        );
    }
    // And a different seed gives different events.
    let mut other = s.clone();
    other.seed += 1;
    let three = scratch("seed");
    run_experiment(&other, &options(&three, 2, false, false)).unwrap();
    let events = |dir: &Path| std::fs::read(dir.join("table-6.6/run-000/events.csv")).unwrap();
    assert_ne!(events(&one), events(&three));
    for d in [one, two, three] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn resume_recomputes_only_unfinished_runs() {
    let out = scratch("resume");
    let s = script("table-4.1")
        .with_replicates(3)
        .with_iterations(4_000);
    let first = run_experiment(&s, &options(&out, 2, false, false)).unwrap();
    let dir = first.dir.clone();
    let reference = tree(&dir);
    // A killed invocation leaves run-001 without its summary.json (written last) and with a
    // half-written events file; run-000 and run-002 are finished.
    std::fs::remove_file(dir.join("run-001/summary.json")).unwrap();
    std::fs::write(
        dir.join("run-001/events.csv"),
        b"iteration,robot,kind,x,y\n1,0,repul",
    )
    .unwrap();
    let stamp = |p: &Path| std::fs::metadata(p).unwrap().modified().unwrap();
    let finished = dir.join("run-000/events.csv");
    let before = stamp(&finished);
    std::thread::sleep(std::time::Duration::from_millis(20));
    let again = run_experiment(&s, &options(&out, 2, true, false)).unwrap();
    assert_eq!(again.resumed, 2, "two finished runs were kept");
    assert_eq!(stamp(&finished), before, "a finished run was not rewritten");
    assert_eq!(
        tree(&dir),
        reference,
        "the resumed experiment equals the uninterrupted one"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

/// The error of a refused resume, after checking that nothing was run or rewritten.
fn refused_resume(s: &Script, out: &Path) -> String {
    let dir = out.join(&s.name);
    let before = tree(&dir);
    let error = run_experiment(s, &options(out, 2, true, false))
        .expect_err("resume refuses to mix runs of different settings")
        .to_string();
    assert_eq!(tree(&dir), before, "a refused resume changes no file");
    assert!(
        error.contains("cannot resume") && error.contains("new folder"),
        "{error}"
    );
    error
}

#[test]
fn resume_adds_replicates_but_refuses_another_scale_seed_or_script() {
    let out = scratch("resume-mix");
    let base = script("table-4.1").with_iterations(3_000);
    run_experiment(
        &base.with_replicates(2).scaled(0.5),
        &options(&out, 2, false, false),
    )
    .unwrap();
    // The full length with more replicates: the kept runs are half as long.
    let error = refused_resume(&base.with_replicates(4), &out);
    assert!(
        error.contains("run-000")
            && error.contains("iterations of phase `")
            && error.contains("1500 in the kept run, 3000 now"),
        "{error}"
    );
    // The same iterations reached by another scale are refused too (scale is recorded).
    let error = refused_resume(&base.with_iterations(1_500).with_replicates(4), &out);
    assert!(
        error.contains("scale: 0.5 in the kept run, 1 now"),
        "{error}"
    );
    // Another seed.
    let mut reseeded = base.with_replicates(4).scaled(0.5);
    reseeded.seed += 1;
    let error = refused_resume(&reseeded, &out);
    assert!(error.contains("seed: "), "{error}");
    // Another setting of the script.
    let mut retuned = base.with_replicates(4).scaled(0.5);
    retuned.trajectory_stride += 1;
    let error = refused_resume(&retuned, &out);
    assert!(error.contains("the script's other settings"), "{error}");
    // A run made before runs recorded their settings is checked on what its summary.json
    // records: the iterations and the seed.
    let dir = out.join(&base.name);
    std::fs::remove_file(dir.join("run-001/settings.json")).unwrap();
    std::fs::remove_file(dir.join("run-000/settings.json")).unwrap();
    let error = refused_resume(&base.with_replicates(2), &out);
    assert!(
        error.contains("run-000") && error.contains("1500 in the kept run, 3000 now"),
        "{error}"
    );
    let mut reseeded = base.with_replicates(2).scaled(0.5);
    reseeded.seed += 1;
    let error = refused_resume(&reseeded, &out);
    assert!(error.contains("seed of controller 0: "), "{error}");
    let kept = run_experiment(
        &base.with_replicates(2).scaled(0.5),
        &options(&out, 2, true, false),
    )
    .unwrap();
    assert_eq!(
        kept.resumed, 2,
        "the legacy runs agree with what they record"
    );
    // The same settings with more replicates: the two kept, two more made, and the whole
    // equals a clean run of four.
    run_experiment(
        &base.with_replicates(2).scaled(0.5),
        &options(&out, 2, false, false),
    )
    .unwrap();
    let more = run_experiment(
        &base.with_replicates(4).scaled(0.5),
        &options(&out, 2, true, false),
    )
    .unwrap();
    assert_eq!(more.resumed, 2);
    let clean = scratch("resume-mix-clean");
    run_experiment(
        &base.with_replicates(4).scaled(0.5),
        &options(&clean, 2, false, false),
    )
    .unwrap();
    assert_eq!(tree(&dir), tree(&clean.join(&base.name)));
    std::fs::remove_dir_all(&out).unwrap();
    std::fs::remove_dir_all(&clean).unwrap();
}

#[test]
fn bad_scripts_fail_before_any_run_with_the_file_named() {
    let out = scratch("bad");
    let mut s = script("table-4.1");
    s.phases[0].start_poses = vec!["nowhere".into()];
    let err = run_experiment(&s, &options(&out, 1, false, false))
        .unwrap_err()
        .to_string();
    assert!(err.contains("nowhere") && err.contains("corridor"), "{err}");
    let mut s = script("table-4.1");
    let mut bad = toml::Table::new();
    bad.insert("columns".into(), toml::Value::String("many".into()));
    s.controller = bad;
    let err = run_experiment(&s, &options(&out, 1, false, false))
        .unwrap_err()
        .to_string();
    assert!(err.contains("columns"), "{err}");
    assert!(
        std::fs::read_dir(&out).unwrap().next().is_none(),
        "nothing was written"
    );
    std::fs::remove_dir_all(&out).unwrap();
}
