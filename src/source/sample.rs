//! Sampling a light source from a point (Radiance's srcsamp.c): large flat
//! sources are partitioned until each part is small for its distance
//! (`-ds`), samples aim at part centres or are jittered within them
//! (`-dj`), and square parts of circular sources are trimmed to the disc.

use super::{LightSource, SourceShape};
use crate::material::{spot_out, RenderOptions};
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
            trim(src, &mut v);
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
        if src.prox.is_some_and(|p| d > p) {
            return;
        }
        if let Some(spot) = src.spot {
            if spot_out(spot.siz, spot.aim, dir) {
                return;
            }
            dom *= (d / (d + spot.flen)).powi(2);
        }
        f(SourceSample { dir, dom });
    });
}

/// Maps a square sample onto the disc (flat, distant) or the cube onto
/// the ball (sphere), undoing the set-up's scale factors.
///
/// Discs use Shirley and Chiu's concentric map, which keeps areas, so each
/// part keeps its share of the disc. Radiance maps with
/// `u sqrt(1 - v^2/2)`, which squeezes the corners and stretches the
/// centre by 4/pi while still giving every part an equal share; that
/// underestimates a large disc seen on its axis (by about 6% at a distance
/// of one radius). This departure from Radiance keeps the closed-form
/// answer; the sample positions differ slightly.
fn trim(src: &LightSource, v: &mut [f64; 3]) {
    if src.is_flat() || src.is_distant() {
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
    } else if matches!(src.shape, SourceShape::Sphere { .. }) {
        let sum: f64 = v.iter().map(|x| x * x).sum();
        let max = v.iter().map(|x| x * x).fold(0.0, f64::max);
        let t = if sum > FTINY * FTINY {
            (max / sum).sqrt() / 0.7236
        } else {
            0.0
        };
        v.iter_mut().for_each(|x| *x *= t);
    }
}
