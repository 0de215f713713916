//! One `render` run: load the scene, set up the view, render every scanbar
//! with rpict's sampling, write the picture and the statistics.

use super::ambient;
use super::args::RenderArgs;
use super::error::RenderError;
use super::farm_args::Strategy;
use super::output;
use super::settings::settings;
use super::stats::{RenderStats, Reporter};
use super::words::SplitArgs;
use crate::ambient::AmbientList;
use crate::bundle::{self, Bundle, SceneFile};
use crate::farm::{
    bar_estimates, render_farm, thread_cpu_seconds, CostMapFile, JobSetup, PixelCosts,
    RenderSettings,
};
use crate::image;
use crate::image::Image;
use crate::pict;
use crate::raytrace::RayCounts;
use crate::render::{render_frame, render_frame_threads, FrameProgress, FrameRays, Renderer};
use crate::scene;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Instant;

/// A progress bar on a terminal, nothing on a pipe.
fn progress_bar(args: &RenderArgs, bars: u64) -> ProgressBar {
    if args.no_progress || !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(bars), ProgressDrawTarget::hidden());
    }
    let pb = ProgressBar::new(bars);
    pb.set_style(
        ProgressStyle::with_template(
            "{bar:40} {percent:>3}% scanbars {pos}/{len}, {elapsed} elapsed, ETA {eta}",
        )
        .expect("valid progress template"),
    );
    pb
}

/// Runs one render as the arguments say; `split` holds the view and
/// ambient options in the order given.
pub fn render(args: &RenderArgs, split: &SplitArgs) -> Result<(), RenderError> {
    let start = Instant::now();
    let exposure = args
        .exposure
        .as_deref()
        .map(image::parse_exposure)
        .transpose()?;
    let settings = settings(args, split)?;
    let views = &settings.views;
    let outputs = output::frame_paths(args.output.as_deref(), views.len())?;
    let loaded = scene::load_files(&args.scenes, &settings.load_options())?;
    for w in &loaded.warnings {
        eprintln!("render: warning: {w}");
    }
    // Once, before any client renders: every file the scene names is
    // found along RAYPATH (or the render stops here, naming it).
    let files = bundle::scene_files(&loaded.scene, &settings.raypath)?;
    let renderer = settings.renderer(loaded.scene)?;
    let scene_name = args
        .scenes
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(" ");
    let af = ambient::setup(&renderer, args.af.as_deref(), &scene_name)?;
    let renderer = Arc::new(renderer);
    let params = settings.pict;

    let mut farm_stats = None;
    let (images, counts, nonfinite) = if args.farm.strategy.is_some() {
        let replicas = client_renderers(args, &settings, &renderer)?;
        let setup = match args.farm.listen.listen {
            Some(_) => Some(job_setup(args, &settings, &renderer, &files)?),
            None => None,
        };
        let costs = farm_costs(args, &settings)?;
        let config = args.farm.config(setup)?;
        let r = render_farm(&config, replicas, &settings, costs.clone())?;
        if let (Some(path), Some(costs)) = (&args.cost_map, &costs) {
            let mut map = costs.to_map(0.0);
            let seconds: f64 = map.pieces.iter().map(|p| p.seconds).sum();
            let rays: u64 = map.pieces.iter().map(|p| p.rays).sum();
            map.seconds_per_ray = seconds / rays.max(1) as f64;
            map.windows = Some(args.farm.windows);
            write_cost_map(path, &map)?;
        }
        farm_stats = Some((r.stats, r.estimate.total()));
        (r.frames, r.counts, 0)
    } else {
        sequential(args, &renderer, &settings)?
    };
    if let Some(af) = &af {
        af.finish()?;
    }
    if nonfinite > 0 {
        eprintln!("render: warning: {nonfinite} pixels were NaN or infinite and were written as 0");
    }
    if counts.func_errors > 0 {
        let first = crate::pattern::take_first_error()
            .map(|m| format!(" (first: {m})"))
            .unwrap_or_default();
        eprintln!(
            "render: warning: {} pattern evaluations failed (a domain or range error, NaN or \
             infinity) and left their surface unpatterned{first}",
            counts.func_errors
        );
    }
    for ((img, v), out) in images.iter().zip(views).zip(&outputs) {
        let header = vec![
            format!("VIEW= {v}"),
            format!("PIXASPECT={}", args.pixel_aspect),
        ];
        output::write_frame(out.as_deref(), img, &header, exposure)?;
    }
    if let Some(path) = &args.stats {
        let mut stats = RenderStats::new(
            &counts,
            start.elapsed().as_secs_f64(),
            (params.width, params.height),
            nonfinite,
        );
        if let Some((farm, estimate)) = farm_stats {
            stats.farm = Some(farm);
            stats.estimate_rays = estimate;
        }
        stats.frames = images.len();
        stats.threads = threads(args);
        stats.ambient = ambient::stats(&renderer, af.as_ref());
        let json = serde_json::to_string_pretty(&stats).expect("stats serialise");
        std::fs::write(path, json + "\n").map_err(|source| RenderError::Stats {
            path: path.display().to_string(),
            source,
        })?;
    }
    Ok(())
}

