//! The parser: a recursive descent over the tokens of the lexer, one function per
//! rule of the Modelica grammar (for the subset of [`ast`](super::ast)).
//!
//! Constructs outside the subset are refused with a [`ParseError`] that says what is not
//! supported. Nesting (parentheses, calls, arrays, modifications, nested classes and equations,
//! and the operators of one chain `a + b + …`) is limited to [`MAX_DEPTH`] levels, so that no
//! input can exhaust the stack of the parser or of the recursive functions over its tree.

use super::ast::*;
use super::error::ParseError;
use super::lexer::{tokenize, tokenize_with_comments, Kind, SourceComment, Token};

/// The deepest nesting accepted (see the module documentation).
pub const MAX_DEPTH: usize = 100;

type Result<T> = std::result::Result<T, ParseError>;

/// Parses a whole Modelica file.
pub fn parse(source: &str) -> Result<StoredDefinition> {
    let (tokens, comments, lex_error) = tokenize_with_comments(source);
    let mut p = Parser {
        toks: tokens,
        i: 0,
        lex_error,
        depth: 0,
        in_subscript: 0,
        comments,
        next_comment: 0,
    };
    p.stored_definition()
}

/// Parses a single expression (the whole of `source`), e.g. a value typed into a form.
pub fn parse_expression(source: &str) -> Result<Expr> {
    let (tokens, lex_error) = tokenize(source);
    let mut p = Parser {
        toks: tokens,
        i: 0,
        lex_error,
        depth: 0,
        in_subscript: 0,
        comments: Vec::new(),
        next_comment: 0,
    };
    let e = p.expression()?;
    if p.peek().kind != Kind::Eof {
        return Err(p.err("the end of the expression"));
    }
    Ok(e)
}

struct Parser<'a> {
    toks: Vec<Token<'a>>,
    i: usize,
    lex_error: Option<ParseError>,
    depth: usize,
    in_subscript: usize,
    /// The source's comments (index of the following token, text).
    comments: Vec<SourceComment<'a>>,
    /// The first comment not yet placed in the tree.
    next_comment: usize,
}

/// The keywords that start a class definition (after the element prefixes).
const CLASS_START: &[&str] = &[
    "class",
    "model",
    "block",
    "connector",
    "record",
    "type",
    "package",
    "function",
    "encapsulated",
    "partial",
    "expandable",
    "operator",
    "pure",
    "impure",
];

impl<'a> Parser<'a> {
    // ---------------------------------------------------------------- token helpers

