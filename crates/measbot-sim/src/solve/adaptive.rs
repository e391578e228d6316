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

/// Most steps in a row shorter than 1e-12 of the segment's end time before the run is declared
/// stalled (a solution that blows up: the steps shrink to nothing, and the step budget above
/// would take seconds to run out).
pub const MAX_TINY_STEPS: usize = 1_000;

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
    integrate_switched(&mut super::Unswitched(system), x0, t_end, dt, method, tol).map(|(out, _)| out)
}

/// Samples at k·dt of a run whose dynamics switch at state events, and the events. Each
/// segment runs from its start to the next input step (a restart) or to the phase's event,
/// located on the accepted step where g changes from > 0 to ≤ 0 (see [`run`]).
pub fn integrate_switched(
    phases: &mut dyn super::Switched,
    x0: &[f64],
    t_end: f64,
    dt: f64,
    method: Method,
    tol: Tolerances,
) -> Result<(StateSamples, Vec<super::EventHit>), SimError> {
    let start = Instant::now();
    let n = phases.dynamics().n();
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
    let mut x = x0.to_vec();
    let mut next_sample = 0;
    let mut hits = Vec::new();
    let mut t0 = 0.0;
    let mut first = true;
    while t0 < t_last {
        if !first {
            stats.restarts += 1;
        }
        first = false;
        let event_time = {
            let system = phases.dynamics();
            if system.n() != n {
                return Err(SimError::solve_failed(
                    SolveStage::Simulation,
                    format!("a phase changed the number of states from {n} to {}", system.n()),
                ));
            }
            let t1 = system
                .step_times()
                .into_iter()
                .filter(|&ts| ts > t0 && ts < t_last)
                .fold(t_last, f64::min);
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
            let watch = |x: &[f64]| phases.event(x);
            let mut sink = Sampler {
                times: &times,
                next: &mut next_sample,
                states: &mut states,
                x_end: &mut x,
                event: &watch,
            };
            let seg = match method {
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
            stats.steps += seg.steps;
            stats.rejected_steps += seg.rejected;
            stats.lu_factorizations += seg.lu;
            stats.rhs_evaluations += rhs_count.get();
            stats.jacobian_evaluations += jac_count.get().div_ceil(n.max(1));
            t0 = seg.end;
            seg.event
        };
        if event_time.is_some() {
            hits.push(super::EventHit {
                time: t0,
                state: x.clone(),
            });
            phases.switch(t0, &mut x)?;
        }
    }
    // samples at t_last not yet emitted (an event exactly at the end)
    while next_sample < times.len() {
        states.push(&x);
        next_sample += 1;
    }
    stats.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if states.len() != times.len() {
        return Err(SimError::solve_failed(
            SolveStage::Simulation,
            format!("solver produced {} of {} samples", states.len(), times.len()),
        ));
    }
    Ok((StateSamples { times, states, stats }, hits))
}

/// Where the samples of a run go: the grid, the next grid index, the samples so far, and the
/// state at the end of the last segment.
struct Sampler<'s> {
    times: &'s [f64],
    next: &'s mut usize,
    states: &'s mut StateRows,
    x_end: &'s mut Vec<f64>,
    /// The phase's event function g(x) (None: no event in this phase).
    event: &'s dyn Fn(&[f64]) -> Option<f64>,
}

/// How a segment ended.
struct Segment {
    steps: usize,
    rejected: usize,
    lu: usize,
    /// Where it ended: its end time, or the event time.
    end: f64,
    /// Some(()) when it ended at an event.
    event: Option<()>,
}

