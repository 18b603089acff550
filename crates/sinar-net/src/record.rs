//! The end of a networked run: the control messages every controller is sent once the last
//! iteration is made (phase end, save, report, shutdown), and the run's record of who drove
//! which robot and how each finished (`serve.json`).

use crate::messages::{Counters, PhaseEvent};
use crate::remote::{Fault, FaultKind, RemoteController};
use crate::{Encoding, Logger, NetError, group::RemoteGroup};
use serde::Serialize;
use std::path::PathBuf;

/// How a robot's controller finished the run: `ok`, or the kind of its fault (`disconnected`,
/// `timeout`, `protocol`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotStatus {
    /// It answered to the end.
    Ok,
    /// It failed so.
    Faulted(FaultKind),
}

impl RobotStatus {
    /// The status of a controller with `fault`, if any.
    pub fn of(fault: Option<&Fault>) -> RobotStatus {
        fault.map_or(RobotStatus::Ok, |f| RobotStatus::Faulted(f.kind))
    }
}

impl std::fmt::Display for RobotStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RobotStatus::Ok => f.write_str("ok"),
            RobotStatus::Faulted(kind) => kind.fmt(f),
        }
    }
}

impl Serialize for RobotStatus {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// One robot's line of the run's record.
#[derive(Clone, Debug, Serialize)]
pub struct RobotRecord {
    /// The robot (0-based).
    pub robot: usize,
    /// The name its controller gave in its hello.
    pub client: String,
    /// The controller's address.
    pub peer: String,
    /// The encoding the session used.
    pub encoding: Encoding,
    /// How the controller finished.
    pub status: RobotStatus,
    /// The first iteration computed without this controller (`iterations_run + 1` for a fault
    /// after the last iteration, while the control messages were exchanged).
    pub fault_iteration: Option<u64>,
    /// What the fault was.
    pub fault: Option<String>,
    /// Where the server asked the controller to save its state (a path on the controller's
    /// machine).
    pub save_requested: Option<String>,
    /// Where the controller says it saved it: its claim, unchecked (the file is on its
    /// machine), without control characters and at most [`MAX_CLAIM`] characters.
    pub saved_by_client: Option<String>,
    /// The counters the controller reported.
    pub counters: Option<Counters>,
}

/// A networked run's own record (`serve.json`).
#[derive(Clone, Debug, Serialize)]
pub struct RunRecord {
    /// The environment file.
    pub environment: String,
    /// The experiment seed.
    pub seed: u64,
    /// The phase name, which names the world's random stream.
    pub phase: String,
    /// The iterations asked for.
    pub iterations_requested: u64,
    /// The iterations made.
    pub iterations_run: u64,
    /// Whether the run stopped before the iterations asked for.
    pub ended_early: bool,
    /// From the controllers' arrival to the end of the control messages, seconds.
    pub wall_seconds: f64,
    /// Every robot's controller, by robot.
    pub robots: Vec<RobotRecord>,
}

impl RunRecord {
    /// One line per faulted controller: `robot R (status): message`.
    pub fn faults(&self) -> Vec<String> {
        self.robots
            .iter()
            .filter_map(|r| {
                r.fault
                    .as_ref()
                    .map(|f| format!("robot {} ({}): {f}", r.robot, r.status))
            })
            .collect()
    }
}

/// How a run ended, for its controllers' last messages.
#[derive(Clone, Debug)]
pub struct RunEnd {
    /// The phase that ends.
    pub phase: String,
    /// The iterations asked for.
    pub iterations_requested: u64,
    /// The iterations made.
    pub iterations_run: u64,
    /// Where each controller is asked to save its state (`controller-R.json` in it, an
    /// absolute path), or None not to ask.
    pub save_dir: Option<PathBuf>,
}

/// The longest client claim the record keeps, in characters.
pub const MAX_CLAIM: usize = 4096;

/// A client's text as the record keeps it: control characters dropped, at most
/// [`MAX_CLAIM`] characters (a hostile client could otherwise fill the record or the terminal
/// that shows it).
fn claim(text: &str) -> String {
    text.chars()
        .filter(|c| !c.is_control())
        .take(MAX_CLAIM)
        .collect()
}

impl RemoteGroup {
    /// The control messages after the run, to every controller at once (one control timeout
    /// in all, not one per robot): phase end, save (when `end.save_dir` says where), report,
    /// then shutdown with the run's outcome. A save that fails is logged to `log`. Returns each
    /// robot's record.
    pub fn end_run(&mut self, end: &RunEnd, log: &Logger) -> Vec<RobotRecord> {
        self.phase_all(&end.phase, PhaseEvent::End);
        let requested = self.save_paths(end.save_dir.as_ref());
        let saved = self.save_claims(&requested, log);
        let counters = self.report_all();
        let reason = shutdown_reason(self.controllers(), end);
        self.shutdown_all(|_| reason.clone());
        self.controllers()
            .iter()
            .zip(requested.into_iter().zip(saved))
            .zip(counters)
            .map(|((c, (save_requested, saved_by_client)), counters)| {
                let fault = c.fault();
                RobotRecord {
                    robot: c.robot(),
                    client: c.client().to_string(),
                    peer: c.peer().to_string(),
                    encoding: c.encoding(),
                    status: RobotStatus::of(fault),
                    fault_iteration: fault.map(|f| f.iteration),
                    fault: fault.map(|f| f.message.clone()),
                    save_requested,
                    saved_by_client,
                    counters: counters.ok(),
                }
            })
            .collect()
    }

