//! Base lines and their sample-density vector (rpict.c's `fillscanline`).

use super::sample::{colors_serde, Dir, Tracer};
use super::PixelSource;
use crate::color::Color;
use serde::{Deserialize, Serialize};

/// A filled base line and the sampling state the next base line needs: the
/// line shared by two neighbouring scanbars, as the scanline relay moves it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaseLine {
    /// rpict y of the line.
    pub y: u32,
    /// The line's pixel values after any [`super::PixelSource::draw_sources`]
    /// (what the bar below interpolates from), left to right.
    #[serde(with = "colors_serde")]
    pub colors: Vec<Color>,
    /// rpict's `sampdens` array as this line left it: per segment, how many
    /// pixels were traced, the budget the next line's overlapping segments
    /// get (halved). `width/hstep + 2` entries; empty when `hstep <= 2`
    /// (rpict keeps none then).
    pub density: Vec<u8>,
    /// Whether this line started its zig-zag at `hstep` (rpict's odd call
    /// count) rather than at `hstep/2`; alternates line to line.
    pub parity: bool,
}

/// The density vector rpict starts an image with: every entry `hstep`, or
/// none when `hstep <= 2`.
pub(super) fn initial_density(width: u32, hstep: u32) -> Vec<u8> {
    if hstep > 2 {
        vec![hstep as u8; (width / hstep + 2) as usize]
    } else {
        Vec::new()
    }
}

/// The density vector a speculative piece assumes for the base line above
/// it that it has not got: all zeros, that is no forced refinement, only
/// what `-pt` asks for. (rpict never needs this; the value only changes how
/// many pixels the speculation traces in vain.)
pub(super) fn assumed_density(width: u32, hstep: u32) -> Vec<u8> {
    let mut d = initial_density(width, hstep);
    d.fill(0);
    d
}

/// Fill the base line at picture row `y` into `line` (one entry per
/// column), as rpict's `fillscanline`: trace pixel 0, then every `hstep`-th
/// pixel starting at `hstep` (`odd`) or `hstep/2`, the last segment
/// shortened to end at the last column; refine each segment with
/// [`Tracer::fill_sample`] under the budget the density vector gives it,
/// and leave in `density` what this line traced.
pub(super) fn fill_scanline<S: PixelSource>(
    line: &mut [Color],
    y: u32,
    density: &mut [u8],
    odd: bool,
    hstep: u32,
    tr: &mut Tracer<'_, S>,
) {
    let xres = line.len() as i64;
    let use_sd = !density.is_empty();
    let mut xstep = i64::from(hstep);
    let (mut bl, mut b) = (xstep as i32, xstep as i32);
    line[0] = tr.sample(0, y);
    let mut i = if odd { xstep } else { xstep / 2 };
    let mut k = 0;
    while i < xres - 1 + xstep {
        if i >= xres {
            xstep += xres - 1 - i;
            i = xres - 1;
        }
        // rpict traces pixel 0 again when an even line at -ps 1 starts at 0.
        if i > 0 {
            line[i as usize] = tr.sample(i as u32, y);
        }
        if use_sd {
            // rpict reads one entry past its array on some even lines; the
            // missing entry counts as 0 here (see the module notes).
            let next = density.get(k + 1).copied().unwrap_or(0);
            b = i32::from(density[k].max(next));
        }
        let start = if i <= xstep { 0 } else { i - xstep };
        let seg = &mut line[start as usize..=i as usize];
        b = tr.fill_sample(seg, start as u32, y, Dir::Across, b / 2);
        if use_sd {
            density[k] = if odd { bl } else { b } as u8;
            k += 1;
        }
        bl = b;
        i += xstep;
    }
    if use_sd && odd {
        density[k] = bl as u8;
    }
}

/// Fill the interior rows of a scanbar whose base lines are filled, as
/// rpict's `fillscanbar`: each column from left to right by
/// [`Tracer::fill_sample`], the budget of a column half the number of
/// pixels the column before it traced (the first column's half the bar's
/// height). `rows` holds `ysize + 1` rows of `width` pixels, row `j` being
/// picture row `y + j` (row 0 the bottom base line).
pub(super) fn fill_scanbar<S: PixelSource>(
    rows: &mut [Color],
    width: usize,
    y: u32,
    tr: &mut Tracer<'_, S>,
) {
    let ysize = rows.len() / width - 1;
    let mut vline = vec![Color::ZERO; ysize + 1];
    let mut b = ysize as i32;
    for i in 0..width {
        vline[0] = rows[i];
        vline[ysize] = rows[ysize * width + i];
        b = tr.fill_sample(&mut vline, i as u32, y, Dir::Up, b / 2);
        for (j, c) in vline.iter().enumerate().take(ysize).skip(1) {
            rows[j * width + i] = *c;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pict::Memo;

    struct Flat;
    impl PixelSource for Flat {
        fn trace(&self, _x: u32, _y: u32) -> Color {
            Color::ONE
        }
    }

    fn line_samples(width: usize, hstep: u32, odd: bool, density: &mut [u8]) -> Vec<u32> {
        let mut memo = Memo::new();
        let mut tr = Tracer {
            src: &Flat,
            memo: &mut memo,
            x0: 0,
            y0: 0,
            pt: 0.05,
            samples: Vec::new(),
        };
        let mut line = vec![Color::ZERO; width];
        fill_scanline(&mut line, 0, density, odd, hstep, &mut tr);
        assert!(line.iter().all(|c| *c == Color::ONE));
        let mut xs: Vec<u32> = tr.samples.iter().map(|s| s.0).collect();
        xs.sort_unstable();
        xs
    }

    #[test]
    fn zig_zag_start_and_shortened_last_segment() {
        // -ps 4: hstep 6. Without forced refinement only the grid is traced.
        let mut d = assumed_density(20, 6);
        assert_eq!(d.len(), 5);
        assert_eq!(line_samples(20, 6, true, &mut d), vec![0, 6, 12, 18, 19]);
        // The odd line shifts its counts by one segment, first entry hstep.
        assert_eq!(d, vec![6, 0, 0, 0, 0]);
        let mut d = assumed_density(20, 6);
        assert_eq!(line_samples(20, 6, false, &mut d), vec![0, 3, 9, 15, 19]);
    }

    #[test]
    fn density_budget_forces_refinement() {
        // The initial density (all hstep = 6) gives each segment budget 3:
        // points 3, 1 and 4 of each 6-pixel segment (fill_sample's order).
        let mut d = initial_density(13, 6);
        let xs = line_samples(13, 6, true, &mut d);
        assert_eq!(xs, vec![0, 1, 3, 4, 6, 7, 9, 10, 12]);
        assert_eq!(d, vec![6, 3, 3, 6]);
    }
}
