//! PI Reasoning Control Repertoire (ch. 5.2): adjusts the dispersion ϕ(n) and the acceptance
//! Θ(n) of every PI neuron from how many columns are strongly or weakly active.

use crate::params::ReasoningControlParams;
use serde::{Deserialize, Serialize};

/// Which branch of eqs. (22) and (25) of ch. 5 applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlBranch {
    /// ψ(n) > ψ̄: many strongly active columns, a risky configuration; PI is made sparse.
    ManyActive,
    /// v(n) > v̄: almost every column weakly active; ϕ and Θ return slowly.
    FewActive,
    /// Otherwise; ϕ and Θ return quickly.
    Ordinary,
}

impl ControlBranch {
    /// The branch's position in [`crate::diagnostics::Diagnostics::control_branches`]: 0, 1, 2
    /// in the order of the variants.
    pub fn index(self) -> usize {
        match self {
            ControlBranch::ManyActive => 0,
            ControlBranch::FewActive => 1,
            ControlBranch::Ordinary => 2,
        }
    }
}

/// Eq. (23, ch. 5): ψ(n), the number of columns whose winner outputs more than ȳ_a.
pub fn strongly_active(outputs: &[f64], y_a: f64) -> usize {
    outputs.iter().filter(|&&y| y > y_a).count()
}

/// Eq. (24, ch. 5): v(n), the number of columns whose winner outputs less than ȳ_b.
pub fn weakly_active(outputs: &[f64], y_b: f64) -> usize {
    outputs.iter().filter(|&&y| y < y_b).count()
}

/// ϕ(n) and Θ(n), and the counts that drove their last change.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReasoningControl {
    /// ϕ(n), the dispersion of every PI neuron's modulator (eq. 16; eq. 22 of ch. 5).
    pub dispersion: f64,
    /// Θ(n), the acceptance radius of every proud PI neuron (eq. 17; eq. 25 of ch. 5).
    pub acceptance: f64,
    /// ψ(n) of the last control iteration (eq. 23, ch. 5).
    pub psi: usize,
    /// v(n) of the last control iteration (eq. 24, ch. 5).
    pub v: usize,
    /// The branch of eqs. (22) and (25) of ch. 5 that applied last, if the control has run.
    pub last_branch: Option<ControlBranch>,
}

impl ReasoningControl {
    /// ϕ(0) = ϕ̂ and Θ(0) = Θ̂.
    pub fn new(params: &ReasoningControlParams) -> Self {
        Self {
            dispersion: params.dispersion_high,
            acceptance: params.acceptance_high,
            psi: 0,
            v: 0,
            last_branch: None,
        }
    }

    /// One iteration of the control on the PI winners' outputs: eqs. (22)-(25) of ch. 5.
    pub fn update(&mut self, outputs: &[f64], params: &ReasoningControlParams) -> ControlBranch {
        let branch = self.classify(outputs, params);
        self.apply(branch, params);
        branch
    }

    /// Eqs. (23), (24) of ch. 5 and the branch they select (ψ(n) > ψ̄, then v(n) > v̄).
    pub fn classify(&mut self, outputs: &[f64], params: &ReasoningControlParams) -> ControlBranch {
        let columns = outputs.len() as f64;
        self.psi = strongly_active(outputs, params.y_a);
        self.v = weakly_active(outputs, params.y_b);
        let psi_bar = params.psi_bar_fraction * columns;
        let v_bar = params.v_bar_fraction * columns;
        let branch = if self.psi as f64 > psi_bar {
            ControlBranch::ManyActive
        } else if self.v as f64 > v_bar {
            ControlBranch::FewActive
        } else {
            ControlBranch::Ordinary
        };
        self.last_branch = Some(branch);
        branch
    }