/// The first time in [a, b] where g(y(t)) ≤ 0, given g(y(a)) > 0 ≥ g(y(b)): the Illinois
/// variant of regula falsi on the solver's interpolant y(t) over one accepted step, to a few
/// ulp of t (g's value at the endpoints is halved when one endpoint is kept twice, which keeps
/// the convergence superlinear where plain regula falsi stalls).
fn locate(mut a: f64, mut ga: f64, mut b: f64, mut gb: f64, g: &mut dyn FnMut(f64) -> Result<f64, SimError>) -> Result<f64, SimError> {
    let mut side = 0;
    for _ in 0..200 {
        if b - a <= 4.0 * f64::EPSILON * b.abs().max(a.abs()).max(f64::MIN_POSITIVE) {
            break;
        }
        let mut c = b - gb * (b - a) / (gb - ga);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let gc = g(c)?;
        if gc <= 0.0 {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    Ok(b)
}

/// Steps one segment to `t1`, emitting the grid samples it covers, and stops early at the
/// phase's event: after every accepted step [t_prev, t] the event function is evaluated at
/// y(t); a change from g > 0 to g ≤ 0 is located on that step ([`locate`]), the samples before
/// it are emitted from the interpolant and the state there becomes the segment's end state.
fn run<'a, Eqn, S>(mut solver: S, t1: f64, sink: &mut Sampler<'_>) -> Result<Segment, SimError>
where
    Eqn: diffsol::OdeEquations<T = f64, V = diffsol::NalgebraVec<f64>> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let times = sink.times;
    let next = &mut *sink.next;
    let states = &mut *sink.states;
    let event = sink.event;
    let n = sink.x_end.len();
    // samples at the segment start (t0) that are not yet emitted
    let t0 = solver.state().t;
    while *next < times.len() && times[*next] <= t0 + 1e-15 * t0.abs() {
        states.push(sink.x_end);
        *next += 1;
    }
    let mut g_prev = event(sink.x_end);
    solver.set_stop_time(t1).map_err(ds_err)?;
    let mut row = vec![0.0; n];
    let to_row = |y: &diffsol::NalgebraVec<f64>, row: &mut [f64]| {
        for (i, v) in row.iter_mut().enumerate() {
            *v = y.get_index(i);
        }
    };
    let mut t_prev = t0;
    let mut ended_at_event = None;
    let tiny = 1e-12 * t1.abs().max(f64::MIN_POSITIVE);
    let mut tiny_steps = 0;
    loop {
        let reason = solver
            .step()
            .map_err(|e| SimError::simulation_failed_at(solver.state().t, format!("solver stopped: {e}")))?;
        let t = solver.state().t;
        tiny_steps = if (t - t_prev).abs() < tiny { tiny_steps + 1 } else { 0 };
        if tiny_steps > MAX_TINY_STEPS {
            return Err(SimError::simulation_failed_at(
                t,
                format!(
                    "solver stopped: {MAX_TINY_STEPS} steps in a row shorter than {tiny:e} s (the solution changes too fast: it blows up, or the model is too stiff here)"
                ),
            ));
        }
        // the event, if g changed sign on this step
        let mut t_stop = t;
        if let Some(gp) = g_prev {
            to_row(solver.state().y, &mut row);
            let g_now = event(&row).unwrap_or(gp);
            if gp > 0.0 && g_now <= 0.0 {
                let mut g_at = |tc: f64| -> Result<f64, SimError> {
                    let y = solver.interpolate(tc).map_err(ds_err)?;
                    let mut r = vec![0.0; n];
                    to_row(&y, &mut r);
                    Ok(event(&r).unwrap_or(g_now))
                };
                t_stop = locate(t_prev, gp, t, g_now, &mut g_at)?;
                ended_at_event = Some(());
            }
            g_prev = Some(g_now);
        }
        // samples before the event (all of this step's without one)
        while *next < times.len() && (times[*next] < t_stop || (ended_at_event.is_none() && times[*next] <= t)) {
            let tk = times[*next];
            let y = if tk == t {
                solver.state().y.clone()
            } else {
                solver.interpolate(tk).map_err(ds_err)?
            };
            to_row(&y, &mut row);
            states.push(&row);
            *next += 1;
        }
        if ended_at_event.is_some() {
            let y = if t_stop == t {
                solver.state().y.clone()
            } else {
                solver.interpolate(t_stop).map_err(ds_err)?
            };
            to_row(&y, sink.x_end);
            let s = solver.get_statistics();
            return Ok(Segment {
                steps: s.number_of_steps,
                rejected: s.number_of_error_test_failures,
                lu: s.number_of_linear_solver_setups,
                end: t_stop,
                event: ended_at_event,
            });
        }
        t_prev = t;
        if let OdeSolverStopReason::TstopReached = reason {
            break;
        }
    }
    to_row(solver.state().y, sink.x_end);
    let s = solver.get_statistics();
    Ok(Segment {
        steps: s.number_of_steps,
        rejected: s.number_of_error_test_failures,
        lu: s.number_of_linear_solver_setups,
        end: t1,
        event: None,
    })
}

