//! measbot's own solvers on Task 8 (whole robot, 3.9 A step at 2 s, 10 s with 1 ms samples):
//! the exact ZOH path and the adaptive methods at rtol 1e-8; plus the analyses.
//!
//! Run: `cargo bench -p measbot-sim --bench robot`. The same paths side by side with SUNDIALS
//! CVODE (and their accuracy against the exact path) are the `task8` bench of `measbot-cvode`,
//! which needs libsundials-dev: `cargo bench -p measbot-cvode --bench task8`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use measbot_sim::analysis::{analyse_result, time_constants, AnalysisOptions};
use measbot_sim::scenario::{Run, Scenario};
use measbot_sim::solve::{self, Method, Tolerances};
use std::hint::black_box;

fn task8(c: &mut Criterion) {
    let run = Run::new(Scenario::RobotCurrentStep);
    let model = run.model().unwrap();
    let sys = &model.system;
    let tol = Tolerances { rtol: 1e-8, atol: 1e-10 };
    let mut g = c.benchmark_group("task8_10s_1ms");
    g.sample_size(20);
    g.bench_function("measbot_exact_zoh", |b| {
        b.iter(|| black_box(solve::integrate(sys, &model.x0, 10.0, 1e-3, Method::ExactZoh, tol).unwrap()))
    });
    for m in [Method::Bdf, Method::Tsit45] {
        g.bench_with_input(BenchmarkId::new("measbot_diffsol_rtol1e-8", m.as_str()), &m, |b, &m| {
            b.iter(|| black_box(solve::integrate(sys, &model.x0, 10.0, 1e-3, m, tol).unwrap()))
        });
    }
    g.finish();
}

fn analyses(c: &mut Criterion) {
    let mut g = c.benchmark_group("analyses");
    g.sample_size(10);
    let run = Run::new(Scenario::RobotCurrentStep);
    let res = run.simulate().unwrap();
    g.bench_function("simulate_robot_current_step_with_outputs", |b| {
        b.iter(|| black_box(run.simulate().unwrap()))
    });
    g.bench_function("modes_bode_limits_metrics", |b| {
        b.iter(|| {
            black_box(
                analyse_result(
                    &run,
                    &res,
                    AnalysisOptions {
                        sensitivity: false,
                        solver_comparison: false,
                        bode_points: 200,
                    },
                )
                .unwrap(),
            )
        })
    });
    g.bench_function("sensitivity", |b| {
        b.iter(|| {
            black_box(
                analyse_result(
                    &run,
                    &res,
                    AnalysisOptions {
                        sensitivity: true,
                        solver_comparison: false,
                        bode_points: 0,
                    },
                )
                .unwrap(),
            )
        })
    });
    g.bench_function("time_constants", |b| {
        b.iter(|| black_box(time_constants::compute(&run.params, &run.fidelity).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, task8, analyses);
criterion_main!(benches);
