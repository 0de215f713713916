//! Surfaces: polygon, sphere and bubble, cone, cup, cylinder and tube, ring,
//! and the distant `source` (Radiance's o_face.c, face.c, sphere.c,
//! o_cone.c, cone.c and the source part of srcsupp.c).
//!
//! Every surface is built once from its [`Primitive`]'s decoded arguments
//! ([`SurfaceArgs`], checked when the scene was read, so bad input is a
//! [`SceneError`], never a panic), then intersected in f64. Self-hits are avoided without any
//! absolute epsilon (DESIGN.md section 2): the caller says whether the ray
//! starts on the surface (`leaving`), a planar surface being left is never
//! hit again, a curved one only at its far side, and the only tolerance is
//! [`REL_EPS`] times the magnitude of the numbers involved.

mod cone;
mod face;
mod ring;
mod source;
mod sphere;

pub use cone::Cone;
pub use face::Face;
pub use ring::Ring;
pub use source::DistantSource;
pub use sphere::Sphere;

use crate::raytrace::Ray;
use crate::scene::{PrimType, Primitive, SceneError, SurfaceArgs};
use glam::DVec3;

/// Relative tolerance of the intersection routines: a distance smaller than
/// `REL_EPS` times the size of the coordinates it was computed from is
/// rounding noise (about 450 units of f64 rounding), not geometry.
pub const REL_EPS: f64 = 1e-13;

/// One surface of the scene: a closed set, matched in the hot path.
#[derive(Clone, Debug, PartialEq)]
pub enum Object {
    /// `polygon`.
    Face(Face),
    /// `sphere` or `bubble`.
    Sphere(Sphere),
    /// `cone`, `cup`, `cylinder` or `tube`.
    Cone(Cone),
    /// `ring`.
    Ring(Ring),
}

impl Object {
    /// Builds the surface a primitive describes, from its decoded
    /// arguments ([`Primitive::surface`]). `Ok(None)` for types that are not
    /// surfaces (materials, ...) and for `source`, which is a
    /// [`DistantSource`] and not in the BVH.
    pub fn from_primitive(p: &Primitive) -> Result<Option<Object>, SceneError> {
        let object = match p.surface() {
            Some(SurfaceArgs::Polygon { verts }) => Object::Face(Face::new(p, verts)?),
            Some(&SurfaceArgs::Sphere { center, radius }) => {
                let inward = p.ptype == PrimType::Bubble;
                Object::Sphere(Sphere::new(center, radius, inward))
            }
            Some(&SurfaceArgs::Cone { p0, p1, r0, r1 }) => {
                let inward = matches!(p.ptype, PrimType::Cup | PrimType::Tube);
                Object::Cone(Cone::new(p0, p1, r0, r1, inward))
            }
            Some(&SurfaceArgs::Ring {
                center,
                normal,
                r0,
                r1,
            }) => Object::Ring(Ring::new(center, normal, r0, r1)),
            Some(SurfaceArgs::Source { .. }) | None => return Ok(None),
        };
        Ok(Some(object))
    }

    /// Axis-aligned bounds (min, max), in f64; they contain the surface.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        match self {
            Object::Face(f) => f.bounds(),
            Object::Sphere(s) => s.bounds(),
            Object::Cone(c) => c.bounds(),
            Object::Ring(r) => r.bounds(),
        }
    }

    /// The nearest intersection distance in (0, `tmax`), if any.
    /// `leaving` says the ray starts on this surface.
    #[inline]
    pub fn intersect(&self, ray: &Ray, tmax: f64, leaving: bool) -> Option<f64> {
        match self {
            Object::Face(f) => f.intersect(ray, tmax, leaving),
            Object::Sphere(s) => s.intersect(ray, tmax, leaving),
            Object::Cone(c) => c.intersect(ray, tmax, leaving),
            Object::Ring(r) => r.intersect(ray, tmax, leaving),
        }
    }

    /// Unit surface normal at a point on the surface, oriented as Radiance
    /// orients it: outward for sphere, cone and cylinder, inward for bubble,
    /// cup and tube, by vertex order for a polygon, by the given normal for
    /// a ring.
    #[inline]
    pub fn normal_at(&self, point: DVec3) -> DVec3 {
        match self {
            Object::Face(f) => f.normal,
            Object::Sphere(s) => s.normal_at(point),
            Object::Cone(c) => c.normal_at(point),
            Object::Ring(r) => r.normal,
        }
    }
}

