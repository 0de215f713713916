//! `--stats FILE.json` and `-t` progress reports (rpict's `report()`).
//!
//! The JSON keys `rays.primary`, `rays.total`, `intersections`, `wall_s`
//! and `cpu_s` are a contract: later work adds keys, never renames these.

use crate::raytrace::RayCounts;
use serde::Serialize;
use std::time::Instant;

/// Rays by kind, as written under `"rays"`.
#[derive(Debug, Serialize)]
pub struct RayStats {
    pub primary: u64,
    pub shadow: u64,
    pub specular: u64,
    pub transmitted: u64,
    pub ambient: u64,
    pub total: u64,
}

/// What `--stats` writes.
#[derive(Debug, Serialize)]
pub struct RenderStats {
    pub rays: RayStats,
    pub intersections: u64,
    pub wall_s: f64,
    pub cpu_s: f64,
    pub width: u32,
    pub height: u32,
    /// Pixels whose value was NaN or infinite, written as 0 (DESIGN.md §2).
    pub nonfinite_pixels: u64,
    /// Pattern, texture and mixture evaluations that failed (a domain or
    /// range error, NaN or infinity) and left their hit unpatterned.
    pub func_errors: u64,
    /// Frames rendered.
    pub frames: usize,
    /// Rays traced for the `static` strategy's cost estimate (not in `rays`).
    pub estimate_rays: u64,
    /// The actor system's statistics, per client, for `--strategy` renders.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub farm: Option<radfarm_actors::JobStats>,
    /// Threads that rendered.
    pub threads: usize,
    /// The ambient cache's work (zeros at `-ab 0`).
    pub ambient: AmbientStats,
    /// The shadow cache's work (render/obstruct.rs).
    pub shadow_cache: ShadowCacheStats,
}

/// The shadow cache's figures, as written under `"shadow_cache"`: shadow
/// rays first tested against a remembered blocker (`checks`), those it
/// stopped (`hits`), and all shadow rays found blocked (`blocked`, with
/// the cache or without it).
#[derive(Debug, Default, Serialize)]
pub struct ShadowCacheStats {
    pub checks: u64,
    pub hits: u64,
    pub blocked: u64,
}

/// The ambient calculation's figures, as written under `"ambient"`.
#[derive(Debug, Default, Serialize)]
pub struct AmbientStats {
    /// Records computed by this render (and appended to `-af`).
    pub records_created: u64,
    /// Valid records read from the `-af` file before rendering.
    pub records_loaded: u64,
    /// Ambient lookups answered from the cache.
    pub lookups_hit: u64,
    /// Ambient values computed (records, plus values not cached).
    pub values_computed: u64,
}

impl RenderStats {
    pub fn new(c: &RayCounts, wall_s: f64, size: (u32, u32), nonfinite: u64) -> Self {
        RenderStats {
            rays: RayStats {
                primary: c.primary,
                shadow: c.shadow,
                specular: c.specular,
                transmitted: c.transmitted,
                ambient: c.ambient,
                total: c.total(),
            },
            intersections: c.intersections,
            wall_s,
            cpu_s: process_cpu_seconds(),
            width: size.0,
            height: size.1,
            nonfinite_pixels: nonfinite,
            func_errors: c.func_errors,
            frames: 1,
            estimate_rays: 0,
            farm: None,
            threads: 1,
            ambient: AmbientStats::default(),
            shadow_cache: ShadowCacheStats {
                checks: c.shadow_cache_checks,
                hits: c.shadow_cache_hits,
                blocked: c.shadow_blocked,
            },
        }
    }
}

/// User plus system CPU time of this process so far, in seconds.
pub fn process_cpu_seconds() -> f64 {
    // SAFETY: getrusage writes into the zeroed struct we own.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut ru) } != 0 {
        return 0.0;
    }
    let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
    t(ru.ru_utime) + t(ru.ru_stime)
}

/// rpict's `-t N` reports: at most one line every `interval` seconds.
pub struct Reporter {
    interval: f64,
    start: Instant,
    last: f64,
}

impl Reporter {
    pub fn new(interval_s: u64) -> Self {
        Reporter {
            interval: interval_s as f64,
            start: Instant::now(),
            last: 0.0,
        }
    }

    /// Prints a report line if the interval has passed since the last one.
    pub fn maybe_report(&mut self, rays: &RayCounts, fraction_done: f64) {
        if self.interval <= 0.0 {
            return;
        }
        let now = self.start.elapsed().as_secs_f64();
        if now - self.last >= self.interval {
            self.last = now;
            eprintln!("{}", report_line(rays, fraction_done, now));
        }
    }

    /// As [`Reporter::maybe_report`] when only the total is known (several
    /// threads are rendering).
    pub fn maybe_report_total(&mut self, rays: u64, fraction_done: f64) {
        if self.interval <= 0.0 {
            return;
        }
        let now = self.start.elapsed().as_secs_f64();
        if now - self.last >= self.interval {
            self.last = now;
            eprintln!(
                "render: {rays} rays, {:.2}% after {:.3}u {:.4}r hours",
                100.0 * fraction_done,
                process_cpu_seconds() / 3600.0,
                now / 3600.0
            );
        }
    }

    /// The final report, printed when reporting is on.
    pub fn finish(&self, rays: &RayCounts) {
        if self.interval > 0.0 {
            let now = self.start.elapsed().as_secs_f64();
            eprintln!("{}", report_line(rays, 1.0, now));
        }
    }
}

/// One report line in rpict's manner: rays (by kind), percentage and time.
pub fn report_line(c: &RayCounts, fraction_done: f64, wall_s: f64) -> String {
    format!(
        "render: {} rays ({} primary, {} shadow, {} specular, {} transmitted, {} ambient), \
         {:.2}% after {:.3}u {:.4}r hours",
        c.total(),
        c.primary,
        c.shadow,
        c.specular,
        c.transmitted,
        c.ambient,
        100.0 * fraction_done,
        process_cpu_seconds() / 3600.0,
        wall_s / 3600.0
    )
}
