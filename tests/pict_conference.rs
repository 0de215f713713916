//! The conference room at `-ab 0` rendered as 16 scanbar pieces in random
//! order, as 16 clients would (one memo each): a piece whose neighbour
//! above is done gets the shared base line, the others speculate and are
//! reconciled when it arrives. The image is bit-identical to the
//! sequential `render_frame`, the traced primary pixels are the same set,
//! and what speculating costs in extra primary rays is reported and small
//! (issue 5, DESIGN.md section 3).

mod common;

use radfarm::image::Image;
use radfarm::pict::{reconcile, render_bars, scanbars, BarsOutput, Memo, PictParams};
use radfarm::raytrace::RenderOptions;
use radfarm::render::{render_frame, FrameRays};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use std::collections::{HashMap, HashSet};
use std::ops::Range;

const PIECES: usize = 16;

/// Cut `n` bars into `k` non-empty runs at random places.
fn partition(n: usize, k: usize, rng: &mut Pcg64) -> Vec<Range<usize>> {
    let mut cuts: Vec<usize> = (1..n).collect();
    cuts.shuffle(rng);
    let mut cuts: Vec<usize> = cuts.into_iter().take(k - 1).collect();
    cuts.sort_unstable();
    let bounds: Vec<usize> = std::iter::once(0).chain(cuts).chain([n]).collect();
    bounds.windows(2).map(|w| w[0]..w[1]).collect()
}

/// What the pieces did.
struct Pieces {
    outputs: Vec<BarsOutput>,
    traced: u64,
    added: u64,
    wasted: u64,
    speculated: usize,
}

/// Render `groups` in `order`, one memo per piece; reconcile a speculated
/// piece as soon as the piece above it is final.
fn render_pieces(
    p: &PictParams,
    rays: &FrameRays,
    groups: &[Range<usize>],
    order: &[usize],
) -> Pieces {
    let mut memos = vec![Memo::new(); groups.len()];
    let mut done: HashMap<usize, BarsOutput> = HashMap::new();
    let mut pending: HashMap<usize, BarsOutput> = HashMap::new();
    let (mut added, mut wasted, mut speculated) = (0, 0, 0);
    for &g in order {
        let above = g
            .checked_sub(1)
            .and_then(|a| done.get(&a))
            .map(|o| &o.bottom);
        let out = render_bars(p, groups[g].clone(), above, rays, &mut memos[g]);
        if g > 0 && above.is_none() {
            speculated += 1;
            pending.insert(g, out);
            continue;
        }
        done.insert(g, out);
        // The line this piece finished may release a chain of speculations.
        let mut next = g + 1;
        while let Some(spec) = pending.remove(&next) {
            let line = &done[&(next - 1)].bottom;
            let r = reconcile(p, &spec, line, rays, &mut memos[next]);
            (added, wasted) = (added + r.added, wasted + r.wasted);
            done.insert(next, r.output);
            next += 1;
        }
    }
    assert!(pending.is_empty(), "every speculation reconciled");
    Pieces {
        outputs: (0..groups.len())
            .map(|g| done.remove(&g).unwrap())
            .collect(),
        traced: memos.iter().map(Memo::traced).sum(),
        added,
        wasted,
        speculated,
    }
}

#[test]
fn sixteen_pieces_in_random_order_give_the_sequential_image() {
    let opts = RenderOptions {
        ss: 0.0,
        ..RenderOptions::default()
    };
    let r = common::load(&["scenes/conference/conference.rad"], opts);
    let v = common::view("scenes/conference/overview.vf");
    let (width, height) = v.fit_resolution(160, 120, 1.0);
    let rays = FrameRays {
        renderer: &r,
        view: &v,
        width,
        height,
        jitter: 0.0,
        frame: 0,
    };
    let p = PictParams {
        width,
        height,
        ps: 4,
        pt: 0.05,
    };
    let seq = render_frame(&rays, &p, |_, _, _| {});
    let n = scanbars(&p).len();
    let mut memo = Memo::new();
    let all = render_bars(&p, 0..n, None, &rays, &mut memo);
    let seq_samples: HashSet<(u32, u32)> = all.samples.iter().copied().collect();
    assert_eq!(
        seq.counts.primary,
        memo.traced(),
        "render_frame traces as render_bars"
    );

    let mut rng = Pcg64::seed_from_u64(5);
    for trial in 0..2 {
        let groups = partition(n, PIECES, &mut rng);
        let mut order: Vec<usize> = (0..PIECES).collect();
        order.shuffle(&mut rng);
        let pieces = render_pieces(&p, &rays, &groups, &order);
        let mut img = Image::new(width as usize, height as usize);
        let mut samples = HashSet::new();
        for out in &pieces.outputs {
            out.paste(&mut img);
            samples.extend(out.samples.iter().copied());
        }
        assert!(
            img.pixels == seq.image.pixels,
            "trial {trial}: image differs"
        );
        assert_eq!(samples, seq_samples, "trial {trial}: traced pixels differ");
        let primary = seq.counts.primary;
        let extra = pieces.traced - primary;
        eprintln!(
            "trial {trial}: {width}x{height}, {n} bars in {PIECES} pieces, order {order:?}: \
             {} speculated; sequential {primary} primary rays, pieces {}: \
             {extra} extra ({:.3}%), reconciliation traced {} more, {} speculative wasted",
            pieces.speculated,
            pieces.traced,
            100.0 * extra as f64 / primary as f64,
            pieces.added,
            pieces.wasted,
        );
        assert_eq!(
            extra, pieces.wasted,
            "extra rays are the wasted speculation"
        );
        assert!(
            (extra as f64) < 0.01 * primary as f64,
            "{extra} extra of {primary}"
        );
    }
}
