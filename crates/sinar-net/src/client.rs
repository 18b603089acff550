//! The controller's side: connect, handshake, then answer frames with a wrapped
//! [`Controller`] and control messages with its [`NetController`] hooks until the server
//! shuts the session down.
//!
//! The server is not trusted with the client's files: a `save` request names a path, but the
//! client writes only where its user said ([`SaveTarget`]).

use crate::codec::{CodecError, DEFAULT_MAX_FRAME, Encoding};
use crate::conn::Connection;
use crate::log_limit::LogLimiter;
use crate::messages::{
    ClientMessage, Counters, Hello, PROTOCOL_VERSION, PhaseEvent, ServerMessage, Welcome,
    decode_server, encode_client, encode_command, excerpt,
};
use crate::{Logger, NetError, stderr_logger};
use sensorimotor::{Command, ContactKind, Controller, SensorFrame};
use std::net::{TcpStream, ToSocketAddrs};
use std::path::{Component, Path, PathBuf};
use std::time::{Duration, Instant};

/// A [`Controller`] that can also answer the protocol's control messages. Every method has a
/// default, so a plain controller needs only an empty `impl` (or the [`Plain`] wrapper).
pub trait NetController: Controller {
    /// Saves the controller's state at `path`; the error text is sent to the server.
    fn save_state(&mut self, _path: &Path) -> Result<(), String> {
        Err("this controller cannot save its state".into())
    }

    /// Counters to report, merged over the session's own (frames, contacts, monotonies,
    /// step time).
    fn counters(&self) -> Counters {
        Counters::new()
    }

    /// An episode or phase starts or ends.
    fn on_phase(&mut self, _name: &str, _event: PhaseEvent) {}
}

/// Any [`Controller`], with the default answers to control messages.
#[derive(Clone, Debug, Default)]
pub struct Plain<C>(pub C);

impl<C: Controller> Controller for Plain<C> {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        self.0.step(frame)
    }
}

impl<C: Controller> NetController for Plain<C> {}

/// Where the server's `save` requests write. The path in a request is the server's wish, never
/// taken as it is: a server could otherwise overwrite any file the client's user can write.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum SaveTarget {
    /// Requests are answered with an error and nothing is written.
    #[default]
    Refuse,
    /// Every request writes this file.
    File(PathBuf),
    /// A request writes the file it names (its last component only) inside this directory.
    Directory(PathBuf),
}

impl SaveTarget {
    /// The local file a request for `requested` writes, or why none.
    pub fn resolve(&self, requested: &str) -> Result<PathBuf, String> {
        match self {
            SaveTarget::Refuse => Err(
                "this controller does not save on the server's request (its user names a file \
                 or a directory for that)"
                    .into(),
            ),
            SaveTarget::File(path) => Ok(path.clone()),
            SaveTarget::Directory(dir) => match Path::new(requested).components().next_back() {
                Some(Component::Normal(name)) => Ok(dir.join(name)),
                _ => Err(format!("`{requested}` does not end in a file name")),
            },
        }
    }
}

/// How the client behaves.
#[derive(Clone)]
pub struct ClientConfig {
    /// Sent in the hello, shown in the server's logs.
    pub name: String,
    /// Asked for in the hello; the server's welcome decides.
    pub encoding: Encoding,
    /// Bound on one received message, bytes.
    pub max_message: usize,
    /// How long to wait for the connection and the welcome.
    pub handshake_timeout: Duration,
    /// How long to wait for the server's next message (`None`: for ever). The server may wait
    /// for other controllers before the first frame, so this should exceed its accept timeout.
    pub idle_timeout: Option<Duration>,
    /// Where `save` requests write.
    pub saves: SaveTarget,
    /// How long to keep trying again while the server says it is `busy` (or closes the
    /// connection before any answer, which is how a busy server's refusal may arrive): after
    /// 50 ms, then twice as long each time, at most a second apart. Zero: no retry.
    pub busy_retry: Duration,
    /// Where the client's log lines go.
    pub log: Logger,
}

impl Default for ClientConfig {
    fn default() -> Self {
        Self {
            name: format!("sinar-net {}", env!("CARGO_PKG_VERSION")),
            encoding: Encoding::Json,
            max_message: DEFAULT_MAX_FRAME,
            handshake_timeout: Duration::from_secs(10),
            idle_timeout: Some(Duration::from_secs(600)),
            saves: SaveTarget::Refuse,
            busy_retry: Duration::from_secs(15),
            log: stderr_logger(""),
        }
    }
}

