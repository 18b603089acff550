//! Every number of the controller, in typed structs whose defaults are the thesis's values.
//!
//! Three generations share one parameter set: [`ConarParams::original`] (ch. 3, §3.6),
//! [`ConarParams::punishment`] (ch. 4, §4.7) and [`ConarParams::full`] (ch. 5, §5.3, the
//! default), each under one of two reading sets ([`Readings`]): the readings study's choice
//! (the default) or the text's literal readings ([`ConarParams::printed`]). A TOML parameter
//! file names a variant and a reading set and overrides any field; see
//! [`ConarParams::from_toml_str`].

pub use sensorimotor::Readings;
use serde::{Deserialize, Serialize};

mod extensions;
pub use extensions::{
    EvolvedControlParams, ExtensionParams, Fitness, MemoryRule, MirroredContacts, MirroredPattern,
    MonotonyMemoryParams, SymmetricLearningParams,
};

/// The thesis's three generations of the controller.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Variant {
    /// Ch. 3: the system of \[28\], classical conditioning only.
    Original,
    /// Ch. 4: proud neurons, monotony detection, learning by punishment, random reflexes.
    Punishment,
    /// Ch. 5: chapter 4 plus the PI Reasoning Control Repertoire.
    #[default]
    Full,
}

impl Variant {
    /// The three generations in the thesis's order.
    pub const ALL: [Variant; 3] = [Variant::Original, Variant::Punishment, Variant::Full];

    /// The name in parameter files, scripts and command lines: `original`, `punishment`, `full`.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Original => "original",
            Variant::Punishment => "punishment",
            Variant::Full => "full",
        }
    }
}

impl std::str::FromStr for Variant {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Variant::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| format!("unknown variant `{s}` (expected original, punishment or full)"))
    }
}

impl std::fmt::Display for Variant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// All parameters of the controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConarParams {
    /// The generation these parameters started from (informational once loaded).
    pub variant: Variant,
    /// The reading set they started from (informational once loaded).
    pub readings: Readings,
    /// Number of distance (and colour, and contact) sensors m; 67 in the thesis.
    pub sensors: usize,
    /// Number of columns q in PI and CI, and of neurons in AR and RR (25 in ch. 3, 22 from ch. 4).
    pub columns: usize,
    /// Neurons per PI/CI column, l (12).
    pub neurons_per_column: usize,
    /// Which sensors each PI and CI column reads (ch. 3.3).
    pub wiring: WiringParams,
    /// PI: Proximity Identifier repertoire (eqs. 1-3, 8-10 of ch. 3; 15-20 of ch. 4).
    pub proximity: ProximityParams,
    /// Also read as `color`, the thesis's spelling, which parameter files and saved states may
    /// use.
    #[serde(alias = "color")]
    pub colour: ColourParams,
    /// AR: attraction repertoire (eq. 5, 13).
    pub attraction: AssociationParams,
    /// RR: repulsion repertoire (eq. 5, 13, 21).
    pub repulsion: AssociationParams,
    /// RR's degree of activity e_k (eq. 21, ch. 4.4).
    pub repulsion_activity: RepulsionActivityParams,
    /// Actuator network (eqs. 6, 7, 14) and the innate activation h(j, v).
    pub actuator: ActuatorParams,
    /// Innate reflexes on contact (ch. 3.5, 4.5).
    pub reflex: ReflexParams,
    /// Which iterations of a contact fire its learning events.
    pub contact: ContactParams,
    /// Monotony detection (ch. 4.2): the timer λ(n).
    pub monotony: MonotonyParams,
    /// Learning by punishment (ch. 4.6): eqs. (22), (23) of ch. 4 and β(n) of RR.
    pub punishment: PunishmentParams,
    /// PI Reasoning Control Repertoire (ch. 5.2): eqs. (22)-(25) of ch. 5.
    pub reasoning_control: ReasoningControlParams,
    /// The mechanisms the thesis proposes and does not build, each off by default.
    pub extensions: ExtensionParams,
}

impl Default for ConarParams {
    fn default() -> Self {
        Self::full()
    }
}

/// How each PI/CI column is wired to the sensors (ch. 3.3; fig. 3.3 is lost, so the
/// distribution and g are not given by the thesis: docs/model.md section 2.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WiringParams {
    /// Sensors per column group, g.
    pub sensors_per_column: usize,
    /// Spread of the Gaussian that draws a column's sensors, as a multiple of m/q.
    pub spread: f64,
    /// Whether PI and CI share one wiring draw (false: each repertoire draws its own).
    pub shared_between_pi_and_ci: bool,
    /// One sensor group per column (read by all its neurons) or one per neuron.
    pub groups: SensorGroups,
}

/// Which neurons share a sensor group (§3.3: "Each neuron of a column establishes connections
/// with a group of sensors defined according to a specific probability distribution").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorGroups {
    /// The l neurons of a column read one group: eq. (2)'s x^k is the column's.
    #[default]
    PerColumn,
    /// Every neuron draws its own group from its column's distribution.
    PerNeuron,
}

impl Default for WiringParams {
    fn default() -> Self {
        Self {
            sensors_per_column: 7,
            spread: 1.0,
            shared_between_pi_and_ci: false,
            groups: SensorGroups::PerColumn,
        }
    }
}

/// Which reasoning and learning rules the Proximity Identifier follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProximityModel {
    /// Ch. 3: eqs. (1)-(3) and (8)-(10): plain winner, degree of activity, neighbourhood learning.
    Chapter3,
    /// Ch. 4: eqs. (15)-(20): proud neurons, acceptance, modulator, per-neuron learning rates.
    Chapter4,
}

