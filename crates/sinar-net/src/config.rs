//! How the simulator's side behaves ([`ServerConfig`]) and what it tells controllers about the
//! run ([`RunInfo`]).

use crate::codec::DEFAULT_MAX_FRAME;
use crate::{Logger, stderr_logger};
use sensorimotor::Command;
use std::time::Duration;

/// What happens when a controller disconnects, stops answering, stops reading, or sends too
/// many messages that are not the answer awaited.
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
    /// How long the controllers may take to answer an iteration's frames (one deadline for all
    /// of them, from when the last frame was sent).
    pub step_timeout: Duration,
    /// How long a controller may take to answer a control message (saving may be slow).
    pub control_timeout: Duration,
    /// How long one message to a controller may take to leave. In lockstep at most one frame
    /// is unanswered, so the socket's buffers fill only when the peer stops reading; it is then
    /// faulted like a peer that stops answering, at the cost of this wait, once.
    pub write_timeout: Duration,
    /// Messages other than the answer awaited (rejected ones, and the controller's own
    /// `error` messages) a controller may send while the server waits for one answer; one
    /// more faults it.
    pub max_rejected: usize,
    /// Connections held at once: controllers, and handshakes in progress. A connection beyond
    /// it is refused at once.
    pub max_connections: usize,
    /// Handshakes in progress at once (each waits up to `handshake_timeout` for a hello on a
    /// thread of its own). When they are all taken, a new connection drops the oldest of them
    /// that has sent no hello for `hello_grace`; if none has waited that long, the new
    /// connection is refused at once (`busy`).
    pub max_pending: usize,
    /// How long a handshake in progress keeps its place against newcomers while it has sent no
    /// hello, once `max_pending` are taken (a client sends its hello as soon as it connects,
    /// so idle connections cannot lock real ones out).
    pub hello_grace: Duration,
    /// Bound on one received message, bytes.
    pub max_message: usize,
    /// What a controller's failure does to the run: its robot stops, or the run ends.
    pub on_disconnect: DisconnectPolicy,
    /// Grant `"encoding":"binary"` when asked (otherwise JSON is used).
    pub allow_binary: bool,
    /// Where the server's log lines go.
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
            write_timeout: Duration::from_secs(2),
            max_rejected: 16,
            max_connections: 256,
            max_pending: 32,
            hello_grace: Duration::from_millis(250),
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
    /// Sensor range D, world units.
    pub range: f64,
    /// Robot radius R, world units.
    pub radius: f64,
    /// The suggested controller seed of each robot; its length is the number of robots.
    pub seeds: Vec<u64>,
    /// Lockstep iterations the server plans to run.
    pub iterations: u64,
}

impl RunInfo {
    /// Number of sensors of every robot.
    pub fn sensors(&self) -> usize {
        self.angles_deg.len()
    }
}
