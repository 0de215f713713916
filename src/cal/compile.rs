//! Name resolution and constant folding: the definitions a set of root
//! expressions reaches, turned into slots (Radiance's caldefn.c resolves
//! names at every evaluation through its symbol table; here that is done
//! once, so an evaluation looks no name up).
//!
//! A name inside a function is first one of its parameters, then a
//! definition (the last one loaded wins, as in Radiance), then one of the
//! renderer's ray variables (`Dx`, `Nx`, ...), then a library function.
//! Only what the roots reach is compiled, so a file may hold definitions
//! that name things this scene never provides. Anything whose value is
//! known at compile time is folded to a number.

use super::eval::{apply_lib, Frame, State};
use super::lexer::Pos;
use super::library::{Arity, LibFn};
use super::parse::{Def, Expr};
use super::vars::RayVar;
use super::{CalError, CalErrorKind as K};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// A compiled expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    Num(f64),
    /// A defined variable, by slot.
    Var(u32),
    /// One of the renderer's ray variables.
    Ray(RayVar),
    /// The n-th (1-based) argument of the function being evaluated.
    Arg(u16),
    Neg(Box<Node>),
    /// One of `+ - * / ^` and its two operands.
    Bin(char, Box<(Node, Node)>),
    /// A defined function, by slot.
    Call(u32, Box<[Node]>),
    Lib(LibFn, Box<[Node]>),
    /// A call of the function that argument n names (`v1(1)` in
    /// rayinit.cal's `dot(v1,v2)`).
    CallArg(u16, Box<[Node]>),
    /// A function named as an argument, to be called by the callee.
    Func(FuncRef),
}

/// A function passed by name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FuncRef {
    Defined(u32),
    Lib(LibFn),
}

/// A compiled variable or function.
#[derive(Clone, Debug, PartialEq)]
pub struct Code {
    pub name: String,
    pub params: usize,
    pub body: Node,
}

/// Compiled definitions and roots; evaluate with [`super::eval`].
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    pub vars: Vec<Code>,
    pub funcs: Vec<Code>,
    pub roots: Vec<Node>,
}

struct Compiler<'a> {
    defs: &'a FxHashMap<String, Def>,
    vars: Vec<Option<Code>>,
    var_slot: FxHashMap<String, u32>,
    funcs: Vec<Option<Code>>,
    func_slot: FxHashMap<String, u32>,
    func_names: Vec<String>,
    pending: Vec<u32>,
}

/// Where a name is being compiled: the file and the enclosing function's
/// parameters.
struct Scope<'a> {
    file: &'a Arc<str>,
    params: &'a [String],
}

