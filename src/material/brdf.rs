//! The materials whose directional part toward light sources is a
//! function or a data file (Radiance's m_brdf.c): `plasfunc`, `metfunc`,
//! `transfunc`, `plasdata`, `metdata` and `transdata` (its `m_brdf2`),
//! shaded here, and `BRTDfunc` (its `m_brdf`, in brtdf.rs); both share
//! the source coefficient [`dirbrdf`] and the variables the functions see
//! besides the ray's (`NxP NyP NzP RdotP CrP CgP CbP`, [`Extra`]).
//!
//! The six `m_brdf2` types trace no reflected or transmitted ray: their
//! non-diffuse part is the function's, toward sources only, and ambient
//! light takes the colour times the reflected (or transmitted) fraction.
//! A back face is shaded as the front (the surface is turned toward the
//! ray) unless `-bv-` makes it invisible. Shadow rays are stopped (they
//! are opaque in Radiance), so nothing here passes one.

use super::brtdf::BrtdFunc;
use super::{transfer, ShadeContext, ShadeEnv, Tracer, FTINY};
use crate::color::{bright, Color};
use crate::data::{DataArray, MAXDDIM};
use crate::pattern::{Extra, FuncMod};
use glam::DVec3;
use std::f64::consts::PI;
use std::sync::Arc;

/// Which of `m_brdf2`'s materials: how its function's value is coloured
/// (metal's reflection and trans's transmission take the material's
/// colour) and whether it transmits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BrdfKind {
    Plastic,
    Metal,
    Trans,
}

/// A material's compiled functions (Radiance's `MFUNC`) and, for the
/// *data types, its data file (`DATARRAY`). Two are equal when they are
/// the same set-up (the same evaluation slot of the same loader).
#[derive(Clone, Debug)]
pub struct BrdfFuncs {
    pub f: FuncMod,
    pub data: Option<Arc<DataArray>>,
}

impl PartialEq for BrdfFuncs {
    fn eq(&self, other: &Self) -> bool {
        self.f.table == other.f.table && self.f.slot == other.f.slot
    }
}

/// `plasfunc`/`metfunc`: `2+ func funcfile transform 0 4+ red green blue
/// spec A5 ..`; `transfunc`: the same with `6+ red green blue rspec trans
/// tspec A7 ..`; `plasdata`/`metdata`/`transdata`: `4+ func datafile
/// funcfile v0 .. transform` with the reals of the matching *func type.
#[derive(Clone, Debug, PartialEq)]
pub struct BrdfFunc {
    pub kind: BrdfKind,
    pub color: Color,
    pub spec: f64,
    /// Transmissivity and transmitted specular fraction (0 unless trans).
    pub trans: f64,
    pub tspec: f64,
    /// Call 0 is `func`: of the source direction and solid angle (4
    /// arguments), or for the data types of the data value first (5).
    /// Calls 1 to `nd` are the data types' coordinate functions `v0 ..`.
    pub funcs: BrdfFuncs,
}

/// What gives the non-diffuse part toward a source.
#[derive(Clone, Copy)]
pub(super) enum Spec<'a> {
    Func(&'a BrdfFunc),
    Brtd(&'a BrtdFunc),
}

/// Radiance's `BRDFDAT`: the material evaluated at one hit.
pub(super) struct BrdfDat<'a> {
    pub spec: Spec<'a>,
    /// The hit as the functions see it (turned toward the ray by
    /// `m_brdf2`, as Radiance's `flipsurface`).
    pub fctx: ShadeContext,
    pub extra: Extra,
    pub mcolor: Color,
    pub rdiff: Color,
    pub tdiff: Color,
    pub rspec: f64,
    pub trans: f64,
    pub tspec: f64,
    /// The perturbed normal turned toward the ray, and its cosine.
    pub pnorm: DVec3,
    pub pdot: f64,
}

/// The variables `setbrdfunc` sets: the perturbed normal, its cosine
/// (clipped to [-1, 1]) and the material colour.
pub(super) fn extra(pnorm: DVec3, pdot: f64, mcolor: Color) -> Extra {
    Extra {
        pnorm,
        pdot: pdot.clamp(-1.0, 1.0),
        pcol: mcolor.to_array(),
        adir: DVec3::ZERO,
    }
}

impl<'a> BrdfDat<'a> {
    /// `m_brdf2`'s set-up: the hit turned toward the ray, the normal
    /// perturbed, the colour times the patterns', diffuse parts split off.
    pub(super) fn new(m: &'a BrdfFunc, ctx: &ShadeContext) -> Self {
        let mut fctx = *ctx;
        if ctx.rod() < 0.0 {
            fctx.normal = -ctx.normal;
            fctx.pert = -ctx.pert;
            fctx.back = false;
        }
        let (pnorm, pdot) = fctx.pnormal();
        let mcolor = m.color * ctx.pcol;
        let (trans, tspec) = match m.kind {
            BrdfKind::Trans => {
                let t = m.trans * (1.0 - m.spec);
                (t, t * m.tspec)
            }
            _ => (0.0, 0.0),
        };
        BrdfDat {
            spec: Spec::Func(m),
            fctx,
            extra: extra(pnorm, pdot, mcolor),
            mcolor,
            rdiff: mcolor * (1.0 - trans - m.spec),
            tdiff: mcolor * (trans - tspec),
            rspec: m.spec,
            trans,
            tspec,
            pnorm,
            pdot,
        }
    }
}

