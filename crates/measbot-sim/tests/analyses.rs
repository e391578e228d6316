//! Modes, step metrics, Bode, limits and time constants on the lab scenarios.

mod common;
use common::{rel, run_with};
use measbot_sim::analysis::{analyse, AnalysisOptions};
use measbot_sim::params::{ParamKey as K, Parameters};
use measbot_sim::scenario::Scenario;

fn full() -> AnalysisOptions {
    AnalysisOptions {
        sensitivity: true,
        solver_comparison: false,
        bode_points: 100,
    }
}

/// The damping ratio of the dominant mode, from a full analysis of the rebuilt model.
fn dominant_zeta(run: &measbot_sim::scenario::Run) -> f64 {
    let an = analyse(
        run,
        AnalysisOptions {
            sensitivity: false,
            solver_comparison: false,
            bode_points: 0,
        },
    )
    .unwrap();
    an.modes[an.dominant_mode.unwrap()].damping_ratio
}

#[test]
fn modes_are_consistent_and_the_arm_mode_dominates_task_8() {
    let a = analyse(&run_with(Scenario::RobotCurrentStep, &[]), full()).unwrap();
    assert_eq!(a.modes.len(), 2, "arm-spring mode and belt mode");
    for m in &a.modes {
        let mag = m.eigenvalue_re.hypot(m.eigenvalue_im);
        assert!(rel(m.frequency_hz, mag / (2.0 * std::f64::consts::PI)) < 1e-12);
        assert!(rel(m.damping_ratio, -m.eigenvalue_re / mag) < 1e-12);
        assert!(rel(m.damped_frequency_hz, m.eigenvalue_im / (2.0 * std::f64::consts::PI)) < 1e-12);
        let total: f64 = m.shape.iter().map(|s| s.energy_share).sum();
        assert!((total - 1.0).abs() < 1e-12);
    }
    assert!(a.modes[0].frequency_hz < a.modes[1].frequency_hz);
    let d = &a.modes[a.dominant_mode.unwrap()];
    let arm = d.shape.iter().find(|s| s.body == "arm").unwrap();
    assert!(arm.energy_share > 0.5, "the dominant mode moves the arm");
    // measured on the signal: the same frequency and damping
    let sm = a.step_metrics.as_ref().unwrap();
    assert!(
        rel(sm.oscillation_frequency_hz.unwrap(), d.damped_frequency_hz) < 5e-3,
        "{:?} vs {}",
        sm.oscillation_frequency_hz,
        d.damped_frequency_hz
    );
    assert!(rel(sm.damping_ratio_from_decrement.unwrap(), d.damping_ratio) < 0.1);
    assert!(sm.settling_time_s.is_some());
    // real pole of the whole drive's friction: τ = M_total/b_total
    assert_eq!(a.real_poles.len(), 1);
}

#[test]
fn task_12_sensitivities_point_at_the_arm_parameters() {
    let a = analyse(&run_with(Scenario::RobotCurrentStep, &[]), full()).unwrap();
    let top: Vec<&str> = a.sensitivity.iter().take(4).map(|s| s.key.as_str()).collect();
    assert_eq!(top[0], "arm.spring_damping", "damping the arm spring is the obvious fix: {top:?}");
    assert!(
        top.contains(&"arm.friction") && top.contains(&"arm.mass") && top.contains(&"arm.spring_stiffness"),
        "{top:?}"
    );
    let f = a.sensitivity.iter().find(|s| s.key == "arm.friction").unwrap();
    assert!(f.d_damping_ratio_per_ln_p > 0.0, "more arm friction damps the arm mode");
    // check one value against a finite difference on the analysis itself
    let mut up = run_with(Scenario::RobotCurrentStep, &[]);
    up.params.set(K::ArmFriction, 25.0 * 0.01f64.exp()).unwrap();
    let mut dn = run_with(Scenario::RobotCurrentStep, &[]);
    dn.params.set(K::ArmFriction, 25.0 * (-0.01f64).exp()).unwrap();
    let fd = (dominant_zeta(&up) - dominant_zeta(&dn)) / 0.02;
    assert!(rel(f.d_damping_ratio_per_ln_p, fd) < 1e-3, "{} vs {fd}", f.d_damping_ratio_per_ln_p);
    // zero-valued parameters have zero log-sensitivity
    assert_eq!(
        a.sensitivity
            .iter()
            .find(|s| s.key == "belt.damping")
            .unwrap()
            .d_damping_ratio_per_ln_p,
        0.0
    );
}