/// What a finished session did.
#[derive(Clone, Debug, PartialEq)]
pub struct Session {
    /// Frames answered.
    pub frames: u64,
    /// The server's reason for the shutdown.
    pub reason: String,
    /// The counters as last computed (what a report would have said at the end).
    pub counters: Counters,
}

/// The session's own counters, independent of the controller.
#[derive(Clone, Debug, Default)]
struct Tally {
    frames: u64,
    repulsive: u64,
    attractive: u64,
    rear: u64,
    monotonies: u64,
    step_time: Duration,
}

impl Tally {
    fn record(&mut self, frame: &SensorFrame, command: &Command, took: Duration) {
        self.frames += 1;
        self.step_time += took;
        match frame.contact {
            Some(c) if c.kind == ContactKind::Attractive => self.attractive += 1,
            Some(c) if c.sensor.is_none() => self.rear += 1,
            Some(_) => self.repulsive += 1,
            None => {}
        }
        self.monotonies += u64::from(command.monotony);
    }

    fn counters(&self, extra: Counters) -> Counters {
        let mut out = Counters::new();
        out.insert("frames".into(), self.frames.into());
        out.insert("repulsive_contacts".into(), self.repulsive.into());
        out.insert("attractive_contacts".into(), self.attractive.into());
        out.insert("rear_contacts".into(), self.rear.into());
        out.insert("monotonies".into(), self.monotonies.into());
        let mean_us = if self.frames == 0 {
            0.0
        } else {
            self.step_time.as_secs_f64() * 1e6 / self.frames as f64
        };
        out.insert("mean_step_us".into(), mean_us.into());
        out.extend(extra);
        out
    }
}

/// A connected, welcomed controller session.
pub struct Client {
    conn: Connection,
    welcome: Welcome,
    idle_timeout: Option<Duration>,
    saves: SaveTarget,
    /// The server's own messages are logged within a rate limit.
    log: LogLimiter,
}

/// Whether a failed handshake is worth another try: the server was busy (it said so, or closed
/// the connection before answering the hello, as a refusal at once may look).
fn is_busy(error: &NetError) -> bool {
    match error {
        NetError::Refused(reason) => reason.starts_with("busy"),
        NetError::Closed(_) => true,
        NetError::Io { context, .. } => context == "cannot send the hello",
        _ => false,
    }
}

impl Client {
    /// Connects and handshakes, trying again with a growing pause while the server is busy
    /// (for [`ClientConfig::busy_retry`] at most). A refusal is [`NetError::Refused`] with the
    /// server's reason.
    pub fn connect(addr: impl ToSocketAddrs, config: &ClientConfig) -> Result<Client, NetError> {
        let addrs: Vec<_> = addr
            .to_socket_addrs()
            .map_err(NetError::io("cannot resolve the address"))?
            .collect();
        let give_up = Instant::now() + config.busy_retry;
        let mut pause = Duration::from_millis(50);
        let mut log = LogLimiter::new(config.log.clone(), String::new());
        loop {
            match Self::connect_once(&addrs[..], config) {
                Err(error) if is_busy(&error) && Instant::now() + pause < give_up => {
                    log.line(&format!(
                        "{error}; trying again in {} ms",
                        pause.as_millis()
                    ));
                    std::thread::sleep(pause);
                    pause = (pause * 2).min(Duration::from_secs(1));
                }
                done => return done,
            }
        }
    }