/// What remote workers receive: the scene this server loaded (its inline
/// commands already run), bundled, and the settings. Options that would
/// need a file or a cache of the server's are refused.
fn job_setup(
    args: &RenderArgs,
    settings: &RenderSettings,
    renderer: &Renderer,
    files: &[SceneFile],
) -> Result<JobSetup, RenderError> {
    if args.af.is_some() {
        return Err(RenderError::AmbientFileWithListen);
    }
    if settings.ambient.list != AmbientList::All {
        return Err(RenderError::AmbientListWithListen);
    }
    let bundle = Bundle::from_files(&renderer.scene, files)?;
    Ok(JobSetup::new(&bundle, settings))
}

/// One renderer per local client, each with its own ambient cache, when
/// there is a cache to replicate; else the one renderer, shared.
fn client_renderers(
    args: &RenderArgs,
    settings: &RenderSettings,
    first: &Arc<Renderer>,
) -> Result<Vec<Arc<Renderer>>, RenderError> {
    if args.farm.clients <= 1 || first.ambient.is_none() {
        return Ok(vec![first.clone()]);
    }
    if args.af.is_some() {
        return Err(RenderError::AmbientFileWithClients);
    }
    let mut all = vec![first.clone()];
    for _ in 1..args.farm.clients {
        all.push(Arc::new(settings.renderer(first.scene.clone())?));
    }
    Ok(all)
}

/// Where a farm render records its cost map: only a window render of one
/// frame on one local client with one thread, so that every window is
/// measured alone on one thread, as `render simulate` charges it.
fn farm_costs(
    args: &RenderArgs,
    settings: &RenderSettings,
) -> Result<Option<Arc<PixelCosts>>, RenderError> {
    let (frames, params) = (settings.views.len(), settings.pict);
    if args.cost_map.is_none() {
        return Ok(None);
    }
    let f = &args.farm;
    let alone = f.clients == 1 && f.client_threads == Some(1) && f.listen.listen.is_none();
    if f.strategy != Some(Strategy::Window) || frames != 1 || !alone {
        return Err(RenderError::CostMapNeedsWindow);
    }
    Ok(Some(Arc::new(PixelCosts::new(params.width, params.height))))
}

/// Writes a cost map as JSON.
fn write_cost_map(path: &std::path::Path, map: &CostMapFile) -> Result<(), RenderError> {
    let json = serde_json::to_string(map).expect("cost map serialises");
    std::fs::write(path, json).map_err(|source| RenderError::Stats {
        path: path.display().to_string(),
        source,
    })
}

/// Threads for a sequential render: `--threads`, or every core.
fn threads(args: &RenderArgs) -> usize {
    args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    })
}

/// Renders every frame (on `--threads` threads), with a progress bar and
/// -t reports when on one thread.
fn sequential(
    args: &RenderArgs,
    renderer: &Arc<Renderer>,
    settings: &RenderSettings,
) -> Result<(Vec<Image>, RayCounts, u64), RenderError> {
    let (views, params) = (&settings.views, settings.pict);
    let bars = pict::scanbars(&params).len();
    let pb = progress_bar(args, (bars * views.len()) as u64);
    let mut reporter = Reporter::new(args.report_interval);
    let (mut images, mut counts, mut nonfinite) = (Vec::new(), RayCounts::default(), 0);
    for (frame, view) in views.iter().enumerate() {
        let rays = FrameRays {
            renderer: renderer.as_ref(),
            view,
            width: params.width,
            height: params.height,
            jitter: settings.jitter,
            frame: settings.keyed_frame(frame as u32),
        };
        let before = counts;
        let total = (bars * views.len()) as f64;
        let progress = |done: usize, _: usize, c: &RayCounts| {
            let mut sofar = before;
            sofar.merge(c);
            pb.set_position((frame * bars + done) as u64);
            reporter.maybe_report(&sofar, (frame * bars + done) as f64 / total);
        };
        let f = match &args.cost_map {
            Some(path) if frame == 0 => {
                let start = thread_cpu_seconds();
                let costs = PixelCosts::new(params.width, params.height);
                let f = render_frame(&costs.recorder(&rays), &params, progress);
                let per_ray = (thread_cpu_seconds() - start) / f.counts.total().max(1) as f64;
                let mut map = costs.to_map(per_ray);
                map.estimates = bar_estimates(renderer, view, settings);
                write_cost_map(path, &map)?;
                f
            }
            _ if threads(args) > 1 => {
                let shared = FrameProgress::default();
                render_frame_threads(&rays, &params, threads(args), &shared, |p| {
                    let done = frame * bars + p.bars_done.load(Ordering::Relaxed);
                    pb.set_position(done as u64);
                    let rays = before.total() + p.rays.load(Ordering::Relaxed);
                    reporter.maybe_report_total(rays, done as f64 / total);
                })
            }
            _ => render_frame(&rays, &params, progress),
        };
        counts.merge(&f.counts);
        nonfinite += f.nonfinite;
        images.push(f.image);
    }
    pb.finish_and_clear();
    reporter.finish(&counts);
    Ok((images, counts, nonfinite))
}
