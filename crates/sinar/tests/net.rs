//! `sinar serve` and `sinar connect` as processes on loopback: networked runs reproduce
//! `sinar run` byte for byte, faults leave valid outputs, hostile peers (one that never reads,
//! one that pipelines, a log flood, 1,000 idle connections, a server that names where to save)
//! neither stall the good robots' run nor write outside the output directory, and the Python
//! example works. Every child process is waited for with a deadline and killed past it.

use std::io::{BufRead, BufReader, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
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
    /// The thread reading serve's stderr: it ends when serve closes the pipe.
    reader: Option<std::thread::JoinHandle<()>>,
}

impl Serve {
    fn start(args: &[&str]) -> Serve {
        Serve::start_in(&repo(), args)
    }

    /// Starts `sinar serve` in the working directory `cwd` (so that a stray relative write
    /// would land there).
    fn start_in(cwd: &Path, args: &[&str]) -> Serve {
        let mut child = Command::new(bin())
            .current_dir(cwd)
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
        let reader = std::thread::spawn(move || {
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
            reader: Some(reader),
        }
    }

    /// Waits (at most 20 s) until serve logged a line containing `pattern`.
    fn wait_for_line(&self, pattern: &str) {
        let started = Instant::now();
        while !self
            .stderr
            .lock()
            .unwrap()
            .iter()
            .any(|l| l.contains(pattern))
        {
            assert!(
                started.elapsed() < Duration::from_secs(20),
                "serve never logged `{pattern}`"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    fn finish(mut self) -> (ExitStatus, String) {
        let status = wait(&mut self.child, "sinar serve");
        // The reader has every line once serve, having exited, closed its end of the pipe.
        if let Some(reader) = self.reader.take() {
            reader.join().unwrap();
        }
        let text = self.stderr.lock().unwrap().join("\n");
        (status, text)
    }
}

fn connect(addr: &str, extra: &[&str]) -> Child {
    connect_in(&repo(), addr, extra)
}

fn connect_in(cwd: &Path, addr: &str, extra: &[&str]) -> Child {
    Command::new(bin())
        .current_dir(cwd)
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
    let mut client = connect(
        &serve.addr,
        &["--variant", "full", "--save-dir", out.to_str().unwrap()],
    );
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
    // The server asked the controller to save its state next to the outputs, and the
    // controller had been told to save there.
    assert!(out.join("controller-0.json").is_file());
    let saved = record["robots"][0]["saved_by_client"].as_str().unwrap();
    assert!(saved.ends_with("controller-0.json"), "{saved}");
    let requested = record["robots"][0]["save_requested"].as_str().unwrap();
    assert!(requested.ends_with("controller-0.json"), "{requested}");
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

/// A connection to `addr` that has said hello as `client`: its reader (20 s timeout) and writer.
fn say_hello(addr: &str, client: &str) -> (BufReader<TcpStream>, TcpStream) {
    let stream = TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(20)))
        .unwrap();
    let mut writer = stream.try_clone().unwrap();
    let hello = format!("{{\"type\":\"hello\",\"protocol\":1,\"client\":\"{client}\"}}\n");
    writer.write_all(hello.as_bytes()).unwrap();
    (BufReader::new(stream), writer)
}

/// A hand-written client: answers `answers` frames (turning by 1°), then either closes the
/// connection or goes silent for `hang`.
fn raw_client(addr: &str, answers: usize, hang: Option<Duration>) -> std::thread::JoinHandle<()> {
    let addr = addr.to_string();
    std::thread::spawn(move || {
        let (mut reader, mut writer) = say_hello(&addr, "quitter");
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
    serve.wait_for_line("connected from");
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

/// Whether the tests run in CI (`CI` set, as CI services and `.ci/run` set it): there a
/// missing tool is a failure, not a skip, so that a test cannot pass without checking anything.
fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false")
}

/// Says that `what` is skipped and why, on the terminal even when the test harness captures
/// the test's output (a write to the stderr handle, not `eprintln!`); in CI, fails instead.
fn skip(what: &str, reason: &str) {
    assert!(
        !in_ci(),
        "{what} cannot run: {reason} (CI is set: a skip would be a silent pass)"
    );
    let _ = writeln!(std::io::stderr(), "skipped: {what}: {reason}");
}

/// A Python 3 interpreter on PATH, if there is one.
fn python3() -> Option<&'static str> {
    ["python3", "python"].into_iter().find(|p| {
        Command::new(p)
            .arg("-c")
            .arg("import sys; sys.exit(0 if sys.version_info[0] == 3 else 1)")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    })
}

#[test]
fn the_python_example_completes_a_short_run() {
    let Some(python) = python3() else {
        skip(
            "the Python example's run",
            "no Python 3 interpreter (python3) on PATH",
        );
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

/// Every file under `dir` (relative paths), sorted.
fn files_under(dir: &Path) -> Vec<String> {
    let mut files = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in std::fs::read_dir(&d).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                todo.push(path);
            } else {
                let relative = path.strip_prefix(dir).unwrap();
                files.push(relative.display().to_string());
            }
        }
    }
    files.sort();
    files
}

/// Nothing was written in `dir` outside its `out` directory.
fn assert_only_out_written(dir: &Path) {
    let outside: Vec<String> = files_under(dir)
        .into_iter()
        .filter(|f| !f.starts_with("out/"))
        .collect();
    assert!(outside.is_empty(), "written outside out/: {outside:?}");
}

/// A peer that says hello and then runs `act` on the raw socket (on a thread of its own).
fn hostile_peer(
    addr: &str,
    name: &str,
    act: impl FnOnce(BufReader<TcpStream>, TcpStream) + Send + 'static,
) -> std::thread::JoinHandle<()> {
    let stream = TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    let mut writer = stream.try_clone().unwrap();
    let hello = format!("{{\"type\":\"hello\",\"protocol\":1,\"client\":\"{name}\"}}\n");
    writer.write_all(hello.as_bytes()).unwrap();
    std::thread::spawn(move || act(BufReader::new(stream), writer))
}

/// Writes `chunk` again and again, never reading, until the server closes or `limit` bytes.
fn write_without_reading(mut writer: TcpStream, chunk: &[u8], limit: usize) {
    let batch = chunk.repeat((64 * 1024 / chunk.len()).max(1));
    let mut sent = 0;
    while sent < limit && writer.write_all(&batch).is_ok() {
        sent += batch.len();
    }
}

/// A 2-robot `sinar serve` run in `dir` with small deadlines, one good `sinar connect`
/// (saving into out/) and one hostile peer; returns serve.json, serve's stderr and the wall
/// time of the whole run. The run must complete, with the good robot ok.
fn run_with_hostile_peer(
    dir: &Path,
    iterations: &str,
    peer: impl FnOnce(&str) -> std::thread::JoinHandle<()>,
) -> (serde_json::Value, String, Duration) {
    let out = dir.join("out");
    let started = Instant::now();
    let serve = Serve::start_in(
        dir,
        &[
            &environment("multi.toml"),
            "--robots",
            "2",
            "--iterations",
            iterations,
            "--timeout-ms",
            "2000",
            "--write-timeout-ms",
            "300",
            "--no-pictures",
            "--out",
            "out",
        ],
    );
    let hostile = peer(&serve.addr);
    let mut good = connect_in(dir, &serve.addr, &["--save-dir", "out"]);
    assert!(wait(&mut good, "sinar connect").success());
    let (status, log) = serve.finish();
    let took = started.elapsed();
    hostile.join().unwrap();
    assert!(status.success(), "{log}");
    let record = read_json(&out.join("serve.json"));
    assert_eq!(record["iterations_run"].as_u64(), iterations.parse().ok());
    let robots = record["robots"].as_array().unwrap();
    let good = robots.iter().find(|r| r["client"] != "hostile").unwrap();
    assert_eq!(good["status"], "ok", "{record:#}");
    assert!(
        out.join(format!("controller-{}.json", good["robot"]))
            .is_file()
    );
    assert_only_out_written(dir);
    (record, log, took)
}

fn hostile_record(record: &serde_json::Value) -> &serde_json::Value {
    record["robots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["client"] == "hostile")
        .unwrap()
}

#[test]
fn a_peer_that_sends_junk_and_never_reads_is_dropped_and_the_run_completes() {
    let dir = scratch("never-reads");
    let (record, log, took) = run_with_hostile_peer(&dir, "2000", |addr| {
        hostile_peer(addr, "hostile", |_reader, writer| {
            write_without_reading(writer, b"this is not json\n", 50 << 20)
        })
    });
    let hostile = hostile_record(&record);
    assert_eq!(hostile["status"], "protocol", "{record:#}");
    assert_eq!(hostile["fault_iteration"], 1);
    assert!(took < Duration::from_secs(30), "{took:?}");
    assert!(log.lines().count() < 40, "{log}");
}

#[test]
fn a_pipelining_peer_is_dropped_and_costs_the_others_the_write_timeout() {
    let dir = scratch("pipelining");
    let command =
        b"{\"type\":\"command\",\"command\":{\"direction_deg\":1,\"velocity_delta\":0}}\n";
    // About 3,000 frames fill the buffers on Linux's defaults.
    let (record, log, took) = run_with_hostile_peer(&dir, "8000", |addr| {
        hostile_peer(addr, "hostile", |_reader, writer| {
            write_without_reading(writer, command, 200 << 20)
        })
    });
    // Its commands are taken as answers until the frames it does not read fill its socket's
    // buffers (a write timeout); if the run ends first, its commands are no answer to the
    // control messages (too many stray messages).
    let hostile = hostile_record(&record);
    let status = hostile["status"].as_str().unwrap();
    assert!(status == "timeout" || status == "protocol", "{record:#}");
    if status == "timeout" {
        assert!(log.contains("does not read"), "{log}");
    }
    assert!(took < Duration::from_secs(30), "{took:?}");
}

#[test]
fn a_flood_of_rejected_messages_is_logged_within_the_rate_limit() {
    let dir = scratch("log-flood");
    let (record, log, took) = run_with_hostile_peer(&dir, "3000", |addr| {
        // In lockstep, but every command comes after 15 bad messages: never dropped (the cap
        // is 16), 45,000 rejections in all.
        hostile_peer(addr, "hostile", |mut reader, mut writer| {
            let mut answer = b"junk\n".repeat(15);
            answer.extend_from_slice(
                b"{\"type\":\"command\",\"command\":{\"direction_deg\":2,\"velocity_delta\":0}}\n",
            );
            let mut line = String::new();
            let mut frames = 0;
            while reader.read_line(&mut line).unwrap_or(0) > 0 {
                let reply = if line.contains("\"frame\"") {
                    frames += 1;
                    answer.clone()
                } else if line.contains("\"save\"") {
                    b"{\"type\":\"error\",\"message\":\"no state\"}\n".to_vec()
                } else if line.contains("\"report\"") {
                    format!("{{\"type\":\"counters\",\"counters\":{{\"frames\":{frames}}}}}\n")
                        .into_bytes()
                } else {
                    Vec::new()
                };
                if writer.write_all(&reply).is_err() {
                    return;
                }
                line.clear();
            }
        })
    });
    let hostile = hostile_record(&record);
    assert_eq!(hostile["status"], "ok", "{record:#}");
    assert_eq!(hostile["counters"]["frames"], 3000);
    let seconds = took.as_secs() as usize + 1;
    let lines = log.lines().count();
    assert!(
        lines <= 11 * seconds + 20,
        "{lines} lines in {took:?}:\n{log}"
    );
    assert!(log.contains("suppressed"), "{log}");
}

/// A controller in this process that turns a little and, at frame `hold_at`, waits (at most
/// the deadline) until it is released: a run it drives cannot end before the test is done
/// with it, however fast the machine. `answered` counts the frames answered.
struct Held {
    hold_at: u64,
    release: mpsc::Receiver<()>,
    answered: Arc<AtomicU64>,
}

impl sensorimotor::Controller for Held {
    fn step(&mut self, frame: &sensorimotor::SensorFrame) -> sensorimotor::Command {
        if frame.iteration == self.hold_at {
            let _ = self.release.recv_timeout(DEADLINE);
        }
        self.answered.fetch_add(1, Ordering::SeqCst);
        sensorimotor::Command::turn(1.0)
    }
}

#[test]
fn a_thousand_idle_connections_do_not_stall_the_run_or_multiply_threads() {
    // A thousand sockets in this process: more than the common soft limit of 1,024 open files.
    rlimit::increase_nofile_limit(4096).expect("raise the open-files limit");
    let dir = scratch("idle");
    let iterations = 20_000;
    let hold_at = iterations - 100;
    let started = Instant::now();
    let serve = Serve::start_in(
        &dir,
        &[
            &environment("multi.toml"),
            "--robots",
            "2",
            "--iterations",
            &iterations.to_string(),
            "--handshake-timeout-ms",
            "500",
            // The held controller's wait is no fault.
            "--timeout-ms",
            "60000",
            "--no-pictures",
            "--out",
            "out",
        ],
    );
    let mut good = connect_in(&dir, &serve.addr, &["--save-dir", "out"]);
    serve.wait_for_line("connected from");
    let (release, held_release) = mpsc::channel();
    let answered = Arc::new(AtomicU64::new(0));
    let held = {
        let addr = serve.addr.clone();
        let answered = Arc::clone(&answered);
        std::thread::spawn(move || {
            let config = sinar_net::client::ClientConfig {
                name: "held".into(),
                log: sinar_net::silent_logger(),
                ..Default::default()
            };
            let mut client = sinar_net::client::Client::connect(addr.as_str(), &config)?;
            let mut brain = sinar_net::client::Plain(Held {
                hold_at,
                release: held_release,
                answered,
            });
            client.run(&mut brain).map(|session| session.frames)
        })
    };
    // The flood starts once the run has both controllers (a flood before would fill the
    // handshake slots and have a controller refused as `busy`, as it should).
    serve.wait_for_line("(2 of 2)");
    let threads = |pid: u32| -> Option<usize> {
        let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
        let line = status.lines().find(|l| l.starts_with("Threads:"))?;
        line.split_whitespace().nth(1)?.parse().ok()
    };
    let pid = serve.child.id();
    let addr: std::net::SocketAddr = serve.addr.parse().unwrap();
    let mut idle = Vec::new();
    let mut most = 0;
    for _ in 0..20 {
        for _ in 0..50 {
            match TcpStream::connect_timeout(&addr, Duration::from_secs(10)) {
                Ok(stream) => idle.push(stream),
                Err(e) => panic!("connection {} failed: {e}", idle.len()),
            }
        }
        most = most.max(threads(pid).unwrap_or(0));
    }
    // The run goes on with the 1,000 connections open: it gets to the held frame.
    let waiting = Instant::now();
    while answered.load(Ordering::SeqCst) < hold_at {
        assert!(
            waiting.elapsed() < Duration::from_secs(30),
            "the run stalled at frame {}",
            answered.load(Ordering::SeqCst)
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    // The rest of the run, with the 1,000 connections still open.
    release.send(()).unwrap();
    assert!(wait(&mut good, "sinar connect").success());
    assert_eq!(held.join().unwrap().unwrap(), iterations);
    let (status, log) = serve.finish();
    let took = started.elapsed();
    drop(idle);
    assert!(status.success(), "{log}");
    // The default cap on handshakes in progress is 32; the main, accept and stderr threads
    // come on top.
    assert!(most <= 40, "{most} threads");
    assert!(took < Duration::from_secs(50), "{took:?}");
    // The refusals were logged within the rate limit (10 lines a second and a count), not one
    // line each.
    let lines = log.lines().count();
    let seconds = took.as_secs() as usize + 1;
    assert!(
        lines <= 11 * seconds + 20,
        "{lines} lines in {took:?}:\n{log}"
    );
    let record = read_json(&dir.join("out/serve.json"));
    assert_eq!(record["iterations_run"], iterations);
    for robot in record["robots"].as_array().unwrap() {
        assert_eq!(robot["status"], "ok", "{record:#}");
    }
    assert_only_out_written(&dir);
}

/// A fake server for one `sinar connect`: welcome, two frames, then the given `save`
/// requests; returns each request's answer.
fn malicious_server(
    listener: &std::net::TcpListener,
    requests: &[String],
) -> Vec<serde_json::Value> {
    let (stream, _) = listener.accept().unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(20)))
        .unwrap();
    let mut writer = stream.try_clone().unwrap();
    let mut reader = BufReader::new(stream);
    let mut line = String::new();
    reader.read_line(&mut line).unwrap();
    assert!(line.contains("\"hello\""), "{line}");
    let angles: Vec<f64> = (0..67).map(|i| -90.0 + 180.0 * i as f64 / 66.0).collect();
    let welcome = serde_json::json!({"type": "welcome", "protocol": 1, "robot": 0, "robots": 1,
        "sensors": 67, "angles_deg": angles, "range": 50.0, "radius": 3.0, "encoding": "json",
        "seed": 1, "iterations": 2});
    let frame = |i: u64| {
        serde_json::json!({"type": "frame", "frame": {"iteration": i,
            "distances": vec![1.0; 67], "colours": vec![0.0; 67], "contact": null}})
    };
    writer.write_all(format!("{welcome}\n").as_bytes()).unwrap();
    let mut answer = |message: serde_json::Value| {
        writer.write_all(format!("{message}\n").as_bytes()).unwrap();
        line.clear();
        reader.read_line(&mut line).unwrap();
        serde_json::from_str::<serde_json::Value>(&line).unwrap()
    };
    for i in 0..2 {
        assert_eq!(answer(frame(i))["type"], "command");
    }
    let answers = requests
        .iter()
        .map(|path| answer(serde_json::json!({"type": "save", "path": path})))
        .collect();
    let shutdown = serde_json::json!({"type": "shutdown", "reason": "done"});
    let mut writer = reader.into_inner();
    writer
        .write_all(format!("{shutdown}\n").as_bytes())
        .unwrap();
    answers
}

#[test]
fn connect_never_saves_where_the_server_says() {
    let dir = scratch("malicious-server");
    let outside = dir.join("outside");
    std::fs::create_dir_all(&outside).unwrap();
    let victim = outside.join("victim.json");
    std::fs::write(&victim, "precious").unwrap();
    let requests = [
        victim.display().to_string(),
        "../../escaped.json".to_string(),
        outside.join("..").display().to_string(),
    ];
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    // Without --save or --save-dir, every request is refused.
    let mut client = connect_in(&dir, &addr, &[]);
    let answers = malicious_server(&listener, &requests);
    assert!(wait(&mut client, "sinar connect").success());
    assert!(answers.iter().all(|a| a["type"] == "error"), "{answers:?}");
    // With --save-dir, a request writes its file name inside the directory, nothing else.
    let mut client = connect_in(&dir, &addr, &["--save-dir", "out"]);
    let answers = malicious_server(&listener, &requests);
    assert!(wait(&mut client, "sinar connect").success());
    let saved = |a: &serde_json::Value| a["path"].as_str().unwrap_or_default().to_string();
    assert_eq!(answers[0]["type"], "saved", "{answers:?}");
    assert_eq!(saved(&answers[0]), "out/victim.json");
    assert_eq!(saved(&answers[1]), "out/escaped.json");
    assert_eq!(answers[2]["type"], "error", "{answers:?}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(dir.join("out/victim.json").is_file());
    let written: Vec<String> = files_under(&dir)
        .into_iter()
        .filter(|f| f != "outside/victim.json")
        .collect();
    assert_eq!(written, ["out/escaped.json", "out/victim.json"]);
    // With --save, every request writes that one file.
    let mut client = connect_in(&dir, &addr, &["--save", "out/brain.json"]);
    let answers = malicious_server(&listener, &requests[..1]);
    assert!(wait(&mut client, "sinar connect").success());
    assert_eq!(saved(&answers[0]), "out/brain.json");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert_only_out_written_except(&dir, "outside/victim.json");
}

fn assert_only_out_written_except(dir: &Path, existing: &str) {
    let outside: Vec<String> = files_under(dir)
        .into_iter()
        .filter(|f| !f.starts_with("out/") && f != existing)
        .collect();
    assert!(outside.is_empty(), "written outside out/: {outside:?}");
}

/// A client that answers `frames` frames, then claims to have saved its state at `claim`.
fn claiming_client(addr: &str, claim: &'static str) -> std::thread::JoinHandle<()> {
    let addr = addr.to_string();
    std::thread::spawn(move || {
        let (mut reader, mut writer) = say_hello(&addr, "claimer");
        let mut line = String::new();
        loop {
            line.clear();
            if reader.read_line(&mut line).unwrap_or(0) == 0 {
                return;
            }
            let message: serde_json::Value = match serde_json::from_str(&line) {
                Ok(m) => m,
                Err(_) => continue,
            };
            let answer = match message["type"].as_str() {
                Some("frame") => {
                    serde_json::json!({"type": "command", "command": {"direction_deg": 1, "velocity_delta": 0}, "iteration": message["frame"]["iteration"]})
                }
                Some("save") => serde_json::json!({"type": "saved", "path": claim}),
                Some("report") => serde_json::json!({"type": "counters", "counters": {}}),
                Some("shutdown") => return,
                _ => continue,
            };
            writer.write_all(format!("{answer}\n").as_bytes()).unwrap();
        }
    })
}

#[test]
fn serve_json_keeps_a_clients_save_as_its_claim_beside_the_request() {
    let dir = scratch("claim");
    let out = dir.join("out");
    let serve = Serve::start(&[
        &environment("simple.toml"),
        "--iterations",
        "5",
        "--no-pictures",
        "--out",
        out.to_str().unwrap(),
    ]);
    let client = claiming_client(&serve.addr, "/etc/shadow\u{7}\n\u{1b}[2J");
    client.join().unwrap();
    let (status, log) = serve.finish();
    assert!(status.success(), "{log}");
    let record = read_json(&out.join("serve.json"));
    let robot = &record["robots"][0];
    assert_eq!(robot["saved_by_client"], "/etc/shadow[2J", "{robot:#}");
    assert!(
        robot["save_requested"]
            .as_str()
            .is_some_and(|p| p.ends_with("controller-0.json")),
        "{robot:#}"
    );
    assert!(robot.get("saved").is_none(), "{robot:#}");
}

/// The only handshake place taken by an idle connection that will not time out during the
/// test: the clients get in, by waiting for the idle one to lose its place, not for it to time
/// out. (The idle connection is accepted before the client's, so it holds the place first.)
#[test]
fn connect_and_the_python_example_get_past_an_idle_connection_holding_the_only_place() {
    let python = python3();
    for client in ["sinar connect", "python"] {
        if client == "python" && python.is_none() {
            skip(
                "the Python client",
                "no Python 3 interpreter (python3) on PATH",
            );
            continue;
        }
        let dir = scratch(&format!("busy-{}", client.replace(' ', "-")));
        let out = dir.join("out");
        let serve = Serve::start(&[
            &environment("simple.toml"),
            "--iterations",
            "50",
            "--max-pending",
            "1",
            "--handshake-timeout-ms",
            "600000",
            "--no-pictures",
            "--no-save",
            "--out",
            out.to_str().unwrap(),
        ]);
        let idle = TcpStream::connect(&serve.addr).unwrap();
        let mut child = match client {
            "python" => Command::new(python.unwrap())
                .arg(repo().join("examples/python_controller.py"))
                .arg(&serve.addr)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .unwrap(),
            _ => connect(&serve.addr, &[]),
        };
        assert!(wait(&mut child, client).success(), "{client} was kept out");
        let (status, log) = serve.finish();
        assert!(status.success(), "{log}");
        assert_eq!(read_json(&out.join("serve.json"))["iterations_run"], 50);
        drop(idle);
    }
}

#[test]
fn a_session_that_breaks_says_which_robot_and_run_it_was() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    let mut client = connect(&addr, &[]);
    let (stream, _) = listener.accept().unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(20)))
        .unwrap();
    let mut writer = stream.try_clone().unwrap();
    let mut reader = BufReader::new(stream);
    let mut line = String::new();
    reader.read_line(&mut line).unwrap();
    let angles: Vec<f64> = (0..67).map(|i| -90.0 + 180.0 * i as f64 / 66.0).collect();
    let welcome = serde_json::json!({"type": "welcome", "protocol": 1, "robot": 0, "robots": 1,
        "sensors": 67, "angles_deg": angles, "range": 50.0, "radius": 3.0, "encoding": "json",
        "seed": 1, "iterations": 2});
    let frame = serde_json::json!({"type": "frame", "frame": {"iteration": 0,
        "distances": vec![1.0; 67], "colours": vec![0.0; 67], "contact": null}});
    writer
        .write_all(format!("{welcome}\n{frame}\n").as_bytes())
        .unwrap();
    line.clear();
    reader.read_line(&mut line).unwrap();
    assert!(line.contains("\"command\""), "{line}");
    // The server goes away without a shutdown.
    drop((reader, writer));
    let status = wait(&mut client, "sinar connect");
    assert!(!status.success());
    let mut stderr = String::new();
    std::io::Read::read_to_string(client.stderr.as_mut().unwrap(), &mut stderr).unwrap();
    assert!(
        stderr.contains(&format!("error: driving robot 0 of the run at {addr}: "))
            && stderr.contains("without a shutdown after 1 frame (")
            && !stderr.contains("connection closed: connection closed"),
        "{stderr}"
    );
}