    fn connect_once(
        addr: &[std::net::SocketAddr],
        config: &ClientConfig,
    ) -> Result<Client, NetError> {
        let addrs: Vec<_> = addr
            .to_socket_addrs()
            .map_err(NetError::io("cannot resolve the address"))?
            .collect();
        let mut last = None;
        let mut stream = None;
        for a in &addrs {
            match TcpStream::connect_timeout(a, config.handshake_timeout) {
                Ok(s) => {
                    stream = Some(s);
                    break;
                }
                Err(e) => last = Some(NetError::io(format!("cannot connect to {a}"))(e)),
            }
        }
        let stream = match stream {
            Some(s) => s,
            None => {
                return Err(last.unwrap_or_else(|| {
                    NetError::Protocol("the address resolved to nothing".into())
                }));
            }
        };
        // A server that stops reading must not hang the client for longer than it would wait
        // for the server's next message.
        let write_timeout = config.idle_timeout.max(Some(config.handshake_timeout));
        let mut conn = Connection::new(stream, config.max_message, write_timeout)
            .map_err(NetError::io("cannot set up the socket"))?;
        let hello = ClientMessage::Hello(Hello {
            protocol: PROTOCOL_VERSION,
            client: config.name.clone(),
            encoding: config.encoding,
        });
        encode_client(&hello, Encoding::Json, &mut conn.out);
        conn.flush()
            .map_err(NetError::io("cannot send the hello"))?;
        conn.set_deadline(Some(config.handshake_timeout));
        let mut log = LogLimiter::new(config.log.clone(), String::new());
        let welcome = loop {
            let message = match conn.read() {
                Ok(line) => decode_server(line, Encoding::Json).map_err(|e| {
                    NetError::Protocol(format!(
                        "bad answer to the hello: {e} in `{}`",
                        excerpt(line)
                    ))
                })?,
                Err(CodecError::Timeout) => {
                    return Err(NetError::Timeout(format!(
                        "no welcome within {} ms",
                        config.handshake_timeout.as_millis()
                    )));
                }
                Err(e) => return Err(NetError::Closed(format!("during the handshake: {e}"))),
            };
            match message {
                ServerMessage::Welcome(welcome) => break welcome,
                ServerMessage::Refused { reason } => return Err(NetError::Refused(reason)),
                // The server explains a rejection before refusing; keep reading for the reason.
                ServerMessage::Error { message } => log.line(&format!("server: {message}")),
                other => {
                    return Err(NetError::Protocol(format!(
                        "expected a welcome, got {other:?}"
                    )));
                }
            }
        };
        if welcome.protocol != PROTOCOL_VERSION {
            return Err(NetError::Protocol(format!(
                "the server speaks protocol version {}, this client {PROTOCOL_VERSION}",
                welcome.protocol
            )));
        }
        conn.encoding = welcome.encoding;
        Ok(Client {
            conn,
            welcome,
            idle_timeout: config.idle_timeout,
            saves: config.saves.clone(),
            log,
        })
    }

    /// What the server said about the run and this robot.
    pub fn welcome(&self) -> &Welcome {
        &self.welcome
    }

    fn send(&mut self, message: &ClientMessage) -> Result<(), NetError> {
        encode_client(message, self.conn.encoding, &mut self.conn.out);
        self.conn
            .flush()
            .map_err(|e| NetError::Closed(e.to_string()))
    }

    /// Answers a `save` request for `requested`: saves where [`SaveTarget`] says, and reports
    /// the path written (or why nothing was).
    fn save<C: NetController + ?Sized>(
        &mut self,
        controller: &mut C,
        requested: &str,
    ) -> ClientMessage {
        let path = match self.saves.resolve(requested) {
            Ok(path) => path,
            Err(message) => {
                self.log
                    .line(&format!("not saving to {requested}: {message}"));
                return ClientMessage::Error {
                    message: format!("not saved: {message}"),
                };
            }
        };
        match controller.save_state(&path) {
            Ok(()) => ClientMessage::Saved {
                path: path.display().to_string(),
            },
            Err(message) => ClientMessage::Error {
                message: format!("cannot save to {}: {message}", path.display()),
            },
        }
    }

    /// Drives `controller` until the server shuts the session down. A connection that closes
    /// without a shutdown is an error ([`NetError::Closed`]); the controller's state is intact
    /// either way, so the caller can still save it.
    pub fn run<C: NetController + ?Sized>(
        &mut self,
        controller: &mut C,
    ) -> Result<Session, NetError> {
        let mut tally = Tally::default();
        loop {
            let Some(message) = self.next_message(&tally)? else {
                continue;
            };
            match message {
                ServerMessage::Frame { frame } => {
                    self.answer_frame(controller, &frame, &mut tally)?
                }
                ServerMessage::Save { path } => {
                    let reply = self.save(controller, &path);
                    self.send(&reply)?;
                }
                ServerMessage::Report => {
                    let counters = tally.counters(controller.counters());
                    self.send(&ClientMessage::Counters { counters })?;
                }
                ServerMessage::Phase { name, event } => controller.on_phase(&name, event),
                ServerMessage::Shutdown { reason } => {
                    self.conn.close();
                    return Ok(Session {
                        frames: tally.frames,
                        reason,
                        counters: tally.counters(controller.counters()),
                    });
                }
                ServerMessage::Error { message } => self.log.line(&format!("server: {message}")),
                other @ (ServerMessage::Welcome(_) | ServerMessage::Refused { .. }) => {
                    let message = format!("unexpected message after the handshake: {other:?}");
                    self.log.line(&message);
                    self.send(&ClientMessage::Error { message })?;
                }
            }
        }
    }

