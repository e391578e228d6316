//! The syntax tree of a Modelica file, for the subset this module reads and writes.
//!
//! Everything needed to write a file back is kept (description strings, annotations as
//! modification trees, the text of numbers and strings, the comments as list items). Source positions
//! ([`Pos`]) are kept for error messages of later steps but compare equal whatever their
//! value, so that `parse(print(x)) == x` holds.

use std::fmt;

/// A source position (line and column, 1-based). Always compares equal to any other position:
/// it locates a node for messages without making two trees with the same content differ.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pos {
    /// Line (1-based; 0 for a node built in code).
    pub line: usize,
    /// Column in characters (1-based; 0 for a node built in code).
    pub column: usize,
}

impl PartialEq for Pos {
    fn eq(&self, _: &Pos) -> bool {
        true
    }
}

/// A whole file: an optional `within` clause and its class definitions.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct StoredDefinition {
    /// `within Name;` (`Some` of an empty path is `within;`, `None` is no clause).
    pub within: Option<Path>,
    /// The top-level classes, in file order.
    pub classes: Vec<ClassDef>,
    /// The comments between the top-level classes, each with the index of the class it comes
    /// before (`classes.len()`: at the end of the file).
    pub comments: Vec<(usize, String)>,
}

/// A dotted name such as `Modelica.Electrical.Analog.Basic.Resistor`.
#[derive(Clone, Debug, PartialEq, Eq, Default, Hash, PartialOrd, Ord)]
pub struct Path(pub Vec<String>);

impl Path {
    /// Splits a dotted name (`"A.B.C"`) into a path (no validation; `""` is the empty path).
    pub fn new(dotted: &str) -> Path {
        if dotted.is_empty() {
            Path(Vec::new())
        } else {
            Path(dotted.split('.').map(str::to_string).collect())
        }
    }

    /// The last segment (`Resistor` of `Modelica…Basic.Resistor`), or `""` for the empty path.
    pub fn last(&self) -> &str {
        self.0.last().map_or("", String::as_str)
    }
}

impl fmt::Display for Path {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0.join("."))
    }
}

/// The restriction (kind) of a class.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClassKind {
    /// `class`
    Class,
    /// `model`
    Model,
    /// `block`
    Block,
    /// `connector` (`expandable connector` when [`ClassPrefixes::expandable`]).
    Connector,
    /// `record`
    Record,
    /// `type`
    Type,
    /// `package`
    Package,
    /// `function`
    Function,
}

impl ClassKind {
    /// The keyword of this kind.
    pub fn keyword(self) -> &'static str {
        match self {
            ClassKind::Class => "class",
            ClassKind::Model => "model",
            ClassKind::Block => "block",
            ClassKind::Connector => "connector",
            ClassKind::Record => "record",
            ClassKind::Type => "type",
            ClassKind::Package => "package",
            ClassKind::Function => "function",
        }
    }
}

/// The prefixes of a class definition (`final` is in [`ElementPrefixes`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ClassPrefixes {
    /// `encapsulated`
    pub encapsulated: bool,
    /// `partial`
    pub partial: bool,
    /// `expandable` (connectors only)
    pub expandable: bool,
}

/// The prefixes of an element of a class: `final`, `inner`, `outer`, `replaceable`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ElementPrefixes {
    /// `final`
    pub final_: bool,
    /// `inner`
    pub inner: bool,
    /// `outer`
    pub outer: bool,
    /// `replaceable` (without a `constrainedby` clause)
    pub replaceable: bool,
}

/// A class definition: `model Name "description" … end Name;` or a short definition
/// `type Name = Real(unit = "V") "description";`.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassDef {
    /// Position of the class's first token.
    pub pos: Pos,
    /// `final`, `inner`, `outer`, `replaceable`.
    pub element_prefixes: ElementPrefixes,
    /// `encapsulated`, `partial`, `expandable`.
    pub prefixes: ClassPrefixes,
    /// `model`, `package`, …
    pub kind: ClassKind,
    /// The class's name.
    pub name: String,
    /// Its description string.
    pub description: Option<StringLit>,
    /// Its body.
    pub body: ClassBody,
    /// The class annotation (for a long definition, written at the end of the class).
    pub annotation: Option<Modification>,
}

