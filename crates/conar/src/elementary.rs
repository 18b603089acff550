//! exp and tanh, computed here instead of by the system's libm. The controller takes about 50
//! of them per iteration (the PI modulator of eq. 16, the actuator's eq. 6), and the calls into
//! libm were a sixth of the whole loop's time.
//!
//! The arithmetic is glibc's (2.36): `sysdeps/ieee754/dbl-64/e_exp.c` (from Arm's
//! optimized-routines, MIT licence) for exp, and `s_tanh.c` over `s_expm1.c` (fdlibm, Sun's
//! permissive licence) for tanh, operation for operation, with a fused multiply-add exactly where
//! glibc's x86-64 build for processors with FMA (`__exp_fma`, `__expm1_fma`, the variants it
//! picks on this project's machines) has one. The results are therefore the bits `f64::exp` and
//! `f64::tanh` gave before on those machines (the tests compare them over every branch), and now
//! the same bits on every machine: `f64::mul_add` is correctly rounded whether or not the
//! processor has FMA.

/// e^x, bit for bit glibc's (see the module's documentation).
#[inline]
pub fn exp(x: f64) -> f64 {
    one(x, Function::Exp)
}

/// [`exp`] of every value, in place (see `in_place`).
pub fn exp_in_place(values: &mut [f64]) {
    in_place(values, Function::Exp);
}

/// tanh(x), bit for bit glibc's (see the module's documentation).
#[inline]
pub fn tanh(x: f64) -> f64 {
    one(x, Function::Tanh)
}

/// [`tanh`] of every value, in place (see `in_place`).
pub fn tanh_in_place(values: &mut [f64]) {
    in_place(values, Function::Tanh);
}

/// The functions of this module.
#[derive(Clone, Copy)]
enum Function {
    Exp,
    Tanh,
}

#[inline]
fn one(x: f64, f: Function) -> f64 {
    let mut y = x;
    in_place(std::slice::from_mut(&mut y), f);
    y
}

/// `f` of every value, in place: compiled for AVX2 and FMA where the processor has them, so
/// that each fused multiply-add is one instruction rather than a library call and tanh takes
/// four values at once. Elsewhere `f64::mul_add` is a call, correctly rounded too: the same bits.
fn in_place(values: &mut [f64], f: Function) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the one requirement of calling an `avx2,fma` function is a processor with
        // both, checked just above.
        #[allow(unsafe_code)]
        return unsafe { in_place_avx2_fma(values, f) };
    }
    in_place_portable(values, f);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn in_place_avx2_fma(values: &mut [f64], f: Function) {
    in_place_portable(values, f);
}

#[inline(always)]
fn in_place_portable(values: &mut [f64], f: Function) {
    match f {
        Function::Exp => {
            for y in values {
                *y = exp_with(*y, f64::mul_add);
            }
        }
        Function::Tanh => tanh_all(values, f64::mul_add),
    }
}

