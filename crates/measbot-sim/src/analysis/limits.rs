//! Task 9: the data-sheet limits the simulation may exceed (the model itself has none), each
//! with the first time it is exceeded and the extreme value.

use crate::params::{ParamKey as K, Parameters};
use crate::robot::{Electrical, Fidelity};
use crate::scenario::SimResult;

/// One limit check.
#[derive(Clone, Debug, serde::Serialize)]
pub struct LimitCheck {
    /// Short key (`motor.speed`).
    pub key: String,
    /// What is limited.
    pub description: String,
    /// The limit (on the magnitude).
    pub limit: f64,
    /// Unit.
    pub unit: String,
    /// The plotted channel the limit bounds (`motor.current` for the torque limits).
    pub channel: String,
    /// The limit in that channel's unit (a torque limit divided by k_τ for the current).
    pub channel_limit: f64,
    /// Whether |value| exceeded the limit.
    pub exceeded: bool,
    /// First time |value| > limit [s] (interpolated between samples).
    pub first_time_s: Option<f64>,
    /// Value of largest magnitude (with sign).
    pub extreme_value: f64,
    /// When it occurred [s].
    pub extreme_time_s: f64,
    /// Remarks (e.g. the impulse an ideal current step would need with the real inductance).
    pub note: Option<String>,
}

#[allow(clippy::too_many_arguments)] // one row of the limits table
fn check_one(
    (key, channel, channel_limit): (&str, &str, f64),
    description: &str,
    unit: &str,
    limit: f64,
    times: &[f64],
    values: &[f64],
    note: Option<String>,
    step_time: f64,
) -> LimitCheck {
    let mut first = None;
    let (mut ext, mut ext_t) = (0.0f64, 0.0);
    // tolerance: a value equal to the limit up to rounding (the 3.9 A step) is not a violation
    let lim = limit * (1.0 + 1e-9);
    for k in 0..values.len() {
        let v = values[k];
        if v.abs() > ext.abs() {
            ext = v;
            ext_t = times[k];
        }
        if first.is_none() && v.abs() > lim {
            first = Some(if k == 0 {
                times[0]
            } else {
                let (a0, a1) = (values[k - 1].abs(), v.abs());
                if times[k - 1] < step_time && step_time <= times[k] {
                    // the input jumps at the step: the value after the step is what exceeds
                    step_time
                } else if a0 < lim && a1 != a0 && (values[k - 1].signum() == v.signum()) {
                    times[k - 1] + (lim - a0) / (a1 - a0) * (times[k] - times[k - 1])
                } else {
                    times[k]
                }
            });
        }
    }
    LimitCheck {
        key: key.into(),
        description: description.into(),
        limit,
        unit: unit.into(),
        channel: channel.into(),
        channel_limit,
        exceeded: first.is_some(),
        first_time_s: first,
        extreme_value: ext,
        extreme_time_s: ext_t,
        note,
    }
}

/// Checks all limits on a result.
pub fn check(res: &SimResult, p: &Parameters, f: Fidelity) -> Vec<LimitCheck> {
    let t = &res.times;
    let mut out = Vec::new();
    let k = p.get(K::MotorTorqueConstant);
    let ts = p.get(K::InputStepTime);
    if let Some(w) = res.channel("motor.speed") {
        let rpm: Vec<f64> = w.to_vec();
        out.push(check_one(
            ("motor.speed", "motor.speed", p.get(K::LimitSpeed)),
            "motor speed (max 6000 rpm)",
            "rad/s",
            p.get(K::LimitSpeed),
            t,
            &rpm,
            None,
            ts,
        ));
    }
    if let Some(i) = res.channel("motor.current") {
        let torque: Vec<f64> = i.iter().map(|i| k * i).collect();
        out.push(check_one(
            ("motor.torque_peak", "motor.current", p.get(K::LimitPeakTorque) / k),
            "motor torque k_τ·i vs peak stall torque",
            "N·m",
            p.get(K::LimitPeakTorque),
            t,
            &torque,
            None,
            ts,
        ));
        out.push(check_one(
            ("motor.torque_continuous", "motor.current", p.get(K::LimitContinuousTorque) / k),
            "motor torque k_τ·i vs continuous stall torque (a thermal limit: brief excursions are allowed)",
            "N·m",
            p.get(K::LimitContinuousTorque),
            t,
            &torque,
            Some(format!("k_τ·3.9 A = {:.4} N·m already exceeds the 0.2 N·m rating: the data sheet's k_τ and stall ratings are not exactly consistent (±10 % tolerance)", k * 3.9)),
            ts,
        ));
        out.push(check_one(
            ("motor.current_pulse", "motor.current", p.get(K::LimitPulseCurrent)),
            "motor current vs maximum pulse current",
            "A",
            p.get(K::LimitPulseCurrent),
            t,
            i,
            None,
            ts,
        ));
        out.push(check_one(
            ("motor.current_continuous", "motor.current", p.get(K::LimitContinuousCurrent)),
            "motor current vs continuous stall current",
            "A",
            p.get(K::LimitContinuousCurrent),
            t,
            i,
            None,
            ts,
        ));
    }
    if let Some(u) = res.channel("motor.voltage") {
        let note = match f.electrical {
            Electrical::CurrentSource => Some(format!(
                "ideal current source: u = R·i + k_τ·ω (the model has no inductance). With the real l_I = {} mH the current step itself would need u = l_I·di/dt → ∞ at t = {} s (Preparation 5)",
                crate::params::fmt_num(p.get(K::MotorInductance) * 1e3),
                crate::params::fmt_num(ts)
            )),
            Electrical::CurrentController => Some(format!("the controller output is limited to ±{} V", p.get(K::ControllerVoltageLimit))),
            Electrical::VoltageSource => None,
        };
        out.push(check_one(
            ("motor.voltage", "motor.voltage", p.get(K::LimitVoltage)),
            "terminal voltage u = R·i + L·di/dt + k_τ·ω",
            "V",
            p.get(K::LimitVoltage),
            t,
            u,
            note,
            ts,
        ));
    }
    if let Some(fb) = res.channel("belt.force") {
        out.push(check_one(
            ("belt.force", "belt.force", p.get(K::LimitBeltLoad)),
            "belt load (max 200 N)",
            "N",
            p.get(K::LimitBeltLoad),
            t,
            fb,
            None,
            ts,
        ));
    }
    if let Some(x) = res.channel("arm.position") {
        out.push(check_one(
            ("arm.position", "arm.position", p.get(K::LimitArmTravel)),
            "arm travel along the 1 m screw (starting mid-screw)",
            "m",
            p.get(K::LimitArmTravel),
            t,
            x,
            Some("the model has no end stops: past this the arm would leave the screw".into()),
            ts,
        ));
    }
    out
}