    /// Where each robot's controller is asked to save, by slot.
    fn save_paths(&self, dir: Option<&PathBuf>) -> Vec<Option<String>> {
        (0..self.controllers().len())
            .map(|robot| {
                dir.map(|dir| {
                    dir.join(format!("controller-{robot}.json"))
                        .display()
                        .to_string()
                })
            })
            .collect()
    }

    /// Asks for the saves at `requested` (none when there is nothing to ask) and keeps each
    /// controller's claim of where it saved; a controller already gone says nothing.
    fn save_claims(&mut self, requested: &[Option<String>], log: &Logger) -> Vec<Option<String>> {
        if requested.iter().all(Option::is_none) {
            return vec![None; requested.len()];
        }
        let path = |robot: usize| requested[robot].clone().unwrap_or_default();
        self.save_all(path)
            .into_iter()
            .enumerate()
            .map(|(robot, saved)| match saved {
                Ok(p) => Some(claim(&p)),
                Err(NetError::Stopped(_)) => None,
                Err(e) => {
                    log(&format!("robot {robot}: state not saved: {e}"));
                    None
                }
            })
            .collect()
    }
}

/// What the controllers are told at shutdown: the run complete, or ended early and by whose
/// faults.
fn shutdown_reason(controllers: &[RemoteController], end: &RunEnd) -> String {
    if end.iterations_run >= end.iterations_requested {
        return format!("run complete after {} iterations", end.iterations_run);
    }
    let faulted: Vec<String> = controllers
        .iter()
        .filter_map(|c| c.fault())
        .map(|f| format!("robot {}: {}", f.robot, f.kind))
        .collect();
    format!(
        "the run ended early, after {} of {} iterations ({})",
        end.iterations_run,
        end.iterations_requested,
        faulted.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_claim_loses_control_characters_and_its_excess() {
        assert_eq!(claim("a\u{1b}[2Jb\nc"), "a[2Jbc");
        assert_eq!(claim(&"x".repeat(MAX_CLAIM + 10)).len(), MAX_CLAIM);
    }

    #[test]
    fn statuses_read_as_the_fault_kinds() {
        assert_eq!(RobotStatus::Ok.to_string(), "ok");
        let status = RobotStatus::Faulted(FaultKind::Timeout);
        assert_eq!(serde_json::to_string(&status).unwrap(), "\"timeout\"");
    }
}
