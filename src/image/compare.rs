//! Comparing two pictures: box reduction and luminance error figures
//! (Radiance's `pfilt -1 -r 1 -x W -y H` and the figures behind
//! `radcompare`).

use super::{Image, ImageError};
use crate::color::{luminance, Color};

/// For each of `n` output cells across `src` input cells, the input cells
/// it covers with their overlap as a fraction of the output cell.
fn box_weights(src: usize, n: usize) -> Vec<Vec<(usize, f64)>> {
    let ratio = src as f64 / n as f64;
    (0..n)
        .map(|i| {
            let (lo, hi) = (i as f64 * ratio, (i + 1) as f64 * ratio);
            let first = lo.floor() as usize;
            let last = (hi.ceil() as usize).min(src);
            (first..last)
                .map(|k| {
                    let overlap = hi.min(k as f64 + 1.0) - lo.max(k as f64);
                    (k, overlap / ratio)
                })
                .filter(|&(_, w)| w > 0.0)
                .collect()
        })
        .collect()
}

/// `img` averaged down (or spread up) to `w` x `h` pixels: each output pixel
/// is the area-weighted mean of the input pixels under it, fractional pixels
/// weighted by the part covered, so sizes need not divide. Like
/// `pfilt -1 -r 1 -x w -y h -pa 0`, which uses a box filter. An empty size
/// gives an empty picture.
pub fn box_reduce(img: &Image, w: usize, h: usize) -> Image {
    if w == 0 || h == 0 || img.width == 0 || img.height == 0 {
        return Image::new(w.min(img.width * w), h.min(img.height * h));
    }
    let (wx, wy) = (box_weights(img.width, w), box_weights(img.height, h));
    // Horizontal pass into f64 rows, then vertical.
    let mut across = vec![[0f64; 3]; w * img.height];
    for row in 0..img.height {
        for (i, cells) in wx.iter().enumerate() {
            let acc = &mut across[row * w + i];
            for &(k, weight) in cells {
                let p = img.get(k, row);
                (0..3).for_each(|c| acc[c] += weight * f64::from(p[c]));
            }
        }
    }
    let mut out = Image::new(w, h);
    for (j, cells) in wy.iter().enumerate() {
        for i in 0..w {
            let mut acc = [0f64; 3];
            for &(k, weight) in cells {
                let p = across[k * w + i];
                (0..3).for_each(|c| acc[c] += weight * p[c]);
            }
            out.set(i, j, acc.map(|v| v as f32));
        }
    }
    out
}

/// The size that fits `width` x `height` inside `n` x `n` keeping its
/// aspect, never enlarging (as `pfilt -x n -y n` with square pixels).
pub fn reduced_size(width: usize, height: usize, n: usize) -> (usize, usize) {
    let big = width.max(height);
    if big <= n || n == 0 {
        return (width, height);
    }
    let scale = n as f64 / big as f64;
    let fit = |v: usize| ((v as f64 * scale).round() as usize).clamp(1, n);
    (fit(width), fit(height))
}

/// Floor of the per-pixel relative error's denominator, as a fraction of
/// the reference's mean luminance: keeps black pixels from dividing by 0.
pub const REL_FLOOR: f64 = 0.01;

/// How far a test picture is from a reference, on luminance (cd/m², from
/// Radiance's `luminance()`). With `La`, `Lb` a test and reference pixel,
/// `mean` over all pixels and `M = mean(Lb)`, the per-pixel relative error
/// is `r = |La - Lb| / max((La + Lb) / 2, REL_FLOOR * M)` (radcompare's
/// symmetric relative difference, with a floor that scales with the
/// picture so black pixels count but never divide by zero).
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Pixels compared (after reduction).
    pub pixels: usize,
    /// `M`: mean reference luminance.
    pub mean_ref: f64,
    /// Mean test luminance.
    pub mean_test: f64,
    /// `sqrt(mean((La - Lb)^2)) / M`: RMS error relative to the mean.
    pub rel_rmse: f64,
    /// `mean(r)`: mean per-pixel relative error.
    pub mean_rel_error: f64,
    /// `sqrt(mean(r^2))`: RMS per-pixel relative error (radcompare's `-rms`).
    pub rms_rel_error: f64,
    /// `(mean(La) - M) / M`: relative bias; positive when the test is brighter.
    pub bias: f64,
    /// `max(r)`: largest per-pixel relative error (radcompare's `-max`).
    pub max_error: f64,
    /// `max |La - Lb|`, cd/m².
    pub max_abs_error: f64,
    /// Fraction of pixels with `r > 0.1`.
    pub frac_over_10pct: f64,
}

