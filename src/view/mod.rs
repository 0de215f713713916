//! Views: the six view types of rpict and the primary ray of an image point
//! (Radiance's src/common/image.c: `setview`, `viewray`, `normaspect`,
//! `fprintview`; `getviewopt`, `sscanview` and `viewfile` in options.rs).
//!
//! A [`View`] holds rpict's view parameters under Radiance's option names.
//! After changing any of them call [`View::setup`], which checks and
//! normalises them as `setview` does; [`View::ray`] and
//! [`View::fit_resolution`] use what `setup` computed.

mod options;
mod ray;

use std::fmt;

use glam::DVec3;
use serde::{Deserialize, Serialize};

pub use options::is_view_line;

/// Radiance's `FTINY`: the tolerance of its view arithmetic.
const FTINY: f64 = 1e-6;

/// The projection of a view (`-vt`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ViewType {
    /// `-vtv`: perspective.
    Perspective,
    /// `-vtl`: parallel (orthographic); `-vh`/`-vv` are sizes in world units.
    Parallel,
    /// `-vth`: hemispherical fisheye (projection onto the view plane).
    Hemispherical,
    /// `-vta`: angular fisheye (equidistant).
    Angular,
    /// `-vtc`: cylindrical panorama.
    Cylindrical,
    /// `-vts`: planisphere (stereographic) fisheye.
    Planisphere,
}

impl ViewType {
    /// The letter after `-vt`.
    pub fn letter(self) -> char {
        match self {
            ViewType::Perspective => 'v',
            ViewType::Parallel => 'l',
            ViewType::Hemispherical => 'h',
            ViewType::Angular => 'a',
            ViewType::Cylindrical => 'c',
            ViewType::Planisphere => 's',
        }
    }

    /// The view type of a `-vt` letter.
    pub fn from_letter(c: char) -> Option<ViewType> {
        Some(match c {
            'v' => ViewType::Perspective,
            'l' => ViewType::Parallel,
            'h' => ViewType::Hemispherical,
            'a' => ViewType::Angular,
            'c' => ViewType::Cylindrical,
            's' => ViewType::Planisphere,
            _ => return None,
        })
    }
}

/// What is wrong with a view, its options or its file. The texts of the
/// `setview` checks are Radiance's own.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ViewError {
    #[error("illegal fore/aft clipping plane")]
    ClippingPlanes,
    #[error("illegal view distance")]
    ViewDistance,
    #[error("zero view direction")]
    ZeroDirection,
    #[error("zero view up vector")]
    ZeroUp,
    #[error("view up parallel to view direction")]
    UpParallel,
    #[error("illegal horizontal view size")]
    HorizontalSize,
    #[error("illegal vertical view size")]
    VerticalSize,
    /// `-vt` followed by a letter that names no view type.
    #[error("unknown view type '{0}'")]
    UnknownType(String),
    /// A view option with missing or non-numeric values.
    #[error("bad view option '{option}': expected {expected}")]
    BadOption { option: String, expected: String },
    /// A view file that cannot be read.
    #[error("cannot open view file \"{path}\": {reason}")]
    CannotOpen { path: String, reason: String },
    /// A view file with no view options in it.
    #[error("bad view file \"{0}\"")]
    NoView(String),
    /// A bad view option inside a view file.
    #[error("{path}:{line}: {error}")]
    InFile {
        path: String,
        line: usize,
        error: Box<ViewError>,
    },
}

/// rpict's view parameters (Radiance's `VIEW`), named after their options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct View {
    /// `-vt`: view type.
    pub vt: ViewType,
    /// `-vp`: view point.
    pub vp: DVec3,
    /// `-vd`: view direction (unit after [`View::setup`]).
    pub vd: DVec3,
    /// `-vu`: view up (unit after [`View::setup`]).
    pub vu: DVec3,
    /// View (focus) distance: the length of the `-vd` vector, found by
    /// [`View::setup`] (Radiance's `vdist`). Set it to 1 when assigning a
    /// new `vd`, as the `-vd` option does.
    pub vdist: f64,
    /// `-vh`: horizontal size, degrees (world units for `-vtl`).
    pub vh: f64,
    /// `-vv`: vertical size, degrees (world units for `-vtl`).
    pub vv: f64,
    /// `-vo`: fore clipping distance.
    pub vo: f64,
    /// `-va`: aft clipping distance (0: none).
    pub va: f64,
    /// `-vs`: horizontal shift, in image widths.
    pub vs: f64,
    /// `-vl`: vertical lift, in image heights.
    pub vl: f64,
    /// What [`View::setup`] computed; stale until it is called again.
    pub frame: ViewFrame,
}

/// The image vectors [`View::setup`] derives from a view's parameters
/// (Radiance's `hvec`, `vvec`, `hn2`, `vn2`). Only `setup` writes them, so
/// `View { vh: 60.0, ..View::default() }` works but must be set up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ViewFrame {
    /// Horizontal image vector.
    hvec: DVec3,
    /// Vertical image vector.
    vvec: DVec3,
    /// Squared horizontal extent.
    hn2: f64,
    /// Squared vertical extent.
    vn2: f64,
}

impl Default for View {
    /// rpict's default view: `-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45
    /// -vv 45 -vo 0 -va 0 -vs 0 -vl 0`, already set up.
    fn default() -> Self {
        let mut v = View {
            vt: ViewType::Perspective,
            vp: DVec3::ZERO,
            vd: DVec3::Y,
            vu: DVec3::Z,
            vdist: 1.0,
            vh: 45.0,
            vv: 45.0,
            vo: 0.0,
            va: 0.0,
            vs: 0.0,
            vl: 0.0,
            frame: ViewFrame::default(),
        };
        v.setup().expect("the default view is valid");
        v
    }
}

/// Formats `v` as C's `%.6g`, which Radiance uses to print views.
pub(crate) fn fmt_g6(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { v.to_string() };
    }
    let sci = format!("{v:.5e}");
    let (mantissa, exp) = sci.split_once('e').expect("exponent format");
    let exp: i32 = exp.parse().expect("exponent digits");
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if !(-4..6).contains(&exp) {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mantissa.to_string()), exp.abs())
    } else {
        let decimals = (5 - exp) as usize;
        trim(format!("{v:.decimals$}"))
    }
}

impl fmt::Display for View {
    /// The view as rpict options, every option given, in the order and
    /// precision of Radiance's `fprintview` (without its leading space):
    /// `-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45 -vo 0 -va 0 -vs 0 -vl 0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let g = fmt_g6;
        let v3 = |v: DVec3| format!("{} {} {}", g(v.x), g(v.y), g(v.z));
        write!(f, "-vt{}", self.vt.letter())?;
        write!(f, " -vp {}", v3(self.vp))?;
        write!(f, " -vd {}", v3(self.vd * self.vdist))?;
        write!(f, " -vu {}", v3(self.vu))?;
        write!(f, " -vh {} -vv {}", g(self.vh), g(self.vv))?;
        write!(f, " -vo {} -va {}", g(self.vo), g(self.va))?;
        write!(f, " -vs {} -vl {}", g(self.vs), g(self.vl))
    }
}

impl View {
    /// The picture header line rpict writes for this view: `VIEW= -vtv ...`.
    pub fn header_line(&self) -> String {
        format!("VIEW= {self}")
    }
}
