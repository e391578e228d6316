//! "Compare with measbot's model": a built model against a built-in scenario's, signal by
//! signal, both simulated through the same import and solver on the same time grid.

use crate::modelica::msl::ClassRole;
use crate::modelica::{ImportError, ImportedModel, SimSettings};

/// One compared signal.
#[derive(Clone, Debug)]
pub struct Compared {
    /// The variable in the built model (`arm.s`).
    pub ours: String,
    /// The matching variable in the reference model (`arm.s`, `motor.w`).
    pub theirs: String,
    /// Its unit.
    pub unit: &'static str,
    /// The reference's samples (on the built model's time grid).
    pub reference: Vec<f64>,
    /// max |ours − theirs| over the run.
    pub largest_difference: f64,
    /// max |theirs| over the run (the scale of the difference).
    pub reference_peak: f64,
}

/// The pairs of variables that mean the same in both models: a block diagram's integrator or
/// scope named `i`/`current` or `w`/`omega`/`speed` and the reference's loop current or shaft
/// speed; the same path where both have it; else — for a class that occurs exactly once in
/// each (one `RotationalEMF`, one `Mass`, one `Inductor`) — its variables under each model's
/// own name.
pub fn matching_variables(ours: &ImportedModel, theirs: &ImportedModel) -> Vec<(String, String)> {
    let vars = |role: ClassRole| -> &'static [&'static str] {
        match role {
            ClassRole::Mass => &["s", "v"],
            ClassRole::Inertia => &["w"],
            ClassRole::Emf => &["w", "i"],
            ClassRole::Inductor | ClassRole::SaturatingInductor => &["i"],
            ClassRole::Spring(_) | ClassRole::SpringDamper(_) | ClassRole::TanSpring => &["f"],
            ClassRole::Tachometer => &["u"],
            _ => &[],
        }
    };
    let mut out: Vec<(String, String)> = Vec::new();
    // a block diagram's signals mean what their names say: an integrator, transfer function or
    // scope named i (current) or w (omega, speed) is the reference's loop current or shaft
    // speed — the names of Preparation 1's states
    for c in &ours.components {
        let var = match c.class.role {
            ClassRole::Integrator | ClassRole::TransferFunction => "y",
            ClassRole::Scope => "u",
            _ => continue,
        };
        let quantity = match c.name.to_ascii_lowercase().as_str() {
            "i" | "current" => "i",
            "w" | "omega" | "speed" => "w",
            _ => continue,
        };
        let unique = |role: ClassRole| {
            let mut it = theirs.components.iter().filter(move |k| k.class.role == role);
            match (it.next(), it.next()) {
                (Some(k), None) => Some(k.name.clone()),
                _ => None,
            }
        };
        let target = match quantity {
            "i" => unique(ClassRole::Emf)
                .or_else(|| unique(ClassRole::Inductor))
                .map(|n| format!("{n}.i")),
            _ => unique(ClassRole::Emf)
                .map(|n| format!("{n}.w"))
                .or_else(|| unique(ClassRole::Inertia).map(|n| format!("{n}.w"))),
        };
        let path = format!("{}.{var}", c.name);
        if let Some(t) = target {
            if theirs.output(&t).is_ok() && !out.iter().any(|(_, b)| *b == t) {
                out.push((path, t));
            }
        }
    }
    for c in &ours.components {
        for v in vars(c.class.role) {
            let path = format!("{}.{v}", c.name);
            let other = if theirs.component(&c.name).is_some_and(|t| t.class.role == c.class.role) {
                Some(path.clone())
            } else {
                let one = |m: &ImportedModel| m.components.iter().filter(|k| k.class.role == c.class.role).count() == 1;
                (one(ours) && one(theirs))
                    .then(|| theirs.components.iter().find(|k| k.class.role == c.class.role))
                    .flatten()
                    .map(|k| format!("{}.{v}", k.name))
            };
            if let Some(o) = other {
                if ours.output(&path).is_ok() && theirs.output(&o).is_ok() && !out.iter().any(|(a, _)| *a == path) {
                    out.push((path, o));
                }
            }
        }
    }
    out
}

/// Simulates both models over `settings` and compares the [matching variables](matching_variables).
pub fn compare(ours: &ImportedModel, theirs: &ImportedModel, settings: SimSettings) -> Result<Vec<Compared>, ImportError> {
    let pairs = matching_variables(ours, theirs);
    let (a_names, b_names): (Vec<String>, Vec<String>) = pairs.iter().cloned().unzip();
    if pairs.is_empty() {
        return Ok(Vec::new());
    }
    let a = ours.simulate(&a_names, settings)?;
    let b = theirs.simulate(&b_names, settings)?;
    Ok(a.channels
        .iter()
        .zip(&b.channels)
        .map(|(x, y)| {
            let largest_difference = x.values.iter().zip(&y.values).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
            Compared {
                ours: x.name.clone(),
                theirs: y.name.clone(),
                unit: x.unit,
                reference_peak: y.values.iter().map(|v| v.abs()).fold(0.0, f64::max),
                reference: y.values.clone(),
                largest_difference,
            }
        })
        .collect())
}
