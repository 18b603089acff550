//! The whole controller: one iteration of reasoning, learning and innate behaviour.

use crate::actuator::ActuatorNetwork;
use crate::association::{AssociationRepertoire, update_repulsion_activity};
use crate::colour::ColourIdentifier;
use crate::derived::Derived;
pub use crate::diagnostics::Diagnostics;
use crate::diagnostics::ExtensionCounts;
use crate::evolution::EvolvedControl;
use crate::innate::{innate_neuron, reflex_side, reflex_with_extra};
use crate::memory::DeclarativeMemory;
use crate::monotony::{MonotonyDetector, recover_beta};
use crate::params::{
    ActuatorLearningInputs, ActuatorLearningOutputs, ConarParams, ContactLearning, InitialBeta,
    MirroredContacts, MirroredPattern, ProximityInputs, SensorGroups,
};
use crate::per_column::PerColumn;
use crate::proximity::ProximityIdentifier;
use crate::reasoning_control::{ReasoningControl, strongly_active, weakly_active};
use crate::wiring::ColumnWiring;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sensorimotor::{Command, Contact, ContactKind, Controller, SensorFrame};
use serde::{Deserialize, Serialize};

/// Why a controller could not be built or could not use a frame.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ConarError {
    /// [`ConarParams::validate`] refused the parameters; its message.
    #[error("invalid parameters: {0}")]
    Params(String),
    /// The frame has not as many distance and colour readings as the controller has sensors.
    #[error("frame has {got} sensors but the controller was built for {expected}")]
    SensorCount {
        /// The controller's `sensors`.
        expected: usize,
        /// The frame's shorter list of readings (distances or colours).
        got: usize,
    },
    /// The frame is otherwise malformed (a contact sensor out of range); what is wrong.
    #[error("frame is malformed: {0}")]
    Frame(String),
    /// A parameter change would alter the network's shape; the parameter's path.
    #[error("parameter `{0}` fixes the network's shape and cannot change after construction")]
    Structural(&'static str),
}

/// Which repertoires send their outputs on (appendix B.3: PI, CI, RR and AR "can be disabled in
/// real time (so that it outputs null (zero))"). Learning continues inside a silenced repertoire.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct OutputSwitches {
    /// PI's outputs reach AR and RR.
    pub proximity: bool,
    /// CI's outputs reach AR and RR.
    pub color: bool,
    /// AR's outputs reach the actuator.
    pub attraction: bool,
    /// RR's outputs reach the actuator.
    pub repulsion: bool,
}

impl Default for OutputSwitches {
    fn default() -> Self {
        Self {
            proximity: true,
            color: true,
            attraction: true,
            repulsion: true,
        }
    }
}

/// What the last learning event was, for views and logs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum LearningEvent {
    /// A contact at `sensor` taught column `column`; `pi_neuron`/`ci_neuron` are the neurons
    /// that learned (None when the repertoire did not learn), `reflex_deg` the turn it fired.
    Contact {
        /// The frame's iteration.
        iteration: u64,
        /// Whether the contact was attractive (AR learned) or repulsive (RR learned).
        kind: ContactKind,
        /// The contact sensor that detected it.
        sensor: usize,
        /// The column the contact taught.
        column: usize,
        /// The PI neuron that learned, if any.
        pi_neuron: Option<usize>,
        /// The CI neuron that learned, if any.
        ci_neuron: Option<usize>,
        /// The reflex's direction adjustment, degrees, counter-clockwise positive.
        reflex_deg: f64,
    },
    /// A monotony punished `punished_columns` RR neurons (and their PI columns).
    Monotony {
        /// The frame's iteration.
        iteration: u64,
        /// Number of RR neurons punished.
        punished_columns: usize,
        /// λ(n+1), grown after the monotony.
        lambda_after: f64,
    },
}

/// CONAR: the hierarchical neural controller of the thesis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Conar {
    params: ConarParams,
    pi_wiring: ColumnWiring,
    ci_wiring: ColumnWiring,
    pi: ProximityIdentifier,
    ci: ColourIdentifier,
    ar: AssociationRepertoire,
    rr: AssociationRepertoire,
    /// e_k of RR neurons, eq. (21).
    rr_activity: Vec<f64>,
    actuator: ActuatorNetwork,
    monotony: MonotonyDetector,
    control: ReasoningControl,
    /// The evolved reasoning control's population and per-column Θ_k, ϕ_k (an extension; absent
    /// unless it is on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    evolved_control: Option<EvolvedControl>,
    /// The declarative memory of monotony detection (an extension; absent unless it is on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    memory: Option<DeclarativeMemory>,
    /// β(n) of RR: β(0) until the first punishment, β1 right after one, then back to β0.
    rr_beta: f64,
    /// Whether RR has been punished: from then on β(n) returns to β0 (with β(0) = β0 it always
    /// does, so the flag only matters for a distinct β(0)).
    #[serde(default)]
    punished_once: bool,
    switches: OutputSwitches,
    rng: ChaCha8Rng,
    steps: u64,
    /// The direction the network itself proposed in the last step (eq. 7).
    learned_direction: f64,
    /// The direction actually sent (the reflex on a contact iteration).
    direction: f64,
    last_event: Option<LearningEvent>,
    /// The kind of the last iteration's contact, if it had one (a run of consecutive contacts
    /// learns only at its first iteration under `contact.learning = "first_iteration"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    previous_contact: Option<ContactKind>,
    diagnostics: Diagnostics,
    /// Scratch: every column's input vector.
    pi_inputs: Vec<f64>,
    ci_inputs: Vec<f64>,
    /// The colour readings (as bits) that `ci_inputs` was gathered from: colours change only
    /// when a ray's object does, and an unchanged frame needs no new gathering. Empty until the
    /// first step (and after loading a state).
    #[serde(skip)]
    gathered_colours: Derived<Vec<u64>>,
    /// Zero outputs fed downstream by a silenced PI.
    zeros: Vec<f64>,
    /// Eq. (14)'s x_i when they are not the outputs after learning: AR's q then RR's q.
    #[serde(skip)]
    actuator_inputs: Derived<Vec<f64>>,
    /// Whether each PI column's winner is proud, for the firing diagnostics.
    #[serde(skip)]
    proud_winner: Derived<Vec<bool>>,
    /// Scratch: a field of readings reflected left to right, for symmetric learning.
    #[serde(skip)]
    mirrored: Derived<Vec<f64>>,
}

/// The random stream the extensions' generators are seeded from, apart from the controller's
/// own (so that switching an extension on does not move the reflexes' random extras).
const EXTENSION_STREAM: u64 = 0x0e7e_0510;

