//! Hostile and stuck peers against a group of remote controllers over loopback: a peer that
//! never reads, one that pipelines commands, one that answers out of step, floods of rejected
//! messages, silent peers. Each checks that the good controller's run goes on within the
//! configured deadlines. Every wait is bounded, and the deadlines are small so that each test
//! takes a second or two.

use sensorimotor::{Command, Controller, SensorFrame};
use sinar_net::client::{Client, ClientConfig};
use sinar_net::log_limit::BURST;
use sinar_net::server::{FaultKind, RemoteGroup, RunInfo, STOP_COMMAND, Server, ServerConfig};
use sinar_net::{Encoding, Logger, NetError, silent_logger};
use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The thesis's ray count: a JSON frame is then about 2.5 kB, so a peer that does not read
/// fills its socket buffers within a few thousand frames.
const SENSORS: usize = 67;
const WRITE_TIMEOUT: Duration = Duration::from_millis(300);
/// Long enough for the good controller to answer on a loaded machine (a late answer would
/// fault it and fail the test), short enough that the tests that wait it out stay quick.
const STEP_TIMEOUT: Duration = Duration::from_millis(1000);

fn config(robots: usize, log: Logger) -> ServerConfig {
    ServerConfig {
        robots,
        accept_timeout: Duration::from_secs(10),
        handshake_timeout: Duration::from_secs(2),
        step_timeout: STEP_TIMEOUT,
        control_timeout: STEP_TIMEOUT,
        write_timeout: WRITE_TIMEOUT,
        log,
        ..ServerConfig::default()
    }
}

fn server(config: ServerConfig) -> Server {
    let info = RunInfo {
        angles_deg: (0..SENSORS).map(|i| i as f64 - 33.0).collect(),
        range: 50.0,
        radius: 3.0,
        seeds: (0..config.robots as u64).collect(),
        iterations: 0,
    };
    Server::bind("127.0.0.1:0", config, info).expect("bind loopback")
}

/// Log lines, collected.
fn collecting_logger() -> (Logger, Arc<Mutex<Vec<String>>>) {
    let lines = Arc::new(Mutex::new(Vec::new()));
    let sink = Arc::clone(&lines);
    let log: Logger = Arc::new(move |l: &str| sink.lock().unwrap().push(l.to_string()));
    (log, lines)
}

/// Turns by the first distance reading, so every answer identifies its frame.
struct Echo;

impl Controller for Echo {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        Command::turn(frame.distances[0])
    }
}

impl sinar_net::client::NetController for Echo {}

fn spawn_good(addr: SocketAddr) -> JoinHandle<Result<u64, NetError>> {
    std::thread::spawn(move || {
        let config = ClientConfig {
            name: "good".into(),
            encoding: Encoding::Json,
            idle_timeout: Some(Duration::from_secs(20)),
            log: silent_logger(),
            ..ClientConfig::default()
        };
        let mut client = Client::connect(addr, &config)?;
        Ok(client.run(&mut Echo)?.frames)
    })
}

/// A hand-driven peer: says hello, then does whatever the test wants with the raw socket.
fn raw_peer(addr: SocketAddr, name: &str) -> (BufReader<TcpStream>, TcpStream) {
    let stream = TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(20)))
        .unwrap();
    let mut writer = stream.try_clone().unwrap();
    let hello = format!("{{\"type\":\"hello\",\"protocol\":1,\"client\":\"{name}\"}}\n");
    writer.write_all(hello.as_bytes()).unwrap();
    (BufReader::new(stream), writer)
}

/// Waits for both controllers and returns them as a group, the good one's slot first.
fn group_of(server: &Server) -> (RemoteGroup, usize, usize) {
    let controllers = server.wait_for_controllers().expect("both controllers");
    let good = controllers
        .iter()
        .position(|c| c.client() == "good")
        .unwrap();
    (RemoteGroup::new(controllers), good, 1 - good)
}

