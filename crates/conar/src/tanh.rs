//! tanh, computed here instead of by the system's libm: the actuator's eq. (6) takes 30 of them
//! per iteration, and the call into libm was an eighth of the whole loop's time.
//!
//! The arithmetic is glibc's (2.36, `sysdeps/ieee754/dbl-64/s_tanh.c` over `s_expm1.c`, the
//! fdlibm algorithms), operation for operation, with a fused multiply-add exactly where glibc's
//! x86-64 build for processors with FMA (`__expm1_fma`, the variant it picks on this project's
//! machines) has one. The results are therefore the bits `f64::tanh` gave before on those
//! machines (the tests compare them over every branch), and now the same bits on every machine:
//! `f64::mul_add` is correctly rounded whether or not the processor has FMA.

/// glibc's constants (`s_expm1.c`): ln 2 split in a high part with trailing zeros and the rest,
/// 1/ln 2, and the coefficients of the rational approximation on [−ln2/2, ln2/2].
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
const INV_LN2: f64 = f64::from_bits(0x3ff7_1547_652b_82fe);
const Q1: f64 = f64::from_bits(0xbfa1_1111_1111_10f4);
const Q2: f64 = f64::from_bits(0x3f5a_01a0_19fe_5585);
const Q3: f64 = f64::from_bits(0xbf14_ce19_9eaa_dbb7);
const Q4: f64 = f64::from_bits(0x3ed0_cfca_86e6_5239);
const Q5: f64 = f64::from_bits(0xbe8a_fdb7_6e09_c32d);
const TINY: f64 = 1e-300;

/// tanh(x), bit for bit glibc's (see the module's documentation).
#[inline]
pub fn tanh(x: f64) -> f64 {
    tanh_with(x, f64::mul_add)
}