impl Conar {
    /// Builds a controller: draws the wiring and the initial weights from `seed`.
    pub fn new(params: ConarParams, seed: u64) -> Result<Self, ConarError> {
        params.validate().map_err(ConarError::Params)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (m, q, l) = (params.sensors, params.columns, params.neurons_per_column);
        let w = &params.wiring;
        let own_inputs = w.groups == SensorGroups::PerNeuron;
        let groups = if own_inputs { l } else { 1 };
        let draw = |rng: &mut ChaCha8Rng| {
            ColumnWiring::draw_groups(m, q, w.sensors_per_column, w.spread, groups, rng)
        };
        let pi_wiring = draw(&mut rng);
        let ci_wiring = if w.shared_between_pi_and_ci {
            pi_wiring.clone()
        } else {
            draw(&mut rng)
        };
        let g = pi_wiring.per_column();
        let pi = ProximityIdentifier::new(q, l, g, own_inputs, &params.proximity, &mut rng);
        let ci = ColourIdentifier::new(q, l, g, own_inputs, &params.colour, &mut rng);
        let ar = AssociationRepertoire::new(q, l, &params.attraction, &mut rng);
        let rr = AssociationRepertoire::new(q, l, &params.repulsion, &mut rng);
        let actuator = ActuatorNetwork::new(2 * q, &params.actuator, &mut rng);
        let mut conar = Self {
            rr_activity: vec![params.repulsion_activity.initial; q],
            monotony: MonotonyDetector::new(&params.monotony),
            control: ReasoningControl::new(&params.reasoning_control),
            evolved_control: None,
            memory: None,
            rr_beta: match params.repulsion.initial_beta {
                InitialBeta::Beta0 => params.repulsion.beta,
                InitialBeta::Value { value } => value,
            },
            punished_once: false,
            switches: OutputSwitches::default(),
            rng,
            steps: 0,
            learned_direction: 0.0,
            direction: 0.0,
            last_event: None,
            previous_contact: None,
            diagnostics: Diagnostics::new(q),
            pi_inputs: vec![0.0; q * groups * g],
            ci_inputs: vec![0.0; q * groups * g],
            gathered_colours: Derived(Vec::with_capacity(m)),
            zeros: vec![0.0; q],
            actuator_inputs: Derived(vec![0.0; 2 * q]),
            proud_winner: Derived(vec![false; q]),
            mirrored: Derived(vec![0.0; m]),
            pi_wiring,
            ci_wiring,
            pi,
            ci,
            ar,
            rr,
            actuator,
            params,
        };
        conar.start_extensions();
        Ok(conar)
    }

    /// Creates the state of each extension that is on and has none, and drops that of each
    /// extension that is off.
    fn start_extensions(&mut self) {
        let p = &self.params;
        let x = &p.extensions;
        if !x.evolved_control.enabled {
            self.evolved_control = None;
        } else if self.evolved_control.is_none() {
            let mut stream = self.rng.clone();
            stream.set_stream(EXTENSION_STREAM);
            self.evolved_control = Some(EvolvedControl::new(
                p.columns,
                &p.reasoning_control,
                &x.evolved_control,
                stream.random(),
            ));
        }
        if !x.monotony_memory.enabled {
            self.memory = None;
        } else if self.memory.is_none() {
            let units = x.monotony_memory.units(p.sensors);
            self.memory = Some(DeclarativeMemory::new(units, &x.monotony_memory));
        }
        if x.any() && self.diagnostics.extensions.is_none() {
            self.diagnostics.extensions = Some(ExtensionCounts::default());
        }
    }

    fn extension_counts(&mut self) -> &mut ExtensionCounts {
        self.diagnostics
            .extensions
            .get_or_insert_with(ExtensionCounts::default)
    }

    /// One iteration: reasoning, then the contact's learning events and reflex, or the monotony
    /// check; then the PI reasoning control every `period` iterations. Allocation-free.
    pub fn try_step(&mut self, frame: &SensorFrame) -> Result<Command, ConarError> {
        self.check(frame)?;
        self.steps += 1;
        self.diagnostics.iterations += 1;
        if self.punished_once || self.params.repulsion.initial_beta == InitialBeta::Beta0 {
            self.rr_beta = recover_beta(
                self.rr_beta,
                self.params.repulsion.beta,
                &self.params.punishment,
            );
        }
        self.gather_distances(&frame.distances);
        self.gather_colours(&frame.colours);
        self.reason(true);
        self.learned_direction = self.actuator.direction();
        self.observe_evolved_control();
        let mut command = Command::turn(self.learned_direction);
        let previous_contact = self.previous_contact.take();
        match frame.contact {
            Some(Contact {
                kind,
                sensor: Some(sensor),
            }) => {
                self.count_contact(kind);
                self.monotony.contact();
                if let Some(memory) = &mut self.memory {
                    memory.contact();
                }
                let once = self.params.contact.learning == ContactLearning::FirstIteration;
                if once {
                    self.previous_contact = Some(kind);
                }
                let continued = once && previous_contact == Some(kind);
                command.direction_deg = if continued {
                    self.diagnostics.contacts_without_learning += 1;
                    let innate_turn = self.drive_innate(kind, sensor);
                    self.reflex(kind, sensor, innate_turn)
                } else {
                    self.learn_from_contact(kind, sensor, frame)
                };
            }
            Some(Contact { sensor: None, .. }) => {
                self.diagnostics.rear_contacts += 1;
                if self.params.monotony.rear_contacts_reset {
                    self.monotony.contact();
                    if let Some(memory) = &mut self.memory {
                        memory.contact();
                    }
                } else {
                    command.monotony = self.check_monotony(frame);
                }
            }
            None => command.monotony = self.check_monotony(frame),
        }
        if self
            .steps
            .is_multiple_of(u64::from(self.params.reasoning_control.period))
        {
            self.control_period();
        }
        self.diagnostics
            .actuator_saturation
            .record_if_due(self.steps, &self.actuator);
        self.direction = command.direction_deg;
        Ok(command)
    }

    /// Every `reasoning_control.period` iterations: the PI Reasoning Control, if enabled,
    /// updates ϕ and Θ from the PI outputs as they stand now (eqs. 22-25, ch. 5); ψ, v and the
    /// outputs are recorded for the diagnostics either way.
    fn control_period(&mut self) {
        let rc = &self.params.reasoning_control;
        let outputs = if self.switches.proximity {
            self.pi.outputs()
        } else {
            &self.zeros
        };
        let (psi, v) = if rc.enabled {
            let branch = self.control.classify(outputs, rc);
            match &mut self.evolved_control {
                Some(evolved) => {
                    if evolved.update(branch, rc) {
                        let counts = self.diagnostics.extensions.get_or_insert_default();
                        counts.evaluations += 1;
                    }
                }
                None => self.control.apply(branch, rc),
            }
            self.diagnostics.control_branches[branch.index()] += 1;
            (self.control.psi, self.control.v)
        } else {
            (
                strongly_active(outputs, rc.y_a),
                weakly_active(outputs, rc.y_b),
            )
        };
        self.diagnostics.pi_activity.record(outputs, psi, v);
    }

    /// The evolved control's evaluation sees the iteration's direction adjustment (eq. 7).
    fn observe_evolved_control(&mut self) {
        let Some(evolved) = &mut self.evolved_control else {
            return;
        };
        let params = &self.params.extensions.evolved_control;
        if evolved.observe(self.learned_direction, self.steps, params) {
            self.extension_counts().generations += 1;
        }
    }

