//! Find where a field is written in a RON case file.
//!
//! A small tokenizer and a tolerant recursive walk of the RON source record, for every value,
//! its dotted path (`fluid.blocks.1.radius`, `time.end`, `geometry.walls.0.width`) and where
//! it is written. Struct fields are named by their identifier, list and tuple elements by
//! their index from 0; a struct or enum-variant name before `(` (`Tank(...)`, `Circle(...)`)
//! adds no path component and `Some(x)` is the same path as `x`, matching the paths of
//! [`validate`](fn@super::validate) and [`apply_overrides`](super::apply_overrides). Strings
//! (with escapes, raw strings), character literals and comments (`//`, nested `/* */`) are
//! skipped, so parentheses inside them do not count.
//!
//! Lines and columns count from 1; columns count characters.

/// A (line, column) position, both from 1; columns count characters.
pub type Position = (usize, usize);

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    Open(char),
    Close(char),
    Comma,
    Colon,
    Ident(String),
    Str(String),
    Char(String),
    Scalar(String),
    Other(char),
}

#[derive(Clone, Debug)]
pub(crate) struct Token {
    pub(crate) tok: Tok,
    pub(crate) start: Position,
    /// Position just after the last character.
    end: Position,
    /// Byte offsets of the token in the source.
    bytes: std::ops::Range<usize>,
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
        let tok = match c {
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
            '\'' => {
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
                Tok::Char(s)
            }
            'b' if self.peek2() == Some('"') => {
                self.bump();
                Tok::Str(self.quoted())
            }
            'b' if self.peek2() == Some('r') && {
                let mut it = self.chars.clone();
                it.next();
                let rest: String = it.take(40).collect();
                let t = rest.trim_start_matches('r').trim_start_matches('#');
                rest.starts_with('r') && t.starts_with('"')
            } =>
            {
                self.bump();
                self.bump();
                Tok::Str(self.raw())
            }
            'r' if self.raw_string_follows() => {
                self.bump();
                Tok::Str(self.raw())
            }
            c if c.is_alphabetic() || c == '_' => {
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
                Tok::Ident(s)
            }
            c if c.is_ascii_digit() || c == '+' || c == '-' || c == '.' => {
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
            other => {
                self.bump();
                Tok::Other(other)
            }
        };
        Some(Token {
            tok,
            start,
            end: self.pos(),
            bytes: start_byte..self.byte,
        })
    }
}

pub(crate) fn tokenize(src: &str) -> Vec<Token> {
    let mut lx = Lexer::new(src);
    let mut out = Vec::new();
    while let Some(t) = lx.next_token() {
        out.push(t);
    }
    out
}

/// Where one value is written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// Dotted path; empty for the whole case.
    pub path: String,
    /// Start of the field (its name, for a struct field) or element.
    pub start: Position,
    /// Start of the value.
    pub value: Position,
    /// Just after the end of the value.
    pub end: Position,
    /// Byte range of the value's text in the source.
    pub bytes: std::ops::Range<usize>,
}

impl Entry {
    /// The text of the value in `src` (the source this entry was mapped from).
    pub fn text<'a>(&self, src: &'a str) -> &'a str {
        src.get(self.bytes.clone()).unwrap_or("")
    }
}

/// The positions of all the values of a RON source, by dotted path.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    entries: Vec<Entry>,
}

struct Walker {
    toks: Vec<Token>,
    i: usize,
    entries: Vec<Entry>,
}

fn join(path: &str, part: &str) -> String {
    if path.is_empty() {
        part.to_string()
    } else {
        format!("{path}.{part}")
    }
}

