//! Remote robots: controllers in other processes (`sinar connect`, `examples/python_controller.py`,
//! any client of `docs/protocol.md`) drive robots of the live run over TCP.
//!
//! [`Listener`] accepts connections on a background thread and reads each one's hello on a
//! thread of its own with `sinar_net`'s [`Handshake`] (the same code as `sinar serve`), so a
//! silent peer holds nothing up. The UI thread polls it once per frame: it picks the robot, sends
//! the welcome (one small write) and installs the resulting [`RemoteLink`] as that robot's
//! [`crate::sim::Brain::Remote`]. From then on every iteration sends the robot's frame and waits
//! for the command (lockstep), within [`STEP_TIMEOUT`]. A controller that disconnects or times
//! out leaves its robot stopped; the app goes on and says so.

use sinar_net::server::{DisconnectPolicy, Fault, Handshake, RemoteController, ServerConfig};
use sinar_net::{Counters, Encoding, Logger};
use sinar_proto::{Command, Controller, SensorFrame};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

/// How long a remote controller may take to answer a frame before its robot is stopped. The
/// world steps on the UI thread, so this is also the longest a stalled controller can freeze
/// the view.
pub const STEP_TIMEOUT: Duration = Duration::from_secs(2);

/// What the listener hands the UI thread.
pub enum Incoming {
    /// A connection whose hello was read and accepted: answer it with a welcome or a refusal.
    Hello(Box<Handshake>),
    /// A log line of the networked mode (refused hellos, faults, messages from controllers).
    Log(String),
}

/// Wakes the UI when something arrives (egui repaints only on events while idle).
type Waker = Arc<Mutex<Option<egui::Context>>>;

fn wake(waker: &Waker) {
    if let Some(ctx) = waker.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
        ctx.request_repaint();
    }
}

