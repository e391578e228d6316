//! The Modelica commands: `simulate --model FILE.mo` and `export --scenario NAME --format modelica`.

use crate::args::{Args, Format};
use crate::{write_out, write_to};
use measbot_sim::compile::{compile_source, prefer_importers_message};
use measbot_sim::modelica::{export_run, import_with, Experiment, ImportError, SimSettings};
use measbot_sim::scenario::Channel;

/// `simulate --model FILE.mo [--class …] [--output …] [--t-end S] [--dt S] [--set C.P=V]… [--format csv|json]`:
/// the file's model simulated and sampled; the CSV header names each variable with its unit
/// (`time [s],arm.s [m],…`). A model made of the library classes measbot maps onto its own
/// elements is composed by the one composer (exact ZOH where linear); any other model —
/// equations, `extends`, the student's own components — goes through the equation compiler
/// (`measbot_sim::compile`). Every problem is one line naming the file, line and column.
pub fn simulate(a: &Args) -> Result<(), String> {
    let path = a.model.as_deref().ok_or("missing --model FILE.mo")?;
    if a.scenario.is_some() {
        return Err("simulate: give --model or --scenario, not both".into());
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
    let sets = model_sets(a)?;
    let outputs: Vec<String> = a
        .outputs
        .as_deref()
        .map(|o| o.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect())
        .unwrap_or_default();
    // the equation compiler: for what the importer does not map, and for what the composer
    // refuses that equations express (an algebraic loop)
    // the equation compiler takes what the importer or the composer refuses (equations,
    // extends, an algebraic loop, body lengths, classes outside measbot's table)
    let compiled = |refused: &ImportError| -> Result<Sampled, String> {
        let model = match compile_source(&text, a.class.as_deref(), &sets) {
            Ok(m) => m,
            Err(e) if prefer_importers_message(refused, &e) => return Err(format!("{path}: {refused}")),
            Err(e) => return Err(format!("{path}: {e}")),
        };
        let (t_end, dt) = horizon(a, model.experiment.unwrap_or_default(), path)?;
        let defaults = SimSettings::new(t_end, dt);
        let run = model
            .simulate(&outputs, t_end, dt, defaults.method, defaults.tolerances)
            .map_err(|e| format!("{path}: {e}"))?;
        let mut notes = model.notes.clone();
        notes.push(format!(
            "compiled from its equations ({} states); solver: {}",
            model.state_names().len(),
            run.method
        ));
        Ok((model.class.clone(), run.times, run.channels, notes))
    };
    let (class, times, channels, notes) = match import_with(&text, a.class.as_deref(), &sets) {
        Ok(model) => {
            let (t_end, dt) = horizon(a, model.experiment.unwrap_or_default(), path)?;
            match model.simulate(&outputs, SimSettings::new(t_end, dt)) {
                Ok(sim) => (model.class.clone(), sim.times, sim.channels, model.notes.clone()),
                Err(e) if e.is_outside_the_importer() => compiled(&e)?,
                Err(e) => return Err(format!("{path}: {e}")),
            }
        }
        Err(e) => compiled(&e)?,
    };
    let text = match a.format.unwrap_or(Format::Csv) {
        Format::Csv => {
            return write_to(a.out.as_deref(), |w| {
                measbot_sim::scenario::write_channels_csv(w, &times, &channels)
            })
        }
        Format::Json => {
            let channels: Vec<serde_json::Value> = channels
                .iter()
                .map(|c| serde_json::json!({"name": c.name, "unit": c.unit, "values": c.values}))
                .collect();
            serde_json::json!({
                "model": path,
                "class": class,
                "times": times,
                "channels": channels,
                "notes": notes,
            })
            .to_string()
                + "\n"
        }
        _ => return Err("simulate: --format must be csv or json".into()),
    };
    write_out(&text, a.out.as_deref())
}

/// `check --model FILE.mo [--class C] [--set C.P=V]… [--format text|json]`: what the equation
/// compiler did with the model ([`measbot_sim::compile::CheckReport`]).
pub fn check(a: &Args) -> Result<(), String> {
    let path = a.model.as_deref().ok_or("check: missing --model FILE.mo")?;
    if a.scenario.is_some() {
        return Err("check: takes --model FILE.mo (a scenario is not compiled from text)".into());
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
    let sets = model_sets(a)?;
    let model = compile_source(&text, a.class.as_deref(), &sets).map_err(|e| format!("{path}: {e}"))?;
    let text = match a.format.unwrap_or(Format::Text) {
        Format::Text => model.check.to_text(),
        Format::Json => serde_json::to_string_pretty(&model.check).map_err(|e| format!("check: {e}"))? + "\n",
        _ => return Err("check: --format must be text or json".into()),
    };
    write_out(&text, a.out.as_deref())
}

/// A simulated model: its class, the sample times, the channels and the notes.
type Sampled = (String, Vec<f64>, Vec<Channel>, Vec<String>);

/// The horizon and sample step: --t-end/--dt, else the experiment annotation.
fn horizon(a: &Args, exp: Experiment, path: &str) -> Result<(f64, f64), String> {
    let t_end = match &a.t_end {
        Some(t) => number("t-end", t)?,
        None => exp
            .stop_time
            .map(|s| s - exp.start_time.unwrap_or(0.0))
            .ok_or(format!("{path}: the model has no experiment(StopTime = …): give --t-end S"))?,
    };
    let dt = match &a.dt {
        Some(t) => number("dt", t)?,
        None => exp.interval.unwrap_or(t_end / 500.0),
    };
    measbot_sim::solve::check_horizon(t_end, dt).map_err(|e| e.to_string())?;
    Ok((t_end, dt))
}

/// `export --scenario NAME --format modelica [--set KEY=VALUE]… [--out FILE]`: the scenario's
/// robot as a Modelica file (package Measbot with the system model).
pub fn export(a: &Args) -> Result<(), String> {
    match a.format {
        Some(Format::Modelica) => {}
        Some(Format::Fmu) => return crate::fmu::export(a),
        _ => return Err("export: give --format modelica or --format fmu".into()),
    }
    let run = crate::configured(a)?;
    let text = export_run(&run).map_err(|e| e.to_string())?;
    write_out(&text, a.out.as_deref())
}

/// A number as the rest of measbot reads it (decimal comma, digit groups), finite; the error
/// names the key.
/// The `--set C.P=V` overrides of a `--model` command, each a finite number ([`number`]).
pub(crate) fn model_sets(a: &Args) -> Result<Vec<(String, f64)>, String> {
    a.sets.iter().map(|(k, v)| Ok((k.clone(), number(k, v)?))).collect()
}

pub(crate) fn number(key: &str, text: &str) -> Result<f64, String> {
    let v = measbot_sim::params::parse_number(key, text).map_err(|e| e.to_string())?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{key} = {text}: the value must be a finite number"))
    }
}
