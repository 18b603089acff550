//! Several robots' remote controllers stepped together: [`RemoteGroup`].
//!
//! One round trip after another would make an iteration with N remote robots cost N round
//! trips, and N silent controllers N step timeouts. The group sends every robot's frame first
//! and then gathers every command against one deadline, so the controllers compute at the same
//! time and an iteration costs about one round trip; control requests (save, report) go out
//! the same way, to everyone before anyone's answer is awaited.
//!
//! It is plain blocking I/O on the calling thread: the kernel's socket buffers hold each
//! frame until its controller reads it and each command until the group reads it, so sending
//! in robot order and then reading in robot order already overlaps the controllers' work; a
//! thread per connection would add a hand-over between threads to every message of the hot
//! path and nothing else. Reads use the deadline's remaining time, and input that arrived
//! before the deadline is still read after it, so a controller that used up the wait does not
//! make the others late.
//!
//! # In a session
//!
//! The group is a [`ControllerGroup`]: a session (the one stepping loop of every front
//! end) asks it for every robot's command once per iteration, through
//! [`RemoteGroup::exchange`]. A faulted controller's slot gets [`STOP_COMMAND`], so under
//! [`DisconnectPolicy::StopRobot`] its robot stands still and the others go on; under
//! [`DisconnectPolicy::EndRun`] (or once no controller is left) the group says the run ends and
//! the session does not make the iteration. After the last iteration,
//! [`RemoteGroup::phase_all`], [`RemoteGroup::save_all`], [`RemoteGroup::report_all`] and
//! [`RemoteGroup::shutdown_all`] address every live controller at once. Each faulted controller
//! keeps its [`Fault`] (see [`RemoteController::fault`]) and raises the server's abort flag as
//! a lone [`RemoteController`] does.

use crate::NetError;
use crate::config::{DisconnectPolicy, STOP_COMMAND};
use crate::messages::{Counters, PhaseEvent, ServerMessage};
use crate::remote::{Fault, RemoteController};
use sensorimotor::{Command, ControllerGroup, SensorFrame};
use std::ops::ControlFlow;
use std::time::Instant;

/// The remote controllers of a run, slot `i` driving the world's robot `i`.
pub struct RemoteGroup {
    controllers: Vec<RemoteController>,
    /// The faults of the last exchange (kept to reuse the allocation).
    new_faults: Vec<Fault>,
}

impl RemoteGroup {
    /// A group of `controllers`, slot `i` holding `controllers[i]` (as
    /// [`crate::server::Server::wait_for_controllers`] returns them: in robot order).
    pub fn new(controllers: Vec<RemoteController>) -> Self {
        Self {
            controllers,
            new_faults: Vec::new(),
        }
    }

    /// The remote controllers, in robot order.
    pub fn controllers(&self) -> &[RemoteController] {
        &self.controllers
    }

    /// The remote controllers, in robot order, for control messages (save, report).
    pub fn controllers_mut(&mut self) -> &mut [RemoteController] {
        &mut self.controllers
    }

    /// One lockstep iteration: sends `frames[slot]` to every live slot's controller, then
    /// reads every command by one deadline (the step timeout from when the last frame left)
    /// into `commands[slot]`. A slot whose controller is gone, or fails now, gets
    /// [`STOP_COMMAND`]. Returns the faults of this exchange (usually none).
    ///
    /// # Panics
    /// If `frames` or `commands` do not have one entry per controller.
    pub fn exchange(&mut self, frames: &[SensorFrame], commands: &mut [Command]) -> &[Fault] {
        let n = self.controllers.len();
        assert!(
            frames.len() == n && commands.len() == n,
            "{} frames and {} commands for {n} controllers",
            frames.len(),
            commands.len()
        );
        self.new_faults.clear();
        for (c, frame) in self.controllers.iter_mut().zip(frames) {
            if c.fault().is_none()
                && let Err(error) = c.send_frame(frame)
            {
                self.new_faults.push(c.fail(&error, frame.iteration + 1));
            }
        }
        let sent = Instant::now();
        let slots = self.controllers.iter_mut().zip(frames).zip(commands);
        for ((c, frame), command) in slots {
            *command = STOP_COMMAND;
            if c.fault().is_some() {
                continue;
            }
            match c.await_command(sent + c.step_timeout()) {
                Ok(answer) => *command = answer,
                Err(error) => self.new_faults.push(c.fail(&error, frame.iteration + 1)),
            }
        }
        &self.new_faults
    }

    /// Announces the start or end of a phase to every live controller.
    pub fn phase_all(&mut self, name: &str, event: PhaseEvent) {
        let message = ServerMessage::Phase {
            name: name.into(),
            event,
        };
        for c in self.live_mut() {
            // A failure to send is recorded as the controller's fault.
            let _ = c.request(&message);
        }
    }

    /// Asks every live controller to save its state at `path(robot)`, all at once, and gathers
    /// the paths they report by one deadline (the control timeout). A controller that
    /// is already gone gets [`NetError::Stopped`].
    pub fn save_all(&mut self, path: impl Fn(usize) -> String) -> Vec<Result<String, NetError>> {
        self.request_all(
            |c| ServerMessage::Save {
                path: path(c.robot()),
            },
            RemoteController::await_saved,
        )
    }

    /// Asks every live controller for its counters, all at once, and gathers them by one
    /// deadline (the control timeout).
    pub fn report_all(&mut self) -> Vec<Result<Counters, NetError>> {
        self.request_all(|_| ServerMessage::Report, RemoteController::await_counters)
    }

    /// Ends every session: each live controller is sent a shutdown with `reason(controller)`,
    /// then every connection closes.
    pub fn shutdown_all(&mut self, reason: impl Fn(&RemoteController) -> String) {
        for c in &mut self.controllers {
            let reason = reason(c);
            c.shutdown(&reason);
        }
    }

    fn live_mut(&mut self) -> impl Iterator<Item = &mut RemoteController> {
        self.controllers.iter_mut().filter(|c| c.fault().is_none())
    }

    /// Sends `request(c)` to every live controller, then gathers `answer(c, deadline)` from
    /// each that took it, by one deadline; one result per slot.
    fn request_all<T>(
        &mut self,
        request: impl Fn(&RemoteController) -> ServerMessage,
        answer: impl Fn(&mut RemoteController, Instant) -> Result<T, NetError>,
    ) -> Vec<Result<T, NetError>> {
        let refused: Vec<Option<NetError>> = self
            .controllers
            .iter_mut()
            .map(|c| c.request(&request(c)).err())
            .collect();
        let sent = Instant::now();
        self.controllers
            .iter_mut()
            .zip(refused)
            .map(|(c, refused)| match refused {
                Some(error) => Err(error),
                None => answer(c, sent + c.control_timeout()),
            })
            .collect()
    }
}

impl ControllerGroup for RemoteGroup {
    fn robots(&self) -> usize {
        self.controllers.len()
    }

    /// [`RemoteGroup::exchange`]; the run ends (`Break`, the world not stepped with these
    /// commands) when a controller failed under [`DisconnectPolicy::EndRun`], or when none is
    /// left.
    fn answer_all(&mut self, frames: &[SensorFrame], commands: &mut [Command]) -> ControlFlow<()> {
        self.exchange(frames, commands);
        // Looks at every fault, not only this exchange's: one in a control message before the
        // first frame (the phase start) ends the run as well.
        let ends_run = self
            .controllers
            .iter()
            .any(|c| c.fault().is_some() && c.policy() == DisconnectPolicy::EndRun);
        if ends_run || self.controllers.iter().all(|c| c.fault().is_some()) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}
