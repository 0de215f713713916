//! Robustness: shading is a pure function of the sample's random key, and
//! random and grazing rays give finite, non-negative values.

use super::*;
use crate::scene::SceneDescription;
use crate::testkit::{prim, LitScene, Shape, TestTracer};

#[test]
fn shading_is_a_pure_function_of_the_sample() {
    // Rough metal over a grey floor under a jittered disc light, with
    // -ss 4: many random draws. The same sample gives the same value
    // whatever was traced before it.
    let mut s = SceneDescription::default();
    let lamp = prim(&mut s, None, "light", "lamp", &[], &[50.0; 3]);
    let disc = [0.0, 0.0, 2.0, 0.0, 0.0, -1.0, 0.0, 0.5];
    let src = prim(&mut s, Some(lamp), "ring", "src", &[], &disc);
    let m = prim(&mut s, None, "metal", "m", &[], &[0.8, 0.7, 0.6, 0.9, 0.2]);
    let lit = LitScene::build(&s, &[(0, src)]).with(RenderOptions {
        ss: 4.0,
        dj: 1.0,
        av: Color::splat(0.1),
        ..Default::default()
    });
    let shapes = vec![
        (
            Shape::Disc {
                c: DVec3::new(0.0, 0.0, 2.0),
                n: -DVec3::Z,
                r: 0.5,
            },
            lamp,
        ),
        (Shape::ground(f64::INFINITY), m),
    ];
    let mut tr = lit.tracer(shapes);
    tr.background = |d| Color::splat(d.z.max(0.0));
    let ray = Ray::new(
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(-1.0, 0.0, -1.0).normalize(),
    );
    let key = |k| crate::random::RandomKey::pixel(0, 3, 4, k);
    let value = |tr: &mut TestTracer, k| {
        tr.start(key(k));
        tr.trace(&ray, None, &RayState::primary())
    };
    let first = value(&mut tr, 7);
    for k in 0..5 {
        value(&mut tr, k);
    }
    assert_eq!(value(&mut tr, 7), first);
    assert_ne!(value(&mut tr, 8), first);
}

#[test]
fn grazing_and_random_rays_stay_finite() {
    let w = Color::splat(0.8);
    let all = [
        Material::Plastic {
            color: w,
            spec: 0.05,
            rough: 0.0,
        },
        Material::Plastic {
            color: w,
            spec: 0.05,
            rough: 0.3,
        },
        Material::Metal {
            color: w,
            spec: 0.9,
            rough: 0.05,
        },
        Material::Trans {
            color: w,
            spec: 0.05,
            rough: 0.1,
            trans: 0.5,
            tspec: 0.5,
        },
        Material::Trans {
            color: w,
            spec: 0.0,
            rough: 0.0,
            trans: 0.9,
            tspec: 0.9,
        },
        Material::Mirror {
            color: w,
            alternate: None,
        },
        Material::Glass {
            color: w,
            rindex: 1.52,
        },
        Material::Dielectric {
            color: w,
            rindex: 1.5,
            hartmann: 0.0,
        },
    ];
    for m in all {
        let mut s = SceneDescription::default();
        let lamp = prim(&mut s, None, "light", "lamp", &[], &[1e4; 3]);
        let src = prim(
            &mut s,
            Some(lamp),
            "sphere",
            "src",
            &[],
            &[0.0, 0.0, 1e-3, 1e-4],
        );
        let mut mats = vec![Material::from_primitive(&s, 0).unwrap(), None];
        mats.push(Some(m.clone()));
        let mats = MaterialTable::from_vec(mats);
        let lit = LitScene::build_with(&s, mats, &[(0, src)]).with(RenderOptions {
            ss: 4.0,
            dj: 1.0,
            lr: -8,
            av: Color::splat(0.2),
            ..Default::default()
        });
        let shapes = vec![
            (
                Shape::Sphere {
                    c: DVec3::new(0.0, 0.0, 1e-3),
                    r: 1e-4,
                },
                lamp,
            ),
            (Shape::ground(f64::INFINITY), 2),
            (
                Shape::Sphere {
                    c: DVec3::new(3.0, 0.0, 0.5),
                    r: 0.5,
                },
                2,
            ),
        ];
        let mut tr = lit.tracer(shapes);
        tr.background = |_| Color::ONE;
        for k in 0..500 {
            let key = crate::random::RandomKey::pixel(1, k, 0, 0);
            // Directions down to 1e-9 of grazing, from both sides.
            let phi = std::f64::consts::TAU * key.get(0);
            let z = (-(key.get(1) * 20.0)).exp() * if k % 2 == 0 { -1.0 } else { 1.0 };
            let dir = DVec3::new(
                (1.0 - z * z).sqrt() * phi.cos(),
                (1.0 - z * z).sqrt() * phi.sin(),
                z,
            );
            tr.start(key);
            let c = tr.trace(
                &Ray::new(DVec3::new(0.2, 0.1, 0.0) - dir, dir),
                None,
                &RayState::primary(),
            );
            assert!(
                c.is_finite() && c.min_element() >= 0.0,
                "{m:?} dir {dir}: {c}"
            );
        }
    }
}
