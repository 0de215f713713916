//! Interpolating the ambient value at a point from nearby records
//! (ambient.c's `sumambient`, `extambient`, `plugaleak`), as Radiance 5 and
//! 6 do: each record within its Hessian radii (scaled by `-aa`), facing the
//! same way within 10 degrees plus `-aa` radians and not behind the point,
//! is extrapolated with its gradients and weighted by a hat function of
//! both its angular and its positional distance.

use super::cache::{AmbientCache, Node, OCTSCALE};
use super::params::AmbientParams;
use super::record::AmbientRecord;
use super::FTINY;
use crate::color::Color;
use crate::raytrace::Ray;
use glam::DVec3;
use std::f64::consts::PI;

/// What a shading point asks of the cache.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientQuery {
    /// The hit point.
    pub pos: DVec3,
    /// The unperturbed surface normal, turned to face the incoming ray.
    pub normal: DVec3,
    /// The shading normal (perturbed by a texture; else `normal`).
    pub shading_normal: DVec3,
    /// The ambient bounce level of the ray that hit here (0 for a primary
    /// or specular ray from one).
    pub level: u32,
    /// The weight of that ray (Radiance's `rweight`).
    pub weight: f64,
}

impl AmbientQuery {
    /// A query with the shading normal equal to the surface normal.
    pub fn new(pos: DVec3, normal: DVec3, level: u32, weight: f64) -> Self {
        AmbientQuery {
            pos,
            normal,
            shading_normal: normal,
            level,
            weight,
        }
    }
}

/// Extrapolates a record's value to a point and shading normal with its
/// gradients (`extambient`); `None` when the extrapolation falls to the
/// floor of 5%, which Radiance treats as unusable.
pub(crate) fn extrapolate(av: &AmbientRecord, pos: DVec3, shading_normal: DVec3) -> Option<Color> {
    let (u, v) = (av.up, av.v_dir());
    let mut d = 1.0;
    d += (pos - av.pos).dot(u * av.pos_gradient[0] + v * av.pos_gradient[1]);
    d += av
        .normal
        .cross(shading_normal)
        .dot(u * av.dir_gradient[0] + v * av.dir_gradient[1]);
    let d = d.clamp(0.05, 20.0);
    (d > 0.05).then(|| av.value * d)
}

/// Whether a record's light may leak through an occluder to this point
/// (`plugaleak`): only in directions its corral flags, one short ray
/// aimed 20 degrees above the query's tangent plane toward the record.
fn leaks(
    q: &AmbientQuery,
    av: &AmbientRecord,
    ang: f64,
    occluded: &mut impl FnMut(&Ray, f64) -> bool,
) -> bool {
    const COS70_SQ: f64 = 0.116_977_8;
    let ang = if ang < 0.0 { ang + 2.0 * PI } else { ang };
    let sector = ((ang * (16.0 / PI)) as u32).min(31);
    if av.corral >> sector & 1 == 0 {
        return false;
    }
    let vdif = av.pos - q.pos;
    let normdot = av.normal.dot(q.normal);
    let ndotd = vdif.dot(q.normal);
    let nadotd = vdif.dot(av.normal);
    let a = normdot * normdot - COS70_SQ;
    let b = 2.0 * (normdot * ndotd - nadotd * COS70_SQ);
    let c = ndotd * ndotd - vdif.length_squared() * COS70_SQ;
    let Some(t1) = larger_root(a, b, c) else {
        return true;
    };
    if t1 <= FTINY {
        return false;
    }
    let dir = vdif + av.normal * t1;
    let dist = dir.length();
    occluded(&Ray::new(q.pos, dir / dist), dist)
}

/// The larger of two distinct real roots of `a t² + b t + c` (as
/// zeroes.c's `quadratic` returning 2), else `None`.
fn larger_root(a: f64, b: f64, c: f64) -> Option<f64> {
    if a.abs() <= FTINY {
        return None;
    }
    let hb = 0.5 * b;
    let disc = hb * hb - a * c;
    if disc <= FTINY * FTINY {
        return None;
    }
    let s = disc.sqrt();
    Some(((-hb - s) / a).max((-hb + s) / a))
}

struct Sum<'q, F> {
    q: &'q AmbientQuery,
    acc: f64,
    min_radius: f64,
    /// The angle limit for nodes without records of the query's level or
    /// lower, and for nodes with them (narrowed for light rays): computed
    /// once per lookup, not per node.
    maxangle: [f64; 2],
    occluded: F,
    color: Color,
}