fn frames_of(iteration: u64) -> Vec<SensorFrame> {
    (0..2)
        .map(|_| {
            let mut frame = SensorFrame::empty(SENSORS);
            frame.iteration = iteration;
            frame.distances[0] = (iteration % 1000) as f64 / 1000.0;
            frame
        })
        .collect()
}

/// Steps the group until the bad slot is faulted (at most `limit` iterations), checking the
/// good slot's every answer; returns the longest exchange.
fn run_until_faulted(group: &mut RemoteGroup, good: usize, bad: usize, limit: u64) -> Duration {
    let mut commands = [Command::default(); 2];
    let mut longest = Duration::ZERO;
    for i in 0..limit {
        let frames = frames_of(i);
        let started = Instant::now();
        group.exchange(&frames, &mut commands);
        longest = longest.max(started.elapsed());
        assert_eq!(commands[good], Command::turn(frames[good].distances[0]));
        if group.controllers()[bad].fault().is_some() {
            assert_eq!(commands[bad], STOP_COMMAND);
            // The good controller goes on as before.
            for j in i + 1..i + 200 {
                let frames = frames_of(j);
                group.exchange(&frames, &mut commands);
                assert_eq!(commands[good], Command::turn(frames[good].distances[0]));
            }
            return longest;
        }
    }
    panic!("the bad peer was not faulted within {limit} iterations");
}

fn finish(mut group: RemoteGroup, good: usize, client: JoinHandle<Result<u64, NetError>>) {
    assert!(group.controllers()[good].fault().is_none());
    group.shutdown_all(|_| "done".into());
    assert!(client.join().unwrap().unwrap() > 0);
}

#[test]
fn a_pipelining_peer_that_never_reads_is_faulted_for_commands_sent_ahead() {
    let (log, lines) = collecting_logger();
    let server = server(config(2, log));
    let addr = server.local_addr();
    let good = spawn_good(addr);
    // Commands without end, never reading, numbered as the frames to come would be: all of
    // them sent before their frame.
    let (_reader, mut writer) = raw_peer(addr, "pipeliner");
    let pipeliner = std::thread::spawn(move || {
        let batch: Vec<u8> = (0..1000)
            .flat_map(|i| {
                format!(
                    "{{\"type\":\"command\",\"command\":{{\"direction_deg\":1,\"velocity_delta\":0}},\"iteration\":{i}}}\n"
                )
                .into_bytes()
            })
            .collect();
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(20) && writer.write_all(&batch).is_ok() {}
    });
    let (mut group, good_slot, bad) = group_of(&server);
    let started = Instant::now();
    run_until_faulted(&mut group, good_slot, bad, 200_000);
    let fault = group.controllers()[bad].fault().unwrap().clone();
    assert_eq!(fault.kind, FaultKind::Protocol, "{fault:?}");
    assert!(fault.message.contains("sent before frame"), "{fault:?}");
    assert!(started.elapsed() < Duration::from_secs(30));
    let said = lines.lock().unwrap().join("\n");
    assert!(
        said.contains("a command for iteration") && said.contains("sent before frame"),
        "{said}"
    );
    finish(group, good_slot, good);
    pipeliner.join().unwrap();
}

