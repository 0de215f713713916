//! Image geometry: rectangles, scanbars and the uniform window grid.
//!
//! rpict (rpict.c) renders a picture as scanbars of `ystep` rows whose base
//! lines are shared with the neighbours; the window strategy of the paper
//! (section 6.2) cuts the picture into uniformly sized windows instead. Row 0
//! is the top row of the frame.

use serde::{Deserialize, Serialize};

/// A half-open pixel rectangle `[x0, x1) x [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rect {
    /// First column.
    pub x0: u32,
    /// First row (0 = top).
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Rect {
    /// Columns.
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Rows.
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// Pixels.
    pub fn area(&self) -> u64 {
        self.width() as u64 * self.height() as u64
    }
}

/// The rows `[y0, y1)` one scanbar writes. A frame's bars are disjoint and
/// cover every row; which bar writes a shared base line's row is the
/// renderer's choice, made when it lays out the bars.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct BarSpan {
    /// First row (0 = top).
    pub y0: u32,
    /// One past the last row.
    pub y1: u32,
}

/// Bars of `ystep` rows from the top; the last one takes what is left.
pub fn uniform_bars(height: u32, ystep: u32) -> Vec<BarSpan> {
    let step = ystep.max(1);
    (0..height.div_ceil(step))
        .map(|i| BarSpan {
            y0: i * step,
            y1: ((i + 1) * step).min(height),
        })
        .collect()
}

/// Checks that `bars` are non-empty, in order, disjoint and cover `0..height`.
pub fn bars_cover(bars: &[BarSpan], height: u32) -> bool {
    let mut y = 0;
    for b in bars {
        if b.y0 != y || b.y1 <= b.y0 {
            return false;
        }
        y = b.y1;
    }
    y == height && !bars.is_empty()
}

/// The grid `nx x ny = n` whose cells are closest to square, for a
/// `width x height` picture.
pub fn window_grid(width: u32, height: u32, n: u32) -> (u32, u32) {
    let n = n.max(1);
    let mut best = (n, 1);
    let mut best_err = f64::INFINITY;
    for nx in 1..=n {
        if n % nx != 0 {
            continue;
        }
        let ny = n / nx;
        if nx > width.max(1) || ny > height.max(1) {
            continue;
        }
        let aspect = (width as f64 / nx as f64) / (height as f64 / ny as f64);
        let err = aspect.ln().abs();
        if err < best_err {
            best_err = err;
            best = (nx, ny);
        }
    }
    best
}

/// `n` uniform windows of a `width x height` picture, row by row from the
/// top left. Window edges fall on `i * width / nx` and `j * height / ny`.
/// If `n` cannot be laid out within the picture, fewer windows result.
pub fn uniform_windows(width: u32, height: u32, n: u32) -> Vec<Rect> {
    let (nx, ny) = window_grid(width, height, n);
    let (nx, ny) = (nx.min(width.max(1)), ny.min(height.max(1)));
    let cut = |i: u32, len: u32, k: u32| (i as u64 * len as u64 / k as u64) as u32;
    let mut out = Vec::with_capacity((nx * ny) as usize);
    for j in 0..ny {
        for i in 0..nx {
            out.push(Rect {
                x0: cut(i, width, nx),
                x1: cut(i + 1, width, nx),
                y0: cut(j, height, ny),
                y1: cut(j + 1, height, ny),
            });
        }
    }
    out
}

/// The full-width rectangle of bars `spans`.
pub fn bars_rect(width: u32, spans: &[BarSpan]) -> Rect {
    let y0 = spans.first().map_or(0, |s| s.y0);
    let y1 = spans.last().map_or(0, |s| s.y1);
    Rect {
        x0: 0,
        y0,
        x1: width,
        y1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_bars_cover_the_picture() {
        let bars = uniform_bars(100, 7);
        assert_eq!(bars.len(), 15);
        assert_eq!(bars[14], BarSpan { y0: 98, y1: 100 });
        assert!(bars_cover(&bars, 100));
        assert!(!bars_cover(&bars[1..], 100));
    }

    #[test]
    fn window_grid_prefers_square_cells() {
        assert_eq!(window_grid(1000, 1000, 256), (16, 16));
        assert_eq!(window_grid(2000, 1000, 8), (4, 2));
        assert_eq!(
            window_grid(100, 100, 7),
            (1, 7),
            "ties go to full-width bands"
        );
    }

    #[test]
    fn windows_tile_the_picture_once() {
        for (w, h, n) in [(1000, 676, 256), (33, 17, 12), (5, 3, 256), (1, 1, 4)] {
            let wins = uniform_windows(w, h, n);
            let mut seen = vec![0u8; (w * h) as usize];
            for r in &wins {
                assert!(r.area() > 0, "{r:?}");
                for y in r.y0..r.y1 {
                    for x in r.x0..r.x1 {
                        seen[(y * w + x) as usize] += 1;
                    }
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "{w}x{h} n={n}");
        }
    }
}
