//! Shading against values recorded from Radiance's own rtrace (RADIANCE
//! 6.0a, from `../shared/tools/radiance-peer`), for scenes our test tracer
//! can hold: a light sphere over a ground ring of each normal material, a
//! dielectric ball, a mirror under a glass pane, and `-i` irradiance under
//! a square, a sun behind glass and a spotlight. Each scene is given in
//! Radiance's syntax beside its numbers; all were made with
//! `rtrace -h -ab 0 -dj 0 -ds .25 -dt .05 -dc .5 -st .15 -lr 7 -lw 1e-3 -av 0 0 0`
//! (plus `-ss 0` for the normal materials, `-i` for irradiance) reading
//! `x y z dx dy dz` lines.

use crate::color::Color;
use crate::raytrace::{Ray, RenderOptions};
use crate::scene::SceneDescription;
use crate::testkit::{prim, LitScene, Shape};
use glam::DVec3;

pub(super) fn check(got: Color, want: [f64; 3], what: &str) {
    let w = Color::from_array(want);
    let err = (got - w).abs().max_element();
    assert!(
        err <= 2e-6 * w.max_element().max(1e-3),
        "{what}: {got} vs rtrace {w}"
    );
}

pub(super) fn rays(list: &[[f64; 6]]) -> Vec<Ray> {
    list.iter()
        .map(|r| {
            Ray::new(
                DVec3::new(r[0], r[1], r[2]),
                DVec3::new(r[3], r[4], r[5]).normalize(),
            )
        })
        .collect()
}

/// `void light lamp 0 0 3 100 100 100`, `lamp sphere src 0 0 4 0 0 2 0.3`,
/// `void <material> mat ...`, `mat ring ground 0 0 8 0 0 0 0 0 1 0 1000`.
#[test]
fn normal_materials_match_rtrace() {
    type Case = (&'static str, &'static [f64], [[f64; 3]; 3]);
    let cases: &[Case] = &[
        (
            "plastic",
            &[0.5, 0.4, 0.3, 0.05, 0.1],
            [
                [1.068799, 0.8550494, 0.6412994],
                [1.489273, 1.275523, 1.061773],
                [0.0; 3],
            ],
        ),
        (
            "metal",
            &[0.5, 0.4, 0.3, 0.8, 0.1],
            [
                [0.2253943, 0.1803154, 0.1352366],
                [3.589183, 2.871346, 2.153510],
                [0.0; 3],
            ],
        ),
        (
            "plastic",
            &[0.5, 0.4, 0.3, 0.05, 0.0],
            [
                [1.052947, 0.8423575, 0.6317682],
                [1.065971, 0.8527766, 0.6395824],
                [0.0; 3],
            ],
        ),
        (
            "metal",
            &[0.5, 0.4, 0.3, 0.8, 0.0],
            [
                [0.2216730, 0.1773384, 0.1330038],
                [0.2244149, 0.1795319, 0.1346489],
                [0.0; 3],
            ],
        ),
        (
            "trans",
            &[0.5, 0.4, 0.3, 0.05, 0.1, 0.6, 0.5],
            [
                [0.4275493, 0.3420493, 0.2565493],
                [0.8480228, 0.7625229, 0.6770229],
                [1.696917, 1.357534, 1.018151],
            ],
        ),
        (
            "trans",
            &[0.5, 0.4, 0.3, 0.05, 0.0, 0.6, 0.5],
            [
                [0.4211788, 0.3369430, 0.2527072],
                [0.4263883, 0.3411106, 0.2558330],
                [0.2920963, 0.2336770, 0.1752578],
            ],
        ),
        (
            "trans",
            &[0.5, 0.4, 0.3, 0.05, 0.2, 0.6, 0.1],
            [
                [0.4505692, 0.3650692, 0.2795692],
                [0.8199625, 0.7344625, 0.6489625],
                [0.8930693, 0.7144554, 0.5358416],
            ],
        ),
    ];
    let views = rays(&[
        [1.0, 0.0, 1.0, -1.0, 0.0, -1.0],
        [-0.3, 0.1, 1.0, 0.3, -0.1, -1.0],
        [0.5, 0.0, -1.0, 0.0, 0.0, 1.0],
    ]);
    for (t, a, want) in cases {
        let mut s = SceneDescription::default();
        let l = prim(&mut s, None, "light", "lamp", &[], &[100.0; 3]);
        let sp = prim(&mut s, Some(l), "sphere", "src", &[], &[0.0, 0.0, 2.0, 0.3]);
        let m = prim(&mut s, None, t, "mat", &[], a);
        let g = prim(
            &mut s,
            Some(m),
            "ring",
            "ground",
            &[],
            &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1000.0],
        );
        let lit = LitScene::build(&s, &[(0, sp), (1, g)]).with(RenderOptions {
            ss: 0.0,
            ..Default::default()
        });
        let shapes = vec![
            (
                Shape::Sphere {
                    c: DVec3::new(0.0, 0.0, 2.0),
                    r: 0.3,
                },
                l,
            ),
            (Shape::ground(1000.0), m),
        ];
        let mut tr = lit.tracer(shapes);
        for (ray, w) in views.iter().zip(want) {
            check(tr.view(ray), *w, &format!("{t} {a:?}"));
        }
    }
}

