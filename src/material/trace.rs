//! The part of Radiance's raytrace.c that follows intersection, for the
//! renderer's [`Tracer`] to call: a ray's value given what it hit
//! (`raytrace()`, `raycont()`, `rayparticipate()`), and the walk of a
//! shadow ray through transmitting surfaces to its source (the shadow
//! branch of source.c `direct()`).
//!
//! A tracer's `trace` is then: intersect, then [`ray_value`]; its `shadow`
//! is [`shadow_transmission`] with its intersection routine.

use super::{shade, shadow_pass, transfer, RayState, ShadeContext, ShadeEnv, ShadowPass, Tracer};
use crate::color::Color;
use crate::raytrace::Ray;
use crate::scene::PrimIndex;
use glam::DVec3;

/// What a ray hit, as the renderer's geometry reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// Distance along the (unit) ray.
    pub t: f64,
    pub surface: u32,
    /// Radiance's surface normal (unit).
    pub normal: DVec3,
    /// Polygon or ring (Radiance's `isflat`).
    pub flat: bool,
    /// The surface's own modifier (for antimatter clip sets).
    pub modifier: Option<PrimIndex>,
    /// Its material (`MaterialTable::material_of`), found at load time.
    pub material: Option<PrimIndex>,
}

impl SurfaceHit {
    fn context(&self, ray: &Ray, state: &RayState) -> ShadeContext {
        ShadeContext {
            point: ray.at(self.t),
            normal: self.normal,
            dir: ray.dir,
            back: ray.dir.dot(self.normal) > 0.0,
            surface: self.surface,
            flat: self.flat,
            dist: self.t,
            state: *state,
        }
    }
}

/// Attenuation by a medium of extinction `ext` over distance `t`
/// (Radiance's `rayparticipate` without scattering).
#[inline]
pub fn extinction(ext: Color, t: f64) -> Color {
    if ext == Color::ZERO {
        return Color::ONE;
    }
    let e = ext * t;
    let f = |x: f64| {
        if x <= 1e-6 {
            1.0
        } else if x > 92.0 {
            0.0
        } else {
            (-x).exp()
        }
    };
    Color::new(f(e.x), f(e.y), f(e.z))
}

/// The radiance `ray` brings back, given its nearest hit (`None` if it
/// left the scene: then the distant source it sees, else `background`,
/// which is black in Radiance). Surfaces whose modifier is in the ray's
/// clip set, or that have no material, are passed through.
pub fn ray_value<T: Tracer>(
    tracer: &mut T,
    env: &ShadeEnv,
    ray: &Ray,
    state: &RayState,
    hit: Option<SurfaceHit>,
    background: Color,
) -> Color {
    let Some(hit) = hit else {
        let Some(i) = env.sources.distant_hit(ray.dir) else {
            return background;
        };
        let src = &env.sources.sources[i];
        let Some(mat) = env.materials.get(src.material) else {
            return background;
        };
        let far = SurfaceHit {
            t: f64::INFINITY,
            surface: src.surface,
            normal: -ray.dir,
            flat: false,
            modifier: None,
            material: None,
        };
        let mut ctx = far.context(ray, state);
        ctx.point = ray.org;
        return shade(mat, &ctx, env, tracer);
    };
    let ctx = hit.context(ray, state);
    let clipped = hit.modifier.is_some_and(|m| state.clip.contains(m));
    let c = match hit.material.and_then(|m| env.materials.get(m)) {
        Some(mat) if !clipped => shade(mat, &ctx, env, tracer),
        _ => transfer(&ctx, env, tracer),
    };
    c * extinction(state.extinction, hit.t)
}

/// The transmittance from `ray.org` to light source `state.source` at most
/// `tmax` away: `intersect(ray, leaving, tmax)` gives the nearest hit
/// before `tmax`. The source's own surface ends the walk; an opaque
/// surface blocks; transmitting ones multiply in their factor, and a ray
/// they deviate must still reach the source.
pub fn shadow_transmission(
    env: &ShadeEnv,
    ray: &Ray,
    leaving: Option<u32>,
    tmax: f64,
    state: &RayState,
    mut intersect: impl FnMut(&Ray, Option<u32>, f64) -> Option<SurfaceHit>,
) -> Color {
    let Some(src) = state.source.and_then(|s| env.sources.sources.get(s)) else {
        return Color::ONE;
    };
    let (mut ray, mut leaving, mut tmax, mut state) = (*ray, leaving, tmax, *state);
    let mut factor = Color::ONE;
    // Enough for a few panes and dielectric shells; more is a blocked path.
    for _ in 0..32 {
        let Some(hit) = intersect(&ray, leaving, tmax * (1.0 - 1e-9)) else {
            return factor;
        };
        factor *= extinction(state.extinction, hit.t);
        if hit.surface == src.surface {
            return factor;
        }
        let (ctx, pass) = shadow_pass_at(env, &ray, &state, &hit);
        let ShadowPass::Through {
            factor: f,
            dir,
            state: s,
        } = pass
        else {
            return Color::ZERO;
        };
        factor *= f;
        tmax = if dir == ray.dir {
            tmax - hit.t
        } else {
            match src.aim(ctx.point, dir) {
                Some(t) => t,
                None => return Color::ZERO,
            }
        };
        if factor.max_element() <= 1e-6 {
            return Color::ZERO;
        }
        ray = Ray::new(ctx.point, dir);
        leaving = Some(hit.surface);
        state = s;
    }
    Color::ZERO
}

/// How a shadow ray `ray` in `state` passes its hit `hit` (the shading
/// context there, and [`shadow_pass`] of its material): a surface whose
/// modifier is clipped, or that has no material, lets it through
/// unchanged. The walk of [`shadow_transmission`] and the renderer's
/// shadow cache both decide with this.
#[inline]
pub fn shadow_pass_at(
    env: &ShadeEnv,
    ray: &Ray,
    state: &RayState,
    hit: &SurfaceHit,
) -> (ShadeContext, ShadowPass) {
    let ctx = hit.context(ray, state);
    let clipped = hit.modifier.is_some_and(|m| state.clip.contains(m));
    let pass = match hit.material.and_then(|m| env.materials.get(m)) {
        Some(mat) if !clipped => shadow_pass(mat, &ctx, env),
        _ => ShadowPass::Through {
            factor: Color::ONE,
            dir: ray.dir,
            state: *state,
        },
    };
    (ctx, pass)
}
