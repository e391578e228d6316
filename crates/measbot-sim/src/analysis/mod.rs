//! Analyses that answer the lab's questions with numbers: time constants (Task 1), modes and
//! their sensitivities (Tasks 11–12), step-response metrics, Bode plot, limit checks (Task 9)
//! and solver costs (Task 10), and the bond graph of a network with its causality (seed 001).
//! They work on composed systems, networks and results, not on robot parts.

pub mod bond_graph;
pub mod limits;
pub mod linear;
pub mod sensitivity;
pub mod state_space;
pub mod step_metrics;
pub mod time_constants;

pub use limits::LimitCheck;
pub use linear::{Bode, Mode, Pole};
pub use sensitivity::Sensitivity;
pub use state_space::{OperatingPoint, Selection, StateSpace, Variable};
pub use step_metrics::StepMetrics;
pub use time_constants::TimeConstants;

use crate::compose::StateInfo;
use crate::error::SimError;
use crate::robot::{Compliance, Load};
use crate::scenario::{BlockComparison, Run, SimResult};
use crate::signals::Signal;
use crate::solve::{self, Method, SolverStats, Tolerances};
use nalgebra::DVector;

/// Which parts of [`analyse`] to compute.
#[derive(Clone, Copy, Debug)]
pub struct AnalysisOptions {
    /// Parameter sensitivities of the dominant mode.
    pub sensitivity: bool,
    /// Task 10 solver comparison (several extra runs).
    pub solver_comparison: bool,
    /// Number of Bode frequencies (0 = none).
    pub bode_points: usize,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            sensitivity: true,
            solver_comparison: true,
            bode_points: 200,
        }
    }
}

/// One row of the Task 10 comparison.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SolverComparison {
    /// What was varied.
    pub configuration: String,
    /// Number of states.
    pub states: usize,
    /// Stiffness ratio max|λ|/min|λ| over nonzero eigenvalues (None without one: a model with
    /// no states, or only integrators).
    pub stiffness_ratio: Option<f64>,
    /// Fastest eigenvalue magnitude [1/s].
    pub fastest_eigenvalue_per_s: f64,
    /// Cost.
    pub solver: SolverStats,
}

impl SolverComparison {
    /// The stiffness ratio in words (`1.234e5`, or `none (no nonzero eigenvalue)`).
    pub fn stiffness_text(&self) -> String {
        match self.stiffness_ratio {
            Some(r) => format!("{r:.3e}"),
            None => "none (no nonzero eigenvalue)".into(),
        }
    }
}

/// Everything the analysis panel and `measbot-cli analyse` show.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Analysis {
    /// Scenario name.
    pub scenario: String,
    /// Oscillatory modes, ascending in frequency.
    pub modes: Vec<Mode>,
    /// Real (non-oscillatory) poles.
    pub real_poles: Vec<Pole>,
    /// Index into `modes` of the dominant mode: the one seen in `dominance_output` (nearest the
    /// oscillation frequency measured on that signal, else the largest step-response amplitude).
    pub dominant_mode: Option<usize>,
    /// The output whose step response decides dominance: `spring.force` for the robot (the
    /// oscillation the student sees), `motor.speed` for the motor alone.
    pub dominance_output: String,
    /// Task 1 time constants.
    pub time_constants: TimeConstants,
    /// Task 9 limit checks.
    pub limits: Vec<LimitCheck>,
    /// The composer's states.
    pub states: Vec<StateInfo>,
    /// The composer's notes.
    pub notes: Vec<String>,
    /// Statistics of the simulation run.
    pub solver: SolverStats,
    /// Step-response metrics.
    pub step_metrics: Option<StepMetrics>,
    /// Dominant-mode sensitivities, sorted by |dζ/d ln p|.
    pub sensitivity: Vec<Sensitivity>,
    /// Frequency response from the source signal to the arm position (motor: to motor speed).
    pub bode: Option<Bode>,
    /// Task 10.
    pub solver_comparison: Vec<SolverComparison>,
    /// Task 2 (motor-block-diagram).
    pub block_diagram: Option<BlockComparison>,
    /// Section 1.2.2: the arm mode with the speed loop and without it (speed-loop runs only).
    pub loop_effect: Option<LoopEffect>,
    /// Chapter 1: the distance measurement (robot-distance-measurement only).
    pub distance: Option<crate::robot::distance::DistanceMeasurement>,
    /// Where the system was linearised.
    pub operating_point: String,
    /// Holding source value when starting at equilibrium.
    pub holding_input: Option<f64>,
    /// Last sample: `time` and every channel.
    pub last: serde_json::Map<String, serde_json::Value>,
    /// Every parameter value (SI).
    pub params: serde_json::Map<String, serde_json::Value>,
    /// The modelling choices.
    pub fidelity: serde_json::Map<String, serde_json::Value>,
}

