//! The `-dt`/`-dc` shortcut of direct lighting: which samples are shadow
//! tested, and what the untested rest adds, checked against rtrace -I on
//! the same scenes where Radiance's answer does not hang on its running
//! per-source hit rates.

use crate::raytrace::{Ray, RenderOptions};
use crate::scene::PrimIndex;
use crate::testkit::{close, irradiance_opts, lamp_scene, prim, LampScene, LitScene, Shape, L};
use glam::DVec3;
use std::f64::consts::PI;

/// Irradiance (the `y` of an irradiance-mode trace) at the origin, facing
/// up, under `-dt dt`: the probe of the tests below.
fn irradiance_at_origin(lit: &LitScene, shapes: &[(Shape, usize)], dt: f64) -> f64 {
    let opts = RenderOptions {
        dt,
        ..irradiance_opts()
    };
    let mut tr = lit.tracer_with(&opts, shapes.to_vec());
    let ray = Ray::new(DVec3::new(0.0, 0.0, 1e-3), -DVec3::Z);
    tr.view(&ray).y
}

/// Irradiance at the origin from a sphere of radiance `l` and radius 0.5
/// centred at (x, 0, 2): pi L r^2 h / d^3.
fn sphere_e(l: f64, x: f64) -> f64 {
    let d2: f64 = x * x + 4.0;
    PI * l * 0.25 * 2.0 / (d2 * d2.sqrt())
}

/// Two spheres of radiance `L` at (±2, 0, 2) over the grey ground, and a
/// black disc of radius 0.4 at height 1 that hides whatever lies straight
/// above the origin. Returns the scene and the second sphere's primitive.
fn two_bright_and_a_screen() -> (LampScene, PrimIndex) {
    let mut set = lamp_scene(("light", &[L, L, L]), "sphere", &[2.0, 0.0, 2.0, 0.5], None);
    set.shapes[0].0 = Shape::Sphere {
        c: DVec3::new(2.0, 0.0, 2.0),
        r: 0.5,
    };
    let m = set.shapes[0].1;
    let args = [-2.0, 0.0, 2.0, 0.5];
    let s2 = prim(&mut set.scene, Some(m), "sphere", "s2", &[], &args);
    let c = DVec3::new(-2.0, 0.0, 2.0);
    set.shapes.push((Shape::Sphere { c, r: 0.5 }, m));
    let black = prim(&mut set.scene, None, "plastic", "black", &[], &[0.0; 5]);
    set.shapes.push((
        Shape::Disc {
            c: DVec3::Z,
            n: DVec3::Z,
            r: 0.4,
        },
        black,
    ));
    (set, s2)
}

#[test]
fn hidden_unpartitioned_source_below_threshold_adds_nothing() {
    // A dim sphere straight above, hidden by the disc. Radiance's shadow
    // cache finds it blocked before sorting, so even where -dt leaves it
    // untested it adds nothing (rtrace -I: 13.888 at -dt 0 and at -dt .05
    // for L = 100; with the dim one at the hit rate it would be 14.08).
    // Added at the hit rate of the two visible ones, it lit the floor of
    // the conference room by panels that the table hides.
    let (mut set, s2) = two_bright_and_a_screen();
    let dim = prim(&mut set.scene, None, "light", "dim", &[], &[1.0, 1.0, 1.0]);
    let args = [0.0, 0.0, 2.0, 0.5];
    let s3 = prim(&mut set.scene, Some(dim), "sphere", "s3", &[], &args);
    set.shapes.push((
        Shape::Sphere {
            c: DVec3::new(0.0, 0.0, 2.0),
            r: 0.5,
        },
        dim,
    ));
    let surfaces = [(0, 1), (1, 3), (2, s2), (4, s3)];
    let lit = LitScene::build(&set.scene, &surfaces);
    assert_eq!(lit.sources.len(), 3);
    let run = |dt: f64| irradiance_at_origin(&lit, &set.shapes, dt);
    let bright = 2.0 * sphere_e(L, 2.0);
    close(run(0.0), bright, 1e-9, "dt 0: the dim one is hidden");
    close(run(0.05), bright, 1e-9, "dt .05: found hidden, dropped");
}

