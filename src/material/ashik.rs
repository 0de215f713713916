//! ashik2 (Radiance's ashikhmin.c): the Ashikhmin-Shirley anisotropic
//! Phong lobe, its axes given per hit by the orientation vector `ux uy uz`
//! of a function file, with Schlick's Fresnel approximation on the
//! specular colour and a diffuse part weighted by its complement; the
//! lobe is sampled above the `-st` threshold. Opaque, turned toward the
//! ray like the other anisotropic types.

use super::aniso::{any_axes, turned, Orient};
use super::normal::{targets, MAXITER};
use super::{transfer, ShadeContext, ShadeEnv, Tracer, FTINY};
use crate::color::{bright, Color};
use crate::raytrace::Ray;
use glam::DVec3;
use std::f64::consts::PI;

/// The arguments of ashik2.
#[derive(Clone, Debug, PartialEq)]
pub struct Ashik {
    /// The diffuse colour.
    pub color: Color,
    /// The specular colour at normal incidence.
    pub spec: Color,
    pub u_power: f64,
    pub v_power: f64,
    pub orient: Orient,
}

/// Radiance's `ASHIKDAT`: the material evaluated at one hit.
pub(super) struct AshikDat {
    pub mcolor: Color,
    pub scolor: Color,
    pub u: DVec3,
    pub v: DVec3,
    pub u_power: f64,
    pub v_power: f64,
    pub pnorm: DVec3,
    pub pdot: f64,
    pub ron: DVec3,
    pub dir: DVec3,
    pub refl: bool,
    pub rblt: bool,
}

/// Schlick's approximation of the Fresnel factor, less its constant.
fn schlick(cos: f64) -> f64 {
    (1.0 - cos).powi(5)
}

/// Evaluates the material at the hit; `None` if the back is invisible.
pub(super) fn setup(a: &Ashik, ctx: &ShadeContext, st: f64, bv: bool) -> Option<AshikDat> {
    if ctx.rod() < 0.0 && !bv {
        return None;
    }
    let (t, pnorm, pdot) = turned(ctx);
    let pdot = pdot.max(0.001);
    let mut nd = AshikDat {
        mcolor: a.color * ctx.pcol,
        scolor: a.spec,
        u: DVec3::ZERO,
        v: DVec3::ZERO,
        u_power: a.u_power,
        v_power: a.v_power,
        pnorm,
        pdot,
        ron: t.normal,
        dir: ctx.dir,
        refl: false,
        rblt: false,
    };
    let b = bright(nd.scolor);
    if b > FTINY {
        nd.refl = true;
        nd.rblt = st >= b - FTINY;
        let f = schlick(pdot);
        nd.scolor += (Color::ONE - nd.scolor) * f;
    }
    match a.orient.axes(&t, pnorm) {
        Some((u, v)) => (nd.u, nd.v) = (u, v),
        None => {
            (nd.u, nd.v) = any_axes(pnorm);
            let p = 2.0 / (1.0 / (a.u_power + 1e-5) + 1.0 / (a.v_power + 1e-5));
            (nd.u_power, nd.v_power) = (p, p);
        }
    }
    Some(nd)
}

/// Shades ashik2 (Radiance's `m_ashikhmin`).
pub(super) fn shade_ashik<T: Tracer>(
    a: &Ashik,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let Some(nd) = setup(a, ctx, env.opts.st, env.opts.bv) else {
        return transfer(ctx, env, tracer);
    };
    let mut col = Color::ZERO;
    if nd.refl && !nd.rblt {
        col += ashiksamp(&nd, ctx, env, tracer);
    }
    if bright(nd.mcolor) > FTINY {
        let mut c = nd.mcolor;
        if nd.rblt {
            c += nd.scolor;
        }
        col += tracer.ambient(ctx, nd.pnorm, c, 0);
    }
    col + tracer.direct(ctx, col, |ldir, omega| dirashik(&nd, ldir, omega))
}

/// The coefficient of a source of solid angle `omega` in direction `ldir`
/// (Radiance's `dirashik`).
pub(super) fn dirashik(nd: &AshikDat, ldir: DVec3, omega: f64) -> Color {
    let ldot = nd.pnorm.dot(ldir);
    if ldot < 0.0 {
        return Color::ZERO;
    }
    let mut c = nd.mcolor * (ldot * omega / PI * (1.0 - schlick(ldot)));
    if !nd.refl {
        return c;
    }
    let h = (ldir - nd.dir).normalize();
    let e = h.dot(nd.u).powi(2) * nd.u_power + h.dot(nd.v).powi(2) * nd.v_power;
    let hn = nd.pnorm.dot(h);
    let g = hn.powf(e / (1.0 - hn * hn)) * ((nd.u_power + 1.0) * (nd.v_power + 1.0)).sqrt()
        / (8.0 * PI * ldir.dot(h) * ldot.max(nd.pdot));
    if g > FTINY {
        c += nd.scolor * (g * ldot * omega);
    }
    c
}

/// Samples the specular lobe (Radiance's `ashiksamp`): half vectors drawn
/// from the anisotropic Phong distribution, reflected rays below the
/// surface rejected.
fn ashiksamp<T: Tracer>(
    nd: &AshikDat,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let mut col = Color::ZERO;
    let r = if env.opts.lr <= 0 {
        tracer.random(3)
    } else {
        0.0
    };
    let Some((st, coef, n)) = targets(ctx, env, nd.scolor, r) else {
        return col;
    };
    let (su, sv) = ((nd.u_power + 1.0).sqrt(), (nd.v_power + 1.0).sqrt());
    let (mut taken, mut trials, mut dim) = (0, 0, 16);
    while taken < n && trials < MAXITER * n {
        trials += 1;
        let phi = 2.0 * PI * tracer.random(dim);
        let r1 = tracer.random(dim + 1);
        dim += 2;
        let (c, s) = (sv * phi.cos(), su * phi.sin());
        let len = (c * c + s * s).sqrt();
        let (c, s) = (c / len, s / len);
        let cos_t = r1.powf(1.0 / (nd.u_power * c * c + nd.v_power * s * s + 1.0));
        if cos_t <= FTINY {
            continue;
        }
        let sin_t = (1.0 - cos_t * cos_t).sqrt();
        let h = nd.u * (c * sin_t) + nd.v * (s * sin_t) + nd.pnorm * cos_t;
        let sdir = nd.dir - h * (2.0 * h.dot(nd.dir));
        if sdir.dot(nd.ron) <= FTINY {
            continue;
        }
        let ray = Ray::new(ctx.point, sdir.normalize());
        col += tracer.trace(&ray, Some(ctx.surface), &st) * coef;
        taken += 1;
    }
    col
}
