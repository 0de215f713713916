//! Material tests: argument errors, white furnace, Fresnel, glass, mirror.

use super::*;
use crate::scene::{PrimType, Primitive, SceneDescription, Span};
use crate::testkit::{prim, LitScene, Shape};

/// The error reading (counts) or building (values, names) a material gives.
fn err(ptype: &str, sargs: &[&str], rargs: &[f64]) -> String {
    let t = PrimType::from_name(ptype).expect("a Radiance type");
    let sargs = sargs.iter().map(|s| s.to_string()).collect();
    let span = Span {
        file: "test.rad".into(),
        line: 1,
        col: 1,
    };
    let p = match Primitive::new(None, t, "x", sargs, vec![], rargs.to_vec(), span) {
        Ok(p) => p,
        Err(e) => return e.to_string(),
    };
    let s = SceneDescription {
        primitives: vec![p],
    };
    Material::from_primitive(&s, 0).unwrap_err().to_string()
}

#[test]
fn bad_arguments_exact_text() {
    assert_eq!(
        err("plastic", &[], &[1.0, 1.0, 1.0, 0.0]),
        "test.rad:1:1: wrong number of reals for plastic \"x\": found 4, expected 5"
    );
    assert_eq!(
        err("glass", &[], &[1.0, 1.0]),
        "test.rad:1:1: wrong number of reals for glass \"x\": found 2, expected 3 or 4"
    );
    assert_eq!(
        err("metal", &["a"], &[1.0; 5]),
        "test.rad:1:1: wrong number of strings for metal \"x\": found 1, expected 0"
    );
    assert_eq!(
        err("trans", &[], &[0.5, 0.5, 0.5, 0.0, 0.0, 1.5, 0.0]),
        "test.rad:1:1: bad arguments for trans \"x\": transmissivity 1.5 is outside [0, 1]"
    );
    assert_eq!(
        err("spotlight", &[], &[1.0, 1.0, 1.0, 0.0, 0.0, 0.0, -1.0]),
        "test.rad:1:1: bad arguments for spotlight \"x\": cone angle 0 is not positive"
    );
    assert_eq!(
        err("illum", &["nothere"], &[1.0; 3]),
        "test.rad:1:1: bad arguments for illum \"x\": undefined alternate material \"nothere\""
    );
    assert_eq!(
        err("antimatter", &[], &[]),
        "test.rad:1:1: wrong number of strings for antimatter \"x\": found 0, expected at least 1"
    );
}

#[test]
fn parses_layouts_and_resolves_names() {
    let mut s = SceneDescription::default();
    let p = prim(
        &mut s,
        None,
        "plastic",
        "wall",
        &[],
        &[0.5, 0.6, 0.7, 0.05, 0.1],
    );
    let g = prim(&mut s, None, "glass", "pane", &[], &[0.9, 0.9, 0.9]);
    let i = prim(&mut s, None, "illum", "win", &["pane"], &[1.0, 2.0, 3.0]);
    let a = prim(
        &mut s,
        None,
        "antimatter",
        "hole",
        &["void", "wall", "wall"],
        &[],
    );
    let t = MaterialTable::build(&s).unwrap();
    assert_eq!(
        t.get(p),
        Some(&Material::Plastic {
            color: Color::new(0.5, 0.6, 0.7),
            spec: 0.05,
            rough: 0.1
        })
    );
    assert_eq!(
        t.get(g),
        Some(&Material::Glass {
            color: Color::splat(0.9),
            rindex: 1.52
        })
    );
    assert_eq!(
        t.get(i),
        Some(&Material::Illum {
            color: Color::new(1.0, 2.0, 3.0),
            alternate: Some(g)
        })
    );
    assert_eq!(
        t.get(a),
        Some(&Material::Antimatter {
            modifiers: vec![p],
            shade_with: None
        })
    );
    let tri = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let poly = prim(&mut s, Some(i), "polygon", "w", &[], &tri);
    assert_eq!(t.material_of(&s, poly), Some(i));
}

/// Shades a ray hitting the plane z = 0 from direction `dir` with material
/// `m` under uniform incident radiance 1 (background and `-av`).
fn furnace(m: Material, dir: DVec3, opts: &RenderOptions) -> Color {
    let lit = LitScene::unlit(vec![Some(m)]).with(opts.clone());
    let mut tr = lit.tracer(vec![(Shape::ground(f64::INFINITY), 0)]);
    tr.background = |_| Color::ONE;
    let n = 400;
    let mut sum = Color::ZERO;
    for k in 0..n {
        tr.start(crate::random::RandomKey::pixel(0, k, 0, 0));
        sum += tr.trace(&Ray::new(-dir * 2.0, dir), None, &RayState::primary());
    }
    sum / f64::from(n)
}

#[test]
fn white_furnace_no_material_creates_energy() {
    let opts = RenderOptions {
        av: Color::ONE,
        ..Default::default()
    };
    let w = Color::ONE;
    let mats = [
        Material::Plastic {
            color: w,
            spec: 0.0,
            rough: 0.0,
        },
        Material::Plastic {
            color: w,
            spec: 0.05,
            rough: 0.0,
        },
        Material::Plastic {
            color: w,
            spec: 0.1,
            rough: 0.2,
        },
        Material::Metal {
            color: w,
            spec: 0.9,
            rough: 0.0,
        },
        Material::Metal {
            color: w,
            spec: 0.9,
            rough: 0.3,
        },
        Material::Trans {
            color: w,
            spec: 0.05,
            rough: 0.0,
            trans: 0.6,
            tspec: 0.5,
        },
        Material::Trans {
            color: w,
            spec: 0.05,
            rough: 0.2,
            trans: 0.6,
            tspec: 0.5,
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
            rindex: 1.0,
            hartmann: 0.0,
        },
        Material::Dielectric {
            color: w,
            rindex: 1.5,
            hartmann: 0.0,
        },
    ];
    for m in mats {
        for dir in [
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(0.8, 0.0, -0.6),
            DVec3::new(0.0, 0.99, -0.141),
        ] {
            for back in [false, true] {
                // Leaving a dense dielectric multiplies radiance by n^2
                // (the solid angle widens): flux, not radiance, is kept.
                if back && matches!(m, Material::Dielectric { rindex, .. } if rindex != 1.0) {
                    continue;
                }
                let d = if back {
                    dir * DVec3::new(1.0, 1.0, -1.0)
                } else {
                    dir
                }
                .normalize();
                let c = furnace(m.clone(), d, &opts);
                assert!(c.max_element() <= 1.0 + 1e-3, "{m:?} {d} gives {c}");
                assert!(c.min_element() >= 0.0, "{m:?} {d} gives {c}");
            }
        }
    }
    // Lossless ones return all of it.
    let c = furnace(
        Material::Mirror {
            color: w,
            alternate: None,
        },
        -DVec3::Z,
        &opts,
    );
    assert!((c - w).abs().max_element() < 1e-9);
    let c = furnace(
        Material::Plastic {
            color: w,
            spec: 0.1,
            rough: 0.2,
        },
        -DVec3::Z,
        &opts,
    );
    assert!((c - w).abs().max_element() < 1e-9, "{c}");
}
