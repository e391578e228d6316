//! "Compare with measbot's model": a built model against a built-in scenario's, signal by
//! signal, both simulated through the same import and solver on the same time grid; and one
//! subsystem of the student's against measbot's on one test bench ([`part`]: the motor alone,
//! the belt alone, the screw and arm alone).

use super::decomposition::Part;
use super::document::{Document, EditError};
use super::starters::build;
use crate::elements::{Domain, PortKind};
use crate::modelica::msl::ClassRole;
use crate::modelica::{import_file, ImportError, ImportedModel, SimSettings};
use crate::params::{ParamKey as K, Parameters};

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

/// One subsystem of the student's compared with measbot's ("Compare with measbot's robot",
/// part by part): both on the same test bench, simulated by the same import and solver.
#[derive(Clone, Debug)]
pub struct PartComparison {
    /// The part compared.
    pub part: Part,
    /// The student's model (`RobotLab.Belt`).
    pub student: String,
    /// What the bench does, in words.
    pub bench: String,
    /// The compared signals (the bench's and, for classes that occur once in each part, the
    /// part's own).
    pub signals: Vec<Compared>,
}

impl PartComparison {
    /// The largest difference relative to its signal's peak, over every compared signal.
    pub fn largest_relative_difference(&self) -> f64 {
        self.signals
            .iter()
            .map(|c| {
                if c.reference_peak > 0.0 {
                    c.largest_difference / c.reference_peak
                } else {
                    c.largest_difference
                }
            })
            .fold(0.0, f64::max)
    }
}

/// A test bench for `part` model `class` in `d` (a new model, edited afterwards), with the part's
/// instance named `part`: the motor on the Task 1 voltage step (or, with `current_source`, the
/// 3.9 A current step) at 0.01 s with its shaft free; the belt and the screw driven at their
/// input flange by the motor's stall torque k_τ·3.9 A (times the belt's r_2/r_1 at the screw),
/// stepped at 0.01 s, the belt's output carrying the screw's inertia J_s. Returns the bench's
/// path, its stop time [s] and what it does.
fn bench(
    d: &mut Document,
    class: &str,
    name: &str,
    part: Part,
    current_source: bool,
    p: &Parameters,
) -> Result<(String, f64, String), EditError> {
    // the part's connectors by kind: its pins (p before n), its rotational flanges (input first)
    let (ports, _) = d.subsystem_interface(class);
    let named = |kind: fn(&PortKind) -> bool, first: &str| -> Vec<String> {
        let mut v: Vec<String> = ports.iter().filter(|p| kind(&p.1)).map(|p| p.0.clone()).collect();
        v.sort_by_key(|n| n != first);
        v
    };
    let pins = named(|k| *k == PortKind::Pin, "p");
    let flanges = named(|k| *k == PortKind::Flange(Domain::Rotational), "flange_a");
    let needs = |what: &str, ok: bool| {
        if ok {
            Ok(())
        } else {
            Err(EditError::new(
                class,
                format!("the test bench needs {what} as connectors of the subsystem"),
            ))
        }
    };
    match part {
        Part::Motor => needs("two pins and a rotational flange", pins.len() >= 2 && !flanges.is_empty())?,
        Part::Belt => needs("two rotational flanges", flanges.len() >= 2)?,
        _ => needs("a rotational flange", !flanges.is_empty())?,
    }
    let path = d.add_model(name)?;
    let inst = d.add_instance(class, [0.0, 0.0])?;
    d.rename(&inst, "part")?;
    let pin = |k: usize| format!("part.{}", pins[k]);
    let flange = |k: usize| format!("part.{}", flanges[k]);
    let stall_torque = p.get(K::MotorTorqueConstant) * p.get(K::InputCurrent);
    let (stop, text) = match part {
        Part::Motor => {
            let (src, path_s, param, value) = if current_source {
                (
                    "currentStep",
                    "Modelica.Electrical.Analog.Sources.StepCurrent",
                    "I",
                    p.get(K::InputCurrent),
                )
            } else {
                (
                    "voltageStep",
                    "Modelica.Electrical.Analog.Sources.StepVoltage",
                    "V",
                    p.get(K::InputVoltage),
                )
            };
            build(
                d,
                vec![
                    (src, path_s, [-60.0, 0.0], 3, false, vec![(param, value), ("startTime", 0.01)]),
                    (
                        "ground",
                        "Modelica.Electrical.Analog.Basic.Ground",
                        [-60.0, -40.0],
                        0,
                        false,
                        vec![],
                    ),
                ],
                &[],
            )?;
            // a StepVoltage drives its current out of p, MSL's StepCurrent out of n
            let (out, back) = if current_source { ("n", "p") } else { ("p", "n") };
            d.connect(&format!("{src}.{out}"), &pin(0))?;
            d.connect(&format!("{src}.{back}"), &pin(1))?;
            d.connect(&format!("{src}.{back}"), "ground.p")?;
            (
                0.1,
                format!(
                    "the motor alone, shaft free: a {} {} step at 0.01 s across p and n",
                    crate::params::fmt_num(value),
                    if current_source { "A current" } else { "V voltage" }
                ),
            )
        }
        Part::Belt | Part::ScrewArm => {
            let torque = if part == Part::Belt {
                stall_torque
            } else {
                stall_torque * p.get(K::BeltLargeDiscRadius) / p.get(K::BeltSmallDiscRadius)
            };
            build(
                d,
                vec![
                    (
                        "torqueStep",
                        "Modelica.Blocks.Sources.Step",
                        [-90.0, 0.0],
                        0,
                        false,
                        vec![("height", torque), ("startTime", 0.01)],
                    ),
                    (
                        "torque",
                        "Modelica.Mechanics.Rotational.Sources.Torque",
                        [-50.0, 0.0],
                        0,
                        false,
                        vec![],
                    ),
                ],
                &[("torqueStep.y", "torque.tau")],
            )?;
            d.connect("torque.flange", &flange(0))?;
            if part == Part::Belt {
                build(
                    d,
                    vec![(
                        "load",
                        "Modelica.Mechanics.Rotational.Components.Inertia",
                        [50.0, 0.0],
                        0,
                        false,
                        vec![("J", p.get(K::ScrewInertia))],
                    )],
                    &[],
                )?;
                d.connect(&flange(1), "load.flange_a")?;
            }
            (
                if part == Part::Belt { 0.1 } else { 0.5 },
                format!(
                    "{} alone: a torque step of {} N·m at 0.01 s on flange_a (the motor's k_τ·{} A{}){}",
                    part.name(),
                    crate::params::fmt_num(torque),
                    crate::params::fmt_num(p.get(K::InputCurrent)),
                    if part == Part::Belt { "" } else { " through the belt's r_2/r_1" },
                    if part == Part::Belt {
                        ", the screw's inertia J_s on flange_b"
                    } else {
                        ""
                    }
                ),
            )
        }
        Part::Source => return Err(EditError::new("current source", "not a subsystem to compare")),
    };
    d.set_experiment(stop, stop / 1000.0)?;
    Ok((path, stop, text))
}

