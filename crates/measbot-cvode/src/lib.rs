//! Benchmark reference only: SUNDIALS CVODE (BDF with Newton and a dense LU, analytic Jacobian)
//! integrating a right-hand side written in Rust, so measbot's solvers can be timed against it
//! side by side on the same model. Requires Debian's `libsundials-dev`.

use std::any::Any;
use std::cell::Cell;
use std::ffi::c_void;
use std::os::raw::{c_int, c_long};
use std::panic::{self, AssertUnwindSafe};
use std::slice;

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

/// Why a segment was not integrated.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CvodeError {
    /// The arguments do not fit together (lengths, times, tolerances): refused before CVODE is
    /// called, in words.
    Refused(String),
    /// CVODE (or the driver) returned this flag: negative values are CVODE's `CV_*` failures
    /// (`-8` right-hand side failed, …), `-100` no SUNDIALS context, `-101` out of memory.
    Flag(i32),
}

impl std::fmt::Display for CvodeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CvodeError::Refused(why) => write!(f, "CVODE not called: {why}"),
            CvodeError::Flag(flag) => write!(f, "CVODE failed with flag {flag}"),
        }
    }
}

impl std::error::Error for CvodeError {}

/// What CVODE's callbacks see through their `user` pointer: the model, its size as checked
/// before the call (a model whose `n()` changed later could not make the slices longer than
/// CVODE's arrays), and the first panic of a callback (carried across the C frames, re-raised
/// after CVODE returns).
struct Callbacks<'a, M> {
    model: &'a M,
    n: usize,
    panic: Cell<Option<Box<dyn Any + Send>>>,
}

impl<M> Callbacks<'_, M> {
    /// Runs a callback; a panic is kept and reported to CVODE as an unrecoverable failure (-1).
    fn guard(&self, f: impl FnOnce()) -> c_int {
        match panic::catch_unwind(AssertUnwindSafe(f)) {
            Ok(()) => 0,
            Err(payload) => {
                let first = self.panic.take().unwrap_or(payload);
                self.panic.set(Some(first));
                -1
            }
        }
    }
}

extern "C" fn rhs_tramp<M: Model>(t: f64, y: *const f64, ydot: *mut f64, user: *mut c_void) -> c_int {
    // SAFETY: `user` is the `&Callbacks<M>` passed by `solve_segment`, alive for the whole C
    // call; CVODE passes two distinct arrays of `cb.n` entries owned by its N_Vectors.
    let cb = unsafe { &*(user as *const Callbacks<M>) };
    let (y, dy) = unsafe { (slice::from_raw_parts(y, cb.n), slice::from_raw_parts_mut(ydot, cb.n)) };
    cb.guard(|| cb.model.rhs(t, y, dy))
}

extern "C" fn jac_tramp<M: Model>(t: f64, y: *const f64, jac: *mut f64, user: *mut c_void) -> c_int {
    // SAFETY: as above; the dense matrix data holds `cb.n`·`cb.n` entries (checked to fit).
    let cb = unsafe { &*(user as *const Callbacks<M>) };
    let (y, j) = unsafe { (slice::from_raw_parts(y, cb.n), slice::from_raw_parts_mut(jac, cb.n * cb.n)) };
    cb.guard(|| cb.model.jacobian(t, y, j))
}

