//! The actor system wired to the renderer: on the conference room at
//! -ab 0, `static` and `scanbar` with 1, 2 and 4 local clients give the
//! sequential image bit for bit, with the same primary rays; `window`
//! covers every pixel once.

mod common;

use common::{load, view};
use radfarm::farm::{render_farm, FarmConfig, RenderSettings, Strategy, WINDOW_ORDER_SEED};
use radfarm::pict::PictParams;
use radfarm::raytrace::RenderOptions;
use radfarm::render::{render_frame, seeded_frame, FrameRays};
use radfarm::view::View;
use radfarm_actors::{CostMeasure, WindowOrder};
use std::sync::Arc;

fn farm(strategy: Strategy, clients: u32) -> FarmConfig {
    FarmConfig {
        strategy,
        windows: 16,
        order: WindowOrder::Random(WINDOW_ORDER_SEED),
        clients,
        client_threads: Some(2),
        estimate_rays: 5,
        estimate_by: CostMeasure::Intersections,
        balance: true,
        listen: None,
    }
}

/// rpict's settings (`-pj .67`, ambient values shared in batches of 16)
/// for one view at `params`.
fn settings(view: &View, params: PictParams) -> RenderSettings {
    RenderSettings {
        views: vec![view.clone()],
        pict: params,
        jitter: 0.67,
        ..RenderSettings::default()
    }
}

#[test]
fn static_and_scanbar_reproduce_the_sequential_render() {
    let r = Arc::new(load(
        &["scenes/conference/conference.rad"],
        RenderOptions::default(),
    ));
    let v = view("scenes/conference/overview.vf");
    let (width, height) = v.fit_resolution(120, 120, 1.0);
    let params = PictParams {
        width,
        height,
        ps: 4,
        pt: 0.05,
    };
    let rays = FrameRays {
        renderer: &r,
        view: &v,
        width,
        height,
        jitter: 0.67,
        frame: 0,
    };
    let seq = render_frame(&rays, &params, |_, _, _| {});
    for strategy in [Strategy::Static, Strategy::Scanbar] {
        for clients in [1, 2, 4] {
            let out = render_farm(
                &farm(strategy, clients),
                vec![r.clone()],
                &settings(&v, params),
                None,
            )
            .expect("farm render");
            let what = format!("{strategy:?} with {clients} clients");
            assert_eq!(out.frames.len(), 1);
            assert!(
                out.frames[0] == seq.image,
                "{what}: image differs from the sequential render"
            );
            assert_eq!(
                out.counts.primary, seq.counts.primary,
                "{what}: primary rays"
            );
            eprintln!(
                "{what}: {} primary rays (sequential {}), {} lines relayed",
                out.counts.primary, seq.counts.primary, out.stats.lines_relayed
            );
        }
    }
}

#[test]
fn windows_cover_the_picture_and_stay_close_to_it() {
    let r = Arc::new(load(
        &["scenes/cornell/cornell.rad"],
        RenderOptions::default(),
    ));
    let v = view("scenes/cornell/front.vf");
    let params = PictParams {
        width: 96,
        height: 96,
        ps: 4,
        pt: 0.05,
    };
    let rays = FrameRays {
        renderer: &r,
        view: &v,
        width: 96,
        height: 96,
        jitter: 0.67,
        frame: 0,
    };
    let seq = render_frame(&rays, &params, |_, _, _| {});
    let out = render_farm(
        &farm(Strategy::Window, 2),
        vec![r.clone()],
        &settings(&v, params),
        None,
    )
    .unwrap();
    let c = radfarm::image::compare::compare(&out.frames[0], &seq.image, None).unwrap();
    // Windows restart rpict's pattern, so they trace more rays and differ a
    // little where interpolation differs; never a missing piece.
    assert!(out.counts.primary >= seq.counts.primary);
    assert!(
        c.mean_rel_error < 0.02,
        "window image off by {}",
        c.mean_rel_error
    );
    assert_eq!(out.stats.pieces, 16);
}

#[test]
fn the_seed_reaches_the_farms_random_numbers() {
    let r = Arc::new(load(
        &["scenes/cornell/cornell.rad"],
        RenderOptions::default(),
    ));
    let v = view("scenes/cornell/front.vf");
    let params = PictParams {
        width: 48,
        height: 48,
        ps: 4,
        pt: 0.05,
    };
    let seeded = |seed: u32| FrameRays {
        renderer: &r,
        view: &v,
        width: 48,
        height: 48,
        jitter: 0.67,
        frame: seeded_frame(0, seed),
    };
    let plain = render_frame(&seeded(0), &params, |_, _, _| {});
    let seq = render_frame(&seeded(9), &params, |_, _, _| {});
    assert!(seq.image != plain.image, "--seed 9 changes the picture");
    let s = RenderSettings {
        seed: 9,
        ..settings(&v, params)
    };
    let out = render_farm(&farm(Strategy::Scanbar, 2), vec![r.clone()], &s, None).unwrap();
    assert!(
        out.frames[0] == seq.image,
        "a farm render with --seed 9 is the sequential one with --seed 9"
    );
}