impl<F: FnMut(&Ray, f64) -> bool> Sum<'_, F> {
    /// `sumambient` over one node and, first, its children.
    fn node(&mut self, node: &Node, c0: DVec3, s: f64) -> f64 {
        let mut wsum = 0.0;
        if let Some(kids) = node.kids() {
            let s = s * 0.5;
            for (i, kid) in kids.iter().enumerate() {
                let mut ck0 = c0;
                let inside = (0..3).all(|j| {
                    if i >> j & 1 != 0 {
                        ck0[j] += s;
                    }
                    let p = self.q.pos[j];
                    p >= ck0[j] - OCTSCALE * s && p <= ck0[j] + (1.0 + OCTSCALE) * s
                });
                if inside && kid.reaches(self.q.pos) {
                    wsum += self.node(kid, ck0, s);
                }
            }
            if wsum >= 0.05 && s * self.acc > self.min_radius {
                return wsum;
            }
        }
        wsum + self.records(node)
    }

    fn records(&mut self, node: &Node) -> f64 {
        let (q, acc) = (self.q, self.acc);
        let maxangle = self.maxangle[usize::from(node.min_level() <= q.level)];
        let mut wsum = 0.0;
        for av in node.records_upto(q.level) {
            if av.level > q.level || (av.level == q.level && av.weight < 0.9 * q.weight) {
                continue;
            }
            // Most records of a visited node are too far: since u, v and
            // the normal are orthonormal and radii[0] <= radii[1], the
            // distance over radii[1] bounds delta_t below. The 5% margin
            // covers the looser frames that validation admits (unit within
            // 1e-3, perpendicular within 1e-2, as in files): the exact test
            // below decides the rest.
            let ck0 = q.pos - av.pos;
            let reach = acc * av.radii[1];
            if ck0.length_squared() > reach * reach * 1.05 {
                continue;
            }
            let d = av.normal.dot(q.normal);
            if d <= 0.0 {
                continue;
            }
            // Clamped: for unit normals a hair apart the dot can exceed 1,
            // and the square root of the negative would poison the sum.
            let delta_r2 = (2.0 - 2.0 * d).max(0.0);
            if delta_r2 >= maxangle * maxangle {
                continue;
            }
            let d = ck0.dot(av.normal);
            if d < -self.min_radius * acc {
                continue;
            }
            let mut delta_t2 = (d / av.radii[0]).powi(2);
            if delta_t2 >= acc * acc {
                continue;
            }
            let (u, v) = (ck0.dot(av.up), ck0.dot(av.v_dir()));
            delta_t2 += (u / av.radii[0]).powi(2) + (v / av.radii[1]).powi(2);
            if delta_t2 >= acc * acc {
                continue;
            }
            if av.corral != 0 && leaks(q, av, v.atan2(u), &mut self.occluded) {
                continue;
            }
            let Some(c) = extrapolate(av, q.pos, q.shading_normal) else {
                continue;
            };
            let w = (1.0 - delta_r2.sqrt() / maxangle) * (1.0 - delta_t2.sqrt() / acc);
            self.color += c * w;
            wsum += w;
        }
        wsum
    }
}

impl AmbientCache {
    /// The interpolated ambient value at a point (Radiance's `sumambient`
    /// divided by its weight sum) and the weight sum, or `None` when no
    /// record is close enough (sum at most `FTINY`): then a new record is
    /// needed. No light-leak test (records' corral flags are ignored).
    pub fn lookup(&self, q: &AmbientQuery, params: &AmbientParams) -> Option<(Color, f64)> {
        self.lookup_with(q, params, |_: &Ray, _: f64| false)
    }

    /// Like [`lookup`], with the light-leak test of `plugaleak`:
    /// `occluded(ray, distance)` says whether an opaque surface lies along
    /// the ray within the distance (the caller skips transparent ones).
    ///
    /// [`lookup`]: AmbientCache::lookup
    pub fn lookup_with(
        &self,
        q: &AmbientQuery,
        params: &AmbientParams,
        occluded: impl FnMut(&Ray, f64) -> bool,
    ) -> Option<(Color, f64)> {
        let acc = params.acc();
        if acc <= FTINY {
            return None;
        }
        let wide = 10f64.to_radians() + acc;
        let narrow = if q.weight < 0.6 {
            (wide - PI / 2.0) * q.weight.powf(0.13) + PI / 2.0
        } else {
            wide
        };
        let mut sum = Sum {
            q,
            acc,
            min_radius: params.min_radius(),
            maxangle: [wide, narrow],
            occluded,
            color: Color::ZERO,
        };
        let w = sum.node(&self.root, self.origin, self.size);
        (w > FTINY).then(|| (sum.color / w, w))
    }
}
