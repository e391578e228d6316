//! The lexer: Modelica source text to tokens, dropping whitespace; comments are kept aside,
//! each with the index of the token that follows it, so that the parser can keep them.
//!
//! Tokens borrow their text from the source. A lexical error (an unterminated string or comment,
//! a character that starts no token, an exponent without digits) ends the token list with an
//! [`Kind::Error`] token at its position; the parser reports the stored error when it reaches
//! that token, so that an earlier syntax error is reported first.

use super::error::ParseError;

/// The reserved words of Modelica 3.x (none of them can name a class or a component).
pub(crate) const KEYWORDS: &[&str] = &[
    "algorithm",
    "and",
    "annotation",
    "block",
    "break",
    "class",
    "connect",
    "connector",
    "constant",
    "constrainedby",
    "der",
    "discrete",
    "each",
    "else",
    "elseif",
    "elsewhen",
    "encapsulated",
    "end",
    "enumeration",
    "equation",
    "expandable",
    "extends",
    "external",
    "false",
    "final",
    "flow",
    "for",
    "function",
    "if",
    "import",
    "impure",
    "in",
    "initial",
    "inner",
    "input",
    "loop",
    "model",
    "not",
    "operator",
    "or",
    "outer",
    "output",
    "package",
    "parameter",
    "partial",
    "protected",
    "public",
    "pure",
    "record",
    "redeclare",
    "replaceable",
    "return",
    "stream",
    "then",
    "true",
    "type",
    "when",
    "while",
    "within",
];

/// Whether `word` is a Modelica reserved word.
pub(crate) fn is_keyword(word: &str) -> bool {
    KEYWORDS.binary_search(&word).is_ok()
}

/// The kind of a token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// An identifier (a quoted identifier keeps its quotes).
    Ident,
    /// A reserved word.
    Keyword,
    /// An unsigned number literal.
    Number,
    /// A string literal, quotes included.
    String,
    /// An operator or punctuation.
    Symbol,
    /// The end of the source.
    Eof,
    /// Where a lexical error stopped the lexer.
    Error,
}

/// One token: its kind, its text in the source and the position of its first character.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Token<'a> {
    pub kind: Kind,
    pub text: &'a str,
    pub line: usize,
    pub column: usize,
}

impl Token<'_> {
    /// How an error message names this token: `'Real'`, `end of file`, a string shortened.
    pub fn describe(&self) -> String {
        match self.kind {
            Kind::Eof | Kind::Error => "end of file".to_string(),
            Kind::String => {
                let body: String = self.text.chars().take(24).collect();
                if body.len() < self.text.len() {
                    format!("string {body}…")
                } else {
                    format!("string {body}")
                }
            }
            _ => format!("'{}'", self.text),
        }
    }
}

/// Symbols of two characters, tried before those of one.
const SYMBOLS2: &[&str] = &[".+", ".-", ".*", "./", ".^", ":=", "<=", ">=", "==", "<>"];
/// Symbols of one character.
const SYMBOLS1: &[u8] = b"()[]{},;.=:+-*/^<>";

/// Splits `source` into tokens. The list always ends with an `Eof` token, or with an `Error`
/// token when a lexical error stopped it (the error is returned alongside).
pub(crate) fn tokenize(source: &str) -> (Vec<Token<'_>>, Option<ParseError>) {
    let (tokens, _, error) = tokenize_with_comments(source);
    (tokens, error)
}

/// A comment of the source (`// …` or `/* … */`, as written) and the index of the token that
/// follows it.
pub(crate) type SourceComment<'a> = (usize, &'a str);

/// [`tokenize`], and the comments.
pub(crate) fn tokenize_with_comments(source: &str) -> (Vec<Token<'_>>, Vec<SourceComment<'_>>, Option<ParseError>) {
    let mut lexer = Lexer {
        src: source,
        bytes: source.as_bytes(),
        pos: 0,
        line: 1,
        column: 1,
        tokens: Vec::new(),
        comments: Vec::new(),
    };
    match lexer.run() {
        Ok(()) => {
            let (line, column) = (lexer.line, lexer.column);
            lexer.tokens.push(Token {
                kind: Kind::Eof,
                text: "",
                line,
                column,
            });
            (lexer.tokens, lexer.comments, None)
        }
        Err(e) => {
            lexer.tokens.push(Token {
                kind: Kind::Error,
                text: "",
                line: e.line,
                column: e.column,
            });
            (lexer.tokens, lexer.comments, Some(e))
        }
    }
}

