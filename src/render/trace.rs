//! Tracing a ray once geometry has found its hit (Radiance's raytrace.c
//! `raytrace()`, `raycont()` and `rayparticipate()`, and the shadow branch
//! of source.c's `direct()`), and the renderer's [`Tracer`] on its BVH.
//!
//! Here materials and light sources meet: a ray that leaves the scene sees
//! the distant source in its direction, a shadow ray walks through
//! transmitting surfaces to its source's own surface, and a material's
//! `tracer.direct` is answered by `source::direct` over the scene's
//! sources. Neither `material` nor `source` imports the other for this.

use super::{ambient, Renderer};
use crate::color::Color;
use crate::material::{shade_surface, shadow_pass_at, transfer, ShadeEnv, ShadowPass};
use crate::random::RandomKey;
use crate::raytrace::{
    count, extinction, Ray, RayState, RayType, ShadeContext, SurfaceHit, Tracer,
};
use crate::source::SourceSet;
use glam::DVec3;

/// The radiance `ray` brings back, given its nearest hit (`None` if it
/// left the scene: then the distant source it sees, else `background`,
/// which is black in Radiance). Surfaces whose modifier is in the ray's
/// clip set, or that have no material, are passed through.
pub fn ray_value<T: Tracer>(
    tracer: &mut T,
    (env, sources): (&ShadeEnv, &SourceSet),
    ray: &Ray,
    state: &RayState,
    hit: Option<SurfaceHit>,
    background: Color,
) -> Color {
    let Some(hit) = hit else {
        let Some(i) = sources.distant_hit(ray.dir) else {
            return background;
        };
        let src = &sources.sources[i];
        if env.materials.get(src.material).is_none() {
            return background;
        }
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
        return shade_surface(Some(src.material), &ctx, env, tracer);
    };
    let ctx = hit.context(ray, state);
    let clipped = hit.modifier.is_some_and(|m| state.clip.contains(m));
    let c = if clipped {
        transfer(&ctx, env, tracer)
    } else {
        shade_surface(hit.modifier, &ctx, env, tracer)
    };
    c * extinction(state.extinction, hit.t)
}

/// The transmittance from `ray.org` to light source `state.source` at most
/// `tmax` away: `intersect(ray, leaving, tmax)` gives the nearest hit
/// before `tmax`. The source's own surface ends the walk; an opaque
/// surface blocks; transmitting ones multiply in their factor, and a ray
/// they deviate must still reach the source.
pub fn shadow_transmission(
    (env, sources): (&ShadeEnv, &SourceSet),
    ray: &Ray,
    leaving: Option<u32>,
    tmax: f64,
    state: &RayState,
    mut intersect: impl FnMut(&Ray, Option<u32>, f64) -> Option<SurfaceHit>,
) -> Color {
    let Some(src) = state.source.and_then(|s| sources.sources.get(s)) else {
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

/// The renderer's side of shading: child rays through the BVH, keyed
/// randomness (a child's key is its parent's `child(n)` for the n-th
/// child, so values never depend on trace order).
pub(super) struct BvhTracer<'a> {
    pub(super) renderer: &'a Renderer,
    pub(super) key: RandomKey,
    pub(super) next_child: u64,
    /// Aft clipping distance of the view ray (`-va`); children are unclipped.
    pub(super) tmax: f64,
    /// The ambient level of the rays being traced (Radiance's `rdepth` of
    /// `multambient`): 0 outside any hemisphere, a sample's level inside.
    pub(super) level: u32,
    /// The hit whose hemisphere is being sampled, while it is.
    pub(super) origin: Option<ambient::SampleOrigin>,
}

impl BvhTracer<'_> {
    /// Traces `ray` with `key` for its own random numbers; the radiance
    /// and the distance to the hit (infinite if none).
    pub(super) fn trace_keyed(
        &mut self,
        ray: &Ray,
        leaving: Option<u32>,
        state: &RayState,
        key: RandomKey,
    ) -> (Color, f64) {
        let r = self.renderer;
        count(|c| {
            let t = state.rtype;
            if t.has(RayType::PRIMARY) {
                c.primary += 1;
            } else if t.has(RayType::AMBIENT) {
                c.ambient += 1;
            } else if t.has(RayType::REFRACTED) || t.has(RayType::TRANS) {
                c.transmitted += 1;
            } else {
                c.specular += 1;
            }
        });
        let (saved, n) = (self.key, self.next_child);
        self.key = key;
        self.next_child = 0;
        let tmax = std::mem::replace(&mut self.tmax, f64::INFINITY);
        let hit = r.intersect(ray, leaving, tmax);
        let env = r.env();
        let col = ray_value(self, (&env, &r.sources), ray, state, hit, Color::ZERO);
        self.key = saved;
        self.next_child = n;
        (col, hit.map_or(f64::INFINITY, |h| h.t))
    }
}

impl Tracer for BvhTracer<'_> {
    fn trace(&mut self, ray: &Ray, leaving: Option<u32>, state: &RayState) -> Color {
        let key = self.key.child(self.next_child);
        let (col, _) = self.trace_keyed(ray, leaving, state, key);
        self.next_child += 1;
        col
    }

    fn shadow(&mut self, ray: &Ray, leaving: Option<u32>, tmax: f64, state: &RayState) -> Color {
        let r = self.renderer;
        count(|c| c.shadow += 1);
        let env = r.env();
        let cached = state
            .source
            .filter(|_| r.shadow_cache)
            .map(|sn| (sn, r.shadow_bin(sn, ray)));
        if let Some(sn) = cached {
            if r.cached_blocker_stops(&env, ray, leaving, tmax, state, sn) {
                count(|c| c.shadow_blocked += 1);
                return Color::ZERO;
            }
        }
        let mut last = None;
        let t = shadow_transmission(
            (&env, &r.sources),
            ray,
            leaving,
            tmax,
            state,
            |ray, l, t| {
                let hit = r.intersect(ray, l, t);
                last = hit.map(|h| h.surface).or(last);
                hit
            },
        );
        if t == Color::ZERO {
            count(|c| c.shadow_blocked += 1);
            if let (Some(sn), Some(s)) = (cached, last) {
                r.remember_blocker(sn, s);
            }
        }
        t
    }

    fn random(&mut self, dim: u32) -> f64 {
        self.key.get(dim)
    }

    fn source_pattern(&mut self, source: usize, ray: &Ray, dist: f64, state: &RayState) -> Color {
        let r = self.renderer;
        let src = &r.sources.sources[source];
        let modifier = r.scene.primitives[src.prim].modifier;
        let hit = if src.is_distant() || !dist.is_finite() {
            SurfaceHit {
                t: f64::INFINITY,
                surface: src.surface,
                normal: -ray.dir,
                flat: false,
                modifier,
                material: Some(src.material),
            }
        } else {
            r.surface_hit(r.geometry.hit(ray, src.surface, dist))
        };
        let mut ctx = hit.context(ray, state);
        if !hit.t.is_finite() {
            ctx.point = ray.org;
        }
        crate::material::source_pattern(modifier, &mut ctx, &r.env())
    }

    fn ambient(&mut self, ctx: &ShadeContext, normal: DVec3, reflectance: Color, n: u64) -> Color {
        self.multambient(ctx, normal, reflectance, n)
    }

    fn direct(
        &mut self,
        ctx: &ShadeContext,
        accum: Color,
        coef: impl FnMut(DVec3, f64) -> Color,
    ) -> Color {
        let r = self.renderer;
        crate::source::direct(ctx, accum, &r.sources, &r.opts, self, coef)
    }
}
