//! Sampling the hemisphere over a point in stratified divisions, with
//! super-samples where neighbouring divisions disagree (ambcomp.c's
//! `samp_hemi`, `ambsample`, `ambcollision`, `getambdiffs`,
//! `ambsupersamp`), as Radiance 6.0.1 has them: the peer, pyradiance
//! 1.3.1, vendors that ambcomp.c although it calls itself 6.0a. Random
//! numbers come from the caller's key.

use super::compute::{AmbientSample, AmbientTracer};
use super::params::AmbientParams;
use super::{AVGREFL, FHUGE, FTINY};
use crate::color::{bright, Color};
use crate::random::RandomKey;
use crate::raytrace::Ray;
use glam::DVec3;
use std::f64::consts::PI;

/// Fewest divisions per axis when caching (Radiance's `MINADIV`).
pub(crate) const MINADIV: usize = 7;

/// The least spacing of first samples, in divisions (Radiance 6.0.1's
/// `MINSDIST`).
const MINSDIST: f64 = 0.2;

/// How many new positions a colliding first sample may try before it is
/// put in its division's middle (Radiance 6's 20 trade-ins).
const MAXTRADES: u32 = 20;

/// One division's sample (`AMBSAMP`).
#[derive(Clone, Copy, Default)]
pub(crate) struct AmbSamp {
    /// Its value times the division coefficient.
    pub v: Color,
    /// Reciprocal of the nearest hit distance (0: not sampled).
    pub d: f64,
    /// The first sample's hit point.
    pub p: DVec3,
    /// Normalised brightness for the Hessian (ambcomp.c overwrites the
    /// Y channel of `v` with it).
    pub y: f64,
    /// The first sample's position in the division, for its super-samples.
    pub first: [f64; 2],
}

/// A sampled hemisphere (`AMBHEMI`).
pub(crate) struct Hemi {
    pub pos: DVec3,
    pub normal: DVec3,
    /// Divisions per axis.
    pub ns: usize,
    /// How many divisions were sampled; negative when some failed.
    pub sample_ok: i64,
    /// Each division's share of the caller's coefficient.
    pub acoef: Color,
    /// The sum of all division values: the result.
    pub acol: Color,
    pub ux: DVec3,
    pub uy: DVec3,
    pub sa: Vec<AmbSamp>,
    /// The parent ray's weight and ambient level.
    weight: f64,
    level: u32,
    caching: bool,
    scene_size: f64,
    key: RandomKey,
}

/// Shirley and Chiu's concentric map of the unit square to the unit disk
/// (Radiance's `square2disk`).
pub(crate) fn square_to_disk(sx: f64, sy: f64) -> (f64, f64) {
    let (a, b) = (2.0 * sx - 1.0, 2.0 * sy - 1.0);
    let (r, phi) = if a > -b {
        if a > b {
            (a, PI / 4.0 * (b / a))
        } else {
            (b, PI / 4.0 * (2.0 - a / b))
        }
    } else if a < b {
        (-a, PI / 4.0 * (4.0 + b / a))
    } else if b != 0.0 {
        (-b, PI / 4.0 * (6.0 - a / b))
    } else {
        (-b, 0.0)
    };
    let r = r * 0.999_999_999_999_9;
    (r * phi.cos(), r * phi.sin())
}

/// A random unit vector perpendicular to `n` (fvect.c's
/// `getperpendicular` with randomisation).
pub(crate) fn perpendicular(n: DVec3, key: RandomKey) -> DVec3 {
    const ORDERS: [[usize; 3]; 6] = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut v1 = DVec3::new(0.5 - key.get(0), 0.5 - key.get(1), 0.5 - key.get(2));
    let ord = ORDERS[((key.get(3) * 6.0) as usize).min(5)];
    let i = (0..3)
        .rev()
        .find(|&i| n[ord[i]].abs() < 0.6)
        .unwrap_or(ord[0]);
    v1[ord[i]] = 1.0;
    v1.cross(n).normalize()
}

impl Hemi {
    #[inline]
    fn at(&self, i: usize, j: usize) -> usize {
        i * self.ns + j
    }

