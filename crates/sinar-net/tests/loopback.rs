//! The protocol over real loopback sockets: lockstep with 1 and 4 controllers, both encodings,
//! control messages, and the faults of a single peer (disconnect, silence, garbage, oversized
//! messages, a wrong version, a full or finished server). Every wait is bounded.

use sensorimotor::{Command, Constant, Controller, SensorFrame};
use sinar_net::client::{Client, ClientConfig, NetController, Plain, SaveTarget};
use sinar_net::server::{
    DisconnectPolicy, FaultKind, RemoteController, RunInfo, STOP_COMMAND, Server, ServerConfig,
};
use sinar_net::{Counters, Encoding, NetError, PhaseEvent, silent_logger};
use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::atomic::Ordering;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

const SENSORS: usize = 5;

fn config(robots: usize) -> ServerConfig {
    ServerConfig {
        robots,
        accept_timeout: Duration::from_secs(10),
        handshake_timeout: Duration::from_millis(500),
        step_timeout: Duration::from_secs(5),
        control_timeout: Duration::from_secs(5),
        max_message: 4096,
        log: silent_logger(),
        ..ServerConfig::default()
    }
}

fn server(config: ServerConfig) -> Server {
    let info = RunInfo {
        angles_deg: vec![-90.0, -45.0, 0.0, 45.0, 90.0],
        range: 50.0,
        radius: 3.0,
        seeds: (0..config.robots as u64).map(|i| 100 + i).collect(),
        iterations: 10,
    };
    Server::bind("127.0.0.1:0", config, info).expect("bind loopback")
}

fn client_config(encoding: Encoding) -> ClientConfig {
    ClientConfig {
        name: "test".into(),
        encoding,
        idle_timeout: Some(Duration::from_secs(10)),
        log: silent_logger(),
        ..ClientConfig::default()
    }
}

fn frame(iteration: u64, first: f64) -> SensorFrame {
    let mut frame = SensorFrame::empty(SENSORS);
    frame.iteration = iteration;
    frame.distances[0] = first;
    frame
}

/// Turns by the robot number plus the first distance reading, so answers identify their sender
/// and their frame.
struct Echo {
    robot: usize,
}

impl Controller for Echo {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        Command::turn(self.robot as f64 * 100.0 + frame.distances[0])
    }
}

impl NetController for Echo {
    fn save_state(&mut self, path: &std::path::Path) -> Result<(), String> {
        if path.to_string_lossy().contains("forbidden") {
            Err("not here".into())
        } else {
            std::fs::write(path, "state").map_err(|e| e.to_string())
        }
    }

    fn counters(&self) -> Counters {
        let mut c = Counters::new();
        c.insert("robot".into(), self.robot.into());
        c
    }
}

fn spawn_echo(
    addr: SocketAddr,
    encoding: Encoding,
) -> JoinHandle<Result<sinar_net::client::Session, NetError>> {
    spawn_echo_with(addr, client_config(encoding))
}

fn spawn_echo_with(
    addr: SocketAddr,
    config: ClientConfig,
) -> JoinHandle<Result<sinar_net::client::Session, NetError>> {
    std::thread::spawn(move || {
        let mut client = Client::connect(addr, &config)?;
        let mut echo = Echo {
            robot: client.welcome().robot,
        };
        client.run(&mut echo)
    })
}

/// A hand-driven peer speaking raw JSON lines.
struct Raw {
    reader: BufReader<TcpStream>,
    writer: TcpStream,
}

