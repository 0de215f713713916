//! Sampling a light source from a point (Radiance's srcsamp.c): large flat
//! sources are partitioned until each part is small for its distance
//! (`-ds`), samples aim at part centres or are jittered within them
//! (`-dj`), and square parts of circular sources are trimmed to the disc.
//! Spheres are sampled over the cone they subtend, not through Radiance's
//! jittered cube (see `sphere_sample`); polygons other than parallelograms
//! by area over their triangles (polysamp.rs).

use super::{LightSource, SourceShape};
use crate::material::spot_out;
use crate::raytrace::RenderOptions;
use glam::DVec3;

const FTINY: f64 = 1e-6;
/// Most parts one source is divided into (`MAXSPART`).
pub const MAXSPART: usize = 64;

/// One sample of one source as seen from a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SourceSample {
    /// Unit direction from the point toward the sample.
    pub dir: DVec3,
    /// Solid angle the sample stands for (`dom`).
    pub dom: f64,
}

/// A part of a source: centre and half-size in sampling coordinates
/// (the source spans [-1, 1] along U, V and W).
#[derive(Clone, Copy, Debug, Default)]
struct Part {
    c: [f64; 3],
    h: [f64; 3],
}

impl Part {
    const WHOLE: Part = Part {
        c: [0.0; 3],
        h: [1.0; 3],
    };
}

/// Radiance's `srcskip`: a distant glow, or a glow too far from `org`.
fn skip(src: &LightSource, org: DVec3) -> bool {
    if src.skip {
        return true;
    }
    match src.prox {
        Some(prox) if !src.is_distant() => {
            org.distance_squared(src.sloc) > (prox + src.srad).powi(2)
        }
        _ => false,
    }
}

/// Radiance's `flatpart` and `flt_partit`: split along the longer side
/// until every part is at least its size over `-ds` away from `org`, and
/// call `f(part, index, several)` for each (`several`: more than one part).
fn for_each_part(
    src: &LightSource,
    org: DVec3,
    weight: f64,
    ds: f64,
    mut f: impl FnMut(Part, usize, bool),
) {
    if ds > FTINY && matches!(src.shape, SourceShape::Cylinder { .. }) {
        return cylinder_parts(src, org, weight, ds, f);
    }
    if ds <= FTINY || !src.is_flat() {
        return f(Part::WHOLE, 0, false);
    }
    if (org - src.sloc).dot(src.snorm) <= 0.0 {
        return;
    }
    let k = (2.0 * weight / ds).powi(2);
    let d2 = [
        k * src.ss[0].length_squared(),
        k * src.ss[1].length_squared(),
    ];
    let d = org.distance_squared(src.sloc);
    let several = !(d >= d2[0] && d >= d2[1]);
    let mut n = 0;
    let mut emit = |p: Part| {
        f(p, n, several);
        n += 1;
    };
    let uv = [src.ss[0], src.ss[1]];
    split(org, MAXSPART, src.sloc, uv, d2, Part::WHOLE, &mut emit);
}

/// Radiance's `cylpart` and `cyl_partit`: a cylinder is cut along its
/// axis only; none from inside its extended radius, one part when close
/// or far.
fn cylinder_parts(
    src: &LightSource,
    org: DVec3,
    weight: f64,
    ds: f64,
    mut f: impl FnMut(Part, usize, bool),
) {
    let rad2 = 1.365 * src.ss[1].length_squared();
    let v = org - src.sloc;
    let su2 = src.ss[0].length_squared();
    let dcent2 = v.length_squared();
    let radial2 = dcent2 - v.dot(src.ss[0]).powi(2) / su2;
    if radial2 <= rad2 {
        return;
    }
    let safe2 = su2 * 4.0 * weight * weight / (ds * ds);
    if radial2 <= 4.0 * rad2 || dcent2 >= safe2 {
        return f(Part::WHOLE, 0, false);
    }
    let mut n = 0;
    let mut emit = |p: Part| {
        f(p, n, true);
        n += 1;
    };
    let uv = [src.ss[0], DVec3::ZERO];
    split(
        org,
        MAXSPART,
        src.sloc,
        uv,
        [safe2, 0.0],
        Part::WHOLE,
        &mut emit,
    );
}

