//! A modifier's functions (Radiance's func.c: `getfunc`, `setfunc` and
//! `chanvalue`): the expressions among its string arguments, compiled
//! with its function file and rayinit.cal; the transform at the end of
//! its string arguments; and the ray variables an evaluation sees, in the
//! modifier's own coordinates.

use super::states;
use crate::cal::{Compiled, Host, RayVar, State};
use crate::raytrace::count;
use crate::raytrace::ShadeContext;
use crate::scene::xf::Xf;
use glam::DVec3;
use std::sync::Arc;

/// Radiance's `FHUGE`: the distance of a ray that hit nothing.
const FHUGE: f64 = 1e10;

/// The compiled functions of one modifier.
#[derive(Clone, Debug)]
pub struct FuncMod {
    /// Roots: the expressions of the string arguments, in order, then one
    /// call per function named by the data types (see `calls`).
    pub code: Arc<Compiled>,
    /// The loader that made it and the slot of this modifier's
    /// evaluation state in each thread's table (states.rs).
    pub table: u64,
    pub slot: usize,
    /// World to function coordinates (Radiance's `bxp`), scale positive.
    pub bxp: Xf,
    /// Function to world coordinates (Radiance's `fxp`), for textures.
    pub fxp: Xf,
    /// The primitive's real arguments (`arg(n)`).
    pub args: Arc<[f64]>,
    /// Defined-function slots called with interpolated data values, and
    /// how many arguments each takes (1, or 3 for colour data).
    pub calls: Vec<(u32, usize)>,
}

/// Extra variables set by the *func materials (Radiance's m_brdf.c sets
/// `NxP`, `RdotP` and `CrP` before evaluating), and the prisms' `DxA`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Extra {
    pub pnorm: DVec3,
    pub pdot: f64,
    pub pcol: [f64; 3],
    pub adir: DVec3,
}

/// The ray variables of one evaluation: the hit, seen through the
/// modifier's transform.
pub struct FuncHost<'a> {
    pub ctx: &'a ShadeContext,
    pub f: &'a FuncMod,
    pub extra: Option<&'a Extra>,
}

impl FuncHost<'_> {
    /// Column `n` of the world-to-function matrix applied to `v`, without
    /// translation, divided by the scale (directions and normals).
    #[inline]
    fn dir(&self, v: DVec3, n: usize) -> f64 {
        let m = &self.f.bxp.m;
        (v.x * m[0][n] + v.y * m[1][n] + v.z * m[2][n]) / self.f.bxp.sca
    }

    #[inline]
    fn point(&self, n: usize) -> f64 {
        if self.ctx.dist >= FHUGE * 0.99 {
            return 0.0;
        }
        let (p, m) = (self.ctx.point, &self.f.bxp.m);
        p.x * m[0][n] + p.y * m[1][n] + p.z * m[2][n] + m[3][n]
    }

    #[inline]
    fn dist(d: f64) -> f64 {
        if d.is_finite() {
            d
        } else {
            FHUGE
        }
    }
}

impl Host for FuncHost<'_> {
    fn ray(&self, v: RayVar) -> f64 {
        use RayVar as V;
        let c = self.ctx;
        let x = &self.f.bxp;
        let extra = || self.extra.copied().unwrap_or_default();
        match v {
            V::Dx => self.dir(c.dir, 0),
            V::Dy => self.dir(c.dir, 1),
            V::Dz => self.dir(c.dir, 2),
            V::Nx => self.dir(c.normal, 0),
            V::Ny => self.dir(c.normal, 1),
            V::Nz => self.dir(c.normal, 2),
            V::Px => self.point(0),
            V::Py => self.point(1),
            V::Pz => self.point(2),
            V::T => Self::dist(c.state.dist0 + Self::dist(c.dist)) * x.sca,
            V::Ts => Self::dist(c.dist) * x.sca,
            V::Rdot => c.rod().clamp(-1.0, 1.0),
            V::S => x.sca,
            V::Tx => x.m[3][0],
            V::Ty => x.m[3][1],
            V::Tz => x.m[3][2],
            V::Ix => x.m[0][0] / x.sca,
            V::Iy => x.m[0][1] / x.sca,
            V::Iz => x.m[0][2] / x.sca,
            V::Jx => x.m[1][0] / x.sca,
            V::Jy => x.m[1][1] / x.sca,
            V::Jz => x.m[1][2] / x.sca,
            V::Kx => x.m[2][0] / x.sca,
            V::Ky => x.m[2][1] / x.sca,
            V::Kz => x.m[2][2] / x.sca,
            V::Lu | V::Lv => 0.0,
            V::NxP => self.dir(extra().pnorm, 0),
            V::NyP => self.dir(extra().pnorm, 1),
            V::NzP => self.dir(extra().pnorm, 2),
            V::RdotP => extra().pdot,
            V::CrP => extra().pcol[0],
            V::CgP => extra().pcol[1],
            V::CbP => extra().pcol[2],
            V::DxA => self.dir(extra().adir, 0),
            V::DyA => self.dir(extra().adir, 1),
            V::DzA => self.dir(extra().adir, 2),
        }
    }

    fn arg(&self, n: usize) -> Option<f64> {
        n.checked_sub(1).and_then(|i| self.f.args.get(i)).copied()
    }

    fn nargs(&self) -> usize {
        self.f.args.len()
    }
}