    /// PI's input vectors from the distance readings.
    fn gather_distances(&mut self, distances: &[f64]) {
        let inputs = self.params.proximity.inputs;
        gather_proximity_inputs(&self.pi_wiring, distances, inputs, &mut self.pi_inputs);
    }

    /// PI's and CI's input vectors from the frame reflected left to right: ray i reads what
    /// ray m − 1 − i read.
    fn gather_mirrored(&mut self, frame: &SensorFrame) {
        let inputs = self.params.proximity.inputs;
        let mirrored = &mut self.mirrored.0;
        mirrored.clear();
        mirrored.extend(frame.distances.iter().rev());
        gather_proximity_inputs(&self.pi_wiring, mirrored, inputs, &mut self.pi_inputs);
        mirrored.clear();
        mirrored.extend(frame.colours.iter().rev());
        self.ci_wiring.gather(mirrored, &mut self.ci_inputs);
        // The colour inputs no longer come from the readings last gathered.
        self.gathered_colours.0.clear();
    }

    /// CI's input vectors from the colour readings, unless they are the readings they were
    /// last gathered from.
    fn gather_colours(&mut self, colours: &[f64]) {
        let last = &mut self.gathered_colours.0;
        let same = last.len() == colours.len()
            && last
                .iter()
                .zip(colours)
                .fold(true, |same, (&bits, c)| same & (bits == c.to_bits()));
        if !same {
            self.ci_wiring.gather(colours, &mut self.ci_inputs);
            last.clear();
            last.extend(colours.iter().map(|c| c.to_bits()));
        }
    }

    fn check(&self, frame: &SensorFrame) -> Result<(), ConarError> {
        let expected = self.params.sensors;
        if frame.distances.len() != expected || frame.colours.len() != expected {
            return Err(ConarError::SensorCount {
                expected,
                got: frame.distances.len().min(frame.colours.len()),
            });
        }
        if let Some(Contact {
            sensor: Some(sensor),
            ..
        }) = frame.contact
            && sensor >= expected
        {
            return Err(ConarError::Frame(format!(
                "contact sensor {sensor} does not exist ({expected} sensors)"
            )));
        }
        Ok(())
    }

    /// Reasoning of every repertoire on the gathered inputs (eqs. 1-7, 15-17, 21).
    /// `new_iteration` applies the once-per-iteration updates of the degrees of activity.
    fn reason(&mut self, new_iteration: bool) {
        let (acceptance, dispersion) = match &self.evolved_control {
            Some(evolved) => (
                PerColumn::Each(&evolved.acceptance),
                PerColumn::Each(&evolved.dispersion),
            ),
            None => {
                let (acceptance, dispersion) = self.pi_acceptance_and_dispersion();
                (PerColumn::All(acceptance), PerColumn::All(dispersion))
            }
        };
        let p = &self.params;
        self.pi.reason_per_column(
            &self.pi_inputs,
            &p.proximity,
            acceptance,
            dispersion,
            new_iteration,
        );
        self.ci.reason(&self.ci_inputs);
        let pi_out = self.switches.proximity.then(|| self.pi.outputs());
        let ci_out = self.switches.color.then(|| self.ci.winners());
        self.ar
            .reason(pi_out, ci_out, p.attraction.alpha, p.attraction.beta);
        self.rr
            .reason(pi_out, ci_out, p.repulsion.alpha, self.rr_beta);
        if !self.switches.attraction {
            self.ar.silence();
        }
        if !self.switches.repulsion {
            self.rr.silence();
        }
        if new_iteration {
            update_repulsion_activity(
                &mut self.rr_activity,
                self.rr.outputs(),
                &p.repulsion_activity,
            );
        }
        self.actuator
            .reason(self.ar.outputs(), self.rr.outputs(), p.actuator.slope);
        if new_iteration {
            self.record_firings();
        }
    }

    /// The diagnostics of an iteration's reasoning: which AR and RR neurons fired, and on what.
    fn record_firings(&mut self) {
        let kappa = self.params.repulsion_activity.kappa;
        let d = &mut self.diagnostics;
        if self.rr.outputs().iter().any(|&y| y > kappa) {
            d.rr_active_iterations += 1;
        }
        if self.ar.outputs().iter().any(|&y| y > kappa) {
            d.ar_active_iterations += 1;
        }
        let proud = &mut self.proud_winner.0;
        proud.clear();
        proud.extend(
            self.pi
                .winners()
                .iter()
                .enumerate()
                .map(|(k, w)| w.is_some_and(|j| self.pi.proud(k)[j])),
        );
        d.repulsion_firings.record(self.rr.outputs(), kappa, proud);
        d.attraction_firings.record(self.ar.outputs(), kappa, proud);
    }

    /// What a contact found before it taught anything: was its column's AR or RR neuron firing,
    /// and did the learned direction already turn the way the reflex will?
    fn record_contact(&mut self, kind: ContactKind, sensor: usize, column: usize) {
        let kappa = self.params.repulsion_activity.kappa;
        let side = reflex_side(kind, sensor, self.params.sensors);
        let turned = self.learned_direction * side > 1.0;
        let c = &mut self.diagnostics.contacts;
        match kind {
            ContactKind::Repulsive => {
                let recognised = self.rr.outputs()[column] > kappa;
                c.repulsive_with_rr_firing += u64::from(recognised);
                c.repulsive_with_turn_away += u64::from(turned);
                c.repulsive_recognised_without_turn +=
                    u64::from(recognised && self.learned_direction.abs() <= 1.0);
                let (right, left) = self.rr.outputs().split_at(self.params.columns / 2);
                let fires = |half: &[f64]| half.iter().any(|&y| y > kappa);
                c.repulsive_with_rr_firing_both_sides += u64::from(fires(right) && fires(left));
            }
            ContactKind::Attractive => {
                c.attractive_with_ar_firing += u64::from(self.ar.outputs()[column] > kappa);
                c.attractive_with_turn_towards += u64::from(turned);
            }
        }
    }

    /// Θ(n) and ϕ(n): the reasoning control's when it runs (the mean over the columns under
    /// the evolved control), the fixed parameters otherwise.
    fn pi_acceptance_and_dispersion(&self) -> (f64, f64) {
        if let Some(evolved) = &self.evolved_control {
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            (mean(&evolved.acceptance), mean(&evolved.dispersion))
        } else if self.params.reasoning_control.enabled {
            (self.control.acceptance, self.control.dispersion)
        } else {
            (
                self.params.proximity.acceptance_reasoning,
                self.params.proximity.dispersion,
            )
        }
    }

    /// A contact's learning events and the reflex it fires; with symmetric learning, also the
    /// learning events of the mirrored contact.
    fn learn_from_contact(&mut self, kind: ContactKind, sensor: usize, frame: &SensorFrame) -> f64 {
        let column = self.pi_wiring.contact_column(sensor);
        self.record_contact(kind, sensor, column);
        let (pi_neuron, ci_neuron, innate_turn) = self.fire_learning_events(kind, sensor, column);
        if self.mirrors(kind) {
            self.learn_mirrored(kind, sensor, frame);
        }
        let reflex_deg = self.reflex(kind, sensor, innate_turn);
        self.last_event = Some(LearningEvent::Contact {
            iteration: frame.iteration,
            kind,
            sensor,
            column,
            pi_neuron,
            ci_neuron,
            reflex_deg,
        });
        reflex_deg
    }