fn split(
    org: DVec3,
    mp: usize,
    cent: DVec3,
    uv: [DVec3; 2],
    d2: [f64; 2],
    part: Part,
    out: &mut impl FnMut(Part),
) {
    let d = org.distance_squared(cent);
    if mp < 2 || (d >= d2[0] && d >= d2[1]) {
        return out(part);
    }
    // Radiance halves U when du2 > dv2, else V.
    let i = usize::from(d2[0] <= d2[1]);
    let (mut uv, mut d2, mut part) = (uv, d2, part);
    uv[i] *= 0.5;
    d2[i] *= 0.25;
    part.h[i] *= 0.5;
    for s in [-1.0, 1.0] {
        let mut p = part;
        p.c[i] += s * part.h[i];
        split(org, mp / 2, cent + uv[i] * s, uv, d2, p, out);
    }
}

/// Calls `f` with every sample of source `src` (number `sn`) seen from
/// `org` by a ray of weight `weight` (Radiance's `nextssamp` + `srcray`).
/// `rand(dim)` gives the jitter; samples behind the source, outside a
/// spotlight's cone or beyond a glow's radius are left out.
pub(super) fn for_each_sample(
    src: &LightSource,
    sn: usize,
    org: DVec3,
    weight: f64,
    opts: &RenderOptions,
    rand: &mut impl FnMut(u32) -> f64,
    mut f: impl FnMut(SourceSample),
) {
    if skip(src, org) {
        return;
    }
    if let SourceShape::Sphere { radius, .. } = src.shape {
        let dim = (1 << 16) + (sn * MAXSPART) as u32 * 3;
        if let Some((s, d)) = sphere_sample(src.sloc, radius, org, opts.dj, rand, dim) {
            if let Some(s) = local_limits(src, s, d) {
                f(s);
            }
        }
        return;
    }
    if let SourceShape::Polygon { pieces, .. } = &src.shape {
        if !pieces.is_empty() {
            let opt = (opts.ds, opts.dj);
            return super::polysamp::for_each_sample(
                src,
                pieces,
                sn,
                org,
                weight,
                opt,
                rand,
                |s, d| {
                    if let Some(s) = local_limits(src, s, d) {
                        f(s);
                    }
                },
            );
        }
    }
    for_each_part(src, org, weight, opts.ds, |part, pi, several| {
        let mut v = part.c;
        if opts.dj > FTINY {
            let dim = (1 << 16) + ((sn * MAXSPART + pi) as u32) * 3;
            let nd = if src.is_flat() { 2 } else { 3 };
            for (k, vk) in v.iter_mut().enumerate().take(nd) {
                *vk += opts.dj * (1.0 - 2.0 * rand(dim + k as u32)) * part.h[k];
            }
        }
        if src.is_circular() && (several || opts.dj > 0.7) {
            trim(&mut v);
        }
        let mut dir = src.sloc + src.ss[0] * v[0] + src.ss[1] * v[1] + src.ss[2] * v[2];
        if !src.is_distant() {
            dir -= org;
        }
        let d = dir.length();
        if d == 0.0 {
            return;
        }
        dir /= d;
        let mut dom = if src.is_flat() {
            -src.snorm.dot(dir) * part.h[0] * part.h[1]
        } else if matches!(src.shape, SourceShape::Cylinder { .. }) {
            // Radiance's `scylform`: the sine to the axis.
            (1.0 - src.snorm.dot(dir).powi(2)).max(0.0).sqrt() * part.h[0]
        } else {
            part.h[0] * part.h[1] * part.h[2]
        };
        if src.is_distant() {
            return f(SourceSample {
                dir,
                dom: dom * src.ss2,
            });
        }
        if dom <= 1e-4 {
            return;
        }
        dom *= src.ss2 / (d * d);
        if let Some(s) = local_limits(src, SourceSample { dir, dom }, d) {
            f(s);
        }
    });
}

/// Radiance's `srcray` checks on a local sample at distance `d`: beyond a
/// glow's radius or outside a spotlight's cone it is dropped; a
/// spotlight's solid angle is reduced for its focal distance.
fn local_limits(src: &LightSource, s: SourceSample, d: f64) -> Option<SourceSample> {
    if src.prox.is_some_and(|p| d > p) {
        return None;
    }
    let mut s = s;
    if let Some(spot) = src.spot {
        if spot_out(spot.siz, spot.aim, s.dir) {
            return None;
        }
        s.dom *= (d / (d + spot.flen)).powi(2);
    }
    Some(s)
}

