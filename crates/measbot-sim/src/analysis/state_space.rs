//! The state-space form of any composed model (Preparation 1):
//!
//! ẋ = A·x + B·u,   y = C·x + D·u,
//!
//! with the names and units of the states x, the physical inputs u (`u_m`, `T_load`, the arm's
//! gravity force, …; see [`crate::compose::inputs`]) and the outputs y (the probes, i.e. the plot
//! channels). A linear model gives its matrices exactly; a nonlinear one (saturating inductor,
//! tangent spring, PI controller with saturation, tachometer ripple) is linearised,
//! δẋ = A·δx + B·δu, δy = C·δx + D·δu about an [`OperatingPoint`]: the static equilibrium when
//! one exists ([`System::static_equilibrium`]), else the initial state with the input after the
//! step — said in words in [`OperatingPoint::why`].
//!
//! A = ∂f/∂x and the source's column of B are exact (dual numbers); a force's column of B is
//! ρ/M_b on the velocity of its body; C and D are differences of the outputs (unit steps for a
//! linear model, exact to rounding; central differences otherwise).
//!
//! Formats: [`StateSpace::to_text`] (aligned, labelled), JSON (serde), [`StateSpace::to_matlab`]
//! (`sys = ss(A, B, C, D)` with names and units) and [`StateSpace::to_numpy`].

use crate::compose::{ExternalInput, InputKind, Network, System};
use crate::error::{SimError, SolveStage};
use crate::modelica::{ImportError, ImportedModel};
use crate::robot;
use crate::scenario::Run;
use nalgebra::DMatrix;
use std::fmt::Write;

/// A named quantity: a state, an input or an output.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Variable {
    /// Name (`motor.current`, `T_load`, `arm.position`).
    pub name: String,
    /// SI unit (`A`, `N·m`, `m`; `1` for a block's signal, a plain number).
    pub unit: String,
}

/// Where a nonlinear model was linearised: δx = x − x₀, δu = u − u₀.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct OperatingPoint {
    /// x₀, in the order of [`StateSpace::states`].
    pub states: Vec<f64>,
    /// u₀, in the order of [`StateSpace::inputs`].
    pub inputs: Vec<f64>,
    /// Which point this is and why, in words.
    pub why: String,
}

/// Which inputs and outputs a state space has.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Selection {
    /// Input names ([`System::external_input`]: `u_m`, `T_load`, `arm.gravity`, a flange port
    /// for an external force there); `None`: the model's inputs ([`System::external_inputs`]).
    pub inputs: Option<Vec<String>>,
    /// Output (probe) names; `None`: every probe. For [`StateSpace::of_imported`]: MSL variable
    /// paths (`arm.s`, `motor.w`); `None`: every state variable.
    pub outputs: Option<Vec<String>>,
    /// The motor shaft `T_load` acts on; `None`: the flange of the EMF.
    pub shaft: Option<String>,
}

impl Selection {
    /// A selection from comma-separated lists (`"u_m,T_load"`, `"motor.speed"`); empty items are
    /// skipped, a missing list means the defaults.
    pub fn from_lists(inputs: Option<&str>, outputs: Option<&str>) -> Selection {
        let split = |s: &str| -> Vec<String> { s.split(',').map(|x| x.trim().to_string()).filter(|x| !x.is_empty()).collect() };
        Selection {
            inputs: inputs.map(split),
            outputs: outputs.map(split),
            shaft: None,
        }
    }
}

fn rows<S: serde::Serializer>(m: &DMatrix<f64>, s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(m.nrows()))?;
    for r in 0..m.nrows() {
        let row: Vec<f64> = m.row(r).iter().copied().collect();
        seq.serialize_element(&row)?;
    }
    seq.end()
}

