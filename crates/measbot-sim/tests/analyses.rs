//! Modes, step metrics, Bode, limits and time constants on the lab scenarios.

mod common;
use common::{rel, run_with};
use measbot_sim::analysis::{analyse, AnalysisOptions};
use measbot_sim::params::{ParamKey as K, Parameters};
use measbot_sim::scenario::Scenario;
use nalgebra::Complex;

fn full() -> AnalysisOptions {
    AnalysisOptions {
        sensitivity: true,
        solver_comparison: false,
        bode_points: 100,
    }
}

/// The undamped frequency [Hz] and damping ratio of the dominant mode, from a full analysis of
/// the rebuilt model.
fn dominant_mode(run: &measbot_sim::scenario::Run) -> (f64, f64) {
    let an = analyse(
        run,
        AnalysisOptions {
            sensitivity: false,
            solver_comparison: false,
            bode_points: 0,
        },
    )
    .unwrap();
    let m = &an.modes[an.dominant_mode.unwrap()];
    (m.frequency_hz, m.damping_ratio)
}

/// The damping ratio of the dominant mode, from a full analysis of the rebuilt model.
fn dominant_zeta(run: &measbot_sim::scenario::Run) -> f64 {
    dominant_mode(run).1
}

/// The robot-current-step run with one parameter changed.
fn with_param(key: K, value: f64) -> measbot_sim::scenario::Run {
    let mut r = run_with(Scenario::RobotCurrentStep, &[]);
    r.params.set(key, value).unwrap();
    r
}

/// The right eigenvector of `a` for `lambda` with component `fixed` = 1, from the other rows of
/// (A − λI)·v = 0 solved directly (the analysis uses inverse iteration).
fn eigenvector_with(a: &nalgebra::DMatrix<f64>, lambda: Complex<f64>, fixed: usize) -> Vec<Complex<f64>> {
    let n = a.nrows();
    let others: Vec<usize> = (0..n).filter(|&k| k != fixed).collect();
    let shifted = |i: usize, j: usize| Complex::new(a[(i, j)], 0.0) - if i == j { lambda } else { Complex::new(0.0, 0.0) };
    let m = nalgebra::DMatrix::from_fn(n - 1, n - 1, |i, j| shifted(others[i], others[j]));
    let rhs = nalgebra::DVector::from_fn(n - 1, |i, _| -shifted(others[i], fixed));
    let sol = m.lu().solve(&rhs).expect("λ is a simple eigenvalue");
    let mut v = vec![Complex::new(1.0, 0.0); n];
    for (k, &i) in others.iter().enumerate() {
        v[i] = sol[k];
    }
    v
}

/// Lumped mass and friction of the whole drive at the arm [kg, N·s/m]: every inertia and damper
/// referred to the arm through the belt and the screw (φ_motor = g·x, φ_screw = n·x).
fn drive_at_the_arm(p: &Parameters) -> (f64, f64) {
    let g = p.get(K::BeltLargeDiscRadius) / p.get(K::BeltSmallDiscRadius) * p.get(K::ScrewRatio);
    let n = p.get(K::ScrewRatio);
    let m = (p.get(K::MotorInertia) + p.get(K::BeltSmallDiscInertia)) * g * g
        + (p.get(K::BeltLargeDiscInertia) + p.get(K::ScrewInertia)) * n * n
        + p.get(K::ArmMass);
    let b = p.get(K::ArmFriction)
        + (p.get(K::MotorFriction) + p.get(K::BeltSmallDiscFriction)) * g * g
        + p.get(K::BeltLargeDiscFriction) * n * n;
    (m, b)
}

