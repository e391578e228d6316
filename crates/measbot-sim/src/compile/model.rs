//! A compiled model: the blocks of the BLT solved in order on every evaluation (one exact
//! Newton step for a block that is affine in its unknowns, Newton iterations with exact
//! dual-number Jacobians otherwise), seen by the solver layer as ẋ = f(x, u) ([`Dynamics`]).
//!
//! * States: the variables the structural analysis chose, plus a clock (der(time) = 1) when
//!   `time` appears other than in comparisons with a constant.
//! * Input u₀ is the start time of the integration segment: comparisons `time < c` (the
//!   MSL sources' steps) are decided by the segment, and every such c is an input step the
//!   solvers restart at.
//! * Derivatives: the implicit function theorem through every block (dz = −J⁻¹·∂r/∂known·dknown),
//!   so that J·v and the linearisation are exact.
//! * Initialisation: start values; `fixed = true` and `initial equation`s (steady state
//!   `der(x) = 0` too) are solved by Newton for the states they determine (chosen by pivoting on
//!   their Jacobian); every other state starts at its start value (said in the notes).

use super::error::{CompileError, Problem};
use super::expr::{EvalContext, FExpr};
use super::flatten::{Flat, FlatAssert};
use super::structure::{analyse, resolve, substitute, Alias, Structure};
use crate::dual::Dual;
use crate::modelica::Experiment;
use crate::scenario::Channel;
use crate::solve::{self, Dynamics, Method, Tolerances, N_INPUTS};
use nalgebra::{DMatrix, DVector};
use std::cell::RefCell;

mod linear;
use std::collections::{BTreeSet, HashMap};

/// Newton iterations per block before giving up.
const MAX_NEWTON: usize = 60;

/// Evaluations of the equations (right-hand sides, with or without derivatives) a run may
/// take, plus [`EVALUATIONS_PER_SAMPLE`] per sample: a solution that oscillates or changes far
/// faster than the horizon (a source at 1e26 Hz) would otherwise keep the solver for minutes.
const MAX_EVALUATIONS: usize = 2_000_000;
const EVALUATIONS_PER_SAMPLE: usize = 20;

/// One block of the BLT.
#[derive(Clone, Debug)]
struct Block {
    equations: Vec<usize>,
    unknowns: Vec<usize>,
    affine: bool,
    /// A block of equations linear with constant coefficients (`v = R*i`; the rigid gears'
    /// accelerations, J·a = Σ τ): each residual as Σ cₖ·zₖ + c and the LU of its constant
    /// Jacobian, factored once, so that an evaluation is one sparse product and one solve.
    constant: Option<ConstantLoop>,
}

