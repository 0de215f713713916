//! Plastic, metal and trans (Radiance's normal.c): Lambertian diffuse plus
//! Ward's isotropic Gaussian specular lobe, with a Fresnel estimate for
//! smooth surfaces, transmitted diffuse and specular parts for trans, and
//! sampling of rough specular lobes above the `-st` threshold (`gaussamp`).

use super::{child, transfer, Material, ShadeContext, ShadeEnv, ShadowPass, Tracer, FTINY};
use super::{RayState, RayType};
use crate::color::Color;
use crate::raytrace::perpendicular;
use crate::raytrace::Ray;
use glam::DVec3;
use std::f64::consts::PI;

/// The white Lambertian of Radiance's irradiance hack (raytrace.c `Lamb`):
/// reflectance pi, so its radiance is the irradiance.
pub(super) const LAMBERTIAN: Material = Material::Plastic {
    color: Color::splat(PI),
    spec: 0.0,
    rough: 0.0,
};

/// Radiance's Fresnel estimate for smooth plastic and metal (`FRESNE`),
/// with the offset of Radiance 6.0 (older releases subtract 0.00287989916,
/// making it zero at normal incidence); checked against rtrace 6.0a.
fn fresne(ci: f64) -> f64 {
    (-5.85 * ci).exp() - 0.002_029_430_64
}
/// Least specularity for the Fresnel estimate (`FRESTHRESH`).
const FRESTHRESH: f64 = 0.017999;
/// Attempts per wanted specular sample (`MAXITER`).
pub(super) const MAXITER: u32 = 10;

/// Radiance's `NORMDAT`: the material evaluated at one hit.
struct NormDat {
    mcolor: Color,
    scolor: Color,
    vrefl: DVec3,
    prdir: DVec3,
    alpha2: f64,
    rdiff: f64,
    rspec: f64,
    trans: f64,
    tdiff: f64,
    tspec: f64,
    /// The normal turned toward the incoming ray, and the cosine with it.
    pnorm: DVec3,
    /// The true normal turned toward the ray (Radiance's `ron` after
    /// `flipsurface`).
    ron: DVec3,
    pdot: f64,
    dir: DVec3,
    pure: bool,
    flat: bool,
    refl: bool,
    tran: bool,
    rblt: bool,
    tblt: bool,
}

/// Evaluates the material at the hit; `None` if the back is invisible.
fn setup(mat: &Material, ctx: &ShadeContext, st: f64, bv: bool) -> Option<NormDat> {
    let (color, spec, rough, t, ts, metal) = match *mat {
        Material::Plastic { color, spec, rough } => (color, spec, rough, 0.0, 0.0, false),
        Material::Metal { color, spec, rough } => (color, spec, rough, 0.0, 0.0, true),
        Material::Trans {
            color,
            spec,
            rough,
            trans,
            tspec,
        } => (color, spec, rough, trans, tspec, false),
        _ => unreachable!("not a normal material"),
    };
    let rod = ctx.rod();
    if rod < 0.0 && !bv {
        return None;
    }
    // flipsurface() turns the normal and the perturbation to the ray's
    // side; raynormal() then perturbs (ctx.pnormal, negated for the back).
    let hastexture = ctx.pert.length_squared() > FTINY * FTINY;
    let (pn, pd) = if hastexture {
        ctx.pnormal()
    } else {
        (ctx.normal, rod)
    };
    let (ron, pnorm, pdot, pert) = if rod < 0.0 {
        (-ctx.normal, -pn, -pd, -ctx.pert)
    } else {
        (ctx.normal, pn, pd, ctx.pert)
    };
    let color = color * ctx.pcol;
    let alpha2 = rough * rough;
    let pure = alpha2 <= FTINY;
    let pdot = pdot.max(0.001);
    let mut nd = NormDat {
        mcolor: color,
        scolor: Color::ZERO,
        vrefl: ctx.dir,
        prdir: ctx.dir,
        alpha2,
        rdiff: 0.0,
        rspec: spec,
        trans: 0.0,
        tdiff: 0.0,
        tspec: 0.0,
        pnorm,
        ron,
        pdot,
        dir: ctx.dir,
        pure,
        // rtrace 6.0a does not widen the lobe of a textured surface by the
        // source size (normal.c's SP_FLAT): textures make it curved.
        flat: ctx.flat && !hastexture,
        refl: false,
        tran: false,
        rblt: false,
        tblt: false,
    };
    let fest = if pure && spec >= FRESTHRESH {
        fresne(pdot)
    } else {
        0.0
    };
    nd.rspec += fest * (1.0 - nd.rspec);
    if matches!(mat, Material::Trans { .. }) {
        nd.trans = t * (1.0 - nd.rspec);
        nd.tspec = nd.trans * ts;
        nd.tdiff = nd.trans - nd.tspec;
        if nd.tspec > FTINY {
            nd.tran = true;
            nd.tblt = !pure && st >= nd.tspec - FTINY;
            let plain = RayType(RayType::SHADOW.0 | RayType::AMBIENT.0);
            if hastexture && !ctx.state.ctype.has(plain) {
                let prdir = ctx.dir - pert;
                if prdir.dot(ron) < -FTINY {
                    nd.prdir = prdir.normalize();
                }
            }
        }
    }
    nd.rdiff = 1.0 - nd.trans - nd.rspec;
    if nd.rspec > FTINY {
        nd.refl = true;
        nd.scolor = if !metal {
            Color::splat(nd.rspec)
        } else if fest > FTINY {
            Color::splat(fest) + color * (spec * (1.0 - fest))
        } else {
            color * nd.rspec
        };
        nd.rblt = !pure && st >= nd.rspec - FTINY;
        nd.vrefl = (ctx.dir + pnorm * (2.0 * pdot)).normalize();
    }
    Some(nd)
}

