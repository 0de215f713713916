//! rpict's pixel sampling ("quincunx"), renderable piece by piece
//! (Radiance's src/rt/rpict.c: `render`, `fillscanline`, `fillscanbar`,
//! `fillsample`; `bigdiff` from src/common/color.c).
//!
//! rpict does not trace every pixel. With `-ps N` it traces base lines
//! `ystep` rows apart, on each base line every `hstep`-th pixel with a start
//! that zig-zags from one base line to the next, refines a segment of a base
//! line by recursive midpoints where its ends differ by more than `-pt` or
//! where the previous base line's sample-density vector asks for it, and
//! interpolates the rest; then it fills each column of the scanbar between
//! two base lines the same way. See DESIGN.md section 3.
//!
//! The sequential render ([`render_image`]) is [`render_bars`] over all
//! scanbars in order, so a distributed render that passes the shared base
//! lines along (or speculates and [`reconcile`]s) traces the same pixels and
//! produces the same image. Pixel values are memoised per (x, y) in a
//! [`Memo`], so a pixel is never traced twice by one memo.
//!
//! Coordinates are rpict's: `x` from the left, `y` from the bottom.
//!
//! # Where this differs from rpict.c
//!
//! The traced pixels and interpolated values are rpict's (tests/pict_rpict.rs
//! checks ray counts and pixels against rpict itself), except:
//! - When a zig-zag start falls on pixel 0 (every second base line at
//!   `-ps 1`, or a one-pixel-wide image) rpict traces pixel 0 again; the
//!   memo does not (with keyed jitter the value is the same).
//! - On some even lines rpict reads one entry past its density array (an
//!   undefined byte); the missing entry counts as 0 here, leaving the budget
//!   to the one overlapping segment of the line above.
//! - rpict's line counter (the zig-zag parity) is a static that runs on
//!   across the frames of one rpict process; here every image and every
//!   window starts with the same parity as rpict's first line.
//! - Colours are f64 (rpict's are f32); there is no depth criterion, as in
//!   rpict without `-z`; no recovery of a killed render (`-r`, `-ro`).
//! - Windows and speculation are not rpict's; they are what a distributed
//!   render needs (DESIGN.md section 3).

mod bars;
mod sample;
mod scanline;
mod window;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod window_tests;

pub use bars::{reconcile, render_bars, speculate_bars, BarsOutput, Reconciled, Speculation};
pub use sample::{bigdiff, Memo};
pub use scanline::BaseLine;
pub use window::{render_image, render_window, windows, PictStats, Rect, WindowOutput};

use crate::color::Color;
use serde::{Deserialize, Serialize};

/// rpict's largest `-ps` (its `MAXDIV`); larger values are reduced to it.
pub const MAXDIV: u32 = 16;

/// What pict needs from a renderer: the colour of one primary sample of
/// pixel (x, y) (x from the left, y from the BOTTOM as in rpict, integer
/// pixel coordinates of the full image). The source applies `-pj` jitter
/// itself, keyed by (frame, x, y) via `crate::random::RandomKey`, so a
/// pixel's value never depends on who traces it.
pub trait PixelSource: Sync {
    /// Trace the primary ray of pixel (x, y) (rpict's `pixvalue`).
    fn trace(&self, x: u32, y: u32) -> Color;

    /// Hook for rpict's `drawsources` (src/rt/srcdraw.c, on under `-dv`):
    /// light sources smaller than a pixel, which interpolation would lose,
    /// are drawn into the filled pixels afterwards.
    ///
    /// Called once per scanbar after the bar is filled, with the bar's
    /// bottom base line and interior rows (not its top base line, as in
    /// rpict, so the image's top row is never drawn into). The drawn bottom
    /// base line is what the next bar interpolates from and what
    /// [`BaseLine::colors`] carries. An implementation must act per pixel:
    /// the new value of a pixel may depend only on (x, y) and its old value
    /// (rpict's does), so that a bar gives the same result whichever piece
    /// draws it. The default draws nothing.
    fn draw_sources(&self, region: &mut SourceRegion<'_>) {
        let _ = region;
    }
}

