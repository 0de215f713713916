//! Spheres and bubbles (Radiance's `sphere` and `bubble`, sphere.c).
//!
//! Arguments `cx cy cz r`. A sphere's normal points out, a bubble's in; the
//! intersection is the same.

use super::{mag, REL_EPS};
use crate::raytrace::Ray;
use glam::DVec3;

/// A sphere (`inward == false`) or bubble (`inward == true`).
#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    pub center: DVec3,
    pub radius: f64,
    /// True for a bubble: the normal points to the centre.
    pub inward: bool,
}

impl Sphere {
    /// A sphere or bubble of a positive `radius` (checked when read).
    pub fn new(center: DVec3, radius: f64, inward: bool) -> Sphere {
        Sphere {
            center,
            radius,
            inward,
        }
    }

    /// Bounds: the cube around the sphere.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        (self.center - self.radius, self.center + self.radius)
    }

    /// Nearest hit in (0, `tmax`). A ray leaving the sphere can only hit it
    /// again at the far end of its chord (a ray inside a glass ball).
    #[inline]
    pub fn intersect(&self, ray: &Ray, tmax: f64, leaving: bool) -> Option<f64> {
        let w = ray.org - self.center;
        let a = ray.dir.length_squared();
        let b = w.dot(ray.dir);
        let tol = REL_EPS * (mag(ray.org) + mag(self.center) + self.radius);
        if leaving {
            // The origin is a root; the other is at -2b/a.
            let t = -2.0 * b / a;
            return (t > tol && t < tmax).then_some(t);
        }
        // The squared distance from the centre to the line, computed from
        // the perpendicular itself to avoid cancellation.
        let perp = w - ray.dir * (b / a);
        let disc = a * (self.radius * self.radius - perp.length_squared());
        if disc < 0.0 {
            return None;
        }
        let q = -(b + disc.sqrt().copysign(b));
        let c = w.length_squared() - self.radius * self.radius;
        let (t0, t1) = if q == 0.0 {
            (0.0, 0.0)
        } else {
            let (x, y) = (q / a, c / q);
            (x.min(y), x.max(y))
        };
        [t0, t1]
            .into_iter()
            .find(|&t| t > tol)
            .filter(|&t| t < tmax)
    }

    /// Unit normal at a point of the sphere (inward for a bubble).
    #[inline]
    pub fn normal_at(&self, point: DVec3) -> DVec3 {
        let n = (point - self.center).normalize_or(DVec3::Z);
        if self.inward {
            -n
        } else {
            n
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{error_text, object, prim, ray_to, tol};
    use super::super::Object;
    use crate::raytrace::Ray;
    use glam::DVec3;

    fn sphere(c: DVec3, r: f64) -> Object {
        object("sphere", &[c.x, c.y, c.z, r])
    }

    #[test]
    fn hit_and_miss() {
        let s = sphere(DVec3::ZERO, 1.0);
        let r = Ray::new(DVec3::new(0.0, 0.0, 5.0), -DVec3::Z);
        assert_eq!(s.intersect(&r, f64::INFINITY, false), Some(4.0));
        assert_eq!(s.intersect(&r, 3.9, false), None, "beyond tmax");
        let miss = Ray::new(DVec3::new(1.01, 0.0, 5.0), -DVec3::Z);
        assert_eq!(s.intersect(&miss, f64::INFINITY, false), None);
        let away = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::Z);
        assert_eq!(s.intersect(&away, f64::INFINITY, false), None);
    }

    #[test]
    fn grazing_hit() {
        let s = sphere(DVec3::ZERO, 1.0);
        // Passes 1e-6 inside the silhouette: hits near z = 0.
        let r = Ray::new(DVec3::new(1.0 - 1e-6, 0.0, 5.0), -DVec3::Z);
        let t = s.intersect(&r, f64::INFINITY, false).expect("grazing hit");
        let expect = 5.0 - (1.0f64 - (1.0 - 1e-6f64).powi(2)).sqrt();
        assert!((t - expect).abs() < 1e-12, "{t} vs {expect}");
    }

    #[test]
    fn from_inside_and_leaving() {
        let s = sphere(DVec3::new(1.0, 2.0, 3.0), 2.0);
        let r = Ray::new(DVec3::new(1.0, 2.0, 3.0), DVec3::X);
        assert_eq!(s.intersect(&r, f64::INFINITY, false), Some(2.0));
        // Enter, then leave from the entry point: the far side, chord 4.
        let r = Ray::new(DVec3::new(-5.0, 2.0, 3.0), DVec3::X);
        let t = s.intersect(&r, f64::INFINITY, false).unwrap();
        let inside = Ray::new(r.at(t), DVec3::X);
        let t2 = s.intersect(&inside, f64::INFINITY, true).unwrap();
        assert!((t2 - 4.0).abs() < 1e-12);
        // Leaving outwards: no hit.
        let out = Ray::new(r.at(t), -DVec3::X);
        assert_eq!(s.intersect(&out, f64::INFINITY, true), None);
    }

    #[test]
    fn scales_small_and_far() {
        for (c, r) in [
            (DVec3::new(1e-3, -2e-3, 0.5e-3), 1e-3),
            (DVec3::new(1e6, 1e6, -1e6), 1.0),
            (DVec3::new(1e6, 0.0, 0.0), 1e-3),
        ] {
            let s = sphere(c, r);
            let org = c + DVec3::new(0.3, 0.2, 5.0) * r;
            let ray = ray_to(org, c + DVec3::new(0.3, 0.2, 0.0) * r);
            let t = s.intersect(&ray, f64::INFINITY, false).expect("hit");
            let expect = (5.0 - (1.0f64 - 0.13).sqrt()) * r;
            assert!((t - expect).abs() <= tol(r, c), "{c} {r}: {t} vs {expect}");
            let p = ray.at(t);
            assert!(((p - c).length() - r).abs() <= tol(r, c));
            // Leave outwards in many directions: never a re-hit.
            let n = s.normal_at(p);
            for k in 0..50 {
                let a = k as f64 * 0.7;
                let d = (n + DVec3::new(a.cos(), a.sin(), (2.0 * a).cos()) * 0.99).normalize();
                if d.dot(n) > 0.0 {
                    let leave = Ray::new(p, d);
                    assert_eq!(s.intersect(&leave, f64::INFINITY, true), None, "{c} {d}");
                }
            }
        }
    }

    #[test]
    fn normals() {
        let p = DVec3::new(0.0, 3.0, 0.0);
        let s = sphere(DVec3::new(0.0, 1.0, 0.0), 2.0);
        assert_eq!(s.normal_at(p), DVec3::Y);
        let b = object("bubble", &[0.0, 1.0, 0.0, 2.0]);
        assert_eq!(b.normal_at(p), -DVec3::Y);
        assert_eq!(
            b.intersect(&Ray::new(DVec3::ZERO, DVec3::Y), 9.0, false),
            Some(3.0)
        );
    }

    #[test]
    fn bad_input() {
        assert_eq!(
            error_text("sphere", &[0.0, 0.0, 0.0, 0.0]),
            "test.rad:7:1: degenerate sphere \"x\": zero radius"
        );
        assert_eq!(
            error_text("bubble", &[0.0, 0.0, 0.0, -1.5]),
            "test.rad:7:1: degenerate bubble \"x\": negative radius -1.5"
        );
        assert_eq!(
            error_text("sphere", &[0.0, 0.0, 1.0]),
            "test.rad:7:1: wrong number of reals for sphere \"x\": found 3, expected 4"
        );
        assert_eq!(
            error_text("sphere", &[0.0, f64::NAN, 1.0, 1.0]),
            "test.rad:7:1: bad arguments for sphere \"x\": real argument 2 is not a finite number"
        );
        assert!(Object::from_primitive(&prim("plastic", "p", &[0.5; 5]))
            .unwrap()
            .is_none());
    }
}