    /// The server's next message within the idle timeout; `None` for one that could not be
    /// read (too large, undecodable), which is logged and answered with an error, the session
    /// going on. A timeout or a closed connection ends the session.
    fn next_message(&mut self, tally: &Tally) -> Result<Option<ServerMessage>, NetError> {
        self.conn.set_deadline(self.idle_timeout);
        let encoding = self.conn.encoding;
        let unreadable = match self.conn.read() {
            Ok(payload) => match decode_server(payload, encoding) {
                Ok(message) => return Ok(Some(message)),
                Err(e) => format!("{e} in `{}`", excerpt(payload)),
            },
            Err(e @ CodecError::TooLarge { .. }) => e.to_string(),
            Err(CodecError::Timeout) => {
                return Err(NetError::Timeout(format!(
                    "no message from the server within {} ms",
                    self.idle_timeout.unwrap_or_default().as_millis()
                )));
            }
            Err(e) => {
                let frames = match tally.frames {
                    1 => "1 frame".to_string(),
                    n => format!("{n} frames"),
                };
                return Err(NetError::Closed(format!(
                    "the server closed the connection without a shutdown after {frames} ({e})"
                )));
            }
        };
        self.log
            .line(&format!("bad message from the server: {unreadable}"));
        self.send(&ClientMessage::Error {
            message: unreadable,
        })?;
        Ok(None)
    }

    /// The controller's command for `frame`, sent back with the frame's iteration as its echo.
    /// A malformed frame is not fed to the controller, but still answered so that the lockstep
    /// goes on: no turn, same speed.
    fn answer_frame<C: NetController + ?Sized>(
        &mut self,
        controller: &mut C,
        frame: &SensorFrame,
        tally: &mut Tally,
    ) -> Result<(), NetError> {
        let started = Instant::now();
        let sensors = self.welcome.sensors;
        let command = match frame.validate() {
            Ok(()) if frame.sensor_count() == sensors => controller.step(frame),
            invalid => {
                let message = match invalid {
                    Err(e) => format!("invalid frame for iteration {}: {e}", frame.iteration),
                    Ok(()) => format!(
                        "frame for iteration {} has {} sensors, the welcome said {sensors}",
                        frame.iteration,
                        frame.sensor_count()
                    ),
                };
                self.log.line(&message);
                self.send(&ClientMessage::Error { message })?;
                Command::default()
            }
        };
        tally.record(frame, &command, started.elapsed());
        let echo = Some(frame.iteration);
        encode_command(&command, echo, self.conn.encoding, &mut self.conn.out);
        self.conn
            .flush()
            .map_err(|e| NetError::Closed(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_save_request_writes_only_where_the_user_said() {
        let dir = SaveTarget::Directory(PathBuf::from("mine"));
        assert_eq!(
            dir.resolve("/etc/passwd").unwrap(),
            Path::new("mine/passwd")
        );
        assert_eq!(
            dir.resolve("../../x/controller-0.json").unwrap(),
            Path::new("mine/controller-0.json")
        );
        assert_eq!(
            dir.resolve("plain.json").unwrap(),
            Path::new("mine/plain.json")
        );
        for no_name in ["", "/", "..", "/tmp/..", "."] {
            assert!(dir.resolve(no_name).is_err(), "{no_name:?}");
        }
        let file = SaveTarget::File(PathBuf::from("brain.json"));
        assert_eq!(
            file.resolve("/etc/passwd").unwrap(),
            Path::new("brain.json")
        );
        assert!(SaveTarget::Refuse.resolve("x.json").is_err());
    }
}
