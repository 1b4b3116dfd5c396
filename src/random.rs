//! Seeded random numbers: SplitMix64 with Box-Muller normals, small and reproducible on every
//! platform. The synthetic batches and the Monte Carlo of `validate` draw from it; a stream
//! is a seed, so a draw's numbers do not depend on the thread that computes it.

/// SplitMix64 (Steele, Lea and Flood 2014) state; `Rng(seed)` starts a stream.
pub struct Rng(pub u64);

impl Rng {
    /// The stream of draw `index` under a master `seed`: independent of every other index
    /// and of the order the draws are computed in.
    pub fn stream(seed: u64, index: u64) -> Rng {
        let mut r = Rng(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
        // Decorrelate neighbouring indices before the first number is used.
        let _ = r.next_u64();
        Rng(r.next_u64())
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on (0, 1), never 0 or 1.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal (Box-Muller, one of the pair).
    pub fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_have_unit_variance_and_streams_differ() {
        let mut r = Rng::stream(7, 0);
        let x: Vec<f64> = (0..20_000).map(|_| r.normal()).collect();
        let m = x.iter().sum::<f64>() / x.len() as f64;
        let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        // 20,000 normals: the mean's standard error is 0.007, the variance's 0.01.
        assert!(m.abs() < 0.03 && (v - 1.0).abs() < 0.04, "{m} {v}");
        let a: Vec<u64> = (0..4).map(|i| Rng::stream(7, i).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] != w[1]));
    }
}
