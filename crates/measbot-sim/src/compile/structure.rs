//! Structural analysis of the flat equations: alias elimination, index reduction
//! (Pantelides' algorithm with dummy derivatives), matching and BLT ordering (Tarjan).
//!
//! * Alias elimination: an equation a·x + b·y + c = 0 between two variables (most
//!   connection equations, `i = p.i`, `phi_a = ratio*phi_b`) or a·x + c = 0 (a ground, a
//!   fixed flange, an unconnected flow) removes one unknown: y = −(a·x + c)/b, or x = −c/a.
//! * Every `der(x)` becomes a variable x′ of its own ("x is differentiated by x′").
//! * Pantelides (1988): when the equations cannot be matched to the highest derivatives
//!   (a flow source forcing an inductor's current, two inertias on one rigid flange), the
//!   equations of the structurally singular subset are differentiated until they can.
//! * Dummy derivatives (Mattsson & Söderlind 1993): for each level of differentiated
//!   equations, as many of their highest derivatives as there are equations become algebraic
//!   ("dummy") — chosen where the Jacobian is nonsingular at the start values, avoiding
//!   variables whose `stateSelect` asks to be states. The remaining differentiated variables
//!   are the states.
//! * Matching (augmenting paths) of every equation to one unknown, then Tarjan's strongly
//!   connected components give the blocks in the order they are solved (BLT).

use super::error::{CompileError, Problem};
use super::expr::{Builtin, EvalContext, FExpr, Op};
use super::flatten::{Flat, FlatEq, FlatVar};
use crate::dual::Dual;

/// How an eliminated variable is computed from the one kept: x = scale·keep + offset, or a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Alias {
    /// Not eliminated.
    Own,
    /// x = scale·var + offset.
    Of {
        /// The variable kept.
        var: usize,
        /// scale
        scale: f64,
        /// offset
        offset: f64,
    },
    /// x = value.
    Constant(f64),
}

/// The structure of a model ready to be solved.
#[derive(Clone, Debug)]
pub struct Structure {
    /// Every variable: the flat ones, then the derivative variables created (`der(x)`).
    pub vars: Vec<FlatVar>,
    /// How each variable is computed if it was eliminated.
    pub aliases: Vec<Alias>,
    /// The derivative variable of each variable, if it is differentiated.
    pub derivative: Vec<Option<usize>>,
    /// The states (variables whose derivative is integrated), in order.
    pub states: Vec<usize>,
    /// The equations after alias elimination and index reduction (leaves are `Var` only).
    pub equations: Vec<FlatEq>,
    /// The blocks in solving order: (equations, unknowns solved by them).
    pub blocks: Vec<(Vec<usize>, Vec<usize>)>,
    /// The initial equations (leaves `Var` only).
    pub initial: Vec<FlatEq>,
    /// Equations differentiated by the index reduction (their text), and the dummy derivatives chosen.
    pub index_reduction: Vec<String>,
}

/// A residual as Σ cₖ·xₖ + c when it is one (constant coefficients), else None.
pub(super) fn affine(e: &FExpr) -> Option<(Vec<(usize, f64)>, f64)> {
    fn go(e: &FExpr, scale: f64, terms: &mut Vec<(usize, f64)>, c: &mut f64) -> bool {
        match e {
            FExpr::Const(v) => {
                *c += scale * v;
                true
            }
            FExpr::Var(k) => {
                match terms.iter_mut().find(|(j, _)| j == k) {
                    Some(t) => t.1 += scale,
                    None => terms.push((*k, scale)),
                }
                true
            }
            FExpr::Neg(a) => go(a, -scale, terms, c),
            FExpr::Bin(Op::Add, a, b) => go(a, scale, terms, c) && go(b, scale, terms, c),
            FExpr::Bin(Op::Sub, a, b) => go(a, scale, terms, c) && go(b, -scale, terms, c),
            FExpr::Bin(Op::Mul, a, b) => match (a.constant_value(), b.constant_value()) {
                (Some(k), _) => go(b, scale * k, terms, c),
                (_, Some(k)) => go(a, scale * k, terms, c),
                _ => false,
            },
            FExpr::Bin(Op::Div, a, b) => match b.constant_value() {
                Some(k) if k != 0.0 => go(a, scale / k, terms, c),
                _ => false,
            },
            _ => false,
        }
    }
    let mut terms = Vec::new();
    let mut c = 0.0;
    go(e, 1.0, &mut terms, &mut c).then(|| {
        terms.retain(|(_, k)| *k != 0.0);
        (terms, c)
    })
}

