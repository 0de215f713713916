//! A frame on several threads of one process, sharing the renderer and its
//! ambient cache (what rpict's `-n` does with processes): the scanbars cut
//! into contiguous groups, several per thread, interleaved; every group but
//! the first starts without the base line above it (speculating, DESIGN.md
//! section 3) and is re-rendered through its memo when the group above hands
//! its true bottom line down, so the sampled pixels are those of the
//! sequential render.

use super::{FrameRays, FrameResult};
use crate::image::Image;
use crate::pict::{self, BarsOutput, BaseLine, Memo, PictParams};
use crate::raytrace::{take_counts, RayCounts};
use std::ops::Range;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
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

/// Progress shared by the threads of one frame: bars done in the first
/// pass and rays traced, for the progress bar and `-t` reports.
#[derive(Default)]
pub struct FrameProgress {
    pub bars_done: AtomicUsize,
    pub rays: AtomicU64,
}

/// One group's first pass, bar by bar (so progress can be shown): the
/// first bar without the line above unless the group starts the frame, or
/// its second pass from the true line above, through the same memo, which
/// traces only the pixels the true sampling adds.
fn group_pass(
    rays: &FrameRays,
    params: &PictParams,
    group: &Range<usize>,
    first: Option<BaseLine>,
    memo: &mut Memo,
    progress: Option<&FrameProgress>,
) -> Vec<BarsOutput> {
    let mut line = first;
    let mut outs = Vec::with_capacity(group.len());
    for b in group.clone() {
        let before = crate::raytrace::peek_counts().total();
        let out = pict::render_bars(params, b..b + 1, line.as_ref(), rays, memo);
        line = Some(out.bottom.clone());
        outs.push(out);
        if let Some(p) = progress {
            let spent = crate::raytrace::peek_counts().total() - before;
            p.rays.fetch_add(spent, Ordering::Relaxed);
            p.bars_done.fetch_add(1, Ordering::Relaxed);
        }
    }
    outs
}

/// A group of bars, the channel its true line above arrives on (none for
/// the frame's first group) and the one its own bottom line goes out on.
type GroupJob = (
    Range<usize>,
    Option<mpsc::Receiver<BaseLine>>,
    mpsc::Sender<BaseLine>,
);

/// One thread's share: the groups `mine` (in frame order). First every
/// group is rendered, speculatively where it does not start the frame
/// (the heavy work, spread over the threads by interleaving the groups);
/// then, in order, each waits for the true bottom line of the group above
/// (on another thread, which only ever waits for groups further up, so
/// there is no cycle), re-renders from it and hands its own bottom line on.
fn render_share(
    rays: &FrameRays,
    params: &PictParams,
    mine: Vec<GroupJob>,
    progress: &FrameProgress,
) -> (Vec<BarsOutput>, RayCounts) {
    let _ = take_counts();
    let mut firsts: Vec<(Vec<BarsOutput>, Memo)> = mine
        .iter()
        .map(|(g, _, _)| {
            let mut memo = Memo::new();
            let outs = group_pass(rays, params, g, None, &mut memo, Some(progress));
            (outs, memo)
        })
        .collect();
    let mut all = Vec::new();
    for ((g, above, below), (outs, memo)) in mine.into_iter().zip(firsts.iter_mut()) {
        let outs = match above.and_then(|rx| rx.recv().ok()) {
            Some(line) => group_pass(rays, params, &g, Some(line), memo, None),
            None => std::mem::take(outs),
        };
        if let Some(last) = outs.last() {
            let _ = below.send(last.bottom.clone());
        }
        all.extend(outs);
    }
    (all, take_counts())
}

/// Groups per thread: enough that interleaving evens out the cost.
const GROUPS_PER_THREAD: usize = 4;

/// Renders a whole frame with `threads` threads sharing `rays.renderer`
/// (and so its ambient cache). Pixels are sampled as by [`super::render_frame`];
/// with the ambient calculation off the image is identical to it. The
/// counts are every thread's, merged. `progress` is updated as bars finish;
/// `watch` is called on this thread about every 200 ms until they all have.
pub fn render_frame_threads(
    rays: &FrameRays,
    params: &PictParams,
    threads: usize,
    progress: &FrameProgress,
    mut watch: impl FnMut(&FrameProgress),
) -> FrameResult {
    let threads = threads.max(1);
    let groups = bar_groups(pict::scanbars(params).len(), threads * GROUPS_PER_THREAD);
    let mut shares: Vec<Vec<_>> = (0..threads).map(|_| Vec::new()).collect();
    let mut above = None;
    for (i, g) in groups.iter().enumerate() {
        let (tx, rx) = mpsc::channel();
        shares[i % threads].push((g.clone(), above.replace(rx), tx));
    }
    let outputs: Vec<(Vec<BarsOutput>, RayCounts)> = std::thread::scope(|s| {
        let handles: Vec<_> = shares
            .into_iter()
            .filter(|m| !m.is_empty())
            .map(|mine| s.spawn(move || render_share(rays, params, mine, progress)))
            .collect();
        while !handles.iter().all(|h| h.is_finished()) {
            watch(progress);
            std::thread::park_timeout(std::time::Duration::from_millis(200));
        }
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let mut image = Image::new(params.width as usize, params.height as usize);
    let mut counts = RayCounts::default();
    let mut nonfinite = 0;
    for (outs, c) in &outputs {
        for out in outs {
            nonfinite += out.paste(&mut image);
        }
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