/// Compares the student's model `class` of `part` (a subsystem of `doc`'s file) with measbot's
/// ([`super::starters::add_measbot_part`], the motor without inductance when `current_source`)
/// on the same [test bench](bench), signal by signal. The student's file is not changed.
pub fn part(doc: &Document, class: &str, part: Part, current_source: bool, p: &Parameters) -> Result<PartComparison, String> {
    let mut d = doc.clone();
    let fresh = |d: &Document, base: &str| {
        (1..)
            .map(|k| if k == 1 { base.to_string() } else { format!("{base}{k}") })
            .find(|n| !d.models().iter().any(|m| m.rsplit('.').next() == Some(n)))
            .unwrap_or_else(|| base.to_string())
    };
    let theirs_name = fresh(&d, &format!("Measbot{}", part.plan_class()));
    let theirs_class = super::starters::add_measbot_part(&mut d, part, &theirs_name, current_source, p).map_err(|e| e.to_string())?;
    let ours_bench = fresh(&d, "StudentBench");
    let (ours_path, stop, text) = bench(&mut d, class, &ours_bench, part, current_source, p).map_err(|e| e.to_string())?;
    let theirs_bench = fresh(&d, "MeasbotBench");
    let (theirs_path, _, _) = bench(&mut d, &theirs_class, &theirs_bench, part, current_source, p).map_err(|e| e.to_string())?;
    let ours = import_file(d.file(), Some(&ours_path), &[]).map_err(|e| format!("your {} on the test bench: {e}", class))?;
    let theirs = import_file(d.file(), Some(&theirs_path), &[]).map_err(|e| format!("measbot's {} on the test bench: {e}", part.name()))?;
    let signals = compare(&ours, &theirs, SimSettings::new(stop, stop / 1000.0)).map_err(|e| e.to_string())?;
    Ok(PartComparison {
        part,
        student: class.to_string(),
        bench: text,
        signals,
    })
}