/// glibc's `__exp_data` for a table of N = 128 entries: N/ln 2, −ln 2/N in two parts, the
/// polynomial's last four coefficients, the rounding shift 1.5·2⁵², and for each i < N the pair
/// (tail, bits of 2^(i/N) − i·2⁴⁵) that makes 2^(i/N) ≈ scale·(1 + tail).
const EXP_INV_LN2_N: f64 = f64::from_bits(0x4067_1547_652b_82fe);
const EXP_NEG_LN2_HI_N: f64 = f64::from_bits(0xbf76_2e42_fefa_0000);
const EXP_NEG_LN2_LO_N: f64 = f64::from_bits(0xbd0c_f79a_bc9e_3b3a);
const EXP_C2: f64 = f64::from_bits(0x3fdf_ffff_ffff_fdbd);
const EXP_C3: f64 = f64::from_bits(0x3fc5_5555_5555_543c);
const EXP_C4: f64 = f64::from_bits(0x3fa5_5555_cf17_2b91);
const EXP_C5: f64 = f64::from_bits(0x3f81_1111_67a4_d017);
const EXP_SHIFT: f64 = f64::from_bits(0x4338_0000_0000_0000);
#[rustfmt::skip]
const EXP_TABLE: [u64; 256] = [
    0x0000000000000000, 0x3ff0000000000000, 0x3c9b3b4f1a88bf6e, 0x3feff63da9fb3335,
    0xbc7160139cd8dc5d, 0x3fefec9a3e778061, 0xbc905e7a108766d1, 0x3fefe315e86e7f85,
    0x3c8cd2523567f613, 0x3fefd9b0d3158574, 0xbc8bce8023f98efa, 0x3fefd06b29ddf6de,
    0x3c60f74e61e6c861, 0x3fefc74518759bc8, 0x3c90a3e45b33d399, 0x3fefbe3ecac6f383,
    0x3c979aa65d837b6d, 0x3fefb5586cf9890f, 0x3c8eb51a92fdeffc, 0x3fefac922b7247f7,
    0x3c3ebe3d702f9cd1, 0x3fefa3ec32d3d1a2, 0xbc6a033489906e0b, 0x3fef9b66affed31b,
    0xbc9556522a2fbd0e, 0x3fef9301d0125b51, 0xbc5080ef8c4eea55, 0x3fef8abdc06c31cc,
    0xbc91c923b9d5f416, 0x3fef829aaea92de0, 0x3c80d3e3e95c55af, 0x3fef7a98c8a58e51,
    0xbc801b15eaa59348, 0x3fef72b83c7d517b, 0xbc8f1ff055de323d, 0x3fef6af9388c8dea,
    0x3c8b898c3f1353bf, 0x3fef635beb6fcb75, 0xbc96d99c7611eb26, 0x3fef5be084045cd4,
    0x3c9aecf73e3a2f60, 0x3fef54873168b9aa, 0xbc8fe782cb86389d, 0x3fef4d5022fcd91d,
    0x3c8a6f4144a6c38d, 0x3fef463b88628cd6, 0x3c807a05b0e4047d, 0x3fef3f49917ddc96,
    0x3c968efde3a8a894, 0x3fef387a6e756238, 0x3c875e18f274487d, 0x3fef31ce4fb2a63f,
    0x3c80472b981fe7f2, 0x3fef2b4565e27cdd, 0xbc96b87b3f71085e, 0x3fef24dfe1f56381,
    0x3c82f7e16d09ab31, 0x3fef1e9df51fdee1, 0xbc3d219b1a6fbffa, 0x3fef187fd0dad990,
    0x3c8b3782720c0ab4, 0x3fef1285a6e4030b, 0x3c6e149289cecb8f, 0x3fef0cafa93e2f56,
    0x3c834d754db0abb6, 0x3fef06fe0a31b715, 0x3c864201e2ac744c, 0x3fef0170fc4cd831,
    0x3c8fdd395dd3f84a, 0x3feefc08b26416ff, 0xbc86a3803b8e5b04, 0x3feef6c55f929ff1,
    0xbc924aedcc4b5068, 0x3feef1a7373aa9cb, 0xbc9907f81b512d8e, 0x3feeecae6d05d866,
    0xbc71d1e83e9436d2, 0x3feee7db34e59ff7, 0xbc991919b3ce1b15, 0x3feee32dc313a8e5,
    0x3c859f48a72a4c6d, 0x3feedea64c123422, 0xbc9312607a28698a, 0x3feeda4504ac801c,
    0xbc58a78f4817895b, 0x3feed60a21f72e2a, 0xbc7c2c9b67499a1b, 0x3feed1f5d950a897,
    0x3c4363ed60c2ac11, 0x3feece086061892d, 0x3c9666093b0664ef, 0x3feeca41ed1d0057,
    0x3c6ecce1daa10379, 0x3feec6a2b5c13cd0, 0x3c93ff8e3f0f1230, 0x3feec32af0d7d3de,
    0x3c7690cebb7aafb0, 0x3feebfdad5362a27, 0x3c931dbdeb54e077, 0x3feebcb299fddd0d,
    0xbc8f94340071a38e, 0x3feeb9b2769d2ca7, 0xbc87deccdc93a349, 0x3feeb6daa2cf6642,
    0xbc78dec6bd0f385f, 0x3feeb42b569d4f82, 0xbc861246ec7b5cf6, 0x3feeb1a4ca5d920f,
    0x3c93350518fdd78e, 0x3feeaf4736b527da, 0x3c7b98b72f8a9b05, 0x3feead12d497c7fd,
    0x3c9063e1e21c5409, 0x3feeab07dd485429, 0x3c34c7855019c6ea, 0x3feea9268a5946b7,
    0x3c9432e62b64c035, 0x3feea76f15ad2148, 0xbc8ce44a6199769f, 0x3feea5e1b976dc09,
    0xbc8c33c53bef4da8, 0x3feea47eb03a5585, 0xbc845378892be9ae, 0x3feea34634ccc320,
    0xbc93cedd78565858, 0x3feea23882552225, 0x3c5710aa807e1964, 0x3feea155d44ca973,
    0xbc93b3efbf5e2228, 0x3feea09e667f3bcd, 0xbc6a12ad8734b982, 0x3feea012750bdabf,
    0xbc6367efb86da9ee, 0x3fee9fb23c651a2f, 0xbc80dc3d54e08851, 0x3fee9f7df9519484,
    0xbc781f647e5a3ecf, 0x3fee9f75e8ec5f74, 0xbc86ee4ac08b7db0, 0x3fee9f9a48a58174,
    0xbc8619321e55e68a, 0x3fee9feb564267c9, 0x3c909ccb5e09d4d3, 0x3feea0694fde5d3f,
    0xbc7b32dcb94da51d, 0x3feea11473eb0187, 0x3c94ecfd5467c06b, 0x3feea1ed0130c132,
    0x3c65ebe1abd66c55, 0x3feea2f336cf4e62, 0xbc88a1c52fb3cf42, 0x3feea427543e1a12,
    0xbc9369b6f13b3734, 0x3feea589994cce13, 0xbc805e843a19ff1e, 0x3feea71a4623c7ad,
    0xbc94d450d872576e, 0x3feea8d99b4492ed, 0x3c90ad675b0e8a00, 0x3feeaac7d98a6699,
    0x3c8db72fc1f0eab4, 0x3feeace5422aa0db, 0xbc65b6609cc5e7ff, 0x3feeaf3216b5448c,
    0x3c7bf68359f35f44, 0x3feeb1ae99157736, 0xbc93091fa71e3d83, 0x3feeb45b0b91ffc6,
    0xbc5da9b88b6c1e29, 0x3feeb737b0cdc5e5, 0xbc6c23f97c90b959, 0x3feeba44cbc8520f,
    0xbc92434322f4f9aa, 0x3feebd829fde4e50, 0xbc85ca6cd7668e4b, 0x3feec0f170ca07ba,
    0x3c71affc2b91ce27, 0x3feec49182a3f090, 0x3c6dd235e10a73bb, 0x3feec86319e32323,
    0xbc87c50422622263, 0x3feecc667b5de565, 0x3c8b1c86e3e231d5, 0x3feed09bec4a2d33,
    0xbc91bbd1d3bcbb15, 0x3feed503b23e255d, 0x3c90cc319cee31d2, 0x3feed99e1330b358,
    0x3c8469846e735ab3, 0x3feede6b5579fdbf, 0xbc82dfcd978e9db4, 0x3feee36bbfd3f37a,
    0x3c8c1a7792cb3387, 0x3feee89f995ad3ad, 0xbc907b8f4ad1d9fa, 0x3feeee07298db666,
    0xbc55c3d956dcaeba, 0x3feef3a2b84f15fb, 0xbc90a40e3da6f640, 0x3feef9728de5593a,
    0xbc68d6f438ad9334, 0x3feeff76f2fb5e47, 0xbc91eee26b588a35, 0x3fef05b030a1064a,
    0x3c74ffd70a5fddcd, 0x3fef0c1e904bc1d2, 0xbc91bdfbfa9298ac, 0x3fef12c25bd71e09,
    0x3c736eae30af0cb3, 0x3fef199bdd85529c, 0x3c8ee3325c9ffd94, 0x3fef20ab5fffd07a,
    0x3c84e08fd10959ac, 0x3fef27f12e57d14b, 0x3c63cdaf384e1a67, 0x3fef2f6d9406e7b5,
    0x3c676b2c6c921968, 0x3fef3720dcef9069, 0xbc808a1883ccb5d2, 0x3fef3f0b555dc3fa,
    0xbc8fad5d3ffffa6f, 0x3fef472d4a07897c, 0xbc900dae3875a949, 0x3fef4f87080d89f2,
    0x3c74a385a63d07a7, 0x3fef5818dcfba487, 0xbc82919e2040220f, 0x3fef60e316c98398,
    0x3c8e5a50d5c192ac, 0x3fef69e603db3285, 0x3c843a59ac016b4b, 0x3fef7321f301b460,
    0xbc82d52107b43e1f, 0x3fef7c97337b9b5f, 0xbc892ab93b470dc9, 0x3fef864614f5a129,
    0x3c74b604603a88d3, 0x3fef902ee78b3ff6, 0x3c83c5ec519d7271, 0x3fef9a51fbc74c83,
    0xbc8ff7128fd391f0, 0x3fefa4afa2a490da, 0xbc8dae98e223747d, 0x3fefaf482d8e67f1,
    0x3c8ec3bc41aa2008, 0x3fefba1bee615a27, 0x3c842b94c3a9eb32, 0x3fefc52b376bba97,
    0x3c8a64a931d185ee, 0x3fefd0765b6e4540, 0xbc8e37bae43be3ed, 0x3fefdbfdad9cbe14,
    0x3c77893b4d91cd9d, 0x3fefe7c1819e90d8, 0x3c5305c14160cc89, 0x3feff3c22b8f71f1,
];

