//! Helpers shared by the integration tests.
#![allow(dead_code)]

use measbot_sim::params::{ParamKey as K, Parameters};
use measbot_sim::scenario::{Run, Scenario, SimResult};

/// A run with `key=value` settings applied (panics on a bad key: tests only).
pub fn run_with(s: Scenario, sets: &[(&str, &str)]) -> Run {
    let mut r = Run::new(s);
    for (k, v) in sets {
        r.set(k, v).unwrap_or_else(|e| panic!("{k}={v}: {e}"));
    }
    r
}

/// max |a − b| / max |a| over a channel.
pub fn rel_diff(a: &SimResult, b: &SimResult, channel: &str) -> f64 {
    let x = a.channel(channel).unwrap();
    let y = b.channel(channel).unwrap();
    assert_eq!(x.len(), y.len());
    let scale = x.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1e-300);
    x.iter().zip(y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max) / scale
}

/// Relative difference of two numbers.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The motor's current with the shaft held after the voltage step (Task 1):
/// i(t) = (u/R)·(1 − e^(−(t − t_s)·R/L)), 0 before the step at t_s.
pub fn locked_rotor_current(p: &Parameters, t: f64) -> f64 {
    let (r, l, u, ts) = (
        p.get(K::MotorResistance),
        p.get(K::MotorInductance),
        p.get(K::InputVoltage),
        p.get(K::InputStepTime),
    );
    if t < ts {
        0.0
    } else {
        u / r * (1.0 - (-(t - ts) * r / l).exp())
    }
}

/// The motor's speed with the shaft free after the voltage step (Preparation 1): the roots λ₁, λ₂
/// of s² + (R/L + b/J)·s + (R·b + k²)/(L·J) and ω(t) = ω∞·(1 + (λ₂e^(λ₁τ) − λ₁e^(λ₂τ))/(λ₁ − λ₂)),
/// τ = t − t_s, ω∞ = k·u/(k² + R·b) (overdamped with the data-sheet values).
pub fn free_shaft_speed(p: &Parameters, t: f64) -> f64 {
    let (r, l, u, k, j, b, ts) = (
        p.get(K::MotorResistance),
        p.get(K::MotorInductance),
        p.get(K::InputVoltage),
        p.get(K::MotorTorqueConstant),
        p.get(K::MotorInertia),
        p.get(K::MotorFriction),
        p.get(K::InputStepTime),
    );
    let (a1, a0) = (r / l + b / j, (r * b + k * k) / (l * j));
    let disc = (a1 * a1 - 4.0 * a0).sqrt();
    let (l1, l2) = ((-a1 + disc) / 2.0, (-a1 - disc) / 2.0);
    let w_inf = k * u / (k * k + r * b);
    let tt = t - ts;
    if tt < 0.0 {
        0.0
    } else {
        w_inf * (1.0 + (l2 * (l1 * tt).exp() - l1 * (l2 * tt).exp()) / (l1 - l2))
    }
}
