//! Task 8 (whole robot, 3.9 A step at 2 s, 10 s with 1 ms samples) solved by measbot's exact
//! ZOH path and adaptive path, side by side with SUNDIALS CVODE (BDF, dense LU, analytic
//! Jacobian, rtol 1e-8) on the same model and right-hand side.
//!
//! Run: `cargo bench -p measbot-cvode --bench task8` (needs libsundials-dev). Ratios are
//! printed at the end of the group by criterion's estimates; the README reports them. The
//! analyses and measbot's solvers alone: `cargo bench -p measbot-sim --bench robot`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use measbot_sim::scenario::{Run, Scenario};
use measbot_sim::solve::{self, Method, Tolerances};
use std::hint::black_box;

#[path = "support/cvode_task8.rs"]
mod cvode_task8;
use cvode_task8::{cvode_with_stats, ATOL, RTOL};

fn task8(c: &mut Criterion) {
    let run = Run::new(Scenario::RobotCurrentStep);
    let model = run.model().unwrap();
    let sys = &model.system;
    let tol = Tolerances { rtol: RTOL, atol: ATOL };
    // accuracy of each path against the exact one (printed once, not timed)
    let exact = solve::integrate(sys, &model.x0, 10.0, 1e-3, Method::ExactZoh, tol).unwrap();
    let n = sys.n();
    // the arm's position state: the arm flange's body (ratio 1 on its own body)
    let (arm_body, _) = sys
        .flange_body(model.arm_flange.expect("the robot has an arm"))
        .expect("the arm moves");
    let arm = sys.bodies[arm_body].q;
    let scale = exact.states.iter().map(|x| x[arm].abs()).fold(0.0, f64::max);
    let err = |xs: &dyn Fn(usize) -> f64| {
        (0..exact.times.len())
            .map(|k| (xs(k) - exact.states[k][arm]).abs())
            .fold(0.0, f64::max)
            / scale
    };
    let (cv, cv_steps, cv_rhs) = cvode_with_stats(sys, &model.x0, 10.0, 1e-3);
    let bdf = solve::integrate(sys, &model.x0, 10.0, 1e-3, Method::Bdf, tol).unwrap();
    let tsit = solve::integrate(sys, &model.x0, 10.0, 1e-3, Method::Tsit45, tol).unwrap();
    eprintln!(
        "arm-position error vs exact ZOH (max/|x|max): cvode {:.2e} ({cv_steps} steps, {cv_rhs} RHS), diffsol bdf {:.2e} ({} steps), diffsol tsit45 {:.2e} ({} steps)",
        err(&|k| cv[k * n + arm]),
        err(&|k| bdf.states[k][arm]),
        bdf.stats.steps,
        err(&|k| tsit.states[k][arm]),
        tsit.stats.steps
    );
    let mut g = c.benchmark_group("task8_10s_1ms");
    g.sample_size(20);
    g.bench_function("measbot_exact_zoh", |b| {
        b.iter(|| black_box(solve::integrate(sys, &model.x0, 10.0, 1e-3, Method::ExactZoh, tol).unwrap()))
    });
    g.bench_function("cvode_bdf_rtol1e-8", |b| {
        b.iter(|| black_box(cvode_with_stats(sys, &model.x0, 10.0, 1e-3).0))
    });
    for m in [Method::Bdf, Method::Tsit45] {
        g.bench_with_input(BenchmarkId::new("measbot_diffsol_rtol1e-8", m.as_str()), &m, |b, &m| {
            b.iter(|| black_box(solve::integrate(sys, &model.x0, 10.0, 1e-3, m, tol).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, task8);
criterion_main!(benches);