struct Lexer<'a> {
    src: &'a str,
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    column: usize,
    tokens: Vec<Token<'a>>,
    comments: Vec<SourceComment<'a>>,
}

impl<'a> Lexer<'a> {
    fn peek(&self, ahead: usize) -> Option<u8> {
        self.bytes.get(self.pos + ahead).copied()
    }

    /// Advances one byte, keeping line and column (columns count characters, not bytes).
    fn bump(&mut self) {
        if let Some(&b) = self.bytes.get(self.pos) {
            self.pos += 1;
            if b == b'\n' {
                self.line += 1;
                self.column = 1;
            } else if b & 0xC0 != 0x80 {
                self.column += 1;
            }
        }
    }

    fn error(&self, line: usize, column: usize, expected: impl Into<String>, found: impl Into<String>) -> ParseError {
        ParseError {
            line,
            column,
            expected: expected.into(),
            found: found.into(),
        }
    }

    /// The character at the current position, for an error message.
    fn found_here(&self) -> String {
        match self.src[self.pos..].chars().next() {
            Some(c) if c.is_control() => format!("character U+{:04X}", c as u32),
            Some(c) => format!("'{c}'"),
            None => "end of file".to_string(),
        }
    }

    fn run(&mut self) -> Result<(), ParseError> {
        loop {
            self.skip_trivia()?;
            let Some(b) = self.peek(0) else { return Ok(()) };
            let (start, line, column) = (self.pos, self.line, self.column);
            let kind = if b.is_ascii_alphabetic() || b == b'_' {
                while self.peek(0).is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_') {
                    self.bump();
                }
                if is_keyword(&self.src[start..self.pos]) {
                    Kind::Keyword
                } else {
                    Kind::Ident
                }
            } else if b.is_ascii_digit() || (b == b'.' && self.peek(1).is_some_and(|c| c.is_ascii_digit())) {
                self.number()?;
                Kind::Number
            } else if b == b'"' || b == b'\'' {
                self.quoted(b, line, column)?;
                if b == b'"' {
                    Kind::String
                } else {
                    Kind::Ident
                }
            } else if let Some(s) = SYMBOLS2.iter().find(|s| self.bytes[self.pos..].starts_with(s.as_bytes())) {
                for _ in 0..s.len() {
                    self.bump();
                }
                Kind::Symbol
            } else if SYMBOLS1.contains(&b) {
                self.bump();
                Kind::Symbol
            } else {
                return Err(self.error(line, column, "a Modelica token", self.found_here()));
            };
            self.tokens.push(Token {
                kind,
                text: &self.src[start..self.pos],
                line,
                column,
            });
        }
    }

    /// Skips whitespace, `// line` comments and `/* block */` comments.
    fn skip_trivia(&mut self) -> Result<(), ParseError> {
        loop {
            match (self.peek(0), self.peek(1)) {
                (Some(b'/'), Some(b'/')) => {
                    let start = self.pos;
                    while self.peek(0).is_some_and(|c| c != b'\n') {
                        self.bump();
                    }
                    let text = self.src[start..self.pos].trim_end();
                    self.comments.push((self.tokens.len(), text));
                }
                (Some(b'/'), Some(b'*')) => {
                    let (line, column) = (self.line, self.column);
                    let start = self.pos;
                    self.bump();
                    self.bump();
                    loop {
                        match (self.peek(0), self.peek(1)) {
                            (Some(b'*'), Some(b'/')) => {
                                self.bump();
                                self.bump();
                                self.comments.push((self.tokens.len(), &self.src[start..self.pos]));
                                break;
                            }
                            (Some(_), _) => self.bump(),
                            (None, _) => {
                                let expected = format!("'*/' closing the comment opened at line {line}, column {column}");
                                return Err(self.error(self.line, self.column, expected, "end of file"));
                            }
                        }
                    }
                }
                (Some(c), _) if c.is_ascii_whitespace() || c == 0x0B => self.bump(),
                (Some(c), _) if c >= 0x80 => {
                    // Unicode whitespace (e.g. a no-break space pasted from a web page) is skipped too.
                    match self.src[self.pos..].chars().next() {
                        Some(ch) if ch.is_whitespace() || ch == '\u{FEFF}' => {
                            for _ in 0..ch.len_utf8() {
                                self.bump();
                            }
                        }
                        _ => return Ok(()),
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    /// An unsigned number: `digits [. digits] [(e|E) [+|-] digits]`, or `.digits…` (accepted
    /// although Modelica requires a leading digit).
    fn number(&mut self) -> Result<(), ParseError> {
        while self.peek(0).is_some_and(|c| c.is_ascii_digit()) {
            self.bump();
        }
        if self.peek(0) == Some(b'.') {
            self.bump();
            while self.peek(0).is_some_and(|c| c.is_ascii_digit()) {
                self.bump();
            }
        }
        if matches!(self.peek(0), Some(b'e' | b'E')) {
            self.bump();
            if matches!(self.peek(0), Some(b'+' | b'-')) {
                self.bump();
            }
            if !self.peek(0).is_some_and(|c| c.is_ascii_digit()) {
                return Err(self.error(self.line, self.column, "the digits of the number's exponent", self.found_here()));
            }
            while self.peek(0).is_some_and(|c| c.is_ascii_digit()) {
                self.bump();
            }
        }
        Ok(())
    }

    /// A string `"…"` or a quoted identifier `'…'`, with backslash escapes.
    fn quoted(&mut self, quote: u8, line: usize, column: usize) -> Result<(), ParseError> {
        self.bump();
        loop {
            match self.peek(0) {
                Some(b'\\') => {
                    self.bump();
                    self.bump();
                }
                Some(c) if c == quote => {
                    self.bump();
                    return Ok(());
                }
                Some(_) => self.bump(),
                None => {
                    let what = if quote == b'"' { "string" } else { "quoted identifier" };
                    let expected = format!("'{}' closing the {what} started at line {line}, column {column}", quote as char);
                    return Err(self.error(self.line, self.column, expected, "end of file"));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<(Kind, &str)> {
        tokenize(src).0.iter().map(|t| (t.kind, t.text)).collect()
    }

    #[test]
    fn keywords_are_sorted_for_binary_search() {
        assert!(KEYWORDS.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn tokens_numbers_and_comments() {
        let toks = kinds("a.b[1] /* c\n */ = 2.5e-5 + .5 * 1E3 // x\n 1. \"s\\\"t\" 'q d' .+ := <> <=");
        let texts: Vec<&str> = toks.iter().map(|t| t.1).collect();
        assert_eq!(
            texts,
            [
                "a",
                ".",
                "b",
                "[",
                "1",
                "]",
                "=",
                "2.5e-5",
                "+",
                ".5",
                "*",
                "1E3",
                "1.",
                "\"s\\\"t\"",
                "'q d'",
                ".+",
                ":=",
                "<>",
                "<=",
                ""
            ]
        );
        assert_eq!(toks[7].0, Kind::Number);
        assert_eq!(toks[14].0, Kind::Ident);
    }

    #[test]
    fn positions_count_characters() {
        let (toks, err) = tokenize("é x\n  y");
        assert!(err.is_some(), "é starts no token");
        let (toks2, _) = tokenize("\"é\" x\n  y");
        assert_eq!((toks2[1].line, toks2[1].column), (1, 5));
        assert_eq!((toks2[2].line, toks2[2].column), (2, 3));
        assert_eq!(toks.last().map(|t| t.kind), Some(Kind::Error));
    }

    #[test]
    fn lexical_errors() {
        let e = tokenize("x = 1;\n  /* never closed").1.unwrap();
        assert_eq!(
            e.to_string(),
            "line 2, column 18: expected '*/' closing the comment opened at line 2, column 3, found end of file"
        );
        let e = tokenize("s = \"abc").1.unwrap();
        assert_eq!(
            e.to_string(),
            "line 1, column 9: expected '\"' closing the string started at line 1, column 5, found end of file"
        );
        let e = tokenize("x = 1e+;").1.unwrap();
        assert_eq!(
            e.to_string(),
            "line 1, column 8: expected the digits of the number's exponent, found ';'"
        );
        let e = tokenize("x = $;").1.unwrap();
        assert_eq!(e.to_string(), "line 1, column 5: expected a Modelica token, found '$'");
    }
}