/// See [`Block::constant`].
#[derive(Clone, Debug)]
struct ConstantLoop {
    residuals: Vec<(Vec<(usize, f64)>, f64)>,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl ConstantLoop {
    /// The block of `eqs` for `unknowns` (one equation or a loop) when every residual is
    /// linear with constant coefficients and the Jacobian is regular.
    fn of(structure: &super::structure::Structure, eqs: &[usize], unknowns: &[usize]) -> Option<ConstantLoop> {
        let residuals: Vec<(Vec<(usize, f64)>, f64)> = eqs
            .iter()
            .map(|&e| super::structure::affine(&structure.equations[e].residual))
            .collect::<Option<_>>()?;
        let m = unknowns.len();
        let mut jac = DMatrix::zeros(m, m);
        for (i, (terms, _)) in residuals.iter().enumerate() {
            for &(k, c) in terms {
                if let Some(j) = unknowns.iter().position(|&u| u == k) {
                    jac[(i, j)] += c;
                }
            }
        }
        let lu = jac.lu();
        lu.is_invertible().then_some(ConstantLoop { residuals, lu })
    }

    /// One equation for one unknown `u`: u = u − r(z)/∂r/∂u, or `None` when that is not a
    /// finite number (the general path then names the equation).
    fn solve_scalar(&self, u: usize, z: &[f64]) -> Option<f64> {
        let (terms, c) = &self.residuals[0];
        let pivot = terms.iter().find(|(k, _)| *k == u)?.1;
        let r = terms.iter().fold(*c, |acc, &(k, ck)| acc + ck * z[k]);
        let v = z[u] - r / pivot;
        v.is_finite().then_some(v)
    }

    /// The ε-part of unknown `u` of a one-equation loop from the ε-parts `zd` of what it reads:
    /// −Σ_{k≠u} cₖ·ε(zₖ) / c_u.
    fn scalar_derivative(&self, u: usize, zd: &[Dual]) -> f64 {
        let (terms, _) = &self.residuals[0];
        let mut pivot = 0.0;
        let mut rest = 0.0;
        for &(k, ck) in terms {
            if k == u {
                pivot += ck;
            } else {
                rest += ck * zd[k].d;
            }
        }
        if pivot != 0.0 {
            -rest / pivot
        } else {
            0.0
        }
    }

    /// The Newton step (exact: the loop is linear) at the slots `z`: J⁻¹·r(z).
    fn step(&self, z: &[f64]) -> Option<DVector<f64>> {
        let r = DVector::from_iterator(
            self.residuals.len(),
            self.residuals
                .iter()
                .map(|(terms, c)| terms.iter().fold(*c, |acc, &(k, ck)| acc + ck * z[k])),
        );
        self.lu.solve(&r)
    }
}

/// Which blocks are needed to compute the variables `seeds` (a flag per block of
/// `structure.blocks`): backwards through the blocks from the seeds, through every variable a
/// needed block's equations read. The right-hand side solves the blocks of the derivatives —
/// not a damper's `lossPower = tau*w_rel` that no derivative reads (it is solved at each
/// sample, with every block).
fn blocks_needing(structure: &super::structure::Structure, seeds: impl IntoIterator<Item = usize>) -> Vec<bool> {
    let mut needed = vec![false; structure.vars.len() + 1];
    for v in seeds {
        if let Some(slot) = needed.get_mut(v) {
            *slot = true;
        }
    }
    let mut out = vec![false; structure.blocks.len()];
    for (k, (eqs, unknowns)) in structure.blocks.iter().enumerate().rev() {
        if unknowns.iter().any(|&u| needed[u]) {
            out[k] = true;
            for &e in eqs {
                for v in super::structure::incidence(&structure.equations[e].residual) {
                    if let Some(slot) = needed.get_mut(v) {
                        *slot = true;
                    }
                }
            }
        }
    }
    out
}

/// A `when` clause in terms of the states: its event function g (g > 0 while the condition
/// is false, g ≤ 0 once it holds) and the state jumps of its `reinit`s.
#[derive(Clone, Debug)]
struct WhenClause {
    g: FExpr,
    /// (index into the state vector, value, scale and offset of the reinit target from the state).
    reinits: Vec<(usize, FExpr, f64, f64)>,
    text: String,
}

/// The largest number of events a run may have (a bouncing ball coming to rest has infinitely many).
const MAX_EVENTS: usize = 10_000;

/// The event function of a condition: `a < b`, `a <= b` → a − b; `a > b`, `a >= b` → b − a;
/// `and` → max, `or` → min, `not` → −g.
fn event_function(c: &FExpr) -> Option<FExpr> {
    use super::expr::{Builtin, Op};
    match c {
        FExpr::Bin(Op::Lt | Op::Le, a, b) => Some(FExpr::minus((**a).clone(), (**b).clone())),
        FExpr::Bin(Op::Gt | Op::Ge, a, b) => Some(FExpr::minus((**b).clone(), (**a).clone())),
        FExpr::Bin(Op::And, a, b) => Some(FExpr::Call(Builtin::Max, vec![event_function(a)?, event_function(b)?])),
        FExpr::Bin(Op::Or, a, b) => Some(FExpr::Call(Builtin::Min, vec![event_function(a)?, event_function(b)?])),
        FExpr::Not(a) => Some(FExpr::Neg(Box::new(event_function(a)?))),
        _ => None,
    }
}

/// A model compiled from Modelica text, ready for the solver layer.
#[derive(Debug)]
pub struct CompiledModel {
    /// The class's full name.
    pub class: String,
    /// Its structure (variables, aliases, states, blocks).
    pub structure: Structure,
    /// Every parameter and constant: (name, value, unit).
    pub parameters: Vec<(String, f64, String)>,
    /// `experiment(…)` of the class.
    pub experiment: Option<Experiment>,
    /// What the compiler assumed or did (index reduction, start values used).
    pub notes: Vec<String>,
    /// What "Check model" reports: counts, states and why, index reductions, loops.
    pub check: super::check::CheckReport,
    asserts: Vec<FlatAssert>,
    whens: Vec<WhenClause>,
    /// The start of the integration segment of the last evaluation (for event functions).
    segment_start: std::cell::Cell<f64>,
    blocks: Vec<Block>,
    /// The blocks the states' derivatives need ([`blocks_needing`]): all the right-hand side solves.
    rates: Vec<bool>,
    /// Whether a block of `rates` is not linear with constant coefficients (needs the dual copy).
    rates_need_duals: bool,
    time_slot: usize,
    clock: bool,
    events: Vec<f64>,
    /// The initial state (states in order, then the clock).
    pub x0: Vec<f64>,
    scratch: RefCell<Vec<f64>>,
    /// The dual copy of the slots the blocks' Jacobians use, kept between evaluations.
    dual_scratch: RefCell<Vec<Dual>>,
    failure: RefCell<Option<String>>,
    /// Evaluations of the equations in this run, and the most it may take.
    evaluations: std::cell::Cell<usize>,
    budget: std::cell::Cell<usize>,
    /// The state and its derivative at the last evaluation that succeeded (to name what the
    /// solver could not follow when it stops).
    last_rates: RefCell<(Vec<f64>, Vec<f64>)>,
    names: HashMap<String, usize>,
}

/// The samples of a simulated compiled model.
#[derive(Clone, Debug)]
pub struct CompiledRun {
    /// Sample times [s].
    pub times: Vec<f64>,
    /// The requested outputs, in order.
    pub channels: Vec<Channel>,
    /// The method the solver layer used.
    pub method: String,
}

/// Whether `time` appears other than compared with a constant.
fn uses_clock(e: &FExpr) -> bool {
    match e {
        FExpr::Time => true,
        FExpr::Bin(op, a, b) => {
            let cmp = |x: &FExpr, y: &FExpr| matches!(x, FExpr::Time) && y.constant_value().is_some();
            if op.is_comparison() && (cmp(a, b) || cmp(b, a)) {
                return false;
            }
            uses_clock(a) || uses_clock(b)
        }
        FExpr::Neg(a) | FExpr::Not(a) => uses_clock(a),
        FExpr::Call(_, args) => args.iter().any(uses_clock),
        FExpr::If(branches, o) => branches.iter().any(|(c, v)| uses_clock(c) || uses_clock(v)) || uses_clock(o),
        _ => false,
    }
}

/// Interned unit strings (a channel's unit is `&'static str`): each distinct unit once.
fn static_unit(u: &str) -> &'static str {
    use std::sync::{Mutex, OnceLock};
    static UNITS: OnceLock<Mutex<BTreeSet<&'static str>>> = OnceLock::new();
    let set = UNITS.get_or_init(|| Mutex::new(BTreeSet::new()));
    let mut guard = match set.lock() {
        Ok(g) => g,
        Err(poisoned) => poisoned.into_inner(),
    };
    if let Some(s) = guard.get(u) {
        return s;
    }
    let s: &'static str = Box::leak(u.to_string().into_boxed_str());
    guard.insert(s);
    s
}