/// The modes against the eigenvalues of the matrix assembled by hand from the lab's equations,
/// their energy shares against that matrix's eigenvectors, the dominant one against the
/// oscillation measured on the simulated spring force, and the real pole against τ = M/b.
#[test]
fn modes_are_the_eigenvalues_of_the_lab_equations_and_the_arm_mode_dominates_task_8() {
    let run = run_with(Scenario::RobotCurrentStep, &[]);
    let a = analyse(&run, full()).unwrap();
    let ah = hand_built_a(&run.params);
    let mut eig: Vec<Complex<f64>> = ah.complex_eigenvalues().iter().copied().filter(|l| l.im > 0.0).collect();
    eig.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
    assert_eq!(a.modes.len(), 2, "arm-spring mode and belt mode");
    assert_eq!(eig.len(), 2);
    let tau = 2.0 * std::f64::consts::PI;
    // kinetic energy of the three bodies for a velocity eigenvector (φ̇₁, φ̇₂, ẋ, …)
    let p = &run.params;
    let inertias = [
        ("motor", p.get(K::MotorInertia) + p.get(K::BeltSmallDiscInertia)),
        ("belt.large_disc", p.get(K::BeltLargeDiscInertia) + p.get(K::ScrewInertia)),
        ("arm", p.get(K::ArmMass)),
    ];
    for (m, l) in a.modes.iter().zip(&eig) {
        assert!(
            rel(m.frequency_hz, l.norm() / tau) < 1e-9,
            "{} Hz vs {} Hz",
            m.frequency_hz,
            l.norm() / tau
        );
        assert!(
            rel(m.damping_ratio, -l.re / l.norm()) < 1e-7,
            "ζ {} vs {}",
            m.damping_ratio,
            -l.re / l.norm()
        );
        assert!(rel(m.damped_frequency_hz, l.im / tau) < 1e-9);
        let v = eigenvector_with(&ah, *l, 2);
        let ke: Vec<f64> = inertias.iter().enumerate().map(|(k, (_, j))| 0.5 * j * v[k].norm_sqr()).collect();
        let total: f64 = ke.iter().sum();
        assert_eq!(m.shape.len(), 3);
        for ((name, _), e) in inertias.iter().zip(&ke) {
            let s = m.shape.iter().find(|s| s.body == *name).unwrap_or_else(|| panic!("no body {name}"));
            assert!(
                (s.energy_share - e / total).abs() < 1e-7,
                "{} Hz, {name}: share {} vs {}",
                m.frequency_hz,
                s.energy_share,
                e / total
            );
        }
    }
    let d = &a.modes[a.dominant_mode.unwrap()];
    assert!((d.frequency_hz - 19.5).abs() < 0.5, "the arm mode: {} Hz", d.frequency_hz);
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
    // one real pole, the whole drive's friction: the hand-built matrix's, and close to τ = M/b
    // (the springs shift it by about (b/M)²/ω_arm² ≈ 1e-4)
    assert_eq!(a.real_poles.len(), 1);
    let pole = a.real_poles[0].eigenvalue;
    let real: Vec<f64> = ah
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im.abs() < 1e-9 * l.norm())
        .map(|l| l.re)
        .collect();
    assert_eq!(real.len(), 1);
    assert!(rel(pole, real[0]) < 1e-8, "{pole} vs {}", real[0]);
    let (m_total, b_total) = drive_at_the_arm(p);
    let tc = a.real_poles[0].time_constant_s.unwrap();
    assert!(rel(tc, m_total / b_total) < 1e-3, "τ = {tc} s vs M/b = {} s", m_total / b_total);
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
    // the eigenvalue perturbation against central differences in ln p of re-analysed models
    let fd_ln = |key: K| {
        let p0 = Parameters::default().get(key);
        let (f_up, z_up) = dominant_mode(&with_param(key, p0 * 0.01f64.exp()));
        let (f_dn, z_dn) = dominant_mode(&with_param(key, p0 * (-0.01f64).exp()));
        ((f_up - f_dn) / 0.02, (z_up - z_dn) / 0.02)
    };
    let (_, fd) = fd_ln(K::ArmFriction);
    assert!(rel(f.d_damping_ratio_per_ln_p, fd) < 1e-3, "{} vs {fd}", f.d_damping_ratio_per_ln_p);
    // and the frequency's: a heavier arm lowers the arm mode
    let m = a.sensitivity.iter().find(|s| s.key == "arm.mass").unwrap();
    let (fd_f, fd_z) = fd_ln(K::ArmMass);
    assert!(fd_f < 0.0);
    assert!(
        rel(m.d_frequency_hz_per_ln_p, fd_f) < 1e-3,
        "{} vs {fd_f}",
        m.d_frequency_hz_per_ln_p
    );
    assert!(
        rel(m.d_damping_ratio_per_ln_p, fd_z) < 1e-3,
        "{} vs {fd_z}",
        m.d_damping_ratio_per_ln_p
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
    let (m, b) = drive_at_the_arm(p);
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
    // the terminal voltage of the ideal current source, u = R·i + k_τ·ω from the current and
    // speed channels, crosses 60 V: the check says so, with the time, and its note names the
    // infinite voltage the step would need with the real inductance
    let volt = get("motor.voltage");
    let (r, kt) = (run.params.get(K::MotorResistance), run.params.get(K::MotorTorqueConstant));
    let i = res.channel("motor.current").unwrap();
    let u: Vec<f64> = i.iter().zip(w).map(|(i, w)| r * i + kt * w).collect();
    let k = u.iter().position(|v| v.abs() > 60.0).expect("the voltage exceeds 60 V");
    let t_cross = res.times[k - 1] + (60.0 - u[k - 1]) / (u[k] - u[k - 1]) * (res.times[k] - res.times[k - 1]);
    assert!(volt.exceeded, "{volt:?}");
    assert!(
        (volt.first_time_s.unwrap() - t_cross).abs() < 1e-6,
        "{:?} vs {t_cross}",
        volt.first_time_s
    );
    let note = volt.note.as_deref().unwrap_or_default();
    assert!(note.contains("infinite") || note.contains("∞"), "{note}");
    assert!(!get("motor.current_continuous").exceeded, "3.9 A is the limit itself");
    assert!(!get("motor.current_pulse").exceeded);
    assert_eq!(get("motor.torque_continuous").first_time_s, Some(2.0));
    assert!(get("arm.position").exceeded);
    assert!(!get("belt.force").exceeded);
    // the extreme value is a sample, at the time it names, and no sample is larger in magnitude
    let ext = get("motor.speed");
    let k = res.times.iter().position(|&t| t == ext.extreme_time_s).unwrap();
    assert_eq!(w[k], ext.extreme_value);
    assert!(w.iter().all(|v| v.abs() <= ext.extreme_value.abs()));
    assert!(ext.extreme_value > 3.0 * 628.32, "{}", ext.extreme_value);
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
    // L/R is the time at which the simulated locked-rotor current reaches 1 − e⁻¹ of u/R
    let res = run_with(Scenario::MotorLockedRotor, &[]).simulate().unwrap();
    let i = res.channel("motor.current").unwrap();
    let target = (1.0 - (-1.0f64).exp()) * i.last().unwrap();
    let k = i.iter().position(|&v| v >= target).unwrap();
    let t63 = res.times[k - 1] + (target - i[k - 1]) / (i[k] - i[k - 1]) * (res.times[k] - res.times[k - 1]) - 0.01;
    assert!(
        rel(tc.electrical_closed_form_s, t63) < 1e-5,
        "{} vs {t63}",
        tc.electrical_closed_form_s
    );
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
    // the belt damping hardly touches the arm mode, but the derivative is the re-analysed one too
    let b = a.sensitivity.iter().find(|s| s.key == "belt.damping").unwrap();
    assert_eq!(b.stated_change, 2.0);
    let fd = (dominant_zeta(&with_param(K::BeltDamping, 0.5)) - zeta(0.0)) / 0.5;
    assert!(rel(b.d_damping_ratio_per_unit, fd) < 1e-3, "{} vs {fd}", b.d_damping_ratio_per_unit);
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

/// The reduced system matrix of the robot under a current source, assembled by hand from the
/// lab's equations (belt.rs, screw.rs, arm.rs module docs), state z = (φ̇₁, φ̇₂, ẋ, δ_b, δ_a):
/// J₁φ̈₁ = k_τ·i − c₁φ̇₁ − r₁F_b, J₂φ̈₂ = r₂F_b − c₂φ̇₂ − F_s/n, m·ẍ = F_s − b_a·ẋ − m·g with
/// F_b = k_b·δ_b + d_b·δ̇_b, δ̇_b = r₁φ̇₁ − r₂φ̇₂, F_s = k_a·δ_a + d_a·δ̇_a, δ̇_a = φ̇₂/n − ẋ.
fn hand_built_a(p: &Parameters) -> nalgebra::DMatrix<f64> {
    let j1 = p.get(K::MotorInertia) + p.get(K::BeltSmallDiscInertia);
    let c1 = p.get(K::MotorFriction) + p.get(K::BeltSmallDiscFriction);
    let j2 = p.get(K::BeltLargeDiscInertia) + p.get(K::ScrewInertia);
    let c2 = p.get(K::BeltLargeDiscFriction);
    let (m, ca) = (p.get(K::ArmMass), p.get(K::ArmFriction));
    let (r1, r2, n) = (p.get(K::BeltSmallDiscRadius), p.get(K::BeltLargeDiscRadius), p.get(K::ScrewRatio));
    let (kb, db) = (p.get(K::BeltStiffness), p.get(K::BeltDamping));
    let (ka, da) = (p.get(K::ArmSpringStiffness), p.get(K::ArmSpringDamping));
    // rows: d/dt of (w1, w2, v, db, da); F_b and F_s as rows over z
    let fb = [db * r1, -db * r2, 0.0, kb, 0.0];
    let fs = [0.0, da / n, -da, 0.0, ka];
    let mut a = nalgebra::DMatrix::zeros(5, 5);
    for j in 0..5 {
        a[(0, j)] = -r1 * fb[j] / j1;
        a[(1, j)] = (r2 * fb[j] - fs[j] / n) / j2;
        a[(2, j)] = fs[j] / m;
    }
    a[(0, 0)] -= c1 / j1;
    a[(1, 1)] -= c2 / j2;
    a[(2, 2)] -= ca / m;
    a[(3, 0)] = r1;
    a[(3, 1)] = -r2;
    a[(4, 1)] = 1.0 / n;
    a[(4, 2)] = -1.0;
    a
}

/// A current-driven motor with its shaft held has no states at all (the current is imposed, the
/// shaft cannot move): it simulates and analyses, every method included, and its outputs follow
/// the input directly: u = R·i (ω = 0), torque k_τ·i.
#[test]
fn a_model_without_states_simulates_and_analyses() {
    let run = run_with(Scenario::RobotCurrentStep, &[("fidelity.load", "locked-shaft")]);
    let opts = AnalysisOptions {
        sensitivity: true,
        solver_comparison: true,
        bode_points: 20,
    };
    let a = analyse(&run, opts).expect("a model without states is still a model");
    assert!(a.states.is_empty() && a.modes.is_empty());
    assert!(a
        .solver_comparison
        .iter()
        .all(|r| r.states == 0 && r.solver.steps == 0 && r.stiffness_ratio.is_none()));
    let res = run.simulate().unwrap();
    let (i, u) = (res.channel("motor.current").unwrap(), res.channel("motor.voltage").unwrap());
    let r = run.params.get(K::MotorResistance);
    let last = i.len() - 1;
    assert_eq!(i[last], run.params.get(K::InputCurrent));
    assert!((u[last] - r * i[last]).abs() < 1e-12 * u[last].abs(), "u = R·i with the shaft held");
}

/// The description of the run quotes the values in force, and equals the scenario's at its defaults.
#[test]
fn the_run_description_quotes_the_values_in_force() {
    for s in Scenario::ALL {
        assert_eq!(measbot_sim::scenario::Run::new(*s).description(), s.description(), "{}", s.name());
    }
    let run = run_with(Scenario::RobotCurrentStep, &[("input.current", "2"), ("input.step_time", "1")]);
    let text = run.description();
    assert!(text.contains("a 2 A current step at t = 1 s") && !text.contains("3.9"), "{text}");
}