/// The body of a class definition.
#[derive(Clone, Debug, PartialEq)]
pub enum ClassBody {
    /// `… elements, sections … end Name`.
    Long(Vec<Section>),
    /// `= [input|output] Type[dims](modification)`.
    Short(ShortClass),
    /// `= enumeration(a "…", b)`.
    Enumeration(Vec<EnumLiteral>),
}

/// The right-hand side of a short class definition `type Voltage = Real(unit = "V");`.
#[derive(Clone, Debug, PartialEq)]
pub struct ShortClass {
    /// `input` / `output` base prefix.
    pub causality: Causality,
    /// The base type.
    pub base: Path,
    /// Array dimensions `[3]`.
    pub dims: Vec<Subscript>,
    /// The modification of the base type.
    pub modification: Option<Modification>,
}

/// One literal of an enumeration type.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumLiteral {
    /// Its name.
    pub name: String,
    /// Its description string.
    pub description: Option<StringLit>,
    /// Its annotation.
    pub annotation: Option<Modification>,
}

/// A section of a long class definition.
#[derive(Clone, Debug, PartialEq)]
pub enum Section {
    /// Public elements (the elements before any section keyword are a first public section).
    Public(Vec<Element>),
    /// `protected` elements.
    Protected(Vec<Element>),
    /// `equation` or `initial equation`.
    Equations {
        /// `initial equation`
        initial: bool,
        /// The equations.
        equations: Vec<Equation>,
    },
    /// `algorithm` or `initial algorithm`.
    Algorithm {
        /// `initial algorithm`
        initial: bool,
        /// The statements.
        statements: Vec<Statement>,
    },
}

/// An element of a class: an import, an extends clause, a nested class or a component clause.
#[derive(Clone, Debug, PartialEq)]
pub enum Element {
    /// `import …;`
    Import(Import),
    /// `extends Base(mods);`
    Extends(Extends),
    /// A nested class definition.
    Class(ClassDef),
    /// A component clause (one or more components of one type).
    Component(ComponentClause),
    /// A comment (`// …` or `/* … */`, as written) between elements; one written inside an
    /// element comes after it.
    Comment(String),
}

/// What an import clause imports.
#[derive(Clone, Debug, PartialEq)]
pub enum ImportKind {
    /// `import A.B;` (the name `B` is visible).
    Qualified(Path),
    /// `import X = A.B;`
    Renamed {
        /// The new name `X`.
        alias: String,
        /// The imported class `A.B`.
        path: Path,
    },
    /// `import A.*;`
    Unqualified(Path),
    /// `import A.{B, C};`
    Multiple {
        /// The package `A`.
        package: Path,
        /// The names `B`, `C`.
        names: Vec<String>,
    },
}

/// An import clause.
#[derive(Clone, Debug, PartialEq)]
pub struct Import {
    /// What it imports.
    pub kind: ImportKind,
    /// Its description string.
    pub description: Option<StringLit>,
    /// Its annotation.
    pub annotation: Option<Modification>,
}

/// An extends clause `extends Base(mods) annotation(…);`.
#[derive(Clone, Debug, PartialEq)]
pub struct Extends {
    /// Position of `extends`.
    pub pos: Pos,
    /// The base class.
    pub base: Path,
    /// Its modification.
    pub modification: Option<Modification>,
    /// Its annotation.
    pub annotation: Option<Modification>,
}

/// `flow` / `stream` prefix.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FlowPrefix {
    /// Neither.
    #[default]
    None,
    /// `flow`
    Flow,
    /// `stream`
    Stream,
}

/// Variability prefix.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Variability {
    /// No prefix.
    #[default]
    Continuous,
    /// `discrete`
    Discrete,
    /// `parameter`
    Parameter,
    /// `constant`
    Constant,
}

/// Causality prefix.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Causality {
    /// No prefix.
    #[default]
    None,
    /// `input`
    Input,
    /// `output`
    Output,
}

/// A component clause: prefixes, a type and one or more declarations, `parameter Real a, b;`.
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentClause {
    /// Position of the clause's first token.
    pub pos: Pos,
    /// `final`, `inner`, `outer`, `replaceable`.
    pub element_prefixes: ElementPrefixes,
    /// `flow` / `stream`.
    pub flow: FlowPrefix,
    /// `discrete` / `parameter` / `constant`.
    pub variability: Variability,
    /// `input` / `output`.
    pub causality: Causality,
    /// The type, e.g. `Modelica.Mechanics.Rotational.Components.Inertia` or `Real`.
    pub type_path: Path,
    /// Array dimensions after the type (`Real[3] x`).
    pub dims: Vec<Subscript>,
    /// The declared components.
    pub components: Vec<ComponentDecl>,
}

