//! The lab scenarios, by name (part of the CLI contract), and a [`Run`]: a scenario with its
//! parameters, modelling choices, horizon and solver.

use crate::compose::StateInfo;
use crate::error::{InvalidConfig, SimError, SolveStage};
use crate::params::{ParamKey as K, Parameters};
use crate::robot::{self, Compliance, Electrical, Fidelity, InductanceModel, Load, Model, SpeedLoop, SpringLawChoice, Start};
use crate::signals::Signal;
use crate::solve::{self, Method, SolverStats, Tolerances};

/// A lab scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scenario {
    /// Task 1, electrical time constant: voltage step with the shaft held.
    MotorLockedRotor,
    /// Task 1, mechanical time constant: voltage step, no load.
    MotorFreeShaft,
    /// Task 2: the Preparation 1 state-space form as a block diagram, next to the component model.
    MotorBlockDiagram,
    /// Seed 001, exercise 4: two inductors in series.
    MotorTwoInductors,
    /// Seed 001, exercise 5: nonlinear inductor Φ = k₁·atan(k₂·i).
    MotorNonlinearInductor,
    /// Tasks 7–8: the whole robot, ideal current step of 3.9 A at 2 s.
    RobotCurrentStep,
    /// Seed 001, exercise 6: the whole robot with the nonlinear spring of eq. (2).
    RobotNonlinearSpring,
    /// Section 1.2.1: the whole robot driven by a PI current controller, output limited to ±60 V.
    RobotCurrentController,
    /// Section 1.2.2: a PI speed loop on the tachometer commanding the current; a speed step.
    RobotSpeedControl,
    /// Chapter 1: the robot's job — the arm driven between two surfaces until its contact
    /// sensor triggers; the distance from the screw angle at the two triggers.
    RobotDistanceMeasurement,
}

