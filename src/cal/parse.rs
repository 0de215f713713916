//! The grammar of Radiance's function language (calexpr.c `getE1`..`getE5`
//! and caldefn.c `getstatement`), into a syntax tree with positions.
//!
//! ```text
//! file  := { stmt }            stmt := ';' | def ( ';' | end )
//! def   := name [ '(' name { ',' name } ')' ] ( '=' | ':' ) E1
//! E1    := E2 { ('+'|'-') E2 }  E2 := E3 { ('*'|'/') E3 }
//! E3    := E4 [ '^' E3 ]        E4 := '-' E5 | '+' E5 | E5
//! E5    := '(' E1 ')' | number | name [ '(' E1 { ',' E1 } ')' ]
//! ```
//!
//! As in Radiance, unary minus binds tighter than `^` (`-2^2` is 4) and
//! takes no second sign (`--x` is a syntax error).

use super::lexer::{Lexer, Pos, Tok};
use super::{CalError, CalErrorKind};
use std::sync::Arc;

/// Deepest nesting of expressions the parser takes (a guard for its stack).
pub const MAX_NESTING: usize = 256;

/// An expression as written.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Num(f64),
    Name(String, Pos),
    Call(String, Pos, Vec<Expr>),
    Neg(Box<Expr>),
    /// One of `+ - * / ^` (where it is written) and its operands.
    Bin(char, Pos, Box<Expr>, Box<Expr>),
}

/// One definition: `name = expr`, `name : expr` (a constant), or a
/// function `name(a, b) = expr`.
#[derive(Clone, Debug, PartialEq)]
pub struct Def {
    pub name: String,
    pub file: Arc<str>,
    pub pos: Pos,
    pub params: Option<Vec<String>>,
    pub constant: bool,
    pub body: Expr,
}

struct Parser<'a> {
    lx: Lexer<'a>,
    file: Arc<str>,
    tok: Tok,
    at: Pos,
    depth: usize,
}

type Parsed<T> = Result<T, CalError>;

