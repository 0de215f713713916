//! A frame on several threads of one process, sharing the renderer and its
//! ambient cache (what rpict's `-n` does with processes): the scanbars cut
//! into contiguous groups, one per thread; every group but the first starts
//! without the base line above it (speculating, DESIGN.md section 3) and is
//! reconciled when the group above hands its true bottom line down, so the
//! sampled pixels are those of the sequential render.

use super::{FrameRays, FrameResult};
use crate::image::Image;
use crate::pict::{self, BarsOutput, BaseLine, Memo, PictParams};
use crate::raytrace::{take_counts, RayCounts};
use std::ops::Range;
use std::sync::mpsc;

/// `bars` scanbars cut into at most `n` contiguous groups of nearly equal
/// size (earlier groups one bar longer), none empty.
pub fn bar_groups(bars: usize, n: usize) -> Vec<Range<usize>> {
    let n = n.clamp(1, bars.max(1));
    let (each, extra) = (bars / n, bars % n);
    let mut start = 0;
    (0..n)
        .map(|g| {
            let len = each + usize::from(g < extra);
            let r = start..start + len;
            start += len;
            r
        })
        .filter(|r| !r.is_empty())
        .collect()
}

/// One thread's group: rendered (speculatively unless it is the first),
/// then reconciled with the line `above` receives, its own bottom line
/// sent on through `below`.
fn render_group(
    rays: &FrameRays,
    params: &PictParams,
    group: Range<usize>,
    above: Option<mpsc::Receiver<BaseLine>>,
    below: mpsc::Sender<BaseLine>,
) -> (BarsOutput, RayCounts) {
    let _ = take_counts();
    let mut memo = Memo::new();
    let mut out = pict::render_bars(params, group, None, rays, &mut memo);
    if let Some(rx) = above {
        // The thread above has hung up only if it panicked; that panic is
        // reported when the scope joins it.
        if let Ok(line) = rx.recv() {
            out = pict::reconcile(params, &out, &line, rays, &mut memo).output;
        }
    }
    let _ = below.send(out.bottom.clone());
    (out, take_counts())
}

/// Renders a whole frame with `threads` threads sharing `rays.renderer`
/// (and so its ambient cache). Pixels are sampled as by [`super::render_frame`];
/// with the ambient calculation off the image is identical to it. The
/// counts are every thread's, merged.
pub fn render_frame_threads(rays: &FrameRays, params: &PictParams, threads: usize) -> FrameResult {
    let groups = bar_groups(pict::scanbars(params).len(), threads);
    let outputs: Vec<(BarsOutput, RayCounts)> = std::thread::scope(|s| {
        let mut above = None;
        let mut handles = Vec::with_capacity(groups.len());
        for g in &groups {
            let (tx, rx) = mpsc::channel();
            let from_above = above.replace(rx);
            let g = g.clone();
            handles.push(s.spawn(move || render_group(rays, params, g, from_above, tx)));
        }
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let mut image = Image::new(params.width as usize, params.height as usize);
    let mut counts = RayCounts::default();
    let mut nonfinite = 0;
    for (out, c) in &outputs {
        nonfinite += out.paste(&mut image);
        counts.merge(c);
    }
    nonfinite += counts.nonfinite;
    FrameResult {
        image,
        counts,
        nonfinite,
    }
}

#[cfg(test)]
mod tests {
    use super::bar_groups;

    #[test]
    fn groups_cover_the_bars_in_order() {
        assert_eq!(bar_groups(10, 3), vec![0..4, 4..7, 7..10]);
        assert_eq!(bar_groups(2, 5), vec![0..1, 1..2]);
        assert_eq!(bar_groups(7, 1), vec![0..7]);
        assert_eq!(bar_groups(0, 4), Vec::<std::ops::Range<usize>>::new());
    }
}
