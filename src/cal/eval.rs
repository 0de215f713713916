//! Evaluating compiled expressions (Radiance's calexpr.c `evalue`,
//! calfunc.c's activation records and `argument()`, caldefn.c's per-ray
//! caching of variables through `eclock`).
//!
//! Arguments are evaluated lazily, in the caller's frame, and the first
//! six are remembered, as Radiance does: `if` evaluates one branch only,
//! so recursion can end. Variables are computed once per ray
//! ([`State::next_ray`] starts a new one). An evaluation allocates nothing
//! and looks no name up; a run-time error (recursion past [`MAX_DEPTH`],
//! a missing argument) is kept in the [`State`] and the value is 0.
//! Division by zero, an illegal power and non-finite library results are
//! warnings, counted, with the value 0, as in Radiance.

use super::compile::{Compiled, FuncRef, Node};
use super::library::{divide, power, LibFn};
use super::vars::Host;
use std::cell::Cell;

/// Deepest nesting of function calls and variable evaluations.
pub const MAX_DEPTH: u32 = 400;

/// Arguments remembered per call (Radiance's `ALISTSIZ`).
const REMEMBERED: usize = 6;

/// A run-time error: what went wrong, in words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunError {
    pub message: String,
}

/// One thread's evaluation state for one [`Compiled`] program.
#[derive(Clone, Debug)]
pub struct State {
    vals: Vec<f64>,
    stamp: Vec<u32>,
    epoch: u32,
    depth: u32,
    /// Warnings (division by zero, domain errors) since the state was made.
    pub warnings: u64,
    pub first_warning: Option<&'static str>,
    /// The first run-time error, if any.
    pub error: Option<RunError>,
}

impl State {
    /// A state for evaluating `c`.
    pub fn new(c: &Compiled) -> State {
        State {
            vals: vec![0.0; c.vars.len()],
            stamp: vec![0; c.vars.len()],
            epoch: 1,
            depth: 0,
            warnings: 0,
            first_warning: None,
            error: None,
        }
    }

    pub(super) fn for_folding() -> State {
        State::new(&Compiled {
            vars: Vec::new(),
            funcs: Vec::new(),
            roots: Vec::new(),
        })
    }

    /// Forgets every variable's value: the next evaluation is for a new ray.
    pub fn next_ray(&mut self) {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamp.fill(0);
            self.epoch = 1;
        }
    }

    fn warn(&mut self, what: &'static str) -> f64 {
        self.warnings += 1;
        self.first_warning.get_or_insert(what);
        0.0
    }

    fn fail(&mut self, message: impl FnOnce() -> String) -> f64 {
        if self.error.is_none() {
            self.error = Some(RunError { message: message() });
        }
        0.0
    }

    pub(super) fn binary(&mut self, op: char, a: f64, b: f64) -> f64 {
        let r = match op {
            '+' => Ok(a + b),
            '-' => Ok(a - b),
            '*' => Ok(a * b),
            '/' => divide(a, b),
            _ => power(a, b),
        };
        r.unwrap_or_else(|w| self.warn(w))
    }
}

/// One function call: its argument expressions (evaluated in the caller's
/// frame when first used) or, for a call from the renderer, its values.
pub struct Frame<'a> {
    name: &'a str,
    args: &'a [Node],
    caller: Option<&'a Frame<'a>>,
    values: &'a [f64],
    cache: [Cell<f64>; REMEMBERED],
    known: Cell<u8>,
}

impl<'a> Frame<'a> {
    pub(super) fn top() -> Frame<'static> {
        Frame::new("", &[], None, &[])
    }

    fn new(
        name: &'a str,
        args: &'a [Node],
        caller: Option<&'a Frame<'a>>,
        values: &'a [f64],
    ) -> Frame<'a> {
        Frame {
            name,
            args,
            caller,
            values,
            cache: Default::default(),
            known: Cell::new(0),
        }
    }
}