/// Checks everything the C driver relies on; returns the sizes as C ints (n, number of samples).
fn check_arguments(n: usize, y0: &[f64], t0: f64, t1: f64, tout: &[f64], rtol: f64, atol: f64) -> Result<(c_int, c_int), String> {
    let fits = |v: usize| c_int::try_from(v).ok();
    let n_c = fits(n)
        .filter(|&v| v >= 1)
        .ok_or(format!("the model has {n} states (1 ≤ n ≤ {})", c_int::MAX))?;
    // the dense Jacobian (n·n) and the output ((samples + 1)·n) must be addressable by C ints
    if n.checked_mul(n).and_then(fits).is_none() {
        return Err(format!("{n} states: the {n}×{n} Jacobian is too large"));
    }
    let nout = fits(tout.len()).ok_or(format!("{} sample times (at most {})", tout.len(), c_int::MAX))?;
    if tout.len().checked_add(1).and_then(|r| r.checked_mul(n)).and_then(fits).is_none() {
        return Err(format!("{} samples of {n} states do not fit one output array", tout.len()));
    }
    if y0.len() != n {
        return Err(format!("the initial state has {} entries, the model {n} states", y0.len()));
    }
    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
        return Err(format!("the segment [{t0}, {t1}] is not a finite interval with t0 < t1"));
    }
    if let Some(k) = tout.iter().position(|t| !(t0..=t1).contains(t)) {
        return Err(format!("sample time {k} ({}) lies outside [{t0}, {t1}]", tout[k]));
    }
    if let Some(k) = tout.windows(2).position(|w| w[1] < w[0]) {
        return Err(format!("sample times not ascending: {} then {}", tout[k], tout[k + 1]));
    }
    if !(rtol.is_finite() && atol.is_finite() && rtol >= 0.0 && atol >= 0.0 && rtol + atol > 0.0) {
        return Err(format!("tolerances rtol {rtol}, atol {atol}: both finite, ≥ 0 and not both 0"));
    }
    Ok((n_c, nout))
}

