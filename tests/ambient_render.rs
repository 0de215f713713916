//! The ambient calculation wired into rendering (issue 4): indirect light
//! brightens the Cornell room, a render seeded with another's records
//! traces fewer rays and agrees with an unseeded one, and threads sharing
//! the cache give the sequential image at `-ab 0`.

mod common;

use radfarm::ambient::{AmbientParams, AmbientRecord};
use radfarm::image::compare::compare;
use radfarm::image::Image;
use radfarm::raytrace::RenderOptions;
use radfarm::render::Renderer;
use radfarm::render::{seeded_frame, FrameResult};
use radfarm::view::View;

const CORNELL: &[&str] = &["scenes/cornell/cornell.rad"];

/// The Cornell room with ambient parameters `-ab ab -ad ad -as ad/4 -aa aa`.
fn cornell(ab: u32, ad: u32, aa: f64) -> Renderer {
    let mut r = common::load(CORNELL, RenderOptions::default());
    r.set_ambient(AmbientParams {
        bounces: ab,
        divisions: ad,
        super_samples: ad / 4,
        accuracy: aa,
        ..AmbientParams::default()
    });
    r
}

/// Renders `size` x `size` with `-ps 2`, seed `seed`, on `threads` threads
/// (1: the sequential render).
fn render(r: &Renderer, size: u32, seed: u32, threads: usize) -> FrameResult {
    let v: View = common::view("scenes/cornell/front.vf");
    let frame = seeded_frame(0, seed);
    common::render_on(r, &v, (size, size), 2, 0.67, frame, threads)
}

fn mean_luminance(img: &Image) -> f64 {
    let sum: f64 = img
        .pixels
        .iter()
        .map(|p| 0.265 * f64::from(p[0]) + 0.670 * f64::from(p[1]) + 0.065 * f64::from(p[2]))
        .sum();
    sum / img.pixels.len() as f64
}

fn records(r: &Renderer) -> Vec<AmbientRecord> {
    r.ambient.as_ref().expect("ambient on").cache.records()
}

#[test]
fn one_bounce_brightens_the_room_and_stays_finite() {
    let dark = render(&cornell(0, 64, 0.2), 32, 0, 1);
    let r = cornell(1, 64, 0.2);
    let lit = render(&r, 32, 0, 1);
    assert_eq!(lit.nonfinite, 0);
    assert!(lit
        .image
        .pixels
        .iter()
        .all(|p| p.iter().all(|c| c.is_finite() && *c >= 0.0)));
    let (m0, m1) = (mean_luminance(&dark.image), mean_luminance(&lit.image));
    // The room is white-walled: one bounce adds well over 5% to every wall.
    assert!(m1 > 1.05 * m0, "-ab 1 mean {m1} vs -ab 0 {m0}");
    assert!(lit.counts.ambient > 0 && dark.counts.ambient == 0);
    assert!(!records(&r).is_empty());
}

#[test]
fn a_seeded_render_traces_fewer_rays_and_agrees() {
    // Records from a first render (seed 1) seed a second (seed 2).
    let first = cornell(1, 64, 0.2);
    let _ = render(&first, 32, 1, 1);
    let seeded = cornell(1, 64, 0.2);
    let calc = seeded.ambient.as_ref().unwrap();
    for rec in records(&first) {
        assert!(calc.cache.insert(rec));
    }
    let with = render(&seeded, 32, 2, 1);
    let without = render(&cornell(1, 64, 0.2), 32, 2, 1);
    let reference = render(&cornell(1, 512, 0.1), 32, 3, 1);
    assert!(
        with.counts.ambient * 2 < without.counts.ambient,
        "seeded {} ambient rays, unseeded {}",
        with.counts.ambient,
        without.counts.ambient
    );
    let own = compare(&without.image, &reference.image, Some(16)).unwrap();
    let agree = compare(&with.image, &without.image, Some(16)).unwrap();
    eprintln!(
        "ambient rays seeded {} unseeded {}; mean rel. error seeded vs unseeded {:.4}, \
         unseeded vs reference {:.4}",
        with.counts.ambient, without.counts.ambient, agree.mean_rel_error, own.mean_rel_error
    );
    assert!(
        agree.mean_rel_error <= own.mean_rel_error,
        "seeded vs unseeded {} > unseeded vs reference {}",
        agree.mean_rel_error,
        own.mean_rel_error
    );
}

#[test]
fn threads_give_the_sequential_image_at_ab_0() {
    let r = cornell(0, 64, 0.2);
    let one = render(&r, 48, 0, 1);
    for n in [2, 3] {
        let many = render(&r, 48, 0, n);
        assert_eq!(many.image.pixels, one.image.pixels, "{n} threads");
        assert_eq!(many.counts.primary, one.counts.primary, "{n} threads");
    }
}

#[test]
fn threads_share_one_cache() {
    let r = cornell(1, 64, 0.2);
    let two = render(&r, 32, 0, 2);
    assert_eq!(two.nonfinite, 0);
    let made = records(&r).len() as u64;
    let (_, computed) = r.ambient.as_ref().unwrap().counts();
    // Every value computed by either thread went into the one cache.
    assert!(
        made > 0 && made <= computed,
        "{made} records, {computed} computed"
    );
    let one = render(&cornell(1, 64, 0.2), 32, 0, 1);
    let m = (mean_luminance(&two.image), mean_luminance(&one.image));
    assert!((m.0 / m.1 - 1.0).abs() < 0.05, "{m:?}");
}

#[test]
fn a_record_on_a_rotated_face_is_found_beside_itself() {
    use glam::DVec3;
    use radfarm::ambient::{AmbientCache, AmbientQuery};
    // A box face of the Cornell room turned 18 degrees: its unit normal's
    // dot with itself exceeds 1 by a rounding error, which once made the
    // angle test's square root NaN and hid every record of the node.
    let normal = DVec3::new(0.309_016_994_374_947_45, -0.951_056_516_295_153_6, 0.0);
    assert!(normal.dot(normal) > 1.0);
    let up = DVec3::new(
        -0.204_627_727_597_232,
        -0.066_487_579_091_722_52,
        0.976_579_180_059_105_6,
    );
    let rec = AmbientRecord {
        pos: DVec3::new(3.3, 2.73, 0.08),
        normal,
        up,
        level: 0,
        weight: 1.0,
        radii: [0.49, 0.68],
        value: DVec3::splat(0.09),
        pos_gradient: [0.0; 2],
        dir_gradient: [0.0; 2],
        corral: 0,
    };
    let params = AmbientParams {
        bounces: 1,
        scene_size: 5.5,
        ..AmbientParams::default()
    };
    let cache = AmbientCache::new(DVec3::ZERO, 5.5, params.acc());
    assert!(cache.insert(rec));
    let q = AmbientQuery::new(rec.pos + up * 0.01, normal, 0, 1.0);
    let (v, w) = cache.lookup(&q, &params).expect("the record is found");
    assert!(
        (v - rec.value).abs().max_element() < 1e-12 && w > 0.85,
        "{v} {w}"
    );
}
