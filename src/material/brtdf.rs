//! `BRTDfunc`, the most general of the function materials (Radiance's
//! `m_brdf` of m_brdf.c): expressions give the coefficients of the
//! mirror reflection and the straight-through transmission it traces,
//! colours give its diffuse reflection (front and back apart) and
//! transmission, and three named functions its directional part toward
//! sources ([`super::brdf::dirbrdf`]). Shadow rays pass it, scaled by the
//! transmission expressions.

use super::brdf::{call, dirbrdf, extra, source_args, BrdfDat, BrdfFuncs, Spec};
use super::{child, ShadeContext, ShadeEnv, ShadowPass, Tracer, FTINY};
use crate::color::{bright, Color};
use crate::raytrace::RayType;
use glam::DVec3;

/// `BRTDfunc`: `10+ rrefl grefl brefl rtrns gtrns btrns rbrtd gbrtd bbrtd
/// funcfile transform 0 9+ rfdif gfdif bfdif rbdif gbdif bbdif rtdif
/// gtdif btdif A10 ..`.
#[derive(Clone, Debug, PartialEq)]
pub struct BrtdFunc {
    /// Diffuse reflectance of the front and of the back, and diffuse
    /// transmittance.
    pub front: Color,
    pub back: Color,
    pub tdiff: Color,
    /// Roots: the mirror reflection's expressions `rrefl grefl brefl`;
    /// calls: the distinct directional functions, of 4 arguments.
    pub refl: BrdfFuncs,
    /// Roots: the transmission's expressions `rtrns gtrns btrns`.
    pub trns: BrdfFuncs,
    /// The call of `refl` giving each channel's directional part; `None`
    /// for `0`.
    pub brtd: [Option<usize>; 3],
    /// Whether the sources are lit although both diffuse parts are zero
    /// (Radiance: `rbrtd` does not begin with `0`).
    pub directional: bool,
}

impl BrtdFunc {
    /// `m_brdf`'s set-up at the hit (the modifiers' colour and normal
    /// perturbation applied): the perturbed normal turned toward the ray;
    /// the functions see the hit itself.
    fn dat(&self, ctx: &ShadeContext) -> BrdfDat<'_> {
        let rod = ctx.rod();
        let hastexture = ctx.pert.length_squared() > FTINY * FTINY;
        let (mut pnorm, mut pdot) = if hastexture {
            ctx.pnormal()
        } else {
            (ctx.normal, rod)
        };
        if rod < 0.0 {
            pnorm = -pnorm;
            pdot = -pdot;
        }
        let mcolor = ctx.pcol;
        let rdiff = if rod > 0.0 { self.front } else { self.back };
        BrdfDat {
            spec: Spec::Brtd(self),
            fctx: *ctx,
            extra: extra(pnorm, pdot, mcolor),
            mcolor,
            rdiff: rdiff * mcolor,
            tdiff: self.tdiff * mcolor,
            rspec: 1.0,
            trans: 0.5,
            tspec: 1.0,
            pnorm,
            pdot,
        }
    }

    /// The directional functions toward a source (the colour `dirbrdf`
    /// scales), `None` on a compute error.
    pub(super) fn directional(&self, nd: &BrdfDat, ldir: DVec3, omega: f64) -> Option<Color> {
        let f = &self.refl.f;
        let lddx = source_args(f, ldir, omega);
        let mut v = [0.0; 3];
        for i in 0..3 {
            v[i] = match self.brtd[i] {
                None => 0.0,
                Some(k) => match (0..i).find(|&j| self.brtd[j] == Some(k)) {
                    Some(j) => v[j],
                    None => call(f, k, &lddx, nd)?,
                },
            };
        }
        Some(Color::from(v))
    }
}

/// The transmission expressions at the hit, `None` on a compute error.
fn transmission(m: &BrtdFunc, nd: &BrdfDat) -> Option<Color> {
    let [r, g, b] = m.trns.f.eval::<3>(&nd.fctx, Some(&nd.extra))?;
    Some(Color::new(r, g, b))
}

/// Shades BRTDfunc (Radiance's `m_brdf`): the transmitted ray (bent by
/// the perturbation), the mirror ray, ambient light on both sides by the
/// diffuse colours, and the sources through [`dirbrdf`].
pub(super) fn shade_brtd<T: Tracer>(
    m: &BrtdFunc,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let nd = m.dat(ctx);
    let mut col = Color::ZERO;
    if let Some(coef) = transmission(m, &nd) {
        let hastexture = ctx.pert.length_squared() > FTINY * FTINY;
        let plain = RayType(RayType::SHADOW.0 | RayType::AMBIENT.0);
        let mut dir = ctx.dir;
        if hastexture && !ctx.state.ctype.has(plain) {
            let pert = if ctx.rod() < 0.0 { -ctx.pert } else { ctx.pert };
            let bent = ctx.dir - pert;
            if bent.length_squared() > 0.0 {
                dir = bent.normalize();
            }
        }
        col += child(ctx, env, tracer, RayType::TRANS, coef, dir, 1);
    }
    if let Some([r, g, b]) = m.refl.f.eval::<3>(&nd.fctx, Some(&nd.extra)) {
        let dir = (ctx.dir + nd.pnorm * (2.0 * nd.pdot)).normalize();
        let coef = Color::new(r, g, b);
        col += child(ctx, env, tracer, RayType::REFLECTED, coef, dir, 2);
    }
    let hasrefl = bright(nd.rdiff) > FTINY;
    let hastrans = bright(nd.tdiff) > FTINY;
    if hasrefl {
        col += tracer.ambient(ctx, nd.pnorm, nd.rdiff, 0);
    }
    if hastrans {
        col += tracer.ambient(ctx, -nd.pnorm, nd.tdiff, 1);
    }
    if hasrefl || hastrans || m.directional {
        col += tracer.direct(ctx, col, |ldir, omega| dirbrdf(&nd, ldir, omega));
    }
    col
}

/// A shadow ray at BRTDfunc goes straight on, scaled by the transmission
/// expressions; it is stopped if they fail or none is positive.
pub(super) fn shadow_brtd(m: &BrtdFunc, ctx: &ShadeContext) -> ShadowPass {
    match transmission(m, &m.dat(ctx)) {
        Some(factor) if factor.max_element() > 0.0 => ShadowPass::Through {
            factor,
            dir: ctx.dir,
            state: ctx.state,
        },
        _ => ShadowPass::Blocked,
    }
}