#[cfg(test)]
mod tests {
    use super::super::{integrate_switched, Dynamics, Method, Switched, Tolerances, N_INPUTS};
    use crate::dual::Dual;
    use crate::error::SimError;

    /// A ball under gravity: ẋ = v, v̇ = −g (no input step).
    struct Ball;
    const G: f64 = 9.81;
    impl Dynamics for Ball {
        fn n(&self) -> usize {
            2
        }
        fn input(&self, _t: f64) -> [f64; N_INPUTS] {
            [0.0, 1.0, 1.0]
        }
        fn step_time(&self) -> f64 {
            0.0
        }
        fn rhs(&self, x: &[f64], _u: &[f64], dx: &mut [f64]) {
            dx[0] = x[1];
            dx[1] = -G;
        }
        fn rhs_dual(&self, x: &[Dual], _u: &[Dual], dx: &mut [Dual]) {
            dx[0] = x[1];
            dx[1] = Dual::from(-G);
        }
        fn is_linear(&self) -> bool {
            true
        }
    }

    /// Bounces on the floor x = 0 with restitution e (the switch reverses v), `bounces` times.
    struct Bouncing {
        bounces: usize,
        left: usize,
        e: f64,
    }
    impl Switched for Bouncing {
        fn dynamics(&self) -> &dyn Dynamics {
            &Ball
        }
        fn event(&self, x: &[f64]) -> Option<f64> {
            (self.left > 0).then_some(x[0])
        }
        fn switch(&mut self, _t: f64, x: &mut [f64]) -> Result<(), SimError> {
            x[1] *= -self.e;
            self.left -= 1;
            Ok(())
        }
    }

    /// From x = h at rest: the first impact at t₁ = √(2h/g) with v₁ = −g·t₁, the next after
    /// the flight 2·e·|v₁|/g, and so on; the events are located between the samples of a coarse
    /// grid (dt = 0.1 s) to 1e-12 s, and the samples after a bounce follow the new parabola.
    #[test]
    fn events_are_located_on_the_step_and_restart_with_the_switched_state() {
        let (h, e) = (1.0, 0.5);
        for method in [Method::Tsit45, Method::Bdf, Method::Auto] {
            let mut run = Bouncing { bounces: 3, left: 3, e };
            let tol = Tolerances { rtol: 1e-12, atol: 1e-14 };
            let (out, hits) = integrate_switched(&mut run, &[h, 0.0], 1.5, 0.1, method, tol).unwrap();
            assert_eq!(hits.len(), run.bounces);
            let mut t = (2.0 * h / G).sqrt();
            let mut speed = G * t;
            for hit in &hits {
                assert!(
                    (hit.time - t).abs() < 1e-12,
                    "{method:?}: event at {} s, closed form {t} s",
                    hit.time
                );
                assert!(hit.state[0].abs() < 1e-12 && (hit.state[1] + speed).abs() < 1e-9);
                speed *= e;
                t += 2.0 * speed / G;
            }
            // a sample after the second bounce: on the parabola from it
            let (t2, v2) = (hits[1].time, e * e * G * (2.0 * h / G).sqrt());
            let k = out.times.iter().position(|&tk| tk > t2).unwrap();
            let dt = out.times[k] - t2;
            assert!((out.states[k][0] - (v2 * dt - 0.5 * G * dt * dt)).abs() < 1e-10);
            assert_eq!(out.stats.restarts, run.bounces);
        }
    }

    /// The exact ZOH path cannot locate events: refused by name.
    #[test]
    fn exact_method_is_refused_for_events() {
        let mut run = Bouncing {
            bounces: 1,
            left: 1,
            e: 0.5,
        };
        let tol = Tolerances { rtol: 1e-9, atol: 1e-12 };
        let err = integrate_switched(&mut run, &[1.0, 0.0], 1.0, 0.1, Method::ExactZoh, tol).unwrap_err();
        assert!(err.to_string().contains("adaptive"), "{err}");
    }
}
