//! One `render` run: load the scene, set up the view, render every scanbar
//! with rpict's sampling, write the picture and the statistics.

use super::ambient;
use super::args::RenderArgs;
use super::distributed::render_farm;
use super::output;
use super::stats::{RenderStats, Reporter};
use crate::color::Color;
use crate::costmap::{thread_cpu_seconds, CostMapFile, PixelCosts};
use crate::image;
use crate::image::Image;
use crate::pict::{self, PictParams};
use crate::raytrace::RayCounts;
use crate::raytrace::RenderOptions;
use crate::render::{
    render_frame, render_frame_threads, seeded_frame, FrameProgress, FrameRays, Renderer,
};
use crate::scene::{self, LoadOptions};
use crate::view::View;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Instant;

/// Everything that can stop a render, each with its own message.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("{0}")]
    Scene(#[from] crate::scene::SceneError),
    #[error("{0}")]
    View(#[from] crate::view::ViewError),
    #[error("{0}")]
    Image(#[from] crate::image::ImageError),
    #[error("{0}")]
    Ambient(#[from] crate::ambient::AmbientError),
    #[error("{0}")]
    Usage(String),
    #[error("cannot write statistics to \"{path}\": {source}")]
    Stats {
        path: String,
        source: std::io::Error,
    },
}

/// Applies the view options, in order, to rpict's default view.
fn build_view(view_args: &[String]) -> Result<View, RenderError> {
    let mut view = View::default();
    let mut i = 0;
    while i < view_args.len() {
        let used = view.parse_view_arg(&view_args[i..])?;
        if used == 0 {
            return Err(RenderError::Usage(format!(
                "bad view option \"{}\"",
                view_args[i]
            )));
        }
        i += used;
    }
    view.setup()?;
    Ok(view)
}

/// The shading options, from rpict's option words.
pub(super) fn render_options(args: &RenderArgs) -> Result<RenderOptions, RenderError> {
    if args.dr != 1 {
        return Err(RenderError::Usage(format!(
            "-dr {} is not supported: mirrors are not virtual light sources yet",
            args.dr
        )));
    }
    for (name, v) in [("-dj", args.dj), ("-dc", args.dc)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(RenderError::Usage(format!("{name} {v} is outside 0 to 1")));
        }
    }
    let av = Color::new(args.av[0], args.av[1], args.av[2]);
    if !av.is_finite() || av.min_element() < 0.0 {
        return Err(RenderError::Usage(format!(
            "-av {av} must be finite and not negative"
        )));
    }
    Ok(RenderOptions {
        dj: args.dj,
        ds: args.ds,
        dt: args.dt,
        dc: args.dc,
        dr: args.dr,
        dp: args.dp,
        dv: args.dv.on(),
        st: args.st,
        ss: args.ss,
        lr: args.lr,
        lw: args.lw,
        av,
        irradiance: args.irradiance.on(),
        bv: args.bv.on(),
    })
}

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

/// The frames' views: the one view, or one per line of `--views`, each
/// line applied on top of the view the -v options give.
fn frame_views(args: &RenderArgs, base: &View) -> Result<Vec<View>, RenderError> {
    let Some(path) = &args.views else {
        return Ok(vec![base.clone()]);
    };
    let text = std::fs::read_to_string(path).map_err(|e| {
        RenderError::Usage(format!(
            "cannot read view sequence \"{}\": {e}",
            path.display()
        ))
    })?;
    let mut views = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let mut v = base.clone();
        v.apply_words(line)
            .and_then(|_| v.setup())
            .map_err(|e| RenderError::Usage(format!("{}:{}: {e}", path.display(), n + 1)))?;
        views.push(v);
    }
    if views.is_empty() {
        return Err(RenderError::Usage(format!(
            "view sequence \"{}\" has no views",
            path.display()
        )));
    }
    Ok(views)
}

/// Runs one render as the arguments say; `view_args` and `ambient_list`
/// are the view and ambient list options in the order given.
pub fn render(
    args: &RenderArgs,
    view_args: &[String],
    ambient_list: &[String],
) -> Result<(), RenderError> {
    let start = Instant::now();
    let exposure = args
        .exposure
        .as_deref()
        .map(image::parse_exposure)
        .transpose()?;
    let view = build_view(view_args)?;
    let views = frame_views(args, &view)?;
    let outputs = output::frame_paths(args.output.as_deref(), views.len())?;
    let loaded = scene::load_files(
        &args.scenes,
        &LoadOptions {
            skip_unsupported: args.skip_unsupported,
        },
    )?;
    for w in &loaded.warnings {
        eprintln!("render: warning: {w}");
    }
    let mut renderer = Renderer::new(loaded.scene, render_options(args)?)?;
    let scene_name = args
        .scenes
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(" ");
    let af = ambient::setup(&mut renderer, args, ambient_list, &scene_name)?;
    let renderer = Arc::new(renderer);
    let (width, height) = view.fit_resolution(args.xres, args.yres, args.pixel_aspect);
    if width == 0 || height == 0 {
        return Err(RenderError::Usage(format!(
            "resolution {width}x{height} has no pixels"
        )));
    }
    let params = PictParams {
        width,
        height,
        ps: args.ps,
        pt: args.pt,
    };

    let mut farm_stats = None;
    let (images, counts, nonfinite) = if args.farm.strategy.is_some() {
        let replicas = client_renderers(args, ambient_list, &renderer)?;
        let setup = match args.farm.listen.listen {
            Some(_) => {
                Some(super::setup::JobSetup::new(args, ambient_list, &views, params)?.to_bytes())
            }
            None => None,
        };
        let costs = farm_costs(args, views.len(), params)?;
        let r = render_farm(
            &args.farm,
            replicas,
            views.clone(),
            params,
            args.pj,
            setup,
            costs.clone(),
        )
        .map_err(RenderError::Usage)?;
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
        sequential(args, &renderer, &views, params)?
    };
    if let Some(af) = &af {
        af.finish()?;
    }
    if nonfinite > 0 {
        eprintln!("render: warning: {nonfinite} pixels were NaN or infinite and were written as 0");
    }
    for ((img, v), out) in images.iter().zip(&views).zip(&outputs) {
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
            (width, height),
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

/// One renderer per local client, each with its own ambient cache, when
/// there is a cache to replicate; else the one renderer, shared.
fn client_renderers(
    args: &RenderArgs,
    ambient_list: &[String],
    first: &Arc<Renderer>,
) -> Result<Vec<Arc<Renderer>>, RenderError> {
    if args.farm.clients <= 1 || first.ambient.is_none() {
        return Ok(vec![first.clone()]);
    }
    if args.af.is_some() {
        return Err(RenderError::Usage(
            "-af with --clients above 1 is not supported yet: each client has its own cache".into(),
        ));
    }
    let mut all = vec![first.clone()];
    for _ in 1..args.farm.clients {
        let mut r = Renderer::new(first.scene.clone(), first.opts.clone())?;
        r.set_ambient(ambient::params(args, ambient_list)?);
        all.push(Arc::new(r));
    }
    Ok(all)
}

/// Where a farm render records its cost map: only a window render of one
/// frame on one local client with one thread, so that every window is
/// measured alone on one thread, as `render simulate` charges it.
fn farm_costs(
    args: &RenderArgs,
    frames: usize,
    params: PictParams,
) -> Result<Option<Arc<PixelCosts>>, RenderError> {
    if args.cost_map.is_none() {
        return Ok(None);
    }
    let f = &args.farm;
    let alone = f.clients == 1 && f.client_threads == Some(1) && f.listen.listen.is_none();
    if f.strategy != Some(super::distributed::Strategy::Window) || frames != 1 || !alone {
        return Err(RenderError::Usage(
            "--cost-map with --strategy needs --strategy window, one frame, --clients 1 and --client-threads 1".into(),
        ));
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
    views: &[View],
    params: PictParams,
) -> Result<(Vec<Image>, RayCounts, u64), RenderError> {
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
            jitter: args.pj,
            frame: seeded_frame(frame as u32, args.seed),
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
                map.estimates = crate::costmap::bar_estimates(renderer, view, params, args.pj);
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
