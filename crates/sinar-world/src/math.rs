//! The world's elementary functions: every sine, cosine, arc tangent, hypotenuse, exponential
//! and logarithm the world computes goes through here, so that which implementation computes
//! them is one choice.
//!
//! None of these is correctly rounded in every implementation, so two implementations may
//! differ in the last bit for a few arguments, and a run, being chaotic, parts from there on.
//! Two are available:
//!
//! * the platform's (the default natively): Rust's `f64` methods, which call the system's C
//!   library (glibc on Linux). Every figure in the documentation was produced with it. Its bits
//!   are the same wherever the C library's are (glibc has kept these functions' results since
//!   its 2.28).
//! * the portable one (the feature `portable-math`, and always on `wasm32`): the `libm` crate,
//!   plain Rust with no dependence on the target or the C library, so the same bits on every
//!   machine and in a browser page. A native build with the feature runs exactly as the page.
//!
//! The controller needs none of these: its exp and tanh are computed in `conar` itself with the
//! same bits everywhere.

#[cfg(not(any(feature = "portable-math", target_arch = "wasm32")))]
mod imp {
    pub const IMPLEMENTATION: &str = "platform";
    pub fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    pub fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    pub fn hypot(x: f64, y: f64) -> f64 {
        x.hypot(y)
    }
    pub fn exp(x: f64) -> f64 {
        x.exp()
    }
    pub fn ln(x: f64) -> f64 {
        x.ln()
    }
}

#[cfg(any(feature = "portable-math", target_arch = "wasm32"))]
mod imp {
    pub const IMPLEMENTATION: &str = "portable";
    pub fn sin_cos(x: f64) -> (f64, f64) {
        (libm::sin(x), libm::cos(x))
    }
    pub fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    pub fn hypot(x: f64, y: f64) -> f64 {
        libm::hypot(x, y)
    }
    pub fn exp(x: f64) -> f64 {
        libm::exp(x)
    }
    pub fn ln(x: f64) -> f64 {
        libm::log(x)
    }
}

/// Which implementation this build uses: `"platform"` or `"portable"` (see the module's
/// documentation). Written into fingerprints' reports so that two of them can be compared.
pub const IMPLEMENTATION: &str = imp::IMPLEMENTATION;

/// (sin x, cos x), x in radians.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    imp::sin_cos(x)
}

/// The angle of (x, y) from +x in radians, in (−π, π].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    imp::atan2(y, x)
}

/// √(x² + y²) without undue overflow or underflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    imp::hypot(x, y)
}

/// eˣ.
#[inline]
pub fn exp(x: f64) -> f64 {
    imp::exp(x)
}

/// The natural logarithm.
#[inline]
pub fn ln(x: f64) -> f64 {
    imp::ln(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values every correct implementation gives exactly: the functions' exact points.
    #[test]
    fn exact_points() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(atan2(0.0, 1.0), 0.0);
        assert_eq!(atan2(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(hypot(3.0, 4.0), 5.0);
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(ln(1.0), 0.0);
    }

    /// Both implementations agree within an ulp or two over the ranges the world uses: the
    /// headings (any angle in radians within a few turns), the ziggurat's arguments.
    #[test]
    fn within_two_ulps_of_the_other_implementation() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        for i in 0..20_000 {
            let x = -20.0 + 40.0 * f64::from(i) / 20_000.0 + 1e-7;
            let (s, c) = sin_cos(x);
            assert!(
                ulps(s, libm::sin(x)) <= 2 && ulps(s, x.sin()) <= 2,
                "sin {x}"
            );
            assert!(
                ulps(c, libm::cos(x)) <= 2 && ulps(c, x.cos()) <= 2,
                "cos {x}"
            );
            let y = 1.0 + x;
            assert!(ulps(atan2(y, x), y.atan2(x)) <= 2, "atan2 {y} {x}");
            assert!(ulps(hypot(x, y), x.hypot(y)) <= 2, "hypot {x} {y}");
            let u = (f64::from(i) + 0.5) / 20_000.0;
            assert!(ulps(ln(u), u.ln()) <= 2, "ln {u}");
            assert!(
                ulps(exp(-x * x / 2.0), (-x * x / 2.0).exp()) <= 2,
                "exp {x}"
            );
        }
    }
}
