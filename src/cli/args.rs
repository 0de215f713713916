//! `render`'s command line (clap), in rpict's spelling: every option
//! rpict has, with its Radiance meaning, after [`super::words::split_args`]
//! has taken the view and ambient options out.

use super::farm_args::FarmArgs;
use super::words::Switch;
use clap::Parser;
use std::path::PathBuf;

const VIEW_HELP: &str = "\
rpict's options of several letters are shown above in long form (--ps, --dj,
--irradiance=on); type them as rpict does (-ps 1, -dj .5, -i, -dv-) or long.
Not supported: -dr and -dp (mirrors are not virtual light sources yet).

Ambient options (rpict's, applied in the order given; later ones override;
in the modifier lists, switching between include and exclude starts a new list):
  -ab N           rpict -ab: ambient bounces, the diffuse interreflections
                  computed (0, the default: indirect light is the constant -av)
  -aa F           rpict -aa: ambient accuracy, the error allowed when
                  interpolating cached values (default .2; 0: no cache, every
                  diffuse hit samples a hemisphere)
  -ar N           rpict -ar: ambient resolution; cached values are not spaced
                  closer than the scene size over N (default 64; 0: no limit)
  -ad N           rpict -ad: ambient divisions, hemisphere samples of a
                  first-bounce value (default 512)
  -as N           rpict -as: ambient super-samples, extra samples where
                  divisions disagree (default 128)
  -av R G B       rpict -av: ambient value, the indirect radiance beyond the
                  last bounce, and everywhere at -ab 0 (default 0 0 0)
  -aw N           rpict -aw: weight of -av against the running average of
                  computed values (default 0)
  -ae MOD         no ambient calculation for surfaces of modifier MOD (-av instead)
  -ai MOD         ambient calculation only for modifiers given with -ai/-aI
  -aE FILE        as -ae for each modifier name in FILE
  -aI FILE        as -ai for each modifier name in FILE

