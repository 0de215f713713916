//! Direct lighting behaviour: ambient value, source visibility, glow
//! radius, spotlights, shadows through glass and a mirror image (the `-dt`
//! shortcut: untested_tests.rs).

use crate::color::Color;
use crate::raytrace::{Ray, RenderOptions};
use crate::testkit::{close, irradiance_opts, lamp_scene, prim, Shape, TestTracer, L};
use glam::DVec3;
use std::f64::consts::PI;

#[test]
fn ambient_value_and_radiance_mode() {
    let sh = Shape::Sphere {
        c: DVec3::new(0.0, 0.0, 2.0),
        r: 0.5,
    };
    let set = lamp_scene(
        ("light", &[L, L, L]),
        "sphere",
        &[0.0, 0.0, 2.0, 0.5],
        Some(sh),
    );
    let opts = RenderOptions {
        av: Color::splat(0.2),
        ..Default::default()
    };
    let got = set.value(DVec3::ZERO, 1.0, &opts).y;
    // Radiance = rho/pi * E + rho * av for the grey (0.5) plastic.
    let e = PI * L * 0.25 / 4.0;
    close(got, 0.5 / PI * e + 0.5 * 0.2, 1e-6, "plastic");
    // -i: irradiance plus pi * av.
    let opts = RenderOptions {
        av: Color::splat(0.2),
        irradiance: true,
        ..Default::default()
    };
    close(
        set.value(DVec3::ZERO, 1.0, &opts).y,
        e + PI * 0.2,
        1e-6,
        "-i",
    );
}

#[test]
fn light_visibility_and_glow_radius() {
    let sh = Shape::Sphere {
        c: DVec3::new(0.0, 0.0, 2.0),
        r: 0.5,
    };
    for (dv, want) in [(true, L), (false, 0.0)] {
        let set = lamp_scene(
            ("light", &[L, L, L]),
            "sphere",
            &[0.0, 0.0, 2.0, 0.5],
            Some(sh),
        );
        let lit = set.lit(&RenderOptions {
            dv,
            ..Default::default()
        });
        let mut tr = lit.tracer(set.shapes.clone());
        let c = tr.view(&Ray::new(DVec3::new(0.0, 0.0, 5.0), -DVec3::Z));
        assert_eq!(c.x, want);
    }
    // A glow of radius 0 is no source; one of radius 1 lights only within it.
    let set = lamp_scene(
        ("glow", &[L, L, L, 0.0]),
        "sphere",
        &[0.0, 0.0, 2.0, 0.5],
        Some(sh),
    );
    assert!(set.sources().is_empty());
    // The ground point is 2 from the glow's centre.
    let set = lamp_scene(
        ("glow", &[L, L, L, 1.5]),
        "sphere",
        &[0.0, 0.0, 2.0, 0.5],
        Some(sh),
    );
    assert_eq!(set.value(DVec3::ZERO, 1.0, &irradiance_opts()).y, 0.0);
    let set = lamp_scene(
        ("glow", &[L, L, L, 2.5]),
        "sphere",
        &[0.0, 0.0, 2.0, 0.5],
        Some(sh),
    );
    let near = set.value(DVec3::ZERO, 1.0, &irradiance_opts()).y;
    close(near, PI * L * 0.25 / 4.0, 1e-9, "glow within radius");
}

#[test]
fn spotlight_cone() {
    // A disc spotlight at height 1 aiming down with a 60 degree cone.
    let sh = Shape::Disc {
        c: DVec3::new(0.0, 0.0, 1.0),
        n: -DVec3::Z,
        r: 0.05,
    };
    let mat: &[f64] = &[L, L, L, 60.0, 0.0, 0.0, -1.0];
    let set = lamp_scene(
        ("spotlight", mat),
        "ring",
        &[0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.05],
        Some(sh),
    );
    let inside = set
        .value(DVec3::new(0.3, 0.0, 0.0), 1.0, &irradiance_opts())
        .y;
    let outside = set
        .value(DVec3::new(1.0, 0.0, 0.0), 1.0, &irradiance_opts())
        .y;
    assert!(inside > 0.0 && outside == 0.0, "{inside} {outside}");
    // Inside the cone the focal length 1 scales the solid angle by (d/(d+1))^2.
    let d = (1.0f64 + 0.09).sqrt();
    let cos = 1.0 / d;
    let want = L * PI * 0.0025 / (d * d) * cos * cos * (d / (d + 1.0)).powi(2);
    close(inside, want, 0.01, "spot");
}

