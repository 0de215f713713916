//! Runs of scanbars, the piece the scanbar strategies hand out (rpict.c's
//! `render` loop, cut at any bar), with speculation and reconciliation.

use super::sample::{colors_serde, Tracer};
use super::scanline::{assumed_density, fill_scanbar, fill_scanline, initial_density, BaseLine};
use super::{bars_of_height, line_is_odd, BarSpan, Memo, PictParams, PixelSource, SourceRegion};
use crate::color::Color;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::ops::Range;

/// What a speculative piece assumed because the base line above it had not
/// arrived: the density vector it started from and the parity of its top
/// line (parity follows from the bar index, so only the density is a guess).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Speculation {
    /// The density vector assumed for the missing line above.
    pub assumed_density: Vec<u8>,
    /// The parity assumed for the missing line above.
    pub parity: bool,
}

/// The pixels of a run of scanbars and the base line it shares with the
/// bar below.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BarsOutput {
    /// The bars rendered (indices into [`super::scanbars`]).
    pub bars: Range<usize>,
    /// Picture y of the first row of `pixels` (rows run downwards from it
    /// to `bottom.y`, the rows the bars deliver: see [`BarSpan::rows`]).
    pub y_top: u32,
    /// Picture width: columns per row.
    pub width: u32,
    /// Row-major pixels, highest row first (the order of
    /// [`crate::image::Image`]).
    #[serde(with = "colors_serde")]
    pub pixels: Vec<Color>,
    /// The bottom base line of the last bar with its density and parity.
    pub bottom: BaseLine,
    /// Full-image pixels whose traced value these bars' sampling used
    /// (each once), in sampling order.
    pub samples: Vec<(u32, u32)>,
    /// Set when the piece started without the line above. Its pixels are
    /// then provisional (the first bar's interior is left black) and the
    /// piece must be [`reconcile`]d before its pixels or bottom line are
    /// used.
    pub speculation: Option<Speculation>,
}

impl BarsOutput {
    /// Number of rows in `pixels`.
    pub fn rows(&self) -> u32 {
        (self.pixels.len() / self.width.max(1) as usize) as u32
    }

    /// Copy the pixels into `image` (row 0 at the top), writing values that
    /// are not finite as black; returns how many were not finite.
    pub fn paste(&self, image: &mut crate::image::Image) -> u64 {
        super::window::paste_rows(image, 0, self.y_top, self.width, &self.pixels)
    }

    /// The pixel at picture (x, y), if the output holds row y.
    pub fn get(&self, x: u32, y: u32) -> Option<Color> {
        let row = self.y_top.checked_sub(y)?;
        (row < self.rows()).then(|| self.pixels[(row * self.width + x) as usize])
    }
}

/// A picture being sampled: the whole image, or a window of it rendered as
/// its own small image.
#[derive(Clone, Copy, Debug)]
pub(super) struct Picture {
    pub x0: u32,
    pub y0: u32,
    pub width: u32,
    pub height: u32,
    pub hstep: u32,
    pub ystep: u32,
    pub pt: f64,
    /// The clamped `-ps` ([`PictParams::psample`]).
    pub psample: u32,
}

impl Picture {
    /// The whole image of `params`.
    pub fn whole(params: &PictParams) -> Self {
        Picture {
            x0: 0,
            y0: 0,
            width: params.width,
            height: params.height,
            hstep: params.hstep(),
            ystep: params.ystep(),
            pt: params.pt,
            psample: params.psample(),
        }
    }

    pub fn bars(&self) -> Vec<BarSpan> {
        if self.width == 0 {
            return Vec::new();
        }
        bars_of_height(self.height, self.ystep)
    }
}

/// Render scanbars `bars` of the image (indices into [`super::scanbars`]).
///
/// The top bar (`bars.start == 0`) computes the image's top line itself
/// (then `above` must be `None`). A later run takes the base line `above`
/// it, as the run above left it; given `None` it speculates (see
/// [`Speculation`]) and must be [`reconcile`]d when the line arrives.
/// Pixel values come through `memo`, so no pixel is traced twice.
pub fn render_bars(
    params: &PictParams,
    bars: Range<usize>,
    above: Option<&BaseLine>,
    src: &impl PixelSource,
    memo: &mut Memo,
) -> BarsOutput {
    run_bars(&Picture::whole(params), bars, above, None, src, memo)
}

/// Render scanbars `bars` (not the top one) speculatively from a chosen
/// guess of the density vector the missing line above leaves, for a
/// caller with a better guess than [`render_bars`]'s (none forced), such
/// as the same line of the previous frame. `assumed_density` must have the
/// length of [`BaseLine::density`] (`width/hstep + 2`, or 0 at `-ps 1`).
pub fn speculate_bars(
    params: &PictParams,
    bars: Range<usize>,
    assumed_density: Vec<u8>,
    src: &impl PixelSource,
    memo: &mut Memo,
) -> BarsOutput {
    assert!(bars.start > 0, "the top bar needs no speculation");
    let want = initial_density(params.width, params.hstep()).len();
    assert_eq!(assumed_density.len(), want, "length of the assumed density");
    let pic = Picture::whole(params);
    run_bars(&pic, bars, None, Some(assumed_density), src, memo)
}

/// A reconciled speculative piece and what speculating cost.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reconciled {
    /// The piece as if it had had the true line from the start.
    pub output: BarsOutput,
    /// Pixels traced while reconciling: those the true density adds.
    pub added: u64,
    /// Pixels the speculation traced that the true sampling does not use:
    /// the primary rays speculation wasted.
    pub wasted: u64,
}

