//! One robot's controller in another process, seen from the simulator: [`RemoteController`].
//!
//! Every exchange is bounded: a frame or request must leave within the write timeout, its
//! answer arrive by a deadline, and at most [`ServerConfig::max_rejected`] other messages may
//! come before it. A controller that breaks any of these is faulted ([`Fault`]): logged (its
//! other log lines are rate-limited), told why if it still reads, disconnected, and answered
//! with [`STOP_COMMAND`] from then on.

use crate::NetError;
use crate::codec::{CodecError, Encoding};
use crate::config::{DisconnectPolicy, STOP_COMMAND, ServerConfig};
use crate::conn::Connection;
use crate::log_limit::LogLimiter;
use crate::messages::{
    ClientMessage, Counters, PhaseEvent, ServerMessage, decode_client, encode_frame, encode_server,
    excerpt,
};
use sensorimotor::{Command, Controller, SensorFrame};
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// How a controller failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// The connection closed or broke.
    Disconnected,
    /// No answer by the deadline, or a message that could not leave within the write timeout
    /// (the controller does not read).
    Timeout,
    /// More than [`ServerConfig::max_rejected`] messages that were not the answer awaited.
    Protocol,
}

impl std::fmt::Display for FaultKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FaultKind::Disconnected => "disconnected",
            FaultKind::Timeout => "timeout",
            FaultKind::Protocol => "protocol",
        })
    }
}

/// A controller's failure, reported by robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    /// The robot (0-based) whose controller failed.
    pub robot: usize,
    /// The first iteration computed without this controller's command: the one the command
    /// awaited would have driven (the last frame's iteration + 1), or, for a fault between
    /// frames (a control message), the one the next frame's command would have driven.
    pub iteration: u64,
    /// How it failed.
    pub kind: FaultKind,
    /// What happened, for logs.
    pub message: String,
}

/// What a message received while waiting for an answer was, if not the answer.
pub(crate) enum Stray {
    /// A message of another type (an `error` from the controller is logged, others rejected).
    Message(ClientMessage),
    /// A message of the right type that answers something else: rejected with this reason.
    Invalid(String),
}

/// A robot's controller in another process, seen from the simulator: a [`Controller`] whose
/// `step` sends the frame and waits for the command.
///
/// `Controller::step` cannot fail, so a failure (disconnection, timeout, too many stray
/// messages) is recorded as a [`Fault`], logged, and answered with [`STOP_COMMAND`] from then
/// on; under [`DisconnectPolicy::EndRun`] it also raises the server's abort flag. To step
/// several robots' controllers at once, put them in a [`crate::group::RemoteGroup`].
pub struct RemoteController {
    robot: usize,
    client: String,
    conn: Connection,
    step_timeout: Duration,
    control_timeout: Duration,
    max_rejected: usize,
    policy: DisconnectPolicy,
    fault: Option<Fault>,
    /// The iteration of the last frame sent.
    last_frame: Option<u64>,
    /// A message could not leave in time: the connection's output is cut mid-message and the
    /// peer does not read, so nothing more is sent.
    write_stalled: bool,
    abort: Arc<AtomicBool>,
    live: Arc<AtomicUsize>,
    log: LogLimiter,
}

impl RemoteController {
    pub(crate) fn new(
        robot: usize,
        client: String,
        conn: Connection,
        config: &ServerConfig,
        abort: Arc<AtomicBool>,
        live: Arc<AtomicUsize>,
    ) -> Self {
        let prefix = format!("robot {robot} (`{client}` at {}): ", conn.peer);
        Self {
            robot,
            client,
            conn,
            step_timeout: config.step_timeout,
            control_timeout: config.control_timeout,
            max_rejected: config.max_rejected,
            policy: config.on_disconnect,
            fault: None,
            last_frame: None,
            write_stalled: false,
            abort,
            live,
            log: LogLimiter::new(Arc::clone(&config.log), prefix),
        }
    }

    /// The robot it drives.
    pub fn robot(&self) -> usize {
        self.robot
    }