#[test]
fn shadows_block_and_glass_transmits() {
    let mut set = lamp_scene(
        ("light", &[L, L, L]),
        "source",
        &[0.0, 0.0, 1.0, 0.533],
        None,
    );
    let free = set.value(DVec3::ZERO, 1.0, &irradiance_opts()).y;
    let b = prim(
        &mut set.scene,
        None,
        "plastic",
        "black",
        &[],
        &[0.0, 0.0, 0.0, 0.0, 0.0],
    );
    set.shapes.push((
        Shape::Disc {
            c: DVec3::new(0.0, 0.0, 1.0),
            n: DVec3::Z,
            r: 0.5,
        },
        b,
    ));
    assert_eq!(set.value(DVec3::ZERO, 1.0, &irradiance_opts()).y, 0.0);
    assert!(
        set.value(DVec3::new(1.0, 0.0, 0.0), 1.0, &irradiance_opts())
            .y
            > 0.0
    );
    let g = prim(
        &mut set.scene,
        None,
        "glass",
        "pane",
        &[],
        &[0.96, 0.96, 0.96],
    );
    set.shapes[2].1 = g;
    let through = set.value(DVec3::ZERO, 1.0, &irradiance_opts()).y;
    let r = (0.52f64 / 2.52).powi(2);
    let t = (1.0 - r).powi(2) * 0.96 / (1.0 - r * r * 0.96 * 0.96);
    close(through, free * t, 1e-6, "glass shadow");
}

#[test]
fn mirror_shows_light_at_the_right_place() {
    let sh = Shape::Sphere {
        c: DVec3::new(0.0, 0.0, 2.0),
        r: 0.1,
    };
    let mut set = lamp_scene(
        ("light", &[L, L, L]),
        "sphere",
        &[0.0, 0.0, 2.0, 0.1],
        Some(sh),
    );
    let m = prim(
        &mut set.scene,
        None,
        "mirror",
        "silver",
        &[],
        &[0.9, 0.8, 0.7],
    );
    set.shapes[1].1 = m;
    let lit = set.lit(&RenderOptions::default());
    let mut tr = lit.tracer(set.shapes.clone());
    // From (2, 0, 2), the image of the light centre is seen at (1, 0, 0).
    let eye = DVec3::new(2.0, 0.0, 2.0);
    let look = |tr: &mut TestTracer, p: DVec3| tr.view(&Ray::new(eye, (p - eye).normalize()));
    let c = look(&mut tr, DVec3::new(1.0, 0.0, 0.0));
    assert!(
        (c - Color::new(0.9, 0.8, 0.7) * L).abs().max_element() < 1e-9,
        "{c}"
    );
    // The image is 0.1 * (distance ratio) wide: 0.2 away it is gone.
    assert_eq!(look(&mut tr, DVec3::new(1.2, 0.0, 0.0)), Color::ZERO);
}

#[test]
fn illum_is_a_source_but_not_seen() {
    // An illum disc with no alternate over the ground: it lights the
    // ground, and a view ray sees through it.
    let sh = Shape::Disc {
        c: DVec3::new(0.0, 0.0, 1.0),
        n: -DVec3::Z,
        r: 0.1,
    };
    let set = lamp_scene(
        ("illum", &[L, L, L]),
        "ring",
        &[0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.1],
        Some(sh),
    );
    let lit = set.lit(&RenderOptions::default());
    let mut tr = lit.tracer(set.shapes.clone());
    let seen = tr.view(&Ray::new(DVec3::new(0.0, 0.0, 3.0), -DVec3::Z));
    // Grey ground (0.5) under a disc of radius 0.1 at height 1, small
    // enough for one part (no -ds subdivision): E = L * pi R^2 / h^2
    // (the exact pi L R^2 / (h^2 + R^2) is 1% less).
    let e = PI * L * 0.01;
    close(seen.y, 0.5 / PI * e, 1e-6, "illum");
}
