//! The static laws the lab asks to draw, sampled from the elements' own functions (no formula
//! typed twice): the arm spring's force against its deflection, linear F = K·δ and the tan law of
//! seed 001 eq. (2) F = (0.0012·K/π)·tan(π/0.0012·δ) (Session 2 ex. 6a); the saturating coil's
//! flux Φ(i) = k₁·atan(k₂·i) and its inductance L(i) (Session 1 ex. 5).
//!
//! By eq. (2) the tan's period is w = 1.2 mm, so the force is singular at δ = ±w/2 = ±0.6 mm
//! (and again every 1.2 mm beyond); a curve is returned as branches between the singularities.

use crate::elements::{Inductor, SpringLaw};
use crate::params::{ParamKey as K, Parameters};
use crate::robot::arm::TANGENT_PERIOD_M;

/// One continuous piece of a curve: (x, y) points.
pub type Branch = Vec<[f64; 2]>;

/// The spring's two laws over a deflection range, for a plot.
#[derive(Clone, Debug)]
pub struct SpringCurves {
    /// K [N/m].
    pub stiffness_n_per_m: f64,
    /// Linear law F = K·δ: points (δ [mm], F [N]).
    pub linear: Branch,
    /// Tan law, one branch between each pair of singularities: points (δ [mm], F [N]), cut
    /// where |F| exceeds `force_limit_n`.
    pub tangent: Vec<Branch>,
    /// Deflections of the singularities inside the range [mm] (±0.6 mm, ±1.8 mm, …).
    pub singularities_mm: Vec<f64>,
    /// Period of the tan [mm] (1.2 mm).
    pub period_mm: f64,
    /// Where the curves are cut [N].
    pub force_limit_n: f64,
}

/// The arm spring's laws for stiffness `K` (`arm.spring_stiffness`) over |δ| ≤ `range_mm`,
/// `n` points each, cut at |F| ≤ `force_limit_n`.
pub fn spring_curves(p: &Parameters, range_mm: f64, n: usize, force_limit_n: f64) -> SpringCurves {
    let k = p.get(K::ArmSpringStiffness);
    let linear_law = SpringLaw::Linear { stiffness: k };
    let tan_law = SpringLaw::Tangent {
        stiffness: k,
        period_m: TANGENT_PERIOD_M,
    };
    let n = n.max(2);
    let xs: Vec<f64> = (0..n).map(|j| -range_mm + 2.0 * range_mm * j as f64 / (n - 1) as f64).collect();
    let linear = xs.iter().map(|&d| [d, linear_law.force(d * 1e-3)]).collect();
    let half_mm = tan_law.singular_deflection().unwrap_or(f64::INFINITY) * 1e3;
    let period_mm = 2.0 * half_mm;
    let mut singularities_mm = Vec::new();
    let mut s = half_mm;
    while s <= range_mm {
        singularities_mm.push(-s);
        singularities_mm.push(s);
        s += period_mm;
    }
    singularities_mm.sort_by(f64::total_cmp);
    let mut tangent: Vec<Branch> = Vec::new();
    let mut current: Branch = Vec::new();
    let mut last_branch = None;
    for &d in &xs {
        // which period the point lies in: the branch index between singularities
        let branch = ((d + half_mm) / period_mm).floor() as i64;
        if last_branch != Some(branch) && !current.is_empty() {
            tangent.push(std::mem::take(&mut current));
        }
        last_branch = Some(branch);
        let f = tan_law.force(d * 1e-3);
        if f.is_finite() && f.abs() <= force_limit_n {
            current.push([d, f]);
        }
    }
    if !current.is_empty() {
        tangent.push(current);
    }
    tangent.retain(|b| !b.is_empty());
    SpringCurves {
        stiffness_n_per_m: k,
        linear,
        tangent,
        singularities_mm,
        period_mm,
        force_limit_n,
    }
}

/// The saturating coil's flux and inductance over a current range, for a plot.
#[derive(Clone, Debug)]
pub struct InductorCurves {
    /// Φ(i): points (i [A], Φ [mWb]).
    pub flux: Branch,
    /// L(i): points (i [A], L [mH]).
    pub inductance: Branch,
    /// The linear coil's flux l_I·i for comparison: points (i [A], Φ [mWb]).
    pub linear_flux: Branch,
    /// Small-signal inductance k₁·k₂/k₃ [mH].
    pub small_signal_mh: f64,
}

/// The coil of seed 001 exercise 5 with the parameters' k₁, k₂, k₃ over |i| ≤ `range_a`.
pub fn inductor_curves(p: &Parameters, range_a: f64, n: usize) -> InductorCurves {
    let coil = Inductor::Nonlinear {
        name: "motor.L(i)".into(),
        k1: p.get(K::InductorK1),
        k2: p.get(K::InductorK2),
        k3: p.get(K::InductorK3),
    };
    let linear = Inductor::Linear {
        name: "motor.L".into(),
        inductance: p.get(K::MotorInductance),
    };
    let n = n.max(2);
    let is: Vec<f64> = (0..n).map(|j| -range_a + 2.0 * range_a * j as f64 / (n - 1) as f64).collect();
    InductorCurves {
        flux: is.iter().map(|&i| [i, coil.flux(i) * 1e3]).collect(),
        inductance: is.iter().map(|&i| [i, coil.inductance(i) * 1e3]).collect(),
        linear_flux: is.iter().map(|&i| [i, linear.flux(i) * 1e3]).collect(),
        small_signal_mh: coil.inductance(0.0) * 1e3,
    }
}

/// The smallest and largest value of a run's channel (the operating range to mark), if any.
pub fn operating_range(values: &[f64]) -> Option<(f64, f64)> {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    (lo <= hi).then_some((lo, hi))
}