impl Compiled {
    /// The value of root expression `i` for the current ray.
    pub fn eval<H: Host + ?Sized>(&self, i: usize, st: &mut State, host: &H) -> f64 {
        self.fit(st);
        let top = Frame::top();
        let v = self.node(&self.roots[i], &top, st, host);
        if st.error.is_some() {
            0.0
        } else {
            v
        }
    }

    /// The value of defined function `slot` at these arguments.
    pub fn call<H: Host + ?Sized>(&self, slot: u32, args: &[f64], st: &mut State, host: &H) -> f64 {
        self.fit(st);
        let f = &self.funcs[slot as usize];
        if args.len() < f.params {
            let n = args.len();
            return st.fail(|| format!("\"{}\" needs {} arguments, given {n}", f.name, f.params));
        }
        let frame = Frame::new(&f.name, &[], None, args);
        let v = self.node(&f.body, &frame, st, host);
        if st.error.is_some() {
            0.0
        } else {
            v
        }
    }

    /// The slot of defined function `name`, if the roots reach it.
    pub fn func(&self, name: &str) -> Option<u32> {
        self.funcs
            .iter()
            .position(|f| f.name == name)
            .map(|i| i as u32)
    }

    fn fit(&self, st: &mut State) {
        if st.vals.len() != self.vars.len() {
            *st = State::new(self);
        }
    }

    pub(super) fn node<H: Host + ?Sized>(
        &self,
        n: &Node,
        fr: &Frame,
        st: &mut State,
        host: &H,
    ) -> f64 {
        match n {
            Node::Num(v) => *v,
            Node::Ray(v) => host.ray(*v),
            Node::Var(slot) => self.var(*slot as usize, st, host),
            Node::Arg(i) => self.arg(*i as usize, fr, st, host),
            Node::Neg(x) => -self.node(x, fr, st, host),
            Node::Bin(op, ab) => {
                let a = self.node(&ab.0, fr, st, host);
                let b = self.node(&ab.1, fr, st, host);
                st.binary(*op, a, b)
            }
            Node::Call(slot, args) => self.defined(*slot, args, fr, st, host),
            Node::Lib(f, args) => apply_lib(self, *f, args, fr, st, host),
            Node::CallArg(i, args) => match self.resolve(*i as usize, fr) {
                Ok(FuncRef::Defined(slot)) => {
                    let want = self.funcs[slot as usize].params;
                    if want != args.len() {
                        let name = &self.funcs[slot as usize].name;
                        let got = args.len();
                        return st
                            .fail(|| format!("\"{name}\" takes {want} arguments, given {got}"));
                    }
                    self.defined(slot, args, fr, st, host)
                }
                Ok(FuncRef::Lib(f)) if f.arity().admits(args.len()) => {
                    apply_lib(self, f, args, fr, st, host)
                }
                Ok(FuncRef::Lib(f)) => {
                    let got = args.len();
                    st.fail(|| format!("\"{}\" takes {}, given {got}", f.name(), f.arity()))
                }
                Err(()) => st.fail(|| format!("argument {i} of \"{}\" is not a function", fr.name)),
            },
            Node::Func(_) => {
                st.fail(|| format!("a function is used as a number in \"{}\"", fr.name))
            }
        }
    }

    fn defined<H: Host + ?Sized>(
        &self,
        slot: u32,
        args: &[Node],
        fr: &Frame,
        st: &mut State,
        host: &H,
    ) -> f64 {
        let f = &self.funcs[slot as usize];
        if st.error.is_some() {
            return 0.0;
        }
        if st.depth >= MAX_DEPTH {
            return st.fail(|| {
                format!(
                    "recursion deeper than {MAX_DEPTH} calls (in \"{}\")",
                    f.name
                )
            });
        }
        st.depth += 1;
        let frame = Frame::new(&f.name, args, Some(fr), &[]);
        let v = self.node(&f.body, &frame, st, host);
        st.depth -= 1;
        v
    }