impl Walker {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.i).map(|t| &t.tok)
    }

    fn peek_at(&self, k: usize) -> Option<&Tok> {
        self.toks.get(self.i + k).map(|t| &t.tok)
    }

    fn last_end(&self) -> (Position, usize) {
        if self.i == 0 {
            ((1, 1), 0)
        } else {
            let t = &self.toks[self.i - 1];
            (t.end, t.bytes.end)
        }
    }

    /// Record `path` starting at `start`, then walk its value.
    fn entry(&mut self, path: String, start: Position) {
        let Some(t) = self.toks.get(self.i) else {
            return;
        };
        if matches!(t.tok, Tok::Close(_) | Tok::Comma | Tok::Colon) {
            return;
        }
        let value = t.start;
        let first = t.bytes.start;
        let k = self.entries.len();
        self.entries.push(Entry {
            path: path.clone(),
            start,
            value,
            end: value,
            bytes: first..first,
        });
        self.value(&path);
        let (end, last) = self.last_end();
        self.entries[k].end = end;
        self.entries[k].bytes.end = last.max(first);
    }

    /// Walk one value at `path`; consumes at least one token unless at a separator or the
    /// end.
    fn value(&mut self, path: &str) {
        let Some(tok) = self.peek().cloned() else {
            return;
        };
        match tok {
            Tok::Ident(name) => {
                self.i += 1;
                if self.peek() == Some(&Tok::Open('(')) {
                    self.group('(', path, name == "Some");
                }
            }
            Tok::Open(c) => self.group(c, path, false),
            Tok::Str(_) | Tok::Char(_) | Tok::Scalar(_) | Tok::Other(_) => self.i += 1,
            Tok::Close(_) | Tok::Comma | Tok::Colon => {}
        }
    }

    /// Walk `( ... )`, `[ ... ]` or `{ ... }`; the opening bracket is next. With
    /// `transparent`, the elements have the path of the group itself (`Some(x)`).
    fn group(&mut self, open: char, path: &str, transparent: bool) {
        let close = match open {
            '(' => ')',
            '[' => ']',
            _ => '}',
        };
        self.i += 1;
        let mut index = 0usize;
        loop {
            let Some(tok) = self.peek().cloned() else {
                return;
            };
            match tok {
                Tok::Close(c) => {
                    self.i += 1;
                    if c == close {
                        return;
                    }
                    // A stray closing bracket: the source is malformed; give up this group.
                    return;
                }
                Tok::Comma => {
                    self.i += 1;
                    continue;
                }
                _ => {}
            }
            let before = self.i;
            let start = self.toks[self.i].start;
            let key = if open != '[' && self.peek_at(1) == Some(&Tok::Colon) {
                match &tok {
                    Tok::Ident(s) | Tok::Str(s) | Tok::Scalar(s) => Some(s.clone()),
                    _ => None,
                }
            } else {
                None
            };
            if let Some(key) = key {
                self.i += 2;
                self.entry(join(path, &key), start);
            } else {
                let p = if transparent {
                    path.to_string()
                } else {
                    join(path, &index.to_string())
                };
                index += 1;
                self.entry(p, start);
            }
            if self.i == before {
                // no progress (e.g. a stray `:`): skip the token
                self.i += 1;
            }
        }
    }
}

impl SourceMap {
    /// Map the values of a RON source. Never fails: malformed parts are skipped.
    pub fn new(src: &str) -> Self {
        let mut w = Walker {
            toks: tokenize(src),
            i: 0,
            entries: Vec::new(),
        };
        // `#![enable(...)]` attributes
        while w.peek() == Some(&Tok::Other('#')) {
            w.i += 1;
            if w.peek() == Some(&Tok::Other('!')) {
                w.i += 1;
            }
            if w.peek() == Some(&Tok::Open('[')) {
                let mut depth = 0usize;
                while let Some(t) = w.peek() {
                    match t {
                        Tok::Open(_) => depth += 1,
                        Tok::Close(_) => depth = depth.saturating_sub(1),
                        _ => {}
                    }
                    w.i += 1;
                    if depth == 0 {
                        break;
                    }
                }
            }
        }
        if let Some(t) = w.toks.get(w.i) {
            let start = t.start;
            w.entry(String::new(), start);
        }
        SourceMap { entries: w.entries }
    }

