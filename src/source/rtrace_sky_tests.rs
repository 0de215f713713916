//! An illum window with a glass alternate under a glowing sky (a distant
//! glow), against rtrace 6.0a (command in rtrace_refs_tests.rs).

use super::rtrace_refs_tests::{check, rays};
use crate::scene::SceneDescription;
use crate::testkit::{prim, LitScene, Shape};
use glam::DVec3;

/// `void glow skyglow 0 0 4 .9 .9 1.15 0`, `skyglow source sky 0 0 4 0 0 1 180`,
/// `void glass pane 0 0 3 .96 .96 .96`, `void illum win 1 pane 0 3 5 5 5`,
/// `win polygon w 0 0 12 -.5 -.5 1 -.5 .5 1 .5 .5 1 .5 -.5 1` (facing down),
/// grey plastic .5 ground ring.
#[test]
fn illum_window_under_sky_matches_rtrace() {
    let mut s = SceneDescription::default();
    let sg = prim(&mut s, None, "glow", "skyglow", &[], &[0.9, 0.9, 1.15, 0.0]);
    let sky = prim(
        &mut s,
        Some(sg),
        "source",
        "sky",
        &[],
        &[0.0, 0.0, 1.0, 180.0],
    );
    let _pane = prim(&mut s, None, "glass", "pane", &[], &[0.96; 3]);
    let win = prim(&mut s, None, "illum", "win", &["pane"], &[5.0; 3]);
    let v = [
        [-0.5, -0.5, 1.0],
        [-0.5, 0.5, 1.0],
        [0.5, 0.5, 1.0],
        [0.5, -0.5, 1.0],
    ];
    let w = prim(&mut s, Some(win), "polygon", "w", &[], &v.concat());
    let grey = prim(
        &mut s,
        None,
        "plastic",
        "grey",
        &[],
        &[0.5, 0.5, 0.5, 0.0, 0.0],
    );
    let ground = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1000.0];
    let g = prim(&mut s, Some(grey), "ring", "ground", &[], &ground);
    let mut lit = LitScene::build(&s, &[(u32::MAX, sky), (0, w), (1, g)]);
    let views = rays(&[
        [0.0, 0.0, 0.5, 0.0, 0.0, 1.0],
        [0.1, 0.0, 0.5, 0.3, 0.0, 1.0],
        [0.0, 0.0, 0.001, 0.0, 0.0, -1.0],
        [2.0, 0.0, 0.001, 0.0, 0.0, -1.0],
        [0.0, 0.0, 2.0, 0.0, 0.0, -1.0],
    ]);
    let want = [
        [0.8558707, 0.8558707, 1.076236],
        [0.8294843, 0.8294843, 1.049636],
        [0.6058743, 0.6058743, 0.6058743],
        [0.03398956, 0.03398956, 0.03398956],
        [0.6048039, 0.6048039, 0.6244568],
    ];
    for irradiance in [false, true] {
        lit.opts.irradiance = irradiance;
        let shapes = vec![
            (
                Shape::Quad {
                    v: v.map(DVec3::from_array),
                },
                win,
            ),
            (Shape::ground(1000.0), grey),
        ];
        let mut tr = lit.tracer(shapes);
        if irradiance {
            let c = tr.view(&views[2]);
            check(c, [3.806820; 3], "illum -i");
            continue;
        }
        for (i, (ray, w)) in views.iter().zip(want).enumerate() {
            check(tr.view(ray), w, &format!("illum ray {i}"));
        }
    }
}