    fn var<H: Host + ?Sized>(&self, slot: usize, st: &mut State, host: &H) -> f64 {
        if st.stamp[slot] == st.epoch {
            return st.vals[slot];
        }
        if st.depth >= MAX_DEPTH {
            let name = &self.vars[slot].name;
            return st.fail(|| format!("recursion deeper than {MAX_DEPTH} calls (in \"{name}\")"));
        }
        st.depth += 1;
        let top = Frame::top();
        let v = self.node(&self.vars[slot].body, &top, st, host);
        st.depth -= 1;
        st.vals[slot] = v;
        st.stamp[slot] = st.epoch;
        v
    }

    /// Argument `i` (1-based) of the call `fr`.
    fn arg<H: Host + ?Sized>(&self, i: usize, fr: &Frame, st: &mut State, host: &H) -> f64 {
        if let Some(v) = fr.values.get(i - 1) {
            return *v;
        }
        let remembered = i <= REMEMBERED;
        let bit = if remembered { 1u8 << (i - 1) } else { 0 };
        if remembered && fr.known.get() & bit != 0 {
            return fr.cache[i - 1].get();
        }
        let Some(e) = fr.args.get(i - 1) else {
            return st.fail(|| format!("\"{}\": too few arguments", fr.name));
        };
        let top = Frame::top();
        let v = self.node(e, fr.caller.unwrap_or(&top), st, host);
        if remembered {
            fr.cache[i - 1].set(v);
            fr.known.set(fr.known.get() | bit);
        }
        v
    }

    /// The function argument `i` of `fr` names, following arguments passed
    /// on from caller to caller (Radiance's `argf`).
    fn resolve(&self, mut i: usize, mut fr: &Frame) -> Result<FuncRef, ()> {
        loop {
            match fr.args.get(i - 1) {
                Some(Node::Func(r)) => return Ok(*r),
                Some(Node::Arg(m)) => {
                    i = *m as usize;
                    fr = fr.caller.ok_or(())?;
                }
                _ => return Err(()),
            }
        }
    }
}

/// A library function's value; its arguments are evaluated in `fr`.
pub(super) fn apply_lib<H: Host + ?Sized>(
    c: &Compiled,
    f: LibFn,
    args: &[Node],
    fr: &Frame,
    st: &mut State,
    host: &H,
) -> f64 {
    let at = |k: usize, st: &mut State| c.node(&args[k], fr, st, host);
    match f {
        LibFn::If => {
            if at(0, st) > 0.0 {
                at(1, st)
            } else {
                at(2, st)
            }
        }
        LibFn::Select => {
            // C's conversion to int: truncation toward zero.
            let n = (at(0, st) + 0.5) as i64;
            match n {
                0 => (args.len() - 1) as f64,
                n if n < 1 || n as usize > args.len() - 1 => st.warn("domain error"),
                n => at(n as usize, st),
            }
        }
        LibFn::Min | LibFn::Max => {
            let mut best = at(0, st);
            for k in 1..args.len() {
                let v = at(k, st);
                if (f == LibFn::Min && v < best) || (f == LibFn::Max && v > best) {
                    best = v;
                }
            }
            best
        }
        LibFn::Arg => {
            let n = (at(0, st) + 0.5) as i64;
            if n <= 0 {
                return host.nargs() as f64;
            }
            match host.arg(n as usize) {
                Some(v) => v,
                None => {
                    let have = host.nargs();
                    st.fail(|| format!("arg({n}): the primitive has {have} real arguments"))
                }
            }
        }
        _ => {
            let mut x = [0.0; 5];
            for (k, v) in x.iter_mut().enumerate().take(args.len()) {
                *v = at(k, st);
            }
            match f.apply(&x) {
                Some(Ok(v)) => v,
                Some(Err(w)) => st.warn(w),
                None => 0.0,
            }
        }
    }
}
