//! Syntax colouring of Modelica text (the workbench's Text view): the byte ranges of the
//! source's reserved words, built-in operators, numbers, strings and comments, from the one
//! lexer the parser uses. Text after a lexical error (an unterminated string) is left plain.

use super::lexer::{tokenize_with_comments, Kind};
use std::ops::Range;

/// What a coloured range of the source is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpanKind {
    /// A reserved word (`model`, `equation`, `parameter`, `der`, `connect`, `end`).
    Keyword,
    /// A built-in type, function or variable (`Real`, `sin`, `pre`, `time`).
    Builtin,
    /// A number literal.
    Number,
    /// A string literal (a description), quotes included.
    String,
    /// A comment (`// …`, `/* … */`).
    Comment,
}

/// One coloured range of the source, in bytes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Span {
    /// The byte range in the source.
    pub range: Range<usize>,
    /// What it is.
    pub kind: SpanKind,
}

/// Names that are not reserved words but built into the language (types, operators, functions).
const BUILTINS: &[&str] = &[
    "Boolean", "Integer", "Real", "String", "abs", "acos", "asin", "assert", "atan", "atan2", "ceil", "cos", "cosh", "edge", "exp", "fill",
    "floor", "homotopy", "log", "log10", "max", "min", "noEvent", "pre", "reinit", "sample", "sign", "sin", "sinh", "size", "smooth",
    "sqrt", "sum", "tan", "tanh", "terminal", "time", "zeros",
];

/// The coloured ranges of `source`, in order and not overlapping.
pub fn spans(source: &str) -> Vec<Span> {
    let (tokens, comments, _) = tokenize_with_comments(source);
    let offset = |s: &str| s.as_ptr() as usize - source.as_ptr() as usize;
    let mut out: Vec<Span> = tokens
        .iter()
        .filter_map(|t| {
            let kind = match t.kind {
                Kind::Keyword => SpanKind::Keyword,
                Kind::Number => SpanKind::Number,
                Kind::String => SpanKind::String,
                Kind::Ident if BUILTINS.binary_search(&t.text).is_ok() => SpanKind::Builtin,
                _ => return None,
            };
            let start = offset(t.text);
            Some(Span {
                range: start..start + t.text.len(),
                kind,
            })
        })
        .collect();
    out.extend(comments.iter().filter(|(_, c)| !c.is_empty()).map(|(_, c)| {
        let start = offset(c);
        Span {
            range: start..start + c.len(),
            kind: SpanKind::Comment,
        }
    }));
    out.sort_by_key(|s| s.range.start);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_builtins_numbers_strings_and_comments_are_found_where_written() {
        let src = "model RL \"a coil\"\n  // the law\n  Real i(start = 0);\nequation\n  1.5*der(i) = -i; /* end */\nend RL;";
        let got: Vec<(&str, SpanKind)> = spans(src).iter().map(|s| (&src[s.range.clone()], s.kind)).collect();
        assert_eq!(
            got,
            [
                ("model", SpanKind::Keyword),
                ("\"a coil\"", SpanKind::String),
                ("// the law", SpanKind::Comment),
                ("Real", SpanKind::Builtin),
                ("0", SpanKind::Number),
                ("equation", SpanKind::Keyword),
                ("1.5", SpanKind::Number),
                ("der", SpanKind::Keyword),
                ("/* end */", SpanKind::Comment),
                ("end", SpanKind::Keyword),
            ]
        );
        let mut sorted = BUILTINS.to_vec();
        sorted.sort_unstable();
        assert_eq!(sorted, BUILTINS, "kept sorted for the binary search");
        // an unterminated string: the text before it is still coloured, nothing panics
        let cut = spans("model M \"open");
        assert_eq!(cut[0].kind, SpanKind::Keyword);
    }
}