impl Scenario {
    /// All scenarios in lab order.
    pub const ALL: &'static [Scenario] = &[
        Scenario::MotorLockedRotor,
        Scenario::MotorFreeShaft,
        Scenario::MotorBlockDiagram,
        Scenario::MotorTwoInductors,
        Scenario::MotorNonlinearInductor,
        Scenario::RobotCurrentStep,
        Scenario::RobotNonlinearSpring,
        Scenario::RobotCurrentController,
        Scenario::RobotSpeedControl,
        Scenario::RobotDistanceMeasurement,
    ];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::MotorLockedRotor => "motor-locked-rotor",
            Scenario::MotorFreeShaft => "motor-free-shaft",
            Scenario::MotorBlockDiagram => "motor-block-diagram",
            Scenario::MotorTwoInductors => "motor-two-inductors",
            Scenario::MotorNonlinearInductor => "motor-nonlinear-inductor",
            Scenario::RobotCurrentStep => "robot-current-step",
            Scenario::RobotNonlinearSpring => "robot-nonlinear-spring",
            Scenario::RobotCurrentController => "robot-current-controller",
            Scenario::RobotSpeedControl => "robot-speed-control",
            Scenario::RobotDistanceMeasurement => "robot-distance-measurement",
        }
    }

    /// All names.
    pub fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|s| s.name()).collect()
    }

    /// Parses a name.
    pub fn parse(s: &str) -> Result<Self, SimError> {
        Self::ALL.iter().copied().find(|x| x.name() == s).ok_or_else(|| {
            InvalidConfig::UnknownScenario {
                name: s.into(),
                known: Self::names().iter().map(|n| n.to_string()).collect(),
            }
            .into()
        })
    }

    /// Which lab task, and what to look at, with the scenario's defaults (see
    /// [`Run::description`] for the values in force).
    pub fn description(self) -> &'static str {
        match self {
            Scenario::MotorLockedRotor => "Task 1 (electrical time constant): a voltage step with the axle held still. The current rises as 1 − e^(−t/τe); compare τe with the data sheet's 2.95 ms.",
            Scenario::MotorFreeShaft => "Task 1 (mechanical time constant): a voltage step with no load torque. The speed rises with τm; compare with the data sheet's 10.2 ms — it is the less accurate one. Why?",
            Scenario::MotorBlockDiagram => "Task 2: the Preparation 1 state-space form built from integrators, gains and sums (Simulink style), run next to the component (Modelica-style) model. Same equations, same results up to the solver tolerance.",
            Scenario::MotorTwoInductors => "Seed 001, exercise 4: two inductors in series with the same total inductance. Their currents cannot both be states (causality conflict); the composer keeps one.",
            Scenario::MotorNonlinearInductor => "Seed 001, exercise 5: a saturating coil Φ = k₁·atan(k₂·i), dΦ/dt = k₃·u. Raise input.voltage until the current no longer scales with it.",
            Scenario::RobotCurrentStep => "Tasks 7–8 and 11: the whole robot, a 3.9 A current step at t = 2 s from an ideal current source. Watch the arm oscillate on its spring; check the limits (Task 9).",
            Scenario::RobotNonlinearSpring => "Seed 001, exercise 6: the arm spring follows F = (0.0012·K/π)·tan(π/0.0012·(s − s0)), stiffening towards its 0.6 mm singularity. Compare with the linear spring.",
            Scenario::RobotCurrentController => "Section 1.2.1: a PI current controller (output saturated at ±60 V) drives the motor with its real R and L instead of an ideal current source.",
            Scenario::RobotSpeedControl => "Section 1.2.2: a PI speed controller on the tachometer voltage (k_t: 14 V/krpm on the data sheet) commands the motor current; started from rest it first catches the robot sagging under gravity, then the speed reference steps to 1000 rpm (104.7 rad/s) at t = 1 s. Read overshoot and settling time of motor.speed, and compare the arm mode's damping with and without the loop (Analysis).",
            Scenario::RobotDistanceMeasurement => "Chapter 1, the robot's job: the speed loop drives the arm down at 20 mm/s until its contact sensor touches the lower surface (at -20 mm), then up to the upper one (at 30 mm). The distance comes from the screw angle at the two triggers; the error is the spring deflection the nut leads the arm by. Sweep distance.approach_speed to see it grow.",
        }
    }

    /// Modelling choices of the scenario.
    pub fn fidelity(self) -> Fidelity {
        let motor = Fidelity {
            electrical: Electrical::VoltageSource,
            inductance: InductanceModel::Linear,
            load: Load::FreeShaft,
            ..Fidelity::default()
        };
        match self {
            Scenario::MotorLockedRotor => Fidelity {
                load: Load::LockedShaft,
                ..motor
            },
            Scenario::MotorFreeShaft | Scenario::MotorBlockDiagram => motor,
            Scenario::MotorTwoInductors => Fidelity {
                inductance: InductanceModel::TwoInSeries,
                ..motor
            },
            Scenario::MotorNonlinearInductor => Fidelity {
                inductance: InductanceModel::Nonlinear,
                ..motor
            },
            Scenario::RobotCurrentStep => Fidelity::default(),
            Scenario::RobotNonlinearSpring => Fidelity {
                spring_law: SpringLawChoice::Nonlinear,
                ..Fidelity::default()
            },
            Scenario::RobotCurrentController => Fidelity {
                electrical: Electrical::CurrentController,
                inductance: InductanceModel::Linear,
                belt: Compliance::Elastic,
                ..Fidelity::default()
            },
            // from rest, like the lab's other robot scenarios (and exportable to Modelica): the loop
            // first catches the robot sagging under gravity, the speed step comes after that
            Scenario::RobotSpeedControl => Fidelity {
                speed_loop: SpeedLoop::Pi,
                ..Fidelity::default()
            },
            // held at equilibrium, so the triggers see the approach, not the start transient
            Scenario::RobotDistanceMeasurement => Fidelity {
                speed_loop: SpeedLoop::Pi,
                start: Start::Equilibrium,
                ..Fidelity::default()
            },
        }
    }

    /// True for the motor-only scenarios.
    pub fn is_motor(self) -> bool {
        !matches!(
            self,
            Scenario::RobotCurrentStep
                | Scenario::RobotNonlinearSpring
                | Scenario::RobotCurrentController
                | Scenario::RobotSpeedControl
                | Scenario::RobotDistanceMeasurement
        )
    }

    /// Default horizon [s].
    pub fn t_end(self) -> f64 {
        if self == Scenario::RobotSpeedControl {
            2.5
        } else if self == Scenario::RobotDistanceMeasurement {
            5.0
        } else if self.is_motor() {
            0.1
        } else {
            10.0
        }
    }

    /// Default sample step [s].
    pub fn dt(self) -> f64 {
        if self == Scenario::RobotSpeedControl || self == Scenario::RobotDistanceMeasurement {
            2e-4
        } else if self.is_motor() {
            1e-5
        } else {
            1e-3
        }
    }

    /// Parameters of the scenario: data-sheet defaults, with the motor scenarios stepping at 0.01 s.
    pub fn parameters(self) -> Parameters {
        let mut p = Parameters::default();
        if self.is_motor() {
            p.set(K::InputStepTime, 0.01).expect("in range");
        }
        if self == Scenario::RobotSpeedControl {
            p.set(K::InputStepTime, 1.0).expect("in range");
        }
        if self == Scenario::RobotDistanceMeasurement {
            p.set(K::InputStepTime, 0.1).expect("in range");
        }
        p
    }
}

