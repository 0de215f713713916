//! Command-line arguments of `render`, in rpict's spelling.
//!
//! rpict's options are single-dash words (`-ab 2`, `-vp 0 0 1`, `-ps 4`),
//! which clap does not parse as such. A first pass ([`split_args`]) takes the
//! view options out, in order, for [`crate::view::View`] to apply as rpict
//! does (later ones override earlier ones, `-vf` files included), and turns
//! the other rpict words into clap's `--word` form. clap does the rest.

use clap::Parser;
use std::path::PathBuf;

/// rpict options of more than one letter that take this many values.
/// They are rewritten from `-word` to `--word` for clap.
const RPICT_WORDS: &[(&str, usize)] = &[("pa", 1), ("ps", 1), ("pt", 1), ("pj", 1)];

/// View options (`-v...`) and how many values each takes.
fn view_arity(word: &str) -> Option<usize> {
    match word {
        "-vf" | "-vh" | "-vv" | "-vo" | "-va" | "-vs" | "-vl" => Some(1),
        "-vp" | "-vd" | "-vu" => Some(3),
        w if w.starts_with("-vt") && w.len() == 4 => Some(0),
        _ => None,
    }
}

/// The arguments split into view options (in order) and the rest (for clap).
#[derive(Debug, Default, PartialEq)]
pub struct SplitArgs {
    pub view: Vec<String>,
    pub rest: Vec<String>,
}

/// Separates view options from the rest and rewrites rpict's multi-letter
/// options into clap's long form. An option missing its values is left for
/// the view parser or clap to report.
pub fn split_args(args: &[String]) -> SplitArgs {
    let mut out = SplitArgs::default();
    let mut i = 0;
    while i < args.len() {
        let a = &args[i];
        if a == "--" {
            out.rest.extend(args[i..].iter().cloned());
            break;
        }
        if let Some(n) = view_arity(a) {
            let end = (i + 1 + n).min(args.len());
            out.view.extend(args[i..end].iter().cloned());
            i = end;
            continue;
        }
        let word = a.strip_prefix('-').filter(|w| !w.starts_with('-'));
        match word.and_then(|w| RPICT_WORDS.iter().find(|(name, _)| *name == w)) {
            Some((name, _)) => out.rest.push(format!("--{name}")),
            None => out.rest.push(a.clone()),
        }
        i += 1;
    }
    out
}

const VIEW_HELP: &str = "\
rpict's options of several letters are shown above as --pa, --ps, --pt, --pj;
type them as rpict does (-pa, -ps, -pt, -pj) or in the long form.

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
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
