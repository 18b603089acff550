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
    assert!(
        text.contains("Mann-Whitney") || text.contains("U"),
        "{text}"
    );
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
    std::fs::remove_dir_all(&out).unwrap();
}