/// One declared component: `name[dims](modification) = binding "description" annotation(…)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentDecl {
    /// Position of the name.
    pub pos: Pos,
    /// The component's name.
    pub name: String,
    /// Array dimensions after the name (`Real x[3]`).
    pub dims: Vec<Subscript>,
    /// Its modification `(J = 2.5e-5, phi(start = 0))`.
    pub modification: Option<Modification>,
    /// Its binding `= expr`.
    pub binding: Option<Expr>,
    /// The condition of a conditional component `… if useSupport` (MLS §4.4.5): the
    /// component exists only when it is true.
    pub condition: Option<Expr>,
    /// Its description string.
    pub description: Option<StringLit>,
    /// Its annotation (e.g. `Placement(…)`).
    pub annotation: Option<Modification>,
}

/// A class modification: the parenthesised argument list `(J = 2.5e-5, phi(start = 0))`.
/// Annotations are modifications too: `annotation(Placement(transformation(…)))`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Modification {
    /// The arguments, in order.
    pub args: Vec<Arg>,
}

impl Modification {
    /// The first argument named `name` (a dotted name compares whole: `"phi.start"`).
    pub fn get(&self, name: &str) -> Option<&Arg> {
        self.args
            .iter()
            .find(|a| a.name.0.len() == name.split('.').count() && a.name.to_string() == name)
    }

    /// The argument reached through nested modifications, e.g. `["Placement", "transformation", "extent"]`.
    pub fn find(&self, names: &[&str]) -> Option<&Arg> {
        let (first, rest) = names.split_first()?;
        let arg = self.get(first)?;
        if rest.is_empty() {
            Some(arg)
        } else {
            arg.modification.as_ref()?.find(rest)
        }
    }

    /// The value `= expr` of [`find`](Self::find)`(names)`.
    pub fn value(&self, names: &[&str]) -> Option<&Expr> {
        self.find(names)?.value.as_ref()
    }
}

/// One argument of a modification: `[each] [final] name[(modification)] [= value] ["description"]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    /// `each`
    pub each: bool,
    /// `final`
    pub final_: bool,
    /// The modified element (a dotted name: `phi.start` is allowed).
    pub name: Path,
    /// A nested modification `phi(start = 0)`.
    pub modification: Option<Modification>,
    /// The value `= expr`.
    pub value: Option<Expr>,
    /// A description string after the argument.
    pub description: Option<StringLit>,
}

impl Arg {
    /// An argument `name = value`.
    pub fn value(name: &str, value: Expr) -> Arg {
        Arg {
            each: false,
            final_: false,
            name: Path::new(name),
            modification: None,
            value: Some(value),
            description: None,
        }
    }

    /// An argument `name(args)`.
    pub fn nested(name: &str, args: Vec<Arg>) -> Arg {
        Arg {
            each: false,
            final_: false,
            name: Path::new(name),
            modification: Some(Modification { args }),
            value: None,
            description: None,
        }
    }
}

/// A string literal as written, without its quotes and with its escapes (`\"`, `\\`, `\n`…):
/// kept as written so that a file is written back as it was read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StringLit {
    /// The text between the quotes, escapes included.
    pub raw: String,
}

impl StringLit {
    /// A literal whose value is `value` (quotes and backslashes are escaped).
    pub fn new(value: &str) -> StringLit {
        let mut raw = String::with_capacity(value.len());
        for c in value.chars() {
            match c {
                '"' => raw.push_str("\\\""),
                '\\' => raw.push_str("\\\\"),
                c => raw.push(c),
            }
        }
        StringLit { raw }
    }

    /// The value of the literal: escapes resolved (`\n` is a line break; unknown escapes keep
    /// the escaped character).
    pub fn value(&self) -> String {
        let mut out = String::with_capacity(self.raw.len());
        let mut chars = self.raw.chars();
        while let Some(c) = chars.next() {
            if c != '\\' {
                out.push(c);
                continue;
            }
            match chars.next() {
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                Some('r') => out.push('\r'),
                Some('a') => out.push('\u{7}'),
                Some('b') => out.push('\u{8}'),
                Some('f') => out.push('\u{c}'),
                Some('v') => out.push('\u{b}'),
                Some(other) => out.push(other),
                None => {}
            }
        }
        out
    }
}

