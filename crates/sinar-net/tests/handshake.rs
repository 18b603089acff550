//! `server::Handshake`: the server's handshake in two steps, answered by the caller (as the
//! desktop app does, which picks the robot itself), over real loopback sockets.

use sensorimotor::{Command, Constant, Controller, SensorFrame};
use sinar_net::client::{Client, ClientConfig, Plain};
use sinar_net::server::{Handshake, RunInfo, ServerConfig};
use sinar_net::{Encoding, NetError, silent_logger};
use std::net::TcpListener;
use std::time::Duration;

fn config() -> ServerConfig {
    ServerConfig {
        handshake_timeout: Duration::from_millis(500),
        step_timeout: Duration::from_secs(5),
        log: silent_logger(),
        ..ServerConfig::default()
    }
}

fn info() -> RunInfo {
    RunInfo {
        angles_deg: vec![-90.0, 0.0, 90.0],
        range: 50.0,
        radius: 3.0,
        seeds: vec![7, 8, 9],
        iterations: 0,
    }
}

fn client(addr: std::net::SocketAddr) -> std::thread::JoinHandle<Result<Client, NetError>> {
    std::thread::spawn(move || {
        Client::connect(
            addr,
            &ClientConfig {
                name: "two-step".into(),
                encoding: Encoding::Binary,
                log: silent_logger(),
                ..ClientConfig::default()
            },
        )
    })
}

#[test]
fn the_caller_picks_the_robot_and_the_controller_steps() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let pending = client(listener.local_addr().unwrap());
    let (stream, _) = listener.accept().unwrap();
    let handshake = Handshake::read(stream, &config()).expect("a valid hello");
    assert_eq!(handshake.client(), "two-step");
    assert_eq!(handshake.hello().encoding, Encoding::Binary);
    let mut controller = handshake.welcome(2, &info(), &config()).expect("welcomed");
    let mut client = pending.join().unwrap().expect("connected");
    let w = client.welcome();
    assert_eq!((w.robot, w.robots, w.seed, w.sensors), (2, 3, 9, 3));
    assert_eq!(w.encoding, Encoding::Binary);
    let session = std::thread::spawn(move || {
        client.run(&mut Plain(Constant(Command {
            direction_deg: 3.0,
            velocity_delta: 0.0,
            monotony: true,
        })))
    });
    let mut frame = SensorFrame::empty(3);
    for i in 0..5 {
        frame.iteration = i;
        let c = controller.step(&frame);
        assert_eq!((c.direction_deg, c.monotony), (3.0, true));
    }
    assert!(controller.fault().is_none());
    controller.shutdown("done");
    let session = session.join().unwrap().expect("a clean end");
    assert_eq!((session.frames, session.reason.as_str()), (5, "done"));
}

#[test]
fn the_caller_refuses_with_its_reason_and_a_robot_out_of_range_is_an_error() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let pending = client(addr);
    let (stream, _) = listener.accept().unwrap();
    let handshake = Handshake::read(stream, &config()).unwrap();
    handshake.refuse(&config(), "full: no robot for you".into());
    match pending.join().unwrap() {
        Err(NetError::Refused(reason)) => assert_eq!(reason, "full: no robot for you"),
        Err(e) => panic!("expected a refusal, got {e}"),
        Ok(_) => panic!("expected a refusal, got a welcome"),
    }

    let pending = client(addr);
    let (stream, _) = listener.accept().unwrap();
    let handshake = Handshake::read(stream, &config()).unwrap();
    let error = handshake
        .welcome(3, &info(), &config())
        .err()
        .expect("robot 3 of 3");
    assert!(error.to_string().contains("robot 3"), "{error}");
    // The connection closed without a welcome.
    assert!(pending.join().unwrap().is_err());
}
