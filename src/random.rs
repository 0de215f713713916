//! Randomness as a pure function of what is being computed.
//!
//! Every random number the renderer uses is `sample(key, dimension)` where
//! the key names the frame, pixel and sample (DESIGN.md section 2). Nothing
//! depends on thread, host or order, so any partition of the image
//! reproduces the sequential render. This replaces Radiance's global
//! `random()` stream, which only a single process can reproduce.

/// Identifies one sample of one pixel of one frame; dimensions are drawn
/// from it with [`RandomKey::get`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RandomKey {
    state: u64,
}

/// A strong 64-bit mixing function (SplitMix64's finaliser).
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl RandomKey {
    /// The key of sample `sample` of pixel `(x, y)` of frame `frame`.
    #[inline]
    pub fn pixel(frame: u32, x: u32, y: u32, sample: u32) -> Self {
        let a = mix64(u64::from(frame) ^ 0x5851_f42d_4c95_7f2d);
        let b = mix64(a ^ (u64::from(x) << 32 | u64::from(y)));
        RandomKey {
            state: mix64(b ^ u64::from(sample).wrapping_mul(0x9e37_79b9_7f4a_7c15)),
        }
    }

    /// A key derived from this one for a sub-computation (a child ray, a
    /// light sample) numbered `n`.
    #[inline]
    pub fn child(self, n: u64) -> Self {
        RandomKey {
            state: mix64(self.state ^ mix64(n.wrapping_add(0x632b_e59b_d9b4_e019))),
        }
    }

    /// The random number in [0, 1) for dimension `dim` of this key.
    #[inline]
    pub fn get(self, dim: u32) -> f64 {
        let bits = mix64(self.state ^ mix64(u64::from(dim) ^ 0xd1b5_4a32_d192_ed03));
        (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// The raw 64-bit hash for dimension `dim`.
    #[inline]
    pub fn bits(self, dim: u32) -> u64 {
        mix64(self.state ^ mix64(u64::from(dim) ^ 0xd1b5_4a32_d192_ed03))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_key_same_numbers() {
        let a = RandomKey::pixel(0, 10, 20, 3);
        let b = RandomKey::pixel(0, 10, 20, 3);
        assert_eq!(a.get(5), b.get(5));
        assert_ne!(a.get(5), a.get(6));
        assert_ne!(a.get(0), RandomKey::pixel(0, 20, 10, 3).get(0));
        assert_ne!(a.get(0), RandomKey::pixel(1, 10, 20, 3).get(0));
    }

    #[test]
    fn uniform_mean_and_range() {
        let mut sum = 0.0;
        let n = 100_000;
        for i in 0..n {
            let v = RandomKey::pixel(0, i, 0, 0).get(0);
            assert!((0.0..1.0).contains(&v));
            sum += v;
        }
        let mean = sum / f64::from(n);
        assert!((mean - 0.5).abs() < 0.005, "mean {mean}");
    }
}
