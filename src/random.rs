//! Randomness as a pure function of what is being computed, stratified
//! across pixels.
//!
//! Every random number the renderer uses is `key.get(dimension)` where the
//! key names the frame, pixel and sample path (DESIGN.md section 2).
//! Nothing depends on thread, host or order, so any partition of the image
//! reproduces the sequential render. This replaces Radiance's global
//! `random()` stream, which only a single process can reproduce.
//!
//! Like rpict's default `-u-` (urand.c's anticorrelated table, indexed by
//! the sample count), the numbers are not independent from pixel to pixel:
//! for one sample path and dimension, the pixels of every aligned block of
//! 2^k consecutive Morton indices (a 2x2, 4x4, ... square of the image)
//! draw from 2^k different strata of [0, 1). Ours is a shuffled,
//! Owen-scrambled van der Corput sequence over the Morton index, with the
//! shuffle and the scramble seeded by a hash of the path and dimension, so
//! different dimensions and paths are decorrelated. rpict's table is
//! indexed by the order pixels are traced in, which a partition cannot
//! know; the Morton index of the pixel is its own.

/// Identifies one sample path (a frame, a pixel, a sample, and the child
/// rays that led here); dimensions are drawn from it with
/// [`RandomKey::get`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RandomKey {
    /// Hash of the frame, the sample and the child numbers: not the pixel.
    path: u64,
    /// The pixel's Morton index (bits of x and y interleaved), bit-reversed.
    rindex: u64,
}

/// A strong 64-bit mixing function (SplitMix64's finaliser).
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The bits of `v` spread to the even positions of a u64.
#[inline]
fn spread(v: u32) -> u64 {
    let mut x = u64::from(v);
    x = (x | (x << 16)) & 0x0000_ffff_0000_ffff;
    x = (x | (x << 8)) & 0x00ff_00ff_00ff_00ff;
    x = (x | (x << 4)) & 0x0f0f_0f0f_0f0f_0f0f;
    x = (x | (x << 2)) & 0x3333_3333_3333_3333;
    (x | (x << 1)) & 0x5555_5555_5555_5555
}

/// The Morton index of pixel (x, y).
#[inline]
pub fn morton(x: u32, y: u32) -> u64 {
    spread(x) | spread(y) << 1
}

/// A bijection of u64 in which each output bit depends only on the input
/// bits at and below it, seeded: every step is an addition, a
/// multiplication by an odd number, or `x ^= x * even`, each of which has
/// that property. Bit-reversed on both sides it is a hash-based
/// approximation of an Owen (nested uniform) scramble.
#[inline]
fn carry_hash(mut x: u64, seed: u64) -> u64 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c_c1f2_6a3e);
    x = x.wrapping_mul((seed >> 31) | 1);
    x ^= x.wrapping_mul(0xb82f_1e52_9d4c_8f76);
    x ^= x.wrapping_mul(0x3d20_adea_5b1e_0c92);
    x ^ x.wrapping_mul(0x0552_6c56_e3a9_7d14)
}

/// Point `index` (given bit-reversed) of the shuffled, scrambled base-2
/// sequence seeded by `h`, as 64 bits of a fraction. The shuffle permutes
/// indices within aligned blocks (high bits decide the low); the scramble
/// flips each digit of the radical inverse as a function of the digits
/// above it.
#[inline]
fn stratified(rindex: u64, h: u64) -> u64 {
    let shuffled = carry_hash(rindex, h.rotate_left(32) ^ 0x2545_f491_4f6c_dd1d).reverse_bits();
    carry_hash(shuffled, h).reverse_bits()
}

/// Point `n` of the base-2 (0,2)-sequence (van der Corput and Sobol's
/// second dimension), digitally shifted by `first`: point 0 is `first`,
/// and points 0 to 2^m - 1 together put one point in every base-2
/// elementary interval of area 2^-m, as the unshifted net does. The shift
/// is an exclusive or of binary digits, which keeps those strata.
pub fn shifted_net(first: [f64; 2], n: u32) -> (f64, f64) {
    let (mut y, mut v) = (0u32, 1u32 << 31);
    let mut k = n;
    while k != 0 {
        if k & 1 != 0 {
            y ^= v;
        }
        k >>= 1;
        v ^= v >> 1;
    }
    const ONE: f64 = (1u64 << 53) as f64;
    let shift = |f: f64, d: u32| ((f * ONE) as u64 ^ (u64::from(d) << 21)) as f64 / ONE;
    (shift(first[0], n.reverse_bits()), shift(first[1], y))
}

impl RandomKey {
    /// The key of sample `sample` of pixel `(x, y)` of frame `frame`.
    #[inline]
    pub fn pixel(frame: u32, x: u32, y: u32, sample: u32) -> Self {
        let a = mix64(u64::from(frame) ^ 0x5851_f42d_4c95_7f2d);
        RandomKey {
            path: mix64(a ^ u64::from(sample).wrapping_mul(0x9e37_79b9_7f4a_7c15)),
            rindex: morton(x, y).reverse_bits(),
        }
    }

    /// A key derived from this one for a sub-computation (a child ray, a
    /// light sample) numbered `n`, at the same pixel.
    #[inline]
    pub fn child(self, n: u64) -> Self {
        RandomKey {
            path: mix64(self.path ^ mix64(n.wrapping_add(0x632b_e59b_d9b4_e019))),
            rindex: self.rindex,
        }
    }

    /// The random number in [0, 1) for dimension `dim` of this key.
    #[inline]
    pub fn get(self, dim: u32) -> f64 {
        // The path is already a strong hash: one more round per dimension
        // (a SplitMix64 stream step) seeds that dimension's sequence.
        let h = mix64(
            self.path
                .wrapping_add(u64::from(dim + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15)),
        );
        (stratified(self.rindex, h) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
#[path = "random_tests.rs"]
mod tests;
