//! Load-time checks of surface geometry, on the decoded arguments (what
//! Radiance's face.c, cone.c and srcsupp.c complain about when they set up
//! a surface): a polygon needs three vertices and some area; spheres,
//! cylinders and rings sensible radii; cones and cylinders an axis; rings
//! and sources a direction. Each mistake has one message text.

use super::args::SurfaceArgs;
use super::{PrimType, Primitive, SceneError};
use glam::DVec3;

/// Relative tolerance for two end points to be one point: the intersection
/// routines' `object::REL_EPS`, so no cone the tracer cannot solve passes.
const COINCIDENT: f64 = 1e-13;

/// Check a surface's decoded geometry; errors are
/// [`super::SceneErrorKind::Degenerate`].
pub fn geometry(p: &Primitive, s: &SurfaceArgs) -> Result<(), SceneError> {
    match s {
        SurfaceArgs::Polygon { verts } => polygon(p, verts),
        SurfaceArgs::Sphere { radius, .. } => positive(p, *radius, "radius"),
        SurfaceArgs::Cone { p0, p1, r0, r1 } => {
            if matches!(p.ptype, PrimType::Cylinder | PrimType::Tube) {
                positive(p, *r0, "radius")?;
            } else {
                for r in [*r0, *r1] {
                    if r < 0.0 {
                        return Err(degenerate(p, format!("negative radius {r}")));
                    }
                }
                if *r0 == 0.0 && *r1 == 0.0 {
                    return Err(degenerate(p, "both radii are zero".into()));
                }
            }
            axis(p, *p0, *p1)
        }
        SurfaceArgs::Ring { normal, r0, r1, .. } => {
            let inner = r0.min(*r1);
            if inner < 0.0 {
                return Err(degenerate(p, format!("negative radius {inner}")));
            }
            if r0 == r1 {
                return Err(degenerate(p, "inner and outer radius are equal".into()));
            }
            direction(p, *normal, "normal")
        }
        SurfaceArgs::Source { dir, angle } => {
            direction(p, *dir, "direction")?;
            if *angle < 0.0 {
                return Err(degenerate(p, format!("negative angle {angle}")));
            }
            // A positive angle too small for its half in radians is zero.
            if angle.to_radians() / 2.0 <= 0.0 {
                return Err(degenerate(p, "zero angle".into()));
            }
            Ok(())
        }
    }
}

fn degenerate(p: &Primitive, reason: String) -> SceneError {
    SceneError::degenerate(p, reason)
}

fn positive(p: &Primitive, v: f64, what: &str) -> Result<(), SceneError> {
    if v > 0.0 {
        Ok(())
    } else if v == 0.0 {
        Err(degenerate(p, format!("zero {what}")))
    } else {
        Err(degenerate(p, format!("negative {what} {v}")))
    }
}

/// A vector that cannot be made a unit vector (zero, or so small that its
/// length underflows).
fn direction(p: &Primitive, v: DVec3, what: &str) -> Result<(), SceneError> {
    if v.try_normalize().is_none() {
        return Err(degenerate(p, format!("zero {what} vector")));
    }
    Ok(())
}

/// End points that coincide, relative to their size.
fn axis(p: &Primitive, p0: DVec3, p1: DVec3) -> Result<(), SceneError> {
    let mag = |v: DVec3| v.abs().max_element();
    let length = (p1 - p0).length();
    if length.is_nan() || length <= COINCIDENT * (mag(p0) + mag(p1)) {
        return Err(degenerate(
            p,
            "both ends of the axis are the same point".into(),
        ));
    }
    Ok(())
}

/// Fewer than three vertices, or (relative to its size) no area.
fn polygon(p: &Primitive, verts: &[DVec3]) -> Result<(), SceneError> {
    let n = verts.len();
    if n < 3 {
        return Err(degenerate(p, format!("{n} vertices, at least 3 needed")));
    }
    // Scale into [-1, 1] first so that products cannot overflow.
    let scale = verts
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs().max_element()));
    if scale == 0.0 {
        return Err(degenerate(p, "zero area".into()));
    }
    let v = |k: usize| verts[k % n].to_array().map(|c| c / scale);
    let (mut area, mut extent) = ([0.0f64; 3], 0.0f64);
    let first = v(0);
    for k in 0..n {
        let (a, b) = (v(k), v(k + 1));
        // Newell's method: twice the vector area.
        area[0] += (a[1] - b[1]) * (a[2] + b[2]);
        area[1] += (a[2] - b[2]) * (a[0] + b[0]);
        area[2] += (a[0] - b[0]) * (a[1] + b[1]);
        for c in 0..3 {
            extent = extent.max((a[c] - first[c]).abs());
        }
    }
    let len = area.iter().map(|c| c * c).sum::<f64>().sqrt();
    if len <= 1e-13 * extent * extent || extent == 0.0 {
        return Err(degenerate(p, "zero area".into()));
    }
    Ok(())
}
