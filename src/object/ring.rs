//! Rings (Radiance's `ring`, o_cone.c and cone.c): a flat annulus.
//!
//! Arguments `cx cy cz nx ny nz r0 r1`: centre, normal (the surface's front
//! side), inner and outer radius; the inner radius may be 0 (a disc), and
//! the radii may come in either order, as in Radiance.

use super::{disc_extent, mag, REL_EPS};
use crate::raytrace::Ray;
use glam::DVec3;

/// A ring (annulus) or disc.
#[derive(Clone, Debug, PartialEq)]
pub struct Ring {
    pub center: DVec3,
    /// Unit normal, as given.
    pub normal: DVec3,
    /// Inner radius (may be 0).
    pub r0: f64,
    /// Outer radius, greater than `r0`.
    pub r1: f64,
}

impl Ring {
    /// A ring from `cx cy cz nx ny nz ra rb` as read and checked: the
    /// normal can be made a unit vector, the radii (in either order) are
    /// not negative and differ.
    pub fn new(center: DVec3, normal: DVec3, ra: f64, rb: f64) -> Ring {
        Ring {
            center,
            normal: normal.normalize(),
            r0: ra.min(rb),
            r1: ra.max(rb),
        }
    }

    /// Bounds of the outer circle.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let e = disc_extent(self.normal, self.r1);
        (self.center - e, self.center + e)
    }

    /// Nearest hit in (0, `tmax`). A ray leaving the ring never hits it
    /// again; nor does one starting in its plane.
    #[inline]
    pub fn intersect(&self, ray: &Ray, tmax: f64, leaving: bool) -> Option<f64> {
        if leaving {
            return None;
        }
        let rdot = ray.dir.dot(self.normal);
        if rdot == 0.0 {
            return None;
        }
        let w = self.center - ray.org;
        let dist = w.dot(self.normal);
        if dist.abs() <= REL_EPS * (mag(self.center) + mag(ray.org)) {
            return None;
        }
        let t = dist / rdot;
        if !(t > 0.0 && t < tmax) {
            return None;
        }
        let r2 = (ray.dir * t - w).length_squared();
        (r2 >= self.r0 * self.r0 && r2 <= self.r1 * self.r1).then_some(t)
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{error_text, object, ray_to, tol};
    use crate::raytrace::Ray;
    use glam::DVec3;

    fn ring(c: DVec3, n: DVec3, r0: f64, r1: f64) -> super::super::Object {
        object("ring", &[c.x, c.y, c.z, n.x, n.y, n.z, r0, r1])
    }

    #[test]
    fn hit_hole_and_miss() {
        let r = ring(DVec3::ZERO, DVec3::new(0.0, 0.0, 2.0), 0.5, 1.0);
        let down = |x: f64| Ray::new(DVec3::new(x, 0.0, 3.0), -DVec3::Z);
        assert_eq!(r.intersect(&down(0.75), f64::INFINITY, false), Some(3.0));
        assert_eq!(r.intersect(&down(0.75), 2.0, false), None);
        assert_eq!(r.intersect(&down(0.25), f64::INFINITY, false), None, "hole");
        assert_eq!(r.intersect(&down(1.25), f64::INFINITY, false), None);
        let disc = ring(DVec3::ZERO, DVec3::Z, 0.0, 1.0);
        assert_eq!(disc.intersect(&down(0.0), f64::INFINITY, false), Some(3.0));
        // Parallel to the plane, and in the plane: no hit.
        let flat = Ray::new(DVec3::new(-3.0, 0.0, 0.0), DVec3::X);
        assert_eq!(disc.intersect(&flat, f64::INFINITY, false), None);
    }

    #[test]
    fn grazing_from_behind_and_leaving() {
        let disc = ring(DVec3::ZERO, DVec3::Z, 0.0, 1.0);
        // 1e-6 radians above the plane, from 1e3 away.
        let org = DVec3::new(-1e3, 0.0, 1e-3);
        let ray = ray_to(org, DVec3::new(0.5, 0.0, 0.0));
        let t = disc.intersect(&ray, f64::INFINITY, false).expect("grazing");
        assert!(ray.at(t).distance(DVec3::new(0.5, 0.0, 0.0)) < 1e-9);
        // From the back (below) also hits; the normal stays +z.
        let up = Ray::new(DVec3::new(0.2, 0.0, -1.0), DVec3::Z);
        assert_eq!(disc.intersect(&up, f64::INFINITY, false), Some(1.0));
        assert_eq!(disc.normal_at(DVec3::new(0.2, 0.0, 0.0)), DVec3::Z);
        // Leaving the disc, in any direction: never.
        let back = Ray::new(DVec3::new(0.2, 0.0, 0.0), -DVec3::Z);
        assert_eq!(disc.intersect(&back, f64::INFINITY, true), None);
    }

    #[test]
    fn scales_small_and_far() {
        let n = DVec3::new(1.0, 2.0, -0.5).normalize();
        let (u, _) = n.any_orthonormal_pair();
        for (c, s) in [
            (DVec3::new(1e-3, 1e-3, 0.0), 1e-3),
            (DVec3::new(1e6, 1e6, 1e6), 1.0),
            (DVec3::new(0.0, -1e6, 0.0), 1e-3),
        ] {
            let r = ring(c, n, 0.5 * s, s);
            let target = c + u * 0.7 * s;
            let ray = ray_to(target + n * 3.0 * s, target);
            let t = r.intersect(&ray, f64::INFINITY, false).expect("hit");
            assert!((t - 3.0 * s).abs() <= tol(s, c), "{c}: {t}");
            let inner = c + u * 0.3 * s;
            let ray = ray_to(inner + n * 3.0 * s, inner);
            assert_eq!(r.intersect(&ray, f64::INFINITY, false), None, "hole at {c}");
            // A ray starting in the plane (left from a coplanar surface).
            let along = Ray::new(target, (u - n * 0.5).normalize());
            assert_eq!(r.intersect(&along, f64::INFINITY, false), None);
        }
    }

    #[test]
    fn bad_input() {
        assert_eq!(
            error_text("ring", &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
            "test.rad:7:1: degenerate ring \"x\": zero normal vector"
        );
        assert_eq!(
            error_text("ring", &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
            "test.rad:7:1: degenerate ring \"x\": inner and outer radius are equal"
        );
        assert_eq!(
            error_text("ring", &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 1.0]),
            "test.rad:7:1: degenerate ring \"x\": negative radius -1"
        );
        let swapped = object("ring", &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 1.0]);
        let down = Ray::new(DVec3::new(1.5, 0.0, 1.0), -DVec3::Z);
        assert_eq!(swapped.intersect(&down, f64::INFINITY, false), Some(1.0));
    }
}