/// A number literal: its text as written (`1`, `2.5e-5`, `1E3`; `.5` is read as `0.5`) and
/// its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    /// The literal's text.
    pub text: String,
    /// Its value.
    pub value: f64,
}

/// An array subscript or dimension: an expression or `:`.
#[derive(Clone, Debug, PartialEq)]
pub enum Subscript {
    /// `:`
    Colon,
    /// An expression.
    Expr(Expr),
}

/// One part of a component reference: a name and its subscripts (`b[1]` of `a.b[1].c`).
#[derive(Clone, Debug, PartialEq)]
pub struct RefPart {
    /// The name.
    pub name: String,
    /// Its subscripts.
    pub subscripts: Vec<Subscript>,
}

/// A component reference `a.b[1].c`.
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentRef(pub Vec<RefPart>);

impl ComponentRef {
    /// A reference without subscripts from a dotted name (`"inertia.flange_a"`).
    pub fn new(dotted: &str) -> ComponentRef {
        ComponentRef(
            dotted
                .split('.')
                .map(|n| RefPart {
                    name: n.to_string(),
                    subscripts: Vec::new(),
                })
                .collect(),
        )
    }

    /// The dotted name without subscripts, or `None` if a part has subscripts.
    pub fn as_name(&self) -> Option<String> {
        if self.0.iter().any(|p| !p.subscripts.is_empty()) {
            return None;
        }
        Some(self.0.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join("."))
    }
}

/// A function call `f(positional…, name = value…)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    /// The function's name (`der`, `atan`, `Modelica.Math.sin`, `Line`).
    pub func: Path,
    /// Positional arguments.
    pub args: Vec<Expr>,
    /// Named arguments, after the positional ones.
    pub named: Vec<(String, Expr)>,
}

/// A unary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-x`
    Neg,
    /// `+x`
    Plus,
    /// `not x`
    Not,
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    /// `or`
    Or,
    /// `and`
    And,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `<>`
    Ne,
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

impl BinaryOp {
    /// The operator's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Or => "or",
            BinaryOp::And => "and",
            BinaryOp::Lt => "<",
            BinaryOp::Le => "<=",
            BinaryOp::Gt => ">",
            BinaryOp::Ge => ">=",
            BinaryOp::Eq => "==",
            BinaryOp::Ne => "<>",
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Pow => "^",
        }
    }
}

/// An expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A number literal.
    Number(Number),
    /// A string literal.
    String(StringLit),
    /// `true` / `false`.
    Bool(bool),
    /// A component reference `a.b[1].c` (also `Modelica.Constants.pi`).
    Ref(ComponentRef),
    /// A function call (also `der(x)` and annotation records such as `Line(points = …)`).
    Call(Call),
    /// An array constructor `{a, b, c}`.
    Array(Vec<Expr>),
    /// A matrix constructor `[a, b; c, d]` (rows).
    Matrix(Vec<Vec<Expr>>),
    /// A unary operation.
    Unary(UnaryOp, Box<Expr>),
    /// A binary operation.
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    /// `if c1 then e1 elseif c2 then e2 else e3`.
    If {
        /// The `(condition, value)` branches.
        branches: Vec<(Expr, Expr)>,
        /// The `else` value.
        otherwise: Box<Expr>,
    },
    /// A range `start:stop` or `start:step:stop`.
    Range {
        /// First value.
        start: Box<Expr>,
        /// Step, if given.
        step: Option<Box<Expr>>,
        /// Last value.
        stop: Box<Expr>,
    },
    /// `end` inside a subscript.
    End,
}