    /// All the entries, in source order of their start (outer before inner).
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// The entry of `path`, if written.
    pub fn get(&self, path: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.path == path)
    }

    /// Where the value of `path` is written, if it is.
    pub fn value_position(&self, path: &str) -> Option<Position> {
        self.get(path).map(|e| e.value)
    }

    /// The deepest written prefix of `path` (the path itself if written, else its enclosing
    /// struct, list, ...) and where its value is written.
    pub fn nearest(&self, path: &str) -> Option<(&str, Position)> {
        let mut p = path;
        loop {
            if let Some(e) = self.get(p) {
                return Some((e.path.as_str(), e.value));
            }
            if p.is_empty() {
                return None;
            }
            p = match p.rfind('.') {
                Some(k) => &p[..k],
                None => "",
            };
        }
    }

    /// The path of the innermost value (or struct field, including its name) whose text
    /// contains `pos`; `""` for the case itself.
    pub fn path_at(&self, pos: Position) -> Option<&str> {
        self.entries
            .iter()
            .filter(|e| e.start <= pos && pos < e.end)
            .max_by_key(|e| (e.start, e.path.len()))
            .map(|e| e.path.as_str())
    }
}

/// The text of the token at or after `pos` in `src` (a number, a string with its quotes, an
/// identifier, a bracket), if any.
pub(crate) fn token_text_at(src: &str, pos: Position) -> Option<&str> {
    tokenize(src)
        .into_iter()
        .find(|t| t.start >= pos || t.end > pos)
        .and_then(|t| src.get(t.bytes))
}

/// `pos` itself if it is inside a token, else the start of the next token (skipping
/// whitespace and comments); `pos` if there is none.
pub(crate) fn next_token_start(src: &str, pos: Position) -> Position {
    match tokenize(src).into_iter().find(|t| t.end > pos) {
        Some(t) if t.start > pos => t.start,
        _ => pos,
    }
}

/// Where the value of the field `path` (dotted, e.g. `fluid.blocks.1.radius`) is written in
/// the RON source `src`; `None` if it is not written (left at its default).
pub fn locate(src: &str, path: &str) -> Option<Position> {
    SourceMap::new(src).value_position(path)
}