/// Proximity Identifier repertoire (PI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ProximityParams {
    /// The chapter 3 or the chapter 4 rules of reasoning and learning.
    pub model: ProximityModel,
    /// u_j(0), the initial activation potential (0.06).
    pub initial_potential: f64,
    /// Initial weights are drawn uniformly from [min, max] (the thesis says only "random").
    pub weight_init: [f64; 2],
    /// Ch. 3, eq. (3): gain factor φ of the degree of activity (0.028).
    pub activity_gain: f64,
    /// Ch. 3, eq. (3): loss factor σ of the degree of activity (0.013).
    pub activity_loss: f64,
    /// Ch. 3: e_j(n) ∈ [0, 2].
    pub activity_bounds: [f64; 2],
    /// Ch. 3: e_j(0) = 1.
    pub initial_activity: f64,
    /// Ch. 3, eqs. (9), (10): learning rate η (0.4).
    pub learning_rate: f64,
    /// Ch. 3, eq. (10): the divisor of e_j in the potential update (3).
    pub activity_divisor: f64,
    /// Ch. 4, eq. (17): proud neurons and acceptance; when false every neuron competes.
    pub proud_neurons: bool,
    /// Ch. 4, eq. (17): acceptance Θ of proud neurons in reasoning (0.63).
    pub acceptance_reasoning: f64,
    /// Ch. 4, eq. (18): acceptance O of proud neurons in learning (0.26).
    pub acceptance_learning: f64,
    /// Ch. 4, eq. (16): dispersion ϕ of the modulator (0.5; varied by the reasoning control).
    pub dispersion: f64,
    /// Ch. 4, eq. (16): how ϕ scales the squared mismatch (docs/model.md section 4.4).
    pub modulator: ModulatorForm,
    /// What a PI input is: the distance reading as the sensor emits it, or its complement
    /// (docs/model.md section 2.3).
    pub inputs: ProximityInputs,
    /// Ch. 4, eq. (19): η_j(0), each neuron's initial learning rate (0.7).
    pub initial_learning_rate: f64,
    /// Ch. 4, eq. (19): η_i(n) = 0.6 η_i(n−1).
    pub learning_rate_decay: f64,
    /// Ch. 4, eq. (20): η̂, the rate of the potential towards its target (0.7).
    pub potential_rate: f64,
    /// Ch. 4, eq. (20): the potential's target (0.6).
    pub potential_target: f64,
    /// Ch. 3 learns from every contact; ch. 4.3: "only repulsive contacts ... generate learning
    /// events in PI repertoire".
    pub learn_from_attractive: bool,
}

impl ProximityParams {
    fn chapter3() -> Self {
        Self {
            model: ProximityModel::Chapter3,
            proud_neurons: false,
            learn_from_attractive: true,
            ..Self::chapter4()
        }
    }

    fn chapter4() -> Self {
        Self {
            model: ProximityModel::Chapter4,
            initial_potential: 0.06,
            weight_init: [0.0, 1.0],
            activity_gain: 0.028,
            activity_loss: 0.013,
            activity_bounds: [0.0, 2.0],
            initial_activity: 1.0,
            learning_rate: 0.4,
            activity_divisor: 3.0,
            proud_neurons: true,
            acceptance_reasoning: 0.63,
            acceptance_learning: 0.26,
            dispersion: 0.5,
            modulator: ModulatorForm::Exponential,
            inputs: ProximityInputs::Distance,
            initial_learning_rate: 0.7,
            learning_rate_decay: 0.6,
            potential_rate: 0.7,
            potential_target: 0.6,
            learn_from_attractive: false,
        }
    }
}

impl Default for ProximityParams {
    fn default() -> Self {
        Self::chapter4()
    }
}

/// The x^k of eqs. (1) and (15). "A distance sensor detects the distance between the robot and
/// the closest object and emits values in the interval \[0,1\]" (ch. 3.1): the text does not say
/// which end is near. The world
/// emits the distance (0 touching, 1 at the range or beyond); the repertoire that reads it is a
/// *Proximity* Identifier.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProximityInputs {
    /// x = the reading: 0 when touching, 1 when nothing is within range.
    #[default]
    Distance,
    /// x = 1 − the reading: 1 when touching, 0 when nothing is within range.
    Nearness,
}

/// Eq. (16)'s form. Printed, the modulator divides the squared mismatch by ϕ; the text calls
/// f a "modulator (Gaussian) function" and ϕ its "dispersion parameter" (ch. 4.3), which reads
/// as a Gaussian of standard deviation ϕ. At the chapter 4 value ϕ = 0.5 the two coincide
/// (2ϕ² = ϕ); they part under the reasoning control, whose ϕ runs from 0.007 to 0.4.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModulatorForm {
    /// f = exp(−‖x − w‖² / ϕ), as printed (with the sign read as negative).
    #[default]
    Exponential,
    /// f = exp(−‖x − w‖² / (2ϕ²)): ϕ as the Gaussian's standard deviation.
    Gaussian,
}

impl ModulatorForm {
    /// What the squared mismatch is divided by under dispersion `phi`.
    #[inline]
    pub fn divisor(self, phi: f64) -> f64 {
        match self {
            ModulatorForm::Exponential => phi,
            ModulatorForm::Gaussian => 2.0 * phi * phi,
        }
    }
}

/// A learning rate that is either fixed (ch. 3) or per neuron and decaying (ch. 4, eq. 19).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
pub enum LearningRate {
    /// One rate η for every neuron and every event (ch. 3).
    Fixed {
        /// η.
        rate: f64,
    },
    /// η_i(n) used once, then η_i ← decay · η_i.
    Decaying {
        /// η_i(0), every neuron's first rate.
        initial: f64,
        /// The factor applied to η_i after each of its learning events.
        decay: f64,
    },
}

