//! SUNDIALS CVODE on the measbot model (shared by the `task8` bench and the `cli_vs_cvode`
//! example): BDF, dense LU, analytic Jacobian (measbot's own J·v), rtol 1e-8, atol 1e-10,
//! restarted at the input step like measbot's adaptive path.

use measbot_sim::compose::System;
use measbot_sim::solve;

/// CVODE's relative tolerance.
pub const RTOL: f64 = 1e-8;
/// CVODE's absolute tolerance.
pub const ATOL: f64 = 1e-10;

struct Segment<'a> {
    sys: &'a System,
    u: [f64; measbot_sim::solve::N_INPUTS],
}

impl measbot_cvode::Model for Segment<'_> {
    fn n(&self) -> usize {
        self.sys.n()
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        self.sys.rhs(x, &self.u, dx);
    }
    fn jacobian(&self, _t: f64, x: &[f64], j: &mut [f64]) {
        let n = self.sys.n();
        let mut e = vec![0.0; n];
        for c in 0..n {
            e.fill(0.0);
            e[c] = 1.0;
            self.sys.jac_vec(x, &self.u, &e, &mut j[c * n..(c + 1) * n]);
        }
    }
}

/// CVODE with a restart at the step, like measbot's adaptive path: the samples (row-major) with
/// CVODE's step and RHS counts.
pub fn cvode_with_stats(sys: &System, x0: &[f64], t_end: f64, dt: f64) -> (Vec<f64>, i64, i64) {
    let times = solve::grid(t_end, dt);
    let ts = sys.step_time();
    if !(ts > 0.0 && ts < t_end) {
        // no step inside the horizon: one segment with the input of t = 0
        let seg = Segment { sys, u: sys.input(0.0) };
        let (out, _, s) = measbot_cvode::solve_segment(&seg, x0, 0.0, t_end, &times, RTOL, ATOL).expect("cvode");
        return (out, s.steps, s.rhs_evaluations);
    }
    let (first, second): (Vec<f64>, Vec<f64>) = times.iter().partition(|&&t| t <= ts);
    let seg1 = Segment { sys, u: sys.input(0.0) };
    let (mut out, mid, s1) = measbot_cvode::solve_segment(&seg1, x0, 0.0, ts, &first, RTOL, ATOL).expect("cvode");
    let seg2 = Segment { sys, u: sys.input(ts) };
    let (rest, _, s2) = measbot_cvode::solve_segment(&seg2, &mid, ts, t_end, &second, RTOL, ATOL).expect("cvode");
    out.extend(rest);
    (out, s1.steps + s2.steps, s1.rhs_evaluations + s2.rhs_evaluations)
}
