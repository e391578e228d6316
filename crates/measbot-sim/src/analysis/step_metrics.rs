//! Step-response metrics measured on the signal itself (not on the model): dominant oscillation
//! frequency from successive peaks, logarithmic decrement, peak and settling time.
//!
//! Signal: the spring force for the robot (the arm's oscillation on its spring), the motor speed
//! for the motor alone. Only samples after the step are used.

use crate::scenario::SimResult;
use crate::signals::Signal;

/// Metrics of one signal.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StepMetrics {
    /// Which channel.
    pub signal: String,
    /// Unit of the signal.
    pub unit: String,
    /// Frequency from the mean spacing of successive maxima [Hz] (None without oscillation).
    pub oscillation_frequency_hz: Option<f64>,
    /// Mean logarithmic decrement δ = ln(A_k/A_{k+1}) of the half peak-to-trough amplitudes.
    pub logarithmic_decrement: Option<f64>,
    /// Damping ratio from δ: ζ = δ/√(4π² + δ²).
    pub damping_ratio_from_decrement: Option<f64>,
    /// First maximum after the step (the overshoot), or the largest value without oscillation.
    pub peak_value: f64,
    /// Its time [s].
    pub peak_time_s: f64,
    /// Value at the end of the run.
    pub final_value: f64,
    /// Overshoot of the peak over the final value, relative to the step's change.
    pub overshoot: f64,
    /// Time after the step after which no swing larger than 2 % of the step's change occurs [s]
    /// (None when it is still oscillating at the end of the run).
    pub settling_time_s: Option<f64>,
    /// Number of oscillation cycles seen.
    pub cycles: usize,
}

impl StepMetrics {
    /// The metrics in one line, as `measbot-cli analyse` and the report print them.
    pub fn summary(&self) -> String {
        let o = |v: Option<f64>, unit: &str| v.map_or("—".to_string(), |x| format!("{} {unit}", crate::params::fmt_num(x)));
        format!(
            "step response of {} [{}]: oscillation {} , log decrement {}, ζ from decrement {}, peak {} at {} s, final {}, overshoot {:.2} %, settling (2 %) {}",
            self.signal,
            self.unit,
            o(self.oscillation_frequency_hz, "Hz"),
            o(self.logarithmic_decrement, ""),
            o(self.damping_ratio_from_decrement, ""),
            crate::params::fmt_num(self.peak_value),
            crate::params::fmt_num(self.peak_time_s),
            crate::params::fmt_num(self.final_value),
            self.overshoot * 100.0,
            o(self.settling_time_s, "s after the step")
        )
    }
}

/// Computes the metrics of the spring force (robot) or the motor speed (motor alone); None when
/// the run has no samples after the step.
pub fn compute(res: &SimResult, step_time: f64) -> Option<StepMetrics> {
    // the spring force of the robot, the motor speed of the motor models
    let signal = if res.signal(Signal::SpringForce).is_some() {
        Signal::SpringForce
    } else {
        Signal::MotorSpeed
    };
    compute_for(res, signal, step_time)
}

/// The metrics of one channel; None when the run lacks it or has no samples after the step.
pub fn compute_for(res: &SimResult, signal: Signal, step_time: f64) -> Option<StepMetrics> {
    compute_series(signal.name(), signal.unit(), &res.times, res.signal(signal)?, step_time)
}

/// The metrics of samples `y` at times `t` of a variable `name` [`unit`] (a workbench
/// model's variable); None without samples after the step.
pub fn compute_series(name: &str, unit: &str, t: &[f64], y: &[f64], step_time: f64) -> Option<StepMetrics> {
    let k0 = t.iter().position(|&tt| tt >= step_time)?;
    if y.len() - k0 < 5 {
        return None;
    }
    let y0 = y[k0.saturating_sub(1)];
    let yf = *y.last()?;
    let change = (yf - y0).abs().max(1e-300);
    let (mut peak, mut peak_t) = (y[k0], t[k0]);
    for k in k0..y.len() {
        if y[k] > peak {
            peak = y[k];
            peak_t = t[k];
        }
    }
    // extrema by hysteresis (a swing counts only when it exceeds 2 % of the step's change, so a
    // faint faster mode riding on the dominant one is not mistaken for it), refined by a parabola
    let delta = 0.02 * change;
    let refine = |k: usize| -> (f64, f64) {
        if k == 0 || k + 1 >= y.len() {
            return (t[k], y[k]);
        }
        let (a, b, c) = (y[k - 1], y[k], y[k + 1]);
        let denom = a - 2.0 * b + c;
        let s = if denom != 0.0 {
            (0.5 * (a - c) / denom).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        (t[k] + s * (t[k + 1] - t[k]), b - 0.25 * (a - c) * s)
    };
    let mut maxima: Vec<(f64, f64)> = Vec::new();
    let mut minima: Vec<(f64, f64)> = Vec::new();
    let (mut hi_k, mut lo_k) = (k0, k0);
    let mut looking_for_max = true;
    for k in k0..y.len() {
        if y[k] > y[hi_k] {
            hi_k = k;
        }
        if y[k] < y[lo_k] {
            lo_k = k;
        }
        if looking_for_max && y[k] < y[hi_k] - delta {
            maxima.push(refine(hi_k));
            lo_k = k;
            looking_for_max = false;
        } else if !looking_for_max && y[k] > y[lo_k] + delta {
            minima.push(refine(lo_k));
            hi_k = k;
            looking_for_max = true;
        }
    }
    // half peak-to-trough amplitudes: each maximum with the next minimum
    let mut amps: Vec<(f64, f64)> = Vec::new();
    for &(tm, vm) in &maxima {
        if let Some(&(_, vn)) = minima.iter().find(|m| m.0 > tm) {
            amps.push((tm, 0.5 * (vm - vn)));
        }
    }
    if let Some(&(tp, vp)) = maxima.first() {
        // the first overshoot, not a later value of a drifting signal
        peak = vp;
        peak_t = tp;
    }
    let significant: Vec<(f64, f64)> = amps.iter().copied().filter(|a| a.1 > 1e-9 * change.max(peak.abs())).collect();
    let freq = if significant.len() >= 2 {
        let span = significant.last()?.0 - significant[0].0;
        Some((significant.len() - 1) as f64 / span)
    } else {
        None
    };
    let dec = if significant.len() >= 2 {
        let n = (significant.len() - 1).min(20);
        let r = significant[0].1 / significant[n].1;
        if r > 0.0 {
            Some(r.ln() / n as f64)
        } else {
            None
        }
    } else {
        None
    };
    // settled after the last swing that the hysteresis still sees, if the signal then stays quiet
    let settle = match (maxima.last(), minima.last()) {
        (None, None) => Some(0.0),
        (a, b) => {
            let last = a.map(|x| x.0).unwrap_or(0.0).max(b.map(|x| x.0).unwrap_or(0.0));
            let period = freq.map(|f| 1.0 / f).unwrap_or(0.0);
            if t[t.len() - 1] - last > 2.0 * period.max(t[1] - t[0]) {
                Some((last - step_time).max(0.0))
            } else {
                None
            }
        }
    };
    Some(StepMetrics {
        signal: name.into(),
        unit: unit.into(),
        oscillation_frequency_hz: freq,
        logarithmic_decrement: dec,
        damping_ratio_from_decrement: dec.map(|d| d / (4.0 * std::f64::consts::PI.powi(2) + d * d).sqrt()),
        peak_value: peak,
        peak_time_s: peak_t,
        final_value: yf,
        overshoot: (peak - yf) / change,
        settling_time_s: settle,
        cycles: significant.len(),
    })
}