/// Colour Identifier repertoire (CI; the thesis's "Color Identifier").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ColourParams {
    /// m_j(0), the initial acceptance of each neuron (50).
    pub initial_acceptance: f64,
    /// Eq. (12): η = 0.4 in ch. 3; from ch. 4 "like in (19)" with η_j(0) = 0.9.
    pub learning_rate: LearningRate,
    /// Initial weights are drawn uniformly from [min, max] ([0, 1]; the thesis says only
    /// "random").
    pub weight_init: [f64; 2],
    /// Eq. (12)'s m_i = ||x(n) − w_i||: with the weights before or after that event's update.
    pub acceptance_distance: AcceptanceDistance,
}

/// Which weights eq. (12)'s new acceptance m_i(n) = ||x(n) − w_i|| is measured with: the
/// equation sets w_i(n+1) first, then m from a w_i that carries no time index.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AcceptanceDistance {
    /// w_i(n): m is the distance at which the neuron won.
    #[default]
    BeforeUpdate,
    /// w_i(n+1): m is what is left of it after the move, (1 − η_i) times the distance.
    AfterUpdate,
}

impl Default for ColourParams {
    fn default() -> Self {
        Self {
            initial_acceptance: 50.0,
            learning_rate: LearningRate::Decaying {
                initial: 0.9,
                decay: 0.6,
            },
            weight_init: [0.0, 1.0],
            acceptance_distance: AcceptanceDistance::BeforeUpdate,
        }
    }
}

/// Attraction or repulsion repertoire (AR, RR), eqs. (5) and (13).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AssociationParams {
    /// Eq. (5): slope α (1.3).
    pub alpha: f64,
    /// Eq. (5): threshold β (1.1 in ch. 3; β0 = 1.01 for RR from ch. 4).
    pub beta: f64,
    /// β(0) of RR: the threshold until the first punishment, after which β(n) returns to β0.
    /// AR's β never changes, so AR ignores it.
    pub initial_beta: InitialBeta,
    /// Eq. (13): learning rate (0.4 in ch. 3; η' = 0.8 for AR, η'' = 0.65 for RR in ch. 4).
    pub learning_rate: f64,
    /// Upper bound of the random initial CI weights ([0, 0.07]).
    pub weight_init_max: f64,
}

impl AssociationParams {
    fn chapter3() -> Self {
        Self {
            alpha: 1.3,
            beta: 1.1,
            initial_beta: InitialBeta::Beta0,
            learning_rate: 0.4,
            weight_init_max: 0.07,
        }
    }
}

impl Default for AssociationParams {
    fn default() -> Self {
        Self::chapter3()
    }
}

/// β(0) of RR. §4.6 calls β0 "the ordinary value" that β(n) returns to after a punishment, and
/// §4.7 prints "Regarding RR and AR networks: α = 1.3 and φ(0) = 1.1", which may be β(0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
pub enum InitialBeta {
    /// β(0) = β0: RR starts at its ordinary threshold.
    Beta0,
    /// β(0) = `value` until the first punishment; β0 afterwards.
    Value {
        /// β(0), e.g. 1.1 for §4.7's "φ(0) = 1.1".
        value: f64,
    },
}

/// Degree of activity of RR neurons, eq. (21) (ch. 4.4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RepulsionActivityParams {
    /// Gain φ (0.02).
    pub gain: f64,
    /// Loss σ (0.0005).
    pub loss: f64,
    /// κ: an RR output above it counts as active (0.001).
    pub kappa: f64,
    /// e_j(0) = 1.
    pub initial: f64,
    /// e_j(n) ∈ [0.1, 5].
    pub bounds: [f64; 2],
}

impl Default for RepulsionActivityParams {
    fn default() -> Self {
        Self {
            gain: 0.02,
            loss: 0.0005,
            kappa: 0.001,
            initial: 1.0,
            bounds: [0.1, 5.0],
        }
    }
}

/// How eq. (7)'s fixed output weights w_j are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputWeights {
    /// w_j = 15(2j − r − 1)/(r − 1): −15..+15, mean 0, so a saturated network goes straight
    /// (our default; docs/model.md section 7.3).
    Symmetric,
    /// w_j = 15(2j − r)/r as printed: −14..+15 for r = 30, mean +0.5.
    Printed,
}

/// Which AR/RR outputs eq. (14) associates with the innate activation on a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorLearningInputs {
    /// As printed: every input x_i, i = 1..2q (every AR/RR neuron active at the contact).
    All,
    /// Only the AR or RR neuron of the contact's column (the one that has just learned), at its
    /// output, so the association stays spatial.
    ContactColumn,
    /// Only the AR or RR neuron of the contact's column, as x_i = 1 whatever its output: the
    /// innate repertoire "activates specific parts of the network when a learning process is
    /// fired" (§3.3), so the neuron it activates is the one eq. (14) strengthens.
    Innate,
}

/// Which AR/RR outputs are eq. (14)'s x_i on a contact iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorLearningOutputs {
    /// The outputs recomputed after the contact's CI, PI and AR/RR learning.
    AfterLearning,
    /// The outputs of the iteration's reasoning, before the contact taught anything.
    BeforeLearning,
}

/// Actuator network, eqs. (6), (7), (14) and the innate activation h(j, v).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorParams {
    /// r, neurons in the first layer (30; not given by the thesis).
    pub neurons: usize,
    /// Slope of the hyperbolic tangent in eq. (6) (2.5).
    pub slope: f64,
    /// Eq. (14): learning rate (0.4; kept in ch. 4, whose §4.7 gives new rates only for AR, RR
    /// and CI).
    pub learning_rate: f64,
    /// The largest learned direction adjustment, degrees (15).
    pub max_turn_deg: f64,
    /// How eq. (7)'s fixed directions w_j are read: symmetric about 0, or as printed.
    pub output_weights: OutputWeights,
    /// Which inputs eq. (14) strengthens on a contact.
    pub learning_inputs: ActuatorLearningInputs,
    /// Whether eq. (14)'s x_i are the AR/RR outputs after or before the contact's learning.
    pub learning_outputs: ActuatorLearningOutputs,
    /// σ of h(j, v) as a fraction of r (σ = r/5).
    pub innate_sigma_fraction: f64,
    /// Upper bound of the random initial weights w_ji ([0, 0.07], §3.6).
    pub weight_init_max: f64,
}

