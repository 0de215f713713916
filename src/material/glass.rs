//! Glass and dielectric (Radiance's glass.c and dielectric.c).
//!
//! `glass` is a thin pane: two parallel interfaces of index `rindex`
//! (1.52 by default) with the multiple internal reflections summed in
//! closed form, per polarisation; the ray leaves undeviated. `dielectric`
//! is one interface with Fresnel's equations, refraction and absorption
//! per unit length inside; its index follows Hartmann's formula
//! `n = rindex + hartmann / 500` at the mean wavelength (no dispersion).

use super::{
    child, child_in, transfer, Material, ShadeContext, ShadeEnv, ShadowPass, Tracer, FTINY,
};
use super::{RayState, RayType};
use crate::color::Color;
use glam::DVec3;

/// Radiance's default refractive index of glass (`RINDEX`).
pub(super) const RINDEX: f64 = 1.52;
/// Mean wavelength in nm for Hartmann's formula (`MLAMBDA`).
const MLAMBDA: f64 = 500.0;

/// The pane's transmission and reflection coefficients at incidence
/// cosine `pdot`, for normal-incidence transmissivity `color`.
pub(crate) fn glass_coefs(color: Color, rindex: f64, pdot: f64) -> (Color, Color) {
    let n2 = rindex * rindex;
    let cos2 = ((1.0 - 1.0 / n2) + pdot * pdot / n2).sqrt();
    let tn = Color::new(
        color.x.powf(1.0 / cos2),
        color.y.powf(1.0 / cos2),
        color.z.powf(1.0 / cos2),
    );
    let r1e = ((pdot - rindex * cos2) / (pdot + rindex * cos2)).powi(2);
    let r1m = ((1.0 / pdot - rindex / cos2) / (1.0 / pdot + rindex / cos2)).powi(2);
    let tr = |d: f64, r: f64| 0.5 * (1.0 - r) * (1.0 - r) * d / (1.0 - r * r * d * d);
    let rf = |d: f64, r: f64| 0.5 * r * (1.0 + (1.0 - 2.0 * r) * d * d) / (1.0 - r * r * d * d);
    let per = |f: &dyn Fn(f64, f64) -> f64| {
        Color::new(
            f(tn.x, r1e) + f(tn.x, r1m),
            f(tn.y, r1e) + f(tn.y, r1m),
            f(tn.z, r1e) + f(tn.z, r1m),
        )
    };
    (per(&tr), per(&rf))
}

fn glass_args(mat: &Material) -> (Color, f64, bool) {
    let Material::Glass { color, rindex } = *mat else {
        unreachable!("not glass")
    };
    let hastrans = color.max_element() > 1e-15;
    (color.max(Color::splat(1e-15)), rindex, hastrans)
}

/// Shades glass (Radiance's `m_glass`).
pub(super) fn shade_glass<T: Tracer>(
    mat: &Material,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let rod = ctx.rod();
    if !env.opts.bv && rod <= 0.0 {
        return transfer(ctx, env, tracer);
    }
    let (color, rindex, hastrans) = glass_args(mat);
    let hastexture = ctx.pert.length_squared() > FTINY * FTINY;
    let (pnorm, pdot, pert) = match (hastexture, rod < 0.0) {
        (false, false) => (ctx.normal, rod, ctx.pert),
        (false, true) => (-ctx.normal, -rod, -ctx.pert),
        (true, back) => {
            let (n, d) = ctx.pnormal();
            let s = if back { -1.0 } else { 1.0 };
            (n * s, d * s, ctx.pert * s)
        }
    };
    let (trans, refl) = glass_coefs(color, rindex, pdot);
    let mut col = Color::ZERO;
    if hastrans {
        let plain = RayType(RayType::SHADOW.0 | RayType::AMBIENT.0);
        let tdir = if hastexture && !ctx.state.ctype.has(plain) {
            let d = ctx.dir + pert * (2.0 * (1.0 - rindex));
            if d.length_squared() > 0.0 {
                d.normalize()
            } else {
                ctx.dir
            }
        } else {
            ctx.dir
        };
        col += child(ctx, env, tracer, RayType::TRANS, trans * ctx.pcol, tdir, 1);
    }
    let rdir = (ctx.dir + pnorm * (2.0 * pdot)).normalize();
    col + child(ctx, env, tracer, RayType::REFLECTED, refl, rdir, 2)
}

