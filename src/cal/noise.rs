//! The renderer's noise functions for procedural textures (Radiance's
//! noise3.c since 2018): `noise3(x,y,z)` is Ken Perlin's improved noise
//! (2002), 0 at every lattice point; `noise3x/y/z` are its partial
//! derivatives as backward difference quotients over 0.0005; `fnoise3` is
//! fractal noise, a cube of random corner values refined by midpoint
//! displacement down to a cell of 0.0005, on the same integer hash as
//! Radiance (64-bit integers that wrap), so that a texture is the same
//! pattern in radfarm as in rpict. `hermite` is the cubic of rayinit.cal.

/// A lattice value in (-1, 1] from an integer seed.
fn lattice(seed: i64) -> f64 {
    let s = seed.wrapping_shl(13) ^ seed;
    let h = s
        .wrapping_mul(s.wrapping_mul(s).wrapping_mul(15731).wrapping_add(789_221))
        .wrapping_add(1_376_312_589)
        & 0x7fff_ffff;
    1.0 - h as f64 / 1_073_741_824.0
}

/// Ken Perlin's permutation of 0..=255 (his reference implementation of
/// improved noise, 2002), which Radiance's noise3 uses.
const PERM: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69,
    142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219,
    203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230,
    220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76,
    132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173,
    186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163,
    70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232,
    178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162,
    241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204,
    176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141,
    128, 195, 78, 66, 215, 61, 156, 180,
];

fn perm(i: i32) -> i32 {
    PERM[(i & 0xff) as usize] as i32
}

/// The quintic that blends the cell's corners, 6t^5 - 15t^4 + 10t^3.
fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

