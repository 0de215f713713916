//! Cones, cups, cylinders and tubes (Radiance's o_cone.c and cone.c).
//!
//! `cone`/`cup`: `x0 y0 z0 x1 y1 z1 r0 r1`; `cylinder`/`tube`:
//! `x0 y0 z0 x1 y1 z1 r`. All are open (no end caps), as in Radiance. Cone
//! and cylinder normals point away from the axis, cup and tube normals
//! towards it. The intersection is solved in world space, relative to the
//! first end point, so it keeps its precision far from the origin.

use super::{disc_extent, mag, quadratic, REL_EPS};
use crate::raytrace::Ray;
use glam::DVec3;

/// A truncated cone (a cylinder when both radii are equal).
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    /// The first end point.
    pub p0: DVec3,
    /// Unit axis from the first end point to the second.
    pub axis: DVec3,
    /// Distance between the end points.
    pub length: f64,
    /// Radius at the first end point.
    pub r0: f64,
    /// Radius at the second end point.
    pub r1: f64,
    /// True for a cup or tube: the normal points to the axis.
    pub inward: bool,
    /// Radius change per unit of length along the axis.
    slope: f64,
    /// Length of the side, from rim to rim.
    side: f64,
}

impl Cone {
    /// A cone, cup, cylinder or tube from end points `p0`, `p1` and radii
    /// `r0`, `r1` there (equal for a cylinder or tube), as checked when read:
    /// radii not negative and not both zero, end points apart.
    pub fn new(p0: DVec3, p1: DVec3, r0: f64, r1: f64, inward: bool) -> Cone {
        let d = p1 - p0;
        let length = d.length();
        Cone {
            p0,
            axis: d / length,
            length,
            r0,
            r1,
            inward,
            slope: (r1 - r0) / length,
            side: (length * length + (r1 - r0) * (r1 - r0)).sqrt(),
        }
    }

    /// Bounds: the union of the boxes of the two rim circles.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let p1 = self.p0 + self.axis * self.length;
        let (e0, e1) = (
            disc_extent(self.axis, self.r0),
            disc_extent(self.axis, self.r1),
        );
        ((self.p0 - e0).min(p1 - e1), (self.p0 + e0).max(p1 + e1))
    }

    /// Nearest hit in (0, `tmax`). A ray leaving the cone can only hit it
    /// again at the other root of the quadratic.
    #[inline]
    pub fn intersect(&self, ray: &Ray, tmax: f64, leaving: bool) -> Option<f64> {
        let w = ray.org - self.p0;
        // Height along the axis, radial offset and wanted radius, each as
        // `value + t * rate`.
        let (h0, hd) = (w.dot(self.axis), ray.dir.dot(self.axis));
        let (q0, qd) = (w - self.axis * h0, ray.dir - self.axis * hd);
        let (rad0, radd) = (self.r0 + self.slope * h0, self.slope * hd);
        let a = qd.length_squared() - radd * radd;
        let b = 2.0 * (q0.dot(qd) - rad0 * radd);
        let tol = REL_EPS * (mag(ray.org) + mag(self.p0) + self.length + self.r0.max(self.r1));
        let on_side = |t: f64| {
            let h = h0 + t * hd;
            t > tol && t < tmax && (0.0..=self.length).contains(&h)
        };
        if leaving {
            // The origin is a root; the other is at -b/a.
            if a == 0.0 {
                return None;
            }
            let t = -b / a;
            return on_side(t).then_some(t);
        }
        let c = q0.length_squared() - rad0 * rad0;
        let (t0, t1) = quadratic(a, b, c)?;
        [t0, t1].into_iter().find(|&t| on_side(t))
    }

    /// Unit normal at a point of the side (towards the axis for cup and tube).
    #[inline]
    pub fn normal_at(&self, point: DVec3) -> DVec3 {
        let w = point - self.p0;
        let radial = w - self.axis * w.dot(self.axis);
        let fallback = if self.slope > 0.0 {
            -self.axis
        } else {
            self.axis
        };
        let out = radial.try_normalize().unwrap_or(fallback);
        let n = ((out * self.length - self.axis * (self.r1 - self.r0)) / self.side)
            .normalize_or(fallback);
        if self.inward {
            -n
        } else {
            n
        }
    }
}

#[cfg(test)]
#[path = "cone_tests.rs"]
mod tests;