fn lum(p: [f32; 3]) -> f64 {
    luminance(Color::new(p[0].into(), p[1].into(), p[2].into()))
}

/// Checks that the two pictures have one size and box-reduces both to fit
/// in `n` x `n` when `reduce` is `Some(n)`.
/// Both pictures at the size they are compared at: as they are, or each
/// box-reduced to fit `reduce`; pictures of different sizes (a 256 test
/// against a 512 reference) are fine if they reduce to the same size.
fn reduce_pair(a: &Image, b: &Image, reduce: Option<u32>) -> Result<(Image, Image), ImageError> {
    let mismatch = || ImageError::SizeMismatch(a.width, a.height, b.width, b.height);
    match reduce {
        Some(n) => {
            let (w, h) = reduced_size(b.width, b.height, n as usize);
            if reduced_size(a.width, a.height, n as usize) != (w, h) {
                return Err(mismatch());
            }
            Ok((box_reduce(a, w, h), box_reduce(b, w, h)))
        }
        None if (a.width, a.height) != (b.width, b.height) => Err(mismatch()),
        None => Ok((a.clone(), b.clone())),
    }
}

/// The per-pixel relative error `r` of [`Comparison`] after the same
/// reduction, row 0 at the top: what a false-colour difference image shows.
pub fn relative_error_map(
    a: &Image,
    b: &Image,
    reduce: Option<u32>,
) -> Result<(usize, usize, Vec<f64>), ImageError> {
    let (a, b) = reduce_pair(a, b, reduce)?;
    let n = b.pixels.len().max(1) as f64;
    let mean_ref = b.pixels.iter().map(|&q| lum(q)).sum::<f64>() / n;
    let floor = (REL_FLOOR * mean_ref).max(f64::MIN_POSITIVE);
    let map = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(&p, &q)| {
            let (la, lb) = (lum(p), lum(q));
            (la - lb).abs() / ((la + lb) / 2.0).max(floor)
        })
        .collect();
    Ok((b.width, b.height, map))
}

/// Compares test picture `a` with reference `b`, both first box-reduced to
/// fit in `n` x `n` when `reduce` is `Some(n)`. Pictures of different sizes
/// are an error. When the reference is black (`M = 0`) the relative figures
/// are 0 if the test is black too, infinite otherwise.
pub fn compare(a: &Image, b: &Image, reduce: Option<u32>) -> Result<Comparison, ImageError> {
    let (a, b) = reduce_pair(a, b, reduce)?;
    let n = b.pixels.len();
    let pairs = || {
        a.pixels
            .iter()
            .zip(&b.pixels)
            .map(|(&p, &q)| (lum(p), lum(q)))
    };
    let mean = |s: f64| if n == 0 { 0.0 } else { s / n as f64 };
    let mean_ref = mean(pairs().map(|(_, lb)| lb).sum());
    let mean_test = mean(pairs().map(|(la, _)| la).sum());
    let floor = (REL_FLOOR * mean_ref).max(f64::MIN_POSITIVE);
    let (mut sq, mut rel, mut rel_sq, mut max_rel, mut max_abs, mut over) =
        (0.0, 0.0, 0.0, 0f64, 0f64, 0usize);
    for (la, lb) in pairs() {
        let d = (la - lb).abs();
        let r = d / ((la + lb) / 2.0).max(floor);
        sq += d * d;
        rel += r;
        rel_sq += r * r;
        max_rel = max_rel.max(r);
        max_abs = max_abs.max(d);
        over += usize::from(r > 0.1);
    }
    let relative = |v: f64| match (v == 0.0, mean_ref > 0.0) {
        (true, _) => 0.0,
        (false, true) => v / mean_ref,
        (false, false) => f64::INFINITY,
    };
    Ok(Comparison {
        pixels: n,
        mean_ref,
        mean_test,
        rel_rmse: relative(mean(sq).sqrt()),
        mean_rel_error: mean(rel),
        rms_rel_error: mean(rel_sq).sqrt(),
        bias: relative(mean_test - mean_ref),
        max_error: max_rel,
        max_abs_error: max_abs,
        frac_over_10pct: mean(over as f64),
    })
}