/// Follows the alias chain of `v`: v = scale·root + offset, or a constant.
pub(crate) fn resolve(aliases: &[Alias], v: usize) -> Alias {
    let mut scale = 1.0;
    let mut offset = 0.0;
    let mut at = v;
    loop {
        match aliases[at] {
            Alias::Own => return Alias::Of { var: at, scale, offset },
            Alias::Constant(c) => return Alias::Constant(scale * c + offset),
            Alias::Of { var, scale: s, offset: o } => {
                offset += scale * o;
                scale *= s;
                at = var;
            }
        }
    }
}

pub(crate) fn substitute(e: &FExpr, aliases: &[Alias]) -> FExpr {
    e.map_leaves(&|leaf| {
        let (k, der) = match leaf {
            FExpr::Var(k) => (*k, false),
            FExpr::Der(k) => (*k, true),
            _ => return leaf.clone(),
        };
        match resolve(aliases, k) {
            Alias::Constant(c) => FExpr::Const(if der { 0.0 } else { c }),
            Alias::Of { var, scale, offset } => {
                let base = if der { FExpr::Der(var) } else { FExpr::Var(var) };
                let scaled = if scale == 1.0 {
                    base
                } else if scale == -1.0 {
                    FExpr::Neg(Box::new(base))
                } else {
                    FExpr::Bin(Op::Mul, Box::new(FExpr::Const(scale)), Box::new(base))
                };
                if offset == 0.0 || der {
                    scaled
                } else {
                    FExpr::Bin(Op::Add, Box::new(scaled), Box::new(FExpr::Const(offset)))
                }
            }
            Alias::Own => leaf.clone(),
        }
    })
}

/// Removes the alias equations (see the module documentation), returning the aliases.
fn eliminate_aliases(vars: &mut [FlatVar], equations: &mut Vec<FlatEq>, differentiated: &mut [bool]) -> Vec<Alias> {
    let mut aliases = vec![Alias::Own; vars.len()];
    // until no equation is an alias any more: eliminating one can make another one
    loop {
        let before = aliases.iter().filter(|a| **a != Alias::Own).count();
        alias_pass(vars, equations, differentiated, &mut aliases);
        if aliases.iter().filter(|a| **a != Alias::Own).count() == before {
            return aliases;
        }
    }
}

fn alias_pass(vars: &mut [FlatVar], equations: &mut Vec<FlatEq>, differentiated: &mut [bool], aliases: &mut [Alias]) {
    let mut kept = Vec::with_capacity(equations.len());
    for eq in equations.drain(..) {
        let Some((terms, c)) = affine(&eq.residual) else {
            kept.push(eq);
            continue;
        };
        // in terms of the variables kept so far
        let mut roots: Vec<(usize, f64)> = Vec::new();
        let mut k = c;
        for (v, a) in &terms {
            match resolve(aliases, *v) {
                Alias::Constant(x) => k += a * x,
                Alias::Of { var, scale, offset } => {
                    k += a * offset;
                    match roots.iter_mut().find(|(r, _)| *r == var) {
                        Some(t) => t.1 += a * scale,
                        None => roots.push((var, a * scale)),
                    }
                }
                Alias::Own => unreachable!("resolve never returns Own"),
            }
        }
        roots.retain(|(_, a)| *a != 0.0);
        match roots.as_slice() {
            // (not when the value is no number: the equation is kept and named when solved)
            [(x, a)] if !differentiated[*x] && (-k / a).is_finite() => {
                aliases[*x] = Alias::Constant(-k / a);
            }
            [(x, a), (y, b)] if [a / b, b / a].iter().all(|r| r.is_finite() && *r != 0.0) && (k / a).is_finite() && (k / b).is_finite() => {
                // keep the one that should rather be a state; eliminate the other
                let priority = |v: usize| {
                    (
                        differentiated[v],
                        vars[v].state_select,
                        vars[v].start.is_some(),
                        std::cmp::Reverse(vars[v].name.matches('.').count()),
                    )
                };
                let (keep, ka, gone, kb) = if priority(*x) >= priority(*y) {
                    (*x, *a, *y, *b)
                } else {
                    (*y, *b, *x, *a)
                };
                // ka·keep + kb·gone + k = 0 → gone = −(ka/kb)·keep − k/kb
                let scale = -ka / kb;
                let offset = -k / kb;
                aliases[gone] = Alias::Of { var: keep, scale, offset };
                if vars[keep].start.is_none() {
                    if let Some(s) = vars[gone].start {
                        vars[keep].start = Some((s - offset) / scale);
                    }
                }
                if vars[gone].fixed == Some(true) && vars[keep].fixed.is_none() {
                    vars[keep].fixed = Some(true);
                }
                vars[keep].state_select = vars[keep].state_select.max(vars[gone].state_select);
                differentiated[keep] |= differentiated[gone];
            }
            _ => kept.push(eq),
        }
    }
    for eq in &mut kept {
        eq.residual = substitute(&eq.residual, aliases);
    }
    *equations = kept;
}

