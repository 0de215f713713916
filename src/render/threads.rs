//! A frame on several threads of one process, sharing the renderer and its
//! ambient cache (what rpict's `-n` does with processes): the scanbars cut
//! into contiguous groups, several per thread, taken from a queue; every group but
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
use std::sync::{mpsc, Mutex};

/// `bars` scanbars cut for `threads` threads into contiguous groups that
/// shrink along the frame (each a `1 / (GUIDE * threads)` share of the bars
/// not yet grouped, never under one bar): big groups first, so few start
/// speculatively, and small ones last, so no thread is left finishing a
/// big group while the others have nothing to take.
pub fn guided_groups(bars: usize, threads: usize) -> Vec<Range<usize>> {
    let share = GUIDE * threads.max(1);
    let mut groups = Vec::new();
    let mut start = 0;
    while start < bars {
        let len = (bars - start).div_ceil(share).max(1);
        groups.push(start..start + len);
        start += len;
    }
    groups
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

/// A group's second pass, from the true line above: bar by bar through
/// the first pass's memo, replacing the first pass's outputs, until a bar
/// ends on the very base line it ended on in the first pass. From there on
/// every bar would see the same line above and the same memoised pixels,
/// so its first-pass output stands.
fn second_pass(
    rays: &FrameRays,
    params: &PictParams,
    group: &Range<usize>,
    line: BaseLine,
    memo: &mut Memo,
    mut outs: Vec<BarsOutput>,
) -> Vec<BarsOutput> {
    let mut line = line;
    for (out, b) in outs.iter_mut().zip(group.clone()) {
        let new = pict::render_bars(params, b..b + 1, Some(&line), rays, memo);
        let settled = new.bottom == out.bottom;
        *out = new;
        if settled {
            break;
        }
        line = out.bottom.clone();
    }
    outs
}

/// A group of bars, the channel its true line above arrives on (none for
/// the frame's first group) and the one its own bottom line goes out on.
struct GroupJob {
    bars: Range<usize>,
    above: Option<mpsc::Receiver<BaseLine>>,
    below: mpsc::Sender<BaseLine>,
}

/// The frame's groups, handed out in frame order to whichever thread asks
/// next, so a thread that drew cheap bars simply takes more of them.
struct GroupQueue {
    jobs: Vec<Mutex<Option<GroupJob>>>,
    next: AtomicUsize,
}

impl GroupQueue {
    fn new(groups: &[Range<usize>]) -> Self {
        let mut above = None;
        let jobs = groups
            .iter()
            .map(|g| {
                let (below, rx) = mpsc::channel();
                let job = GroupJob {
                    bars: g.clone(),
                    above: above.replace(rx),
                    below,
                };
                Mutex::new(Some(job))
            })
            .collect();
        Self {
            jobs,
            next: AtomicUsize::new(0),
        }
    }

    /// The next group nobody has taken, if any.
    fn take(&self) -> Option<GroupJob> {
        let i = self.next.fetch_add(1, Ordering::Relaxed);
        let slot = self.jobs.get(i)?;
        let job = slot.lock().unwrap_or_else(|e| e.into_inner()).take();
        job
    }
}

/// A group this thread rendered whose true line above may not have come.
struct Pending {
    job: GroupJob,
    outs: Vec<BarsOutput>,
    memo: Memo,
}

impl Pending {
    /// The true line above, if the group has one: `Err(())` when `wait`
    /// is false and it has not come yet (waiting for it otherwise).
    fn line_above(&self, wait: bool) -> Result<Option<BaseLine>, ()> {
        match &self.job.above {
            None => Ok(None),
            Some(rx) if wait => Ok(rx.recv().ok()),
            Some(rx) => match rx.try_recv() {
                Ok(line) => Ok(Some(line)),
                Err(mpsc::TryRecvError::Empty) => Err(()),
                Err(mpsc::TryRecvError::Disconnected) => Ok(None),
            },
        }
    }

    /// Re-renders the group from its true line above (if it has one) and
    /// hands its bottom line to the group below.
    fn finish(
        mut self,
        rays: &FrameRays,
        params: &PictParams,
        line: Option<BaseLine>,
    ) -> Vec<BarsOutput> {
        let outs = match line {
            Some(line) => second_pass(
                rays,
                params,
                &self.job.bars,
                line,
                &mut self.memo,
                self.outs,
            ),
            None => self.outs,
        };
        if let Some(last) = outs.last() {
            let _ = self.job.below.send(last.bottom.clone());
        }
        outs
    }
}

/// One thread's share. It takes groups from the queue and renders each,
/// speculatively where it does not start the frame (the heavy work); after
/// each it finishes, in frame order, those of its groups whose true line
/// above has come, and when the queue is empty it waits for the rest. A
/// thread waits only for groups earlier in the frame than the one it
/// holds, and the frame's first group waits for nothing, so every wait
/// ends; finishing as lines come keeps the chain of second passes from
/// running one after another at the end of the frame.
fn render_share(
    rays: &FrameRays,
    params: &PictParams,
    queue: &GroupQueue,
    progress: &FrameProgress,
) -> (Vec<BarsOutput>, RayCounts) {
    let _ = take_counts();
    let mut pending: std::collections::VecDeque<Pending> = Default::default();
    let mut all = Vec::new();
    let mut drain = |pending: &mut std::collections::VecDeque<Pending>, wait: bool| {
        while let Some(p) = pending.front() {
            let Ok(line) = p.line_above(wait) else {
                break;
            };
            if let Some(p) = pending.pop_front() {
                all.extend(p.finish(rays, params, line));
            }
        }
    };
    while let Some(job) = queue.take() {
        let rows = (job.bars.len() as u32 + 1) * params.ystep();
        let mut memo = Memo::for_area(params, params.width, rows);
        let outs = group_pass(rays, params, &job.bars, None, &mut memo, Some(progress));
        pending.push_back(Pending { job, outs, memo });
        drain(&mut pending, false);
    }
    drain(&mut pending, true);
    (all, take_counts())
}

/// How finely [`guided_groups`] cuts: each group takes `1 / (GUIDE *
/// threads)` of the bars left.
const GUIDE: usize = 2;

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
    let groups = guided_groups(pict::scanbars(params).len(), threads);
    let queue = GroupQueue::new(&groups);
    let workers = threads.min(groups.len());
    let watcher = std::thread::current();
    let finished = AtomicUsize::new(0);
    let outputs: Vec<(Vec<BarsOutput>, RayCounts)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                s.spawn(|| {
                    let share = render_share(rays, params, &queue, progress);
                    // Wake the watcher so the frame ends when its last
                    // thread does, not at the watcher's next tick.
                    finished.fetch_add(1, Ordering::Release);
                    watcher.unpark();
                    share
                })
            })
            .collect();
        // (A thread that panicked never counts itself; all of them having
        // ended then ends the wait, and the join below passes the panic on.)
        while finished.load(Ordering::Acquire) < handles.len()
            && !handles.iter().all(|h| h.is_finished())
        {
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
    use super::guided_groups;

    #[test]
    fn guided_groups_cover_the_bars_and_shrink() {
        assert_eq!(guided_groups(10, 1), vec![0..5, 5..8, 8..9, 9..10]);
        assert_eq!(guided_groups(0, 2), Vec::<std::ops::Range<usize>>::new());
        for (bars, threads) in [(235, 2), (704, 2), (1, 4), (97, 16)] {
            let g = guided_groups(bars, threads);
            assert_eq!(g.first().map(|r| r.start), Some(0));
            assert_eq!(g.last().map(|r| r.end), Some(bars));
            assert!(g
                .windows(2)
                .all(|w| w[0].end == w[1].start && w[0].len() >= w[1].len()));
        }
    }
}
