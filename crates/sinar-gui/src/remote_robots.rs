//! Remote robots: the listener for remote controllers, its log, the controllers waiting for
//! the next start, and handing robots between remote controllers and local ones.
//!
//! A remote controller drives a robot of the running simulation (it is that robot's brain) or,
//! while there is none, waits here for the next start with its robot's number.

use crate::remote_link::{Incoming, Listener, RemoteLink};
use crate::sim::{Brain, Sim};
use crate::status::Status;
use sinar_net::server::{Handshake, RunInfo};
use std::collections::VecDeque;
use std::net::SocketAddr;

/// Log lines kept.
const LOG_LINES: usize = 50;

/// The listener, its log, and the controllers waiting for the next start.
pub struct RemoteRobots {
    /// The listener, while listening.
    pub listener: Option<Listener>,
    /// The address the *Listen* button binds.
    pub address: String,
    /// Log lines of the networked mode, newest last.
    pub log: VecDeque<String>,
    /// Remote controllers of the document's robots while no simulation exists (by robot).
    pub waiting: Vec<Option<Box<RemoteLink>>>,
}

impl Default for RemoteRobots {
    fn default() -> Self {
        Self {
            listener: None,
            address: "127.0.0.1:7878".into(),
            log: VecDeque::new(),
            waiting: Vec::new(),
        }
    }
}

impl RemoteRobots {
    /// Adds `line` to the log, dropping the oldest past the log's length.
    pub fn push_log(&mut self, line: String) {
        if self.log.len() >= LOG_LINES {
            self.log.pop_front();
        }
        self.log.push_back(line);
    }

    /// Logs `line` and says it in the status bar.
    fn tell(&mut self, line: String, status: &mut Status) {
        self.push_log(line.clone());
        status.say(line);
    }

    /// Starts listening for remote controllers (in the background).
    pub fn listen(&mut self, addr: &str, status: &mut Status) -> Result<SocketAddr, String> {
        self.listener = None;
        let listener = Listener::bind(addr)?;
        let bound = listener.local_addr();
        self.listener = Some(listener);
        let line = format!(
            "listening for remote controllers on {bound} (sinar connect {bound}); each drives the first robot without one"
        );
        self.tell(line, status);
        Ok(bound)
    }

    /// Stops accepting connections (connected controllers stay).
    pub fn stop_listening(&mut self) {
        if self.listener.take().is_some() {
            self.push_log("stopped listening".into());
        }
    }

    /// Where the listener listens.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.listener.as_ref().map(Listener::local_addr)
    }

    /// What arrived since the last frame (the listener wakes `ctx` when more comes).
    pub fn arrivals(&self, ctx: &egui::Context) -> Vec<Incoming> {
        let Some(listener) = &self.listener else {
            return Vec::new();
        };
        listener.set_waker(ctx);
        listener.poll()
    }

    /// Sends `reason` to a client that cannot have a robot, and closes its connection.
    pub fn refuse(&self, handshake: Box<Handshake>, reason: String) {
        if let Some(listener) = &self.listener {
            listener.refuse(handshake, reason);
        }
    }

    /// Welcomes a controller as robot `robot`'s: its link, unless it went away meanwhile.
    pub fn welcome(
        &mut self,
        handshake: Box<Handshake>,
        robot: usize,
        info: &RunInfo,
        status: &mut Status,
    ) -> Option<Box<RemoteLink>> {
        let listener = self.listener.as_ref()?;
        let (client, peer) = (handshake.client(), handshake.peer());
        match handshake.welcome(robot, info, listener.config()) {
            Ok(c) => {
                let link = listener.link(c, info.sensors());
                let line =
                    format!("robot {robot}: remote controller `{client}` connected from {peer}");
                self.tell(line, status);
                Some(Box::new(link))
            }
            Err(e) => {
                self.push_log(format!("{peer} went away during the handshake: {e}"));
                None
            }
        }
    }

    /// The remote controller of robot `i`, if it has one (running or waiting for the start).
    pub fn of<'a>(&'a self, sim: Option<&'a Sim>, i: usize) -> Option<&'a RemoteLink> {
        match sim {
            Some(sim) => sim.brain(i).and_then(Brain::remote),
            None => self.waiting.get(i).and_then(|w| w.as_deref()),
        }
    }

    /// Robot `i` waits with `link` for the next start.
    pub fn wait_with(&mut self, i: usize, link: Box<RemoteLink>) {
        if self.waiting.len() <= i {
            self.waiting.resize_with(i + 1, || None);
        }
        self.waiting[i] = Some(link);
    }

    /// Robot `i` is driven by `link` from now on (in the run, or at its start).
    pub fn attach(&mut self, sim: Option<&mut Sim>, i: usize, link: Box<RemoteLink>) {
        match sim {
            Some(sim) => drive_remotely(sim, i, link),
            None => self.wait_with(i, link),
        }
    }

    /// Swaps the remote controllers waiting for robots `a` and `b`.
    pub fn swap_waiting(&mut self, a: usize, b: usize) {
        let n = a.max(b) + 1;
        if self.waiting.len() < n {
            self.waiting.resize_with(n, || None);
        }
        self.waiting.swap(a, b);
    }

    /// Remote controllers waiting for the start take their robots in `sim` (those welcomed
    /// with another number of sensors are let go).
    pub fn hand_waiting_to(&mut self, sim: &mut Sim, status: &mut Status) {
        let (n, rays) = (sim.robots.len(), sim.world().robot_params().rays);
        for i in 0..n.min(self.waiting.len()) {
            let Some(link) = self.waiting[i].take() else {
                continue;
            };
            if link.sensors != rays {
                let line = format!(
                    "robot {i}: remote controller `{}` was welcomed with {} sensors but the robots now have {rays} rays; let go",
                    link.client(),
                    link.sensors
                );
                self.tell(line, status);
                continue;
            }
            drive_remotely(sim, i, link);
        }
    }

    /// The run ends: its connected remote controllers wait for the next start.
    pub fn keep_from(&mut self, mut sim: Sim) {
        for (i, driver) in sim.take_drivers().0.into_iter().enumerate() {
            if let Brain::Remote(mut link) = driver.brain
                && link.is_connected()
            {
                link.detach();
                self.wait_with(i, link);
            }
        }
    }

    /// Says once, per robot, that its remote controller went away.
    pub fn report_faults(&mut self, sim: &mut Sim, status: &mut Status) {
        let mut lines = Vec::new();
        for (i, driver) in sim.drivers_mut().iter_mut().enumerate() {
            if let Some(link) = driver.brain.remote_mut()
                && let Some(f) = link.take_new_fault()
            {
                lines.push(format!(
                    "robot {i}: remote controller `{}` {} at iteration {} ({}); the robot stops. Give it a controller (Drive locally, a new connection) or Reset.",
                    link.client(),
                    f.kind,
                    f.iteration,
                    f.message
                ));
            }
        }
        for line in lines {
            self.tell(line, status);
        }
    }
}

/// Robot `i` of `sim` is driven by `link` from now on: its local controller is set aside, a
/// previous remote controller let go.
fn drive_remotely(sim: &mut Sim, i: usize, link: Box<RemoteLink>) {
    let Some(driver) = sim.drivers_mut().get_mut(i) else {
        return;
    };
    let old = std::mem::replace(&mut driver.brain, Brain::Remote(link));
    if let Brain::Conar(c) = old
        && driver.local.is_none()
    {
        driver.local = Some(c);
    }
    sim.restart_robot(i);
}
