//! The renderer's noise functions for procedural textures (Radiance's
//! noise3.c, after Perlin, SIGGRAPH 1985): `noise3(x,y,z)` and its
//! gradient `noise3x/y/z`, the fractal `fnoise3`, and `hermite`.
//!
//! The lattice values are the same integer hash Radiance uses, on 64-bit
//! integers that wrap, so that a texture is the same pattern in radfarm as
//! in rpict. `noise3` blends the eight corners of the unit cell around the
//! point with cubic Hermite weights, one axis at a time, using the corner
//! gradients as tangents; `fnoise3` refines a cube of random corner values
//! by midpoint displacement down to a cell of 0.001.

/// A lattice value in (-1, 1] from an integer seed.
fn lattice(seed: i64) -> f64 {
    let s = seed.wrapping_shl(13) ^ seed;
    let h = s
        .wrapping_mul(s.wrapping_mul(s).wrapping_mul(15731).wrapping_add(789_221))
        .wrapping_add(1_376_312_589)
        & 0x7fff_ffff;
    1.0 - h as f64 / 1_073_741_824.0
}

/// The four values at a lattice corner: the gradient along x, y, z, and
/// the value itself.
fn corner(x: i64, y: i64, z: i64) -> [f64; 4] {
    let seed = |a: i64, b: i64, c: i64| {
        x.wrapping_mul(a)
            .wrapping_add(y.wrapping_mul(b))
            .wrapping_add(z.wrapping_mul(c))
    };
    [
        lattice(seed(67, 59, 71)),
        lattice(seed(73, 79, 83)),
        lattice(seed(89, 97, 101)),
        lattice(seed(103, 107, 109)),
    ]
}

fn h1(t: f64) -> f64 {
    (2.0 * t - 3.0) * t * t + 1.0
}
fn h2(t: f64) -> f64 {
    (-2.0 * t + 3.0) * t * t
}
fn h3(t: f64) -> f64 {
    ((t - 2.0) * t + 1.0) * t
}
fn h4(t: f64) -> f64 {
    (t - 1.0) * t * t
}

/// `hermite(p0, p1, r0, r1, t)`: the cubic from p0 to p1 with tangents r0
/// and r1, at t.
pub fn hermite(p0: f64, p1: f64, r0: f64, r1: f64, t: f64) -> f64 {
    p0 * h1(t) + p1 * h2(t) + r0 * h3(t) + r1 * h4(t)
}

/// The cell of a point: its lower lattice corner and the offsets in it.
struct Cell {
    lo: [i64; 3],
    frac: [f64; 3],
}

/// Blends corners `corner_bits` (bit k set: the upper side on axis k) over
/// the first `axes` axes; the result's last entry is the value.
fn blend(cell: &Cell, corner_bits: usize, axes: usize) -> [f64; 4] {
    if axes == 0 {
        let at = |k: usize| cell.lo[k] + ((corner_bits >> k) & 1) as i64;
        return corner(at(0), at(1), at(2));
    }
    let k = axes - 1;
    let lo = blend(cell, corner_bits, k);
    let hi = blend(cell, corner_bits | 1 << k, k);
    let t = cell.frac[k];
    let (w0, w1) = (h1(t), h2(t));
    [
        lo[0] * w0 + hi[0] * w1,
        lo[1] * w0 + hi[1] * w1,
        lo[2] * w0 + hi[2] * w1,
        lo[3] * w0 + hi[3] * w1 + lo[k] * h3(t) + hi[k] * h4(t),
    ]
}

/// `[noise3x, noise3y, noise3z, noise3]` at a point.
pub fn noise3(p: [f64; 3]) -> [f64; 4] {
    let lo = p.map(|v| v.floor() as i64);
    let cell = Cell {
        lo,
        frac: [0, 1, 2].map(|k| p[k] - lo[k] as f64),
    };
    blend(&cell, 0, 3)
}

/// The cell of the fractal, 1/EPSILON lattice steps to a unit.
const FRACTAL_STEPS: i64 = 1000;
const EPSILON: f64 = 0.001;