/// Shades plastic, metal or trans (Radiance's `m_normal`).
pub(super) fn shade_normal<T: Tracer>(
    mat: &Material,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let Some(nd) = setup(mat, ctx, env.opts.st, env.opts.bv) else {
        return transfer(ctx, env, tracer);
    };
    let mut col = Color::ZERO;
    if nd.tran && nd.pure {
        col += child(
            ctx,
            env,
            tracer,
            RayType::TRANS,
            nd.mcolor * nd.tspec,
            nd.prdir,
            1,
        );
    }
    if nd.refl && nd.pure {
        col += child(ctx, env, tracer, RayType::REFLECTED, nd.scolor, nd.vrefl, 2);
    }
    if nd.pure && nd.rdiff <= FTINY && nd.tdiff <= FTINY {
        return col;
    }
    if !nd.pure {
        col += gaussamp(&nd, ctx, env, tracer);
    }
    if nd.rdiff > FTINY {
        let mut c = nd.mcolor * nd.rdiff;
        if nd.rblt {
            c += nd.scolor;
        }
        col += tracer.ambient(ctx, nd.pnorm, c, 0);
    }
    if nd.tdiff > FTINY {
        // The other side's ambient, over the flipped normal (flipsurface).
        let t = if nd.tblt { nd.trans } else { nd.tdiff };
        col += tracer.ambient(ctx, -nd.pnorm, nd.mcolor * t, 1);
    }
    col + tracer.direct(ctx, col, |ldir, omega| dirnorm(&nd, ldir, omega))
}

/// The coefficient of a source of solid angle `omega` in direction `ldir`
/// (Radiance's `dirnorm`).
fn dirnorm(nd: &NormDat, ldir: DVec3, omega: f64) -> Color {
    let mut c = Color::ZERO;
    let ldot = nd.pnorm.dot(ldir);
    if if ldot < 0.0 {
        nd.trans <= FTINY
    } else {
        nd.trans >= 1.0 - FTINY
    } {
        return c;
    }
    let (mut lrdiff, mut ltdiff) = (nd.rdiff, nd.tdiff);
    if nd.pure && nd.rspec >= FRESTHRESH && (lrdiff > FTINY || ltdiff > FTINY) {
        let f = 1.0 - fresne(ldot.abs());
        lrdiff *= f;
        ltdiff *= f;
    }
    if ldot > FTINY && lrdiff > FTINY {
        c += nd.mcolor * (ldot * omega * lrdiff / PI);
    }
    if ldot < -FTINY && ltdiff > FTINY {
        c += nd.mcolor * (-ldot * omega * ltdiff / PI);
    }
    if ldot > FTINY && nd.refl && !nd.pure {
        let mut a2 = nd.alpha2;
        if nd.flat {
            a2 += omega * (0.25 / PI);
        }
        let h = ldir - nd.dir;
        let d2 = h.dot(nd.pnorm).powi(2);
        let d3 = h.dot(h);
        let d4 = (d3 - d2) / d2;
        let g = (-d4 / a2).exp() * d3 / (PI * d2 * d2 * a2);
        if g > FTINY {
            c += nd.scolor * (g * ldot * omega);
        }
    }
    if ldot < -FTINY && nd.tran && !nd.pure {
        let a2 = nd.alpha2 + omega / PI;
        let g = ((2.0 * nd.prdir.dot(ldir) - 2.0) / a2).exp() / (PI * a2);
        if g > FTINY {
            c += nd.mcolor * (g * nd.tspec * omega * (-ldot / nd.pdot).sqrt());
        }
    }
    c
}

