//! Starting points a student can open and change: the motor of Preparation 1 drawn from
//! integrators, gains and sums (Task 2's block diagram), built through the same editing API
//! the diagram editor uses, with the motor's data-sheet values as the model's own parameters
//! (so `1/L` is visible in the gain, not a number that hides where it came from).
//!
//! The diagram is Preparation 1's state-space form in the lab's symbols:
//!
//! di/dt = (u_m − R·i − k_τ·ω)/L,   dω/dt = (k_τ·i − b·ω − T_load)/J,
//!
//! forward path left to right (u_m → Σ → 1/L → ∫ = i → k_τ → Σ → 1/J → ∫ = ω), the feedback
//! gains R, k_τ and b below it pointing back, T_load a constant, two scopes on i and ω.

use super::decomposition::Part;
use super::document::{Document, EditError};
use crate::modelica::msl;
use crate::params::{fmt_num, ParamKey as K, Parameters};

/// A block of a starting point: (name, class path, centre, mirrored, modifiers as text).
type Placed<'a> = (&'a str, &'a str, [f64; 2], bool, &'a [(&'a str, String)]);

/// The motor's data-sheet values as the edited model's parameters R, L, k, J and b (the block
/// diagrams' gains refer to them by name).
fn motor_parameters(d: &mut Document, p: &Parameters) -> Result<(), EditError> {
    for (name, key) in [
        ("R", K::MotorResistance),
        ("L", K::MotorInductance),
        ("k", K::MotorTorqueConstant),
        ("J", K::MotorInertia),
        ("b", K::MotorFriction),
    ] {
        d.add_model_parameter(name, p.get(key))?;
    }
    Ok(())
}

/// Name of the Preparation 1 block model.
pub const PREPARATION1_MODEL: &str = "Preparation1Motor";

/// The block diagram of Preparation 1 with the motor parameters of `p` (R = `motor.resistance`,
/// L = `motor.inductance`, k_τ = `motor.torque_constant`, J = `motor.inertia`, b =
/// `motor.friction`) and the voltage step of the motor scenarios (`input.voltage` at 0.01 s).
/// T_load is a constant 0 N·m (Preparation 1's second input). `lock_shaft` sets 1/J's gain to
/// 0: Task 2's hint "by multiplying ω by zero the axle is fixed".
pub fn preparation1_motor(p: &Parameters, lock_shaft: bool) -> Result<Document, EditError> {
    let class = |path: &str| msl::lookup(path).ok_or_else(|| EditError::new(path, "not in the class table"));
    let mut d = Document::new("Lab", PREPARATION1_MODEL);
    motor_parameters(&mut d, p)?;
    let blocks: [Placed; 14] = [
        (
            "um",
            "Modelica.Blocks.Sources.Step",
            [-100.0, 0.0],
            false,
            &[("height", fmt_num(p.get(K::InputVoltage))), ("startTime", "0.01".into())],
        ),
        (
            "uL",
            "Modelica.Blocks.Math.Add3",
            [-70.0, 0.0],
            false,
            &[("k2", "-1".into()), ("k3", "-1".into())],
        ),
        ("invL", "Modelica.Blocks.Math.Gain", [-40.0, 0.0], false, &[("k", "1/L".into())]),
        ("i", "Modelica.Blocks.Continuous.Integrator", [-10.0, 0.0], false, &[]),
        ("torque", "Modelica.Blocks.Math.Gain", [20.0, 0.0], false, &[("k", "k".into())]),
        (
            "net",
            "Modelica.Blocks.Math.Add3",
            [50.0, 0.0],
            false,
            &[("k2", "-1".into()), ("k3", "-1".into())],
        ),
        (
            "invJ",
            "Modelica.Blocks.Math.Gain",
            [80.0, 0.0],
            false,
            &[("k", if lock_shaft { "0".into() } else { "1/J".into() })],
        ),
        ("w", "Modelica.Blocks.Continuous.Integrator", [110.0, 0.0], false, &[]),
        ("Ri", "Modelica.Blocks.Math.Gain", [-40.0, -30.0], true, &[("k", "R".into())]),
        ("backEmf", "Modelica.Blocks.Math.Gain", [20.0, -60.0], true, &[("k", "k".into())]),
        ("friction", "Modelica.Blocks.Math.Gain", [80.0, -30.0], true, &[("k", "b".into())]),
        (
            "Tload",
            "Modelica.Blocks.Sources.Constant",
            [20.0, -90.0],
            false,
            &[("k", "0".into())],
        ),
        ("current", "Measbot.Scope", [10.0, 30.0], false, &[]),
        ("speed", "Measbot.Scope", [140.0, 30.0], false, &[]),
    ];
    for (name, path, at, mirrored, mods) in blocks {
        let placed = d.add(class(path)?, at);
        d.rename(&placed, name)?;
        if mirrored {
            d.flip(name)?;
        }
        for (param, text) in mods {
            d.set_param_text(name, param, text)?;
        }
    }
    for (a, b) in [
        ("um.y", "uL.u1"),
        ("Ri.y", "uL.u2"),
        ("backEmf.y", "uL.u3"),
        ("uL.y", "invL.u"),
        ("invL.y", "i.u"),
        ("i.y", "Ri.u"),
        ("i.y", "torque.u"),
        ("i.y", "current.u"),
        ("torque.y", "net.u1"),
        ("friction.y", "net.u2"),
        ("Tload.y", "net.u3"),
        ("net.y", "invJ.u"),
        ("invJ.y", "w.u"),
        ("w.y", "friction.u"),
        ("w.y", "backEmf.u"),
        ("w.y", "speed.u"),
    ] {
        d.connect(a, b)?;
    }
    d.set_experiment(0.1, 1e-4)?;
    Ok(d)
}

// ---------------- the student's own build path (Preparation 9, Tasks 1–7) ----------------

/// The package the student's own robot grows in, step by step: `Task1Motor` (Task 1), the
/// subsystems `Motor` (Task 3), `Belt` (Task 5) and `ScrewArm` (Task 6), `Task4Motor` (Task 4)
/// and `Robot` (Preparation 9, Task 7). Each step's starter opens it as the student left it and
/// only adds what is missing.
pub const BUILD_PACKAGE: &str = "RobotLab";

/// A step of the lab that the student builds in the workbench.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BuildStep {
    /// Preparation 2: Preparation 1's motor from integrators, gains and sums (the sources, the
    /// scopes and the parameters given; the blocks are the student's).
    Prep2BlockDiagram,
    /// Task 1: the motor from components on a voltage step (`Task1Motor`).
    Task1Motor,
    /// Task 3: the motor as a reusable subsystem with pins and a flange (`Motor`).
    Task3Subsystem,
    /// Preparation 9: the plan — the subsystems `Motor`, `Belt`, `ScrewArm` with their flanges
    /// and the top model `Robot` they are assembled in.
    Prep9Plan,
    /// Task 4: the motor on an ideal current source (`Task4Motor`, a copy of the Task 1 test).
    Task4CurrentSource,
    /// Task 5: the belt transmission (`Belt`).
    Task5Belt,
    /// Task 6: the screw and the arm (`ScrewArm`).
    Task6ScrewArm,
    /// Task 7: the subsystems combined into the whole robot (`Robot`).
    Task7Robot,
    /// Seed 001 S1 Preparation 5 and ex. 5: the student writes the saturating coil as a class
    /// (`NonlinearInductor`, `extends OnePort`) and runs it in the motor beside measbot's
    /// `Measbot.SaturatingInductor` (`Ex5Motor`).
    Ex5NonlinearInductor,
}

/// Name of the Preparation 2 model in the build package.
pub const BLOCK_DIAGRAM_MODEL: &str = "BlockDiagram";

impl BuildStep {
    /// The button text of the step's starter.
    pub fn label(self) -> &'static str {
        match self {
            BuildStep::Prep2BlockDiagram => "Build the block diagram in the workbench",
            BuildStep::Task1Motor => "Build your motor in the workbench",
            BuildStep::Task3Subsystem => "Open your motor to make it a subsystem",
            BuildStep::Prep9Plan => "Open the plan of your robot in the workbench",
            BuildStep::Task4CurrentSource => "Open your motor for the current source",
            BuildStep::Task5Belt => "Build your belt transmission",
            BuildStep::Task6ScrewArm => "Build your screw and arm",
            BuildStep::Task7Robot => "Combine your subsystems into the robot",
            BuildStep::Ex5NonlinearInductor => "Write your nonlinear inductor",
        }
    }

    /// The button text of measbot's finished model of the step.
    pub fn measbots_label(self) -> &'static str {
        match self {
            BuildStep::Prep2BlockDiagram => "Show measbot's block diagram",
            BuildStep::Task1Motor | BuildStep::Task3Subsystem => "Show measbot's motor",
            BuildStep::Task4CurrentSource => "Show measbot's motor on the current source",
            BuildStep::Task5Belt => "Show measbot's belt transmission",
            BuildStep::Task6ScrewArm => "Show measbot's screw and arm",
            BuildStep::Prep9Plan | BuildStep::Task7Robot => "Show measbot's robot",
            BuildStep::Ex5NonlinearInductor => "Show measbot's nonlinear inductor",
        }
    }

    /// The step's number in the lab text (`Task 5`).
    pub fn number(self) -> &'static str {
        match self {
            BuildStep::Prep2BlockDiagram => "Preparation 2",
            BuildStep::Task1Motor => "Task 1",
            BuildStep::Task3Subsystem => "Task 3",
            BuildStep::Prep9Plan => "Preparation 9",
            BuildStep::Task4CurrentSource => "Task 4",
            BuildStep::Task5Belt => "Task 5",
            BuildStep::Task6ScrewArm => "Task 6",
            BuildStep::Task7Robot => "Task 7",
            BuildStep::Ex5NonlinearInductor => "001 S1 Prep. 5 and Ex. 5",
        }
    }

    /// The part of the robot the step builds (`None` for the block diagram and the whole robot).
    pub fn part(self) -> Option<Part> {
        match self {
            BuildStep::Task1Motor | BuildStep::Task3Subsystem | BuildStep::Task4CurrentSource => Some(Part::Motor),
            BuildStep::Task5Belt => Some(Part::Belt),
            BuildStep::Task6ScrewArm => Some(Part::ScrewArm),
            BuildStep::Prep2BlockDiagram | BuildStep::Prep9Plan | BuildStep::Task7Robot | BuildStep::Ex5NonlinearInductor => None,
        }
    }
}

