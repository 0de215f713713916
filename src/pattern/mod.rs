//! Patterns, textures and mixtures (Radiance's p_func.c, p_data.c,
//! t_func.c, t_data.c, mx_func.c, mx_data.c and text.c): the modifiers
//! between a surface and its material, or after a material, that change
//! the colour (`pcol`) or perturb the normal (`pert`) of a hit, or choose
//! between two modifiers.
//!
//! [`PatternTable::build`] reads every such modifier of a scene once:
//! function files and rayinit.cal are found on RAYPATH, parsed once per
//! file, and compiled once per distinct set of expressions (load.rs). At
//! a hit, [`PatternTable::apply`] evaluates one modifier with this
//! thread's state (states.rs) and the ray variables of func.rs; material
//! shading walks the modifier chain (material/chain.rs).

mod data;
mod func;
mod load;
mod states;
#[cfg(test)]
mod tests;

pub use func::{Extra, FuncHost, FuncMod};
pub use load::{FuncLoader, PatternError, RAYINIT};

use crate::color::Color;
use crate::data::{DataArray, Picture};
use crate::raytrace::ShadeContext;
use crate::scene::PrimIndex;
use crate::text::TextPattern;
use glam::DVec3;
use std::sync::Arc;

/// A pattern, texture or mixture, with what it needs to be evaluated.
#[derive(Clone, Debug)]
pub enum Pattern {
    /// `brightfunc`: the colour is scaled by one expression.
    BrightFunc(FuncMod),
    /// `colorfunc`: the colour is multiplied by three expressions.
    ColorFunc(FuncMod),
    /// `texfunc`: three expressions perturb the normal.
    TexFunc(FuncMod),
    /// `mixfunc`: one expression mixes two modifiers (`None` is void).
    MixFunc {
        fore: Option<PrimIndex>,
        back: Option<PrimIndex>,
        f: FuncMod,
    },
    /// `brightdata`: a data file at the expressions' coordinates, through
    /// a function, scales the colour.
    BrightData { f: FuncMod, data: Arc<DataArray> },
    /// `colordata`: three data files, through three functions.
    ColorData {
        f: FuncMod,
        data: [Arc<DataArray>; 3],
    },
    /// `colorpict`: a picture's pixel, through three functions.
    ColorPict { f: FuncMod, pict: Arc<Picture> },
    /// `texdata`: three data files perturb the normal.
    TexData {
        f: FuncMod,
        data: [Arc<DataArray>; 3],
    },
    /// `mixdata`: a data file's value mixes two modifiers.
    MixData {
        fore: Option<PrimIndex>,
        back: Option<PrimIndex>,
        f: FuncMod,
        data: Arc<DataArray>,
    },
    /// `mixpict`: a function of a picture's pixel mixes two modifiers.
    MixPict {
        fore: Option<PrimIndex>,
        back: Option<PrimIndex>,
        f: FuncMod,
        pict: Arc<Picture>,
    },
    /// `brighttext`, `colortext` and `mixtext` (whose modifiers are
    /// `fore` inside the glyphs and `back` outside).
    Text {
        text: Arc<TextPattern>,
        fore: Option<PrimIndex>,
        back: Option<PrimIndex>,
    },
}

impl Pattern {
    /// True for the mixtures (which shade rather than modify).
    pub fn is_mixture(&self) -> bool {
        match self {
            Pattern::MixFunc { .. } | Pattern::MixData { .. } | Pattern::MixPict { .. } => true,
            Pattern::Text { text, .. } => matches!(text.kind, crate::text::TextKind::Mix { .. }),
            _ => false,
        }
    }
}

/// What applying a modifier asks of the shading that walks the chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Applied {
    /// Done: go on to the next modifier.
    Next,
    /// Shade `fore` with weight `coef` and `back` with `1 - coef`.
    Mix {
        fore: Option<PrimIndex>,
        back: Option<PrimIndex>,
        coef: f64,
    },
}

/// Every pattern, texture and mixture of a scene, by primitive index.
#[derive(Clone, Debug, Default)]
pub struct PatternTable {
    pats: Vec<Option<Pattern>>,
}

impl PatternTable {
    /// A table of these entries (index = primitive).
    pub(crate) fn from_vec(pats: Vec<Option<Pattern>>) -> PatternTable {
        PatternTable { pats }
    }

    /// The pattern primitive `i` defines, if any.
    #[inline]
    pub fn get(&self, i: PrimIndex) -> Option<&Pattern> {
        self.pats.get(i).and_then(Option::as_ref)
    }

    /// True if no primitive is a pattern, texture or mixture.
    pub fn is_empty(&self) -> bool {
        self.pats.iter().all(Option::is_none)
    }

    /// Applies pattern `p` at the hit of `ctx`: multiplies `ctx.pcol`, adds
    /// to `ctx.pert`, or returns the mixture to shade. An evaluation that
    /// fails (a domain or range error, NaN or infinity; Radiance's
    /// "compute error") leaves the hit unchanged and is counted.
    pub fn apply(&self, p: &Pattern, ctx: &mut ShadeContext, extra: Option<&Extra>) -> Applied {
        match p {
            Pattern::BrightFunc(f) => {
                if let Some([v]) = f.eval::<1>(ctx, extra) {
                    ctx.pcol *= v;
                }
            }
            Pattern::ColorFunc(f) => {
                if let Some([r, g, b]) = f.eval::<3>(ctx, extra) {
                    ctx.pcol *= Color::new(r, g, b);
                }
            }
            Pattern::TexFunc(f) => {
                if let Some(d) = f.eval::<3>(ctx, extra) {
                    let disp = func::apply_vector(&f.fxp, DVec3::from(d));
                    ctx.pert += disp / f.fxp.sca;
                }
            }
            Pattern::MixFunc { fore, back, f } => {
                let coef = f.eval::<1>(ctx, extra).map_or(0.0, |[c]| c);
                return Applied::Mix {
                    fore: *fore,
                    back: *back,
                    coef,
                };
            }
            _ => return data::apply_stored(p, ctx, extra),
        }
        Applied::Next
    }
}

static FIRST_ERROR: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Keeps the first run-time error of any evaluation (recursion too deep,
/// a missing argument), for the end-of-render warning.
pub(crate) fn note_error(message: String) {
    let mut first = FIRST_ERROR.lock().unwrap_or_else(|e| e.into_inner());
    first.get_or_insert(message);
}

/// The first run-time error of a function evaluation in this process,
/// taken (so a second render reports its own).
pub fn take_first_error() -> Option<String> {
    FIRST_ERROR.lock().unwrap_or_else(|e| e.into_inner()).take()
}
