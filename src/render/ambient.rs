//! The renderer's side of the ambient calculation (Radiance's ambient.c
//! `multambient` as normal.c calls it, and ambcomp.c's `ambsample` tracing a
//! hemisphere ray through `rayorigin`/`rayvalue`): setting up the cache over
//! the scene cube, answering shading's ambient requests, tracing sample rays
//! with their level, weight and key, and the light-leak test.

use super::{BvhTracer, Renderer};
use crate::ambient::{AmbientCalc, AmbientParams, AmbientQuery, AmbientSample, AmbientTracer};
use crate::color::Color;
use crate::material::Material;
use crate::raytrace::{Ray, RayState, RayType, ShadeContext};
use glam::DVec3;

/// Child number of a hit's ambient keys: far above the child rays a
/// material spawns, so a record's samples never share a key with them.
const AMBIENT_CHILD: u64 = 0xa4b1_0000_0000;
/// Child number of the key of a sample ray's Russian roulette draw.
const ROULETTE_CHILD: u64 = 0x7011_0000_0000;
/// Most surfaces the light-leak test passes through before giving up.
const MAX_PASSES: usize = 32;

/// The hit whose hemisphere is being sampled: what a sample ray is
/// spawned from (Radiance's parent ray of `ambsample`).
#[derive(Clone, Copy, Debug)]
pub(super) struct SampleOrigin {
    state: RayState,
    /// Distance the parent ray travelled (for the medium's extinction).
    dist: f64,
    /// The surface the sample rays leave.
    surface: u32,
}

impl Renderer {
    /// Turns the ambient calculation on with `params` (`-ab` above 0), or
    /// off (`-ab 0`: the constant `-av`). The scene size and the cache's
    /// cube are the scene's, as oconv makes them; records already in an
    /// earlier calculation are dropped.
    pub fn set_ambient(&mut self, mut params: AmbientParams) {
        if params.bounces == 0 {
            self.ambient = None;
            return;
        }
        params.scene_size = self.geometry.scene_size();
        let (lo, hi) = self.geometry.bounds();
        let margin = (params.scene_size - (hi - lo).max_element()) / 2.0;
        self.ambient = Some(AmbientCalc::new(params, lo - DVec3::splat(margin)));
    }

    /// The name of the modifier of `surface` (for `-ae`/`-ai`).
    fn modifier_name(&self, surface: u32) -> Option<&str> {
        let (m, _) = *self.surface_mods.get(surface as usize)?;
        m.map(|m| self.scene.primitives[m].name.as_str())
    }
}

/// Whether the light-leak test sees through `mat` (Radiance's `istransp`).
fn transparent(mat: Option<&Material>) -> bool {
    matches!(
        mat,
        None | Some(
            Material::Trans { .. }
                | Material::Trans2(_)
                | Material::Glass { .. }
                | Material::Dielectric { .. }
                | Material::Antimatter { .. }
                | Material::Illum { .. }
        )
    )
}

impl BvhTracer<'_> {
    /// Shading's ambient request: the cache's value (or a new record) under
    /// `-ab`, else the constant `-av`.
    pub(super) fn multambient(
        &mut self,
        ctx: &ShadeContext,
        normal: DVec3,
        reflectance: Color,
        n: u64,
    ) -> Color {
        let r = self.renderer;
        let Some(calc) = r.ambient.as_ref() else {
            return reflectance * r.opts.av;
        };
        let q = AmbientQuery {
            pos: ctx.point,
            normal,
            shading_normal: normal,
            level: self.level,
            weight: ctx.state.weight,
        };
        let origin = SampleOrigin {
            state: ctx.state,
            dist: ctx.dist,
            surface: ctx.surface,
        };
        let key = self.key.child(AMBIENT_CHILD + n);
        let saved = self.origin.replace(origin);
        let c = calc.multambient(&q, reflectance, r.modifier_name(ctx.surface), key, self);
        self.origin = saved;
        c
    }
}

impl AmbientTracer for BvhTracer<'_> {
    fn trace_sample(&mut self, s: &AmbientSample) -> Option<(Color, f64)> {
        let o = self.origin?;
        if s.weight <= 0.0 || o.state.weight <= 0.0 {
            return None;
        }
        let opts = &self.renderer.opts;
        // rayorigin: the sample's weight is the parent's times its
        // coefficient; -lw and -lr stop it, or roulette promotes it.
        let ratio = (s.weight / o.state.weight).min(1.0);
        let rand = if opts.lr <= 0 {
            s.key.child(ROULETTE_CHILD).get(0)
        } else {
            0.0
        };
        let (state, coef) =
            o.state
                .spawn(RayType::AMBIENT, Color::splat(ratio), o.dist, opts, rand)?;
        let promote = coef.x / ratio;
        let level = std::mem::replace(&mut self.level, s.level);
        let (col, t) = self.trace_keyed(&s.ray, Some(o.surface), &state, s.key);
        self.level = level;
        Some((col * promote, t))
    }

    fn occluded(&mut self, ray: &Ray, distance: f64) -> bool {
        let r = self.renderer;
        let mut ray = *ray;
        let mut left = distance;
        let mut leaving = self.origin.map(|o| o.surface);
        for _ in 0..MAX_PASSES {
            let Some(h) = r.intersect(&ray, leaving, left) else {
                return false;
            };
            if !transparent(h.material.and_then(|m| r.materials.get(m))) {
                return true;
            }
            ray = Ray::new(ray.at(h.t), ray.dir);
            left -= h.t;
            leaving = Some(h.surface);
        }
        false
    }
}
