//! Linearisation, eigenvalues → modes (frequency, damping ratio, mode shape), dominance by
//! residues, and the frequency response G(jω) = C·(jωI − A)⁻¹·B.

use crate::compose::System;
use crate::error::{SimError, SolveStage};
use nalgebra::{Complex, DMatrix, DVector};

type C64 = Complex<f64>;

/// Participation of one body in a mode.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ShapeEntry {
    /// Body name.
    pub body: String,
    /// Share of the mode's kinetic energy in this body (0…1).
    pub energy_share: f64,
    /// Relative velocity amplitude (largest = 1).
    pub relative_amplitude: f64,
    /// Phase of the velocity relative to the largest one [deg].
    pub phase_deg: f64,
}

/// An oscillatory mode (one of a complex-conjugate eigenvalue pair λ = σ ± jω_d).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Mode {
    /// Undamped natural frequency |λ|/2π [Hz].
    pub frequency_hz: f64,
    /// Damping ratio −Re λ/|λ|.
    pub damping_ratio: f64,
    /// Damped frequency Im λ/2π [Hz].
    pub damped_frequency_hz: f64,
    /// Re λ [1/s].
    pub eigenvalue_re: f64,
    /// Im λ [rad/s].
    pub eigenvalue_im: f64,
    /// Which bodies move.
    pub shape: Vec<ShapeEntry>,
    /// Amplitude of this mode's oscillation in the step response of the dominance output
    /// (the spring force for the robot, the motor speed for the motor alone), relative to the
    /// largest mode: 2·|r/λ| with the residue r = (c·v)(y·b) of the mode's right (v) and left (y)
    /// eigenvectors, normalised so that y·v = 1.
    pub participation: f64,
}

impl Mode {
    /// Which bodies move, in words: each body with more than 0.5 % of the mode's kinetic energy
    /// and its share (`arm 78 %, belt.large_disc 20 %`).
    pub fn shape_text(&self) -> String {
        self.shape
            .iter()
            .filter(|e| e.energy_share > 0.005)
            .map(|e| format!("{} {:.0} %", e.body, e.energy_share * 100.0))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A real pole.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Pole {
    /// λ [1/s].
    pub eigenvalue: f64,
    /// Time constant −1/λ [s] (infinite for λ = 0: a free position).
    pub time_constant_s: Option<f64>,
}

/// Result of [`modes`].
#[derive(Clone, Debug)]
pub struct LinearAnalysis {
    /// Oscillatory modes ascending in frequency.
    pub modes: Vec<Mode>,
    /// Real poles.
    pub real_poles: Vec<Pole>,
    /// Index of the dominant mode.
    pub dominant: Option<usize>,
    /// Eigenvalue of the dominant mode (upper half plane).
    pub dominant_eigenvalue: Option<C64>,
    /// The dominant mode's right eigenvector v (A·v = λ·v) and left eigenvector y (y·A = λ·y)
    /// of the reduced system, scaled so that y·v = 1: then dλ/dp = y·(∂A/∂p)·v.
    pub dominant_vectors: Option<(DVector<C64>, DVector<C64>)>,
}

/// Operating point for linearisation: for linear systems any point (A, B constant: the initial
/// state with the input after the step); for nonlinear ones the state at the end of the run.
pub fn operating_point(sys: &System, x0: &[f64], x_end: &[f64], t_end: f64) -> (Vec<f64>, Vec<f64>, String) {
    if sys.is_linear() {
        (
            x0.to_vec(),
            sys.input(t_end.max(sys.signal.time)).to_vec(),
            "linear model: A and B are constant".into(),
        )
    } else {
        (
            x_end.to_vec(),
            sys.input(t_end).to_vec(),
            format!("nonlinear model, linearised about the state at the end of the run (t = {t_end} s)"),
        )
    }
}

/// The row c with y ≈ c·x of the probe `name` linearised at (x, u): ∂y/∂x by central
/// differences (exact to rounding where the probe is linear in the state, as the lab's are).
pub fn output_row(sys: &System, x: &[f64], u: &[f64], name: &str) -> Option<DVector<f64>> {
    let k = sys.probes.iter().position(|p| p.name == name)?;
    let n = sys.n();
    let mut out = vec![0.0; sys.probes.len()];
    let mut xp = x.to_vec();
    let mut row = DVector::zeros(n);
    for j in 0..n {
        let h = 1e-6 * x[j].abs().max(1e-3);
        xp[j] = x[j] + h;
        sys.outputs(&xp, u, &mut out);
        let up = out[k];
        xp[j] = x[j] - h;
        sys.outputs(&xp, u, &mut out);
        row[j] = (up - out[k]) / (2.0 * h);
        xp[j] = x[j];
    }
    Some(row)
}

/// Eigenvector of `a` for eigenvalue `lambda` by inverse iteration.
pub fn eigenvector(a: &DMatrix<f64>, lambda: C64) -> DVector<C64> {
    let n = a.nrows();
    let ac: DMatrix<C64> = a.map(|v| C64::new(v, 0.0));
    let scale = 1.0 + lambda.norm() + a.norm();
    let mu = lambda + C64::new(1e-11 * scale, 1e-11 * scale);
    let m = &ac - DMatrix::<C64>::identity(n, n) * mu;
    let lu = m.lu();
    let mut v = DVector::<C64>::from_fn(n, |i, _| C64::new(1.0 + 0.1 * i as f64, 0.3 - 0.05 * i as f64));
    for _ in 0..4 {
        if let Some(w) = lu.solve(&v) {
            let nrm = w.norm();
            if nrm > 0.0 && nrm.is_finite() {
                v = w / C64::new(nrm, 0.0);
            }
        }
    }
    v
}

/// The dynamic part of (A, B, c): body positions removed (they are pure integrators of the
/// velocities, each adding only a zero eigenvalue).
pub fn reduce(
    sys: &System,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DVector<f64>,
) -> (Vec<usize>, DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
    let idx = sys.dynamic_states();
    let ar = DMatrix::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])]);
    let br = DMatrix::from_fn(idx.len(), b.ncols(), |i, j| b[(idx[i], j)]);
    let cr = DVector::from_fn(idx.len(), |i, _| c[idx[i]]);
    (idx, ar, br, cr)
}