/// The state-space matrices of a model with the names and units of every row and column.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StateSpace {
    /// What model this is (scenario name or Modelica class).
    pub model: String,
    /// The states x, in the composer's order.
    pub states: Vec<Variable>,
    /// The inputs u.
    pub inputs: Vec<Variable>,
    /// What each input is, with its sign convention (aligned with `inputs`).
    pub input_descriptions: Vec<String>,
    /// The outputs y.
    pub outputs: Vec<Variable>,
    /// A = ∂ẋ/∂x, n×n, rows as arrays in JSON.
    #[serde(serialize_with = "rows")]
    pub a: DMatrix<f64>,
    /// B = ∂ẋ/∂u, n×m.
    #[serde(serialize_with = "rows")]
    pub b: DMatrix<f64>,
    /// C = ∂y/∂x, p×n.
    #[serde(serialize_with = "rows")]
    pub c: DMatrix<f64>,
    /// D = ∂y/∂u, p×m.
    #[serde(serialize_with = "rows")]
    pub d: DMatrix<f64>,
    /// Where a nonlinear model was linearised (`None` for a linear one).
    pub operating_point: Option<OperatingPoint>,
    /// True when f is linear and the outputs affine: the matrices are exact everywhere.
    pub linear: bool,
}

/// A unit as shown: `1` for a block's signal, a plain number (no unit).
fn unit_text(unit: &str) -> String {
    if unit.is_empty() {
        "1".into()
    } else {
        unit.to_string()
    }
}

/// One entry with 4 significant digits (`-3.392e2`, `0`): what the app's grids and the text
/// format show.
pub fn entry_text(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:.3e}")
    }
}

/// Full precision that reads back to the same f64, valid in MATLAB and Python (`-3.3923e2`).
fn exact(v: f64) -> String {
    format!("{v:e}")
}

/// ∂y/∂x of every probe at (x, u): for an affine output map unit steps from the origin,
/// y(e_j, 0) − y(0, 0) (exact to rounding); central differences at (x, u) otherwise.
fn output_jacobian(sys: &System, x: &[f64], u: &[f64], affine: bool) -> DMatrix<f64> {
    let (n, m) = (sys.n(), sys.probes.len());
    let mut c = DMatrix::zeros(m, n);
    let (mut yp, mut ym) = (vec![0.0; m], vec![0.0; m]);
    let (zero_x, zero_u) = (vec![0.0; n], vec![0.0; u.len()]);
    let x = if affine { &zero_x[..] } else { x };
    let mut xp = x.to_vec();
    let mut y0 = vec![0.0; m];
    if affine {
        sys.outputs(x, &zero_u, &mut y0);
    }
    for j in 0..n {
        if affine {
            xp[j] = 1.0;
            sys.outputs(&xp, &zero_u, &mut yp);
            for k in 0..m {
                c[(k, j)] = yp[k] - y0[k];
            }
        } else {
            let h = 1e-6 * x[j].abs().max(1e-3);
            xp[j] = x[j] + h;
            sys.outputs(&xp, u, &mut yp);
            xp[j] = x[j] - h;
            sys.outputs(&xp, u, &mut ym);
            for k in 0..m {
                c[(k, j)] = (yp[k] - ym[k]) / (2.0 * h);
            }
        }
        xp[j] = x[j];
    }
    c
}

