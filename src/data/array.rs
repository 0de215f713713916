//! An N-dimensional array of single-precision values over regular or
//! explicit coordinates, and its interpolation (Radiance's `DATARRAY` in
//! data.h and `datavalue` in data.c).
//!
//! [`DataArray::value`] is the arithmetic of Radiance 6 (data.c's
//! `data_interp`, which the peer programs run) step for step: the
//! multilinear interpolation between the two neighbouring points of each
//! dimension, as weights multiplied from the first dimension down; outside
//! a dimension's range the line through its last two points, as far as
//! one division beyond the end, then a harmonic fall to zero; weights
//! within `FTINY` of zero dropped; the binary search of explicit
//! coordinates as data.c does it (decreasing ones too); and coordinates in
//! float where Radiance keeps them in float. (Radiance 5's `datavalue`
//! nests the same interpolation instead, without dropping small weights;
//! the two differ in the last bits, and far outside grids of two or more
//! dimensions, where Radiance 6 gives 0.)

/// Most dimensions a data file may have (Radiance's `MAXDDIM`).
pub const MAXDDIM: usize = 5;

/// Radiance's `FTINY`: weights this close to zero are dropped.
const FTINY: f64 = 1e-6;

/// One dimension's coordinates.
#[derive(Clone, Debug, PartialEq)]
pub enum Dim {
    /// `ne` evenly spaced points from `org` to `org + siz` (`siz` negative
    /// for a decreasing grid). `siz` is the float `end - beg`, as data.c
    /// computes it.
    Regular { org: f32, siz: f32, ne: usize },
    /// Points at the given coordinates, increasing or decreasing.
    Explicit { points: Vec<f32> },
}

impl Dim {
    /// The number of points.
    pub fn len(&self) -> usize {
        match self {
            Dim::Regular { ne, .. } => *ne,
            Dim::Explicit { points } => points.len(),
        }
    }

    /// Never: a dimension has at least two points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The lower of the two points `pt` lies between (or next to, outside
    /// the range) and `pt`'s place in point units: Radiance's `i` and `x`.
    #[inline]
    fn locate(&self, pt: f64) -> (usize, f64) {
        match self {
            Dim::Regular { org, siz, ne } => {
                let x = (pt - f64::from(*org)) / f64::from(*siz) * (*ne - 1) as f64;
                let i = c_int(x).clamp(0, *ne as i64 - 2) as usize;
                (i, x)
            }
            Dim::Explicit { points: p } => {
                let ne = p.len();
                // data.c searches from the top down when siz = last - first
                // is not positive.
                let (mut lower, mut upper) = if p[ne - 1] - p[0] > 0.0 {
                    (0, ne)
                } else {
                    (ne, 0)
                };
                let mut i;
                loop {
                    i = (lower + upper) >> 1;
                    if pt >= f64::from(p[i]) {
                        lower = i;
                    } else {
                        upper = i;
                    }
                    if i == (lower + upper) >> 1 {
                        break;
                    }
                }
                let i = i.min(ne - 2);
                // The step between points is a float difference in C.
                let x = i as f64 + (pt - f64::from(p[i])) / f64::from(p[i + 1] - p[i]);
                (i, x)
            }
        }
    }
}

/// C's `(int)x` as x86-64 does it: truncation toward zero, and
/// `INT_MIN` for NaN and for values beyond an `int` (so a point very far
/// above a regular grid extrapolates from its first division, as
/// Radiance's does there).
#[inline]
fn c_int(x: f64) -> i64 {
    if x > -2_147_483_649.0 && x < 2_147_483_648.0 {
        x as i64
    } else {
        i64::from(i32::MIN)
    }
}

/// An N-dimensional array of values (Radiance's `DATARRAY`): one [`Dim`]
/// per dimension and the values with the last dimension changing fastest.
#[derive(Clone, Debug, PartialEq)]
pub struct DataArray {
    dims: Vec<Dim>,
    /// Values from one point of a dimension to the next.
    strides: [usize; MAXDDIM],
    values: Vec<f32>,
}

impl DataArray {
    /// An array over `dims` (1 to [`MAXDDIM`] of them, each of at least 2
    /// points, explicit points strictly monotonic) holding `values`, one
    /// per point. The parser and the picture reader make arrays through
    /// here once they have checked the file.
    pub(super) fn new(dims: Vec<Dim>, values: Vec<f32>) -> DataArray {
        assert!((1..=MAXDDIM).contains(&dims.len()), "1 to 5 dimensions");
        assert!(dims.iter().all(|d| d.len() >= 2), "2 points a dimension");
        let mut strides = [0; MAXDDIM];
        let mut n = 1;
        for (k, d) in dims.iter().enumerate().rev() {
            strides[k] = n;
            n *= d.len();
        }
        assert_eq!(values.len(), n, "one value per point");
        DataArray {
            dims,
            strides,
            values,
        }
    }

    /// The number of dimensions (Radiance's `nd`).
    pub fn nd(&self) -> usize {
        self.dims.len()
    }

    /// The dimensions, first (slowest changing) first.
    pub fn dims(&self) -> &[Dim] {
        &self.dims
    }

    /// The values, the last dimension changing fastest.
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// The value at `pt` (one coordinate per dimension, in the file's
    /// order), exactly as Radiance's `datavalue` computes it. Allocates
    /// nothing. Panics if `pt` has fewer coordinates than the array has
    /// dimensions; extra ones are ignored.
    pub fn value(&self, pt: &[f64]) -> f64 {
        assert!(pt.len() >= self.nd(), "a coordinate per dimension");
        self.interp(0, 0, pt, 1.0)
    }

    /// Dimensions `d..` of the sub-array starting at `base`, times `coef`.
    /// As Radiance 6's `data_interp`, each dimension turns into two
    /// weights on its neighbouring sub-arrays; the weights multiply down
    /// the recursion, and a sub-array whose weight is within `FTINY` of
    /// zero counts as zero (so far outside a grid of two or more
    /// dimensions the value falls to 0 sooner than in one).
    fn interp(&self, d: usize, base: usize, pt: &[f64], coef: f64) -> f64 {
        if (-FTINY..=FTINY).contains(&coef) {
            return 0.0;
        }
        let (i, x) = self.dims[d].locate(pt[d]);
        let fi = i as f64;
        let (c0, c1) = if x > fi + 2.0 {
            // More than one division above: taper off harmonically.
            let c0 = 1.0 / ((fi - 1.0) - x);
            (c0, -2.0 * c0)
        } else if x < fi - 1.0 {
            let c1 = 1.0 / (x - fi);
            (-2.0 * c1, c1)
        } else {
            ((fi + 1.0) - x, x - fi)
        };
        let (c0, c1) = (c0 * coef, c1 * coef);
        let step = self.strides[d];
        let (lo, hi) = (base + i * step, base + (i + 1) * step);
        if d + 1 < self.dims.len() {
            self.interp(d + 1, lo, pt, c0) + self.interp(d + 1, hi, pt, c1)
        } else {
            f64::from(self.values[lo]) * c0 + f64::from(self.values[hi]) * c1
        }
    }
}
