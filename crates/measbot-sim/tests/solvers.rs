//! The exact ZOH path against the adaptive path, the sample grid, the block diagram and the
//! solver statistics.

mod common;
use common::{free_shaft_speed, locked_rotor_current, rel_diff, run_with};
use measbot_sim::analysis::solver_comparison;
use measbot_sim::params::Parameters;
use measbot_sim::scenario::Scenario;

#[test]
fn zoh_and_adaptive_paths_agree() {
    let exact = run_with(Scenario::RobotCurrentStep, &[]).simulate().unwrap();
    assert_eq!(exact.stats.method, "exact-zoh");
    let tsit = run_with(Scenario::RobotCurrentStep, &[("solver.method", "tsit45")])
        .simulate()
        .unwrap();
    for c in &exact.channels {
        let d = rel_diff(&exact, &tsit, &c.name);
        assert!(d < 1e-7, "tsit45 {}: {d:e}", c.name);
    }
    // the implicit methods over a shorter horizon (the nearly undamped belt mode costs them phase);
    // the tolerance is what buys the accuracy: at rtol = 1e-6 they take several times fewer steps
    // and land farther from the exact solution, but still within 1e-3
    let exact = run_with(Scenario::RobotCurrentStep, &[("t-end", "3")]).simulate().unwrap();
    for m in ["bdf", "esdirk34"] {
        let r = run_with(Scenario::RobotCurrentStep, &[("t-end", "3"), ("solver.method", m)])
            .simulate()
            .unwrap();
        let loose = run_with(
            Scenario::RobotCurrentStep,
            &[("t-end", "3"), ("solver.method", m), ("solver.rtol", "1e-6")],
        )
        .simulate()
        .unwrap();
        assert!(
            r.stats.steps > 3 * loose.stats.steps,
            "{m}: {} steps at rtol 1e-12, {} at 1e-6",
            r.stats.steps,
            loose.stats.steps
        );
        for c in ["arm.position", "arm.velocity", "spring.force"] {
            let d = rel_diff(&exact, &r, c);
            assert!(d < 1e-7, "{m} {c}: {d:e}");
            let dl = rel_diff(&exact, &loose, c);
            assert!(dl < 1e-3, "{m} {c} at rtol 1e-6: {dl:e}");
            assert!(dl > 10.0 * d, "{m} {c}: rtol 1e-6 gives {dl:e}, 1e-12 gives {d:e}");
        }
    }
}

#[test]
fn samples_lie_exactly_on_k_dt_also_when_the_step_falls_between_samples() {
    let r = run_with(Scenario::RobotCurrentStep, &[("t-end", "4"), ("dt", "0.003")])
        .simulate()
        .unwrap();
    assert_eq!(r.times.len(), (4.0f64 / 0.003).floor() as usize + 1);
    for (k, t) in r.times.iter().enumerate() {
        assert_eq!(*t, k as f64 * 0.003);
    }
    let a = run_with(
        Scenario::RobotCurrentStep,
        &[("t-end", "4"), ("dt", "0.003"), ("solver.method", "tsit45")],
    )
    .simulate()
    .unwrap();
    for c in ["arm.position", "motor.speed", "belt.force"] {
        assert!(rel_diff(&r, &a, c) < 1e-7, "{c}");
    }
    // the current jumps at exactly 2 s: no sample before it sees it
    let i = r.channel("motor.current").unwrap();
    for (t, v) in r.times.iter().zip(i) {
        assert_eq!(*v, if *t < 2.0 { 0.0 } else { 3.9 });
    }
}

/// The block diagram (integrated by Tsit45) against the component model and against the closed
/// forms of the motor: first order with the shaft held, second order with it free.
#[test]
fn block_diagram_agrees_with_the_component_model_and_the_closed_forms() {
    let mut tight_steps = 0;
    for lock in ["free-shaft", "locked-shaft"] {
        let run = run_with(Scenario::MotorBlockDiagram, &[("fidelity.load", lock)]);
        let r = run.simulate().unwrap();
        let b = r.block_diagram.as_ref().unwrap();
        assert!(b.max_relative_difference < 1e-8, "{lock}: {}", b.max_relative_difference);
        let (channel, exact): (_, fn(&Parameters, f64) -> f64) = if lock == "locked-shaft" {
            ("block_diagram.motor.current", locked_rotor_current)
        } else {
            ("block_diagram.motor.speed", free_shaft_speed)
        };
        let p = &run.params;
        let scale = exact(p, 1e3);
        let y = r.channel(channel).unwrap();
        let worst = r.times.iter().zip(y).map(|(t, v)| (v - exact(p, *t)).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-9 * scale, "{lock} {channel}: {worst:e} off the closed form");
        if lock == "free-shaft" {
            tight_steps = b.solver.steps;
        }
    }
    // with Simulink's default tolerance the difference is visible, and it costs far fewer steps
    let r = run_with(Scenario::MotorBlockDiagram, &[("solver.rtol", "1e-3"), ("solver.atol", "1e-6")])
        .simulate()
        .unwrap();
    let b = r.block_diagram.unwrap();
    assert!(b.max_relative_difference > 1e-6);
    assert!(
        tight_steps > 5 * b.solver.steps,
        "{tight_steps} steps at rtol 1e-12, {} at 1e-3",
        b.solver.steps
    );
}

#[test]
fn statistics_report_the_work_done_and_task_10_comparison() {
    let r = run_with(Scenario::RobotNonlinearSpring, &[("t-end", "3")]).simulate().unwrap();
    let s = &r.stats;
    assert_eq!(s.method, "tsit45");
    assert!(s.steps > 0 && s.rhs_evaluations >= 6 * s.steps && s.restarts == 1 && s.wall_ms > 0.0);
    let r = run_with(Scenario::RobotNonlinearSpring, &[("t-end", "3"), ("solver.method", "bdf")])
        .simulate()
        .unwrap();
    assert!(r.stats.jacobian_evaluations > 0 && r.stats.lu_factorizations > 0);
    let rows = solver_comparison(&run_with(Scenario::RobotCurrentStep, &[("t-end", "4")])).unwrap();
    assert_eq!(rows.len(), 4);
    let steps = |belt: &str, m: &str| {
        rows.iter()
            .find(|r| r.configuration.contains(belt) && r.configuration.contains(m))
            .unwrap()
            .solver
            .steps
    };
    for m in ["bdf", "tsit45"] {
        assert!(
            steps("elastic", m) > 2 * steps("rigid", m),
            "{m}: the fast belt mode must cost steps"
        );
    }
    let ratio = |k: usize| rows[k].stiffness_ratio.expect("the robot has nonzero eigenvalues");
    assert!(ratio(0) > ratio(2), "the elastic belt is stiffer than the rigid one");
}

#[test]
fn exact_method_refuses_nonlinear_models() {
    let e = run_with(Scenario::RobotNonlinearSpring, &[("solver.method", "exact")])
        .simulate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("solver.method=exact") && e.contains("linear"), "{e}");
}
