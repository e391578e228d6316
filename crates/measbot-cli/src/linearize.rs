//! `linearize`: the state space A, B, C, D of a scenario or a Modelica model (Preparation 1),
//! with the names and units of states, inputs and outputs, as text, JSON, MATLAB or NumPy.
//!
//! ```text
//! measbot-cli linearize --scenario motor-free-shaft
//! measbot-cli linearize --scenario robot-current-step --inputs i,T_load --outputs arm.position --format matlab
//! measbot-cli linearize --model robot.mo --outputs arm.s,motor.w --format numpy
//! ```

use crate::args::Args;
use crate::write_out;
use measbot_sim::analysis::state_space::{Selection, StateSpace, Variable};
use measbot_sim::modelica::import_with;

/// Runs the command: the state space of `--scenario` or `--model`, in `--format`.
pub fn run(a: &Args) -> Result<(), String> {
    let format = a.ss_format.as_deref().unwrap_or("text");
    if !matches!(format, "text" | "json" | "matlab" | "numpy") {
        return Err(format!("linearize: --format '{format}' is not one of text | json | matlab | numpy"));
    }
    if a.outputs.is_some() {
        return Err("linearize: the outputs are given by --outputs (not --output)".into());
    }
    let ss = match (&a.model, &a.scenario) {
        (Some(_), Some(_)) => return Err("linearize: give --model or --scenario, not both".into()),
        (Some(path), None) => of_model(a, path)?,
        (None, _) => {
            let run = crate::configured(a)?;
            let selection = Selection::from_lists(a.ss_inputs.as_deref(), a.ss_outputs.as_deref());
            StateSpace::of_run(&run, &selection).map_err(|e| format!("linearize: {e}"))?
        }
    };
    let text = match format {
        "json" => ss.to_json().map_err(|e| e.to_string())? + "\n",
        "matlab" => ss.to_matlab(),
        "numpy" => ss.to_numpy(),
        _ => ss.to_text(),
    };
    write_out(&text, a.out.as_deref())
}

/// The state space of a Modelica model: its outputs are MSL variable paths (by default every
/// state variable), each a combination of composer probes.
fn of_model(a: &Args, path: &str) -> Result<StateSpace, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
    let mut sets = Vec::new();
    for (k, v) in &a.sets {
        let x = measbot_sim::params::parse_number(k, v).map_err(|e| e.to_string())?;
        if !x.is_finite() {
            return Err(format!("{k} = {v}: the value must be a finite number"));
        }
        sets.push((k.clone(), x));
    }
    let model = import_with(&text, a.class.as_deref(), &sets).map_err(|e| format!("{path}: {e}"))?;
    let names: Vec<String> = match a.ss_outputs.as_deref() {
        Some(list) => list.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect(),
        None => model.default_outputs(),
    };
    let mut net = model.network.clone();
    let mut combined = Vec::new();
    let mut probes = Vec::new();
    for name in &names {
        let o = model.output(name).map_err(|e| format!("{path}: {e}"))?;
        let mut terms = Vec::new();
        for (t, (kind, coef)) in o.terms.iter().enumerate() {
            let probe = format!("#{}.{t} {}", combined.len(), o.name);
            net.probe(&probe, kind.clone()).map_err(|e| format!("{path}: {}: {e}", o.name))?;
            probes.push(probe.clone());
            terms.push((probe, *coef));
        }
        combined.push((
            Variable {
                name: o.name.clone(),
                unit: o.unit.to_string(),
            },
            terms,
        ));
    }
    let sys = net.compose().map_err(|e| format!("{path}: {e}"))?;
    let x0 = model.initial_state(&sys).map_err(|e| format!("{path}: {e}"))?;
    let selection = Selection {
        inputs: Selection::from_lists(a.ss_inputs.as_deref(), None).inputs,
        outputs: Some(probes),
        shaft: None,
    };
    let ss = StateSpace::build(&model.class, &net, &sys, &x0, &selection).map_err(|e| format!("linearize: {path}: {e}"))?;
    ss.combine_outputs(&combined).map_err(|e| format!("{path}: {e}"))
}
