//! `render compare A.hdr B.hdr`: how far picture A is from reference B
//! (what Radiance's radcompare reports), for scripts and benchmarks.
//!
//! The exit status says whether the given tolerances hold: 0 when they do
//! (or none were given), 1 when one does not, 2 on bad input.

use super::error::RenderError;
use crate::image::compare::{compare, relative_error_map, Comparison};
use crate::image::{read_hdr_file, Image, ImageError};
use clap::Parser;
use std::path::{Path, PathBuf};

/// `render compare`: compares a test picture with a reference picture.
#[derive(Debug, Parser)]
#[command(name = "render compare")]
pub struct CompareArgs {
    /// The picture under test (.hdr).
    pub test: PathBuf,
    /// The reference picture (.hdr).
    pub reference: PathBuf,
    /// Box-reduce both pictures to fit in N x N first (Radiance's suite uses 128).
    #[arg(long, value_name = "N")]
    pub reduce: Option<u32>,
    /// Write a false-colour PNG of the per-pixel relative error
    /// (black 0, blue 1%, green 10%, red 100% or more).
    #[arg(long, value_name = "FILE.png")]
    pub diff: Option<PathBuf>,
    /// Largest mean relative error of luminance allowed.
    #[arg(long, value_name = "F")]
    pub rel: Option<f64>,
    /// Largest relative RMSE of luminance allowed.
    #[arg(long, value_name = "F")]
    pub rms: Option<f64>,
    /// Largest per-pixel relative error allowed.
    #[arg(long, value_name = "F")]
    pub max: Option<f64>,
}

fn read(path: &Path) -> Result<Image, RenderError> {
    read_hdr_file(path)
        .map(|(img, _)| img)
        .map_err(|source| RenderError::Picture {
            path: path.to_path_buf(),
            source,
        })
}

/// The report printed on standard output, one figure a line.
pub fn report(c: &Comparison) -> String {
    format!(
        "pixels {}\nmean_ref {:.6e}\nmean_test {:.6e}\nrel_rmse {:.6}\nmean_rel_error {:.6}\n\
         bias {:+.6}\nmax_error {:.6}\nfrac_over_10pct {:.6}\n",
        c.pixels,
        c.mean_ref,
        c.mean_test,
        c.rel_rmse,
        c.mean_rel_error,
        c.bias,
        c.max_error,
        c.frac_over_10pct
    )
}

/// The colour of relative error `r` on a log scale from 0.001 to 1.
fn false_colour(r: f64) -> [f32; 3] {
    if r.is_nan() || r <= 1e-3 {
        return [0.0; 3];
    }
    let t = ((r.log10() + 3.0) / 3.0).clamp(0.0, 1.0) as f32; // 0.001 -> 0, 1 -> 1
    let ramp = |c: f32| (1.0 - ((t - c).abs() * 3.0)).clamp(0.0, 1.0);
    [
        ramp(1.0) + ramp(1.333),
        ramp(0.666),
        ramp(0.333) + ramp(0.0),
    ]
}

fn write_diff(path: &Path, a: &Image, b: &Image, reduce: Option<u32>) -> Result<(), ImageError> {
    let (w, h, map) = relative_error_map(a, b, reduce)?;
    let mut img = Image::new(w, h);
    for (p, r) in img.pixels.iter_mut().zip(map) {
        *p = false_colour(r);
    }
    crate::image::write_by_extension(path, &img, &[], Some(1.0))
}

/// Runs `render compare` with the arguments after `compare`.
pub fn run(argv: &[String]) -> i32 {
    let args = match CompareArgs::try_parse_from(argv) {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    let (a, b) = match (read(&args.test), read(&args.reference)) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("render compare: {e}");
            return 2;
        }
    };
    let c = match compare(&a, &b, args.reduce) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("render compare: {e}");
            return 2;
        }
    };
    print!("{}", report(&c));
    if let Some(p) = &args.diff {
        if let Err(e) = write_diff(p, &a, &b, args.reduce) {
            eprintln!("render compare: {}: {e}", p.display());
            return 2;
        }
    }
    let mut ok = true;
    for (name, limit, value) in [
        ("mean relative error", args.rel, c.mean_rel_error),
        ("relative RMSE", args.rms, c.rel_rmse),
        ("largest relative error", args.max, c.max_error),
    ] {
        if let Some(limit) = limit {
            if value.is_nan() || value > limit {
                eprintln!("render compare: {name} {value:.6} exceeds {limit}");
                ok = false;
            }
        }
    }
    i32::from(!ok)
}
