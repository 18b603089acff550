//! Remote robots over TCP: `sinar_net` clients drive robots of the app (headless, kittest).
//!
//! The main test runs a CONAR client in another process (this test binary again, running only
//! `remote_controller_process`), so that it can really kill it.

use conar::{Conar, ConarParams, Variant};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sensorimotor::{Command, Constant, Controller, SensorFrame};
use sinar_gui::remote_link::{RemoteLink, STEP_TIMEOUT};
use sinar_gui::sim::RunState;
use sinar_gui::{Options, SinarApp};
use sinar_net::client::{Client, ClientConfig, Plain};
use sinar_net::server::{RunInfo, Server, ServerConfig};
use sinar_net::{NetError, silent_logger};
use std::process::Stdio;
use std::sync::mpsc;
use std::time::{Duration, Instant};

mod common;
use common::{harness, repo};

const CHILD_ADDR: &str = "SINAR_GUI_TEST_REMOTE_ADDR";
const CLIENT_NAME: &str = "kittest conar";

fn listening_diverse() -> Options {
    Options {
        environment: Some(repo().join("environments/diverse.toml")),
        environments_dir: repo().join("environments"),
        listen: Some("127.0.0.1:0".into()),
        ..Options::default()
    }
}

fn client_config() -> ClientConfig {
    ClientConfig {
        name: CLIENT_NAME.into(),
        log: silent_logger(),
        ..ClientConfig::default()
    }
}

/// Steps the app until `done` holds, at most `secs` seconds.
fn step_until(
    h: &mut Harness<'_, SinarApp>,
    secs: u64,
    what: &str,
    done: impl Fn(&SinarApp) -> bool,
) {
    let deadline = Instant::now() + Duration::from_secs(secs);
    while !done(h.state()) {
        assert!(
            Instant::now() < deadline,
            "{what}: not within {secs} s; status: {}; error: {:?}; log: {:?}",
            h.state().status.line,
            h.state().status.error,
            h.state().run.remote.log
        );
        std::thread::sleep(Duration::from_millis(5));
        h.step();
    }
}

fn position(app: &SinarApp, robot: usize) -> sinar_world::Vec2 {
    app.run.sim.as_ref().unwrap().world().robots()[robot]
        .pose
        .position()
}

/// Where robot `robot` of the diverse room stands before the first iteration: its start pose.
/// (Displacements are measured from it, not from a sample taken after some step: a step may
/// make any number of iterations, as many as the machine's speed allows, so a sample after one
/// could be taken after everything the test waits for had already happened.)
fn start_position(robot: usize) -> sinar_world::Vec2 {
    let env = sinar_world::Environment::load(repo().join("environments/diverse.toml")).unwrap();
    env.start_poses()[robot].pose().position()
}

/// Not a test by itself: the remote controller process of
/// `a_remote_controller_drives_a_robot_and_its_death_only_stops_the_robot`, which runs this
/// binary again with the address in `SINAR_GUI_TEST_REMOTE_ADDR`.
#[test]
#[ignore = "helper process of the remote-robot test"]
fn remote_controller_process() {
    let Ok(addr) = std::env::var(CHILD_ADDR) else {
        return;
    };
    let mut client = Client::connect(addr.as_str(), &client_config()).expect("connects");
    let seed = client.welcome().seed;
    let conar = Conar::new(ConarParams::for_variant(Variant::Full), seed).unwrap();
    let _ = client.run(&mut Plain(conar));
}

