//! "Check model": what the compiler did with a model, as OMEdit's check prints it and more —
//! the equations and unknowns of every instance, the trivial equations alias elimination removed,
//! the states chosen and why, each index reduction, and the blocks the equations were sorted
//! into (which are algebraic loops, linear or not, and how they are solved).
//!
//! The one report of the workbench's "Check model" and `measbot-cli check --model`.

use super::flatten::{parent as instance_of, Flat};
use super::structure::{Alias, Structure};
use serde::Serialize;
use std::collections::BTreeMap;

/// Equations and unknowns written in one instance (or the top-level class: `instance` empty).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InstanceCount {
    /// The instance's flattened name (`motor.inductor`); empty for the class itself.
    pub instance: String,
    /// Equations written in it (a connect's equations count where the connect is written).
    pub equations: usize,
    /// Its variables (not parameters).
    pub unknowns: usize,
    /// The flow variables of its connectors (each is determined by the connection outside).
    pub flows: usize,
    /// Its inputs (determined outside).
    pub inputs: usize,
}

impl InstanceCount {
    /// The equations a component must have itself (MLS §4.7, balanced models): its unknowns
    /// less the flows of its connectors and its inputs.
    pub fn equations_needed(&self) -> usize {
        self.unknowns.saturating_sub(self.flows + self.inputs)
    }
}

/// Equations and unknowns per instance, a connector instance (one with a flow variable: a pin,
/// a flange) counted in its component.
pub(crate) fn instance_counts(flat: &Flat) -> Vec<InstanceCount> {
    let mut instances: Vec<InstanceCount> = Vec::new();
    let mut count =
        |instance: &str, eq: usize, var: usize, flow: usize, input: usize| match instances.iter_mut().find(|c| c.instance == instance) {
            Some(c) => {
                c.equations += eq;
                c.unknowns += var;
                c.flows += flow;
                c.inputs += input;
            }
            None => instances.push(InstanceCount {
                instance: instance.to_string(),
                equations: eq,
                unknowns: var,
                flows: flow,
                inputs: input,
            }),
        };
    let connectors: Vec<&str> = flat.vars.iter().filter(|v| v.flow).map(|v| instance_of(&v.name)).collect();
    let owner = |instance: &str| -> String {
        let parent = instance_of(instance);
        if connectors.contains(&instance) && !parent.is_empty() {
            parent.to_string()
        } else {
            instance.to_string()
        }
    };
    for v in &flat.vars {
        count(&owner(instance_of(&v.name)), 0, 1, usize::from(v.flow), usize::from(v.input));
    }
    for e in &flat.equations {
        count(&owner(&e.instance), 1, 0, 0, 0);
    }
    instances
}

/// The components of `flat` that are not balanced themselves (MLS §4.7): instances with no
/// component inside but their connectors, whose own equations differ from
/// [`InstanceCount::equations_needed`] — where an unbalanced model's missing or extra
/// equations are (a student's class without its equations).
pub(crate) fn unbalanced_components(flat: &Flat) -> Vec<InstanceCount> {
    let counts = instance_counts(flat);
    let connectors: Vec<&str> = flat.vars.iter().filter(|v| v.flow).map(|v| instance_of(&v.name)).collect();
    counts
        .iter()
        .filter(|c| !c.instance.is_empty() && !connectors.contains(&c.instance.as_str()))
        .filter(|c| {
            let inside = format!("{}.", c.instance);
            !counts.iter().any(|o| o.instance.starts_with(&inside))
        })
        .filter(|c| c.equations != c.equations_needed())
        .cloned()
        .collect()
}

/// A state and why it is one.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateChoice {
    /// The variable (`inductor.i`).
    pub name: String,
    /// Its unit (empty when it has none).
    pub unit: String,
    /// Its value at the start of the run.
    pub start: f64,
    /// Why it is a state: the equation its derivative is written in, or the index reduction.
    pub reason: String,
}

/// How a block of the sorted equations is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BlockKind {
    /// One equation, linear in its one unknown: solved in one step.
    Explicit,
    /// One equation, nonlinear in its unknown: Newton with the exact derivative.
    NonlinearScalar,
    /// An algebraic loop of equations linear in their unknowns: one LU solve per evaluation.
    LinearLoop,
    /// An algebraic loop, nonlinear: Newton with dual-number Jacobians.
    NonlinearLoop,
}