impl CompiledModel {
    /// Structural analysis and initialisation of a flat model.
    pub fn new(flat: Flat) -> Result<CompiledModel, CompileError> {
        let structure = analyse(&flat)?;
        let nv = structure.vars.len();
        let time_slot = nv;
        let mut notes = flat.notes.clone();
        notes.extend(structure.index_reduction.iter().map(|s| format!("index reduction: {s}")));
        let rates = blocks_needing(&structure, structure.states.iter().filter_map(|&st| structure.derivative[st]));
        let blocks: Vec<Block> = structure
            .blocks
            .iter()
            .map(|(eqs, unknowns)| {
                let is_unknown = |e: &FExpr| matches!(e, FExpr::Var(k) if unknowns.contains(k));
                let affine = eqs.iter().all(|&e| structure.equations[e].residual.is_affine_in(&is_unknown));
                Block {
                    equations: eqs.clone(),
                    unknowns: unknowns.clone(),
                    affine,
                    constant: ConstantLoop::of(&structure, eqs, unknowns),
                }
            })
            .collect();
        let clock =
            structure.equations.iter().any(|e| uses_clock(&e.residual)) || structure.initial.iter().any(|e| uses_clock(&e.residual));
        let block_kinds: Vec<(&[usize], &[usize], bool)> = blocks
            .iter()
            .map(|b| (b.equations.as_slice(), b.unknowns.as_slice(), b.affine))
            .collect();
        let check = super::check::CheckReport::new(&flat, &structure, &block_kinds, clock);
        let mut events = Vec::new();
        for e in &structure.equations {
            e.residual.time_events(&mut events);
        }
        events.retain(|t| t.is_finite() && *t > 0.0);
        events.sort_by(f64::total_cmp);
        events.dedup();
        // asserts in terms of the kept variables
        let der_map = structure.derivative.clone();
        let aliases = structure.aliases.clone();
        let asserts = flat
            .asserts
            .iter()
            .map(|a| FlatAssert {
                condition: resolve_leaves(&a.condition, &aliases, &der_map),
                ..a.clone()
            })
            .collect();
        let mut whens = Vec::new();
        for w in &flat.whens {
            let cond = resolve_leaves(&w.condition, &aliases, &der_map);
            let g = event_function(&cond).ok_or_else(|| {
                CompileError::at(
                    w.pos,
                    w.instance.clone(),
                    Problem::Unsupported {
                        construct: format!("{}: a when-condition other than comparisons joined by and/or/not is", w.text),
                    },
                )
            })?;
            let mut reinits = Vec::new();
            for (v, value) in &w.reinits {
                let value = resolve_leaves(value, &aliases, &der_map);
                let (root, scale, offset) = match resolve(&aliases, *v) {
                    Alias::Of { var, scale, offset } => (Some(var), scale, offset),
                    _ => (None, 1.0, 0.0),
                };
                let state = root.and_then(|r| structure.states.iter().position(|&s| s == r));
                let Some(state) = state else {
                    return Err(CompileError::at(
                        w.pos,
                        w.instance.clone(),
                        Problem::NotEvaluable {
                            reason: format!(
                                "reinit({}, …): {} is not a state of the model (the states are {})",
                                structure.vars[*v].name,
                                structure.vars[*v].name,
                                structure
                                    .states
                                    .iter()
                                    .map(|&s| structure.vars[s].name.clone())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        },
                    ));
                };
                reinits.push((state, value, scale, offset));
            }
            whens.push(WhenClause {
                g,
                reinits,
                text: w.text.clone(),
            });
        }
        let mut scratch = vec![0.0; nv + 1];
        for (k, v) in structure.vars.iter().enumerate() {
            scratch[k] = match structure.aliases[k] {
                Alias::Constant(c) => c,
                _ => v.start.unwrap_or(0.0),
            };
        }
        let names = structure.vars.iter().enumerate().map(|(k, v)| (v.name.clone(), k)).collect();
        let mut model = CompiledModel {
            class: flat.class.clone(),
            parameters: flat.parameters.clone(),
            experiment: flat.experiment,
            notes,
            check,
            asserts,
            whens,
            segment_start: std::cell::Cell::new(0.0),
            rates_need_duals: blocks.iter().zip(&rates).any(|(b, &r)| r && b.constant.is_none()),
            blocks,
            rates,
            time_slot,
            clock,
            events,
            x0: Vec::new(),
            scratch: RefCell::new(scratch),
            dual_scratch: RefCell::new(Vec::new()),
            failure: RefCell::new(None),
            evaluations: std::cell::Cell::new(0),
            budget: std::cell::Cell::new(usize::MAX),
            last_rates: RefCell::new((Vec::new(), Vec::new())),
            names,
            structure,
        };
        model.x0 = model.initialise()?;
        Ok(model)
    }

    /// The state names, in order (the clock is `time`).
    pub fn state_names(&self) -> Vec<String> {
        let mut out: Vec<String> = self.structure.states.iter().map(|&s| self.structure.vars[s].name.clone()).collect();
        if self.clock {
            out.push("time".into());
        }
        out
    }

    /// The indices of the states other than the clock (the model's dynamics, for linearisation).
    pub fn dynamic_states(&self) -> Vec<usize> {
        (0..self.structure.states.len()).collect()
    }

    /// The first time the model's inputs step (the sources' `startTime`), 0 without one [s].
    pub fn first_event_s(&self) -> f64 {
        self.events.first().copied().unwrap_or(0.0)
    }

    /// Every variable's name (flattened, aliases included; derivatives as `der(x)`).
    pub fn variable_names(&self) -> Vec<String> {
        self.structure.vars.iter().map(|v| v.name.clone()).collect()
    }

    fn states_into(&self, x: &[f64], z: &mut [f64]) {
        for (k, &s) in self.structure.states.iter().enumerate() {
            z[s] = x[k];
        }
        if self.clock {
            z[self.time_slot] = x[x.len() - 1];
        }
    }

    /// Solves the blocks at state `x` (segment start `t_seg`) into `z`: every block, or those
    /// `which` flags — the right-hand side's [`CompiledModel::rates`] (`rates_need_duals` says
    /// whether they need the dual copy).
    fn solve_blocks(&self, x: &[f64], t_seg: f64, initial: bool, which: Option<&[bool]>, z: &mut [f64]) -> Result<(), String> {
        self.states_into(x, z);
        if !self.clock {
            z[self.time_slot] = t_seg;
        }
        let cx = EvalContext {
            initial,
            segment_start: t_seg,
        };
        let ts = Some(self.time_slot);
        // one dual copy of the slots for every block's Jacobian (ε-parts 0 between uses), in
        // a buffer kept between evaluations
        let mut zd = self.dual_scratch.borrow_mut();
        zd.clear();
        // blocks linear with constant coefficients need no dual copy (the right-hand side of
        // a linear model: its cost is then the sparse products alone)
        let duals = match which {
            Some(_) => self.rates_need_duals,
            None => self.blocks.iter().any(|b| b.constant.is_none()),
        };
        if duals {
            zd.extend(z.iter().map(|&v| Dual::new(v, 0.0)));
        }
        for (k, b) in self.blocks.iter().enumerate() {
            if !which.is_none_or(|w| w[k]) {
                continue;
            }
            if zd.is_empty() {
                if Self::solve_constant(b, z, &mut []) {
                    continue;
                }
                // the constant form failed (a division by almost zero): the general path, with duals
                zd.extend(z.iter().map(|&v| Dual::new(v, 0.0)));
            }
            self.solve_block(b, z, &mut zd, ts, cx)?;
        }
        Ok(())
    }

    /// Solves block `b` for its unknowns in `z`; `zd` mirrors `z` with ε-parts 0, before and after.
    /// Solves block `b` by its constant-coefficient form ([`Block::constant`]) into `z` (and
    /// the values of `zd` when it has them); false when it has none or the result is not
    /// finite (the general path then names the equation).
    fn solve_constant(b: &Block, z: &mut [f64], zd: &mut [Dual]) -> bool {
        let Some(lin) = &b.constant else { return false };
        if let [u] = b.unknowns[..] {
            let Some(v) = lin.solve_scalar(u, z) else { return false };
            z[u] = v;
            if let Some(d) = zd.get_mut(u) {
                *d = Dual::new(v, 0.0);
            }
            return true;
        }
        match lin.step(z) {
            Some(step) if step.iter().all(|v| v.is_finite()) => {
                for (k, &u) in b.unknowns.iter().enumerate() {
                    z[u] -= step[k];
                    if let Some(d) = zd.get_mut(u) {
                        d.v = z[u];
                    }
                }
                true
            }
            _ => false,
        }
    }

    fn solve_block(&self, b: &Block, z: &mut [f64], zd: &mut [Dual], ts: Option<usize>, cx: EvalContext) -> Result<(), String> {
        if Self::solve_constant(b, z, zd) {
            return Ok(());
        }
        if b.unknowns.len() == 1 {
            let (e, u) = (b.equations[0], b.unknowns[0]);
            let solved = self.solve_scalar(e, u, z, zd, b.affine, ts, cx);
            zd[u] = Dual::new(z[u], 0.0);
            return solved;
        }
        let m = b.unknowns.len();
        for _ in 0..MAX_NEWTON {
            let (r, jac) = self.block_jacobian(b, zd, ts, cx);
            let lu = jac.lu();
            let Some(step) = lu.solve(&r) else {
                let names: Vec<&str> = b.unknowns.iter().map(|&u| self.structure.vars[u].name.as_str()).collect();
                return Err(format!("the equations for {} are singular here", names.join(", ")));
            };
            let mut size: f64 = 0.0;
            for (k, &u) in b.unknowns.iter().enumerate() {
                z[u] -= step[k];
                zd[u].v = z[u];
                size = size.max(step[k].abs() / (1.0 + z[u].abs()));
            }
            if !size.is_finite() {
                let texts: Vec<&str> = b.equations.iter().map(|&e| self.structure.equations[e].text.as_str()).collect();
                let names: Vec<&str> = b.unknowns.iter().map(|&u| self.structure.vars[u].name.as_str()).collect();
                return Err(format!(
                    "the equations {} have no finite solution for {} here (a division by zero or an overflow)",
                    texts.join("; "),
                    names.join(", ")
                ));
            }
            if b.affine || size <= 1e-13 {
                return Ok(());
            }
        }
        let names: Vec<&str> = b.unknowns.iter().take(m).map(|&u| self.structure.vars[u].name.as_str()).collect();
        Err(format!("Newton's method did not converge for {}", names.join(", ")))
    }

    /// Newton on one equation `e` for one unknown `u` (one exact step when it is affine in it).
    #[allow(clippy::too_many_arguments)]
    fn solve_scalar(
        &self,
        e: usize,
        u: usize,
        z: &mut [f64],
        zd: &mut [Dual],
        affine: bool,
        ts: Option<usize>,
        cx: EvalContext,
    ) -> Result<(), String> {
        let eqs = &self.structure.equations;
        let residual = |z: f64, zd: &mut [Dual]| {
            zd[u] = Dual::new(z, 1.0);
            eqs[e].residual.eval(zd, ts, cx)
        };
        let mut r = residual(z[u], zd);
        for _ in 0..MAX_NEWTON {
            if !r.v.is_finite() {
                return Err(format!(
                    "{} is not finite when solved for {}",
                    eqs[e].text, self.structure.vars[u].name
                ));
            }
            if r.d == 0.0 || !r.d.is_finite() {
                if r.v == 0.0 {
                    return Ok(());
                }
                return Err(format!(
                    "{} cannot be solved for {} here (its derivative with respect to it is zero)",
                    eqs[e].text, self.structure.vars[u].name
                ));
            }
            let step = r.v / r.d;
            if affine {
                z[u] -= step;
                if !z[u].is_finite() {
                    return Err(format!(
                        "{} gives {} = {} here (a division by zero or an overflow)",
                        eqs[e].text, self.structure.vars[u].name, z[u]
                    ));
                }
                return Ok(());
            }
            // damped Newton: halve the step until |residual| decreases (atan, tanh: a full
            // step from a guess on the flat part overshoots further each time)
            let mut scale = 1.0;
            let mut next = residual(z[u] - step, zd);
            // (a NaN residual is no decrease)
            while next.v.abs().partial_cmp(&r.v.abs()) != Some(std::cmp::Ordering::Less) && scale > 1e-6 {
                scale *= 0.5;
                next = residual(z[u] - scale * step, zd);
            }
            z[u] -= scale * step;
            if !z[u].is_finite() {
                return Err(format!(
                    "{} gives {} = {} here (a division by zero or an overflow)",
                    eqs[e].text, self.structure.vars[u].name, z[u]
                ));
            }
            r = next;
            if (scale * step).abs() <= 1e-13 * (1.0 + z[u].abs()) || r.v == 0.0 {
                return Ok(());
            }
        }
        Err(format!(
            "Newton's method did not converge for {} in {}",
            self.structure.vars[u].name, eqs[e].text
        ))
    }

    /// The residuals of block `b` at the slots `zd` (ε-parts 0, left so) and their Jacobian
    /// with respect to its unknowns.
    fn block_jacobian(&self, b: &Block, zd: &mut [Dual], ts: Option<usize>, cx: EvalContext) -> (DVector<f64>, DMatrix<f64>) {
        let m = b.unknowns.len();
        let eqs = &self.structure.equations;
        let mut jac = DMatrix::zeros(m, m);
        let mut r = DVector::zeros(m);
        for (j, &u) in b.unknowns.iter().enumerate() {
            zd[u].d = 1.0;
            for (i, &e) in b.equations.iter().enumerate() {
                let v = eqs[e].residual.eval(zd, ts, cx);
                jac[(i, j)] = v.d;
                r[i] = v.v;
            }
            zd[u].d = 0.0;
        }
        (r, jac)
    }

    /// Every slot as a dual number: values at x, ε-parts the derivative along `dx` (states)
    /// through every block.
    fn propagate(&self, x: &[f64], dx: &[f64], t_seg: f64, initial: bool, z: &mut [f64]) -> Result<Vec<Dual>, String> {
        self.solve_blocks(x, t_seg, initial, (!initial).then_some(self.rates.as_slice()), z)?;
        let ts = Some(self.time_slot);
        let cx = EvalContext {
            initial,
            segment_start: t_seg,
        };
        let mut zd: Vec<Dual> = z.iter().map(|&v| Dual::new(v, 0.0)).collect();
        // the real values with ε-parts 0, for the blocks' Jacobians
        let mut at = zd.clone();
        for (k, &s) in self.structure.states.iter().enumerate() {
            zd[s].d = dx[k];
        }
        if self.clock {
            zd[self.time_slot].d = dx[dx.len() - 1];
        }
        let eqs = &self.structure.equations;
        for (_, b) in self.blocks.iter().enumerate().filter(|(k, _)| initial || self.rates[*k]) {
            if let (1, Some(lin)) = (b.unknowns.len(), &b.constant) {
                let u = b.unknowns[0];
                zd[u].d = lin.scalar_derivative(u, &zd);
            } else if b.unknowns.len() == 1 {
                let (e, u) = (b.equations[0], b.unknowns[0]);
                let r0 = eqs[e].residual.eval(&zd, ts, cx).d;
                zd[u].d = 1.0;
                let r1 = eqs[e].residual.eval(&zd, ts, cx).d;
                let jac = r1 - r0;
                zd[u].d = if jac != 0.0 { -r0 / jac } else { 0.0 };
            } else {
                let m = b.unknowns.len();
                let mut rhs = DVector::zeros(m);
                for (i, &e) in b.equations.iter().enumerate() {
                    rhs[i] = -eqs[e].residual.eval(&zd, ts, cx).d;
                }
                let sol = match &b.constant {
                    Some(lin) => lin.lu.solve(&rhs),
                    None => self.block_jacobian(b, &mut at, ts, cx).1.lu().solve(&rhs),
                }
                .unwrap_or_else(|| DVector::zeros(m));
                for (k, &u) in b.unknowns.iter().enumerate() {
                    zd[u].d = sol[k];
                }
            }
        }
        Ok(zd)
    }

    /// Number of states including the clock.
    fn n_states(&self) -> usize {
        self.structure.states.len() + usize::from(self.clock)
    }

    fn initialise(&mut self) -> Result<Vec<f64>, CompileError> {
        let n = self.n_states();
        let mut x: Vec<f64> = self
            .structure
            .states
            .iter()
            .map(|&s| self.structure.vars[s].start.unwrap_or(0.0))
            .collect();
        if self.clock {
            x.push(0.0);
        }
        let init = self.structure.initial.clone();
        let fail = |reason: String| CompileError::whole(self.class.clone(), Problem::Simulation { time: 0.0, reason });
        if init.is_empty() {
            let mut z = self.scratch.borrow().clone();
            self.solve_blocks(&x, 0.0, true, None, &mut z).map_err(fail)?;
            *self.scratch.borrow_mut() = z;
            self.note_free_states(&[]);
            return Ok(x);
        }
        let m = init.len();
        let cx = EvalContext {
            initial: true,
            segment_start: 0.0,
        };
        let ts = Some(self.time_slot);
        let residual_and_jacobian = |x: &[f64], z: &mut Vec<f64>| -> Result<(DVector<f64>, DMatrix<f64>), String> {
            let mut r = DVector::zeros(m);
            let mut jac = DMatrix::zeros(m, n);
            let mut dir = vec![0.0; n];
            for j in 0..n {
                dir[j] = 1.0;
                let zd = self.propagate(x, &dir, 0.0, true, z)?;
                for (i, eq) in init.iter().enumerate() {
                    let v = eq.residual.eval(&zd, ts, cx);
                    r[i] = v.v;
                    jac[(i, j)] = v.d;
                }
                dir[j] = 0.0;
            }
            if n == 0 {
                self.solve_blocks(x, 0.0, true, None, z)?;
                let zd: Vec<Dual> = z.iter().map(|&v| Dual::new(v, 0.0)).collect();
                for (i, eq) in init.iter().enumerate() {
                    r[i] = eq.residual.eval(&zd, ts, cx).v;
                }
            }
            Ok((r, jac))
        };
        let mut z = self.scratch.borrow().clone();
        let (_, jac) = residual_and_jacobian(&x, &mut z).map_err(fail)?;
        // the states the initial equations determine: pivot columns of their Jacobian
        let pivots = pivot_columns(&jac);
        if pivots.len() < m {
            let texts: Vec<String> = init.iter().map(|e| e.text.clone()).collect();
            return Err(CompileError::whole(
                self.class.clone(),
                Problem::Unbalanced {
                    equations: m,
                    unknowns: pivots.len(),
                    detail: texts,
                    components: Vec::new(),
                },
            ));
        }
        for it in 0..MAX_NEWTON {
            let (r, jac) = residual_and_jacobian(&x, &mut z).map_err(fail)?;
            let sub = DMatrix::from_fn(m, m, |i, j| jac[(i, pivots[j])]);
            let step = sub
                .lu()
                .solve(&r)
                .ok_or_else(|| fail("the initial equations are singular at the start values".into()))?;
            let mut size: f64 = 0.0;
            for (k, &p) in pivots.iter().enumerate() {
                x[p] -= step[k];
                size = size.max(step[k].abs() / (1.0 + x[p].abs()));
            }
            if size <= 1e-12 {
                break;
            }
            if it + 1 == MAX_NEWTON || !size.is_finite() {
                return Err(fail("Newton's method did not converge for the initial equations".into()));
            }
        }
        self.solve_blocks(&x, 0.0, true, None, &mut z).map_err(fail)?;
        *self.scratch.borrow_mut() = z;
        self.note_free_states(&pivots);
        Ok(x)
    }

    fn note_free_states(&mut self, determined: &[usize]) {
        let free: Vec<String> = self
            .structure
            .states
            .iter()
            .enumerate()
            .filter(|(k, _)| !determined.contains(k))
            .map(|(_, &s)| {
                let v = &self.structure.vars[s];
                format!("{} = {}", v.name, v.start.unwrap_or(0.0))
            })
            .collect();
        if !free.is_empty() {
            self.notes.push(format!(
                "states that start at their start value (no initial equation or fixed = true determines them): {}",
                free.join(", ")
            ));
        }
    }

    /// The value of every variable at state `x` and time `t` (aliases resolved).
    fn values_at(&self, x: &[f64], t: f64, z: &mut [f64]) -> Result<(), String> {
        self.solve_blocks(x, t, false, None, z)?;
        if self.clock {
            z[self.time_slot] = t;
        }
        Ok(())
    }

    fn value_of(&self, k: usize, z: &[f64]) -> f64 {
        match self.structure.aliases[k] {
            Alias::Own => z[k],
            Alias::Constant(c) => c,
            Alias::Of { .. } => match resolve(&self.structure.aliases, k) {
                Alias::Of { var, scale, offset } => scale * z[var] + offset,
                Alias::Constant(c) => c,
                Alias::Own => z[k],
            },
        }
    }

    /// Simulates and samples `outputs` (flattened names; empty: the states).
    pub fn simulate(&self, outputs: &[String], t_end: f64, dt: f64, method: Method, tol: Tolerances) -> Result<CompiledRun, CompileError> {
        enum Source {
            Var(usize),
            Param(f64),
        }
        let names: Vec<String> = if outputs.is_empty() {
            self.structure.states.iter().map(|&s| self.structure.vars[s].name.clone()).collect()
        } else {
            outputs.to_vec()
        };
        let mut sources = Vec::new();
        let mut units = Vec::new();
        for n in &names {
            if let Some(&k) = self.names.get(n) {
                sources.push(Source::Var(k));
                units.push(self.structure.vars[k].unit.clone());
            } else if let Some((_, v, u)) = self.parameters.iter().find(|(p, _, _)| p == n) {
                sources.push(Source::Param(*v));
                units.push(u.clone());
            } else {
                let mut known: Vec<String> = self.state_names();
                known.truncate(6);
                return Err(CompileError::whole(n.clone(), Problem::UnknownOutput { path: n.clone(), known }));
            }
        }
        *self.failure.borrow_mut() = None;
        self.evaluations.set(0);
        let n_samples = solve::grid(t_end, dt).len();
        self.budget
            .set(MAX_EVALUATIONS.saturating_add(EVALUATIONS_PER_SAMPLE.saturating_mul(n_samples)));
        let sim_err = |time: f64, reason: String| CompileError::whole(self.class.clone(), Problem::Simulation { time, reason });
        let zoh = matches!(method, Method::Auto | Method::ExactZoh) && self.is_affine();
        // auto: BDF also for one fast mode alone (a stiffness ratio needs two), when an explicit
        // method would need about a million steps over the horizon for it
        let method = if !zoh && method == Method::Auto && solve::stiffness(self, &self.x0).fastest_per_s * t_end > 1e6 {
            Method::Bdf
        } else {
            method
        };
        if zoh {
            solve::check_horizon(t_end, dt).map_err(|e| sim_err(f64::NAN, e.to_string()))?;
        }
        let outcome = if zoh {
            self.exact_zoh(&self.x0, t_end, dt)
                .map_err(|(time, reason)| crate::SimError::simulation_failed_at(time, reason))
        } else if self.whens.is_empty() {
            solve::integrate(self, &self.x0, t_end, dt, method, tol)
        } else {
            let mut run = EventRun {
                model: self,
                armed: self.armed_at(&self.x0),
                events: 0,
            };
            solve::integrate_switched(&mut run, &self.x0, t_end, dt, method, tol).map(|(samples, _hits)| samples)
        };
        let spent = self.evaluations.get() > self.budget.get();
        self.budget.set(usize::MAX);
        // the solver's error, or the model's reason behind it (the equation that failed) at
        // the time the solver stopped
        let samples = outcome.map_err(|e| {
            let time = match &e {
                crate::SimError::SolveFailed(f) => f.time_s.unwrap_or(f64::NAN),
                crate::SimError::Invalid(_) => f64::NAN,
            };
            match self.failure.borrow().clone() {
                Some(reason) if spent => sim_err(f64::NAN, reason),
                Some(reason) => sim_err(time, reason),
                None => sim_err(f64::NAN, format!("{e}{}", self.fastest_state())),
            }
        })?;
        let mut channels: Vec<Channel> = names
            .iter()
            .zip(&units)
            .map(|(n, u)| Channel {
                name: n.clone(),
                unit: static_unit(u),
                values: Vec::with_capacity(samples.times.len()),
            })
            .collect();
        let mut z = self.scratch.borrow().clone();
        let ts = Some(self.time_slot);
        for (t, x) in samples.times.iter().zip(samples.states.iter()) {
            // every block: an equation that fails anywhere (a log of a negative number) is named
            self.values_at(x, *t, &mut z).map_err(|r| sim_err(*t, r))?;
            let cx = EvalContext {
                initial: false,
                segment_start: *t,
            };
            for a in &self.asserts {
                if a.condition.eval(&z, ts, cx) == 0.0 {
                    let element = if a.instance.is_empty() { &self.class } else { &a.instance };
                    return Err(CompileError::at(
                        a.pos,
                        element.clone(),
                        Problem::Simulation {
                            time: *t,
                            reason: format!("assert fails: {}", a.message),
                        },
                    ));
                }
            }
            for (k, v) in self.structure.vars.iter().enumerate() {
                if v.min.is_none() && v.max.is_none() {
                    continue;
                }
                let val = self.value_of(k, &z);
                let scale = 1e-9 * (1.0 + val.abs());
                if v.min.is_some_and(|m| val < m - scale) || v.max.is_some_and(|m| val > m + scale) {
                    return Err(sim_err(
                        *t,
                        format!(
                            "{} = {val} {} is outside its range [{}, {}]",
                            v.name,
                            v.unit,
                            v.min.map_or("-inf".into(), |m| m.to_string()),
                            v.max.map_or("inf".into(), |m| m.to_string())
                        ),
                    ));
                }
            }
            for (c, s) in channels.iter_mut().zip(&sources) {
                c.values.push(match s {
                    Source::Var(k) => self.value_of(*k, &z) + 0.0,
                    Source::Param(v) => *v,
                });
            }
        }
        if let Some(c) = channels.iter().find(|c| c.values.iter().any(|v| !v.is_finite())) {
            return Err(sim_err(f64::NAN, format!("{} is not finite (the simulation diverged)", c.name)));
        }
        Ok(CompiledRun {
            times: samples.times,
            channels,
            method: samples.stats.method,
        })
    }
}

impl CompiledModel {
    /// The value of each when-clause's event function at state `x` (NaN where the blocks fail).
    fn event_values(&self, x: &[f64]) -> Vec<f64> {
        let mut z = self.scratch.borrow().clone();
        let t_seg = self.segment_start.get();
        if self.solve_blocks(x, t_seg, false, None, &mut z).is_err() {
            return vec![f64::NAN; self.whens.len()];
        }
        let cx = EvalContext {
            initial: false,
            segment_start: t_seg,
        };
        self.whens.iter().map(|w| w.g.eval(&z, Some(self.time_slot), cx)).collect()
    }

