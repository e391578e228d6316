//! The printer: a syntax tree back to canonical, readable Modelica text.
//!
//! Two-space indentation; one declaration, equation or statement per line; section keywords
//! (`equation`, `protected`, …) at the indentation of their class; the annotation of a single
//! declaration or of an equation after it, its arguments one per line (as OMEdit writes them);
//! the class annotation last, before `end`. Expressions get the parentheses their tree needs
//! and no others, so that `parse(print(x)) == x`.

use super::ast::*;
use std::fmt::Write;

/// Writes `def` as Modelica source text.
pub fn print(def: &StoredDefinition) -> String {
    let mut out = String::new();
    if let Some(within) = &def.within {
        if within.0.is_empty() {
            out.push_str("within;\n");
        } else {
            let _ = writeln!(out, "within {within};");
        }
    }
    for (i, class) in def.classes.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        for (_, c) in def.comments.iter().filter(|(k, _)| *k == i) {
            write_source_comment(&mut out, c, 0);
        }
        write_class(&mut out, class, 0);
        out.push_str(";\n");
    }
    for (_, c) in def.comments.iter().filter(|(k, _)| *k >= def.classes.len()) {
        write_source_comment(&mut out, c, 0);
    }
    out
}

/// Writes an expression on one line (as it would appear in a file).
pub fn print_expr(e: &Expr) -> String {
    let mut out = String::new();
    write_expr(&mut out, e, 0);
    out
}

/// Writes a modification `(a = 1, b(c = 2))` on one line.
pub fn print_modification(m: &Modification) -> String {
    let mut out = String::new();
    write_modification(&mut out, m);
    out
}

fn indent(out: &mut String, n: usize) {
    for _ in 0..n {
        out.push(' ');
    }
}

fn write_element_prefixes(out: &mut String, p: &ElementPrefixes) {
    for (on, kw) in [
        (p.final_, "final "),
        (p.inner, "inner "),
        (p.outer, "outer "),
        (p.replaceable, "replaceable "),
    ] {
        if on {
            out.push_str(kw);
        }
    }
}

/// Writes a class definition at indentation `ind`, without its final `;`.
fn write_class(out: &mut String, c: &ClassDef, ind: usize) {
    indent(out, ind);
    write_element_prefixes(out, &c.element_prefixes);
    for (on, kw) in [
        (c.prefixes.encapsulated, "encapsulated "),
        (c.prefixes.partial, "partial "),
        (c.prefixes.expandable, "expandable "),
    ] {
        if on {
            out.push_str(kw);
        }
    }
    out.push_str(c.kind.keyword());
    out.push(' ');
    out.push_str(&c.name);
    match &c.body {
        ClassBody::Long(sections) => {
            write_description(out, &c.description);
            out.push('\n');
            for (i, section) in sections.iter().enumerate() {
                write_section(out, section, i == 0, ind);
            }
            if let Some(a) = &c.annotation {
                indent(out, ind + 2);
                write_annotation(out, a, ind + 2, true);
                out.push_str(";\n");
            }
            indent(out, ind);
            out.push_str("end ");
            out.push_str(&c.name);
        }
        ClassBody::Short(s) => {
            out.push_str(" = ");
            match s.causality {
                Causality::None => {}
                Causality::Input => out.push_str("input "),
                Causality::Output => out.push_str("output "),
            }
            let _ = write!(out, "{}", s.base);
            write_subscripts(out, &s.dims);
            if let Some(m) = &s.modification {
                write_modification(out, m);
            }
            write_comment(out, &c.description, &c.annotation, ind, true);
        }
        ClassBody::Enumeration(literals) => {
            out.push_str(" = enumeration(");
            for (i, l) in literals.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                out.push_str(&l.name);
                write_comment(out, &l.description, &l.annotation, ind, false);
            }
            out.push(')');
            write_comment(out, &c.description, &c.annotation, ind, true);
        }
    }
}