/// A peer that answers frame 0 and, in the same write, frame 1 before it has it: the early
/// command is rejected although it echoes the next frame's number, and the peer, which never
/// answers again, times out.
#[test]
fn a_command_for_a_frame_not_yet_sent_is_rejected_even_if_its_number_comes_next() {
    let (log, lines) = collecting_logger();
    let server = server(config(2, log));
    let addr = server.local_addr();
    let good = spawn_good(addr);
    let (mut reader, mut writer) = raw_peer(addr, "ahead");
    let (sent, sent_rx) = std::sync::mpsc::channel();
    let ahead = std::thread::spawn(move || {
        let command = |i: u64| {
            format!(
                "{{\"type\":\"command\",\"command\":{{\"direction_deg\":2,\"velocity_delta\":0}},\"iteration\":{i}}}\n"
            )
        };
        let mut line = String::new();
        loop {
            line.clear();
            if reader.read_line(&mut line).unwrap_or(0) == 0 {
                return;
            }
            if line.contains("\"frame\"") && line.contains("\"iteration\":0") {
                let both = command(0) + &command(1);
                writer.write_all(both.as_bytes()).unwrap();
                let _ = sent.send(());
            }
        }
    });
    let (mut group, good_slot, bad) = group_of(&server);
    let mut commands = [Command::default(); 2];
    group.exchange(&frames_of(0), &mut commands);
    assert_eq!(commands[bad], Command::turn(2.0));
    // Both commands went in one write, so in one segment: the server read the second with the
    // first, before frame 1 leaves.
    sent_rx.recv_timeout(Duration::from_secs(20)).unwrap();
    group.exchange(&frames_of(1), &mut commands);
    assert_eq!(
        commands[bad], STOP_COMMAND,
        "the early command was not taken"
    );
    let fault = group.controllers()[bad].fault().unwrap();
    assert_eq!(
        (fault.kind, fault.iteration),
        (FaultKind::Timeout, 2),
        "{fault:?}"
    );
    let said = lines.lock().unwrap().join("\n");
    assert!(
        said.contains("a command for iteration 1 sent before frame 1 was sent"),
        "{said}"
    );
    finish(group, good_slot, good);
    ahead.join().unwrap();
}

#[test]
fn a_peer_that_sends_junk_and_never_reads_is_dropped_within_one_frame() {
    let (log, lines) = collecting_logger();
    let server = server(config(2, log));
    let addr = server.local_addr();
    let good = spawn_good(addr);
    let (_reader, mut writer) = raw_peer(addr, "junk");
    let junk = std::thread::spawn(move || {
        let batch = b"this is not json\n".repeat(10_000);
        for _ in 0..100 {
            if writer.write_all(&batch).is_err() {
                break;
            }
        }
    });
    let (mut group, good_slot, bad) = group_of(&server);
    let started = Instant::now();
    run_until_faulted(&mut group, good_slot, bad, 10);
    let fault = group.controllers()[bad].fault().unwrap().clone();
    assert_eq!(
        (fault.kind, fault.iteration),
        (FaultKind::Protocol, 1),
        "{fault:?}"
    );
    assert!(started.elapsed() < Duration::from_secs(15));
    finish(group, good_slot, good);
    junk.join().unwrap();
    // 17 rejected messages, of which at most the burst is logged, plus the fault and the count.
    let lines = lines.lock().unwrap();
    let about_junk = lines.iter().filter(|l| l.contains("`junk` at")).count();
    assert!(about_junk <= BURST as usize + 2, "{lines:#?}");
    assert!(lines.iter().any(|l| l.contains("suppressed")), "{lines:#?}");
}