/// The largest absolute coordinate of `v`: the scale rounding works at.
#[inline]
pub(crate) fn mag(v: DVec3) -> f64 {
    v.abs().max_element()
}

/// Half-extents of a disc of radius `r` with unit normal `n`, per axis.
#[inline]
pub(crate) fn disc_extent(n: DVec3, r: f64) -> DVec3 {
    (DVec3::ONE - n * n).max(DVec3::ZERO).sqrt() * r
}

/// The roots of `a t² + b t + c = 0`, ascending, computed without
/// cancellation; `None` when there is no real root or no equation.
#[inline]
pub(crate) fn quadratic(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    if a == 0.0 {
        if b == 0.0 {
            return None;
        }
        let t = -c / b;
        return Some((t, t));
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (q / a, c / q);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// Helpers for the surface and BVH tests: primitives built by hand.
#[cfg(test)]
pub(crate) mod testutil {
    use crate::raytrace::Ray;
    use crate::scene::{PrimType, Primitive, SceneError, Span};
    use glam::DVec3;

    /// A primitive of type `ptype` named `name` with real arguments `rargs`,
    /// as if read from `test.rad` line 7, or the error decoding it gives.
    pub fn try_prim(ptype: &str, name: &str, rargs: &[f64]) -> Result<Primitive, SceneError> {
        let t = PrimType::from_name(ptype).expect("a Radiance type");
        let span = Span {
            file: "test.rad".into(),
            line: 7,
            col: 1,
        };
        Primitive::new(None, t, name, vec![], vec![], rargs.to_vec(), span)
    }

    /// [`try_prim`] for arguments that must be valid.
    pub fn prim(ptype: &str, name: &str, rargs: &[f64]) -> Primitive {
        try_prim(ptype, name, rargs).expect("valid primitive")
    }

    /// The error text reading and building `ptype` with `rargs` gives.
    pub fn error_text(ptype: &str, rargs: &[f64]) -> String {
        let built =
            try_prim(ptype, "x", rargs).and_then(|p| crate::object::Object::from_primitive(&p));
        match built {
            Ok(o) => panic!("expected an error for {ptype} {rargs:?}, got {o:?}"),
            Err(e) => e.to_string(),
        }
    }

    /// The surface `ptype` with `rargs`, which must be valid.
    pub fn object(ptype: &str, rargs: &[f64]) -> crate::object::Object {
        crate::object::Object::from_primitive(&prim(ptype, "x", rargs))
            .expect("valid primitive")
            .expect("a surface")
    }

    /// A ray from `org` towards `to`.
    pub fn ray_to(org: DVec3, to: DVec3) -> Ray {
        Ray::new(org, (to - org).normalize())
    }

    /// Points of a polygon as the flat argument list.
    pub fn flat(points: &[[f64; 3]]) -> Vec<f64> {
        points.iter().flatten().copied().collect()
    }

    /// `points` scaled by `s` and moved by `offset`.
    pub fn placed(points: &[[f64; 3]], s: f64, offset: DVec3) -> Vec<f64> {
        points
            .iter()
            .flat_map(|p| (DVec3::from_array(*p) * s + offset).to_array())
            .collect()
    }

    /// Tolerance of a distance of size about `scale` computed near `at`: a
    /// billionth of the size, plus a few f64 units of the coordinates.
    pub fn tol(scale: f64, at: DVec3) -> f64 {
        1e-9 * scale + 4e-16 * at.abs().max_element()
    }
}
