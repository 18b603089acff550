//! A script resolved once for running: every phase's environment loaded and its start poses
//! checked, every phase's controller parameters merged and checked against the robots, and the
//! sessions of a replicate built from them (worlds, poses and seeds as the thesis's runs use
//! them). The batch runner and the desktop app's script view both take their sessions from here.

use crate::script::{Script, ScriptError};
use conar::{Conar, ConarError, ConarParams};
use sensorimotor::ControllerGroup;
use sinar_session::{Seeds, Session, SessionError};
use sinar_world::{Environment, Pose, World, WorldError};
use std::path::Path;

/// Why a script cannot be run.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// A phase's environment file could not be found.
    #[error(transparent)]
    Script(#[from] ScriptError),
    /// A phase's environment file could not be loaded.
    #[error("{path}: {message}")]
    Environment {
        /// The environment file.
        path: String,
        /// What is wrong with it.
        message: String,
    },
    /// A phase's controller parameters are refused, or read another number of sensors than
    /// the environment's robots have rays.
    #[error("{script}: phase `{phase}`: controller parameters: {message}")]
    Params {
        /// The script file.
        script: String,
        /// The phase's name.
        phase: String,
        /// What is wrong with the parameters.
        message: String,
    },
    /// A phase names a start pose its environment does not have.
    #[error("{script}: phase `{phase}`: start pose `{pose}` is not in {environment}")]
    NoSuchPose {
        /// The script file.
        script: String,
        /// The phase's name.
        phase: String,
        /// The start pose's name.
        pose: String,
        /// The environment file.
        environment: String,
    },
}

/// A script with every phase's environment and controller parameters, validated.
#[derive(Clone, Debug)]
pub struct ScriptPlan {
    script: Script,
    environments: Vec<Environment>,
    params: Vec<ConarParams>,
}

impl ScriptPlan {
    /// Loads and checks every phase of `script`; environment files are looked for next to the
    /// script first, then in `environments_dir`.
    pub fn new(script: &Script, environments_dir: &Path) -> Result<Self, PlanError> {
        let mut environments = Vec::new();
        let mut params = Vec::new();
        let base = ConarParams::with_readings(script.variant, script.readings);
        let source = script.source.display().to_string();
        for (index, phase) in script.phases.iter().enumerate() {
            let path = script.resolve_environment(index, environments_dir)?;
            let env = Environment::load_with_readings(&path, script.readings).map_err(|e| {
                PlanError::Environment {
                    path: path.display().to_string(),
                    message: e.to_string(),
                }
            })?;
            for pose in &phase.start_poses {
                if env.start_pose(pose).is_none() {
                    return Err(PlanError::NoSuchPose {
                        script: source.clone(),
                        phase: phase.name.clone(),
                        pose: pose.clone(),
                        environment: path.display().to_string(),
                    });
                }
            }
            let p = base
                .with_overrides(&script.controller_overrides(index), "", &source)
                .map_err(|e| PlanError::Params {
                    script: source.clone(),
                    phase: phase.name.clone(),
                    message: e.to_string(),
                })?;
            if p.sensors != env.robot_params().rays {
                return Err(PlanError::Params {
                    script: source.clone(),
                    phase: phase.name.clone(),
                    message: format!(
                        "the controller reads {} sensors but the robots of {} have {} rays",
                        p.sensors,
                        path.display(),
                        env.robot_params().rays
                    ),
                });
            }
            environments.push(env);
            params.push(p);
        }
        Ok(Self {
            script: script.clone(),
            environments,
            params,
        })
    }

    /// The script the plan was made from.
    pub fn script(&self) -> &Script {
        &self.script
    }

    /// The environment of phase `phase`, loaded with the script's readings.
    pub fn environment(&self, phase: usize) -> &Environment {
        &self.environments[phase]
    }

    /// The controller parameters of a phase: the variant's, with the script's and the phase's
    /// overrides.
    pub fn params(&self, phase: usize) -> &ConarParams {
        &self.params[phase]
    }

    /// Controllers of a replicate: as many as the largest phase has robots.
    pub fn controllers(&self) -> usize {
        self.script.controllers()
    }

    /// The seeds of replicate `replicate`, derived from the script's seed.
    pub fn seeds(&self, replicate: usize) -> Seeds {
        Seeds::new(self.script.seed, replicate)
    }

    /// A new controller for robot `robot` of `replicate`, with phase `phase`'s parameters.
    pub fn new_controller(
        &self,
        phase: usize,
        replicate: usize,
        robot: usize,
    ) -> Result<Conar, ConarError> {
        Conar::new(
            self.params[phase].clone(),
            self.seeds(replicate).controller(robot),
        )
    }

    /// Which controllers share a world in a phase: with `robots = 1` each trains alone in a
    /// world of its own (one after the other), otherwise all share one.
    pub fn groups(&self, phase: usize) -> Vec<Vec<usize>> {
        let controllers = self.controllers();
        if self.script.phases[phase].robots == 1 {
            (0..controllers).map(|i| vec![i]).collect()
        } else {
            vec![(0..controllers).collect()]
        }
    }

    /// Iterations of a run before phase `phase` (iterations count on across phases).
    pub fn first_iteration(&self, phase: usize) -> u64 {
        self.script.phases[..phase]
            .iter()
            .map(|p| p.iterations)
            .sum()
    }

    /// The world of phase `phase` of `replicate` with the run's robots `group` (one of
    /// [`ScriptPlan::groups`]) at the poses the script assigns them.
    pub fn world(
        &self,
        phase: usize,
        replicate: usize,
        group: &[usize],
    ) -> Result<World, WorldError> {
        let p = &self.script.phases[phase];
        let env = &self.environments[phase];
        let poses: Vec<Pose> = group
            .iter()
            .enumerate()
            .map(|(slot, &robot)| {
                let assigned = if p.robots == 1 { robot } else { slot };
                let name = self.script.start_pose(phase, replicate, assigned);
                env.start_pose(name).expect("poses were checked")
            })
            .collect();
        World::new(env, &poses, self.seeds(replicate).world(&p.name, group[0]))
    }

    /// The session of that world ([`ScriptPlan::world`]) with `controllers` driving the robots
    /// of `group`, its iterations and robots numbered run-wide.
    pub fn session<C: ControllerGroup>(
        &self,
        phase: usize,
        replicate: usize,
        group: &[usize],
        controllers: C,
    ) -> Result<Session<C>, SessionError> {
        Session::with_world(self.world(phase, replicate, group)?, controllers)?
            .numbered(self.first_iteration(phase), group.to_vec())
    }
}