/// glibc's exp, with `fma(a, b, c)` = a·b + c rounded once supplied by the caller
/// ([`in_place`]).
#[inline(always)]
fn exp_with(x: f64, fma: impl Fn(f64, f64, f64) -> f64) -> f64 {
    let bits = x.to_bits();
    let mut abstop = ((bits >> 52) & 0x7ff) as u32;
    // Outside 2⁻⁵⁴ ≤ |x| < 512.
    if abstop.wrapping_sub(0x3c9) >= 0x3f {
        if abstop.wrapping_sub(0x3c9) >= 0x8000_0000 {
            return 1.0 + x; // tiny x
        }
        if abstop >= 0x409 {
            if bits == f64::NEG_INFINITY.to_bits() {
                return 0.0;
            }
            if abstop >= 0x7ff {
                return 1.0 + x; // +∞, NaN
            }
            return if bits >> 63 != 0 { 0.0 } else { f64::INFINITY };
        }
        // 512 ≤ |x| < 1024: the scale needs the special case below.
        abstop = 0;
    }
    // exp(x) = 2^(k/N) · exp(r), x = k ln2/N + r, |r| ≤ ln2/2N.
    let kd = fma(x, EXP_INV_LN2_N, EXP_SHIFT);
    let ki = kd.to_bits();
    let kd = kd - EXP_SHIFT;
    let r = fma(kd, EXP_NEG_LN2_LO_N, fma(kd, EXP_NEG_LN2_HI_N, x));
    let idx = 2 * (ki % 128) as usize;
    let top = ki << 45;
    let tail = f64::from_bits(EXP_TABLE[idx]);
    let sbits = EXP_TABLE[idx + 1].wrapping_add(top);
    let r2 = r * r;
    let tmp = fma(
        r2 * r2,
        fma(r, EXP_C5, EXP_C4),
        fma(fma(r, EXP_C3, EXP_C2), r2, r + tail),
    );
    if abstop == 0 {
        return exp_special_case(tmp, sbits, ki, fma);
    }
    let scale = f64::from_bits(sbits);
    fma(scale, tmp, scale)
}