#[test]
fn direct_threshold_adds_an_untested_partitioned_source_at_the_hit_rate() {
    // A dim 1 x 1 square lamp straight above at height 2, facing down,
    // partitioned by -ds; the disc hides it. Its parts fall below -dt's
    // threshold, untested, and are added at the hit rate of the tested
    // (both bright spheres visible: 1), so -dt .05 gives what the square
    // would give unscreened. (Radiance scales them by its running hit
    // rates instead: one rtrace -I ray gives 13.888 at -dt 0, 14.062 at
    // -dt .05 and 14.120 unscreened, for L = 100.)
    let (mut set, s2) = two_bright_and_a_screen();
    let dim = prim(&mut set.scene, None, "light", "dim", &[], &[1.0, 1.0, 1.0]);
    let v = [
        DVec3::new(-0.5, -0.5, 2.0),
        DVec3::new(-0.5, 0.5, 2.0),
        DVec3::new(0.5, 0.5, 2.0),
        DVec3::new(0.5, -0.5, 2.0),
    ];
    let args: Vec<f64> = v.iter().flat_map(|p| p.to_array()).collect();
    let sq = prim(&mut set.scene, Some(dim), "polygon", "sq", &[], &args);
    set.shapes.push((Shape::Quad { v }, dim));
    let surfaces = [(0, 1), (1, 3), (2, s2), (4, sq)];
    let lit = LitScene::build(&set.scene, &surfaces);
    assert_eq!(lit.sources.len(), 3);
    let run = |shapes: &[(Shape, usize)], dt: f64| irradiance_at_origin(&lit, shapes, dt);
    let bright = 2.0 * sphere_e(L, 2.0);
    close(
        run(&set.shapes, 0.0),
        bright,
        1e-9,
        "dt 0: the square is hidden",
    );
    let mut open = set.shapes.clone();
    open[3].0 = Shape::Disc {
        c: DVec3::new(0.0, 0.0, -5.0),
        n: DVec3::Z,
        r: 0.0,
    };
    let unscreened = run(&open, 0.0);
    assert!(unscreened > bright * 1.001, "{unscreened} vs {bright}");
    close(run(&set.shapes, 0.05), unscreened, 1e-9, "dt .05");
}

#[test]
fn blocked_single_sample_source_does_not_lower_the_untested_estimate() {
    // A very bright sphere behind a black disc (tested first, blocked), a
    // bright visible one and two dim visible ones. The blocked sample is of
    // an unpartitioned source, which Radiance's shadow cache drops before
    // testing: it must not count as a miss for the untested dim one, so
    // the estimate at -dt .05 equals the exact answer of -dt 0.
    let big = 100.0 * L;
    let mut set = lamp_scene(
        ("light", &[big, big, big]),
        "sphere",
        &[2.0, 0.0, 2.0, 0.5],
        None,
    );
    set.shapes[0].0 = Shape::Sphere {
        c: DVec3::new(2.0, 0.0, 2.0),
        r: 0.5,
    };
    let mut surfaces: Vec<(u32, usize)> = vec![(0, 1)];
    let bright = prim(&mut set.scene, None, "light", "bright", &[], &[L, L, L]);
    let l = 1e-3 * L;
    let dim = prim(&mut set.scene, None, "light", "dim", &[], &[l, l, l]);
    for (k, (m, c)) in [
        (bright, DVec3::new(-2.0, 0.0, 2.0)),
        (dim, DVec3::new(0.0, 0.0, 2.0)),
        (dim, DVec3::new(0.0, 2.0, 2.0)),
    ]
    .into_iter()
    .enumerate()
    {
        let name = format!("s{k}");
        let args = [c.x, c.y, c.z, 0.5];
        let p = prim(&mut set.scene, Some(m), "sphere", &name, &[], &args);
        set.shapes.push((Shape::Sphere { c, r: 0.5 }, m));
        surfaces.push((set.shapes.len() as u32 - 1, p));
    }
    let black = prim(&mut set.scene, None, "plastic", "black", &[], &[0.0; 5]);
    set.shapes.push((
        Shape::Disc {
            c: DVec3::new(1.0, 0.0, 1.0),
            n: DVec3::new(1.0, 0.0, 1.0).normalize(),
            r: 0.4,
        },
        black,
    ));
    surfaces.insert(1, (1, 3));
    let lit = LitScene::build(&set.scene, &surfaces);
    assert_eq!(lit.sources.len(), 4);
    let run = |dt: f64| irradiance_at_origin(&lit, &set.shapes, dt);
    let want = sphere_e(L, 2.0) + sphere_e(l, 0.0) + sphere_e(l, 2.0);
    close(run(0.0), want, 1e-9, "dt 0: the big one is hidden");
    close(
        run(0.05),
        want,
        1e-9,
        "dt .05: the last dim one at hit rate 1",
    );
}
