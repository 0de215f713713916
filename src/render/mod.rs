//! The renderer proper: a loaded scene, its geometry, materials and light
//! sources, and the primary rays of one frame (Radiance's rpict
//! `pixvalue` and raytrace.c's `rayvalue`/`raytrans` wired to the BVH;
//! srcdraw.c's `drawsources` through `PixelSource::draw_sources`).
//! The tracer itself (raytrace.c after intersection: a ray's value, the
//! shadow walk, direct light) is in `trace.rs`, the ambient calculation's
//! side of it in `ambient.rs`, the multi-threaded frame in `threads.rs`,
//! the shadow cache (srcobstr.c) in `obstruct.rs`.

mod ambient;
mod obstruct;
#[cfg(test)]
mod obstruct_tests;
#[cfg(test)]
mod pattern_peer_tests;
#[cfg(test)]
mod stored_peer_tests;
mod threads;
mod trace;

pub use obstruct::forget_blockers;
pub use threads::{render_frame_threads, FrameProgress};
pub use trace::{ray_value, shadow_transmission};

use crate::accel::{Geometry, Hit};
use crate::ambient::AmbientCalc;
use crate::color::Color;
use crate::material::{MaterialTable, ShadeEnv};
use crate::pict::PixelSource;
use crate::random::RandomKey;
use crate::raytrace::{count, Ray, RayState, RenderOptions, SurfaceHit, Tracer};
use crate::scene::{PrimIndex, RayPath, SceneDescription, SceneError};
use crate::source::SourceSet;
use crate::view::View;
use trace::BvhTracer;

/// A scene ready to trace.
pub struct Renderer {
    pub scene: SceneDescription,
    pub geometry: Geometry,
    pub materials: MaterialTable,
    pub sources: SourceSet,
    /// Per surface: its modifier and the material that shades it.
    surface_mods: Vec<(Option<PrimIndex>, Option<PrimIndex>)>,
    pub opts: RenderOptions,
    /// The ambient calculation and its cache under `-ab` above 0 (see
    /// [`Renderer::set_ambient`]); `None` gives the constant `-av`.
    pub ambient: Option<AmbientCalc>,
    /// Shadow rays try the blocker last met for their source first
    /// (obstruct.rs; Radiance's SHADCACHE). Only the time changes. On by
    /// default; [`Renderer::set_shadow_cache`] turns it off (for timing
    /// comparisons). The library reads no environment variable for it.
    pub shadow_cache: bool,
    /// The surfaces the shadow cache may remember.
    blockers: obstruct::Blockers,
    /// Where the scene's function, data, picture and font files are
    /// found (RAYPATH; on a worker, its unpacked bundle).
    pub raypath: RayPath,
}

impl Renderer {
    /// Builds the geometry, material table and light sources of a scene,
    /// finding library files in the working directory alone.
    pub fn new(scene: SceneDescription, opts: RenderOptions) -> Result<Self, SceneError> {
        Renderer::with_raypath(scene, opts, RayPath::default())
    }

    /// [`Renderer::new`] finding the files the scene names along `raypath`.
    pub fn with_raypath(
        scene: SceneDescription,
        opts: RenderOptions,
        raypath: RayPath,
    ) -> Result<Self, SceneError> {
        let geometry = Geometry::build(&scene)?;
        let materials = MaterialTable::build_with(&scene, &raypath)?;
        let surface_mods: Vec<_> = geometry
            .surfaces
            .iter()
            .map(|s| {
                let m = scene.primitives[s.prim].modifier;
                (m, materials.material_of(&scene, s.prim))
            })
            .collect();
        let mut ids: Vec<(u32, PrimIndex)> = (0..geometry.surfaces.len())
            .map(|i| (i as u32, geometry.surfaces[i].prim))
            .collect();
        // Distant sources are never hit in the BVH; give them ids no surface has.
        ids.extend(
            geometry
                .sources
                .iter()
                .enumerate()
                .map(|(i, s)| (u32::MAX - i as u32, s.prim)),
        );
        let sources = SourceSet::build(&scene, &materials, &ids)?;
        let blockers = obstruct::Blockers::build(
            &materials,
            scene.primitives.len(),
            &surface_mods,
            &sources,
            geometry.scene_size(),
        );
        Ok(Renderer {
            scene,
            geometry,
            materials,
            sources,
            surface_mods,
            opts,
            ambient: None,
            shadow_cache: true,
            blockers,
            raypath,
        })
    }

    /// Turns the shadow cache (obstruct.rs) on or off; it is on unless
    /// this is called with `false`. Pictures are the same either way.
    pub fn set_shadow_cache(&mut self, on: bool) {
        self.shadow_cache = on;
    }

