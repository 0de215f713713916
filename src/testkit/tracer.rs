//! A small reference tracer for tests: analytic spheres, discs (or
//! planes) and quadrilaterals, wired to shading exactly as the renderer's
//! BVH tracer is (render/trace.rs: antimatter clip check, distant sources,
//! shadow walk, extinction, direct light through `source::direct`).

use crate::color::Color;
use crate::material::ShadeEnv;
use crate::random::RandomKey;
use crate::raytrace::{Ray, RayState, ShadeContext, SurfaceHit, Tracer};
use crate::render::{ray_value, shadow_transmission};
use crate::scene::PrimIndex;
use crate::source::SourceSet;
use glam::DVec3;

/// An analytic surface with its material primitive.
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    Sphere {
        c: DVec3,
        r: f64,
    },
    /// A disc of radius `r` (infinite: a plane) with normal `n`.
    Disc {
        c: DVec3,
        n: DVec3,
        r: f64,
    },
    /// A convex quadrilateral; the normal follows Radiance's vertex order.
    Quad {
        v: [DVec3; 4],
    },
}

impl Shape {
    /// The ground: a disc of radius `r` (infinite: the plane) at the
    /// origin, facing up.
    pub fn ground(r: f64) -> Shape {
        Shape::Disc {
            c: DVec3::ZERO,
            n: DVec3::Z,
            r,
        }
    }
}

impl TestTracer<'_> {
    /// Starts sample `key` of a view ray.
    pub fn start(&mut self, key: RandomKey) {
        self.key = key;
        self.next_child = 0;
    }

    /// The value of view ray `ray` (a primary ray from no surface).
    pub fn view(&mut self, ray: &Ray) -> Color {
        self.trace(ray, None, &RayState::primary())
    }
}

/// The test tracer: surface ids are positions in `shapes`, each shape
/// shaded by its material primitive.
pub struct TestTracer<'a> {
    pub shapes: Vec<(Shape, PrimIndex)>,
    pub env: ShadeEnv<'a>,
    pub sources: &'a SourceSet,
    /// Radiance of rays that escape (as a function of direction).
    pub background: fn(DVec3) -> Color,
    pub key: RandomKey,
    /// Rays traced so far (all levels).
    pub children: u64,
    /// Number of the next child of the ray being shaded.
    next_child: u64,
}

impl<'a> TestTracer<'a> {
    pub fn new(env: ShadeEnv<'a>, sources: &'a SourceSet, shapes: Vec<(Shape, PrimIndex)>) -> Self {
        TestTracer {
            shapes,
            env,
            sources,
            background: |_| Color::ZERO,
            key: RandomKey::pixel(0, 0, 0, 0),
            children: 0,
            next_child: 0,
        }
    }

    fn hit_one(shape: &Shape, ray: &Ray, leaving: bool) -> Option<(f64, DVec3, bool)> {
        match *shape {
            Shape::Sphere { c, r } => {
                let oc = c - ray.org;
                let b = oc.dot(ray.dir);
                let disc = b * b - (oc.length_squared() - r * r);
                if disc < 0.0 {
                    return None;
                }
                let s = disc.sqrt();
                let eps = 1e-9 * r;
                // Leaving a sphere: only the far root counts.
                let t = if b - s > eps && !leaving {
                    b - s
                } else {
                    b + s
                };
                (t > eps).then(|| (t, (ray.at(t) - c) / r, false))
            }
            Shape::Disc { c, n, r } => {
                if leaving {
                    return None;
                }
                let den = ray.dir.dot(n);
                if den.abs() < 1e-12 {
                    return None;
                }
                let t = (c - ray.org).dot(n) / den;
                (t > 0.0 && ray.at(t).distance_squared(c) <= r * r).then_some((t, n, true))
            }
            Shape::Quad { v } => {
                let n = (v[1] - v[0]).cross(v[2] - v[1]).normalize();
                let den = ray.dir.dot(n);
                if leaving || den.abs() < 1e-12 {
                    return None;
                }
                let t = (v[0] - ray.org).dot(n) / den;
                let p = ray.at(t);
                let inside = (0..4).all(|i| (v[(i + 1) % 4] - v[i]).cross(p - v[i]).dot(n) >= 0.0);
                (t > 0.0 && inside).then_some((t, n, true))
            }
        }
    }

    /// The nearest hit before `tmax`.
    pub fn intersect(&self, ray: &Ray, leaving: Option<u32>, tmax: f64) -> Option<SurfaceHit> {
        let mut best: Option<SurfaceHit> = None;
        for (i, &(ref s, m)) in self.shapes.iter().enumerate() {
            if let Some((t, normal, flat)) = Self::hit_one(s, ray, leaving == Some(i as u32)) {
                if t < tmax && best.is_none_or(|b| t < b.t) {
                    let (modifier, material) = (Some(m), Some(m));
                    best = Some(SurfaceHit {
                        t,
                        surface: i as u32,
                        normal,
                        flat,
                        modifier,
                        material,
                    });
                }
            }
        }
        best
    }
}

impl Tracer for TestTracer<'_> {
    fn trace(&mut self, ray: &Ray, leaving: Option<u32>, state: &RayState) -> Color {
        let env = self.env;
        // The child's key is its parent's `child(n)` for the n-th child, so
        // randomness is a pure function of the path, not of trace order.
        let (saved, n) = (self.key, self.next_child);
        self.children += 1;
        self.key = saved.child(n);
        self.next_child = 0;
        let hit = self.intersect(ray, leaving, f64::INFINITY);
        let background = (self.background)(ray.dir);
        let col = ray_value(self, (&env, self.sources), ray, state, hit, background);
        self.key = saved;
        self.next_child = n + 1;
        col
    }

    fn shadow(&mut self, ray: &Ray, leaving: Option<u32>, tmax: f64, state: &RayState) -> Color {
        let env = self.env;
        shadow_transmission(
            (&env, self.sources),
            ray,
            leaving,
            tmax,
            state,
            |r, l, t| self.intersect(r, l, t),
        )
    }

    fn random(&mut self, dim: u32) -> f64 {
        self.key.get(dim)
    }

    /// The constant `-av` (what `-ab 0` gives).
    fn ambient(&mut self, _: &ShadeContext, _: DVec3, reflectance: Color, _: u64) -> Color {
        reflectance * self.env.opts.av
    }

    fn direct(
        &mut self,
        ctx: &ShadeContext,
        accum: Color,
        coef: impl FnMut(DVec3, f64) -> Color,
    ) -> Color {
        let (sources, opts) = (self.sources, self.env.opts);
        crate::source::direct(ctx, accum, sources, opts, self, coef)
    }
}
