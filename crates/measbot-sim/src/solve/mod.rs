//! Solvers that know nothing about robots: they integrate a composed [`System`] from x₀ and
//! return samples on the grid t_k = k·dt.
//!
//! * [`zoh`]: for linear systems with piecewise-constant inputs, the exact zero-order-hold
//!   discretisation x_{k+1} = Φ·x_k + Γ·u_k with [Φ Γ; 0 I] = exp([A B; 0 0]·h): samples are
//!   exact to rounding.
//! * [`adaptive`]: diffsol's error-controlled BDF, ESDIRK34, TR-BDF2 or Tsit45, restarted at the
//!   input's discontinuity (the step), sampled by the solver's own interpolant.
//! * State events ([`Switched`], [`integrate_switched`]): the adaptive methods watch an event
//!   function g(x) on every accepted step, locate its crossing from g > 0 to g ≤ 0 on the step
//!   by root finding on the solver's interpolant (not on the output grid), and restart there
//!   with the next phase's dynamics.

pub mod adaptive;
pub mod zoh;

use crate::choice::choice;
use crate::dual::Dual;
use crate::error::{InvalidConfig, SimError};
use nalgebra::DMatrix;

/// Number of inputs: u₀ (source signal), u₁ ≡ 1 (constant forces and constant blocks) and
/// u₂ = H(t − t_s) (the unit step of Step blocks).
pub const N_INPUTS: usize = 3;

/// What the solvers need of a model: ẋ = f(x, u) with a piecewise-constant input that steps once.
///
/// A model writes its equations once, generic over [`crate::dual::Real`], and implements
/// [`Self::rhs`] (plain numbers) and [`Self::rhs_dual`] (dual numbers) with them; the
/// derivatives — J·v, the Jacobians A = ∂f/∂x and B = ∂f/∂u, any directional derivative — then
/// come from the default methods here, exact to rounding, in one implementation for every model.
pub trait Dynamics {
    /// Number of states.
    fn n(&self) -> usize;
    /// Input u(t) (right-continuous at the step).
    fn input(&self, t: f64) -> [f64; N_INPUTS];
    /// Time of the input's discontinuity.
    fn step_time(&self) -> f64;
    /// Every time the input steps, ascending (the solvers restart or split there); by default
    /// the one [`Self::step_time`].
    fn step_times(&self) -> Vec<f64> {
        vec![self.step_time()]
    }
    /// ẋ = f(x, u).
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]);
    /// ẋ = f(x, u) over dual numbers a + b·ε: the same equations as [`Self::rhs`], whose
    /// ε-parts are the directional derivatives.
    fn rhs_dual(&self, x: &[Dual], u: &[Dual], dx: &mut [Dual]);
    /// The directional derivative (∂f/∂x)·v_x + (∂f/∂u)·v_u at (x, u), exact (one dual-number
    /// evaluation of f).
    fn directional_derivative(&self, x: &[f64], u: &[f64], vx: &[f64], vu: &[f64], out: &mut [f64]) {
        let n = self.n();
        let xd: Vec<Dual> = (0..n).map(|k| Dual::new(x[k], vx[k])).collect();
        let ud: Vec<Dual> = u.iter().zip(vu).map(|(&a, &b)| Dual::new(a, b)).collect();
        let mut dd = vec![Dual::from(0.0); n];
        self.rhs_dual(&xd, &ud, &mut dd);
        for (o, d) in out.iter_mut().zip(&dd) {
            *o = d.d;
        }
    }
    /// J·v = (∂f/∂x)·v at (x, u).
    fn jac_vec(&self, x: &[f64], u: &[f64], v: &[f64], out: &mut [f64]) {
        self.directional_derivative(x, u, v, &vec![0.0; u.len()], out)
    }
    /// A = ∂f/∂x and B = ∂f/∂u at (x, u), column by column. For a linear model they are the
    /// state-space matrices ẋ = A·x + B·u, exact to rounding.
    fn jacobians(&self, x: &[f64], u: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, N_INPUTS);
        let mut vx = vec![0.0; n];
        let mut vu = vec![0.0; u.len()];
        let mut column = vec![0.0; n];
        for j in 0..n + N_INPUTS {
            if j < n {
                vx[j] = 1.0;
            } else {
                vu[j - n] = 1.0;
            }
            self.directional_derivative(x, u, &vx, &vu, &mut column);
            if j < n {
                vx[j] = 0.0;
                a.set_column(j, &nalgebra::DVector::from_column_slice(&column));
            } else {
                vu[j - n] = 0.0;
                b.set_column(j - n, &nalgebra::DVector::from_column_slice(&column));
            }
        }
        (a, b)
    }
    /// Whether f is linear (exact ZOH applies).
    fn is_linear(&self) -> bool;
    /// A message when x lies outside the model's domain (e.g. a spring singularity).
    fn domain_error(&self, _x: &[f64]) -> Option<String> {
        None
    }
}