/// One configured simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Scenario.
    pub scenario: Scenario,
    /// Parameter values.
    pub params: Parameters,
    /// Modelling choices.
    pub fidelity: Fidelity,
    /// Horizon [s].
    pub t_end: f64,
    /// Sample step [s].
    pub dt: f64,
    /// Integration method.
    pub method: Method,
}

/// A named output signal sampled on the grid.
#[derive(Clone, Debug)]
pub struct Channel {
    /// Name (`arm.position`).
    pub name: String,
    /// SI unit.
    pub unit: &'static str,
    /// Samples.
    pub values: Vec<f64>,
}

/// The Task 2 comparison of the block diagram with the component model.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BlockComparison {
    /// max |i_block − i_component| [A].
    pub max_current_difference_a: f64,
    /// max |ω_block − ω_component| [rad/s].
    pub max_speed_difference_rad_per_s: f64,
    /// Relative to the peak values.
    pub max_relative_difference: f64,
    /// Solver statistics of the block-diagram run.
    pub solver: SolverStats,
    /// In words.
    pub explanation: String,
}

/// Result of a run.
#[derive(Clone, Debug)]
pub struct SimResult {
    /// Sample times [s].
    pub times: Vec<f64>,
    /// States at the samples, one row per sample.
    pub states: solve::StateRows,
    /// Output channels.
    pub channels: Vec<Channel>,
    /// Solver statistics.
    pub stats: SolverStats,
    /// The composer's states.
    pub state_info: Vec<StateInfo>,
    /// The composer's notes.
    pub notes: Vec<String>,
    /// Block-diagram comparison (motor-block-diagram only).
    pub block_diagram: Option<BlockComparison>,
    /// The distance measurement (robot-distance-measurement only).
    pub distance: Option<robot::distance::DistanceMeasurement>,
    /// The composed model.
    pub model: Model,
}

impl SimResult {
    /// Samples of a channel by name (None when this model has no such channel).
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        self.channels.iter().find(|c| c.name == name).map(|c| c.values.as_slice())
    }

    /// Samples of one of the lab's channels, when this model has it (the motor-only models
    /// have no arm).
    pub fn signal(&self, signal: Signal) -> Option<&[f64]> {
        self.channel(signal.name())
    }

    /// Samples of a channel the caller needs: a miss is an error naming the channel and the
    /// channels the model has.
    pub fn require(&self, signal: Signal) -> Result<&[f64], SimError> {
        self.signal(signal).ok_or_else(|| {
            SimError::invalid_model(
                format!("channel {signal}"),
                format!(
                    "this model has no such output (it has {})",
                    self.channels.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ")
                ),
            )
        })
    }

    /// CSV text: the header `time [s],<channel> [<unit>],…` then one row per sample, every value
    /// in the shortest form that reads back to the same f64 ([`push_shortest`]).
    pub fn to_csv(&self) -> String {
        channels_csv(&self.times, &self.channels)
    }
}

