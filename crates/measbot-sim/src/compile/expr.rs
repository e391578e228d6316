//! Flat expressions: what is left of a Modelica expression once names are resolved —
//! parameters folded to numbers, variables and derivatives as slots of one value vector.
//! Evaluated over plain numbers and over dual numbers (exact derivatives), by one generic
//! evaluator.

use crate::dual::Dual;
use std::fmt::Write;

/// A built-in function of MLS 3.6 §3.7 (and its `Modelica.Math` alias).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Builtin {
    /// sin
    Sin,
    /// cos
    Cos,
    /// tan
    Tan,
    /// asin
    Asin,
    /// acos
    Acos,
    /// atan
    Atan,
    /// atan2(y, x)
    Atan2,
    /// sinh
    Sinh,
    /// cosh
    Cosh,
    /// tanh
    Tanh,
    /// exp
    Exp,
    /// log (natural)
    Log,
    /// log10
    Log10,
    /// sqrt
    Sqrt,
    /// abs
    Abs,
    /// sign
    Sign,
    /// min(a, b)
    Min,
    /// max(a, b)
    Max,
    /// floor
    Floor,
    /// ceil
    Ceil,
    /// integer (floor as an Integer)
    Integer,
    /// div(a, b): the integer part of a/b, truncated toward zero
    Div,
    /// mod(a, b) = a − floor(a/b)·b
    Mod,
    /// rem(a, b) = a − div(a, b)·b
    Rem,
}

impl Builtin {
    /// The built-in called `name` (also `Modelica.Math.name`), with its number of arguments.
    pub fn named(name: &str) -> Option<(Builtin, usize)> {
        let short = name.strip_prefix("Modelica.Math.").unwrap_or(name);
        Some(match short {
            "sin" => (Builtin::Sin, 1),
            "cos" => (Builtin::Cos, 1),
            "tan" => (Builtin::Tan, 1),
            "asin" => (Builtin::Asin, 1),
            "acos" => (Builtin::Acos, 1),
            "atan" => (Builtin::Atan, 1),
            "atan2" => (Builtin::Atan2, 2),
            "sinh" => (Builtin::Sinh, 1),
            "cosh" => (Builtin::Cosh, 1),
            "tanh" => (Builtin::Tanh, 1),
            "exp" => (Builtin::Exp, 1),
            "log" => (Builtin::Log, 1),
            "log10" => (Builtin::Log10, 1),
            "sqrt" if short == name => (Builtin::Sqrt, 1),
            "abs" if short == name => (Builtin::Abs, 1),
            "sign" if short == name => (Builtin::Sign, 1),
            "min" if short == name => (Builtin::Min, 2),
            "max" if short == name => (Builtin::Max, 2),
            "floor" if short == name => (Builtin::Floor, 1),
            "ceil" if short == name => (Builtin::Ceil, 1),
            "integer" if short == name => (Builtin::Integer, 1),
            "div" if short == name => (Builtin::Div, 2),
            "mod" if short == name => (Builtin::Mod, 2),
            "rem" if short == name => (Builtin::Rem, 2),
            _ => return None,
        })
    }

    /// Its Modelica name.
    pub fn name(self) -> &'static str {
        match self {
            Builtin::Sin => "sin",
            Builtin::Cos => "cos",
            Builtin::Tan => "tan",
            Builtin::Asin => "asin",
            Builtin::Acos => "acos",
            Builtin::Atan => "atan",
            Builtin::Atan2 => "atan2",
            Builtin::Sinh => "sinh",
            Builtin::Cosh => "cosh",
            Builtin::Tanh => "tanh",
            Builtin::Exp => "exp",
            Builtin::Log => "log",
            Builtin::Log10 => "log10",
            Builtin::Sqrt => "sqrt",
            Builtin::Abs => "abs",
            Builtin::Sign => "sign",
            Builtin::Min => "min",
            Builtin::Max => "max",
            Builtin::Floor => "floor",
            Builtin::Ceil => "ceil",
            Builtin::Integer => "integer",
            Builtin::Div => "div",
            Builtin::Mod => "mod",
            Builtin::Rem => "rem",
        }
    }
}

/// A binary operator of a flat expression (comparisons and logic give 1 or 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// +
    Add,
    /// −
    Sub,
    /// ·
    Mul,
    /// /
    Div,
    /// ^
    Pow,
    /// <
    Lt,
    /// <=
    Le,
    /// >
    Gt,
    /// >=
    Ge,
    /// ==
    Eq,
    /// <>
    Ne,
    /// and
    And,
    /// or
    Or,
}