/// glibc's `specialcase`: a scale whose exponent over- or underflows the format.
#[inline(never)]
fn exp_special_case(tmp: f64, sbits: u64, ki: u64, fma: impl Fn(f64, f64, f64) -> f64) -> f64 {
    if ki & 0x8000_0000 == 0 {
        // k > 0: the scale's exponent overflowed by at most 460.
        let scale = f64::from_bits(sbits.wrapping_sub(1009 << 52));
        return f64::from_bits(0x7f00_0000_0000_0000) * fma(scale, tmp, scale);
    }
    // k < 0: rounded once at the right precision before scaling into the subnormal range.
    let scale = f64::from_bits(sbits.wrapping_add(1022 << 52));
    let scaled_tmp = scale * tmp;
    let mut y = scale + scaled_tmp;
    if y < 1.0 {
        let lo = scale - y + scaled_tmp;
        let hi = 1.0 + y;
        let lo = 1.0 - hi + y + lo;
        y = (lo + hi) - 1.0;
        if y == 0.0 {
            return 0.0;
        }
    }
    f64::MIN_POSITIVE * y
}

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

/// glibc's tanh of every value: without branches on the data when every value is finite (the
/// loop then compiles to vector instructions), one by one otherwise.
#[inline(always)]
fn tanh_all(values: &mut [f64], fma: impl Fn(f64, f64, f64) -> f64 + Copy) {
    if values.iter().fold(true, |finite, y| finite & y.is_finite()) {
        // Eight at a time: two vectors' dependency chains (long: divisions and a chain of
        // fused multiply-adds) interleaved.
        let mut eights = values.chunks_exact_mut(8);
        for eight in eights.by_ref() {
            for y in eight {
                *y = tanh_of_finite(*y, fma);
            }
        }
        for y in eights.into_remainder() {
            *y = tanh_of_finite(*y, fma);
        }
    } else {
        for y in values {
            *y = if y.is_finite() {
                tanh_of_finite(*y, fma)
            } else {
                tanh_of_non_finite(*y)
            };
        }
    }
}