impl StateSpace {
    /// The state space of `sys`, composed from `net`, with the inputs and outputs of `selection`.
    /// `x0` is the model's initial state (the operating point of a nonlinear model without a
    /// static equilibrium); `model` names it. Unknown input or output names are an error listing
    /// the valid ones.
    pub fn build(model: &str, net: &Network, sys: &System, x0: &[f64], selection: &Selection) -> Result<StateSpace, SimError> {
        if x0.len() != sys.n() {
            return Err(SimError::invalid_model(
                "state space",
                format!("the initial state has {} entries, the model {} states", x0.len(), sys.n()),
            ));
        }
        let load_torque = |sys: &System| -> Result<Option<ExternalInput>, SimError> {
            match &selection.shaft {
                Some(shaft) => sys.load_torque_input(net, shaft).map(Some),
                None => Ok(None),
            }
        };
        let catalogue = sys.external_inputs(net)?;
        let inputs: Vec<ExternalInput> = match &selection.inputs {
            None => {
                let mut list = catalogue.clone();
                if let Some(t) = load_torque(sys)? {
                    list.retain(|i| i.name != t.name);
                    list.push(t);
                }
                list
            }
            Some(names) => {
                let mut list = Vec::new();
                for name in names {
                    let input = match load_torque(sys)? {
                        Some(t) if t.name == name.trim() => t,
                        _ => sys.external_input(net, name)?,
                    };
                    if list.iter().any(|i: &ExternalInput| i.name == input.name) {
                        return Err(SimError::invalid_model(
                            format!("input {}", input.name),
                            "named twice in the list of inputs",
                        ));
                    }
                    list.push(input);
                }
                list
            }
        };
        let probe_index = |name: &str| -> Result<usize, SimError> {
            sys.probes.iter().position(|p| p.name == name.trim()).ok_or_else(|| {
                SimError::invalid_model(
                    format!("output {name}"),
                    format!(
                        "no such output: the model's outputs are {}",
                        sys.probes.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join(", ")
                    ),
                )
            })
        };
        let outputs: Vec<usize> = match &selection.outputs {
            None => (0..sys.probes.len()).collect(),
            Some(names) => names.iter().map(|n| probe_index(n)).collect::<Result<_, _>>()?,
        };

        let nonlinear = sys.nonlinear_elements();
        let linear = sys.is_linear() && sys.affine_outputs().is_some();
        // the input after the step (right-continuous at the step time)
        let mut u = sys.input(sys.signal.time).to_vec();
        let source = catalogue.iter().find(|i| i.kind == InputKind::Source);
        let source_text = |u0: f64| match source {
            Some(s) => format!("{} = {} {}", s.name, crate::params::fmt_num(u0), s.unit),
            None => "no source".to_string(),
        };
        let (x_op, why) = if linear {
            (x0.to_vec(), None)
        } else {
            let what = if nonlinear.is_empty() {
                "nonlinear model".to_string()
            } else {
                format!("nonlinear model ({})", nonlinear.join("; "))
            };
            let anchor = sys.bodies.len().checked_sub(1).and_then(|b| sys.body_flange(b));
            let equilibrium = match anchor {
                Some(a) => sys.static_equilibrium(a).map(|e| (a, e)),
                None => Err(SimError::invalid_model("static equilibrium", "the model has no moving body")),
            };
            match equilibrium {
                Ok((anchor, e)) => {
                    if source.is_some() {
                        u[0] = e.holding_input;
                    }
                    let why = format!(
                        "{what}: linearised at its static equilibrium, where every velocity is zero and {} holds it still (f(x₀, u₀) = 0; positions from {} at 0)",
                        source_text(u[0]),
                        sys.flange_name(anchor).unwrap_or("the anchor")
                    );
                    (e.state, Some(why))
                }
                Err(e) => {
                    let why = format!(
                        "{what}: no static equilibrium ({e}), so linearised at the initial state with the input after the step ({})",
                        source_text(u[0])
                    );
                    (x0.to_vec(), Some(why))
                }
            }
        };

        let (n, m, p) = (sys.n(), inputs.len(), outputs.len());
        let (a, _) = sys.jacobians(&x_op, &u);
        let mut b = DMatrix::zeros(n, m);
        let mut d = DMatrix::zeros(p, m);
        for (k, input) in inputs.iter().enumerate() {
            let column = sys.input_column(input, &x_op, &u)?;
            for (r, v) in column.iter().enumerate() {
                b[(r, k)] = *v;
            }
            let out_column = sys.input_output_column(input, &x_op, &u)?;
            for (r, &o) in outputs.iter().enumerate() {
                d[(r, k)] = out_column[o];
            }
        }
        let c_all = output_jacobian(sys, &x_op, &u, linear);
        let c = DMatrix::from_fn(p, n, |r, j| c_all[(outputs[r], j)]);
        for (name, mat) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            if mat.iter().any(|v| !v.is_finite()) {
                return Err(SimError::solve_failed(
                    SolveStage::Linearisation,
                    format!("the state-space matrix {name} is not finite at the operating point"),
                ));
            }
        }
        let operating_point = why.map(|why| OperatingPoint {
            states: x_op.clone(),
            inputs: inputs.iter().map(|i| sys.input_value(i, &u)).collect(),
            why,
        });
        Ok(StateSpace {
            model: model.to_string(),
            states: sys
                .states
                .iter()
                .map(|s| Variable {
                    name: s.name.clone(),
                    unit: unit_text(s.unit),
                })
                .collect(),
            input_descriptions: inputs.iter().map(|i| i.description.clone()).collect(),
            inputs: inputs
                .iter()
                .map(|i| Variable {
                    name: i.name.clone(),
                    unit: i.unit.to_string(),
                })
                .collect(),
            outputs: outputs
                .iter()
                .map(|&k| Variable {
                    name: sys.probes[k].name.clone(),
                    unit: unit_text(sys.probes[k].unit),
                })
                .collect(),
            a,
            b,
            c,
            d,
            operating_point,
            linear,
        })
    }

    /// The state space of a configured scenario run: its model and initial state, `T_load` on
    /// the motor shaft [`robot::motor::SHAFT`] (unless `selection` names another shaft). Default
    /// inputs: the source (`u_m`, `i` or `i_ref`), the arm's gravity force (robot) and `T_load`.
    pub fn of_run(run: &Run, selection: &Selection) -> Result<StateSpace, SimError> {
        let model = run.model()?;
        let net = robot::network(&run.params, &run.fidelity)?;
        let mut selection = selection.clone();
        if selection.shaft.is_none() {
            selection.shaft = Some(robot::motor::SHAFT.to_string());
        }
        StateSpace::build(run.scenario.name(), &net, &model.system, &model.x0, &selection)
    }

    /// The state space of an imported Modelica model (`measbot-cli linearize --model`, the
    /// workbench): its outputs are MSL variable paths ([`ImportedModel::output`], by default
    /// [`ImportedModel::default_outputs`]), each a combination of probes; `T_load` acts on the
    /// EMF's flange unless `selection.shaft` names another. The initial state from the model's
    /// start values. Errors name the variable or input and, where known, the line.
    pub fn of_imported(model: &ImportedModel, selection: &Selection) -> Result<StateSpace, ImportError> {
        let problem = |e: SimError| ImportError {
            line: 0,
            column: 0,
            element: String::new(),
            problem: e.to_string(),
        };
        let names = match &selection.outputs {
            Some(list) => list.clone(),
            None => model.default_outputs(),
        };
        let mut net = model.network.clone();
        let mut combined = Vec::new();
        let mut probes = Vec::new();
        for name in &names {
            let o = model.output(name.trim())?;
            let mut terms = Vec::new();
            for (t, (kind, coef)) in o.terms.iter().enumerate() {
                // a name no Modelica path has: `#` starts no identifier
                let probe = format!("#{}.{t} {}", combined.len(), o.name);
                net.probe(&probe, kind.clone()).map_err(|e| ImportError {
                    element: o.name.clone(),
                    ..problem(e)
                })?;
                probes.push(probe.clone());
                terms.push((probe, *coef));
            }
            combined.push((
                Variable {
                    name: o.name.clone(),
                    unit: unit_text(o.unit),
                },
                terms,
            ));
        }
        let sys = net.compose().map_err(problem)?;
        let x0 = model.initial_state(&sys)?;
        let probe_selection = Selection {
            inputs: selection.inputs.clone(),
            outputs: Some(probes),
            shaft: selection.shaft.clone(),
        };
        StateSpace::build(&model.class, &net, &sys, &x0, &probe_selection)
            .and_then(|ss| ss.combine_outputs(&combined))
            .map_err(problem)
    }

    /// The same state space with outputs that are linear combinations of its outputs:
    /// y'_r = Σ coef·y_k for the terms (name of y_k, coef) of each new output (a Modelica
    /// variable made of several probes). An unknown name is an error listing the outputs.
    pub fn combine_outputs(&self, outputs: &[(Variable, Vec<(String, f64)>)]) -> Result<StateSpace, SimError> {
        let (n, m) = (self.states.len(), self.inputs.len());
        let mut c = DMatrix::zeros(outputs.len(), n);
        let mut d = DMatrix::zeros(outputs.len(), m);
        for (r, (var, terms)) in outputs.iter().enumerate() {
            for (name, coef) in terms {
                let k = self.outputs.iter().position(|o| &o.name == name).ok_or_else(|| {
                    SimError::invalid_model(
                        format!("output {}", var.name),
                        format!(
                            "no output '{name}' to combine (the outputs are {})",
                            self.outputs.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", ")
                        ),
                    )
                })?;
                for j in 0..n {
                    c[(r, j)] += coef * self.c[(k, j)];
                }
                for j in 0..m {
                    d[(r, j)] += coef * self.d[(k, j)];
                }
            }
        }
        Ok(StateSpace {
            outputs: outputs.iter().map(|(v, _)| v.clone()).collect(),
            c,
            d,
            ..self.clone()
        })
    }

    /// The index of a state by name.
    pub fn state_index(&self, name: &str) -> Option<usize> {
        self.states.iter().position(|s| s.name == name)
    }

    /// The index of an input by name.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|s| s.name == name)
    }

    /// The index of an output by name.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|s| s.name == name)
    }

    /// The form in one line: exact, or linearised (δx = x − x₀).
    pub fn form(&self) -> &'static str {
        if self.linear {
            "ẋ = A·x + B·u,  y = C·x + D·u  (linear model: exact)"
        } else {
            "δẋ = A·δx + B·δu,  δy = C·δx + D·δu  (linearised: δx = x − x₀, δu = u − u₀)"
        }
    }

    /// Aligned text: the form, the operating point, the states, inputs and outputs with their
    /// units, and A, B, C, D with every row and column labelled `name [unit]` (4 significant
    /// digits).
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "State space of {}: {}", self.model, self.form());
        if let Some(op) = &self.operating_point {
            let _ = writeln!(s, "Operating point: {}", op.why);
        }
        let label = |v: &Variable| format!("{} [{}]", v.name, v.unit);
        let list = |s: &mut String, title: &str, sym: &str, vars: &[Variable], values: Option<&[f64]>, notes: Option<&[String]>| {
            let _ = writeln!(s, "\n{title} ({}):", vars.len());
            let w = vars.iter().map(|v| label(v).chars().count()).max().unwrap_or(0);
            for (k, v) in vars.iter().enumerate() {
                let l = label(v);
                let pad = " ".repeat(w - l.chars().count());
                let _ = write!(s, "  {sym}{:<3} {l}{pad}", k + 1);
                if let Some(values) = values {
                    let _ = write!(s, "  {sym}₀ = {}", entry_text(values[k]));
                }
                if let Some(notes) = notes {
                    let _ = write!(s, "  {}", notes[k]);
                }
                s.push('\n');
            }
        };
        let op = self.operating_point.as_ref();
        list(&mut s, "states x", "x", &self.states, op.map(|o| o.states.as_slice()), None);
        list(
            &mut s,
            "inputs u",
            "u",
            &self.inputs,
            op.map(|o| o.inputs.as_slice()),
            Some(&self.input_descriptions),
        );
        list(&mut s, "outputs y", "y", &self.outputs, None, None);
        let rows_x: Vec<String> = self
            .states
            .iter()
            .map(|v| format!("d{}/dt [{}]", v.name, per_second(&v.unit)))
            .collect();
        let rows_y: Vec<String> = self.outputs.iter().map(label).collect();
        let cols_x: Vec<String> = self.states.iter().map(label).collect();
        let cols_u: Vec<String> = self.inputs.iter().map(label).collect();
        for (name, m, r, c) in [
            ("A", &self.a, &rows_x, &cols_x),
            ("B", &self.b, &rows_x, &cols_u),
            ("C", &self.c, &rows_y, &cols_x),
            ("D", &self.d, &rows_y, &cols_u),
        ] {
            let _ = writeln!(s, "\n{name} ({}×{}):", m.nrows(), m.ncols());
            s.push_str(&matrix_text(m, r, c));
        }
        s
    }

    /// The JSON form (serde): names, units, matrices as arrays of rows, operating point.
    pub fn to_json(&self) -> Result<String, SimError> {
        serde_json::to_string_pretty(self).map_err(|e| SimError::invalid_model("state space", format!("JSON: {e}")))
    }

    /// MATLAB (Control System Toolbox) code: `A = [...]; B = ...; sys = ss(A, B, C, D);` with
    /// `StateName`, `StateUnit`, `InputName`, `InputUnit`, `OutputName`, `OutputUnit`, and
    /// `x0`, `u0` when linearised. Full precision.
    pub fn to_matlab(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "% measbot state space of {}: {}", self.model, self.form());
        if let Some(op) = &self.operating_point {
            let _ = writeln!(s, "% operating point: {}", op.why);
        }
        let mat = |m: &DMatrix<f64>| -> String {
            if m.nrows() == 0 || m.ncols() == 0 {
                return format!("zeros({}, {})", m.nrows(), m.ncols());
            }
            let rows: Vec<String> = (0..m.nrows())
                .map(|r| m.row(r).iter().map(|v| exact(*v)).collect::<Vec<_>>().join(", "))
                .collect();
            format!("[{}]", rows.join("; ...\n     "))
        };
        for (name, m) in [("A", &self.a), ("B", &self.b), ("C", &self.c), ("D", &self.d)] {
            let _ = writeln!(s, "{name} = {};", mat(m));
        }
        let _ = writeln!(s, "sys = ss(A, B, C, D);");
        let cell = |vals: Vec<&str>| -> String {
            if vals.is_empty() {
                return "cell(0, 1)".into();
            }
            let items: Vec<String> = vals.iter().map(|v| format!("'{}'", v.replace('\'', "''"))).collect();
            format!("{{{}}}", items.join("; "))
        };
        for (what, vars) in [("State", &self.states), ("Input", &self.inputs), ("Output", &self.outputs)] {
            let _ = writeln!(s, "sys.{what}Name = {};", cell(vars.iter().map(|v| v.name.as_str()).collect()));
            let _ = writeln!(s, "sys.{what}Unit = {};", cell(vars.iter().map(|v| v.unit.as_str()).collect()));
        }
        if let Some(op) = &self.operating_point {
            let col = |v: &[f64]| -> String {
                if v.is_empty() {
                    "zeros(0, 1)".into()
                } else {
                    format!("[{}]", v.iter().map(|x| exact(*x)).collect::<Vec<_>>().join("; "))
                }
            };
            let _ = writeln!(s, "x0 = {};  % operating point of the states", col(&op.states));
            let _ = writeln!(s, "u0 = {};  % operating point of the inputs", col(&op.inputs));
        }
        s
    }

    /// Python code with NumPy: `A`, `B`, `C`, `D` as `np.array`s, the names and units as lists
    /// (`state_names`, `state_units`, `input_names`, …), and `x0`, `u0` when linearised.
    pub fn to_numpy(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# measbot state space of {}: {}", self.model, self.form());
        if let Some(op) = &self.operating_point {
            let _ = writeln!(s, "# operating point: {}", op.why);
        }
        let _ = writeln!(s, "import numpy as np\n");
        let mat = |m: &DMatrix<f64>| -> String {
            if m.nrows() == 0 || m.ncols() == 0 {
                return format!("np.zeros(({}, {}))", m.nrows(), m.ncols());
            }
            let rows: Vec<String> = (0..m.nrows())
                .map(|r| format!("[{}]", m.row(r).iter().map(|v| exact(*v)).collect::<Vec<_>>().join(", ")))
                .collect();
            format!("np.array([\n    {},\n])", rows.join(",\n    "))
        };
        for (name, m) in [("A", &self.a), ("B", &self.b), ("C", &self.c), ("D", &self.d)] {
            let _ = writeln!(s, "{name} = {}", mat(m));
        }
        // a JSON string literal is a valid Python string literal
        let list = |vals: Vec<&str>| -> String {
            let items: Vec<String> = vals
                .iter()
                .map(|v| serde_json::to_string(v).unwrap_or_else(|_| "''".into()))
                .collect();
            format!("[{}]", items.join(", "))
        };
        for (what, vars) in [("state", &self.states), ("input", &self.inputs), ("output", &self.outputs)] {
            let _ = writeln!(s, "{what}_names = {}", list(vars.iter().map(|v| v.name.as_str()).collect()));
            let _ = writeln!(s, "{what}_units = {}", list(vars.iter().map(|v| v.unit.as_str()).collect()));
        }
        if let Some(op) = &self.operating_point {
            let vec = |v: &[f64]| format!("np.array([{}])", v.iter().map(|x| exact(*x)).collect::<Vec<_>>().join(", "));
            let _ = writeln!(s, "x0 = {}  # operating point of the states", vec(&op.states));
            let _ = writeln!(s, "u0 = {}  # operating point of the inputs", vec(&op.inputs));
        }
        s
    }
}