    /// Whether the disk point (x, y) of division (i, j) lies within a fifth
    /// of a division (`MINSDIST`, as an area: π·0.2²/ns²) of a neighbour's
    /// first sample, measured on the tangent-plane disk (Radiance 6's
    /// `ambcollision`).
    fn collides(&self, i: usize, j: usize, x: f64, y: f64) -> bool {
        let ns = self.ns as f64;
        let limit = PI * MINSDIST * MINSDIST / (ns * ns);
        for ii in i.saturating_sub(1)..=(i + 1).min(self.ns - 1) {
            for jj in j.saturating_sub(1)..=(j + 1).min(self.ns - 1) {
                let ap = &self.sa[self.at(ii, jj)];
                if (ii == i && jj == j) || ap.d <= 0.5 / FHUGE {
                    continue;
                }
                let avec = (ap.p - self.pos).normalize();
                let (dx, dy) = (avec.dot(self.ux) - x, avec.dot(self.uy) - y);
                if dx * dx + dy * dy < limit {
                    return true;
                }
            }
        }
        false
    }

    /// Traces sample `n` of division (i, j) (`ambsample`); false when the
    /// ray could not be traced.
    pub(crate) fn sample(
        &mut self,
        tracer: &mut impl AmbientTracer,
        i: usize,
        j: usize,
        n: u32,
    ) -> bool {
        let idx = self.at(i, j);
        let key = self.key.child(1 + idx as u64).child(u64::from(n));
        let rw = if self.caching {
            AVGREFL
        } else {
            self.acoef.max_element().min(1.0)
        };
        // A first sample too close to a neighbour's is moved: up to 20
        // fresh positions, then one in the division's middle, unchecked
        // (Radiance 6 trades the position in at a global "lot" of earlier
        // rejects instead; that depends on the order of all hemispheres
        // before, which the key must not, so ours draws from the key).
        let (mut s0, mut s1) = if n == 0 {
            (key.get(0), key.get(1))
        } else {
            // Super-samples spread over the division with the first as
            // one stratified net (rpict's default -u- draws them from
            // consecutive, anticorrelated entries of its table).
            crate::random::shifted_net(self.sa[idx].first, n)
        };
        let to_disk = |s0: f64, s1: f64| {
            square_to_disk(
                (j as f64 + s1) / self.ns as f64,
                (i as f64 + s0) / self.ns as f64,
            )
        };
        let (mut x, mut y) = to_disk(s0, s1);
        if n == 0 && self.ns >= 4 {
            for tries in 1..=MAXTRADES + 1 {
                if !self.collides(i, j, x, y) {
                    break;
                }
                if tries <= MAXTRADES {
                    (s0, s1) = (key.get(2 * tries), key.get(2 * tries + 1));
                } else {
                    let m = 1.0 - 2.0 * MINSDIST;
                    s0 = MINSDIST + m * key.get(2 * tries);
                    s1 = MINSDIST + m * key.get(2 * tries + 1);
                }
                (x, y) = to_disk(s0, s1);
            }
        }
        if n == 0 {
            self.sa[idx].first = [s0, s1];
        }
        let zd = (1.0 - x * x - y * y).max(0.0).sqrt();
        let dir = (self.ux * x + self.uy * y + self.normal * zd).normalize();
        let s = AmbientSample {
            ray: Ray::new(self.pos, dir),
            weight: self.weight * rw.min(1.0),
            level: self.level + 1,
            key: key.child(7),
            index: idx as u32,
        };
        let Some((radiance, dist)) = tracer.trace_sample(&s) else {
            return false;
        };
        let zd = if dist.is_nan() {
            FHUGE
        } else {
            dist.min(FHUGE)
        };
        if zd <= FTINY {
            return false;
        }
        let col = radiance * self.acoef;
        let (scene, pos) = (self.scene_size, self.pos);
        let ap = &mut self.sa[idx];
        if zd * ap.d < 1.0 {
            ap.d = 1.0 / zd;
        }
        if n == 0 {
            ap.p = pos + dir * zd.min(10.0 * scene + 1000.0);
            ap.v = col;
        } else {
            self.acol -= ap.v;
            let f = 1.0 / f64::from(n + 1);
            ap.v = ap.v * (f * f64::from(n)) + col * f;
        }
        self.acol += self.sa[idx].v;
        true
    }

