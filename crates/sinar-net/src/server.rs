//! The simulator's side: accept controllers, then drive each robot's one through a
//! [`RemoteController`], which implements [`Controller`].
//!
//! Connections are accepted on a background thread for the server's whole life: until the run
//! has all its controllers they are handshaken (each on its own thread, so a silent peer cannot
//! hold up the others) and queued; afterwards they get a clear refusal (`full`, later
//! `finished`). Waiting for controllers is bounded by [`ServerConfig::accept_timeout`], and
//! every read from a controller by a deadline, so the server never hangs.

use crate::codec::{CodecError, DEFAULT_MAX_FRAME, Encoding};
use crate::conn::Connection;
use crate::messages::{
    ClientMessage, Counters, Hello, PROTOCOL_VERSION, PhaseEvent, ServerMessage, Welcome,
    decode_client, encode_frame, encode_server, excerpt,
};
use crate::{Logger, NetError, stderr_logger};
use sinar_proto::{Command, Controller, SensorFrame};
use std::net::{SocketAddr, TcpListener, TcpStream, ToSocketAddrs};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// What happens when a controller disconnects or stops answering.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DisconnectPolicy {
    /// Its robot stops (speed 0, no turns) and stays in the world as an obstacle; the run goes
    /// on with the others (and ends when no controller is left).
    #[default]
    StopRobot,
    /// The run ends before the iteration that could not be completed.
    EndRun,
}

/// The command a robot whose controller is gone receives for the rest of the run: no turn, and
/// a velocity adjustment the world clamps to speed 0.
pub const STOP_COMMAND: Command = Command {
    direction_deg: 0.0,
    velocity_delta: f64::MIN,
    monotony: false,
};

/// How the server behaves.
#[derive(Clone)]
pub struct ServerConfig {
    /// Controllers (= robots) the run needs.
    pub robots: usize,
    /// How long to wait for all of them.
    pub accept_timeout: Duration,
    /// How long a new connection may take to send its hello.
    pub handshake_timeout: Duration,
    /// How long a controller may take to answer a frame.
    pub step_timeout: Duration,
    /// How long a controller may take to answer a control message (saving may be slow).
    pub control_timeout: Duration,
    /// Bound on one received message, bytes.
    pub max_message: usize,
    pub on_disconnect: DisconnectPolicy,
    /// Grant `"encoding":"binary"` when asked (otherwise JSON is used).
    pub allow_binary: bool,
    pub log: Logger,
}

impl Default for ServerConfig {
    fn default() -> Self {
        Self {
            robots: 1,
            accept_timeout: Duration::from_secs(120),
            handshake_timeout: Duration::from_secs(5),
            step_timeout: Duration::from_secs(5),
            control_timeout: Duration::from_secs(30),
            max_message: DEFAULT_MAX_FRAME,
            on_disconnect: DisconnectPolicy::StopRobot,
            allow_binary: true,
            log: stderr_logger(""),
        }
    }
}

/// What every welcome says about the run (the robot number and seed differ per robot).
#[derive(Clone, Debug, PartialEq)]
pub struct RunInfo {
    /// The rays' angles from the heading, ray 0 first; their count is the number of sensors.
    pub angles_deg: Vec<f64>,
    pub range: f64,
    pub radius: f64,
    /// The suggested controller seed of each robot; its length is the number of robots.
    pub seeds: Vec<u64>,
    pub iterations: u64,
}

impl RunInfo {
    /// Number of sensors of every robot.
    pub fn sensors(&self) -> usize {
        self.angles_deg.len()
    }
}

/// Why a connection is no longer taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Closed {
    Full,
    Finished,
}

struct Lobby {
    next_robot: usize,
    closed: Option<Closed>,
}

struct Shared {
    config: ServerConfig,
    info: RunInfo,
    lobby: Mutex<Lobby>,
    stopping: AtomicBool,
    /// Set when the run must end (a controller failed under [`DisconnectPolicy::EndRun`], or
    /// none is left).
    abort: Arc<AtomicBool>,
    /// Controllers still connected during the run.
    live: Arc<AtomicUsize>,
}

impl Shared {
    fn log(&self, line: &str) {
        (self.config.log)(line)
    }
}

