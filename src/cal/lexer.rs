//! Tokens of Radiance's function language, with `line:col` positions
//! (Radiance's calexpr.c `scan()`, `getname()` and `getnum()`).
//!
//! White space separates tokens; `{ ... }` is a comment and comments nest.
//! A name starts with a letter or the context mark `` ` `` and goes on with
//! letters, digits, `_`, `.` and `` ` ``. A number is digits with an
//! optional fraction and exponent, and may start with `.`.

use super::CalErrorKind;

/// A position in a text: 1-based line and column (in characters).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Pos {
    pub line: u32,
    pub col: u32,
}

/// One token.
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    Name(String),
    Num(f64),
    /// One of `+ - * / ^ ( ) , ; = :`.
    Punct(char),
    /// `$N`: an rcalc channel, which a renderer has no use for.
    Channel,
    End,
}

/// The token stream of one text.
pub struct Lexer<'a> {
    chars: std::iter::Peekable<std::str::Chars<'a>>,
    pos: Pos,
}

fn is_id(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '.' || c == '`'
}

impl<'a> Lexer<'a> {
    pub fn new(text: &'a str) -> Self {
        Lexer {
            chars: text.chars().peekable(),
            pos: Pos { line: 1, col: 1 },
        }
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.chars.next()?;
        if c == '\n' {
            self.pos.line += 1;
            self.pos.col = 1;
        } else {
            self.pos.col += 1;
        }
        Some(c)
    }

    /// Skips white space and (nested) comments; an unclosed comment is an
    /// error at its opening brace.
    fn skip(&mut self) -> Result<(), (Pos, CalErrorKind)> {
        loop {
            match self.chars.peek() {
                Some(c) if c.is_whitespace() => {
                    self.bump();
                }
                Some('{') => {
                    let open = self.pos;
                    let mut depth = 0usize;
                    loop {
                        match self.bump() {
                            Some('{') => depth += 1,
                            Some('}') => {
                                depth -= 1;
                                if depth == 0 {
                                    break;
                                }
                            }
                            Some(_) => {}
                            None => return Err((open, CalErrorKind::Syntax("'}' expected"))),
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    /// The next token and where it starts.
    pub fn next_token(&mut self) -> Result<(Pos, Tok), (Pos, CalErrorKind)> {
        self.skip()?;
        let at = self.pos;
        let Some(&c) = self.chars.peek() else {
            return Ok((at, Tok::End));
        };
        if c.is_ascii_alphabetic() || c == '`' {
            let mut name = String::new();
            while let Some(&c) = self.chars.peek().filter(|c| is_id(**c)) {
                name.push(c);
                self.bump();
            }
            return Ok((at, Tok::Name(name)));
        }
        if c.is_ascii_digit() || c == '.' {
            return Ok((at, Tok::Num(self.number())));
        }
        self.bump();
        match c {
            '+' | '-' | '*' | '/' | '^' | '(' | ')' | ',' | ';' | '=' | ':' => {
                Ok((at, Tok::Punct(c)))
            }
            '$' => {
                while self.chars.peek().is_some_and(char::is_ascii_digit) {
                    self.bump();
                }
                Ok((at, Tok::Channel))
            }
            _ => Err((at, CalErrorKind::Syntax("unexpected character"))),
        }
    }

    /// A number as Radiance's `getnum` reads it: what `atof` makes of the
    /// longest run of digits, fraction and exponent (a bare `.` is 0, an
    /// exponent without digits is none).
    fn number(&mut self) -> f64 {
        let mut s = String::new();
        let digits = |lx: &mut Self, s: &mut String| {
            while let Some(&d) = lx.chars.peek().filter(|c| c.is_ascii_digit()) {
                s.push(d);
                lx.bump();
            }
        };
        digits(self, &mut s);
        if self.chars.peek() == Some(&'.') {
            s.push('.');
            self.bump();
            digits(self, &mut s);
        }
        if matches!(self.chars.peek(), Some('e' | 'E')) {
            let mut exp = String::from("e");
            self.bump();
            if let Some(&sign) = self.chars.peek().filter(|c| **c == '+' || **c == '-') {
                exp.push(sign);
                self.bump();
            }
            let before = exp.len();
            digits(self, &mut exp);
            if exp.len() > before {
                s.push_str(&exp);
            }
        }
        let mantissa = s.split('e').next().unwrap_or("");
        if mantissa == "." || mantissa.is_empty() {
            return 0.0;
        }
        let fixed = if mantissa.ends_with('.') {
            s.replacen('.', ".0", 1)
        } else {
            s
        };
        let fixed = if fixed.starts_with('.') {
            format!("0{fixed}")
        } else {
            fixed
        };
        fixed.parse().unwrap_or(0.0)
    }
}