/// d/dt of a residual; `der_of(k)` gives (creating it if needed) the derivative variable of k.
fn time_derivative(e: &FExpr, der_of: &mut dyn FnMut(usize) -> usize) -> FExpr {
    use FExpr::*;
    let b = Box::new;
    let mul = |a: FExpr, c: FExpr| -> FExpr {
        match (&a, &c) {
            (Const(x), _) if *x == 0.0 => Const(0.0),
            (_, Const(x)) if *x == 0.0 => Const(0.0),
            (Const(x), _) if *x == 1.0 => c,
            (_, Const(x)) if *x == 1.0 => a,
            _ => Bin(Op::Mul, b(a), b(c)),
        }
    };
    let add = |a: FExpr, c: FExpr| -> FExpr {
        match (&a, &c) {
            (Const(x), _) if *x == 0.0 => c,
            (_, Const(x)) if *x == 0.0 => a,
            _ => Bin(Op::Add, b(a), b(c)),
        }
    };
    match e {
        Const(_) | Initial => Const(0.0),
        Time => Const(1.0),
        Var(k) => Var(der_of(*k)),
        Der(_) => unreachable!("derivatives are variables before index reduction"),
        Neg(a) => match time_derivative(a, der_of) {
            Const(x) => Const(-x),
            d => Neg(b(d)),
        },
        Not(_) => Const(0.0),
        Bin(op, x, y) => {
            let dx = time_derivative(x, der_of);
            let dy = time_derivative(y, der_of);
            match op {
                Op::Add => add(dx, dy),
                Op::Sub => match dy {
                    Const(0.0) => dx,
                    dy => Bin(Op::Sub, b(dx), b(dy)),
                },
                Op::Mul => add(mul(dx, (**y).clone()), mul((**x).clone(), dy)),
                // (x/y)' = x'/y − x·y'/y²
                Op::Div => {
                    let first = Bin(Op::Div, b(dx), y.clone());
                    let second = Bin(Op::Div, b(mul((**x).clone(), dy)), b(Bin(Op::Mul, y.clone(), y.clone())));
                    Bin(Op::Sub, b(first), b(second))
                }
                // (x^y)' = y·x^(y−1)·x' + ln(x)·x^y·y'
                Op::Pow => {
                    let first = mul(
                        mul((**y).clone(), Bin(Op::Pow, x.clone(), b(Bin(Op::Sub, y.clone(), b(Const(1.0)))))),
                        dx,
                    );
                    let second = match dy {
                        Const(0.0) => Const(0.0),
                        dy => mul(mul(Call(Builtin::Log, vec![(**x).clone()]), e.clone()), dy),
                    };
                    add(first, second)
                }
                _ => Const(0.0),
            }
        }
        Call(f, args) => {
            let a = args[0].clone();
            let da = time_derivative(&a, der_of);
            let sq = |z: FExpr| Bin(Op::Mul, b(z.clone()), b(z));
            let one = || Const(1.0);
            match f {
                Builtin::Sin => mul(Call(Builtin::Cos, vec![a]), da),
                Builtin::Cos => Neg(b(mul(Call(Builtin::Sin, vec![a]), da))),
                Builtin::Tan => mul(add(one(), sq(e.clone())), da),
                Builtin::Asin => Bin(Op::Div, b(da), b(Call(Builtin::Sqrt, vec![Bin(Op::Sub, b(one()), b(sq(a)))]))),
                Builtin::Acos => Neg(b(Bin(
                    Op::Div,
                    b(da),
                    b(Call(Builtin::Sqrt, vec![Bin(Op::Sub, b(one()), b(sq(a)))])),
                ))),
                Builtin::Atan => Bin(Op::Div, b(da), b(add(one(), sq(a)))),
                Builtin::Atan2 => {
                    // atan2(y, x)' = (x·y' − y·x')/(x² + y²)
                    let x = args[1].clone();
                    let dx = time_derivative(&x, der_of);
                    let num = Bin(Op::Sub, b(mul(x.clone(), da)), b(mul(a.clone(), dx)));
                    Bin(Op::Div, b(num), b(add(sq(x), sq(a))))
                }
                Builtin::Sinh => mul(Call(Builtin::Cosh, vec![a]), da),
                Builtin::Cosh => mul(Call(Builtin::Sinh, vec![a]), da),
                Builtin::Tanh => mul(Bin(Op::Sub, b(one()), b(sq(e.clone()))), da),
                Builtin::Exp => mul(e.clone(), da),
                Builtin::Log => Bin(Op::Div, b(da), b(a)),
                Builtin::Log10 => Bin(Op::Div, b(da), b(mul(a, Const(std::f64::consts::LN_10)))),
                Builtin::Sqrt => Bin(Op::Div, b(da), b(mul(Const(2.0), e.clone()))),
                Builtin::Abs => mul(Call(Builtin::Sign, vec![a]), da),
                Builtin::Min | Builtin::Max => {
                    let c = args[1].clone();
                    let dc = time_derivative(&c, der_of);
                    let op = if *f == Builtin::Min { Op::Le } else { Op::Ge };
                    If(vec![(Bin(op, b(a), b(c)), da)], b(dc))
                }
                _ => Const(0.0),
            }
        }
        If(branches, otherwise) => If(
            branches.iter().map(|(c, v)| (c.clone(), time_derivative(v, der_of))).collect(),
            b(time_derivative(otherwise, der_of)),
        ),
    }
}

