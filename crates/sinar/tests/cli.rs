//! The `sinar` binary: sense readings are exact, validate explains errors, render writes PNGs.

use std::process::Command;

fn sinar() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sinar"))
}

fn write_temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sinar-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const ROOM: &str = r#"
size = [120, 80]
robot = { range = 50 }
[[start]]
name = "a"
x = 40
y = 30
heading_deg = 20
[[object]]
name = "box"
shape = "rectangle"
centre = [70, 40]
size = [10, 20]
[[object]]
name = "ball"
shape = "disc"
centre = [40, 60]
radius = 6
class = "attractive"
"#;

/// True distance from `o` along angle `a` to the room's walls, the box and the ball, computed
/// independently of the simulator (slabs and the quadratic formula).
fn true_distance(o: (f64, f64), a: f64) -> f64 {
    let (dx, dy) = (a.to_radians().cos(), a.to_radians().sin());
    let mut best = f64::INFINITY;
    // Room walls.
    if dx > 0.0 {
        best = best.min((120.0 - o.0) / dx);
    }
    if dx < 0.0 {
        best = best.min(-o.0 / dx);
    }
    if dy > 0.0 {
        best = best.min((80.0 - o.1) / dy);
    }
    if dy < 0.0 {
        best = best.min(-o.1 / dy);
    }
    // Box x 65..75, y 30..50 (slab method).
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for (p, d, lo, hi) in [(o.0, dx, 65.0, 75.0), (o.1, dy, 30.0, 50.0)] {
        if d.abs() < 1e-300 {
            if p < lo || p > hi {
                t0 = f64::INFINITY;
            }
        } else {
            let (a, b) = ((lo - p) / d, (hi - p) / d);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    if t0 <= t1 {
        best = best.min(t0);
    }
    // Ball centre (40, 60), radius 6.
    let (ox, oy) = (o.0 - 40.0, o.1 - 60.0);
    let b = ox * dx + oy * dy;
    let c = ox * ox + oy * oy - 36.0;
    let disc = b * b - c;
    if disc >= 0.0 {
        let t = -b - disc.sqrt();
        if t >= 0.0 {
            best = best.min(t);
        }
    }
    best
}

#[test]
fn sense_no_noise_json_is_exact() {
    let path = write_temp("room.toml", ROOM);
    for pose in ["40,30,20", "60,40,180", "20,70,-45", "100,10,135"] {
        let out = sinar()
            .args(["sense"])
            .arg(&path)
            .args(["--pose", pose, "--no-noise", "--json"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let p: Vec<f64> = pose.split(',').map(|s| s.parse().unwrap()).collect();
        let rays = v["rays"].as_array().unwrap();
        assert_eq!(rays.len(), 67);
        for (i, r) in rays.iter().enumerate() {
            let angle = p[2] - 90.0 + i as f64 * 180.0 / 66.0;
            assert!((r["angle_deg"].as_f64().unwrap() - (angle - p[2])).abs() < 1e-9);
            let t = true_distance((p[0], p[1]), angle);
            let distance = r["distance"].as_f64().unwrap();
            if t <= 53.0 {
                let range = r["range"].as_f64().unwrap();
                assert!(
                    (range - t).abs() < 1e-9,
                    "pose {pose} ray {i}: {range} vs {t}"
                );
                assert!(
                    (distance - (t - 3.0) / 50.0).abs() < 1e-9,
                    "pose {pose} ray {i}"
                );
            } else {
                assert!(r["range"].is_null());
                assert_eq!(distance, 1.0);
                assert_eq!(r["colour"].as_f64().unwrap(), 0.0);
            }
        }
    }
    // --robot N takes the start pose; a text table works too.
    let out = sinar()
        .arg("sense")
        .arg(&path)
        .args(["--robot", "0"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("object[0] (box)"));
    let out = sinar()
        .arg("sense")
        .arg(&path)
        .args(["--robot", "3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let out = sinar()
        .arg("sense")
        .arg(&path)
        .args(["--pose", "70,40,0"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "a pose inside the box is refused"
    );
}

#[test]
fn validate_explains_errors_and_prints_the_resolved_world() {
    let path = write_temp("good.toml", ROOM);
    let out = sinar()
        .arg("validate")
        .arg(&path)
        .arg("--json")
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let objects = v["objects"].as_array().unwrap();
    assert_eq!(objects[0]["shape"]["vertices"].as_array().unwrap().len(), 4);
    assert_eq!(objects[1]["shape"]["kind"], "disc");
    assert_eq!(objects[1]["shape"]["radius"], 6.0);
    assert_eq!(objects[1]["class"], "attractive");
    assert_eq!(objects[1]["colour"], "yellow");
    assert_eq!(v["start"][0]["name"], "a");
    assert_eq!(v["robot"]["rays"], 67);

    let bad = write_temp("bad.toml", &ROOM.replace("radius = 6", "radius = -6"));
    let out = sinar().arg("validate").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml:18:10") && err.contains("object[1].radius"),
        "{err}"
    );
}

#[test]
fn render_writes_a_png_for_every_bundled_environment() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    let out_dir = std::env::temp_dir().join(format!("sinar-cli-render-{}", std::process::id()));
    for name in ["simple", "corridor", "diverse", "maze", "dynamic", "multi"] {
        let env = dir.join(format!("{name}.toml"));
        let out = out_dir.join(format!("{name}.png"));
        let status = sinar().arg("validate").arg(&env).status().unwrap();
        assert!(status.success(), "{name} validates");
        let status = sinar()
            .arg("render")
            .arg(&env)
            .arg("-o")
            .arg(&out)
            .status()
            .unwrap();
        assert!(status.success(), "{name} renders");
        assert_eq!(&std::fs::read(&out).unwrap()[1..4], b"PNG");
    }
    std::fs::remove_dir_all(&out_dir).ok();
}

/// When the reader of the output goes away (`sinar sense ... | head`), the command stops
/// quietly with the status of a tool the closed pipe ended, not a panic.
#[test]
fn a_closed_output_pipe_ends_the_command_quietly() {
    let path = write_temp("pipe.toml", ROOM);
    for json in [false, true] {
        // The reading end is closed before the command writes anything.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let mut command = sinar();
        command.arg("sense").arg(&path).arg("--no-noise");
        if json {
            command.arg("--json");
        }
        let out = command
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr, "", "nothing on stderr");
        assert_eq!(out.status.code(), Some(141), "{stderr}");
    }
}

/// A pose where no robot can stand is an error naming why, with nothing on stdout.
#[test]
fn sense_refuses_a_pose_outside_the_room_or_inside_an_object() {
    let path = write_temp("refuse.toml", ROOM);
    let open_room = write_temp(
        "open.toml",
        &ROOM.replace("[[start]]", "walls = false\n[[start]]"),
    );
    for (env, pose, why) in [
        (&path, "-100,-100,0", "is not inside the 120×80 room"),
        (&path, "200,40,90", "is not inside the 120×80 room"),
        (&open_room, "40,-30,0", "is not inside the 120×80 room"),
        (&path, "70,40,0", "overlaps or touches object[0]"),
        (&path, "40,60,0", "overlaps or touches object[1]"),
        (&path, "117,40,0", "overlaps or touches wall:right"),
    ] {
        let out = sinar()
            .arg("sense")
            .arg(env)
            .args(["--pose", pose])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{pose}: {stderr}");
        assert!(out.stdout.is_empty(), "{pose}");
        assert!(
            stderr.starts_with("error: cannot place the robot in "),
            "{stderr}"
        );
        assert!(stderr.contains(why), "{pose}: {stderr}");
    }
}

/// Without a display the desktop app cannot open its window: an error and a failure status.
#[test]
fn gui_without_a_display_fails() {
    let out = sinar()
        .args(["gui", "--exit-after", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cannot open the window"), "{stderr}");
}

/// An error says each of its causes once: writing a picture over a directory.
#[test]
fn error_messages_say_each_cause_once() {
    let dir = std::env::temp_dir().join(format!("sinar-cli-dir-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let env = write_temp("dir.toml", ROOM);
    let out = sinar()
        .arg("render")
        .arg(&env)
        .arg("-o")
        .arg(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with(&format!("error: cannot write {}: ", dir.display())),
        "{stderr}"
    );
    assert_eq!(stderr.matches("cannot write").count(), 1, "{stderr}");
    assert_eq!(stderr.matches("os error").count(), 1, "{stderr}");
    // A missing file read by a library error with a source of its own.
    let out = sinar()
        .args(["run", "/nonexistent/experiment.toml"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.matches("os error").count(), 1, "{stderr}");
    assert!(stderr.contains("/nonexistent/experiment.toml"), "{stderr}");
}

/// `sinar sweep` in two shards and `sinar merge` give the bytes of an unsharded sweep; a bad
/// sweep file fails before anything runs, naming the file, line and field.
#[test]
fn sweep_shards_merge_and_bad_files() {
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let script = write_temp(
        "cli-sweep-script.toml",
        "name = \"cli-tiny\"\nseed = 5\nreplicates = 2\nvariant = \"punishment\"\n[[phase]]\nname = \"corridor\"\nenvironment = \"corridor.toml\"\niterations = 200\nstart_poses = [\"left\", \"right\"]\n",
    );
    let dir = script.parent().unwrap().to_path_buf();
    let sweep = write_temp(
        "cli-sweep.toml",
        "name = \"cli\"\nscripts = [\"cli-sweep-script.toml\"]\n[[condition]]\nname = \"printed\"\n[[axis]]\nname = \"beta\"\nparam = \"repulsion.beta\"\nlevels = [1.1, 1.2]\n",
    );
    let run = |extra: &[&str], out: &str| {
        let status = sinar()
            .arg("sweep")
            .arg(&sweep)
            .args(["--quiet", "--no-pictures", "--jobs", "2", "--environments"])
            .arg(repo.join("environments"))
            .arg("-o")
            .arg(dir.join(out))
            .args(extra)
            .status()
            .unwrap();
        assert!(status.success());
    };
    run(&[], "cli-whole");
    run(&["--shard", "0/2"], "cli-shard-0");
    run(&["--shard", "1/2"], "cli-shard-1");
    let merged = sinar()
        .args(["merge", "--quiet"])
        .arg(dir.join("cli-merged"))
        .arg(dir.join("cli-shard-0"))
        .arg(dir.join("cli-shard-1"))
        .output()
        .unwrap();
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    for file in [
        "results.csv",
        "sweep.md",
        "cli-tiny.png",
        "design.json",
        "beta=1.2/cli-tiny/run-001/events.csv",
    ] {
        let whole = std::fs::read(dir.join("cli-whole/cli").join(file)).unwrap();
        let joined = std::fs::read(dir.join("cli-merged/cli").join(file)).unwrap();
        assert!(whole == joined, "{file} differs");
    }
    let csv = std::fs::read_to_string(dir.join("cli-whole/cli/results.csv")).unwrap();
    let metrics: std::collections::BTreeSet<&str> = csv
        .lines()
        .skip(1)
        .filter_map(|line| line.split(',').nth(9))
        .collect();
    for measure in [
        "collisions",
        "captures",
        "monotonies",
        "collisions_stabilised",
    ] {
        assert!(metrics.contains(measure), "{measure} missing");
    }
    assert!(metrics.iter().any(|m| m.starts_with("diagnostic.")));
    // One row per condition, replicate and metric: every run reports the same metrics.
    assert_eq!(csv.lines().count(), 1 + 3 * 2 * metrics.len());

    let bad = write_temp(
        "cli-bad-sweep.toml",
        "name = \"bad\"\nscripts = [\"cli-sweep-script.toml\"]\n[[condition]]\nname = \"x\"\ncontroller = { repulsion = { betta = 1 } }\n",
    );
    let out = sinar()
        .arg("sweep")
        .arg(&bad)
        .arg("-o")
        .arg(dir.join("cli-bad"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cli-bad-sweep.toml:5:30: field `condition[1].controller.repulsion.betta`: unknown parameter"),
        "{err}"
    );
    assert!(
        !dir.join("cli-bad").exists(),
        "nothing is written for a bad sweep file"
    );
}

/// `sinar gui FILE` refuses a file it cannot open before opening a window (no display is
/// needed to see it); a file whose only problem is a robot inside an object passes to the
/// window, where the editor shows the problem.
#[test]
fn gui_refuses_a_broken_file_before_opening_a_window() {
    let broken = write_temp("gui-broken.toml", "name = \"broken\"\nsize = [150, 100\n");
    let missing = broken.with_file_name("gui-missing.toml");
    for (path, why) in [
        (&broken, "gui-broken.toml:"),
        (&missing, "cannot read the file"),
    ] {
        let out = sinar()
            .arg("gui")
            .arg(path)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("WAYLAND_SOCKET")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains(why), "{stderr}");
        assert!(!stderr.contains("cannot open the window"), "{stderr}");
    }
    let inside = write_temp(
        "gui-inside.toml",
        "size = [100, 80]\n[[start]]\nname = \"a\"\nx = 50\ny = 40\n[[object]]\nshape = \"disc\"\ncentre = [50, 40]\nradius = 8\n",
    );
    let out = sinar()
        .arg("gui")
        .arg(&inside)
        .args(["--exit-after", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("cannot open the window"), "{stderr}");
}

/// `sinar rooms`: draws a family's rooms as environment files and a contact sheet.
#[test]
fn rooms_writes_files_that_parse_and_a_sheet() {
    let dir = std::env::temp_dir().join(format!("sinar-rooms-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = sinar()
        .args(["rooms", "rich", "--count", "3", "--seed", "1", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 3, "{files:?}");
    for (i, f) in files.iter().enumerate() {
        assert!(f.ends_with(format!("rich-s1-{i:03}.toml")), "{f:?}");
        let env = sinar_world::Environment::load(f).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(env.start_poses().len(), 2);
    }
    let sheet = std::fs::read(dir.join("sheet.png")).unwrap();
    assert!(sheet.starts_with(b"\x89PNG"));

    // An unknown family and a broken family file are refused with the reason.
    let out = sinar()
        .args(["rooms", "cave", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown family"));
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "family = \"rich\"\nattempts = 5\nwidht = [1, 2]\n").unwrap();
    let out = sinar()
        .args(["rooms", "rich", "--family-file"])
        .arg(&bad)
        .arg("-o")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:3:1"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
