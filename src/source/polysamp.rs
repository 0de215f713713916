//! Sampling a polygon source that is not a parallelogram by area, over the
//! triangles it was cut into at load time (radfarm's own counterpart of
//! Radiance's srcsamp.c `flatpart` for such polygons, which samples a
//! square of the polygon's area and loses what falls outside it).
//!
//! Each triangle is halved across its longest side until every part is at
//! least its longest side over `-ds` away from the point, within an equal
//! share of the `MAXSPART` budget (at least one part per triangle; at
//! `-ds 0` each triangle is one part). With `-dj` a sample aims at a point
//! drawn uniformly from the part shrunk by `dj` about its centroid and
//! stands for the part's area seen from there (cosine over squared
//! distance), so at `-dj 1` the mean is the exact irradiance: the parts
//! tile the polygon exactly. At `-dj 0` a sample aims along its part's
//! irradiance vector and stands for that vector's length, so a Lambertian
//! receiver with the whole part above its horizon gets the exact
//! irradiance whatever `-ds` (aiming at the centroid with the exact solid
//! angle is still 0.5% off at 64 parts for a 4 x 4 frame 1.5 above the
//! point). Parallelograms keep Radiance's area over squared distance at
//! their parts' centres (sample.rs), so rectangles still match rpict.

use super::sample::{SourceSample, MAXSPART};
use super::LightSource;
use glam::DVec3;

const FTINY: f64 = 1e-6;

/// The random dimensions of part `pi` of source `sn`: the same range as
/// other flat sources' parts for the first `MAXSPART`, then a range of its
/// own for polygons cut into more triangles than that.
fn part_dim(sn: usize, pi: usize) -> u32 {
    if pi < MAXSPART {
        (1 << 16) + ((sn * MAXSPART + pi) as u32) * 3
    } else {
        (1u32 << 30).wrapping_add((((sn << 16) + pi) as u32).wrapping_mul(2))
    }
}

/// The integral of the unit direction over triangle `t`'s solid angle
/// seen from `org` (Arvo's irradiance vector, by Lambert's formula: half
/// the sum over edges of the angle each subtends times the unit normal of
/// the plane through `org` and the edge). Its dot product with a unit
/// normal the triangle is wholly above is the triangle's projected solid
/// angle; its direction is the mean direction, within the triangle.
fn irradiance_vector(t: [DVec3; 3], org: DVec3) -> DVec3 {
    let v = t.map(|v| (v - org).normalize());
    let mut phi = DVec3::ZERO;
    for i in 0..3 {
        let (a, b) = (v[i], v[(i + 1) % 3]);
        let c = a.cross(b);
        phi += c.normalize_or_zero() * c.length().atan2(a.dot(b));
    }
    if phi.dot(v[0] + v[1] + v[2]) < 0.0 {
        phi = -phi;
    }
    0.5 * phi
}

/// Halves `tri` across its longest side while `org` is closer than that
/// side times `k` (squared) and the budget `mp` allows.
fn split(org: DVec3, mp: usize, k: f64, tri: [DVec3; 3], out: &mut impl FnMut([DVec3; 3])) {
    let c = (tri[0] + tri[1] + tri[2]) / 3.0;
    let len2 = |i: usize| tri[i].distance_squared(tri[(i + 1) % 3]);
    let i = (0..3).fold(0, |b, i| if len2(i) > len2(b) { i } else { b });
    if mp < 2 || org.distance_squared(c) >= k * len2(i) {
        return out(tri);
    }
    let (a, b, o) = (tri[i], tri[(i + 1) % 3], tri[(i + 2) % 3]);
    let m = (a + b) * 0.5;
    split(org, mp / 2, k, [a, m, o], out);
    split(org, mp / 2, k, [m, b, o], out);
}

/// Calls `f` with every sample of polygon source `src` (number `sn`, cut
/// into `pieces`) seen from `org`, and the distance to it.
#[allow(clippy::too_many_arguments)]
pub(super) fn for_each_sample(
    src: &LightSource,
    pieces: &[[DVec3; 3]],
    sn: usize,
    org: DVec3,
    weight: f64,
    (ds, dj): (f64, f64),
    rand: &mut impl FnMut(u32) -> f64,
    mut f: impl FnMut(SourceSample, f64),
) {
    if (org - src.sloc).dot(src.snorm) <= 0.0 {
        return;
    }
    let (mp, k) = if ds > FTINY {
        ((MAXSPART / pieces.len()).max(1), (weight / ds).powi(2))
    } else {
        (1, 0.0)
    };
    let dj = dj.min(1.0);
    let mut pi = 0;
    let mut emit = |t: [DVec3; 3]| {
        let c = (t[0] + t[1] + t[2]) / 3.0;
        let mut p = c;
        if dj > FTINY {
            let dim = part_dim(sn, pi);
            let s = rand(dim).sqrt();
            let r = rand(dim + 1);
            let q = t[0] * (1.0 - s) + t[1] * (s * (1.0 - r)) + t[2] * (s * r);
            p = c + (q - c) * dj;
        }
        pi += 1;
        let v = p - org;
        let d = v.length();
        if d == 0.0 || -src.snorm.dot(v) <= FTINY * d {
            return;
        }
        let s = if dj > FTINY {
            let area = super::triangulate::tri_area(&t);
            SourceSample {
                dir: v / d,
                dom: area * -src.snorm.dot(v) / (d * d * d),
            }
        } else {
            let phi = irradiance_vector(t, org);
            SourceSample {
                dir: phi.normalize(),
                dom: phi.length(),
            }
        };
        f(s, d);
    };
    for &t in pieces {
        split(org, mp, k, t, &mut emit);
    }
}