/// What the speed loop does to the arm mode (section 1.2.2): the mode with the largest share of
/// the arm's kinetic energy, in the closed loop and in the same robot without the loop (the
/// source then follows its own step).
#[derive(Clone, Debug, serde::Serialize)]
pub struct LoopEffect {
    /// The arm mode of the closed loop.
    pub with_loop: Mode,
    /// The arm mode without the speed loop.
    pub without_loop: Mode,
    /// In words.
    pub explanation: String,
}

/// The mode in which the arm carries the largest share of the kinetic energy.
fn arm_mode(modes: &[Mode]) -> Option<&Mode> {
    let share = |m: &Mode| m.shape.iter().filter(|e| e.body == "arm").map(|e| e.energy_share).sum::<f64>();
    modes.iter().max_by(|a, b| share(a).total_cmp(&share(b)))
}

/// [`LoopEffect`] for a speed-loop run (None otherwise, or without an arm).
fn loop_effect(run: &Run, closed: &[Mode]) -> Result<Option<LoopEffect>, SimError> {
    // the distance measurement ends pressed against a surface: its linearisation has the
    // contact's mode, not the free arm's
    if run.fidelity.speed_loop != crate::robot::SpeedLoop::Pi
        || run.fidelity.load != Load::Robot
        || run.scenario == crate::scenario::Scenario::RobotDistanceMeasurement
    {
        return Ok(None);
    }
    let Some(with_loop) = arm_mode(closed).cloned() else {
        return Ok(None);
    };
    let open = crate::robot::Fidelity {
        speed_loop: crate::robot::SpeedLoop::Off,
        start: crate::robot::Start::Rest,
        ..run.fidelity
    };
    let model = crate::robot::build(&run.params, &open)?;
    let sys = &model.system;
    let u = sys.input(sys.step_time());
    let (a, b) = sys.jacobians(&model.x0, &u);
    let c = linear::output_row(sys, &model.x0, &u, Signal::SpringForce.name()).unwrap_or_else(|| DVector::zeros(sys.n()));
    let lin = linear::modes(sys, &a, &b, &c, None)?;
    let Some(without_loop) = arm_mode(&lin.modes).cloned() else {
        return Ok(None);
    };
    let explanation = format!(
        "arm mode with the speed loop: f_n = {:.3} Hz, ζ = {:.4}; without it ({}): f_n = {:.3} Hz, ζ = {:.4}. The loop feeds the motor speed back into the current, i.e. it acts like a damper b_ω = k_τ·k_t·K_p,ω on the motor shaft — damping the ideal current source lacks — but the arm moves relative to the motor on its spring, so only the part of the arm's motion the motor shares is damped.",
        with_loop.frequency_hz,
        with_loop.damping_ratio,
        match run.fidelity.electrical {
            crate::robot::Electrical::CurrentController => "the PI current controller following its own step",
            _ => "the ideal current source",
        },
        without_loop.frequency_hz,
        without_loop.damping_ratio
    );
    Ok(Some(LoopEffect {
        with_loop,
        without_loop,
        explanation,
    }))
}

