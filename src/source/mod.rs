//! Light sources found at load time (Radiance's source.c `marksources()`
//! and srcsupp.c's per-shape set-up), their sampling (srcsamp.c) and direct
//! lighting with shadow rays (source.c `direct()`).
//!
//! Sources are surfaces whose material is light, illum, spotlight or glow
//! (a glow only with a positive radius, and only within it): spheres,
//! polygons, rings (discs, inner radius 0), cylinders and `source`
//! primitives (distant lights given by direction and angular diameter).
//! Cones, cups, tubes and bubbles with a light material are an error, as in
//! Radiance.
//! Mirrors are not virtual sources (`-dr`, `-dp` unsupported).
//! Sources too small for pixel sampling are drawn into the image after it
//! (draw.rs, Radiance's srcdraw.c).

mod direct;
#[cfg(test)]
mod direct_tests;
mod draw;
#[cfg(test)]
mod draw_tests;
#[cfg(test)]
mod jitter_tests;
#[cfg(test)]
mod polygon_tests;
mod polysamp;
#[cfg(test)]
mod rtrace_refs_tests;
#[cfg(test)]
mod rtrace_sky_tests;
mod sample;
mod shape;
#[cfg(test)]
mod tests;
mod triangulate;
#[cfg(test)]
mod untested_tests;

pub use direct::direct;
pub use draw::{draw_sources, small_sources, source_poly, ImagePoly, SmallSource};
pub use sample::SourceSample;

use crate::color::Color;
use crate::material::MaterialTable;
use crate::scene::{PrimIndex, SceneDescription, SceneError};
use glam::DVec3;

/// The geometry class of a source (Radiance's `SDISTANT`, `SFLAT`, `SCIR`).
#[derive(Clone, Debug, PartialEq)]
pub enum SourceShape {
    /// A sphere: centre and radius.
    Sphere { center: DVec3, radius: f64 },
    /// A polygon: its vertices (for the aiming test) and, unless it is a
    /// parallelogram (sampled along `ss`), the triangles it is sampled by.
    Polygon {
        verts: Vec<DVec3>,
        pieces: Vec<[DVec3; 3]>,
    },
    /// A disc (ring with inner radius 0).
    Disc { radius: f64 },
    /// A cylinder (Radiance's `SCYL`), seen from outside.
    Cylinder { p0: DVec3, p1: DVec3, radius: f64 },
    /// A distant source (`source`).
    Distant,
}

/// A spotlight's cone (Radiance's `SPOT`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// Solid angle of the cone.
    pub siz: f64,
    /// Unit axis, pointing out of the light.
    pub aim: DVec3,
    /// Focal distance behind the surface (length of the given vector).
    pub flen: f64,
}

/// One light source (Radiance's `SRCREC`).
#[derive(Clone, Debug, PartialEq)]
pub struct LightSource {
    /// The surface it is (which does not block its own shadow rays).
    pub surface: u32,
    /// The surface primitive and its material primitive.
    pub prim: PrimIndex,
    pub material: PrimIndex,
    pub shape: SourceShape,
    /// Centre (local) or unit direction (distant) (`sloc`).
    pub sloc: DVec3,
    /// Unit normal of flat sources; the direction for distant ones.
    pub snorm: DVec3,
    /// Half-extent sampling vectors U, V, W (`ss`).
    pub ss: [DVec3; 3],
    /// Area (local) or solid angle (distant) (`ss2`).
    pub ss2: f64,
    /// Maximum radius (`srad`).
    pub srad: f64,
    /// Radiance emitted.
    pub emission: Color,
    /// A glow's radius of influence (`SPROX`).
    pub prox: Option<f64>,
    pub spot: Option<Spot>,
    /// Never sampled (a distant glow: `SSKIP`).
    pub skip: bool,
    /// Its material is an illum (seen as its alternate, never as a light).
    pub illum: bool,
    /// Patterns modify its light (an IES distribution, a sky function):
    /// its value is evaluated per sample (`Tracer::source_pattern`).
    pub patterned: bool,
}

impl LightSource {
    /// True for `source` primitives.
    pub fn is_distant(&self) -> bool {
        matches!(self.shape, SourceShape::Distant)
    }
    /// The distance at which a ray from `org` in unit direction `dir`
    /// reaches this source's surface from the front (infinite for a
    /// distant source the direction is within), or `None` if it misses.
    /// A shadow ray deviated on its way (refracted by a dielectric) must be
    /// re-aimed with this: if it misses, the source is not seen.
    pub fn aim(&self, org: DVec3, dir: DVec3) -> Option<f64> {
        shape::aim(self, org, dir)
    }

    /// True for polygons and discs (`SFLAT`).
    pub fn is_flat(&self) -> bool {
        matches!(
            self.shape,
            SourceShape::Polygon { .. } | SourceShape::Disc { .. }
        )
    }
    /// True for spheres, discs and distant sources (`SCIR`).
    pub fn is_circular(&self) -> bool {
        matches!(
            self.shape,
            SourceShape::Sphere { .. } | SourceShape::Disc { .. } | SourceShape::Distant
        )
    }
}

/// All the light sources of a scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SourceSet {
    pub sources: Vec<LightSource>,
}

impl SourceSet {
    /// Finds every light source among `surfaces` (surface id and its
    /// primitive), as Radiance's `marksources()`: surfaces whose material
    /// (`materials.material_of`) is a light type with a non-black colour;
    /// glows with radius <= 0 are not sources.
    pub fn build(
        scene: &SceneDescription,
        materials: &MaterialTable,
        surfaces: &[(u32, PrimIndex)],
    ) -> Result<SourceSet, SceneError> {
        let mut sources = Vec::new();
        for &(surface, prim) in surfaces {
            let Some(mi) = materials.material_of(scene, prim) else {
                continue;
            };
            let Some(mat) = materials.get(mi) else {
                continue;
            };
            if let Some(mut src) = shape::make_source(scene, surface, prim, mi, mat)? {
                src.patterned = materials.chain_has_patterns(scene.primitives[prim].modifier);
                sources.push(src);
            }
        }
        Ok(SourceSet { sources })
    }

    /// The number of sources.
    pub fn len(&self) -> usize {
        self.sources.len()
    }

    /// True if the scene has no light source.
    pub fn is_empty(&self) -> bool {
        self.sources.is_empty()
    }

    /// The distant source a ray escaping the scene in direction `dir` sees
    /// (Radiance's `sourcehit()`): the first that is not a glow, else the
    /// first glow. Distant illums are skipped (Radiance skips transparent
    /// ones; an alternate material at infinity is not supported).
    pub fn distant_hit(&self, dir: DVec3) -> Option<usize> {
        let mut glow = None;
        for (i, s) in self.sources.iter().enumerate() {
            if s.is_distant()
                && !s.illum
                // Radiance keeps `ss2` as a float, whose rounding puts the
                // edge of a 180-degree source (a sky) inside it.
                && 2.0 * std::f64::consts::PI * (1.0 - s.sloc.dot(dir)) <= f64::from(s.ss2 as f32)
            {
                if !s.skip {
                    return Some(i);
                }
                glow = glow.or(Some(i));
            }
        }
        glow
    }
}