/// CSV text of sampled channels: the header `time [s],<channel> [<unit>],…` then one row per
/// sample, every value in the shortest form that reads back to the same f64 ([`push_shortest`]).
/// The text of [`write_channels_csv`], for callers that keep it (the app's download).
pub fn channels_csv(times: &[f64], channels: &[Channel]) -> String {
    let mut text = String::with_capacity(times.len() * 20 * (channels.len() + 1));
    let appended: Result<(), std::convert::Infallible> = csv_chunks(times, channels, |chunk| {
        text.push_str(chunk);
        Ok(())
    });
    match appended {
        Ok(()) => text,
        Err(never) => match never {},
    }
}

/// Writes the CSV of [`channels_csv`] to `out` in chunks of about 64 KiB, holding no copy of the
/// whole text (a 10 s run at 1 ms is 2.4 MB): the CLI's `simulate`.
pub fn write_channels_csv(out: &mut dyn std::io::Write, times: &[f64], channels: &[Channel]) -> std::io::Result<()> {
    csv_chunks(times, channels, |chunk| out.write_all(chunk.as_bytes()))?;
    out.flush()
}

/// The one CSV writer of scenario runs and imported Modelica models: hands the text to `sink`
/// in consecutive chunks of about 64 KiB, each ending with a whole row. Formatting the numbers is
/// most of the work (140 000 of them for 10 s at 1 ms): a long run's second half is formatted on a
/// second thread where the platform has one (not on wasm32), the text identical either way.
fn csv_chunks<E: Send>(times: &[f64], channels: &[Channel], mut sink: impl FnMut(&str) -> Result<(), E>) -> Result<(), E> {
    /// Rows below which a second thread costs more than it saves.
    const ROWS_WORTH_A_THREAD: usize = 4096;
    let mut header = String::from("time [s]");
    for c in channels {
        header.push(',');
        header.push_str(&crate::signals::with_unit(&c.name, c.unit));
    }
    header.push('\n');
    sink(&header)?;
    let rows = times.len();
    let two_cores = std::thread::available_parallelism().is_ok_and(|n| n.get() >= 2);
    if rows < ROWS_WORTH_A_THREAD || !two_cores {
        return csv_rows(times, channels, 0..rows, &mut sink);
    }
    let half = rows / 2;
    std::thread::scope(|scope| {
        let second_half = std::thread::Builder::new().spawn_scoped(scope, || {
            let mut chunks = Vec::new();
            let kept: Result<(), std::convert::Infallible> = csv_rows(times, channels, half..rows, &mut |chunk: &str| {
                chunks.push(chunk.to_owned());
                Ok(())
            });
            match kept {
                Ok(()) => chunks,
                Err(never) => match never {},
            }
        });
        match second_half {
            Ok(handle) => {
                csv_rows(times, channels, 0..half, &mut sink)?;
                match handle.join() {
                    Ok(chunks) => chunks.iter().try_for_each(|chunk| sink(chunk)),
                    Err(panic) => std::panic::resume_unwind(panic),
                }
            }
            // no thread to be had: all rows here
            Err(_) => csv_rows(times, channels, 0..rows, &mut sink),
        }
    })
}

/// The CSV rows `range` of [`csv_chunks`], to `sink` in chunks of about 64 KiB of whole rows.
fn csv_rows<E>(
    times: &[f64],
    channels: &[Channel],
    range: std::ops::Range<usize>,
    sink: &mut impl FnMut(&str) -> Result<(), E>,
) -> Result<(), E> {
    const CHUNK_BYTES: usize = 64 * 1024;
    let mut number = zmij::Buffer::new();
    let mut chunk = String::with_capacity(CHUNK_BYTES + 1024);
    for k in range {
        push_shortest(&mut chunk, number.format(times[k]));
        for c in channels {
            chunk.push(',');
            push_shortest(&mut chunk, number.format(c.values[k]));
        }
        chunk.push('\n');
        if chunk.len() >= CHUNK_BYTES {
            sink(&chunk)?;
            chunk.clear();
        }
    }
    sink(&chunk)
}