/// Integrates from (t0, y0) to t1, sampling at `tout` (ascending, within [t0, t1]; samples at
/// t0 are `y0`). Returns the samples (row per time, row-major), the state at t1 and the counters.
///
/// Arguments that do not fit together (`y0.len() != model.n()`, no states, times out of order or
/// not finite, bad tolerances) are refused with [`CvodeError::Refused`] before CVODE is called.
/// A panic in the model's callbacks stops CVODE and is re-raised here once it has returned.
#[allow(clippy::useless_conversion)] // c_long is i32 on some platforms
pub fn solve_segment<M: Model>(
    model: &M,
    y0: &[f64],
    t0: f64,
    t1: f64,
    tout: &[f64],
    rtol: f64,
    atol: f64,
) -> Result<(Vec<f64>, Vec<f64>, CvodeStats), CvodeError> {
    let n = model.n();
    let (n_c, nout) = check_arguments(n, y0, t0, t1, tout, rtol, atol).map_err(CvodeError::Refused)?;
    let cb = Callbacks {
        model,
        n,
        panic: Cell::new(None),
    };
    let mut out = vec![0.0; (tout.len() + 1) * n];
    let mut st = [0 as c_long; 5];
    // SAFETY: checked above: y0 has n entries, tout nout ascending entries in [t0, t1], out
    // (nout + 1)·n, st 5; `cb` outlives the call and is only read through shared references.
    let flag = unsafe {
        measbot_cvode_solve(
            n_c,
            rhs_tramp::<M>,
            Some(jac_tramp::<M>),
            &cb as *const Callbacks<M> as *mut c_void,
            y0.as_ptr(),
            t0,
            t1,
            nout,
            tout.as_ptr(),
            out.as_mut_ptr(),
            rtol,
            atol,
            st.as_mut_ptr(),
        )
    };
    if let Some(payload) = cb.panic.take() {
        panic::resume_unwind(payload);
    }
    if flag != 0 {
        return Err(CvodeError::Flag(flag));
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

    #[test]
    fn arguments_that_do_not_fit_are_refused_before_cvode_runs() {
        let t = [0.0, 0.5, 1.0];
        let refused = |r: Result<(Vec<f64>, Vec<f64>, CvodeStats), CvodeError>, what: &str| match r {
            Err(CvodeError::Refused(why)) => assert!(why.contains(what), "{why:?} should mention {what:?}"),
            other => panic!("expected a refusal mentioning {what:?}, got {other:?}"),
        };
        // C would have read n = 1 doubles from an empty slice
        refused(solve_segment(&Decay, &[], 0.0, 1.0, &t, 1e-8, 1e-10), "initial state has 0 entries");
        refused(
            solve_segment(&Decay, &[1.0, 2.0], 0.0, 1.0, &t, 1e-8, 1e-10),
            "initial state has 2 entries",
        );
        refused(solve_segment(&Sized(0), &[], 0.0, 1.0, &t, 1e-8, 1e-10), "0 states");
        refused(solve_segment(&Sized(1 << 16), &[], 0.0, 1.0, &t, 1e-8, 1e-10), "too large");
        refused(solve_segment(&Decay, &[1.0], 1.0, 1.0, &t, 1e-8, 1e-10), "t0 < t1");
        refused(solve_segment(&Decay, &[1.0], 0.0, f64::NAN, &t, 1e-8, 1e-10), "t0 < t1");
        refused(solve_segment(&Decay, &[1.0], 0.0, f64::INFINITY, &t, 1e-8, 1e-10), "t0 < t1");
        refused(solve_segment(&Decay, &[1.0], 0.0, 0.8, &t, 1e-8, 1e-10), "outside");
        refused(solve_segment(&Decay, &[1.0], 0.0, 1.0, &[0.0, f64::NAN], 1e-8, 1e-10), "outside");
        refused(solve_segment(&Decay, &[1.0], 0.0, 1.0, &[0.5, 0.2], 1e-8, 1e-10), "not ascending");
        refused(solve_segment(&Decay, &[1.0], 0.0, 1.0, &t, -1.0, 1e-10), "tolerances");
        refused(solve_segment(&Decay, &[1.0], 0.0, 1.0, &t, f64::NAN, 1e-10), "tolerances");
        refused(solve_segment(&Decay, &[1.0], 0.0, 1.0, &t, 0.0, 0.0), "tolerances");
        // no samples at all is fine: only the end state
        let (y, end, _) = solve_segment(&Decay, &[1.0], 0.0, 1.0, &[], 1e-10, 1e-12).unwrap();
        assert!(y.is_empty() && (end[0] - (-2.0f64).exp()).abs() < 1e-8);
    }

    /// A model of any size whose callbacks are never reached (refused first).
    struct Sized(usize);
    impl Model for Sized {
        fn n(&self) -> usize {
            self.0
        }
        fn rhs(&self, _t: f64, _x: &[f64], dx: &mut [f64]) {
            dx.fill(0.0);
        }
        fn jacobian(&self, _t: f64, _x: &[f64], j: &mut [f64]) {
            j.fill(0.0);
        }
    }

    /// Says it has one state, then claims more: the callbacks still get slices of one entry.
    struct Growing(Cell<usize>);
    impl Model for Growing {
        fn n(&self) -> usize {
            self.0.replace(1000)
        }
        fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
            assert_eq!((x.len(), dx.len()), (1, 1));
            dx[0] = -x[0];
        }
        fn jacobian(&self, _t: f64, x: &[f64], j: &mut [f64]) {
            assert_eq!((x.len(), j.len()), (1, 1));
            j[0] = -1.0;
        }
    }

    #[test]
    fn the_callbacks_see_the_checked_size() {
        let (_, end, _) = solve_segment(&Growing(Cell::new(1)), &[1.0], 0.0, 1.0, &[0.5], 1e-10, 1e-12).unwrap();
        assert!((end[0] - (-1.0f64).exp()).abs() < 1e-8);
    }

    struct Panics;
    impl Model for Panics {
        fn n(&self) -> usize {
            1
        }
        fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
            assert!(t < 0.5, "rhs refuses t = {t}");
            dx[0] = -x[0];
        }
        fn jacobian(&self, _t: f64, _x: &[f64], j: &mut [f64]) {
            j[0] = -1.0;
        }
    }

    #[test]
    fn a_panicking_model_unwinds_after_cvode_has_returned() {
        let caught = std::panic::catch_unwind(|| solve_segment(&Panics, &[1.0], 0.0, 1.0, &[0.25, 1.0], 1e-8, 1e-10));
        let payload = caught.expect_err("the model's panic reaches the caller");
        let text = payload.downcast_ref::<String>().cloned().unwrap_or_default();
        assert!(text.contains("rhs refuses t ="), "{text:?}");
        // and CVODE is usable again afterwards (its memory was freed by the driver)
        assert!(solve_segment(&Decay, &[1.0], 0.0, 1.0, &[0.5], 1e-8, 1e-10).is_ok());
    }
}
