//! Lockstep throughput with one controller over loopback:
//!
//! ```text
//! cargo run --release -p sinar-net --example loopback_bench [-- ITERATIONS]
//! ```
//!
//! For each encoding it measures iterations per second of the protocol alone (the same 67-ray
//! frame sent again and again) and of a real lockstep run (the world of
//! `environments/simple.toml` stepped after every answer, through the session every front end
//! steps), next to the same session with the controller in-process. The controller is a
//! trivial one, so the figures are the transport's cost.

use sensorimotor::{Command, Constant, Controller, ControllerGroup, SensorFrame};
use sinar_net::client::{Client, ClientConfig, Plain};
use sinar_net::server::{RemoteController, RemoteGroup, RunInfo, Server, ServerConfig};
use sinar_net::{Encoding, silent_logger};
use sinar_session::Session;
use sinar_world::{Environment, World};
use std::time::{Duration, Instant};

fn world() -> World {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../environments/simple.toml"
    );
    let env = Environment::load(path).expect("environments/simple.toml");
    let pose = env.start_poses()[0].pose();
    World::new(&env, &[pose], 1).expect("a world")
}

fn bench(encoding: Encoding, iterations: u64, with_world: bool) -> f64 {
    let mut world = world();
    let params = world.robot_params().clone();
    let info = RunInfo {
        angles_deg: world.sensor_angles_deg().to_vec(),
        range: params.range,
        radius: params.radius,
        seeds: vec![0],
        iterations,
    };
    let config = ServerConfig {
        log: silent_logger(),
        ..ServerConfig::default()
    };
    let server = Server::bind("127.0.0.1:0", config, info).expect("bind");
    let addr = server.local_addr();
    let client = std::thread::spawn(move || {
        let config = ClientConfig {
            encoding,
            log: silent_logger(),
            idle_timeout: Some(Duration::from_secs(60)),
            ..ClientConfig::default()
        };
        let mut client = Client::connect(addr, &config).expect("connect");
        client
            .run(&mut Plain(Constant(Command::turn(0.5))))
            .expect("session")
    });
    let mut controllers = server.wait_for_controllers().expect("a controller");
    let rate = if with_world {
        let group = RemoteGroup::new(controllers);
        let mut session = Session::with_world(world, group)
            .expect("a session")
            .without_log();
        let rate = iterations_per_second(&mut session, iterations);
        finish(&mut session.controllers_mut().controllers_mut()[0]);
        rate
    } else {
        let fixed: SensorFrame = world.observe()[0].clone();
        let started = Instant::now();
        for _ in 0..iterations {
            controllers[0].step(&fixed);
        }
        let rate = iterations as f64 / started.elapsed().as_secs_f64();
        finish(&mut controllers[0]);
        rate
    };
    client.join().expect("client thread");
    rate
}

/// Checks that the controller lasted the whole run, and ends its session.
fn finish(remote: &mut RemoteController) {
    assert!(
        remote.fault().is_none(),
        "the controller failed: {:?}",
        remote.fault()
    );
    remote.shutdown("bench done");
}

/// Iterations per second of `iterations` steps of `session`.
fn iterations_per_second<C: ControllerGroup>(session: &mut Session<C>, iterations: u64) -> f64 {
    let started = Instant::now();
    for _ in 0..iterations {
        session.step().expect("the controller stays");
    }
    iterations as f64 / started.elapsed().as_secs_f64()
}

fn main() {
    let iterations: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200_000);
    let in_process = vec![Constant(Command::turn(0.5))];
    let mut session = Session::with_world(world(), in_process)
        .expect("a session")
        .without_log();
    let alone = iterations_per_second(&mut session, iterations);
    println!("{iterations} lockstep iterations, one controller over loopback (TCP_NODELAY)");
    println!("  controller in-process:        {alone:>10.0} it/s");
    for encoding in [Encoding::Json, Encoding::Binary] {
        let protocol = bench(encoding, iterations, false);
        let full = bench(encoding, iterations, true);
        println!("  {encoding:<6} protocol only:         {protocol:>10.0} it/s");
        println!("  {encoding:<6} protocol + world step: {full:>10.0} it/s");
    }
}