/// Velocity row of the Bode output with its name: the arm for the robot (the Bode plot then
/// integrates it to the arm position), the motor speed otherwise (the current with the shaft held).
fn output_rows(res: &SimResult) -> (DVector<f64>, String) {
    let sys = &res.model.system;
    let mut vel = DVector::zeros(sys.n());
    let (flange, label) = match res.model.arm_flange {
        Some(a) => (a, Signal::ArmPosition.name()),
        None => (res.model.motor_flange, Signal::MotorSpeed.name()),
    };
    if let Some((b, ratio)) = sys.flange_body(flange) {
        vel[sys.bodies[b].v] = ratio;
    } else if let Some(k) = sys.current_state() {
        // locked shaft: the current is what moves
        vel[k] = 1.0;
    }
    (vel, label.into())
}

/// Runs the analyses for a configured run.
pub fn analyse(run: &Run, opts: AnalysisOptions) -> Result<Analysis, SimError> {
    let res = run.simulate()?;
    analyse_result(run, &res, opts)
}

/// Runs the analyses for a run whose simulation is already done.
pub fn analyse_result(run: &Run, res: &SimResult, opts: AnalysisOptions) -> Result<Analysis, SimError> {
    analyse_result_cached(run, res, opts, &mut Cache::default())
}

/// What the analyses keep between runs of the same session (the app re-analyses on every slider
/// step): the motor's time constants, re-simulated only when their inputs change.
#[derive(Clone, Debug, Default)]
pub struct Cache {
    /// Task 1 time constants.
    pub time_constants: time_constants::Cache,
}

/// [`analyse_result`] reusing what `cache` holds from earlier runs.
pub fn analyse_result_cached(run: &Run, res: &SimResult, opts: AnalysisOptions, cache: &mut Cache) -> Result<Analysis, SimError> {
    let sys = &res.model.system;
    let (x_op, u_op, op_text) = linear::operating_point(
        sys,
        &res.model.x0,
        res.states.last().expect("samples"),
        res.times[res.times.len() - 1],
    );
    let (a, b) = sys.jacobians(&x_op, &u_op);
    let (c_vel, out_name) = output_rows(res);
    // the oscillation a student sees: in the spring force (robot), in the motor speed otherwise
    let (c_dominance, dominance_output) = match linear::output_row(sys, &x_op, &u_op, Signal::SpringForce.name()) {
        Some(c) => (c, Signal::SpringForce.name().to_string()),
        None => (c_vel.clone(), out_name.clone()),
    };
    let step_time = run.params.get(crate::params::ParamKey::InputStepTime);
    // a speed loop is judged by the speed it controls: overshoot and settling of motor.speed
    let step_metrics = if res.distance.is_some() {
        // no step to measure: the reference reverses at the triggers
        None
    } else if run.fidelity.speed_loop == crate::robot::SpeedLoop::Pi {
        step_metrics::compute_for(res, Signal::MotorSpeed, step_time)
    } else {
        step_metrics::compute(res, step_time)
    };
    // dominance follows the oscillation seen in the dominance output (the spring force), also
    // when the step metrics shown are the speed loop's motor speed
    let dominance_metrics = match &step_metrics {
        Some(m) if m.signal != dominance_output && res.distance.is_none() => step_metrics::compute(res, step_time),
        _ => None,
    };
    let observed_hz = step_metrics
        .as_ref()
        .filter(|m| m.signal == dominance_output)
        .or(dominance_metrics.as_ref())
        .and_then(|m| m.oscillation_frequency_hz);
    let lin = linear::modes(sys, &a, &b, &c_dominance, observed_hz)?;
    let time_constants = cache.time_constants.compute(&run.params, &run.fidelity)?;
    let limits = limits::check(res, &run.params, run.fidelity)?;
    let sensitivity = if opts.sensitivity {
        sensitivity::compute(run, &x_op, &u_op, &lin)?
    } else {
        Vec::new()
    };
    let bode = if opts.bode_points > 0 && !sys.dynamic_states().is_empty() {
        let (_, ar, br, cr) = linear::reduce(sys, &a, &b, &c_vel);
        Some(linear::bode(
            &ar,
            &br,
            &cr,
            res.model.arm_flange.is_some(),
            opts.bode_points,
            sys_input_name(run),
            &out_name,
        ))
    } else {
        None
    };
    let solver_comparison = if opts.solver_comparison {
        solver_comparison(run)?
    } else {
        Vec::new()
    };
    let loop_effect = loop_effect(run, &lin.modes)?;
    Ok(Analysis {
        loop_effect,
        distance: res.distance.clone(),
        scenario: run.scenario.name().into(),
        modes: lin.modes,
        real_poles: lin.real_poles,
        dominant_mode: lin.dominant,
        dominance_output,
        time_constants,
        limits,
        states: res.state_info.clone(),
        notes: res.notes.clone(),
        solver: res.stats.clone(),
        step_metrics,
        sensitivity,
        bode,
        solver_comparison,
        block_diagram: res.block_diagram.clone(),
        operating_point: op_text,
        holding_input: res.model.holding_input,
        last: std::iter::once(("time".to_string(), serde_json::json!(res.times[res.times.len() - 1])))
            .chain(
                res.channels
                    .iter()
                    .map(|c| (c.name.clone(), serde_json::json!(c.values[c.values.len() - 1]))),
            )
            .collect(),
        params: run
            .params
            .list()
            .iter()
            .map(|p| (p.key.to_string(), serde_json::json!(p.value)))
            .collect(),
        fidelity: run
            .fidelity
            .options()
            .into_iter()
            .chain(std::iter::once((Method::KEY, run.method.as_str())))
            .map(|(k, v)| (k.to_string(), serde_json::json!(v)))
            .collect(),
    })
}