/// A listening simulator.
pub struct Server {
    shared: Arc<Shared>,
    addr: SocketAddr,
    joined: Receiver<RemoteController>,
    accept_thread: Option<JoinHandle<()>>,
}

impl Server {
    /// Listens on `addr` (use port 0 for any free port, then [`Server::local_addr`]).
    pub fn bind(
        addr: impl ToSocketAddrs,
        config: ServerConfig,
        info: RunInfo,
    ) -> Result<Server, NetError> {
        assert_eq!(
            config.robots,
            info.seeds.len(),
            "one suggested seed per robot"
        );
        let listener = TcpListener::bind(addr).map_err(NetError::io("cannot listen"))?;
        let addr = listener
            .local_addr()
            .map_err(NetError::io("cannot listen"))?;
        let shared = Arc::new(Shared {
            config,
            info,
            lobby: Mutex::new(Lobby {
                next_robot: 0,
                closed: None,
            }),
            stopping: AtomicBool::new(false),
            abort: Arc::new(AtomicBool::new(false)),
            live: Arc::new(AtomicUsize::new(0)),
        });
        let (tx, joined) = mpsc::channel();
        let accept_shared = Arc::clone(&shared);
        let accept_thread = std::thread::Builder::new()
            .name("sinar-net accept".into())
            .spawn(move || accept_loop(listener, accept_shared, tx))
            .map_err(NetError::io("cannot start the accept thread"))?;
        Ok(Server {
            shared,
            addr,
            joined,
            accept_thread: Some(accept_thread),
        })
    }

    /// The address actually bound.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The flag the lockstep loop asks after each round of commands: set when the run must end.
    pub fn abort_flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.shared.abort)
    }

    /// Waits (at most [`ServerConfig::accept_timeout`]) for every robot's controller and
    /// returns them in robot order. From then on new connections are refused as `full`. On a
    /// timeout the controllers that did connect are sent a shutdown.
    pub fn wait_for_controllers(&self) -> Result<Vec<RemoteController>, NetError> {
        let wanted = self.shared.config.robots;
        let started = Instant::now();
        let deadline = started + self.shared.config.accept_timeout;
        let mut controllers: Vec<RemoteController> = Vec::with_capacity(wanted);
        while controllers.len() < wanted {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.joined.recv_timeout(left) {
                Ok(controller) => {
                    self.shared.log(&format!(
                        "robot {}: controller `{}` connected from {} ({} of {wanted})",
                        controller.robot,
                        controller.client,
                        controller.peer(),
                        controllers.len() + 1
                    ));
                    controllers.push(controller);
                }
                Err(RecvTimeoutError::Timeout | RecvTimeoutError::Disconnected) => break,
            }
        }
        let mut lobby = self.shared.lobby.lock().unwrap_or_else(|e| e.into_inner());
        if controllers.len() < wanted {
            lobby.closed = Some(Closed::Finished);
            drop(lobby);
            let error = NetError::NotEnoughControllers {
                connected: controllers.len(),
                wanted,
                waited_ms: started.elapsed().as_millis(),
            };
            for controller in &mut controllers {
                controller.shutdown(&error.to_string());
            }
            return Err(error);
        }
        lobby.closed = Some(Closed::Full);
        drop(lobby);
        controllers.sort_by_key(|c| c.robot);
        self.shared.live.store(controllers.len(), Ordering::SeqCst);
        Ok(controllers)
    }

    /// The run is over: connections from now on are refused as `finished`.
    pub fn finish(&self) {
        self.shared
            .lobby
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .closed = Some(Closed::Finished);
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.shared.stopping.store(true, Ordering::SeqCst);
        // Wake the accept thread out of its blocking accept so that it can see the flag.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_millis(200));
        if let Some(thread) = self.accept_thread.take() {
            let _ = thread.join();
        }
    }
}

fn accept_loop(listener: TcpListener, shared: Arc<Shared>, joined: Sender<RemoteController>) {
    for stream in listener.incoming() {
        if shared.stopping.load(Ordering::SeqCst) {
            return;
        }
        match stream {
            Ok(stream) => {
                let worker = Arc::clone(&shared);
                let joined = joined.clone();
                let spawned = std::thread::Builder::new()
                    .name("sinar-net handshake".into())
                    .spawn(move || handshake(stream, &worker, &joined));
                if let Err(e) = spawned {
                    shared.log(&format!("cannot start a handshake thread: {e}"));
                }
            }
            Err(e) => {
                shared.log(&format!("accept failed: {e}"));
                // Out of file descriptors and the like: don't spin.
                std::thread::sleep(Duration::from_millis(50));
            }
        }
    }
}

