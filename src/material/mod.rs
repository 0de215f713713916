//! Materials and shading (Radiance's m_*.c: normal.c for plastic, metal
//! and trans, m_mirror.c, glass.c, dielectric.c, m_brdf.c for the *func
//! and *data materials and BRTDfunc, m_clip.c for antimatter, and
//! `m_light()` of source.c for light, illum, glow and spotlight), plus
//! the irradiance hack of raytrace.c (`-i`).
//!
//! Shading is generic over a [`Tracer`] (raytrace/), which the renderer
//! implements on top of its BVH; child rays, shadow rays, random numbers,
//! direct light (`tracer.direct`) and ambient light (`tracer.ambient`) go
//! through it, so the hot path is monomorphised and allocates nothing, and
//! this module never imports `source`.
//!
//! Wiring: at load time build a [`MaterialTable`] and each surface's
//! material (`material_of`). A view ray is
//! `tracer.trace(&ray, None, &RayState::primary())`; the renderer's `trace`
//! intersects and shades the hit with [`shade`] (render/trace.rs), its
//! `shadow` walks to the source with [`shadow_pass_at`], and its
//! `random(dim)` draws from the current ray's `RandomKey`, the key of a
//! child being its parent's `child(n)` for the n-th child traced.

mod aniso;
#[cfg(test)]
mod aniso_peer_tests;
#[cfg(test)]
mod aniso_tests;
mod args;
mod ashik;
mod brdf;
mod brdf_args;
#[cfg(test)]
mod brdf_args_tests;
#[cfg(test)]
mod brdf_peer_tests;
#[cfg(test)]
mod brdf_tests;
mod brtdf;
mod chain;
mod glass;
mod light;
mod mirror;
mod normal;
#[cfg(test)]
mod robust_tests;
#[cfg(test)]
mod shading_tests;
mod table;
#[cfg(test)]
mod tests;

pub use aniso::{Aniso, Orient};
pub use ashik::Ashik;
pub use brdf::{BrdfFunc, BrdfFuncs, BrdfKind};
pub use brtdf::BrtdFunc;
pub use chain::{shade_chain, shade_surface, source_pattern, textures};
pub use light::{spot_out, spot_solid_angle};
pub use table::MaterialTable;

use crate::color::Color;
use crate::pattern::FuncLoader;
use crate::raytrace::{
    Ray, RayState, RayType, RenderOptions, ShadeContext, SurfaceHit, Tracer, MAXCLIP,
};
use crate::scene::{PrimIndex, RayPath, SceneDescription, SceneError};
use glam::DVec3;

/// Radiance's `FTINY`.
pub(crate) const FTINY: f64 = 1e-6;

/// A material, with its real arguments as Radiance reads them.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// `plastic`: `5 red green blue specularity roughness`; the specular
    /// highlight is uncoloured.
    Plastic { color: Color, spec: f64, rough: f64 },
    /// `metal`: as plastic, the specular highlight takes the colour.
    Metal { color: Color, spec: f64, rough: f64 },
    /// `trans`: `7 red green blue specularity roughness transmissivity
    /// transmitted_specular`.
    Trans {
        color: Color,
        spec: f64,
        rough: f64,
        trans: f64,
        tspec: f64,
    },
    /// `mirror`: `[1 alternate] 0 3 red green blue`; the alternate material
    /// (`Some(None)` for void) shades rays other than source rays.
    Mirror {
        color: Color,
        alternate: Option<Option<PrimIndex>>,
    },
    /// `glass`: `3 red green blue [refractive_index]`, a thin pane; the
    /// colour is the transmissivity at normal incidence.
    Glass { color: Color, rindex: f64 },
    /// `dielectric`: `5 red green blue refractive_index hartmann`; the
    /// colour is the transmission per unit length inside.
    Dielectric {
        color: Color,
        rindex: f64,
        hartmann: f64,
    },
    /// `light`: `3 red green blue` radiance.
    Light { color: Color },
    /// `illum`: `[1 alternate] 0 3 red green blue`: a source for direct
    /// lighting that looks like its alternate material (or is invisible).
    Illum {
        color: Color,
        alternate: Option<PrimIndex>,
    },
    /// `glow`: `4 red green blue max_radius`: a source only within the
    /// radius (never if it is 0).
    Glow { color: Color, radius: f64 },
    /// `spotlight`: `7 red green blue angle x y z`: a light limited to a
    /// cone of full angle `angle` degrees around `aim` (whose length is the
    /// focal distance behind the surface).
    Spotlight {
        color: Color,
        angle: f64,
        aim: DVec3,
    },
    /// `antimatter`: `N mod1 mod2 ...`: surfaces with these modifiers are
    /// invisible inside it; `shade_with` (the first, unless void) would
    /// shade where the ray exits the clipped object.
    Antimatter {
        modifiers: Vec<PrimIndex>,
        shade_with: Option<PrimIndex>,
    },
    /// `plastic2`: `4+ ux uy uz funcfile [transform] 0 6 red green blue
    /// specularity u_roughness v_roughness`: Ward's anisotropic lobe.
    Plastic2(Box<Aniso>),
    /// `metal2`: as plastic2, the specular highlight takes the colour.
    Metal2(Box<Aniso>),
    /// `trans2`: as plastic2 with `8` reals, `... transmissivity
    /// transmitted_specular` after the roughnesses.
    Trans2(Box<Aniso>),
    /// `ashik2`: `4+ ux uy uz funcfile [transform] 0 8 dred dgrn dblu
    /// sred sgrn sblu u_power v_power`: Ashikhmin-Shirley.
    Ashik2(Box<Ashik>),
    /// `plasfunc`, `metfunc`, `transfunc`, `plasdata`, `metdata`,
    /// `transdata`: a function or data file gives the directional part
    /// toward sources (m_brdf.c's `m_brdf2`).
    BrdfFunc(Box<BrdfFunc>),
    /// `BRTDfunc`: expressions for the mirror and transmitted rays,
    /// functions toward sources (m_brdf.c's `m_brdf`).
    BrtdFunc(Box<BrtdFunc>),
}