impl Default for ActuatorParams {
    fn default() -> Self {
        Self {
            neurons: 30,
            slope: 2.5,
            learning_rate: 0.4,
            max_turn_deg: 15.0,
            output_weights: OutputWeights::Symmetric,
            learning_inputs: ActuatorLearningInputs::All,
            learning_outputs: ActuatorLearningOutputs::AfterLearning,
            innate_sigma_fraction: 0.2,
            weight_init_max: 0.07,
        }
    }
}

/// Innate reflexes on contact (ch. 3.5, 4.5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReflexParams {
    /// Ch. 4.5: "The direction adjustment can be 50° higher for reflexes (this additional factor
    /// is randomly generated)". Off in ch. 3.
    pub random_extra: bool,
    /// The largest random extra, degrees (50).
    pub random_extra_max_deg: f64,
}

impl Default for ReflexParams {
    fn default() -> Self {
        Self {
            random_extra: true,
            random_extra_max_deg: 50.0,
        }
    }
}

/// Which iterations of a contact fire its learning events.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactParams {
    /// Every iteration of a contact, or only its first, fires learning events.
    pub learning: ContactLearning,
}

/// A robot held against an object senses a contact at every iteration it stays there. §3.5 has
/// the learning events fire "each time a contact occurs" and §4.5 speaks of "consecutive
/// contacts", without saying whether a contact that lasts several iterations is one contact or
/// several (docs/model.md section 9.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactLearning {
    /// Every contact iteration fires the learning events and the reflex.
    #[default]
    EveryIteration,
    /// Only the first iteration of a run of consecutive contacts of one kind learns; the
    /// following ones fire the reflex alone.
    FirstIteration,
}

/// Monotony detection (ch. 4.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MonotonyParams {
    /// Whether monotonies are detected (and punished); off in ch. 3.
    pub enabled: bool,
    /// λ(0) (2300; 8000 in the test phases of ch. 6.4, 6.5).
    pub lambda_initial: f64,
    /// λ(n) ∈ [2300, 8000].
    pub lambda_bounds: [f64; 2],
    /// λ(n+1) = λ(n) + 0.2 λ(n).
    pub lambda_growth: f64,
    /// Whether a contact behind the robot (no contact sensor) also restarts the count.
    pub rear_contacts_reset: bool,
}

impl Default for MonotonyParams {
    fn default() -> Self {
        Self {
            enabled: true,
            lambda_initial: 2300.0,
            lambda_bounds: [2300.0, 8000.0],
            lambda_growth: 0.2,
            rear_contacts_reset: true,
        }
    }
}

/// Learning by punishment (ch. 4.6), eqs. (22), (23) of ch. 4 and β's excursion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PunishmentParams {
    /// η (0.45).
    pub learning_rate: f64,
    /// τ: RR neurons with e_k > τ are punished (0.1).
    pub tau: f64,
    /// The divisor of e_k in eqs. (22), (23) (5).
    pub activity_divisor: f64,
    /// β1, RR's threshold right after punishment (2.5).
    pub beta_punished: f64,
    /// η_β, the rate at which β returns to β0 (0.002).
    pub beta_recovery_rate: f64,
    /// The form of β's return to β0 (§4.6 prints β(n) = β(n) + η_β β0).
    pub beta_recovery: BetaRecovery,
}

/// How RR's β(n) returns to β0 after a punishment (§4.6). The printed update,
/// β(n) = β(n) + η_β β0, moves β away from β0 after β1 = 2.5 > β0; both readings bring it back.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BetaRecovery {
    /// β ← max(β0, β − η_β β0): a fall of η_β β0 per iteration, 738 iterations from 2.5 to 1.01.
    Linear,
    /// β ← β + η_β (β0 − β): the form of the thesis's other updates, a time constant of 1/η_β
    /// iterations.
    Exponential,
}

impl Default for PunishmentParams {
    fn default() -> Self {
        Self {
            learning_rate: 0.45,
            tau: 0.1,
            activity_divisor: 5.0,
            beta_punished: 2.5,
            beta_recovery_rate: 0.002,
            beta_recovery: BetaRecovery::Linear,
        }
    }
}

/// PI Reasoning Control Repertoire (ch. 5.2), eqs. (22)-(25) of ch. 5.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReasoningControlParams {
    /// Whether the control drives φ(n) and Θ(n); off before ch. 5, where PI uses the fixed
    /// `proximity.dispersion` and `proximity.acceptance_reasoning`.
    pub enabled: bool,
    /// "For each three iterations in PI Repertoire, there is only one iteration" of the control.
    pub period: u32,
    /// φ̃, the bottom limit of φ(n) (0.007).
    pub dispersion_low: f64,
    /// φ̂, the top limit of φ(n) (0.4); φ(0) = φ̂.
    pub dispersion_high: f64,
    /// α1 of eq. (22, ch. 5) (0.9): how fast φ(n) falls to φ̃ when ψ(n) > ψ̄.
    pub alpha1: f64,
    /// α2 (0.03): how fast φ(n) returns to φ̂ when v(n) > v̄.
    pub alpha2: f64,
    /// α3 (0.4): how fast φ(n) returns to φ̂ otherwise.
    pub alpha3: f64,
    /// Θ̃ (0.2).
    pub acceptance_low: f64,
    /// Θ̂ (0.63); Θ(0) = Θ̂.
    pub acceptance_high: f64,
    /// β1 of eq. (25, ch. 5) (0.08).
    pub beta1: f64,
    /// ψ̄ as a fraction of the number of columns (printed "ȳ_a = 0.55 l", read as a count
    /// threshold since PI outputs never exceed 0.6: docs/model.md section 12.3).
    pub psi_bar_fraction: f64,
    /// v̄ as a fraction of the number of columns (printed "ȳ_b = 0.93 l").
    pub v_bar_fraction: f64,
    /// ȳ_a: a winner output above it counts in ψ (not given by the thesis: 0.3).
    pub y_a: f64,
    /// ȳ_b: a winner output below it counts in v (not given: 0.1).
    pub y_b: f64,
}