impl BlockKind {
    /// Its name in the JSON report (`linear_loop`).
    pub fn key(self) -> &'static str {
        match self {
            BlockKind::Explicit => "explicit",
            BlockKind::NonlinearScalar => "nonlinear_scalar",
            BlockKind::LinearLoop => "linear_loop",
            BlockKind::NonlinearLoop => "nonlinear_loop",
        }
    }
}

/// A block of equations solved together, for the report (only loops and nonlinear ones are listed).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BlockReport {
    /// How it is solved.
    pub kind: BlockKind,
    /// The unknowns it determines.
    pub unknowns: Vec<String>,
    /// Its equations as written (with their instance).
    pub equations: Vec<String>,
}

/// What the compiler did with a model, see the module documentation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CheckReport {
    /// The class checked.
    pub class: String,
    /// Equations after flattening (connection equations included), before alias elimination.
    pub equations: usize,
    /// Unknowns after flattening (parameters and constants are not).
    pub unknowns: usize,
    /// Parameters and constants (folded into the equations).
    pub parameters: usize,
    /// Equations alias elimination removed (`a = b`, `a = −b`, `a = 0`, most connection equations).
    pub trivial_equations: usize,
    /// Initial equations (`initial equation` and `fixed = true` start values).
    pub initial_equations: usize,
    /// Per instance, in the order of their first variable or equation.
    pub instances: Vec<InstanceCount>,
    /// The states, in the solver's order.
    pub states: Vec<StateChoice>,
    /// `time` is integrated as a state too (it appears other than compared with a constant).
    pub clock_state: bool,
    /// The equations the index reduction differentiated and the dummy derivatives it chose.
    pub index_reductions: Vec<String>,
    /// How many blocks the equations were sorted into (BLT), of each kind.
    pub block_counts: BTreeMap<String, usize>,
    /// The algebraic loops and the nonlinear scalar blocks.
    pub loops: Vec<BlockReport>,
    /// `when` clauses (state events).
    pub when_clauses: usize,
    /// What the compiler assumed (start values used, units read as SI …).
    pub notes: Vec<String>,
}

impl CheckReport {
    /// The report of a model: `flat` as flattened, `structure` as analysed, `blocks` with
    /// whether each is affine in its unknowns, `clock` whether time is a state.
    pub(crate) fn new(flat: &Flat, structure: &Structure, blocks: &[(&[usize], &[usize], bool)], clock: bool) -> CheckReport {
        let instances = instance_counts(flat);
        let kept = structure.equations.len();
        let written = flat.equations.len();
        let differentiated = structure.index_reduction.iter().filter(|s| s.starts_with("differentiated")).count();
        // equations after alias elimination = written − trivial + differentiated
        let trivial_equations = (written + differentiated).saturating_sub(kept);
        let states = structure
            .states
            .iter()
            .map(|&s| {
                let var = &structure.vars[s];
                StateChoice {
                    name: var.name.clone(),
                    unit: var.unit.clone(),
                    start: var.start.unwrap_or(0.0),
                    reason: state_reason(flat, structure, s),
                }
            })
            .collect();
        let mut block_counts = BTreeMap::new();
        let mut loops = Vec::new();
        for &(eqs, unknowns, affine) in blocks {
            let kind = match (unknowns.len(), affine) {
                (1, true) => BlockKind::Explicit,
                (1, false) => BlockKind::NonlinearScalar,
                (_, true) => BlockKind::LinearLoop,
                (_, false) => BlockKind::NonlinearLoop,
            };
            *block_counts.entry(kind.key().to_string()).or_insert(0) += 1;
            if kind != BlockKind::Explicit {
                loops.push(BlockReport {
                    kind,
                    unknowns: unknowns.iter().map(|&u| structure.vars[u].name.clone()).collect(),
                    equations: eqs.iter().map(|&e| equation_text(&structure.equations[e])).collect(),
                });
            }
        }
        CheckReport {
            class: flat.class.clone(),
            equations: written,
            unknowns: flat.vars.len(),
            parameters: flat.parameters.len(),
            trivial_equations,
            initial_equations: flat.initial.len(),
            instances,
            states,
            clock_state: clock,
            index_reductions: structure.index_reduction.clone(),
            block_counts,
            loops,
            when_clauses: flat.whens.len(),
            notes: flat.notes.clone(),
        }
    }