/// A block of filled pixels handed to [`PixelSource::draw_sources`].
pub struct SourceRegion<'a> {
    /// Full-image x of the region's first column.
    pub x0: u32,
    /// Full-image y of the region's first (lowest) row.
    pub y0: u32,
    /// Columns in the region.
    pub width: u32,
    /// The clamped `-ps` the region was sampled at: sources narrower than
    /// this many pixels are the ones interpolation may lose.
    pub psample: u32,
    /// Row-major pixel values; row `r` is image row `y0 + r` (bottom row
    /// first, as rpict's scanbar arrays).
    pub pixels: &'a mut [Color],
}

impl SourceRegion<'_> {
    /// Rows in the region.
    pub fn rows(&self) -> u32 {
        (self.pixels.len() / self.width.max(1) as usize) as u32
    }

    /// The pixel at full-image (x, y).
    pub fn get_mut(&mut self, x: u32, y: u32) -> &mut Color {
        let i = (y - self.y0) as usize * self.width as usize + (x - self.x0) as usize;
        &mut self.pixels[i]
    }
}

/// rpict's pixel-sampling options.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PictParams {
    /// Image width in pixels (`-x`, after view-aspect adjustment).
    pub width: u32,
    /// Image height in pixels (`-y`).
    pub height: u32,
    /// `-ps`: pixel sample spacing; clamped to 1..=[`MAXDIV`] as rpict does.
    pub ps: u32,
    /// `-pt`: the relative colour difference above which a segment is
    /// refined rather than interpolated.
    pub pt: f64,
}

impl PictParams {
    /// `-ps` clamped as rpict clamps it: below 1 becomes 1, above
    /// [`MAXDIV`] becomes [`MAXDIV`] ([`scanbars`] warns of that).
    pub fn psample(&self) -> u32 {
        self.ps.clamp(1, MAXDIV)
    }

    /// Horizontal spacing of traced pixels on a base line: `(ps*140+49)/99`.
    pub fn hstep(&self) -> u32 {
        (self.psample() * 140 + 49) / 99
    }

    /// Rows from one base line to the next: `(ps*99+70)/140`.
    pub fn ystep(&self) -> u32 {
        (self.psample() * 99 + 70) / 140
    }
}

/// One scanbar: the rows between two base lines, top first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct BarSpan {
    /// Position of the bar in top-down order (0 = the top bar).
    pub index: usize,
    /// rpict y of the bar's top base line (shared with the bar above).
    pub top: u32,
    /// rpict y of the bar's bottom base line (shared with the bar below).
    pub bottom: u32,
}

impl BarSpan {
    /// Rows from the bottom base line to the top one (rpict's current
    /// `ystep`; shorter for the last bar). 0 only for a one-row image.
    pub fn ysize(&self) -> u32 {
        self.top - self.bottom
    }

    /// The rows (rpict y) whose output pixels this bar delivers: its bottom
    /// base line and interior, and for the top bar also the image's top row.
    pub fn rows(&self) -> std::ops::RangeInclusive<u32> {
        let hi = if self.index == 0 {
            self.top
        } else {
            self.top - 1
        };
        self.bottom..=hi
    }
}

/// The scanbars of an image `height` rows tall, top first: `ystep` rows
/// each, the last one shortened to end at row 0 (rpict's "bottom adjust").
/// A one-row image has one bar of height 0 that holds only its top line; an
/// empty image has none.
pub fn scanbars(params: &PictParams) -> Vec<BarSpan> {
    if params.ps > MAXDIV {
        tracing::warn!("pixel sampling reduced from {} to {}", params.ps, MAXDIV);
    }
    if params.width == 0 {
        return Vec::new();
    }
    bars_of_height(params.height, params.ystep())
}

/// The scanbars of a picture `height` rows tall at row spacing `ystep`.
fn bars_of_height(height: u32, ystep: u32) -> Vec<BarSpan> {
    match height {
        0 => Vec::new(),
        1 => vec![BarSpan {
            index: 0,
            top: 0,
            bottom: 0,
        }],
        _ => {
            let mut bars = Vec::new();
            let mut top = height - 1;
            while top > 0 {
                let bottom = top.saturating_sub(ystep);
                bars.push(BarSpan {
                    index: bars.len(),
                    top,
                    bottom,
                });
                top = bottom;
            }
            bars
        }
    }
}

/// Whether the base line numbered `line` (0 = the image's top line, bar
/// `k`'s bottom line is `k + 1`) starts its zig-zag at `hstep` (rpict's odd
/// call count `nc`) rather than at `hstep/2`.
fn line_is_odd(line: usize) -> bool {
    line % 2 == 0
}
