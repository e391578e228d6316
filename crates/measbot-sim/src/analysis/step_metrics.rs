//! Step-response metrics measured on the signal itself (not on the model): dominant oscillation
//! frequency from successive peaks, logarithmic decrement, overshoot in the direction of travel
//! (an undershoot for a falling response) and the ±2 % settling time.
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
    /// Value just before the step, y₀.
    pub initial_value: f64,
    /// The extreme value in the direction of travel (y_f − y₀): the first overshoot's peak
    /// (a minimum when the response falls), or, without overshoot, the value closest to y_f.
    pub peak_value: f64,
    /// Its time [s].
    pub peak_time_s: f64,
    /// Value at the end of the run, y_f.
    pub final_value: f64,
    /// Overshoot beyond the final value in the direction of travel, relative to the step's
    /// change: max over t ≥ t_step of s·(y − y_f)/|y_f − y₀| with s = sign(y_f − y₀); 0 for a
    /// monotone approach. For a falling response it is the undershoot below y_f.
    pub overshoot: f64,
    /// Settling time: the last time after the step at which |y − y_f| > 2 %·|y_f − y₀|,
    /// measured from the step (linear interpolation of the band crossing) [s]. None when the
    /// signal is still outside the band in the last tenth of the run (not settled) or has no
    /// step.
    pub settling_time_s: Option<f64>,
    /// Number of oscillation cycles seen.
    pub cycles: usize,
}

/// The settling band: ±2 % of the step's change.
pub const SETTLING_BAND: f64 = 0.02;

impl StepMetrics {
    /// Whether the response falls (y_f < y₀).
    pub fn falls(&self) -> bool {
        self.final_value < self.initial_value
    }

    /// The overshoot in words: "overshoot 12.3 % above the final value (peak … at … s)", its
    /// mirror "undershoot … below" for a falling response, or "no overshoot (monotone …)".
    pub fn overshoot_text(&self) -> String {
        let f = crate::params::fmt_num;
        if self.final_value == self.initial_value {
            return "no step in this signal (no overshoot)".into();
        }
        let (word, side, extreme) = if self.falls() {
            ("undershoot", "below", "minimum")
        } else {
            ("overshoot", "above", "peak")
        };
        if self.overshoot > 0.0 {
            format!(
                "{word} {:.2} % of the step {side} the final value ({extreme} {} {} at {} s)",
                self.overshoot * 100.0,
                f(self.peak_value),
                self.unit,
                f(self.peak_time_s)
            )
        } else {
            format!(
                "no overshoot (it {} monotonically to the final value)",
                if self.falls() { "falls" } else { "rises" }
            )
        }
    }

    /// The settling time in words: "settles within ±2 % of the final value 4.6 ms after the
    /// step" or why there is none.
    pub fn settling_text(&self) -> String {
        match self.settling_time_s {
            Some(t) => format!(
                "settles within ±{:.0} % of the step around the final value {} s after the step",
                SETTLING_BAND * 100.0,
                crate::params::fmt_num(t)
            ),
            None if self.final_value == self.initial_value => "no settling time (no step in this signal)".into(),
            None => format!(
                "not settled: still outside ±{:.0} % of the step around the final value in the last tenth of the run",
                SETTLING_BAND * 100.0
            ),
        }
    }

