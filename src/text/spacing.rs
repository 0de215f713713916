//! Character spacing of a text line (font.c's `uniftext`, `squeeztext`
//! and `proptext`). A line of `n` bytes gets `n + 1` steps on the glyph
//! grid: step 0 leads to the first character's cell, step `k` from
//! character `k - 1`'s cell to character `k`'s, and the last closes the
//! line; the steps add up to the line's width. Steps are C `short`s as in
//! Radiance (stored with wrap-around), so huge spacings misbehave exactly
//! as Radiance's do, without a panic.

use super::font::Font;

/// A line's steps and its width on the glyph grid.
pub struct Spacing {
    pub steps: Vec<i16>,
    pub width: i32,
}

/// Store `v` as a C `short` and give the stored value back.
fn store(steps: &mut [i16], k: usize, v: i32) -> i32 {
    steps[k] = v as i16;
    i32::from(steps[k])
}

/// Fixed spacing (`uniftext`): every character the font has takes a full
/// cell of 255, the others none.
pub fn uniform(line: &[u8], font: &Font) -> Spacing {
    let mut steps = vec![0i16; line.len() + 1];
    let mut width = 0i32;
    for (k, &c) in line.iter().enumerate() {
        if font.glyph(c).is_some() {
            steps[k + 1] = 255;
            width += 255;
        }
    }
    Spacing { steps, width }
}

/// Glyphs packed by their extents (`squeeztext`): `cis` (grid units)
/// between one glyph's right and the next one's left, half of it at each
/// end of the line, and a glyph with no vertex (a space) as wide as the
/// font's mean width. Characters the font lacks take no room.
pub fn squeeze(line: &[u8], font: &Font, cis: i32) -> Spacing {
    let n = line.len();
    let mut steps = vec![0i16; n + 1];
    let mut width = 0i32;
    let (mut k, mut t) = (0usize, 0usize);
    // Leading characters the font lacks: steps of 0.
    let mut glyph = None;
    while t < n {
        t += 1;
        glyph = font.glyph(line[t - 1]);
        if glyph.is_some() {
            break;
        }
        steps[k] = 0;
        k += 1;
    }
    let half = cis / 2;
    steps[k] = half as i16;
    while let Some(g) = glyph {
        if g.verts.is_empty() {
            width = width.wrapping_add(i32::from(steps[k]));
            k += 1;
            store(&mut steps, k, i32::from(font.mwidth));
        } else {
            let v = i32::from(steps[k])
                .wrapping_add(half)
                .wrapping_sub(i32::from(g.left));
            width = width.wrapping_add(store(&mut steps, k, v));
            k += 1;
            store(&mut steps, k, i32::from(g.right).wrapping_add(half));
        }
        glyph = None;
        while t < n {
            t += 1;
            glyph = font.glyph(line[t - 1]);
            if glyph.is_some() {
                break;
            }
            width = width.wrapping_add(i32::from(steps[k]));
            k += 1;
            steps[k] = 0;
        }
    }
    let v = i32::from(steps[k]).wrapping_add(half);
    width = width.wrapping_add(store(&mut steps, k, v));
    Spacing { steps, width }
}

/// Proportional spacing (`proptext`): the squeezed line, then each run of
/// characters stretched or shrunk so that every character the font has
/// (with the spaces that follow it) takes `mwidth + cis` on average,
/// the difference shared out over the run's steps. A character followed
/// by more than `indent - 1` spaces ends a run, so indents stay put.
pub fn proportional(line: &[u8], font: &Font, cis: i32, indent: usize) -> Spacing {
    let n = line.len();
    let Spacing { mut steps, .. } = squeeze(line, font, cis);
    let is_space = |c: u8| font.glyph(c).is_some_and(|g| g.verts.is_empty());
    let mut width = i32::from(steps[0]);
    let mut s = 1usize;
    let mut t = 0usize;
    while t < n {
        let (mut len, mut alen) = (0i32, 0i32);
        let mut next = s;
        let mut end = t;
        let mut tab;
        loop {
            tab = end + 1;
            alen = alen.wrapping_add(i32::from(steps[next]));
            next += 1;
            if font.glyph(line[end]).is_some() {
                while tab < n && is_space(line[tab]) {
                    alen = alen.wrapping_add(i32::from(steps[next]));
                    next += 1;
                    tab += 1;
                }
                len += (tab - end) as i32;
            }
            if indent > 0 && tab - end > indent {
                break;
            }
            end = tab;
            if end >= n {
                break;
            }
        }
        len = len.wrapping_mul(i32::from(font.mwidth).wrapping_add(cis));
        width = width.wrapping_add(len);
        len = len.wrapping_sub(alen);
        while s < next {
            let share = len / (next - s) as i32;
            let v = i32::from(steps[s]).wrapping_add(share);
            store(&mut steps, s, v);
            s += 1;
            len = len.wrapping_sub(share);
        }
        t = tab;
    }
    Spacing { steps, width }
}