    /// The learning events of a contact at `sensor` on `column`, in the order of ch. 3.5
    /// (docs/model.md section 9): CI learning (eqs. 11-12), PI learning (eqs. 8-10 or 18-20;
    /// repulsive only from ch. 4), AR or RR learning (eq. 13), recomputed outputs, and actuator
    /// learning (eq. 14) under the innate activation h(j, v). Returns the PI and CI neurons that
    /// learned and the innate turn.
    fn fire_learning_events(
        &mut self,
        kind: ContactKind,
        sensor: usize,
        column: usize,
    ) -> (Option<usize>, Option<usize>, f64) {
        if self.params.actuator.learning_outputs == ActuatorLearningOutputs::BeforeLearning {
            self.keep_outputs_for_actuator_learning();
        }
        let p = &self.params;
        let ci_learning = self.ci.learn_outcome(column, &self.ci_inputs, &p.colour);
        self.diagnostics
            .colour_learning
            .record(ci_learning.map(|(_, outcome)| outcome));
        let ci_neuron = ci_learning.map(|(neuron, _)| neuron);
        let ci_winner = ci_neuron.unwrap_or(self.ci.winners()[column]);
        let pi_learning = if kind == ContactKind::Repulsive || p.proximity.learn_from_attractive {
            self.pi.learn_outcome(column, &self.pi_inputs, &p.proximity)
        } else {
            None
        };
        self.diagnostics
            .proximity_learning
            .record(pi_learning.map(|(_, outcome)| outcome));
        let pi_neuron = pi_learning.map(|(neuron, _)| neuron);
        match kind {
            ContactKind::Attractive => self.ar.learn(column, ci_winner, p.attraction.learning_rate),
            ContactKind::Repulsive => self.rr.learn(column, ci_winner, p.repulsion.learning_rate),
        }
        self.reason(false);
        let innate_turn = self.drive_innate(kind, sensor);
        let p = &self.params;
        let contact_input = match kind {
            ContactKind::Attractive => column,
            ContactKind::Repulsive => p.columns + column,
        };
        let only = match p.actuator.learning_inputs {
            ActuatorLearningInputs::All => None,
            ActuatorLearningInputs::ContactColumn | ActuatorLearningInputs::Innate => {
                Some(contact_input)
            }
        };
        let q = p.columns;
        let x = &mut self.actuator_inputs.0;
        if x.len() != 2 * q {
            *x = vec![0.0; 2 * q];
        }
        let (ar, rr) = match (p.actuator.learning_inputs, p.actuator.learning_outputs) {
            (ActuatorLearningInputs::Innate, _) => {
                x.fill(0.0);
                x[contact_input] = 1.0;
                x.split_at(q)
            }
            (_, ActuatorLearningOutputs::BeforeLearning) => x.split_at(q),
            (_, ActuatorLearningOutputs::AfterLearning) => (self.ar.outputs(), self.rr.outputs()),
        };
        self.actuator.learn(ar, rr, p.actuator.learning_rate, only);
        (pi_neuron, ci_neuron, innate_turn)
    }

    /// Whether symmetric learning mirrors a contact of this kind.
    fn mirrors(&self, kind: ContactKind) -> bool {
        let symmetric = &self.params.extensions.symmetric_learning;
        symmetric.enabled
            && (symmetric.contacts == MirroredContacts::All || kind == ContactKind::Repulsive)
    }

    /// Symmetric learning (ch. 4.5, 7.2; an extension): the learning events of a contact at the
    /// mirrored sensor m − 1 − s, on the mirrored frame or the frame as it is, then the real
    /// frame's reasoning and innate drive again, so that the step ends as the real contact left
    /// it. The frontal sensor is its own mirror image and is not mirrored.
    fn learn_mirrored(&mut self, kind: ContactKind, sensor: usize, frame: &SensorFrame) {
        let mirrored_sensor = self.params.sensors - 1 - sensor;
        if mirrored_sensor == sensor {
            self.extension_counts().frontal_contacts_not_mirrored += 1;
            return;
        }
        let reflected =
            self.params.extensions.symmetric_learning.pattern == MirroredPattern::MirroredFrame;
        if reflected {
            self.gather_mirrored(frame);
        }
        self.reason(false);
        let column = self.pi_wiring.contact_column(mirrored_sensor);
        self.fire_learning_events(kind, mirrored_sensor, column);
        self.extension_counts().symmetric_events += 1;
        if reflected {
            self.gather_distances(&frame.distances);
            self.gather_colours(&frame.colours);
        }
        self.reason(false);
        self.drive_innate(kind, sensor);
    }

    /// The innate repertoire's activation h(j, v) of the actuator for a contact at `sensor`
    /// (ch. 3.5); returns the turn it drives.
    fn drive_innate(&mut self, kind: ContactKind, sensor: usize) -> f64 {
        let p = &self.params;
        let v = innate_neuron(kind, sensor, p.sensors, p.actuator.neurons);
        let sigma = p.actuator.innate_sigma_fraction * p.actuator.neurons as f64;
        self.actuator.drive_innate(v, sigma)
    }

    /// The reflex turn of a contact: the innate turn, with ch. 4.5's random extra of up to 50°
    /// away from the contact's side.
    fn reflex(&mut self, kind: ContactKind, sensor: usize, innate_turn: f64) -> f64 {
        let p = &self.params;
        if p.reflex.random_extra {
            let unit: f64 = self.rng.random();
            reflex_with_extra(
                innate_turn,
                reflex_side(kind, sensor, p.sensors),
                unit,
                p.reflex.random_extra_max_deg,
            )
        } else {
            innate_turn
        }
    }

    /// Keeps the iteration's AR and RR outputs, before the contact's learning changes them, as
    /// eq. (14)'s inputs (`actuator.learning_outputs = "before_learning"`).
    fn keep_outputs_for_actuator_learning(&mut self) {
        let q = self.params.columns;
        let x = &mut self.actuator_inputs.0;
        if x.len() != 2 * q {
            *x = vec![0.0; 2 * q];
        }
        x[..q].copy_from_slice(self.ar.outputs());
        x[q..].copy_from_slice(self.rr.outputs());
    }

    fn count_contact(&mut self, kind: ContactKind) {
        match kind {
            ContactKind::Attractive => self.diagnostics.attractive_contacts += 1,
            ContactKind::Repulsive => self.diagnostics.repulsive_contacts += 1,
        }
    }