/// Whether `doc` is the student's build package (a file with the package [`BUILD_PACKAGE`]).
pub fn is_build_package(doc: &Document) -> bool {
    doc.file().find_class(BUILD_PACKAGE).is_some()
}

/// The build step whose model the document edits, in the student's build package: the
/// starters' model names (`Task1Motor`, `Task4Motor`, `Robot`, `BlockDiagram`), else what the
/// model's name says (`Belt`, `MyScrewArm`, `Motor`); `None` outside the build package.
pub fn step_of(doc: &Document) -> Option<BuildStep> {
    let (package, name) = doc.class_path().rsplit_once('.')?;
    if package != BUILD_PACKAGE {
        return None;
    }
    Some(match name {
        BLOCK_DIAGRAM_MODEL => BuildStep::Prep2BlockDiagram,
        "Task1Motor" => BuildStep::Task1Motor,
        "Task4Motor" => BuildStep::Task4CurrentSource,
        EX5_MODEL => BuildStep::Ex5NonlinearInductor,
        n if n.to_ascii_lowercase().contains("robot") => BuildStep::Task7Robot,
        n => match Part::from_name(n)? {
            Part::Motor => BuildStep::Task3Subsystem,
            Part::Belt => BuildStep::Task5Belt,
            _ => BuildStep::Task6ScrewArm,
        },
    })
}