    /// Each division's estimated variance (`getambdiffs` as Radiance 6.0
    /// has it): the squared relative brightness differences to its
    /// neighbours (above, behind, diagonal), scaled to six neighbours'
    /// worth at the edges and corners, then blurred so that a division
    /// keeps half of its estimate and gets an eighth of each neighbour's.
    /// Without the blur, super-samples pile onto the one division on the
    /// bright side of an edge (a window seen from the floor), and the
    /// extreme first samples they refine leave the hemisphere biased dark.
    fn diffs(&self) -> Vec<f64> {
        let ns = self.ns;
        let normf = 1.0 / (bright(self.acoef) + FTINY);
        let mut e = vec![0.0; ns * ns];
        let diff = |b: f64, b1: f64| {
            let d = b - b1;
            d * d * normf / (b + b1 + FTINY)
        };
        for i in 0..ns {
            for j in 0..ns {
                let k = i * ns + j;
                let b = bright(self.sa[k].v);
                let add = |other: usize, e: &mut Vec<f64>| {
                    let d2 = diff(b, bright(self.sa[other].v));
                    e[k] += d2;
                    e[other] += d2;
                };
                if i > 0 {
                    add(k - ns, &mut e);
                }
                if j == 0 {
                    continue;
                }
                add(k - 1, &mut e);
                if i > 0 {
                    add(k - ns - 1, &mut e);
                }
            }
        }
        for k in [0, ns - 1, (ns - 1) * ns, ns * ns - 1] {
            e[k] *= 6.0 / 3.0;
        }
        for i in 1..ns - 1 {
            for k in [i * ns, i * ns + ns - 1, i, (ns - 1) * ns + i] {
                e[k] *= 6.0 / 5.0;
            }
        }
        blur(&e, ns)
    }

    /// Spends `cnt` extra samples on the divisions in proportion to their
    /// estimated variance (`ambsupersamp`). Returns how many were traced.
    fn super_sample(&mut self, tracer: &mut impl AmbientTracer, mut cnt: i64) -> u32 {
        let earr = self.diffs();
        let mut e2rem: f64 = earr.iter().sum();
        let mut traced = 0;
        let key = self.key.child(0x5u64 << 40);
        for (k, &ek) in earr.iter().enumerate() {
            if e2rem <= FTINY || cnt <= 0 {
                break;
            }
            let nss = (ek / e2rem * cnt as f64 + key.get(k as u32)) as i64;
            let (i, j) = (k / self.ns, k % self.ns);
            let mut n = 1;
            while n <= nss && self.sample(tracer, i, j, n as u32) {
                traced += 1;
                n += 1;
                cnt -= 1;
                if cnt == 0 {
                    return traced;
                }
            }
            e2rem -= ek;
        }
        traced
    }
}

/// The blur of Radiance 6.0's `getambdiffs`, over the divisions that have
/// a neighbour after them in both directions: each keeps half of its own
/// estimate and passes an eighth to the division after it in each
/// direction, taking an eighth of theirs. The last row and column keep
/// none of their own estimate (an eighth of it goes back to the division
/// before them) and get only an eighth of that division's, as in Radiance.
fn blur(e: &[f64], ns: usize) -> Vec<f64> {
    let mut out = vec![0.0; ns * ns];
    for i in 0..ns - 1 {
        for j in 0..ns - 1 {
            let k = i * ns + j;
            out[k] += 0.5 * e[k] + 0.125 * (e[k + 1] + e[k + ns]);
            out[k + 1] += 0.125 * e[k];
            out[k + ns] += 0.125 * e[k];
        }
    }
    out
}

/// Whether `n` super-samples are spent on a hemisphere of `ns` × `ns`
/// divisions: more than 8 and at least four per row of divisions. The
/// second condition is Radiance's since April 2024 (the 2021 ambcomp.c
/// has only the first); rpict 6.0a's ray counts on one pixel show it too:
/// at `-ad 81, 256` (9 and 16 divisions per axis) super-sampling starts at
/// `-as 36, 64`, and at the second bounce's 11 divisions (`-ad 256`,
/// weight 0.5) at `-as 88` (44 super-samples). Without it every
/// second-bounce hemisphere of a `-ad 256 -as 64` render is super-sampled,
/// whose bias darkened the conference room by 3 to 7%.
pub(crate) fn super_samples_pay(n: i64, ns: usize) -> bool {
    n > 8 && n >= 4 * ns as i64
}