impl Default for ReasoningControlParams {
    fn default() -> Self {
        Self {
            enabled: true,
            period: 3,
            dispersion_low: 0.007,
            dispersion_high: 0.4,
            alpha1: 0.9,
            alpha2: 0.03,
            alpha3: 0.4,
            acceptance_low: 0.2,
            acceptance_high: 0.63,
            beta1: 0.08,
            psi_bar_fraction: 0.55,
            v_bar_fraction: 0.93,
            y_a: 0.3,
            y_b: 0.1,
        }
    }
}

impl ConarParams {
    /// Ch. 3 (§3.6) under the default reading set.
    pub fn original() -> Self {
        Self::for_variant(Variant::Original)
    }

    /// Ch. 4 (§4.7) under the default reading set.
    pub fn punishment() -> Self {
        Self::for_variant(Variant::Punishment)
    }

    /// Ch. 5 (§5.3) under the default reading set.
    pub fn full() -> Self {
        Self::for_variant(Variant::Full)
    }

    /// `variant` under the default reading set, [`Readings::Study`].
    pub fn for_variant(variant: Variant) -> Self {
        Self::with_readings(variant, Readings::default())
    }

    /// `variant` under the text's literal readings.
    pub fn printed(variant: Variant) -> Self {
        Self::with_readings(variant, Readings::Printed)
    }

    /// `variant` under the reading set `readings`: the printed values, with the readings
    /// study's choices laid over them for [`Readings::Study`].
    pub fn with_readings(variant: Variant, readings: Readings) -> Self {
        let printed = match variant {
            Variant::Original => Self::printed_original(),
            Variant::Punishment => Self::printed_punishment(),
            Variant::Full => Self::printed_full(),
        };
        match readings {
            Readings::Printed => printed,
            Readings::Study => printed.study_readings(),
        }
    }

    /// The readings study's choices laid over the printed values (docs/readings-study.md,
    /// sections 5 and 7; each reading's lines in docs/model.md).
    fn study_readings(mut self) -> Self {
        self.readings = Readings::Study;
        // Eq. (14)'s x_i as the innate repertoire's activation of the contact column (§3.3).
        self.actuator.learning_inputs = ActuatorLearningInputs::Innate;
        // Eqs. (23)-(24) of ch. 5: the output thresholds the text does not give.
        self.reasoning_control.y_a = 0.04;
        self.reasoning_control.y_b = 0.04;
        // About m/q = 67/22 sensors per column.
        self.wiring.sensors_per_column = 3;
        // PI's "random" initial weights in the range §3.6 gives the other repertoires.
        self.proximity.weight_init = [0.0, 0.07];
        // AR's threshold at RR's β0.
        self.attraction.beta = 1.01;
        self
    }

    /// Ch. 3 (§3.6) as printed: 25 columns, η = 0.4 everywhere, α = 1.3, β = 1.1, no innate
    /// extras.
    fn printed_original() -> Self {
        Self {
            variant: Variant::Original,
            readings: Readings::Printed,
            sensors: sensorimotor::THESIS_SENSOR_COUNT,
            columns: 25,
            neurons_per_column: 12,
            wiring: WiringParams::default(),
            proximity: ProximityParams::chapter3(),
            colour: ColourParams {
                learning_rate: LearningRate::Fixed { rate: 0.4 },
                ..ColourParams::default()
            },
            attraction: AssociationParams::chapter3(),
            repulsion: AssociationParams::chapter3(),
            repulsion_activity: RepulsionActivityParams::default(),
            actuator: ActuatorParams::default(),
            reflex: ReflexParams {
                random_extra: false,
                ..ReflexParams::default()
            },
            contact: ContactParams::default(),
            monotony: MonotonyParams {
                enabled: false,
                ..MonotonyParams::default()
            },
            punishment: PunishmentParams::default(),
            reasoning_control: ReasoningControlParams {
                enabled: false,
                ..ReasoningControlParams::default()
            },
            extensions: ExtensionParams::default(),
        }
    }

    /// Ch. 4 (§4.7) as printed: 22 columns, proud neurons, monotony and punishment, random
    /// reflexes.
    fn printed_punishment() -> Self {
        Self {
            variant: Variant::Punishment,
            columns: 22,
            proximity: ProximityParams::chapter4(),
            colour: ColourParams::default(),
            attraction: AssociationParams {
                learning_rate: 0.8,
                ..AssociationParams::chapter3()
            },
            repulsion: AssociationParams {
                beta: 1.01,
                learning_rate: 0.65,
                ..AssociationParams::chapter3()
            },
            reflex: ReflexParams::default(),
            monotony: MonotonyParams::default(),
            ..Self::printed_original()
        }
    }

    /// Ch. 5 (§5.3) as printed: chapter 4 plus the PI Reasoning Control Repertoire.
    fn printed_full() -> Self {
        Self {
            variant: Variant::Full,
            reasoning_control: ReasoningControlParams::default(),
            ..Self::printed_punishment()
        }
    }