#[test]
fn bode_of_the_rigid_robot_is_a_mass_damper_integrator() {
    let mut run = run_with(
        Scenario::RobotCurrentStep,
        &[("fidelity.belt", "rigid"), ("fidelity.arm_coupling", "rigid")],
    );
    run.params = Parameters::default();
    let a = analyse(&run, full()).unwrap();
    let p = &run.params;
    let g = p.get(K::BeltLargeDiscRadius) / p.get(K::BeltSmallDiscRadius) * p.get(K::ScrewRatio);
    let n = p.get(K::ScrewRatio);
    let m = (p.get(K::MotorInertia) + p.get(K::BeltSmallDiscInertia)) * g * g
        + (p.get(K::BeltLargeDiscInertia) + p.get(K::ScrewInertia)) * n * n
        + p.get(K::ArmMass);
    let b = p.get(K::ArmFriction)
        + (p.get(K::MotorFriction) + p.get(K::BeltSmallDiscFriction)) * g * g
        + p.get(K::BeltLargeDiscFriction) * n * n;
    let kf = p.get(K::MotorTorqueConstant) * g;
    let bode = a.bode.unwrap();
    for ((f, mag), ph) in bode.frequency_hz.iter().zip(&bode.magnitude_db).zip(&bode.phase_deg) {
        let w = 2.0 * std::f64::consts::PI * f;
        // G(s) = k·G/(s·(M·s + b))
        let gm = kf / (w * (b * b + (m * w).powi(2)).sqrt());
        assert!((mag - 20.0 * gm.log10()).abs() < 1e-9, "{f} Hz: {mag} dB");
        let phase = -90.0 - (m * w / b).atan().to_degrees();
        assert!((ph - phase).abs() < 1e-7, "{f} Hz: {ph}° vs {phase}°");
    }
}

#[test]
fn limits_of_task_9() {
    let run = run_with(Scenario::RobotCurrentStep, &[]);
    let res = run.simulate().unwrap();
    let a = measbot_sim::analysis::analyse_result(
        &run,
        &res,
        AnalysisOptions {
            sensitivity: false,
            solver_comparison: false,
            bode_points: 0,
        },
    )
    .unwrap();
    let get = |k: &str| a.limits.iter().find(|l| l.key == k).unwrap();
    let sp = get("motor.speed");
    assert!(sp.exceeded);
    let t = sp.first_time_s.unwrap();
    let w = res.channel("motor.speed").unwrap();
    let k = res.times.iter().position(|&x| x >= t).unwrap();
    assert!(w[k].abs() >= 628.318 && w[k - 1].abs() <= 628.32, "crossing between samples");
    assert!(
        get("motor.voltage").exceeded && get("motor.voltage").note.as_ref().unwrap().contains("infinite")
            || get("motor.voltage").note.as_ref().unwrap().contains("∞")
    );
    assert!(!get("motor.current_continuous").exceeded, "3.9 A is the limit itself");
    assert!(!get("motor.current_pulse").exceeded);
    assert_eq!(get("motor.torque_continuous").first_time_s, Some(2.0));
    assert!(get("arm.position").exceeded);
    assert!(!get("belt.force").exceeded);
    assert!(
        rel(
            get("motor.speed").extreme_value,
            w.iter().fold(0.0f64, |m, v| if v.abs() > m.abs() { *v } else { m })
        ) < 1e-15
    );
    // the controller keeps the voltage within 60 V
    let a = analyse(
        &run_with(Scenario::RobotCurrentController, &[("t-end", "4")]),
        AnalysisOptions {
            sensitivity: false,
            solver_comparison: false,
            bode_points: 0,
        },
    )
    .unwrap();
    assert!(!a.limits.iter().find(|l| l.key == "motor.voltage").unwrap().exceeded);
}

#[test]
fn time_constants_in_the_analysis_match_the_data_sheet_where_they_should() {
    let a = analyse(&run_with(Scenario::MotorLockedRotor, &[]), full()).unwrap();
    let tc = &a.time_constants;
    assert!(tc.electrical_deviation.abs() < 0.002);
    assert!(tc.mechanical_deviation > 0.2, "the mechanical one is the less accurate");
    assert!(rel(tc.electrical_closed_form_s, 3.39e-3 / 1.15) < 1e-12);
    // nonlinear inductor: same small-signal inductance, so τe is close but not equal
    let n = analyse(&run_with(Scenario::MotorNonlinearInductor, &[]), full()).unwrap();
    assert_eq!(n.time_constants.inductance_model, "nonlinear");
    assert!(
        n.time_constants.electrical_s < tc.electrical_s,
        "the saturating coil is faster at 3.9 A"
    );
}