fn write_section(out: &mut String, section: &Section, first: bool, ind: usize) {
    let keyword = |out: &mut String, kw: &str| {
        indent(out, ind);
        out.push_str(kw);
        out.push('\n');
    };
    match section {
        Section::Public(elements) | Section::Protected(elements) => {
            if let Section::Protected(_) = section {
                keyword(out, "protected");
            } else if !first || elements.is_empty() {
                keyword(out, "public");
            }
            for (i, e) in elements.iter().enumerate() {
                let is_class = matches!(e, Element::Class(_));
                if is_class && i > 0 {
                    out.push('\n');
                }
                write_element(out, e, ind + 2);
                if is_class && i + 1 < elements.len() && !matches!(elements[i + 1], Element::Class(_)) {
                    out.push('\n');
                }
            }
        }
        Section::Equations { initial, equations } => {
            keyword(out, if *initial { "initial equation" } else { "equation" });
            for e in equations {
                write_equation(out, e, ind + 2);
            }
        }
        Section::Algorithm { initial, statements } => {
            keyword(out, if *initial { "initial algorithm" } else { "algorithm" });
            for s in statements {
                write_statement(out, s, ind + 2);
            }
        }
    }
}

fn write_element(out: &mut String, e: &Element, ind: usize) {
    match e {
        Element::Import(i) => {
            indent(out, ind);
            out.push_str("import ");
            match &i.kind {
                ImportKind::Qualified(p) => {
                    let _ = write!(out, "{p}");
                }
                ImportKind::Renamed { alias, path } => {
                    let _ = write!(out, "{alias} = {path}");
                }
                ImportKind::Unqualified(p) => {
                    let _ = write!(out, "{p}.*");
                }
                ImportKind::Multiple { package, names } => {
                    let _ = write!(out, "{package}.{{{}}}", names.join(", "));
                }
            }
            write_comment(out, &i.description, &i.annotation, ind, true);
            out.push_str(";\n");
        }
        Element::Extends(x) => {
            indent(out, ind);
            let _ = write!(out, "extends {}", x.base);
            if let Some(m) = &x.modification {
                write_modification(out, m);
            }
            write_comment(out, &None, &x.annotation, ind, true);
            out.push_str(";\n");
        }
        Element::Class(c) => {
            write_class(out, c, ind);
            out.push_str(";\n");
        }
        Element::Comment(c) => write_source_comment(out, c, ind),
        Element::Component(c) => {
            indent(out, ind);
            write_element_prefixes(out, &c.element_prefixes);
            match c.flow {
                FlowPrefix::None => {}
                FlowPrefix::Flow => out.push_str("flow "),
                FlowPrefix::Stream => out.push_str("stream "),
            }
            match c.variability {
                Variability::Continuous => {}
                Variability::Discrete => out.push_str("discrete "),
                Variability::Parameter => out.push_str("parameter "),
                Variability::Constant => out.push_str("constant "),
            }
            match c.causality {
                Causality::None => {}
                Causality::Input => out.push_str("input "),
                Causality::Output => out.push_str("output "),
            }
            let _ = write!(out, "{}", c.type_path);
            write_subscripts(out, &c.dims);
            let multiline = c.components.len() == 1;
            for (i, d) in c.components.iter().enumerate() {
                out.push_str(if i == 0 { " " } else { ", " });
                out.push_str(&d.name);
                write_subscripts(out, &d.dims);
                if let Some(m) = &d.modification {
                    write_modification(out, m);
                }
                if let Some(b) = &d.binding {
                    out.push_str(" = ");
                    write_expr(out, b, 0);
                }
                if let Some(c) = &d.condition {
                    out.push_str(" if ");
                    write_expr(out, c, 0);
                }
                write_comment(out, &d.description, &d.annotation, ind, multiline);
            }
            out.push_str(";\n");
        }
    }
}