choice!(
    /// Integration method.
    Method, "solver.method" {
        /// Exact ZOH for linear systems; otherwise Tsit45 when the linearisation at x₀ is not stiff
        /// (stiffness ratio ≤ 1e5), BDF when it is.
        Auto => "auto",
        /// Exact zero-order-hold discretisation (linear systems only).
        ExactZoh => "exact",
        /// Variable-order BDF (implicit, like CVODE's BDF).
        Bdf => "bdf",
        /// ESDIRK34 (implicit Runge–Kutta).
        Esdirk34 => "esdirk34",
        /// TR-BDF2 (implicit Runge–Kutta).
        TrBdf2 => "tr-bdf2",
        /// Tsitouras 4(5) (explicit Runge–Kutta, like Simulink's ode45).
        Tsit45 => "tsit45",
    }
);

impl Method {
    /// True for implicit methods.
    pub fn is_implicit(self) -> bool {
        matches!(self, Method::Bdf | Method::Esdirk34 | Method::TrBdf2)
    }
}

/// What a run cost (Task 10).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct SolverStats {
    /// Method used (`exact-zoh`, `bdf`, …).
    pub method: String,
    /// Accepted steps (for ZOH: propagation intervals).
    pub steps: usize,
    /// Rejected steps (local error test failures).
    pub rejected_steps: usize,
    /// Right-hand side evaluations.
    pub rhs_evaluations: usize,
    /// Jacobian evaluations (full Jacobians; Jacobian-vector products / n).
    pub jacobian_evaluations: usize,
    /// LU factorisations (implicit methods).
    pub lu_factorizations: usize,
    /// Matrix exponentials (ZOH).
    pub matrix_exponentials: usize,
    /// Restarts at input discontinuities.
    pub restarts: usize,
    /// Wall-clock time of the solve [ms].
    pub wall_ms: f64,
    /// Relative tolerance (adaptive methods).
    pub rtol: Option<f64>,
    /// Absolute tolerance (adaptive methods).
    pub atol: Option<f64>,
}

/// The states of a run, one row x(t_k) of `width` values per sample, stored contiguously (one
/// allocation per run instead of one per sample). `rows[k]` is the row of sample k.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StateRows {
    width: usize,
    rows: usize,
    data: Vec<f64>,
}

impl StateRows {
    /// Empty, for rows of `width` values, with room for `rows` of them.
    pub fn with_capacity(width: usize, rows: usize) -> Self {
        StateRows {
            width,
            rows: 0,
            data: Vec::with_capacity(width * rows),
        }
    }

    /// Appends a row (`x.len()` must be the width).
    pub fn push(&mut self, x: &[f64]) {
        assert_eq!(x.len(), self.width, "a state row of the wrong length");
        self.data.extend_from_slice(x);
        self.rows += 1;
    }

    /// Number of rows (samples).
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// Values per row (states).
    pub fn width(&self) -> usize {
        self.width
    }