/// [`tanh`] of every value, in place: compiled for FMA where the processor has it, so that each
/// fused multiply-add is one instruction rather than a call.
pub fn tanh_in_place(values: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the one requirement of calling an `fma` function is a processor with FMA,
        // checked just above.
        #[allow(unsafe_code)]
        return unsafe { tanh_in_place_fma(values) };
    }
    for y in values {
        *y = tanh(*y);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
fn tanh_in_place_fma(values: &mut [f64]) {
    for y in values {
        *y = tanh_with(*y, f64::mul_add);
    }
}

/// [`tanh`] with `fma(a, b, c)` = a·b + c rounded once: `f64::mul_add`, which is an
/// instruction only in code compiled for FMA ([`tanh_in_place`]) and a library call elsewhere;
/// either is correctly rounded, so the bits are the same.
#[inline(always)]
pub(crate) fn tanh_with(x: f64, fma: impl Fn(f64, f64, f64) -> f64 + Copy) -> f64 {
    let bits = x.to_bits();
    let high = (bits >> 32) as u32;
    let ix = high & 0x7fff_ffff;
    let negative = high >> 31 != 0;
    if ix >= 0x7ff0_0000 {
        // ±∞ → ±1, NaN → NaN.
        return if negative {
            1.0 / x - 1.0
        } else {
            1.0 / x + 1.0
        };
    }
    let z = if ix < 0x4036_0000 {
        // |x| < 22
        if bits << 1 == 0 {
            return x; // ±0
        }
        if ix < 0x3c80_0000 {
            // |x| < 2⁻⁵⁵: tanh(x) = x(1 + x) to the last bit.
            return x * (1.0 + x);
        }
        if ix >= 0x3ff0_0000 {
            // |x| ≥ 1
            let t = expm1(2.0 * x.abs(), fma);
            1.0 - 2.0 / (t + 2.0)
        } else {
            let t = expm1(-2.0 * x.abs(), fma);
            -t / (t + 2.0)
        }
    } else {
        1.0 - TINY
    };
    if negative { -z } else { z }
}

/// glibc's expm1 (`__expm1_fma`), the branches tanh reaches and the others.
#[inline(always)]
fn expm1(x: f64, fma: impl Fn(f64, f64, f64) -> f64) -> f64 {
    let high = (x.to_bits() >> 32) as u32;
    let hx = high & 0x7fff_ffff;
    let negative = high >> 31 != 0;

    // Huge, infinite and NaN arguments, and those below −56 ln 2 (expm1 rounds to −1).
    if hx > 0x4043_6879 {
        if hx > 0x4086_2e41 {
            if hx > 0x7fef_ffff {
                if (hx & 0xf_ffff) | (x.to_bits() as u32) != 0 {
                    return x + x; // NaN
                }
                return if negative { -1.0 } else { x };
            }
            if x > f64::from_bits(0x4086_2e42_fefa_39ef) {
                return f64::INFINITY; // overflow
            }
        }
        if negative {
            return TINY - 1.0;
        }
    }

    // Argument reduction: x = k ln2 + r, |r| ≤ ln2/2, with the correction c of r's rounding.
    let (r, c, k) = if hx > 0x3fd6_2e42 {
        let (hi, lo, k) = if hx <= 0x3ff0_a2b1 {
            // |x| < 1.5 ln 2: k = ±1.
            if negative {
                (x + LN2_HI, -LN2_LO, -1)
            } else {
                (x - LN2_HI, LN2_LO, 1)
            }
        } else {
            let half = if negative { -0.5 } else { 0.5 };
            let k = (INV_LN2 * x + half) as i32;
            let t = f64::from(k);
            (fma(-t, LN2_HI, x), t * LN2_LO, k)
        };
        let r = hi - lo;
        (r, (hi - r) - lo, k)
    } else if hx < 0x3c90_0000 {
        // |x| < 2⁻⁵⁴: expm1(x) = x (glibc's x − ((1e300 + x) − (1e300 + x)) is x − 0).
        return x;
    } else {
        (x, 0.0, 0)
    };

    // The rational approximation of exp(r) − 1 on [−ln2/2, ln2/2], as glibc groups it.
    let hfx = 0.5 * r;
    let hxs = r * hfx;
    let r2 = fma(hxs, Q3, Q2);
    let r3 = fma(hxs, Q5, Q4);
    let h2 = hxs * hxs;
    let r1 = fma(hxs, Q1, 1.0);
    let h4 = h2 * h2;
    let r1 = fma(h4, r3, fma(h2, r2, r1));
    let t = fma(-r1, hfx, 3.0);
    let e = ((r1 - t) / fma(-r, t, 6.0)) * hxs;
    if k == 0 {
        return r - fma(e, r, -hxs);
    }
    let e = fma(e - c, r, -c) - hxs;
    match k {
        -1 => fma(r - e, 0.5, -0.5),
        1 if r < -0.25 => -2.0 * (e - (r + 0.5)),
        1 => fma(r - e, 2.0, 1.0),
        k if !(-1..=56).contains(&k) => {
            // 2^k (1 + r − e), then − 1.
            let y = 1.0 - (e - r);
            scale(y, k) - 1.0
        }
        k if k < 20 => {
            let t = f64::from_bits(u64::from(0x3ff0_0000 - (0x0020_0000u32 >> k)) << 32);
            scale(t - (e - r), k)
        }
        k => {
            let t = f64::from_bits(u64::from((0x3ff - k as u32) << 20) << 32);
            scale((r - (e + t)) + 1.0, k)
        }
    }
}

/// y · 2^k by adding k to the exponent field, as glibc does (no rounding; the callers' k keep
/// the result normal).
#[inline(always)]
fn scale(y: f64, k: i32) -> f64 {
    f64::from_bits(y.to_bits().wrapping_add((k as i64 as u64) << 52))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// (x, tanh x) as bits, recorded from glibc 2.36's `tanh` on x86-64 with FMA: every branch
    /// of tanh and expm1 that the actuator reaches, for both signs.
    const RECORDED: [(u64, u64); 64] = [
        (0x3c70000000000000, 0x3c70000000000000),
        (0xbc70000000000000, 0xbc70000000000000),
        (0x3c814b37f4b51f71, 0x3c814b37f4b51f71),
        (0xbc814b37f4b51f71, 0xbc814b37f4b51f71),
        (0x3ddb7cdfd9d7bdbb, 0x3ddb7cdfd9d7bdbb),
        (0xbddb7cdfd9d7bdbb, 0xbddb7cdfd9d7bdbb),
        (0x3f847ae147ae147b, 0x3f847ab48ae4595e),
        (0xbf847ae147ae147b, 0xbf847ab48ae4595e),
        (0x3fb999999999999a, 0x3fb983d7795f413a),
        (0xbfb999999999999a, 0xbfb983d7795f413a),
        (0x3fc5c28f5c28f5c3, 0x3fc58d8296a405bc),
        (0xbfc5c28f5c28f5c3, 0xbfc58d8296a405bc),
        (0x3fc62e42fefa3a07, 0x3fc5f619980c434e),
        (0xbfc62e42fefa3a07, 0xbfc5f619980c434e),
        (0x3fc999999999999a, 0x3fc9439830b3a590),
        (0xbfc999999999999a, 0xbfc9439830b3a590),
        (0x3fd3333333333333, 0x3fd2a4dda7d914fa),
        (0xbfd3333333333333, 0xbfd2a4dda7d914fa),
        (0x3fd5c28f5c28f5c3, 0x3fd4f563bf387da9),
        (0xbfd5c28f5c28f5c3, 0xbfd4f563bf387da9),
        (0x3fd62eb1c432ca58, 0x3fd555b7cb87b1cb),
        (0xbfd62eb1c432ca58, 0xbfd555b7cb87b1cb),
        (0x3fd6666666666666, 0x3fd5872d4a8651d6),
        (0xbfd6666666666666, 0xbfd5872d4a8651d6),
        (0x3fe0000000000000, 0x3fdd9353d7568af3),
        (0xbfe0000000000000, 0xbfdd9353d7568af3),
        (0x3fe09ba5e353f7cf, 0x3fde85fc59c34475),
        (0xbfe09ba5e353f7cf, 0xbfde85fc59c34475),
        (0x3fe0a3d70a3d70a4, 0x3fde92a312640003),
        (0xbfe0a3d70a3d70a4, 0xbfde92a312640003),
        (0x3fe8000000000000, 0x3fe45323e552f228),
        (0xbfe8000000000000, 0xbfe45323e552f228),
        (0x3feccccccccccccd, 0x3fe6ebe982d6605d),
        (0xbfeccccccccccccd, 0xbfe6ebe982d6605d),
        (0x3feff7ced916872b, 0x3fe85b89494cdea1),
        (0xbfeff7ced916872b, 0xbfe85b89494cdea1),
        (0x3ff0000000000000, 0x3fe85efab514f394),
        (0xbff0000000000000, 0xbfe85efab514f394),
        (0x3ff3333333333333, 0x3feaad4c6d28dcaf),
        (0xbff3333333333333, 0xbfeaad4c6d28dcaf),
        (0x3ffb333333333333, 0x3fedeedf00d3e7f5),
        (0xbffb333333333333, 0xbfedeedf00d3e7f5),
        (0x4004000000000000, 0x3fef9258260a71c2),
        (0xc004000000000000, 0xbfef9258260a71c2),
        (0x400a666666666666, 0x3fefe9bdf44f7c03),
        (0xc00a666666666666, 0xbfefe9bdf44f7c03),
        (0x4014000000000000, 0x3fefff419668df11),
        (0xc014000000000000, 0xbfefff419668df11),
        (0x401c000000000000, 0x3feffffc832750f2),
        (0xc01c000000000000, 0xbfeffffc832750f2),
        (0x4023666666666666, 0x3feffffffbf7a672),
        (0xc023666666666666, 0xbfeffffffbf7a672),
        (0x4024000000000000, 0x3feffffffdc96f35),
        (0xc024000000000000, 0xbfeffffffdc96f35),
        (0x402e000000000000, 0x3feffffffffff96a),
        (0xc02e000000000000, 0xbfeffffffffff96a),
        (0x4033000000000000, 0x3fefffffffffffff),
        (0xc033000000000000, 0xbfefffffffffffff),
        (0x4034000000000000, 0x3ff0000000000000),
        (0xc034000000000000, 0xbff0000000000000),
        (0x4035e66666666666, 0x3ff0000000000000),
        (0xc035e66666666666, 0xbff0000000000000),
        (0x4037000000000000, 0x3ff0000000000000),
        (0xc037000000000000, 0xbff0000000000000),
    ];

    #[test]
    fn gives_the_recorded_bits_on_every_machine() {
        for &(x, y) in &RECORDED {
            let x = f64::from_bits(x);
            assert_eq!(tanh(x).to_bits(), y, "tanh({x:e})");
        }
    }

    /// Whether `f64::tanh` here is the glibc build this module reproduces: only then can its
    /// bits be the reference for the wide comparison below.
    fn libm_is_the_reference() -> bool {
        RECORDED
            .iter()
            .all(|&(x, y)| f64::from_bits(x).tanh().to_bits() == y)
    }

    fn check(x: f64) {
        let ours = tanh(x);
        let theirs = x.tanh();
        assert!(
            ours.to_bits() == theirs.to_bits() || (ours.is_nan() && theirs.is_nan()),
            "tanh({x:e} = {:#x}): ours {ours:e} ({:#x}), libm {theirs:e} ({:#x})",
            x.to_bits(),
            ours.to_bits(),
            theirs.to_bits()
        );
    }

    #[test]
    fn agrees_with_glibc_on_every_branch() {
        if !libm_is_the_reference() {
            eprintln!("skipped: the system libm is not glibc 2.36's FMA build");
            return;
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        // Each branch of tanh and of expm1 (k = 0, ±1, −2, 2..19, 20..56, > 56), their
        // boundaries, and magnitudes from subnormal to beyond 22.
        let edges = [
            0.0,
            2.0f64.powi(-55),
            2.0f64.powi(-54),
            0.173_286_795_139_986_32,
            0.25,
            0.346_573_590_279_972_64,
            0.5,
            0.519_860_385_419_959,
            0.75,
            1.0,
            1.5,
            2.0,
            6.9,
            7.0,
            10.0,
            19.4,
            19.5,
            20.0,
            22.0,
            30.0,
            709.0,
            710.0,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ];
        for &e in &edges {
            for ulps in -3i64..=3 {
                let x = f64::from_bits(e.to_bits().wrapping_add_signed(ulps));
                check(x);
                check(-x);
            }
        }
        for special in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -0.0] {
            check(special);
        }
        let mut batch = Vec::new();
        for _ in 0..400_000 {
            // Uniform in [−25, 25], and log-uniform magnitudes from 2⁻⁶⁰ to 2⁵.
            let uniform = rng.random_range(-25.0..25.0);
            let magnitude = 2.0f64.powf(rng.random_range(-60.0..5.0));
            let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
            check(uniform);
            check(sign * magnitude);
            batch.extend([uniform, sign * magnitude]);
        }
        // The batch form (compiled for FMA where there is FMA) gives the same bits.
        let mut ours = batch.clone();
        tanh_in_place(&mut ours);
        for (x, y) in batch.iter().zip(&ours) {
            assert_eq!(y.to_bits(), x.tanh().to_bits(), "tanh_in_place({x:e})");
        }
    }

    #[test]
    fn is_odd_bounded_and_monotone() {
        let mut last = -1.0;
        for i in -4000..=4000 {
            let x = i as f64 / 100.0;
            let y = tanh(x);
            assert_eq!(y.to_bits(), (-tanh(-x)).to_bits(), "{x}");
            assert!(
                (-1.0..=1.0).contains(&y) && y >= last,
                "{x}: {y} after {last}"
            );
            assert!((y - x.tanh()).abs() <= 2.0 * f64::EPSILON, "{x}");
            last = y;
        }
        assert_eq!(tanh(f64::INFINITY), 1.0);
        assert_eq!(tanh(f64::NEG_INFINITY), -1.0);
        assert!(tanh(f64::NAN).is_nan());
    }
}
