//! Load-time checks of surface geometry (what Radiance's face.c and cone.c
//! complain about when they set up a surface): a polygon needs three
//! vertices and some area; spheres, cylinders and rings need sensible radii;
//! cones and cylinders an axis; rings and sources a direction.

use super::{Primitive, SceneError, SceneErrorKind as K};

/// Check a surface's geometry. Errors are [`K::Degenerate`], or
/// [`K::BadArguments`] when the real arguments do not fit the type at all;
/// types that are not surfaces pass.
pub fn check_geometry(p: &Primitive) -> Result<(), SceneError> {
    let r = &p.rargs;
    let need = |n: usize| {
        if r.len() == n {
            Ok(())
        } else {
            Err(bad(p, format!("expected {n} reals, found {}", r.len())))
        }
    };
    match p.ptype.as_str() {
        "polygon" => polygon(p),
        "sphere" | "bubble" => {
            need(4)?;
            positive(p, r[3], "radius")
        }
        "cylinder" | "tube" => {
            need(7)?;
            positive(p, r[6], "radius")?;
            axis(p, &r[0..3], &r[3..6])
        }
        "cone" | "cup" => {
            need(8)?;
            if r[6] < 0.0 || r[7] < 0.0 {
                return Err(degenerate(p, "negative radius".into()));
            }
            if r[6] == 0.0 && r[7] == 0.0 {
                return Err(degenerate(p, "both radii are zero".into()));
            }
            axis(p, &r[0..3], &r[3..6])
        }
        "ring" => {
            need(8)?;
            if r[6] < 0.0 || r[7] < 0.0 {
                return Err(degenerate(p, "negative radius".into()));
            }
            if r[6] == r[7] {
                return Err(degenerate(p, "inner and outer radius are equal".into()));
            }
            direction(p, &r[3..6], "normal")
        }
        "source" => {
            need(4)?;
            direction(p, &r[0..3], "direction")?;
            positive(p, r[3], "angle")
        }
        _ => Ok(()),
    }
}

fn degenerate(p: &Primitive, reason: String) -> SceneError {
    SceneError::new(
        p.span.clone(),
        K::Degenerate {
            ptype: p.ptype.clone(),
            name: p.name.clone(),
            reason,
        },
    )
}

fn bad(p: &Primitive, reason: String) -> SceneError {
    SceneError::new(
        p.span.clone(),
        K::BadArguments {
            ptype: p.ptype.clone(),
            name: p.name.clone(),
            reason,
        },
    )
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

fn direction(p: &Primitive, v: &[f64], what: &str) -> Result<(), SceneError> {
    if v.iter().all(|c| *c == 0.0) {
        return Err(degenerate(p, format!("zero {what} vector")));
    }
    Ok(())
}

fn axis(p: &Primitive, p0: &[f64], p1: &[f64]) -> Result<(), SceneError> {
    if p0 == p1 {
        return Err(degenerate(
            p,
            "both ends of the axis are the same point".into(),
        ));
    }
    Ok(())
}

/// Fewer than three vertices, or (relative to its size) no area.
fn polygon(p: &Primitive) -> Result<(), SceneError> {
    let r = &p.rargs;
    if r.len() % 3 != 0 {
        return Err(bad(
            p,
            format!("{} reals is not a whole number of vertices", r.len()),
        ));
    }
    let n = r.len() / 3;
    if n < 3 {
        return Err(degenerate(p, format!("{n} vertices, at least 3 needed")));
    }
    // Scale into [-1, 1] first so that products cannot overflow.
    let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return Err(degenerate(p, "zero area".into()));
    }
    let v = |k: usize| {
        let o = 3 * (k % n);
        [r[o] / scale, r[o + 1] / scale, r[o + 2] / scale]
    };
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