/// Shades plasfunc, metfunc, transfunc, plasdata, metdata or transdata
/// (Radiance's `m_brdf2`): ambient light over both sides by the
/// reflected and transmitted fractions, and the sources through
/// [`dirbrdf`].
pub(super) fn shade_brdf<T: Tracer>(
    m: &BrdfFunc,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    if ctx.rod() < 0.0 && !env.opts.bv {
        return transfer(ctx, env, tracer);
    }
    let nd = BrdfDat::new(m, ctx);
    let mut col = Color::ZERO;
    if nd.trans < 1.0 - FTINY {
        col += tracer.ambient(ctx, nd.pnorm, nd.mcolor * (1.0 - nd.trans), 0);
    }
    if nd.trans > FTINY {
        col += tracer.ambient(ctx, -nd.pnorm, nd.mcolor * nd.trans, 1);
    }
    col + tracer.direct(ctx, col, |ldir, omega| dirbrdf(&nd, ldir, omega))
}

/// The coefficient of a source of solid angle `omega` in unit direction
/// `ldir` (Radiance's `dirbrdf`): the diffuse part on the source's side,
/// plus the function's value times the specular (or transmitted
/// specular) fraction. A function that fails (a domain error) leaves
/// only the diffuse part.
pub(super) fn dirbrdf(nd: &BrdfDat, ldir: DVec3, omega: f64) -> Color {
    let ldot = nd.pnorm.dot(ldir);
    if ldot.abs() <= FTINY {
        return Color::ZERO;
    }
    let wrong_side = if ldot < 0.0 {
        nd.trans <= FTINY
    } else {
        nd.trans >= 1.0 - FTINY
    };
    if wrong_side {
        return Color::ZERO;
    }
    let (diffuse, specular) = if ldot > 0.0 {
        (nd.rdiff, nd.rspec)
    } else {
        (nd.tdiff, nd.tspec)
    };
    let c = diffuse * (ldot.abs() * omega / PI);
    if specular <= FTINY {
        return c;
    }
    let Some((mut v, size)) = spec_value(nd, ldir, omega) else {
        return c;
    };
    if size <= FTINY {
        return c;
    }
    // Metal tints its reflection, transfunc and transdata their
    // transmission; BRTDfunc's functions give their own colour.
    let tinted = match nd.spec {
        Spec::Func(m) if ldot > 0.0 => m.kind == BrdfKind::Metal,
        Spec::Func(m) => m.kind == BrdfKind::Trans,
        Spec::Brtd(_) => false,
    };
    if tinted {
        v *= nd.mcolor;
    }
    c + v * (ldot.abs() * omega * specular)
}

/// The source direction in the functions' coordinates, and the solid
/// angle: the arguments of every function `dirbrdf` calls.
pub(super) fn source_args(f: &FuncMod, ldir: DVec3, omega: f64) -> [f64; 4] {
    let l = DVec3::from(f.bxp.vector(ldir.to_array())) / f.bxp.sca;
    [l.x, l.y, l.z, omega]
}

/// Call `k` of `f` with the first arguments it takes of `args`.
pub(super) fn call(f: &FuncMod, k: usize, args: &[f64], nd: &BrdfDat) -> Option<f64> {
    let n = f.calls[k].1.min(args.len());
    f.call(k, &args[..n], &nd.fctx, Some(&nd.extra))
}

/// The functions' value toward a source and its size (the value itself,
/// or the brightness of BRTDfunc's colour); `None` on a compute error.
fn spec_value(nd: &BrdfDat, ldir: DVec3, omega: f64) -> Option<(Color, f64)> {
    match nd.spec {
        Spec::Brtd(m) => m.directional(nd, ldir, omega).map(|c| (c, bright(c))),
        Spec::Func(m) => {
            let BrdfFuncs { f, data } = &m.funcs;
            let lddx = source_args(f, ldir, omega);
            let v = match data {
                None => call(f, 0, &lddx, nd)?,
                Some(d) => {
                    let mut pt = [0.0; MAXDDIM];
                    for (i, x) in pt.iter_mut().enumerate().take(d.nd()) {
                        *x = call(f, 1 + i, &lddx, nd)?;
                    }
                    let mut vldx = [0.0; 5];
                    vldx[0] = d.value(&pt[..d.nd()]);
                    vldx[1..].copy_from_slice(&lddx);
                    call(f, 0, &vldx, nd)?
                }
            };
            Some((Color::splat(v), v))
        }
    }
}
