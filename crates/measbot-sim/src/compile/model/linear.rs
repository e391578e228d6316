//! The exact zero-order-hold path for a compiled model that is linear: every equation affine
//! in the variables, no `when`, `time` only compared with constants (the sources' steps). Then
//! ẋ = A_k·x + c_k on each segment k between the time events, and
//! x(t + h) = Φ(h)·x(t) + Γ(h)·c_k with exp([A c; 0 0]·h) = [Φ Γ; 0 1] (Van Loan) — exact at
//! every sample, as the composer's linear models are.

use super::CompiledModel;
use crate::compile::expr::FExpr;
use crate::solve::{self, zoh::discretise, Dynamics, SolverStats, StateRows, StateSamples};
use nalgebra::{DMatrix, DVector};
use web_time::Instant;

/// One segment's system: A and c, and Φ(dt), Γ(dt)·c for the regular sample step.
struct Segment {
    a: DMatrix<f64>,
    c: DMatrix<f64>,
    phi_dt: DMatrix<f64>,
    gamma_c_dt: DVector<f64>,
}

impl CompiledModel {
    /// Whether the exact ZOH path applies (see the module documentation).
    pub fn is_affine(&self) -> bool {
        let var = |e: &FExpr| matches!(e, FExpr::Var(_));
        // only what the derivatives need: outputs such as a damper's lossPower = tau*w_rel
        // are computed from the exact states at each sample, whatever their form
        !self.clock
            && self.whens.is_empty()
            && self
                .blocks
                .iter()
                .zip(&self.rates)
                .filter(|(_, &needed)| needed)
                .flat_map(|(b, _)| &b.equations)
                .all(|&e| self.structure.equations[e].residual.is_affine_in(&var))
    }

    /// A and c of the segment starting at `t_seg` (ẋ = A·x + c there).
    fn affine_at(&self, t_seg: f64) -> Result<(DMatrix<f64>, DMatrix<f64>), String> {
        let n = self.structure.states.len();
        let u = self.input(t_seg);
        let mut c = vec![0.0; n];
        self.rhs(&vec![0.0; n], &u, &mut c);
        if let Some(reason) = self.domain_error(&c) {
            return Err(reason);
        }
        let (a, _) = self.jacobians(&vec![0.0; n], &u);
        if let Some(reason) = self.domain_error(&c) {
            return Err(reason);
        }
        Ok((a, DMatrix::from_column_slice(n, 1, &c)))
    }

    /// Samples at k·dt from `x0` by the exact discretisation, split at every time event.
    /// An error carries the time it happened at [s] and what happened.
    pub(super) fn exact_zoh(&self, x0: &[f64], t_end: f64, dt: f64) -> Result<StateSamples, (f64, String)> {
        let start = Instant::now();
        let n = x0.len();
        let times = solve::grid(t_end, dt);
        let mut starts = vec![0.0];
        starts.extend(self.events.iter().copied().filter(|&e| e > 0.0 && e < t_end + dt));
        let mut segments = Vec::with_capacity(starts.len());
        for &t in &starts {
            let (a, c) = self.affine_at(t).map_err(|r| (t, r))?;
            let (phi_dt, gamma) = discretise(&a, &c, dt);
            let gamma_c_dt = gamma.column(0).into_owned();
            segments.push(Segment { a, c, phi_dt, gamma_c_dt });
        }
        let mut expm = segments.len();
        // the segment in force at time t (right-continuous: an event belongs to what follows)
        let segment_at = |t: f64| starts.iter().rposition(|&s| s <= t).unwrap_or(0);
        let mut states = StateRows::with_capacity(n, times.len());
        let mut x = DVector::from_column_slice(x0);
        states.push(x.as_slice());
        for k in 1..times.len() {
            let (t0, t1) = (times[k - 1], times[k]);
            let inside: Vec<f64> = starts.iter().copied().filter(|&e| e > t0 && e < t1).collect();
            if inside.is_empty() {
                let s = &segments[segment_at(t0)];
                x = &s.phi_dt * &x + &s.gamma_c_dt;
            } else {
                let mut from = t0;
                for end in inside.into_iter().chain(std::iter::once(t1)) {
                    let s = &segments[segment_at(from)];
                    let (phi, gamma) = discretise(&s.a, &s.c, end - from);
                    expm += 1;
                    x = &phi * &x + gamma.column(0);
                    from = end;
                }
            }
            if let Some(k) = x.iter().position(|v| !v.is_finite()) {
                let name = &self.structure.vars[self.structure.states[k]].name;
                return Err((t1, format!("{name} overflows (beyond ±1.8e308: a value far out of range)")));
            }
            states.push(x.as_slice());
        }
        let stats = SolverStats {
            method: "exact-zoh (linear: compiled equations)".into(),
            steps: times.len() - 1,
            matrix_exponentials: expm,
            jacobian_evaluations: segments.len(),
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
            ..Default::default()
        };
        Ok(StateSamples { times, states, stats })
    }
}