fn fractal_value(v: [i64; 3]) -> f64 {
    lattice(
        v[0].wrapping_mul(17)
            .wrapping_add(v[1].wrapping_mul(23))
            .wrapping_add(v[2].wrapping_mul(29)),
    )
}

/// `fnoise3(x, y, z)`: fractal noise in about (-1, 1).
pub fn fnoise3(p: [f64; 3]) -> f64 {
    let mut s = FRACTAL_STEPS;
    // C's conversions: truncation toward zero for the point, floor for
    // the cube's corner.
    let target = p.map(|v| (s as f64 * v) as i64);
    let mut beg = p.map(|v| (s as f64 * v.floor()) as i64);
    let mut val = [0.0; 8];
    for (j, slot) in val.iter_mut().enumerate() {
        let v = [0, 1, 2].map(|i| beg[i] + if j & 1 << i != 0 { s } else { 0 });
        *slot = fractal_value(v);
    }
    loop {
        let mean = val.iter().sum::<f64>() * 0.125;
        s >>= 1;
        if s == 0 {
            return mean;
        }
        let scale = s as f64 * EPSILON;
        let mut branch = 0usize;
        let mut v = [0i64; 3];
        for i in 0..3 {
            v[i] = beg[i] + s;
            if target[i] > v[i] {
                branch |= 1 << i;
            }
        }
        val[!branch & 7] = mean + scale * fractal_value(v);
        for i in 0..3 {
            // The face centre across axis i.
            v[i] += if branch & 1 << i != 0 { s } else { -s };
            let side: f64 = (0..8)
                .filter(|&j| !(j ^ branch) & 1 << i != 0)
                .map(|j| val[j])
                .sum();
            val[!(branch ^ 1 << i) & 7] = 0.25 * side + scale * fractal_value(v);
            v[i] = beg[i] + s;
        }
        for i in 0..3 {
            // The edge centre along axis i.
            let (a, b) = ((i + 1) % 3, (i + 2) % 3);
            for k in [a, b] {
                v[k] += if branch & 1 << k != 0 { s } else { -s };
            }
            let ends = val[branch & !(1 << i)] + val[branch | 1 << i];
            val[branch ^ 1 << i] = 0.5 * ends + scale * fractal_value(v);
            v[a] = beg[a] + s;
            v[b] = beg[b] + s;
        }
        for i in 0..3 {
            if branch & 1 << i != 0 {
                beg[i] += s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_smooth_and_zero_gradient_free_at_lattice_points() {
        // At a lattice point the value is the corner's own value.
        let at = noise3([2.0, -3.0, 5.0]);
        assert_eq!(at[3], corner(2, -3, 5)[3]);
        assert_eq!(&at[..3], &corner(2, -3, 5)[..3]);
        // Continuous across a cell boundary.
        let a = noise3([2.0 - 1e-9, 0.5, 0.5])[3];
        let b = noise3([2.0 + 1e-9, 0.5, 0.5])[3];
        assert!((a - b).abs() < 1e-6, "{a} {b}");
        // In range.
        for k in 0..1000 {
            let p = [k as f64 * 0.137, k as f64 * -0.071, 3.3];
            let n = noise3(p)[3];
            assert!(n.abs() < 2.0, "{n}");
            let f = fnoise3(p);
            assert!(f.abs() < 1.5, "{f}");
        }
    }

    #[test]
    fn hermite_meets_its_ends() {
        assert_eq!(hermite(2.0, 5.0, 1.0, -1.0, 0.0), 2.0);
        assert_eq!(hermite(2.0, 5.0, 1.0, -1.0, 1.0), 5.0);
    }

    #[test]
    fn lattice_values_wrap_as_64_bit_integers() {
        // Large seeds must not panic on overflow.
        assert!(lattice(i64::MAX).abs() <= 1.0);
        assert!(lattice(i64::MIN).abs() <= 1.0);
        assert!(fnoise3([1e12, -1e12, 3.0]).is_finite());
    }
}
