//! Pixel memo and recursive midpoint refinement (rpict.c's `pixvalue`
//! call sites and `fillsample`; color.c's `bigdiff`).

use super::PixelSource;
use crate::color::Color;
use rustc_hash::FxHashMap;

/// Whether two colours differ by more than the fraction `md` in any
/// channel, relative to the smaller side (Radiance's `bigdiff`).
pub fn bigdiff(c1: Color, c2: Color, md: f64) -> bool {
    (0..3).any(|i| c1[i] - c2[i] > md * c2[i] || c2[i] - c1[i] > md * c1[i])
}

/// Traced pixel values memoised per (x, y) of one frame: a pixel traced
/// once is never traced again through the same memo. One memo per client
/// and frame lets a speculative piece be reconciled by tracing only the
/// pixels the true sampling adds. Keyed with the Fx hash: the default
/// SipHash and the table's regrowth cost 5-7% of a cheap render (Cornell
/// at `-ab 1`, perf).
#[derive(Clone, Debug, Default)]
pub struct Memo {
    values: FxHashMap<(u32, u32), Color>,
    traced: u64,
}

impl Memo {
    /// An empty memo.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty memo with room for the pixels rpict's sampling traces in
    /// a `width` x `rows` area: every `hstep`-th pixel of every `ystep`-th
    /// row, twice over for the refinement between them.
    pub fn for_area(params: &super::PictParams, width: u32, rows: u32) -> Self {
        let n = u64::from(width) * u64::from(rows) * 2 / u64::from(params.hstep() * params.ystep());
        Memo {
            values: FxHashMap::with_capacity_and_hasher(n as usize, Default::default()),
            traced: 0,
        }
    }

    /// Primary rays traced through this memo so far (one per pixel).
    pub fn traced(&self) -> u64 {
        self.traced
    }

    /// The memoised value of pixel (x, y), if it was traced.
    pub fn get(&self, x: u32, y: u32) -> Option<Color> {
        self.values.get(&(x, y)).copied()
    }

    /// The value of pixel (x, y), tracing it if it is not memoised yet.
    pub fn value(&mut self, x: u32, y: u32, src: &impl PixelSource) -> Color {
        if let Some(&c) = self.values.get(&(x, y)) {
            return c;
        }
        let c = src.trace(x, y);
        self.traced += 1;
        self.values.insert((x, y), c);
        c
    }
}

/// Direction of a segment being filled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Dir {
    /// Along a base line (`fillscanline`).
    Across,
    /// Up a column of a scanbar (`fillscanbar`).
    Up,
}

/// The sampling pass of one piece: where its picture sits in the image,
/// where pixel values come from, and which pixels the pass sampled.
pub(super) struct Tracer<'a, S: PixelSource> {
    pub src: &'a S,
    pub memo: &'a mut Memo,
    /// Offset of the picture being sampled (a window) in the full image.
    pub x0: u32,
    pub y0: u32,
    /// `-pt`.
    pub pt: f64,
    /// Full-image pixels this pass sampled, in sampling order.
    pub samples: Vec<(u32, u32)>,
}

impl<S: PixelSource> Tracer<'_, S> {
    /// The value of picture pixel (x, y), recorded as sampled by this pass.
    pub fn sample(&mut self, x: u32, y: u32) -> Color {
        let (gx, gy) = (self.x0 + x, self.y0 + y);
        self.samples.push((gx, gy));
        self.memo.value(gx, gy, self.src)
    }

    /// Fill the interior of `line` (its ends are known) by recursive
    /// midpoints, as rpict's `fillsample`: the midpoint is traced when the
    /// budget `b` is positive or the ends differ by more than `-pt`,
    /// otherwise interpolated linearly; the left half gets budget
    /// `(b-1)/2`, the right half `b/2`. `line[0]` is picture pixel (x, y).
    /// Returns the number of pixels traced.
    pub fn fill_sample(&mut self, line: &mut [Color], x: u32, y: u32, dir: Dir, b: i32) -> i32 {
        let len = line.len() - 1;
        if len <= 1 {
            return 0;
        }
        let mid = len >> 1;
        let (mx, my) = match dir {
            Dir::Across => (x + mid as u32, y),
            Dir::Up => (x, y + mid as u32),
        };
        let mut ncut = 0;
        if b > 0 || bigdiff(line[0], line[len], self.pt) {
            line[mid] = self.sample(mx, my);
            ncut += 1;
        } else {
            let ratio = mid as f64 / len as f64;
            line[mid] = line[len] * ratio + line[0] * (1.0 - ratio);
        }
        ncut += self.fill_sample(&mut line[..=mid], x, y, dir, (b - 1) / 2);
        ncut += self.fill_sample(&mut line[mid..], mx, my, dir, b / 2);
        ncut
    }
}

/// serde for colour vectors as `[f64; 3]` triples (glam is built without
/// its serde feature).
pub(super) mod colors_serde {
    use crate::color::Color;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[Color], s: S) -> Result<S::Ok, S::Error> {
        let triples: Vec<[f64; 3]> = v.iter().map(|c| c.to_array()).collect();
        triples.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Color>, D::Error> {
        let triples = Vec::<[f64; 3]>::deserialize(d)?;
        Ok(triples.into_iter().map(Color::from_array).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Ramp;
    impl PixelSource for Ramp {
        fn trace(&self, x: u32, _y: u32) -> Color {
            Color::splat(1.0 + x as f64)
        }
    }

    #[test]
    fn bigdiff_is_relative_to_the_smaller_side() {
        let a = Color::new(1.0, 1.0, 1.0);
        assert!(!bigdiff(a, Color::new(1.04, 1.0, 1.0), 0.05));
        assert!(bigdiff(a, Color::new(1.0, 1.06, 1.0), 0.05));
        assert!(bigdiff(Color::new(1.0, 1.0, 1.06), a, 0.05));
        assert!(!bigdiff(Color::ZERO, Color::ZERO, 0.0));
    }

    #[test]
    fn memo_traces_each_pixel_once() {
        let mut memo = Memo::new();
        assert_eq!(memo.value(3, 4, &Ramp), Color::splat(4.0));
        assert_eq!(memo.value(3, 4, &Ramp), Color::splat(4.0));
        assert_eq!(memo.traced(), 1);
        assert_eq!(memo.get(3, 4), Some(Color::splat(4.0)));
        assert_eq!(memo.get(4, 3), None);
    }

    #[test]
    fn budget_forces_midpoints_and_halves() {
        // A constant segment of length 8 with budget 3: the midpoint (4),
        // then left budget 1 (point 2) and right budget 1 (point 6).
        let mut memo = Memo::new();
        let mut tr = Tracer {
            src: &Ramp,
            memo: &mut memo,
            x0: 0,
            y0: 0,
            pt: 1e9,
            samples: Vec::new(),
        };
        let mut line = vec![Color::ONE; 9];
        let n = tr.fill_sample(&mut line, 0, 0, Dir::Across, 3);
        assert_eq!(n, 3);
        assert_eq!(tr.samples, vec![(4, 0), (2, 0), (6, 0)]);
        // Interpolated pixels lie between their segment's ends: 5 between
        // traced 4 (value 5) and 6 (value 7), 7 between 6 and the end 8 (1).
        assert_eq!(line[5].x, 6.0);
        assert_eq!(line[7].x, 4.0);
        assert_eq!(line[1].x, 2.0);
    }
}
