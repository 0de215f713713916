//! A small reference tracer for tests: analytic spheres and discs (or
//! planes), wired to shading exactly as the renderer's BVH tracer must be
//! (antimatter clip check, distant sources, shadow loop, extinction).

use super::{shade, shadow_pass, RayState, ShadeContext, ShadeEnv, ShadowPass, Tracer};
use crate::color::Color;
use crate::random::RandomKey;
use crate::raytrace::Ray;
use crate::scene::PrimIndex;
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
}

pub struct TestTracer<'a> {
    pub shapes: Vec<(Shape, PrimIndex)>,
    pub env: ShadeEnv<'a>,
    /// Radiance of rays that escape (as a function of direction).
    pub background: fn(DVec3) -> Color,
    pub key: RandomKey,
    pub children: u64,
}

impl<'a> TestTracer<'a> {
    pub fn new(env: ShadeEnv<'a>, shapes: Vec<(Shape, PrimIndex)>) -> Self {
        TestTracer {
            shapes,
            env,
            background: |_| Color::ZERO,
            key: RandomKey::pixel(0, 0, 0, 0),
            children: 0,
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
        }
    }

    /// The nearest hit: (t, surface, normal, flat).
    pub fn intersect(&self, ray: &Ray, leaving: Option<u32>) -> Option<(f64, u32, DVec3, bool)> {
        let mut best: Option<(f64, u32, DVec3, bool)> = None;
        for (i, (s, _)) in self.shapes.iter().enumerate() {
            if let Some((t, n, flat)) = Self::hit_one(s, ray, leaving == Some(i as u32)) {
                if best.is_none_or(|b| t < b.0) {
                    best = Some((t, i as u32, n, flat));
                }
            }
        }
        best
    }

    fn context(
        ray: &Ray,
        t: f64,
        surface: u32,
        normal: DVec3,
        flat: bool,
        state: &RayState,
    ) -> ShadeContext {
        ShadeContext {
            point: ray.at(t),
            normal,
            dir: ray.dir,
            back: ray.dir.dot(normal) > 0.0,
            surface,
            flat,
            dist: t,
            state: *state,
        }
    }
}

impl Tracer for TestTracer<'_> {
    fn trace(&mut self, ray: &Ray, leaving: Option<u32>, state: &RayState) -> Color {
        let env = self.env;
        let saved = self.key;
        self.children += 1;
        self.key = saved.child(self.children);
        let col = match self.intersect(ray, leaving) {
            None => match env.sources.distant_hit(ray.dir) {
                Some(i) => {
                    let src = &env.sources.sources[i];
                    let mat = env.materials.get(src.material).expect("source material");
                    let ctx = Self::context(ray, 1e30, src.surface, -ray.dir, false, state);
                    shade(mat, &ctx, &env, self)
                }
                None => (self.background)(ray.dir),
            },
            Some((t, surface, normal, flat)) => {
                let ctx = Self::context(ray, t, surface, normal, flat, state);
                let m = self.shapes[surface as usize].1;
                let c = if state.clip.contains(m) {
                    super::transfer(&ctx, &env, self)
                } else {
                    shade(env.materials.get(m).expect("material"), &ctx, &env, self)
                };
                let e = state.extinction * t;
                c * Color::new((-e.x).exp(), (-e.y).exp(), (-e.z).exp())
            }
        };
        self.key = saved;
        col
    }

    fn shadow(&mut self, ray: &Ray, leaving: Option<u32>, tmax: f64, state: &RayState) -> Color {
        let env = self.env;
        let target = state.source.map(|s| env.sources.sources[s].surface);
        let (mut ray, mut leaving, mut tmax, mut state) = (*ray, leaving, tmax, *state);
        let mut factor = Color::ONE;
        for _ in 0..32 {
            let hit = self
                .intersect(&ray, leaving)
                .filter(|h| h.0 < tmax * (1.0 - 1e-9));
            let Some((t, surface, normal, flat)) = hit else {
                return factor;
            };
            let e = state.extinction * t;
            factor *= Color::new((-e.x).exp(), (-e.y).exp(), (-e.z).exp());
            if Some(surface) == target {
                return factor;
            }
            let ctx = Self::context(&ray, t, surface, normal, flat, &state);
            let m = self.shapes[surface as usize].1;
            let pass = if state.clip.contains(m) {
                ShadowPass::Through {
                    factor: Color::ONE,
                    dir: ray.dir,
                    state,
                }
            } else {
                shadow_pass(env.materials.get(m).expect("material"), &ctx, &env)
            };
            match pass {
                ShadowPass::Blocked => return Color::ZERO,
                ShadowPass::Through {
                    factor: f,
                    dir,
                    state: s,
                } => {
                    factor *= f;
                    tmax = if dir == ray.dir {
                        tmax - t
                    } else {
                        // Deviated: it must still reach the source.
                        let src = &env.sources.sources[state.source.expect("aimed")];
                        match src.aim(ctx.point, dir) {
                            Some(t) => t,
                            None => return Color::ZERO,
                        }
                    };
                    ray = Ray::new(ctx.point, dir);
                    leaving = Some(surface);
                    state = s;
                }
            }
        }
        Color::ZERO
    }

    fn random(&mut self, dim: u32) -> f64 {
        self.key.get(dim)
    }
}

/// A primitive at `test.rad:<line>:1` (the line is its index + 1).
pub fn prim(
    scene: &mut crate::scene::SceneDescription,
    modifier: Option<PrimIndex>,
    ptype: &str,
    name: &str,
    sargs: &[&str],
    rargs: &[f64],
) -> PrimIndex {
    let line = scene.primitives.len() as u32 + 1;
    scene.primitives.push(crate::scene::Primitive {
        modifier,
        ptype: ptype.into(),
        name: name.into(),
        sargs: sargs.iter().map(|s| s.to_string()).collect(),
        iargs: vec![],
        rargs: rargs.to_vec(),
        span: crate::scene::Span {
            file: "test.rad".into(),
            line,
            col: 1,
        },
    });
    line as usize - 1
}