    /// Checks the values a controller cannot work with: sizes of zero, numbers that are not
    /// finite, learning rates outside [0, 1], bounds given high before low. The error lists
    /// [`ConarParams::problems`], separated by "; ".
    pub fn validate(&self) -> Result<(), String> {
        let problems = self.problems();
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems.join("; "))
        }
    }

    /// What [`ConarParams::validate`] refuses, one message per problem, in the order checked.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        if let Ok(toml::Value::Table(table)) = toml::Value::try_from(self) {
            non_finite(&table, "", &mut problems);
        }
        let mut need = |ok: bool, what: &str| {
            if !ok {
                problems.push(what.to_string());
            }
        };
        need(self.sensors > 0, "sensors must be at least 1");
        need(self.columns > 0, "columns must be at least 1");
        need(
            self.neurons_per_column > 0,
            "neurons_per_column must be at least 1",
        );
        need(
            self.wiring.sensors_per_column > 0 && self.wiring.sensors_per_column <= self.sensors,
            "wiring.sensors_per_column must be between 1 and sensors",
        );
        need(self.wiring.spread > 0.0, "wiring.spread must be positive");
        need(
            self.actuator.neurons >= 2,
            "actuator.neurons must be at least 2",
        );
        need(self.actuator.slope > 0.0, "actuator.slope must be positive");
        need(
            self.proximity.dispersion > 0.0,
            "proximity.dispersion must be positive",
        );
        need(
            self.reasoning_control.period > 0,
            "reasoning_control.period must be at least 1",
        );
        need(
            self.reasoning_control.dispersion_low > 0.0,
            "reasoning_control.dispersion_low must be positive",
        );
        need(
            self.monotony.lambda_bounds[0] <= self.monotony.lambda_bounds[1],
            "monotony.lambda_bounds must be [low, high] with low <= high",
        );
        need(
            self.attraction.alpha > 0.0 && self.repulsion.alpha > 0.0,
            "alpha must be positive",
        );
        for (name, [lo, hi]) in [
            ("proximity.weight_init", self.proximity.weight_init),
            ("colour.weight_init", self.colour.weight_init),
            ("proximity.activity_bounds", self.proximity.activity_bounds),
            ("repulsion_activity.bounds", self.repulsion_activity.bounds),
        ] {
            need(
                lo <= hi,
                &format!("{name} must be [low, high] with low <= high"),
            );
        }
        problems.extend(
            self.extensions
                .problems(self.reasoning_control.enabled, self.monotony.enabled),
        );
        problems
    }
}

/// A parameter the thesis confines to a range, or that must lie within the bounds another
/// parameter holds: what an editor checks a value against and shows when it refuses one.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounded {
    /// The value's path in the parameter tree, e.g. `monotony.lambda_initial`.
    pub path: &'static str,
    /// The value checked.
    pub value: f64,
    /// `[low, high]`, both included.
    pub range: [f64; 2],
    /// Where the range comes from: the parameter that holds it, or the rule.
    pub origin: &'static str,
}

impl Bounded {
    /// Whether the value lies within the range.
    pub fn holds(&self) -> bool {
        self.range[0] <= self.value && self.value <= self.range[1]
    }
}

impl std::fmt::Display for Bounded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [lo, hi] = self.range;
        write!(
            f,
            "{} = {} lies outside [{lo}, {hi}] ({})",
            self.path, self.value, self.origin
        )
    }
}

/// The range of learning rates and of their decay factors.
const RATE: [f64; 2] = [0.0, 1.0];
const RATE_ORIGIN: &str = "learning rates and their decays";

impl ConarParams {
    /// The values with a documented range: λ(0) within λ(n)'s bounds (ch. 4.2), the initial
    /// degrees of activity within theirs (eq. 3 of ch. 3, eq. 21 of ch. 4), learning rates and
    /// their decays in [0, 1] (eqs. 9, 12, 13, 14, 19, 22). [`ConarParams::validate`] does not
    /// enforce them, since experiments start λ below its floor on purpose to see monotonies
    /// sooner (λ is clamped into its bounds at its first growth); editors refuse them.
    pub fn bounded_values(&self) -> Vec<Bounded> {
        let b = |path, value, range, origin| Bounded {
            path,
            value,
            range,
            origin,
        };
        let rate = |path, value| b(path, value, RATE, RATE_ORIGIN);
        let mut all = vec![
            b(
                "monotony.lambda_initial",
                self.monotony.lambda_initial,
                self.monotony.lambda_bounds,
                "monotony.lambda_bounds",
            ),
            b(
                "proximity.initial_activity",
                self.proximity.initial_activity,
                self.proximity.activity_bounds,
                "proximity.activity_bounds",
            ),
            b(
                "repulsion_activity.initial",
                self.repulsion_activity.initial,
                self.repulsion_activity.bounds,
                "repulsion_activity.bounds",
            ),
            rate("proximity.learning_rate", self.proximity.learning_rate),
            rate(
                "proximity.initial_learning_rate",
                self.proximity.initial_learning_rate,
            ),
            rate(
                "proximity.learning_rate_decay",
                self.proximity.learning_rate_decay,
            ),
            rate("attraction.learning_rate", self.attraction.learning_rate),
            rate("repulsion.learning_rate", self.repulsion.learning_rate),
            rate("actuator.learning_rate", self.actuator.learning_rate),
            rate("punishment.learning_rate", self.punishment.learning_rate),
        ];
        match self.colour.learning_rate {
            LearningRate::Fixed { rate: r } => all.push(rate("colour.learning_rate.rate", r)),
            LearningRate::Decaying { initial, decay } => {
                all.push(rate("colour.learning_rate.initial", initial));
                all.push(rate("colour.learning_rate.decay", decay));
            }
        }
        all
    }

    /// The values of [`ConarParams::bounded_values`] outside their range.
    pub fn out_of_bounds(&self) -> Vec<Bounded> {
        let mut all = self.bounded_values();
        all.retain(|b| !b.holds());
        all
    }
}

/// Lists every float of a serialised parameter table that is NaN or infinite.
fn non_finite(table: &toml::Table, prefix: &str, problems: &mut Vec<String>) {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            toml::Value::Float(f) if !f.is_finite() => {
                problems.push(format!("{path} must be a finite number"))
            }
            toml::Value::Table(inner) => non_finite(inner, &path, problems),
            toml::Value::Array(items)
                if items
                    .iter()
                    .any(|v| matches!(v, toml::Value::Float(f) if !f.is_finite())) =>
            {
                problems.push(format!("{path} must hold finite numbers"))
            }
            _ => {}
        }
    }
}

