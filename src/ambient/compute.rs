//! Computing a new ambient value from a sampled hemisphere (ambcomp.c's
//! `doambient`, ambient.c's `makeambient`): the value, the record radii
//! from the Hessian (clamped by the position gradient, `-ar`'s smallest
//! radius, the ray weight and the largest radius), the gradients and the
//! light-leak flags. The caller traces the sample rays through
//! [`AmbientTracer`].

use super::hemi::{sample_hemisphere, Hemi, MINADIV};
use super::hessian::{corral, dir_gradient, eigen_radii, hessian_and_gradient};
use super::lookup::AmbientQuery;
use super::params::AmbientParams;
use super::record::AmbientRecord;
use super::{AVGREFL, FTINY};
use crate::color::{mean, Color};
use crate::random::RandomKey;
use crate::raytrace::Ray;
use glam::DVec3;

/// One hemisphere sample ray for the caller to trace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientSample {
    /// From the shading point, into the hemisphere over its normal.
    pub ray: Ray,
    /// The sample ray's weight (Radiance's `rweight`: the parent's weight
    /// times the sample's coefficient); the tracer should decline (return
    /// `None`) below `-lw`, as Radiance's `rayorigin` does.
    pub weight: f64,
    /// The ambient level of the sample ray: shading at its hit asks the
    /// ambient calculation at this level.
    pub level: u32,
    /// The key for every random number the sample ray's own shading uses.
    pub key: RandomKey,
    /// The division index (`i * ns + j`).
    pub index: u32,
}

/// The caller's ray tracer, as the ambient calculation needs it.
pub trait AmbientTracer {
    /// The radiance arriving along the sample ray and the distance to what
    /// it hit (infinite for a ray that escapes), or `None` when the ray is
    /// not traced (weight or depth limit).
    fn trace_sample(&mut self, sample: &AmbientSample) -> Option<(Color, f64)>;

    /// Whether an opaque surface lies along `ray` closer than `distance`
    /// (transparent ones skipped): the light-leak test of a cache lookup
    /// (`plugaleak`). The default never finds one, which turns the test off.
    fn occluded(&mut self, _ray: &Ray, _distance: f64) -> bool {
        false
    }
}

/// The outcome of computing an ambient value (`doambient`'s 1, -1, 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Computed {
    /// A full record: its value can be cached and shared.
    Record(AmbientRecord),
    /// A value without a usable Hessian (some samples failed, too few
    /// divisions, or a zero radius): use it, but do not cache it.
    ValueOnly(Color),
    /// Nothing could be sampled.
    Failed,
}

/// Statistics of one computation, for counters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SampleCounts {
    pub divisions: u32,
    pub super_samples: u32,
}

/// Record radii, scaled and clamped as `doambient` does.
fn clamp_radii(params: &AmbientParams, mut ra: [f64; 2], pg: [f64; 2], wt: f64) -> [f64; 2] {
    let (min_r, max_r) = (params.min_radius(), params.max_radius());
    for k in 0..2 {
        let d = pg[k].abs();
        if ra[k] * d > 1.0 {
            ra[k] = 1.0 / d;
        }
    }
    if ra[0] > ra[1] {
        ra[0] = ra[1];
    }
    if ra[0] < min_r {
        ra[0] = min_r;
        ra[1] = ra[1].max(min_r);
    }
    let d = 1.0 / wt.sqrt();
    ra[0] *= d;
    ra[1] = (ra[1] * d).min(2.0 * ra[0]);
    if ra[1] > max_r {
        ra[1] = max_r;
        ra[0] = ra[0].min(max_r);
    }
    ra
}