/// A shadow ray at glass passes undeviated with the pane's transmission.
pub(super) fn shadow_glass(mat: &Material, ctx: &ShadeContext, env: &ShadeEnv) -> ShadowPass {
    let rod = ctx.rod();
    let (color, rindex, hastrans) = glass_args(mat);
    if !env.opts.bv && rod <= 0.0 {
        return ShadowPass::Through {
            factor: Color::ONE,
            dir: ctx.dir,
            state: ctx.state,
        };
    }
    if !hastrans {
        return ShadowPass::Blocked;
    }
    let (trans, _) = glass_coefs(color, rindex, rod.abs());
    ShadowPass::Through {
        factor: trans * ctx.pcol,
        dir: ctx.dir,
        state: ctx.state,
    }
}

/// Radiance's `mylog`: the log of a transmission per unit length.
fn mylog(x: f64) -> f64 {
    if x < 1e-40 {
        -100.0
    } else if x >= 1.0 {
        0.0
    } else {
        x.ln()
    }
}

/// One interface evaluated: Fresnel reflectance, refracted direction and
/// its coefficient, normal facing the ray, and the refracted ray's medium.
struct Interface {
    refl: f64,
    refracted: Option<(DVec3, f64)>,
    dnorm: DVec3,
    cos1: f64,
    ctrans: Color,
}

fn interface(mat: &Material, ctx: &ShadeContext) -> Interface {
    let Material::Dielectric {
        color,
        rindex,
        hartmann,
    } = *mat
    else {
        unreachable!("not dielectric")
    };
    let mut nratio = rindex + hartmann / MLAMBDA;
    let (mut cos1, mut dnorm) = if ctx.pert.length_squared() > FTINY * FTINY {
        let (n, d) = ctx.pnormal();
        (d, n)
    } else {
        (ctx.rod(), ctx.normal)
    };
    let color = color * ctx.pcol;
    let absorb = Color::new(-mylog(color.x), -mylog(color.y), -mylog(color.z));
    let ctrans = if cos1 < 0.0 {
        cos1 = -cos1;
        dnorm = -dnorm;
        Color::ZERO
    } else {
        nratio = 1.0 / nratio;
        absorb
    };
    let d2 = 1.0 - nratio * nratio * (1.0 - cos1 * cos1);
    if d2 < FTINY {
        return Interface {
            refl: 1.0,
            refracted: None,
            dnorm,
            cos1,
            ctrans,
        };
    }
    let cos2 = d2.sqrt();
    let a = (cos1 - nratio * cos2) / (cos1 + nratio * cos2);
    let b = (1.0 / cos1 - nratio / cos2) / (1.0 / cos1 + nratio / cos2);
    let refl = 0.5 * (a * a + b * b);
    let trans = (1.0 - refl) * nratio * nratio;
    let dir = (ctx.dir * nratio + dnorm * (nratio * cos1 - cos2)).normalize();
    Interface {
        refl,
        refracted: Some((dir, trans)),
        dnorm,
        cos1,
        ctrans,
    }
}

/// The refracted ray's state: same ray, medium of the side it enters.
fn refracted_state(ctx: &ShadeContext, ctrans: Color) -> RayState {
    RayState {
        extinction: ctrans,
        ..ctx.state
    }
}

/// Shades a dielectric interface (Radiance's `m_dielectric`).
pub(super) fn shade_dielectric<T: Tracer>(
    mat: &Material,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let it = interface(mat, ctx);
    let mut col = Color::ZERO;
    if let Some((dir, trans)) = it.refracted {
        let what = (RayType::REFRACTED, Color::splat(trans), dir, 1);
        col += child_in(ctx, env, tracer, what, |s| s.extinction = it.ctrans);
    }
    let rdir = (ctx.dir + it.dnorm * (2.0 * it.cos1)).normalize();
    col + child(
        ctx,
        env,
        tracer,
        RayType::REFLECTED,
        Color::splat(it.refl),
        rdir,
        2,
    )
}

/// A shadow ray at a dielectric is refracted (and blocked by total
/// internal reflection).
pub(super) fn shadow_dielectric(mat: &Material, ctx: &ShadeContext) -> ShadowPass {
    let it = interface(mat, ctx);
    match it.refracted {
        Some((dir, trans)) => ShadowPass::Through {
            factor: Color::splat(trans),
            dir,
            state: refracted_state(ctx, it.ctrans),
        },
        None => ShadowPass::Blocked,
    }
}
