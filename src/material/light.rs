//! Light, illum, glow and spotlight seen by a ray (Radiance's `m_light()`
//! in source.c, with its over-counting rules).
//!
//! Direct lighting already counts every source, so rays that sample
//! reflections (specular and ambient rays) see no light source from the
//! front, except glows beyond their radius (which are not sources there).
//! An illum looks like its alternate material (or is invisible) to every
//! ray not aimed at it. With `-dv-`, sources are black to all other rays.

use super::{transfer, Material, RayType, ShadeContext, ShadeEnv, Tracer, FTINY};
use crate::color::Color;
use glam::DVec3;
use std::f64::consts::PI;

/// Radiance's `distglow`: a glow that is too far away to be a source.
fn distglow(mat: &Material, dist: f64) -> bool {
    matches!(*mat, Material::Glow { radius, .. } if radius >= -FTINY && dist > radius)
}

/// Solid angle of a spotlight's cone of full angle `angle` degrees.
pub fn spot_solid_angle(angle: f64) -> f64 {
    2.0 * PI * (1.0 - (angle.to_radians() / 2.0).cos())
}

/// Radiance's `spotout` for a local spotlight: is direction `dir` (toward
/// the light) outside the cone of solid angle `siz` around `aim` (unit)?
pub fn spot_out(siz: f64, aim: DVec3, dir: DVec3) -> bool {
    siz < 2.0 * PI * (1.0 + aim.dot(dir))
}

/// Shades a light material hit by a ray that is not a shadow ray.
pub(super) fn shade_light<T: Tracer>(
    mat: &Material,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let sampled = ctx
        .state
        .ctype
        .has(RayType(RayType::AMBIENT.0 | RayType::SPECULAR.0));
    let rod = ctx.rod();
    if sampled && !(rod < 0.0 || distglow(mat, ctx.dist)) {
        return Color::ZERO;
    }
    if let Material::Illum { alternate, .. } = mat {
        return match alternate.and_then(|a| env.materials.get(a)) {
            Some(m) => super::shade(m, ctx, env, tracer),
            None => transfer(ctx, env, tracer),
        };
    }
    if !env.opts.dv && !distglow(mat, ctx.dist) {
        return Color::ZERO;
    }
    if rod < 0.0 {
        return Color::ZERO;
    }
    match *mat {
        Material::Spotlight { color, angle, aim } => {
            if spot_out(spot_solid_angle(angle), aim.normalize(), ctx.dir) {
                Color::ZERO
            } else {
                color * ctx.pcol
            }
        }
        _ => mat.emission().unwrap_or(Color::ZERO) * ctx.pcol,
    }
}
