//! Watching one replicate of an experiment script in the live view.
//!
//! The batch runner (`sinar run`) runs every replicate in parallel without pictures; here the
//! phases of replicate 0 run one after another with the same controllers, in the sessions the
//! lab's [`ScriptPlan`] builds for the runner: the same seeds, environments, start poses and
//! per-phase controller overrides. In a phase with `robots = 1` and several controllers the
//! runner trains each controller in its own world; the live view follows the first of those
//! worlds, controller 0's.

use crate::sim::{Brain, Driver, Drivers, Sim};
use sinar_script::plan::ScriptPlan;
use sinar_script::script::Script;
use sinar_session::Session;
use sinar_world::Environment;
use std::path::Path;

/// A loaded script and where the live run is in it.
pub struct ScriptRun {
    /// The script.
    pub script: Script,
    /// The phase shown (from 0).
    pub phase: usize,
    plan: ScriptPlan,
}

const REPLICATE: usize = 0;

impl ScriptRun {
    /// Loads a script, its environments and the controller parameters of every phase.
    pub fn load(path: &Path, environments_dir: &Path) -> Result<Self, String> {
        let script = Script::load(path).map_err(|e| e.to_string())?;
        let plan = ScriptPlan::new(&script, environments_dir).map_err(|e| e.to_string())?;
        Ok(Self {
            script,
            phase: 0,
            plan,
        })
    }

    /// The environment of `phase`.
    pub fn environment(&self, phase: usize) -> &Environment {
        self.plan.environment(phase)
    }

    /// The robots shown in a phase: those of its first world.
    fn shown(&self, phase: usize) -> Vec<usize> {
        self.plan.groups(phase).swap_remove(0)
    }

    fn brain(&self, phase: usize, robot: usize) -> Result<Brain, String> {
        self.plan
            .new_controller(phase, REPLICATE, robot)
            .map(|c| Brain::Conar(Box::new(c)))
            .map_err(|e| e.to_string())
    }

    /// The session of `phase` with `drivers`, or why it cannot be built.
    fn session(&self, phase: usize, drivers: Drivers) -> Result<Session<Drivers>, String> {
        let name = &self.script.phases[phase].name;
        self.plan
            .session(phase, REPLICATE, &self.shown(phase), drivers)
            .map_err(|e| format!("phase `{name}`: {e}"))
    }

    fn limit(&self, phase: usize) -> u64 {
        self.plan.first_iteration(phase) + self.script.phases[phase].iterations
    }

    /// The live run of one phase (phase 0 at the start).
    pub fn build_phase(&mut self, phase: usize) -> Result<Sim, String> {
        self.phase = phase;
        let drivers = self
            .shown(phase)
            .into_iter()
            .map(|robot| self.brain(phase, robot).map(Driver::new))
            .collect::<Result<Vec<_>, _>>()?;
        let mut sim = Sim::from_session(self.session(phase, Drivers(drivers))?);
        sim.limit = Some(self.limit(phase));
        Ok(sim)
    }

    /// Moves the run on to the next phase: same controllers with the phase's parameters, new
    /// ones for robots the last phase did not have.
    pub fn next_phase(&mut self, sim: &mut Sim) -> Result<(), String> {
        let next = self.phase + 1;
        let shown = self.shown(next);
        let name = &self.script.phases[next].name;
        // Everything that can fail comes before the drivers leave the running session.
        let world = self
            .plan
            .world(next, REPLICATE, &shown)
            .map_err(|e| format!("phase `{name}`: {e}"))?;
        let extra = shown[sim.drivers().len().min(shown.len())..]
            .iter()
            .map(|&robot| self.brain(next, robot).map(Driver::new))
            .collect::<Result<Vec<_>, _>>()?;
        for driver in sim.drivers_mut() {
            if let Some(c) = driver.brain.conar_mut() {
                c.set_params(self.plan.params(next).clone())
                    .map_err(|e| e.to_string())?;
            }
        }
        let mut drivers = sim.take_drivers();
        drivers.0.extend(extra);
        drivers.0.truncate(shown.len());
        let session = Session::with_world(world, drivers)
            .and_then(|s| s.numbered(self.plan.first_iteration(next), shown))
            .map_err(|e| format!("phase `{name}`: {e}"))?;
        sim.replace_session(session);
        sim.limit = Some(self.limit(next));
        self.phase = next;
        Ok(())
    }
}