fn class(path: &str) -> Result<&'static crate::modelica::msl::MslClass, EditError> {
    msl::lookup(path).ok_or_else(|| EditError::new(path, "not in the class table"))
}

fn in_package(name: &str) -> String {
    format!("{BUILD_PACKAGE}.{name}")
}

/// A component to place: (name, class path, centre, turns of 90°, mirrored, parameters).
pub(super) type Piece<'a> = (&'a str, &'a str, [f64; 2], u8, bool, Vec<(&'a str, f64)>);

/// MSL's resistor.
pub(super) const RESISTOR: &str = "Modelica.Electrical.Analog.Basic.Resistor";
/// MSL's inductor.
pub(super) const INDUCTOR: &str = "Modelica.Electrical.Analog.Basic.Inductor";
/// MSL's electromotoric force (the motor's k_τ).
pub(super) const EMF: &str = "Modelica.Electrical.Analog.Basic.RotationalEMF";
/// MSL's electrical ground.
pub(super) const GROUND: &str = "Modelica.Electrical.Analog.Basic.Ground";
/// MSL's voltage step.
pub(super) const STEP_VOLTAGE: &str = "Modelica.Electrical.Analog.Sources.StepVoltage";
/// MSL's current step.
pub(super) const STEP_CURRENT: &str = "Modelica.Electrical.Analog.Sources.StepCurrent";
/// MSL's rotational inertia.
pub(super) const INERTIA: &str = "Modelica.Mechanics.Rotational.Components.Inertia";
/// MSL's rotational damper.
pub(super) const ROT_DAMPER: &str = "Modelica.Mechanics.Rotational.Components.Damper";
/// MSL's rotational frame.
pub(super) const ROT_FIXED: &str = "Modelica.Mechanics.Rotational.Components.Fixed";

/// The step that drives a motor — a StepVoltage of `input.voltage`, or with `current` a
/// StepCurrent of `input.current` (`voltageStep`, `currentStep`) — upright at (`x`, 0) and
/// stepping at `start_s`, with a `ground` under it at (`x`, −40); unconnected.
pub(super) fn step_source(current: bool, x: f64, start_s: f64, p: &Parameters) -> Vec<Piece<'static>> {
    let source = if current {
        (
            "currentStep",
            STEP_CURRENT,
            [x, 0.0],
            3,
            false,
            vec![("I", p.get(K::InputCurrent)), ("startTime", start_s)],
        )
    } else {
        (
            "voltageStep",
            STEP_VOLTAGE,
            [x, 0.0],
            3,
            false,
            vec![("V", p.get(K::InputVoltage)), ("startTime", start_s)],
        )
    };
    vec![source, ("ground", GROUND, [x, -40.0], 0, false, vec![])]
}

/// The robot's top model's source, in the edited model: Task 8's current step (3.9 A at 2 s,
/// `input.current` at `input.step_time`) with its `p` grounded, and the experiment of
/// robot-current-step.
fn robot_source(d: &mut Document, p: &Parameters) -> Result<(), EditError> {
    build(
        d,
        step_source(true, -90.0, p.get(K::InputStepTime), p),
        &[("currentStep.p", "ground.p")],
    )?;
    let run = crate::scenario::Run::new(crate::scenario::Scenario::RobotCurrentStep);
    d.set_experiment(run.t_end, run.dt)
}

/// Places `pieces` in the edited model and draws `wires`.
pub(super) fn build(d: &mut Document, pieces: Vec<Piece>, wires: &[(&str, &str)]) -> Result<(), EditError> {
    for (name, path, at, turns, mirrored, params) in pieces {
        let placed = d.add(class(path)?, at);
        d.rename(&placed, name)?;
        for _ in 0..turns {
            d.rotate(name)?;
        }
        if mirrored {
            d.flip(name)?;
        }
        for (param, v) in params {
            d.set_param(name, param, v)?;
        }
    }
    for (a, b) in wires {
        d.connect(a, b)?;
    }
    Ok(())
}

const PIN_P: &str = "Modelica.Electrical.Analog.Interfaces.PositivePin";
const PIN_N: &str = "Modelica.Electrical.Analog.Interfaces.NegativePin";
const ROT_A: &str = "Modelica.Mechanics.Rotational.Interfaces.Flange_a";
const ROT_B: &str = "Modelica.Mechanics.Rotational.Interfaces.Flange_b";

/// The connectors of `part` in the plan: the motor's pins `p`, `n` and shaft `flange_b`; the
/// belt's `flange_a` (from the motor) and `flange_b` (to the screw); the screw's `flange_a`.
fn plan_connectors(part: Part) -> Vec<Piece<'static>> {
    match part {
        Part::Motor => vec![
            ("p", PIN_P, [-90.0, 20.0], 0, false, vec![]),
            ("n", PIN_N, [-90.0, -20.0], 0, false, vec![]),
            ("flange_b", ROT_B, [90.0, 0.0], 0, false, vec![]),
        ],
        Part::Belt => vec![
            ("flange_a", ROT_A, [-90.0, 0.0], 0, false, vec![]),
            ("flange_b", ROT_B, [90.0, 0.0], 0, false, vec![]),
        ],
        Part::ScrewArm => vec![("flange_a", ROT_A, [-90.0, 0.0], 0, false, vec![])],
        Part::Source => vec![],
    }
}

