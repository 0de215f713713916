//! Ray tracing acceleration: the scene's surfaces in a BVH, and its distant
//! sources beside it. This stands in for Radiance's octree (oconv, and the
//! traversal of raytrace.c's `localhit`), and for `sourcehit` in source.c.
//!
//! Hits are decided by the exact f64 object tests; the f32 BVH only culls,
//! conservatively (see [`bvh`]). A ray that leaves a surface names it
//! (`leaving`), which is how self-hits are avoided at any scene scale.

mod bvh;

use crate::object::{DistantSource, Object};
use crate::raytrace::Ray;
use crate::scene::{PrimIndex, SceneDescription, SceneError};
use bvh::Bvh;
use glam::DVec3;

/// oconv's margin around the scene cube (OMARGIN, 10 FTINY).
const OCONV_MARGIN: f64 = 1e-5;

/// Index of a surface in [`Geometry::surfaces`].
pub type SurfaceId = u32;

/// A surface and the primitive it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    pub object: Object,
    pub prim: PrimIndex,
}

/// The nearest intersection of a ray with the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub surface: SurfaceId,
    /// Distance along the ray.
    pub t: f64,
    pub point: DVec3,
    /// Radiance's surface normal at the point (not turned towards the ray).
    pub normal: DVec3,
    /// The ray arrives at the back of the surface: `dot(dir, normal) > 0`.
    pub back: bool,
}

/// All surfaces and distant sources of a scene, ready for ray tests.
#[derive(Clone, Debug)]
pub struct Geometry {
    pub surfaces: Vec<Surface>,
    pub sources: Vec<DistantSource>,
    bvh: Bvh,
    lo: DVec3,
    hi: DVec3,
}

impl Geometry {
    /// Builds the geometry of a scene: every surface primitive goes in the
    /// BVH, every `source` into [`Geometry::sources`], in scene order.
    pub fn build(scene: &SceneDescription) -> Result<Geometry, SceneError> {
        let mut surfaces = Vec::new();
        let mut sources = Vec::new();
        for (prim, p) in scene.primitives.iter().enumerate() {
            if let Some(source) = DistantSource::from_primitive(p, prim) {
                sources.push(source);
            } else if let Some(object) = Object::from_primitive(p)? {
                surfaces.push(Surface { object, prim });
            }
        }
        Ok(Geometry::from_surfaces(surfaces, sources))
    }

    /// Builds the geometry from surfaces made elsewhere; a surface's
    /// [`SurfaceId`] is its index in `surfaces`.
    pub fn from_surfaces(surfaces: Vec<Surface>, sources: Vec<DistantSource>) -> Geometry {
        assert!(
            surfaces.len() < SurfaceId::MAX as usize,
            "too many surfaces"
        );
        let bounds: Vec<(DVec3, DVec3)> = surfaces.iter().map(|s| s.object.bounds()).collect();
        let (lo, hi) = bounds
            .iter()
            .copied()
            .reduce(|(a, b), (c, d)| (a.min(c), b.max(d)))
            .unwrap_or((DVec3::ZERO, DVec3::ZERO));
        Geometry {
            bvh: Bvh::build(&bounds),
            surfaces,
            sources,
            lo,
            hi,
        }
    }

    /// The nearest hit in (0, `tmax`), if any. `leaving` is the surface the
    /// ray starts on. Adds the number of ray/object tests to `tests`.
    pub fn intersect(
        &self,
        ray: &Ray,
        leaving: Option<SurfaceId>,
        tmax: f64,
        tests: &mut u64,
    ) -> Option<Hit> {
        let rb = self.bvh.ray_box(ray.org, ray.dir);
        let mut best = None;
        self.bvh.traverse(&rb, tmax, false, |id, tmax| {
            *tests += 1;
            let t = self.surfaces[id as usize]
                .object
                .intersect(ray, tmax, leaving == Some(id))?;
            best = Some((id, t));
            Some(t)
        });
        let (surface, t) = best?;
        Some(self.hit(ray, surface, t))
    }

    /// Whether anything is hit in (0, `tmax`): for shadow rays; stops at the
    /// first hit found.
    pub fn occluded(
        &self,
        ray: &Ray,
        leaving: Option<SurfaceId>,
        tmax: f64,
        tests: &mut u64,
    ) -> bool {
        let rb = self.bvh.ray_box(ray.org, ray.dir);
        let mut found = false;
        self.bvh.traverse(&rb, tmax, true, |id, tmax| {
            *tests += 1;
            let t = self.surfaces[id as usize]
                .object
                .intersect(ray, tmax, leaving == Some(id))?;
            found = true;
            Some(t)
        });
        found
    }

    /// The hit record of surface `surface` at distance `t`.
    pub fn hit(&self, ray: &Ray, surface: SurfaceId, t: f64) -> Hit {
        let point = ray.at(t);
        let normal = self.surfaces[surface as usize].object.normal_at(point);
        Hit {
            surface,
            t,
            point,
            normal,
            back: ray.dir.dot(normal) > 0.0,
        }
    }

    /// For a ray that hit no surface: the first source (in scene order)
    /// whose cone contains `dir`, as Radiance's `sourcehit` picks it when
    /// no source is preferred by its material.
    pub fn distant_source_hit(&self, dir: DVec3) -> Option<usize> {
        self.distant_source_hits(dir).next()
    }

    /// Every source whose cone contains `dir`, in scene order.
    pub fn distant_source_hits(&self, dir: DVec3) -> impl Iterator<Item = usize> + '_ {
        self.sources
            .iter()
            .enumerate()
            .filter(move |(_, s)| s.contains(dir))
            .map(|(i, _)| i)
    }

    /// Bounds of all surfaces (zero for a scene without surfaces).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        (self.lo, self.hi)
    }

    /// The size of the scene as Radiance's octree cube size: the longest
    /// side of the bounds plus oconv's margin of 1e-5 on each side (0 for a
    /// scene without surfaces).
    pub fn scene_size(&self) -> f64 {
        if self.surfaces.is_empty() {
            return 0.0;
        }
        (self.hi - self.lo).max_element() + 2.0 * OCONV_MARGIN
    }
}

#[cfg(test)]
mod peer_tests;
#[cfg(test)]
mod precision_tests;
#[cfg(test)]
mod tests;
