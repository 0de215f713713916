//! Tests of `random`: determinism, uniformity, stratification across
//! pixels, and independence between dimensions and paths.

use super::*;

#[test]
fn same_key_same_numbers() {
    let a = RandomKey::pixel(0, 10, 20, 3);
    let b = RandomKey::pixel(0, 10, 20, 3);
    assert_eq!(a.get(5), b.get(5));
    assert_ne!(a.get(5), a.get(6));
    assert_ne!(a.get(0), RandomKey::pixel(0, 20, 10, 3).get(0));
    assert_ne!(a.get(0), RandomKey::pixel(1, 10, 20, 3).get(0));
    assert_ne!(a.get(0), a.child(1).get(0));
}

#[test]
fn morton_interleaves_x_low() {
    assert_eq!(morton(0, 0), 0);
    assert_eq!(morton(1, 0), 1);
    assert_eq!(morton(0, 1), 2);
    assert_eq!(morton(3, 3), 15);
    assert_eq!(morton(u32::MAX, 0), 0x5555_5555_5555_5555);
}

#[test]
fn uniform_mean_and_range() {
    let mut sum = 0.0;
    let n = 100_000;
    for i in 0..n {
        let v = RandomKey::pixel(0, i % 317, i / 317, 0).child(9).get(4);
        assert!((0.0..1.0).contains(&v));
        sum += v;
    }
    let mean = sum / f64::from(n);
    assert!((mean - 0.5).abs() < 0.005, "mean {mean}");
}

/// Every aligned square of 2^k x 2^k pixels puts its 4^k values of one
/// path and dimension in 4^k different strata, for every path and
/// dimension and at every scale tried.
#[test]
fn squares_of_pixels_fill_every_stratum() {
    for (frame, dim, child) in [(0, 0, 0), (1, 1, 5), (7, 3, 1 << 40), (2, 40, 77)] {
        for side in [2u32, 4, 8, 16] {
            let n = side * side;
            for (x0, y0) in [(0, 0), (side, 0), (5 * side, 3 * side), (64, 128)] {
                let mut seen = vec![false; n as usize];
                for y in y0..y0 + side {
                    for x in x0..x0 + side {
                        let v = RandomKey::pixel(frame, x, y, 0).child(child).get(dim);
                        let s = (v * f64::from(n)) as usize;
                        assert!(!seen[s], "stratum {s} twice in {side}x{side} at {x0},{y0}");
                        seen[s] = true;
                    }
                }
            }
        }
    }
}

/// Two dimensions of one key, one dimension of two paths, and pixel pairs
/// across the image are uncorrelated: the share of pixels where both
/// numbers fall in the same half is a half, within 4 standard deviations,
/// and so are the quarters of the 2-D points (no diagonal pattern).
#[test]
fn dimensions_and_paths_are_independent() {
    let (w, h) = (256u32, 256u32);
    let pairs: [(u64, u32, u64, u32); 4] = [(0, 0, 0, 1), (0, 2, 0, 3), (3, 0, 4, 0), (1, 0, 1, 7)];
    for (ca, da, cb, db) in pairs {
        let mut quad = [0u32; 16];
        for y in 0..h {
            for x in 0..w {
                let k = RandomKey::pixel(2, x, y, 0);
                let a = (k.child(ca).get(da) * 4.0) as usize;
                let b = (k.child(cb).get(db) * 4.0) as usize;
                quad[a * 4 + b] += 1;
            }
        }
        let n = f64::from(w * h);
        let expect = n / 16.0;
        let sd = (n * (1.0 / 16.0) * (15.0 / 16.0)).sqrt();
        for (q, &c) in quad.iter().enumerate() {
            let dev = (f64::from(c) - expect).abs();
            assert!(
                dev < 4.0 * sd,
                "{ca}/{da} against {cb}/{db}: cell {q} has {c}, expect {expect}"
            );
        }
    }
}

/// The same dimension at two different seeds (frames) is independent too.
#[test]
fn frames_are_independent() {
    let mut same = 0u32;
    let n = 128 * 128;
    for y in 0..128 {
        for x in 0..128 {
            let a = RandomKey::pixel(0, x, y, 0).get(0) < 0.5;
            let b = RandomKey::pixel(crate::render::seeded_frame(0, 1), x, y, 0).get(0) < 0.5;
            same += u32::from(a == b);
        }
    }
    let dev = (f64::from(same) - f64::from(n) / 2.0).abs();
    assert!(
        dev < 4.0 * (f64::from(n) / 4.0).sqrt(),
        "{same} of {n} agree"
    );
}

/// The first 16 points of a shifted net fill every elementary interval of
/// area 1/16 (16x1, 8x2, 4x4, 2x8, 1x16 boxes), point 0 is the shift (to
/// 53 bits), and
/// all stay in [0, 1).
#[test]
fn shifted_net_is_a_net() {
    for first in [[0.0, 0.0], [0.3, 0.7], [0.999_999, 0.123_456_789]] {
        let pts: Vec<_> = (0..16).map(|n| shifted_net(first, n)).collect();
        assert!((pts[0].0 - first[0]).abs() < 1e-15 && (pts[0].1 - first[1]).abs() < 1e-15);
        for bx in 0..=4 {
            let (nx, ny) = (1u32 << bx, 1u32 << (4 - bx));
            let mut seen = [false; 16];
            for &(u, v) in &pts {
                assert!((0.0..1.0).contains(&u) && (0.0..1.0).contains(&v));
                let c = ((u * f64::from(nx)) as u32 * ny + (v * f64::from(ny)) as u32) as usize;
                assert!(!seen[c], "{nx}x{ny} box {c} twice from {first:?}");
                seen[c] = true;
            }
        }
    }
}
