//! Setting up each kind of source from its primitive's decoded arguments
//! (Radiance's srcsupp.c: `ssetsrc`, `sphsetsrc`, `fsetsrc`, `rsetsrc`,
//! `makespot`), and the ray-to-source intersection used to aim samples
//! (srcvalue's test that a sample really reaches the source).

use super::{LightSource, SourceShape, Spot};
use crate::material::Material;
use crate::raytrace::perpendicular;
use crate::scene::{PrimIndex, PrimType, SceneDescription, SceneError, SurfaceArgs};
use glam::DVec3;
use std::f64::consts::PI;

const FTINY: f64 = 1e-6;

fn bad(scene: &SceneDescription, prim: PrimIndex, reason: &str) -> SceneError {
    SceneError::bad_arguments(&scene.primitives[prim], reason)
}

/// Radiance's `setflatss`: a square of area `ss2` about the normal.
fn flat_ss(snorm: DVec3, ss2: f64) -> [DVec3; 3] {
    let u = perpendicular(snorm) * (0.5 * ss2.sqrt());
    [u, snorm.cross(u), DVec3::ZERO]
}

/// A light source for surface `prim` with light material `mat`, or `None`
/// if the material is no source here (not a light, black, or a glow of
/// radius 0 on a local surface).
pub(super) fn make_source(
    scene: &SceneDescription,
    surface: u32,
    prim: PrimIndex,
    material: PrimIndex,
    mat: &Material,
) -> Result<Option<LightSource>, SceneError> {
    let Some(emission) = mat.emission() else {
        return Ok(None);
    };
    if emission.max_element() <= FTINY {
        return Ok(None);
    }
    let p = &scene.primitives[prim];
    let mut src = LightSource {
        surface,
        prim,
        material,
        shape: SourceShape::Distant,
        sloc: DVec3::ZERO,
        snorm: DVec3::ZERO,
        ss: [DVec3::ZERO; 3],
        ss2: 0.0,
        srad: 0.0,
        emission,
        prox: None,
        spot: None,
        skip: false,
        illum: matches!(mat, Material::Illum { .. }),
        patterned: false,
    };
    let glow = match *mat {
        Material::Glow { radius, .. } => Some(radius),
        _ => None,
    };
    if p.ptype != PrimType::Source && glow.is_some_and(|g| g <= FTINY) {
        return Ok(None);
    }
    // The decoded arguments, as written (Radiance's srcsupp.c reads the
    // object's arguments, not the intersection routines' set-up).
    match (p.ptype, p.surface()) {
        (PrimType::Source, Some(&SurfaceArgs::Source { dir: d, angle })) => {
            let theta = angle.to_radians() / 2.0;
            if theta <= FTINY {
                return Err(bad(scene, prim, "zero size"));
            }
            src.sloc = d.normalize();
            src.snorm = src.sloc;
            src.ss2 = 2.0 * PI * (1.0 - theta.cos());
            src.srad = (src.ss2 / PI).sqrt();
            src.ss = flat_ss(src.snorm, src.ss2);
        }
        (PrimType::Sphere, Some(&SurfaceArgs::Sphere { center, radius })) => {
            if radius <= FTINY {
                return Err(bad(scene, prim, "illegal source radius"));
            }
            src.shape = SourceShape::Sphere { center, radius };
            src.sloc = center;
            src.srad = radius;
            src.ss2 = PI * radius * radius;
            let s = 0.7236 * radius;
            src.ss = [DVec3::X * s, DVec3::Y * s, DVec3::Z * s];
        }
        (
            PrimType::Ring,
            Some(&SurfaceArgs::Ring {
                center,
                normal: axis,
                r0,
                r1,
            }),
        ) => {
            if r1 <= FTINY || axis.length() == 0.0 {
                return Err(bad(scene, prim, "illegal source radius"));
            }
            if r0 > 0.0 {
                return Err(bad(scene, prim, "cannot hit source center"));
            }
            src.shape = SourceShape::Disc { radius: r1 };
            src.sloc = center;
            src.snorm = axis.normalize();
            src.srad = r1;
            src.ss2 = PI * r1 * r1;
            src.ss = flat_ss(src.snorm, src.ss2);
        }
        (
            PrimType::Cylinder,
            Some(&SurfaceArgs::Cone {
                p0, p1, r0: radius, ..
            }),
        ) => {
            let al = p0.distance(p1);
            if radius <= FTINY || al == 0.0 {
                return Err(bad(scene, prim, "illegal source radius"));
            }
            let ad = (p1 - p0) / al;
            src.shape = SourceShape::Cylinder { p0, p1, radius };
            src.sloc = (p0 + p1) * 0.5;
            src.snorm = ad;
            src.srad = 0.5 * al;
            src.ss2 = 2.0 * radius * al;
            let w = perpendicular(ad) * (0.8559 * radius);
            src.ss = [ad * (0.5 * al), w.cross(ad), w];
        }
        (PrimType::Polygon, Some(SurfaceArgs::Polygon { verts })) if verts.len() >= 3 => {
            polygon(scene, prim, verts.clone(), &mut src)?
        }
        _ => {
            return Err(bad(
                scene,
                prim,
                "illegal material: this surface cannot be a light source",
            ))
        }
    }
    if let Some(g) = glow {
        src.prox = Some(g);
        src.skip = src.is_distant();
    }
    if let Material::Spotlight { angle, aim, .. } = *mat {
        let spot = Spot {
            siz: crate::material::spot_solid_angle(angle),
            aim: aim.normalize(),
            flen: aim.length(),
        };
        if src.is_distant() {
            return Err(bad(scene, prim, "distant source is a spotlight"));
        }
        src.spot = Some(spot);
    }
    Ok(Some(src))
}

