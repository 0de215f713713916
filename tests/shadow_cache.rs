//! The shadow cache (Radiance's srcobstr.c, `render::obstruct`) is only a
//! speed-up: renders of the sunlit conference room and the Cornell room
//! with it and without it are bit-identical, at `-ab 0` and `-ab 1`, on
//! one thread and on two, and the cache did answer shadow tests.

mod common;

use radfarm::ambient::AmbientParams;
use radfarm::raytrace::RenderOptions;
use radfarm::render::{FrameResult, Renderer};

const CONFERENCE: (&str, &str) = (
    "scenes/conference/conference.rad",
    "scenes/conference/overview.vf",
);
const CORNELL: (&str, &str) = ("scenes/cornell/cornell.rad", "scenes/cornell/front.vf");

/// The scene with `-ab ab -ad 32 -as 8 -aa aa` and the cache on or off.
fn load(scene: &str, ab: u32, aa: f64, cache: bool) -> Renderer {
    let mut r = common::load(&[scene], RenderOptions::default());
    r.shadow_cache = cache;
    if ab > 0 {
        r.set_ambient(AmbientParams {
            bounces: ab,
            divisions: 32,
            super_samples: 8,
            accuracy: aa,
            ..AmbientParams::default()
        });
    }
    r
}

/// A 64 x 64 render (fitted to the view) with `-ps 2 -pj .67`.
fn render(r: &Renderer, vf: &str, threads: usize) -> FrameResult {
    common::render_on(r, &common::view(vf), (64, 64), 2, 0.67, 0, threads)
}

/// Renders with the cache off and on (fresh renderers, so the ambient
/// caches start alike) and checks the images are the same bits.
fn same_with_and_without((scene, vf): (&str, &str), ab: u32, aa: f64, threads: usize) {
    let off = render(&load(scene, ab, aa, false), vf, threads);
    let on = render(&load(scene, ab, aa, true), vf, threads);
    let what = format!("{scene} -ab {ab} -aa {aa} on {threads} threads");
    assert_eq!(off.counts.shadow_cache_checks, 0, "{what}: cache off");
    assert!(
        on.counts.shadow_cache_hits > 0,
        "{what}: the cache never hit"
    );
    assert_eq!(on.counts.shadow, off.counts.shadow, "{what}: shadow rays");
    // On one thread the saving is a fixed figure (on two, it depends on
    // which thread traced what).
    assert!(
        threads > 1 || on.counts.intersections < off.counts.intersections,
        "{what}: no intersection saved"
    );
    assert_eq!(on.image.pixels.len(), off.image.pixels.len());
    let differ = on
        .image
        .pixels
        .iter()
        .zip(&off.image.pixels)
        .filter(|(a, b)| a.map(f32::to_bits) != b.map(f32::to_bits))
        .count();
    assert_eq!(differ, 0, "{what}: pixels differ");
}

#[test]
fn conference_at_ab_0_on_one_and_two_threads() {
    same_with_and_without(CONFERENCE, 0, 0.2, 1);
    same_with_and_without(CONFERENCE, 0, 0.2, 2);
}

#[test]
fn conference_at_ab_1() {
    same_with_and_without(CONFERENCE, 1, 0.2, 1);
    // Without the ambient cache, threads give the sequential render.
    same_with_and_without(CONFERENCE, 1, 0.0, 2);
}

#[test]
fn cornell_at_ab_0_and_ab_1() {
    same_with_and_without(CORNELL, 0, 0.2, 1);
    same_with_and_without(CORNELL, 0, 0.2, 2);
    same_with_and_without(CORNELL, 1, 0.2, 1);
    same_with_and_without(CORNELL, 1, 0.0, 2);
}