/// A change made to parameters of type `T`, in a test of their checks.
#[cfg(test)]
pub(crate) type Change<T> = fn(&mut T);

/// Checks a parameter check at its bound: each change in `refused`, made alone to `base`, makes
/// `problems` name its message, and each change in `allowed` leaves no problem.
#[cfg(test)]
pub(crate) fn assert_checks_at_their_bounds<T: Clone>(
    base: &T,
    problems: impl Fn(&T) -> Vec<String>,
    refused: &[(Change<T>, &str)],
    allowed: &[Change<T>],
) {
    assert_eq!(problems(base), Vec::<String>::new(), "the base is valid");
    for (change, message) in refused {
        let mut p = base.clone();
        change(&mut p);
        let found = problems(&p);
        assert!(
            found.iter().any(|f| f.contains(message)),
            "{message}: {found:?}"
        );
    }
    for (n, change) in allowed.iter().enumerate() {
        let mut p = base.clone();
        change(&mut p);
        assert_eq!(problems(&p), Vec::<String>::new(), "allowed change {n}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A variant is written as the name it is read by.
    #[test]
    fn variants_are_written_as_their_names() {
        for (variant, name) in [
            (Variant::Original, "original"),
            (Variant::Punishment, "punishment"),
            (Variant::Full, "full"),
        ] {
            assert_eq!(variant.to_string(), name);
            assert_eq!(name.parse::<Variant>(), Ok(variant));
        }
    }

    #[test]
    fn variants_carry_the_thesis_numbers() {
        let original = ConarParams::printed(Variant::Original);
        assert_eq!(original.columns, 25);
        assert_eq!(original.attraction.beta, 1.1);
        assert_eq!(original.repulsion.learning_rate, 0.4);
        assert!(!original.monotony.enabled && !original.reflex.random_extra);

        let punishment = ConarParams::printed(Variant::Punishment);
        assert_eq!(punishment.columns, 22);
        assert_eq!(punishment.repulsion.beta, 1.01);
        assert_eq!(punishment.attraction.learning_rate, 0.8);
        assert_eq!(punishment.repulsion.learning_rate, 0.65);
        assert_eq!(punishment.proximity.acceptance_reasoning, 0.63);
        assert_eq!(punishment.proximity.acceptance_learning, 0.26);
        assert_eq!(punishment.monotony.lambda_initial, 2300.0);
        assert!(!punishment.reasoning_control.enabled);

        let full = ConarParams::printed(Variant::Full);
        assert!(full.reasoning_control.enabled);
        assert_eq!(full.reasoning_control.dispersion_low, 0.007);
        assert_eq!(ConarParams::default(), ConarParams::full());
        for v in Variant::ALL {
            for r in Readings::ALL {
                let p = ConarParams::with_readings(v, r);
                assert_eq!((p.variant, p.readings), (v, r));
                assert!(p.validate().is_ok());
                assert_eq!(r.name().parse::<Readings>().unwrap(), r);
            }
            assert_eq!(ConarParams::for_variant(v).readings, Readings::Study);
            assert_eq!(v.name().parse::<Variant>().unwrap(), v);
        }
    }

    /// Ch. 3's PI has no proud neurons and learns from every contact (§3.5); ch. 4's has proud
    /// neurons and learns from repulsive contacts only (§4.3). The other PI numbers are shared.
    #[test]
    fn the_original_variant_has_chapter_3s_proximity_identifier() {
        let original = ConarParams::printed(Variant::Original).proximity;
        assert_eq!(original.model, ProximityModel::Chapter3);
        assert!(!original.proud_neurons);
        assert!(original.learn_from_attractive);
        let punishment = ConarParams::printed(Variant::Punishment).proximity;
        assert_eq!(punishment.model, ProximityModel::Chapter4);
        assert!(punishment.proud_neurons);
        assert!(!punishment.learn_from_attractive);
        assert_eq!(original.learning_rate, punishment.learning_rate);
    }

    #[test]
    fn the_study_readings_differ_from_the_printed_exactly_where_chosen() {
        for v in Variant::ALL {
            let mut study = ConarParams::for_variant(v);
            let printed = ConarParams::printed(v);
            assert_eq!(
                study.actuator.learning_inputs,
                ActuatorLearningInputs::Innate
            );
            assert_eq!(
                printed.actuator.learning_inputs,
                ActuatorLearningInputs::All
            );
            assert_eq!(
                (study.reasoning_control.y_a, study.reasoning_control.y_b),
                (0.04, 0.04)
            );
            assert_eq!(study.wiring.sensors_per_column, 3);
            assert_eq!(study.proximity.weight_init, [0.0, 0.07]);
            assert_eq!(study.attraction.beta, 1.01);
            study.readings = printed.readings;
            study.actuator.learning_inputs = printed.actuator.learning_inputs;
            study.reasoning_control.y_a = printed.reasoning_control.y_a;
            study.reasoning_control.y_b = printed.reasoning_control.y_b;
            study.wiring.sensors_per_column = printed.wiring.sensors_per_column;
            study.proximity.weight_init = printed.proximity.weight_init;
            study.attraction.beta = printed.attraction.beta;
            assert_eq!(study, printed, "{v}: nothing else differs");
        }
    }

    #[test]
    fn params_round_trip_through_json_and_toml() {
        for v in Variant::ALL {
            let p = ConarParams::for_variant(v);
            let json = serde_json::to_string(&p).unwrap();
            assert_eq!(serde_json::from_str::<ConarParams>(&json).unwrap(), p);
            let text = toml::to_string(&p).unwrap();
            assert_eq!(toml::from_str::<ConarParams>(&text).unwrap(), p);
        }
    }

    #[test]
    fn values_outside_their_documented_bounds_are_named_with_the_bound() {
        for v in Variant::ALL {
            for r in Readings::ALL {
                let p = ConarParams::with_readings(v, r);
                assert_eq!(p.out_of_bounds(), Vec::new(), "{v} {r:?}");
            }
        }
        let mut p = ConarParams::full();
        p.monotony.lambda_initial = 99999.0;
        p.colour.learning_rate = LearningRate::Fixed { rate: 1.5 };
        let out: Vec<String> = p.out_of_bounds().iter().map(|b| b.to_string()).collect();
        assert_eq!(
            out,
            [
                "monotony.lambda_initial = 99999 lies outside [2300, 8000] (monotony.lambda_bounds)",
                "colour.learning_rate.rate = 1.5 lies outside [0, 1] (learning rates and their decays)"
            ]
        );
        p.monotony.lambda_bounds = [2300.0, 100000.0];
        assert_eq!(
            p.out_of_bounds().len(),
            1,
            "the bound is the parameter's own"
        );
    }

    /// Each of `validate`'s checks refuses its parameter just outside the allowed values and
    /// names it, and accepts the value on the allowed side of the bound: counts of 0 where at
    /// least 1 is needed (and the actuator's 1 where 2 are), 0 where a positive number is, a
    /// range [0.6, 0.5] turned round (and [0.5, 0.5] allowed), and non-finite numbers alone
    /// or in a list.
    #[test]
    fn each_check_of_validate_sits_at_its_bound() {
        type Change = super::Change<ConarParams>;
        let base = ConarParams::default();
        let refused: [(Change, &str); 21] = [
            (|p| p.sensors = 0, "sensors must be at least 1"),
            (|p| p.columns = 0, "columns must be at least 1"),
            (
                |p| p.neurons_per_column = 0,
                "neurons_per_column must be at least 1",
            ),
            (
                |p| p.wiring.sensors_per_column = 0,
                "wiring.sensors_per_column must be",
            ),
            (
                |p| p.wiring.sensors_per_column = p.sensors + 1,
                "wiring.sensors_per_column must be",
            ),
            (|p| p.wiring.spread = 0.0, "wiring.spread must be positive"),
            (
                |p| p.actuator.neurons = 1,
                "actuator.neurons must be at least 2",
            ),
            (
                |p| p.actuator.slope = 0.0,
                "actuator.slope must be positive",
            ),
            (
                |p| p.proximity.dispersion = 0.0,
                "proximity.dispersion must be",
            ),
            (
                |p| p.reasoning_control.period = 0,
                "reasoning_control.period must be",
            ),
            (
                |p| p.reasoning_control.dispersion_low = 0.0,
                "reasoning_control.dispersion_low must be positive",
            ),
            (
                |p| p.monotony.lambda_bounds = [5.0, 4.0],
                "monotony.lambda_bounds must be",
            ),
            (|p| p.attraction.alpha = 0.0, "alpha must be positive"),
            (|p| p.repulsion.alpha = 0.0, "alpha must be positive"),
            (
                |p| p.proximity.weight_init = [0.6, 0.5],
                "proximity.weight_init must be",
            ),
            (
                |p| p.colour.weight_init = [0.6, 0.5],
                "colour.weight_init must be",
            ),
            (
                |p| p.proximity.activity_bounds = [0.6, 0.5],
                "proximity.activity_bounds must be",
            ),
            (
                |p| p.repulsion_activity.bounds = [0.6, 0.5],
                "repulsion_activity.bounds must be",
            ),
            (
                |p| p.wiring.spread = f64::NAN,
                "wiring.spread must be a finite number",
            ),
            (
                |p| p.colour.weight_init = [0.0, f64::INFINITY],
                "colour.weight_init must hold finite numbers",
            ),
            (
                |p| {
                    let m = &mut p.extensions.monotony_memory;
                    (m.enabled, m.distance_units, m.colour_units) = (true, 0, 0);
                },
                "extensions.monotony_memory needs distance_units or colour_units",
            ),
        ];
        let allowed: [Change; 9] = [
            |p| p.neurons_per_column = 1,
            |p| p.wiring.sensors_per_column = p.sensors,
            |p| p.wiring.sensors_per_column = 1,
            |p| p.actuator.neurons = 2,
            |p| p.monotony.lambda_bounds = [5.0, 5.0],
            |p| p.proximity.weight_init = [0.5, 0.5],
            |p| p.proximity.activity_bounds = [0.5, 0.5],
            |p| p.repulsion_activity.bounds = [0.5, 0.5],
            |p| {
                let m = &mut p.extensions.monotony_memory;
                (m.enabled, m.distance_units, m.colour_units) = (true, 0, 1);
            },
        ];
        super::assert_checks_at_their_bounds(&base, ConarParams::problems, &refused, &allowed);
    }

    /// The named constructors are their chapter's variant under the default readings: ch. 3
    /// without monotony, ch. 4 with it and without the reasoning control, ch. 5 with both.
    #[test]
    fn each_named_variant_is_its_chapters() {
        for (named, variant) in [
            (ConarParams::original(), Variant::Original),
            (ConarParams::punishment(), Variant::Punishment),
            (ConarParams::full(), Variant::Full),
        ] {
            assert_eq!(named, ConarParams::for_variant(variant), "{variant:?}");
        }
        let punishment = ConarParams::punishment();
        assert!(punishment.monotony.enabled && !punishment.reasoning_control.enabled);
        assert!(!ConarParams::original().monotony.enabled);
        assert!(ConarParams::full().reasoning_control.enabled);
    }

    #[test]
    fn validate_lists_problems() {
        let mut p = ConarParams::full();
        p.columns = 0;
        p.actuator.neurons = 1;
        let err = p.validate().unwrap_err();
        assert!(
            err.contains("columns") && err.contains("actuator.neurons"),
            "{err}"
        );
    }
}