/// Sends one message on a connection that is about to be closed; errors are irrelevant then.
fn send_and_close(conn: &mut Connection, messages: &[ServerMessage]) {
    for message in messages {
        encode_server(message, conn.encoding, &mut conn.out);
    }
    let _ = conn.flush();
    conn.linger_close();
}

fn refuse(conn: &mut Connection, config: &ServerConfig, reason: String) {
    (config.log)(&format!("refused {}: {reason}", conn.peer));
    send_and_close(conn, &[ServerMessage::Refused { reason }]);
}

fn handshake(stream: TcpStream, shared: &Shared, joined: &Sender<RemoteController>) {
    let config = &shared.config;
    // Errors are answered and logged by `Handshake::read`.
    let Ok(pending) = Handshake::read(stream, config) else {
        return;
    };
    // The robot number is taken and the welcome sent under the lock, so that robots are
    // numbered in the order their welcomes went out and none is given twice.
    let mut lobby = shared.lobby.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(closed) = lobby.closed {
        drop(lobby);
        pending.refuse(config, closed_reason(closed, config.robots));
        return;
    }
    if lobby.next_robot >= config.robots {
        drop(lobby);
        pending.refuse(config, closed_reason(Closed::Full, config.robots));
        return;
    }
    let robot = lobby.next_robot;
    let welcomed = pending.welcome_with(
        robot,
        &shared.info,
        config,
        Arc::clone(&shared.abort),
        Arc::clone(&shared.live),
    );
    let Ok(controller) = welcomed else {
        return;
    };
    lobby.next_robot += 1;
    drop(lobby);
    // The receiver is gone only if the server stopped waiting; the controller is then dropped,
    // which closes its connection.
    let _ = joined.send(controller);
}

/// The simulator's side of one handshake, in two steps, for simulators that assign robots
/// themselves (the desktop app takes connections at any time and gives each a robot of its
/// own choosing): [`Handshake::read`] reads and checks the hello, then the caller answers it
/// with [`Handshake::welcome`] or [`Handshake::refuse`]. [`Server`] is built on the same steps.
pub struct Handshake {
    conn: Connection,
    hello: Hello,
    /// The encoding granted (binary only if asked for and allowed).
    encoding: Encoding,
}

impl Handshake {
    /// Reads a new connection's hello (within [`ServerConfig::handshake_timeout`]) and checks
    /// it. A bad hello (malformed, of another type, oversized, none in time, another protocol
    /// version) is answered as the protocol says, logged, and the connection closed; the error
    /// says why. This blocks (up to the timeout): call it on a thread of its own.
    pub fn read(stream: TcpStream, config: &ServerConfig) -> Result<Handshake, NetError> {
        let log = |line: &str| (config.log)(line);
        let mut conn = match Connection::new(stream, config.max_message) {
            Ok(conn) => conn,
            Err(e) => {
                log(&format!("dropped a connection: {e}"));
                return Err(NetError::Io {
                    context: "cannot set up the socket".into(),
                    source: e,
                });
            }
        };
        // Even a full or finished server reads the hello before refusing: closing a socket
        // with unread input makes TCP reset the connection, and the peer might lose the
        // refusal.
        conn.set_deadline(Some(config.handshake_timeout));
        let hello = match conn.read() {
            Ok(line) => match decode_client(line, Encoding::Json) {
                Ok(ClientMessage::Hello(hello)) => hello,
                Ok(other) => {
                    let message =
                        format!("expected a hello, got a {} message", client_type(&other));
                    return Err(reject_hello(&mut conn, config, message));
                }
                Err(e) => {
                    let message = format!("{e} in `{}`", excerpt(line));
                    return Err(reject_hello(&mut conn, config, message));
                }
            },
            Err(CodecError::Timeout) => {
                let reason = format!(
                    "no hello within {} ms",
                    config.handshake_timeout.as_millis()
                );
                refuse(&mut conn, config, reason.clone());
                return Err(NetError::Timeout(reason));
            }
            Err(e @ CodecError::TooLarge { .. }) => {
                return Err(reject_hello(&mut conn, config, e.to_string()));
            }
            Err(e) => {
                log(&format!("{} went away before its hello: {e}", conn.peer));
                return Err(NetError::Closed(format!("before its hello: {e}")));
            }
        };
        if hello.protocol != PROTOCOL_VERSION {
            let reason = format!(
                "protocol version {} is not supported; this server speaks version {PROTOCOL_VERSION}",
                hello.protocol
            );
            refuse(&mut conn, config, reason.clone());
            return Err(NetError::Protocol(reason));
        }
        let encoding = if hello.encoding == Encoding::Binary && config.allow_binary {
            Encoding::Binary
        } else {
            Encoding::Json
        };
        Ok(Handshake {
            conn,
            hello,
            encoding,
        })
    }

