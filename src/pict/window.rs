//! Windows rendered as their own small rpict images, and the sequential
//! render of the whole image (rpict.c's `render`).

use super::bars::{run_bars, Picture};
use super::sample::colors_serde;
use super::{render_bars, scanbars, Memo, PictParams, PixelSource};
use crate::color::Color;
use crate::image::{flip_y, Image};
use serde::{Deserialize, Serialize};

/// A rectangle of the image in rpict coordinates: columns `x0..x0+width`,
/// rows `y0..y0+height` counted from the bottom.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rect {
    /// First column.
    pub x0: u32,
    /// First (lowest) row, rpict y.
    pub y0: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

/// The pixels of a window and what it traced.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WindowOutput {
    /// The window rendered.
    pub window: Rect,
    /// Row-major pixels, the window's top row first.
    #[serde(with = "colors_serde")]
    pub pixels: Vec<Color>,
    /// Full-image pixels whose traced value the window's sampling used.
    pub samples: Vec<(u32, u32)>,
    /// Primary rays traced for this window (fewer than `samples` when the
    /// memo already held some of them).
    pub traced: u64,
}

impl WindowOutput {
    /// Copy the window's pixels into `image` (row 0 at the top), counting
    /// values that are not finite and writing them as black. Returns that
    /// count.
    pub fn paste(&self, image: &mut Image) -> u64 {
        let Rect {
            x0,
            y0,
            width,
            height,
        } = self.window;
        if height == 0 {
            return 0;
        }
        paste_rows(image, x0, y0 + height - 1, width, &self.pixels)
    }
}

/// Copy row-major `pixels`, `width` wide, whose first row is rpict row
/// `y_top`, into `image` at column `x0`; non-finite values become black and
/// are counted.
pub(super) fn paste_rows(
    image: &mut Image,
    x0: u32,
    y_top: u32,
    width: u32,
    pixels: &[Color],
) -> u64 {
    let mut bad = 0;
    for (r, row) in pixels.chunks(width.max(1) as usize).enumerate() {
        let irow = flip_y(image.height as u32, y_top - r as u32) as usize;
        for (c, v) in row.iter().enumerate() {
            bad += u64::from(!v.is_finite());
            image.set(x0 as usize + c, irow, to_rgb(*v));
        }
    }
    bad
}

/// The image cut into `count` uniform windows (the `window` strategy's
/// `--windows N`): `a` columns by `b` rows with `a * b = count`, chosen to
/// make the windows as square as possible; window edges at `i * width / a`
/// and `j * height / b`. Listed top row first, left to right. `None` when
/// `count` windows cannot all hold a pixel.
pub fn windows(params: &PictParams, count: u32) -> Option<Vec<Rect>> {
    let (w, h) = (params.width, params.height);
    let squareness = |a: u32| {
        let (ww, wh) = (
            f64::from(w) / f64::from(a),
            f64::from(h) * f64::from(a) / f64::from(count),
        );
        (ww / wh).ln().abs()
    };
    let cols = (1..=count)
        .filter(|a| count % a == 0 && *a <= w && count / a <= h)
        .min_by(|a, b| squareness(*a).total_cmp(&squareness(*b)))?;
    let rows = count / cols;
    let mut out = Vec::with_capacity(count as usize);
    for r in 0..rows {
        let (top, bottom) = (r * h / rows, (r + 1) * h / rows); // rows from the top
        for c in 0..cols {
            let (x0, x1) = (c * w / cols, (c + 1) * w / cols);
            out.push(Rect {
                x0,
                y0: h - bottom,
                width: x1 - x0,
                height: bottom - top,
            });
        }
    }
    Some(out)
}

/// Render `window` as its own small rpict image: its scanbars, base-line
/// grid and density vector start afresh at the window's top left, so
/// windows trace more pixels than the sequential render (DESIGN.md section
/// 3, fact 2). A whole-image window is exactly the sequential render.
pub fn render_window(
    params: &PictParams,
    window: Rect,
    src: &impl PixelSource,
    memo: &mut Memo,
) -> WindowOutput {
    assert!(
        window.x0 + window.width <= params.width && window.y0 + window.height <= params.height,
        "window {window:?} outside the {}x{} image",
        params.width,
        params.height
    );
    let pic = Picture {
        x0: window.x0,
        y0: window.y0,
        width: window.width,
        height: window.height,
        ..Picture::whole(params)
    };
    let nbars = pic.bars().len();
    let before = memo.traced();
    let (pixels, samples) = if nbars == 0 {
        (Vec::new(), Vec::new())
    } else {
        let out = run_bars(&pic, 0..nbars, None, None, src, memo);
        (out.pixels, out.samples)
    };
    WindowOutput {
        window,
        pixels,
        samples,
        traced: memo.traced() - before,
    }
}

/// Counts from a render.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PictStats {
    /// Primary rays traced (one per traced pixel).
    pub traced: u64,
    /// Pixels in the image.
    pub pixels: u64,
    /// Pixel values that were not finite, written as black.
    pub nonfinite: u64,
}

/// The sequential render: [`render_bars`] over all scanbars in order, each
/// run handed the line the one before left, exactly as rpict renders.
pub fn render_image(params: &PictParams, src: &impl PixelSource) -> (Image, PictStats) {
    let mut memo = Memo::new();
    let mut image = Image::new(params.width as usize, params.height as usize);
    let nbars = scanbars(params).len();
    let mut nonfinite = 0;
    if nbars > 0 {
        nonfinite = render_bars(params, 0..nbars, None, src, &mut memo).paste(&mut image);
    }
    let stats = PictStats {
        traced: memo.traced(),
        pixels: u64::from(params.width) * u64::from(params.height),
        nonfinite,
    };
    (image, stats)
}

/// A colour as the image's f32 triple, black when not finite.
fn to_rgb(c: Color) -> [f32; 3] {
    if c.is_finite() {
        [c.x as f32, c.y as f32, c.z as f32]
    } else {
        [0.0; 3]
    }
}