/// Like [`locate`], but if the field itself is not written, the position of the deepest
/// enclosing value that is (e.g. the `Fluid` struct for a defaulted `fluid.h_factor`), with
/// whether it is the field itself.
pub fn locate_or_enclosing(src: &str, path: &str) -> Option<(Position, bool)> {
    SourceMap::new(src)
        .nearest(path)
        .map(|(p, pos)| (pos, p == path))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = r#"// a dam break (with parentheses in a comment)
Case(
    name: "dam (break)",
    description: "a \"quoted\" ( [ { string",
    fluid: (
        dx: 0.01, /* a block comment ( ) */
        phases: [
            (name: "water", rho0: 1000.0),
            (name: "oil", rho0: 900.0, c0: Some(25.0)),
        ],
        blocks: [
            Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.6, z1: 0.3),
            Circle(
                phase: "oil",
                cx: 0.3, cz: 0.1,
                radius: 0.05,
            ),
        ],
    ),
    geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 1.6, height: 0.6, side_slip: FreeSlip)]),
    time: (end: 1.5e0),
    gravity: (0.0, -9.81),
)
"#;

    #[test]
    fn finds_top_level_and_nested_fields() {
        assert_eq!(locate(SRC, "name"), Some((3, 11)));
        assert_eq!(locate(SRC, "fluid.dx"), Some((6, 13)));
        assert_eq!(locate(SRC, "time.end"), Some((21, 17)));
        assert_eq!(locate(SRC, "fluid"), Some((5, 12)));
        assert_eq!(locate(SRC, ""), Some((2, 1)));
    }

    #[test]
    fn list_indices_and_variant_names_are_transparent() {
        assert_eq!(locate(SRC, "fluid.phases.1.rho0"), Some((9, 33)));
        assert_eq!(locate(SRC, "fluid.phases.1"), Some((9, 13)));
        assert_eq!(locate(SRC, "fluid.blocks.1.radius"), Some((16, 25)));
        assert_eq!(locate(SRC, "fluid.blocks.0.x1"), Some((12, 61)));
        assert_eq!(locate(SRC, "geometry.walls.0.width"), Some((20, 54)));
        assert_eq!(locate(SRC, "gravity.1"), Some((22, 20)));
    }

    #[test]
    fn some_is_transparent() {
        assert_eq!(locate(SRC, "fluid.phases.1.c0"), Some((9, 44)));
        assert_eq!(
            SourceMap::new(SRC).get("fluid.phases.1.c0.0"),
            None,
            "Some(x) adds no index"
        );
    }

    #[test]
    fn absent_fields_are_none() {
        assert_eq!(locate(SRC, "fluid.h_factor"), None);
        assert_eq!(locate(SRC, "fluid.blocks.2"), None);
        assert_eq!(locate(SRC, "output.probes"), None);
        assert_eq!(locate(SRC, "fluid.blocks.1.radius.0"), None);
    }

    #[test]
    fn enclosing_struct_of_a_defaulted_field() {
        assert_eq!(locate_or_enclosing(SRC, "fluid.dx"), Some(((6, 13), true)));
        assert_eq!(
            locate_or_enclosing(SRC, "fluid.h_factor"),
            Some(((5, 12), false))
        );
        assert_eq!(
            locate_or_enclosing(SRC, "fluid.viscosity.alpha"),
            Some(((5, 12), false))
        );
        assert_eq!(
            locate_or_enclosing(SRC, "output.vtu_interval"),
            Some(((2, 1), false))
        );
    }

    #[test]
    fn parentheses_in_strings_and_comments_do_not_count() {
        let src = r##"(
            a: "(((", // ) ) )
            /* ( [ { /* nested ) */ } */
            b: 'x',
            c: r#"raw ( " string"#,
            d: ')',
            e: '\'',
            f: 2,
        )"##;
        assert_eq!(locate(src, "a"), Some((2, 16)));
        assert_eq!(locate(src, "b"), Some((4, 16)));
        assert_eq!(locate(src, "c"), Some((5, 16)));
        assert_eq!(locate(src, "d"), Some((6, 16)));
        assert_eq!(locate(src, "e"), Some((7, 16)));
        assert_eq!(locate(src, "f"), Some((8, 16)));
    }

    #[test]
    fn maps_and_numbers() {
        let src = "{\"k\": [1e-5, -2.5E+3, +.5], 3: (x: 0x1F)}";
        assert_eq!(locate(src, "k.0"), Some((1, 8)));
        assert_eq!(locate(src, "k.1"), Some((1, 14)));
        assert_eq!(locate(src, "k.2"), Some((1, 23)));
        assert_eq!(locate(src, "3.x"), Some((1, 36)));
    }

    #[test]
    fn attributes_are_skipped() {
        let src = "#![enable(implicit_some)]\n(time: (end: 2.0))";
        assert_eq!(locate(src, "time.end"), Some((2, 14)));
    }

    #[test]
    fn non_ascii_columns_count_characters() {
        let src = "(name: \"ρ₀\", dx: 1)";
        assert_eq!(locate(src, "dx"), Some((1, 18)));
    }

    #[test]
    fn malformed_sources_do_not_panic() {
        for src in [
            "",
            "(",
            ")",
            "(a: ",
            "(a: (b: [1, 2",
            "(a: ]), b: 3)",
            "(: 1, , b:: 2)",
            "\"unterminated",
            "/* unterminated",
            "#![",
        ] {
            let _ = SourceMap::new(src);
            let _ = locate(src, "a.b");
        }
        assert_eq!(locate("(a: (b: [1, 2", "a.b.1"), Some((1, 13)));
    }

    #[test]
    fn path_at_finds_the_innermost_value() {
        let map = SourceMap::new(SRC);
        assert_eq!(map.path_at((6, 14)), Some("fluid.dx"));
        assert_eq!(map.path_at((6, 9)), Some("fluid.dx"), "on the field name");
        assert_eq!(map.path_at((16, 17)), Some("fluid.blocks.1.radius"));
        assert_eq!(map.path_at((14, 17)), Some("fluid.blocks.1.phase"));
        assert_eq!(map.path_at((13, 13)), Some("fluid.blocks.1"));
        assert_eq!(map.path_at((3, 1)), Some(""));
        assert_eq!(map.path_at((1, 1)), None, "before the case");
        assert_eq!(map.path_at((6, 17)), Some("fluid"), "just after a value");
        assert_eq!(
            map.path_at((17, 13)),
            Some("fluid.blocks.1"),
            "its closing bracket"
        );
        assert_eq!(map.path_at((40, 1)), None, "after the case");
    }
}