    /// The hello as received.
    pub fn hello(&self) -> &Hello {
        &self.hello
    }

    /// The client's name from its hello, made fit for logs (`unnamed` if it gave none).
    pub fn client(&self) -> String {
        hello_name(&self.hello)
    }

    pub fn peer(&self) -> SocketAddr {
        self.conn.peer
    }

    /// Refuses the connection with `reason` (a `refused` message), then closes it. This may
    /// block for up to 200 ms while the socket drains.
    pub fn refuse(mut self, config: &ServerConfig, reason: String) {
        refuse(&mut self.conn, config, reason);
    }

    /// Welcomes the client as the driver of `robot` (of `info.seeds.len()` robots, with
    /// `info.seeds[robot]` as its suggested seed) and returns its controller. The welcome is one
    /// small write, so this does not block. Timeouts and the disconnect policy come from
    /// `config`; under [`DisconnectPolicy::EndRun`] a failure raises a flag of this controller's
    /// own (there is no [`Server`] to end).
    pub fn welcome(
        self,
        robot: usize,
        info: &RunInfo,
        config: &ServerConfig,
    ) -> Result<RemoteController, NetError> {
        let abort = Arc::new(AtomicBool::new(false));
        let live = Arc::new(AtomicUsize::new(1));
        self.welcome_with(robot, info, config, abort, live)
    }

    fn welcome_with(
        mut self,
        robot: usize,
        info: &RunInfo,
        config: &ServerConfig,
        abort: Arc<AtomicBool>,
        live: Arc<AtomicUsize>,
    ) -> Result<RemoteController, NetError> {
        let robots = info.seeds.len();
        let Some(&seed) = info.seeds.get(robot) else {
            let message = format!("robot {robot} is not one of the {robots} robots of this run");
            return Err(NetError::Protocol(message));
        };
        let welcome = ServerMessage::Welcome(Welcome {
            protocol: PROTOCOL_VERSION,
            robot,
            robots,
            sensors: info.sensors(),
            angles_deg: info.angles_deg.clone(),
            range: info.range,
            radius: info.radius,
            encoding: self.encoding,
            seed,
            iterations: info.iterations,
        });
        encode_server(&welcome, Encoding::Json, &mut self.conn.out);
        if let Err(e) = self.conn.flush() {
            (config.log)(&format!(
                "{} went away during the handshake: {e}",
                self.conn.peer
            ));
            return Err(NetError::Closed(format!("during the handshake: {e}")));
        }
        self.conn.encoding = self.encoding;
        Ok(RemoteController {
            robot,
            client: hello_name(&self.hello),
            conn: self.conn,
            step_timeout: config.step_timeout,
            control_timeout: config.control_timeout,
            policy: config.on_disconnect,
            fault: None,
            abort,
            live,
            log: Arc::clone(&config.log),
        })
    }
}

fn hello_name(hello: &Hello) -> String {
    if hello.client.is_empty() {
        "unnamed".into()
    } else {
        hello
            .client
            .chars()
            .filter(|c| !c.is_control())
            .take(80)
            .collect()
    }
}