/// Samples the hemisphere over `pos` (`samp_hemi`): `rcol` is the
/// caller's coefficient, `wt` the weight that sets the division count.
/// Returns the hemisphere with its total in `acol`, or `None` when nothing
/// could be sampled. The second value is the number of super-samples.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_hemisphere(
    params: &AmbientParams,
    pos: DVec3,
    normal: DVec3,
    level: u32,
    ray_weight: f64,
    rcol: Color,
    mut wt: f64,
    key: RandomKey,
    tracer: &mut impl AmbientTracer,
) -> Option<(Hemi, u32)> {
    if bright(rcol) <= FTINY {
        return None;
    }
    let caching = params.caching();
    let div = f64::from(params.divisions);
    if !caching {
        let d = 0.8 * rcol.max_element() * ray_weight / (div * params.min_weight);
        wt = wt.min(d);
    }
    let min_n = if caching { MINADIV } else { 1 };
    let ns = ((div * wt).sqrt() + 0.5).max(0.0) as usize;
    let ns = ns.max(min_n);
    let ux = perpendicular(normal, key.child(0));
    let mut h = Hemi {
        pos,
        normal,
        ns,
        sample_ok: 0,
        acoef: rcol / (ns * ns) as f64,
        acol: Color::ZERO,
        ux,
        uy: normal.cross(ux),
        sa: vec![AmbSamp::default(); ns * ns],
        weight: ray_weight,
        level,
        caching,
        scene_size: params.scene_size,
        key,
    };
    for i in (0..ns).rev() {
        for j in (0..ns).rev() {
            h.sample_ok += i64::from(h.sample(tracer, i, j, 0));
        }
    }
    if h.sample_ok == 0 {
        return None;
    }
    if h.sample_ok < (ns * ns) as i64 {
        h.sample_ok = -h.sample_ok;
        return Some((h, 0));
    }
    if h.sample_ok <= (MINADIV * MINADIV) as i64 {
        return Some((h, 0));
    }
    let n = (f64::from(params.super_samples) * wt + 0.5) as i64;
    let extra = if super_samples_pay(n, ns) {
        h.super_sample(tracer, n)
    } else {
        0
    };
    Some((h, extra))
}

#[cfg(test)]
mod tests {
    use super::{blur, sample_hemisphere, MINSDIST};
    use crate::ambient::compute_tests::tracer;
    use crate::ambient::params::AmbientParams;
    use crate::color::Color;
    use crate::random::RandomKey;
    use glam::DVec3;
    use std::f64::consts::PI;

    #[test]
    fn first_samples_keep_a_fifth_of_a_division_apart() {
        let params = AmbientParams::for_scene(10.0);
        let mut t = tracer(|_, _| (Color::splat(0.5), 2.0));
        let (h, _) = sample_hemisphere(
            &params,
            DVec3::ZERO,
            DVec3::Z,
            0,
            1.0,
            Color::ONE,
            1.0,
            RandomKey::pixel(0, 4, 5, 6),
            &mut t,
        )
        .expect("sampled");
        let ns = h.ns;
        assert!(ns >= 16, "{ns} divisions per axis");
        let disk = |k: usize| {
            let d = (h.sa[k].p - h.pos).normalize();
            (d.dot(h.ux), d.dot(h.uy))
        };
        let (mut closest, mut within_old) = (f64::INFINITY, 0);
        for i in 0..ns {
            for j in 0..ns {
                for (ii, jj) in [(i + 1, j), (i, j + 1), (i + 1, j + 1)] {
                    if ii >= ns || jj >= ns {
                        continue;
                    }
                    let (a, b) = (disk(i * ns + j), disk(ii * ns + jj));
                    let dist = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt() * ns as f64;
                    closest = closest.min(dist);
                    // Radiance 5's spacing: a quarter of pi over ns radians.
                    within_old += usize::from(dist < PI / 4.0);
                }
            }
        }
        let spacing = (PI * MINSDIST * MINSDIST).sqrt();
        assert!(closest >= spacing, "{closest} < {spacing} (in divisions)");
        assert!(within_old > 0, "no pair within Radiance 5's wider spacing");
    }

    #[test]
    fn blur_keeps_half_and_gives_an_eighth_to_each_neighbour() {
        // One estimate in the middle of 4 x 4 divisions.
        let mut e = vec![0.0; 16];
        e[5] = 8.0;
        let b = blur(&e, 4);
        let want = [
            0.0, 1.0, 0.0, 0.0, //
            1.0, 4.0, 1.0, 0.0, //
            0.0, 1.0, 0.0, 0.0, //
            0.0, 0.0, 0.0, 0.0,
        ];
        assert_eq!(b, want);
        // An estimate in the last row or column is not kept: an eighth of
        // it goes to the division before it, and the last corner's is lost.
        let mut e = vec![0.0; 16];
        e[7] = 8.0;
        e[13] = 8.0;
        e[15] = 8.0;
        let mut want = vec![0.0; 16];
        want[6] = 1.0;
        want[9] = 1.0;
        assert_eq!(blur(&e, 4), want);
        let mut e = vec![0.0; 16];
        e[10] = 8.0;
        let b = blur(&e, 4);
        assert_eq!((b[10], b[11], b[14], b[6], b[9]), (4.0, 1.0, 1.0, 1.0, 1.0));
    }
}
