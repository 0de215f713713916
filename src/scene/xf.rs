//! Transform arguments as a matrix (Radiance's src/common/xf.c): `-t x y
//! z`, `-rx/-ry/-rz degrees`, `-s factor`, `-mx/-my/-mz`, and `-i N`, which
//! repeats the transforms that follow it N times. Transforms apply in the
//! order given, in Radiance's row-vector convention.

use super::parser::{parse_int, parse_real, Real};

/// A 4x4 transform in Radiance's row-vector convention (`p' = p M`) with
/// its overall scale (negative when it mirrors).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Xf {
    pub m: [[f64; 4]; 4],
    pub sca: f64,
}

const IDENT: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

fn mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut r = [[0.0; 4]; 4];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

impl Xf {
    /// The identity.
    pub fn identity() -> Self {
        Xf { m: IDENT, sca: 1.0 }
    }

    /// Transform a point.
    pub fn point(&self, p: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        std::array::from_fn(|j| p[0] * m[0][j] + p[1] * m[1][j] + p[2] * m[2][j] + m[3][j])
    }

    /// Transform a direction (no translation).
    pub fn vector(&self, v: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        std::array::from_fn(|j| v[0] * m[0][j] + v[1] * m[1][j] + v[2] * m[2][j])
    }

    fn then(&mut self, other: &Xf) {
        self.m = mul(&self.m, &other.m);
        self.sca *= other.sca;
    }

    /// `self` applied `n` times (by squaring, so huge `-i` counts are cheap).
    fn pow(&self, mut n: u64) -> Xf {
        let (mut acc, mut base) = (Xf::identity(), *self);
        while n > 0 {
            if n & 1 == 1 {
                acc.then(&base);
            }
            let b = base;
            base.then(&b);
            n >>= 1;
        }
        acc
    }
}

/// Parse transform arguments as xf.c does; returns the transform and how
/// many words it used (it stops at the first word that is not one).
pub fn parse_xf(args: &[String]) -> (Xf, usize) {
    let mut total = Xf::identity();
    let mut cur = Xf::identity();
    let mut icnt: u64 = 1;
    let mut i = 0;
    let real = |k: usize| match args.get(k).map(|w| parse_real(w)) {
        Some(Real::Finite(v)) => Some(v),
        _ => None,
    };
    while let Some(word) = args.get(i) {
        let mut m4 = Xf::identity();
        match word.as_str() {
            "-t" => match (real(i + 1), real(i + 2), real(i + 3)) {
                (Some(x), Some(y), Some(z)) => {
                    m4.m[3][..3].copy_from_slice(&[x, y, z]);
                    i += 3;
                }
                _ => break,
            },
            "-rx" | "-ry" | "-rz" => {
                let Some(deg) = real(i + 1) else { break };
                let (s, c) = deg.to_radians().sin_cos();
                let (a, b) = match word.as_str() {
                    "-rx" => (1, 2),
                    "-ry" => (2, 0),
                    _ => (0, 1),
                };
                m4.m[a][a] = c;
                m4.m[b][b] = c;
                m4.m[a][b] = s;
                m4.m[b][a] = -s;
                i += 1;
            }
            "-s" => match real(i + 1) {
                Some(f) if f != 0.0 => {
                    for k in 0..3 {
                        m4.m[k][k] = f;
                    }
                    m4.sca = f;
                    i += 1;
                }
                _ => break,
            },
            "-mx" | "-my" | "-mz" => {
                let k = usize::from(word.as_bytes()[2] - b'x');
                m4.m[k][k] = -1.0;
                m4.sca = -1.0;
            }
            "-i" => {
                let Some(n) = args.get(i + 1).and_then(|w| parse_int(w)) else {
                    break;
                };
                total.then(&cur.pow(icnt));
                icnt = n.max(0) as u64;
                cur = Xf::identity();
                i += 2;
                continue;
            }
            _ => break,
        }
        cur.then(&m4);
        i += 1;
    }
    total.then(&cur.pow(icnt));
    (total, i)
}