impl Expr {
    /// A number literal for `value` (shortest text that reads back exactly; a negative value
    /// becomes a unary minus). `value` should be finite: a non-finite value is written as a
    /// division by zero would be (`1/0`) rather than as invalid text.
    pub fn number(value: f64) -> Expr {
        if !value.is_finite() {
            let n = if value.is_nan() { 0.0 } else { value.signum() };
            return Expr::Binary(BinaryOp::Div, Box::new(Expr::number(n)), Box::new(Expr::integer(0)));
        }
        let mut buf = ryu::Buffer::new();
        let text = buf.format_finite(value.abs());
        let text = text.strip_suffix(".0").unwrap_or(text).to_string();
        let lit = Expr::Number(Number { value: value.abs(), text });
        if value.is_sign_negative() && value != 0.0 {
            Expr::Unary(UnaryOp::Neg, Box::new(lit))
        } else {
            lit
        }
    }

    /// An integer literal (a negative value becomes a unary minus).
    pub fn integer(value: i64) -> Expr {
        let lit = Expr::Number(Number {
            text: value.unsigned_abs().to_string(),
            value: value.unsigned_abs() as f64,
        });
        if value < 0 {
            Expr::Unary(UnaryOp::Neg, Box::new(lit))
        } else {
            lit
        }
    }

    /// A reference to the dotted name `dotted`.
    pub fn reference(dotted: &str) -> Expr {
        Expr::Ref(ComponentRef::new(dotted))
    }

    /// A string literal with value `value`.
    pub fn string(value: &str) -> Expr {
        Expr::String(StringLit::new(value))
    }
}

/// An equation with its description string and annotation.
#[derive(Clone, Debug, PartialEq)]
pub struct Equation {
    /// Position of the equation's first token.
    pub pos: Pos,
    /// The equation.
    pub kind: EquationKind,
    /// Its description string.
    pub description: Option<StringLit>,
    /// Its annotation (`Line(…)` for a connect equation).
    pub annotation: Option<Modification>,
}

/// The kinds of equation.
#[derive(Clone, Debug, PartialEq)]
pub enum EquationKind {
    /// `lhs = rhs`
    Eq {
        /// Left-hand side.
        lhs: Expr,
        /// Right-hand side.
        rhs: Expr,
    },
    /// `connect(a, b)`
    Connect(ComponentRef, ComponentRef),
    /// A comment between equations (as written; one inside an equation comes after it).
    Comment(String),
    /// `if c then … elseif … else … end if`
    If {
        /// `(condition, equations)` branches.
        branches: Vec<(Expr, Vec<Equation>)>,
        /// `else` equations.
        otherwise: Vec<Equation>,
    },
    /// `for i in 1:n loop … end for`
    For {
        /// The loop indices `(name, range)` (`for i loop` has no range).
        indices: Vec<(String, Option<Expr>)>,
        /// The body.
        body: Vec<Equation>,
    },
    /// `when c then … elsewhen … end when`
    When {
        /// `(condition, equations)` branches.
        branches: Vec<(Expr, Vec<Equation>)>,
    },
    /// A call `assert(…)`, `terminate(…)`.
    Call(Call),
}

/// An algorithm statement with its description string and annotation.
#[derive(Clone, Debug, PartialEq)]
pub struct Statement {
    /// Position of the statement's first token.
    pub pos: Pos,
    /// The statement.
    pub kind: StatementKind,
    /// Its description string.
    pub description: Option<StringLit>,
    /// Its annotation.
    pub annotation: Option<Modification>,
}

/// The kinds of algorithm statement.
#[derive(Clone, Debug, PartialEq)]
pub enum StatementKind {
    /// A comment between statements (as written; one inside a statement comes after it).
    Comment(String),
    /// `target := value`
    Assign {
        /// Assigned variable.
        target: ComponentRef,
        /// Assigned value.
        value: Expr,
    },
    /// A call `f(…)`.
    Call(Call),
    /// `if … then … elseif … else … end if`
    If {
        /// `(condition, statements)` branches.
        branches: Vec<(Expr, Vec<Statement>)>,
        /// `else` statements.
        otherwise: Vec<Statement>,
    },
    /// `for i in r loop … end for`
    For {
        /// The loop indices `(name, range)`.
        indices: Vec<(String, Option<Expr>)>,
        /// The body.
        body: Vec<Statement>,
    },
    /// `while c loop … end while`
    While {
        /// The condition.
        condition: Expr,
        /// The body.
        body: Vec<Statement>,
    },
    /// `when c then … elsewhen … end when`
    When {
        /// `(condition, statements)` branches.
        branches: Vec<(Expr, Vec<Statement>)>,
    },
    /// `return`
    Return,
    /// `break`
    Break,
}
