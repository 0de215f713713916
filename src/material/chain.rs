//! Walking a hit's modifier chain (Radiance's `rayshade`, `raytexture`
//! and `raymixture` of raytrace.c): from the surface's modifier, patterns
//! and textures change the hit's colour and normal until a material
//! shades it; a mixture shades both of its modifiers and blends them; a
//! material's own modifiers are its textures. A chain that reaches no
//! material leaves the surface transparent.

use super::{normal, shade, shadow_pass, transfer, Material, ShadeEnv, ShadowPass, FTINY};
use crate::color::Color;
use crate::pattern::Applied;
use crate::raytrace::{RayType, ShadeContext, Tracer};
use crate::scene::PrimIndex;

/// Radiance's irradiance hack (`-i`) applies to this ray.
fn irradiance(ctx: &ShadeContext, env: &ShadeEnv) -> bool {
    env.opts.irradiance
        && !ctx
            .state
            .ctype
            .has(RayType(!(RayType::PRIMARY.0 | RayType::TRANS.0)))
}

/// Whether `mat` applies its own modifiers at this hit: antimatter never
/// does, and an illum or a mirror that shows its alternate material does
/// not (m_light and m_mirror hand the ray on before `raytexture`; the
/// patterns of an illum are its light distribution, evaluated for the
/// shadow rays that reach it as a source).
fn own_textures(mat: &Material, ctx: &ShadeContext) -> bool {
    match mat {
        Material::Antimatter { .. } | Material::Illum { .. } => false,
        Material::Mirror {
            alternate: Some(_), ..
        } => {
            let sampled = ctx
                .state
                .ctype
                .has(RayType(RayType::AMBIENT.0 | RayType::SPECULAR.0));
            sampled && ctx.rod() > 0.0
        }
        _ => true,
    }
}