/// Adds model `part.plan_class()` to the build package with the plan's connectors only (the
/// student fills it in); the edited model stays. Returns its path.
fn add_blank_part(d: &mut Document, part: Part) -> Result<String, EditError> {
    let back = d.class_path().to_string();
    let path = d.add_model(part.plan_class())?;
    build(d, plan_connectors(part), &[])?;
    d.open_class(&back)?;
    Ok(path)
}

/// The student's model of `part`, adding the plan's blank one when there is none.
fn ensure_part(d: &mut Document, part: Part, p: &Parameters) -> Result<String, EditError> {
    match super::decomposition::find_part(d, part, p) {
        Some(path) => Ok(path),
        None => add_blank_part(d, part),
    }
}

/// The voltage step of Task 1 on the edited model: a StepVoltage of the motor scenarios' height
/// (`input.voltage` at 0.01 s) with its `n` grounded.
fn voltage_step(d: &mut Document, p: &Parameters) -> Result<(), EditError> {
    build(d, step_source(false, -80.0, 0.01, p), &[("voltageStep.n", "ground.p")])
}

/// The file's model `name` of the build package, added by `make` when missing; then edited.
fn open_or_make(d: &mut Document, name: &str, make: impl FnOnce(&mut Document) -> Result<(), EditError>) -> Result<(), EditError> {
    let path = in_package(name);
    if d.file().find_class(&path).is_some() {
        return d.open_class(&path);
    }
    d.add_model(name)?;
    make(d)
}

/// The instance of model `model` in the edited model, placed at `at` when there is none.
fn ensure_instance(d: &mut Document, model: &str, at: [f64; 2]) -> Result<String, EditError> {
    if let Some(c) = d
        .components()
        .into_iter()
        .find(|c| c.kind == super::Kind::Subsystem(model.to_string()))
    {
        return Ok(c.name);
    }
    d.add_instance(model, at)
}

/// The top model of the robot: the student's subsystems (or the plan's blank ones) placed left
/// to right as in figure 1.3, with the ideal current source of Task 8 (3.9 A at 2 s) and its
/// ground — unconnected: the connections are the student's (Preparation 9, Task 7).
fn robot(d: &mut Document, p: &Parameters) -> Result<(), EditError> {
    let parts: Vec<String> = Part::SUBSYSTEMS
        .iter()
        .map(|part| ensure_part(d, *part, p))
        .collect::<Result<_, _>>()?;
    open_or_make(d, "Robot", |d| robot_source(d, p))?;
    for (k, part) in parts.iter().enumerate() {
        ensure_instance(d, part, [-45.0 + 45.0 * k as f64, 0.0])?;
    }
    Ok(())
}

/// Preparation 2's starter: the model parameters R, L, k, J, b (the data sheet's), the inputs
/// u_m (the voltage step) and T_load (0) and the scopes on i and ω — the integrators, gains and
/// sums between them are the student's.
fn block_diagram(d: &mut Document, p: &Parameters) -> Result<(), EditError> {
    motor_parameters(d, p)?;
    build(
        d,
        vec![
            (
                "um",
                "Modelica.Blocks.Sources.Step",
                [-100.0, 0.0],
                0,
                false,
                vec![("height", p.get(K::InputVoltage)), ("startTime", 0.01)],
            ),
            (
                "Tload",
                "Modelica.Blocks.Sources.Constant",
                [20.0, -90.0],
                0,
                false,
                vec![("k", 0.0)],
            ),
            ("current", "Measbot.Scope", [10.0, 30.0], 0, false, vec![]),
            ("speed", "Measbot.Scope", [140.0, 30.0], 0, false, vec![]),
        ],
        &[],
    )?;
    d.set_experiment(0.1, 1e-4)
}

/// Opens `step` on the student's own work: `student` when it is their build package (it is
/// kept as it is — their classes, parameters and layout), else a new one; only what the step
/// needs and is missing is added (the plan's blank subsystems, the Task 1 voltage step, the
/// robot's top model), and the step's model is the one edited.
pub fn open_step(step: BuildStep, student: Option<&Document>, p: &Parameters) -> Result<Document, EditError> {
    let mut d = match student.filter(|d| is_build_package(d)) {
        Some(d) => d.clone(),
        None if step == BuildStep::Prep2BlockDiagram => {
            let mut d = Document::new(BUILD_PACKAGE, BLOCK_DIAGRAM_MODEL);
            block_diagram(&mut d, p)?;
            d
        }
        None => fresh_package(p)?,
    };
    match step {
        BuildStep::Prep2BlockDiagram => open_or_make(&mut d, BLOCK_DIAGRAM_MODEL, |d| block_diagram(d, p))?,
        BuildStep::Task1Motor => open_or_make(&mut d, "Task1Motor", |d| {
            voltage_step(d, p)?;
            d.set_experiment(0.1, 1e-4)
        })?,
        BuildStep::Task3Subsystem => match super::decomposition::find_part(&d, Part::Motor, p) {
            Some(m) => d.open_class(&m)?,
            None if d.file().find_class(&in_package("Task1Motor")).is_some() => d.open_class(&in_package("Task1Motor"))?,
            None => {
                let m = add_blank_part(&mut d, Part::Motor)?;
                d.open_class(&m)?
            }
        },
        BuildStep::Task4CurrentSource => {
            let bench = in_package("Task4Motor");
            let task1 = in_package("Task1Motor");
            if d.file().find_class(&bench).is_some() {
                d.open_class(&bench)?;
            } else {
                if d.file().find_class(&task1).is_some() {
                    d.copy_model(&task1, "Task4Motor")?;
                } else {
                    d.add_model("Task4Motor")?;
                    voltage_step(&mut d, p)?;
                    d.set_experiment(0.1, 1e-4)?;
                }
                // a test without a motor (the Task 1 test before the motor went into it) gets
                // the student's Motor on its voltage step
                let holds_motor = d.components().iter().any(|c| {
                    matches!(c.kind, super::Kind::Subsystem(_))
                        || matches!(c.kind, super::Kind::Table(t) if t.role == crate::modelica::msl::ClassRole::Emf)
                });
                if !holds_motor {
                    let motor = ensure_part(&mut d, Part::Motor, p)?;
                    let inst = ensure_instance(&mut d, &motor, [0.0, 0.0])?;
                    let (ports, _) = d.subsystem_interface(&motor);
                    let pins: Vec<&String> = ports
                        .iter()
                        .filter(|x| x.1 == crate::elements::PortKind::Pin)
                        .map(|x| &x.0)
                        .collect();
                    if pins.len() >= 2 && d.component("voltageStep").is_some() {
                        d.connect("voltageStep.p", &format!("{inst}.{}", pins[0]))?;
                        d.connect("voltageStep.n", &format!("{inst}.{}", pins[1]))?;
                    }
                }
            }
        }
        BuildStep::Task5Belt | BuildStep::Task6ScrewArm => {
            let part = if step == BuildStep::Task5Belt { Part::Belt } else { Part::ScrewArm };
            let m = ensure_part(&mut d, part, p)?;
            d.open_class(&m)?;
        }
        BuildStep::Prep9Plan | BuildStep::Task7Robot => robot(&mut d, p)?,
        BuildStep::Ex5NonlinearInductor => ex5(&mut d, p)?,
    }
    Ok(d)
}