impl Raw {
    fn connect(addr: SocketAddr) -> Raw {
        let stream = TcpStream::connect(addr).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(10)))
            .unwrap();
        Raw {
            reader: BufReader::new(stream.try_clone().unwrap()),
            writer: stream,
        }
    }

    fn send(&mut self, bytes: &[u8]) {
        // The server may already have closed: that is what some tests are about.
        let _ = self.writer.write_all(bytes);
    }

    fn hello(&mut self) -> serde_json::Value {
        self.send(b"{\"type\":\"hello\",\"protocol\":1,\"client\":\"raw\"}\n");
        self.line().expect("a welcome")
    }

    /// The next line as JSON, or `None` at end of stream.
    fn line(&mut self) -> Option<serde_json::Value> {
        let mut line = String::new();
        match self.reader.read_line(&mut line) {
            Ok(0) | Err(_) => None,
            Ok(_) => Some(serde_json::from_str(&line).expect("the server sends JSON lines")),
        }
    }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir()
        .join(format!("sinar-net-loopback-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn one_remote_controller_runs_in_lockstep_and_answers_control_messages() {
    let server = server(config(1));
    let saves = scratch("saves");
    let client = spawn_echo_with(
        server.local_addr(),
        ClientConfig {
            saves: SaveTarget::Directory(saves.clone()),
            ..client_config(Encoding::Json)
        },
    );
    let mut controllers = server.wait_for_controllers().unwrap();
    assert_eq!(controllers.len(), 1);
    let c = &mut controllers[0];
    assert_eq!(
        (c.robot(), c.client(), c.encoding()),
        (0, "test", Encoding::Json)
    );
    c.phase("test", PhaseEvent::Start).unwrap();
    for i in 0..200 {
        let value = i as f64 / 1000.0;
        assert_eq!(c.step(&frame(i, value)), Command::turn(value));
    }
    c.phase("test", PhaseEvent::End).unwrap();
    // The client saves inside its own directory, whatever directory the server names.
    let saved = saves.join("state.json");
    assert_eq!(
        c.save("/tmp/state.json").unwrap(),
        saved.display().to_string()
    );
    assert!(saved.is_file());
    assert!(
        matches!(c.save("/elsewhere/forbidden.json"), Err(NetError::Remote(m)) if m.contains("not here"))
    );
    assert!(c.fault().is_none(), "a refusal to save is not a fault");
    let counters = c.report().unwrap();
    assert_eq!(counters["frames"], 200);
    assert_eq!(counters["robot"], 0);
    c.shutdown("done");
    let session = client.join().unwrap().unwrap();
    assert_eq!((session.frames, session.reason.as_str()), (200, "done"));
    assert!(c.fault().is_none());
}

#[test]
fn four_remote_controllers_each_drive_their_robot_in_both_encodings() {
    let server = server(config(4));
    let encodings = [
        Encoding::Json,
        Encoding::Binary,
        Encoding::Json,
        Encoding::Binary,
    ];
    let clients: Vec<_> = encodings
        .iter()
        .map(|&e| spawn_echo(server.local_addr(), e))
        .collect();
    let mut controllers = server.wait_for_controllers().unwrap();
    let robots: Vec<usize> = controllers.iter().map(RemoteController::robot).collect();
    assert_eq!(robots, [0, 1, 2, 3]);
    let binary = controllers
        .iter()
        .filter(|c| c.encoding() == Encoding::Binary)
        .count();
    assert_eq!(binary, 2);
    for i in 0..50 {
        for c in &mut controllers {
            // An awkward value, to check that neither encoding rounds.
            let value = 0.05 + i as f64 * 0.9 / 49.0 / 3.0;
            assert_eq!(
                c.step(&frame(i, value)),
                Command::turn(c.robot() as f64 * 100.0 + value)
            );
        }
    }
    for c in &mut controllers {
        c.shutdown("done");
    }
    for client in clients {
        assert_eq!(client.join().unwrap().unwrap().frames, 50);
    }
}

#[test]
fn a_full_server_and_a_finished_one_refuse_clearly() {
    let server = server(config(1));
    let first = spawn_echo(server.local_addr(), Encoding::Json);
    let mut controllers = server.wait_for_controllers().unwrap();
    match Client::connect(server.local_addr(), &client_config(Encoding::Json)) {
        Err(NetError::Refused(reason)) => assert!(reason.starts_with("full"), "{reason}"),
        other => panic!(
            "expected a refusal, got {:?}",
            other.map(|c| c.welcome().clone())
        ),
    }
    controllers[0].shutdown("done");
    first.join().unwrap().unwrap();
    server.finish();
    match Client::connect(server.local_addr(), &client_config(Encoding::Json)) {
        Err(NetError::Refused(reason)) => assert!(reason.starts_with("finished"), "{reason}"),
        other => panic!(
            "expected a refusal, got {:?}",
            other.map(|c| c.welcome().clone())
        ),
    }
}

#[test]
fn a_wrong_protocol_version_is_refused() {
    let server = server(config(1));
    let mut raw = Raw::connect(server.local_addr());
    raw.send(b"{\"type\":\"hello\",\"protocol\":2,\"client\":\"future\"}\n");
    let answer = raw.line().unwrap();
    assert_eq!(answer["type"], "refused");
    assert!(
        answer["reason"].as_str().unwrap().contains("version 2"),
        "{answer}"
    );
    assert!(
        raw.line().is_none(),
        "the connection closes after a refusal"
    );
}

#[test]
fn garbage_and_oversized_hellos_get_an_error_then_a_refusal() {
    let server = server(config(1));
    for bytes in [
        b"garbage\n".to_vec(),
        [vec![b'{'; 10_000], b"\n".to_vec()].concat(),
    ] {
        let mut raw = Raw::connect(server.local_addr());
        raw.send(&bytes);
        let error = raw.line().unwrap();
        assert_eq!(error["type"], "error", "{error}");
        assert_eq!(raw.line().unwrap()["type"], "refused");
        assert!(raw.line().is_none());
    }
    // The server is still waiting for a real controller and takes one.
    let client = spawn_echo(server.local_addr(), Encoding::Json);
    let mut controllers = server.wait_for_controllers().unwrap();
    assert_eq!(controllers[0].step(&frame(0, 0.5)), Command::turn(0.5));
    controllers[0].shutdown("done");
    client.join().unwrap().unwrap();
}

#[test]
fn a_silent_peer_is_refused_after_the_handshake_timeout_without_blocking_others() {
    // A handshake timeout well above what a good handshake takes on a loaded machine, so that
    // "before the timeout" tells a silent peer that held the others up from one that did not.
    let handshake_timeout = Duration::from_secs(2);
    let server = server(ServerConfig {
        handshake_timeout,
        ..config(1)
    });
    let started = Instant::now();
    let mut silent = Raw::connect(server.local_addr());
    let client = spawn_echo(server.local_addr(), Encoding::Json);
    let mut controllers = server.wait_for_controllers().unwrap();
    assert!(
        started.elapsed() < handshake_timeout,
        "the silent peer held up the others"
    );
    let answer = silent.line().unwrap();
    assert_eq!(answer["type"], "refused");
    assert!(
        answer["reason"].as_str().unwrap().contains("no hello"),
        "{answer}"
    );
    controllers[0].shutdown("done");
    client.join().unwrap().unwrap();
}

#[test]
fn waiting_for_controllers_is_bounded() {
    let mut cfg = config(2);
    cfg.accept_timeout = Duration::from_millis(300);
    let server = server(cfg);
    let client = spawn_echo(server.local_addr(), Encoding::Json);
    let started = Instant::now();
    match server.wait_for_controllers() {
        Err(NetError::NotEnoughControllers {
            connected: 1,
            wanted: 2,
            ..
        }) => {}
        other => panic!(
            "expected NotEnoughControllers, got {:?}",
            other.map(|v| v.len())
        ),
    }
    assert!(started.elapsed() < Duration::from_secs(3));
    // The one that came is told why the run does not start.
    let session = client.join().unwrap().unwrap();
    assert!(session.reason.contains("only 1 of 2"), "{}", session.reason);
}

#[test]
fn garbage_and_oversized_commands_are_rejected_and_the_lockstep_goes_on() {
    let server = server(config(1));
    let addr = server.local_addr();
    let peer = std::thread::spawn(move || {
        let mut raw = Raw::connect(addr);
        assert_eq!(raw.hello()["type"], "welcome");
        assert_eq!(raw.line().unwrap()["type"], "frame");
        raw.send(b"this is not json\n");
        raw.send(&[vec![b' '; 8000], b"\n".to_vec()].concat());
        raw.send(b"{\"type\":\"saved\",\"path\":\"out of turn\"}\n");
        raw.send(b"{\"type\": \"command\", \"command\": {\"direction_deg\": 7.5, \"velocity_delta\": 0}}\n");
        let errors: Vec<serde_json::Value> = (0..3).map(|_| raw.line().unwrap()).collect();
        assert!(errors.iter().all(|e| e["type"] == "error"), "{errors:?}");
        assert!(
            errors[1]["message"].as_str().unwrap().contains("limit"),
            "{errors:?}"
        );
        assert_eq!(raw.line().unwrap()["type"], "shutdown");
    });
    let mut controllers = server.wait_for_controllers().unwrap();
    assert_eq!(controllers[0].step(&frame(0, 1.0)), Command::turn(7.5));
    assert!(controllers[0].fault().is_none());
    controllers[0].shutdown("done");
    peer.join().unwrap();
}

#[test]
fn a_controller_that_disconnects_mid_run_stops_its_robot_only() {
    let server = server(config(2));
    let addr = server.local_addr();
    let quitter = std::thread::spawn(move || {
        let mut raw = Raw::connect(addr);
        let robot = raw.hello()["robot"].as_u64().unwrap();
        for _ in 0..5 {
            assert_eq!(raw.line().unwrap()["type"], "frame");
            raw.send(
                b"{\"type\":\"command\",\"command\":{\"direction_deg\":1,\"velocity_delta\":0}}\n",
            );
        }
        robot as usize
    });
    let stayer = spawn_echo(addr, Encoding::Binary);
    let mut controllers = server.wait_for_controllers().unwrap();
    let abort = server.abort_flag();
    let quitter_robot = controllers
        .iter()
        .position(|c| c.client() == "raw")
        .unwrap();
    let stayer_robot = 1 - quitter_robot;
    for i in 0..20 {
        for c in &mut controllers {
            let command = c.step(&frame(i, 0.25));
            if c.robot() == stayer_robot {
                assert_eq!(command, Command::turn(stayer_robot as f64 * 100.0 + 0.25));
            } else if i >= 5 {
                assert_eq!(command, STOP_COMMAND);
            }
        }
    }
    let fault = controllers[quitter_robot].fault().expect("a fault").clone();
    assert_eq!(
        (fault.robot, fault.kind, fault.iteration),
        (quitter_robot, FaultKind::Disconnected, 6)
    );
    assert!(
        fault.message.starts_with("connection closed: ")
            && !fault
                .message
                .contains("connection closed: connection closed"),
        "{}",
        fault.message
    );
    assert_eq!(quitter.join().unwrap(), quitter_robot);
    assert!(controllers[stayer_robot].fault().is_none());
    assert!(
        !abort.load(Ordering::SeqCst),
        "stop-robot goes on while a controller is left"
    );
    assert!(matches!(
        controllers[quitter_robot].report(),
        Err(NetError::Stopped(_))
    ));
    controllers[stayer_robot].shutdown("done");
    assert_eq!(stayer.join().unwrap().unwrap().frames, 20);
}

#[test]
fn a_controller_that_stops_answering_times_out_and_can_end_the_run() {
    let mut cfg = config(1);
    cfg.step_timeout = Duration::from_millis(200);
    cfg.on_disconnect = DisconnectPolicy::EndRun;
    let server = server(cfg);
    let addr = server.local_addr();
    let sleeper = std::thread::spawn(move || {
        let mut raw = Raw::connect(addr);
        raw.hello();
        assert_eq!(raw.line().unwrap()["type"], "frame");
        // No answer: the server gives up, says why, and closes.
        let shutdown = raw.line().unwrap();
        assert_eq!(shutdown["type"], "shutdown");
        assert!(
            shutdown["reason"]
                .as_str()
                .unwrap()
                .contains("the run ends"),
            "{shutdown}"
        );
    });
    let mut controllers = server.wait_for_controllers().unwrap();
    let started = Instant::now();
    assert_eq!(controllers[0].step(&frame(41, 0.0)), STOP_COMMAND);
    assert!(started.elapsed() < Duration::from_secs(2));
    let fault = controllers[0].fault().unwrap();
    assert_eq!((fault.kind, fault.iteration), (FaultKind::Timeout, 42));
    assert!(server.abort_flag().load(Ordering::SeqCst));
    sleeper.join().unwrap();
}

#[test]
fn plain_controllers_report_frames_and_refuse_to_save() {
    let server = server(config(1));
    let addr = server.local_addr();
    let client = std::thread::spawn(move || {
        let mut client = Client::connect(addr, &client_config(Encoding::Binary)).unwrap();
        client.run(&mut Plain(Constant(Command::turn(-2.0))))
    });
    let mut controllers = server.wait_for_controllers().unwrap();
    let c = &mut controllers[0];
    assert_eq!(c.step(&frame(0, 1.0)), Command::turn(-2.0));
    assert!(matches!(c.save("/tmp/x"), Err(NetError::Remote(_))));
    assert_eq!(c.report().unwrap()["frames"], 1);
    c.shutdown("bye");
    assert_eq!(client.join().unwrap().unwrap().reason, "bye");
}
