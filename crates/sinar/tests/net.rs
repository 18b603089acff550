//! `sinar serve` and `sinar connect` as processes on loopback: networked runs reproduce
//! `sinar run` byte for byte, faults leave valid outputs, and the Python example works.
//! Every child process is waited for with a deadline and killed past it.

use std::io::{BufRead, BufReader, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

const DEADLINE: Duration = Duration::from_secs(60);

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_sinar")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn environment(name: &str) -> String {
    repo().join("environments").join(name).display().to_string()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir()
        .join(format!("sinar-net-tests-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Waits for a child, killing it past the deadline.
fn wait(child: &mut Child, what: &str) -> ExitStatus {
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if started.elapsed() > DEADLINE {
            let _ = child.kill();
            panic!("{what} did not finish within {DEADLINE:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// A running `sinar serve` with its stderr collected.
struct Serve {
    child: Child,
    addr: String,
    stderr: Arc<Mutex<Vec<String>>>,
}

impl Serve {
    fn start(args: &[&str]) -> Serve {
        let mut child = Command::new(bin())
            .arg("serve")
            .args(args)
            .args(["--bind", "127.0.0.1:0", "--quiet"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let stderr = Arc::new(Mutex::new(Vec::new()));
        let lines = Arc::clone(&stderr);
        let pipe = child.stderr.take().unwrap();
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                if let Some(rest) = line.split("listening on ").nth(1) {
                    let _ = tx.send(rest.split(';').next().unwrap().to_string());
                }
                lines.lock().unwrap().push(line);
            }
        });
        let addr = match rx.recv_timeout(Duration::from_secs(20)) {
            Ok(addr) => addr,
            Err(_) => {
                let _ = child.kill();
                panic!(
                    "serve did not start listening: {:?}",
                    stderr.lock().unwrap()
                );
            }
        };
        Serve {
            child,
            addr,
            stderr,
        }
    }

    fn finish(mut self) -> (ExitStatus, String) {
        let status = wait(&mut self.child, "sinar serve");
        // Let the reader thread collect the last lines.
        std::thread::sleep(Duration::from_millis(50));
        let text = self.stderr.lock().unwrap().join("\n");
        (status, text)
    }
}

fn connect(addr: &str, extra: &[&str]) -> Child {
    Command::new(bin())
        .args(["connect", addr, "--quiet"])
        .args(extra)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// Writes a one-phase, one-replicate script equivalent to a `sinar serve` invocation.
fn script(
    dir: &Path,
    env: &str,
    robots: usize,
    poses: &[&str],
    iterations: u64,
    seed: u64,
    phase: &str,
) -> PathBuf {
    let poses: Vec<String> = poses.iter().map(|p| format!("\"{p}\"")).collect();
    let text = format!(
        "name = \"net-eq\"\ndescription = \"in-process twin of a networked run\"\nseed = {seed}\nreplicates = 1\n\
         variant = \"full\"\ntrajectory_stride = 10\n\n[[phase]]\nname = \"{phase}\"\nenvironment = \"{}\"\n\
         iterations = {iterations}\nstart_poses = [{}]\nassign = \"fixed\"\nrobots = {robots}\n",
        environment(env),
        poses.join(", ")
    );
    let path = dir.join("script.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run_in_process(dir: &Path, script: &Path) -> PathBuf {
    let out = dir.join("in-process");
    let status = Command::new(bin())
        .args([
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--no-pictures",
            "--jobs",
            "1",
            "--out",
        ])
        .arg(&out)
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "sinar run failed");
    out.join("net-eq").join("run-000")
}

fn assert_same_file(a: &Path, b: &Path) {
    let (x, y) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(x == y, "{} and {} differ", a.display(), b.display());
}

#[test]
fn one_remote_conar_reproduces_sinar_run_byte_for_byte() {
    let dir = scratch("one");
    let script = script(&dir, "simple.toml", 1, &["centre"], 3000, 7, "simple");
    let expected = run_in_process(&dir, &script);
    let out = dir.join("networked");
    let serve = Serve::start(&[
        &environment("simple.toml"),
        "--seed",
        "7",
        "--iterations",
        "3000",
        "--start-pose",
        "centre",
        "--no-pictures",
        "--out",
        out.to_str().unwrap(),
    ]);
    let mut client = connect(&serve.addr, &["--variant", "full"]);
    assert!(wait(&mut client, "sinar connect").success());
    let (status, log) = serve.finish();
    assert!(status.success(), "{log}");
    let events = std::fs::read_to_string(out.join("events.csv")).unwrap();
    assert!(
        events.lines().count() > 1,
        "the run should have some events to compare"
    );
    assert_same_file(&expected.join("events.csv"), &out.join("events.csv"));
    assert_same_file(
        &expected.join("trajectory.csv"),
        &out.join("trajectory.csv"),
    );
    let record = read_json(&out.join("serve.json"));
    assert_eq!(record["robots"][0]["status"], "ok");
    assert_eq!(record["robots"][0]["counters"]["frames"], 3000);
    // The server asked the controller to save its state next to the outputs.
    assert!(out.join("controller-0.json").is_file());
    assert!(out.join("summary.json").is_file());
}

#[test]
fn four_remote_conars_reproduce_a_four_robot_sinar_run() {
    let dir = scratch("four");
    let poses = ["south-west", "south-east", "north-east", "north-west"];
    let script = script(&dir, "multi.toml", 4, &poses, 1500, 11, "multi");
    let expected = run_in_process(&dir, &script);
    let out = dir.join("networked");
    let mut args = vec![environment("multi.toml")];
    args.extend(
        [
            "--robots",
            "4",
            "--seed",
            "11",
            "--iterations",
            "1500",
            "--out",
            out.to_str().unwrap(),
            "--start-pose",
        ]
        .map(String::from),
    );
    args.extend(poses.map(String::from));
    let serve = Serve::start(&args.iter().map(String::as_str).collect::<Vec<_>>());
    // Half of them on the binary encoding: both must give the same run.
    let mut clients: Vec<Child> = (0..4)
        .map(|i| {
            connect(
                &serve.addr,
                &["--encoding", if i % 2 == 0 { "json" } else { "binary" }],
            )
        })
        .collect();
    for client in &mut clients {
        assert!(wait(client, "sinar connect").success());
    }
    let (status, log) = serve.finish();
    assert!(status.success(), "{log}");
    assert_same_file(&expected.join("events.csv"), &out.join("events.csv"));
    assert_same_file(
        &expected.join("trajectory.csv"),
        &out.join("trajectory.csv"),
    );
    let record = read_json(&out.join("serve.json"));
    let robots = record["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 4);
    assert!(robots.iter().all(|r| r["status"] == "ok"));
    assert_eq!(
        robots.iter().filter(|r| r["encoding"] == "binary").count(),
        2
    );
    for file in ["final.png", "learning.png", "summary.json"] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
}

/// A hand-written client: answers `answers` frames (turning by 1°), then either closes the
/// connection or goes silent for `hang`.
fn raw_client(addr: &str, answers: usize, hang: Option<Duration>) -> std::thread::JoinHandle<()> {
    let addr = addr.to_string();
    std::thread::spawn(move || {
        let stream = TcpStream::connect(&addr).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(20)))
            .unwrap();
        let mut writer = stream.try_clone().unwrap();
        let mut reader = BufReader::new(stream);
        writer
            .write_all(b"{\"type\":\"hello\",\"protocol\":1,\"client\":\"quitter\"}\n")
            .unwrap();
        let mut line = String::new();
        let mut frames = 0;
        while frames < answers {
            line.clear();
            if reader.read_line(&mut line).unwrap_or(0) == 0 {
                return;
            }
            if line.contains("\"type\":\"frame\"") {
                writer
                    .write_all(b"{\"type\":\"command\",\"command\":{\"direction_deg\":1,\"velocity_delta\":0}}\n")
                    .unwrap();
                frames += 1;
            }
        }
        if let Some(hang) = hang {
            std::thread::sleep(hang);
        }
    })
}

#[test]
fn a_controller_that_disconnects_mid_run_stops_its_robot_and_the_run_completes() {
    let dir = scratch("disconnect");
    let out = dir.join("out");
    let serve = Serve::start(&[
        &environment("multi.toml"),
        "--robots",
        "2",
        "--iterations",
        "1000",
        "--no-pictures",
        "--out",
        out.to_str().unwrap(),
    ]);
    let quitter = raw_client(&serve.addr, 100, None);
    let mut conar = connect(&serve.addr, &[]);
    quitter.join().unwrap();
    assert!(wait(&mut conar, "sinar connect").success());
    let (status, log) = serve.finish();
    assert!(status.success(), "{log}");
    assert!(log.contains("disconnected at iteration 101"), "{log}");
    let record = read_json(&out.join("serve.json"));
    assert_eq!(record["iterations_run"], 1000);
    let robots = record["robots"].as_array().unwrap();
    let quit = robots.iter().find(|r| r["client"] == "quitter").unwrap();
    assert_eq!(
        (quit["status"].as_str(), quit["fault_iteration"].as_u64()),
        (Some("disconnected"), Some(101))
    );
    let stayed = robots.iter().find(|r| r["client"] != "quitter").unwrap();
    assert_eq!(stayed["status"], "ok");
    // The stopped robot stays where it was from iteration 101 on.
    let robot = quit["robot"].as_u64().unwrap().to_string();
    let trajectory = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let positions: Vec<(u64, String)> = trajectory
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[1] == robot).then(|| (f[0].parse().unwrap(), format!("{},{}", f[2], f[3])))
        })
        .collect();
    let after: Vec<&String> = positions
        .iter()
        .filter(|(i, _)| *i >= 110)
        .map(|(_, p)| p)
        .collect();
    assert!(
        after.len() > 50 && after.iter().all(|p| *p == after[0]),
        "the robot kept moving"
    );
    sinar_lab::metrics::read_events_file(&out.join("events.csv")).expect("valid events.csv");
    sinar_lab::summary::RunSummary::read(&out.join("summary.json")).expect("valid summary.json");
}

#[test]
fn a_silent_controller_ends_the_run_under_end_run_and_late_comers_are_refused() {
    let dir = scratch("timeout");
    let out = dir.join("out");
    let serve = Serve::start(&[
        &environment("simple.toml"),
        "--iterations",
        "100000",
        "--timeout-ms",
        "1500",
        "--on-disconnect",
        "end-run",
        "--out",
        out.to_str().unwrap(),
    ]);
    let sleeper = raw_client(&serve.addr, 50, Some(Duration::from_secs(3)));
    // While the server waits for the silent one, a second controller asks to join.
    std::thread::sleep(Duration::from_millis(300));
    let late = connect(&serve.addr, &[]);
    let late = late.wait_with_output().unwrap();
    let late_err = String::from_utf8_lossy(&late.stderr);
    assert!(!late.status.success());
    assert!(
        late_err.contains("refused")
            && (late_err.contains("full") || late_err.contains("finished")),
        "{late_err}"
    );
    let (status, log) = serve.finish();
    assert!(!status.success(), "an ended run is reported as a failure");
    assert!(
        log.contains("robot 0") && log.contains("timeout at iteration 51"),
        "{log}"
    );
    sleeper.join().unwrap();
    let record = read_json(&out.join("serve.json"));
    assert_eq!(
        (
            record["iterations_run"].as_u64(),
            record["ended_early"].as_bool()
        ),
        (Some(50), Some(true))
    );
    assert_eq!(record["robots"][0]["status"], "timeout");
    // Every output describes the 50 iterations made, and is valid.
    let events =
        sinar_lab::metrics::read_events_file(&out.join("events.csv")).expect("valid events.csv");
    assert!(events.iter().all(|e| e.iteration <= 50));
    let last = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert!(
        last.lines().last().unwrap().starts_with("50,"),
        "{}",
        last.lines().last().unwrap()
    );
    let summary = sinar_lab::summary::RunSummary::read(&out.join("summary.json"))
        .expect("valid summary.json");
    assert_eq!(summary.phases.len(), 1);
    assert!(out.join("final.png").is_file() && out.join("learning.png").is_file());
}

#[test]
fn serve_gives_up_when_no_controller_comes() {
    let dir = scratch("nobody");
    let started = Instant::now();
    let serve = Serve::start(&[
        &environment("simple.toml"),
        "--accept-timeout-ms",
        "300",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    let (status, log) = serve.finish();
    assert!(!status.success());
    assert!(log.contains("only 0 of 1 controllers connected"), "{log}");
    assert!(started.elapsed() < Duration::from_secs(10));
}

#[test]
fn the_python_example_completes_a_short_run() {
    let python = ["python3", "python"].into_iter().find(|p| {
        Command::new(p)
            .arg("-c")
            .arg("import sys; sys.exit(0 if sys.version_info[0] == 3 else 1)")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    });
    let Some(python) = python else {
        eprintln!("skipped: no Python 3 interpreter (python3) on PATH");
        return;
    };
    let dir = scratch("python");
    let out = dir.join("out");
    let serve = Serve::start(&[
        &environment("corridor.toml"),
        "--iterations",
        "1500",
        "--no-pictures",
        "--out",
        out.to_str().unwrap(),
    ]);
    let mut client = Command::new(python)
        .arg(repo().join("examples/python_controller.py"))
        .arg(&serve.addr)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    assert!(wait(&mut client, "the Python controller").success());
    let (status, log) = serve.finish();
    assert!(status.success(), "{log}");
    let record = read_json(&out.join("serve.json"));
    assert_eq!(record["iterations_run"], 1500);
    assert_eq!(record["robots"][0]["client"], "python braitenberg");
    assert_eq!(record["robots"][0]["counters"]["frames"], 1500);
}