// ---------------- seed 001 S1 ex. 5: the student's nonlinear inductor ----------------

/// The student's saturating coil class of seed 001 S1 ex. 5, in the build package.
pub const NONLINEAR_INDUCTOR_CLASS: &str = "NonlinearInductor";
/// The model that runs it in the motor beside measbot's `Measbot.SaturatingInductor`.
pub const EX5_MODEL: &str = "Ex5Motor";

/// The coil class: `extends OnePort`, the parameters k₁ [Wb], k₂ [1/A], k₃ [1] at the lab's
/// values and the flux Φ [Wb] declared; its two equations (Φ = k₁·atan(k₂·i), dΦ/dt = k₃·v)
/// written only in measbot's (`solved`), a comment saying what is missing in the student's.
fn nonlinear_inductor(p: &Parameters, solved: bool) -> Result<crate::modelica::ClassDef, EditError> {
    let equations = if solved {
        "  Phi = k1*atan(k2*i);\n  der(Phi) = k3*v;\n"
    } else {
        "  // write the coil's two equations here: the flux Phi as a function of the current i,\n  // and how Phi changes with the voltage v (then the model is balanced and runs)\n"
    };
    let text = format!(
        "model {NONLINEAR_INDUCTOR_CLASS} \"{}\"\n  \
         extends Modelica.Electrical.Analog.Interfaces.OnePort;\n  \
         parameter Modelica.Units.SI.MagneticFlux k1 = {} \"Flux scale k1\";\n  \
         parameter Real k2(unit = \"1/A\") = {} \"Current scale k2\";\n  \
         parameter Real k3(unit = \"1\") = {} \"Voltage factor k3\";\n  \
         Modelica.Units.SI.MagneticFlux Phi \"Flux linkage\";\nequation\n{equations}end {NONLINEAR_INDUCTOR_CLASS};\n",
        if solved {
            "Saturating coil of seed 001 S1 ex. 5: Phi = k1*atan(k2*i), der(Phi) = k3*v"
        } else {
            "Saturating coil of seed 001 S1 ex. 5 (your equations)"
        },
        fmt_num(p.get(K::InductorK1)),
        fmt_num(p.get(K::InductorK2)),
        fmt_num(p.get(K::InductorK3)),
    );
    let mut file = crate::modelica::parse(&text).map_err(|e| EditError::new(NONLINEAR_INDUCTOR_CLASS, e.to_string()))?;
    Ok(file.classes.remove(0))
}

/// One motor branch of `Ex5Motor` at height `y`: resistor, `coil`, EMF, rotor inertia and
/// the bearing's damper to a fixed frame, from the voltage step to the ground (names suffixed
/// `suffix`); the coil is placed by `place_coil` (the student's class or measbot's).
fn motor_branch(
    d: &mut Document,
    y: f64,
    suffix: &str,
    coil: &str,
    place_coil: impl FnOnce(&mut Document, [f64; 2]) -> Result<(), EditError>,
    p: &Parameters,
) -> Result<(), EditError> {
    let n = |base: &str| format!("{base}{suffix}");
    let (resistor, emf, inertia, damper, fixed) = (n("resistor"), n("emf"), n("inertia"), n("damper"), n("fixed"));
    build(
        d,
        vec![
            (&resistor, RESISTOR, [-60.0, y], 0, false, vec![("R", p.get(K::MotorResistance))]),
            (&emf, EMF, [20.0, y - 10.0], 0, false, vec![("k", p.get(K::MotorTorqueConstant))]),
            (&inertia, INERTIA, [55.0, y - 10.0], 0, false, vec![("J", p.get(K::MotorInertia))]),
            (
                &damper,
                ROT_DAMPER,
                [90.0, y - 10.0],
                0,
                false,
                vec![("d", p.get(K::MotorFriction))],
            ),
            (&fixed, ROT_FIXED, [120.0, y - 10.0], 0, false, vec![]),
        ],
        &[],
    )?;
    place_coil(d, [-20.0, y])?;
    for (a, b) in [
        ("voltageStep.p".to_string(), format!("{resistor}.p")),
        (format!("{resistor}.n"), format!("{coil}.p")),
        (format!("{coil}.n"), format!("{emf}.p")),
        (format!("{emf}.n"), "ground.p".to_string()),
        (format!("{emf}.flange"), format!("{inertia}.flange_a")),
        (format!("{inertia}.flange_b"), format!("{damper}.flange_a")),
        (format!("{damper}.flange_b"), format!("{fixed}.flange")),
    ] {
        d.connect(&a, &b)?;
    }
    Ok(())
}

