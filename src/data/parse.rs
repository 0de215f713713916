//! Reading a data file's text into a [`DataArray`] (Radiance's `getdata`
//! in data.c), with Radiance's rules and a `file:line:col` for each
//! mistake:
//!
//! - the number of dimensions is an integer from 1 to [`MAXDDIM`];
//! - each dimension is `beg end n` with an integer `n` of at least 2; when
//!   `end - beg` is zero in single precision (`0 0 n`, but also `3 3 n`),
//!   `n` explicit coordinates follow, which must increase or decrease
//!   throughout (Radiance refuses ones that turn back; repeated ones, which
//!   Radiance lets through in a decreasing list and then divides by zero
//!   at, are refused too);
//! - `beg > end` is a decreasing grid;
//! - then exactly the product of the `n` values. Radiance stops reading
//!   there and ignores whatever follows; radfarm calls a word after the
//!   last value a mistake, since nobody reads it (comments may follow).

use super::array::{DataArray, Dim, MAXDDIM};
use super::words::Words;
use super::{DataError, DataErrorKind as K, Field};

impl DataArray {
    /// Parses the text of a data file; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<DataArray, DataError> {
        let mut w = Words::new(text, file);
        let (nd, line, col) = w.int(Field::Dimensions)?;
        if !(1..=MAXDDIM as i64).contains(&nd) {
            return Err(w.error(line, col, K::Dimensions { found: nd }));
        }
        let nd = nd as usize;
        let mut dims = Vec::with_capacity(nd);
        let mut expected = 1usize;
        for d in 1..=nd {
            let (dim, line, col) = dimension(&mut w, d)?;
            let Some(n) = expected.checked_mul(dim.len()) else {
                let points = format!("{expected}x{}", dim.len());
                return Err(w.error(line, col, K::TooLarge { points }));
            };
            expected = n;
            dims.push(dim);
        }
        // Grown as values come, so a false count allocates nothing large.
        let mut values = Vec::with_capacity(expected.min(text.len() / 2 + 1));
        for k in 1..=expected {
            match w.real(Field::Value(k)) {
                Ok((v, _, _)) => values.push(v),
                Err(DataError::Format {
                    at,
                    kind: K::EarlyEnd { .. },
                }) => {
                    let found = values.len();
                    return Err(DataError::Format {
                        at,
                        kind: K::TooFewValues { expected, found },
                    });
                }
                Err(e) => return Err(e),
            }
        }
        if let Ok(extra) = w.next_word() {
            let word = extra.text.to_string();
            return Err(w.error(extra.line, extra.col, K::ExtraValue { expected, word }));
        }
        Ok(DataArray::new(dims, values))
    }
}

/// Dimension `d` (from 1): `beg end n`, and its coordinates if explicit;
/// with the place of its `n`.
fn dimension(w: &mut Words<'_>, d: usize) -> Result<(Dim, u32, u32), DataError> {
    let (org, _, _) = w.real(Field::Begin(d))?;
    let (end, _, _) = w.real(Field::End(d))?;
    let (ne, line, col) = w.int(Field::Count(d))?;
    if ne < 2 {
        return Err(w.error(line, col, K::TooFewPoints { dim: d, found: ne }));
    }
    let ne = ne as usize;
    let siz = end - org;
    if siz != 0.0 {
        return Ok((Dim::Regular { org, siz, ne }, line, col));
    }
    let (mut points, mut places) = (Vec::new(), Vec::new());
    for j in 1..=ne {
        let (p, l, c) = w.real(Field::Coordinate(d, j))?;
        points.push(p);
        places.push((l, c));
    }
    // Radiance's test: each step goes the way of the next one.
    for j in 1..ne - 1 {
        let (a, b, c) = (points[j - 1], points[j], points[j + 1]);
        if (a < b) != (b < c) {
            let (line, col) = places[j + 1];
            return Err(w.error(line, col, K::NotMonotonic { dim: d }));
        }
    }
    if let Some(j) = (1..ne).find(|&j| points[j] == points[j - 1]) {
        let (line, col) = places[j];
        let index = j + 1;
        return Err(w.error(line, col, K::RepeatedCoordinate { dim: d, index }));
    }
    Ok((Dim::Explicit { points }, line, col))
}
