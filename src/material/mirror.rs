//! Mirror and antimatter (Radiance's m_mirror.c and m_clip.c).
//!
//! Antimatter works through the ray's clip set: a ray crossing the front of
//! an antimatter surface adds its modifiers to the set, crossing its back
//! removes them, and the renderer's tracer passes through (transfers) every
//! surface whose modifier is in the set without shading it. The variant
//! whose first modifier is a material (shading the clipped object's cut
//! face, which needs the whole ray tree in Radiance) shades as void.

use super::{
    child, child_in, transfer, Material, RayState, RayType, ShadeContext, ShadeEnv, Tracer, FTINY,
};
use crate::color::Color;
use crate::scene::PrimIndex;

/// Shades a mirror (Radiance's `m_mirror`): the back is black; with an
/// alternate material, only specular and ambient rays see the mirror
/// (view rays see the alternate).
pub(super) fn shade_mirror<T: Tracer>(
    mat: &Material,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let Material::Mirror { color, alternate } = mat else {
        unreachable!("not a mirror")
    };
    let rod = ctx.rod();
    let sampled = ctx
        .state
        .ctype
        .has(RayType(RayType::AMBIENT.0 | RayType::SPECULAR.0));
    if let Some(alt) = alternate {
        if !(sampled && rod > 0.0) {
            return match alt.and_then(|a| env.materials.get(a)) {
                Some(m) => super::shade(m, ctx, env, tracer),
                None => transfer(ctx, env, tracer),
            };
        }
    }
    if rod < 0.0 {
        return if env.opts.bv {
            Color::ZERO
        } else {
            transfer(ctx, env, tracer)
        };
    }
    let textured = ctx.pert.length_squared() > FTINY * FTINY;
    let (pnorm, pdot) = if textured && !ctx.state.ctype.has(RayType::AMBIENT) {
        ctx.pnormal()
    } else {
        (ctx.normal, rod)
    };
    let dir = (ctx.dir + pnorm * (2.0 * pdot)).normalize();
    child(
        ctx,
        env,
        tracer,
        RayType::REFLECTED,
        *color * ctx.pcol,
        dir,
        1,
    )
}

/// The bookkeeping of a ray that has crossed an antimatter surface.
pub(super) fn clip_state(modifiers: &[PrimIndex], ctx: &ShadeContext) -> RayState {
    let mut st = ctx.state;
    let entering = ctx.rod() > 0.0;
    for &m in modifiers {
        if entering {
            // A full set leaves further modifiers visible (Radiance stops
            // with an internal error instead).
            st.clip.insert(m);
        } else {
            st.clip.remove(m);
        }
    }
    st
}

/// Shades antimatter (Radiance's `m_clip`): the ray goes on with its clip
/// set changed.
pub(super) fn shade_antimatter<T: Tracer>(
    mat: &Material,
    ctx: &ShadeContext,
    env: &ShadeEnv,
    tracer: &mut T,
) -> Color {
    let Material::Antimatter { modifiers, .. } = mat else {
        unreachable!("not antimatter")
    };
    let clip = clip_state(modifiers, ctx).clip;
    let what = (RayType::TRANS, Color::ONE, ctx.dir, 1);
    child_in(ctx, env, tracer, what, |s| s.clip = clip)
}
