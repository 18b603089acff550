//! Watching one replicate of an experiment script in the live view.
//!
//! The batch runner (`sinar run`) runs every replicate in parallel without pictures; here the
//! phases of replicate 0 run one after another with the same controllers, as the runner does:
//! the same seeds, environments, start poses and per-phase controller overrides.
//! In a phase with `robots = 1` and several controllers the runner trains each controller in its
//! own world; the live view follows controller 0 only.

use crate::sim::{Brain, Sim};
use conar::{Conar, ConarParams};
use sinar_lab::runner::variant_of;
use sinar_lab::script::Script;
use sinar_world::{Environment, Pose, World};
use std::path::Path;

/// A loaded script and where the live run is in it.
pub struct ScriptRun {
    pub script: Script,
    pub phase: usize,
    environments: Vec<Environment>,
    params: Vec<ConarParams>,
}

const REPLICATE: usize = 0;

impl ScriptRun {
    /// Loads a script, its environments and the controller parameters of every phase.
    pub fn load(path: &Path, environments_dir: &Path) -> Result<Self, String> {
        let script = Script::load(path).map_err(|e| e.to_string())?;
        let base = ConarParams::for_variant(variant_of(&script));
        let source = script.source.display().to_string();
        let mut environments = Vec::new();
        let mut params = Vec::new();
        for index in 0..script.phases.len() {
            let file = script
                .resolve_environment(index, environments_dir)
                .map_err(|e| e.to_string())?;
            environments.push(Environment::load(&file).map_err(|e| e.to_string())?);
            params.push(
                base.with_overrides(&script.controller_overrides(index), "", &source)
                    .map_err(|e| e.to_string())?,
            );
        }
        Ok(Self {
            script,
            phase: 0,
            environments,
            params,
        })
    }

    pub fn environment(&self, phase: usize) -> &Environment {
        &self.environments[phase]
    }

    /// Robots shown in a phase: all of them when they share a world, else controller 0.
    fn robots_in(&self, phase: usize) -> usize {
        self.script.phases[phase].robots.max(1)
    }

    fn world_for(&self, phase: usize) -> Result<World, String> {
        let p = &self.script.phases[phase];
        let env = &self.environments[phase];
        let poses = (0..self.robots_in(phase))
            .map(|slot| {
                let name = self.script.start_pose(phase, REPLICATE, slot);
                env.start_pose(name)
                    .ok_or_else(|| format!("phase `{}`: no start pose `{name}`", p.name))
            })
            .collect::<Result<Vec<Pose>, String>>()?;
        let stream = format!("world/{}/0", p.name);
        World::new(env, &poses, self.script.seed_for(REPLICATE, &stream))
            .map_err(|e| format!("phase `{}`: {e}", p.name))
    }

    fn brain(&self, phase: usize, index: usize) -> Result<Brain, String> {
        Conar::new(
            self.params[phase].clone(),
            self.script
                .seed_for(REPLICATE, &format!("controller/{index}")),
        )
        .map(|c| Brain::Conar(Box::new(c)))
        .map_err(|e| e.to_string())
    }

    fn offset(&self, phase: usize) -> u64 {
        self.script.phases[..phase]
            .iter()
            .map(|p| p.iterations)
            .sum()
    }

    /// The live run of one phase (phase 0 at the start).
    pub fn build_phase(&mut self, phase: usize) -> Result<Sim, String> {
        self.phase = phase;
        let world = self.world_for(phase)?;
        let brains = (0..self.robots_in(phase))
            .map(|i| self.brain(phase, i))
            .collect::<Result<Vec<_>, _>>()?;
        let env = &self.environments[phase];
        let poses: Vec<Pose> = world.robots().iter().map(|r| r.pose).collect();
        let p = &self.script.phases[phase];
        let stream = format!("world/{}/0", p.name);
        let mut sim = Sim::new(
            env,
            &poses,
            brains,
            self.script.seed_for(REPLICATE, &stream),
        )?;
        sim.iteration_offset = self.offset(phase);
        sim.limit = Some(self.offset(phase) + p.iterations);
        Ok(sim)
    }

    /// Moves the run on to the next phase: same controllers with the phase's parameters.
    pub fn next_phase(&mut self, sim: &mut Sim) -> Result<(), String> {
        let next = self.phase + 1;
        let world = self.world_for(next)?;
        for r in &mut sim.robots {
            if let Some(c) = r.brain.conar_mut() {
                c.set_params(self.params[next].clone())
                    .map_err(|e| e.to_string())?;
            }
        }
        let extra = (sim.robots.len()..self.robots_in(next))
            .map(|i| self.brain(next, i))
            .collect::<Result<Vec<_>, _>>()?;
        let offset = self.offset(next);
        sim.replace_world(world, extra, offset);
        sim.limit = Some(offset + self.script.phases[next].iterations);
        self.phase = next;
        Ok(())
    }
}
