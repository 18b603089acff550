//! Remote robots: controllers in other processes (`sinar connect`, `examples/python_controller.py`,
//! any client of `docs/protocol.md`) drive robots of the live run over TCP.
//!
//! [`Listener`] accepts connections on a background thread and reads each one's hello on a
//! thread of its own with `sinar_net`'s [`Handshake`] (the same code as `sinar serve`), so a
//! silent peer holds nothing up. The UI thread polls it once per frame: it picks the robot, sends
//! the welcome (one small write) and installs the resulting [`RemoteLink`] as that robot's
//! [`crate::sim::Brain::Remote`].
//!
//! The lockstep exchange itself never runs on the UI thread: each link hands its connection to
//! an exchange thread of its own, which sends the robot's frame and waits for the command
//! (within [`STEP_TIMEOUT`]). The live run asks every remote robot for its command, goes on
//! drawing frames while they think, and makes the iteration once all have answered (see
//! [`crate::sim::Sim::advance`]); a stalled controller stalls the world, never the view. A
//! controller that disconnects or times out leaves its robot stopped; the app goes on and says
//! so.

use sensorimotor::{Command, Controller, SensorFrame};
use sinar_net::server::{
    DisconnectPolicy, Fault, FaultKind, Handshake, RemoteController, STOP_COMMAND, ServerConfig,
};
use sinar_net::{Counters, Encoding, Logger};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;
use web_time::Instant;

/// How long a remote controller may take to answer a frame before its robot is stopped; the
/// world waits that long for it (the view does not).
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

    /// The link of a welcomed controller: it wakes the UI whenever the controller answers.
    pub fn link(&self, controller: RemoteController, sensors: usize) -> RemoteLink {
        let waker = Arc::clone(&self.waker);
        RemoteLink::with_waker(controller, sensors, Box::new(move || wake(&waker)))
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

/// What the live run asks of a remote controller's exchange thread.
enum Request {
    /// Answer this frame.
    Step(SensorFrame),
    /// Send your counters.
    Report,
}

/// What the exchange thread brings back, in the order asked.
enum Reply {
    /// The command for the frame sent, and the fault it ended on, if it failed.
    Command {
        command: Command,
        fault: Option<Fault>,
    },
    Counters(Result<Counters, String>),
}

/// A robot's remote controller, as the live run drives it: the connection lives on an exchange
/// thread, and the link sends it frames and collects its commands without waiting on the
/// network ([`RemoteLink::ask`], [`RemoteLink::wait_answer`]). As a [`Controller`] it answers a
/// frame the way the lockstep needs, waiting for the command if it is not back yet.
pub struct RemoteLink {
    robot: usize,
    client: String,
    peer: SocketAddr,
    encoding: Encoding,
    /// Rays per frame the welcome announced.
    pub sensors: usize,
    /// Frames answered.
    pub frames: u64,
    fault: Option<Fault>,
    fault_reported: bool,
    /// The last answer to *Ask for counters*.
    pub counters: Option<Result<Counters, String>>,
    requests: Sender<Request>,
    replies: Receiver<Reply>,
    /// The iteration of the frame sent whose command is not back yet.
    asked: Option<u64>,
    /// The command for the frame sent, back and not yet used.
    answer: Option<Command>,
    /// Requests sent and not answered yet (frames and counters).
    outstanding: usize,
    /// Commands still to come for frames of a world the link has left, to be dropped.
    stale: usize,
    thread: Option<JoinHandle<()>>,
}

impl RemoteLink {
    /// The link to a welcomed remote controller whose robots have `sensors` rays.
    pub fn new(controller: RemoteController, sensors: usize) -> Self {
        Self::with_waker(controller, sensors, Box::new(|| {}))
    }

    /// `wake` runs on the exchange thread after every answer (to repaint an idle UI).
    fn with_waker(
        controller: RemoteController,
        sensors: usize,
        wake: Box<dyn Fn() + Send>,
    ) -> Self {
        let (requests, inbox) = mpsc::channel();
        let (outbox, replies) = mpsc::channel();
        let mut link = Self {
            robot: controller.robot(),
            client: controller.client().to_string(),
            peer: controller.peer(),
            encoding: controller.encoding(),
            sensors,
            frames: 0,
            fault: controller.fault().cloned(),
            fault_reported: false,
            counters: None,
            requests,
            replies,
            asked: None,
            answer: None,
            outstanding: 0,
            stale: 0,
            thread: None,
        };
        // Without its thread the link has nobody to talk to: the first wait reports it.
        link.thread = std::thread::Builder::new()
            .name(format!("sinar-gui robot {}", link.robot))
            .spawn(move || exchange(controller, inbox, outbox, wake))
            .ok();
        link
    }

    /// The name the client gave in its hello.
    pub fn client(&self) -> &str {
        &self.client
    }

    /// The controller's network address.
    pub fn peer(&self) -> SocketAddr {
        self.peer
    }

    /// The frames' encoding the client asked for.
    pub fn encoding(&self) -> Encoding {
        self.encoding
    }

    /// Why the controller is gone (disconnected, timed out), if it is.
    pub fn fault(&self) -> Option<&Fault> {
        self.fault.as_ref()
    }

    /// Whether the controller is still there (no fault yet).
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
        let frames = |n: u64| crate::naming::count(n, "frame", "frames");
        match self.fault() {
            None => format!("connected, {} answered", frames(self.frames)),
            Some(f) => format!(
                "{} at iteration {} after {} ({}); the robot stands still",
                f.kind,
                f.iteration,
                frames(self.frames),
                f.message
            ),
        }
    }

    /// Asks the controller for its counters; they arrive between two frames (within 5 s) in
    /// [`RemoteLink::counters`].
    pub fn ask_counters(&mut self) {
        match self.requests.send(Request::Report) {
            Ok(()) => self.outstanding += 1,
            Err(_) => self.counters = Some(Err("the connection is closed".into())),
        }
    }

    /// Sends `frame` to the controller unless a frame is already out or answered (or the
    /// controller is gone): once per iteration, whoever asks first.
    pub fn ask(&mut self, frame: &SensorFrame) {
        if self.asked.is_some() || self.answer.is_some() || self.fault.is_some() {
            return;
        }
        self.asked = Some(frame.iteration);
        match self.requests.send(Request::Step(frame.clone())) {
            Ok(()) => self.outstanding += 1,
            Err(_) => self.lose_thread(),
        }
    }

    /// Whether the command for the frame sent is back (or the controller is gone), waiting for
    /// it until `deadline` at most.
    pub fn wait_answer(&mut self, deadline: Instant) -> bool {
        while self.asked.is_some() {
            let wait = deadline.saturating_duration_since(Instant::now());
            match self.replies.recv_timeout(wait) {
                Ok(reply) => self.take(reply),
                Err(RecvTimeoutError::Timeout) => return false,
                Err(RecvTimeoutError::Disconnected) => self.lose_thread(),
            }
        }
        true
    }

    /// Takes what arrived without waiting (counters, a command).
    pub fn poll(&mut self) {
        loop {
            match self.replies.try_recv() {
                Ok(reply) => self.take(reply),
                Err(TryRecvError::Empty) => return,
                Err(TryRecvError::Disconnected) => {
                    if self.asked.is_some() {
                        self.lose_thread();
                    }
                    return;
                }
            }
        }
    }

    /// The link leaves its world (the run was reset): the command for a frame still out is
    /// dropped when it comes, and the next world asks afresh.
    pub fn detach(&mut self) {
        if self.asked.take().is_some() {
            self.stale += 1;
        }
        self.answer = None;
    }

    fn take(&mut self, reply: Reply) {
        self.outstanding = self.outstanding.saturating_sub(1);
        match reply {
            Reply::Command { command, fault } => {
                if fault.is_some() {
                    self.fault = fault;
                }
                if self.stale > 0 {
                    self.stale -= 1;
                    return;
                }
                self.asked = None;
                if self.fault.is_none() {
                    self.frames += 1;
                    self.answer = Some(command);
                }
            }
            Reply::Counters(counters) => self.counters = Some(counters),
        }
    }

    /// The exchange thread is gone (it could not start, or it panicked) with a frame out.
    fn lose_thread(&mut self) {
        let frame_iteration = self.asked.take().unwrap_or_default();
        if self.fault.is_none() {
            self.fault = Some(Fault {
                robot: self.robot,
                iteration: frame_iteration + 1,
                kind: FaultKind::Disconnected,
                message: "the connection's thread ended".into(),
            });
        }
    }
}

