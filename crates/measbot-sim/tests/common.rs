//! Helpers shared by the integration tests.
#![allow(dead_code)]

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
