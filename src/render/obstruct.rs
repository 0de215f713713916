//! The shadow cache: Radiance's source obstruction cache (srcobstr.c,
//! compiled under `SHADCACHE`), here purely a speed-up. Each thread
//! remembers, per light source, the last opaque surface that stopped a
//! shadow ray to that source; the next shadow ray to it is first tested
//! against that one surface, and only if it does not block is the ray
//! traced through the BVH.
//!
//! The remembered surface is only a hint: the answer "blocked" is given
//! only when the hint, intersected on its own (with the full test's
//! distance limit and self-hit exclusion), blocks the ray as the full walk
//! would block it there (`shadow_pass_at`), and the source's own surface
//! is not nearer. The full walk then gives 0 too, whatever lies before the
//! blocker: an opaque surface stops it, and every surface it can pass
//! keeps the ray on its line (trans, glass, back faces under `-bv-`,
//! illums, clipped or material-less surfaces) and, since the blocker's
//! modifier is in no antimatter's list, cannot make it passable. So:
//! - only surfaces whose material is opaque for shadow rays are
//!   remembered (Radiance's `isopaque`: plastic, metal, light, glow,
//!   spotlight; never trans, glass, dielectric, mirror, illum, antimatter);
//! - never one whose modifier an antimatter clips (Radiance's
//!   `antimodlist`);
//! - no surface at all in a scene with a dielectric, which bends shadow
//!   rays off the line the blocker was tested on.
//!
//! Mirrors are not virtual sources here (see `source`), so there is no
//! shadow ray toward a virtual source to exclude. Radiance keeps one cache
//! per source binned by direction, filled from the source at start-up and
//! shared by the process; this one is per thread, one entry per source,
//! and its contents depend on the order rays were traced in. Only the time
//! and the intersection count do: every answer is the full test's.

use super::Renderer;
use crate::material::{shadow_pass_at, Material, MaterialTable, RayState, ShadeEnv, ShadowPass};
use crate::raytrace::{count, Ray};
use crate::scene::PrimIndex;
use std::cell::RefCell;

/// No surface remembered for a source.
const NONE: u32 = u32::MAX;

thread_local! {
    /// Per source: the surface that last stopped a shadow ray to it on
    /// this thread (a hint, checked before use, see the module docs).
    static LAST: RefCell<Vec<u32>> = const { RefCell::new(Vec::new()) };
}

/// Forgets every remembered blocker of this thread, so that what follows
/// (a cost estimate) counts the same intersections whatever ran before.
pub fn forget_blockers() {
    LAST.with(|l| l.borrow_mut().clear());
}

fn remembered(source: usize) -> u32 {
    LAST.with(|l| l.borrow().get(source).copied().unwrap_or(NONE))
}

fn remember(source: usize, surface: u32) {
    LAST.with(|l| {
        let mut l = l.borrow_mut();
        if l.len() <= source {
            l.resize(source + 1, NONE);
        }
        l[source] = surface;
    });
}

/// Which surfaces of a scene may be remembered as blockers.
#[derive(Clone, Debug, Default)]
pub struct Blockers {
    opaque: Vec<bool>,
}

impl Blockers {
    /// From each surface's (modifier, material), as the renderer keeps them.
    pub fn build(
        materials: &MaterialTable,
        prims: usize,
        surface_mods: &[(Option<PrimIndex>, Option<PrimIndex>)],
    ) -> Blockers {
        let all = (0..prims).filter_map(|i| materials.get(i));
        let mut clipped = vec![false; prims];
        for m in all.clone() {
            match m {
                Material::Dielectric { .. } => return Blockers::default(),
                Material::Antimatter { modifiers, .. } => {
                    for &c in modifiers {
                        if let Some(f) = clipped.get_mut(c) {
                            *f = true;
                        }
                    }
                }
                _ => {}
            }
        }
        let opaque = surface_mods
            .iter()
            .map(|&(modifier, material)| {
                let opaque = material.and_then(|m| materials.get(m)).is_some_and(|m| {
                    matches!(
                        m,
                        Material::Plastic { .. }
                            | Material::Metal { .. }
                            | Material::Light { .. }
                            | Material::Glow { .. }
                            | Material::Spotlight { .. }
                    )
                });
                opaque && !modifier.is_some_and(|m| clipped.get(m).copied().unwrap_or(true))
            })
            .collect();
        Blockers { opaque }
    }

    /// True if `surface` may be remembered.
    #[inline]
    pub fn may_block(&self, surface: u32) -> bool {
        self.opaque.get(surface as usize).copied().unwrap_or(false)
    }
}

impl Renderer {
    /// True if the surface this thread remembers for source `sn` stops the
    /// shadow ray `ray` (leaving `leaving`, the source `tmax` away), which
    /// the full walk would then stop too.
    pub(super) fn cached_blocker_stops(
        &self,
        env: &ShadeEnv,
        ray: &Ray,
        leaving: Option<u32>,
        tmax: f64,
        state: &RayState,
        sn: usize,
    ) -> bool {
        let o = remembered(sn);
        if !self.blockers.may_block(o) {
            return false;
        }
        let Some(src) = self.sources.sources.get(sn) else {
            return false;
        };
        if o == src.surface {
            return false;
        }
        let surfaces = &self.geometry.surfaces;
        // The same limit as the walk's first intersection.
        let lim = tmax * (1.0 - 1e-9);
        let mut tests = 1;
        let stops = (|| {
            let t = surfaces[o as usize]
                .object
                .intersect(ray, lim, leaving == Some(o))?;
            // Radiance's srcblocked: a local source in front of the blocker
            // is seen (distant sources are not surfaces of the BVH).
            if let Some(s) = surfaces.get(src.surface as usize) {
                tests += 1;
                if s.object
                    .intersect(ray, t, leaving == Some(src.surface))
                    .is_some()
                {
                    return None;
                }
            }
            let hit = self.surface_hit(self.geometry.hit(ray, o, t));
            let (_, pass) = shadow_pass_at(env, ray, state, &hit);
            (pass == ShadowPass::Blocked).then_some(())
        })()
        .is_some();
        count(|c| {
            c.intersections += tests;
            c.shadow_cache_checks += 1;
            c.shadow_cache_hits += u64::from(stops);
        });
        stops
    }

    /// After the full walk of a shadow ray to source `sn` gave 0 with
    /// `last` the last surface it met: remembers it if it may block.
    pub(super) fn remember_blocker(&self, sn: usize, last: u32) {
        if self.blockers.may_block(last) && remembered(sn) != last {
            remember(sn, last);
        }
    }
}