/// A TCP listener for remote controllers, accepting on a background thread.
pub struct Listener {
    addr: SocketAddr,
    config: ServerConfig,
    incoming: Receiver<Incoming>,
    waker: Waker,
    stopping: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Listener {
    /// Listens on `addr` (`127.0.0.1:7878`; port 0 picks a free one, see [`Listener::local_addr`]).
    pub fn bind(addr: &str) -> Result<Listener, String> {
        let listener =
            TcpListener::bind(addr.trim()).map_err(|e| format!("cannot listen on {addr}: {e}"))?;
        let addr = listener
            .local_addr()
            .map_err(|e| format!("cannot listen on {addr}: {e}"))?;
        let (tx, incoming) = mpsc::channel();
        let waker: Waker = Arc::new(Mutex::new(None));
        let log_tx = Mutex::new(tx.clone());
        let log_waker = Arc::clone(&waker);
        let log: Logger = Arc::new(move |line: &str| {
            eprintln!("sinar gui: {line}");
            let _ = log_tx
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .send(Incoming::Log(line.to_string()));
            wake(&log_waker);
        });
        let config = ServerConfig {
            robots: 1,
            handshake_timeout: Duration::from_secs(5),
            step_timeout: STEP_TIMEOUT,
            control_timeout: Duration::from_secs(5),
            on_disconnect: DisconnectPolicy::StopRobot,
            allow_binary: true,
            log,
            ..ServerConfig::default()
        };
        let stopping = Arc::new(AtomicBool::new(false));
        let thread = {
            let (config, stopping, waker) =
                (config.clone(), Arc::clone(&stopping), Arc::clone(&waker));
            std::thread::Builder::new()
                .name("sinar-gui accept".into())
                .spawn(move || accept_loop(listener, config, tx, stopping, waker))
                .map_err(|e| format!("cannot start the accept thread: {e}"))?
        };
        Ok(Listener {
            addr,
            config,
            incoming,
            waker,
            stopping,
            thread: Some(thread),
        })
    }

    /// The address actually bound.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The timeouts and policy remote controllers get.
    pub fn config(&self) -> &ServerConfig {
        &self.config
    }

    /// Repaint this context when a connection or a log line arrives.
    pub fn set_waker(&self, ctx: &egui::Context) {
        let mut w = self.waker.lock().unwrap_or_else(|e| e.into_inner());
        if w.is_none() {
            *w = Some(ctx.clone());
        }
    }

    /// What arrived since the last call.
    pub fn poll(&self) -> Vec<Incoming> {
        self.incoming.try_iter().collect()
    }

    /// Refuses a connection (on a thread of its own: closing lingers up to 200 ms).
    pub fn refuse(&self, handshake: Box<Handshake>, reason: String) {
        let config = self.config.clone();
        let _ = std::thread::Builder::new()
            .name("sinar-gui refuse".into())
            .spawn(move || handshake.refuse(&config, reason));
    }
}

impl Drop for Listener {
    fn drop(&mut self) {
        self.stopping.store(true, Ordering::SeqCst);
        // Wake the accept thread out of its blocking accept so that it sees the flag.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_millis(200));
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn accept_loop(
    listener: TcpListener,
    config: ServerConfig,
    tx: Sender<Incoming>,
    stopping: Arc<AtomicBool>,
    waker: Waker,
) {
    for stream in listener.incoming() {
        if stopping.load(Ordering::SeqCst) {
            return;
        }
        match stream {
            Ok(stream) => {
                let (worker, tx, waker) = (config.clone(), tx.clone(), Arc::clone(&waker));
                let spawned = std::thread::Builder::new()
                    .name("sinar-gui handshake".into())
                    .spawn(move || {
                        // A bad hello is answered, logged and closed by `Handshake::read`.
                        if let Ok(handshake) = Handshake::read(stream, &worker) {
                            let _ = tx.send(Incoming::Hello(Box::new(handshake)));
                            wake(&waker);
                        }
                    });
                if let Err(e) = spawned {
                    (config.log)(&format!("cannot start a handshake thread: {e}"));
                }
            }
            Err(e) => {
                (config.log)(&format!("accept failed: {e}"));
                std::thread::sleep(Duration::from_millis(50));
            }
        }
    }
}

/// A robot's remote controller, as the live run drives it: a [`Controller`] whose `step` is a
/// lockstep exchange over TCP, with what the views show about it.
pub struct RemoteLink {
    controller: RemoteController,
    /// Rays per frame the welcome announced.
    pub sensors: usize,
    /// Frames answered.
    pub frames: u64,
    fault_reported: bool,
    /// The last answer to *Ask for counters*.
    pub counters: Option<Result<Counters, String>>,
}

impl RemoteLink {
    pub fn new(controller: RemoteController, sensors: usize) -> Self {
        Self {
            controller,
            sensors,
            frames: 0,
            fault_reported: false,
            counters: None,
        }
    }

    /// The name the client gave in its hello.
    pub fn client(&self) -> &str {
        self.controller.client()
    }

    pub fn peer(&self) -> SocketAddr {
        self.controller.peer()
    }

    pub fn encoding(&self) -> Encoding {
        self.controller.encoding()
    }

    /// Why the controller is gone (disconnected, timed out), if it is.
    pub fn fault(&self) -> Option<&Fault> {
        self.controller.fault()
    }

    pub fn is_connected(&self) -> bool {
        self.fault().is_none()
    }

    /// The fault, the first time it is asked for after it happened (to report it once).
    pub fn take_new_fault(&mut self) -> Option<Fault> {
        if self.fault_reported {
            return None;
        }
        let fault = self.fault().cloned()?;
        self.fault_reported = true;
        Some(fault)
    }

    /// One line about the connection.
    pub fn status(&self) -> String {
        match self.fault() {
            None => format!("connected, {} frames answered", self.frames),
            Some(f) => format!(
                "{} at iteration {} after {} frames ({}); the robot stands still",
                f.kind, f.iteration, self.frames, f.message
            ),
        }
    }

    /// Asks the controller for its counters (answered between two frames, within 5 s).
    pub fn ask_counters(&mut self) {
        self.counters = Some(self.controller.report().map_err(|e| e.to_string()));
    }
}

impl Controller for RemoteLink {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        let command = self.controller.step(frame);
        if self.controller.fault().is_none() {
            self.frames += 1;
        }
        command
    }
}

impl Drop for RemoteLink {
    fn drop(&mut self) {
        // A clean end for a controller still connected: `Client::run` returns with the reason.
        self.controller
            .shutdown("the desktop app released this robot");
    }
}