impl Op {
    fn symbol(self) -> &'static str {
        match self {
            Op::Add => "+",
            Op::Sub => "-",
            Op::Mul => "*",
            Op::Div => "/",
            Op::Pow => "^",
            Op::Lt => "<",
            Op::Le => "<=",
            Op::Gt => ">",
            Op::Ge => ">=",
            Op::Eq => "==",
            Op::Ne => "<>",
            Op::And => "and",
            Op::Or => "or",
        }
    }

    /// `< <= > >= == <>`.
    pub fn is_comparison(self) -> bool {
        matches!(self, Op::Lt | Op::Le | Op::Gt | Op::Ge | Op::Eq | Op::Ne)
    }
}

/// A flat expression.
#[derive(Clone, Debug, PartialEq)]
pub enum FExpr {
    /// A number (a folded parameter or constant too).
    Const(f64),
    /// The value of variable k (before slotting: a flat variable; after: a slot of the value vector).
    Var(usize),
    /// der(variable k) (slotted away before evaluation).
    Der(usize),
    /// `time`.
    Time,
    /// `initial()`: true while the initial values are computed.
    Initial,
    /// −a
    Neg(Box<FExpr>),
    /// not a
    Not(Box<FExpr>),
    /// a op b
    Bin(Op, Box<FExpr>, Box<FExpr>),
    /// f(a, …)
    Call(Builtin, Vec<FExpr>),
    /// if c₁ then e₁ elseif … else e
    If(Vec<(FExpr, FExpr)>, Box<FExpr>),
}

/// A number the evaluator computes with: f64, or a dual number a + b·ε whose ε-part is a
/// directional derivative.
pub trait Num:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// A constant.
    fn lift(v: f64) -> Self;
    /// Its value.
    fn val(self) -> f64;
    /// f(self) with f' = `df` at the value (the chain rule).
    fn chain(self, f: f64, df: f64) -> Self;
}

impl Num for f64 {
    fn lift(v: f64) -> Self {
        v
    }
    fn val(self) -> f64 {
        self
    }
    fn chain(self, f: f64, _df: f64) -> Self {
        f
    }
}

impl Num for Dual {
    fn lift(v: f64) -> Self {
        Dual::new(v, 0.0)
    }
    fn val(self) -> f64 {
        self.v
    }
    fn chain(self, f: f64, df: f64) -> Self {
        Dual::new(f, df * self.d)
    }
}

/// What an evaluation reads besides the slots.
#[derive(Clone, Copy, Debug)]
pub struct EvalContext {
    /// `initial()`.
    pub initial: bool,
    /// The start of the current integration segment [s]: a comparison with `time` uses
    /// max(time, segment start), so that rounding of the clock right after an input's step
    /// never takes the branch before it.
    pub segment_start: f64,
}

fn truth<T: Num>(b: bool) -> T {
    T::lift(if b { 1.0 } else { 0.0 })
}

impl FExpr {
    /// A number.
    pub fn num(v: f64) -> FExpr {
        FExpr::Const(v)
    }

    /// a − b, folding constants.
    pub fn minus(a: FExpr, b: FExpr) -> FExpr {
        match (&a, &b) {
            (FExpr::Const(x), FExpr::Const(y)) => FExpr::Const(x - y),
            (_, FExpr::Const(y)) if *y == 0.0 => a,
            (FExpr::Const(x), _) if *x == 0.0 => FExpr::Neg(Box::new(b)),
            _ => FExpr::Bin(Op::Sub, Box::new(a), Box::new(b)),
        }
    }