/// Radiance's `fsetsrc`: centre, normal (Newell), area and sampling vectors.
fn polygon(
    scene: &SceneDescription,
    prim: PrimIndex,
    verts: Vec<DVec3>,
    src: &mut LightSource,
) -> Result<(), SceneError> {
    let n = verts.len();
    let mut nv = DVec3::ZERO;
    for i in 0..n {
        nv += verts[i].cross(verts[(i + 1) % n]);
    }
    let area = 0.5 * nv.length();
    if area == 0.0 {
        return Err(bad(scene, prim, "zero source area"));
    }
    src.snorm = nv.normalize();
    src.sloc = verts.iter().sum::<DVec3>() / n as f64;
    src.ss2 = area;
    src.srad = verts
        .iter()
        .map(|v| v.distance(src.sloc))
        .fold(0.0, f64::max);
    let parallelogram = super::triangulate::is_parallelogram(&verts);
    src.ss = if parallelogram {
        [
            (verts[1] - verts[0]) * 0.5,
            (verts[3] - verts[0]) * 0.5,
            DVec3::ZERO,
        ]
    } else {
        flat_ss(src.snorm, area)
    };
    let pieces = if parallelogram {
        Vec::new()
    } else {
        super::triangulate::triangulate(&verts, src.snorm)
    };
    src.shape = SourceShape::Polygon { verts, pieces };
    Ok(())
}

/// Does the ray from `org` in unit direction `dir` reach the source's
/// surface, and from its front? Returns the distance (infinite for
/// distant sources).
pub(super) fn aim(src: &LightSource, org: DVec3, dir: DVec3) -> Option<f64> {
    match &src.shape {
        SourceShape::Distant => (2.0 * PI * (1.0 - src.sloc.dot(dir)) <= src.ss2 * (1.0 + 1e-9))
            .then_some(f64::INFINITY),
        SourceShape::Sphere { center, radius } => {
            let oc = *center - org;
            let b = oc.dot(dir);
            let disc = b * b - (oc.length_squared() - radius * radius);
            if disc < 0.0 {
                return None;
            }
            let t = b - disc.sqrt();
            (t > 0.0).then_some(t)
        }
        SourceShape::Disc { radius } => {
            let t = plane_hit(src, org, dir)?;
            ((org + dir * t).distance_squared(src.sloc) <= radius * radius).then_some(t)
        }
        SourceShape::Cylinder { p0, p1, radius } => cylinder_hit(*p0, *p1, *radius, org, dir),
        SourceShape::Polygon { verts, .. } => {
            let t = plane_hit(src, org, dir)?;
            inside_polygon(verts, src.snorm, org + dir * t).then_some(t)
        }
    }
}

/// Distance to a cylinder's side, hit from outside.
fn cylinder_hit(p0: DVec3, p1: DVec3, r: f64, org: DVec3, dir: DVec3) -> Option<f64> {
    let axis = p1 - p0;
    let al = axis.length();
    let ad = axis / al;
    let (o, d) = (org - p0, dir);
    let (oc, dc) = (o - ad * o.dot(ad), d - ad * d.dot(ad));
    let a = dc.length_squared();
    let b = oc.dot(dc);
    let c = oc.length_squared() - r * r;
    if a == 0.0 || c <= 0.0 {
        return None;
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / a;
    let h = (o + d * t).dot(ad);
    (t > 0.0 && (0.0..=al).contains(&h)).then_some(t)
}

/// Distance to a flat source's plane, hit from the front only.
fn plane_hit(src: &LightSource, org: DVec3, dir: DVec3) -> Option<f64> {
    let den = dir.dot(src.snorm);
    if den >= -FTINY {
        return None;
    }
    let t = (src.sloc - org).dot(src.snorm) / den;
    (t > 0.0).then_some(t)
}

/// Point-in-polygon by crossings, in the plane's projection that drops
/// the normal's largest axis (concave polygons too).
pub(super) fn inside_polygon(verts: &[DVec3], n: DVec3, p: DVec3) -> bool {
    let (x, y) = super::triangulate::plane_axes(n);
    let (px, py) = (p[x], p[y]);
    let mut inside = false;
    let mut j = verts.len() - 1;
    for i in 0..verts.len() {
        let (xi, yi, xj, yj) = (verts[i][x], verts[i][y], verts[j][x], verts[j][y]);
        if (yi > py) != (yj > py) && px < xi + (py - yi) * (xj - xi) / (yj - yi) {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concave_polygon_inside() {
        // An L in the plane y = 2 (normal along y), with its notch at x, z > 1.
        let v = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .map(|(x, z)| DVec3::new(x, 2.0, z));
        let n = DVec3::Y;
        assert!(inside_polygon(&v, n, DVec3::new(0.5, 2.0, 1.5)));
        assert!(inside_polygon(&v, n, DVec3::new(1.5, 2.0, 0.5)));
        assert!(!inside_polygon(&v, n, DVec3::new(1.5, 2.0, 1.5)));
        assert!(!inside_polygon(&v, n, DVec3::new(-0.1, 2.0, 0.5)));
    }
}
