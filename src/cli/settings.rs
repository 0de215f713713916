//! The command line's [`RenderSettings`], made once (rpict's option
//! reading: `getrenderopt`, `getviewopt`, rpict.c's `-S` view sequence):
//! the view options applied in order, the view sequence, the shading
//! options checked, the ambient options applied in order, the picture's
//! resolution fitted to the view, and the library path from `RAYPATH`
//! (getrlibpath). Everything after this reads the typed
//! settings; nothing parses an option word again.

use super::args::RenderArgs;
use super::error::RenderError;
use super::words::{apply_ambient, SplitArgs};
use crate::ambient::AmbientParams;
use crate::farm::RenderSettings;
use crate::pict::PictParams;
use crate::raytrace::RenderOptions;
use crate::scene::RayPath;
use crate::view::View;

/// The settings of the render the arguments describe.
pub fn settings(args: &RenderArgs, split: &SplitArgs) -> Result<RenderSettings, RenderError> {
    let view = build_view(&split.view)?;
    let views = frame_views(args, &view)?;
    let ambient = ambient_params(args, &split.ambient)?;
    let options = render_options(args, &ambient)?;
    let (width, height) = view.fit_resolution(args.xres, args.yres, args.pixel_aspect);
    if width == 0 || height == 0 {
        return Err(RenderError::NoPixels { width, height });
    }
    Ok(RenderSettings {
        options,
        ambient,
        views,
        pict: PictParams {
            width,
            height,
            ps: args.ps,
            pt: args.pt,
        },
        jitter: args.pj,
        seed: args.seed,
        skip_unsupported: args.skip_unsupported,
        share_ambient: args.farm.ambient_share.on(),
        ambient_batch: args.farm.ambient_batch,
        // For timing the cache against none; read here, never in the library.
        shadow_cache: std::env::var_os("RADFARM_SHADOW_CACHE").is_none_or(|v| v != "0"),
        // Radiance's rule: RAYPATH, else its default; read here, never in
        // the library, and on the server only (a worker uses its bundle).
        raypath: RayPath::from_env(),
    })
}

/// Applies the view options, in order, to rpict's default view.
fn build_view(view_args: &[String]) -> Result<View, RenderError> {
    let mut view = View::default();
    let mut i = 0;
    while i < view_args.len() {
        let used = view.parse_view_arg(&view_args[i..])?;
        if used == 0 {
            return Err(RenderError::BadViewOption(view_args[i].clone()));
        }
        i += used;
    }
    view.setup()?;
    Ok(view)
}

/// The frames' views: the one view, or one per line of `--views`, each
/// line applied on top of the view the -v options give.
fn frame_views(args: &RenderArgs, base: &View) -> Result<Vec<View>, RenderError> {
    let Some(path) = &args.views else {
        return Ok(vec![base.clone()]);
    };
    let text =
        std::fs::read_to_string(path).map_err(|source| RenderError::ViewSequenceUnreadable {
            path: path.clone(),
            source,
        })?;
    let mut views = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let mut v = base.clone();
        v.apply_words(line)
            .and_then(|_| v.setup())
            .map_err(|source| RenderError::ViewSequenceLine {
                path: path.clone(),
                line: n + 1,
                source,
            })?;
        views.push(v);
    }
    if views.is_empty() {
        return Err(RenderError::NoViews { path: path.clone() });
    }
    Ok(views)
}

/// The ambient parameters: rpict's defaults, `-lw` as the weight limit the
/// calculation shares with ray spawning, then the ambient options in the
/// order given.
fn ambient_params(args: &RenderArgs, words: &[String]) -> Result<AmbientParams, RenderError> {
    let mut p = AmbientParams {
        min_weight: args.lw,
        ..AmbientParams::default()
    };
    apply_ambient(&mut p, words)?;
    Ok(p)
}

/// The shading options, checked; `-av` is the ambient options' value.
fn render_options(
    args: &RenderArgs,
    ambient: &AmbientParams,
) -> Result<RenderOptions, RenderError> {
    if args.dr != 1 {
        return Err(RenderError::Relays(args.dr));
    }
    for (option, value) in [("-dj", args.dj), ("-dc", args.dc)] {
        if !(0.0..=1.0).contains(&value) {
            return Err(RenderError::OutsideUnit { option, value });
        }
    }
    let av = ambient.value;
    if !av.is_finite() || av.min_element() < 0.0 {
        return Err(RenderError::AmbientValue(av));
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