/// glibc's tanh of ±∞ (±1) and of NaN (NaN).
#[cold]
fn tanh_of_non_finite(x: f64) -> f64 {
    if x.is_sign_negative() {
        1.0 / x - 1.0
    } else {
        1.0 / x + 1.0
    }
}

/// glibc's tanh of a finite `x` (`s_tanh.c` over `__expm1_fma`), every branch of both computed
/// and the one that applies selected: the same operations on the same operands for the
/// selected one, so the same bits (tested against a branch-by-branch transcription of glibc and
/// against glibc itself over every branch).
#[inline(always)]
fn tanh_of_finite(x: f64, fma: impl Fn(f64, f64, f64) -> f64) -> f64 {
    let ix = ((x.to_bits() >> 32) as u32) & 0x7fff_ffff;
    let a = x.abs();
    // tanh's branches: |x| ≥ 1 takes expm1(2|x|), below it expm1(−2|x|).
    let large = ix >= 0x3ff0_0000;
    let y = if large { 2.0 * a } else { -2.0 * a };
    // expm1's reduction, y = k ln2 + r (c: r's rounding). |y| ≥ 2⁻⁵⁴ here, and y < 44.
    let hy = ((y.to_bits() >> 32) as u32) & 0x7fff_ffff;
    let negative_y = !large;
    let half = if negative_y { -0.5 } else { 0.5 };
    let k_general = (INV_LN2 * y + half) as i32;
    let k_one = if negative_y { -1 } else { 1 };
    let reduced = hy > 0x3fd6_2e42;
    let k = if !reduced {
        0
    } else if hy <= 0x3ff0_a2b1 {
        k_one
    } else {
        k_general
    };
    // For k = ±1 glibc's x ∓ ln2_hi and ±ln2_lo are what these give with t = ±1, exactly.
    let t = f64::from(k);
    let hi = fma(-t, LN2_HI, y);
    let lo = t * LN2_LO;
    let r_reduced = hi - lo;
    let c_reduced = (hi - r_reduced) - lo;
    let (r, c) = if reduced {
        (r_reduced, c_reduced)
    } else {
        (y, 0.0)
    };
    let (hxs, e) = expm1_rational(r, &fma);
    // expm1's reconstructions; k = 1 does not occur (y ≥ 2 when y > 0).
    let at_zero = r - fma(e, r, -hxs);
    let e = fma(e - c, r, -c) - hxs;
    let at_minus_one = fma(r - e, 0.5, -0.5);
    let far = scale(1.0 - (e - r), k) - 1.0;
    let near_power = f64::from_bits(
        u64::from(0x3ff0_0000u32.wrapping_sub(0x0020_0000u32.wrapping_shr(k as u32))) << 32,
    );
    let below_20 = scale(near_power - (e - r), k);
    let power = f64::from_bits(u64::from(0x3ffu32.wrapping_sub(k as u32).wrapping_shl(20)) << 32);
    let from_20 = scale((r - (e + power)) + 1.0, k);
    let expm1 = if k == 0 {
        at_zero
    } else if k == -1 {
        at_minus_one
    } else if !(-1..=56).contains(&k) {
        far
    } else if k < 20 {
        below_20
    } else {
        from_20
    };
    // 1 − 2/(t + 2) or −t/(t + 2): one division for either.
    let quotient = (if large { 2.0 } else { -expm1 }) / (expm1 + 2.0);
    let z = if large { 1.0 - quotient } else { quotient };
    // tanh's own special cases.
    let z = if ix >= 0x4036_0000 { 1.0 - TINY } else { z };
    let z = if x.is_sign_negative() { -z } else { z };
    if ix < 0x3c80_0000 {
        // |x| < 2⁻⁵⁵, ±0 included: x(1 + x) is x at ±0.
        x * (1.0 + x)
    } else {
        z
    }
}