/// The inverse of a transform (Radiance's `invxf`), its scale positive.
pub fn inverse(x: &Xf) -> Xf {
    let m = glam::DMat4::from_cols_array_2d(&x.m).inverse();
    Xf {
        m: m.to_cols_array_2d(),
        sca: 1.0 / x.sca.abs(),
    }
}

/// `v` through the linear part of `x` (Radiance's `multv3`).
pub fn apply_vector(x: &Xf, v: DVec3) -> DVec3 {
    DVec3::from(x.vector(v.into()))
}

impl FuncMod {
    /// Runs `f` on this thread's state for this modifier, for a new ray:
    /// its errors and warnings cleared. `None` (and a count) if the
    /// evaluation warned, failed or gave a non-finite value.
    fn run<R>(&self, f: impl FnOnce(&mut State) -> R, finite: impl Fn(&R) -> bool) -> Option<R> {
        let out = states::with_state(self.table, self.slot, &self.code, |st| {
            st.next_ray();
            st.error = None;
            let warnings = st.warnings;
            let v = f(st);
            let ok = st.warnings == warnings && st.error.is_none() && finite(&v);
            if let Some(e) = st.error.take() {
                super::note_error(e.message);
            }
            ok.then_some(v)
        });
        if out.is_none() {
            count(|c| c.func_errors += 1);
        }
        out
    }

    /// The first `N` root expressions at the hit of `ctx`, or `None` if
    /// one failed (Radiance's "compute error").
    pub fn eval<const N: usize>(
        &self,
        ctx: &ShadeContext,
        extra: Option<&Extra>,
    ) -> Option<[f64; N]> {
        let host = FuncHost {
            ctx,
            f: self,
            extra,
        };
        self.run(
            |st| std::array::from_fn(|i| self.code.eval(i, st, &host)),
            |v: &[f64; N]| v.iter().all(|x| x.is_finite()),
        )
    }

    /// The first `out.len()` root expressions into `out`; false if one
    /// failed.
    pub fn eval_into(&self, out: &mut [f64], ctx: &ShadeContext, extra: Option<&Extra>) -> bool {
        let host = FuncHost {
            ctx,
            f: self,
            extra,
        };
        self.run(
            |st| {
                for (i, v) in out.iter_mut().enumerate() {
                    *v = self.code.eval(i, st, &host);
                }
                out.iter().all(|x| x.is_finite())
            },
            |ok| *ok,
        )
        .is_some()
    }

    /// Called function `k` of [`FuncMod::calls`] at `args`, at the hit of
    /// `ctx` (the data types' `func`, the BRDF materials' functions).
    pub fn call(
        &self,
        k: usize,
        args: &[f64],
        ctx: &ShadeContext,
        extra: Option<&Extra>,
    ) -> Option<f64> {
        let host = FuncHost {
            ctx,
            f: self,
            extra,
        };
        let (slot, _) = self.calls[k];
        self.run(
            |st| self.code.call(slot, args, st, &host),
            |v| v.is_finite(),
        )
    }
}
