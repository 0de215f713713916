//! Tests of drawing small sources (draw.rs): the image polygons, the view's
//! inverse projection they rest on, and which sources count as small.

use super::draw::{small_sources, source_poly, ImagePoly};
use super::{LightSource, SourceSet, SourceShape};
use crate::color::Color;
use crate::view::{View, ViewType};
use glam::DVec3;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn locate_inverts_the_view_ray_for_every_view_type() {
    for vt in [
        ViewType::Perspective,
        ViewType::Parallel,
        ViewType::Hemispherical,
        ViewType::Cylindrical,
        ViewType::Angular,
        ViewType::Planisphere,
    ] {
        let mut v = View {
            vt,
            vp: DVec3::new(1.0, -2.0, 0.5),
            vd: DVec3::new(0.2, 1.0, -0.1),
            vh: 100.0,
            vv: 70.0,
            vo: 0.3,
            vs: 0.1,
            vl: -0.05,
            ..View::default()
        };
        v.setup().unwrap();
        for (x, y) in [(0.5, 0.5), (0.2, 0.7), (0.9, 0.15), (0.31, 0.62)] {
            let Some(ray) = v.ray(x, y) else { continue };
            let ip = v.locate(ray.at(3.0)).expect("a located point");
            let tol = 1e-9;
            assert!(
                close(ip.x, x, tol) && close(ip.y, y, tol),
                "{vt:?} ({x},{y}): {ip}"
            );
            // Distance from the fore clipping plane, along the ray.
            assert!(close(ip.z, 3.0, 1e-9), "{vt:?} distance {}", ip.z);
        }
    }
}

#[test]
fn locate_reports_points_behind_a_perspective_view() {
    let v = View::default(); // looks along +y from the origin
    assert!(v.locate(DVec3::new(0.0, -1.0, 0.0)).unwrap().z < 0.0);
    assert!(
        v.locate(DVec3::new(1.0, 0.0, 0.0)).is_none(),
        "on the infinite edge"
    );
}

#[test]
fn polygons_clip_measure_and_centre() {
    let sq = ImagePoly::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    assert_eq!(sq.area(), 1.0);
    let half = sq.clip_box(0.5, 2.0, -1.0, 2.0);
    assert!(close(half.area(), 0.5, 1e-15));
    assert_eq!(half.center(), [0.75, 0.5]);
    assert_eq!(sq.clip_box(2.0, 3.0, 0.0, 1.0).verts().len(), 0);
    // A triangle cut by a box corner: the pieces of a grid add up to it.
    let tri = ImagePoly::new(&[[0.1, 0.1], [0.9, 0.3], [0.4, 0.95]]);
    let mut sum = 0.0;
    for i in 0..7 {
        for j in 0..5 {
            let (x, y) = (f64::from(i) / 7.0, f64::from(j) / 5.0);
            sum += tri.clip_box(x, x + 1.0 / 7.0, y, y + 0.2).area();
        }
    }
    assert!(close(sum, tri.area(), 1e-12), "{sum} vs {}", tri.area());
    // The least width of a 0.1 by 0.3 rectangle, and with y scaled by 0.1.
    let r = ImagePoly::new(&[[0.0, 0.0], [0.1, 0.0], [0.1, 0.3], [0.0, 0.3]]);
    assert!(close(r.min_width2(1.0), 0.01, 1e-15));
    assert!(close(r.min_width2(0.01), 0.0009, 1e-15));
}

fn sphere(center: DVec3, radius: f64) -> LightSource {
    let s = radius * std::f64::consts::FRAC_1_SQRT_2;
    LightSource {
        surface: 0,
        prim: 0,
        material: 0,
        shape: SourceShape::Sphere { center, radius },
        sloc: center,
        snorm: DVec3::ZERO,
        ss: [DVec3::X * s, DVec3::Y * s, DVec3::Z * s],
        ss2: std::f64::consts::PI * radius * radius,
        srad: radius,
        emission: Color::ONE,
        prox: None,
        spot: None,
        skip: false,
        illum: false,
        patterned: false,
    }
}

#[test]
fn a_spheres_image_is_the_outline_of_its_box() {
    // Straight ahead at distance 10: between the far and the near face
    // (rpict's choice of corners leaves out one near corner here).
    let v = View::default();
    let src = sphere(DVec3::new(0.0, 10.0, 0.0), 0.1);
    let s = src.ss[0].x;
    let hn = 2.0 * (22.5f64).to_radians().tan();
    let face = |d: f64| (2.0 * s / d / hn).powi(2);
    let a = source_poly(&src, &v).expect("in view").area();
    assert!(face(10.0 + s) < a && a < face(10.0 - s), "{a}");
    // Seen obliquely the outline is a hexagon holding every corner.
    let src = sphere(DVec3::new(3.0, 10.0, -2.0), 0.5);
    let poly = source_poly(&src, &v).expect("in view");
    let vs = poly.verts();
    assert_eq!(vs.len(), 6, "{vs:?}");
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let sign = orient(vs[0], vs[1], vs[2]).signum();
    for c in 0..8 {
        let k = |b: usize| if c >> b & 1 == 1 { 1.0 } else { -1.0 };
        let p = src.sloc + src.ss[0] * k(0) + src.ss[1] * k(1) + src.ss[2] * k(2);
        let ip = v.locate(p).unwrap();
        for i in 0..6 {
            let o = orient(vs[i], vs[(i + 1) % 6], [ip.x, ip.y]) * sign;
            assert!(o >= -1e-12, "corner {c} outside edge {i}");
        }
    }
    // Behind the view it has no image.
    assert!(source_poly(&sphere(DVec3::new(0.0, -10.0, 0.0), 0.1), &v).is_none());
}

#[test]
fn only_sources_narrower_than_the_sample_spacing_are_small() {
    let v = View::default();
    // Image width of the box: 2 s / (10 - s) / hn of 100 pixels.
    let set = SourceSet {
        sources: vec![
            sphere(DVec3::new(0.0, 10.0, 0.0), 0.01),  // 0.17 pixels
            sphere(DVec3::new(2.0, 10.0, 0.0), 0.2),   // 3.5 pixels
            sphere(DVec3::new(-2.0, 10.0, 0.0), 1.0),  // 18 pixels
            sphere(DVec3::new(0.0, -10.0, 0.0), 0.01), // behind
        ],
    };
    let which = |rad| -> Vec<usize> {
        small_sources(&set, &v, 100, rad)
            .iter()
            .map(|s| s.source)
            .collect()
    };
    assert_eq!(which(1), vec![0]);
    assert_eq!(which(4), vec![0, 1]);
    assert_eq!(which(16), vec![0, 1]);
    assert_eq!(which(20), vec![0, 1, 2]);
    let mut illum = set.clone();
    illum.sources[0].illum = true;
    assert!(small_sources(&illum, &v, 100, 4)
        .iter()
        .all(|s| s.source != 0));
}