/// The record of a fully sampled hemisphere (`doambient` with radii,
/// gradients and corral requested).
fn record_from(params: &AmbientParams, mut h: Hemi, q: &AmbientQuery, wt: f64) -> Computed {
    let value = h.acol / AVGREFL;
    let n2 = (h.ns * h.ns) as f64;
    // Normalised by the channel mean, as Radiance 6.0's `doambient`
    // (5.x used the luminance).
    let b = mean(h.acol);
    let (scale, k, with_grads) = if b > FTINY {
        (0.99 * n2 / b, 0.01, true)
    } else {
        (0.0, 1.0, false)
    };
    for s in &mut h.sa {
        s.y = mean(s.v) * scale + k;
    }
    let (hess, grad) = hessian_and_gradient(&h);
    let mut uv = [h.ux, h.uy];
    let ra = eigen_radii(&mut uv, &hess).unwrap_or([params.max_radius(); 2]);
    let mut pg = if with_grads {
        [grad.dot(uv[0]), grad.dot(uv[1])]
    } else {
        [0.0; 2]
    };
    let dg = if with_grads {
        dir_gradient(&h, &uv)
    } else {
        [0.0; 2]
    };
    let ra = clamp_radii(params, ra, pg, wt);
    let acc = params.acc();
    let crl = if with_grads {
        corral(&h, &uv, ra[0] * acc, ra[1] * acc, params.min_radius(), acc)
    } else {
        0
    };
    let d = pg[0] * pg[0] * ra[0] * ra[0] + pg[1] * pg[1] * ra[1] * ra[1];
    if d > 1.0 {
        let f = 1.0 / d.sqrt();
        pg = [pg[0] * f, pg[1] * f];
    }
    if ra[0] <= FTINY {
        return Computed::ValueOnly(value);
    }
    Computed::Record(AmbientRecord {
        pos: q.pos,
        normal: q.normal,
        up: uv[0],
        level: q.level,
        weight: wt,
        radii: ra,
        value,
        pos_gradient: pg,
        dir_gradient: dg,
        corral: crl,
    })
}

/// Computes a new ambient record at the query point (Radiance's
/// `makeambient` and `doambient`): the record weight is `AVGREFL` to the
/// power of the level (or 1.25 times the ray weight if that is far less),
/// the hemisphere gets `sqrt(-ad * weight)` divisions per axis (at least
/// 7) and `-as * weight` super-samples. The value is the cosine-weighted
/// mean radiance over the hemisphere (irradiance over π), to be multiplied
/// by the surface's diffuse reflectance. All randomness comes from `key`.
pub fn compute_record(
    params: &AmbientParams,
    q: &AmbientQuery,
    key: RandomKey,
    tracer: &mut impl AmbientTracer,
) -> (Computed, SampleCounts) {
    let mut wt = AVGREFL.powi(q.level as i32);
    if q.weight < 0.1 * wt {
        wt = 1.25 * q.weight;
    }
    let wt = wt.clamp(f64::MIN_POSITIVE, 1.0);
    let rcol = Color::splat(AVGREFL);
    let Some((h, extra)) = sample_hemisphere(
        params, q.pos, q.normal, q.level, q.weight, rcol, wt, key, tracer,
    ) else {
        return (Computed::Failed, SampleCounts::default());
    };
    let counts = SampleCounts {
        divisions: (h.ns * h.ns) as u32,
        super_samples: extra,
    };
    if h.sample_ok < 0 || h.ns < MINADIV {
        return (Computed::ValueOnly(h.acol / AVGREFL), counts);
    }
    (record_from(params, h, q, wt), counts)
}

/// The ambient value without a cache (`-aa 0`, Radiance's `multambient`
/// with `ambacc == 0`): a fresh hemisphere at every call, the coefficient
/// `reflectance` included (so divisions shrink with the ray's weight),
/// with the direction gradient applied when the shading normal differs.
pub fn compute_value(
    params: &AmbientParams,
    q: &AmbientQuery,
    reflectance: Color,
    key: RandomKey,
    tracer: &mut impl AmbientTracer,
) -> Option<Color> {
    let (h, _) = sample_hemisphere(
        params,
        q.pos,
        q.normal,
        q.level,
        q.weight,
        reflectance,
        q.weight,
        key,
        tracer,
    )?;
    let mut acol = h.acol;
    let textured = q.normal.dot(q.shading_normal) < 0.9999;
    if textured && h.sample_ok > 0 && h.ns >= MINADIV {
        let b = mean(acol);
        if b > FTINY {
            let mut h = h;
            let scale = 0.99 * (h.ns * h.ns) as f64 / b;
            for s in &mut h.sa {
                s.y = mean(s.v) * scale + 0.01;
            }
            let uv = [h.ux, h.uy];
            let dg = dir_gradient(&h, &uv);
            let v1 = q.normal.cross(q.shading_normal);
            let d = 1.0 + v1.dot(uv[0] * dg[0] + uv[1] * dg[1]);
            if d >= 0.05 {
                acol *= d;
            }
        }
    }
    Some(acol)
}

/// A surface normal turned to face the incoming ray (against `ray_dir`),
/// as an [`AmbientQuery`]'s `normal` must be.
pub fn facing(normal: DVec3, ray_dir: DVec3) -> DVec3 {
    if normal.dot(ray_dir) > 0.0 {
        -normal
    } else {
        normal
    }
}