    /// The value at the slots `z`. `time` reads slot `time_slot` (None: the model has no clock).
    pub fn eval<T: Num>(&self, z: &[T], time_slot: Option<usize>, cx: EvalContext) -> T {
        match self {
            FExpr::Const(v) => T::lift(*v),
            FExpr::Var(k) => z[*k],
            FExpr::Der(_) => T::lift(f64::NAN),
            FExpr::Time => time_slot.map_or(T::lift(cx.segment_start), |k| z[k]),
            FExpr::Initial => truth(cx.initial),
            FExpr::Neg(a) => -a.eval(z, time_slot, cx),
            FExpr::Not(a) => truth(a.eval(z, time_slot, cx).val() == 0.0),
            FExpr::Bin(op, a, b) => {
                if *op == Op::And {
                    return truth(a.eval(z, time_slot, cx).val() != 0.0 && b.eval(z, time_slot, cx).val() != 0.0);
                }
                if *op == Op::Or {
                    return truth(a.eval(z, time_slot, cx).val() != 0.0 || b.eval(z, time_slot, cx).val() != 0.0);
                }
                let x = a.eval(z, time_slot, cx);
                let y = b.eval(z, time_slot, cx);
                if op.is_comparison() {
                    // time compared: the segment decides at the boundary (see EvalContext)
                    let xv = if matches!(**a, FExpr::Time) {
                        x.val().max(cx.segment_start)
                    } else {
                        x.val()
                    };
                    let yv = if matches!(**b, FExpr::Time) {
                        y.val().max(cx.segment_start)
                    } else {
                        y.val()
                    };
                    return truth(match op {
                        Op::Lt => xv < yv,
                        Op::Le => xv <= yv,
                        Op::Gt => xv > yv,
                        Op::Ge => xv >= yv,
                        Op::Eq => xv == yv,
                        _ => xv != yv,
                    });
                }
                match op {
                    Op::Add => x + y,
                    Op::Sub => x - y,
                    Op::Mul => x * y,
                    Op::Div => x / y,
                    _ => pow(x, y),
                }
            }
            FExpr::Call(f, args) => {
                let a = args[0].eval(z, time_slot, cx);
                let b = args.get(1).map(|e| e.eval(z, time_slot, cx));
                call(*f, a, b)
            }
            FExpr::If(branches, otherwise) => {
                for (c, e) in branches {
                    if c.eval(z, time_slot, cx).val() != 0.0 {
                        return e.eval(z, time_slot, cx);
                    }
                }
                otherwise.eval(z, time_slot, cx)
            }
        }
    }

    /// Calls `f` on every slot or variable index the expression reads (`Var` and `Der`).
    pub fn visit(&self, f: &mut dyn FnMut(&FExpr)) {
        f(self);
        match self {
            FExpr::Neg(a) | FExpr::Not(a) => a.visit(f),
            FExpr::Bin(_, a, b) => {
                a.visit(f);
                b.visit(f);
            }
            FExpr::Call(_, args) => args.iter().for_each(|a| a.visit(f)),
            FExpr::If(branches, otherwise) => {
                for (c, e) in branches {
                    c.visit(f);
                    e.visit(f);
                }
                otherwise.visit(f);
            }
            _ => {}
        }
    }

    /// The same expression with every `Var` and `Der` replaced by `f` of it.
    pub fn map_leaves(&self, f: &dyn Fn(&FExpr) -> FExpr) -> FExpr {
        match self {
            FExpr::Var(_) | FExpr::Der(_) => f(self),
            FExpr::Neg(a) => FExpr::Neg(Box::new(a.map_leaves(f))),
            FExpr::Not(a) => FExpr::Not(Box::new(a.map_leaves(f))),
            FExpr::Bin(op, a, b) => FExpr::Bin(*op, Box::new(a.map_leaves(f)), Box::new(b.map_leaves(f))),
            FExpr::Call(g, args) => FExpr::Call(*g, args.iter().map(|a| a.map_leaves(f)).collect()),
            FExpr::If(branches, otherwise) => FExpr::If(
                branches.iter().map(|(c, e)| (c.map_leaves(f), e.map_leaves(f))).collect(),
                Box::new(otherwise.map_leaves(f)),
            ),
            other => other.clone(),
        }
    }

    /// Whether the expression reads any slot for which `unknown` is true.
    pub fn depends_on(&self, unknown: &dyn Fn(&FExpr) -> bool) -> bool {
        let mut found = false;
        self.visit(&mut |e| {
            if matches!(e, FExpr::Var(_) | FExpr::Der(_)) && unknown(e) {
                found = true;
            }
        });
        found
    }

    /// Whether the expression is affine in the leaves for which `unknown` is true (then one
    /// Newton step solves an equation for them exactly).
    pub fn is_affine_in(&self, unknown: &dyn Fn(&FExpr) -> bool) -> bool {
        match self {
            FExpr::Const(_) | FExpr::Var(_) | FExpr::Der(_) | FExpr::Time | FExpr::Initial => true,
            FExpr::Neg(a) => a.is_affine_in(unknown),
            FExpr::Bin(Op::Add | Op::Sub, a, b) => a.is_affine_in(unknown) && b.is_affine_in(unknown),
            FExpr::Bin(Op::Mul, a, b) => {
                (!a.depends_on(unknown) && b.is_affine_in(unknown)) || (!b.depends_on(unknown) && a.is_affine_in(unknown))
            }
            FExpr::Bin(Op::Div, a, b) => !b.depends_on(unknown) && a.is_affine_in(unknown),
            FExpr::If(branches, otherwise) => {
                branches.iter().all(|(c, e)| !c.depends_on(unknown) && e.is_affine_in(unknown)) && otherwise.is_affine_in(unknown)
            }
            other => !other.depends_on(unknown),
        }
    }

