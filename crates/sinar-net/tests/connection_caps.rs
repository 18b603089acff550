//! 1,000 idle connections against a server in the middle of a run: the run goes on, the
//! server's threads stay within twice its cap on handshakes in progress, and connections
//! beyond the caps are refused at once (or dropped for newer ones). (A test binary of its own, so that no other test's threads or
//! sockets are counted.)

use sensorimotor::{Command, Constant, SensorFrame};
use sinar_net::client::{Client, ClientConfig, Plain};
use sinar_net::server::{RemoteGroup, RunInfo, Server, ServerConfig};
use sinar_net::{Logger, NetError, silent_logger};
use std::io::Read;
use std::net::TcpStream;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const MAX_PENDING: usize = 8;

/// Threads of this process whose name starts with `prefix` (Linux; `None` elsewhere).
fn threads_named(prefix: &str) -> Option<usize> {
    let tasks = std::fs::read_dir("/proc/self/task").ok()?;
    Some(
        tasks
            .flatten()
            .filter_map(|t| std::fs::read_to_string(t.path().join("comm")).ok())
            .filter(|name| name.starts_with(prefix))
            .count(),
    )
}

#[test]
fn a_thousand_idle_connections_neither_stall_the_run_nor_multiply_threads() {
    // A thousand sockets in this process: more than the common soft limit of 1,024 open files.
    rlimit::increase_nofile_limit(4096).expect("raise the open-files limit");
    let lines = Arc::new(Mutex::new(0usize));
    let counter = Arc::clone(&lines);
    let log: Logger = Arc::new(move |_: &str| *counter.lock().unwrap() += 1);
    let config = ServerConfig {
        robots: 1,
        accept_timeout: Duration::from_secs(10),
        handshake_timeout: Duration::from_millis(500),
        step_timeout: Duration::from_secs(2),
        max_pending: MAX_PENDING,
        max_connections: 64,
        log,
        ..ServerConfig::default()
    };
    let info = RunInfo {
        angles_deg: vec![-45.0, 0.0, 45.0],
        range: 50.0,
        radius: 3.0,
        seeds: vec![1],
        iterations: 0,
    };
    let server = Server::bind("127.0.0.1:0", config, info).unwrap();
    let addr = server.local_addr();
    let client = std::thread::spawn(move || {
        let config = ClientConfig {
            log: silent_logger(),
            ..ClientConfig::default()
        };
        let mut client = Client::connect(addr, &config)?;
        Ok::<_, NetError>(client.run(&mut Plain(Constant(Command::turn(1.0))))?.frames)
    });
    let mut group = RemoteGroup::new(server.wait_for_controllers().unwrap());
    let frames = vec![SensorFrame::empty(3)];
    let mut commands = [Command::default()];
    let mut idle = Vec::new();
    let mut most_threads = 0;
    let mut longest = Duration::ZERO;
    let started = Instant::now();
    let mut iterations = 0;
    // The run goes on while the connections pile up, and a while after.
    while idle.len() < 1000 || started.elapsed() < Duration::from_millis(800) {
        for _ in 0..20 {
            if idle.len() < 1000 {
                idle.push(TcpStream::connect(addr).expect("the listener accepts"));
            }
        }
        let step = Instant::now();
        group.exchange(&frames, &mut commands);
        longest = longest.max(step.elapsed());
        assert_eq!(commands[0], Command::turn(1.0));
        iterations += 1;
        if let Some(n) = threads_named("sinar-net hands") {
            most_threads = most_threads.max(n);
        }
    }
    assert!(started.elapsed() < Duration::from_secs(10));
    assert!(longest < Duration::from_secs(2), "{longest:?}");
    // Handshakes in progress, and as many again dropped for newcomers whose threads are
    // ending.
    assert!(
        most_threads <= 2 * MAX_PENDING,
        "{most_threads} handshake threads"
    );
    if threads_named("").is_some() {
        assert!(most_threads >= 1, "no handshake thread was ever seen");
    }
    // Most were refused at once, without a thread: their connection is closed already, with
    // a refusal if it got through before the close.
    let mut closed = 0;
    for stream in &mut idle {
        stream
            .set_read_timeout(Some(Duration::from_millis(1)))
            .unwrap();
        let mut buf = [0u8; 256];
        let mut got = Vec::new();
        loop {
            match stream.read(&mut buf) {
                Ok(0) => {
                    closed += 1;
                    break;
                }
                Ok(n) => got.extend_from_slice(&buf[..n]),
                Err(_) => break,
            }
        }
        let text = String::from_utf8_lossy(&got);
        assert!(
            got.is_empty() || text.contains("refused"),
            "unexpected answer {text}"
        );
    }
    assert!(closed >= 1000 - 64, "only {closed} of 1000 closed");
    // The refusals were logged within one rate limit, not once each.
    let logged = *lines.lock().unwrap();
    let seconds = started.elapsed().as_secs_f64().ceil() as usize + 1;
    assert!(logged <= seconds * 11 + 4, "{logged} log lines");
    group.shutdown_all(|_| "done".into());
    assert_eq!(client.join().unwrap().unwrap(), iterations);
}
