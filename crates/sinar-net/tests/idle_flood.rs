//! 1,000 idle connections from one address, then a real controller: it is served while idle
//! connections are still held, long before any of them could time out. (A test binary of its
//! own: it opens a thousand sockets.)

use sensorimotor::{Command, Constant};
use sinar_net::client::{Client, ClientConfig, Plain};
use sinar_net::server::{RunInfo, Server, ServerConfig};
use sinar_net::{NetError, silent_logger};
use std::io::Read;
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// Far beyond the test: no idle connection is let go by its handshake timeout.
const HANDSHAKE_TIMEOUT: Duration = Duration::from_secs(600);

#[test]
fn a_thousand_idle_connections_do_not_lock_a_controller_out() {
    rlimit::increase_nofile_limit(4096).expect("raise the open-files limit");
    let config = ServerConfig {
        robots: 1,
        accept_timeout: Duration::from_secs(120),
        handshake_timeout: HANDSHAKE_TIMEOUT,
        log: silent_logger(),
        ..ServerConfig::default()
    };
    let (max_pending, grace) = (config.max_pending, config.hello_grace);
    let info = RunInfo {
        angles_deg: vec![0.0],
        range: 50.0,
        radius: 3.0,
        seeds: vec![1],
        iterations: 0,
    };
    let server = Server::bind("127.0.0.1:0", config, info).unwrap();
    let addr = server.local_addr();
    let mut idle: Vec<TcpStream> = (0..1000)
        .map(|_| TcpStream::connect(addr).expect("the listener accepts"))
        .collect();
    // The good client, as `sinar connect` is: it retries while the server is busy.
    let started = Instant::now();
    let client = std::thread::spawn(move || {
        let config = ClientConfig {
            name: "good".into(),
            busy_retry: Duration::from_secs(60),
            log: silent_logger(),
            ..ClientConfig::default()
        };
        let mut client = Client::connect(addr, &config)?;
        let served = started.elapsed();
        client.run(&mut Plain(Constant(Command::turn(1.0))))?;
        Ok::<_, NetError>(served)
    });
    let controllers = server
        .wait_for_controllers()
        .expect("the good client is served");
    assert_eq!(controllers[0].client(), "good");
    // Idle connections still held by the server at that moment (the newest ones): the good
    // client did not wait for them to time out.
    let held = idle.iter_mut().map(still_open).filter(|&open| open).count();
    assert!(
        (1..=max_pending).contains(&held),
        "{held} idle connections held when the good client was served"
    );
    let mut group = sinar_net::server::RemoteGroup::new(controllers);
    group.shutdown_all(|_| "done".into());
    let served = client.join().unwrap().unwrap();
    // Served within the grace an idle connection keeps its place plus the client's pauses
    // between tries (50 ms, doubling, at most 1 s apart): about half a second, and far less
    // than the handshake timeout, whatever the machine's load.
    assert!(
        served < HANDSHAKE_TIMEOUT / 10,
        "served after {served:?} (grace {grace:?})"
    );
    eprintln!("served after {served:?}");
}

/// Whether the server still holds `stream` open: nothing to read, no end of stream.
fn still_open(stream: &mut TcpStream) -> bool {
    stream
        .set_read_timeout(Some(Duration::from_millis(1)))
        .unwrap();
    let mut buf = [0u8; 512];
    matches!(
        stream.read(&mut buf),
        Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut)
    )
}