#[test]
fn a_flood_of_rejected_messages_below_the_cap_is_logged_within_the_rate_limit() {
    let (log, lines) = collecting_logger();
    let mut cfg = config(2, log);
    cfg.max_rejected = 20;
    let server = server(cfg);
    let addr = server.local_addr();
    let good = spawn_good(addr);
    // A peer in lockstep that sends 20 bad messages before each command: never over the cap,
    // so never dropped, but 20 log lines per iteration without a rate limit.
    let (mut reader, mut writer) = raw_peer(addr, "flood");
    let flood = std::thread::spawn(move || {
        let mut line = String::new();
        let mut frames = 0;
        let burst = b"junk\n".repeat(20);
        loop {
            line.clear();
            if reader.read_line(&mut line).unwrap_or(0) == 0 || line.contains("shutdown") {
                return frames;
            }
            if line.contains("\"frame\"") {
                frames += 1;
                let mut out = burst.clone();
                out.extend_from_slice(
                    b"{\"type\":\"command\",\"command\":{\"direction_deg\":2,\"velocity_delta\":0}}\n",
                );
                writer.write_all(&out).unwrap();
            }
        }
    });
    let (mut group, good_slot, bad) = group_of(&server);
    let started = Instant::now();
    let mut commands = [Command::default(); 2];
    let iterations = 1000;
    for i in 0..iterations {
        group.exchange(&frames_of(i), &mut commands);
        assert_eq!(commands[bad], Command::turn(2.0));
    }
    let seconds = started.elapsed().as_secs_f64();
    assert!(group.controllers()[bad].fault().is_none());
    finish(group, good_slot, good);
    assert_eq!(flood.join().unwrap(), iterations);
    let lines = lines.lock().unwrap();
    let windows = seconds.ceil() as usize + 1;
    assert!(
        lines.len() <= windows * (BURST as usize + 1) + 2,
        "{} lines in {seconds:.1} s for 20,000 rejected messages",
        lines.len()
    );
    let suppressed: u64 = lines
        .iter()
        .filter_map(|l| l.split(": ").nth(1)?.split(' ').next()?.parse::<u64>().ok())
        .sum();
    let shown = lines.iter().filter(|l| l.contains("malformed")).count() as u64;
    assert_eq!(shown + suppressed, 20 * iterations, "{lines:#?}");
}

#[test]
fn a_command_that_echoes_another_iteration_is_rejected_not_taken() {
    let server = server(config(2, silent_logger()));
    let addr = server.local_addr();
    let good = spawn_good(addr);
    // Answers every frame with a command for iteration 0: right once, then out of step.
    let (mut reader, mut writer) = raw_peer(addr, "stale");
    let stale = std::thread::spawn(move || {
        let mut line = String::new();
        let mut errors = Vec::new();
        loop {
            line.clear();
            if reader.read_line(&mut line).unwrap_or(0) == 0 {
                return errors;
            }
            if line.contains("\"frame\"") {
                let _ = writer.write_all(b"{\"type\":\"command\",\"command\":{\"direction_deg\":3,\"velocity_delta\":0},\"iteration\":0}\n");
            } else if line.contains("\"error\"") {
                errors.push(line.clone());
            }
        }
    });
    let (mut group, good_slot, bad) = group_of(&server);
    let mut commands = [Command::default(); 2];
    group.exchange(&frames_of(0), &mut commands);
    assert_eq!(commands[bad], Command::turn(3.0));
    let started = Instant::now();
    group.exchange(&frames_of(1), &mut commands);
    // Its answer to frame 1 says it answers frame 0: rejected, and no other comes in time.
    assert_eq!(commands[bad], STOP_COMMAND);
    let fault = group.controllers()[bad].fault().unwrap();
    assert_eq!(
        (fault.kind, fault.iteration),
        (FaultKind::Timeout, 2),
        "{fault:?}"
    );
    assert!(started.elapsed() >= STEP_TIMEOUT);
    finish(group, good_slot, good);
    let errors = stale.join().unwrap();
    assert!(
        errors[0].contains("a command for iteration 0") && errors[0].contains("iteration 1"),
        "{errors:?}"
    );
}

