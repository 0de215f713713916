//! Any partition of the scanbars, rendered in any order with the shared
//! base lines passed along or arriving late (speculate, then reconcile),
//! samples the same pixels and gives the same image as the sequential
//! render (issue 5, DESIGN.md section 3).

use proptest::prelude::*;
use radfarm::color::Color;
use radfarm::image::Image;
use radfarm::pict::{
    reconcile, render_bars, render_image, scanbars, speculate_bars, BarsOutput, BaseLine, Memo,
    PictParams, PixelSource, SourceRegion,
};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::collections::{HashMap, HashSet};
use std::ops::Range;

/// Smooth gradients, a sharp-edged disc, a straight edge, faint noise and
/// sparse one-pixel bright dots; single-pixel "sources" drawn in afterwards.
struct Synthetic {
    width: f64,
    height: f64,
}

fn hash(x: u32, y: u32) -> u64 {
    let mut z = (u64::from(x) << 32 | u64::from(y)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z ^= z >> 29;
    z = z.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z ^ (z >> 32)
}

impl PixelSource for Synthetic {
    fn trace(&self, x: u32, y: u32) -> Color {
        let (u, v) = (f64::from(x) / self.width, f64::from(y) / self.height);
        let mut c = Color::new(0.3 + 0.2 * u, 0.4 + 0.1 * v, 0.35 + 0.1 * (u * v));
        if (u - 0.35).powi(2) + (v - 0.55).powi(2) < 0.05 {
            c *= 3.0;
        }
        if u + 0.5 * v > 0.9 {
            c *= 0.4;
        }
        let h = hash(x, y);
        c *= 1.0 + 0.02 * ((h & 0xff) as f64 / 255.0);
        if h % 401 == 0 {
            c += Color::splat(50.0);
        }
        c
    }

    fn draw_sources(&self, region: &mut SourceRegion<'_>) {
        for y in region.y0..region.y0 + region.rows() {
            for x in region.x0..region.x0 + region.width {
                if hash(y, x) % 997 == 0 {
                    let p = region.get_mut(x, y);
                    *p = *p * 0.5 + Color::splat(40.0);
                }
            }
        }
    }
}

/// What a distributed render of one partition did.
struct Outcome {
    /// The final output of each group of bars, by group.
    outputs: Vec<BarsOutput>,
    /// Primary rays traced over all simulated clients.
    traced: u64,
    /// Pixels speculation traced in vain.
    wasted: u64,
    /// Pieces that speculated.
    speculated: usize,
}

/// Render `groups` in `order` on `clients` clients (one memo each), each
/// group's line above passed along when ready unless `late[g]`, else
/// speculated (from `guess[g]` if given) and reconciled as soon as the
/// true line is there.
struct Plan {
    groups: Vec<Range<usize>>,
    order: Vec<usize>,
    late: Vec<bool>,
    guess: Vec<Option<Vec<u8>>>,
    client: Vec<usize>,
    clients: usize,
}

fn distributed(p: &PictParams, src: &Synthetic, plan: &Plan) -> Outcome {
    let Plan {
        groups,
        order,
        late,
        guess,
        client,
        clients,
    } = plan;
    let clients = *clients;
    let mut memos = vec![Memo::new(); clients];
    let mut done: HashMap<usize, BarsOutput> = HashMap::new();
    let mut pending: Vec<(usize, BarsOutput)> = Vec::new();
    let (mut wasted, mut speculated) = (0, 0);
    for &g in order {
        let memo = &mut memos[client[g]];
        let above: Option<&BaseLine> = if g == 0 {
            None
        } else {
            done.get(&(g - 1)).map(|o| &o.bottom)
        };
        if g == 0 || (above.is_some() && !late[g]) {
            let out = render_bars(p, groups[g].clone(), above, src, memo);
            assert!(out.speculation.is_none());
            done.insert(g, out);
        } else {
            let out = match &guess[g] {
                None => render_bars(p, groups[g].clone(), None, src, memo),
                Some(d) => speculate_bars(p, groups[g].clone(), d.clone(), src, memo),
            };
            assert!(out.speculation.is_some());
            speculated += 1;
            pending.push((g, out));
        }
        // Lines that have arrived reconcile the pieces waiting for them.
        while let Some(i) = pending
            .iter()
            .position(|(g, _)| done.contains_key(&(g - 1)))
        {
            let (g, spec) = pending.swap_remove(i);
            let line = &done[&(g - 1)].bottom;
            let fixed = reconcile(p, &spec, line, src, &mut memos[client[g]]);
            wasted += fixed.wasted;
            done.insert(g, fixed.output);
        }
    }
    assert!(pending.is_empty());
    let outputs = (0..groups.len())
        .map(|g| done.remove(&g).unwrap())
        .collect();
    Outcome {
        outputs,
        traced: memos.iter().map(Memo::traced).sum(),
        wasted,
        speculated,
    }
}

/// A random partition of the bars with a random order, lateness and
/// client assignment (and with `own_guesses` some speculative pieces start
/// from their own density guesses); checks it against the sequential render.
fn check_partition(p: &PictParams, seed: u64, own_guesses: bool) -> Outcome {
    let src = Synthetic {
        width: f64::from(p.width),
        height: f64::from(p.height),
    };
    let n = scanbars(p).len();
    let mut memo = Memo::new();
    let seq = render_bars(p, 0..n, None, &src, &mut memo);
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut cuts: Vec<usize> = (1..n).filter(|_| rng.random_bool(0.3)).collect();
    cuts.insert(0, 0);
    cuts.push(n);
    let groups: Vec<Range<usize>> = cuts.windows(2).map(|c| c[0]..c[1]).collect();
    let mut order: Vec<usize> = (0..groups.len()).collect();
    order.shuffle(&mut rng);
    let late: Vec<bool> = groups.iter().map(|_| rng.random_bool(0.3)).collect();
    let clients = rng.random_range(1..=3);
    let client: Vec<usize> = groups
        .iter()
        .map(|_| rng.random_range(0..clients))
        .collect();
    let (hstep, dlen) = (p.hstep(), seq.bottom.density.len());
    let guess = groups
        .iter()
        .map(|_| match rng.random_range(0..4) {
            _ if !own_guesses => None,
            0 => Some(vec![hstep as u8; dlen]),
            1 => Some(
                (0..dlen)
                    .map(|_| rng.random_range(0..=hstep as u8))
                    .collect(),
            ),
            _ => None,
        })
        .collect();
    let plan = Plan {
        groups,
        order,
        late,
        guess,
        client,
        clients,
    };
    let out = distributed(p, &src, &plan);

    let mut pixels = Vec::new();
    let mut samples = HashSet::new();
    for o in &out.outputs {
        pixels.extend_from_slice(&o.pixels);
        for s in &o.samples {
            assert!(samples.insert(*s), "{s:?} sampled by two pieces");
        }
    }
    assert_eq!(pixels.len(), seq.pixels.len());
    for (i, (a, b)) in pixels.iter().zip(&seq.pixels).enumerate() {
        let (x, row) = (i as u32 % p.width, i as u32 / p.width);
        assert!(a == b, "pixel ({x}, y={}) {a} != {b}", seq.y_top - row);
    }
    let seq_set: HashSet<(u32, u32)> = seq.samples.iter().copied().collect();
    assert_eq!(samples, seq_set);
    assert_eq!(memo.traced(), seq.samples.len() as u64);
    assert_eq!(
        out.traced,
        memo.traced() + out.wasted,
        "rays beyond the waste"
    );
    assert_eq!(out.outputs.last().unwrap().bottom, seq.bottom);
    // The pieces pasted into a picture make the sequential image.
    let mut image = Image::new(p.width as usize, p.height as usize);
    for o in &out.outputs {
        o.paste(&mut image);
    }
    assert!(image == render_image(p, &src).0, "assembled image");
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn any_partition_matches_the_sequential_render(
        width in 1u32..=300,
        height in 1u32..=300,
        ps in 1u32..=8,
        pt in 0.0f64..0.3,
        seed in any::<u64>(),
    ) {
        check_partition(&PictParams { width, height, ps, pt }, seed, true);
    }
}

/// Reports what speculation costs on full-size partitions: the rays traced
/// in vain against the sequential render's primary rays, with the default
/// guess (no forced refinement) and with pieces' own guesses mixed in.
#[test]
fn reconciliation_extra_pixels_are_counted() {
    for own_guesses in [false, true] {
        let (mut traced, mut wasted, mut speculated) = (0, 0, 0);
        for (seed, ps) in (0..8).zip([2, 3, 4, 4, 5, 6, 7, 8]) {
            let p = PictParams {
                width: 300,
                height: 300,
                ps,
                pt: 0.05,
            };
            let out = check_partition(&p, seed, own_guesses);
            traced += out.traced - out.wasted;
            wasted += out.wasted;
            speculated += out.speculated;
        }
        eprintln!(
            "reconciliation (own guesses: {own_guesses}): {speculated} speculative pieces \
             traced {wasted} pixels in vain against {traced} primary rays ({:.2}%)",
            100.0 * wasted as f64 / traced as f64
        );
        assert!(speculated > 0);
        if own_guesses {
            assert!(wasted > 0, "the forced guesses should waste rays");
        }
    }
}
