//! Error-controlled integration with diffsol (BDF, ESDIRK34, TR-BDF2, Tsit45).
//!
//! The input is piecewise constant; the integration restarts at each discontinuity (the step)
//! so no step straddles it. Samples come from the method's dense-output interpolant.

use super::{grid, Dynamics, Method, SolverStats, StateRows, StateSamples, Tolerances};
use crate::error::{InvalidConfig, SimError, SolveStage};
use diffsol::{NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason, Vector};
use std::cell::Cell;
use web_time::Instant;

/// Most steps one segment may take before the run is declared too stiff or too long.
pub const MAX_STEPS_PER_SEGMENT: usize = 5_000_000;

fn ds_err(e: diffsol::DiffsolError) -> SimError {
    SimError::solve_failed(SolveStage::Simulation, format!("solver: {e}"))
}

/// Samples at k·dt.
pub fn integrate(
    system: &dyn Dynamics,
    x0: &[f64],
    t_end: f64,
    dt: f64,
    method: Method,
    tol: Tolerances,
) -> Result<StateSamples, SimError> {
    let start = Instant::now();
    let n = system.n();
    let times = grid(t_end, dt);
    let mut states = StateRows::with_capacity(n, times.len());
    let mut stats = SolverStats {
        method: method.as_str().into(),
        rtol: Some(tol.rtol),
        atol: Some(tol.atol),
        ..Default::default()
    };
    // the last sample k·dt may lie a rounding error past t_end (0.1·3 > 0.3): integrate to it
    let t_last = times.last().copied().unwrap_or(t_end).max(t_end);
    let mut bounds = vec![0.0];
    for ts in system.step_times() {
        if ts > 0.0 && ts < t_last && bounds.last().is_some_and(|&b| ts > b) {
            bounds.push(ts);
        }
    }
    bounds.push(t_last);
    let mut x = x0.to_vec();
    let mut next_sample = 0;
    for seg in 0..bounds.len() - 1 {
        let (t0, t1) = (bounds[seg], bounds[seg + 1]);
        if seg > 0 {
            stats.restarts += 1;
        }
        let u = system.input(t0);
        let rhs_count = Cell::new(0usize);
        let jac_count = Cell::new(0usize);
        let x_start = x.clone();
        let mut problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .t0(t0)
            .rtol(tol.rtol)
            .atol(vec![tol.atol; n])
            .h0((t1 - t0).min(1e-6))
            .rhs_implicit(
                |x: &[f64], _p: &[f64], _t: f64, y: &mut [f64]| {
                    rhs_count.set(rhs_count.get() + 1);
                    system.rhs(x, &u, y);
                    if y.iter().any(|v| !v.is_finite()) || system.domain_error(x).is_some() {
                        for v in y.iter_mut() {
                            *v = f64::NAN;
                        }
                    }
                },
                |x: &[f64], _p: &[f64], _t: f64, v: &[f64], y: &mut [f64]| {
                    jac_count.set(jac_count.get() + 1);
                    system.jac_vec(x, &u, v, y);
                },
            )
            .init(move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&x_start), n)
            .build()
            .map_err(ds_err)?;
        problem.ode_options.max_number_timesteps = MAX_STEPS_PER_SEGMENT;
        let mut sink = Sampler {
            times: &times,
            next: &mut next_sample,
            states: &mut states,
            x_end: &mut x,
        };
        let seg_stats = match method {
            Method::Bdf => run(problem.bdf::<NalgebraLU<f64>>().map_err(ds_err)?, t1, &mut sink)?,
            Method::Esdirk34 => run(problem.esdirk34::<NalgebraLU<f64>>().map_err(ds_err)?, t1, &mut sink)?,
            Method::TrBdf2 => run(problem.tr_bdf2::<NalgebraLU<f64>>().map_err(ds_err)?, t1, &mut sink)?,
            Method::Tsit45 => run(problem.tsit45().map_err(ds_err)?, t1, &mut sink)?,
            Method::Auto | Method::ExactZoh => {
                return Err(SimError::Invalid(InvalidConfig::BadChoice {
                    key: Method::KEY.into(),
                    value: method.as_str().into(),
                    allowed: "an adaptive method (bdf, esdirk34, tr-bdf2, tsit45)".into(),
                }));
            }
        };
        stats.steps += seg_stats.0;
        stats.rejected_steps += seg_stats.1;
        stats.lu_factorizations += seg_stats.2;
        stats.rhs_evaluations += rhs_count.get();
        stats.jacobian_evaluations += jac_count.get().div_ceil(n.max(1));
    }
    stats.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if states.len() != times.len() {
        return Err(SimError::solve_failed(
            SolveStage::Simulation,
            format!("solver produced {} of {} samples", states.len(), times.len()),
        ));
    }
    Ok(StateSamples { times, states, stats })
}

/// Where the samples of a run go: the grid, the next grid index, the samples so far, and the
/// state at the end of the last segment.
struct Sampler<'s> {
    times: &'s [f64],
    next: &'s mut usize,
    states: &'s mut StateRows,
    x_end: &'s mut [f64],
}

/// Steps one segment to `t1`, emitting the grid samples it covers. Returns (steps, rejected, LU setups).
fn run<'a, Eqn, S>(mut solver: S, t1: f64, sink: &mut Sampler<'_>) -> Result<(usize, usize, usize), SimError>
where
    Eqn: diffsol::OdeEquations<T = f64, V = diffsol::NalgebraVec<f64>> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let times = sink.times;
    let next = &mut *sink.next;
    let states = &mut *sink.states;
    let x_end = &mut *sink.x_end;
    let n = x_end.len();
    // samples at the segment start (t0) that are not yet emitted
    let t0 = solver.state().t;
    while *next < times.len() && times[*next] <= t0 + 1e-15 * t0.abs() {
        states.push(x_end);
        *next += 1;
    }
    solver.set_stop_time(t1).map_err(ds_err)?;
    let mut row = vec![0.0; n];
    loop {
        let reason = solver
            .step()
            .map_err(|e| SimError::simulation_failed_at(solver.state().t, format!("solver stopped: {e}")))?;
        let t = solver.state().t;
        while *next < times.len() && times[*next] <= t {
            let tk = times[*next];
            let y = if tk == t {
                solver.state().y.clone()
            } else {
                solver.interpolate(tk).map_err(ds_err)?
            };
            for (i, v) in row.iter_mut().enumerate() {
                *v = y.get_index(i);
            }
            states.push(&row);
            *next += 1;
        }
        if let OdeSolverStopReason::TstopReached = reason {
            break;
        }
    }
    let y = solver.state().y.clone();
    for (i, v) in x_end.iter_mut().enumerate() {
        *v = y.get_index(i);
    }
    let s = solver.get_statistics();
    Ok((s.number_of_steps, s.number_of_error_test_failures, s.number_of_linear_solver_setups))
}