/// Ex. 5's starter on the edited build package: the class `NonlinearInductor` (the skeleton)
/// when the file has none, and `Ex5Motor` ([`ex5_model`]) when it has none.
fn ex5(d: &mut Document, p: &Parameters) -> Result<(), EditError> {
    let coil_path = in_package(NONLINEAR_INDUCTOR_CLASS);
    if d.file().find_class(&coil_path).is_none() {
        d.add_class(nonlinear_inductor(p, false)?)?;
    }
    open_or_make(d, EX5_MODEL, |d| ex5_model(d, &coil_path, p))
}

/// `Ex5Motor` in the edited (empty) model: the data-sheet motor on the voltage step
/// (input.voltage at 0.01 s) twice in parallel, once with the coil class `coil_path` as
/// `myCoil`, once with measbot's `Measbot.SaturatingInductor` as `measbotCoil` at the same
/// k₁, k₂, k₃, so one run compares them.
fn ex5_model(d: &mut Document, coil_path: &str, p: &Parameters) -> Result<(), EditError> {
    voltage_step(d, p)?;
    motor_branch(
        d,
        40.0,
        "",
        "myCoil",
        |d, at| {
            let placed = d.add_instance(coil_path, at)?;
            d.rename(&placed, "myCoil")
        },
        p,
    )?;
    motor_branch(
        d,
        -50.0,
        "2",
        "measbotCoil",
        |d, at| {
            let placed = d.add(class("Measbot.SaturatingInductor")?, at);
            d.rename(&placed, "measbotCoil")?;
            for (param, key) in [("k1", K::InductorK1), ("k2", K::InductorK2), ("k3", K::InductorK3)] {
                d.set_param("measbotCoil", param, p.get(key))?;
            }
            Ok(())
        },
        p,
    )?;
    d.set_experiment(0.1, 1e-4)
}

/// A build package with nothing of the student's yet: the Task 1 test of the motor.
fn fresh_package(p: &Parameters) -> Result<Document, EditError> {
    let mut d = Document::new(BUILD_PACKAGE, "Task1Motor");
    voltage_step(&mut d, p)?;
    d.set_experiment(0.1, 1e-4)?;
    Ok(d)
}