    /// The report as text, one fact per line, as `measbot-cli check` prints it.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        let mut line = |s: String| {
            out.push_str(&s);
            out.push('\n');
        };
        line(format!(
            "Class {} has {} equation(s) and {} variable(s); {} of these equations are trivial (removed by alias elimination); {} parameter(s) and constant(s), {} initial equation(s).",
            self.class, self.equations, self.unknowns, self.trivial_equations, self.parameters, self.initial_equations
        ));
        line("Equations and unknowns per instance:".into());
        for c in &self.instances {
            let name = if c.instance.is_empty() { "(the class itself)" } else { &c.instance };
            line(format!("  {name}: {} equation(s), {} unknown(s)", c.equations, c.unknowns));
        }
        line(format!(
            "{} state(s){}:",
            self.states.len(),
            if self.clock_state { " and time" } else { "" }
        ));
        for s in &self.states {
            let unit = if s.unit.is_empty() {
                String::new()
            } else {
                format!(" [{}]", s.unit)
            };
            line(format!("  {}{unit}, start {}: {}", s.name, s.start, s.reason));
        }
        if self.index_reductions.is_empty() {
            line("Index reduction: none needed (index 0 or 1).".into());
        } else {
            line("Index reduction (Pantelides, dummy derivatives):".into());
            for r in &self.index_reductions {
                line(format!("  {r}"));
            }
        }
        let counts: Vec<String> = self
            .block_counts
            .iter()
            .map(|(k, n)| format!("{n} {}", k.replace('_', " ")))
            .collect();
        line(format!("Blocks (BLT order): {}.", counts.join(", ")));
        for b in &self.loops {
            let how = match b.kind {
                BlockKind::Explicit => "solved explicitly",
                BlockKind::NonlinearScalar => "one nonlinear equation, Newton with its exact derivative",
                BlockKind::LinearLoop => "linear algebraic loop, LU each evaluation",
                BlockKind::NonlinearLoop => "nonlinear algebraic loop, Newton with dual-number Jacobians",
            };
            line(format!("  {} ({how}):", b.unknowns.join(", ")));
            for e in &b.equations {
                line(format!("    {e}"));
            }
        }
        if self.when_clauses > 0 {
            line(format!(
                "{} when-clause(s), located as state events by the solver.",
                self.when_clauses
            ));
        }
        for n in &self.notes {
            line(format!("Note: {n}"));
        }
        out
    }
}

/// An equation as written, with the instance it is in.
fn equation_text(e: &super::flatten::FlatEq) -> String {
    if e.instance.is_empty() {
        format!("{} (line {})", e.text, e.pos.line)
    } else {
        format!("{} (in {})", e.text, e.instance)
    }
}

/// Why state `s` is one: `der(s)` written in an equation, or the index reduction's choice.
fn state_reason(flat: &Flat, structure: &Structure, s: usize) -> String {
    use super::expr::FExpr;
    let select = match structure.vars[s].state_select {
        5 => " (stateSelect = always)",
        4 => " (stateSelect = prefer)",
        _ => "",
    };
    // the flat variables whose alias root is s (s itself among them)
    let roots_to_s = |k: usize| k == s || matches!(super::structure::resolve(&structure.aliases, k), Alias::Of { var, .. } if var == s);
    let written = flat.equations.iter().find(|e| {
        let mut found = false;
        e.residual.visit(&mut |leaf| {
            if let FExpr::Der(k) = leaf {
                found |= *k < flat.vars.len() && roots_to_s(*k);
            }
        });
        found
    });
    match written {
        Some(e) => format!("its derivative appears in {}{select}", equation_text(e)),
        None => format!(
            "its derivative appears only in equations the index reduction differentiated; the dummy-derivative choice kept it{select}"
        ),
    }
}
