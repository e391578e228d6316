//! Benchmark reference only: SUNDIALS CVODE (BDF with Newton and a dense LU, analytic Jacobian)
//! integrating a right-hand side written in Rust, so measbot's solvers can be timed against it
//! side by side on the same model. Requires Debian's `libsundials-dev`.

use std::ffi::c_void;
use std::os::raw::{c_int, c_long};

type RhsFn = extern "C" fn(f64, *const f64, *mut f64, *mut c_void) -> c_int;
type JacFn = extern "C" fn(f64, *const f64, *mut f64, *mut c_void) -> c_int;

extern "C" {
    fn measbot_cvode_solve(
        n: c_int,
        rhs: RhsFn,
        jac: Option<JacFn>,
        user: *mut c_void,
        y0: *const f64,
        t0: f64,
        t1: f64,
        nout: c_int,
        tout: *const f64,
        out: *mut f64,
        rtol: f64,
        atol: f64,
        stats: *mut c_long,
    ) -> c_int;
}

/// CVODE's counters for one segment.
#[derive(Clone, Copy, Debug, Default)]
pub struct CvodeStats {
    /// Steps.
    pub steps: i64,
    /// Error-test failures.
    pub error_test_failures: i64,
    /// RHS evaluations.
    pub rhs_evaluations: i64,
    /// Jacobian evaluations.
    pub jacobian_evaluations: i64,
    /// Linear-solver setups.
    pub linear_setups: i64,
}

/// The model: ẋ = f(t, x) and its Jacobian (column-major n×n).
pub trait Model {
    /// Number of states.
    fn n(&self) -> usize;
    /// ẋ = f(t, x).
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]);
    /// ∂f/∂x, column-major.
    fn jacobian(&self, t: f64, x: &[f64], jac_col_major: &mut [f64]);
}

extern "C" fn rhs_tramp<M: Model>(t: f64, y: *const f64, ydot: *mut f64, user: *mut c_void) -> c_int {
    // SAFETY: `user` is the `&M` passed to `solve_segment`, valid for the call; CVODE passes
    // arrays of length n owned by its N_Vectors.
    let m = unsafe { &*(user as *const M) };
    let n = m.n();
    let (y, dy) = unsafe { (std::slice::from_raw_parts(y, n), std::slice::from_raw_parts_mut(ydot, n)) };
    m.rhs(t, y, dy);
    0
}

extern "C" fn jac_tramp<M: Model>(t: f64, y: *const f64, jac: *mut f64, user: *mut c_void) -> c_int {
    // SAFETY: as above; the dense matrix data has n·n entries.
    let m = unsafe { &*(user as *const M) };
    let n = m.n();
    let (y, j) = unsafe { (std::slice::from_raw_parts(y, n), std::slice::from_raw_parts_mut(jac, n * n)) };
    m.jacobian(t, y, j);
    0
}

/// Integrates from (t0, y0) to t1, sampling at `tout` (ascending, within [t0, t1]).
/// Returns the samples (row per time), the state at t1 and the counters.
#[allow(clippy::useless_conversion)] // c_long is i32 on some platforms
pub fn solve_segment<M: Model>(
    model: &M,
    y0: &[f64],
    t0: f64,
    t1: f64,
    tout: &[f64],
    rtol: f64,
    atol: f64,
) -> Result<(Vec<f64>, Vec<f64>, CvodeStats), i32> {
    let n = model.n();
    let mut out = vec![0.0; (tout.len() + 1) * n];
    let mut st = [0 as c_long; 5];
    // SAFETY: all pointers are valid for the lengths the driver uses (n, tout.len(), (nout+1)·n, 5).
    let flag = unsafe {
        measbot_cvode_solve(
            n as c_int,
            rhs_tramp::<M>,
            Some(jac_tramp::<M>),
            model as *const M as *mut c_void,
            y0.as_ptr(),
            t0,
            t1,
            tout.len() as c_int,
            tout.as_ptr(),
            out.as_mut_ptr(),
            rtol,
            atol,
            st.as_mut_ptr(),
        )
    };
    if flag != 0 {
        return Err(flag);
    }
    let end = out.split_off(tout.len() * n);
    Ok((
        out,
        end,
        CvodeStats {
            steps: st[0].into(),
            error_test_failures: st[1].into(),
            rhs_evaluations: st[2].into(),
            jacobian_evaluations: st[3].into(),
            linear_setups: st[4].into(),
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    struct Decay;
    impl Model for Decay {
        fn n(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = -2.0 * x[0];
        }
        fn jacobian(&self, _t: f64, _x: &[f64], j: &mut [f64]) {
            j[0] = -2.0;
        }
    }
    #[test]
    fn cvode_solves_exponential_decay() {
        let t: Vec<f64> = (0..=10).map(|k| k as f64 * 0.1).collect();
        let (y, end, st) = solve_segment(&Decay, &[1.0], 0.0, 1.0, &t, 1e-10, 1e-12).unwrap();
        for (k, tk) in t.iter().enumerate() {
            assert!((y[k] - (-2.0 * tk).exp()).abs() < 1e-8);
        }
        assert!((end[0] - (-2.0f64).exp()).abs() < 1e-8);
        assert!(st.steps > 10);
    }
}