/// Lamp `sphere src 0 0 4 0 0 5 0.5`, `void dielectric dl 0 0 5 .9 .8 .7 1.5 0`,
/// `dl sphere ball 0 0 4 0 0 1 0.5`, grey plastic .5 ground ring.
#[test]
fn dielectric_ball_matches_rtrace() {
    let mut s = SceneDescription::default();
    let l = prim(&mut s, None, "light", "lamp", &[], &[100.0; 3]);
    let sp = prim(&mut s, Some(l), "sphere", "src", &[], &[0.0, 0.0, 5.0, 0.5]);
    let d = prim(
        &mut s,
        None,
        "dielectric",
        "dl",
        &[],
        &[0.9, 0.8, 0.7, 1.5, 0.0],
    );
    let b = prim(
        &mut s,
        Some(d),
        "sphere",
        "ball",
        &[],
        &[0.0, 0.0, 1.0, 0.5],
    );
    let m = prim(
        &mut s,
        None,
        "plastic",
        "grey",
        &[],
        &[0.5, 0.5, 0.5, 0.0, 0.0],
    );
    let g = prim(
        &mut s,
        Some(m),
        "ring",
        "ground",
        &[],
        &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1000.0],
    );
    let mut lit = LitScene::build(&s, &[(0, sp), (1, b), (2, g)]);
    let want = [
        [0.3449126, 0.2738140, 0.2107646],
        [0.4147201, 0.3686401, 0.3225601],
        [0.0; 3],
        [3.689897e-4, 2.658500e-4, 1.834812e-4],
    ];
    let views = rays(&[
        [0.2, 0.0, 3.0, 0.0, 0.0, -1.0],
        [0.0, 0.0, 0.001, 0.0, 0.0, -1.0],
        [0.3, 0.1, 3.0, 0.0, 0.0, -1.0],
        [0.3, 0.1, 3.0, 0.0, 0.0, -1.0],
    ]);
    for (i, (ray, w)) in views.iter().zip(want).enumerate() {
        // The last ray again with -lw 1e-5: the refracted shadow rays miss
        // the lamp, only weak internal reflections are left.
        lit.opts.lw = if i == 3 { 1e-5 } else { 1e-3 };
        let shapes = vec![
            (
                Shape::Sphere {
                    c: DVec3::new(0.0, 0.0, 5.0),
                    r: 0.5,
                },
                l,
            ),
            (
                Shape::Sphere {
                    c: DVec3::new(0.0, 0.0, 1.0),
                    r: 0.5,
                },
                d,
            ),
            (Shape::ground(1000.0), m),
        ];
        let mut tr = lit.tracer(shapes);
        check(tr.view(ray), w, &format!("dielectric ray {i}"));
    }
}

/// Lamp `sphere src 0 0 4 0 0 3 0.5`, `void glass pane 0 0 3 .8 .85 .9`,
/// `pane ring win 0 0 8 0 0 1.5 0 0.2 1 0 2`, `void mirror silver 0 0 3 .9 .8 .7`,
/// `silver ring ground 0 0 8 0 0 0 0 0 1 0 1000`.
#[test]
fn mirror_and_glass_match_rtrace() {
    let mut s = SceneDescription::default();
    let l = prim(&mut s, None, "light", "lamp", &[], &[100.0; 3]);
    let sp = prim(&mut s, Some(l), "sphere", "src", &[], &[0.0, 0.0, 3.0, 0.5]);
    let gl = prim(&mut s, None, "glass", "pane", &[], &[0.8, 0.85, 0.9]);
    let w = prim(
        &mut s,
        Some(gl),
        "ring",
        "win",
        &[],
        &[0.0, 0.0, 1.5, 0.0, 0.2, 1.0, 0.0, 2.0],
    );
    let mi = prim(&mut s, None, "mirror", "silver", &[], &[0.9, 0.8, 0.7]);
    let g = prim(
        &mut s,
        Some(mi),
        "ring",
        "ground",
        &[],
        &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1000.0],
    );
    let lit = LitScene::build(&s, &[(0, sp), (1, w), (2, g)]);
    let shapes = vec![
        (
            Shape::Sphere {
                c: DVec3::new(0.0, 0.0, 3.0),
                r: 0.5,
            },
            l,
        ),
        (
            Shape::Disc {
                c: DVec3::new(0.0, 0.0, 1.5),
                n: DVec3::new(0.0, 0.2, 1.0).normalize(),
                r: 2.0,
            },
            gl,
        ),
        (Shape::ground(1000.0), mi),
    ];
    let mut tr = lit.tracer(shapes);
    let want = [
        [65.13629, 61.73060, 57.37954],
        [65.07403, 61.68302, 57.34538],
        [0.0; 3],
        [0.0; 3],
    ];
    let views = rays(&[
        [2.0, 0.0, 1.0, -2.0, 0.0, -4.0],
        [2.0, 0.0, 1.0, -2.1, 0.05, -4.0],
        [2.0, 0.0, 1.0, -1.0, 0.0, -4.0],
        [0.0, 0.0, 1.0, 0.0, 0.5, 1.0],
    ]);
    for (i, (ray, w)) in views.iter().zip(want).enumerate() {
        check(tr.view(ray), w, &format!("mirror ray {i}"));
    }
}