/// Finish a speculative piece now that the true base line `above` it has
/// arrived: re-run its bars from that line through the same `memo`, so only
/// the pixels the true density adds are traced.
pub fn reconcile(
    params: &PictParams,
    speculative: &BarsOutput,
    above: &BaseLine,
    src: &impl PixelSource,
    memo: &mut Memo,
) -> Reconciled {
    assert!(
        speculative.speculation.is_some(),
        "reconcile of a piece that did not speculate"
    );
    let before = memo.traced();
    let output = render_bars(params, speculative.bars.clone(), Some(above), src, memo);
    let used: HashSet<&(u32, u32)> = output.samples.iter().collect();
    let wasted = speculative
        .samples
        .iter()
        .filter(|s| !used.contains(s))
        .count() as u64;
    Reconciled {
        added: memo.traced() - before,
        wasted,
        output,
    }
}

/// The state a run of bars starts from.
struct Start {
    /// The top line's colours; `None` when speculating without it.
    top: Option<Vec<Color>>,
    /// The density vector the top line left (or an assumed one).
    density: Vec<u8>,
    /// The top line's parity.
    parity: bool,
    speculation: Option<Speculation>,
}

/// [`render_bars`] on any picture: the one implementation of rpict's rule.
pub(super) fn run_bars(
    pic: &Picture,
    bars: Range<usize>,
    above: Option<&BaseLine>,
    assume: Option<Vec<u8>>,
    src: &impl PixelSource,
    memo: &mut Memo,
) -> BarsOutput {
    let spans = pic.bars();
    assert!(
        bars.start < bars.end && bars.end <= spans.len(),
        "bars {bars:?} not in 0..{}",
        spans.len()
    );
    let w = pic.width as usize;
    let mut tr = Tracer {
        src,
        memo,
        x0: pic.x0,
        y0: pic.y0,
        pt: pic.pt,
        samples: Vec::new(),
    };
    let first = spans[bars.start];
    let mut pixels = Vec::new();
    let Start {
        mut top,
        mut density,
        mut parity,
        speculation,
    } = start(pic, &first, above, assume, &mut tr);
    if first.index == 0 {
        pixels.extend_from_slice(top.as_deref().unwrap_or_default());
    }
    for span in spans[bars.clone()].iter().filter(|s| s.ysize() > 0) {
        // (A one-row image has a bar of height 0: its top line is all.)
        parity = !parity;
        let rows = fill_bar(pic, span, top.as_deref(), &mut density, parity, &mut tr);
        for row in rows.chunks(w).skip(1).rev() {
            pixels.extend_from_slice(row);
        }
        pixels.extend_from_slice(&rows[..w]);
        top = Some(rows[..w].to_vec());
    }
    BarsOutput {
        y_top: *first.rows().end(),
        width: pic.width,
        pixels,
        bottom: BaseLine {
            y: spans[bars.end - 1].bottom,
            colors: top.unwrap_or_default(),
            density,
            parity,
        },
        samples: tr.samples,
        speculation,
        bars,
    }
}

/// The state before the first bar: the image's top line traced afresh
/// (bar 0), the line above as given, or a speculation.
fn start<S: PixelSource>(
    pic: &Picture,
    first: &BarSpan,
    above: Option<&BaseLine>,
    assume: Option<Vec<u8>>,
    tr: &mut Tracer<'_, S>,
) -> Start {
    let parity = line_is_odd(first.index);
    if first.index == 0 {
        assert!(above.is_none(), "the top bar has no line above it");
        let mut density = initial_density(pic.width, pic.hstep);
        let mut line = vec![Color::ZERO; pic.width as usize];
        fill_scanline(&mut line, first.top, &mut density, parity, pic.hstep, tr);
        return Start {
            top: Some(line),
            density,
            parity,
            speculation: None,
        };
    }
    match above {
        Some(line) => {
            assert_eq!(line.y, first.top, "the line above bar {}", first.index);
            assert_eq!(
                line.colors.len(),
                pic.width as usize,
                "width of the line above"
            );
            assert_eq!(line.parity, parity, "parity of the line above");
            Start {
                top: Some(line.colors.clone()),
                density: line.density.clone(),
                parity,
                speculation: None,
            }
        }
        None => {
            let density = assume.unwrap_or_else(|| assumed_density(pic.width, pic.hstep));
            Start {
                top: None,
                speculation: Some(Speculation {
                    assumed_density: density.clone(),
                    parity,
                }),
                density,
                parity,
            }
        }
    }
}

/// Fill one scanbar below the line `top` (unknown when speculating): its
/// bottom base line, then its interior, then any small sources drawn in.
/// Returns its rows, the bottom base line first.
fn fill_bar<S: PixelSource>(
    pic: &Picture,
    span: &BarSpan,
    top: Option<&[Color]>,
    density: &mut [u8],
    parity: bool,
    tr: &mut Tracer<'_, S>,
) -> Vec<Color> {
    let (w, ysize) = (pic.width as usize, span.ysize() as usize);
    let mut rows = vec![Color::ZERO; (ysize + 1) * w];
    fill_scanline(&mut rows[..w], span.bottom, density, parity, pic.hstep, tr);
    let drawn = match top {
        Some(top) => {
            rows[ysize * w..].copy_from_slice(top);
            fill_scanbar(&mut rows, w, span.bottom, tr);
            ysize
        }
        None => 1, // speculative first bar: only its bottom line is known
    };
    let mut region = SourceRegion {
        x0: pic.x0,
        y0: pic.y0 + span.bottom,
        width: pic.width,
        psample: pic.psample,
        pixels: &mut rows[..drawn * w],
    };
    tr.src.draw_sources(&mut region);
    rows.truncate(ysize * w);
    rows
}