fn sys_input_name(run: &Run) -> &'static str {
    match run.fidelity.electrical {
        crate::robot::Electrical::VoltageSource => "source voltage u_m [V]",
        crate::robot::Electrical::CurrentSource => "motor current i [A]",
        crate::robot::Electrical::CurrentController => "current reference i_ref [A]",
    }
}

/// Task 10: the same run with the belt elastic and rigid, solved by an implicit (BDF) and an
/// explicit (Tsit45) method at rtol = 1e-6, atol = 1e-8.
pub fn solver_comparison(run: &Run) -> Result<Vec<SolverComparison>, SimError> {
    let tol = Tolerances { rtol: 1e-6, atol: 1e-8 };
    let belts: &[Compliance] = if run.fidelity.load == Load::Robot {
        &[Compliance::Elastic, Compliance::Rigid]
    } else {
        &[run.fidelity.belt]
    };
    let mut rows = Vec::new();
    for &belt in belts {
        let mut r = run.clone();
        r.fidelity.belt = belt;
        let model = r.model()?;
        let stiffness = solve::stiffness(&model.system, &model.x0);
        for &m in &[Method::Bdf, Method::Tsit45] {
            let kind = if m.is_implicit() { "implicit" } else { "explicit" };
            let label = if run.fidelity.load == Load::Robot {
                format!("belt {}, {} ({kind})", belt.as_str(), m.as_str())
            } else {
                format!("{}, {} ({kind})", run.fidelity.load.as_str(), m.as_str())
            };
            let stats = match solve::integrate(&model.system, &model.x0, r.t_end, r.dt, m, tol) {
                Ok(s) => s.stats,
                Err(e) => SolverStats {
                    method: format!("{} failed: {e}", m.as_str()),
                    ..Default::default()
                },
            };
            rows.push(SolverComparison {
                configuration: label,
                states: model.system.n(),
                stiffness_ratio: stiffness.ratio,
                fastest_eigenvalue_per_s: stiffness.fastest_per_s,
                solver: stats,
            });
        }
    }
    Ok(rows)
}
