//! Unit tests of the sampling rule and the piece API.

use super::*;
use std::collections::HashSet;

/// A picture with a smooth gradient, a sharp-edged disc and sparse bright
/// single-pixel dots, so refinement matters.
pub(super) struct Scene {
    pub width: u32,
    pub height: u32,
}

impl PixelSource for Scene {
    fn trace(&self, x: u32, y: u32) -> Color {
        let (u, v) = (
            f64::from(x) / f64::from(self.width),
            f64::from(y) / f64::from(self.height),
        );
        let mut c = Color::new(0.2 + 0.5 * u, 0.3 + 0.4 * v, 0.5);
        if (u - 0.4).powi(2) + (v - 0.6).powi(2) < 0.06 {
            c *= 4.0;
        }
        if (x * 7 + y * 13) % 61 == 0 {
            c += Color::splat(30.0);
        }
        c
    }
}

struct Flat;
impl PixelSource for Flat {
    fn trace(&self, _x: u32, _y: u32) -> Color {
        Color::new(0.5, 0.25, 1.0)
    }
}

pub(super) fn params(width: u32, height: u32, ps: u32) -> PictParams {
    PictParams {
        width,
        height,
        ps,
        pt: 0.05,
    }
}

fn all_samples(p: &PictParams, src: &impl PixelSource) -> (BarsOutput, Memo) {
    let mut memo = Memo::new();
    let n = scanbars(p).len();
    (render_bars(p, 0..n, None, src, &mut memo), memo)
}

#[test]
fn steps_follow_rpict_for_ps_1_to_8() {
    let want = [
        (1, 1),
        (3, 1),
        (4, 2),
        (6, 3),
        (7, 4),
        (8, 4),
        (10, 5),
        (11, 6),
    ];
    for (ps, (h, y)) in (1..=8).zip(want) {
        let p = params(10, 10, ps);
        assert_eq!((p.hstep(), p.ystep()), (h, y), "-ps {ps}");
    }
    assert_eq!(params(10, 10, 0).psample(), 1);
    assert_eq!(params(10, 10, 40).psample(), MAXDIV);
    assert_eq!(
        (params(1, 1, 40).hstep(), params(1, 1, 40).ystep()),
        (23, 11)
    );
}

#[test]
fn scanbars_run_top_down_and_end_at_row_0() {
    let tops = |h: u32| -> Vec<(u32, u32)> {
        scanbars(&params(5, h, 4))
            .iter()
            .map(|b| (b.top, b.bottom))
            .collect()
    };
    assert_eq!(tops(10), vec![(9, 6), (6, 3), (3, 0)]);
    assert_eq!(tops(8), vec![(7, 4), (4, 1), (1, 0)]);
    assert_eq!(tops(2), vec![(1, 0)]);
    assert_eq!(tops(1), vec![(0, 0)]);
    assert!(tops(0).is_empty());
    assert!(scanbars(&params(0, 5, 4)).is_empty());
    for h in 1..40 {
        let rows: Vec<u32> = scanbars(&params(3, h, 5))
            .iter()
            .flat_map(|b| b.rows().rev())
            .collect();
        assert_eq!(rows, (0..h).rev().collect::<Vec<_>>(), "height {h}");
    }
}

#[test]
fn ps_1_traces_every_pixel_exactly_once() {
    for (w, h) in [(1, 1), (1, 7), (7, 1), (13, 9), (40, 33)] {
        let p = params(w, h, 1);
        let (out, memo) = all_samples(
            &p,
            &Scene {
                width: w,
                height: h,
            },
        );
        let set: HashSet<_> = out.samples.iter().collect();
        assert_eq!(
            set.len(),
            out.samples.len(),
            "{w}x{h}: a pixel sampled twice"
        );
        assert_eq!(memo.traced(), u64::from(w * h), "{w}x{h}");
        let (image, stats) = render_image(
            &p,
            &Scene {
                width: w,
                height: h,
            },
        );
        assert_eq!(stats.traced, u64::from(w * h));
        let src = Scene {
            width: w,
            height: h,
        };
        for (x, y) in (0..w).flat_map(|x| (0..h).map(move |y| (x, y))) {
            let t = src.trace(x, y);
            let row = (h - 1 - y) as usize;
            assert_eq!(
                image.get(x as usize, row),
                [t.x as f32, t.y as f32, t.z as f32]
            );
        }
    }
}

