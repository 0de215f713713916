//! The seam between shading and the renderer (Radiance's raytrace.c as the
//! m_*.c routines see it): the hit a material is shaded at ([`ShadeContext`],
//! from the `RAY` fields `rop`, `ron`, `rod`, `rot`), the hit as geometry
//! reports it ([`SurfaceHit`]), extinction in a medium (`rayparticipate`),
//! and the [`Tracer`] through which materials spawn child rays, test
//! shadows, draw random numbers and ask for ambient and direct light.
//!
//! Materials are generic over the tracer, so the hot path is monomorphised
//! and allocates nothing; the renderer implements it on its BVH (render/),
//! and a test tracer on analytic shapes (testkit/).

use super::{Ray, RayState};
use crate::color::Color;
use crate::scene::PrimIndex;
use glam::DVec3;

/// Where and how a ray hit a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadeContext {
    /// The hit point.
    pub point: DVec3,
    /// The surface normal as Radiance orients it (unit).
    pub normal: DVec3,
    /// The incoming ray's unit direction.
    pub dir: DVec3,
    /// True if the ray hit the back (`dir . normal > 0`).
    pub back: bool,
    /// The surface hit; child rays leave it.
    pub surface: u32,
    /// True for polygons and rings (Radiance's `isflat`).
    pub flat: bool,
    /// Distance along the ray to the hit (Radiance's `rot`).
    pub dist: f64,
    /// The ray's bookkeeping.
    pub state: RayState,
    /// The colour patterns multiplied in so far (Radiance's `pcol`).
    pub pcol: Color,
    /// The normal perturbation textures added so far (Radiance's `pert`).
    pub pert: DVec3,
}

impl ShadeContext {
    /// Radiance's `rod`: cosine between the reversed ray and the normal.
    #[inline]
    pub fn rod(&self) -> f64 {
        -self.dir.dot(self.normal)
    }

    /// The perturbed normal and its cosine with the reversed ray
    /// (Radiance's `raynormal`): `normal + pert`, normalised, turned so
    /// that it faces the ray from the same side as the true normal. An
    /// unperturbed hit gives the normal itself.
    #[inline]
    pub fn pnormal(&self) -> (DVec3, f64) {
        if self.pert == DVec3::ZERO {
            return (self.normal, self.rod());
        }
        let n = self.normal + self.pert;
        let len = n.length();
        if len == 0.0 || !len.is_finite() {
            return (self.normal, self.rod());
        }
        let mut n = n / len;
        let mut dot = -n.dot(self.dir);
        if (dot > 0.0) != (self.rod() > 0.0) {
            n += self.dir * (2.0 * dot);
            dot = -dot;
        }
        (n, dot)
    }

    /// Radiance's `T` of the function language: the distance from the
    /// view point along the ray path to this hit.
    #[inline]
    pub fn path_dist(&self) -> f64 {
        self.state.dist0 + self.dist
    }
}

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
    /// The shading context of this hit by `ray` in `state`.
    pub fn context(&self, ray: &Ray, state: &RayState) -> ShadeContext {
        ShadeContext {
            point: ray.at(self.t),
            normal: self.normal,
            dir: ray.dir,
            back: ray.dir.dot(self.normal) > 0.0,
            surface: self.surface,
            flat: self.flat,
            dist: self.t,
            state: *state,
            pcol: Color::ONE,
            pert: DVec3::ZERO,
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

/// The renderer's side of shading: it traces the rays materials spawn and
/// answers for the light sources and the ambient cache, which materials
/// never see directly.
pub trait Tracer {
    /// Traces child ray `ray` leaving surface `leaving` and returns the
    /// radiance it brings back (before the caller's coefficient), including
    /// extinction by `state.extinction` over the distance travelled.
    fn trace(&mut self, ray: &Ray, leaving: Option<u32>, state: &RayState) -> Color;
    /// The transmittance (0 blocked, 1 clear) of the path from `ray.org`
    /// along `ray.dir` to light source `state.source`, at most `tmax` away
    /// (infinite for distant sources); the source's own surface does not
    /// block. Surfaces in between are passed with `material::shadow_pass`.
    fn shadow(&mut self, ray: &Ray, leaving: Option<u32>, tmax: f64, state: &RayState) -> Color;
    /// The pattern colour light source `source` shows along shadow ray
    /// `ray` (in `state`), whose surface is `dist` away (infinite for a
    /// distant source): 1 for a source without patterns (Radiance's
    /// `srcvalue` evaluates the source's modifiers there).
    fn source_pattern(&mut self, source: usize, ray: &Ray, dist: f64, state: &RayState) -> Color {
        let _ = (source, ray, dist, state);
        Color::ONE
    }

    /// A uniform number in [0, 1) for dimension `dim` of the current path
    /// (a pure function of pixel, sample, path and `dim`).
    fn random(&mut self, dim: u32) -> f64;

    /// The indirect light at the hit of `ctx` over the hemisphere of
    /// `normal` (which faces the side being lit), times `reflectance`
    /// (Radiance's `multambient(aval, r, nrm)`). `n` tells apart the calls
    /// of one hit (0: reflection, 1: diffuse transmission). Without an
    /// ambient calculation (`-ab 0`) it is `reflectance` times `-av`.
    fn ambient(&mut self, ctx: &ShadeContext, normal: DVec3, reflectance: Color, n: u64) -> Color;

    /// The direct light at the hit of `ctx` from every light source, with
    /// shadow rays (Radiance's `direct()` of source.c): `coef(dir, omega)`
    /// is the material's coefficient for a source of solid angle `omega`
    /// in unit direction `dir`; `accum` is the ray's value so far (for
    /// `-dt`). The renderer answers with `source::direct`.
    fn direct(
        &mut self,
        ctx: &ShadeContext,
        accum: Color,
        coef: impl FnMut(DVec3, f64) -> Color,
    ) -> Color;
}