/// Answers a bad hello (an error saying what was wrong, then a refusal) and closes.
fn reject_hello(conn: &mut Connection, config: &ServerConfig, message: String) -> NetError {
    (config.log)(&format!("{}: bad hello: {message}", conn.peer));
    let error = NetError::Protocol(format!("bad hello: {message}"));
    send_and_close(
        conn,
        &[
            ServerMessage::Error { message },
            ServerMessage::Refused {
                reason: "no valid hello".into(),
            },
        ],
    );
    error
}

fn closed_reason(closed: Closed, robots: usize) -> String {
    match closed {
        Closed::Full => format!("full: all {robots} robots of this run already have controllers"),
        Closed::Finished => "finished: this server's run is over".into(),
    }
}

fn client_type(message: &ClientMessage) -> &'static str {
    match message {
        ClientMessage::Hello(_) => "hello",
        ClientMessage::Command { .. } => "command",
        ClientMessage::Saved { .. } => "saved",
        ClientMessage::Counters { .. } => "counters",
        ClientMessage::Error { .. } => "error",
    }
}

/// How a controller failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// The connection closed or broke.
    Disconnected,
    /// No command within the step timeout.
    Timeout,
}

impl std::fmt::Display for FaultKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FaultKind::Disconnected => "disconnected",
            FaultKind::Timeout => "timeout",
        })
    }
}

/// A controller's failure, reported by robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    pub robot: usize,
    /// The iteration that could not be computed with this controller's command.
    pub iteration: u64,
    pub kind: FaultKind,
    pub message: String,
}

/// A robot's controller in another process, seen from the simulator: a [`Controller`] whose
/// `step` sends the frame and waits for the command.
///
/// `Controller::step` cannot fail, so a failure (disconnection, timeout) is recorded as a
/// [`Fault`], logged, and answered with [`STOP_COMMAND`] from then on; under
/// [`DisconnectPolicy::EndRun`] it also raises the server's abort flag.
pub struct RemoteController {
    robot: usize,
    client: String,
    conn: Connection,
    step_timeout: Duration,
    control_timeout: Duration,
    policy: DisconnectPolicy,
    fault: Option<Fault>,
    abort: Arc<AtomicBool>,
    live: Arc<AtomicUsize>,
    log: Logger,
}

impl RemoteController {
    /// The robot it drives.
    pub fn robot(&self) -> usize {
        self.robot
    }

    /// The name the client gave in its hello.
    pub fn client(&self) -> &str {
        &self.client
    }

    pub fn peer(&self) -> SocketAddr {
        self.conn.peer
    }

    pub fn encoding(&self) -> Encoding {
        self.conn.encoding
    }

    /// The failure that stopped this robot, if any.
    pub fn fault(&self) -> Option<&Fault> {
        self.fault.as_ref()
    }

    fn log(&self, line: &str) {
        (self.log)(&format!(
            "robot {} (`{}` at {}): {line}",
            self.robot, self.client, self.conn.peer
        ))
    }

    fn send(&mut self, message: &ServerMessage) -> Result<(), NetError> {
        encode_server(message, self.conn.encoding, &mut self.conn.out);
        self.conn
            .flush()
            .map_err(|e| NetError::Closed(e.to_string()))
    }

    /// Tells the peer what was wrong with its message, and logs it.
    fn reject(&mut self, message: String) {
        self.log(&message);
        // If the peer is gone, the next read reports it.
        let _ = self.send(&ServerMessage::Error { message });
    }

    /// Waits for the first message `accept` takes, answering everything else with an error.
    fn await_reply<T>(
        &mut self,
        timeout: Duration,
        what: &str,
        mut accept: impl FnMut(ClientMessage) -> Result<T, ClientMessage>,
    ) -> Result<T, NetError> {
        self.conn.set_deadline(Some(timeout));
        loop {
            let encoding = self.conn.encoding;
            let decoded = match self.conn.read() {
                Ok(payload) => decode_client(payload, encoding)
                    .map_err(|e| format!("{e} in `{}`", excerpt(payload))),
                Err(e @ CodecError::TooLarge { .. }) => Err(e.to_string()),
                Err(CodecError::Timeout) => {
                    return Err(NetError::Timeout(format!(
                        "no {what} within {} ms",
                        timeout.as_millis()
                    )));
                }
                Err(e) => return Err(NetError::Closed(e.to_string())),
            };
            match decoded {
                Ok(message) => match accept(message) {
                    Ok(value) => return Ok(value),
                    Err(ClientMessage::Error { message }) => {
                        self.log(&format!("the controller reports: {message}"))
                    }
                    Err(other) => {
                        let message =
                            format!("expected a {what}, got a {} message", client_type(&other));
                        self.reject(message);
                    }
                },
                Err(message) => self.reject(message),
            }
        }
    }