/// Two silent peers and a good one in one exchange: the good one's answer, read after the
/// silent ones' wait had used up the deadline, counts; the silent ones are faulted for a
/// timeout, once each, in that one exchange. Counted from the faults and the server's log, not
/// from how long the exchange took (only a minimum is checked: nothing times out early).
#[test]
fn silent_peers_share_one_deadline_and_answers_that_came_in_time_count() {
    let (log, lines) = collecting_logger();
    let server = server(config(3, log));
    let addr = server.local_addr();
    // Two silent peers first, so that they take slots 0 and 1 and are read before the good one.
    // Each waits for its welcome, which names its slot, before the next connects.
    let mut silent: Vec<_> = ["silent-a", "silent-b"]
        .iter()
        .enumerate()
        .map(|(slot, name)| {
            let (mut reader, writer) = raw_peer(addr, name);
            let mut welcome = String::new();
            reader.read_line(&mut welcome).unwrap();
            assert!(
                welcome.contains("\"welcome\"") && welcome.contains(&format!("\"robot\":{slot},")),
                "{welcome}"
            );
            (reader, writer)
        })
        .collect();
    let good = spawn_good(addr);
    let controllers = server.wait_for_controllers().unwrap();
    let names: Vec<&str> = controllers.iter().map(|c| c.client()).collect();
    assert_eq!(names, ["silent-a", "silent-b", "good"]);
    let mut group = RemoteGroup::new(controllers);
    let mut commands = [Command::default(); 3];
    let mut frames: Vec<SensorFrame> = (0..3).map(|_| SensorFrame::empty(SENSORS)).collect();
    frames[2].distances[0] = 0.5;
    let logged_before = lines.lock().unwrap().len();
    let started = Instant::now();
    let faults = group.exchange(&frames, &mut commands).to_vec();
    assert!(started.elapsed() >= STEP_TIMEOUT);
    // Both silent peers, and only they, time out in this exchange, each once; the good answer,
    // read after the deadline had passed, counts.
    let robots: Vec<(usize, FaultKind, u64)> = faults
        .iter()
        .map(|f| (f.robot, f.kind, f.iteration))
        .collect();
    assert_eq!(
        robots,
        [(0, FaultKind::Timeout, 1), (1, FaultKind::Timeout, 1)],
        "{faults:?}"
    );
    assert_eq!(commands[2], Command::turn(0.5));
    assert_eq!(&commands[..2], &[STOP_COMMAND, STOP_COMMAND]);
    assert!(group.controllers()[2].fault().is_none());
    // The server logs each fault once, as "robot N (`client` at ...): timeout at iteration 1".
    let timeouts: Vec<String> = lines.lock().unwrap()[logged_before..]
        .iter()
        .filter(|l| l.contains("timeout at iteration 1:"))
        .cloned()
        .collect();
    assert_eq!(timeouts.len(), 2, "{timeouts:?}");
    assert!(
        timeouts[0].starts_with("robot 0 (`silent-a`"),
        "{timeouts:?}"
    );
    assert!(
        timeouts[1].starts_with("robot 1 (`silent-b`"),
        "{timeouts:?}"
    );
    // Faulted peers are told why before the connection closes.
    for (reader, _) in &mut silent {
        let mut lines = String::new();
        while reader.read_line(&mut lines).unwrap_or(0) > 0 {}
        assert!(lines.contains("\"shutdown\""), "{lines}");
    }
    finish(group, 2, good);
}

#[test]
fn control_requests_go_to_every_controller_before_any_answer_is_awaited() {
    let server = server(config(2, silent_logger()));
    let addr = server.local_addr();
    // Both answer frames but never a control request.
    let peers: Vec<_> = (0..2)
        .map(|i| {
            let (mut reader, mut writer) = raw_peer(addr, &format!("mute-{i}"));
            std::thread::spawn(move || {
                let mut line = String::new();
                while reader.read_line(&mut line).unwrap_or(0) > 0 {
                    if line.contains("\"frame\"") {
                        let _ = writer.write_all(b"{\"type\":\"command\",\"command\":{\"direction_deg\":0,\"velocity_delta\":0}}\n");
                    }
                    line.clear();
                }
            })
        })
        .collect();
    let mut group = RemoteGroup::new(server.wait_for_controllers().unwrap());
    let mut commands = [Command::default(); 2];
    group.exchange(&frames_of(0), &mut commands);
    let started = Instant::now();
    let saved = group.save_all(|robot| format!("controller-{robot}.json"));
    let took = started.elapsed();
    assert!(took >= STEP_TIMEOUT && took < STEP_TIMEOUT * 2, "{took:?}");
    assert!(saved.iter().all(|s| matches!(s, Err(NetError::Timeout(_)))));
    // A controller that does not answer a control request is faulted: the report that follows
    // does not wait for it again.
    let started = Instant::now();
    let reports = group.report_all();
    assert!(started.elapsed() < STEP_TIMEOUT);
    assert!(
        reports
            .iter()
            .all(|r| matches!(r, Err(NetError::Stopped(_))))
    );
    let fault = group.controllers()[0].fault().unwrap();
    // The fault came after iteration 1 was computed with its command.
    assert_eq!((fault.kind, fault.iteration), (FaultKind::Timeout, 2));
    group.shutdown_all(|_| "done".into());
    for peer in peers {
        peer.join().unwrap();
    }
}

