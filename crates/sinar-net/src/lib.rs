//! SINAR's networked mode (appendix B: "The communication protocol is implemented using TCP/IP
//! sockets. Thus, several controllers can run under distinct computers over a network").
//!
//! - [`codec`]: framing (newline-delimited JSON, or length-prefixed binary) within a size limit.
//! - [`messages`]: the protocol's messages and their encodings; [`PROTOCOL_VERSION`].
//! - [`server`]: the simulator's side. [`server::Server`] accepts controllers (bounded wait,
//!   capped connections, refusing extra, late or malformed ones) and hands out one
//!   [`server::RemoteController`] per robot. A remote controller implements
//!   [`sensorimotor::Controller`]; [`group::RemoteGroup`] holds all of a run's and implements
//!   [`sensorimotor::ControllerGroup`], stepping them concurrently, so the session that
//!   steps in-process brains steps remote ones unchanged. [`server::Handshake`] is the same
//!   handshake in two steps, for simulators that assign robots themselves (the desktop app).
//! - [`record`]: the end of a run: the controllers' last messages
//!   ([`group::RemoteGroup::end_run`]) and the run's record of them (`serve.json`).
//! - [`client`]: the controller's side. [`client::Client`] wraps any [`sensorimotor::Controller`]
//!   and answers the server's frames and control messages; it writes only where its user said
//!   ([`client::SaveTarget`]).
//!
//! The wire format is specified in `docs/protocol.md`. Plain `std::net`, blocking, with a
//! thread per connection during the handshake only: a lockstep iteration sends every frame and
//! then reads every command on one thread, the socket buffers doing the overlap (see
//! [`group`]), so neither an async runtime nor a thread per controller would buy anything.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod client;
pub mod codec;
mod config;
mod conn;
pub mod group;
pub mod log_limit;
pub mod messages;
pub mod record;
mod remote;
pub mod server;

pub use codec::{CodecError, DEFAULT_MAX_FRAME, Encoding};
pub use messages::{
    ClientMessage, Counters, Hello, PROTOCOL_VERSION, PhaseEvent, ServerMessage, Welcome,
};

use std::sync::Arc;

/// Where the library's log lines go (the `sinar` binary prints them to stderr).
pub type Logger = Arc<dyn Fn(&str) + Send + Sync>;

/// A logger printing to stderr with a prefix.
pub fn stderr_logger(prefix: &'static str) -> Logger {
    Arc::new(move |line| eprintln!("{prefix}{line}"))
}

/// A logger that drops everything (tests, benchmarks).
pub fn silent_logger() -> Logger {
    Arc::new(|_| {})
}

/// Errors of the networked mode.
#[derive(Debug, thiserror::Error)]
pub enum NetError {
    /// A socket operation failed.
    #[error("{context}: {source}")]
    Io {
        /// What was being done (binding, connecting, writing to a peer, ...).
        context: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The server refused the connection; the reason is the server's.
    #[error("the server refused the connection: {0}")]
    Refused(String),
    /// The peer sent something the protocol does not allow here.
    #[error("protocol error: {0}")]
    Protocol(String),
    /// A deadline passed while waiting for the peer; what was awaited.
    #[error("timed out: {0}")]
    Timeout(String),
    /// The peer closed the connection before the exchange ended; when.
    #[error("connection closed: {0}")]
    Closed(String),
    /// The peer answered a request with an error message.
    #[error("the peer reported an error: {0}")]
    Remote(String),
    /// Fewer controllers connected than the run needs, within the accept timeout.
    #[error("only {connected} of {wanted} controllers connected within {waited_ms} ms")]
    NotEnoughControllers {
        /// Controllers connected when the timeout expired.
        connected: usize,
        /// Controllers the run needs.
        wanted: usize,
        /// How long the server waited, milliseconds.
        waited_ms: u128,
    },
    /// The controller already failed (disconnected, timed out); its robot is stopped.
    #[error("robot {0}'s controller is no longer connected")]
    Stopped(usize),
}

impl NetError {
    pub(crate) fn io(context: impl Into<String>) -> impl FnOnce(std::io::Error) -> NetError {
        let context = context.into();
        move |source| NetError::Io { context, source }
    }
}
