//! Seed derivation: every random stream of every replicate gets its seed from the experiment's
//! seed, the replicate and the stream's name, by fixed functions (so that a seed never depends
//! on the Rust release or the platform).

/// SplitMix64's output function (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64-bit FNV-1a of the bytes: a fixed, documented hash (std's `DefaultHasher` may change
/// between Rust releases, which would silently change every seed).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash = 0xCBF2_9CE4_8422_2325u64;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01B3);
    }
    hash
}

/// The seed of one random stream of one replicate:
/// `splitmix64(seed ^ splitmix64(replicate ^ splitmix64(fnv1a64(stream))))`.
/// Stable across platforms and Rust versions; distinct streams and replicates get unrelated seeds.
pub fn derive_seed(experiment_seed: u64, replicate: u64, stream: &str) -> u64 {
    splitmix64(experiment_seed ^ splitmix64(replicate ^ splitmix64(fnv1a64(stream.as_bytes()))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_fixed_values() {
        // Reference values from a Python transcription of the same three functions.
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(fnv1a64(b""), 0xCBF2_9CE4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xAF63_DC4C_8601_EC8C);
        assert_eq!(derive_seed(41, 0, "world"), DERIVED_41_0_WORLD);
        assert_eq!(derive_seed(41, 1, "controller/0"), DERIVED_41_1_CONTROLLER0);
        assert_ne!(derive_seed(41, 0, "world"), derive_seed(41, 1, "world"));
        assert_ne!(derive_seed(41, 0, "world"), derive_seed(42, 0, "world"));
        assert_ne!(
            derive_seed(41, 0, "world"),
            derive_seed(41, 0, "controller/0")
        );
    }

    const DERIVED_41_0_WORLD: u64 = 0x3433_C2D5_5E14_718A;
    const DERIVED_41_1_CONTROLLER0: u64 = 0xD2F8_813C_B1DC_79C8;
}
