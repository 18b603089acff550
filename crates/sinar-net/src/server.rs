//! The simulator's side: accept controllers, then drive each robot's one through a
//! [`RemoteController`], which implements [`sensorimotor::Controller`], or all of them at once
//! through a [`RemoteGroup`].
//!
//! Connections are accepted on a background thread for the server's whole life: until the run
//! has all its controllers they are handshaken (each on its own thread, so a silent peer cannot
//! hold up the others) and queued; afterwards they get a clear refusal (`full`, later
//! `finished`). Waiting for controllers is bounded by [`ServerConfig::accept_timeout`], every
//! read from a controller by a deadline and every write by [`ServerConfig::write_timeout`], so
//! the server never hangs; connections and handshakes in progress are capped
//! ([`ServerConfig::max_connections`], [`ServerConfig::max_pending`]), so a flood of idle
//! connections costs neither threads nor descriptors beyond the caps. Nor can idle connections
//! lock real controllers out: when the handshakes in progress are all taken, a newcomer drops
//! the oldest one that has sent no hello for [`ServerConfig::hello_grace`].

use crate::NetError;
use crate::codec::{CodecError, Encoding};
use crate::conn::{Connection, Slot};
use crate::log_limit::shared_limited;
use crate::messages::{
    ClientMessage, Hello, PROTOCOL_VERSION, ServerMessage, Welcome, decode_client, encode_server,
    excerpt,
};
use std::io::Write;
use std::net::{SocketAddr, TcpListener, TcpStream, ToSocketAddrs};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

pub use crate::config::{DisconnectPolicy, RunInfo, STOP_COMMAND, ServerConfig};
pub use crate::group::RemoteGroup;
pub use crate::remote::{Fault, FaultKind, RemoteController};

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

/// A connection whose hello is awaited, as the accept thread sees it (to drop it for a
/// newcomer).
struct Waiter {
    id: u64,
    since: Instant,
    /// A handle on the connection's socket, to shut it down.
    stream: TcpStream,
    /// Set when it was dropped for a newcomer (its thread then logs nothing more).
    dropped: Arc<AtomicBool>,
}

/// The connections whose hello is awaited, oldest first.
#[derive(Default)]
struct Waiting {
    next_id: u64,
    hellos: Vec<Waiter>,
}

struct Shared {
    config: ServerConfig,
    /// The same, logging through one rate limit: for the handshakes and refusals, which come
    /// from any number of peers.
    lobby_config: ServerConfig,
    info: RunInfo,
    /// Connections held: controllers, and handshakes in progress.
    open: Arc<AtomicUsize>,
    /// Handshake threads (handshakes in progress, and dropped ones whose thread is ending).
    pending: Arc<AtomicUsize>,
    /// Handshakes in progress, for [`Shared::admit`].
    waiting: Mutex<Waiting>,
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

    /// Takes a new connection's handshake in, if there is room: when [`ServerConfig::max_pending`]
    /// handshakes are in progress, the oldest one that has sent no hello for
    /// [`ServerConfig::hello_grace`] is dropped for it. Otherwise says why the connection cannot
    /// be taken now. Never blocks.
    fn admit(&self, stream: &TcpStream) -> Result<(u64, Arc<AtomicBool>), String> {
        let config = &self.config;
        if self.open.load(Ordering::SeqCst) >= config.max_connections {
            return Err(format!(
                "busy: {} connections are already open (the limit)",
                config.max_connections
            ));
        }
        let busy = || {
            format!(
                "busy: {} handshakes are already in progress (the limit)",
                config.max_pending
            )
        };
        // Dropped handshakes' threads end at once, but not synchronously: they count too, up to
        // as many again.
        if self.pending.load(Ordering::SeqCst) >= 2 * config.max_pending {
            return Err(busy());
        }
        let mut waiting = self.waiting.lock().unwrap_or_else(|e| e.into_inner());
        if waiting.hellos.len() >= config.max_pending {
            let oldest = waiting.hellos.first().expect("max_pending is at least 1");
            if oldest.since.elapsed() < config.hello_grace {
                return Err(busy());
            }
            let idle = waiting.hellos.remove(0);
            self.drop_idle(idle);
        }
        let handle = stream
            .try_clone()
            .map_err(|e| format!("busy: cannot take the connection ({e})"))?;
        let id = waiting.next_id;
        waiting.next_id += 1;
        let dropped = Arc::new(AtomicBool::new(false));
        waiting.hellos.push(Waiter {
            id,
            since: Instant::now(),
            stream: handle,
            dropped: Arc::clone(&dropped),
        });
        Ok((id, dropped))
    }

    /// Its hello is no longer awaited (it came, or the handshake ended).
    fn hello_done(&self, id: u64) {
        let mut waiting = self.waiting.lock().unwrap_or_else(|e| e.into_inner());
        waiting.hellos.retain(|w| w.id != id);
    }

