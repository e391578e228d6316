//! Task 9: the data-sheet limits the simulation may exceed (the model itself has none), each
//! with the first time it is exceeded and the extreme value.

use crate::error::SimError;
use crate::params::{fmt_num, ParamKey as K, Parameters, RAD_PER_S_PER_RPM};
use crate::robot::{Electrical, Fidelity, Load};
use crate::scenario::SimResult;
use crate::signals::Signal;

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

impl LimitCheck {
    /// `EXCEEDED` or `ok`.
    pub fn status(&self) -> &'static str {
        if self.exceeded {
            "EXCEEDED"
        } else {
            "ok"
        }
    }

    /// The outcome in words: the limit, when it was first exceeded and the extreme value
    /// (`limit 628.3 rad/s: first exceeded at t = 1.2 s; extreme 2083 rad/s at t = 10 s`).
    pub fn outcome_text(&self) -> String {
        format!(
            "limit {} {}: {}; extreme {} {} at t = {} s",
            fmt_num(self.limit),
            self.unit,
            self.first_time_s
                .map(|t| format!("first exceeded at t = {} s", fmt_num(t)))
                .unwrap_or_else(|| "never exceeded".into()),
            fmt_num(self.extreme_value),
            self.unit,
            fmt_num(self.extreme_time_s)
        )
    }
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

/// Checks all limits on a result. Every number in the texts is the value in force (an edited
/// limit or k_τ shows as edited). The motor's limits apply to every model; the belt's and the
/// arm's to the robot: a channel those models must have and do not is an error naming it.
pub fn check(res: &SimResult, p: &Parameters, f: Fidelity) -> Result<Vec<LimitCheck>, SimError> {
    let mut required = vec![Signal::MotorSpeed, Signal::MotorCurrent, Signal::MotorVoltage];
    if f.load == Load::Robot {
        required.extend([Signal::BeltForce, Signal::ArmPosition]);
    }
    for s in required {
        res.require(s)?;
    }
    Ok(check_signals(&res.times, &|s| res.signal(s), p, Some(f)))
}

