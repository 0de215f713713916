//! Radiance's function language (calcomp: calexpr.c, caldefn.c,
//! calfunc.c), as patterns, textures, mixtures and the *func materials use
//! it: `.cal` files and expressions are parsed once ([`parse`]), the
//! definitions a primitive's expressions reach are compiled into slots
//! with constants folded ([`compile`]), and evaluated per ray without
//! allocation or name look-up ([`eval`]), from any number of threads (one
//! [`State`] each).
//!
//! ```text
//! let mut p = Program::new();
//! p.load("sq(x) : x*x; r = sqrt(sq(Px) + sq(Py));", "disk.cal")?;
//! let c = p.compile(&[("if(1 - r, 1, 0)", "brightfunc disk")])?;
//! let mut st = State::new(&c);
//! let v = c.eval(0, &mut st, &ray_values);
//! ```
//!
//! Files: `lexer` (tokens, positions), `parse` (the grammar), `library`
//! (the built-in functions), `noise` (noise3, fnoise3, hermite), `vars` (the ray variables and the renderer's
//! side, [`Host`]), `compile`, `eval`.

mod compile;
mod eval;
#[cfg(test)]
mod eval_tests;
mod lexer;
mod library;
mod noise;
mod parse;
#[cfg(test)]
mod parse_tests;
#[cfg(test)]
mod peer_tests;
mod vars;

pub use compile::Compiled;
pub use eval::{RunError, State, MAX_DEPTH};
pub use lexer::Pos;
pub use library::{Arity, LibFn};
pub use parse::{parse_defs, parse_expr, Def, Expr, MAX_NESTING};
pub use vars::{Host, RayValues, RayVar};

use rustc_hash::FxHashMap;
use std::sync::Arc;

/// What is wrong with a `.cal` text or expression.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CalErrorKind {
    #[error("{0}")]
    Syntax(&'static str),
    #[error("expression nested deeper than {MAX_NESTING}")]
    TooDeep,
    #[error("$N channels are rcalc's; a renderer has none")]
    Channel,
    #[error("undefined {0} \"{1}\"")]
    Undefined(&'static str, String),
    #[error("\"{name}\" takes {want}, called with {got}")]
    Arity {
        name: String,
        want: Arity,
        got: usize,
    },
    #[error("\"{0}\" is a function, used as a variable")]
    NotAVariable(String),
    #[error("\"{0}\" is a variable, called as a function")]
    NotAFunction(String),
    #[error("\"{0}\" is defined in terms of itself")]
    SelfDefined(String),
    #[error("bad constant expression ({0})")]
    BadConstant(String),
}

/// An error in a `.cal` file or expression, where it is.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{}:{}: {kind}", pos.line, pos.col)]
pub struct CalError {
    pub file: Arc<str>,
    pub pos: Pos,
    pub kind: CalErrorKind,
}

impl CalError {
    pub(crate) fn at(file: &Arc<str>, pos: Pos, kind: CalErrorKind) -> CalError {
        CalError {
            file: file.clone(),
            pos,
            kind,
        }
    }
}

/// Definitions loaded from `.cal` files and `-e` texts, the last of each
/// name winning (as in Radiance).
#[derive(Clone, Debug, Default)]
pub struct Program {
    defs: FxHashMap<String, Def>,
}

impl Program {
    pub fn new() -> Program {
        Program::default()
    }

    /// Adds the definitions of `text`, named `file` in errors.
    pub fn load(&mut self, text: &str, file: &str) -> Result<(), CalError> {
        for d in parse_defs(text, file)? {
            self.defs.insert(d.name.clone(), d);
        }
        Ok(())
    }

    /// Adds already parsed definitions (a file parsed once and shared).
    pub fn add_defs(&mut self, defs: impl IntoIterator<Item = Def>) {
        for d in defs {
            self.defs.insert(d.name.clone(), d);
        }
    }

    /// How many parameters function `name` takes; `None` if it is not a
    /// defined function.
    pub fn params(&self, name: &str) -> Option<usize> {
        self.defs.get(name)?.params.as_ref().map(Vec::len)
    }

    /// Whether `name` is defined.
    pub fn defines(&self, name: &str) -> bool {
        self.defs.contains_key(name)
    }

    /// Compiles expressions (each with where it comes from, for errors)
    /// and the definitions they reach.
    pub fn compile(&self, roots: &[(&str, &str)]) -> Result<Compiled, CalError> {
        let mut parsed = Vec::with_capacity(roots.len());
        for (text, origin) in roots {
            parsed.push((parse_expr(text, origin)?, Arc::from(*origin)));
        }
        compile::compile(&self.defs, &parsed)
    }
}