    /// The metrics in one line, as `measbot-cli analyse` and the report print them.
    pub fn summary(&self) -> String {
        let o = |v: Option<f64>, unit: &str| v.map_or("—".to_string(), |x| format!("{} {unit}", crate::params::fmt_num(x)));
        format!(
            "step response of {} [{}] from {} to {} {}: oscillation {}, log decrement {}, ζ from decrement {}; {}; {}",
            self.signal,
            self.unit,
            crate::params::fmt_num(self.initial_value),
            crate::params::fmt_num(self.final_value),
            self.unit,
            o(self.oscillation_frequency_hz, "Hz"),
            o(self.logarithmic_decrement, ""),
            o(self.damping_ratio_from_decrement, ""),
            self.overshoot_text(),
            self.settling_text()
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
    metrics_of(signal.name(), signal.unit(), &res.times, res.signal(signal)?, step_time)
}

/// The metrics of samples `y` at times `t` (same length) of a channel `name` [`unit`] after a
/// step at `step_time`; None with fewer than 5 samples after the step.
pub fn metrics_of(name: &str, unit: &str, t: &[f64], y: &[f64], step_time: f64) -> Option<StepMetrics> {
    if y.len() != t.len() {
        return None;
    }
    let k0 = t.iter().position(|&tt| tt >= step_time)?;
    if y.len() - k0 < 5 {
        return None;
    }
    let y0 = y[k0.saturating_sub(1)];
    let yf = *y.last()?;
    let dir = if yf >= y0 { 1.0 } else { -1.0 };
    let change = (yf - y0).abs().max(1e-300);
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
    // the extreme in the direction of travel: the samples and the parabola-refined extrema
    let (mut peak_t, mut peak) = (t[y.len() - 1], yf);
    let beyond = |v: f64| dir * (v - yf);
    let extrema = if dir > 0.0 { &maxima } else { &minima };
    for (tk, vk) in (k0..y.len()).map(|k| (t[k], y[k])).chain(extrema.iter().copied()) {
        if beyond(vk) > beyond(peak) {
            (peak_t, peak) = (tk, vk);
        }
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
    // settled: the last sample outside the band |y − y_f| ≤ 2 %·|Δy|, its crossing interpolated
    let band = SETTLING_BAND * change;
    let settle = if yf == y0 {
        None
    } else {
        match (k0..y.len()).rev().find(|&k| (y[k] - yf).abs() > band) {
            None => Some((t[k0] - step_time).max(0.0)),
            Some(k) if k + 1 < y.len() => {
                let (ea, eb) = ((y[k] - yf).abs() - band, (y[k + 1] - yf).abs() - band);
                let tc = t[k] + (t[k + 1] - t[k]) * ea / (ea - eb);
                let t_end = t[y.len() - 1];
                (tc <= t_end - 0.1 * (t_end - step_time)).then_some((tc - step_time).max(0.0))
            }
            Some(_) => None,
        }
    };
    Some(StepMetrics {
        signal: name.into(),
        unit: unit.into(),
        oscillation_frequency_hz: freq,
        logarithmic_decrement: dec,
        damping_ratio_from_decrement: dec.map(|d| d / (4.0 * std::f64::consts::PI.powi(2) + d * d).sqrt()),
        initial_value: y0,
        peak_value: peak,
        peak_time_s: peak_t,
        final_value: yf,
        overshoot: (beyond(peak) / change).max(0.0),
        settling_time_s: settle,
        cycles: significant.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples of `f` on 0…t_end with `n` intervals.
    fn sampled(t_end: f64, n: usize, f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=n).map(|k| t_end * k as f64 / n as f64).collect();
        let y = t.iter().map(|&x| f(x)).collect();
        (t, y)
    }

    #[test]
    fn a_first_order_step_settles_at_tau_ln_50_without_overshoot() {
        // y = 1 − e^(−t/τ): |y − 1| = e^(−t/τ) = 0.02 at t = τ·ln 50
        let tau = 0.0148;
        let (t, y) = sampled(12.0 * tau, 24_000, |x| 3.0 * (1.0 - (-x / tau).exp()));
        let m = metrics_of("motor.speed", "rad/s", &t, &y, 0.0).unwrap();
        // the band is around the run's final value y(12τ) = 3·(1 − e^(−12)):
        // e^(−t/τ) − e^(−12) = 0.02·(1 − e^(−12)), which is τ·ln 50 within 4e-4 τ
        let tail = (-12.0_f64).exp();
        let expected = -tau * (0.02 * (1.0 - tail) + tail).ln();
        assert!((expected - tau * 50f64.ln()).abs() < 4e-4 * tau);
        let ts = m.settling_time_s.unwrap();
        assert!((ts - expected).abs() < 1e-6 * expected.max(1.0) + 1e-7, "{ts} vs {expected}");
        assert_eq!(m.overshoot, 0.0);
        assert!(m.summary().contains("no overshoot (it rises monotonically"), "{}", m.summary());
        assert!(!m.summary().contains("settles within ±2 % of the step around the final value 0 s"));
        assert!(m.settling_text().starts_with("settles within ±2 %"));
    }

    #[test]
    fn a_second_order_step_overshoots_by_exp_of_minus_pi_zeta_over_sqrt_one_minus_zeta_squared() {
        let (zeta, wn) = (0.2_f64, 2.0 * std::f64::consts::PI * 5.0);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let step = |x: f64| {
            if x < 0.5 {
                10.0
            } else {
                let s = x - 0.5;
                10.0 + 4.0 * (1.0 - (-zeta * wn * s).exp() * ((wd * s).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * s).sin()))
            }
        };
        let (t, y) = sampled(4.0, 40_000, step);
        let m = metrics_of("x", "m", &t, &y, 0.5).unwrap();
        let mp = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        assert!((m.overshoot - mp).abs() < 1e-5, "{} vs {mp}", m.overshoot);
        // the first peak at π/ω_d after the step
        assert!((m.peak_time_s - 0.5 - std::f64::consts::PI / wd).abs() < 1e-4);
        assert!(m
            .overshoot_text()
            .starts_with(&format!("overshoot {:.2} % of the step above", mp * 100.0)));
        // the envelope e^(−ζω_n t)/√(1−ζ²) reaches 2 % no later than ln(50/√(1−ζ²))/(ζω_n)
        let bound = (50.0 / (1.0 - zeta * zeta).sqrt()).ln() / (zeta * wn);
        let ts = m.settling_time_s.unwrap();
        assert!(ts <= bound && ts > 0.6 * bound, "{ts} vs envelope bound {bound}");
        assert!((m.oscillation_frequency_hz.unwrap() - wd / std::f64::consts::TAU).abs() < 1e-3);
    }

    #[test]
    fn a_falling_response_reports_its_undershoot_below_the_final_value() {
        // from 5 down to 2 with ζ = 0.5: undershoot exp(−π·0.5/√0.75) = 16.3 % below 2
        let (zeta, wn) = (0.5_f64, 20.0);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let (t, y) = sampled(3.0, 30_000, |s| {
            5.0 - 3.0 * (1.0 - (-zeta * wn * s).exp() * ((wd * s).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * s).sin()))
        });
        let m = metrics_of("spring.force", "N", &t, &y, 0.0).unwrap();
        let mp = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        assert!(m.falls() && (m.overshoot - mp).abs() < 1e-5, "{}", m.overshoot);
        assert!((m.peak_value - (2.0 - 3.0 * mp)).abs() < 1e-5, "the minimum {}", m.peak_value);
        assert!(
            m.overshoot_text()
                .starts_with("undershoot 16.30 % of the step below the final value"),
            "{}",
            m.overshoot_text()
        );
        // a monotone fall: no overshoot, in words, and a settling time τ·ln 50
        let (t, y) = sampled(1.0, 10_000, |s| 2.0 + 3.0 * (-s / 0.05).exp());
        let m = metrics_of("spring.force", "N", &t, &y, 0.0).unwrap();
        assert_eq!(m.overshoot_text(), "no overshoot (it falls monotonically to the final value)");
        assert!((m.settling_time_s.unwrap() - 0.05 * 50f64.ln()).abs() < 1e-5);
    }

    #[test]
    fn a_signal_still_ringing_at_the_end_has_no_settling_time() {
        let (t, y) = sampled(2.0, 20_000, |s| 1.0 - (-0.1 * s).exp() * (40.0 * s).cos());
        let m = metrics_of("x", "m", &t, &y, 0.0).unwrap();
        assert_eq!(m.settling_time_s, None);
        assert!(m.settling_text().starts_with("not settled"));
    }
}