/// The limits whose signal `signal` gives (motor speed, the current and k_τ·i against the
/// torque and current ratings, the terminal voltage, the belt load, the arm's travel), with the
/// values in force of `p`; `f`, when the model is one of measbot's configurations, adds the
/// notes that depend on its source. A model built in the workbench passes the signals it has.
pub fn check_signals<'a>(t: &[f64], signal: &dyn Fn(Signal) -> Option<&'a [f64]>, p: &Parameters, f: Option<Fidelity>) -> Vec<LimitCheck> {
    let mut out = Vec::new();
    let k = p.get(K::MotorTorqueConstant);
    let ts = p.get(K::InputStepTime);
    let speed_limit = p.get(K::LimitSpeed);
    if let Some(speed) = signal(Signal::MotorSpeed) {
        out.push(check_one(
            (Signal::MotorSpeed.name(), Signal::MotorSpeed.name(), speed_limit),
            &format!("motor speed (max {} rpm)", fmt_num(speed_limit / RAD_PER_S_PER_RPM)),
            "rad/s",
            speed_limit,
            t,
            speed,
            None,
            ts,
        ));
    }
    if let Some(i) = signal(Signal::MotorCurrent) {
        let torque: Vec<f64> = i.iter().map(|i| k * i).collect();
        let peak_torque = p.get(K::LimitPeakTorque);
        out.push(check_one(
            ("motor.torque_peak", Signal::MotorCurrent.name(), peak_torque / k),
            &format!("motor torque k_τ·i vs peak stall torque {} N·m", fmt_num(peak_torque)),
            "N·m",
            peak_torque,
            t,
            &torque,
            None,
            ts,
        ));
        // the lab's current step against the continuous rating, with the values in force
        let continuous_torque = p.get(K::LimitContinuousTorque);
        let step_current = match f.map(|f| f.electrical) {
            None | Some(Electrical::VoltageSource) => None,
            Some(Electrical::CurrentSource | Electrical::CurrentController) => Some(p.get(K::InputCurrent)),
        };
        let step_note = step_current.filter(|i_step| k * i_step.abs() > continuous_torque).map(|i_step| {
        format!(
            "k_τ·{} A = {} N·m already exceeds the {} N·m continuous rating: the step itself is beyond it (with the data sheet's values, k_τ and the stall ratings are not exactly consistent, ±10 % tolerance)",
            fmt_num(i_step.abs()),
            fmt_num(k * i_step.abs()),
            fmt_num(continuous_torque)
        )
    });
        out.push(check_one(
            ("motor.torque_continuous", Signal::MotorCurrent.name(), continuous_torque / k),
            &format!(
                "motor torque k_τ·i vs continuous stall torque {} N·m (a thermal limit: brief excursions are allowed)",
                fmt_num(continuous_torque)
            ),
            "N·m",
            continuous_torque,
            t,
            &torque,
            step_note,
            ts,
        ));
        let pulse = p.get(K::LimitPulseCurrent);
        out.push(check_one(
            ("motor.current_pulse", Signal::MotorCurrent.name(), pulse),
            &format!("motor current vs maximum pulse current {} A", fmt_num(pulse)),
            "A",
            pulse,
            t,
            i,
            None,
            ts,
        ));
        let continuous_current = p.get(K::LimitContinuousCurrent);
        out.push(check_one(
            ("motor.current_continuous", Signal::MotorCurrent.name(), continuous_current),
            &format!("motor current vs continuous stall current {} A", fmt_num(continuous_current)),
            "A",
            continuous_current,
            t,
            i,
            None,
            ts,
        ));
    }
    let voltage_note = match f.map(|f| f.electrical) {
        Some(Electrical::CurrentSource) => Some(format!(
            "ideal current source: u = R·i + k_τ·ω (the model has no inductance). With the real l_I = {} mH the current step itself would need u = l_I·di/dt → ∞ at t = {} s (Preparation 5)",
            fmt_num(p.get(K::MotorInductance) * 1e3),
            fmt_num(ts)
        )),
        Some(Electrical::CurrentController) => Some(format!(
            "the controller output is limited to ±{} V",
            fmt_num(p.get(K::ControllerVoltageLimit))
        )),
        Some(Electrical::VoltageSource) | None => None,
    };
    let voltage_limit = p.get(K::LimitVoltage);
    if let Some(u) = signal(Signal::MotorVoltage) {
        out.push(check_one(
            (Signal::MotorVoltage.name(), Signal::MotorVoltage.name(), voltage_limit),
            &format!("terminal voltage u = R·i + L·di/dt + k_τ·ω vs {} V", fmt_num(voltage_limit)),
            "V",
            voltage_limit,
            t,
            u,
            voltage_note,
            ts,
        ));
    }
    let robot = f.is_none_or(|f| f.load == Load::Robot);
    if let (true, Some(belt)) = (robot, signal(Signal::BeltForce)) {
        let belt_limit = p.get(K::LimitBeltLoad);
        out.push(check_one(
            (Signal::BeltForce.name(), Signal::BeltForce.name(), belt_limit),
            &format!("belt load (max {} N)", fmt_num(belt_limit)),
            "N",
            belt_limit,
            t,
            belt,
            None,
            ts,
        ));
    }
    if let (true, Some(arm)) = (robot, signal(Signal::ArmPosition)) {
        // the travel is measured from where the arm starts
        let arm: Vec<f64> = arm.iter().map(|s| s - arm.first().copied().unwrap_or(0.0)).collect();
        let arm = arm.as_slice();
        let travel = p.get(K::LimitArmTravel);
        out.push(check_one(
            (Signal::ArmPosition.name(), Signal::ArmPosition.name(), travel),
            &format!("arm travel along the screw (±{} m from the start, mid-screw)", fmt_num(travel)),
            "m",
            travel,
            t,
            arm,
            Some("the model has no end stops: past this the arm would leave the screw".into()),
            ts,
        ));
    }
    out
}