/// Appends `text`, a number in the shortest form that reads back to the same f64 (zmij: Schubfach,
/// the formatter serde_json uses, about twice as fast as Ryū), spelled as Ryū spells it — the
/// CSV's form since it was first written: digits with a decimal point for exponents −5 to 15
/// (`0.00012`, `106.56`), else `1.5e-7` and `6.02e23` (a positive exponent without zmij's `+`).
pub fn push_shortest(s: &mut String, text: &str) {
    // zmij writes a '+' only right after the 'e' of an exponent of at most three digits, so it can
    // only be among the last four bytes (ASCII): a scan of those, no searcher per number
    let tail = text.len().saturating_sub(4);
    match text.as_bytes()[tail..].iter().position(|&b| b == b'+') {
        Some(at) => {
            s.push_str(&text[..tail + at]);
            s.push_str(&text[tail + at + 1..]);
        }
        None => s.push_str(text),
    }
}

/// The probes of a run at its samples. A switched run has one system per phase
/// (`systems[k]` from `switch_times[k − 1]` on, right-continuous); a plain run one system.
fn sample_channels(
    systems: &[&crate::compose::System],
    switch_times: &[f64],
    samples: &solve::StateSamples,
) -> Result<Vec<Channel>, SimError> {
    let Some(first) = systems.first() else {
        return Ok(Vec::new());
    };
    let mut channels: Vec<Channel> = first
        .probes
        .iter()
        .map(|p| Channel {
            name: p.name.clone(),
            unit: p.unit,
            values: Vec::with_capacity(samples.times.len()),
        })
        .collect();
    let mut out = vec![0.0; channels.len()];
    let affine: Vec<_> = systems.iter().map(|s| s.affine_outputs()).collect();
    for (t, x) in samples.times.iter().zip(samples.states.iter()) {
        let phase = switch_times.iter().filter(|&&ts| ts <= *t).count().min(systems.len() - 1);
        let sys = systems[phase];
        match &affine[phase] {
            Some(map) => map.apply(x, &sys.input(*t), &mut out),
            None => sys.outputs(x, &sys.input(*t), &mut out),
        }
        for (c, v) in channels.iter_mut().zip(&out) {
            c.values.push(*v);
        }
    }
    if let Some(c) = channels.iter().find(|c| c.values.iter().any(|v| !v.is_finite())) {
        return Err(SimError::solve_failed(
            SolveStage::Simulation,
            format!("the output {} is not finite", c.name),
        ));
    }
    Ok(channels)
}

impl Run {
    /// The scenario with its defaults.
    pub fn new(scenario: Scenario) -> Self {
        Run {
            scenario,
            params: scenario.parameters(),
            fidelity: scenario.fidelity(),
            t_end: scenario.t_end(),
            dt: scenario.dt(),
            method: Method::Auto,
        }
    }

