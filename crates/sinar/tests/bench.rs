//! `sinar bench --smoke` runs end to end and writes its JSON (timings are not asserted: the
//! machine is noisy).

use std::process::Command;

#[test]
fn bench_smoke_prints_a_table_and_writes_json() {
    let dir = std::env::temp_dir().join(format!("sinar-bench-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("bench.json");
    let out = Command::new(env!("CARGO_BIN_EXE_sinar"))
        .args(["bench", "--smoke", "--scaling", "--json"])
        .arg(&json)
        .arg("--environments")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/../../environments"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for word in [
        "diverse",
        "maze",
        "simple",
        "loop x100",
        "full run",
        "scaling by edges",
    ] {
        assert!(stdout.contains(word), "no `{word}` in:\n{stdout}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["smoke"], true);
    assert!(v["cores"].as_u64().unwrap() >= 1);
    let envs = v["environments"].as_array().unwrap();
    assert_eq!(envs.len(), 3);
    for e in envs {
        assert!(e["world_iterations_per_s"].as_f64().unwrap() > 0.0);
        assert_eq!(
            e["controller_iterations_per_s"].as_array().unwrap().len(),
            3
        );
        assert_eq!(
            e["loop_robot_iterations_per_s"].as_array().unwrap().len(),
            3
        );
    }
    assert!(v["full_run_seconds"].as_f64().unwrap() > 0.0);
    let extensions: Vec<&str> = v["extension_iterations_per_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|pair| pair[0].as_str().unwrap())
        .collect();
    assert_eq!(
        extensions,
        ["full", "symmetric", "memory", "evolved", "all three"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}
