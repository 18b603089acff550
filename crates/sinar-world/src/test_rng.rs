//! A tiny xorshift so tests do not depend on rand's API for their own randomness: the unit tests
//! use it as `crate::test_rng::Xs`, the integration tests through `tests/common`.

/// xorshift64 (13, 7, 17); the state must not be 0.
pub struct Xs(pub u64);

#[allow(dead_code)] // Each test binary uses its own part.
impl Xs {
    /// The next state.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in [0, 1), from the state's top 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// One of the `steps` values lo, lo + step, …: coarse values make ties, parallels, tangents
    /// and endpoint hits common.
    pub fn coarse(&mut self, steps: u64, lo: f64, step: f64) -> f64 {
        ((self.next_u64() >> 11) % steps) as f64 * step + lo
    }
}