    /// Which clauses wait for their condition (it is false at `x`): those are armed.
    fn armed_at(&self, x: &[f64]) -> Vec<bool> {
        self.event_values(x).iter().map(|g| *g > 0.0).collect()
    }
}

/// A run of a compiled model with when-clauses: one event function watches every clause —
/// an armed clause (its condition false) for its condition becoming true, a clause that fired
/// for its condition becoming false again (which re-arms it).
struct EventRun<'a> {
    model: &'a CompiledModel,
    armed: Vec<bool>,
    events: usize,
}

impl solve::Switched for EventRun<'_> {
    fn dynamics(&self) -> &dyn Dynamics {
        self.model
    }
    fn event(&self, x: &[f64]) -> Option<f64> {
        let g = self.model.event_values(x);
        g.iter()
            .zip(&self.armed)
            .map(|(g, armed)| if *armed { *g } else { -*g })
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))))
    }
    fn switch(&mut self, t: f64, x: &mut [f64]) -> Result<(), crate::SimError> {
        // the model's reason, which the run reports (as for a failed evaluation)
        let fail = |reason: String| {
            *self.model.failure.borrow_mut() = Some(reason.clone());
            crate::SimError::simulation_failed_at(t, reason)
        };
        self.events += 1;
        if self.events > MAX_EVENTS {
            return Err(fail(format!(
                "more than {MAX_EVENTS} events (does a when-condition chatter, like a ball coming to rest?)"
            )));
        }
        let g = self.model.event_values(x);
        let watched: Vec<f64> = g.iter().zip(&self.armed).map(|(g, armed)| if *armed { *g } else { -*g }).collect();
        let least = watched.iter().copied().fold(f64::INFINITY, f64::min);
        // the values before the jumps: every reinit reads them (pre())
        let mut z = self.model.scratch.borrow().clone();
        self.model
            .solve_blocks(x, self.model.segment_start.get(), false, None, &mut z)
            .map_err(fail)?;
        let cx = EvalContext {
            initial: false,
            segment_start: self.model.segment_start.get(),
        };
        let mut jumps = Vec::new();
        for (k, w) in self.model.whens.iter().enumerate() {
            if watched[k] > least.max(0.0) + 1e-12 * (1.0 + least.abs()) {
                continue;
            }
            if self.armed[k] {
                for (state, value, scale, offset) in &w.reinits {
                    let v = value.eval(&z, Some(self.model.time_slot), cx);
                    let jump = (v - offset) / scale;
                    if !jump.is_finite() {
                        let name = &self.model.structure.vars[self.model.structure.states[*state]].name;
                        return Err(fail(format!(
                            "{}: reinit({name}, …) gives {v} (a square root or log of a negative number, a division by zero?)",
                            w.text
                        )));
                    }
                    jumps.push((*state, jump));
                }
            }
            self.armed[k] = !self.armed[k];
        }
        for (s, v) in jumps {
            x[s] = v;
        }
        Ok(())
    }
}