/// The most expression nodes index reduction may create (differentiating an equation again
/// and again, as a structurally singular model would have it, grows them exponentially).
const MAX_DIFFERENTIATED_NODES: usize = 200_000;

fn node_count(e: &FExpr) -> usize {
    let mut n = 0;
    e.visit(&mut |_| n += 1);
    n
}

/// The variables an equation reads.
pub(super) fn incidence(e: &FExpr) -> Vec<usize> {
    let mut out = Vec::new();
    e.visit(&mut |leaf| {
        if let FExpr::Var(k) = leaf {
            if !out.contains(k) {
                out.push(*k);
            }
        }
    });
    out
}

/// Matching by augmenting paths: `assign[v]` = the equation matched to unknown v.
struct Matcher<'a> {
    adj: &'a [Vec<usize>],
    is_unknown: &'a dyn Fn(usize) -> bool,
    assign: Vec<Option<usize>>,
    seen_v: Vec<bool>,
    seen_e: Vec<bool>,
}

impl<'a> Matcher<'a> {
    /// Matches every equation it can, in order; returns the matcher (its `assign`) and the
    /// equations left unmatched.
    fn match_all(adj: &'a [Vec<usize>], is_unknown: &'a dyn Fn(usize) -> bool, n_vars: usize) -> (Matcher<'a>, Vec<usize>) {
        let mut m = Matcher {
            adj,
            is_unknown,
            assign: vec![None; n_vars],
            seen_v: vec![false; n_vars],
            seen_e: vec![false; adj.len()],
        };
        let mut failed = Vec::new();
        for e in 0..adj.len() {
            m.seen_v.iter_mut().for_each(|s| *s = false);
            m.seen_e.iter_mut().for_each(|s| *s = false);
            if !m.augment(e) {
                failed.push(e);
            }
        }
        (m, failed)
    }

