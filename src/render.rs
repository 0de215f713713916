//! The renderer proper: a loaded scene and its geometry, and the primary
//! rays of one frame (Radiance's rpict `pixvalue`, raytrace.c's `rayvalue`).
//!
//! Until materials exist this shades by a simple rule: a surface shows its
//! modifier's first colour times the cosine between ray and normal; light
//! and glow materials show their radiance; a ray that escapes shows the
//! distant source it points at, or black.

use crate::accel::Geometry;
use crate::color::Color;
use crate::pict::PixelSource;
use crate::random::RandomKey;
use crate::raytrace::{count, Ray};
use crate::scene::{PrimIndex, SceneDescription, SceneError};
use crate::view::View;

/// A scene ready to trace: its primitives and the BVH over its surfaces.
pub struct Renderer {
    pub scene: SceneDescription,
    pub geometry: Geometry,
}

impl Renderer {
    /// Builds the geometry of a loaded scene.
    pub fn new(scene: SceneDescription) -> Result<Self, SceneError> {
        let geometry = Geometry::build(&scene)?;
        Ok(Renderer { scene, geometry })
    }

    /// The first colour of a primitive's modifier (its material), or grey.
    fn modifier_colour(&self, prim: PrimIndex) -> (Color, bool) {
        let Some(m) = self.scene.primitives[prim].modifier else {
            return (Color::splat(0.5), false);
        };
        let m = &self.scene.primitives[m];
        let emits = matches!(m.ptype.as_str(), "light" | "glow" | "illum" | "spotlight");
        match m.rargs.get(0..3) {
            Some(c) => (Color::new(c[0], c[1], c[2]), emits),
            None => (Color::splat(0.5), emits),
        }
    }

    /// The value of one ray.
    pub fn trace(&self, ray: &Ray, tmax: f64) -> Color {
        let mut tests = 0u64;
        let hit = self.geometry.intersect(ray, None, tmax, &mut tests);
        count(|c| c.intersections += tests);
        match hit {
            Some(h) => {
                let (colour, emits) =
                    self.modifier_colour(self.geometry.surfaces[h.surface as usize].prim);
                if emits {
                    colour
                } else {
                    colour * ray.dir.dot(h.normal).abs()
                }
            }
            None => match self.geometry.distant_source_hit(ray.dir) {
                Some(s) => self.modifier_colour(self.geometry.sources[s].prim).0,
                None => Color::ZERO,
            },
        }
    }
}

/// One frame's primary rays: the view, the resolution and rpict's `-pj`
/// jitter, keyed by (frame, x, y) so any partition traces the same rays.
pub struct FrameRays<'a> {
    pub renderer: &'a Renderer,
    pub view: &'a View,
    pub width: u32,
    pub height: u32,
    pub jitter: f64,
    pub frame: u32,
}

impl FrameRays<'_> {
    /// The primary ray through pixel (x, y), y from the bottom, with jitter.
    pub fn primary_ray(&self, x: u32, y: u32) -> Option<(Ray, f64)> {
        let key = RandomKey::pixel(self.frame, x, y, 0);
        let jx = 0.5 + self.jitter * (0.5 - key.get(0));
        let jy = 0.5 + self.jitter * (0.5 - key.get(1));
        let hx = (f64::from(x) + jx) / f64::from(self.width);
        let hy = (f64::from(y) + jy) / f64::from(self.height);
        self.view.ray_clip(hx, hy)
    }
}

impl PixelSource for FrameRays<'_> {
    fn trace(&self, x: u32, y: u32) -> Color {
        match self.primary_ray(x, y) {
            Some((ray, tmax)) => {
                count(|c| c.primary += 1);
                self.renderer.trace(&ray, tmax)
            }
            None => Color::ZERO,
        }
    }
}