/// A peer that answers `frames` frames, then closes its connection.
fn quitter(addr: SocketAddr, name: &str, frames: usize) -> JoinHandle<()> {
    let (mut reader, mut writer) = raw_peer(addr, name);
    std::thread::spawn(move || {
        let mut line = String::new();
        let mut answered = 0;
        while answered < frames && reader.read_line(&mut line).unwrap_or(0) > 0 {
            if line.contains("\"frame\"") {
                answered += 1;
                let _ = writer.write_all(
                    b"{\"type\":\"command\",\"command\":{\"direction_deg\":1,\"velocity_delta\":0}}\n",
                );
            }
            line.clear();
        }
    })
}

#[test]
fn a_group_ends_its_session_under_end_run_and_under_stop_robot_once_no_controller_is_left() {
    use sensorimotor::ControllerGroup;
    use sinar_net::server::DisconnectPolicy;
    for policy in [DisconnectPolicy::StopRobot, DisconnectPolicy::EndRun] {
        let server = server(ServerConfig {
            on_disconnect: policy,
            ..config(2, silent_logger())
        });
        let addr = server.local_addr();
        let early = quitter(addr, "early", 1);
        let mut late = Some(quitter(addr, "late", 2));
        let controllers = server.wait_for_controllers().unwrap();
        let slot = |name: &str| controllers.iter().position(|c| c.client() == name);
        let (early_slot, late_slot) = (slot("early").unwrap(), slot("late").unwrap());
        let mut group = RemoteGroup::new(controllers);
        let mut commands = [Command::default(); 2];
        assert!(group.answer_all(&frames_of(0), &mut commands).is_continue());
        early.join().unwrap();
        let second = group.answer_all(&frames_of(1), &mut commands);
        assert!(group.controllers()[early_slot].fault().is_some());
        assert_eq!(commands[early_slot], STOP_COMMAND);
        match policy {
            DisconnectPolicy::EndRun => assert!(second.is_break(), "end-run goes on"),
            DisconnectPolicy::StopRobot => {
                assert!(
                    second.is_continue(),
                    "stop-robot ends with a controller left"
                );
                assert_eq!(commands[late_slot], Command::turn(1.0));
                late.take().unwrap().join().unwrap();
                let third = group.answer_all(&frames_of(2), &mut commands);
                assert!(third.is_break(), "stop-robot goes on without controllers");
            }
        }
        group.shutdown_all(|_| "done".into());
        if let Some(late) = late {
            late.join().unwrap();
        }
    }
}

#[test]
fn stray_answers_to_a_save_request_name_the_message_awaited() {
    let server = server(config(1, silent_logger()));
    let addr = server.local_addr();
    // Answers a save request with commands only.
    let (mut reader, mut writer) = raw_peer(addr, "stray");
    let peer = std::thread::spawn(move || {
        let mut line = String::new();
        while reader.read_line(&mut line).unwrap_or(0) > 0 {
            if line.contains("\"save\"") {
                let command =
                    b"{\"type\":\"command\",\"command\":{\"direction_deg\":1,\"velocity_delta\":0}}\n";
                let _ = writer.write_all(&command.repeat(40));
            }
            line.clear();
        }
    });
    let mut controller = server.wait_for_controllers().unwrap().remove(0);
    let error = controller.save("state.json").unwrap_err().to_string();
    assert!(
        error.contains("messages that were not a `saved` message"),
        "{error}"
    );
    controller.shutdown("done");
    peer.join().unwrap();
}