/// One sample of a sphere of centre `c` and radius `r` seen from `org`,
/// and the distance to its centre.
///
/// The sphere is seen as the cone of half-angle `alpha`, sin alpha = r/D.
/// At `-dj 0` the sample aims at the centre with the solid angle
/// pi sin^2 alpha, which with the cosine there is the exact irradiance of
/// a sphere above the horizon (it lights as a point at its centre). With
/// jitter the direction is uniform in solid angle over the cone of
/// half-angle `beta = dj * alpha` about the centre, and `dom` is
/// 2 pi sin^2 alpha / (1 + cos beta): the mean cosine over that cone is
/// cos(theta) (1 + cos beta) / 2, so the mean is exact again, for any
/// `dj`; at `dj = 1` `dom` is the cone's solid angle, so the mean is the
/// true integral even for a sphere that crosses the horizon.
///
/// Radiance instead jitters a point in a cube about the centre, maps it
/// radially onto the ball and uses pi r^2 over the squared distance to
/// that point. The radial map crowds points toward the cube's diagonals,
/// so the mean is low close to the sphere (3.3% at 1.5 radii on its
/// axis, 0.2% at 3, 0.01% at 8), and the depth of the point in the ball
/// makes each sample vary by about +-10% even far away.
fn sphere_sample(
    c: DVec3,
    r: f64,
    org: DVec3,
    dj: f64,
    rand: &mut impl FnMut(u32) -> f64,
    dim: u32,
) -> Option<(SourceSample, f64)> {
    let v = c - org;
    let d = v.length();
    if d <= r * (1.0 + FTINY) {
        return None;
    }
    let axis = v / d;
    let sin2a = (r / d).powi(2);
    if dj <= FTINY {
        let dom = std::f64::consts::PI * sin2a;
        return Some((SourceSample { dir: axis, dom }, d));
    }
    // beta = dj * alpha; 1 - cos beta as 2 sin^2(beta/2), exact for tiny cones.
    let beta = dj.min(1.0) * sin2a.sqrt().asin();
    let one_minus_cos_b = 2.0 * (0.5 * beta).sin().powi(2);
    let dom = 2.0 * std::f64::consts::PI * sin2a / (2.0 - one_minus_cos_b);
    let t = rand(dim) * one_minus_cos_b;
    let (cos_p, sin_p) = (1.0 - t, (t * (2.0 - t)).max(0.0).sqrt());
    let phi = 2.0 * std::f64::consts::PI * rand(dim + 1);
    let u = crate::raytrace::perpendicular(axis);
    let w = axis.cross(u);
    let dir = axis * cos_p + (u * phi.cos() + w * phi.sin()) * sin_p;
    Some((SourceSample { dir, dom }, d))
}

/// Maps a square sample onto the disc of a disc or distant source (spheres
/// are sampled by `sphere_sample`), undoing the set-up's scale factor.
///
/// Discs use Shirley and Chiu's concentric map, which keeps areas, so each
/// part keeps its share of the disc. Radiance maps with
/// `u sqrt(1 - v^2/2)`, which squeezes the corners and stretches the
/// centre by 4/pi while still giving every part an equal share; that
/// underestimates a large disc seen on its axis (by about 6% at a distance
/// of one radius). This departure from Radiance keeps the closed-form
/// answer; the sample positions differ slightly.
fn trim(v: &mut [f64; 3]) {
    let k = std::f64::consts::FRAC_2_SQRT_PI;
    let (a, b) = (v[0], v[1]);
    let (r, phi) = if a == 0.0 && b == 0.0 {
        (0.0, 0.0)
    } else if a.abs() > b.abs() {
        (a, std::f64::consts::FRAC_PI_4 * (b / a))
    } else {
        (
            b,
            std::f64::consts::FRAC_PI_2 - std::f64::consts::FRAC_PI_4 * (a / b),
        )
    };
    v[0] = k * r * phi.cos();
    v[1] = k * r * phi.sin();
    v[2] = 0.0;
}
