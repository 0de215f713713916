//! Polygons (Radiance's `polygon`, o_face.c and face.c).
//!
//! A polygon is a list of vertices, the last joined to the first. Its normal
//! follows the right-hand rule of the vertex order (seen from the front, the
//! vertices run counter-clockwise), as Radiance computes it: the sum of the
//! fan of cross products from the first vertex. Any vertex count and concave
//! outlines are allowed; holes are cut by a seam, two coincident edges that
//! run to the hole and back, which the crossing count below cancels out.
//!
//! Two deliberate differences from Radiance, both about scale: the outline
//! is taken relative to the polygon's centre (Radiance's edge tolerance is
//! relative to the coordinates, so it grows far from 0), and nearly
//! parallel rays are not rejected by an absolute FTINY on the cosine.

use super::{mag, REL_EPS};
use crate::raytrace::Ray;
use crate::scene::{Primitive, SceneError};
use glam::{DVec2, DVec3};

/// Radiance's FTINY: the relative tolerance its `inface` test uses to call a
/// point on an edge.
const FTINY: f64 = 1e-6;

/// Allowed distance of a vertex from the plane, relative to the polygon's
/// size, before a "non-planar vertex" warning (Radiance's VERTEPS).
const VERTEPS: f64 = 1e-5;

/// A planar polygon with its plane and 2D outline precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// Unit normal, by the right-hand rule of the vertex order.
    pub normal: DVec3,
    /// The plane is `normal . x == offset`.
    pub offset: f64,
    /// Area of the polygon.
    pub area: f64,
    /// The dominant axis of the normal: the outline is projected along it.
    ax: usize,
    /// Origin of the 2D outline, in projected coordinates. The outline is
    /// kept relative to it, so that `inface`'s relative edge tolerance is
    /// relative to the polygon's size rather than to its distance from 0.
    origin: DVec2,
    /// The vertices projected along `ax`, minus `origin`.
    outline: Vec<DVec2>,
    lo: DVec3,
    hi: DVec3,
}

/// Radiance's relative equality test (FRELEQ).
#[inline]
fn freleq(a: f64, b: f64) -> bool {
    (a - b).abs() <= FTINY * 0.5 * (a.abs() + b.abs())
}

impl Face {
    /// Builds polygon `p` from its decoded vertices (at least three, as
    /// checked when read). The plane is computed here, so a polygon whose
    /// normal cannot be computed from them is still "zero area".
    pub fn new(p: &Primitive, verts: &[DVec3]) -> Result<Face, SceneError> {
        let mut verts = verts.to_vec();
        let (lo, hi) = verts
            .iter()
            .fold((verts[0], verts[0]), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
        let size = (hi - lo).length();
        let scale = mag(lo).max(mag(hi));
        // A closing vertex equal to the first is dropped, as Radiance does.
        if verts.len() > 3 && verts[0].distance(verts[verts.len() - 1]) <= REL_EPS * scale {
            verts.pop();
        }
        let mut sum = DVec3::ZERO;
        for i in 2..verts.len() {
            sum += (verts[i - 1] - verts[0]).cross(verts[i] - verts[0]);
        }
        let twice_area = sum.length();
        if twice_area.is_nan() || twice_area <= 1e-12 * size * size {
            return Err(SceneError::degenerate(p, "zero area"));
        }
        let normal = sum / twice_area;
        let offset = verts.iter().map(|v| normal.dot(*v)).sum::<f64>() / verts.len() as f64;
        let off_plane = verts
            .iter()
            .map(|v| (normal.dot(*v) - offset).abs())
            .fold(0.0, f64::max);
        if off_plane > VERTEPS * size {
            tracing::warn!("{}: polygon \"{}\": non-planar vertex", p.span, p.name);
        }
        let ax = dominant_axis(normal);
        let (xi, yi) = projection(ax);
        let (lo, hi) = plane_bounds(&verts, normal, offset, ax, lo, hi);
        let origin = DVec2::new(0.5 * (lo[xi] + hi[xi]), 0.5 * (lo[yi] + hi[yi]));
        let outline = verts
            .iter()
            .map(|v| DVec2::new(v[xi], v[yi]) - origin)
            .collect();
        Ok(Face {
            normal,
            offset,
            area: 0.5 * twice_area,
            ax,
            origin,
            outline,
            lo,
            hi,
        })
    }

    /// Bounds of the vertices.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        (self.lo, self.hi)
    }