    /// The last row.
    pub fn last(&self) -> Option<&[f64]> {
        self.rows.checked_sub(1).map(|k| &self[k])
    }

    /// The rows in order.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> + '_ {
        (0..self.rows).map(move |k| &self[k])
    }
}

impl std::ops::Index<usize> for StateRows {
    type Output = [f64];
    fn index(&self, k: usize) -> &[f64] {
        &self.data[k * self.width..(k + 1) * self.width]
    }
}

/// Samples of one run: states at t_k = k·dt.
#[derive(Clone, Debug)]
pub struct StateSamples {
    /// t_k [s].
    pub times: Vec<f64>,
    /// x(t_k), one row per sample.
    pub states: StateRows,
    /// Cost of the run.
    pub stats: SolverStats,
}

/// Tolerances of the adaptive methods.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

/// The sample grid t_k = k·dt, k = 0..=⌊t_end/dt⌋ (with a 1e-9 allowance for rounding).
pub fn grid(t_end: f64, dt: f64) -> Vec<f64> {
    let n = (t_end / dt * (1.0 + 1e-12) + 1e-9).floor() as usize;
    (0..=n).map(|k| k as f64 * dt).collect()
}

/// Largest number of samples a run may produce.
pub const MAX_SAMPLES: usize = 5_000_000;

/// Longest horizon a user's run may ask for [s] (the analyses' own experiments may run longer).
pub const MAX_T_END_S: f64 = 1e4;

/// Checks a user's horizon (`t-end` ≤ [`MAX_T_END_S`]) and sample step ([`check_grid`]).
pub fn check_horizon(t_end: f64, dt: f64) -> Result<(), SimError> {
    if !(t_end.is_finite() && t_end > 0.0 && t_end <= MAX_T_END_S) {
        return Err(SimError::Invalid(InvalidConfig::OutOfRange {
            key: "t-end".into(),
            value: t_end,
            range: format!("> 0 and ≤ {MAX_T_END_S} s"),
        }));
    }
    check_grid(t_end, dt)
}

/// Checks that a horizon and a sample step make a sample grid: both finite and positive,
/// dt ≤ t_end, at most [`MAX_SAMPLES`] samples. What [`integrate`] needs of any caller.
pub fn check_grid(t_end: f64, dt: f64) -> Result<(), SimError> {
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(SimError::Invalid(InvalidConfig::OutOfRange {
            key: "t-end".into(),
            value: t_end,
            range: "> 0 s".into(),
        }));
    }
    if !(dt.is_finite() && dt > 0.0 && dt <= t_end) {
        return Err(SimError::Invalid(InvalidConfig::OutOfRange {
            key: "dt".into(),
            value: dt,
            range: format!("> 0 and ≤ t-end = {t_end} s"),
        }));
    }
    if t_end / dt > MAX_SAMPLES as f64 {
        return Err(SimError::Invalid(InvalidConfig::OutOfRange {
            key: "dt".into(),
            value: dt,
            range: format!(
                "≥ t-end/{MAX_SAMPLES} = {} s (at most {MAX_SAMPLES} samples)",
                t_end / MAX_SAMPLES as f64
            ),
        }));
    }
    Ok(())
}

/// A run whose dynamics switch at state events: phase k runs [`Self::dynamics`] until its
/// [`Self::event`] function crosses from g > 0 to g ≤ 0; [`Self::switch`] then moves to phase
/// k + 1 (the distance measurement: approach one surface until the contact sensor triggers,
/// then the other). g is evaluated at the end of every accepted solver step: a g that dips
/// below 0 and returns within one step is not seen (the approach's g falls monotonically).
pub trait Switched {
    /// The current phase's dynamics.
    fn dynamics(&self) -> &dyn Dynamics;
    /// The current phase's event function g(x); None when the phase ends with the run.
    fn event(&self, x: &[f64]) -> Option<f64>;
    /// Moves to the next phase at the located event time `t` with the state `x` there (it may
    /// change the state, e.g. reset a controller).
    fn switch(&mut self, t: f64, x: &mut [f64]) -> Result<(), SimError>;
}

