//! Rays, ray state and the tracer (Radiance's raytrace.c and ray.h): the
//! `RAY` as a ray ([`Ray`]) plus its bookkeeping ([`RayState`], ray types,
//! the antimatter clip set, `rayorigin()`'s `-lr`/`-lw` limits), the
//! shading options (renderopts.c), the hit a material is shaded at
//! ([`ShadeContext`]), the [`Tracer`] materials trace through, and the ray
//! counters of raytrace.c (`nrays` and friends).
//!
//! This is the bottom of the shading stack: it imports neither `material`
//! nor `source`. The renderer (`render/`) implements [`Tracer`] on its BVH
//! and wires materials, light sources and the ambient cache behind it.

mod options;
mod state;
mod tracer;

pub use options::RenderOptions;
pub use state::{ClipSet, RayState, RayType, MAXCLIP};
pub use tracer::{extinction, ShadeContext, SurfaceHit, Tracer};

use glam::DVec3;

/// A ray: origin and unit direction, in f64 (DESIGN.md section 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub org: DVec3,
    pub dir: DVec3,
}

/// A unit vector perpendicular to `n` (Radiance's `getperpendicular`, in
/// its deterministic form): `n` crossed with the axis it is least along.
pub fn perpendicular(n: DVec3) -> DVec3 {
    let a = n.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        DVec3::X
    } else if a.y <= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    };
    n.cross(axis).normalize()
}

impl Ray {
    #[inline]
    pub fn new(org: DVec3, dir: DVec3) -> Self {
        Ray { org, dir }
    }

    /// The point at distance `t` along the ray.
    #[inline]
    pub fn at(&self, t: f64) -> DVec3 {
        self.org + self.dir * t
    }
}

/// Counts of rays traced and ray/object tests made, per kind (the counters
/// of Radiance's raytrace.c, `nrays` and friends). Each thread keeps its own
/// and they are merged at the end, so the hot path never shares a cache line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct RayCounts {
    /// Rays from the view point through the image.
    pub primary: u64,
    /// Shadow (source test) rays.
    pub shadow: u64,
    /// Specular reflection rays.
    pub specular: u64,
    /// Transmitted (refracted or straight-through) rays.
    pub transmitted: u64,
    /// Indirect (ambient) sample rays.
    pub ambient: u64,
    /// Ray/object intersection tests.
    pub intersections: u64,
    /// View rays whose value was NaN or infinite (written as 0).
    pub nonfinite: u64,
    /// Shadow rays first tested against the blocker the shadow cache
    /// remembered for their source (render/obstruct.rs), and those it
    /// stopped (then never traced through the BVH). Both are in `shadow`.
    #[serde(default)]
    pub shadow_cache_checks: u64,
    #[serde(default)]
    pub shadow_cache_hits: u64,
    /// Shadow rays (in `shadow`) whose source was found blocked, by the
    /// cache or by the full walk.
    #[serde(default)]
    pub shadow_blocked: u64,
    /// Pattern, texture and mixture evaluations that failed (a domain or
    /// range error, NaN or infinity: Radiance's "compute error"); the
    /// hit was then shaded as if the modifier were absent.
    #[serde(default)]
    pub func_errors: u64,
}

impl RayCounts {
    /// Every ray of every kind.
    pub fn total(&self) -> u64 {
        self.primary + self.shadow + self.specular + self.transmitted + self.ambient
    }

    /// Adds another thread's counts to these.
    pub fn merge(&mut self, o: &RayCounts) {
        self.primary += o.primary;
        self.shadow += o.shadow;
        self.specular += o.specular;
        self.transmitted += o.transmitted;
        self.ambient += o.ambient;
        self.intersections += o.intersections;
        self.nonfinite += o.nonfinite;
        self.shadow_cache_checks += o.shadow_cache_checks;
        self.shadow_cache_hits += o.shadow_cache_hits;
        self.shadow_blocked += o.shadow_blocked;
        self.func_errors += o.func_errors;
    }
}

thread_local! {
    static COUNTS: std::cell::Cell<RayCounts> = const { std::cell::Cell::new(RayCounts {
        primary: 0, shadow: 0, specular: 0, transmitted: 0, ambient: 0, intersections: 0, nonfinite: 0,
        shadow_cache_checks: 0, shadow_cache_hits: 0, shadow_blocked: 0, func_errors: 0,
    }) };
}

/// Updates this thread's ray counters.
#[inline]
pub fn count(f: impl FnOnce(&mut RayCounts)) {
    COUNTS.with(|c| {
        let mut v = c.get();
        f(&mut v);
        c.set(v);
    });
}

/// Returns this thread's ray counters and resets them to zero; a worker
/// thread calls it when its work is done and hands the result to whoever
/// merges them.
pub fn take_counts() -> RayCounts {
    COUNTS.with(|c| c.replace(RayCounts::default()))
}

/// This thread's ray counters, left as they are.
pub fn peek_counts() -> RayCounts {
    COUNTS.with(|c| c.get())
}