    /// Eqs. (22) and (25) of ch. 5 on ϕ(n) and Θ(n) for `branch`.
    pub fn apply(&mut self, branch: ControlBranch, params: &ReasoningControlParams) {
        // Eq. (22, ch. 5).
        self.dispersion += match branch {
            ControlBranch::ManyActive => params.alpha1 * (params.dispersion_low - self.dispersion),
            ControlBranch::FewActive => params.alpha2 * (params.dispersion_high - self.dispersion),
            ControlBranch::Ordinary => params.alpha3 * (params.dispersion_high - self.dispersion),
        };
        // Eq. (25, ch. 5).
        self.acceptance = match branch {
            ControlBranch::ManyActive => params.acceptance_low,
            ControlBranch::FewActive => {
                self.acceptance + params.beta1 * (params.acceptance_high - self.acceptance)
            }
            ControlBranch::Ordinary => params.acceptance_high,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outputs(strong: usize, weak: usize, middling: usize) -> Vec<f64> {
        let mut v = vec![0.5; strong];
        v.extend(std::iter::repeat_n(0.05, weak));
        v.extend(std::iter::repeat_n(0.2, middling));
        v
    }

    #[test]
    fn counts_follow_eqs_23_and_24() {
        let y = outputs(3, 4, 5);
        assert_eq!(strongly_active(&y, 0.3), 3);
        assert_eq!(weakly_active(&y, 0.1), 4);
    }

    #[test]
    fn many_active_columns_make_pi_sparse() {
        let params = ReasoningControlParams::default();
        let mut c = ReasoningControl::new(&params);
        // 13 of 22 columns above 0.3: ψ = 13 > 0.55·22 = 12.1.
        let branch = c.update(&outputs(13, 0, 9), &params);
        assert_eq!(branch, ControlBranch::ManyActive);
        assert!((c.dispersion - (0.4 + 0.9 * (0.007 - 0.4))).abs() < 1e-15);
        assert_eq!(c.acceptance, 0.2);
    }

    #[test]
    fn few_active_columns_recover_slowly() {
        let params = ReasoningControlParams::default();
        let mut c = ReasoningControl::new(&params);
        c.update(&outputs(13, 0, 9), &params);
        let (phi, theta) = (c.dispersion, c.acceptance);
        // 21 of 22 below 0.1: v = 21 > 0.93·22 = 20.46.
        let branch = c.update(&outputs(0, 21, 1), &params);
        assert_eq!(branch, ControlBranch::FewActive);
        assert!((c.dispersion - (phi + 0.03 * (0.4 - phi))).abs() < 1e-15);
        assert!((c.acceptance - (theta + 0.08 * (0.63 - theta))).abs() < 1e-15);
    }

    /// ψ̄ = 0.55 l and v̄ = 0.93 l (ch. 5.3, printed "ȳ_a = 0.55 l; ȳ_b = 0.93 l"), l = 22:
    /// ψ̄ = 12.1, v̄ = 20.46. Counts between the two thresholds tell them apart: with ψ̄ and v̄
    /// swapped (ψ̄ = 20.46, v̄ = 12.1) each case below takes another branch.
    ///   ψ = 15 (> 12.1), v = 0: many active. From ϕ(0) = 0.4, Θ(0) = 0.63:
    ///     ϕ = 0.4 + 0.9·(0.007 − 0.4) = 0.4 − 0.3537 = 0.0463; Θ = Θ̃ = 0.2.
    ///     (Swapped: 15 ≤ 20.46 and 0 ≤ 12.1, ordinary: ϕ = 0.4, Θ = 0.63.)
    ///   then ψ = 0, v = 15 (≤ 20.46): ordinary.
    ///     ϕ = 0.0463 + 0.4·(0.4 − 0.0463) = 0.0463 + 0.14148 = 0.18778; Θ = Θ̂ = 0.63.
    ///     (Swapped: 15 > 12.1, few active: ϕ = 0.0463 + 0.03·0.3537 = 0.056911,
    ///     Θ = 0.2 + 0.08·0.43 = 0.2344.)
    ///   then ψ = 0, v = 21 (> 20.46): few active.
    ///     ϕ = 0.18778 + 0.03·(0.4 − 0.18778) = 0.18778 + 0.0063666 = 0.1941466;
    ///     Θ = 0.63 + 0.08·(0.63 − 0.63) = 0.63.
    ///   then ψ = 12 (≤ 12.1), v = 10 (≤ 20.46): ordinary, Θ stays Θ̂ = 0.63 and
    ///     ϕ = 0.1941466 + 0.4·(0.4 − 0.1941466) = 0.1941466 + 0.08234136 = 0.27648796.
    #[test]
    fn psi_bar_and_v_bar_are_0_55_and_0_93_of_the_columns() {
        let params = ReasoningControlParams::default();
        let mut c = ReasoningControl::new(&params);
        let step = |c: &mut ReasoningControl, strong, weak, middling| {
            let branch = c.update(&outputs(strong, weak, middling), &params);
            (branch, c.psi, c.v, c.dispersion, c.acceptance)
        };
        let close = |got: f64, want: f64| (got - want).abs() < 1e-12;

        let (branch, psi, v, phi, theta) = step(&mut c, 15, 0, 7);
        assert_eq!((branch, psi, v), (ControlBranch::ManyActive, 15, 0));
        assert!(close(phi, 0.0463) && close(theta, 0.2), "{phi} {theta}");

        let (branch, psi, v, phi, theta) = step(&mut c, 0, 15, 7);
        assert_eq!((branch, psi, v), (ControlBranch::Ordinary, 0, 15));
        assert!(close(phi, 0.18778) && close(theta, 0.63), "{phi} {theta}");

        let (branch, psi, v, phi, theta) = step(&mut c, 0, 21, 1);
        assert_eq!((branch, psi, v), (ControlBranch::FewActive, 0, 21));
        assert!(close(phi, 0.1941466) && close(theta, 0.63), "{phi} {theta}");

        let (branch, psi, v, phi, theta) = step(&mut c, 12, 10, 0);
        assert_eq!((branch, psi, v), (ControlBranch::Ordinary, 12, 10));
        assert!(
            close(phi, 0.27648796) && close(theta, 0.63),
            "{phi} {theta}"
        );
    }

    /// Eqs. (23)-(24) count strictly: a winner at exactly ȳ_a is not strongly active and one at
    /// exactly ȳ_b is not weakly active. Outputs 0.3 (= ȳ_a), 0.1 (= ȳ_b), 0.5 and 0.05:
    /// ψ = 1 (only 0.5 > 0.3), v = 1 (only 0.05 < 0.1).
    #[test]
    fn a_winner_at_a_threshold_is_not_counted() {
        let y = [0.3, 0.1, 0.5, 0.05];
        assert_eq!(strongly_active(&y, 0.3), 1);
        assert_eq!(weakly_active(&y, 0.1), 1);
    }

    /// Eqs. (22) and (25) compare strictly: ψ(n) > ψ̄ and v(n) > v̄. With the thesis's 0.55 l
    /// and 0.93 l over l = 22 no count equals a threshold (12.1, 20.46), so fractions of one
    /// half are set here: ψ̄ = v̄ = 0.5·22 = 11.
    ///   ψ = 11, v = 0: 11 > 11 is false, and so is 0 > 11: ordinary (ϕ = 0.4 + 0.4·0 = 0.4,
    ///   Θ = Θ̂ = 0.63); ψ = 12: many active.
    ///   ψ = 0, v = 11: ordinary; v = 12: few active.
    #[test]
    fn the_branches_need_more_than_the_threshold() {
        let params = ReasoningControlParams {
            psi_bar_fraction: 0.5,
            v_bar_fraction: 0.5,
            ..ReasoningControlParams::default()
        };
        let mut c = ReasoningControl::new(&params);
        let mut branch =
            |strong, weak| c.classify(&outputs(strong, weak, 22 - strong - weak), &params);
        assert_eq!(branch(11, 0), ControlBranch::Ordinary);
        assert_eq!(branch(12, 0), ControlBranch::ManyActive);
        assert_eq!(branch(0, 11), ControlBranch::Ordinary);
        assert_eq!(branch(0, 12), ControlBranch::FewActive);
        let mut c = ReasoningControl::new(&params);
        c.update(&outputs(11, 0, 11), &params);
        assert_eq!((c.dispersion, c.acceptance), (0.4, 0.63));
    }

    /// The branches' indices are the diagnostics' columns: [ψ > ψ̄, v > v̄, otherwise].
    #[test]
    fn branch_indices_are_the_order_of_eq_22() {
        assert_eq!(ControlBranch::ManyActive.index(), 0);
        assert_eq!(ControlBranch::FewActive.index(), 1);
        assert_eq!(ControlBranch::Ordinary.index(), 2);
    }

    #[test]
    fn otherwise_recover_quickly() {
        let params = ReasoningControlParams::default();
        let mut c = ReasoningControl::new(&params);
        c.update(&outputs(13, 0, 9), &params);
        let phi = c.dispersion;
        let branch = c.update(&outputs(5, 10, 7), &params);
        assert_eq!(branch, ControlBranch::Ordinary);
        assert!((c.dispersion - (phi + 0.4 * (0.4 - phi))).abs() < 1e-15);
        assert_eq!(c.acceptance, 0.63);
    }
}
