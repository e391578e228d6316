//! Exact zero-order-hold discretisation of a linear system with piecewise-constant input.
//!
//! For ẋ = A·x + B·u with u constant on [t, t+h]: x(t+h) = Φ(h)·x(t) + Γ(h)·u, where
//! exp([A B; 0 0]·h) = [Φ Γ; 0 I] (Van Loan). The matrix exponential is nalgebra's Padé
//! scaling-and-squaring.

use super::{grid, Dynamics, SolverStats, StateRows, StateSamples, N_INPUTS};
use crate::error::SimError;
use nalgebra::DMatrix;
use web_time::Instant;

/// Φ(h) and Γ(h) of ẋ = A·x + B·u.
pub fn discretise(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let m = b.ncols();
    let mut big = DMatrix::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    big.view_mut((0, n), (n, m)).copy_from(&(b * h));
    let e = big.exp();
    (e.view((0, 0), (n, n)).into_owned(), e.view((0, n), (n, m)).into_owned())
}

/// Exact state at time t of the linear system from x0 at 0 (inputs piecewise constant
/// with one step), by direct matrix exponentials (used for crossing searches).
pub fn state_at(system: &dyn Dynamics, a: &DMatrix<f64>, b: &DMatrix<f64>, x0: &[f64], t: f64) -> Vec<f64> {
    let mut x = nalgebra::DVector::from_column_slice(x0);
    let mut t0 = 0.0;
    // segments between the input's steps, each with the input of its start
    let mut ends: Vec<f64> = system.step_times().into_iter().filter(|&ts| ts > 0.0 && ts < t).collect();
    ends.push(t);
    for seg_end in ends {
        let h = seg_end - t0;
        if h > 0.0 {
            let u = system.input(t0);
            let (phi, gamma) = discretise(a, b, h);
            x = &phi * &x + &gamma * nalgebra::DVector::from_column_slice(&u);
            t0 = seg_end;
        }
    }
    x.as_slice().to_vec()
}

/// Samples at k·dt.
pub fn integrate(system: &dyn Dynamics, x0: &[f64], t_end: f64, dt: f64) -> Result<StateSamples, SimError> {
    let start = Instant::now();
    let n = system.n();
    let (a, b) = system.jacobians(x0, &system.input(0.0));
    let times = grid(t_end, dt);
    let (phi, gamma) = discretise(&a, &b, dt);
    let mut expm = 1;
    // Dense row-major copies for a tight inner loop.
    let phi_rm: Vec<f64> = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| phi[(i, j)]).collect();
    let gam_rm: Vec<f64> = (0..n)
        .flat_map(|i| (0..N_INPUTS).map(move |j| (i, j)))
        .map(|(i, j)| gamma[(i, j)])
        .collect();
    let mut states = StateRows::with_capacity(n, times.len());
    let mut x = x0.to_vec();
    let mut next = vec![0.0; n];
    states.push(&x);
    let steps = system.step_times();
    for k in 1..times.len() {
        let (t0, t1) = (times[k - 1], times[k]);
        let inside: Vec<f64> = steps.iter().copied().filter(|&ts| ts > t0 && ts < t1).collect();
        if !inside.is_empty() {
            // the input steps inside this interval: split it exactly at each step
            let mut xs = nalgebra::DVector::from_column_slice(&x);
            let mut from = t0;
            for end in inside.into_iter().chain(std::iter::once(t1)) {
                let (p, g) = discretise(&a, &b, end - from);
                expm += 1;
                let u = nalgebra::DVector::from_column_slice(&system.input(from));
                xs = &p * xs + &g * u;
                from = end;
            }
            x.copy_from_slice(xs.as_slice());
        } else {
            let u = system.input(t0);
            for i in 0..n {
                let row = &phi_rm[i * n..(i + 1) * n];
                let mut s = 0.0;
                for j in 0..n {
                    s += row[j] * x[j];
                }
                for (j, uj) in u.iter().enumerate() {
                    s += gam_rm[i * N_INPUTS + j] * uj;
                }
                next[i] = s;
            }
            std::mem::swap(&mut x, &mut next);
        }
        states.push(&x);
    }
    let stats = SolverStats {
        method: "exact-zoh".into(),
        steps: times.len() - 1,
        matrix_exponentials: expm,
        jacobian_evaluations: 1,
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
        ..Default::default()
    };
    Ok(StateSamples { times, states, stats })
}