/// An expression in the kept variables: aliases resolved, `der(x)` read from x's derivative variable.
fn resolve_leaves(e: &FExpr, aliases: &[Alias], der: &[Option<usize>]) -> FExpr {
    substitute(e, aliases).map_leaves(&|leaf| match leaf {
        FExpr::Der(k) => der[*k].map_or(FExpr::Const(f64::NAN), FExpr::Var),
        other => other.clone(),
    })
}

/// The pivot columns of Gaussian elimination with full pivoting (the independent columns).
fn pivot_columns(jac: &DMatrix<f64>) -> Vec<usize> {
    let (m, n) = jac.shape();
    let mut a = jac.clone();
    let mut used_r = vec![false; m];
    let mut used_c = vec![false; n];
    let mut pivots = Vec::new();
    let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(1e-300);
    for _ in 0..m.min(n) {
        let mut best = (0.0, 0, 0);
        for r in (0..m).filter(|&r| !used_r[r]) {
            for c in (0..n).filter(|&c| !used_c[c]) {
                if a[(r, c)].abs() > best.0 {
                    best = (a[(r, c)].abs(), r, c);
                }
            }
        }
        if best.0 <= 1e-12 * scale {
            break;
        }
        let (_, pr, pc) = best;
        used_r[pr] = true;
        used_c[pc] = true;
        pivots.push(pc);
        for r in (0..m).filter(|&r| !used_r[r]) {
            let f = a[(r, pc)] / a[(pr, pc)];
            for c in 0..n {
                a[(r, c)] -= f * a[(pr, c)];
            }
        }
    }
    pivots
}

