//! `sinar run` (the README's main job), `sinar compare` and `sinar reproduce`, as a user runs them.

use std::path::{Path, PathBuf};
use std::process::Command;

fn sinar() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sinar"));
    c.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."));
    c
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinar-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn the_default_experiment_runs_and_says_where_the_pictures_are() {
    let out = scratch("default");
    let result = sinar()
        .args(["run", "--replicates", "2", "--iterations", "1500", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(
        stdout.contains("# table-4.1") && stdout.contains("72.16"),
        "{stdout}"
    );
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(stderr.contains("final.png"), "{stderr}");
    for file in [
        "summary.md",
        "summary.csv",
        "summary.json",
        "run-000/final.png",
        "run-001/learning.png",
    ] {
        assert!(out.join("table-4.1").join(file).is_file(), "missing {file}");
    }
    // compare: an experiment against itself has no difference.
    let dir = out.join("table-4.1");
    let result = sinar().arg("compare").arg(&dir).arg(&dir).output().unwrap();
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let text = String::from_utf8_lossy(&result.stdout);
    assert!(text.contains("Two-sided Mann-Whitney U"), "{text}");
    // Every tested metric: the same mean, p = 1, no effect.
    let rows: Vec<Vec<&str>> = text
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| metric") && l.contains("±"))
        .map(|l| l.split('|').map(str::trim).collect())
        .collect();
    assert!(rows.len() >= 6, "{text}");
    for cells in rows {
        // | metric | A mean ± sd | B mean ± sd | A median | B median | U | p | test | r | P |
        assert_eq!(cells[2], cells[3], "{cells:?}");
        assert_eq!(cells[4], cells[5], "{cells:?}");
        assert_eq!(cells[7], "1.000", "{cells:?}");
        assert_eq!(cells[9], "+0.00", "{cells:?}");
        assert_eq!(cells[10], "0.50", "{cells:?}");
    }
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_bad_script_is_an_error_naming_the_file_and_field() {
    let out = scratch("bad");
    std::fs::create_dir_all(&out).unwrap();
    let script = out.join("bad.toml");
    std::fs::write(
        &script,
        "name = \"x\"\nseed = 1\nreplicates = 1\nvariant = \"fast\"\n",
    )
    .unwrap();
    let result = sinar().arg("run").arg(&script).output().unwrap();
    assert!(!result.status.success());
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(
        stderr.contains("bad.toml:4") && stderr.contains("variant"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn reproduce_writes_a_report_with_verdicts() {
    let out = scratch("reproduce");
    let report = out.join("reproduction.md");
    let result = sinar()
        .args([
            "reproduce",
            "--scale",
            "0.01",
            "-q",
            "--only",
            "table-6.6",
            "--only",
            "table-6.7",
            "-o",
        ])
        .arg(&out)
        .arg("--report")
        .arg(&report)
        .output()
        .unwrap();
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let text = std::fs::read_to_string(&report).unwrap();
    assert!(
        text.contains("## Verdicts") && text.contains("Four robots"),
        "{text}"
    );
    assert!(
        text.contains("## table-6.7") && text.contains("reproduction/table-6.7-best-final.png"),
        "{text}"
    );
    assert!(
        out.join("reproduction/table-6.7-worst-learning.png")
            .is_file()
    );
    // The verdict follows from the runs: captures summed over every run of the counted phase.
    let captures = |experiment: &str| -> u64 {
        let dir = out.join(experiment);
        let mut total = 0;
        for run in std::fs::read_dir(&dir).unwrap() {
            let path = run.unwrap().path().join("summary.json");
            if let Ok(text) = std::fs::read_to_string(&path) {
                let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
                let phase = summary["phases"].as_array().unwrap().last().unwrap();
                total += phase["total"]["captures"].as_u64().unwrap();
            }
        }
        total
    };
    let (two, four) = (captures("table-6.6"), captures("table-6.7"));
    let holds = two == 0 || four as f64 / two as f64 >= 1.8;
    let line = text
        .lines()
        .find(|l| l.contains("Four robots capture"))
        .unwrap_or_else(|| panic!("no verdict on four robots:\n{text}"));
    let verdict = if holds {
        "**holds**"
    } else {
        "**does not hold**"
    };
    assert!(line.starts_with(&format!("- {verdict}")), "{line}");
    assert!(
        line.contains(&format!("{two} with 2 robots, {four} with 4")),
        "{two}, {four}: {line}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

/// Runs `sinar` with `args`; (success, stderr).
fn sinar_in(args: &[&str], out: &Path) -> (bool, String) {
    let result = sinar().args(args).arg("-o").arg(out).output().unwrap();
    (
        result.status.success(),
        String::from_utf8_lossy(&result.stderr).into_owned(),
    )
}

#[test]
fn run_resume_refuses_runs_of_another_scale_or_seed() {
    let out = scratch("resume-mix");
    let quick = ["run", "-q", "--no-pictures", "--iterations", "2000"];
    let (ok, stderr) = sinar_in(
        &[&quick[..], &["--replicates", "2", "--scale", "0.1"]].concat(),
        &out,
    );
    assert!(ok, "{stderr}");
    // More replicates at the full length: refused, naming the run, the difference and the way out.
    let (ok, stderr) = sinar_in(
        &[&quick[..], &["--replicates", "4", "--resume"]].concat(),
        &out,
    );
    assert!(!ok, "a resume mixing scales succeeded");
    assert!(
        stderr.contains("run-000: cannot resume")
            && stderr.contains("200 in the kept run, 2000 now")
            && stderr.contains("new folder"),
        "{stderr}"
    );
    // The same script edited to another seed, resumed into the same folder.
    let script = out.join("reseeded.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/table-4.1.toml"),
    )
    .unwrap();
    std::fs::write(&script, text.replace("seed = 41", "seed = 42")).unwrap();
    let script = script.to_str().unwrap();
    let (ok, stderr) = sinar_in(
        &[
            &quick[..],
            &[script, "--replicates", "2", "--scale", "0.1", "--resume"],
        ]
        .concat(),
        &out,
    );
    assert!(!ok, "a resume mixing seeds succeeded");
    assert!(
        stderr.contains("seed: 41 in the kept run, 42 now"),
        "{stderr}"
    );
    // The same settings with more replicates: resumed.
    let (ok, stderr) = sinar_in(
        &[
            &quick[..],
            &["--replicates", "3", "--scale", "0.1", "--resume"],
        ]
        .concat(),
        &out,
    );
    assert!(ok, "{stderr}");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn reproduce_resume_refuses_runs_of_another_scale() {
    let out = scratch("reproduce-resume");
    let report = out.join("reproduction.md");
    let report = report.to_str().unwrap();
    let args = |scale: &'static str| {
        vec![
            "reproduce",
            "-q",
            "--only",
            "table-6.6",
            "--scale",
            scale,
            "--report",
            report,
        ]
    };
    let (ok, stderr) = sinar_in(&args("0.01"), &out);
    assert!(ok, "{stderr}");
    let (ok, stderr) = sinar_in(&[&args("0.02")[..], &["--resume"]].concat(), &out);
    assert!(!ok, "a resume mixing scales succeeded");
    assert!(
        stderr.contains("cannot resume") && stderr.contains("in the kept run"),
        "{stderr}"
    );
    let (ok, stderr) = sinar_in(&[&args("0.01")[..], &["--resume"]].concat(), &out);
    assert!(ok, "{stderr}");
    std::fs::remove_dir_all(&out).unwrap();
}
