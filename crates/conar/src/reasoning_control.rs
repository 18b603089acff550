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