    /// The name the client gave in its hello.
    pub fn client(&self) -> &str {
        &self.client
    }

    /// The controller's network address.
    pub fn peer(&self) -> SocketAddr {
        self.conn.peer
    }

    /// The encoding agreed in the handshake.
    pub fn encoding(&self) -> Encoding {
        self.conn.encoding
    }

    /// The failure that stopped this robot, if any.
    pub fn fault(&self) -> Option<&Fault> {
        self.fault.as_ref()
    }

    /// What its failure does to the run.
    pub fn policy(&self) -> DisconnectPolicy {
        self.policy
    }

    /// How long the controller may take to answer a frame.
    pub fn step_timeout(&self) -> Duration {
        self.step_timeout
    }

    /// How long the controller may take to answer a control message.
    pub fn control_timeout(&self) -> Duration {
        self.control_timeout
    }

    /// Bound on received messages (bytes).
    pub fn max_message(&self) -> usize {
        self.conn.limit()
    }

    fn stopped(&self) -> Result<(), NetError> {
        match self.fault {
            Some(_) => Err(NetError::Stopped(self.robot)),
            None => Ok(()),
        }
    }

    fn send(&mut self, message: &ServerMessage) -> Result<(), NetError> {
        encode_server(message, self.conn.encoding, &mut self.conn.out);
        self.flush()
    }

    fn flush(&mut self) -> Result<(), NetError> {
        self.conn.flush().map_err(|e| {
            if e.kind() != std::io::ErrorKind::TimedOut {
                return NetError::Closed(e.to_string());
            }
            self.write_stalled = true;
            NetError::Timeout(format!(
                "a message could not be sent within {} ms (the controller does not read)",
                self.conn.write_timeout().unwrap_or_default().as_millis()
            ))
        })
    }

    /// Tells the peer what was wrong with its message, and logs it (rate-limited).
    fn reject(&mut self, message: String) -> Result<(), NetError> {
        self.log.line(&message);
        self.send(&ServerMessage::Error { message })
    }

    /// Waits, until `deadline`, for the first message `accept` takes, answering everything
    /// else with an error; more than `max_rejected` other messages are an error. `timeout` is
    /// the wait the deadline stands for, for the message.
    fn await_reply<T>(
        &mut self,
        deadline: Instant,
        timeout: Duration,
        what: &str,
        mut accept: impl FnMut(ClientMessage) -> Result<T, Stray>,
    ) -> Result<T, NetError> {
        self.conn.set_deadline_at(Some(deadline));
        let mut strays = 0;
        loop {
            let encoding = self.conn.encoding;
            let decoded = match self.conn.read() {
                Ok(payload) => decode_client(payload, encoding)
                    .map_err(|e| format!("{e} in `{}`", excerpt(payload))),
                Err(e @ CodecError::TooLarge { .. }) => Err(e.to_string()),
                Err(CodecError::Timeout) => {
                    return Err(NetError::Timeout(format!(
                        "no `{what}` message within {} ms",
                        timeout.as_millis()
                    )));
                }
                Err(e) => return Err(NetError::Closed(e.to_string())),
            };
            let stray = match decoded {
                Ok(message) => match accept(message) {
                    Ok(value) => return Ok(value),
                    Err(stray) => stray,
                },
                Err(message) => Stray::Invalid(message),
            };
            match stray {
                Stray::Message(ClientMessage::Error { message }) => {
                    self.log.line(&format!("the controller reports: {message}"))
                }
                Stray::Message(other) => self.reject(format!(
                    "expected a `{what}` message, got a `{}` message",
                    other.kind()
                ))?,
                Stray::Invalid(message) => self.reject(message)?,
            }
            strays += 1;
            if strays > self.max_rejected {
                return Err(NetError::Protocol(format!(
                    "{strays} messages that were not a `{what}` message (at most {} are taken \
                     while waiting for one)",
                    self.max_rejected
                )));
            }
        }
    }