/// One located state event.
#[derive(Clone, Debug, PartialEq)]
pub struct EventHit {
    /// Event time t_e [s]: the first time with g ≤ 0, located to a few ulp on the solver's interpolant of the step
    /// (the true event time to about the solver's tolerance).
    pub time: f64,
    /// The state at t_e (before [`Switched::switch`]).
    pub state: Vec<f64>,
}

/// A run with no events: one phase, `system` throughout.
struct Unswitched<'a>(&'a dyn Dynamics);

impl Switched for Unswitched<'_> {
    fn dynamics(&self) -> &dyn Dynamics {
        self.0
    }
    fn event(&self, _x: &[f64]) -> Option<f64> {
        None
    }
    fn switch(&mut self, _t: f64, _x: &mut [f64]) -> Result<(), SimError> {
        Ok(())
    }
}

/// Integrates a [`Switched`] run from `x0`, sampled at k·dt up to `t_end`, with its events.
/// Events need an adaptive method (their location comes from its steps and interpolant):
/// `auto` picks Tsit45 or BDF as for any nonlinear model, `exact` is refused.
pub fn integrate_switched(
    run: &mut dyn Switched,
    x0: &[f64],
    t_end: f64,
    dt: f64,
    method: Method,
    tol: Tolerances,
) -> Result<(StateSamples, Vec<EventHit>), SimError> {
    check_grid(t_end, dt)?;
    let method = match method {
        Method::Auto => {
            if stiffness(run.dynamics(), x0).ratio.is_some_and(|r| r > 1e5) {
                Method::Bdf
            } else {
                Method::Tsit45
            }
        }
        Method::ExactZoh => {
            return Err(SimError::invalid_model(
                "solver.method=exact",
                "a run with state events (contact triggers) needs an adaptive method: the event is located on its steps; use auto, bdf, esdirk34, tr-bdf2 or tsit45",
            ))
        }
        m => m,
    };
    let (out, hits) = adaptive::integrate_switched(run, x0, t_end, dt, method, tol)?;
    if let Some(bad) = out.states.iter().position(|x| x.iter().any(|v| !v.is_finite())) {
        return Err(SimError::simulation_failed_at(out.times[bad], "the solution is not finite"));
    }
    Ok((out, hits))
}

/// Integrates `system` from `x0` and samples at k·dt up to `t_end`.
pub fn integrate(
    system: &dyn Dynamics,
    x0: &[f64],
    t_end: f64,
    dt: f64,
    method: Method,
    tol: Tolerances,
) -> Result<StateSamples, SimError> {
    check_grid(t_end, dt)?;
    let auto = method == Method::Auto;
    if system.n() == 0 {
        // nothing to integrate (a current-driven motor with its shaft held): every output is
        // algebraic in the input; no method runs, whichever was asked for
        let times = grid(t_end, dt);
        let mut states = StateRows::with_capacity(0, times.len());
        for _ in &times {
            states.push(&[]);
        }
        let stats = SolverStats {
            method: "none (the model has no states: every output follows the input directly)".into(),
            ..Default::default()
        };
        return Ok(StateSamples { times, states, stats });
    }
    let method = match method {
        Method::Auto if system.is_linear() => Method::ExactZoh,
        Method::Auto => {
            if stiffness(system, x0).ratio.is_some_and(|r| r > 1e5) {
                Method::Bdf
            } else {
                Method::Tsit45
            }
        }
        m => m,
    };
    let out = match method {
        Method::ExactZoh => {
            if !system.is_linear() {
                return Err(SimError::invalid_model(
                    "solver.method=exact",
                    "it needs a linear model (linear spring and inductor, no controller saturation); use auto, bdf, esdirk34, tr-bdf2 or tsit45",
                ));
            }
            zoh::integrate(system, x0, t_end, dt)?
        }
        // Auto chose the explicit method from the stiffness at x₀; a nonlinear model may turn
        // stiff later (a saturating inductor at high current): then BDF takes over, and says so
        Method::Tsit45 if auto => match adaptive::integrate(system, x0, t_end, dt, Method::Tsit45, tol) {
            Ok(out) => out,
            Err(SimError::SolveFailed(explicit)) => {
                let mut out = adaptive::integrate(system, x0, t_end, dt, Method::Bdf, tol)?;
                out.stats.method = format!("{} (auto: tsit45 {explicit}; the model is stiff there)", out.stats.method);
                out
            }
            Err(e) => return Err(e),
        },
        m => adaptive::integrate(system, x0, t_end, dt, m, tol)?,
    };
    if let Some(bad) = out.states.iter().position(|x| x.iter().any(|v| !v.is_finite())) {
        return Err(SimError::simulation_failed_at(out.times[bad], "the solution is not finite"));
    }
    for (t, x) in out.times.iter().zip(out.states.iter()) {
        if let Some(msg) = system.domain_error(x) {
            return Err(SimError::simulation_failed_at(*t, msg));
        }
    }
    Ok(out)
}

