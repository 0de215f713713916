//! The shadow cache: Radiance's source obstruction cache (srcobstr.c,
//! compiled under `SHADCACHE`), here purely a speed-up. Each thread
//! remembers, per light source and bin of shadow rays to it, the last
//! opaque surface that stopped one; the next shadow ray of that bin is
//! first tested against that one surface, and only if it does not block is
//! the ray traced through the BVH. A distant source's rays are binned by
//! where their origin lies across its direction, a local source's by their
//! direction, as Radiance bins them (`srcobstructp`).
//!
//! The remembered surface is only a hint: the answer "blocked" is given
//! only when the hint, intersected on its own (with the full test's
//! distance limit and self-hit exclusion), blocks the ray as the full walk
//! would block it there (`shadow_pass_at`), and the source's own surface
//! is not nearer. The full walk then gives 0 too, whatever lies before the
//! blocker: an opaque surface stops it, and every surface it can pass
//! keeps the ray on its line (trans, glass,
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
//! shadow ray toward a virtual source to exclude. Radiance's cache is
//! filled from the source at start-up, shared by the process, and only
//! unpartitioned sources' rays use it; this one starts empty, is per
//! thread (a small direct-mapped table), serves every source, and its
//! contents depend on the order rays were traced in. Only the time and the
//! intersection count do: every answer is the full test's. (One entry per
//! source instead of per bin stopped 73% of the blocked shadow rays of the
//! conference room at `-ab 2`, and tested nearly every ray; bins stop 85%
//! and test half.)

use super::Renderer;
use crate::material::{shadow_pass_at, Material, MaterialTable, ShadeEnv, ShadowPass};
use crate::raytrace::{count, perpendicular, Ray, RayState};
use crate::scene::PrimIndex;
use crate::source::{LightSource, SourceSet};
use glam::DVec3;
use std::cell::RefCell;

/// No surface remembered.
const NONE: u32 = u32::MAX;
/// Slots of a thread's table of blockers by (source, bin): a power of 2
/// (128 KB; a quarter as many stopped 4% fewer rays in the conference room).
const SLOTS: usize = 16384;
/// Bits of a bin number (under 2^13: 4096 distant, 1536 local bins).
const BIN_BITS: u32 = 13;
/// Bins across the scene for a distant source, per side (a power of 2).
const DISTANT_BINS: i64 = 64;
/// Bins per cube face of directions for a local source.
const LOCAL_BINS: f64 = 16.0;

thread_local! {
    /// This thread's remembered blockers (hints, checked before use, see
    /// the module docs): the last one per (source, bin), direct-mapped by
    /// `slot` as `(key, surface)`, so a clash forgets the older; empty
    /// slots have key `u32::MAX`.
    static REMEMBERED: RefCell<Vec<(u32, u32)>> = const { RefCell::new(Vec::new()) };
}

/// Forgets every remembered blocker of this thread, so that what follows
/// (a cost estimate) counts the same intersections whatever ran before.
pub fn forget_blockers() {
    REMEMBERED.with(|r| r.borrow_mut().clear());
}

/// The key of (source, bin); sources past 2^19 share keys, which only
/// makes a hint fail its check.
fn key(source: usize, bin: u32) -> u32 {
    (source as u32) << BIN_BITS | bin
}

fn slot(key: u32) -> usize {
    (key.wrapping_mul(0x9e37_79b1) >> (32 - SLOTS.trailing_zeros())) as usize
}

/// The blocker remembered for source `source` in bin `bin`, or `NONE`.
fn remembered(source: usize, bin: u32) -> u32 {
    let key = key(source, bin);
    REMEMBERED.with(|r| match r.borrow().get(slot(key)) {
        Some(&(k, s)) if k == key => s,
        _ => NONE,
    })
}

/// Remembers `surface` as the last blocker of source `source` in bin `bin`.
pub(super) fn remember(source: usize, bin: u32, surface: u32) {
    let key = key(source, bin);
    REMEMBERED.with(|r| {
        let mut r = r.borrow_mut();
        if r.is_empty() {
            r.resize(SLOTS, (u32::MAX, NONE));
        }
        r[slot(key)] = (key, surface);
    });
}

/// Which surfaces of a scene may be remembered as blockers, and how shadow
/// rays are binned.
#[derive(Clone, Debug, Default)]
pub struct Blockers {
    opaque: Vec<bool>,
    /// Per source: for a distant one, two unit vectors across its
    /// direction (rays are binned by where their origin lies across it).
    frames: Vec<(DVec3, DVec3)>,
    /// Size of a distant source's bin across the scene.
    cell: f64,
}

