//! Radiance's data files and pictures as data: the N-dimensional arrays
//! that `brightdata`, `colordata`, `texdata`, `mixdata`, `plasdata`,
//! `metdata` and `transdata` interpolate, and the three 2-D arrays
//! `colorpict` and `mixpict` make of a picture (Radiance's data.c:
//! `getdata`, `getpict`, `datavalue`; data.h's `DATARRAY`).
//!
//! A data file holds, as white-space separated words with `#` comments to
//! the end of a line:
//!
//! ```text
//! N                      number of dimensions, 1 to 5
//! beg1 end1 n1           per dimension: a regular grid of n points,
//! 0 0 n2 p1 p2 .. pn     or, when beg = end, n explicit coordinates
//! ...
//! v1 v2 ...              n1*n2*..*nN values, the last dimension fastest
//! ```
//!
//! Like Radiance, coordinates and values are kept in single precision, and
//! [`DataArray::value`] does Radiance's arithmetic on them in the same
//! order, so a value agrees with rtrace's to the last bit of its float.

mod array;
mod parse;
mod pict;
mod words;

pub use self::array::{DataArray, Dim, MAXDDIM};
pub use self::pict::{parse_pict, pict_from_image, read_pict, Picture};

use crate::scene::Span;
use std::fmt;

/// Which word of a data file was being read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    Dimensions,
    /// The beginning of a dimension's range (dimensions count from 1).
    Begin(usize),
    End(usize),
    /// A dimension's number of points.
    Count(usize),
    /// Explicit coordinate `.1` of dimension `.0` (both from 1).
    Coordinate(usize, usize),
    /// Array value number `.0` (from 1).
    Value(usize),
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Field::Dimensions => write!(f, "the number of dimensions"),
            Field::Begin(d) => write!(f, "the beginning of dimension {d}"),
            Field::End(d) => write!(f, "the end of dimension {d}"),
            Field::Count(d) => write!(f, "the number of points of dimension {d}"),
            Field::Coordinate(d, j) => write!(f, "coordinate {j} of dimension {d}"),
            Field::Value(k) => write!(f, "value {k}"),
        }
    }
}

/// What is wrong at a place in a data file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DataErrorKind {
    #[error("expected an integer for {field}, found \"{word}\"")]
    BadInteger { field: Field, word: String },
    #[error("expected a number for {field}, found \"{word}\"")]
    BadNumber { field: Field, word: String },
    /// Radiance's reader takes words of at most 63 characters.
    #[error("{field} is a word of {len} characters; Radiance reads at most 63")]
    LongWord { field: Field, len: usize },
    /// Beyond single precision (or, for a count, beyond a C `int`).
    #[error("{field} \"{word}\" is out of range")]
    OutOfRange { field: Field, word: String },
    #[error("the file ends before {field}")]
    EarlyEnd { field: Field },
    #[error("{found} dimensions; a data file has 1 to {MAXDDIM}")]
    Dimensions { found: i64 },
    #[error("dimension {dim} has {found} points; it needs at least 2")]
    TooFewPoints { dim: usize, found: i64 },
    #[error("the coordinates of dimension {dim} neither increase nor decrease")]
    NotMonotonic { dim: usize },
    #[error("coordinate {index} of dimension {dim} repeats the one before it")]
    RepeatedCoordinate { dim: usize, index: usize },
    #[error("an array of {points} points is too large")]
    TooLarge { points: String },
    #[error("expected {expected} values, found {found}")]
    TooFewValues { expected: usize, found: usize },
    #[error("\"{word}\" after the last of the {expected} values")]
    ExtraValue { expected: usize, word: String },
}

/// Why a data file or a picture could not be read as data.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// A mistake in a data file's text, where it is.
    #[error("{at}: {kind}")]
    Format { at: Span, kind: DataErrorKind },
    #[error("cannot read \"{file}\": {error}")]
    Io { file: String, error: std::io::Error },
    /// A file `colorpict` or `mixpict` cannot use as a picture.
    #[error("\"{file}\" is not a picture Radiance can read as data: {reason}")]
    NotPicture { file: String, reason: String },
}

impl DataArray {
    /// Reads and parses the data file at `path` (named in errors as given).
    pub fn read(path: &std::path::Path) -> Result<DataArray, DataError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|error| DataError::Io {
            file: file.clone(),
            error,
        })?;
        DataArray::from_bytes(&bytes, &file)
    }

    /// Parses a data file's bytes (as a scene bundle carries them); `file`
    /// names it in errors. Radiance reads bytes, and comments may hold any
    /// of them: bytes that are not UTF-8 can only be wrong inside numbers.
    pub fn from_bytes(bytes: &[u8], file: &str) -> Result<DataArray, DataError> {
        DataArray::parse(&String::from_utf8_lossy(bytes), file)
    }
}

#[cfg(test)]
mod parse_tests;
#[cfg(test)]
mod peer_tests;
#[cfg(test)]
mod pict_tests;
#[cfg(test)]
mod value_tests;
