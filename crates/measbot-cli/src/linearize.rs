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
use measbot_sim::analysis::state_space::{Selection, StateSpace};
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
/// state variable).
fn of_model(a: &Args, path: &str) -> Result<StateSpace, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
    let sets = crate::modelica::model_sets(a)?;
    let model = import_with(&text, a.class.as_deref(), &sets).map_err(|e| format!("{path}: {e}"))?;
    let selection = Selection::from_lists(a.ss_inputs.as_deref(), a.ss_outputs.as_deref());
    StateSpace::of_imported(&model, &selection).map_err(|e| format!("linearize: {path}: {e}"))
}
