//! Monotony detection (ch. 4.2) and the state of learning by punishment (ch. 4.6).

use crate::params::{BetaRecovery, MonotonyParams, PunishmentParams};
use serde::{Deserialize, Serialize};

/// Counts the iterations since the last contact and fires when they exceed λ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MonotonyDetector {
    /// λ(n), the interval (iterations) that makes a monotony.
    lambda: f64,
    /// Iterations since the last contact (or the last monotony).
    since_contact: u64,
}

impl MonotonyDetector {
    /// λ(0) = `monotony.lambda_initial`, no iteration counted yet.
    pub fn new(params: &MonotonyParams) -> Self {
        Self {
            lambda: params.lambda_initial,
            since_contact: 0,
        }
    }

    /// A contact restarts the count.
    pub fn contact(&mut self) {
        self.since_contact = 0;
    }

    /// One iteration without contact. Returns true on a monotony, which restarts the count and
    /// grows λ: λ(n+1) = λ(n) + 0.2 λ(n), within its bounds.
    pub fn tick(&mut self, params: &MonotonyParams) -> bool {
        self.since_contact += 1;
        if (self.since_contact as f64) <= self.lambda {
            return false;
        }
        self.since_contact = 0;
        let [lo, hi] = params.lambda_bounds;
        self.lambda = (self.lambda + params.lambda_growth * self.lambda).clamp(lo, hi);
        true
    }

    /// λ(n), iterations without contact that make a monotony.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// Iterations since the last contact or the last monotony.
    pub fn since_contact(&self) -> u64 {
        self.since_contact
    }

    /// Sets λ (a parameter change between phases, e.g. λ(0) = 8000 in a test phase).
    pub fn set_lambda(&mut self, lambda: f64) {
        self.lambda = lambda;
    }
}

/// β(n) of RR after punishment: set to β1, then brought back towards β0 each iteration (§4.6).
///
/// Printed as β(n) = β(n) + η_β β0, which would move β further from β0 = 1.01 after it was set to
/// β1 = 2.5. Read as a linear fall, β ← max(β0, β − η_β β0), or as the exponential return of the
/// thesis's other updates, β ← β + η_β (β0 − β) (`punishment.beta_recovery`). Below β0, β is
/// raised to it.
pub fn recover_beta(beta: f64, beta0: f64, params: &PunishmentParams) -> f64 {
    if beta <= beta0 {
        return beta0;
    }
    match params.beta_recovery {
        BetaRecovery::Linear => (beta - params.beta_recovery_rate * beta0).max(beta0),
        BetaRecovery::Exponential => (beta + params.beta_recovery_rate * (beta0 - beta)).max(beta0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fires_after_lambda_quiet_iterations_and_grows_lambda() {
        let params = MonotonyParams::default();
        let mut m = MonotonyDetector::new(&params);
        for _ in 0..2300 {
            assert!(!m.tick(&params));
        }
        assert!(m.tick(&params));
        assert!((m.lambda() - 2760.0).abs() < 1e-9);
        assert_eq!(m.since_contact(), 0);
        // A contact restarts the count.
        for _ in 0..2000 {
            m.tick(&params);
        }
        m.contact();
        for _ in 0..2760 {
            assert!(!m.tick(&params));
        }
        assert!(m.tick(&params));
        assert!((m.lambda() - 3312.0).abs() < 1e-9);
    }

    /// The count of quiet iterations is what `since_contact` reports between monotonies, and a
    /// λ set between phases is the one the next monotony waits for. λ = 3 (below the bounds
    /// [2300, 8000]): ticks 1-3 count 1, 2, 3 ≤ λ; tick 4 counts 4 > 3, a monotony, and
    /// λ ← 3 + 0.2·3 = 3.6, raised to the lower bound 2300.
    #[test]
    fn the_count_is_reported_and_a_set_lambda_is_waited_for() {
        let params = MonotonyParams::default();
        let mut m = MonotonyDetector::new(&params);
        for n in 1..=5 {
            assert!(!m.tick(&params));
            assert_eq!(m.since_contact(), n);
        }
        m.contact();
        assert_eq!(m.since_contact(), 0);
        m.set_lambda(3.0);
        assert_eq!(m.lambda(), 3.0);
        for n in 1..=3 {
            assert!(!m.tick(&params), "tick {n}");
        }
        assert!(m.tick(&params));
        assert_eq!(m.lambda(), 2300.0);
        assert_eq!(m.since_contact(), 0);
    }

    /// β at or below β0 is raised to β0 (β0 = 1.01): 1.01 stays 1.01, 0.5 becomes 1.01.
    /// Just above it, the linear fall stops at β0: 1.011 − 0.002·1.01 = 1.00898 < β0 → 1.01.
    #[test]
    fn beta_never_falls_below_beta0() {
        let params = PunishmentParams::default();
        assert_eq!(recover_beta(1.01, 1.01, &params), 1.01);
        assert_eq!(recover_beta(0.5, 1.01, &params), 1.01);
        assert_eq!(recover_beta(1.011, 1.01, &params), 1.01);
    }

    #[test]
    fn lambda_is_capped() {
        let params = MonotonyParams::default();
        let mut m = MonotonyDetector::new(&params);
        let mut seen = Vec::new();
        for _ in 0..10 {
            while !m.tick(&params) {}
            seen.push(m.lambda());
        }
        // 2300 · 1.2^k: 2760, 3312, 3974.4, 4769.28, 5723.136, 6867.76, then 8000.
        assert!((seen[5] - 6867.7632).abs() < 1e-6, "{seen:?}");
        assert_eq!(seen[6], 8000.0);
        assert_eq!(seen[9], 8000.0);
    }

    #[test]
    fn beta_returns_linearly_to_beta0() {
        let params = PunishmentParams::default();
        let mut beta = 2.5;
        beta = recover_beta(beta, 1.01, &params);
        assert!((beta - (2.5 - 0.002 * 1.01)).abs() < 1e-15);
        let mut steps = 1;
        while beta > 1.01 {
            beta = recover_beta(beta, 1.01, &params);
            steps += 1;
        }
        assert_eq!(beta, 1.01);
        // (2.5 − 1.01) / 0.00202 ≈ 737.6 iterations.
        assert_eq!(steps, 738);
    }

    #[test]
    fn beta_returns_exponentially_to_beta0() {
        let params = PunishmentParams {
            beta_recovery: BetaRecovery::Exponential,
            ..PunishmentParams::default()
        };
        let mut beta = recover_beta(2.5, 1.01, &params);
        assert!((beta - (2.5 + 0.002 * (1.01 - 2.5))).abs() < 1e-15);
        // After 1/η_β = 500 iterations about 1/e of the excursion is left.
        for _ in 1..500 {
            beta = recover_beta(beta, 1.01, &params);
        }
        let left = (beta - 1.01) / (2.5 - 1.01);
        assert!((left - (-1.0f64).exp()).abs() < 2e-3, "{left}");
        assert!(beta > 1.01);
        assert_eq!(recover_beta(1.0, 1.01, &params), 1.01);
    }
}
