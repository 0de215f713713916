//! The library functions of Radiance's function language (calfunc.c's
//! table: `if`, `select`, `rand`, the C math functions, `min`, `max`,
//! `erf`, `erfc`), the renderer's `arg(n)` (func.c) and noise functions
//! (noise3.c, in [`super::noise`]): their names,
//! argument counts and values.
//!
//! A math function whose result is not finite gives 0 and a warning, as
//! Radiance's `libfunc` does ("domain error", "range error").

use super::noise;

/// One library function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LibFn {
    If,
    Select,
    Min,
    Max,
    Rand,
    Floor,
    Ceil,
    Sqrt,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Exp,
    Log,
    Log10,
    Erf,
    Erfc,
    /// `arg(n)`: the primitive's n-th real argument, `arg(0)` their count.
    Arg,
    Noise3,
    Noise3x,
    Noise3y,
    Noise3z,
    Fnoise3,
    Hermite,
}

/// How many arguments a function takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arity {
    Exactly(usize),
    AtLeast(usize),
}

impl Arity {
    pub fn admits(self, n: usize) -> bool {
        match self {
            Arity::Exactly(k) => n == k,
            Arity::AtLeast(k) => n >= k,
        }
    }
}

impl std::fmt::Display for Arity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Arity::Exactly(1) => write!(f, "1 argument"),
            Arity::Exactly(k) => write!(f, "{k} arguments"),
            Arity::AtLeast(k) => {
                write!(f, "at least {k} argument{}", if k == 1 { "" } else { "s" })
            }
        }
    }
}

const TABLE: &[(&str, LibFn, Arity)] = &[
    ("if", LibFn::If, Arity::Exactly(3)),
    ("select", LibFn::Select, Arity::AtLeast(1)),
    ("min", LibFn::Min, Arity::AtLeast(1)),
    ("max", LibFn::Max, Arity::AtLeast(1)),
    ("rand", LibFn::Rand, Arity::Exactly(1)),
    ("floor", LibFn::Floor, Arity::Exactly(1)),
    ("ceil", LibFn::Ceil, Arity::Exactly(1)),
    ("sqrt", LibFn::Sqrt, Arity::Exactly(1)),
    ("sin", LibFn::Sin, Arity::Exactly(1)),
    ("cos", LibFn::Cos, Arity::Exactly(1)),
    ("tan", LibFn::Tan, Arity::Exactly(1)),
    ("asin", LibFn::Asin, Arity::Exactly(1)),
    ("acos", LibFn::Acos, Arity::Exactly(1)),
    ("atan", LibFn::Atan, Arity::Exactly(1)),
    ("atan2", LibFn::Atan2, Arity::Exactly(2)),
    ("exp", LibFn::Exp, Arity::Exactly(1)),
    ("log", LibFn::Log, Arity::Exactly(1)),
    ("log10", LibFn::Log10, Arity::Exactly(1)),
    ("erf", LibFn::Erf, Arity::Exactly(1)),
    ("erfc", LibFn::Erfc, Arity::Exactly(1)),
    ("arg", LibFn::Arg, Arity::Exactly(1)),
    ("noise3", LibFn::Noise3, Arity::Exactly(3)),
    ("noise3x", LibFn::Noise3x, Arity::Exactly(3)),
    ("noise3y", LibFn::Noise3y, Arity::Exactly(3)),
    ("noise3z", LibFn::Noise3z, Arity::Exactly(3)),
    ("fnoise3", LibFn::Fnoise3, Arity::Exactly(3)),
    ("hermite", LibFn::Hermite, Arity::Exactly(5)),
];

impl LibFn {
    /// The library function of this name.
    pub fn lookup(name: &str) -> Option<LibFn> {
        TABLE.iter().find(|t| t.0 == name).map(|t| t.1)
    }

    pub fn name(self) -> &'static str {
        TABLE.iter().find(|t| t.1 == self).map_or("?", |t| t.0)
    }

    pub fn arity(self) -> Arity {
        TABLE
            .iter()
            .find(|t| t.1 == self)
            .map_or(Arity::AtLeast(0), |t| t.2)
    }

    /// Whether its value depends on its arguments alone, so that a call
    /// with constant arguments can be folded at compile time.
    pub fn is_pure(self) -> bool {
        !matches!(self, LibFn::Arg)
    }

    /// The value of a function of up to five numbers (`None` for `if`,
    /// `select`, `min`, `max` and `arg`, which the evaluator does itself).
    /// Not finite: `Err` with Radiance's warning.
    pub fn apply(self, x: &[f64; 5]) -> Option<Result<f64, &'static str>> {
        let (a, b) = (x[0], x[1]);
        let p = [x[0], x[1], x[2]];
        let v = match self {
            LibFn::Rand => rand(a),
            LibFn::Floor => a.floor(),
            LibFn::Ceil => a.ceil(),
            LibFn::Sqrt => a.sqrt(),
            LibFn::Sin => a.sin(),
            LibFn::Cos => a.cos(),
            LibFn::Tan => a.tan(),
            LibFn::Asin => a.asin(),
            LibFn::Acos => a.acos(),
            LibFn::Atan => a.atan(),
            LibFn::Atan2 => a.atan2(b),
            LibFn::Exp => a.exp(),
            LibFn::Log => a.ln(),
            LibFn::Log10 => a.log10(),
            LibFn::Erf => libm::erf(a),
            LibFn::Erfc => libm::erfc(a),
            LibFn::Noise3 => noise::noise3_part(p, 3),
            LibFn::Noise3x => noise::noise3_part(p, 0),
            LibFn::Noise3y => noise::noise3_part(p, 1),
            LibFn::Noise3z => noise::noise3_part(p, 2),
            LibFn::Fnoise3 => noise::fnoise3(p),
            LibFn::Hermite => noise::hermite(x[0], x[1], x[2], x[3], x[4]),
            LibFn::If | LibFn::Select | LibFn::Min | LibFn::Max | LibFn::Arg => return None,
        };
        Some(if v.is_nan() {
            Err("domain error")
        } else if v.is_infinite() {
            Err("range error")
        } else {
            Ok(v)
        })
    }
}

/// Radiance's `rand(x)`: a number in [0, 1) that is a fixed function of x.
#[allow(clippy::approx_constant)] // Radiance's digits, deliberately not std's.
pub fn rand(x: f64) -> f64 {
    let mut x = x;
    // Radiance's constants, to its 15 digits (not std's e and pi/4), so
    // that a .cal file's rand() gives Radiance's numbers.
    x *= 1.0 / (1.0 + x * x) + 2.718_281_828_459_04;
    x += 0.785_398_163_397_447 - x.floor();
    x = 1e5 / x;
    x - x.floor()
}

/// `x ^ y` as Radiance's `epow` gives it: 0 (and a warning) where the
/// power is not finite.
pub fn power(x: f64, y: f64) -> Result<f64, &'static str> {
    let v = x.powf(y);
    if v.is_finite() {
        Ok(v)
    } else {
        Err("illegal power")
    }
}

/// `x / y` as Radiance's `edivi` gives it: 0 (and a warning) for y = 0.
pub fn divide(x: f64, y: f64) -> Result<f64, &'static str> {
    if y == 0.0 {
        Err("division by zero")
    } else {
        Ok(x / y)
    }
}