/// The dot product of the offset with one of 12 gradient directions,
/// chosen by the low four bits of `hash`.
fn grad(hash: i32, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

/// The lower corner of the cell on one axis, as Radiance finds it: C's
/// truncation, less one below zero (so a negative integer is the upper
/// corner of the cell beneath it).
fn cell(x: f64) -> i32 {
    (x as i32).wrapping_sub((x < 0.0) as i32)
}

/// Improved Perlin noise at a point: 0 at every lattice point.
fn perlin(x: f64, y: f64, z: f64) -> f64 {
    let (cx, cy, cz) = (cell(x), cell(y), cell(z));
    let (x, y, z) = (x - cx as f64, y - cy as f64, z - cz as f64);
    let (cx, cy, cz) = (cx & 0xff, cy & 0xff, cz & 0xff);
    let (u, v, w) = (fade(x), fade(y), fade(z));
    let a = perm(cx) + cy;
    let (aa, ab) = (perm(a) + cz, perm(a + 1) + cz);
    let b = perm(cx + 1) + cy;
    let (ba, bb) = (perm(b) + cz, perm(b + 1) + cz);
    lerp(
        w,
        lerp(
            v,
            lerp(u, grad(perm(aa), x, y, z), grad(perm(ba), x - 1.0, y, z)),
            lerp(
                u,
                grad(perm(ab), x, y - 1.0, z),
                grad(perm(bb), x - 1.0, y - 1.0, z),
            ),
        ),
        lerp(
            v,
            lerp(
                u,
                grad(perm(aa + 1), x, y, z - 1.0),
                grad(perm(ba + 1), x - 1.0, y, z - 1.0),
            ),
            lerp(
                u,
                grad(perm(ab + 1), x, y - 1.0, z - 1.0),
                grad(perm(bb + 1), x - 1.0, y - 1.0, z - 1.0),
            ),
        ),
    )
}

/// The step of the noise's difference quotients and of the fractal's cell.
const EPSILON: f64 = 0.0005;

thread_local! {
    /// The last point's noise (Radiance's noise3 keeps the same), so that
    /// `noise3x`, `noise3y` and `noise3z` at one point cost four noise
    /// evaluations between them, not twelve.
    static LAST: std::cell::Cell<Option<([f64; 3], f64)>> = const { std::cell::Cell::new(None) };
}

/// Component `i` of `[noise3x, noise3y, noise3z, noise3]` at `p`: the
/// noise (3) or one of its partial derivatives as a backward difference
/// quotient (0 to 2), as Radiance computes them.
pub fn noise3_part(p: [f64; 3], i: usize) -> f64 {
    let f = LAST.with(|c| match c.get() {
        Some((q, f)) if q == p => f,
        _ => {
            let f = perlin(p[0], p[1], p[2]);
            c.set(Some((p, f)));
            f
        }
    });
    if i == 3 {
        return f;
    }
    let mut q = p;
    q[i] -= EPSILON;
    (f - perlin(q[0], q[1], q[2])) / EPSILON
}

/// `hermite(p0, p1, r0, r1, t)`: the cubic from p0 to p1 with tangents r0
/// and r1, at t (rayinit.cal defines the same).
pub fn hermite(p0: f64, p1: f64, r0: f64, r1: f64, t: f64) -> f64 {
    p0 * ((2.0 * t - 3.0) * t * t + 1.0)
        + p1 * ((-2.0 * t + 3.0) * t * t)
        + r0 * (((t - 2.0) * t + 1.0) * t)
        + r1 * ((t - 1.0) * t * t)
}

fn fractal_value(v: [i64; 3]) -> f64 {
    lattice(
        v[0].wrapping_mul(17)
            .wrapping_add(v[1].wrapping_mul(23))
            .wrapping_add(v[2].wrapping_mul(29)),
    )
}

/// `fnoise3(x, y, z)`: fractal noise in about (-1, 1).
pub fn fnoise3(p: [f64; 3]) -> f64 {
    // Lattice steps to a unit: C's truncation of 1/EPSILON.
    let mut s = (1.0 / EPSILON) as i64;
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
        for (i, b) in beg.iter_mut().enumerate() {
            if branch & 1 << i != 0 {
                *b += s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noise3(p: [f64; 3]) -> [f64; 4] {
        std::array::from_fn(|i| noise3_part(p, i))
    }

    #[test]
    fn noise_is_zero_on_the_lattice_and_continuous_between() {
        for p in [[2.0, -3.0, 5.0], [0.0, 0.0, 0.0], [-1.0, 7.0, -200.0]] {
            assert_eq!(noise3(p)[3], 0.0, "{p:?}");
        }
        let a = noise3([2.0 - 1e-9, 0.5, 0.5])[3];
        let b = noise3([2.0 + 1e-9, 0.5, 0.5])[3];
        assert!((a - b).abs() < 1e-6, "{a} {b}");
        for k in 0..1000 {
            let p = [k as f64 * 0.137, k as f64 * -0.071, 3.3];
            let n = noise3(p);
            assert!(n[3].abs() <= 1.5, "{n:?}");
            // The difference quotient is the derivative, nearly.
            let h = 1e-6;
            let d =
                (noise3([p[0] + h, p[1], p[2]])[3] - noise3([p[0] - h, p[1], p[2]])[3]) / (2.0 * h);
            assert!((n[0] - d).abs() < 0.02, "{} against {d}", n[0]);
            assert!(fnoise3(p).abs() < 1.5);
        }
    }

    #[test]
    fn hermite_meets_its_ends() {
        assert_eq!(hermite(2.0, 5.0, 1.0, -1.0, 0.0), 2.0);
        assert_eq!(hermite(2.0, 5.0, 1.0, -1.0, 1.0), 5.0);
    }

    #[test]
    fn lattice_values_wrap_as_64_bit_integers() {
        assert!(lattice(i64::MAX).abs() <= 1.0);
        assert!(lattice(i64::MIN).abs() <= 1.0);
        assert!(fnoise3([1e12, -1e12, 3.0]).is_finite());
        assert!(noise3([1e12, -1e12, 3.0])[3].is_finite());
    }
}