fn write_description(out: &mut String, d: &Option<StringLit>) {
    if let Some(d) = d {
        out.push_str(" \"");
        out.push_str(&d.raw);
        out.push('"');
    }
}

/// ` "description" annotation(…)` after a declaration at indentation `ind`.
fn write_comment(out: &mut String, d: &Option<StringLit>, a: &Option<Modification>, ind: usize, multiline: bool) {
    write_description(out, d);
    if let Some(a) = a {
        out.push(' ');
        write_annotation(out, a, ind, multiline);
    }
}

/// `annotation(…)`; `multiline` puts each argument on its own line, indented under `ind`.
fn write_annotation(out: &mut String, a: &Modification, ind: usize, multiline: bool) {
    if !multiline || a.args.is_empty() {
        out.push_str("annotation");
        write_modification(out, a);
        return;
    }
    out.push_str("annotation(");
    for (i, arg) in a.args.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push('\n');
        indent(out, ind + 2);
        write_arg(out, arg);
    }
    out.push(')');
}

fn write_modification(out: &mut String, m: &Modification) {
    out.push('(');
    for (i, arg) in m.args.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        write_arg(out, arg);
    }
    out.push(')');
}

fn write_arg(out: &mut String, arg: &Arg) {
    if arg.each {
        out.push_str("each ");
    }
    if arg.final_ {
        out.push_str("final ");
    }
    let _ = write!(out, "{}", arg.name);
    if let Some(m) = &arg.modification {
        write_modification(out, m);
    }
    if let Some(v) = &arg.value {
        out.push_str(" = ");
        write_expr(out, v, 0);
    }
    write_description(out, &arg.description);
}

fn write_equations(out: &mut String, eqs: &[Equation], ind: usize) {
    for e in eqs {
        write_equation(out, e, ind);
    }
}

/// A comment as written, on its own line(s).
fn write_source_comment(out: &mut String, c: &str, ind: usize) {
    indent(out, ind);
    out.push_str(c);
    out.push('\n');
}

fn write_equation(out: &mut String, e: &Equation, ind: usize) {
    if let EquationKind::Comment(c) = &e.kind {
        write_source_comment(out, c, ind);
        return;
    }
    indent(out, ind);
    match &e.kind {
        EquationKind::Comment(_) => {}
        EquationKind::Eq { lhs, rhs } => {
            write_expr(out, lhs, 1);
            out.push_str(" = ");
            write_expr(out, rhs, 0);
        }
        EquationKind::Connect(a, b) => {
            out.push_str("connect(");
            write_cref(out, a);
            out.push_str(", ");
            write_cref(out, b);
            out.push(')');
        }
        EquationKind::If { branches, otherwise } => {
            for (i, (cond, body)) in branches.iter().enumerate() {
                if i > 0 {
                    indent(out, ind);
                }
                out.push_str(if i == 0 { "if " } else { "elseif " });
                write_expr(out, cond, 0);
                out.push_str(" then\n");
                write_equations(out, body, ind + 2);
            }
            if !otherwise.is_empty() {
                indent(out, ind);
                out.push_str("else\n");
                write_equations(out, otherwise, ind + 2);
            }
            indent(out, ind);
            out.push_str("end if");
        }
        EquationKind::For { indices, body } => {
            write_for_indices(out, indices);
            write_equations(out, body, ind + 2);
            indent(out, ind);
            out.push_str("end for");
        }
        EquationKind::When { branches } => {
            for (i, (cond, body)) in branches.iter().enumerate() {
                if i > 0 {
                    indent(out, ind);
                }
                out.push_str(if i == 0 { "when " } else { "elsewhen " });
                write_expr(out, cond, 0);
                out.push_str(" then\n");
                write_equations(out, body, ind + 2);
            }
            indent(out, ind);
            out.push_str("end when");
        }
        EquationKind::Call(c) => write_call(out, c),
    }
    write_comment(out, &e.description, &e.annotation, ind, true);
    out.push_str(";\n");
}