/// The dominant mode is the oscillation the student sees in the spring force: with the PI
/// current controller that is the arm mode near 19.6 Hz, not the lightly damped 140 Hz belt mode.
#[test]
fn the_dominant_mode_is_the_one_in_the_spring_force() {
    for scenario in [Scenario::RobotCurrentStep, Scenario::RobotCurrentController] {
        let a = analyse(&run_with(scenario, &[]), full()).unwrap();
        let d = &a.modes[a.dominant_mode.unwrap()];
        assert!((d.frequency_hz - 19.5).abs() < 0.5, "{scenario:?}: dominant {} Hz", d.frequency_hz);
        assert_eq!(a.dominance_output, "spring.force");
        // and it is the frequency measured on the spring force itself
        let sm = a.step_metrics.as_ref().unwrap();
        assert!(rel(sm.oscillation_frequency_hz.unwrap(), d.damped_frequency_hz) < 1e-2);
    }
}

/// The zero-default dampings: the eigenvalue derivative per unit agrees with re-analysing the model
/// at a small value, and for a stated 20 N·s/m the linear estimate is close to the real change.
#[test]
fn zero_default_dampings_have_a_per_unit_sensitivity() {
    let a = analyse(&run_with(Scenario::RobotCurrentStep, &[]), full()).unwrap();
    let zeta = |d_a: f64| {
        let mut r = run_with(Scenario::RobotCurrentStep, &[]);
        r.params.set(K::ArmSpringDamping, d_a).unwrap();
        dominant_zeta(&r)
    };
    let s = a.sensitivity.iter().find(|s| s.key == "arm.spring_damping").unwrap();
    let fd = (zeta(0.1) - zeta(0.0)) / 0.1;
    assert!(rel(s.d_damping_ratio_per_unit, fd) < 1e-3, "{} vs {fd}", s.d_damping_ratio_per_unit);
    assert_eq!(s.stated_change, 20.0);
    let real = zeta(20.0) - zeta(0.0);
    assert!(
        rel(s.d_damping_ratio_for_change, real) < 0.05,
        "{} vs {real}",
        s.d_damping_ratio_for_change
    );
    // the lab's Task 12 observation: d_a = 40 N·s/m roughly triples ζ
    assert!(zeta(40.0) > 2.5 * zeta(0.0));
    let b = a.sensitivity.iter().find(|s| s.key == "belt.damping").unwrap();
    assert!(b.d_damping_ratio_per_unit != 0.0 && b.stated_change == 2.0);
}

/// The time-constant cache keys on `time_constants::INPUTS`: every other parameter leaves the two
/// motor simulations unchanged, and a changed input is recomputed.
#[test]
fn time_constants_depend_on_their_inputs_only() {
    use measbot_sim::analysis::time_constants::{self, Cache, INPUTS};
    let run = run_with(Scenario::RobotCurrentStep, &[]);
    let base = time_constants::compute(&run.params, &run.fidelity).unwrap();
    for &k in K::ALL.iter().filter(|k| !INPUTS.contains(k)) {
        let mut p = run.params.clone();
        let v = p.get(k);
        if p.set(k, if v == 0.0 { 1e-3 } else { v * 1.5 }).is_err() {
            continue;
        }
        let tc = time_constants::compute(&p, &run.fidelity).unwrap();
        assert_eq!(
            (tc.electrical_s, tc.mechanical_s),
            (base.electrical_s, base.mechanical_s),
            "{k} changed them"
        );
    }
    let mut cache = Cache::default();
    assert_eq!(cache.compute(&run.params, &run.fidelity).unwrap().mechanical_s, base.mechanical_s);
    let mut p = run.params.clone();
    p.set(K::MotorInertia, p.get(K::MotorInertia) * 2.0).unwrap();
    let heavier = cache.compute(&p, &run.fidelity).unwrap();
    assert!(heavier.mechanical_s > 1.5 * base.mechanical_s, "a changed input is recomputed");
}
