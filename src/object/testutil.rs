//! Helpers for the surface and BVH tests: primitives built by hand.

use crate::raytrace::Ray;
use crate::scene::{Primitive, Span};
use glam::DVec3;

/// A primitive of type `ptype` named `name` with real arguments `rargs`,
/// as if read from `test.rad` line 7.
pub fn prim(ptype: &str, name: &str, rargs: &[f64]) -> Primitive {
    Primitive {
        modifier: None,
        ptype: ptype.to_string(),
        name: name.to_string(),
        sargs: Vec::new(),
        iargs: Vec::new(),
        rargs: rargs.to_vec(),
        span: Span {
            file: "test.rad".into(),
            line: 7,
            col: 1,
        },
    }
}

/// The error text building `ptype` with `rargs` gives.
pub fn error_text(ptype: &str, rargs: &[f64]) -> String {
    match super::Object::from_primitive(&prim(ptype, "x", rargs)) {
        Ok(o) => panic!("expected an error for {ptype} {rargs:?}, got {o:?}"),
        Err(e) => e.to_string(),
    }
}

/// The surface `ptype` with `rargs`, which must be valid.
pub fn object(ptype: &str, rargs: &[f64]) -> super::Object {
    super::Object::from_primitive(&prim(ptype, "x", rargs))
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
