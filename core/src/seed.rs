//! Seed mixing: every random stream of the workspace derives from a config's seed here.

/// An independent sub-seed of `seed` for stream `stream` (the SplitMix64 finaliser of the
/// two combined): well spread, deterministic, and distinct for distinct streams.
pub fn mix(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_and_spread() {
        // SplitMix64's finaliser of 0 is 0; of the golden ratio step it is the published
        // first output of a SplitMix64 seeded with 0.
        assert_eq!(mix(0, 0), 0);
        assert_eq!(mix(0, 1), 0xE220_A839_7B1D_CDAF);
        let seeds: std::collections::HashSet<u64> = (0..1000).map(|s| mix(7, s)).collect();
        assert_eq!(seeds.len(), 1000);
        assert_ne!(mix(1, 2), mix(2, 1));
    }
}
