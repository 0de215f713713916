//! Direct lighting (Radiance's source.c `direct()`): every source sample's
//! potential contribution is computed, sorted by brightness, and shadow
//! rays are sent for the brightest until the untested rest is below the
//! `-dt` threshold (relative to the ray's value and weight) with the
//! certainty `-dc`; the untested rest is added scaled by the hit rate of
//! the tested ones.
//!
//! Radiance keeps each source's hit rate across all rays; that depends on
//! the order rays are traced in, so here the hit rate is that of this
//! call's tested samples (Radiance's own prior is 50%): the result is a
//! pure function of the ray.
//!
//! Radiance's shadow cache first tests the sample of every unpartitioned
//! source (the sun, a small or far lamp) against the last surface that
//! blocked that source, and drops it from the list when blocked, before
//! sorting: it is never added, it counts toward neither the minimum of
//! tests nor the hit rate, and it is no part of the untested rest. Scanline
//! order keeps that cache nearly always right, so here such a sample is
//! shadow tested before sorting, as a perfect cache would answer: blocked,
//! it is dropped; visible, its test is kept and it is added at its tested
//! value wherever it falls in the list. Adding untested ones at the hit
//! rate instead lit the floor of the conference room by far panels that
//! the table hides: 3.7% above rpict's (and the exact) value there at
//! `-ab 0`. Counting blocked ones as misses made every untested panel count
//! as half visible wherever the sun was behind a wall: 1-2% darker than
//! rpict at `-ab 2`. The renderer's own shadow cache (render/obstruct.rs)
//! makes most such tests cost one primitive intersection, without changing
//! any answer.

use super::{sample::for_each_sample, shape::aim, SourceSet};
use crate::color::{bright, Color};
use crate::raytrace::{Ray, RenderOptions, ShadeContext, Tracer};
use glam::DVec3;
use std::cell::RefCell;

/// Shadow tests always done, whatever the threshold (`MINSHADCNT`).
const MINSHADCNT: usize = 2;
const FTINY: f64 = 1e-6;

/// One potential contribution (Radiance's `CONTRIB`).
#[derive(Clone, Copy, Debug)]
struct Contrib {
    source: usize,
    dir: DVec3,
    dist: f64,
    val: Color,
    brt: f64,
    tail: f64,
    /// The shadow test's transmission, when it was done before sorting
    /// (the sample of an unpartitioned source, found visible).
    known: Option<Color>,
}

thread_local! {
    /// Reused between calls, so direct lighting allocates nothing once warm.
    static CONTRIBS: RefCell<Vec<Contrib>> = const { RefCell::new(Vec::new()) };
}

/// The direct contribution at the hit of `ctx` from `sources`:
/// `coef(dir, omega)` is the material's coefficient for a source of solid
/// angle `omega` in unit direction `dir`; `accum` is the ray's value so far
/// (for `-dt`). A renderer's [`Tracer::direct`] answers with this, passing
/// itself for the shadow rays and random numbers.
pub fn direct<T: Tracer>(
    ctx: &ShadeContext,
    accum: Color,
    sources: &SourceSet,
    opts: &RenderOptions,
    tracer: &mut T,
    mut coef: impl FnMut(DVec3, f64) -> Color,
) -> Color {
    if sources.is_empty() {
        return Color::ZERO;
    }
    let mut list = CONTRIBS.with(|c| std::mem::take(&mut *c.borrow_mut()));
    list.clear();
    for (sn, src) in sources.sources.iter().enumerate() {
        let mut rand = |dim| tracer.random(dim);
        let (first, mut samples) = (list.len(), 0usize);
        for_each_sample(src, sn, ctx.point, ctx.state.weight, opts, &mut rand, |s| {
            samples += 1;
            let c = coef(s.dir, s.dom);
            if c.max_element() <= 0.0 {
                return;
            }
            let Some(dist) = aim(src, ctx.point, s.dir) else {
                return;
            };
            let val = c * src.emission;
            let brt = bright(val);
            if brt > 0.0 {
                list.push(Contrib {
                    source: sn,
                    dir: s.dir,
                    dist,
                    val,
                    brt,
                    tail: 0.0,
                    known: None,
                });
            }
        });
        if src.patterned {
            let state = ctx.state.shadow(sn);
            for c in &mut list[first..] {
                let ray = Ray::new(ctx.point, c.dir);
                c.val *= tracer.source_pattern(sn, &ray, c.dist, &state);
                c.brt = bright(c.val);
            }
            let mut k = first;
            for i in first..list.len() {
                if list[i].brt > 0.0 {
                    list.swap(k, i);
                    k += 1;
                }
            }
            list.truncate(k);
        }
        if samples == 1 && list.len() > first {
            let c = &mut list[first];
            match shadow_test(c, ctx, sources, tracer) {
                Some(t) => c.known = Some(t),
                None => list.truncate(first),
            }
        }
    }
    let total = test_shadows(&mut list, ctx, accum, (sources, opts), tracer);
    CONTRIBS.with(|c| *c.borrow_mut() = list);
    total
}

/// The transmission toward a contribution's source, `None` when blocked.
fn shadow_test<T: Tracer>(
    c: &Contrib,
    ctx: &ShadeContext,
    sources: &SourceSet,
    tracer: &mut T,
) -> Option<Color> {
    let state = ctx.state.shadow(c.source);
    let ray = Ray::new(ctx.point, c.dir);
    let t = tracer.shadow(&ray, Some(ctx.surface), c.dist, &state);
    (bright(t * sources.sources[c.source].emission) > FTINY).then_some(t)
}

/// Sorts the contributions, shadow tests the significant ones and adds
/// the rest at the tested hit rate (or at its tested value, for a sample
/// tested before sorting).
fn test_shadows<T: Tracer>(
    list: &mut [Contrib],
    ctx: &ShadeContext,
    accum: Color,
    (sources, opts): (&SourceSet, &RenderOptions),
    tracer: &mut T,
) -> Color {
    list.sort_unstable_by(|a, b| b.brt.total_cmp(&a.brt).then(a.source.cmp(&b.source)));
    let n = list.len();
    let mut tail = 0.0;
    for c in list.iter_mut().rev() {
        tail += c.brt;
        c.tail = tail;
    }
    let nshadcheck = ((n as f64).powf(opts.dc) + 0.5) as usize;
    let thresh = opts.dt / ctx.state.weight;
    let (mut total, mut nhits, mut sn) = (Color::ZERO, 0usize, 0usize);
    while sn < n {
        let rest = if sn + nshadcheck >= n {
            list[sn].tail
        } else {
            list[sn].tail - list[sn + nshadcheck].tail
        };
        if sn >= MINSHADCNT && rest < thresh * bright(accum + total) {
            break;
        }
        let c = list[sn];
        sn += 1;
        let known = c.known.or_else(|| shadow_test(&c, ctx, sources, tracer));
        if let Some(t) = known {
            total += c.val * t;
            nhits += 1;
        }
    }
    let prob = if sn > 0 {
        nhits as f64 / sn as f64
    } else {
        0.25
    };
    for c in &list[sn..] {
        total += c.val * c.known.unwrap_or(Color::splat(prob.min(1.0)));
    }
    total
}