    fn augment(&mut self, e: usize) -> bool {
        self.seen_e[e] = true;
        // a free unknown first (cheap), then a path through a matched one
        for &v in &self.adj[e] {
            if (self.is_unknown)(v) && self.assign[v].is_none() && !self.seen_v[v] {
                self.seen_v[v] = true;
                self.assign[v] = Some(e);
                return true;
            }
        }
        for &v in &self.adj[e] {
            if (self.is_unknown)(v) && !self.seen_v[v] {
                self.seen_v[v] = true;
                if let Some(other) = self.assign[v] {
                    if self.augment(other) {
                        self.assign[v] = Some(e);
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// The model's structure, see the module documentation.
pub fn analyse(flat: &Flat) -> Result<Structure, CompileError> {
    let mut vars = flat.vars.clone();
    let mut equations = flat.equations.clone();
    let n0 = vars.len();
    let mut differentiated = vec![false; n0];
    for eq in &equations {
        eq.residual.visit(&mut |leaf| {
            if let FExpr::Der(k) = leaf {
                differentiated[*k] = true;
            }
        });
    }
    let mut aliases = eliminate_aliases(&mut vars, &mut equations, &mut differentiated);
    let mut initial: Vec<FlatEq> = flat
        .initial
        .iter()
        .map(|eq| FlatEq {
            residual: substitute(&eq.residual, &aliases),
            ..eq.clone()
        })
        .collect();
    // der(x) → a variable x′
    let mut derivative: Vec<Option<usize>> = vec![None; n0];
    let new_der = |k: usize, vars: &mut Vec<FlatVar>, derivative: &mut Vec<Option<usize>>, aliases: &mut Vec<Alias>| -> usize {
        if let Some(d) = derivative[k] {
            return d;
        }
        let d = vars.len();
        let base = &vars[k];
        let unit = if base.unit.is_empty() {
            String::new()
        } else {
            format!("{}/s", base.unit)
        };
        vars.push(FlatVar::new(format!("der({})", base.name), unit, false, base.pos));
        derivative[k] = Some(d);
        derivative.push(None);
        aliases.push(Alias::Own);
        d
    };
    for list in [&mut equations, &mut initial] {
        for eq in list.iter_mut() {
            let mut ders = Vec::new();
            eq.residual.visit(&mut |leaf| {
                if let FExpr::Der(k) = leaf {
                    ders.push(*k);
                }
            });
            for k in ders {
                new_der(k, &mut vars, &mut derivative, &mut aliases);
            }
            let map = derivative.clone();
            eq.residual = eq.residual.map_leaves(&|leaf| match leaf {
                FExpr::Der(k) => FExpr::Var(map[*k].unwrap_or(*k)),
                other => other.clone(),
            });
        }
    }
    let is_own = |aliases: &[Alias], v: usize| aliases[v] == Alias::Own;
    let unknown_count = |aliases: &[Alias], derivative: &[Option<usize>]| {
        (0..aliases.len())
            .filter(|&v| is_own(aliases, v) && derivative[v].is_none())
            .count()
    };
    // balance: equations vs unknowns (highest derivatives and algebraic variables)
    let n_unknowns = unknown_count(&aliases, &derivative);
    if equations.len() != n_unknowns {
        let adj: Vec<Vec<usize>> = equations.iter().map(|e| incidence(&e.residual)).collect();
        let der_snapshot = derivative.clone();
        let alias_snapshot = aliases.clone();
        let unknown = move |v: usize| alias_snapshot[v] == Alias::Own && der_snapshot[v].is_none();
        let (m, unmatched_eqs) = Matcher::match_all(&adj, &unknown, vars.len());
        let detail = if equations.len() < n_unknowns {
            (0..vars.len())
                .filter(|&v| unknown(v) && m.assign[v].is_none())
                .map(|v| vars[v].name.clone())
                .collect()
        } else {
            unmatched_eqs.iter().map(|&e| equations[e].text.clone()).collect()
        };
        return Err(CompileError::whole(
            flat.class.clone(),
            Problem::Unbalanced {
                equations: equations.len(),
                unknowns: n_unknowns,
                detail,
                components: super::check::unbalanced_components(flat),
            },
        ));
    }
    // Pantelides: match each equation to a highest derivative, differentiating where needed
    let mut eq_derivative: Vec<Option<usize>> = vec![None; equations.len()];
    let mut eq_level: Vec<usize> = vec![0; equations.len()];
    let mut assign: Vec<Option<usize>> = vec![None; vars.len()];
    let mut index_reduction = Vec::new();
    let original = equations.len();
    // a structurally singular model (an unknown that no equation determines, hidden by a count
    // that balances) would be differentiated without end: a bound on the differentiations
    let max_equations = 4 * original + 64;
    let max_rounds = 2 * vars.len() + 8;
    // and on their size: each differentiation of a product doubles it or more
    let mut differentiated_nodes = 0usize;
    for k in 0..original {
        let mut i = k;
        while let Some(d) = eq_derivative[i] {
            i = d;
        }
        if assign.contains(&Some(i)) {
            continue;
        }
        for round in 0.. {
            if round > max_rounds || equations.len() > max_equations {
                let adj: Vec<Vec<usize>> = equations.iter().map(|e| incidence(&e.residual)).collect();
                return Err(singular(
                    &equations[..original],
                    &[k.min(original - 1)],
                    &vars,
                    &adj[k.min(original - 1)],
                ));
            }
            let adj: Vec<Vec<usize>> = equations.iter().map(|e| incidence(&e.residual)).collect();
            let der_snapshot = derivative.clone();
            let alias_snapshot = aliases.clone();
            let unknown = move |v: usize| alias_snapshot[v] == Alias::Own && der_snapshot[v].is_none();
            let mut m = Matcher {
                adj: &adj,
                is_unknown: &unknown,
                assign: assign.clone(),
                seen_v: vec![false; vars.len()],
                seen_e: vec![false; equations.len()],
            };
            if m.augment(i) {
                assign = m.assign;
                break;
            }
            // the singular subset: differentiate its equations, its variables get derivatives
            let colored_v: Vec<usize> = (0..vars.len()).filter(|&v| m.seen_v[v]).collect();
            let colored_e: Vec<usize> = (0..equations.len()).filter(|&e| m.seen_e[e]).collect();
            if adj[i].is_empty() {
                // no variable at all: 0 = c
                return Err(singular(&equations, &[i], &vars, &[]));
            }
            for &v in &colored_v {
                new_der(v, &mut vars, &mut derivative, &mut aliases);
            }
            assign.resize(vars.len(), None);
            for &e in &colored_e {
                let eq = &equations[e];
                let mut der_of = |k: usize| -> usize {
                    // every variable of a differentiated equation gets a derivative variable
                    new_der(k, &mut vars, &mut derivative, &mut aliases)
                };
                let residual = time_derivative(&eq.residual, &mut der_of);
                differentiated_nodes += node_count(&residual);
                if differentiated_nodes > MAX_DIFFERENTIATED_NODES {
                    // named as written: the equations and variables before differentiation
                    let mut eqs: Vec<usize> = colored_e.iter().map(|&e| undifferentiated(&eq_derivative, e)).collect();
                    eqs.dedup();
                    let mut vs: Vec<usize> = colored_v.iter().map(|&v| integral(&derivative, v)).collect();
                    vs.sort();
                    vs.dedup();
                    return Err(singular(&equations, &eqs, &vars, &vs));
                }
                assign.resize(vars.len(), None);
                let new = FlatEq {
                    residual,
                    text: format!("der of: {}", eq.text),
                    pos: eq.pos,
                    instance: eq.instance.clone(),
                };
                index_reduction.push(if eq.instance.is_empty() {
                    format!("differentiated {}", eq.text)
                } else {
                    format!("differentiated {} (in {})", eq.text, eq.instance)
                });
                equations.push(new);
                eq_derivative[e] = Some(equations.len() - 1);
                eq_derivative.push(None);
                eq_level.push(eq_level[e] + 1);
            }
            for &v in &colored_v {
                if let (Some(dv), Some(e)) = (derivative[v], assign[v]) {
                    assign[dv] = eq_derivative[e];
                }
                assign[v] = None;
            }
            i = eq_derivative[i].ok_or_else(|| singular(&equations, &colored_e, &vars, &colored_v))?;
        }
    }
    // dummy derivatives, level by level from the top
    let mut dummy = vec![false; vars.len()];
    if equations.len() > original {
        let start_point = start_values(&vars, &aliases);
        // equations at the top of each differentiation chain that were differentiated
        let mut level_eqs: Vec<usize> = (original..equations.len()).filter(|&e| eq_derivative[e].is_none()).collect();
        let mut candidates: Vec<usize> = Vec::new();
        for &e in &level_eqs {
            for v in incidence(&equations[e].residual) {
                if is_own(&aliases, v) && derivative[v].is_none() && is_derivative(&derivative, v) && !candidates.contains(&v) {
                    candidates.push(v);
                }
            }
        }
        while !level_eqs.is_empty() {
            let chosen = choose_dummies(&equations, &level_eqs, &candidates, &vars, &start_point, &derivative)
                .ok_or_else(|| singular(&equations, &level_eqs, &vars, &candidates))?;
            for &v in &chosen {
                dummy[v] = true;
                index_reduction.push(format!("dummy derivative {} (an algebraic variable, not integrated)", vars[v].name));
            }
            // one level down: the equations these came from (if differentiated themselves)
            let lower: Vec<usize> = (0..equations.len())
                .filter(|&e| eq_derivative[e].is_some_and(|d| level_eqs.contains(&d)) && eq_level[e] > 0)
                .collect();
            candidates = chosen
                .iter()
                .filter_map(|&d| (0..vars.len()).find(|&v| derivative[v] == Some(d)))
                .filter(|&v| is_derivative(&derivative, v))
                .collect();
            level_eqs = lower;
        }
    }
    let states: Vec<usize> = (0..vars.len())
        .filter(|&v| is_own(&aliases, v) && derivative[v].is_some_and(|d| !dummy[d]))
        .collect();
    // every equation (differentiated ones too) solved for the unknowns: all but the states
    let is_state = {
        let mut s = vec![false; vars.len()];
        for &v in &states {
            s[v] = true;
        }
        s
    };
    let adj: Vec<Vec<usize>> = equations.iter().map(|e| incidence(&e.residual)).collect();
    let alias_snapshot = aliases.clone();
    let state_snapshot = is_state.clone();
    let unknown = move |v: usize| alias_snapshot[v] == Alias::Own && !state_snapshot[v];
    let (mut m, failed) = Matcher::match_all(&adj, &unknown, vars.len());
    if !failed.is_empty() {
        // the unknowns the first unmatched equation competes for
        m.seen_v.fill(false);
        m.seen_e.fill(false);
        m.augment(failed[0]);
        let vs: Vec<usize> = (0..vars.len()).filter(|&v| m.seen_v[v]).collect();
        return Err(singular(&equations, &failed, &vars, &vs));
    }
    let mut eq_of_unknown = vec![None; vars.len()];
    let mut unknown_of_eq = vec![usize::MAX; equations.len()];
    for (v, e) in m.assign.iter().enumerate() {
        if let Some(e) = e {
            eq_of_unknown[v] = Some(*e);
            unknown_of_eq[*e] = v;
        }
    }
    let blocks = tarjan(&adj, &unknown_of_eq, &eq_of_unknown);
    Ok(Structure {
        vars,
        aliases,
        derivative,
        states,
        equations,
        blocks,
        initial,
        index_reduction,
    })
}

/// The equation `e` is a derivative of (through every differentiation).
fn undifferentiated(eq_derivative: &[Option<usize>], mut e: usize) -> usize {
    while let Some(p) = eq_derivative.iter().position(|d| *d == Some(e)) {
        e = p;
    }
    e
}

/// The variable `v` is a derivative of (through every order).
fn integral(derivative: &[Option<usize>], mut v: usize) -> usize {
    while let Some(p) = derivative.iter().position(|d| *d == Some(v)) {
        v = p;
    }
    v
}

fn is_derivative(derivative: &[Option<usize>], v: usize) -> bool {
    derivative.contains(&Some(v))
}

/// Start values of every variable (0 where none is given), for the dummy-derivative choice.
fn start_values(vars: &[FlatVar], aliases: &[Alias]) -> Vec<f64> {
    vars.iter()
        .enumerate()
        .map(|(k, v)| match aliases[k] {
            Alias::Constant(c) => c,
            _ => v.start.or(v.nominal).unwrap_or(0.0),
        })
        .collect()
}

/// Chooses |eqs| of `candidates` whose columns of ∂eqs/∂candidates are independent at
/// `point` (Gaussian elimination with column pivoting, preferring variables whose
/// `stateSelect` is low: their integrals stay algebraic first).
fn choose_dummies(
    equations: &[FlatEq],
    eqs: &[usize],
    candidates: &[usize],
    vars: &[FlatVar],
    point: &[f64],
    derivative: &[Option<usize>],
) -> Option<Vec<usize>> {
    if candidates.len() < eqs.len() {
        return None;
    }
    let cx = EvalContext {
        initial: false,
        segment_start: 0.0,
    };
    // Jacobian rows × candidate columns, by dual numbers
    let mut jac = vec![vec![0.0; candidates.len()]; eqs.len()];
    for (c, &v) in candidates.iter().enumerate() {
        let z: Vec<Dual> = point
            .iter()
            .enumerate()
            .map(|(k, &x)| Dual::new(x, if k == v { 1.0 } else { 0.0 }))
            .collect();
        for (r, &e) in eqs.iter().enumerate() {
            jac[r][c] = equations[e].residual.eval(&z, None, cx).d;
        }
    }
    // the state priority of the integral of each candidate
    let priority = |v: usize| -> u8 {
        (0..derivative.len())
            .find(|&k| derivative[k] == Some(v))
            .map_or(3, |k| vars[k].state_select)
    };
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    order.sort_by_key(|&c| priority(candidates[c]));
    let mut chosen = Vec::new();
    let mut rows: Vec<Vec<f64>> = jac;
    let mut used_rows = vec![false; rows.len()];
    for &c in &order {
        if chosen.len() == eqs.len() {
            break;
        }
        // pivot: the largest remaining entry in column c
        let pivot = (0..rows.len())
            .filter(|&r| !used_rows[r])
            .max_by(|&a, &b| rows[a][c].abs().total_cmp(&rows[b][c].abs()))?;
        if rows[pivot][c].abs() <= 1e-12 {
            continue;
        }
        used_rows[pivot] = true;
        let p = rows[pivot].clone();
        for r in 0..rows.len() {
            if r != pivot && !used_rows[r] {
                let f = rows[r][c] / p[c];
                for (x, y) in rows[r].iter_mut().zip(&p) {
                    *x -= f * y;
                }
            }
        }
        chosen.push(candidates[c]);
    }
    (chosen.len() == eqs.len()).then_some(chosen)
}

fn singular(equations: &[FlatEq], eqs: &[usize], vars: &[FlatVar], vs: &[usize]) -> CompileError {
    let first = eqs.first().map(|&e| &equations[e]);
    CompileError {
        line: first.map_or(0, |e| e.pos.line),
        column: first.map_or(0, |e| e.pos.column),
        element: first.map(|e| e.instance.clone()).unwrap_or_default(),
        problem: Problem::Singular {
            equations: eqs.iter().map(|&e| equations[e].text.clone()).collect(),
            unknowns: vs.iter().map(|&v| vars[v].name.clone()).collect(),
        },
    }
}

/// BLT: the strongly connected components of "equation e reads the unknown that equation f
/// solves", dependencies first (Tarjan, iterative).
fn tarjan(adj: &[Vec<usize>], unknown_of_eq: &[usize], eq_of_unknown: &[Option<usize>]) -> Vec<(Vec<usize>, Vec<usize>)> {
    let n = adj.len();
    let succ: Vec<Vec<usize>> = (0..n)
        .map(|e| adj[e].iter().filter_map(|&v| eq_of_unknown[v]).filter(|&f| f != e).collect())
        .collect();
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut stack = Vec::new();
    let mut next = 0;
    let mut out = Vec::new();
    for root in 0..n {
        if index[root] != usize::MAX {
            continue;
        }
        let mut work: Vec<(usize, usize)> = vec![(root, 0)];
        index[root] = next;
        low[root] = next;
        next += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&(v, k)) = work.last() {
            if k < succ[v].len() {
                let w = succ[v][k];
                if let Some(top) = work.last_mut() {
                    top.1 += 1;
                }
                if index[w] == usize::MAX {
                    index[w] = next;
                    low[w] = next;
                    next += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    work.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                work.pop();
                if let Some(&(u, _)) = work.last() {
                    low[u] = low[u].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut eqs = Vec::new();
                    while let Some(w) = stack.pop() {
                        on_stack[w] = false;
                        eqs.push(w);
                        if w == v {
                            break;
                        }
                    }
                    eqs.sort_unstable();
                    let unknowns = eqs.iter().map(|&e| unknown_of_eq[e]).collect();
                    out.push((eqs, unknowns));
                }
            }
        }
    }
    out
}