#[test]
fn constant_image_traces_only_the_base_grid() {
    // With nothing to refine, only the grid and what the density budget
    // forces are traced; the budget halves line to line (from rpict's
    // initial hstep), so well below the top and away from the edges (where
    // rpict's odd lines always record hstep in the first entry) only grid
    // points remain.
    for ps in 2..=8 {
        let (w, h) = (97, 80);
        let p = params(w, h, ps);
        let (out, _) = all_samples(&p, &Flat);
        let (hs, bars) = (p.hstep(), scanbars(&p));
        let got: HashSet<(u32, u32)> = out.samples.iter().copied().collect();
        for (j, y) in std::iter::once(h - 1)
            .chain(bars.iter().map(|b| b.bottom))
            .enumerate()
        {
            let start = if line_is_odd(j) { hs } else { hs / 2 };
            let grid: HashSet<u32> = std::iter::once(0)
                .chain((start..w - 1).step_by(hs as usize))
                .chain(std::iter::once(w - 1))
                .collect();
            for &x in &grid {
                assert!(got.contains(&(x, y)), "-ps {ps}: grid pixel ({x}, {y})");
            }
            if j >= 5 {
                for x in 2 * hs..w - 2 * hs {
                    assert_eq!(
                        got.contains(&(x, y)),
                        grid.contains(&x),
                        "-ps {ps} ({x},{y})"
                    );
                }
            }
        }
        let base: HashSet<u32> = std::iter::once(h - 1)
            .chain(bars.iter().map(|b| b.bottom))
            .collect();
        for &(x, y) in &got {
            assert!(base.contains(&y) || x < 2, "-ps {ps}: interior ({x}, {y})");
        }
        let img = render_image(&p, &Flat).0;
        assert!(img.pixels.iter().all(|c| *c == [0.5, 0.25, 1.0]));
    }
}

#[test]
fn speculation_then_reconcile_matches_the_sequential_bars() {
    let p = params(83, 70, 4);
    let src = Scene {
        width: 83,
        height: 70,
    };
    let n = scanbars(&p).len();
    let (seq, _) = all_samples(&p, &src);
    let mut memo_a = Memo::new();
    let upper = render_bars(&p, 0..9, None, &src, &mut memo_a);
    let mut memo_b = Memo::new();
    let spec = render_bars(&p, 9..n, None, &src, &mut memo_b);
    assert!(spec.speculation.is_some());
    let fixed = reconcile(&p, &spec, &upper.bottom, &src, &mut memo_b);
    assert!(fixed.output.speculation.is_none());
    assert_eq!(fixed.output.bottom, seq.bottom);
    let rows = upper.rows() as usize * 83;
    assert_eq!(&seq.pixels[..rows], &upper.pixels[..]);
    assert_eq!(&seq.pixels[rows..], &fixed.output.pixels[..]);
    let spec_set: HashSet<_> = spec.samples.iter().collect();
    let fixed_set: HashSet<_> = fixed.output.samples.iter().collect();
    assert_eq!(
        fixed.added as usize,
        fixed_set.difference(&spec_set).count()
    );
    assert_eq!(
        memo_b.traced(),
        fixed.output.samples.len() as u64 + fixed.wasted
    );
    assert_eq!(
        memo_a.traced() + memo_b.traced(),
        seq.samples.len() as u64 + fixed.wasted
    );
}

#[test]
fn base_line_round_trips_through_serde() {
    let p = params(30, 20, 4);
    let (out, _) = all_samples(
        &p,
        &Scene {
            width: 30,
            height: 20,
        },
    );
    let bytes = rmp_serde::to_vec(&out).unwrap();
    assert_eq!(rmp_serde::from_slice::<BarsOutput>(&bytes).unwrap(), out);
    let bytes = rmp_serde::to_vec(&out.bottom).unwrap();
    assert_eq!(
        rmp_serde::from_slice::<BaseLine>(&bytes).unwrap(),
        out.bottom
    );
}

/// Draws a bright "source" at (10, 10) and at every pixel of the top row.
struct Dot;
impl PixelSource for Dot {
    fn trace(&self, _x: u32, _y: u32) -> Color {
        Color::ONE
    }
    fn draw_sources(&self, region: &mut SourceRegion<'_>) {
        for y in region.y0..region.y0 + region.rows() {
            for x in region.x0..region.x0 + region.width {
                if (x, y) == (10, 10) || y == 19 {
                    *region.get_mut(x, y) = Color::splat(100.0);
                }
            }
        }
    }
}

#[test]
fn sources_are_drawn_after_filling_but_not_on_the_top_row() {
    let p = params(20, 20, 4);
    let (img, _) = render_image(&p, &Dot);
    assert_eq!(img.get(10, 9), [100.0; 3]);
    assert_eq!(img.get(11, 9), [1.0; 3]);
    assert!((0..20).all(|x| img.get(x, 0) == [1.0; 3]));
}
