//! The tokenizer of RON source: brackets, separators, identifiers, strings (with escapes,
//! raw strings), character literals and number-like scalars, with their positions;
//! whitespace and comments (`//`, nested `/* */`) are skipped.

use super::Position;

/// A token of RON source.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    /// `(`, `[` or `{`.
    Open(char),
    /// `)`, `]` or `}`.
    Close(char),
    /// `,`.
    Comma,
    /// `:`.
    Colon,
    /// An identifier (a raw identifier without its `r#`).
    Ident(String),
    /// A string (byte, raw or not), unescaped.
    Str(String),
    /// A character literal, unescaped.
    Char(String),
    /// A number-like scalar, as written.
    Scalar(String),
    /// Any other character.
    Other(char),
}

/// A token and where it is written.
#[derive(Clone, Debug)]
pub(crate) struct Token {
    /// The token.
    pub(crate) tok: Tok,
    /// Position of its first character.
    pub(crate) start: Position,
    /// Position just after the last character.
    pub(crate) end: Position,
    /// Byte offsets of the token in the source.
    pub(crate) bytes: std::ops::Range<usize>,
}

struct Lexer<'a> {
    chars: std::iter::Peekable<std::str::Chars<'a>>,
    line: usize,
    col: usize,
    byte: usize,
}

impl<'a> Lexer<'a> {
    fn new(src: &'a str) -> Self {
        Lexer {
            chars: src.chars().peekable(),
            line: 1,
            col: 1,
            byte: 0,
        }
    }

    fn pos(&self) -> Position {
        (self.line, self.col)
    }

    fn peek(&mut self) -> Option<char> {
        self.chars.peek().copied()
    }

    fn peek2(&self) -> Option<char> {
        let mut it = self.chars.clone();
        it.next();
        it.next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.chars.next()?;
        self.byte += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }

    /// Skip whitespace and comments.
    fn skip_trivia(&mut self) {
        loop {
            match self.peek() {
                Some(c) if c.is_whitespace() => {
                    self.bump();
                }
                Some('/') if self.peek2() == Some('/') => {
                    while let Some(c) = self.bump() {
                        if c == '\n' {
                            break;
                        }
                    }
                }
                Some('/') if self.peek2() == Some('*') => {
                    self.bump();
                    self.bump();
                    let mut depth = 1usize;
                    while depth > 0 {
                        match self.bump() {
                            None => break,
                            Some('*') if self.peek() == Some('/') => {
                                self.bump();
                                depth -= 1;
                            }
                            Some('/') if self.peek() == Some('*') => {
                                self.bump();
                                depth += 1;
                            }
                            Some(_) => {}
                        }
                    }
                }
                _ => break,
            }
        }
    }

    /// A `"..."` string with backslash escapes; the opening quote is next.
    fn quoted(&mut self) -> String {
        self.bump();
        let mut s = String::new();
        while let Some(c) = self.bump() {
            match c {
                '"' => break,
                '\\' => {
                    if let Some(e) = self.bump() {
                        s.push(match e {
                            'n' => '\n',
                            't' => '\t',
                            'r' => '\r',
                            '0' => '\0',
                            other => other,
                        });
                    }
                }
                c => s.push(c),
            }
        }
        s
    }

    /// A raw string `#..#"..."#..#` after the `r`; the first `#` or `"` is next.
    fn raw(&mut self) -> String {
        let mut hashes = 0usize;
        while self.peek() == Some('#') {
            self.bump();
            hashes += 1;
        }
        self.bump(); // the opening quote
        let mut s = String::new();
        while let Some(c) = self.bump() {
            if c == '"' {
                let mut it = self.chars.clone();
                if (0..hashes).all(|_| it.next() == Some('#')) {
                    for _ in 0..hashes {
                        self.bump();
                    }
                    break;
                }
            }
            s.push(c);
        }
        s
    }

    /// Whether the raw string prefix `r"` or `r#..#"` follows an `r` (or `br`) that is next.
    fn raw_string_follows(&self) -> bool {
        let mut it = self.chars.clone();
        it.next(); // 'r'
        loop {
            match it.next() {
                Some('#') => continue,
                Some('"') => return true,
                _ => return false,
            }
        }
    }

    fn next_token(&mut self) -> Option<Token> {
        self.skip_trivia();
        let start = self.pos();
        let start_byte = self.byte;
        let c = self.peek()?;
        let tok = self.token(c);
        Some(Token {
            tok,
            start,
            end: self.pos(),
            bytes: start_byte..self.byte,
        })
    }

