//! The scene-file lexer (Radiance's fgetword.c and the loop of readobj.c):
//! white-space separated words, optionally quoted with `"` or `'`, each
//! with its `file:line:col`. Where a primitive may start, `#` begins a
//! comment to the end of the line and `!` an inline command line (a
//! trailing backslash continues it on the next line, as fgetline does).

use super::Span;
use std::sync::Arc;

/// A word and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    pub text: String,
    pub span: Span,
}

/// What comes next where a primitive may start.
#[derive(Debug, PartialEq)]
pub enum Start {
    /// End of the text.
    Eof,
    /// An inline command: the text after `!`, and where the `!` is.
    Command(String, Span),
    /// A primitive starts here (nothing consumed).
    Primitive,
}

/// Reads words from one text, tracking line and column (1-based; a column
/// counts characters).
pub struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    line: u32,
    col: u32,
    file: Arc<str>,
}

impl<'a> Lexer<'a> {
    /// A lexer over `text`, whose spans name `file`.
    pub fn new(text: &'a str, file: Arc<str>) -> Self {
        Lexer {
            text,
            pos: 0,
            line: 1,
            col: 1,
            file,
        }
    }

    /// Where the lexer is now.
    pub fn span(&self) -> Span {
        Span {
            file: self.file.clone(),
            line: self.line,
            col: self.col,
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        if c == '\n' {
            self.line = self.line.saturating_add(1);
            self.col = 1;
        } else {
            self.col = self.col.saturating_add(1);
        }
        Some(c)
    }

    fn skip_space(&mut self) {
        while self.peek().is_some_and(|c| c.is_whitespace()) {
            self.bump();
        }
    }

    /// Skip white space and comments and say what starts next.
    pub fn next_start(&mut self) -> Start {
        loop {
            self.skip_space();
            match self.peek() {
                None => return Start::Eof,
                Some('#') => self.skip_line(),
                Some('!') => {
                    let span = self.span();
                    self.bump();
                    return Start::Command(self.command_line(), span);
                }
                Some(_) => return Start::Primitive,
            }
        }
    }

    fn skip_line(&mut self) {
        while let Some(c) = self.bump() {
            if c == '\n' {
                break;
            }
        }
    }

    /// The rest of a command line, joining lines that end in a backslash.
    fn command_line(&mut self) -> String {
        let mut out = String::new();
        while let Some(c) = self.bump() {
            match c {
                '\n' => break,
                '\\' if self.peek() == Some('\n') => {
                    self.bump();
                    out.push(' ');
                }
                '\\' if self.text[self.pos..].starts_with("\r\n") => {
                    self.bump();
                    self.bump();
                    out.push(' ');
                }
                c => out.push(c),
            }
        }
        out.trim().to_string()
    }

    /// The next word, or `None` at the end of the text. A word quoted with
    /// `"` or `'` runs to the closing quote and may hold white space.
    pub fn word(&mut self) -> Option<Token> {
        self.skip_space();
        let span = self.span();
        let first = self.peek()?;
        let mut text = String::new();
        if first == '"' || first == '\'' {
            self.bump();
            while let Some(c) = self.bump() {
                if c == first {
                    break;
                }
                text.push(c);
            }
        } else {
            while let Some(c) = self.peek() {
                if c.is_whitespace() {
                    break;
                }
                text.push(c);
                self.bump();
            }
        }
        Some(Token { text, span })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lexer(text: &str) -> Lexer<'_> {
        Lexer::new(text, Arc::from("t.rad"))
    }

    #[test]
    fn words_have_line_and_column() {
        let mut lx = lexer("void plastic\n  red 'a b' \"c'd\"\n");
        let words: Vec<(String, u32, u32)> = std::iter::from_fn(|| lx.word())
            .map(|t| (t.text, t.span.line, t.span.col))
            .collect();
        assert_eq!(
            words,
            vec![
                ("void".into(), 1, 1),
                ("plastic".into(), 1, 6),
                ("red".into(), 2, 3),
                ("a b".into(), 2, 7),
                ("c'd".into(), 2, 13),
            ]
        );
    }

    #[test]
    fn comments_and_commands_at_primitive_starts() {
        let mut lx = lexer("# note\n  !xform -t 1 \\\n 2 3 a.rad\nvoid");
        match lx.next_start() {
            Start::Command(text, span) => {
                assert_eq!(text, "xform -t 1   2 3 a.rad");
                assert_eq!((span.line, span.col), (2, 3));
            }
            other => panic!("expected a command, got {other:?}"),
        }
        assert_eq!(lx.next_start(), Start::Primitive);
        assert_eq!(lx.word().unwrap().span.line, 4);
        assert_eq!(lx.next_start(), Start::Eof);
    }
}