    /// Ch. 4.2: an iteration without contact; on a monotony, punish (ch. 4.6). The timer λ
    /// detects it, or the declarative memory (an extension), or either.
    fn check_monotony(&mut self, frame: &SensorFrame) -> bool {
        if !self.params.monotony.enabled {
            return false;
        }
        let by_memory = self.look_with_memory(frame);
        let memory = &self.params.extensions.monotony_memory;
        let timer_runs = !memory.enabled || memory.keep_timer;
        let by_timer = timer_runs && self.monotony.tick(&self.params.monotony);
        if !by_memory && !by_timer {
            return false;
        }
        if let Some(counts) = &mut self.diagnostics.extensions {
            counts.monotonies_by_memory += u64::from(by_memory);
            counts.monotonies_by_timer += u64::from(by_timer);
        }
        // A monotony restarts both counts, whichever found it.
        if by_memory {
            self.monotony.contact();
        }
        if let Some(memory) = &mut self.memory {
            memory.contact();
        }
        let punished_columns = self.punish();
        self.diagnostics.monotonies += 1;
        self.last_event = Some(LearningEvent::Monotony {
            iteration: frame.iteration,
            punished_columns,
            lambda_after: self.monotony.lambda(),
        });
        true
    }

    /// Every `period` iterations, the declarative memory looks at the frame; returns whether it
    /// found a cycle.
    fn look_with_memory(&mut self, frame: &SensorFrame) -> bool {
        let params = &self.params.extensions.monotony_memory;
        let Some(memory) = &mut self.memory else {
            return false;
        };
        if !self.steps.is_multiple_of(u64::from(params.period)) {
            return false;
        }
        let (look, cycle) = memory.look(&frame.distances, &frame.colours, self.steps, params);
        let counts = self.extension_counts();
        counts.memory_looks += 1;
        counts.memory_stored += u64::from(look.stored);
        counts.memory_recognitions += u64::from(look.recognised);
        counts.memory_revisits += u64::from(look.revisit);
        counts.memory_recall_moved += u64::from(look.recall_moved);
        cycle
    }

    /// Learning by punishment (ch. 4.6): for each RR neuron k with e_k > τ, eq. (22, ch. 4) on
    /// PI column k and eq. (23, ch. 4) on RR neuron k's CI weights, rate η e_k/5; then β = β1.
    /// Returns how many neurons were punished.
    fn punish(&mut self) -> usize {
        let p = &self.params.punishment;
        let mut punished = 0;
        for (k, &e) in self.rr_activity.iter().enumerate() {
            if e > p.tau {
                let rate = p.learning_rate * e / p.activity_divisor;
                self.pi.punish_column(k, rate);
                self.rr.punish(k, rate);
                punished += 1;
            }
        }
        self.rr_beta = p.beta_punished;
        self.punished_once = true;
        punished
    }

    /// Replaces the parameters between two iterations. Parameters that fix the network's shape
    /// (sensors, columns, neurons, wiring, actuator neurons) cannot change. A new λ(0) takes
    /// effect at once (the test phases of ch. 6 set λ(0) = 8000); a newly enabled reasoning
    /// control starts from ϕ̂ and Θ̂. Initial values (weights, potentials, acceptances, per-neuron
    /// learning rates, degrees of activity) were used at construction and are not re-applied.
    pub fn set_params(&mut self, params: ConarParams) -> Result<(), ConarError> {
        params.validate().map_err(ConarError::Params)?;
        let old = &self.params;
        let structural = [
            ("sensors", old.sensors != params.sensors),
            ("columns", old.columns != params.columns),
            (
                "neurons_per_column",
                old.neurons_per_column != params.neurons_per_column,
            ),
            ("wiring", old.wiring != params.wiring),
            (
                "actuator.neurons",
                old.actuator.neurons != params.actuator.neurons,
            ),
        ];
        if let Some((name, _)) = structural.iter().find(|(_, changed)| *changed) {
            return Err(ConarError::Structural(name));
        }
        if old.monotony.lambda_initial != params.monotony.lambda_initial {
            self.monotony.set_lambda(params.monotony.lambda_initial);
        }
        if !old.reasoning_control.enabled && params.reasoning_control.enabled {
            self.control = ReasoningControl::new(&params.reasoning_control);
            self.evolved_control = None;
        }
        if old.actuator.output_weights != params.actuator.output_weights
            || old.actuator.max_turn_deg != params.actuator.max_turn_deg
        {
            self.actuator.set_directions(&params.actuator);
        }
        if self.rr_beta < params.repulsion.beta {
            self.rr_beta = params.repulsion.beta;
        }
        self.params = params;
        self.start_extensions();
        Ok(())
    }

    /// The parameters in force.
    pub fn params(&self) -> &ConarParams {
        &self.params
    }

    /// Which repertoires' outputs are on.
    pub fn switches(&self) -> OutputSwitches {
        self.switches
    }

    /// Silences or restores repertoires' outputs from the next iteration on.
    pub fn set_switches(&mut self, switches: OutputSwitches) {
        self.switches = switches;
    }

    /// The Proximity Identifier repertoire (PI).
    pub fn proximity(&self) -> &ProximityIdentifier {
        &self.pi
    }

    /// The Colour Identifier repertoire (CI).
    pub fn colour(&self) -> &ColourIdentifier {
        &self.ci
    }

    /// The Attraction repertoire (AR).
    pub fn attraction(&self) -> &AssociationRepertoire {
        &self.ar
    }

    /// The Repulsion repertoire (RR).
    pub fn repulsion(&self) -> &AssociationRepertoire {
        &self.rr
    }

    /// e_k of each RR neuron (eq. 21).
    pub fn repulsion_activity(&self) -> &[f64] {
        &self.rr_activity
    }

    /// The actuator network (eqs. 6, 7).
    pub fn actuator(&self) -> &ActuatorNetwork {
        &self.actuator
    }

    /// Which distance sensors each PI column reads.
    pub fn pi_wiring(&self) -> &ColumnWiring {
        &self.pi_wiring
    }

    /// Which colour sensors each CI column reads.
    pub fn ci_wiring(&self) -> &ColumnWiring {
        &self.ci_wiring
    }

    /// ϕ(n) in use.
    pub fn dispersion(&self) -> f64 {
        self.pi_acceptance_and_dispersion().1
    }

    /// Θ(n) in use.
    pub fn acceptance(&self) -> f64 {
        self.pi_acceptance_and_dispersion().0
    }

    /// The PI Reasoning Control Repertoire's state (ch. 5.2).
    pub fn reasoning_control(&self) -> &ReasoningControl {
        &self.control
    }

    /// β(n) of RR.
    pub fn repulsion_beta(&self) -> f64 {
        self.rr_beta
    }

    /// The monotony detector: λ(n) and the iterations since the last contact (ch. 4.2).
    pub fn monotony(&self) -> &MonotonyDetector {
        &self.monotony
    }

    /// The evolved reasoning control's state, when that extension is on.
    pub fn evolved_control(&self) -> Option<&EvolvedControl> {
        self.evolved_control.as_ref()
    }

    /// The declarative memory's state, when that extension is on.
    pub fn memory(&self) -> Option<&DeclarativeMemory> {
        self.memory.as_ref()
    }

    /// The last learning event (contact or monotony), if any.
    pub fn last_event(&self) -> Option<LearningEvent> {
        self.last_event
    }

