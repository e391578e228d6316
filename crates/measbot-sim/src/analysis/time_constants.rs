//! Task 1: the motor's time constants as the time to reach 1 − e⁻¹ ≈ 63.2 % of the final value
//! after a voltage step, measured on the simulated model (inductance included), compared with
//! the data sheet and with closed forms.
//!
//! * electrical: current i with the shaft held (ω = 0): i(t) = (u/R)(1 − e^(−t·R/L)) → τe = L/R;
//! * mechanical: speed ω with no load torque. Neglecting L it is first order with
//!   τm = J·R/(k_τ² + R·b); the data sheet's 10.2 ms matches J·R_I/k_τ² with the armature
//!   resistance R_I and no friction.

use crate::error::{SimError, SolveStage};
use crate::params::{ParamKey as K, Parameters};
use crate::robot::{self, Electrical, Fidelity, InductanceModel, Load};
use crate::solve::{self, Method, Tolerances};

/// Data-sheet electrical time constant [s] (Figure A.3).
pub const DATASHEET_ELECTRICAL_S: f64 = 2.95e-3;
/// Data-sheet mechanical time constant [s] (Figure A.3).
pub const DATASHEET_MECHANICAL_S: f64 = 10.2e-3;

/// Time constants and their explanation.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TimeConstants {
    /// Simulated electrical time constant [s].
    pub electrical_s: f64,
    /// Simulated mechanical time constant [s].
    pub mechanical_s: f64,
    /// Data sheet: 2.95 ms.
    pub datasheet_electrical_s: f64,
    /// Data sheet: 10.2 ms.
    pub datasheet_mechanical_s: f64,
    /// L/R with the terminal resistance [s].
    pub electrical_closed_form_s: f64,
    /// L/R_I with the armature resistance only [s].
    pub electrical_armature_resistance_s: f64,
    /// J·R/(k_τ² + R·b), first order, inductance neglected [s].
    pub mechanical_first_order_s: f64,
    /// J·R_I/k_τ², the data-sheet formula [s].
    pub mechanical_datasheet_formula_s: f64,
    /// (simulated − data sheet)/data sheet.
    pub electrical_deviation: f64,
    /// (simulated − data sheet)/data sheet.
    pub mechanical_deviation: f64,
    /// Inductance model used.
    pub inductance_model: String,
    /// In words, with numbers.
    pub explanation: String,
}