fn write_for_indices(out: &mut String, indices: &[(String, Option<Expr>)]) {
    out.push_str("for ");
    for (i, (name, range)) in indices.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        out.push_str(name);
        if let Some(r) = range {
            out.push_str(" in ");
            write_expr(out, r, 0);
        }
    }
    out.push_str(" loop\n");
}

fn write_statements(out: &mut String, stmts: &[Statement], ind: usize) {
    for s in stmts {
        write_statement(out, s, ind);
    }
}

fn write_statement(out: &mut String, s: &Statement, ind: usize) {
    if let StatementKind::Comment(c) = &s.kind {
        write_source_comment(out, c, ind);
        return;
    }
    indent(out, ind);
    match &s.kind {
        StatementKind::Comment(_) => {}
        StatementKind::Assign { target, value } => {
            write_cref(out, target);
            out.push_str(" := ");
            write_expr(out, value, 0);
        }
        StatementKind::Call(c) => write_call(out, c),
        StatementKind::If { branches, otherwise } => {
            for (i, (cond, body)) in branches.iter().enumerate() {
                if i > 0 {
                    indent(out, ind);
                }
                out.push_str(if i == 0 { "if " } else { "elseif " });
                write_expr(out, cond, 0);
                out.push_str(" then\n");
                write_statements(out, body, ind + 2);
            }
            if !otherwise.is_empty() {
                indent(out, ind);
                out.push_str("else\n");
                write_statements(out, otherwise, ind + 2);
            }
            indent(out, ind);
            out.push_str("end if");
        }
        StatementKind::For { indices, body } => {
            write_for_indices(out, indices);
            write_statements(out, body, ind + 2);
            indent(out, ind);
            out.push_str("end for");
        }
        StatementKind::While { condition, body } => {
            out.push_str("while ");
            write_expr(out, condition, 0);
            out.push_str(" loop\n");
            write_statements(out, body, ind + 2);
            indent(out, ind);
            out.push_str("end while");
        }
        StatementKind::When { branches } => {
            for (i, (cond, body)) in branches.iter().enumerate() {
                if i > 0 {
                    indent(out, ind);
                }
                out.push_str(if i == 0 { "when " } else { "elsewhen " });
                write_expr(out, cond, 0);
                out.push_str(" then\n");
                write_statements(out, body, ind + 2);
            }
            indent(out, ind);
            out.push_str("end when");
        }
        StatementKind::Return => out.push_str("return"),
        StatementKind::Break => out.push_str("break"),
    }
    write_comment(out, &s.description, &s.annotation, ind, true);
    out.push_str(";\n");
}

/// Writes a component reference `a.b[1].c`.
pub(crate) fn write_cref(out: &mut String, c: &ComponentRef) {
    for (i, part) in c.0.iter().enumerate() {
        if i > 0 {
            out.push('.');
        }
        out.push_str(&part.name);
        write_subscripts(out, &part.subscripts);
    }
}

fn write_subscripts(out: &mut String, subs: &[Subscript]) {
    if subs.is_empty() {
        return;
    }
    out.push('[');
    for (i, s) in subs.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        match s {
            Subscript::Colon => out.push(':'),
            Subscript::Expr(e) => write_expr(out, e, 0),
        }
    }
    out.push(']');
}

fn write_call(out: &mut String, c: &Call) {
    let _ = write!(out, "{}", c.func);
    out.push('(');
    let mut first = true;
    for a in &c.args {
        if !first {
            out.push_str(", ");
        }
        first = false;
        write_expr(out, a, 0);
    }
    for (name, v) in &c.named {
        if !first {
            out.push_str(", ");
        }
        first = false;
        out.push_str(name);
        out.push_str(" = ");
        write_expr(out, v, 0);
    }
    out.push(')');
}