/// expm1's rational approximation of exp(r) − 1 on [−ln2/2, ln2/2], as glibc groups it:
/// (r²/2, the correction e) from which each of expm1's reconstructions finishes.
#[inline(always)]
fn expm1_rational(r: f64, fma: impl Fn(f64, f64, f64) -> f64) -> (f64, f64) {
    let hfx = 0.5 * r;
    let hxs = r * hfx;
    let r2 = fma(hxs, Q3, Q2);
    let r3 = fma(hxs, Q5, Q4);
    let h2 = hxs * hxs;
    let r1 = fma(hxs, Q1, 1.0);
    let h4 = h2 * h2;
    let r1 = fma(h4, r3, fma(h2, r2, r1));
    let t = fma(-r1, hfx, 3.0);
    (hxs, ((r1 - t) / fma(-r, t, 6.0)) * hxs)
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

    /// glibc's `__tanh` transcribed branch by branch (with `fma` as in [`super::exp_with`]): the
    /// reference the branch-free [`tanh_of_finite`] is checked against on every machine.
    fn tanh_with(x: f64, fma: impl Fn(f64, f64, f64) -> f64 + Copy) -> f64 {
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

        // The rational approximation is the production code's: the branches below are what
        // this reference checks (and glibc's own bits check both).
        let (hxs, e) = expm1_rational(r, &fma);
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

    /// (x, exp x) as bits, recorded from glibc 2.36's `exp` on x86-64 with FMA: tiny, ordinary,
    /// over- and underflowing arguments and both special cases of the scale.
    const RECORDED_EXP: [(u64, u64); 64] = [
        (0x0000000000000000, 0x3ff0000000000000),
        (0x8000000000000000, 0x3ff0000000000000),
        (0x3c670ef54646d497, 0x3ff0000000000000),
        (0xbc670ef54646d497, 0x3ff0000000000000),
        (0x3cb59e05f1e2674d, 0x3ff0000000000001),
        (0xbcb59e05f1e2674d, 0x3feffffffffffffd),
        (0x3e112e0be826d695, 0x3ff000000044b830),
        (0xbe112e0be826d695, 0x3fefffffff768fa1),
        (0x3f50624dd2f1a9fc, 0x3ff0041919b7ee34),
        (0xbf50624dd2f1a9fc, 0x3feff7cfe56f1a9e),
        (0x3fb999999999999a, 0x3ff1aec7b35a00d4),
        (0xbfb999999999999a, 0x3fecf46d99d52b3a),
        (0x3fd0000000000000, 0x3ff48b5e3c3e8186),
        (0xbfd0000000000000, 0x3fe8ebef9eac820b),
        (0x3fe0000000000000, 0x3ffa61298e1e069c),
        (0xbfe0000000000000, 0x3fe368b2fc6f960a),
        (0x3fe6147ae147ae14, 0x3fffe642424ce65b),
        (0xbfe6147ae147ae14, 0x3fe00ce941a309cc),
        (0x3ff0000000000000, 0x4005bf0a8b145769),
        (0xbff0000000000000, 0x3fd78b56362cef38),
        (0x4004000000000000, 0x40285d6fd931e0bb),
        (0xc004000000000000, 0x3fb50385c094f425),
        (0x401d333333333333, 0x4097213320377b28),
        (0xc01d333333333333, 0x3f4622d4792b6a8d),
        (0x4034000000000000, 0x41bceb088b68e804),
        (0xc034000000000000, 0x3e21b48655f37267),
        (0x4059000000000000, 0x48f3494a9b171bf5),
        (0xc059000000000000, 0x36ea8c1f14e2af5d),
        (0x407ffe6666666666, 0x6e16df8f5b1d1aa6),
        (0xc07ffe6666666666, 0x11c6625aa47b24c5),
        (0x4080000000000000, 0x6e19476504ba852e),
        (0xc080000000000000, 0x11c44109edb20931),
        (0x4082c00000000000, 0x76088a122d234b39),
        (0xc082c00000000000, 0x09d4dd4d0d12c071),
        (0x40862d999999999a, 0x7fed75ae7a50ee14),
        (0xc0862d999999999a, 0x0004584ca6a179a6),
        (0x4085e00000000000, 0x7f0d945df4f8ec8e),
        (0xc085e00000000000, 0x00d14f2b0fb9307f),
        (0x3fd3333333333333, 0x3ff599058c8c1a96),
        (0xbfd3333333333333, 0x3fe7b4c869c37c05),
        (0x3ff8000000000000, 0x4011ed3fe64fc541),
        (0xbff8000000000000, 0x3fcc8f87724b5c1d),
        (0x4008000000000000, 0x403415e5bf6fb106),
        (0xc008000000000000, 0x3fa97db0ccceb0af),
        (0x4023cccccccccccd, 0x40d37697b5428d14),
        (0xc023cccccccccccd, 0x3f0a4e54f2b9cfe3),
        (0x4046800000000000, 0x43fe4cf766fe49be),
        (0xc046800000000000, 0x3be0e5b73d1ff53d),
        (0x406f400000000000, 0x5679860afea3876d),
        (0xc06f400000000000, 0x29640f531e1e6723),
        (0x4086240000000000, 0x7fd1bf058bc994ad),
        (0xc086240000000000, 0x000e6cf6d08897ac),
        (0x4086300000000000, 0x7ff0000000000000),
        (0xc086300000000000, 0x00033802fd28b3c3),
        (0x4087400000000000, 0x7ff0000000000000),
        (0xc087400000000000, 0x0000000000000002),
        (0x408748cccccccccd, 0x7ff0000000000000),
        (0xc08748cccccccccd, 0x0000000000000001),
        (0x4087500000000000, 0x7ff0000000000000),
        (0xc087500000000000, 0x0000000000000000),
        (0x408f400000000000, 0x7ff0000000000000),
        (0xc08f400000000000, 0x0000000000000000),
        (0x3f7ff2e48e8a71de, 0x3ff02012dfa2cc91),
        (0xbf7ff2e48e8a71de, 0x3fefc059d81eb9b5),
    ];

    #[test]
    fn exp_gives_the_recorded_bits_on_every_machine() {
        for &(x, y) in &RECORDED_EXP {
            let x = f64::from_bits(x);
            assert_eq!(exp(x).to_bits(), y, "exp({x:e})");
        }
        let mut batch: Vec<f64> = RECORDED_EXP
            .iter()
            .map(|&(x, _)| f64::from_bits(x))
            .collect();
        exp_in_place(&mut batch);
        for (y, &(_, expected)) in batch.iter().zip(&RECORDED_EXP) {
            assert_eq!(y.to_bits(), expected);
        }
    }

    /// Whether the system libm's `f` gives the `recorded` glibc bits: only then can it be the
    /// reference for the wide comparisons below.
    fn libm_is_the_reference(recorded: &[(u64, u64)], f: fn(f64) -> f64) -> bool {
        let reference = recorded
            .iter()
            .all(|&(x, y)| f(f64::from_bits(x)).to_bits() == y);
        if !reference {
            // Machine-dependent, so a skip even in CI: the recorded bits above are checked on
            // every machine, and only the wide comparison needs glibc 2.36's FMA build as the
            // reference. Written to the stderr handle so that it shows under the harness's
            // capture (`eprintln!` would be hidden in a passing test).
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr(),
                "skipped: the wide comparison with the system libm: its exp or tanh does not \
                 give the bits recorded from glibc 2.36's x86-64 FMA build (another libm, \
                 another glibc, or a processor without FMA)"
            );
        }
        reference
    }

    /// Ours and libm's value of `name`(x) have the same bits (or are both NaN).
    fn assert_same_bits(name: &str, x: f64, ours: f64, theirs: f64) {
        assert!(
            ours.to_bits() == theirs.to_bits() || (ours.is_nan() && theirs.is_nan()),
            "{name}({x:e} = {:#x}): ours {ours:e} ({:#x}), libm {theirs:e} ({:#x})",
            x.to_bits(),
            ours.to_bits(),
            theirs.to_bits()
        );
    }

    /// The batch form gives libm's bits, exactly, on every value of `batch`.
    fn assert_batch_is_libm(
        name: &str,
        batch: &[f64],
        in_place: fn(&mut [f64]),
        libm: fn(f64) -> f64,
    ) {
        let mut ours = batch.to_vec();
        in_place(&mut ours);
        for (&x, &y) in batch.iter().zip(&ours) {
            assert_eq!(y.to_bits(), libm(x).to_bits(), "{name}({x:e})");
        }
    }

    #[test]
    fn exp_agrees_with_glibc_everywhere() {
        if !libm_is_the_reference(&RECORDED_EXP, f64::exp) {
            return;
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let check = |x: f64| assert_same_bits("exp", x, exp(x), x.exp());
        for special in [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -0.0,
            0.0,
            f64::MAX,
            f64::MIN,
        ] {
            check(special);
        }
        let mut batch = Vec::new();
        for _ in 0..300_000 {
            // The modulator's range (−∞, 0], the whole finite range, and the subnormal results.
            let x = [
                -rng.random::<f64>() * 50.0,
                rng.random_range(-760.0..720.0),
                rng.random_range(-746.0..-708.0),
                2.0f64.powf(rng.random_range(-60.0..0.0))
                    * if rng.random::<bool>() { 1.0 } else { -1.0 },
            ];
            for x in x {
                check(x);
            }
            batch.extend(x);
        }
        assert_batch_is_libm("exp_in_place", &batch, exp_in_place, f64::exp);
    }

    #[test]
    fn gives_the_recorded_bits_on_every_machine() {
        for &(x, y) in &RECORDED {
            let x = f64::from_bits(x);
            assert_eq!(tanh(x).to_bits(), y, "tanh({x:e})");
        }
    }

    fn check(x: f64) {
        assert_same_bits("tanh", x, tanh(x), x.tanh());
    }

    #[test]
    fn agrees_with_glibc_on_every_branch() {
        if !libm_is_the_reference(&RECORDED, f64::tanh) {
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
        // The branch-free form gives the scalar form's bits, everywhere (±0 included).
        for &x in batch
            .iter()
            .chain(&[0.0, -0.0, 21.99, 22.0, -22.5, 1e300, -1e-320])
        {
            let (lanes, scalar) = (tanh_of_finite(x, f64::mul_add), tanh_with(x, f64::mul_add));
            assert_eq!(lanes.to_bits(), scalar.to_bits(), "tanh_of_finite({x:e})");
        }
        // The batch form (compiled for FMA where there is FMA) gives the same bits.
        assert_batch_is_libm("tanh_in_place", &batch, tanh_in_place, f64::tanh);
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