    /// The comparisons `time op c` (and `c op time`) with a constant c: the times at which
    /// the expression changes discontinuously with time alone.
    pub fn time_events(&self, out: &mut Vec<f64>) {
        self.visit(&mut |e| {
            if let FExpr::Bin(op, a, b) = e {
                if op.is_comparison() {
                    match (&**a, &**b) {
                        (FExpr::Time, FExpr::Const(c)) | (FExpr::Const(c), FExpr::Time) => out.push(*c),
                        (FExpr::Time, other) | (other, FExpr::Time) => {
                            if let Some(c) = other.constant_value() {
                                out.push(c)
                            }
                        }
                        _ => {}
                    }
                }
            }
        });
    }

    /// The value when the expression reads no slot and no time.
    pub fn constant_value(&self) -> Option<f64> {
        let mut pure = true;
        self.visit(&mut |e| {
            if matches!(e, FExpr::Var(_) | FExpr::Der(_) | FExpr::Time | FExpr::Initial) {
                pure = false;
            }
        });
        pure.then(|| {
            self.eval::<f64>(
                &[],
                None,
                EvalContext {
                    initial: false,
                    segment_start: 0.0,
                },
            )
        })
    }

    /// Writes the expression as Modelica text, naming leaves by `name`.
    pub fn write(&self, out: &mut String, name: &dyn Fn(&FExpr) -> String) {
        match self {
            FExpr::Const(v) => {
                let _ = write!(out, "{v}");
            }
            FExpr::Var(_) | FExpr::Der(_) => out.push_str(&name(self)),
            FExpr::Time => out.push_str("time"),
            FExpr::Initial => out.push_str("initial()"),
            FExpr::Neg(a) => {
                out.push_str("-(");
                a.write(out, name);
                out.push(')');
            }
            FExpr::Not(a) => {
                out.push_str("not (");
                a.write(out, name);
                out.push(')');
            }
            FExpr::Bin(op, a, b) => {
                out.push('(');
                a.write(out, name);
                let _ = write!(out, " {} ", op.symbol());
                b.write(out, name);
                out.push(')');
            }
            FExpr::Call(f, args) => {
                out.push_str(f.name());
                out.push('(');
                for (i, a) in args.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    a.write(out, name);
                }
                out.push(')');
            }
            FExpr::If(branches, otherwise) => {
                for (i, (c, e)) in branches.iter().enumerate() {
                    out.push_str(if i == 0 { "if " } else { " elseif " });
                    c.write(out, name);
                    out.push_str(" then ");
                    e.write(out, name);
                }
                out.push_str(" else ");
                otherwise.write(out, name);
            }
        }
    }
}

fn pow<T: Num>(x: T, y: T) -> T {
    let (a, b) = (x.val(), y.val());
    let v = a.powf(b);
    // d(x^y) = y·x^(y−1)·dx + ln(x)·x^y·dy; the dy term only where ln x exists
    let dx = if b == 0.0 { 0.0 } else { b * a.powf(b - 1.0) };
    let part_x = x.chain(v, dx);
    let dy = if a > 0.0 { a.ln() * v } else { 0.0 };
    let part_y = y.chain(0.0, dy);
    part_x + part_y
}