    /// Every key [`Run::set`] accepts besides the parameters: the fidelity options, the solver
    /// method, `t-end` and `dt`.
    pub fn setting_keys() -> Vec<&'static str> {
        let mut keys: Vec<&'static str> = Fidelity::default().options().into_iter().map(|(k, _)| k).collect();
        keys.extend([Method::KEY, "t-end", "dt"]);
        keys
    }

    /// Sets a parameter (`arm.mass=6`), a fidelity option (`fidelity.belt=rigid`), the method
    /// (`solver.method=bdf`), or `t-end` / `dt`. On error nothing changes.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), SimError> {
        if key.parse::<K>().is_ok() {
            return self.params.set_str(key, value);
        }
        if key == Method::KEY {
            self.method = Method::parse(value)?;
            return Ok(());
        }
        if key == "t-end" || key == "dt" {
            let v = crate::params::parse_number(key, value)?;
            let (t_end, dt) = if key == "t-end" {
                (v, self.dt.min(v.abs().max(f64::MIN_POSITIVE)))
            } else {
                (self.t_end, v)
            };
            solve::check_horizon(if key == "t-end" { v } else { t_end }, dt)?;
            if key == "t-end" {
                self.t_end = v;
                self.dt = dt;
            } else {
                self.dt = v;
            }
            return Ok(());
        }
        let mut f = self.fidelity;
        if f.set(key, value)? {
            self.fidelity = f;
            return Ok(());
        }
        Err(SimError::unknown_key(key))
    }

    /// The scenario's description with the values in force where it quotes a parameter (the
    /// current step and its time, the controller's output limit).
    pub fn description(&self) -> String {
        let p = &self.params;
        match self.scenario {
            Scenario::RobotCurrentStep => format!(
                "Tasks 7–8 and 11: the whole robot, a {} A current step at t = {} s from an ideal current source. Watch the arm oscillate on its spring; check the limits (Task 9).",
                crate::params::fmt_num(p.get(K::InputCurrent)),
                crate::params::fmt_num(p.get(K::InputStepTime))
            ),
            Scenario::RobotCurrentController => format!(
                "Section 1.2.1: a PI current controller (output saturated at ±{} V) drives the motor with its real R and L instead of an ideal current source.",
                crate::params::fmt_num(p.get(K::ControllerVoltageLimit))
            ),
            Scenario::RobotSpeedControl => format!(
                "Section 1.2.2: a PI speed controller on the tachometer voltage (k_t: 14 V/krpm on the data sheet) commands the motor current; started from rest it first catches the robot sagging under gravity, then the speed reference steps to {} rpm ({:.1} rad/s) at t = {} s. Read overshoot and settling time of motor.speed, and compare the arm mode's damping with and without the loop (Analysis).",
                crate::params::fmt_num((p.get(K::SpeedLoopReference) / crate::params::RAD_PER_S_PER_RPM * 10.0).round() / 10.0),
                p.get(K::SpeedLoopReference),
                crate::params::fmt_num(p.get(K::InputStepTime))
            ),
            Scenario::RobotDistanceMeasurement => format!(
                "Chapter 1, the robot's job: the speed loop drives the arm down at {} mm/s until its contact sensor touches the lower surface (at {} mm), then up to the upper one (at {} mm). The distance comes from the screw angle at the two triggers; the error is the spring deflection the nut leads the arm by. Sweep distance.approach_speed to see it grow.",
                crate::params::fmt_num((p.get(K::DistanceApproachSpeed) * 1e6).round() / 1e3),
                crate::params::fmt_num((p.get(K::DistanceLowerSurface) * 1e6).round() / 1e3),
                crate::params::fmt_num((p.get(K::DistanceUpperSurface) * 1e6).round() / 1e3)
            ),
            s => s.description().to_string(),
        }
    }

    /// The settings that differ from this scenario's own defaults (not the data sheet's: a
    /// motor scenario's step time is its default), as `key=value` pairs: parameters, modelling
    /// choices, solver method, `t-end` and `dt`. What a link or a report names as changed.
    pub fn differences(&self) -> Vec<(String, String)> {
        let base = Run::new(self.scenario);
        let mut out = Vec::new();
        for k in K::ALL {
            let v = self.params.get(*k);
            if v != base.params.get(*k) {
                out.push((k.as_str().to_string(), crate::params::fmt_num(v)));
            }
        }
        for ((k, v), (_, b)) in self.fidelity.options().into_iter().zip(base.fidelity.options()) {
            if v != b {
                out.push((k.to_string(), v.to_string()));
            }
        }
        if self.method != base.method {
            out.push((Method::KEY.into(), self.method.as_str().into()));
        }
        if self.t_end != base.t_end {
            out.push(("t-end".into(), crate::params::fmt_num(self.t_end)));
        }
        if self.dt != base.dt {
            out.push(("dt".into(), crate::params::fmt_num(self.dt)));
        }
        out
    }

    /// What happens before the input step that a student may take for the step response: from
    /// rest, the robot's arm falls under gravity until the step (Start: equilibrium avoids it).
    pub fn before_step_note(&self) -> Option<String> {
        let step = self.params.get(K::InputStepTime);
        let falls = self.fidelity.load == Load::Robot
            && self.fidelity.start == robot::Start::Rest
            && self.params.get(K::ArmGravity) != 0.0
            && step > 0.0;
        falls.then(|| {
            format!(
                "before the step at {} s: the arm falls under gravity (Start: rest)",
                crate::params::fmt_num(step)
            )
        })
    }

    /// Solver tolerances from the parameters.
    pub fn tolerances(&self) -> Tolerances {
        Tolerances {
            rtol: self.params.get(K::SolverRtol),
            atol: self.params.get(K::SolverAtol),
        }
    }

    /// Builds the model.
    pub fn model(&self) -> Result<Model, SimError> {
        robot::build(&self.params, &self.fidelity)
    }

    /// Simulates.
    pub fn simulate(&self) -> Result<SimResult, SimError> {
        if self.scenario == Scenario::RobotDistanceMeasurement {
            let (samples, hits, systems, model) = robot::distance::integrate(self)?;
            let switch_times: Vec<f64> = hits.iter().map(|h| h.time).collect();
            let channels = sample_channels(&systems.iter().collect::<Vec<_>>(), &switch_times, &samples)?;
            let distance = robot::distance::measurement(self, &hits, &systems)?;
            let sys = &model.system;
            return Ok(SimResult {
                times: samples.times,
                states: samples.states,
                channels,
                stats: samples.stats,
                state_info: sys.states.clone(),
                notes: sys.notes.clone(),
                block_diagram: None,
                distance: Some(distance),
                model,
            });
        }
        let model = self.model()?;
        solve::check_horizon(self.t_end, self.dt)?;
        let samples = solve::integrate(&model.system, &model.x0, self.t_end, self.dt, self.method, self.tolerances())?;
        let sys = &model.system;
        let mut channels = sample_channels(&[sys], &[], &samples)?;
        let block_diagram = if self.scenario == Scenario::MotorBlockDiagram {
            Some(self.block_comparison(&mut channels)?)
        } else {
            None
        };
        Ok(SimResult {
            times: samples.times,
            states: samples.states,
            channels,
            stats: samples.stats,
            state_info: sys.states.clone(),
            notes: sys.notes.clone(),
            block_diagram,
            distance: None,
            model,
        })
    }

    fn block_comparison(&self, channels: &mut Vec<Channel>) -> Result<BlockComparison, SimError> {
        let p = &self.params;
        if self.fidelity.inductance != InductanceModel::Linear || self.fidelity.electrical != Electrical::VoltageSource {
            return Err(SimError::invalid_model(
                "scenario motor-block-diagram",
                "it compares the Preparation 1 form (voltage source, linear inductance) with the component model; keep fidelity.source=voltage and fidelity.inductance=linear",
            ));
        }
        let locked = self.fidelity.load == Load::LockedShaft;
        if self.fidelity.load == Load::Robot {
            return Err(SimError::invalid_model(
                "scenario motor-block-diagram",
                "it models the motor alone (fidelity.load=free-shaft or locked-shaft)",
            ));
        }
        // Preparation 1's block diagram, drawn from blocks in the workbench's editing API and
        // composed by the same composer as every model (its states: the integrators i.y, w.y)
        let doc = crate::workbench::starters::preparation1_motor(p, locked)
            .map_err(|e| SimError::invalid_model("scenario motor-block-diagram", e.to_string()))?;
        let model = doc
            .check()
            .model
            .ok_or_else(|| SimError::invalid_model("scenario motor-block-diagram", "the Preparation 1 block diagram does not import"))?;
        let sys = model
            .compose()
            .map_err(|e| SimError::invalid_model("scenario motor-block-diagram", e.to_string()))?;
        let x0 = model
            .initial_state(&sys)
            .map_err(|e| SimError::invalid_model("scenario motor-block-diagram", e.to_string()))?;
        let state = |name: &str| {
            sys.state_index(name)
                .ok_or_else(|| SimError::invalid_model("scenario motor-block-diagram", format!("the block diagram has no state {name}")))
        };
        let (ki, kw) = (state("i.y")?, state("w.y")?);
        // like Simulink's default ode45: an explicit Runge–Kutta method
        let method = if self.method == Method::Auto || self.method == Method::ExactZoh {
            Method::Tsit45
        } else {
            self.method
        };
        let bs = solve::integrate(&sys, &x0, self.t_end, self.dt, method, self.tolerances())?;
        let component = |signal: Signal| {
            channels
                .iter()
                .find(|c| c.name == signal.name())
                .map(|c| c.values.clone())
                .ok_or_else(|| {
                    SimError::invalid_model(
                        format!("channel {signal}"),
                        "the component model has no such output to compare with",
                    )
                })
        };
        let comp_i = component(Signal::MotorCurrent)?;
        let comp_w = component(Signal::MotorSpeed)?;
        let bi: Vec<f64> = bs.states.iter().map(|x| x[ki]).collect();
        let bw: Vec<f64> = bs.states.iter().map(|x| x[kw]).collect();
        let maxdiff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        let peak = |a: &[f64]| a.iter().map(|v| v.abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let di = maxdiff(&bi, &comp_i);
        let dw = if locked { 0.0 } else { maxdiff(&bw, &comp_w) };
        let rel = (di / peak(&comp_i)).max(if locked { 0.0 } else { dw / peak(&comp_w) });
        channels.push(Channel {
            name: Signal::BlockDiagramMotorCurrent.name().into(),
            unit: Signal::BlockDiagramMotorCurrent.unit(),
            values: bi,
        });
        channels.push(Channel {
            name: Signal::BlockDiagramMotorSpeed.name().into(),
            unit: Signal::BlockDiagramMotorSpeed.unit(),
            values: bw,
        });
        Ok(BlockComparison {
            max_current_difference_a: di,
            max_speed_difference_rad_per_s: dw,
            max_relative_difference: rel,
            explanation: format!(
                "Both models have the same equations (di/dt = (u − R·i − k_τ·ω)/L, dω/dt = (k_τ·i − b·ω)/J). The component model is solved {} and the block diagram with {} at rtol = {:e}; the largest difference, {:.2e} of the peak, is the block-diagram solver's error. With Simulink's default ode45 tolerance (rtol 1e-3) the difference grows accordingly: set solver.rtol=1e-3 to see it.",
                if self.method == Method::Auto { "exactly (ZOH)" } else { "by the chosen method" },
                method.as_str(),
                self.tolerances().rtol,
                rel
            ),
            solver: bs.stats,
        })
    }
}