/// measbot's model of `part` as model `name` of the edited model's package, with the plan's
/// connectors: the motor (R, L unless `current_source`, EMF, J_m, b_m), the belt (J_1, b_1,
/// 1/r_1, k_b and d_b, 1/r_2, J_2, b_2) or the screw and arm (J_s, n_s, k_a and d_a, m, b_a,
/// the weight m·g). The edited model stays; returns the new model's path.
pub fn add_measbot_part(d: &mut Document, part: Part, name: &str, current_source: bool, p: &Parameters) -> Result<String, EditError> {
    let back = d.class_path().to_string();
    let path = d.add_model(name)?;
    let gear = "Modelica.Mechanics.Translational.Components.IdealGearR2T";
    // a spring `name` of stiffness `c_key` in the middle of the part, a SpringDamper when its
    // damping `d_key` is not 0 (both lab springs have d = 0 by default)
    let spring = |name: &'static str, c_key: K, d_key: K| -> Piece<'static> {
        let mut params = vec![("c", p.get(c_key))];
        let class = if p.get(d_key) > 0.0 {
            params.push(("d", p.get(d_key)));
            "Modelica.Mechanics.Translational.Components.SpringDamper"
        } else {
            "Modelica.Mechanics.Translational.Components.Spring"
        };
        (name, class, [0.0, 0.0], 0, false, params)
    };
    let mut pieces = plan_connectors(part);
    let wires: Vec<(&str, &str)> = match part {
        Part::Motor => {
            pieces.extend([
                (
                    "resistor",
                    RESISTOR,
                    [-60.0, 20.0],
                    0,
                    false,
                    vec![("R", p.get(K::MotorResistance))],
                ),
                ("emf", EMF, [20.0, 0.0], 0, false, vec![("k", p.get(K::MotorTorqueConstant))]),
                ("inertia", INERTIA, [55.0, 0.0], 0, false, vec![("J", p.get(K::MotorInertia))]),
                ("damper", ROT_DAMPER, [55.0, -35.0], 3, false, vec![("d", p.get(K::MotorFriction))]),
                ("fixed", ROT_FIXED, [55.0, -60.0], 0, false, vec![]),
            ]);
            if !current_source {
                pieces.push((
                    "inductor",
                    INDUCTOR,
                    [-25.0, 20.0],
                    0,
                    false,
                    vec![("L", p.get(K::MotorInductance))],
                ));
            }
            let mut w = vec![
                ("p", "resistor.p"),
                ("emf.n", "n"),
                ("emf.flange", "inertia.flange_a"),
                ("inertia.flange_b", "flange_b"),
                ("damper.flange_a", "inertia.flange_a"),
                ("damper.flange_b", "fixed.flange"),
            ];
            if current_source {
                w.push(("resistor.n", "emf.p"));
            } else {
                w.extend([("resistor.n", "inductor.p"), ("inductor.n", "emf.p")]);
            }
            w
        }
        Part::Belt => {
            pieces.extend([
                (
                    "smallDisc",
                    INERTIA,
                    [-60.0, 0.0],
                    0,
                    false,
                    vec![("J", p.get(K::BeltSmallDiscInertia))],
                ),
                (
                    "smallFriction",
                    ROT_DAMPER,
                    [-60.0, -35.0],
                    3,
                    false,
                    vec![("d", p.get(K::BeltSmallDiscFriction))],
                ),
                ("smallFixed", ROT_FIXED, [-60.0, -60.0], 0, false, vec![]),
                (
                    "smallGear",
                    gear,
                    [-30.0, 0.0],
                    0,
                    false,
                    vec![("ratio", 1.0 / p.get(K::BeltSmallDiscRadius))],
                ),
                spring("belt", K::BeltStiffness, K::BeltDamping),
                (
                    "largeGear",
                    gear,
                    [30.0, 0.0],
                    0,
                    true,
                    vec![("ratio", 1.0 / p.get(K::BeltLargeDiscRadius))],
                ),
                (
                    "largeDisc",
                    INERTIA,
                    [60.0, 0.0],
                    0,
                    false,
                    vec![("J", p.get(K::BeltLargeDiscInertia))],
                ),
                (
                    "largeFriction",
                    ROT_DAMPER,
                    [60.0, -35.0],
                    3,
                    false,
                    vec![("d", p.get(K::BeltLargeDiscFriction))],
                ),
                ("largeFixed", ROT_FIXED, [60.0, -60.0], 0, false, vec![]),
            ]);
            vec![
                ("flange_a", "smallDisc.flange_b"),
                ("smallDisc.flange_a", "smallGear.flangeR"),
                ("smallFriction.flange_a", "smallDisc.flange_a"),
                ("smallFriction.flange_b", "smallFixed.flange"),
                ("smallGear.flangeT", "belt.flange_a"),
                ("belt.flange_b", "largeGear.flangeT"),
                ("largeGear.flangeR", "largeDisc.flange_a"),
                ("largeFriction.flange_a", "largeDisc.flange_a"),
                ("largeFriction.flange_b", "largeFixed.flange"),
                ("largeDisc.flange_b", "flange_b"),
            ]
        }
        Part::ScrewArm => {
            pieces.extend([
                ("screw", INERTIA, [-60.0, 0.0], 0, false, vec![("J", p.get(K::ScrewInertia))]),
                ("screwGear", gear, [-30.0, 0.0], 0, false, vec![("ratio", p.get(K::ScrewRatio))]),
                spring("spring", K::ArmSpringStiffness, K::ArmSpringDamping),
                (
                    "arm",
                    "Modelica.Mechanics.Translational.Components.Mass",
                    [35.0, 0.0],
                    0,
                    false,
                    vec![("m", p.get(K::ArmMass))],
                ),
                (
                    "armFriction",
                    "Modelica.Mechanics.Translational.Components.Damper",
                    [35.0, -35.0],
                    3,
                    false,
                    vec![("d", p.get(K::ArmFriction))],
                ),
                (
                    "armFixed",
                    "Modelica.Mechanics.Translational.Components.Fixed",
                    [35.0, -60.0],
                    0,
                    false,
                    vec![],
                ),
                (
                    "gravity",
                    "Modelica.Mechanics.Translational.Sources.ConstantForce",
                    [70.0, 0.0],
                    0,
                    true,
                    vec![("f_constant", -p.get(K::ArmMass) * p.get(K::ArmGravity))],
                ),
            ]);
            vec![
                ("flange_a", "screw.flange_a"),
                ("screw.flange_b", "screwGear.flangeR"),
                ("screwGear.flangeT", "spring.flange_a"),
                ("spring.flange_b", "arm.flange_b"),
                ("armFriction.flange_a", "arm.flange_a"),
                ("armFriction.flange_b", "armFixed.flange"),
                ("gravity.flange", "arm.flange_a"),
            ]
        }
        Part::Source => return Err(EditError::new("current source", "not a subsystem of the plan")),
    };
    build(d, pieces, &wires)?;
    d.open_class(&back)?;
    Ok(path)
}

/// measbot's finished model of `step` (behind "show measbot's"): Preparation 1's block diagram,
/// the motor flat (Task 1) or as the subsystem `Motor` with its Task 1 test, the motor on the
/// current source, the belt or the screw and arm, or the robot assembled from the three
/// subsystems as figure 1.3 connects them. A package of its own (`MeasbotLab`): the student's
/// work is not in it.
pub fn measbots(step: BuildStep, p: &Parameters) -> Result<Document, EditError> {
    if step == BuildStep::Prep2BlockDiagram {
        return preparation1_motor(p, false);
    }
    if step == BuildStep::Ex5NonlinearInductor {
        let mut d = Document::new(MEASBOT_PACKAGE, EX5_MODEL);
        let coil = d.add_class(nonlinear_inductor(p, true)?)?;
        ex5_model(&mut d, &coil, p)?;
        return Ok(d);
    }
    let mut d = Document::new(MEASBOT_PACKAGE, "Scratch");
    let current = !matches!(step, BuildStep::Task1Motor | BuildStep::Task3Subsystem);
    let top = |name: &str| format!("{MEASBOT_PACKAGE}.{name}");
    match step {
        BuildStep::Task5Belt | BuildStep::Task6ScrewArm => {
            let part = if step == BuildStep::Task5Belt { Part::Belt } else { Part::ScrewArm };
            let m = add_measbot_part(&mut d, part, part.plan_class(), current, p)?;
            d.open_class(&m)?;
        }
        BuildStep::Prep9Plan | BuildStep::Task7Robot => {
            let models: Vec<String> = Part::SUBSYSTEMS
                .iter()
                .map(|part| add_measbot_part(&mut d, *part, part.plan_class(), true, p))
                .collect::<Result<_, _>>()?;
            d.add_model("Robot")?;
            robot_source(&mut d, p)?;
            let mut names = Vec::new();
            for (k, m) in models.iter().enumerate() {
                names.push(d.add_instance(m, [-45.0 + 45.0 * k as f64, 0.0])?);
            }
            // MSL's StepCurrent drives i from p through itself to n: out of n into the motor
            for (a, b) in [
                ("currentStep.n", format!("{}.p", names[0])),
                ("currentStep.p", format!("{}.n", names[0])),
                (&*format!("{}.flange_b", names[0]), format!("{}.flange_a", names[1])),
                (&*format!("{}.flange_b", names[1]), format!("{}.flange_a", names[2])),
            ] {
                d.connect(a, &b)?;
            }
        }
        _ => {
            let m = add_measbot_part(&mut d, Part::Motor, "Motor", current, p)?;
            let name = if current { "Task4Motor" } else { "Task1Motor" };
            d.add_model(name)?;
            let pieces = step_source(current, -80.0, 0.01, p);
            let src = pieces[0].0;
            build(&mut d, pieces, &[])?;
            let inst = d.add_instance(&m, [0.0, 0.0])?;
            // a StepVoltage drives its current out of p, MSL's StepCurrent out of n
            let (out, back) = if current { ("n", "p") } else { ("p", "n") };
            d.connect(&format!("{src}.{back}"), "ground.p")?;
            d.connect(&format!("{src}.{out}"), &format!("{inst}.p"))?;
            d.connect(&format!("{src}.{back}"), &format!("{inst}.n"))?;
            d.set_experiment(0.1, 1e-4)?;
            if step == BuildStep::Task3Subsystem {
                d.open_class(&m)?;
            }
        }
    }
    remove_model(&mut d, &top("Scratch"));
    Ok(d)
}