    /// One lockstep exchange: the frame out, the command back.
    pub fn try_step(&mut self, frame: &SensorFrame) -> Result<Command, NetError> {
        if self.fault.is_some() {
            return Err(NetError::Stopped(self.robot));
        }
        encode_frame(frame, self.conn.encoding, &mut self.conn.out);
        self.conn
            .flush()
            .map_err(|e| NetError::Closed(e.to_string()))?;
        self.await_reply(self.step_timeout, "command", |m| match m {
            ClientMessage::Command { command } => Ok(command),
            other => Err(other),
        })
    }

    fn fail(&mut self, error: &NetError, iteration: u64) {
        let kind = match error {
            NetError::Timeout(_) => FaultKind::Timeout,
            _ => FaultKind::Disconnected,
        };
        let message = error.to_string();
        let consequence = match self.policy {
            DisconnectPolicy::StopRobot => "its robot stops",
            DisconnectPolicy::EndRun => "the run ends",
        };
        self.log(&format!(
            "{kind} at iteration {iteration}: {message}; {consequence}"
        ));
        // Tell a peer that is merely slow why it is being dropped (best effort).
        let _ = self.send(&ServerMessage::Shutdown {
            reason: format!("{message}; {consequence}"),
        });
        self.conn.close();
        self.fault = Some(Fault {
            robot: self.robot,
            iteration,
            kind,
            message,
        });
        let left = self.live.fetch_sub(1, Ordering::SeqCst).saturating_sub(1);
        if self.policy == DisconnectPolicy::EndRun || left == 0 {
            self.abort.store(true, Ordering::SeqCst);
        }
    }

    /// Asks the controller to save its state at `path` (on its machine); returns the path it
    /// reports.
    pub fn save(&mut self, path: &str) -> Result<String, NetError> {
        self.control(
            ServerMessage::Save { path: path.into() },
            "saved",
            |m| match m {
                ClientMessage::Saved { path } => Ok(Ok(path)),
                ClientMessage::Error { message } => Ok(Err(NetError::Remote(message))),
                other => Err(other),
            },
        )?
    }

    /// Asks the controller for its performance counters.
    pub fn report(&mut self) -> Result<Counters, NetError> {
        self.control(ServerMessage::Report, "counters", |m| match m {
            ClientMessage::Counters { counters } => Ok(counters),
            other => Err(other),
        })
    }

    fn control<T>(
        &mut self,
        request: ServerMessage,
        what: &str,
        accept: impl FnMut(ClientMessage) -> Result<T, ClientMessage>,
    ) -> Result<T, NetError> {
        if self.fault.is_some() {
            return Err(NetError::Stopped(self.robot));
        }
        self.send(&request)?;
        self.await_reply(self.control_timeout, what, accept)
    }

    /// Announces the start or end of a phase (no answer expected).
    pub fn phase(&mut self, name: &str, event: PhaseEvent) -> Result<(), NetError> {
        if self.fault.is_some() {
            return Err(NetError::Stopped(self.robot));
        }
        self.send(&ServerMessage::Phase {
            name: name.into(),
            event,
        })
    }

    /// Ends the session: a shutdown message, then the connection closes.
    pub fn shutdown(&mut self, reason: &str) {
        if self.fault.is_none() {
            let _ = self.send(&ServerMessage::Shutdown {
                reason: reason.into(),
            });
        }
        self.conn.close();
    }

    /// Bound on received messages (bytes).
    pub fn max_message(&self) -> usize {
        self.conn.limit()
    }
}

impl Controller for RemoteController {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        if self.fault.is_some() {
            return STOP_COMMAND;
        }
        match self.try_step(frame) {
            Ok(command) => command,
            Err(error) => {
                self.fail(&error, frame.iteration + 1);
                STOP_COMMAND
            }
        }
    }
}