impl CompiledModel {
    /// The state that changed fastest (relative to its size) at the last evaluation, in words
    /// (`: there inductor.i = 3 changes by 1e30 per second`), empty without one.
    fn fastest_state(&self) -> String {
        let last = self.last_rates.borrow();
        let (x, dx) = (&last.0, &last.1);
        let rate = |k: usize| {
            if dx[k].is_finite() {
                dx[k].abs() / (1.0 + x[k].abs())
            } else {
                f64::INFINITY
            }
        };
        let fastest = (0..self.structure.states.len().min(dx.len())).max_by(|&a, &b| rate(a).total_cmp(&rate(b)));
        match fastest {
            Some(k) => format!(
                " (there {} = {} changes by {:e} per second: a value far out of range, or an overflow?)",
                self.structure.vars[self.structure.states[k]].name, x[k], dx[k]
            ),
            None => String::new(),
        }
    }

    /// Counts one evaluation of the equations; false (and the failure said) beyond the run's budget.
    fn within_budget(&self) -> bool {
        let n = self.evaluations.get() + 1;
        self.evaluations.set(n);
        if n <= self.budget.get() {
            return true;
        }
        *self.failure.borrow_mut() = Some(format!(
            "the equations were evaluated {} times without reaching the end of the run (the solution oscillates or changes far faster than the horizon: check the parameters, or shorten the run)",
            self.budget.get()
        ));
        false
    }
}