/// How many specular samples to take and the child's state and coefficient.
pub(super) fn targets(
    ctx: &ShadeContext,
    env: &ShadeEnv,
    coef: Color,
    rand: f64,
) -> Option<(RayState, Color, u32)> {
    let (mut st, mut coef) = ctx
        .state
        .spawn(RayType::SPECULAR, coef, ctx.dist, env.opts, rand)?;
    let mut n = 1;
    if env.opts.ss > 1.5 {
        let mut want = (env.opts.ss * ctx.state.weight + 0.5) as i64;
        if st.weight <= env.opts.lw * want as f64 {
            want = (st.weight / env.opts.lw) as i64;
        }
        if want > 1 {
            n = want as u32;
            coef /= f64::from(n);
            st.weight /= f64::from(n);
        }
    }
    Some((st, coef, n))
}

/// The Gaussian offset of one sample: its azimuth and slope.
fn lobe<T: Tracer>(nd: &NormDat, ss: f64, tracer: &mut T, dim: &mut u32) -> (f64, f64) {
    let phi = 2.0 * PI * tracer.random(*dim);
    let mut r1 = tracer.random(*dim + 1);
    *dim += 2;
    if (0.0..1.0).contains(&ss) {
        r1 = 1.0 - ss * r1;
    }
    let d = if r1 <= FTINY {
        1.0
    } else {
        (nd.alpha2 * -r1.ln()).sqrt()
    };
    (phi, d)
}

/// Samples the rough specular reflection and transmission (Radiance's
/// `gaussamp`), skipping parts at or below the `-st` threshold.
fn gaussamp<T: Tracer>(nd: &NormDat, ctx: &ShadeContext, env: &ShadeEnv, tracer: &mut T) -> Color {
    let mut col = Color::ZERO;
    let u = perpendicular(nd.pnorm);
    let v = nd.pnorm.cross(u);
    let ron = nd.ron;
    let mut dim = 16;
    let ss = env.opts.ss;
    let r = if env.opts.lr <= 0 {
        tracer.random(3)
    } else {
        0.0
    };
    if nd.refl && !nd.rblt {
        if let Some((st, coef, n)) = targets(ctx, env, nd.scolor, r) {
            let (mut sum, mut taken, mut trials) = (Color::ZERO, 0, 0);
            while taken < n && trials < MAXITER * n {
                trials += 1;
                let (phi, d) = lobe(nd, ss, tracer, &mut dim);
                let h = nd.pnorm + (u * phi.cos() + v * phi.sin()) * d;
                let k = -2.0 * h.dot(nd.dir) / (1.0 + d * d);
                let sdir = nd.dir + h * k;
                let c = sdir.dot(ron);
                if c <= FTINY {
                    continue;
                }
                let val = tracer.trace(
                    &Ray::new(ctx.point, sdir.normalize()),
                    Some(ctx.surface),
                    &st,
                );
                if n > 1 {
                    sum += val * (2.0 / (1.0 + nd.pdot / c));
                } else {
                    col += val * coef;
                }
                taken += 1;
            }
            if n > 1 {
                col += sum * coef * (f64::from(n) / f64::from(trials));
            }
        }
    }
    let r = if env.opts.lr <= 0 {
        tracer.random(4)
    } else {
        0.0
    };
    if nd.tran && !nd.tblt {
        if let Some((st, coef, n)) = targets(ctx, env, nd.mcolor * nd.tspec, r) {
            let (mut taken, mut trials) = (0, 0);
            while taken < n && trials < MAXITER * n {
                trials += 1;
                let (phi, d) = lobe(nd, ss, tracer, &mut dim);
                let sdir = nd.prdir + (u * phi.cos() + v * phi.sin()) * d;
                if sdir.dot(ron) >= -FTINY {
                    continue;
                }
                let ray = Ray::new(ctx.point, sdir.normalize());
                col += tracer.trace(&ray, Some(ctx.surface), &st) * coef;
                taken += 1;
            }
        }
    }
    col
}

/// A shadow ray at trans: only the smooth specular transmission passes.
pub(super) fn shadow_trans(mat: &Material, ctx: &ShadeContext, env: &ShadeEnv) -> ShadowPass {
    match setup(mat, ctx, env.opts.st, env.opts.bv) {
        None => ShadowPass::Through {
            factor: Color::ONE,
            dir: ctx.dir,
            state: ctx.state,
        },
        Some(nd) if nd.tran && nd.pure => ShadowPass::Through {
            factor: nd.mcolor * nd.tspec,
            dir: nd.prdir,
            state: ctx.state,
        },
        Some(_) => ShadowPass::Blocked,
    }
}