/// The unit of a rate: `A` → `A/s`, `m/s` → `m/s²`, `A·s` → `A`.
fn per_second(unit: &str) -> String {
    if let Some(u) = unit.strip_suffix("·s") {
        u.to_string()
    } else if unit.ends_with("/s") {
        format!("{unit}²")
    } else {
        format!("{unit}/s")
    }
}

/// A matrix as aligned text with row and column labels.
fn matrix_text(m: &DMatrix<f64>, rows: &[String], cols: &[String]) -> String {
    if m.nrows() == 0 || m.ncols() == 0 {
        return "  (empty)\n".into();
    }
    let cells: Vec<Vec<String>> = (0..m.nrows())
        .map(|r| (0..m.ncols()).map(|c| entry_text(m[(r, c)])).collect())
        .collect();
    let width = |c: usize| {
        cells
            .iter()
            .map(|row| row[c].chars().count())
            .chain(std::iter::once(cols[c].chars().count()))
            .max()
            .unwrap_or(0)
    };
    let widths: Vec<usize> = (0..m.ncols()).map(width).collect();
    let rw = rows.iter().map(|r| r.chars().count()).max().unwrap_or(0);
    let pad = |t: &str, w: usize| format!("{}{t}", " ".repeat(w.saturating_sub(t.chars().count())));
    let mut s = String::new();
    s.push_str(&" ".repeat(rw + 2));
    for (c, w) in widths.iter().enumerate() {
        s.push_str("  ");
        s.push_str(&pad(&cols[c], *w));
    }
    s.push('\n');
    for (r, row) in cells.iter().enumerate() {
        let l = &rows[r];
        s.push_str("  ");
        s.push_str(l);
        s.push_str(&" ".repeat(rw - l.chars().count()));
        for (c, w) in widths.iter().enumerate() {
            s.push_str("  ");
            s.push_str(&pad(&row[c], *w));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests;