    /// Sends `frame`; its command is then read by [`RemoteController::await_command`]. What
    /// the peer sent before it is refused first ([`RemoteController::refuse_early`]).
    pub(crate) fn send_frame(&mut self, frame: &SensorFrame) -> Result<(), NetError> {
        self.stopped()?;
        self.refuse_early(frame.iteration)?;
        self.last_frame = Some(frame.iteration);
        encode_frame(frame, self.conn.encoding, &mut self.conn.out);
        self.flush()
    }

    /// Reads, without waiting, everything the peer sent that has arrived before frame
    /// `iteration` leaves: no message is awaited then, so a command among it was sent before
    /// the peer could read this frame (a controller answering ahead, blind) and is rejected,
    /// whatever iteration it echoes. The peer's `error` messages are logged. More than
    /// `max_rejected` such messages fault the controller (`protocol`), as while a command is
    /// awaited.
    fn refuse_early(&mut self, iteration: u64) -> Result<(), NetError> {
        let mut strays = 0;
        loop {
            // A deadline already passed: one read of what has arrived, no wait.
            self.conn.set_deadline_at(Some(Instant::now()));
            let encoding = self.conn.encoding;
            let decoded = match self.conn.read() {
                Ok(payload) => decode_client(payload, encoding)
                    .map_err(|e| format!("{e} in `{}`", excerpt(payload))),
                Err(CodecError::Timeout) => return Ok(()),
                Err(e @ CodecError::TooLarge { .. }) => Err(e.to_string()),
                Err(e) => return Err(NetError::Closed(e.to_string())),
            };
            match decoded {
                Ok(ClientMessage::Error { message }) => {
                    self.log.line(&format!("the controller reports: {message}"))
                }
                Ok(ClientMessage::Command {
                    iteration: echo, ..
                }) => {
                    let echo = echo.map_or(String::new(), |i| format!(" for iteration {i}"));
                    self.reject(format!(
                        "a command{echo} sent before frame {iteration} was sent (a command \
                         answers a frame the controller has read)"
                    ))?
                }
                Ok(other) => self.reject(format!(
                    "a `{}` message while no answer was awaited",
                    other.kind()
                ))?,
                Err(message) => self.reject(message)?,
            }
            strays += 1;
            if strays > self.max_rejected {
                return Err(NetError::Protocol(format!(
                    "{strays} messages sent before frame {iteration} was sent (at most {} are \
                     taken between two frames)",
                    self.max_rejected
                )));
            }
        }
    }

    /// The command answering the last frame sent, by `deadline`. A command that echoes another
    /// frame's iteration is rejected (a peer that answers ahead or behind is not in lockstep).
    pub(crate) fn await_command(&mut self, deadline: Instant) -> Result<Command, NetError> {
        self.stopped()?;
        let expected = self.last_frame;
        self.await_reply(deadline, self.step_timeout, "command", |m| match m {
            ClientMessage::Command { command, iteration }
                if iteration.is_none_or(|i| Some(i) == expected) =>
            {
                Ok(command)
            }
            ClientMessage::Command {
                iteration: Some(i), ..
            } => Err(Stray::Invalid(format!(
                "a command for iteration {i}, while the frame awaiting its command is iteration {}",
                expected.map_or("none".into(), |e| e.to_string())
            ))),
            other => Err(Stray::Message(other)),
        })
    }

    /// One lockstep exchange: the frame out, the command back, within the step timeout. A
    /// failure is returned, not recorded as a fault ([`Controller::step`] records it).
    pub fn try_step(&mut self, frame: &SensorFrame) -> Result<Command, NetError> {
        self.send_frame(frame)?;
        self.await_command(Instant::now() + self.step_timeout)
    }

    /// The first iteration computed without this controller if it failed now, between frames.
    fn next_unanswered_iteration(&self) -> u64 {
        self.last_frame.map_or(1, |k| k + 2)
    }