impl Material {
    /// Reads primitive `index` of `scene` as a material, with Radiance's
    /// argument layout; `Ok(None)` for primitives that are not materials.
    /// Names in string arguments resolve to the latest modifier of that name
    /// defined before the primitive.
    pub fn from_primitive(
        scene: &SceneDescription,
        index: PrimIndex,
    ) -> Result<Option<Material>, SceneError> {
        let rp = RayPath::default();
        args::parse(scene, index, &mut FuncLoader::new(&rp))
    }

    /// [`Material::from_primitive`], functions and files of the material
    /// (the *func and anisotropic types) set up by `loader`.
    pub fn from_primitive_with(
        scene: &SceneDescription,
        index: PrimIndex,
        loader: &mut FuncLoader,
    ) -> Result<Option<Material>, SceneError> {
        args::parse(scene, index, loader)
    }

    /// True for light, illum, glow and spotlight (Radiance's `islight`).
    pub fn is_light(&self) -> bool {
        matches!(
            self,
            Material::Light { .. }
                | Material::Illum { .. }
                | Material::Glow { .. }
                | Material::Spotlight { .. }
        )
    }

    /// The emitted radiance of a light material.
    pub fn emission(&self) -> Option<Color> {
        match self {
            Material::Light { color }
            | Material::Illum { color, .. }
            | Material::Glow { color, .. }
            | Material::Spotlight { color, .. } => Some(*color),
            _ => None,
        }
    }
}

/// What shading reads besides the hit and the tracer: the materials (for
/// illum and mirror alternates) and the options. Light sources and the
/// ambient cache are the tracer's: a material reaches them through
/// [`Tracer::direct`] and [`Tracer::ambient`].
#[derive(Clone, Copy)]
pub struct ShadeEnv<'a> {
    pub materials: &'a MaterialTable,
    pub opts: &'a RenderOptions,
}

/// Spawns and traces a child ray (Radiance's `rayorigin()` + `rayvalue()`),
/// returning its radiance times its coefficient; zero if the ray is not
/// traced because of `-lr`/`-lw`. `dim` numbers the roulette's draw.
pub(crate) fn child<T: Tracer>(
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
    rt: RayType,
    coef: Color,
    dir: DVec3,
    dim: u32,
) -> Color {
    child_in(ctx, env, tracer, (rt, coef, dir, dim), |_| ())
}

/// As [`child`], with `adjust` changing the child's bookkeeping (its
/// medium or clip set) after it is spawned.
pub(crate) fn child_in<T: Tracer>(
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
    (rt, coef, dir, dim): (RayType, Color, DVec3, u32),
    adjust: impl FnOnce(&mut RayState),
) -> Color {
    let rand = if env.opts.lr <= 0 {
        tracer.random(dim)
    } else {
        0.0
    };
    match ctx.state.spawn(rt, coef, ctx.dist, env.opts, rand) {
        Some((mut state, coef)) => {
            adjust(&mut state);
            let ray = Ray::new(ctx.point, dir);
            tracer.trace(&ray, Some(ctx.surface), &state) * coef
        }
        None => Color::ZERO,
    }
}

/// Radiance's `raytrans()`: the ray goes on unchanged through the surface.
pub fn transfer<T: Tracer>(ctx: &ShadeContext, env: &ShadeEnv, tracer: &mut T) -> Color {
    child(ctx, env, tracer, RayType::TRANS, Color::ONE, ctx.dir, 0)
}