impl Blockers {
    /// From each surface's (modifier, material), as the renderer keeps
    /// them, the scene's sources and its size.
    pub fn build(
        materials: &MaterialTable,
        prims: usize,
        surface_mods: &[(Option<PrimIndex>, Option<PrimIndex>)],
        sources: &SourceSet,
        scene_size: f64,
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
                opaque
                    && !materials.chain_has_mixture(modifier)
                    && !modifier.is_some_and(|m| clipped.get(m).copied().unwrap_or(true))
            })
            .collect();
        let frames = sources
            .sources
            .iter()
            .map(|s| {
                let e1 = perpendicular(s.sloc);
                (e1, s.sloc.cross(e1).normalize())
            })
            .collect();
        let cell = (scene_size / DISTANT_BINS as f64).max(f64::MIN_POSITIVE);
        Blockers {
            opaque,
            frames,
            cell,
        }
    }

    /// True if `surface` may be remembered.
    #[inline]
    pub fn may_block(&self, surface: u32) -> bool {
        self.opaque.get(surface as usize).copied().unwrap_or(false)
    }

    /// The bin of a shadow ray toward source `src` (number `sn`): where
    /// its origin lies across a distant source's direction, on a grid of
    /// scene-size / 64 wrapped every 64 cells; for a local source, its
    /// direction on a cube of 16 x 16 bins a face (Radiance bins both
    /// kinds of source this way, seen from the source).
    fn bin(&self, sn: usize, src: &LightSource, ray: &Ray) -> u32 {
        if src.is_distant() {
            let (e1, e2) = self.frames.get(sn).copied().unwrap_or_default();
            let cell = |e: DVec3| (ray.org.dot(e) / self.cell).floor() as i64 & (DISTANT_BINS - 1);
            return (cell(e1) * DISTANT_BINS + cell(e2)) as u32;
        }
        let (d, a) = (ray.dir, ray.dir.abs());
        let (axis, m, p, q) = if a.x >= a.y && a.x >= a.z {
            (0, d.x, d.y, d.z)
        } else if a.y >= a.z {
            (1, d.y, d.z, d.x)
        } else {
            (2, d.z, d.x, d.y)
        };
        let face = 2 * axis + u32::from(m < 0.0);
        let n = LOCAL_BINS;
        let at = |c: f64| ((c / m.abs() + 1.0) * 0.5 * n).clamp(0.0, n - 1.0) as u32;
        (face * n as u32 + at(p)) * n as u32 + at(q)
    }
}

impl Renderer {
    /// The bin of shadow ray `ray` toward source `sn`, for
    /// [`Renderer::cached_blocker_stops`] and [`Renderer::remember_blocker`].
    pub(super) fn shadow_bin(&self, sn: usize, ray: &Ray) -> u32 {
        match self.sources.sources.get(sn) {
            Some(src) => self.blockers.bin(sn, src, ray),
            None => 0,
        }
    }

    /// True if the surface this thread remembers for source `sn` and `bin`
    /// stops the shadow ray `ray` (leaving `leaving`, the source `tmax`
    /// away), which the full walk would then stop too.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn cached_blocker_stops(
        &self,
        env: &ShadeEnv,
        ray: &Ray,
        leaving: Option<u32>,
        tmax: f64,
        state: &RayState,
        (sn, bin): (usize, u32),
    ) -> bool {
        let Some(src) = self.sources.sources.get(sn) else {
            return false;
        };
        let o = remembered(sn, bin);
        if o == src.surface || !self.blockers.may_block(o) {
            return false;
        }
        // Surface `o` alone must stop the ray as the walk would at it, with
        // no part of the source in front.
        let surfaces = &self.geometry.surfaces;
        let mut tests = 1;
        let stops = 'test: {
            // The same limit as the walk's first intersection.
            let lim = tmax * (1.0 - 1e-9);
            let Some(t) = surfaces[o as usize]
                .object
                .intersect(ray, lim, leaving == Some(o))
            else {
                break 'test false;
            };
            // Radiance's srcblocked: a local source in front of the blocker
            // is seen (distant sources are not surfaces of the BVH).
            if let Some(s) = surfaces.get(src.surface as usize) {
                tests += 1;
                if s.object
                    .intersect(ray, t, leaving == Some(src.surface))
                    .is_some()
                {
                    break 'test false;
                }
            }
            let hit = self.surface_hit(self.geometry.hit(ray, o, t));
            shadow_pass_at(env, ray, state, &hit).1 == ShadowPass::Blocked
        };
        count(|c| {
            c.intersections += tests;
            c.shadow_cache_checks += 1;
            c.shadow_cache_hits += u64::from(stops);
        });
        stops
    }

    /// After the full walk of a shadow ray to source `sn` in `bin` gave 0
    /// with `last` the last surface it met: remembers it if it may block.
    pub(super) fn remember_blocker(&self, (sn, bin): (usize, u32), last: u32) {
        if self.blockers.may_block(last) {
            remember(sn, bin, last);
        }
    }
}
