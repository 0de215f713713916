//! One `render` run: load the scene, set up the view, render every scanbar
//! with rpict's sampling, write the picture and the statistics.

use super::ambient;
use super::args::RenderArgs;
use super::stats::{RenderStats, Reporter};
use crate::color::Color;
use crate::image;
use crate::material::RenderOptions;
use crate::pict::{self, PictParams};
use crate::render::{
    render_frame, render_frame_threads, seeded_frame, FrameRays, FrameResult, Renderer,
};
use crate::scene::{self, LoadOptions};
use crate::view::View;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;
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
fn render_options(args: &RenderArgs) -> Result<RenderOptions, RenderError> {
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
    let rays = FrameRays {
        renderer: &renderer,
        view: &view,
        width,
        height,
        jitter: args.pj,
        frame: seeded_frame(0, args.seed),
    };
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });

    let pb = progress_bar(args, pict::scanbars(&params).len() as u64);
    let mut reporter = Reporter::new(args.report_interval);
    let FrameResult {
        image: img,
        counts,
        nonfinite,
    } = if threads <= 1 {
        render_frame(&rays, &params, |done, bars, c| {
            pb.set_position(done as u64);
            reporter.maybe_report(c, done as f64 / bars as f64);
        })
    } else {
        render_frame_threads(&rays, &params, threads)
    };
    pb.finish_and_clear();
    reporter.finish(&counts);
    if let Some(af) = &af {
        af.finish()?;
    }
    if nonfinite > 0 {
        eprintln!("render: warning: {nonfinite} pixels were NaN or infinite and were written as 0");
    }

    let header = vec![
        format!("VIEW= {view}"),
        format!("PIXASPECT={}", args.pixel_aspect),
    ];
    match args.output.as_deref() {
        None => image::write_hdr(&mut std::io::stdout().lock(), &img, &header)?,
        Some(p) if p == Path::new("-") => {
            image::write_hdr(&mut std::io::stdout().lock(), &img, &header)?
        }
        Some(p) => image::write_by_extension(p, &img, &header, exposure)?,
    }
    if let Some(path) = &args.stats {
        let mut stats = RenderStats::new(
            &counts,
            start.elapsed().as_secs_f64(),
            (width, height),
            nonfinite,
        );
        stats.threads = threads;
        stats.ambient = ambient::stats(&renderer, af.as_ref());
        let json = serde_json::to_string_pretty(&stats).expect("stats serialise");
        std::fs::write(path, json + "\n").map_err(|source| RenderError::Stats {
            path: path.display().to_string(),
            source,
        })?;
    }
    Ok(())
}