/// `system` seen from time `t0` on: τ = t − t0, the same f, its inputs' steps shifted by −t0.
/// Before the first step the input is the one of any time before it; from step k on the one
/// at t_k itself (right-continuous), so that rounding in t0 + τ never moves a step.
struct Shifted<'a> {
    inner: &'a dyn Dynamics,
    t0: f64,
    steps: Vec<f64>,
}

impl Dynamics for Shifted<'_> {
    fn n(&self) -> usize {
        self.inner.n()
    }
    fn input(&self, tau: f64) -> [f64; N_INPUTS] {
        let passed = self.steps.iter().rposition(|&s| s - self.t0 <= tau);
        match (passed, self.steps.first()) {
            (Some(k), _) => self.inner.input(self.steps[k]),
            (None, Some(&first)) => self.inner.input((self.t0 + tau).min(first - 1.0)),
            (None, None) => self.inner.input(self.t0 + tau),
        }
    }
    fn step_time(&self) -> f64 {
        self.inner.step_time() - self.t0
    }
    fn step_times(&self) -> Vec<f64> {
        self.steps.iter().map(|s| s - self.t0).collect()
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.inner.rhs(x, u, dx)
    }
    fn rhs_dual(&self, x: &[Dual], u: &[Dual], dx: &mut [Dual]) {
        self.inner.rhs_dual(x, u, dx)
    }
    fn is_linear(&self) -> bool {
        self.inner.is_linear()
    }
    fn domain_error(&self, x: &[f64]) -> Option<String> {
        self.inner.domain_error(x)
    }
}

/// The state x(t0 + h) from x(t0) = `x`: one step of a co-simulation (FMI's `fmi2DoStep`),
/// by [`integrate`] on [t0, t0 + h] with the same method choice (exact ZOH when linear), split
/// at every input step inside the interval.
pub fn advance(system: &dyn Dynamics, x: &[f64], t0: f64, h: f64, method: Method, tol: Tolerances) -> Result<Vec<f64>, SimError> {
    let shifted = Shifted {
        inner: system,
        t0,
        steps: system.step_times(),
    };
    let out = integrate(&shifted, x, h, h, method, tol).map_err(|e| match e {
        // a failure time is reported on the caller's clock
        SimError::SolveFailed(mut f) => {
            f.time_s = f.time_s.map(|t| t + t0);
            SimError::SolveFailed(f)
        }
        e => e,
    })?;
    Ok(out.states.last().map(<[f64]>::to_vec).unwrap_or_else(|| x.to_vec()))
}