#[test]
fn a_remote_controller_drives_a_robot_and_its_death_only_stops_the_robot() {
    let mut h = harness(listening_diverse());
    h.step();
    let addr = h.state().run.remote.local_addr().expect("listening");
    let mut child = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "remote_controller_process",
            "--exact",
            "--ignored",
            "--test-threads=1",
        ])
        .env(CHILD_ADDR, addr.to_string())
        .stdout(Stdio::null())
        .spawn()
        .expect("the client process starts");

    // The connection takes the first robot without a remote, while the app is still editing.
    step_until(&mut h, 60, "the remote controller connects", |app| {
        app.run.remote_of(0).is_some()
    });
    assert!(h.state().run.remote_of(1).is_none(), "one robot taken");
    h.get_by_label_contains(&format!("robot 0: `{CLIENT_NAME}`"));

    h.get_by_label("Start").click();
    h.step();
    let (start, other_start) = (start_position(0), start_position(1));
    step_until(&mut h, 60, "200 remote frames", |app| {
        app.run.remote_of(0).is_some_and(|l| l.frames >= 200)
    });
    {
        let app = h.state();
        let sim = app.run.sim.as_ref().unwrap();
        let link = sim.brain(0).unwrap().remote().expect("robot 0 is remote");
        assert!(link.is_connected(), "{}", link.status());
        assert_eq!(link.client(), CLIENT_NAME);
        assert!(sim.iteration() >= link.frames, "one frame per iteration");
        assert!(
            sim.brain(1).unwrap().conar().is_some(),
            "robot 1 stays local"
        );
        let moved = (position(app, 0) - start).length();
        assert!(moved > 5.0, "the remote robot moved {moved}");
        assert!((position(app, 1) - other_start).length() > 5.0);
    }
    // Shown like a local robot, labelled as remote, with its counters.
    h.get_by_label_contains(&format!("Driven by remote `{CLIENT_NAME}` at 127.0.0.1:"));
    h.get_by_label_contains("Frames answered");
    let unnamed = h.unnamed_widgets();
    assert!(unnamed.is_empty(), "unnamed widgets: {unnamed:?}");

    // Kill the client: the app goes on, robot 0 stops, the status says why.
    child.kill().unwrap();
    child.wait().unwrap();
    step_until(&mut h, 30, "the disconnection is noticed", |app| {
        app.run.remote_of(0).is_some_and(|l| !l.is_connected())
    });
    assert!(
        h.state().status.line.starts_with(&format!(
            "robot 0: remote controller `{CLIENT_NAME}` disconnected"
        )),
        "{}",
        h.state().status.line
    );
    h.step();
    h.get_by_label_contains("the robot stops");
    h.get_by_label_contains("Status: Disconnected");
    let (it, stopped, other) = (
        h.state().run.iteration(),
        position(h.state(), 0),
        position(h.state(), 1),
    );
    step_until(
        &mut h,
        30,
        "the world goes on, the other robot moving",
        |app| app.run.iteration() > it + 10 && (position(app, 1) - other).length() > 0.5,
    );
    let app = h.state();
    assert_eq!(app.run.sim.as_ref().unwrap().state, RunState::Running);
    assert_eq!(position(app, 0), stopped, "the orphaned robot stands still");

    // Back to a local controller: the robot gets going again.
    h.get_by_label("Drive locally").click();
    h.step();
    step_until(&mut h, 30, "driven locally, the robot moves again", |app| {
        (position(app, 0) - stopped).length() > 0.5
    });
    let app = h.state();
    assert!(
        app.run
            .sim
            .as_ref()
            .unwrap()
            .brain(0)
            .unwrap()
            .conar()
            .is_some()
    );
}

#[test]
fn connections_beyond_the_robots_are_refused_and_reset_keeps_remotes() {
    let mut h = harness(listening_diverse());
    h.step();
    let addr = h.state().run.remote.local_addr().expect("listening");
    let (tx, rx) = mpsc::channel();
    for _ in 0..3 {
        let tx = tx.clone();
        std::thread::spawn(move || {
            let r = Client::connect(addr, &client_config());
            let _ = tx.send(r);
        });
    }
    let mut results = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(60);
    while results.len() < 3 {
        assert!(Instant::now() < deadline, "three answers");
        h.step();
        results.extend(rx.try_iter());
        std::thread::sleep(Duration::from_millis(5));
    }
    let mut robots: Vec<usize> = Vec::new();
    let mut clients = Vec::new();
    let mut refusals = Vec::new();
    for r in results {
        match r {
            Ok(c) => {
                assert_eq!(c.welcome().robots, 2);
                assert_eq!(c.welcome().sensors, 67);
                robots.push(c.welcome().robot);
                clients.push(c);
            }
            Err(NetError::Refused(reason)) => refusals.push(reason),
            Err(e) => panic!("unexpected {e}"),
        }
    }
    robots.sort();
    assert_eq!(robots, vec![0, 1], "one robot each");
    assert_eq!(refusals.len(), 1);
    assert!(
        refusals[0].starts_with("full: all 2 robots"),
        "{refusals:?}"
    );

    // Both wait for the start, run, and wait again after a reset (still connected).
    h.state_mut().run.limit_text = "3".into();
    h.get_by_label("Start").click();
    h.step();
    let sessions: Vec<_> = clients
        .into_iter()
        .map(|mut c| {
            std::thread::spawn(move || {
                let mut turn = Plain(Constant(Command {
                    direction_deg: 5.0,
                    velocity_delta: 0.0,
                    monotony: false,
                }));
                c.run(&mut turn)
            })
        })
        .collect();
    step_until(&mut h, 30, "the run reaches its limit", |app| {
        app.run
            .sim
            .as_ref()
            .is_some_and(|s| s.state == RunState::Finished)
    });
    assert_eq!(h.state().run.iteration(), 3);
    for i in 0..2 {
        assert_eq!(h.state().run.remote_of(i).unwrap().frames, 3);
    }
    h.get_by_label("Reset").click();
    h.step();
    assert!(h.state().run.sim.is_none());
    assert!(h.state().run.remote_of(0).is_some_and(|l| l.is_connected()));
    assert!(h.state().run.remote_of(1).is_some_and(|l| l.is_connected()));
    // Closing the app lets them go with a shutdown: each session ends cleanly.
    drop(h);
    for s in sessions {
        let session = s.join().unwrap().expect("a clean shutdown");
        assert_eq!(session.frames, 3);
        assert!(session.reason.contains("released"), "{}", session.reason);
    }
}

