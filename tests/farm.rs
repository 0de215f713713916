//! The actor system wired to the renderer: on the conference room at
//! -ab 0, `static` and `scanbar` with 1, 2 and 4 local clients give the
//! sequential image bit for bit, with the same primary rays; `window`
//! covers every pixel once.

mod common;

use common::{load, view};
use radfarm::cli::args::Switch;
use radfarm::cli::distributed::{render_farm, EstimateBy, FarmArgs, Order, Strategy};
use radfarm::pict::PictParams;
use radfarm::raytrace::RenderOptions;
use radfarm::render::{render_frame, FrameRays};
use std::sync::Arc;

fn farm(strategy: Strategy, clients: u32) -> FarmArgs {
    FarmArgs {
        strategy: Some(strategy),
        windows: 16,
        order: Order::Random,
        clients,
        client_threads: Some(2),
        estimate_rays: 5,
        estimate_by: EstimateBy::Intersections,
        balance: Switch::On,
        ambient_share: Switch::On,
        listen: Default::default(),
        ambient_batch: 16,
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
                vec![v.clone()],
                params,
                0.67,
                None,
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
        vec![v.clone()],
        params,
        0.67,
        None,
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