fn call<T: Num>(f: Builtin, a: T, b: Option<T>) -> T {
    let x = a.val();
    let b2 = || b.unwrap_or(T::lift(f64::NAN));
    match f {
        Builtin::Sin => a.chain(x.sin(), x.cos()),
        Builtin::Cos => a.chain(x.cos(), -x.sin()),
        Builtin::Tan => {
            let t = x.tan();
            a.chain(t, 1.0 + t * t)
        }
        Builtin::Asin => a.chain(x.asin(), 1.0 / (1.0 - x * x).sqrt()),
        Builtin::Acos => a.chain(x.acos(), -1.0 / (1.0 - x * x).sqrt()),
        Builtin::Atan => a.chain(x.atan(), 1.0 / (1.0 + x * x)),
        Builtin::Atan2 => {
            // atan2(y, x): ∂/∂y = x/(x²+y²), ∂/∂x = −y/(x²+y²)
            let xb = b2();
            let (y, xx) = (x, xb.val());
            let r2 = y * y + xx * xx;
            a.chain(y.atan2(xx), xx / r2) + xb.chain(0.0, -y / r2)
        }
        Builtin::Sinh => a.chain(x.sinh(), x.cosh()),
        Builtin::Cosh => a.chain(x.cosh(), x.sinh()),
        Builtin::Tanh => {
            let t = x.tanh();
            a.chain(t, 1.0 - t * t)
        }
        Builtin::Exp => a.chain(x.exp(), x.exp()),
        Builtin::Log => a.chain(x.ln(), 1.0 / x),
        Builtin::Log10 => a.chain(x.log10(), 1.0 / (x * std::f64::consts::LN_10)),
        Builtin::Sqrt => a.chain(x.sqrt(), 0.5 / x.sqrt()),
        Builtin::Abs => a.chain(x.abs(), if x < 0.0 { -1.0 } else { 1.0 }),
        Builtin::Sign => T::lift(if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }),
        Builtin::Min => {
            let y = b2();
            if x <= y.val() {
                a
            } else {
                y
            }
        }
        Builtin::Max => {
            let y = b2();
            if x >= y.val() {
                a
            } else {
                y
            }
        }
        Builtin::Floor | Builtin::Integer => T::lift(x.floor()),
        Builtin::Ceil => T::lift(x.ceil()),
        Builtin::Div => T::lift((x / b2().val()).trunc()),
        Builtin::Mod => {
            let y = b2().val();
            T::lift(x - (x / y).floor() * y)
        }
        Builtin::Rem => {
            let y = b2().val();
            T::lift(x - (x / y).trunc() * y)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CX: EvalContext = EvalContext {
        initial: false,
        segment_start: 0.0,
    };

    fn d(f: &FExpr, x: f64) -> f64 {
        f.eval(&[Dual::new(x, 1.0)], None, CX).d
    }

    #[test]
    fn dual_derivatives_match_finite_differences() {
        let x = || Box::new(FExpr::Var(0));
        let cases = [
            FExpr::Call(Builtin::Atan, vec![FExpr::Bin(Op::Mul, Box::new(FExpr::Const(3.0)), x())]),
            FExpr::Bin(Op::Pow, x(), Box::new(FExpr::Const(3.0))),
            FExpr::Bin(Op::Pow, Box::new(FExpr::Const(2.0)), x()),
            FExpr::Call(Builtin::Atan2, vec![FExpr::Var(0), FExpr::Const(0.7)]),
            FExpr::Call(Builtin::Log10, vec![FExpr::Var(0)]),
            FExpr::Bin(
                Op::Div,
                Box::new(FExpr::Const(1.0)),
                Box::new(FExpr::Call(Builtin::Cosh, vec![FExpr::Var(0)])),
            ),
        ];
        for f in &cases {
            for &x0 in &[0.3, 1.1, 2.5] {
                let h = 1e-6;
                let fd = (f.eval(&[x0 + h], None, CX) - f.eval(&[x0 - h], None, CX)) / (2.0 * h);
                let exact = d(f, x0);
                assert!((fd - exact).abs() <= 1e-7 * (1.0 + exact.abs()), "{f:?} at {x0}: {exact} vs {fd}");
            }
        }
    }

    #[test]
    fn a_time_comparison_takes_the_branch_of_the_segment() {
        // if time < 0.5 then 0 else 1, with the clock a hair below 0.5 in the segment that starts there
        let f = FExpr::If(
            vec![(
                FExpr::Bin(Op::Lt, Box::new(FExpr::Time), Box::new(FExpr::Const(0.5))),
                FExpr::Const(0.0),
            )],
            Box::new(FExpr::Const(1.0)),
        );
        let before = EvalContext {
            initial: false,
            segment_start: 0.0,
        };
        let after = EvalContext {
            initial: false,
            segment_start: 0.5,
        };
        let clock = [0.5 - 1e-16];
        assert_eq!(f.eval(&clock, Some(0), before), 0.0);
        assert_eq!(f.eval(&clock, Some(0), after), 1.0);
        let mut events = Vec::new();
        f.time_events(&mut events);
        assert_eq!(events, vec![0.5]);
    }

    #[test]
    fn affine_means_one_newton_step_is_exact() {
        let unknown = |e: &FExpr| matches!(e, FExpr::Var(0));
        let lin = FExpr::Bin(Op::Mul, Box::new(FExpr::Var(1)), Box::new(FExpr::Var(0)));
        assert!(lin.is_affine_in(&unknown));
        let nonlin = FExpr::Bin(Op::Mul, Box::new(FExpr::Var(0)), Box::new(FExpr::Var(0)));
        assert!(!nonlin.is_affine_in(&unknown));
        let div = FExpr::Bin(Op::Div, Box::new(FExpr::Const(1.0)), Box::new(FExpr::Var(0)));
        assert!(!div.is_affine_in(&unknown));
    }
}
