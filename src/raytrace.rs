//! Rays and ray counters (Radiance's `RAY` and the counters of raytrace.c).

use glam::DVec3;

/// A ray: origin and unit direction, in f64 (DESIGN.md section 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub org: DVec3,
    pub dir: DVec3,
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