/// Time for `y` (a linear function of the state, row `c`) to reach 63.2 % of its final value
/// after a step at t = 0, on the composed model. Cubic Hermite refinement between samples.
fn rise_time(p: &Parameters, f: &Fidelity, which: &str) -> Result<f64, SimError> {
    let mut p = p.clone();
    p.set(K::InputStepTime, 0.0)?;
    let model = robot::build(&p, f)?;
    let sys = &model.system;
    let n = sys.n();
    let mut c = vec![0.0; n];
    if which == "current" {
        c[sys
            .current_state()
            .ok_or_else(|| SimError::invalid_model("motor circuit", "the time-constant model has no current state"))?] = 1.0;
    } else {
        let (b, r) = sys
            .flange_body(model.motor_flange)
            .ok_or_else(|| SimError::invalid_model("motor shaft", "it is fixed in the time-constant model"))?;
        c[sys.bodies[b].v] = r;
    }
    let u = sys.input(0.0);
    let (a, _) = sys.jacobians(&model.x0, &u);
    let eig = a.complex_eigenvalues();
    let scale = eig.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let slow = eig
        .iter()
        .map(|l| l.re.abs())
        .filter(|r| *r > 1e-9 * scale)
        .fold(f64::INFINITY, f64::min);
    if !slow.is_finite() {
        return Err(SimError::solve_failed(SolveStage::TimeConstant, "the model has no decaying mode"));
    }
    let horizon = 40.0 / slow;
    let samples = 20_000;
    let dt = horizon / samples as f64;
    let tol = Tolerances { rtol: 1e-11, atol: 1e-13 };
    let out = solve::integrate(sys, &model.x0, horizon, dt, Method::Auto, tol)?;
    let y = |x: &[f64]| c.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
    let yf = y(out.states.last().expect("samples"));
    let target = (1.0 - (-1.0f64).exp()) * yf;
    let mut dx = vec![0.0; n];
    for k in 1..out.times.len() {
        let (y0, y1) = (y(&out.states[k - 1]), y(&out.states[k]));
        if (y0 - target) * (y1 - target) <= 0.0 && y1 != y0 {
            // cubic Hermite on [t0, t1] with slopes c·f(x)
            sys.rhs(&out.states[k - 1], &u, &mut dx);
            let d0 = y(&dx) * dt;
            sys.rhs(&out.states[k], &u, &mut dx);
            let d1 = y(&dx) * dt;
            let h = |s: f64| {
                let (s2, s3) = (s * s, s * s * s);
                (2.0 * s3 - 3.0 * s2 + 1.0) * y0 + (s3 - 2.0 * s2 + s) * d0 + (-2.0 * s3 + 3.0 * s2) * y1 + (s3 - s2) * d1 - target
            };
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if (h(lo) <= 0.0) == (h(mid) <= 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Ok(out.times[k - 1] + 0.5 * (lo + hi) * dt);
        }
    }
    Err(SimError::solve_failed(
        SolveStage::TimeConstant,
        format!("the {which} never reaches 63 % of its final value"),
    ))
}

/// The parameters the time constants depend on (with the inductance model): the motor's
/// winding, rotor and friction, the inductor laws and the step voltage. Nothing else enters the
/// two motor-only models of [`compute`], so a change elsewhere (the arm, the belt) keeps them.
pub const INPUTS: &[K] = &[
    K::MotorTorqueConstant,
    K::MotorResistance,
    K::MotorArmatureResistance,
    K::MotorInductance,
    K::MotorInductanceSplit,
    K::MotorInertia,
    K::MotorFriction,
    K::InductorK1,
    K::InductorK2,
    K::InductorK3,
    K::InputVoltage,
];

/// The last computed time constants with what they were computed from, so that a change that
/// does not touch [`INPUTS`] or the inductance model does not simulate the motor again.
#[derive(Clone, Debug, Default)]
pub struct Cache {
    last: Option<(Vec<f64>, InductanceModel, TimeConstants)>,
}

impl Cache {
    /// [`compute`], or the stored result when its inputs are unchanged.
    pub fn compute(&mut self, p: &Parameters, f: &Fidelity) -> Result<TimeConstants, SimError> {
        let key: Vec<f64> = INPUTS.iter().map(|&k| p.get(k)).collect();
        if let Some((k, inductance, tc)) = &self.last {
            if *k == key && *inductance == f.inductance {
                return Ok(tc.clone());
            }
        }
        let tc = compute(p, f)?;
        self.last = Some((key, f.inductance, tc.clone()));
        Ok(tc)
    }
}

/// Computes both time constants for the motor with a voltage source and the given fidelity's
/// inductance model (linear when the fidelity has none, as under the ideal current source).
pub fn compute(p: &Parameters, f: &Fidelity) -> Result<TimeConstants, SimError> {
    let inductance = if f.inductance == InductanceModel::None {
        InductanceModel::Linear
    } else {
        f.inductance
    };
    let base = Fidelity {
        electrical: Electrical::VoltageSource,
        inductance,
        start: crate::robot::Start::Rest,
        // the motor's own time constants: no speed loop around it
        speed_loop: crate::robot::SpeedLoop::Off,
        ..*f
    };
    let te = rise_time(
        p,
        &Fidelity {
            load: Load::LockedShaft,
            ..base
        },
        "current",
    )?;
    let tm = rise_time(
        p,
        &Fidelity {
            load: Load::FreeShaft,
            ..base
        },
        "speed",
    )?;
    let (r, ra, l, j, k, b) = (
        p.get(K::MotorResistance),
        p.get(K::MotorArmatureResistance),
        p.get(K::MotorInductance),
        p.get(K::MotorInertia),
        p.get(K::MotorTorqueConstant),
        p.get(K::MotorFriction),
    );
    let te_cf = l / r;
    let te_ra = l / ra;
    let tm_fo = j * r / (k * k + r * b);
    let tm_ds = j * ra / (k * k);
    let de = (te - DATASHEET_ELECTRICAL_S) / DATASHEET_ELECTRICAL_S;
    let dm = (tm - DATASHEET_MECHANICAL_S) / DATASHEET_MECHANICAL_S;
    let explanation = format!(
        "Electrical: τe = {:.3} ms simulated vs {:.2} ms on the data sheet ({:+.1} %). With the shaft held the current is first order, τe = L/R = {:.3e}/{} = {:.3} ms: the data sheet divides the armature inductance by the terminal resistance R_r + R_I = {} Ω (with R_I = {} Ω alone it would be {:.2} ms). \
Mechanical: τm = {:.3} ms simulated vs {:.1} ms ({:+.1} %), the less accurate one. Neglecting L, τm = J·R/(k_τ² + R·b) = {:.3} ms; the data sheet's value matches J·R_I/k_τ² = {:.3e}·{}/{:.4}² = {:.2} ms, i.e. it uses the armature resistance {} Ω instead of the terminal resistance and neglects friction (b = {:.1e} is an estimate from the torque–speed diagram), the inductance adds a lag (second order) and k_τ carries ±10 % tolerance.",
        te * 1e3, DATASHEET_ELECTRICAL_S * 1e3, de * 100.0, l, r, te_cf * 1e3, r, ra, te_ra * 1e3,
        tm * 1e3, DATASHEET_MECHANICAL_S * 1e3, dm * 100.0, tm_fo * 1e3, j, ra, k, tm_ds * 1e3, ra, b
    );
    Ok(TimeConstants {
        electrical_s: te,
        mechanical_s: tm,
        datasheet_electrical_s: DATASHEET_ELECTRICAL_S,
        datasheet_mechanical_s: DATASHEET_MECHANICAL_S,
        electrical_closed_form_s: te_cf,
        electrical_armature_resistance_s: te_ra,
        mechanical_first_order_s: tm_fo,
        mechanical_datasheet_formula_s: tm_ds,
        electrical_deviation: de,
        mechanical_deviation: dm,
        inductance_model: inductance.as_str().into(),
        explanation,
    })
}