/// The radiance leaving the hit of `ctx` toward the ray's origin, for a
/// surface made of `mat`. The caller checks antimatter first: a surface
/// whose modifier is in `ctx.state.clip` is not shaded but [`transfer`]red.
pub fn shade<T: Tracer>(
    mat: &Material,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let irrad = env.opts.irradiance
        && !ctx
            .state
            .ctype
            .has(RayType(!(RayType::PRIMARY.0 | RayType::TRANS.0)));
    if irrad && !mat.is_light() && !matches!(mat, Material::Antimatter { .. }) {
        return match mat {
            // (rtrace 6.0a passes BRTDfunc too, as it does trans.)
            Material::Trans { .. }
            | Material::Trans2(_)
            | Material::Glass { .. }
            | Material::Dielectric { .. }
            | Material::BrtdFunc(_) => transfer(ctx, env, tracer),
            _ => normal::shade_normal(&normal::LAMBERTIAN, ctx, env, tracer),
        };
    }
    match mat {
        Material::Plastic { .. } | Material::Metal { .. } | Material::Trans { .. } => {
            normal::shade_normal(mat, ctx, env, tracer)
        }
        Material::Mirror { .. } => mirror::shade_mirror(mat, ctx, env, tracer),
        Material::Glass { .. } => glass::shade_glass(mat, ctx, env, tracer),
        Material::Dielectric { .. } => glass::shade_dielectric(mat, ctx, env, tracer),
        Material::Antimatter { .. } => mirror::shade_antimatter(mat, ctx, env, tracer),
        Material::Plastic2(a) | Material::Trans2(a) => {
            aniso::shade_aniso(a, false, ctx, env, tracer)
        }
        Material::Metal2(a) => aniso::shade_aniso(a, true, ctx, env, tracer),
        Material::Ashik2(a) => ashik::shade_ashik(a, ctx, env, tracer),
        Material::BrdfFunc(m) => brdf::shade_brdf(m, ctx, env, tracer),
        Material::BrtdFunc(m) => brtdf::shade_brtd(m, ctx, env, tracer),
        _ => light::shade_light(mat, ctx, env, tracer),
    }
}

/// What a shadow ray does at a surface between it and its source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowPass {
    /// The surface blocks the source.
    Blocked,
    /// The shadow ray goes on from the hit point in direction `dir`, its
    /// transmittance multiplied by `factor`, with the new bookkeeping.
    Through {
        factor: Color,
        dir: DVec3,
        state: RayState,
    },
}

/// How a shadow ray passes the surface of `ctx` made of `mat` (the SHADOW
/// branches of Radiance's material routines): opaque materials block;
/// trans (zero roughness), glass and dielectric transmit; antimatter lets
/// it through (plastic, metal and mirror block it on either side, also
/// under `-bv-`, as rtrace 6.0a does); an illum that is not the
/// aimed-at source passes to its alternate material. The anisotropic
/// types block every shadow ray, trans2 and back faces included (aniso.c
/// and ashikhmin.c answer shadow rays before anything else).
pub fn shadow_pass(mat: &Material, ctx: &ShadeContext, env: &ShadeEnv) -> ShadowPass {
    match mat {
        Material::Trans { .. } => normal::shadow_trans(mat, ctx, env),
        Material::Glass { .. } => glass::shadow_glass(mat, ctx, env),
        Material::Dielectric { .. } => glass::shadow_dielectric(mat, ctx),
        Material::BrtdFunc(m) => brtdf::shadow_brtd(m, ctx),
        Material::Antimatter { modifiers, .. } => ShadowPass::Through {
            factor: Color::ONE,
            dir: ctx.dir,
            state: mirror::clip_state(modifiers, ctx),
        },
        Material::Illum { alternate, .. } => match alternate.and_then(|a| env.materials.get(a)) {
            Some(alt) if !alt.is_light() => shadow_pass(alt, ctx, env),
            Some(_) => ShadowPass::Blocked,
            None => ShadowPass::Through {
                factor: Color::ONE,
                dir: ctx.dir,
                state: ctx.state,
            },
        },
        _ => ShadowPass::Blocked,
    }
}

/// How a shadow ray `ray` in `state` passes its hit `hit` (the shading
/// context there, and [`shadow_pass`] of its material): a surface whose
/// modifier is clipped, or that has no material, lets it through
/// unchanged. The renderer's shadow walk (render/trace.rs) and its shadow
/// cache both decide with this.
#[inline]
pub fn shadow_pass_at(
    env: &ShadeEnv,
    ray: &Ray,
    state: &RayState,
    hit: &SurfaceHit,
) -> (ShadeContext, ShadowPass) {
    let ctx = hit.context(ray, state);
    let clipped = hit.modifier.is_some_and(|m| state.clip.contains(m));
    let clear = ShadowPass::Through {
        factor: Color::ONE,
        dir: ray.dir,
        state: *state,
    };
    if clipped {
        return (ctx, clear);
    }
    let mut c = ctx;
    let pass = chain::shadow_chain(hit.modifier, &mut c, env).unwrap_or(clear);
    (ctx, pass)
}
