//! Lockstep throughput with 1 and 2 remote CONAR controllers over loopback:
//!
//! ```text
//! cargo run --release -p sinar-net --example lockstep_bench [-- ITERATIONS [REPEATS [LATENCY_US]]]
//! ```
//!
//! Each controller is CONAR (`full`, the seed the server suggests) in a client thread of this
//! process; the world is `environments/multi.toml` with its first one or two start poses. The
//! figure is lockstep iterations per second of a session (an iteration answers every
//! robot's frame, then steps the world), the median of REPEATS runs, for both encodings and
//! both ways of gathering the commands: one round trip after another (a `Vec` of remote
//! controllers as the session's controller group), and the group exchange (a `RemoteGroup`:
//! every frame sent, then every command gathered). The ratio is the 2-client rate over the
//! 1-client rate.
//!
//! Over loopback a round trip is all CPU (system calls and wake-ups), so whether two clients
//! overlap depends on a core being free for each: on a busy host the scheduler runs them one
//! after the other whatever the server does. LATENCY_US > 0 makes each client wait that long
//! before it answers, as a controller on another machine would (the wire's round trip), which
//! the group exchange overlaps and one round trip after another adds up.

use conar::{Conar, ConarParams, Variant};
use sensorimotor::{Command, Controller, ControllerGroup};
use sinar_net::client::{Client, ClientConfig, Plain};
use sinar_net::server::{RemoteGroup, RunInfo, Server, ServerConfig};
use sinar_net::{Encoding, silent_logger};
use sinar_session::Session;
use sinar_world::{Environment, World};
use std::time::{Duration, Instant};

#[derive(Clone, Copy, PartialEq)]
enum Gather {
    OneAfterAnother,
    Group,
}

fn world(robots: usize) -> World {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../environments/multi.toml");
    let env = Environment::load(path).expect("environments/multi.toml");
    let poses: Vec<_> = env.start_poses()[..robots]
        .iter()
        .map(|s| s.pose())
        .collect();
    World::new(&env, &poses, 1).expect("a world")
}

/// CONAR on a machine `latency` away: the answer comes one round trip's wire time later.
struct Distant {
    conar: Conar,
    latency: Duration,
}

impl Controller for Distant {
    fn step(&mut self, frame: &sensorimotor::SensorFrame) -> Command {
        let command = self.conar.step(frame);
        if !self.latency.is_zero() {
            std::thread::sleep(self.latency);
        }
        command
    }
}

fn run(
    robots: usize,
    encoding: Encoding,
    gather: Gather,
    iterations: u64,
    latency: Duration,
) -> f64 {
    let world = world(robots);
    let params = world.robot_params().clone();
    let info = RunInfo {
        angles_deg: world.sensor_angles_deg().to_vec(),
        range: params.range,
        radius: params.radius,
        seeds: (0..robots as u64).map(|i| 1000 + i).collect(),
        iterations,
    };
    let config = ServerConfig {
        robots,
        log: silent_logger(),
        ..ServerConfig::default()
    };
    let server = Server::bind("127.0.0.1:0", config, info).expect("bind");
    let addr = server.local_addr();
    let clients: Vec<_> = (0..robots)
        .map(|_| {
            std::thread::spawn(move || {
                let config = ClientConfig {
                    encoding,
                    log: silent_logger(),
                    idle_timeout: Some(Duration::from_secs(60)),
                    ..ClientConfig::default()
                };
                let mut client = Client::connect(addr, &config).expect("connect");
                let seed = client.welcome().seed;
                let conar = Conar::new(ConarParams::for_variant(Variant::Full), seed)
                    .expect("CONAR's defaults");
                let mut brain = Plain(Distant { conar, latency });
                client.run(&mut brain).expect("session").frames
            })
        })
        .collect();
    let controllers = server.wait_for_controllers().expect("the controllers");
    let (rate, group) = match gather {
        // A `Vec` of controllers is a group whose members answer one after the other.
        Gather::OneAfterAnother => {
            let (rate, controllers) = time_steps(world, controllers, iterations);
            (rate, RemoteGroup::new(controllers))
        }
        Gather::Group => time_steps(world, RemoteGroup::new(controllers), iterations),
    };
    let mut group = group;
    for c in group.controllers() {
        assert!(
            c.fault().is_none(),
            "the controller failed: {:?}",
            c.fault()
        );
    }
    group.shutdown_all(|_| "bench done".into());
    for client in clients {
        assert_eq!(client.join().expect("client thread"), iterations);
    }
    rate
}

/// Iterations per second of a session of `world` and `controllers`, and the controllers back.
fn time_steps<C: ControllerGroup>(world: World, controllers: C, iterations: u64) -> (f64, C) {
    let mut session = Session::with_world(world, controllers)
        .expect("one controller per robot")
        .without_log();
    let started = Instant::now();
    for _ in 0..iterations {
        session.step().expect("no controller failed");
    }
    let rate = iterations as f64 / started.elapsed().as_secs_f64();
    (rate, session.into_parts().1)
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let iterations: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(20_000);
    let repeats: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(3);
    let latency = Duration::from_micros(args.next().and_then(|a| a.parse().ok()).unwrap_or(0));
    println!(
        "{iterations} lockstep iterations of remote CONAR (full) over loopback, median of {repeats}, \
         {} µs of simulated wire latency per round trip",
        latency.as_micros()
    );
    print_load("before");
    println!("  encoding  gathering          1 client    2 clients   ratio");
    for encoding in [Encoding::Json, Encoding::Binary] {
        for (gather, name) in [
            (Gather::OneAfterAnother, "one after another"),
            (Gather::Group, "group exchange"),
        ] {
            let mut rates = [Vec::new(), Vec::new()];
            // Interleaved, so that a change in the machine's load hits both alike.
            for _ in 0..repeats {
                for robots in 1..=2 {
                    rates[robots - 1].push(run(robots, encoding, gather, iterations, latency));
                }
            }
            let [one, two] = rates.map(median);
            println!(
                "  {:<8}  {name:<17}  {one:>8.0}/s  {two:>8.0}/s   {:.2}",
                encoding.to_string(),
                two / one
            );
        }
    }
    print_load("after");
}

/// The host's load average (Linux), since the 2-client figure depends on a core being free.
fn print_load(when: &str) {
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        println!("  load average {when}: {}", load.trim());
    }
}