    fn peek(&self) -> Token<'a> {
        self.toks[self.i.min(self.toks.len() - 1)]
    }

    fn peek_at(&self, ahead: usize) -> Token<'a> {
        self.toks[(self.i + ahead).min(self.toks.len() - 1)]
    }

    fn bump(&mut self) -> Token<'a> {
        let t = self.peek();
        if !matches!(t.kind, Kind::Eof | Kind::Error) {
            self.i += 1;
        }
        t
    }

    fn pos(&self) -> Pos {
        let t = self.peek();
        Pos {
            line: t.line,
            column: t.column,
        }
    }

    fn is_sym(&self, s: &str) -> bool {
        let t = self.peek();
        t.kind == Kind::Symbol && t.text == s
    }

    fn is_kw(&self, s: &str) -> bool {
        let t = self.peek();
        t.kind == Kind::Keyword && t.text == s
    }

    fn is_kw_at(&self, ahead: usize, s: &str) -> bool {
        let t = self.peek_at(ahead);
        t.kind == Kind::Keyword && t.text == s
    }

    fn eat_sym(&mut self, s: &str) -> bool {
        if self.is_sym(s) {
            self.bump();
            true
        } else {
            false
        }
    }

    fn eat_kw(&mut self, s: &str) -> bool {
        if self.is_kw(s) {
            self.bump();
            true
        } else {
            false
        }
    }

    /// An error at the current token: `expected`, found this token (or the lexical error that
    /// stopped the lexer here).
    fn err(&self, expected: impl Into<String>) -> ParseError {
        let t = self.peek();
        if t.kind == Kind::Error {
            if let Some(e) = &self.lex_error {
                return e.clone();
            }
        }
        ParseError {
            line: t.line,
            column: t.column,
            expected: expected.into(),
            found: t.describe(),
        }
    }

    fn expect_sym(&mut self, s: &str, context: impl FnOnce() -> String) -> Result<()> {
        if self.eat_sym(s) {
            Ok(())
        } else {
            Err(self.err(format!("'{s}' {}", context())))
        }
    }

    fn expect_kw(&mut self, s: &str, context: impl FnOnce() -> String) -> Result<()> {
        if self.eat_kw(s) {
            Ok(())
        } else {
            Err(self.err(format!("'{s}' {}", context())))
        }
    }

    /// An identifier; `what` names it in the error message.
    fn ident(&mut self, what: impl FnOnce() -> String) -> Result<String> {
        let t = self.peek();
        if t.kind == Kind::Ident {
            self.bump();
            Ok(t.text.to_string())
        } else if t.kind == Kind::Keyword {
            Err(self.err(format!("{} ('{}' is a reserved word)", what(), t.text)))
        } else {
            Err(self.err(what()))
        }
    }

    /// A dotted name `A.B.C`.
    fn name(&mut self, what: impl Fn() -> String) -> Result<Path> {
        if self.is_sym(".") {
            return Err(self.err(format!("{} (names starting with '.' are not supported)", what())));
        }
        let mut parts = vec![self.ident(&what)?];
        while self.eat_sym(".") {
            parts.push(self.ident(|| format!("a name after '{}.'", parts.join(".")))?);
        }
        Ok(Path(parts))
    }

    /// Runs `f` one nesting level deeper, refusing to go beyond [`MAX_DEPTH`].
    fn nested<T>(&mut self, f: impl FnOnce(&mut Self) -> Result<T>) -> Result<T> {
        self.enter()?;
        let r = f(self);
        self.depth -= 1;
        r
    }

    fn enter(&mut self) -> Result<()> {
        if self.depth >= MAX_DEPTH {
            return Err(self.err(format!(
                "at most {MAX_DEPTH} levels of nesting (parentheses, calls, modifications, operators of one chain)"
            )));
        }
        self.depth += 1;
        Ok(())
    }

    /// The comments before the current token not yet placed in the tree.
    fn take_comments(&mut self) -> Vec<String> {
        let mut out = Vec::new();
        while let Some((before, text)) = self.comments.get(self.next_comment) {
            if *before > self.i {
                break;
            }
            out.push(text.to_string());
            self.next_comment += 1;
        }
        out
    }

    // ---------------------------------------------------------------- files and classes

    fn stored_definition(&mut self) -> Result<StoredDefinition> {
        let mut def = StoredDefinition::default();
        if self.eat_kw("within") {
            let path = if self.is_sym(";") {
                Path::default()
            } else {
                self.name(|| "a package name or ';' after 'within'".into())?
            };
            self.expect_sym(";", || format!("after 'within {path}'"))?;
            def.within = Some(path);
        }
        loop {
            for c in self.take_comments() {
                def.comments.push((def.classes.len(), c));
            }
            if self.peek().kind == Kind::Eof && !def.classes.is_empty() {
                return Ok(def);
            }
            let pos = self.pos();
            let mut prefixes = ElementPrefixes::default();
            if self.eat_kw("final") {
                prefixes.final_ = true;
            }
            if !CLASS_START.iter().any(|k| self.is_kw(k)) {
                let expected = if def.classes.is_empty() {
                    "a class definition ('model', 'package', …)"
                } else {
                    "another class definition or the end of the file"
                };
                let hint = if self.is_kw("within") { " ('within' must come first)" } else { "" };
                return Err(self.err(format!("{expected}{hint}")));
            }
            let class = self.class_definition(pos, prefixes)?;
            let name = class.name.clone();
            self.expect_sym(";", || format!("after the definition of class '{name}'"))?;
            def.classes.push(class);
        }
    }

    fn class_definition(&mut self, pos: Pos, element_prefixes: ElementPrefixes) -> Result<ClassDef> {
        self.nested(|p| p.class_definition_inner(pos, element_prefixes))
    }

    fn class_definition_inner(&mut self, pos: Pos, element_prefixes: ElementPrefixes) -> Result<ClassDef> {
        let encapsulated = self.eat_kw("encapsulated");
        let partial = self.eat_kw("partial");
        let expandable = self.eat_kw("expandable");
        let prefixes = ClassPrefixes {
            encapsulated,
            partial,
            expandable,
        };
        let t = self.peek();
        let kind = match (t.kind, t.text) {
            (Kind::Keyword, "class") => ClassKind::Class,
            (Kind::Keyword, "model") => ClassKind::Model,
            (Kind::Keyword, "block") => ClassKind::Block,
            (Kind::Keyword, "connector") => ClassKind::Connector,
            (Kind::Keyword, "record") => ClassKind::Record,
            (Kind::Keyword, "type") => ClassKind::Type,
            (Kind::Keyword, "package") => ClassKind::Package,
            (Kind::Keyword, "function") => ClassKind::Function,
            (Kind::Keyword, "operator" | "pure" | "impure") => {
                return Err(self.err("a class kind ('operator', 'pure' and 'impure' classes are not supported)"));
            }
            _ => return Err(self.err("a class kind ('model', 'block', 'connector', 'package', …)")),
        };
        self.bump();
        if prefixes.expandable && kind != ClassKind::Connector {
            return Err(ParseError {
                line: t.line,
                column: t.column,
                expected: "'connector' after 'expandable'".into(),
                found: t.describe(),
            });
        }
        if self.is_kw("extends") {
            return Err(self.err(format!(
                "the name of the {} ('class extends' definitions are not supported)",
                kind.keyword()
            )));
        }
        let name = self.ident(|| format!("the name of the {}", kind.keyword()))?;
        if self.eat_sym("=") {
            return self.short_class(pos, element_prefixes, prefixes, kind, name);
        }
        let description = self.string_comment()?;
        let (sections, annotation) = self.composition(&name, pos)?;
        let end = self.peek();
        let end_name = self.ident(|| format!("'{name}' after 'end' (closing the class opened at line {})", pos.line))?;
        if end_name != name {
            return Err(ParseError {
                line: end.line,
                column: end.column,
                expected: format!("'{name}' after 'end' (closing the class opened at line {})", pos.line),
                found: end.describe(),
            });
        }
        Ok(ClassDef {
            pos,
            element_prefixes,
            prefixes,
            kind,
            name,
            description,
            body: ClassBody::Long(sections),
            annotation,
        })
    }

    /// `Name = [input|output] Type[dims](mods) comment` or `Name = enumeration(…) comment`.
    fn short_class(
        &mut self,
        pos: Pos,
        element_prefixes: ElementPrefixes,
        prefixes: ClassPrefixes,
        kind: ClassKind,
        name: String,
    ) -> Result<ClassDef> {
        let body = if self.eat_kw("enumeration") {
            self.expect_sym("(", || "after 'enumeration'".into())?;
            let mut literals = Vec::new();
            if self.is_sym(":") {
                return Err(self.err("the literals of the enumeration ('enumeration(:)' is not supported)"));
            }
            if !self.is_sym(")") {
                loop {
                    let lit = self.ident(|| format!("a literal of enumeration '{name}'"))?;
                    let description = self.string_comment()?;
                    let annotation = self.annotation_opt()?;
                    literals.push(EnumLiteral {
                        name: lit,
                        description,
                        annotation,
                    });
                    if !self.eat_sym(",") {
                        break;
                    }
                }
            }
            self.expect_sym(")", || format!("or ',' after the literals of enumeration '{name}'"))?;
            ClassBody::Enumeration(literals)
        } else {
            if self.is_kw("der") {
                return Err(self.err(format!("the base type of '{name}' ('der' class definitions are not supported)")));
            }
            let causality = if self.eat_kw("input") {
                Causality::Input
            } else if self.eat_kw("output") {
                Causality::Output
            } else {
                Causality::None
            };
            let base = self.name(|| format!("the base type of '{name}' after '='"))?;
            let dims = self.subscripts_opt()?;
            let modification = if self.is_sym("(") { Some(self.class_modification()?) } else { None };
            ClassBody::Short(ShortClass {
                causality,
                base,
                dims,
                modification,
            })
        };
        let description = self.string_comment()?;
        let annotation = self.annotation_opt()?;
        Ok(ClassDef {
            pos,
            element_prefixes,
            prefixes,
            kind,
            name,
            description,
            body,
            annotation,
        })
    }

    /// The sections of a long class definition up to (not including) the name after `end`.
    fn composition(&mut self, class: &str, class_pos: Pos) -> Result<(Vec<Section>, Option<Modification>)> {
        enum Cur {
            Elements {
                protected: bool,
                explicit: bool,
                items: Vec<Element>,
            },
            Equations {
                initial: bool,
                items: Vec<Equation>,
            },
            Algorithm {
                initial: bool,
                items: Vec<Statement>,
            },
        }
        fn flush(sections: &mut Vec<Section>, cur: Cur) {
            match cur {
                Cur::Elements {
                    protected: false,
                    explicit: false,
                    items,
                } if items.is_empty() => {}
                Cur::Elements {
                    protected: false, items, ..
                } => sections.push(Section::Public(items)),
                Cur::Elements {
                    protected: true, items, ..
                } => sections.push(Section::Protected(items)),
                Cur::Equations { initial, items } => sections.push(Section::Equations { initial, equations: items }),
                Cur::Algorithm { initial, items } => sections.push(Section::Algorithm {
                    initial,
                    statements: items,
                }),
            }
        }
        let mut sections = Vec::new();
        let mut annotation: Option<Modification> = None;
        let mut cur = Cur::Elements {
            protected: false,
            explicit: false,
            items: Vec::new(),
        };
        let closing = || format!("'end {class};' closing the class opened at line {}", class_pos.line);
        loop {
            // comments before this token (and those inside the element just read) go here
            let comments = self.take_comments();
            match &mut cur {
                Cur::Elements { items, .. } => items.extend(comments.into_iter().map(Element::Comment)),
                Cur::Equations { items, .. } => items.extend(comments.into_iter().map(|c| Equation {
                    pos: Pos::default(),
                    kind: EquationKind::Comment(c),
                    description: None,
                    annotation: None,
                })),
                Cur::Algorithm { items, .. } => items.extend(comments.into_iter().map(|c| Statement {
                    pos: Pos::default(),
                    kind: StatementKind::Comment(c),
                    description: None,
                    annotation: None,
                })),
            }
            let t = self.peek();
            let initial_section = self.is_kw("initial") && (self.is_kw_at(1, "equation") || self.is_kw_at(1, "algorithm"));
            if t.kind == Kind::Eof || t.kind == Kind::Error {
                return Err(self.err(closing()));
            } else if self.eat_kw("end") {
                flush(&mut sections, cur);
                return Ok((sections, annotation));
            } else if self.is_kw("public") || self.is_kw("protected") {
                let protected = self.bump().text == "protected";
                flush(
                    &mut sections,
                    std::mem::replace(
                        &mut cur,
                        Cur::Elements {
                            protected,
                            explicit: true,
                            items: Vec::new(),
                        },
                    ),
                );
            } else if self.is_kw("equation") || self.is_kw("algorithm") || initial_section {
                let initial = self.eat_kw("initial");
                let next = if self.bump().text == "equation" {
                    Cur::Equations {
                        initial,
                        items: Vec::new(),
                    }
                } else {
                    Cur::Algorithm {
                        initial,
                        items: Vec::new(),
                    }
                };
                flush(&mut sections, std::mem::replace(&mut cur, next));
            } else if self.is_kw("external") {
                return Err(self.err(format!("an element or {} (external functions are not supported)", closing())));
            } else if self.eat_kw("annotation") {
                let m = self.class_modification()?;
                self.expect_sym(";", || format!("after the annotation of class '{class}'"))?;
                match &mut annotation {
                    Some(a) => a.args.extend(m.args),
                    None => annotation = Some(m),
                }
            } else {
                match &mut cur {
                    Cur::Elements { items, .. } => items.push(self.element(class)?),
                    Cur::Equations { items, .. } => items.push(self.equation()?),
                    Cur::Algorithm { items, .. } => items.push(self.statement()?),
                }
            }
        }
    }

    // ---------------------------------------------------------------- elements

    fn element(&mut self, class: &str) -> Result<Element> {
        let pos = self.pos();
        if self.eat_kw("import") {
            return self.import_clause().map(Element::Import);
        }
        if self.eat_kw("extends") {
            let base = self.name(|| "the name of the base class after 'extends'".into())?;
            let modification = if self.is_sym("(") { Some(self.class_modification()?) } else { None };
            let annotation = self.annotation_opt()?;
            self.expect_sym(";", || format!("after 'extends {base}'"))?;
            return Ok(Element::Extends(Extends {
                pos,
                base,
                modification,
                annotation,
            }));
        }
        if self.is_kw("redeclare") {
            return Err(self.err("a declaration ('redeclare' is not supported)"));
        }
        let mut prefixes = ElementPrefixes::default();
        loop {
            let flag = match self.peek().text {
                "final" => &mut prefixes.final_,
                "inner" => &mut prefixes.inner,
                "outer" => &mut prefixes.outer,
                "replaceable" => &mut prefixes.replaceable,
                _ => break,
            };
            if self.peek().kind != Kind::Keyword {
                break;
            }
            *flag = true;
            self.bump();
        }
        if CLASS_START.iter().any(|k| self.is_kw(k)) {
            let c = self.class_definition(pos, prefixes)?;
            self.refuse_constrainedby()?;
            let name = c.name.clone();
            self.expect_sym(";", || format!("after the definition of class '{name}'"))?;
            return Ok(Element::Class(c));
        }
        self.component_clause(pos, prefixes, class).map(Element::Component)
    }

    fn refuse_constrainedby(&self) -> Result<()> {
        if self.is_kw("constrainedby") {
            return Err(self.err("';' ('constrainedby' is not supported)"));
        }
        Ok(())
    }

    fn import_clause(&mut self) -> Result<Import> {
        let what = || "the name of the imported class after 'import'".to_string();
        let kind = if self.peek().kind == Kind::Ident && self.peek_at(1).text == "=" && self.peek_at(1).kind == Kind::Symbol {
            let alias = self.bump().text.to_string();
            self.bump();
            ImportKind::Renamed {
                alias,
                path: self.name(what)?,
            }
        } else {
            let mut parts = vec![self.ident(what)?];
            loop {
                // `A.*` lexes as the element-wise operator `.*`.
                if self.eat_sym(".*") {
                    break ImportKind::Unqualified(Path(parts));
                }
                if !self.eat_sym(".") {
                    break ImportKind::Qualified(Path(parts));
                }
                if self.eat_sym("*") {
                    break ImportKind::Unqualified(Path(parts));
                }
                if self.eat_sym("{") {
                    let mut names = vec![self.ident(|| format!("a name in 'import {}.{{…}}'", parts.join(".")))?];
                    while self.eat_sym(",") {
                        names.push(self.ident(|| format!("a name in 'import {}.{{…}}'", parts.join(".")))?);
                    }
                    self.expect_sym("}", || format!("or ',' in 'import {}.{{…}}'", parts.join(".")))?;
                    break ImportKind::Multiple {
                        package: Path(parts),
                        names,
                    };
                }
                parts.push(self.ident(|| format!("a name, '*' or '{{' after 'import {}.'", parts.join(".")))?);
            }
        };
        let description = self.string_comment()?;
        let annotation = self.annotation_opt()?;
        self.expect_sym(";", || "after the import clause".into())?;
        Ok(Import {
            kind,
            description,
            annotation,
        })
    }

    fn component_clause(&mut self, pos: Pos, element_prefixes: ElementPrefixes, class: &str) -> Result<ComponentClause> {
        let mut flow = FlowPrefix::None;
        let mut variability = Variability::Continuous;
        let mut causality = Causality::None;
        loop {
            let t = self.peek();
            if t.kind != Kind::Keyword {
                break;
            }
            match t.text {
                "flow" => flow = FlowPrefix::Flow,
                "stream" => flow = FlowPrefix::Stream,
                "discrete" => variability = Variability::Discrete,
                "parameter" => variability = Variability::Parameter,
                "constant" => variability = Variability::Constant,
                "input" => causality = Causality::Input,
                "output" => causality = Causality::Output,
                _ => break,
            }
            self.bump();
        }
        let has_prefix = element_prefixes != ElementPrefixes::default()
            || flow != FlowPrefix::None
            || variability != Variability::Continuous
            || causality != Causality::None;
        let type_path = if has_prefix {
            self.name(|| "a type name after the prefixes".into())?
        } else {
            let t = self.peek();
            if t.kind != Kind::Ident && t.text != "." {
                let section_hint = if t.text == "=" || t.text == ":=" {
                    " (equations go after 'equation')"
                } else {
                    ""
                };
                return Err(self.err(format!(
                    "a declaration, a section ('equation', 'protected', …) or 'end {class};'{section_hint}"
                )));
            }
            self.name(|| "a type name".into())?
        };
        let dims = self.subscripts_opt()?;
        let mut components = Vec::new();
        loop {
            let pos = self.pos();
            let name = self.ident(|| format!("a component name after type '{type_path}'"))?;
            let decl_dims = self.subscripts_opt()?;
            let modification = if self.is_sym("(") { Some(self.class_modification()?) } else { None };
            let binding = if self.eat_sym("=") {
                Some(self.expression()?)
            } else if self.is_sym(":=") {
                return Err(self.err(format!(
                    "'=' or ';' after the declaration of '{name}' (':=' bindings are not supported)"
                )));
            } else {
                None
            };
            let condition = if self.eat_kw("if") { Some(self.expression()?) } else { None };
            let description = self.string_comment()?;
            let annotation = self.annotation_opt()?;
            components.push(ComponentDecl {
                pos,
                name,
                dims: decl_dims,
                modification,
                binding,
                condition,
                description,
                annotation,
            });
            if !self.eat_sym(",") {
                break;
            }
        }
        if element_prefixes.replaceable {
            self.refuse_constrainedby()?;
        }
        let last = components.last().map(|c| c.name.clone()).unwrap_or_default();
        self.expect_sym(";", || format!("after the declaration of '{last}'"))?;
        Ok(ComponentClause {
            pos,
            element_prefixes,
            flow,
            variability,
            causality,
            type_path,
            dims,
            components,
        })
    }

    // ---------------------------------------------------------------- modifications and comments

    /// `( argument, … )`
    fn class_modification(&mut self) -> Result<Modification> {
        self.nested(|p| {
            let open = p.peek();
            p.expect_sym("(", || "opening a modification".into())?;
            let mut args = Vec::new();
            if !p.eat_sym(")") {
                loop {
                    args.push(p.argument()?);
                    if p.eat_sym(")") {
                        break;
                    }
                    let last = args.last().map(|a: &Arg| a.name.to_string()).unwrap_or_default();
                    p.expect_sym(",", || {
                        format!(
                            "or ')' after the modification of '{last}' (opened at line {}, column {})",
                            open.line, open.column
                        )
                    })?;
                }
            }
            Ok(Modification { args })
        })
    }

    fn argument(&mut self) -> Result<Arg> {
        if self.is_kw("redeclare") || self.is_kw("replaceable") {
            return Err(self.err(format!("a modification ('{}' in modifications is not supported)", self.peek().text)));
        }
        let (mut each, mut final_) = (false, false);
        loop {
            if self.eat_kw("each") {
                each = true;
            } else if self.eat_kw("final") {
                final_ = true;
            } else {
                break;
            }
        }
        let name = self.name(|| "the name of a modified element".into())?;
        let modification = if self.is_sym("(") { Some(self.class_modification()?) } else { None };
        let value = if self.eat_sym("=") {
            Some(self.expression()?)
        } else if self.is_sym(":=") {
            return Err(self.err(format!("'=' after '{name}' (':=' modifications are not supported)")));
        } else {
            None
        };
        let description = self.string_comment()?;
        Ok(Arg {
            each,
            final_,
            name,
            modification,
            value,
            description,
        })
    }

    /// `"description" [+ "more"]`, if present.
    fn string_comment(&mut self) -> Result<Option<StringLit>> {
        if self.peek().kind != Kind::String {
            return Ok(None);
        }
        let mut raw = String::new();
        loop {
            let t = self.bump();
            raw.push_str(&t.text[1..t.text.len() - 1]);
            if !(self.is_sym("+") && self.peek_at(1).kind == Kind::String) {
                break;
            }
            self.bump();
        }
        Ok(Some(StringLit { raw }))
    }

    /// `annotation(…)`, if present.
    fn annotation_opt(&mut self) -> Result<Option<Modification>> {
        if self.eat_kw("annotation") {
            if !self.is_sym("(") {
                return Err(self.err("'(' after 'annotation'"));
            }
            Ok(Some(self.class_modification()?))
        } else {
            Ok(None)
        }
    }

    // ---------------------------------------------------------------- equations and statements

    fn equation(&mut self) -> Result<Equation> {
        self.nested(|p| {
            let pos = p.pos();
            let kind = if p.eat_kw("if") {
                let mut branches = Vec::new();
                let mut otherwise = Vec::new();
                loop {
                    let cond = p.expression()?;
                    p.expect_kw("then", || "after the condition of the if-equation".into())?;
                    branches.push((cond, p.equations_until(&["elseif", "else", "end"], "if")?));
                    if p.eat_kw("elseif") {
                        continue;
                    }
                    if p.eat_kw("else") {
                        otherwise = p.equations_until(&["end"], "if")?;
                    }
                    break;
                }
                p.expect_end("if")?;
                EquationKind::If { branches, otherwise }
            } else if p.eat_kw("for") {
                let indices = p.for_indices()?;
                p.expect_kw("loop", || "after the indices of the for-equation".into())?;
                let body = p.equations_until(&["end"], "for")?;
                p.expect_end("for")?;
                EquationKind::For { indices, body }
            } else if p.eat_kw("when") {
                let mut branches = Vec::new();
                loop {
                    let cond = p.expression()?;
                    p.expect_kw("then", || "after the condition of the when-equation".into())?;
                    branches.push((cond, p.equations_until(&["elsewhen", "end"], "when")?));
                    if !p.eat_kw("elsewhen") {
                        break;
                    }
                }
                p.expect_end("when")?;
                EquationKind::When { branches }
            } else if p.eat_kw("connect") {
                p.expect_sym("(", || "after 'connect'".into())?;
                let a = p.component_reference()?;
                p.expect_sym(",", || "between the two connectors of 'connect'".into())?;
                let b = p.component_reference()?;
                p.expect_sym(")", || "after the second connector of 'connect'".into())?;
                EquationKind::Connect(a, b)
            } else {
                let lhs = p.simple_expression()?;
                match lhs {
                    Expr::Call(call) if !p.is_sym("=") => EquationKind::Call(call),
                    lhs => {
                        if p.is_sym(":=") {
                            return Err(p.err("'=' in the equation (':=' assigns in algorithm sections only)"));
                        }
                        p.expect_sym("=", || "in the equation".into())?;
                        EquationKind::Eq { lhs, rhs: p.expression()? }
                    }
                }
            };
            let description = p.string_comment()?;
            let annotation = p.annotation_opt()?;
            p.expect_sym(";", || "after the equation".into())?;
            Ok(Equation {
                pos,
                kind,
                description,
                annotation,
            })
        })
    }

    /// Equations up to one of the keywords `stops` (not consumed), inside an `what` construct.
    fn equations_until(&mut self, stops: &[&str], what: &str) -> Result<Vec<Equation>> {
        let mut out = Vec::new();
        while !stops.iter().any(|s| self.is_kw(s)) {
            if matches!(self.peek().kind, Kind::Eof | Kind::Error) {
                return Err(self.err(format!("'end {what};' closing the {what}-equation")));
            }
            out.push(self.equation()?);
        }
        Ok(out)
    }

    fn statements_until(&mut self, stops: &[&str], what: &str) -> Result<Vec<Statement>> {
        let mut out = Vec::new();
        while !stops.iter().any(|s| self.is_kw(s)) {
            if matches!(self.peek().kind, Kind::Eof | Kind::Error) {
                return Err(self.err(format!("'end {what};' closing the {what}-statement")));
            }
            out.push(self.statement()?);
        }
        Ok(out)
    }

    fn expect_end(&mut self, what: &str) -> Result<()> {
        self.expect_kw("end", || format!("closing the {what} block"))?;
        self.expect_kw(what, || format!("after 'end' closing the {what} block"))
    }

    fn for_indices(&mut self) -> Result<Vec<(String, Option<Expr>)>> {
        let mut indices = Vec::new();
        loop {
            let name = self.ident(|| "the name of a loop index after 'for'".into())?;
            let range = if self.eat_kw("in") { Some(self.expression()?) } else { None };
            indices.push((name, range));
            if !self.eat_sym(",") {
                return Ok(indices);
            }
        }
    }

    fn statement(&mut self) -> Result<Statement> {
        self.nested(|p| {
            let pos = p.pos();
            let kind = if p.eat_kw("if") {
                let mut branches = Vec::new();
                let mut otherwise = Vec::new();
                loop {
                    let cond = p.expression()?;
                    p.expect_kw("then", || "after the condition of the if-statement".into())?;
                    branches.push((cond, p.statements_until(&["elseif", "else", "end"], "if")?));
                    if p.eat_kw("elseif") {
                        continue;
                    }
                    if p.eat_kw("else") {
                        otherwise = p.statements_until(&["end"], "if")?;
                    }
                    break;
                }
                p.expect_end("if")?;
                StatementKind::If { branches, otherwise }
            } else if p.eat_kw("for") {
                let indices = p.for_indices()?;
                p.expect_kw("loop", || "after the indices of the for-statement".into())?;
                let body = p.statements_until(&["end"], "for")?;
                p.expect_end("for")?;
                StatementKind::For { indices, body }
            } else if p.eat_kw("while") {
                let condition = p.expression()?;
                p.expect_kw("loop", || "after the condition of the while-statement".into())?;
                let body = p.statements_until(&["end"], "while")?;
                p.expect_end("while")?;
                StatementKind::While { condition, body }
            } else if p.eat_kw("when") {
                let mut branches = Vec::new();
                loop {
                    let cond = p.expression()?;
                    p.expect_kw("then", || "after the condition of the when-statement".into())?;
                    branches.push((cond, p.statements_until(&["elsewhen", "end"], "when")?));
                    if !p.eat_kw("elsewhen") {
                        break;
                    }
                }
                p.expect_end("when")?;
                StatementKind::When { branches }
            } else if p.eat_kw("return") {
                StatementKind::Return
            } else if p.eat_kw("break") {
                StatementKind::Break
            } else if p.is_sym("(") {
                return Err(p.err("a statement (tuple assignments '(a, b) := f(…)' are not supported)"));
            } else {
                if p.peek().kind != Kind::Ident {
                    return Err(
                        p.err("a statement ('x := expr;', a call, 'if', 'for', 'while', 'when') or the end of the algorithm section")
                    );
                }
                let target = p.component_reference()?;
                if p.is_sym("(") {
                    let func = p.function_name(&target)?;
                    StatementKind::Call(p.call_args(func)?)
                } else if p.eat_sym(":=") {
                    StatementKind::Assign {
                        target,
                        value: p.expression()?,
                    }
                } else {
                    let name = ref_text(&target);
                    let hint = if p.is_sym("=") {
                        " (algorithm sections assign with ':=')"
                    } else {
                        ""
                    };
                    return Err(p.err(format!("':=' after '{name}'{hint}")));
                }
            };
            let description = p.string_comment()?;
            let annotation = p.annotation_opt()?;
            p.expect_sym(";", || "after the statement".into())?;
            Ok(Statement {
                pos,
                kind,
                description,
                annotation,
            })
        })
    }

    // ---------------------------------------------------------------- expressions

    /// `expression: simple_expression | if … then … {elseif … then …} else …`
    fn expression(&mut self) -> Result<Expr> {
        self.nested(|p| {
            if p.eat_kw("if") {
                let mut branches = Vec::new();
                loop {
                    let cond = p.expression()?;
                    p.expect_kw("then", || "after the condition of the if-expression".into())?;
                    let value = p.expression()?;
                    branches.push((cond, value));
                    if p.eat_kw("elseif") {
                        continue;
                    }
                    p.expect_kw("else", || {
                        "or 'elseif' in the if-expression (an if-expression needs an else branch)".into()
                    })?;
                    let otherwise = Box::new(p.expression()?);
                    return Ok(Expr::If { branches, otherwise });
                }
            }
            p.simple_expression()
        })
    }

    /// `logical_expression [: logical_expression [: logical_expression]]`
    fn simple_expression(&mut self) -> Result<Expr> {
        let first = self.logical_expression()?;
        if !self.eat_sym(":") {
            return Ok(first);
        }
        let second = self.logical_expression()?;
        if !self.eat_sym(":") {
            return Ok(Expr::Range {
                start: Box::new(first),
                step: None,
                stop: Box::new(second),
            });
        }
        let third = self.logical_expression()?;
        Ok(Expr::Range {
            start: Box::new(first),
            step: Some(Box::new(second)),
            stop: Box::new(third),
        })
    }

    /// A left-associative chain `operand {op operand}`; each operator counts as a nesting level.
    fn chain(&mut self, operand: fn(&mut Self) -> Result<Expr>, op: fn(&Self) -> Option<BinaryOp>, first: Expr) -> Result<Expr> {
        let mut lhs = first;
        let mut levels = 0;
        let r = loop {
            let Some(o) = op(self) else { break Ok(lhs) };
            if let Err(e) = self.enter() {
                break Err(e);
            }
            levels += 1;
            self.bump();
            match operand(self) {
                Ok(rhs) => lhs = Expr::Binary(o, Box::new(lhs), Box::new(rhs)),
                Err(e) => break Err(e),
            }
        };
        self.depth -= levels;
        r
    }

    fn logical_expression(&mut self) -> Result<Expr> {
        let first = self.logical_term()?;
        self.chain(Self::logical_term, |p| p.is_kw("or").then_some(BinaryOp::Or), first)
    }

    fn logical_term(&mut self) -> Result<Expr> {
        let first = self.logical_factor()?;
        self.chain(Self::logical_factor, |p| p.is_kw("and").then_some(BinaryOp::And), first)
    }

    fn logical_factor(&mut self) -> Result<Expr> {
        if self.eat_kw("not") {
            let operand = self.relation()?;
            return Ok(Expr::Unary(UnaryOp::Not, Box::new(operand)));
        }
        self.relation()
    }

    fn relational_op(&self) -> Option<BinaryOp> {
        let t = self.peek();
        if t.kind != Kind::Symbol {
            return None;
        }
        Some(match t.text {
            "<" => BinaryOp::Lt,
            "<=" => BinaryOp::Le,
            ">" => BinaryOp::Gt,
            ">=" => BinaryOp::Ge,
            "==" => BinaryOp::Eq,
            "<>" => BinaryOp::Ne,
            _ => return None,
        })
    }

    fn relation(&mut self) -> Result<Expr> {
        let lhs = self.arithmetic_expression()?;
        let Some(op) = self.relational_op() else { return Ok(lhs) };
        self.bump();
        let rhs = self.arithmetic_expression()?;
        if self.relational_op().is_some() {
            return Err(self.err("an operator other than a comparison (comparisons cannot be chained: use 'and')"));
        }
        Ok(Expr::Binary(op, Box::new(lhs), Box::new(rhs)))
    }

    fn refuse_elementwise(&self) -> Result<()> {
        let t = self.peek();
        if t.kind == Kind::Symbol && matches!(t.text, ".+" | ".-" | ".*" | "./" | ".^") {
            return Err(self.err(format!(
                "an operator other than '{}' (element-wise operators are not supported)",
                t.text
            )));
        }
        Ok(())
    }

    /// `[+|-] term {(+|-) term}`: a sign applies to the first term (`-a*b` is `-(a*b)`).
    fn arithmetic_expression(&mut self) -> Result<Expr> {
        let sign = if self.eat_sym("-") {
            Some(UnaryOp::Neg)
        } else if self.eat_sym("+") {
            Some(UnaryOp::Plus)
        } else {
            None
        };
        let mut first = self.term()?;
        if let Some(op) = sign {
            first = Expr::Unary(op, Box::new(first));
        }
        let add_op = |p: &Self| {
            let t = p.peek();
            match (t.kind, t.text) {
                (Kind::Symbol, "+") => Some(BinaryOp::Add),
                (Kind::Symbol, "-") => Some(BinaryOp::Sub),
                _ => None,
            }
        };
        let e = self.chain(Self::term, add_op, first)?;
        self.refuse_elementwise()?;
        Ok(e)
    }

    fn term(&mut self) -> Result<Expr> {
        let first = self.factor()?;
        let mul_op = |p: &Self| {
            let t = p.peek();
            match (t.kind, t.text) {
                (Kind::Symbol, "*") => Some(BinaryOp::Mul),
                (Kind::Symbol, "/") => Some(BinaryOp::Div),
                _ => None,
            }
        };
        self.chain(Self::factor, mul_op, first)
    }

    /// `primary [^ primary]`: `^` is not associative (`a^b^c` is an error).
    fn factor(&mut self) -> Result<Expr> {
        let base = self.primary()?;
        self.refuse_elementwise()?;
        if !self.eat_sym("^") {
            return Ok(base);
        }
        let exponent = self.primary()?;
        if self.is_sym("^") {
            return Err(self.err("an operator other than a second '^' ('^' is not associative: write '(a^b)^c' or 'a^(b^c)')"));
        }
        self.refuse_elementwise()?;
        Ok(Expr::Binary(BinaryOp::Pow, Box::new(base), Box::new(exponent)))
    }

    fn primary(&mut self) -> Result<Expr> {
        let t = self.peek();
        match t.kind {
            Kind::Number => {
                self.bump();
                let text = if t.text.starts_with('.') {
                    format!("0{}", t.text)
                } else {
                    t.text.to_string()
                };
                // The lexer only produces texts that Rust reads as f64 (digits, '.', exponent).
                let value = text.parse::<f64>().map_err(|_| ParseError {
                    line: t.line,
                    column: t.column,
                    expected: "a number".into(),
                    found: t.describe(),
                })?;
                Ok(Expr::Number(Number { text, value }))
            }
            Kind::String => {
                self.bump();
                Ok(Expr::String(StringLit {
                    raw: t.text[1..t.text.len() - 1].to_string(),
                }))
            }
            Kind::Keyword => match t.text {
                "true" | "false" => {
                    self.bump();
                    Ok(Expr::Bool(t.text == "true"))
                }
                "der" | "initial" | "pure" if self.peek_at(1).text == "(" => {
                    self.bump();
                    self.call_args(Path(vec![t.text.to_string()])).map(Expr::Call)
                }
                "end" if self.in_subscript > 0 => {
                    self.bump();
                    Ok(Expr::End)
                }
                "function" => Err(self.err("an expression (function partial application is not supported)")),
                _ => Err(self.err("an expression")),
            },
            Kind::Ident => {
                let cref = self.component_reference()?;
                if self.is_sym("(") {
                    let func = self.function_name(&cref)?;
                    return self.call_args(func).map(Expr::Call);
                }
                Ok(Expr::Ref(cref))
            }
            Kind::Symbol => match t.text {
                "(" => {
                    self.bump();
                    if self.is_sym(")") {
                        return Err(self.err("an expression inside '()'"));
                    }
                    let e = self.expression()?;
                    if self.is_sym(",") {
                        return Err(self.err("')' (parenthesised lists '(a, b)' are not supported)"));
                    }
                    self.expect_sym(")", || format!("closing the '(' at line {}, column {}", t.line, t.column))?;
                    Ok(e)
                }
                "{" => {
                    self.bump();
                    let mut items = Vec::new();
                    if !self.eat_sym("}") {
                        loop {
                            items.push(self.expression()?);
                            if self.is_kw("for") {
                                return Err(self.err("',' or '}' in the array (array comprehensions '{e for i in r}' are not supported)"));
                            }
                            if self.eat_sym("}") {
                                break;
                            }
                            self.expect_sym(",", || {
                                format!("or '}}' in the array opened at line {}, column {}", t.line, t.column)
                            })?;
                        }
                    }
                    Ok(Expr::Array(items))
                }
                "[" => {
                    self.bump();
                    let mut rows = vec![Vec::new()];
                    loop {
                        let e = self.expression()?;
                        if let Some(row) = rows.last_mut() {
                            row.push(e);
                        }
                        if self.eat_sym("]") {
                            break;
                        }
                        if self.eat_sym(";") {
                            rows.push(Vec::new());
                            continue;
                        }
                        self.expect_sym(",", || {
                            format!("';' or ']' in the matrix opened at line {}, column {}", t.line, t.column)
                        })?;
                    }
                    Ok(Expr::Matrix(rows))
                }
                "-" | "+" => Err(self.err("an operand (a sign after an operator needs parentheses: 'a*(-b)', '2^(-1)')")),
                "." => Err(self.err("an expression (names starting with '.' are not supported)")),
                _ => Err(self.err("an expression")),
            },
            Kind::Eof | Kind::Error => Err(self.err("an expression")),
        }
    }

    /// The path naming a called function (a reference without subscripts).
    fn function_name(&self, cref: &ComponentRef) -> Result<Path> {
        if cref.0.iter().any(|p| !p.subscripts.is_empty()) {
            return Err(self.err(format!(
                "an operator after '{}' (calling an element of an array is not supported)",
                ref_text(cref)
            )));
        }
        Ok(Path(cref.0.iter().map(|p| p.name.clone()).collect()))
    }

    /// `( positional…, name = value… )` of a call to `func`.
    fn call_args(&mut self, func: Path) -> Result<Call> {
        self.nested(|p| {
            p.expect_sym("(", || format!("after '{func}'"))?;
            let mut call = Call {
                func,
                args: Vec::new(),
                named: Vec::new(),
            };
            if p.eat_sym(")") {
                return Ok(call);
            }
            loop {
                let named = p.peek().kind == Kind::Ident && p.peek_at(1).kind == Kind::Symbol && p.peek_at(1).text == "=";
                if named {
                    let name = p.bump().text.to_string();
                    p.bump();
                    call.named.push((name, p.expression()?));
                } else if !call.named.is_empty() {
                    return Err(p.err(format!(
                        "a named argument 'name = value' in the call of '{}' (positional arguments come first)",
                        call.func
                    )));
                } else if p.is_kw("function") {
                    return Err(p.err(format!(
                        "an argument of '{}' (function partial application is not supported)",
                        call.func
                    )));
                } else {
                    call.args.push(p.expression()?);
                }
                if p.is_kw("for") {
                    return Err(p.err(format!(
                        "',' or ')' in the call of '{}' (reductions 'f(e for i in r)' are not supported)",
                        call.func
                    )));
                }
                if p.eat_sym(")") {
                    return Ok(call);
                }
                p.expect_sym(",", || format!("or ')' in the call of '{}'", call.func))?;
            }
        })
    }

    /// `a.b[1].c`
    fn component_reference(&mut self) -> Result<ComponentRef> {
        if self.is_sym(".") {
            return Err(self.err("a component reference (names starting with '.' are not supported)"));
        }
        let mut parts = Vec::new();
        loop {
            let name = self.ident(|| {
                if parts.is_empty() {
                    "a component reference".to_string()
                } else {
                    format!("a name after '{}.'", ref_text(&ComponentRef(parts.clone())))
                }
            })?;
            let subscripts = self.subscripts_opt()?;
            parts.push(RefPart { name, subscripts });
            if !self.eat_sym(".") {
                return Ok(ComponentRef(parts));
            }
        }
    }

    /// `[sub, …]`, if present.
    fn subscripts_opt(&mut self) -> Result<Vec<Subscript>> {
        if !self.is_sym("[") {
            return Ok(Vec::new());
        }
        self.nested(|p| {
            let open = p.bump();
            p.in_subscript += 1;
            let r = (|| {
                let mut subs = Vec::new();
                loop {
                    if p.is_sym(":") && matches!(p.peek_at(1).text, "," | "]") {
                        p.bump();
                        subs.push(Subscript::Colon);
                    } else {
                        subs.push(Subscript::Expr(p.expression()?));
                    }
                    if p.eat_sym("]") {
                        return Ok(subs);
                    }
                    p.expect_sym(",", || {
                        format!("or ']' in the subscripts opened at line {}, column {}", open.line, open.column)
                    })?;
                }
            })();
            p.in_subscript -= 1;
            r
        })
    }
}

/// A component reference as written (for messages).
fn ref_text(cref: &ComponentRef) -> String {
    let mut out = String::new();
    super::printer::write_cref(&mut out, cref);
    out
}