impl Controller for RemoteLink {
    /// The command for `frame`: the one [`RemoteLink::ask`] fetched, or, when nobody asked
    /// ahead, a lockstep exchange on the spot (bounded by the step timeout). A robot whose
    /// controller is gone stands still.
    fn step(&mut self, frame: &SensorFrame) -> Command {
        self.ask(frame);
        while self.asked.is_some() {
            match self.replies.recv() {
                Ok(reply) => self.take(reply),
                Err(_) => self.lose_thread(),
            }
        }
        self.answer.take().unwrap_or(STOP_COMMAND)
    }
}

impl Drop for RemoteLink {
    /// Lets the controller go: its exchange thread ends the session with a shutdown. The link
    /// waits for that (a moment), so that a closing app still says goodbye; a thread still
    /// waiting for a stalled controller after a tenth of a second finishes on its own.
    fn drop(&mut self) {
        let deadline = Instant::now() + Duration::from_millis(100);
        while self.outstanding > 0 {
            let wait = deadline.saturating_duration_since(Instant::now());
            if self.replies.recv_timeout(wait).is_err() {
                break;
            }
            self.outstanding -= 1;
        }
        let (closed, _) = mpsc::channel();
        drop(std::mem::replace(&mut self.requests, closed));
        if let Some(thread) = self.thread.take()
            && self.outstanding == 0
        {
            let _ = thread.join();
        }
    }
}

/// The exchange thread of one remote controller: answers the live run's requests in order
/// until the link is dropped, then ends the session with a shutdown (a clean end for a
/// controller still connected: `Client::run` returns with the reason).
fn exchange(
    mut controller: RemoteController,
    requests: Receiver<Request>,
    replies: Sender<Reply>,
    wake: Box<dyn Fn() + Send>,
) {
    for request in requests.iter() {
        let reply = match request {
            Request::Step(frame) => Reply::Command {
                command: controller.step(&frame),
                fault: controller.fault().cloned(),
            },
            Request::Report => Reply::Counters(controller.report().map_err(|e| e.to_string())),
        };
        if replies.send(reply).is_err() {
            break;
        }
        wake();
    }
    controller.shutdown("the desktop app released this robot");
}