    fn env(&self) -> ShadeEnv<'_> {
        ShadeEnv {
            materials: &self.materials,
            opts: &self.opts,
        }
    }

    fn surface_hit(&self, h: Hit) -> SurfaceHit {
        let (modifier, material) = self.surface_mods[h.surface as usize];
        let flat = matches!(
            self.geometry.surfaces[h.surface as usize].object,
            crate::object::Object::Face(_) | crate::object::Object::Ring(_)
        );
        SurfaceHit {
            t: h.t,
            surface: h.surface,
            normal: h.normal,
            flat,
            modifier,
            material,
        }
    }

    /// The nearest surface hit before `tmax`, counted.
    fn intersect(&self, ray: &Ray, leaving: Option<u32>, tmax: f64) -> Option<SurfaceHit> {
        let mut tests = 0u64;
        let hit = self.geometry.intersect(ray, leaving, tmax, &mut tests);
        count(|c| c.intersections += tests);
        hit.map(|h| self.surface_hit(h))
    }

    /// The value of a view ray for sample `key`.
    pub fn trace_primary(&self, ray: &Ray, tmax: f64, key: RandomKey) -> Color {
        let mut t = BvhTracer {
            renderer: self,
            key,
            next_child: 0,
            tmax,
            level: 0,
            origin: None,
        };
        let c = t.trace(ray, None, &RayState::primary());
        if c.is_finite() {
            c
        } else {
            count(|c| c.nonfinite += 1);
            Color::ZERO
        }
    }
}

impl Renderer {
    /// The transmission of a shadow ray from the view toward source `sn`,
    /// whose surface is `dist` along it (rpict's `drawsources` rays).
    fn view_shadow(&self, sn: usize, ray: &Ray, dist: f64) -> Color {
        let mut t = BvhTracer {
            renderer: self,
            key: RandomKey::pixel(0, 0, 0, 0),
            next_child: 0,
            tmax: f64::INFINITY,
            level: 0,
            origin: None,
        };
        t.shadow(ray, None, dist, &RayState::primary().shadow(sn))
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
    /// The primary ray through pixel (x, y), y from the bottom, with jitter
    /// as rpict's `pixjitter`, and its aft clipping distance.
    pub fn primary_ray(&self, key: RandomKey, x: u32, y: u32) -> Option<(Ray, f64)> {
        let jx = 0.5 + self.jitter * (0.5 - key.get(0));
        let jy = 0.5 + self.jitter * (0.5 - key.get(1));
        let hx = (f64::from(x) + jx) / f64::from(self.width);
        let hy = (f64::from(y) + jy) / f64::from(self.height);
        self.view.ray_clip(hx, hy)
    }
}

impl PixelSource for FrameRays<'_> {
    fn trace(&self, x: u32, y: u32) -> Color {
        let key = RandomKey::pixel(self.frame, x, y, 0);
        match self.primary_ray(key, x, y) {
            Some((ray, tmax)) => self.renderer.trace_primary(&ray, tmax, key),
            None => Color::ZERO,
        }
    }

    /// rpict's `drawsources` under `-dv`: sources narrower than `-ps`
    /// pixels drawn into the filled pixels (crate::source::draw_sources),
    /// each with view-origin shadow rays, counted as shadow rays.
    fn draw_sources(&self, region: &mut crate::pict::SourceRegion<'_>) {
        use crate::source::{draw_sources, small_sources};
        let r = self.renderer;
        if !r.opts.dv {
            return;
        }
        let small = small_sources(&r.sources, self.view, self.width, region.psample);
        if small.is_empty() {
            return;
        }
        let res = (self.width, self.height);
        draw_sources(
            &small,
            &r.sources,
            self.view,
            res,
            region,
            |sn, ray, dist| r.view_shadow(sn, ray, dist),
        );
    }
}

/// A rendered frame and what it cost.
pub struct FrameResult {
    pub image: crate::image::Image,
    pub counts: crate::raytrace::RayCounts,
    /// Pixels that were NaN or infinite and were written as 0.
    pub nonfinite: u64,
}

/// Renders a whole frame on this thread with rpict's sampling, scanbar by
/// scanbar through the same piece code the distributed strategies use;
/// `progress(bars_done, bars, counts_so_far)` is called after each bar.
pub fn render_frame(
    rays: &impl PixelSource,
    params: &crate::pict::PictParams,
    mut progress: impl FnMut(usize, usize, &crate::raytrace::RayCounts),
) -> FrameResult {
    use crate::pict;
    let _ = crate::raytrace::take_counts();
    let bars = pict::scanbars(params);
    let mut memo = pict::Memo::for_area(params, params.width, params.height);
    let mut image = crate::image::Image::new(params.width as usize, params.height as usize);
    let mut above = None;
    let mut counts = crate::raytrace::RayCounts::default();
    let mut nonfinite = 0;
    for b in 0..bars.len() {
        let out = pict::render_bars(params, b..b + 1, above.as_ref(), rays, &mut memo);
        nonfinite += out.paste(&mut image);
        above = Some(out.bottom);
        counts.merge(&crate::raytrace::take_counts());
        progress(b + 1, bars.len(), &counts);
    }
    nonfinite += counts.nonfinite;
    FrameResult {
        image,
        counts,
        nonfinite,
    }
}

/// The frame component of the random keys of frame `frame` under
/// `--seed seed`: every random number of a render changes with the seed,
/// and seed 0 leaves the frame as it is (so unseeded renders are unchanged).
pub fn seeded_frame(frame: u32, seed: u32) -> u32 {
    frame.wrapping_add(seed.wrapping_mul(0x9e37_79b9))
}