    /// The running counts of the controller's mechanisms.
    pub fn diagnostics(&self) -> &Diagnostics {
        &self.diagnostics
    }

    /// The direction the network proposed in the last step (eq. 7), before any reflex.
    pub fn learned_direction(&self) -> f64 {
        self.learned_direction
    }

    /// The direction sent in the last step.
    pub fn direction(&self) -> f64 {
        self.direction
    }

    /// Iterations stepped so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}

/// PI's input vectors from a field of distance readings: x^k of eqs. (1) and (15), the readings
/// or their nearness 1 − x (`proximity.inputs`).
fn gather_proximity_inputs(
    wiring: &ColumnWiring,
    distances: &[f64],
    inputs: ProximityInputs,
    out: &mut [f64],
) {
    wiring.gather(distances, out);
    if inputs == ProximityInputs::Nearness {
        for x in out {
            *x = 1.0 - *x;
        }
    }
}

impl Controller for Conar {
    /// [`Conar::try_step`]; a frame the controller cannot use (wrong sensor count) makes it keep
    /// its heading (a zero command) rather than panic. Callers that can report errors should
    /// use `try_step`.
    fn step(&mut self, frame: &SensorFrame) -> Command {
        self.try_step(frame).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brain() -> Conar {
        Conar::new(ConarParams::default(), 0).expect("the default parameters are valid")
    }

    /// Sets a repertoire's outputs to `outputs` through eq. (5) with α = 1, β = 0: each PI
    /// input s in [0, 1) comes out as 1·(s − 0) = s, exactly.
    fn set_outputs(repertoire: &mut AssociationRepertoire, outputs: &[f64]) {
        repertoire.reason(Some(outputs), None, 1.0, 0.0);
        assert_eq!(repertoire.outputs(), outputs);
    }

    /// Without an extension enabled there are no extension counts at all, and neither memory
    /// nor evolved control.
    #[test]
    fn extension_counts_exist_only_with_an_extension() {
        assert!(!ConarParams::default().extensions.any());
        let brain = brain();
        assert_eq!(brain.diagnostics().extensions, None);
        assert!(brain.memory().is_none());
        assert!(brain.evolved_control().is_none());
    }

    /// `params` answers the parameters the controller was made with or last given, not the
    /// defaults: the punishment variant's β0 and a changed column count.
    #[test]
    fn params_are_the_ones_in_force() {
        let mut p = ConarParams::punishment();
        p.columns = 11;
        let mut brain = Conar::new(p.clone(), 1).expect("valid");
        assert_eq!(brain.params(), &p);
        p.repulsion.beta = 1.3;
        brain.set_params(p.clone()).expect("valid");
        assert_eq!(brain.params(), &p);
        assert_ne!(brain.params(), &ConarParams::default());
    }

    /// A contact behind the robot (no contact sensor) is counted, and restarts the monotony
    /// count when `monotony.rear_contacts_reset` is on (a reading: docs/model.md, section
    /// 10.3); off, the iteration counts as one without contact. Two quiet iterations, then a rear
    /// contact: since the last contact 0 with the reset, 3 without.
    #[test]
    fn a_rear_contact_is_counted_and_restarts_the_monotony_count_if_told() {
        for reset in [true, false] {
            let mut params = ConarParams::default();
            params.monotony.rear_contacts_reset = reset;
            let mut brain = Conar::new(params, 0).expect("valid");
            let quiet = SensorFrame::empty(brain.params.sensors);
            let mut behind = quiet.clone();
            behind.contact = Some(Contact {
                kind: ContactKind::Repulsive,
                sensor: None,
            });
            for frame in [&quiet, &quiet, &behind] {
                brain.try_step(frame).expect("a frame of the right shape");
            }
            assert_eq!(brain.diagnostics().rear_contacts, 1);
            assert_eq!(brain.diagnostics().repulsive_contacts, 0);
            assert_eq!(brain.diagnostics().attractive_contacts, 0);
            assert_eq!(brain.monotony().since_contact(), if reset { 0 } else { 3 });
        }
    }

    /// Contacts are counted by kind: two repulsive ones (on different sensors, so each is a
    /// new contact) and an attractive one.
    #[test]
    fn contacts_are_counted_by_kind() {
        let mut brain = brain();
        let quiet = SensorFrame::empty(brain.params.sensors);
        let touching = |kind, sensor| {
            let mut frame = quiet.clone();
            frame.contact = Some(Contact {
                kind,
                sensor: Some(sensor),
            });
            frame
        };
        let frames = [
            touching(ContactKind::Repulsive, 0),
            quiet.clone(),
            touching(ContactKind::Repulsive, 3),
            quiet.clone(),
            touching(ContactKind::Attractive, 5),
        ];
        for frame in &frames {
            brain.try_step(frame).expect("a frame of the right shape");
        }
        let d = brain.diagnostics();
        assert_eq!(
            (d.repulsive_contacts, d.attractive_contacts, d.rear_contacts),
            (2, 1, 0)
        );
    }

    /// A change of the largest turn alone, or of the output weights' reading alone, gives the
    /// actuator eq. (7)'s directions for the new parameters.
    #[test]
    fn the_directions_follow_a_changed_largest_turn_or_reading() {
        use crate::actuator::direction_weights;
        use crate::params::OutputWeights;
        let mut brain = brain();
        let mut p = brain.params().clone();
        p.actuator.max_turn_deg = 10.0;
        brain.set_params(p.clone()).expect("valid");
        let expected = |p: &ConarParams| {
            let a = &p.actuator;
            direction_weights(a.neurons, a.max_turn_deg, a.output_weights)
        };
        assert_eq!(brain.actuator().directions(), &expected(&p)[..]);
        p.actuator.output_weights = match p.actuator.output_weights {
            OutputWeights::Printed => OutputWeights::Symmetric,
            OutputWeights::Symmetric => OutputWeights::Printed,
        };
        brain.set_params(p.clone()).expect("valid");
        assert_eq!(brain.actuator().directions(), &expected(&p)[..]);
        assert_ne!(expected(&p), expected(&ConarParams::default()));
    }

    /// Under β(0) = 1.1 (the `value` reading of §4.7's "φ(0) = 1.1"), β stays 1.1 until the
    /// first punishment, then recovers from β1 = 2.5 as under β(0) = β0: by η_β·β0 =
    /// 0.002·1.01 = 0.00202 an iteration. With λ held at 3 and nothing in view, the timer
    /// counts 1, 2, 3, then 4 > λ: a monotony at the fourth iteration.
    #[test]
    fn beta_recovers_after_the_first_punishment_from_either_start() {
        let mut p = ConarParams::punishment();
        p.repulsion.initial_beta = InitialBeta::Value { value: 1.1 };
        p.monotony.lambda_initial = 3.0;
        p.monotony.lambda_bounds = [3.0, 3.0];
        let mut brain = Conar::new(p, 0).expect("valid");
        let quiet = SensorFrame::empty(brain.params.sensors);
        for _ in 0..3 {
            assert!(!brain.try_step(&quiet).expect("a frame").monotony);
            assert_eq!(brain.repulsion_beta(), 1.1);
        }
        assert!(brain.try_step(&quiet).expect("a frame").monotony);
        assert_eq!(brain.repulsion_beta(), 2.5);
        brain.try_step(&quiet).expect("a frame");
        assert!((brain.repulsion_beta() - 2.49798).abs() < 1e-12);
    }

    /// Which contacts symmetric learning mirrors: every one under `contacts = "all"`, the
    /// repulsive ones only under `"repulsive"`, none while it is off.
    #[test]
    fn symmetric_learning_mirrors_the_contacts_it_is_told_to() {
        use ContactKind::{Attractive, Repulsive};
        for (enabled, contacts, repulsive, attractive) in [
            (true, MirroredContacts::All, true, true),
            (true, MirroredContacts::Repulsive, true, false),
            (false, MirroredContacts::All, false, false),
        ] {
            let mut p = ConarParams::default();
            p.extensions.symmetric_learning.enabled = enabled;
            p.extensions.symmetric_learning.contacts = contacts;
            let brain = Conar::new(p, 0).expect("valid");
            assert_eq!(
                (brain.mirrors(Repulsive), brain.mirrors(Attractive)),
                (repulsive, attractive),
                "{enabled} {contacts:?}"
            );
        }
    }

    /// `steps` counts the iterations stepped: three frames, 3; the diagnostics count them too.
    #[test]
    fn steps_count_the_iterations() {
        let mut brain = brain();
        let frame = SensorFrame::empty(brain.params.sensors);
        for _ in 0..3 {
            brain.try_step(&frame).expect("a frame of the right shape");
        }
        assert_eq!(brain.steps(), 3);
        assert_eq!(brain.diagnostics().iterations, 3);
        // The direction sent is the one `direction` answers: a contact's reflex, here, which
        // is not straight ahead.
        let mut touching = frame.clone();
        touching.contact = Some(Contact {
            kind: ContactKind::Repulsive,
            sensor: Some(0),
        });
        let command = brain
            .try_step(&touching)
            .expect("a frame of the right shape");
        assert_ne!(command.direction_deg, 0.0);
        assert_eq!(brain.direction(), command.direction_deg);
    }

    /// Changing one colour reading, or two, or every one, reaches CI's input vectors: the
    /// readings are gathered again, as a controller that never saw the first frame gathers them.
    #[test]
    fn a_changed_colour_reading_is_gathered_again() {
        let sensors = ConarParams::default().sensors;
        for changed in 1..=2 {
            let mut brain = brain();
            let mut colours = vec![0.5; sensors];
            brain.gather_colours(&colours);
            for c in &mut colours[sensors / 2..sensors / 2 + changed] {
                *c = 0.25;
            }
            brain.gather_colours(&colours);
            let mut fresh = self::brain();
            fresh.gather_colours(&colours);
            assert_eq!(brain.ci_inputs, fresh.ci_inputs, "{changed} changed");
        }
        let mut brain = brain();
        brain.gather_colours(&vec![0.5; sensors]);
        brain.gather_colours(&vec![0.25; sensors]);
        let mut fresh = self::brain();
        fresh.gather_colours(&vec![0.25; sensors]);
        assert_eq!(brain.ci_inputs, fresh.ci_inputs, "every reading changed");
    }

    /// A neuron fires when its output is above κ (0.001), not at it: AR (or RR) outputs of
    /// exactly κ are not an active iteration, nor are outputs of 0; one output of 0.002 is.
    #[test]
    fn an_output_at_kappa_is_not_a_firing() {
        let mut brain = brain();
        let q = brain.params.columns;
        let kappa = brain.params.repulsion_activity.kappa;
        assert_eq!(kappa, 0.001);
        set_outputs(&mut brain.ar, &vec![kappa; q]);
        brain.record_firings();
        assert_eq!(brain.diagnostics.ar_active_iterations, 0);
        let mut outputs = vec![0.0; q];
        outputs[3] = 0.002;
        set_outputs(&mut brain.ar, &outputs);
        brain.record_firings();
        assert_eq!(brain.diagnostics.ar_active_iterations, 1);
        // The same for RR.
        set_outputs(&mut brain.rr, &vec![kappa; q]);
        brain.record_firings();
        assert_eq!(brain.diagnostics.rr_active_iterations, 0);
        set_outputs(&mut brain.rr, &outputs);
        brain.record_firings();
        assert_eq!(brain.diagnostics.rr_active_iterations, 1);
        // Silent repertoires, every output 0 (below κ), are no active iteration either.
        let d = &brain.diagnostics;
        let before = (d.ar_active_iterations, d.rr_active_iterations);
        set_outputs(&mut brain.ar, &vec![0.0; q]);
        set_outputs(&mut brain.rr, &vec![0.0; q]);
        brain.record_firings();
        let d = &brain.diagnostics;
        assert_eq!((d.ar_active_iterations, d.rr_active_iterations), before);
    }

    /// A repulsive contact at column 0 is recognised when RR neuron 0 fires (output 0.5 > κ,
    /// not an output of exactly κ); RR firing on both halves of the columns (0..q/2 and
    /// q/2..q) needs a neuron above κ in each: neuron 0 alone is one half, neurons 0 and q − 1
    /// are both, and the two at exactly κ are neither.
    #[test]
    fn a_repulsive_contact_counts_what_rr_fired() {
        let mut brain = brain();
        let q = brain.params.columns;
        let mut outputs = vec![0.0; q];
        outputs[0] = 0.5;
        set_outputs(&mut brain.rr, &outputs);
        brain.record_contact(ContactKind::Repulsive, 0, 0);
        let c = &brain.diagnostics.contacts;
        assert_eq!(c.repulsive_with_rr_firing, 1);
        assert_eq!(c.repulsive_with_rr_firing_both_sides, 0);
        // Recognised, and the learned direction (0 at the start) within a degree of straight
        // ahead: recognised without a turn.
        assert_eq!(c.repulsive_recognised_without_turn, 1);
        outputs[q - 1] = 0.5;
        set_outputs(&mut brain.rr, &outputs);
        brain.record_contact(ContactKind::Repulsive, 0, 0);
        let c = &brain.diagnostics.contacts;
        assert_eq!(c.repulsive_with_rr_firing, 2);
        assert_eq!(c.repulsive_with_rr_firing_both_sides, 1);
        // A contact at column 1, whose RR neuron is silent, is not recognised; nor is one at
        // column 2, whose neuron's output is exactly κ.
        brain.record_contact(ContactKind::Repulsive, 0, 1);
        assert_eq!(brain.diagnostics.contacts.repulsive_with_rr_firing, 2);
        // Not recognised: the two recognised without a turn so far stay the count; nor is one
        // recognised with the learned direction 5° away.
        assert_eq!(
            brain.diagnostics.contacts.repulsive_recognised_without_turn,
            2
        );
        let mut turned = brain.clone();
        turned.learned_direction = 5.0;
        turned.record_contact(ContactKind::Repulsive, 0, 0);
        assert_eq!(turned.diagnostics.contacts.repulsive_with_rr_firing, 3);
        assert_eq!(
            turned
                .diagnostics
                .contacts
                .repulsive_recognised_without_turn,
            2
        );
        outputs[2] = brain.params.repulsion_activity.kappa;
        set_outputs(&mut brain.rr, &outputs);
        brain.record_contact(ContactKind::Repulsive, 0, 2);
        assert_eq!(brain.diagnostics.contacts.repulsive_with_rr_firing, 2);
        // The contacts at columns 1 and 2 saw neurons 0 and q − 1 firing too: 3 on both sides.
        assert_eq!(
            brain
                .diagnostics
                .contacts
                .repulsive_with_rr_firing_both_sides,
            3
        );
        let kappa = brain.params.repulsion_activity.kappa;
        let mut at_kappa = vec![0.0; q];
        (at_kappa[0], at_kappa[q - 1]) = (kappa, kappa);
        set_outputs(&mut brain.rr, &at_kappa);
        brain.record_contact(ContactKind::Repulsive, 0, 0);
        let c = &brain.diagnostics.contacts;
        assert_eq!(c.repulsive_with_rr_firing_both_sides, 3);
    }

    /// A contact counts as already turned when the learned direction (eq. 7) goes the reflex's
    /// way by more than a degree: a repulsive contact at sensor 0 (on the right) turns left,
    /// +1; an attractive one there turns right, −1. Directions of 5° that way count, 1° and 5°
    /// the other way do not.
    #[test]
    fn a_contact_counts_whether_the_learned_direction_already_turned() {
        for (direction, counted) in [(5.0, 1), (1.0, 0), (-5.0, 0)] {
            let mut brain = self::brain();
            brain.learned_direction = direction;
            brain.record_contact(ContactKind::Repulsive, 0, 0);
            brain.learned_direction = -direction;
            brain.record_contact(ContactKind::Attractive, 0, 0);
            let c = &brain.diagnostics.contacts;
            assert_eq!(
                c.repulsive_with_turn_away, counted,
                "repulsive at {direction}"
            );
            assert_eq!(
                c.attractive_with_turn_towards, counted,
                "attractive at {direction}"
            );
        }
    }

    /// An attractive contact at column 2 is recognised when AR neuron 2 fires: 0.5 > κ counts,
    /// an output of exactly κ does not.
    #[test]
    fn an_attractive_contact_counts_whether_ar_fired() {
        let mut brain = brain();
        let q = brain.params.columns;
        let mut outputs = vec![0.0; q];
        outputs[2] = 0.5;
        set_outputs(&mut brain.ar, &outputs);
        brain.record_contact(ContactKind::Attractive, 0, 2);
        assert_eq!(brain.diagnostics.contacts.attractive_with_ar_firing, 1);
        outputs[2] = brain.params.repulsion_activity.kappa;
        set_outputs(&mut brain.ar, &outputs);
        brain.record_contact(ContactKind::Attractive, 0, 2);
        assert_eq!(brain.diagnostics.contacts.attractive_with_ar_firing, 1);
    }

    /// A raised β0 raises RR's threshold at once: β(n) = 1.01 (§4.7's β0, where the default
    /// starts) becomes 1.3. A lowered β0 leaves β(n) where it is, to come down as the recovery
    /// of ch. 4.6 brings it (1.3 stays 1.3 under β0 = 1.0).
    #[test]
    fn a_raised_beta0_raises_the_threshold_and_a_lowered_one_waits() {
        let mut brain = brain();
        assert_eq!(brain.repulsion_beta(), 1.01);
        let mut params = brain.params.clone();
        params.repulsion.beta = 1.3;
        brain.set_params(params.clone()).expect("valid");
        assert_eq!(brain.repulsion_beta(), 1.3);
        params.repulsion.beta = 1.0;
        brain.set_params(params).expect("valid");
        assert_eq!(brain.repulsion_beta(), 1.3);
    }

    /// With the memory on and the timer kept beside it (`keep_timer`), a monotony the timer
    /// finds is counted as the timer's. λ(0) = 3: a robot that touches nothing fires the timer
    /// after 3 quiet iterations (ch. 4.2), while the memory, looking only every 1,000th
    /// iteration, has seen one frame and found no cycle. So after the firing the counts are
    /// (by the memory, by the timer) = (0, 1), and a second firing makes them (0, 2).
    #[test]
    fn a_monotony_the_timer_finds_beside_the_memory_is_counted_as_the_timers() {
        let mut params = ConarParams::default();
        params.monotony.lambda_initial = 3.0;
        params.monotony.lambda_bounds = [3.0, 8000.0];
        params.monotony.lambda_growth = 0.0;
        let memory = &mut params.extensions.monotony_memory;
        memory.enabled = true;
        memory.keep_timer = true;
        memory.period = 1000;
        let mut brain = Conar::new(params, 0).expect("valid");
        let quiet = SensorFrame::empty(brain.params.sensors);
        let mut firings = Vec::new();
        for step in 0..8 {
            let out = brain.try_step(&quiet).expect("a frame of the right shape");
            if out.monotony {
                firings.push(step);
            }
        }
        assert!(firings.len() >= 2, "the timer fired at {firings:?}");
        let counts = brain
            .diagnostics
            .extensions
            .as_ref()
            .expect("an extension is on");
        assert_eq!(counts.monotonies_by_memory, 0);
        assert_eq!(counts.monotonies_by_timer, firings.len() as u64);
    }

    /// A monotony the declarative memory finds is counted as the memory's. Looking at every
    /// iteration (period 1), with one revisit making a cycle and no minimum age, the views A, B,
    /// A store A and B, then arrive at A again: a revisit, so a monotony at the third
    /// iteration, by the memory (the timer is not kept beside it).
    #[test]
    fn a_monotony_the_memory_finds_is_counted_as_the_memorys() {
        let mut params = ConarParams::default();
        let memory = &mut params.extensions.monotony_memory;
        memory.enabled = true;
        memory.period = 1;
        memory.revisits_for_cycle = 1;
        memory.min_age = 0;
        let mut brain = Conar::new(params, 0).expect("valid");
        let sensors = brain.params.sensors;
        let view = |distance: f64, colour: f64| {
            let mut frame = SensorFrame::empty(sensors);
            frame.distances.fill(distance);
            frame.colours.fill(colour);
            frame
        };
        // Per ray, A codes as (+1, +1, +1, −1) and B as (−1, −1, +1, −1): overlap 0.
        let (a, b) = (view(0.2, 0.6), view(0.9, 0.5));
        let monotonies: Vec<bool> = [&a, &b, &a]
            .into_iter()
            .map(|frame| {
                brain
                    .try_step(frame)
                    .expect("a frame of the right shape")
                    .monotony
            })
            .collect();
        assert_eq!(monotonies, [false, false, true]);
        let counts = brain
            .diagnostics
            .extensions
            .as_ref()
            .expect("an extension is on");
        assert_eq!(
            (counts.monotonies_by_memory, counts.monotonies_by_timer),
            (1, 0)
        );
    }
}