/// Eigen-analysis of the dynamic part of A. The dominant mode is the one a student sees in the
/// plotted output: the mode whose damped frequency is nearest to `observed_hz`, the oscillation
/// measured on the simulated signal, when one lies within 20 % of it (a nonlinear model — the
/// saturated controller — may have no usable linear step response); otherwise the mode with the
/// largest oscillation amplitude 2·|r/λ| in the step response of the output row `c` (full state)
/// to input u₀ (column 0 of B); without usable residues, the least damped mode.
pub fn modes(
    sys: &System,
    a_full: &DMatrix<f64>,
    b_full: &DMatrix<f64>,
    c_full: &DVector<f64>,
    observed_hz: Option<f64>,
) -> Result<LinearAnalysis, SimError> {
    let (idx, a, b, c) = reduce(sys, a_full, b_full, c_full);
    let (a, b, c) = (&a, &b, &c);
    let slot = |k: usize| idx.iter().position(|&i| i == k);
    let n = a.nrows();
    if n == 0 {
        return Ok(LinearAnalysis {
            modes: vec![],
            real_poles: vec![],
            dominant: None,
            dominant_eigenvalue: None,
            dominant_vectors: None,
        });
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(SimError::solve_failed(
            SolveStage::Linearisation,
            "the linearised system matrix A is not finite",
        ));
    }
    let eig = a.complex_eigenvalues();
    let scale = eig.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1e-300);
    let vecs: Vec<DVector<C64>> = eig.iter().map(|&l| eigenvector(a, l)).collect();
    let vmat = DMatrix::<C64>::from_columns(&vecs);
    let w = vmat.clone().try_inverse();
    let b0: DVector<C64> = b.column(0).map(|v| C64::new(v, 0.0));
    let cc: DVector<C64> = c.map(|v| C64::new(v, 0.0));
    let mut modes = Vec::new();
    let mut poles = Vec::new();
    let mut weights = Vec::new();
    // eigenvalue index of each entry of `modes` (before sorting)
    let mut order = Vec::new();
    for (k, &l) in eig.iter().enumerate() {
        let im_tol = 1e-9 * scale;
        if l.im.abs() <= im_tol {
            let re = if l.re.abs() <= 1e-9 * scale { 0.0 } else { l.re };
            poles.push(Pole {
                eigenvalue: re,
                time_constant_s: if re.abs() > 1e-12 * scale { Some(-1.0 / re) } else { None },
            });
            continue;
        }
        if l.im < 0.0 {
            continue;
        }
        let v = &vecs[k];
        // kinetic-energy shares of bodies
        let mut energies: Vec<(String, f64, C64)> = sys
            .bodies
            .iter()
            .map(|body| {
                let vv = slot(body.v).map(|j| v[j]).unwrap_or(C64::new(0.0, 0.0));
                (body.name.clone(), 0.5 * body.generalized_inertia * vv.norm_sqr(), vv)
            })
            .collect();
        let total: f64 = energies.iter().map(|e| e.1).sum::<f64>().max(1e-300);
        let vmax = energies.iter().map(|e| e.2.norm() * 1.0).fold(0.0, f64::max).max(1e-300);
        let vref = energies
            .iter()
            .max_by(|x, y| x.1.partial_cmp(&y.1).unwrap_or(std::cmp::Ordering::Equal))
            .map(|e| e.2)
            .unwrap_or(C64::new(1.0, 0.0));
        let shape = energies
            .drain(..)
            .map(|(body, e, vv)| ShapeEntry {
                body,
                energy_share: e / total,
                relative_amplitude: vv.norm() / vmax,
                phase_deg: if vv.norm() > 1e-12 * vmax {
                    (vv / vref).arg().to_degrees()
                } else {
                    0.0
                },
            })
            .collect();
        let weight = match &w {
            Some(w) => {
                let r = (cc.dot(v)) * (w.row(k).transpose().dot(&b0));
                2.0 * r.norm() / l.norm()
            }
            None => 0.0,
        };
        weights.push(weight);
        order.push(k);
        let mag = l.norm();
        modes.push(Mode {
            frequency_hz: mag / (2.0 * std::f64::consts::PI),
            damping_ratio: -l.re / mag,
            damped_frequency_hz: l.im / (2.0 * std::f64::consts::PI),
            eigenvalue_re: l.re,
            eigenvalue_im: l.im,
            shape,
            participation: weight,
        });
    }
    let wmax = weights.iter().copied().fold(0.0, f64::max);
    for m in &mut modes {
        m.participation = if wmax > 0.0 { m.participation / wmax } else { 0.0 };
    }
    let mut sorted: Vec<(Mode, usize)> = modes.into_iter().zip(order).collect();
    sorted.sort_by(|a, b| a.0.frequency_hz.partial_cmp(&b.0.frequency_hz).unwrap_or(std::cmp::Ordering::Equal));
    let (modes, order): (Vec<Mode>, Vec<usize>) = sorted.into_iter().unzip();
    poles.sort_by(|a, b| b.eigenvalue.partial_cmp(&a.eigenvalue).unwrap_or(std::cmp::Ordering::Equal));
    let observed = observed_hz.and_then(|f| {
        modes
            .iter()
            .enumerate()
            .map(|(k, m)| (k, (m.damped_frequency_hz - f).abs()))
            .filter(|(_, d)| *d <= 0.2 * f)
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .map(|(k, _)| k)
    });
    let dominant = if observed.is_some() {
        observed
    } else if wmax > 0.0 {
        modes
            .iter()
            .enumerate()
            .max_by(|x, y| {
                x.1.participation
                    .partial_cmp(&y.1.participation)
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .map(|m| m.0)
    } else {
        // no usable residues: the least damped mode
        modes
            .iter()
            .enumerate()
            .min_by(|x, y| {
                x.1.damping_ratio
                    .partial_cmp(&y.1.damping_ratio)
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .map(|m| m.0)
    };
    let dominant_eigenvalue = dominant.map(|d| C64::new(modes[d].eigenvalue_re, modes[d].eigenvalue_im));
    let dominant_vectors = match (dominant, &w) {
        (Some(d), Some(w)) => {
            let k = order[d];
            let v = vecs[k].clone();
            let y = w.row(k).transpose();
            let yv = y.dot(&v);
            (yv.norm() > 0.0 && yv.is_finite()).then(|| (v, y / yv))
        }
        _ => None,
    };
    Ok(LinearAnalysis {
        modes,
        real_poles: poles,
        dominant,
        dominant_eigenvalue,
        dominant_vectors,
    })
}

/// Frequency response.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Bode {
    /// Input description.
    pub input: String,
    /// Output description.
    pub output: String,
    /// Frequencies [Hz].
    pub frequency_hz: Vec<f64>,
    /// |G| [dB] (20·log10 of output unit per input unit).
    pub magnitude_db: Vec<f64>,
    /// ∠G [deg], unwrapped.
    pub phase_deg: Vec<f64>,
}

/// G(jω) = c·(jωI − A)⁻¹·B[:,0] at `points` log-spaced frequencies from 0.1 Hz to 1 kHz,
/// divided by jω when `integrate` (a position from a velocity row).
pub fn bode(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DVector<f64>, integrate: bool, points: usize, input: &str, output: &str) -> Bode {
    let n = a.nrows();
    let ac: DMatrix<C64> = a.map(|v| C64::new(v, 0.0));
    let b0: DVector<C64> = b.column(0).map(|v| C64::new(v, 0.0));
    let cc: DVector<C64> = c.map(|v| C64::new(v, 0.0));
    let (f0, f1) = (0.1f64, 1000.0f64);
    let mut freq = Vec::with_capacity(points);
    let mut mag = Vec::with_capacity(points);
    let mut phase = Vec::with_capacity(points);
    let mut prev: Option<f64> = None;
    for k in 0..points {
        let f = if points == 1 {
            f0
        } else {
            f0 * (f1 / f0).powf(k as f64 / (points - 1) as f64)
        };
        let s = C64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let m = DMatrix::<C64>::identity(n, n) * s - &ac;
        let mut g = m.lu().solve(&b0).map(|x| cc.dot(&x)).unwrap_or(C64::new(f64::INFINITY, 0.0));
        if integrate {
            g /= s;
        }
        let mut ph = g.arg().to_degrees();
        if let Some(p) = prev {
            while ph - p > 180.0 {
                ph -= 360.0;
            }
            while ph - p < -180.0 {
                ph += 360.0;
            }
        }
        prev = Some(ph);
        freq.push(f);
        mag.push(20.0 * g.norm().max(1e-300).log10());
        phase.push(ph);
    }
    Bode {
        input: input.into(),
        output: output.into(),
        frequency_hz: freq,
        magnitude_db: mag,
        phase_deg: phase,
    }
}
