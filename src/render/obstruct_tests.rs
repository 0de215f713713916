//! The shadow cache answers as the full shadow test: a remembered blocker
//! stops a ray only where it is opaque, on the ray's side, and nearer
//! than the source.

use super::obstruct::{forget_blockers, remember};
use super::{BvhTracer, Renderer};
use crate::color::Color;
use crate::random::RandomKey;
use crate::raytrace::{take_counts, Ray};
use crate::raytrace::{RayState, RenderOptions, Tracer};
use crate::scene::{parse_str, LoadOptions};
use glam::DVec3;

/// A 20 m square lamp at z = 10 facing down, and 1 m squares at z = 5
/// (`z` given) centred on x = 0, 2, 4, ... in the order listed.
fn scene(squares: &[(&str, f64)], extra: &str, bv: bool) -> Renderer {
    let mut text = String::from(
        "void light lamp 0 0 3 10 10 10\n\
         lamp polygon ceiling 0 0 12 -10 -10 10 -10 10 10 10 10 10 10 -10 10\n\
         void plastic paint 0 0 5 .5 .5 .5 0 0\n\
         void trans clear 0 0 7 .8 .8 .8 0 0 .9 1\n\
         void glass pane 0 0 3 .9 .9 .9\n",
    );
    text.push_str(extra);
    for (i, (mat, z)) in squares.iter().enumerate() {
        let (x0, x1) = (2.0 * i as f64 - 0.5, 2.0 * i as f64 + 0.5);
        // Counter-clockwise from above: the normal points up (+z).
        text.push_str(&format!(
            "{mat} polygon sq{i} 0 0 12 {x0} -.5 {z} {x1} -.5 {z} {x1} .5 {z} {x0} .5 {z}\n"
        ));
    }
    let loaded = parse_str(&text, "test.rad", &LoadOptions::default()).expect("scene");
    let opts = RenderOptions {
        bv,
        ..RenderOptions::default()
    };
    Renderer::new(loaded.scene, opts).expect("renderer")
}

/// The shadow test from (x, 0, z0) straight up to the lamp, after
/// remembering surface `cached` (if any) for the lamp: its transmission
/// and whether the cache answered it.
fn shadow_up(r: &Renderer, x: f64, z0: f64, cached: Option<u32>) -> (Color, bool) {
    forget_blockers();
    let ray = Ray::new(DVec3::new(x, 0.0, z0), DVec3::Z);
    if let Some(s) = cached {
        remember(0, r.shadow_bin(0, &ray), s);
    }
    let _ = take_counts();
    let tmax = r.sources.sources[0].aim(ray.org, ray.dir).expect("aimed");
    let mut t = tracer(r);
    let c = t.shadow(&ray, None, tmax, &RayState::primary().shadow(0));
    (c, take_counts().shadow_cache_hits == 1)
}

/// The surface id of square `i` (the lamp is surface 0).
/// A primary-ray tracer over `r`.
fn tracer(r: &Renderer) -> BvhTracer<'_> {
    BvhTracer {
        renderer: r,
        key: RandomKey::pixel(0, 0, 0, 0),
        next_child: 0,
        tmax: f64::INFINITY,
        level: 0,
        origin: None,
    }
}

fn sq(i: u32) -> u32 {
    i + 1
}

#[test]
fn a_remembered_opaque_blocker_answers_and_is_remembered() {
    let r = scene(&[("paint", 5.0)], "", true);
    assert_eq!(shadow_up(&r, 0.0, 0.0, Some(sq(0))), (Color::ZERO, true));
    // Without it the full walk answers the same and remembers the square.
    let (c, hit) = shadow_up(&r, 0.0, 0.0, None);
    assert_eq!((c, hit), (Color::ZERO, false));
    let ray = Ray::new(DVec3::new(0.1, 0.0, 0.0), DVec3::Z);
    let mut t = tracer(&r);
    let _ = take_counts();
    assert_eq!(
        t.shadow(&ray, None, 10.0, &RayState::primary().shadow(0)),
        Color::ZERO
    );
    assert_eq!(take_counts().shadow_cache_hits, 1, "remembered by the walk");
}

#[test]
fn transmitting_blockers_are_never_taken_for_opaque_ones() {
    let r = scene(&[("clear", 5.0), ("pane", 5.0)], "", true);
    for i in 0..2 {
        let x = 2.0 * f64::from(i);
        let (c, hit) = shadow_up(&r, x, 0.0, Some(sq(i)));
        assert!(!hit, "square {i} answered from the cache");
        assert!(c.max_element() > 0.1, "square {i}: {c}");
        assert!(!r.blockers.may_block(sq(i)), "square {i}");
    }
    assert!(
        r.blockers.may_block(0),
        "the lamp blocks other sources' rays"
    );
}

#[test]
fn a_blocker_beyond_the_source_or_behind_the_origin_does_not_block() {
    let r = scene(&[("paint", 12.0), ("paint", -1.0)], "", true);
    for i in 0..2 {
        let (c, hit) = shadow_up(&r, 2.0 * f64::from(i), 0.0, Some(sq(i)));
        assert_eq!((c, hit), (Color::ONE, false), "square {i}");
    }
}

#[test]
fn a_back_face_blocks_with_and_without_bv() {
    // The square's normal points up, the ray comes from below: rtrace 6.0a
    // blocks the shadow ray under -bv- too (normal.c stops shadow rays
    // before it looks at the back).
    let open = scene(&[("paint", 5.0)], "", false);
    assert_eq!(shadow_up(&open, 0.0, 0.0, Some(sq(0))), (Color::ZERO, true));
    let closed = scene(&[("paint", 5.0)], "", true);
    assert_eq!(
        shadow_up(&closed, 0.0, 0.0, Some(sq(0))),
        (Color::ZERO, true)
    );
}

#[test]
fn the_lamp_itself_and_the_surface_left_are_not_blockers() {
    let r = scene(&[("paint", 5.0)], "", true);
    // Remembering the lamp for its own rays: the walk answers, clear.
    assert_eq!(shadow_up(&r, 4.0, 0.0, Some(0)), (Color::ONE, false));
    // A ray leaving the square itself is not stopped by it.
    forget_blockers();
    let ray = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::Z);
    remember(0, r.shadow_bin(0, &ray), sq(0));
    let mut t = tracer(&r);
    let c = t.shadow(&ray, Some(sq(0)), 5.0, &RayState::primary().shadow(0));
    assert_eq!(c, Color::ONE);
}

#[test]
fn no_blocker_is_kept_where_antimatter_or_a_dielectric_is() {
    let clip = scene(
        &[("paint", 5.0)],
        "void antimatter hole 1 paint 0 0\n",
        true,
    );
    assert!(!clip.blockers.may_block(sq(0)));
    assert_eq!(
        shadow_up(&clip, 0.0, 0.0, Some(sq(0))),
        (Color::ZERO, false)
    );
    let bent = scene(
        &[("paint", 5.0)],
        "void dielectric water 0 0 5 .9 .9 .9 1.33 0\n",
        true,
    );
    assert!(!bent.blockers.may_block(sq(0)));
}
