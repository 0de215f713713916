//! The shared fixture of the shading tests (`#[cfg(test)]` only): lit test
//! scenes that material and source tests both use, so neither test suite
//! imports the other. A [`LitScene`] holds what the renderer holds for
//! shading (the material table, the light sources, the options) and hands
//! out a [`TestTracer`] over analytic shapes; [`LampScene`] is the scene
//! of one light surface over a grey ground that most direct-lighting tests
//! start from. Primitives are written with [`prim`] at `test.rad:<line>:1`,
//! as Radiance's readobj.c would number them.

/// Finding Radiance's programs, one rule with the end-to-end tests'.
#[path = "../../tests/common/peer.rs"]
pub mod peer;
mod tracer;

pub use tracer::{Shape, TestTracer};

use crate::color::Color;
use crate::material::{Material, MaterialTable, ShadeEnv};
use crate::raytrace::{Ray, RenderOptions};
use crate::scene::{PrimIndex, SceneDescription};
use crate::source::SourceSet;
use glam::DVec3;

/// What a test tracer shades with: the materials, the light sources and
/// the options of one lit test scene.
pub struct LitScene {
    pub materials: MaterialTable,
    pub sources: SourceSet,
    pub opts: RenderOptions,
}

impl LitScene {
    /// Materials given by index and no light source: the background and
    /// `-av` are all the light there is.
    pub fn unlit(materials: Vec<Option<Material>>) -> Self {
        LitScene::of(MaterialTable::from_vec(materials), SourceSet::default())
    }

    /// The materials of `scene` and the light sources among `surfaces`
    /// (surface id and primitive, as `SourceSet::build` takes them).
    pub fn build(scene: &SceneDescription, surfaces: &[(u32, PrimIndex)]) -> Self {
        LitScene::build_with(scene, MaterialTable::build(scene).unwrap(), surfaces)
    }

    /// As [`LitScene::build`], with a material table made by hand.
    pub fn build_with(
        scene: &SceneDescription,
        materials: MaterialTable,
        surfaces: &[(u32, PrimIndex)],
    ) -> Self {
        let sources = SourceSet::build(scene, &materials, surfaces).unwrap();
        LitScene::of(materials, sources)
    }

    /// These materials and sources under rpict's default options.
    pub fn of(materials: MaterialTable, sources: SourceSet) -> Self {
        LitScene {
            materials,
            sources,
            opts: RenderOptions::default(),
        }
    }

    /// The same scene under options `opts`.
    pub fn with(mut self, opts: RenderOptions) -> Self {
        self.opts = opts;
        self
    }

    /// A test tracer over `shapes` (surface ids are their positions)
    /// shading with this scene's materials, sources and options.
    pub fn tracer(&self, shapes: Vec<(Shape, PrimIndex)>) -> TestTracer<'_> {
        self.tracer_with(&self.opts, shapes)
    }

    /// As [`LitScene::tracer`], under options `opts` instead.
    pub fn tracer_with<'a>(
        &'a self,
        opts: &'a RenderOptions,
        shapes: Vec<(Shape, PrimIndex)>,
    ) -> TestTracer<'a> {
        let env = ShadeEnv {
            materials: &self.materials,
            opts,
        };
        TestTracer::new(env, &self.sources, shapes)
    }
}

/// A scene of one light surface (primitive 1, of material primitive 0)
/// and the grey (0.5) plastic ground ring z = 0 (primitive 3, of material
/// 2), with the shapes the test tracer intersects: surface 0 is the light
/// (a far, empty disc for a distant source), surface 1 the ground.
pub struct LampScene {
    pub scene: SceneDescription,
    pub shapes: Vec<(Shape, usize)>,
}

/// The radiance of the test lamps.
pub const L: f64 = 100.0;

/// A [`LampScene`]: the light is primitive `ptype` with `rargs` of
/// material `mat` (type and arguments), intersected as `shape`.
pub fn lamp_scene(
    mat: (&str, &[f64]),
    ptype: &str,
    rargs: &[f64],
    shape: Option<Shape>,
) -> LampScene {
    let mut scene = SceneDescription::default();
    let m = prim(&mut scene, None, mat.0, "lamp", &[], mat.1);
    let s = prim(&mut scene, Some(m), ptype, "src", &[], rargs);
    let g = prim(
        &mut scene,
        None,
        "plastic",
        "grey",
        &[],
        &[0.5, 0.5, 0.5, 0.0, 0.0],
    );
    let gp = prim(
        &mut scene,
        Some(g),
        "ring",
        "ground",
        &[],
        &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1e30],
    );
    let mut shapes = Vec::new();
    // Surface ids are positions in `shapes`; a distant source has none.
    if let Some(sh) = shape {
        shapes.push((sh, m));
    } else {
        shapes.push((
            Shape::Disc {
                c: DVec3::splat(1e300),
                n: DVec3::Z,
                r: 0.0,
            },
            m,
        ));
    }
    shapes.push((Shape::ground(f64::INFINITY), g));
    let _ = (s, gp);
    LampScene { scene, shapes }
}

impl LampScene {
    /// The light sources among the lamp and the ground.
    pub fn sources(&self) -> SourceSet {
        self.lit(&RenderOptions::default()).sources
    }

    /// The scene's materials and its lamp and ground as sources, under
    /// `opts`.
    pub fn lit(&self, opts: &RenderOptions) -> LitScene {
        LitScene::build(&self.scene, &[(0, 1), (1, 3)]).with(opts.clone())
    }

    /// The value of a view ray straight down onto the ground at `p`.
    pub fn value(&self, p: DVec3, scale: f64, opts: &RenderOptions) -> Color {
        self.mean(p, scale, opts, 1)
    }

    /// The mean over `n` samples (different random keys).
    pub fn mean(&self, p: DVec3, scale: f64, opts: &RenderOptions, n: u32) -> Color {
        let lit = self.lit(opts);
        let mut tr = lit.tracer(self.shapes.clone());
        let ray = Ray::new(p + DVec3::Z * (1e-3 * scale), -DVec3::Z);
        let mut sum = Color::ZERO;
        for k in 0..n {
            tr.start(crate::random::RandomKey::pixel(0, 0, 0, k));
            sum += tr.view(&ray);
        }
        sum / f64::from(n)
    }
}

/// `-i` (irradiance mode) with rpict's other defaults.
pub fn irradiance_opts() -> RenderOptions {
    RenderOptions {
        irradiance: true,
        ..Default::default()
    }
}

/// Asserts `got` is within relative tolerance `tol` of `want`.
pub fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol * want, "{what}: {got} vs {want}");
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
    let ptype = crate::scene::PrimType::from_name(ptype).expect("a Radiance type");
    let sargs = sargs.iter().map(|s| s.to_string()).collect();
    let span = crate::scene::Span {
        file: "test.rad".into(),
        line,
        col: 1,
    };
    let p =
        crate::scene::Primitive::new(modifier, ptype, name, sargs, vec![], rargs.to_vec(), span);
    scene.primitives.push(p.expect("valid test primitive"));
    line as usize - 1
}