    /// Records `error` as this controller's fault: logs it, tells the peer why (if it still
    /// reads), closes the connection and applies the disconnect policy.
    pub(crate) fn fail(&mut self, error: &NetError, iteration: u64) -> Fault {
        let kind = match error {
            NetError::Timeout(_) => FaultKind::Timeout,
            NetError::Protocol(_) => FaultKind::Protocol,
            _ => FaultKind::Disconnected,
        };
        let message = error.to_string();
        let consequence = match self.policy {
            DisconnectPolicy::StopRobot => "its robot stops",
            DisconnectPolicy::EndRun => "the run ends",
        };
        self.log.always(&format!(
            "{kind} at iteration {iteration}: {message}; {consequence}"
        ));
        if !self.write_stalled {
            // Tell a peer that is merely slow why it is being dropped (best effort).
            let _ = self.send(&ServerMessage::Shutdown {
                reason: format!("{message}; {consequence}"),
            });
        }
        self.conn.close();
        let fault = Fault {
            robot: self.robot,
            iteration,
            kind,
            message,
        };
        self.fault = Some(fault.clone());
        let left = self.live.fetch_sub(1, Ordering::SeqCst).saturating_sub(1);
        if self.policy == DisconnectPolicy::EndRun || left == 0 {
            self.abort.store(true, Ordering::SeqCst);
        }
        fault
    }

    /// Fails now, between frames, unless the error is only the controller's refusal.
    fn fail_between_frames<T>(&mut self, result: Result<T, NetError>) -> Result<T, NetError> {
        if let Err(error) = &result
            && !matches!(error, NetError::Remote(_) | NetError::Stopped(_))
        {
            let iteration = self.next_unanswered_iteration();
            self.fail(error, iteration);
        }
        result
    }

    /// Sends a control message (a failure to send is a fault).
    pub(crate) fn request(&mut self, request: &ServerMessage) -> Result<(), NetError> {
        self.stopped()?;
        let sent = self.send(request);
        self.fail_between_frames(sent)
    }

    /// The answer to a `save` request, by `deadline` (no answer in time is a fault; a refusal
    /// is [`NetError::Remote`] and is not).
    pub(crate) fn await_saved(&mut self, deadline: Instant) -> Result<String, NetError> {
        self.stopped()?;
        let answer = self
            .await_reply(deadline, self.control_timeout, "saved", |m| match m {
                ClientMessage::Saved { path } => Ok(Ok(path)),
                ClientMessage::Error { message } => Ok(Err(NetError::Remote(message))),
                other => Err(Stray::Message(other)),
            })
            .and_then(|saved| saved);
        self.fail_between_frames(answer)
    }

    /// The answer to a `report` request, by `deadline` (no answer in time is a fault).
    pub(crate) fn await_counters(&mut self, deadline: Instant) -> Result<Counters, NetError> {
        self.stopped()?;
        let answer = self.await_reply(deadline, self.control_timeout, "counters", |m| match m {
            ClientMessage::Counters { counters } => Ok(counters),
            other => Err(Stray::Message(other)),
        });
        self.fail_between_frames(answer)
    }

    /// Asks the controller to save its state at `path` (on its machine; the controller may
    /// save elsewhere) and returns the path it reports. No answer within the control timeout
    /// is a fault.
    pub fn save(&mut self, path: &str) -> Result<String, NetError> {
        self.request(&ServerMessage::Save { path: path.into() })?;
        self.await_saved(Instant::now() + self.control_timeout)
    }

    /// Asks the controller for its performance counters. No answer within the control timeout
    /// is a fault.
    pub fn report(&mut self) -> Result<Counters, NetError> {
        self.request(&ServerMessage::Report)?;
        self.await_counters(Instant::now() + self.control_timeout)
    }

    /// Announces the start or end of a phase (no answer expected; a failure to send is a
    /// fault).
    pub fn phase(&mut self, name: &str, event: PhaseEvent) -> Result<(), NetError> {
        self.request(&ServerMessage::Phase {
            name: name.into(),
            event,
        })
    }

    /// Ends the session: a shutdown message (within the write timeout), then the connection
    /// closes.
    pub fn shutdown(&mut self, reason: &str) {
        if self.fault.is_none() {
            let _ = self.send(&ServerMessage::Shutdown {
                reason: reason.into(),
            });
        }
        self.conn.close();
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