/// How stiff a model is at a state: the spread of the magnitudes |λ| of the Jacobian's
/// eigenvalues. Eigenvalues below 1e-9 of the largest count as zero (pure integrators such as a
/// body's position, and rounding), so they neither make a model stiff nor hide its slowest mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stiffness {
    /// Largest |λ| [1/s].
    pub fastest_per_s: f64,
    /// Smallest nonzero |λ| [1/s] (infinite when every eigenvalue is zero).
    pub slowest_per_s: f64,
    /// fastest/slowest; None when there is no nonzero eigenvalue, no state, or A is not finite
    /// (a ratio is not defined then).
    pub ratio: Option<f64>,
}

/// [`Stiffness`] of the Jacobian at x₀ with the input after the step.
pub fn stiffness(system: &dyn Dynamics, x0: &[f64]) -> Stiffness {
    let (a, _) = system.jacobians(x0, &system.input(system.step_time()));
    let none = Stiffness {
        fastest_per_s: 0.0,
        slowest_per_s: f64::INFINITY,
        ratio: None,
    };
    if a.nrows() == 0 || a.iter().any(|v| !v.is_finite()) {
        return none;
    }
    let mags: Vec<f64> = a.complex_eigenvalues().iter().map(|l| l.norm()).collect();
    let fastest = mags.iter().copied().fold(0.0, f64::max);
    let slowest = mags.iter().copied().filter(|m| *m > 1e-9 * fastest).fold(f64::INFINITY, f64::min);
    if !(slowest.is_finite() && slowest > 0.0) {
        return Stiffness {
            fastest_per_s: fastest,
            ..none
        };
    }
    Stiffness {
        fastest_per_s: fastest,
        slowest_per_s: slowest,
        ratio: Some(fastest / slowest),
    }
}

#[cfg(test)]
mod advance_tests {
    use super::*;
    use crate::params::ParamKey as K;
    use crate::scenario::{Run, Scenario};

    /// Locked rotor, exact ZOH: steps of 0.7 ms (the voltage step at 10 ms inside one) follow
    /// i(t) = U/R·(1 − e^(−(t − t_s)·R/L)) after the step, 0 before it.
    #[test]
    fn advance_splits_at_the_step_and_follows_the_closed_form() {
        let run = Run::new(Scenario::MotorLockedRotor);
        let m = run.model().unwrap();
        let p = &run.params;
        let (u, r, l, ts) = (
            p.get(K::InputVoltage),
            p.get(K::MotorResistance),
            p.get(K::MotorInductance),
            p.get(K::InputStepTime),
        );
        let k = m.system.current_state().unwrap();
        let mut x = m.x0.clone();
        let mut t = 0.0;
        for _ in 0..40 {
            x = advance(&m.system, &x, t, 7e-4, Method::Auto, run.tolerances()).unwrap();
            t += 7e-4;
            let exact = if t < ts { 0.0 } else { u / r * (1.0 - (-(t - ts) * r / l).exp()) };
            assert!((x[k] - exact).abs() <= 1e-12 * u / r, "t = {t}: {} vs {exact}", x[k]);
        }
    }

    /// A nonlinear model (tan-law spring, adaptive solver): ten restarts of 0.5 s end where one
    /// run over 5 s ends, to the tolerance; a failure time is on the caller's clock.
    #[test]
    fn advance_of_a_nonlinear_model_agrees_with_one_run() {
        let run = Run::new(Scenario::RobotNonlinearSpring);
        let m = run.model().unwrap();
        let whole = integrate(&m.system, &m.x0, 5.0, 0.5, Method::Auto, run.tolerances()).unwrap();
        let mut x = m.x0.clone();
        for j in 0..10 {
            x = advance(&m.system, &x, 0.5 * j as f64, 0.5, Method::Auto, run.tolerances()).unwrap();
            let row = &whole.states[j + 1];
            let scale = row.iter().map(|v| v.abs()).fold(1e-3, f64::max);
            let diff = x.iter().zip(row).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(diff <= 1e-8 * scale, "after {} s: {diff} of {scale}", 0.5 * (j + 1) as f64);
        }
    }
}