/// The package of measbot's finished models.
pub const MEASBOT_PACKAGE: &str = "MeasbotLab";

/// Removes model `path` from its package (the scratch model a new document starts with).
fn remove_model(d: &mut Document, path: &str) {
    let Some((pkg, name)) = path.rsplit_once('.') else { return };
    if d.class_path() == path {
        return;
    }
    if let Some(pkg) = d.file.find_class_mut(pkg) {
        if let crate::modelica::ast::ClassBody::Long(sections) = &mut pkg.body {
            for s in sections.iter_mut() {
                if let crate::modelica::ast::Section::Public(els) = s {
                    els.retain(|e| !matches!(e, crate::modelica::ast::Element::Class(c) if c.name == name));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modelica::SimSettings;

    #[test]
    fn the_preparation1_diagram_checks_clean_and_runs_the_motor() {
        let p = Parameters::default();
        let d = preparation1_motor(&p, false).expect("builds");
        let check = d.check();
        assert!(check.findings.is_empty(), "{:?}", check.findings);
        let model = check.model.expect("a model");
        let sim = model
            .simulate(&["i.y".into(), "w.y".into()], SimSettings::new(0.1, 1e-4))
            .expect("simulates");
        // the speed settles where k·i = b·ω: ω∞ = k·u/(R·b + k²)
        let (r, k, b, u) = (
            p.get(K::MotorResistance),
            p.get(K::MotorTorqueConstant),
            p.get(K::MotorFriction),
            p.get(K::InputVoltage),
        );
        let w_inf = k * u / (r * b + k * k);
        let w_end = *sim.channels[1].values.last().expect("samples");
        assert!((w_end - w_inf).abs() < 0.02 * w_inf, "{w_end} vs {w_inf}");
        // Preparation 1's A over x = (i, ω), from the same catalogue numbers
        let sys = model.compose().expect("composes");
        let (ki, kw) = (sys.state_index("i.y").expect("i"), sys.state_index("w.y").expect("ω"));
        let (a, _) = sys.jacobians(&vec![0.0; sys.n()], &sys.input(1.0));
        let (l, j) = (p.get(K::MotorInductance), p.get(K::MotorInertia));
        let expected = [[-r / l, -k / l], [k / j, -b / j]];
        for (row, &sr) in [ki, kw].iter().enumerate() {
            for (col, &sc) in [ki, kw].iter().enumerate() {
                let e = expected[row][col];
                assert!(
                    (a[(sr, sc)] - e).abs() <= 1e-12 * e.abs(),
                    "A[{row},{col}] = {} vs {e}",
                    a[(sr, sc)]
                );
            }
        }
        // Preparation 1's B over u = (u_m, T_load): the Step and Constant blocks are the inputs
        let ss = crate::analysis::StateSpace::of_imported(&model, &crate::analysis::Selection::default()).expect("state space");
        let names: Vec<&str> = ss.inputs.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["um", "Tload"]);
        let (si, sw) = (ss.state_index("i.y").expect("i"), ss.state_index("w.y").expect("ω"));
        let b_hand = [[1.0 / l, 0.0], [0.0, -1.0 / j]];
        for (&sr, hand) in [si, sw].iter().zip(&b_hand) {
            for (col, &e) in hand.iter().enumerate() {
                assert!(
                    (ss.b[(sr, col)] - e).abs() <= 1e-12 * e.abs(),
                    "B[{sr},{col}] = {} vs {e}",
                    ss.b[(sr, col)]
                );
            }
        }
        // Task 2's hint: 1/J = 0 holds the axle still
        let locked = preparation1_motor(&p, true).expect("builds").check().model.expect("a model");
        let sim = locked.simulate(&["w.y".into()], SimSettings::new(0.05, 1e-3)).expect("simulates");
        assert!(sim.channels[0].values.iter().all(|w| *w == 0.0));
        // the text opens again as the same diagram
        let again = Document::open(&d.text()).expect("reopens");
        assert_eq!(again.text(), d.text());
    }
}