impl Compiler<'_> {
    fn err(&self, sc: &Scope, pos: Pos, kind: K) -> CalError {
        CalError::at(sc.file, pos, kind)
    }

    /// The slot of variable `name` (defined, not a function), compiling it
    /// first; a variable that needs its own value is an error.
    fn var(&mut self, name: &str, def: &Def, sc: &Scope, pos: Pos) -> Result<Node, CalError> {
        if let Some(&slot) = self.var_slot.get(name) {
            return match &self.vars[slot as usize] {
                None => Err(self.err(sc, pos, K::SelfDefined(name.into()))),
                Some(Code {
                    body: Node::Num(v), ..
                }) => Ok(Node::Num(*v)),
                Some(_) => Ok(Node::Var(slot)),
            };
        }
        let slot = self.vars.len() as u32;
        self.vars.push(None);
        self.var_slot.insert(name.into(), slot);
        let inner = Scope {
            file: &def.file,
            params: &[],
        };
        let body = self.expr(&def.body, &inner)?;
        let folded = matches!(body, Node::Num(_));
        self.vars[slot as usize] = Some(Code {
            name: name.into(),
            params: 0,
            body: body.clone(),
        });
        Ok(if folded { body } else { Node::Var(slot) })
    }

    fn func(&mut self, name: &str) -> u32 {
        if let Some(&slot) = self.func_slot.get(name) {
            return slot;
        }
        let slot = self.funcs.len() as u32;
        self.funcs.push(None);
        self.func_slot.insert(name.into(), slot);
        self.func_names.push(name.into());
        self.pending.push(slot);
        slot
    }

    fn name(&mut self, name: &str, pos: Pos, sc: &Scope, as_arg: bool) -> Result<Node, CalError> {
        if let Some(i) = sc.params.iter().position(|p| p == name) {
            return Ok(Node::Arg(i as u16 + 1));
        }
        if let Some(def) = self.defs.get(name) {
            return match (&def.params, as_arg) {
                (None, _) => self.var(name, def, sc, pos),
                (Some(_), true) => Ok(Node::Func(FuncRef::Defined(self.func(name)))),
                (Some(_), false) => Err(self.err(sc, pos, K::NotAVariable(name.into()))),
            };
        }
        if let Some(v) = RayVar::lookup(name) {
            return Ok(Node::Ray(v));
        }
        match LibFn::lookup(name) {
            Some(f) if as_arg => Ok(Node::Func(FuncRef::Lib(f))),
            Some(_) => Err(self.err(sc, pos, K::NotAVariable(name.into()))),
            None => Err(self.err(sc, pos, K::Undefined("variable", name.into()))),
        }
    }

    fn call(&mut self, name: &str, pos: Pos, args: &[Expr], sc: &Scope) -> Result<Node, CalError> {
        let mut compiled = Vec::with_capacity(args.len());
        for a in args {
            compiled.push(match a {
                Expr::Name(n, p) => self.name(n, *p, sc, true)?,
                e => self.expr(e, sc)?,
            });
        }
        let arity_err = |want: Arity| K::Arity {
            name: name.into(),
            want,
            got: args.len(),
        };
        if let Some(i) = sc.params.iter().position(|p| p == name) {
            return Ok(Node::CallArg(i as u16 + 1, compiled.into()));
        }
        if let Some(def) = self.defs.get(name) {
            let Some(params) = &def.params else {
                return Err(self.err(sc, pos, K::NotAFunction(name.into())));
            };
            if params.len() != args.len() {
                return Err(self.err(sc, pos, arity_err(Arity::Exactly(params.len()))));
            }
            return Ok(Node::Call(self.func(name), compiled.into()));
        }
        let Some(f) = LibFn::lookup(name) else {
            let kind = match RayVar::lookup(name) {
                Some(_) => K::NotAFunction(name.into()),
                None => K::Undefined("function", name.into()),
            };
            return Err(self.err(sc, pos, kind));
        };
        if !f.arity().admits(args.len()) {
            return Err(self.err(sc, pos, arity_err(f.arity())));
        }
        let nums: Option<Vec<f64>> = compiled
            .iter()
            .map(|n| match n {
                Node::Num(v) => Some(*v),
                _ => None,
            })
            .collect();
        let node = Node::Lib(f, compiled.into());
        match nums {
            Some(_) if f.is_pure() => self.fold(node, sc, pos),
            _ => Ok(node),
        }
    }

    /// `node` evaluated now (its operands are numbers).
    fn fold(&self, node: Node, sc: &Scope, pos: Pos) -> Result<Node, CalError> {
        let mut st = State::for_folding();
        let v = apply_lib_or_bin(&node, &mut st);
        match st.error.take() {
            Some(e) => Err(self.err(sc, pos, K::BadConstant(e.message))),
            None if st.warnings > 0 => Err(self.err(
                sc,
                pos,
                K::BadConstant(st.first_warning.unwrap_or("").into()),
            )),
            None => Ok(Node::Num(v)),
        }
    }

    fn expr(&mut self, e: &Expr, sc: &Scope) -> Result<Node, CalError> {
        Ok(match e {
            Expr::Num(v) => Node::Num(*v),
            Expr::Name(n, p) => self.name(n, *p, sc, false)?,
            Expr::Call(n, p, args) => self.call(n, *p, args, sc)?,
            Expr::Neg(x) => match self.expr(x, sc)? {
                Node::Num(v) => Node::Num(-v),
                n => Node::Neg(Box::new(n)),
            },
            Expr::Bin(op, pos, a, b) => {
                let (a, b) = (self.expr(a, sc)?, self.expr(b, sc)?);
                let pos = *pos;
                match (&a, &b) {
                    (Node::Num(_), Node::Num(_)) => {
                        self.fold(Node::Bin(*op, Box::new((a, b))), sc, pos)?
                    }
                    _ => Node::Bin(*op, Box::new((a, b))),
                }
            }
        })
    }

    /// Compiles the functions referenced so far, and those they reference.
    fn drain(&mut self) -> Result<(), CalError> {
        while let Some(slot) = self.pending.pop() {
            let name = self.func_names[slot as usize].clone();
            let def = &self.defs[&name];
            let params = def.params.clone().unwrap_or_default();
            let sc = Scope {
                file: &def.file,
                params: &params,
            };
            let body = self.expr(&def.body, &sc)?;
            self.funcs[slot as usize] = Some(Code {
                name,
                params: params.len(),
                body,
            });
        }
        Ok(())
    }
}

/// The value of a folded library call or operation on numbers.
fn apply_lib_or_bin(node: &Node, st: &mut State) -> f64 {
    let top = Frame::top();
    match node {
        Node::Lib(f, args) => apply_lib(&Compiled::EMPTY, *f, args, &top, st, &()),
        Node::Bin(op, ab) => match (&ab.0, &ab.1) {
            (Node::Num(a), Node::Num(b)) => st.binary(*op, *a, *b),
            _ => 0.0,
        },
        _ => 0.0,
    }
}

impl Compiled {
    const EMPTY: Compiled = Compiled {
        vars: Vec::new(),
        funcs: Vec::new(),
        roots: Vec::new(),
    };
}

/// Compiles `roots` (each with the file or primitive it comes from)
/// against `defs`.
pub fn compile(
    defs: &FxHashMap<String, Def>,
    roots: &[(Expr, Arc<str>)],
) -> Result<Compiled, CalError> {
    let mut c = Compiler {
        defs,
        vars: Vec::new(),
        var_slot: FxHashMap::default(),
        funcs: Vec::new(),
        func_slot: FxHashMap::default(),
        func_names: Vec::new(),
        pending: Vec::new(),
    };
    let mut out = Vec::with_capacity(roots.len());
    for (e, file) in roots {
        let sc = Scope { file, params: &[] };
        out.push(c.expr(e, &sc)?);
        c.drain()?;
    }
    let unwrap = |v: Vec<Option<Code>>| v.into_iter().map(|c| c.expect("compiled")).collect();
    Ok(Compiled {
        vars: unwrap(c.vars),
        funcs: unwrap(c.funcs),
        roots: out,
    })
}