#[test]
fn a_stalled_remote_controller_holds_up_the_world_but_never_a_frame() {
    let mut h = harness(listening_diverse());
    h.step();
    let addr = h.state().run.remote.local_addr().expect("listening");
    // A client that is welcomed and then never answers a frame.
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(Client::connect(addr, &client_config()));
    });
    step_until(&mut h, 60, "the silent controller connects", |app| {
        app.run.remote_of(0).is_some()
    });
    let silent = rx
        .recv_timeout(Duration::from_secs(60))
        .expect("an answer")
        .expect("welcomed");

    h.get_by_label("Start").click();
    let started = Instant::now();
    let mut longest = Duration::ZERO;
    let mut frames = 0;
    while started.elapsed() < STEP_TIMEOUT / 2 {
        let t = Instant::now();
        h.step();
        longest = longest.max(t.elapsed());
        frames += 1;
    }
    assert!(
        longest < STEP_TIMEOUT / 4,
        "a frame took {longest:?} while the controller was silent"
    );
    assert!(
        frames >= 3,
        "only {frames} frames in {:?}",
        STEP_TIMEOUT / 2
    );
    let app = h.state();
    assert_eq!(app.run.sim.as_ref().unwrap().state, RunState::Running);
    assert_eq!(app.run.iteration(), 0, "the world waits for every robot");
    assert!(app.run.remote_of(0).is_some_and(|l| l.is_connected()));

    // After the step timeout its robot stops and the others go on.
    step_until(&mut h, 30, "the timeout is noticed", |app| {
        app.run.remote_of(0).is_some_and(|l| !l.is_connected())
    });
    assert!(
        h.state().status.line.starts_with(&format!(
            "robot 0: remote controller `{CLIENT_NAME}` timeout at iteration 1"
        )),
        "{}",
        h.state().status.line
    );
    let (it, stopped, other) = (
        h.state().run.iteration(),
        position(h.state(), 0),
        position(h.state(), 1),
    );
    step_until(&mut h, 30, "the world goes on", |app| {
        app.run.iteration() > it + 20
    });
    assert_eq!(
        position(h.state(), 0),
        stopped,
        "the silent robot stands still"
    );
    assert!((position(h.state(), 1) - other).length() > 0.5);
    drop(silent);
}

/// Answers with the frame's iteration as the turn, slowly for iteration 0.
struct SlowFirst;

impl Controller for SlowFirst {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        if frame.iteration == 0 {
            std::thread::sleep(Duration::from_millis(300));
        }
        Command::turn(frame.iteration as f64)
    }
}

#[test]
fn a_link_that_leaves_its_world_drops_the_command_still_to_come() {
    let info = RunInfo {
        angles_deg: vec![-90.0, 0.0, 90.0],
        range: 50.0,
        radius: 3.0,
        seeds: vec![1],
        iterations: 0,
    };
    let config = ServerConfig {
        robots: 1,
        log: silent_logger(),
        ..ServerConfig::default()
    };
    let server = Server::bind("127.0.0.1:0", config, info).expect("bind loopback");
    let addr = server.local_addr();
    let client = std::thread::spawn(move || {
        let mut c = Client::connect(addr, &client_config()).expect("welcomed");
        c.run(&mut Plain(SlowFirst))
    });
    let controller = server
        .wait_for_controllers()
        .expect("a controller")
        .remove(0);
    let mut link = RemoteLink::new(controller, 3);
    let mut old = SensorFrame::empty(3);
    link.ask(&old);
    assert!(
        !link.wait_answer(Instant::now() + Duration::from_millis(50)),
        "still thinking"
    );
    link.detach();
    old.iteration = 7;
    link.ask(&old);
    assert!(link.wait_answer(Instant::now() + Duration::from_secs(10)));
    assert_eq!(
        link.step(&old),
        Command::turn(7.0),
        "the new frame's command"
    );
    assert_eq!(link.frames, 1, "the old world's command is not counted");
    drop(link);
    let session = client.join().unwrap().expect("a clean shutdown");
    assert_eq!(session.frames, 2);
    assert!(session.reason.contains("released"), "{}", session.reason);
}
