//! A self-contained picture of the controller after a step, for plots, views and logs.
//!
//! The accessors of [`Conar`] read the live state without copying (for the hot path); an
//! [`Introspection`] copies it all into one serialisable value (for the GUI and the lab).

use crate::controller::{Conar, LearningEvent, OutputSwitches};
use crate::diagnostics::Diagnostics;
use crate::evolution::EvolvedControl;
use crate::memory::DeclarativeMemory;
use serde::{Deserialize, Serialize};

/// A copy of the controller's state after a step: every repertoire's winners, sums and outputs,
/// the inner parameters in force, the switches and the running counts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Introspection {
    /// Iterations the controller has stepped.
    pub steps: u64,
    /// Each PI column's winner (`None` when no neuron could win, eq. 17).
    pub pi_winners: Vec<Option<usize>>,
    /// Each PI column's output y^k, that of its winner (eq. 1 or 15); 0 without a winner.
    pub pi_outputs: Vec<f64>,
    /// Per column, which neurons are proud (ch. 4.3).
    pub pi_proud: Vec<Vec<bool>>,
    /// Per column, every neuron's activation potential u_j.
    pub pi_potentials: Vec<Vec<f64>>,
    /// Each CI column's winner c_k, the neuron that outputs 1 (eq. 4).
    pub ci_winners: Vec<usize>,
    /// AR's inner products s_k = y_PI^k + w_k\[c_k\].
    pub ar_sums: Vec<f64>,
    /// AR's outputs y_k (eq. 5), in [0, 1].
    pub ar_outputs: Vec<f64>,
    /// RR's inner products s_k = y_PI^k + w_k\[c_k\].
    pub rr_sums: Vec<f64>,
    /// RR's outputs y_k (eq. 5 with β(n)), in [0, 1].
    pub rr_outputs: Vec<f64>,
    /// RR degrees of activity (eq. 21).
    pub rr_activity: Vec<f64>,
    /// First-layer actuator activations (eq. 6, or h(j, v) on a contact iteration).
    pub actuator_activation: Vec<f64>,
    /// Eq. (7)'s output before any reflex, degrees, counter-clockwise positive.
    pub learned_direction_deg: f64,
    /// The direction adjustment actually sent (the reflex's on a contact iteration), degrees.
    pub direction_deg: f64,
    /// ϕ(n), the PI modulator's dispersion.
    pub dispersion: f64,
    /// Θ(n), the PI proud neurons' acceptance.
    pub acceptance: f64,
    /// β(n) of RR: β0 except after a punishment (§4.6).
    pub rr_beta: f64,
    /// β of AR (fixed).
    pub ar_beta: f64,
    /// λ(n), the monotony threshold in iterations (ch. 4.2).
    pub lambda: f64,
    /// Iterations since the last contact, compared with λ(n).
    pub since_contact: u64,
    /// ψ(n) of the last reasoning-control iteration (eq. 23, ch. 5).
    pub psi: usize,
    /// v(n) of the last reasoning-control iteration (eq. 24, ch. 5).
    pub v: usize,
    /// The mean of every first-layer actuator weight w_ji: a saturation diagnostic.
    pub actuator_mean_weight: f64,
    /// Which repertoires' outputs are switched on (appendix B.3).
    pub switches: OutputSwitches,
    /// The last learning event, if any.
    pub last_event: Option<LearningEvent>,
    /// The controller's running counts.
    pub diagnostics: Diagnostics,
    /// The evolved reasoning control's population and per-column Θ_k, ϕ_k (an extension).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evolved_control: Option<EvolvedControl>,
    /// The declarative memory's patterns (an extension).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory: Option<DeclarativeMemory>,
}

impl Conar {
    /// Copies the state that views and plots show. Allocates; not for the hot path.
    pub fn introspect(&self) -> Introspection {
        let pi = self.proximity();
        let columns = pi.columns();
        Introspection {
            steps: self.steps(),
            pi_winners: pi.winners().to_vec(),
            pi_outputs: pi.outputs().to_vec(),
            pi_proud: (0..columns).map(|k| pi.proud(k).to_vec()).collect(),
            pi_potentials: (0..columns).map(|k| pi.potentials(k).to_vec()).collect(),
            ci_winners: self.colour().winners().to_vec(),
            ar_sums: self.attraction().sums().to_vec(),
            ar_outputs: self.attraction().outputs().to_vec(),
            rr_sums: self.repulsion().sums().to_vec(),
            rr_outputs: self.repulsion().outputs().to_vec(),
            rr_activity: self.repulsion_activity().to_vec(),
            actuator_activation: self.actuator().activation().to_vec(),
            learned_direction_deg: self.learned_direction(),
            direction_deg: self.direction(),
            dispersion: self.dispersion(),
            acceptance: self.acceptance(),
            rr_beta: self.repulsion_beta(),
            ar_beta: self.params().attraction.beta,
            lambda: self.monotony().lambda(),
            since_contact: self.monotony().since_contact(),
            psi: self.reasoning_control().psi,
            v: self.reasoning_control().v,
            actuator_mean_weight: self.actuator().mean_weight(),
            switches: self.switches(),
            last_event: self.last_event(),
            diagnostics: self.diagnostics().clone(),
            evolved_control: self.evolved_control().cloned(),
            memory: self.memory().cloned(),
        }
    }
}