impl Dynamics for CompiledModel {
    fn n(&self) -> usize {
        self.n_states()
    }
    fn input(&self, t: f64) -> [f64; N_INPUTS] {
        [t, 1.0, 0.0]
    }
    fn step_time(&self) -> f64 {
        self.events.first().copied().unwrap_or(0.0)
    }
    fn step_times(&self) -> Vec<f64> {
        self.events.clone()
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.segment_start.set(u[0]);
        if !self.within_budget() {
            dx.iter_mut().for_each(|v| *v = f64::NAN);
            return;
        }
        let mut z = self.scratch.borrow_mut();
        match self.solve_blocks(x, u[0], false, Some(&self.rates), &mut z) {
            Ok(()) => {
                // the failure of a trial point the solver stepped back from is not the run's
                *self.failure.borrow_mut() = None;
                for (k, &s) in self.structure.states.iter().enumerate() {
                    dx[k] = self.structure.derivative[s].map_or(f64::NAN, |d| z[d]);
                }
                if self.clock {
                    dx[dx.len() - 1] = 1.0;
                }
                // a failure is the last evaluation's: the solver retries a failed step shorter
                *self.failure.borrow_mut() = None;
                let mut last = self.last_rates.borrow_mut();
                last.0.clear();
                last.0.extend_from_slice(x);
                last.1.clear();
                last.1.extend_from_slice(dx);
            }
            Err(reason) => {
                *self.failure.borrow_mut() = Some(reason);
                dx.iter_mut().for_each(|v| *v = f64::NAN);
            }
        }
    }
    fn rhs_dual(&self, x: &[Dual], u: &[Dual], dx: &mut [Dual]) {
        if !self.within_budget() {
            dx.iter_mut().for_each(|v| *v = Dual::new(f64::NAN, 0.0));
            return;
        }
        let xv: Vec<f64> = x.iter().map(|d| d.v).collect();
        let xd: Vec<f64> = x.iter().map(|d| d.d).collect();
        let mut z = self.scratch.borrow_mut();
        match self.propagate(&xv, &xd, u[0].v, false, &mut z) {
            Ok(zd) => {
                *self.failure.borrow_mut() = None;
                for (k, &s) in self.structure.states.iter().enumerate() {
                    dx[k] = self.structure.derivative[s].map_or(Dual::new(f64::NAN, 0.0), |d| zd[d]);
                }
                if self.clock {
                    dx[dx.len() - 1] = Dual::new(1.0, 0.0);
                }
                *self.failure.borrow_mut() = None;
            }
            Err(reason) => {
                *self.failure.borrow_mut() = Some(reason);
                dx.iter_mut().for_each(|v| *v = Dual::new(f64::NAN, 0.0));
            }
        }
    }
    fn is_linear(&self) -> bool {
        false
    }
    fn domain_error(&self, _x: &[f64]) -> Option<String> {
        self.failure.borrow().clone()
    }
}