    /// The token that starts with `c`, which is next.
    fn token(&mut self, c: char) -> Tok {
        match c {
            '(' | '[' | '{' => {
                self.bump();
                Tok::Open(c)
            }
            ')' | ']' | '}' => {
                self.bump();
                Tok::Close(c)
            }
            ',' => {
                self.bump();
                Tok::Comma
            }
            ':' => {
                self.bump();
                Tok::Colon
            }
            '"' => Tok::Str(self.quoted()),
            '\'' => Tok::Char(self.char_literal()),
            'b' if self.peek2() == Some('"') => {
                self.bump();
                Tok::Str(self.quoted())
            }
            'b' if self.byte_raw_string_follows() => {
                self.bump();
                self.bump();
                Tok::Str(self.raw())
            }
            'r' if self.raw_string_follows() => {
                self.bump();
                Tok::Str(self.raw())
            }
            c if c.is_alphabetic() || c == '_' => Tok::Ident(self.ident(c)),
            c if c.is_ascii_digit() || c == '+' || c == '-' || c == '.' => self.scalar(c),
            other => {
                self.bump();
                Tok::Other(other)
            }
        }
    }

    /// A `'...'` character literal with backslash escapes (kept as the escaped character);
    /// the opening quote is next.
    fn char_literal(&mut self) -> String {
        self.bump();
        let mut s = String::new();
        while let Some(c) = self.bump() {
            match c {
                '\'' => break,
                '\\' => {
                    if let Some(e) = self.bump() {
                        s.push(e);
                    }
                }
                c => s.push(c),
            }
        }
        s
    }

    /// Whether the byte raw string prefix `br"` or `br#..#"` follows a `b` that is next.
    fn byte_raw_string_follows(&self) -> bool {
        if self.peek2() != Some('r') {
            return false;
        }
        let mut it = self.chars.clone();
        it.next();
        let rest: String = it.take(40).collect();
        let t = rest.trim_start_matches('r').trim_start_matches('#');
        rest.starts_with('r') && t.starts_with('"')
    }

    /// An identifier (or a raw identifier `r#name`, without its `r#`) that starts with `c`,
    /// which is next.
    fn ident(&mut self, c: char) -> String {
        let mut s = String::new();
        // raw identifier r#name
        if c == 'r' && self.peek2() == Some('#') {
            self.bump();
            self.bump();
        }
        while let Some(c) = self.peek() {
            if c.is_alphanumeric() || c == '_' {
                s.push(c);
                self.bump();
            } else {
                break;
            }
        }
        s
    }

    /// A number-like scalar (digits, letters, `.`, `_`, a leading sign, a sign after an
    /// exponent `e`) that starts with `c`, which is next; a lone character that cannot
    /// continue one is [`Tok::Other`].
    fn scalar(&mut self, c: char) -> Tok {
        let mut s = String::new();
        let mut prev = ' ';
        while let Some(c) = self.peek() {
            let ok = c.is_alphanumeric()
                || c == '.'
                || c == '_'
                || (s.is_empty() && (c == '+' || c == '-'))
                || ((c == '+' || c == '-') && (prev == 'e' || prev == 'E'));
            if !ok {
                break;
            }
            s.push(c);
            prev = c;
            self.bump();
        }
        if s.is_empty() {
            self.bump();
            Tok::Other(c)
        } else {
            Tok::Scalar(s)
        }
    }
}

/// The tokens of `src`, comments and whitespace skipped.
pub(crate) fn tokenize(src: &str) -> Vec<Token> {
    let mut lx = Lexer::new(src);
    let mut out = Vec::new();
    while let Some(t) = lx.next_token() {
        out.push(t);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_of_each_kind() {
        let src = r####"(b"a(", br#"b)"#, r#ident, 'c', '\'', "\"q\n", 1e-5, -, +.5, x: #)"####;
        let toks: Vec<Tok> = tokenize(src).into_iter().map(|t| t.tok).collect();
        use Tok::*;
        assert_eq!(
            toks,
            vec![
                Open('('),
                Str("a(".into()),
                Comma,
                Str("b)".into()),
                Comma,
                Ident("ident".into()),
                Comma,
                Char("c".into()),
                Comma,
                Char("'".into()),
                Comma,
                Str("\"q\n".into()),
                Comma,
                Scalar("1e-5".into()),
                Comma,
                Scalar("-".into()),
                Comma,
                Scalar("+.5".into()),
                Comma,
                Ident("x".into()),
                Colon,
                Other('#'),
                Close(')'),
            ]
        );
    }

    #[test]
    fn positions_and_byte_ranges() {
        let src = "/* ρ */ (a:\n  1.5)";
        let toks = tokenize(src);
        let a = &toks[1];
        assert_eq!(a.tok, Tok::Ident("a".into()));
        assert_eq!((a.start, a.end), ((1, 10), (1, 11)));
        let x = &toks[3];
        assert_eq!((x.start, x.end), ((2, 3), (2, 6)));
        assert_eq!(&src[x.bytes.clone()], "1.5");
    }
}