// Precedence levels, lowest first, following the grammar's layering of expressions.
const P_IF: u8 = 0;
const P_RANGE: u8 = 1;
const P_OR: u8 = 2;
const P_AND: u8 = 3;
const P_NOT: u8 = 4;
const P_REL: u8 = 5;
const P_ADD: u8 = 6;
const P_MUL: u8 = 7;
const P_POW: u8 = 8;
const P_PRIMARY: u8 = 9;

fn precedence(e: &Expr) -> u8 {
    match e {
        Expr::If { .. } => P_IF,
        Expr::Range { .. } => P_RANGE,
        Expr::Unary(UnaryOp::Not, _) => P_NOT,
        Expr::Unary(_, _) => P_ADD,
        Expr::Binary(op, _, _) => match op {
            BinaryOp::Or => P_OR,
            BinaryOp::And => P_AND,
            BinaryOp::Lt | BinaryOp::Le | BinaryOp::Gt | BinaryOp::Ge | BinaryOp::Eq | BinaryOp::Ne => P_REL,
            BinaryOp::Add | BinaryOp::Sub => P_ADD,
            BinaryOp::Mul | BinaryOp::Div => P_MUL,
            BinaryOp::Pow => P_POW,
        },
        _ => P_PRIMARY,
    }
}

/// Writes `e`, in parentheses if its precedence is below `min`.
fn write_expr(out: &mut String, e: &Expr, min: u8) {
    let p = precedence(e);
    if p < min {
        out.push('(');
        write_expr(out, e, 0);
        out.push(')');
        return;
    }
    match e {
        Expr::Number(n) => out.push_str(&n.text),
        Expr::String(s) => {
            out.push('"');
            out.push_str(&s.raw);
            out.push('"');
        }
        Expr::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Expr::Ref(c) => write_cref(out, c),
        Expr::Call(c) => write_call(out, c),
        Expr::Array(items) => {
            out.push('{');
            for (i, x) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_expr(out, x, 0);
            }
            out.push('}');
        }
        Expr::Matrix(rows) => {
            out.push('[');
            for (r, row) in rows.iter().enumerate() {
                if r > 0 {
                    out.push_str("; ");
                }
                for (i, x) in row.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    write_expr(out, x, 0);
                }
            }
            out.push(']');
        }
        Expr::Unary(op, x) => {
            match op {
                UnaryOp::Neg => out.push('-'),
                UnaryOp::Plus => out.push('+'),
                UnaryOp::Not => out.push_str("not "),
            }
            write_expr(out, x, if *op == UnaryOp::Not { P_REL } else { P_MUL });
        }
        Expr::Binary(op, l, r) => {
            let (lmin, rmin) = match p {
                P_REL => (P_ADD, P_ADD),
                P_POW => (P_PRIMARY, P_PRIMARY),
                _ => (p, p + 1),
            };
            write_expr(out, l, lmin);
            match op {
                BinaryOp::Mul | BinaryOp::Div | BinaryOp::Pow => out.push_str(op.symbol()),
                _ => {
                    out.push(' ');
                    out.push_str(op.symbol());
                    out.push(' ');
                }
            }
            write_expr(out, r, rmin);
        }
        Expr::If { branches, otherwise } => {
            for (i, (c, v)) in branches.iter().enumerate() {
                out.push_str(if i == 0 { "if " } else { " elseif " });
                write_expr(out, c, 0);
                out.push_str(" then ");
                write_expr(out, v, 0);
            }
            out.push_str(" else ");
            write_expr(out, otherwise, 0);
        }
        Expr::Range { start, step, stop } => {
            write_expr(out, start, P_OR);
            if let Some(s) = step {
                out.push(':');
                write_expr(out, s, P_OR);
            }
            out.push(':');
            write_expr(out, stop, P_OR);
        }
        Expr::End => out.push_str("end"),
    }
}

impl std::fmt::Display for ComponentRef {
    /// The reference as Modelica writes it (`motor.flange_b`, `a[1].p`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&print_expr(&Expr::Ref(self.clone())))
    }
}