#[cfg(test)]
mod csv_number_tests {
    use super::push_shortest;

    fn shortest(v: f64) -> String {
        let mut s = String::new();
        push_shortest(&mut s, zmij::Buffer::new().format(v));
        s
    }

    #[test]
    fn csv_numbers_read_back_exactly_in_the_csvs_spelling() {
        // spellings typed from the CSV files measbot has written (Ryū's form)
        for (v, text) in [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (106.56, "106.56"),
            (0.001, "0.001"),
            (1e-5, "0.00001"),
            (1e-6, "1e-6"),
            (0.0001, "0.0001"),
            (1.5e-7, "1.5e-7"),
            (1e15, "1000000000000000.0"),
            (1e16, "1e16"),
            (6.02e23, "6.02e23"),
            (-8.75e123, "-8.75e123"),
            (f64::MAX, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
        ] {
            assert_eq!(shortest(v), text, "{v:e}");
        }
        // every value reads back to the same f64, across magnitudes, spelled as Ryū (the
        // CSV's formatter before) spells it
        let mut ryu = ryu::Buffer::new();
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                let s = shortest(v);
                assert_eq!(s.parse::<f64>().map(f64::to_bits), Ok(v.to_bits()), "{s}");
                assert_eq!(s, ryu.format(v), "{v:e}");
            }
        }
    }
}