impl<'a> Parser<'a> {
    /// A parser at the first token of `text`.
    fn start(text: &'a str, file: &str) -> Parsed<Parser<'a>> {
        let mut p = Parser {
            lx: Lexer::new(text),
            file: Arc::from(file),
            tok: Tok::End,
            at: Pos::default(),
            depth: 0,
        };
        p.advance()?;
        Ok(p)
    }

    fn err(&self, at: Pos, kind: CalErrorKind) -> CalError {
        CalError::at(&self.file, at, kind)
    }

    fn advance(&mut self) -> Parsed<()> {
        let (at, tok) = self
            .lx
            .next_token()
            .map_err(|(at, kind)| CalError::at(&self.file, at, kind))?;
        self.at = at;
        self.tok = tok;
        Ok(())
    }

    fn is(&self, c: char) -> bool {
        self.tok == Tok::Punct(c)
    }

    fn expect(&mut self, c: char, what: &'static str) -> Parsed<()> {
        if !self.is(c) {
            return Err(self.err(self.at, CalErrorKind::Syntax(what)));
        }
        self.advance()
    }

    fn e1(&mut self) -> Parsed<Expr> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(self.err(self.at, CalErrorKind::TooDeep));
        }
        let mut left = self.e2()?;
        while self.is('+') || self.is('-') {
            let (op, at) = (if self.is('+') { '+' } else { '-' }, self.at);
            self.advance()?;
            left = Expr::Bin(op, at, Box::new(left), Box::new(self.e2()?));
        }
        self.depth -= 1;
        Ok(left)
    }

    fn e2(&mut self) -> Parsed<Expr> {
        let mut left = self.e3()?;
        while self.is('*') || self.is('/') {
            let (op, at) = (if self.is('*') { '*' } else { '/' }, self.at);
            self.advance()?;
            left = Expr::Bin(op, at, Box::new(left), Box::new(self.e3()?));
        }
        Ok(left)
    }

    fn e3(&mut self) -> Parsed<Expr> {
        let base = self.e4()?;
        if !self.is('^') {
            return Ok(base);
        }
        let at = self.at;
        self.advance()?;
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(self.err(self.at, CalErrorKind::TooDeep));
        }
        let exp = self.e3()?;
        self.depth -= 1;
        Ok(Expr::Bin('^', at, Box::new(base), Box::new(exp)))
    }

    fn e4(&mut self) -> Parsed<Expr> {
        if self.is('-') {
            self.advance()?;
            return Ok(match self.e5()? {
                Expr::Num(v) => Expr::Num(-v),
                e => Expr::Neg(Box::new(e)),
            });
        }
        if self.is('+') {
            self.advance()?;
        }
        self.e5()
    }

    fn e5(&mut self) -> Parsed<Expr> {
        match self.tok.clone() {
            Tok::Punct('(') => {
                self.advance()?;
                let e = self.e1()?;
                self.expect(')', "')' expected")?;
                Ok(e)
            }
            Tok::Num(v) => {
                self.advance()?;
                Ok(Expr::Num(v))
            }
            Tok::Name(name) => {
                let at = self.at;
                self.advance()?;
                if !self.is('(') {
                    return Ok(Expr::Name(name, at));
                }
                let mut args = Vec::new();
                loop {
                    self.advance()?;
                    args.push(self.e1()?);
                    if !self.is(',') {
                        break;
                    }
                }
                self.expect(')', "')' expected")?;
                Ok(Expr::Call(name, at, args))
            }
            Tok::Channel => Err(self.err(self.at, CalErrorKind::Channel)),
            _ => Err(self.err(self.at, CalErrorKind::Syntax("unexpected character"))),
        }
    }

    fn definition(&mut self) -> Parsed<Def> {
        let Tok::Name(name) = self.tok.clone() else {
            let kind = match self.tok {
                Tok::Channel => CalErrorKind::Channel,
                _ => CalErrorKind::Syntax("definition expected"),
            };
            return Err(self.err(self.at, kind));
        };
        let pos = self.at;
        self.advance()?;
        let mut params = None;
        if self.is('(') {
            let mut names = Vec::new();
            loop {
                self.advance()?;
                match self.tok.clone() {
                    Tok::Name(p) => names.push(p),
                    _ => return Err(self.err(self.at, CalErrorKind::Syntax("name expected"))),
                }
                self.advance()?;
                if !self.is(',') {
                    break;
                }
            }
            self.expect(')', "')' expected")?;
            params = Some(names);
        }
        let constant = self.is(':');
        if !constant && !self.is('=') {
            return Err(self.err(self.at, CalErrorKind::Syntax("'=' or ':' expected")));
        }
        self.advance()?;
        self.depth = 0;
        let body = self.e1()?;
        Ok(Def {
            name,
            file: self.file.clone(),
            pos,
            params,
            constant,
            body,
        })
    }
}

/// Every definition of a text, in order; `file` names it in errors.
pub fn parse_defs(text: &str, file: &str) -> Result<Vec<Def>, CalError> {
    let mut p = Parser::start(text, file)?;
    let mut defs = Vec::new();
    while p.tok != Tok::End {
        if p.is(';') {
            p.advance()?;
            continue;
        }
        defs.push(p.definition()?);
        if p.tok != Tok::End {
            p.expect(';', "';' expected")?;
        }
    }
    Ok(defs)
}

/// One expression filling the whole text (a string argument of a pattern,
/// such as `skybright` or `A1*Dx`).
pub fn parse_expr(text: &str, file: &str) -> Result<Expr, CalError> {
    let mut p = Parser::start(text, file)?;
    let e = p.e1()?;
    if p.tok != Tok::End {
        return Err(p.err(p.at, CalErrorKind::Syntax("unexpected character")));
    }
    Ok(e)
}