    /// Nearest hit in (0, `tmax`). A ray leaving the polygon never hits it
    /// again (it is planar); a ray starting in its plane (within rounding)
    /// does not hit it either.
    #[inline]
    pub fn intersect(&self, ray: &Ray, tmax: f64, leaving: bool) -> Option<f64> {
        if leaving {
            return None;
        }
        let rdot = ray.dir.dot(self.normal);
        if rdot == 0.0 {
            return None;
        }
        let dist = self.offset - self.normal.dot(ray.org);
        if dist.abs() <= REL_EPS * (self.offset.abs() + mag(ray.org)) {
            return None;
        }
        let t = dist / rdot;
        if !(t > 0.0 && t < tmax) {
            return None;
        }
        self.contains(ray.at(t)).then_some(t)
    }

    /// Whether a point of the plane lies inside the polygon: Radiance's
    /// `inface` crossing count along +x in the dominant projection, with
    /// points on an edge counted as inside.
    pub fn contains(&self, p: DVec3) -> bool {
        let (xi, yi) = projection(self.ax);
        let x = p[xi] - self.origin.x;
        let y = p[yi] - self.origin.y;
        let mut crossings = 0u32;
        let mut p0 = self.outline[self.outline.len() - 1];
        for &p1 in &self.outline {
            if (p0.y > y) != (p1.y > y) {
                let right = (p0.x > x) as u32 + (p1.x > x) as u32;
                if right == 2 {
                    crossings += 1;
                } else if right == 1 {
                    let prod_a = (p0.y - y) * (p1.x - x);
                    let prod_b = (p0.x - x) * (p1.y - y);
                    if freleq(prod_a, prod_b) {
                        return true;
                    }
                    crossings += ((p1.y > p0.y) != (prod_a > prod_b)) as u32;
                } else if freleq(p0.x, x) && freleq(p1.x, x) {
                    return true;
                }
            } else if freleq(p0.y, y) && freleq(p1.y, y) && ((p0.x > x) != (p1.x > x)) {
                return true;
            }
            p0 = p1;
        }
        crossings & 1 == 1
    }
}

/// Bounds of the points the polygon can be hit at: hits lie in the plane,
/// inside the outline projected along `ax`, so for a non-planar polygon they
/// can lie outside the vertices' bounds; the vertices moved along `ax` into
/// the plane bound them. Padded for points `contains` calls on an edge.
fn plane_bounds(
    verts: &[DVec3],
    normal: DVec3,
    offset: f64,
    ax: usize,
    lo: DVec3,
    hi: DVec3,
) -> (DVec3, DVec3) {
    let (mut lo, mut hi) = (lo, hi);
    for v in verts {
        let mut w = *v;
        w[ax] += (offset - normal.dot(*v)) / normal[ax];
        (lo, hi) = (lo.min(w), hi.max(w));
    }
    let pad = 4.0 * FTINY * (hi - lo).length();
    (lo - pad, hi + pad)
}

/// The axis of the normal's largest component, with Radiance's tie rule.
fn dominant_axis(n: DVec3) -> usize {
    let mut ax = usize::from(n.y.abs() > n.x.abs());
    if n.z.abs() > n[ax].abs() {
        ax = 2;
    }
    ax
}

/// The two axes kept when projecting along `ax`, in Radiance's order.
fn projection(ax: usize) -> (usize, usize) {
    let xi = (ax + 1) % 3;
    (xi, (xi + 1) % 3)
}

#[cfg(test)]
#[path = "face_tests.rs"]
mod tests;