/// The radiance of the hit of `ctx` shaded from modifier `first` on, or
/// `None` if the chain holds no material (Radiance's `rayshade`
/// returning 0). `ctx.pcol` and `ctx.pert` are updated by what the chain
/// applies.
pub fn shade_chain<T: Tracer>(
    first: Option<PrimIndex>,
    ctx: &mut ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Option<Color> {
    let mut m = first;
    while let Some(i) = m {
        if let Some(mat) = env.materials.get(i) {
            if !irradiance(ctx, env) && own_textures(mat, ctx) {
                textures(env.materials.modifier(i), ctx, env);
            }
            return Some(shade(mat, ctx, env, tracer));
        }
        if let Some(p) = env.materials.patterns.get(i) {
            if let Applied::Mix { fore, back, coef } = env.materials.patterns.apply(p, ctx, None) {
                if irradiance(ctx, env) {
                    return Some(normal::shade_normal(&normal::LAMBERTIAN, ctx, env, tracer));
                }
                if let Some(c) = mix(fore, back, coef, ctx, env, tracer) {
                    return Some(c);
                }
            }
        }
        m = env.materials.modifier(i);
    }
    None
}

/// [`shade_chain`], a chain without material letting the ray through.
pub fn shade_surface<T: Tracer>(
    first: Option<PrimIndex>,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let mut c = *ctx;
    match shade_chain(first, &mut c, env, tracer) {
        Some(col) => col,
        None => transfer(&c, env, tracer),
    }
}

/// Radiance's `raymixture`: `fore` weighted by `coef` and `back` by the
/// rest, each shaded from a copy of the hit; a side without material is
/// transparent where the other has one; the colours and perturbations
/// the two sides applied are blended into `ctx`.
fn mix<T: Tracer>(
    fore: Option<PrimIndex>,
    back: Option<PrimIndex>,
    coef: f64,
    ctx: &mut ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Option<Color> {
    let coef = if coef.is_nan() {
        0.0
    } else {
        coef.clamp(0.0, 1.0)
    };
    let (mut fr, mut br) = (*ctx, *ctx);
    let (mut fc, mut bc) = (None, None);
    if coef > FTINY {
        fr.state.weight *= coef;
        fc = shade_chain(fore, &mut fr, env, tracer);
    }
    if coef < 1.0 - FTINY {
        br.state.weight *= 1.0 - coef;
        bc = shade_chain(back, &mut br, env, tracer);
    }
    let (foremat, backmat) = (fc.is_some(), bc.is_some());
    if backmat && !foremat && coef > FTINY {
        fc = Some(transfer(&fr, env, tracer));
    } else if foremat && !backmat && coef < 1.0 - FTINY {
        bc = Some(transfer(&br, env, tracer));
    }
    ctx.pert = fr.pert * coef + br.pert * (1.0 - coef);
    ctx.pcol = fr.pcol * coef + br.pcol * (1.0 - coef);
    if !foremat && !backmat {
        return None;
    }
    let z = Color::ZERO;
    Some(fc.unwrap_or(z) * coef + bc.unwrap_or(z) * (1.0 - coef))
}

/// Radiance's `raytexture`: applies the patterns and textures from
/// modifier `first` on (a material's own modifiers). A mixture here mixes
/// only patterns; a material in it is ignored (Radiance stops with
/// "conflicting material").
pub fn textures(first: Option<PrimIndex>, ctx: &mut ShadeContext, env: &ShadeEnv) {
    let mut m = first;
    while let Some(i) = m {
        if let Some(p) = env.materials.patterns.get(i) {
            if let Applied::Mix { fore, back, coef } = env.materials.patterns.apply(p, ctx, None) {
                let coef = if coef.is_nan() {
                    0.0
                } else {
                    coef.clamp(0.0, 1.0)
                };
                let (mut fr, mut br) = (*ctx, *ctx);
                textures(fore, &mut fr, env);
                textures(back, &mut br, env);
                ctx.pert = fr.pert * coef + br.pert * (1.0 - coef);
                ctx.pcol = fr.pcol * coef + br.pcol * (1.0 - coef);
            }
        }
        m = env.materials.modifier(i);
    }
}

/// The pattern colour a light source's chain gives the hit of `ctx`
/// (Radiance's `srcvalue` before the source's colour is multiplied in):
/// the patterns before its material and the material's own.
pub fn source_pattern(first: Option<PrimIndex>, ctx: &mut ShadeContext, env: &ShadeEnv) -> Color {
    let mut m = first;
    while let Some(i) = m {
        if env.materials.get(i).is_some() {
            textures(env.materials.modifier(i), ctx, env);
            return ctx.pcol;
        }
        if let Some(p) = env.materials.patterns.get(i) {
            env.materials.patterns.apply(p, ctx, None);
        }
        m = env.materials.modifier(i);
    }
    ctx.pcol
}

/// How a shadow ray passes the hit of `ctx`, from modifier `first` on:
/// the chain's patterns change the colour a transmitting material lets
/// through, and a mixture passes the blend of its sides (a side without
/// material, like void, lets the ray through). `None` if the chain holds
/// no material.
pub fn shadow_chain(
    first: Option<PrimIndex>,
    ctx: &mut ShadeContext,
    env: &ShadeEnv,
) -> Option<ShadowPass> {
    let mut m = first;
    while let Some(i) = m {
        if let Some(mat) = env.materials.get(i) {
            if own_textures(mat, ctx) {
                textures(env.materials.modifier(i), ctx, env);
            }
            return Some(shadow_pass(mat, ctx, env));
        }
        if let Some(p) = env.materials.patterns.get(i) {
            if let Applied::Mix { fore, back, coef } = env.materials.patterns.apply(p, ctx, None) {
                let coef = if coef.is_nan() {
                    0.0
                } else {
                    coef.clamp(0.0, 1.0)
                };
                let side = |first, w: f64| -> Option<ShadowPass> {
                    if w <= FTINY {
                        return None;
                    }
                    let mut c = *ctx;
                    shadow_chain(first, &mut c, env)
                };
                let (f, b) = (side(fore, coef), side(back, 1.0 - coef));
                if f.is_some() || b.is_some() {
                    return Some(blend(f, b, coef, ctx));
                }
            }
        }
        m = env.materials.modifier(i);
    }
    None
}

/// The shadow pass of a mixture: each side's transmission weighted by
/// its coefficient; the ray goes on the way the heavier passing side
/// sends it.
fn blend(
    f: Option<ShadowPass>,
    b: Option<ShadowPass>,
    coef: f64,
    ctx: &ShadeContext,
) -> ShadowPass {
    let clear = ShadowPass::Through {
        factor: Color::ONE,
        dir: ctx.dir,
        state: ctx.state,
    };
    let (f, b) = (f.unwrap_or(clear), b.unwrap_or(clear));
    let through = |p: &ShadowPass, w: f64| match p {
        ShadowPass::Through { factor, dir, state } => Some((*factor * w, *dir, *state)),
        ShadowPass::Blocked => None,
    };
    match (through(&f, coef), through(&b, 1.0 - coef)) {
        (None, None) => ShadowPass::Blocked,
        (Some((factor, dir, state)), None) | (None, Some((factor, dir, state))) => {
            ShadowPass::Through { factor, dir, state }
        }
        (Some(a), Some(c)) => {
            let (dir, state) = if coef >= 0.5 { (a.1, a.2) } else { (c.1, c.2) };
            ShadowPass::Through {
                factor: a.0 + c.0,
                dir,
                state,
            }
        }
    }
}
