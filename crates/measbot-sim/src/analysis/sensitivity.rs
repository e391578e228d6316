//! Task 12: how the dominant mode's frequency and damping ratio move with each parameter,
//! d/d ln p by central differences in ln p (relative step 1e-4) on the rebuilt model,
//! linearised at the nominal operating point. Zero-valued parameters have d/d ln p = 0.

use super::linear::{self, LinearAnalysis};
use crate::error::SimError;
use crate::params::{info_for, Group, ParamKey as K};
use crate::robot;
use crate::scenario::Run;
use nalgebra::Complex;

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
    /// d f/d ln p [Hz] (change of the undamped frequency for a 100 % relative change, linearised).
    pub d_frequency_hz_per_ln_p: f64,
    /// d ζ/d ln p.
    pub d_damping_ratio_per_ln_p: f64,
}

fn dominant_near(a: &nalgebra::DMatrix<f64>, target: Complex<f64>) -> Option<Complex<f64>> {
    a.complex_eigenvalues()
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|x, y| {
            (*x - target)
                .norm()
                .partial_cmp(&(*y - target).norm())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .copied()
}

/// Computes the sensitivities, sorted by |dζ/d ln p| descending.
pub fn compute(run: &Run, x_op: &[f64], u_op: &[f64], lin: &LinearAnalysis) -> Result<Vec<Sensitivity>, SimError> {
    let Some(lambda) = lin.dominant_eigenvalue else {
        return Ok(Vec::new());
    };
    let h = 1e-4;
    let mut out = Vec::new();
    for &key in K::ALL {
        let info = info_for(key);
        if !matches!(info.group, Group::Motor | Group::Belt | Group::Screw | Group::Arm)
            && !matches!(key, K::ControllerKp | K::ControllerKi | K::ControllerVoltageLimit)
        {
            continue;
        }
        let p0 = run.params.get(key);
        let (mut df, mut dz) = (0.0, 0.0);
        if p0 != 0.0 {
            let mut vals = [None, None];
            for (slot, sgn) in [(0usize, 1.0f64), (1, -1.0)] {
                let mut params = run.params.clone();
                params.set_unchecked(key, p0 * (sgn * h).exp());
                let model = robot::build(&params, &run.fidelity)?;
                if model.system.n() != x_op.len() {
                    continue;
                }
                let (a, _) = model.system.jacobians(x_op, u_op);
                vals[slot] = dominant_near(&a, lambda);
            }
            if let [Some(lp), Some(lm)] = vals {
                let f = |l: Complex<f64>| l.norm() / (2.0 * std::f64::consts::PI);
                let z = |l: Complex<f64>| -l.re / l.norm();
                df = (f(lp) - f(lm)) / (2.0 * h);
                dz = (z(lp) - z(lm)) / (2.0 * h);
            }
        }
        out.push(Sensitivity {
            key: key.as_str().into(),
            symbol: info.symbol.into(),
            value: p0,
            unit: info.unit.into(),
            d_frequency_hz_per_ln_p: df,
            d_damping_ratio_per_ln_p: dz,
        });
    }
    let _ = linear::eigenvector;
    out.sort_by(|a, b| {
        b.d_damping_ratio_per_ln_p
            .abs()
            .partial_cmp(&a.d_damping_ratio_per_ln_p.abs())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(out)
}