View options (rpict's, applied in the order given; later ones override):
  -vf FILE        read view options from a Radiance view file (VIEW= lines too)
  -vtv -vtl -vth -vta -vtc -vts
                  view type: perspective, parallel, hemispherical fisheye,
                  angular fisheye, cylindrical panorama, planisphere
  -vp X Y Z       view point              -vd X Y Z   view direction
  -vu X Y Z       view up vector          -vh DEG     horizontal view size
  -vv DEG         vertical view size      -vo D       fore clipping distance
  -va D           aft clipping distance   -vs F -vl F view shift and lift

Examples:
  render scenes/cornell/cornell.rad -vf scenes/cornell/front.vf -x 512 -y 512 -o cornell.png
  render scene.rad -vp 2 -5 1.5 -vd 0 1 0 -vh 60 -vv 45 -o out.hdr";

/// `render`: renders Radiance scene files as rpict does.
#[derive(Debug, Parser)]
#[command(name = "render", version, about, after_help = VIEW_HELP)]
pub struct RenderArgs {
    /// Radiance scene files, read in order (`!xform`, `!genbox` expanded in-process).
    #[arg(required = true, value_name = "SCENE")]
    pub scenes: Vec<PathBuf>,

    /// Output picture; the format follows the extension (.hdr, .exr, .png).
    /// `-` or none writes Radiance .hdr to standard output, as rpict does.
    #[arg(short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// rpict -x: maximum horizontal resolution in pixels.
    #[arg(short = 'x', default_value_t = 512, value_name = "N")]
    pub xres: u32,

    /// rpict -y: maximum vertical resolution in pixels.
    #[arg(short = 'y', default_value_t = 512, value_name = "N")]
    pub yres: u32,

    /// rpict -pa: pixel aspect ratio (height/width); 0 keeps -x and -y as given.
    #[arg(long = "pa", default_value_t = 1.0, value_name = "RATIO")]
    pub pixel_aspect: f64,

    /// rpict -ps: pixel sample spacing; 1 traces every pixel.
    #[arg(long = "ps", default_value_t = 4, value_name = "N")]
    pub ps: u32,

    /// rpict -pt: sampling threshold; neighbours differing more are refined.
    #[arg(long = "pt", default_value_t = 0.05, value_name = "F")]
    pub pt: f64,

    /// rpict -pj: pixel jitter, 0 (pixel centres) to 1 (anywhere in the pixel).
    #[arg(long = "pj", default_value_t = 0.67, value_name = "F")]
    pub pj: f64,

    /// rpict -dj: source jitter, 0 (aim at partition centres) to 1.
    #[arg(long = "dj", default_value_t = 0.0, value_name = "F")]
    pub dj: f64,

    /// rpict -ds: source subdivision ratio (largest partition over its distance; 0: off).
    #[arg(long = "ds", default_value_t = 0.25, value_name = "F")]
    pub ds: f64,

    /// rpict -dt: direct threshold; weaker contributions are not shadow tested.
    #[arg(long = "dt", default_value_t = 0.05, value_name = "F")]
    pub dt: f64,

    /// rpict -dc: direct certainty, 0 to 1.
    #[arg(long = "dc", default_value_t = 0.5, value_name = "F")]
    pub dc: f64,

    /// rpict -dr: source relays through mirrors. NOT SUPPORTED: mirrors are
    /// not virtual sources yet; only the default is accepted.
    #[arg(long = "dr", default_value_t = 1, value_name = "N")]
    pub dr: i32,

    /// rpict -dp: virtual source pretest density. NOT SUPPORTED (see -dr);
    /// accepted and ignored.
    #[arg(long = "dp", default_value_t = 512, value_name = "N")]
    pub dp: i32,

    /// rpict -dv: light sources visible to view rays (`-dv+`/`-dv-`; `-dv` toggles).
    #[arg(long = "dv", value_enum, default_value = "on", value_name = "on|off")]
    pub dv: Switch,

    /// rpict -i: irradiance mode, pixels give irradiance (`-i+`/`-i-`; `-i` toggles).
    #[arg(
        long = "irradiance",
        value_enum,
        default_value = "off",
        value_name = "on|off"
    )]
    pub irradiance: Switch,

    /// rpict -bv: back faces visible (`-bv+`/`-bv-`; `-bv` toggles).
    #[arg(long = "bv", value_enum, default_value = "on", value_name = "on|off")]
    pub bv: Switch,

    /// rpict -st: specular threshold; rough specular at or below it is not sampled.
    #[arg(long = "st", default_value_t = 0.15, value_name = "F")]
    pub st: f64,

    /// rpict -ss: specular sampling (below 1: jitter of one sample; above: samples).
    #[arg(long = "ss", default_value_t = 1.0, value_name = "F")]
    pub ss: f64,

    /// rpict -lr: maximum reflection depth; negative: Russian roulette with |N| as limit.
    #[arg(
        long = "lr",
        default_value_t = 7,
        value_name = "N",
        allow_hyphen_values = true
    )]
    pub lr: i32,

    /// rpict -lw: minimum ray weight.
    #[arg(long = "lw", default_value_t = 1e-3, value_name = "F")]
    pub lw: f64,

    /// rpict -af: ambient file; its values (Radiance's format, ours or
    /// rpict's) are loaded before rendering and new ones appended (with
    /// -ab above 0; a truncated last record is dropped with a warning).
    #[arg(long = "af", value_name = "FILE")]
    pub af: Option<PathBuf>,

    /// Threads sharing one ambient cache (default: every core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,

    /// Mixed into every random number (the frame part of each key): renders
    /// with different seeds are independent; 0 is the unseeded render.
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub seed: u32,

    /// rpict -t: report progress to standard error every N seconds (0: never).
    #[arg(short = 't', default_value_t = 0, value_name = "SECONDS")]
    pub report_interval: u64,

    /// Exposure of PNG output: a multiplier (`2`), or stops with a sign
    /// (`+1`, `-2`), as pfilt -e; automatic when not given.
    #[arg(short = 'e', value_name = "EXPOSURE", allow_hyphen_values = true)]
    pub exposure: Option<String>,

    /// Leave out primitives of types radfarm does not support (one warning
    /// per type) instead of stopping with an error.
    #[arg(long)]
    pub skip_unsupported: bool,

    /// Write render statistics (rays, intersections, times) as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub stats: Option<PathBuf>,

    /// Never draw a progress bar, even on a terminal.
    #[arg(long)]
    pub no_progress: bool,

    /// A view sequence (one view a line, rpict view options, as rpict -S and
    /// ranimate read them), each line applied to the view given by the -v
    /// options; `-o` is then a pattern such as `frame%03d.hdr`.
    #[arg(long, value_name = "FILE")]
    pub views: Option<std::path::PathBuf>,

    /// Write the rays each pixel cost (JSON) for `render simulate`: of a
    /// sequential render's first frame, or, with `--strategy window
    /// --clients 1 --client-threads 1`, of one frame's windows (each
    /// window's rays and CPU seconds, for `render simulate --window-costs`).
    #[arg(long, value_name = "FILE.json")]
    pub cost_map: Option<std::path::PathBuf>,

    #[command(flatten)]
    pub farm: FarmArgs,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ambient::AmbientParams;
    use crate::cli::words::{apply_ambient, split_args};

    fn s(v: &[&str]) -> Vec<String> {
        v.iter().map(|x| x.to_string()).collect()
    }

    #[test]
    fn view_options_are_taken_out_in_order() {
        let a = split_args(&s(&[
            "-vf", "v.vf", "-x", "64", "-vp", "1", "2", "3", "-vth", "a.rad", "-ps", "1",
        ]));
        assert_eq!(a.view, s(&["-vf", "v.vf", "-vp", "1", "2", "3", "-vth"]));
        assert_eq!(a.rest, s(&["-x", "64", "a.rad", "--ps", "1"]));
    }

    #[test]
    fn ambient_options_in_rpicts_spelling() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("f.txt");
        std::fs::write(&f, "wall floor\n").unwrap();
        let f = f.display().to_string();
        let a = split_args(&s(&[
            "-ab", "2", "-ae", "glass", "-aa", ".1", "-aI", &f, "-af", "x.amb",
        ]));
        assert_eq!(
            a.ambient,
            s(&["-ab", "2", "-ae", "glass", "-aa", ".1", "-aI", &f])
        );
        assert_eq!(a.rest, s(&["--af", "x.amb"]));
        let mut p = AmbientParams::default();
        apply_ambient(&mut p, &a.ambient).unwrap();
        assert_eq!(
            (
                p.bounces,
                p.accuracy,
                p.resolution,
                p.divisions,
                p.super_samples,
                p.value_weight
            ),
            (2, 0.1, 64, 512, 128, 0)
        );
        assert!(p.list.applies_to("wall") && !p.list.applies_to("glass"));
        let mut argv = s(&["render", "a.rad"]);
        argv.extend(a.rest);
        let r = RenderArgs::try_parse_from(&argv).unwrap();
        assert_eq!(r.af.as_deref(), Some(std::path::Path::new("x.amb")));
    }

    #[test]
    fn later_ambient_options_override_earlier_ones() {
        let a = split_args(&s(&["-ab", "1", "-av", ".1", ".2", ".3", "-ab", "3"]));
        let mut p = AmbientParams::default();
        apply_ambient(&mut p, &a.ambient).unwrap();
        assert_eq!((p.bounces, p.value.y), (3, 0.2));
        let e = apply_ambient(&mut p, &s(&["-av", "1"])).unwrap_err();
        assert_eq!(e.to_string(), "bad ambient option -av: takes 3 value(s)");
    }
}
