//! Task 12: how the dominant mode's frequency and damping ratio move with each parameter.
//!
//! First-order eigenvalue perturbation on the linearisation, no re-simulation and no new
//! eigen-decomposition: with the dominant mode's right eigenvector v and left eigenvector y
//! (y·v = 1) of the reduced system matrix A,
//!
//!   dλ/dp = y·(∂A/∂p)·v,
//!
//! where ∂A/∂p comes from rebuilding A at p + h (forward difference against the nominal A, one
//! model build per parameter; h = 10⁻⁶·|p|, or 10⁻⁶ of the parameter's explore span when p = 0).
//! With λ = σ + jω_d:
//!
//!   ζ = −σ/|λ|,  dζ = (−ω_d²·dσ + σ·ω_d·dω_d)/|λ|³,  f_n = |λ|/2π,  df_n = (σ·dσ + ω_d·dω_d)/(2π·|λ|).
//!
//! The chart ranks parameters by the change of ζ for a *stated change* of each: +10 % of its
//! value, or, for a parameter that is 0 now (the dampings d_a and d_b by default), an increase by
//! 1 % of the explore span around its scenario default
//! ([`crate::params::ParamInfo::explore_range`]), so those appear too.
//!
//! The operating point is held fixed: exact for the linear models (A does not depend on it); for a
//! nonlinear one (tan-law spring, saturating inductor, PI saturation) the shift of the operating
//! point with p is not included. A parameter whose perturbed model cannot be built is left out.

use super::linear::{self, LinearAnalysis};
use crate::error::SimError;
use crate::params::{fmt_num, info_for, Group, ParamKey as K};
use crate::robot;
use crate::scenario::Run;
use nalgebra::{Complex, DMatrix};

/// Relative step of the forward difference for ∂A/∂p (of |p|, or of the explore span at p = 0):
/// small enough that the truncation error is ~1e-6 relative, large enough that rounding in A
/// (~1e-16 relative) stays ~1e-10.
const STEP: f64 = 1e-6;

/// Relative size of the stated change for a nonzero parameter (+10 %).
pub const STATED_RELATIVE_CHANGE: f64 = 0.1;
/// Stated change of a zero-default parameter, as a fraction of its explore span (1 %).
pub const STATED_SPAN_FRACTION: f64 = 0.01;

/// Sensitivity of the dominant mode to one parameter.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Sensitivity {
    /// Parameter key.
    pub key: String,
    /// Symbol.
    pub symbol: String,
    /// Current value.
    pub value: f64,
    /// Unit.
    pub unit: String,
    /// ∂f_n/∂p [Hz per unit of p].
    pub d_frequency_hz_per_unit: f64,
    /// ∂ζ/∂p [1 per unit of p].
    pub d_damping_ratio_per_unit: f64,
    /// p·∂f_n/∂p [Hz]: the change of the undamped frequency for a 100 % relative change, linearised
    /// (0 when p = 0).
    pub d_frequency_hz_per_ln_p: f64,
    /// p·∂ζ/∂p (0 when p = 0).
    pub d_damping_ratio_per_ln_p: f64,
    /// The stated change Δp the chart uses [unit of p]: +10 % of p, or 1 % of the explore span at p = 0.
    pub stated_change: f64,
    /// That change in words (`+10 % (+2.5 N·s/m)`, `0 → 20 N·s/m`).
    pub stated_change_text: String,
    /// ∂ζ/∂p·Δp: the damping ratio's change for the stated change, linearised.
    pub d_damping_ratio_for_change: f64,
    /// ∂f_n/∂p·Δp [Hz].
    pub d_frequency_hz_for_change: f64,
}

/// The parameters Task 12 varies: the mechanics, the motor and the current controller.
fn varied(key: K) -> bool {
    matches!(info_for(key).group, Group::Motor | Group::Belt | Group::Screw | Group::Arm)
        || matches!(key, K::ControllerKp | K::ControllerKi | K::ControllerVoltageLimit)
}

/// Computes the sensitivities, sorted by |Δζ for the stated change| descending.
pub fn compute(run: &Run, x_op: &[f64], u_op: &[f64], lin: &LinearAnalysis) -> Result<Vec<Sensitivity>, SimError> {
    let (Some(lambda), Some((v, y))) = (lin.dominant_eigenvalue, &lin.dominant_vectors) else {
        return Ok(Vec::new());
    };
    let (sigma, omega, mag) = (lambda.re, lambda.im, lambda.norm());
    // built from rest: the operating point is given, no equilibrium needs solving again
    let fidelity = robot::Fidelity {
        start: robot::Start::Rest,
        ..run.fidelity
    };
    let defaults = run.scenario.parameters();
    let reduced_a = |params: &crate::params::Parameters| -> Result<Option<DMatrix<Complex<f64>>>, SimError> {
        let model = robot::build(params, &fidelity)?;
        if model.system.n() != x_op.len() {
            return Ok(None);
        }
        let (a, b) = model.system.jacobians(x_op, u_op);
        let c = nalgebra::DVector::zeros(a.nrows());
        let (_, ar, _, _) = linear::reduce(&model.system, &a, &b, &c);
        Ok(Some(ar.map(|x| Complex::new(x, 0.0))))
    };
    let Ok(Some(a0)) = reduced_a(&run.params) else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for &key in K::ALL.iter().filter(|&&k| varied(k)) {
        let info = info_for(key);
        let p0 = run.params.get(key);
        let (lo, hi) = info.explore_range(defaults.get(key));
        let h = STEP * if p0 != 0.0 { p0.abs() } else { hi - lo };
        let mut plus = run.params.clone();
        plus.set_unchecked(key, p0 + h);
        let (d_sigma, d_omega) = match reduced_a(&plus) {
            Ok(Some(ap)) if ap.shape() == a0.shape() && a0.shape() == (v.len(), v.len()) => {
                let da = (ap - &a0) / Complex::new(h, 0.0);
                let dl = y.dot(&(&da * v));
                (dl.re, dl.im)
            }
            Ok(_) => (0.0, 0.0),
            // the perturbed model cannot be built (a limit of its range): no derivative to show
            _ => continue,
        };
        if !(d_sigma.is_finite() && d_omega.is_finite()) {
            continue;
        }
        let dz = (-omega * omega * d_sigma + sigma * omega * d_omega) / mag.powi(3);
        let df = (sigma * d_sigma + omega * d_omega) / (2.0 * std::f64::consts::PI * mag);
        let (change, change_text) = if p0 != 0.0 {
            let c = STATED_RELATIVE_CHANGE * p0;
            let sign = if c < 0.0 { "−" } else { "+" };
            (c, format!("+10 % ({sign}{} {})", fmt_num(c.abs()), info.unit))
        } else {
            let c = STATED_SPAN_FRACTION * (hi - lo);
            (c, format!("0 → {} {}", fmt_num(c), info.unit))
        };
        out.push(Sensitivity {
            key: key.as_str().into(),
            symbol: info.symbol.into(),
            value: p0,
            unit: info.unit.into(),
            d_frequency_hz_per_unit: df,
            d_damping_ratio_per_unit: dz,
            d_frequency_hz_per_ln_p: df * p0,
            d_damping_ratio_per_ln_p: dz * p0,
            stated_change: change,
            stated_change_text: change_text,
            d_damping_ratio_for_change: dz * change,
            d_frequency_hz_for_change: df * change,
        });
    }
    out.sort_by(|a, b| {
        b.d_damping_ratio_for_change
            .abs()
            .partial_cmp(&a.d_damping_ratio_for_change.abs())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(out)
}