    /// Drops a handshake that has sent no hello for a newcomer: a refusal (one write that does
    /// not wait), then the socket is shut down, which ends its thread's wait.
    fn drop_idle(&self, idle: Waiter) {
        idle.dropped.store(true, Ordering::SeqCst);
        let grace = self.config.hello_grace.as_millis();
        let reason = format!(
            "busy: no hello within {grace} ms while {} handshakes were in progress (the limit); \
             the place went to a newer connection",
            self.config.max_pending
        );
        refuse_at_once(idle.stream, &self.lobby_config, reason);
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
        if config.max_connections <= config.robots || config.max_pending == 0 {
            return Err(NetError::Protocol(format!(
                "a server for {} robots needs room for more than {} connections and at least \
                 one handshake in progress (max_connections {}, max_pending {})",
                config.robots, config.robots, config.max_connections, config.max_pending
            )));
        }
        let listener = TcpListener::bind(addr).map_err(NetError::io("cannot listen"))?;
        let addr = listener
            .local_addr()
            .map_err(NetError::io("cannot listen"))?;
        let lobby_config = ServerConfig {
            log: shared_limited(Arc::clone(&config.log)),
            ..config.clone()
        };
        let shared = Arc::new(Shared {
            config,
            lobby_config,
            info,
            open: Arc::new(AtomicUsize::new(0)),
            pending: Arc::new(AtomicUsize::new(0)),
            waiting: Mutex::new(Waiting::default()),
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

    /// Set when the run must end: a controller failed under [`DisconnectPolicy::EndRun`], or
    /// none is left. For controllers stepped one by one; a [`RemoteGroup`] tells its session
    /// the same from its controllers' faults.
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
                        controller.robot(),
                        controller.client(),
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
        controllers.sort_by_key(RemoteController::robot);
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
                let (id, dropped) = match shared.admit(&stream) {
                    Ok(admitted) => admitted,
                    Err(reason) => {
                        refuse_at_once(stream, &shared.lobby_config, reason);
                        continue;
                    }
                };
                let slots = (Slot::take(&shared.open), Slot::take(&shared.pending));
                let worker = Arc::clone(&shared);
                let joined = joined.clone();
                let spawned = std::thread::Builder::new()
                    .name("sinar-net handshake".into())
                    .spawn(move || handshake(stream, slots, (id, dropped), &worker, &joined));
                if let Err(e) = spawned {
                    shared.hello_done(id);
                    (shared.lobby_config.log)(&format!("cannot start a handshake thread: {e}"));
                }
            }
            Err(e) => {
                (shared.lobby_config.log)(&format!("accept failed: {e}"));
                // Out of file descriptors and the like: don't spin.
                std::thread::sleep(Duration::from_millis(50));
            }
        }
    }
}

/// Refuses a connection from the accept thread, which must not block: one write that does not
/// wait, then the socket is shut down. Unlike other refusals the hello is not read first, so if the peer already
/// sent it the refusal may be lost to a TCP reset; the peer sees the connection close either
/// way.
fn refuse_at_once(stream: TcpStream, config: &ServerConfig, reason: String) {
    let peer = stream
        .peer_addr()
        .map_or_else(|_| "a peer".to_string(), |a| a.to_string());
    (config.log)(&format!("refused {peer}: {reason}"));
    let mut line = Vec::new();
    encode_server(
        &ServerMessage::Refused { reason },
        Encoding::Json,
        &mut line,
    );
    if stream.set_nonblocking(true).is_ok() {
        let _ = (&stream).write(&line);
    }
    let _ = stream.shutdown(std::net::Shutdown::Both);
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

/// One connection's handshake, on a thread of its own; `slots` count it as open and as
/// pending, the first for as long as the connection lives, the second until this returns.
/// `id` is its place among the hellos awaited, `dropped` set if a newcomer took it.
fn handshake(
    stream: TcpStream,
    (open, _pending): (Slot, Slot),
    (id, dropped): (u64, Arc<AtomicBool>),
    shared: &Shared,
    joined: &Sender<RemoteController>,
) {
    let lobby_log = Arc::clone(&shared.lobby_config.log);
    let config = &ServerConfig {
        // A dropped handshake was logged by the accept thread; its end says nothing more.
        log: Arc::new(move |line: &str| {
            if !dropped.load(Ordering::SeqCst) {
                lobby_log(line)
            }
        }),
        ..shared.lobby_config.clone()
    };
    // Errors are answered and logged by `Handshake::read`.
    let read = Handshake::read(stream, config);
    shared.hello_done(id);
    let Ok(mut pending) = read else {
        return;
    };
    pending.conn.hold(open);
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
        &shared.config,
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
        let write_timeout = Some(config.write_timeout);
        let mut conn = match Connection::new(stream, config.max_message, write_timeout) {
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
                    let message = format!("expected a hello, got a {} message", other.kind());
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

    /// The client's network address.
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
        let client = hello_name(&self.hello);
        Ok(RemoteController::new(
            robot, client, self.conn, config, abort, live,
        ))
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
