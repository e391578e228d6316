//! The composed models against closed forms: time constants, second-order motor response,
//! force-balance steady states, energy balance, two-body eigenvalues, elastic → rigid limits.

mod common;
use common::{rel, rel_diff, run_with};
use measbot_sim::analysis::time_constants;
use measbot_sim::params::{ParamKey as K, Parameters};
use measbot_sim::robot::{self, Compliance, Electrical, Fidelity, InductanceModel, Load, SpringLawChoice};
use measbot_sim::scenario::{Run, Scenario};

#[test]
fn locked_rotor_current_is_first_order_with_tau_l_over_r() {
    let res = run_with(Scenario::MotorLockedRotor, &[]).simulate().unwrap();
    let p = Parameters::default();
    let (r, l, u) = (p.get(K::MotorResistance), p.get(K::MotorInductance), p.get(K::InputVoltage));
    let i = res.channel("motor.current").unwrap();
    for (t, v) in res.times.iter().zip(i) {
        let exact = if *t < 0.01 {
            0.0
        } else {
            u / r * (1.0 - (-(t - 0.01) * r / l).exp())
        };
        assert!((v - exact).abs() <= 1e-11 * (u / r), "t={t}: {v} vs {exact}");
    }
    let tc = time_constants::compute(&p, &Fidelity::default()).unwrap();
    assert!(rel(tc.electrical_s, l / r) < 1e-9, "{} vs {}", tc.electrical_s, l / r);
    assert!(rel(tc.electrical_s, 2.95e-3) < 2e-3);
}

#[test]
fn free_shaft_speed_is_the_closed_form_second_order_response() {
    let run = run_with(Scenario::MotorFreeShaft, &[]);
    let res = run.simulate().unwrap();
    let (k, u, r, b) = (
        run.params.get(K::MotorTorqueConstant),
        run.params.get(K::InputVoltage),
        run.params.get(K::MotorResistance),
        run.params.get(K::MotorFriction),
    );
    let w_inf = k * u / (k * k + r * b);
    let w = res.channel("motor.speed").unwrap();
    for (t, v) in res.times.iter().zip(w) {
        let exact = common::free_shaft_speed(&run.params, *t);
        assert!((v - exact).abs() <= 1e-10 * w_inf, "t={t}: {v} vs {exact}");
    }
}

#[test]
fn mechanical_time_constant_tends_to_the_first_order_limit_without_inductance() {
    let mut p = Parameters::default();
    p.set(K::MotorInductance, 1e-9).unwrap();
    let tc = time_constants::compute(&p, &Fidelity::default()).unwrap();
    let (r, k, j, b) = (
        p.get(K::MotorResistance),
        p.get(K::MotorTorqueConstant),
        p.get(K::MotorInertia),
        p.get(K::MotorFriction),
    );
    let first_order = j * r / (k * k + r * b);
    assert!(rel(tc.mechanical_s, first_order) < 1e-5, "{} vs {first_order}", tc.mechanical_s);
    // with the real inductance the lag makes it slower, and the data sheet's 10.2 ms is J·R_I/k²
    let tc0 = time_constants::compute(&Parameters::default(), &Fidelity::default()).unwrap();
    assert!(tc0.mechanical_s > tc0.mechanical_first_order_s);
    // the data-sheet formula J·R_I/k² is the simulated time constant of a motor with only the
    // armature resistance, no friction and no inductance, and it is the data sheet's 10.2 ms
    let mut q = Parameters::default();
    q.set(K::MotorResistance, q.get(K::MotorArmatureResistance)).unwrap();
    q.set(K::MotorFriction, 0.0).unwrap();
    q.set(K::MotorInductance, 1e-9).unwrap();
    let tq = time_constants::compute(&q, &Fidelity::default()).unwrap();
    assert!(
        rel(tc0.mechanical_datasheet_formula_s, tq.mechanical_s) < 1e-5,
        "{} vs simulated {}",
        tc0.mechanical_datasheet_formula_s,
        tq.mechanical_s
    );
    assert!(rel(tc0.mechanical_datasheet_formula_s, time_constants::DATASHEET_MECHANICAL_S) < 0.05);
    assert!(tc0.explanation.contains("armature resistance"));
}

fn gear(p: &Parameters) -> f64 {
    // φ_motor per metre of arm travel
    p.get(K::BeltLargeDiscRadius) / p.get(K::BeltSmallDiscRadius) * p.get(K::ScrewRatio)
}

#[test]
fn robot_steady_state_under_constant_current_is_the_force_balance() {
    // belt damping only damps the nearly undamped belt mode; it carries no force in steady motion
    let res = run_with(
        Scenario::RobotCurrentStep,
        &[("t-end", "25"), ("dt", "0.01"), ("belt.damping", "20")],
    )
    .simulate()
    .unwrap();
    let p = Parameters::default();
    let g = gear(&p);
    let n = p.get(K::ScrewRatio);
    let b_tot = p.get(K::ArmFriction)
        + (p.get(K::MotorFriction) + p.get(K::BeltSmallDiscFriction)) * g * g
        + p.get(K::BeltLargeDiscFriction) * n * n;
    let drive = p.get(K::MotorTorqueConstant) * 3.9 * g;
    let mg = p.get(K::ArmMass) * p.get(K::ArmGravity);
    let v_inf = (drive - mg) / b_tot;
    let last = |c: &str| *res.channel(c).unwrap().last().unwrap();
    assert!(rel(last("arm.velocity"), v_inf) < 1e-9, "{} vs {v_inf}", last("arm.velocity"));
    assert!(rel(last("motor.speed"), v_inf * g) < 1e-9);
    let f_spring = mg + p.get(K::ArmFriction) * v_inf;
    assert!(rel(last("spring.force"), f_spring) < 1e-8, "{} vs {f_spring}", last("spring.force"));
    let f_belt = (p.get(K::BeltLargeDiscFriction) * n * v_inf + f_spring / n) / p.get(K::BeltLargeDiscRadius);
    assert!(rel(last("belt.force"), f_belt) < 1e-7, "{} vs {f_belt}", last("belt.force"));
    // terminal voltage of the ideal current source: R·i + k·ω
    assert!(rel(last("motor.voltage"), 1.15 * 3.9 + 0.056 * v_inf * g) < 1e-9);
}

#[test]
fn rigid_belt_force_is_the_constraint_force() {
    // with a rigid belt the belt force comes from the constraint; in steady motion it equals the elastic one
    let el = run_with(
        Scenario::RobotCurrentStep,
        &[("t-end", "25"), ("dt", "0.01"), ("belt.damping", "20")],
    )
    .simulate()
    .unwrap();
    let rg = run_with(
        Scenario::RobotCurrentStep,
        &[("t-end", "25"), ("dt", "0.01"), ("fidelity.belt", "rigid")],
    )
    .simulate()
    .unwrap();
    let a = *el.channel("belt.force").unwrap().last().unwrap();
    let b = *rg.channel("belt.force").unwrap().last().unwrap();
    assert!(rel(b, a) < 1e-7, "{b} vs {a}");
    // and the same for a rigid arm coupling
    let ra = run_with(
        Scenario::RobotCurrentStep,
        &[
            ("t-end", "25"),
            ("dt", "0.01"),
            ("fidelity.arm_coupling", "rigid"),
            ("belt.damping", "20"),
        ],
    )
    .simulate()
    .unwrap();
    let fa = *ra.channel("spring.force").unwrap().last().unwrap();
    assert!(rel(fa, *el.channel("spring.force").unwrap().last().unwrap()) < 1e-7);
}

fn energy_residual(p: &Parameters, f: &Fidelity, seed: u64) -> f64 {
    let model = robot::build(p, f).unwrap();
    let sys = &model.system;
    let n = sys.n();
    let mut s = seed;
    let mut rnd = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut x: Vec<f64> = (0..n)
        .map(|k| {
            let unit = sys.states[k].unit;
            match (unit, sys.states[k].name.ends_with("deflection")) {
                (_, true) => 2e-4 * rnd(),
                ("rad", _) => 50.0 * rnd(),
                ("m", _) => 0.3 * rnd(),
                ("A", _) => 3.0 * rnd(),
                _ => 20.0 * rnd(),
            }
        })
        .collect();
    // keep velocities physically sized
    for b in &sys.bodies {
        x[b.v] *= if b.unit == "kg" { 0.05 } else { 10.0 };
    }
    let u = sys.input(3.0);
    let mut fx = vec![0.0; n];
    sys.rhs(&x, &u, &mut fx);
    let h = 1e-7;
    let xp: Vec<f64> = x.iter().zip(&fx).map(|(a, b)| a + h * b).collect();
    let xm: Vec<f64> = x.iter().zip(&fx).map(|(a, b)| a - h * b).collect();
    let de = (sys.stored_energy(&xp, &u) - sys.stored_energy(&xm, &u)) / (2.0 * h);
    let pin = sys.input_power(&x, &u);
    let pd = sys.dissipated_power(&x, &u);
    (pin - pd - de).abs() / (pin.abs() + pd.abs() + de.abs())
}

#[test]
fn energy_balance_input_power_equals_dissipation_plus_stored_energy_rate() {
    let mut p = Parameters::default();
    p.set(K::BeltDamping, 3.0).unwrap();
    p.set(K::ArmSpringDamping, 40.0).unwrap();
    let robot = Fidelity::default();
    let cases = [
        robot,
        Fidelity {
            spring_law: SpringLawChoice::Nonlinear,
            ..robot
        },
        Fidelity {
            electrical: Electrical::VoltageSource,
            inductance: InductanceModel::Linear,
            ..robot
        },
        Fidelity {
            electrical: Electrical::VoltageSource,
            inductance: InductanceModel::Nonlinear,
            ..robot
        },
        Fidelity {
            electrical: Electrical::CurrentController,
            inductance: InductanceModel::TwoInSeries,
            ..robot
        },
        Fidelity {
            belt: Compliance::Rigid,
            ..robot
        },
        Fidelity {
            arm_coupling: Compliance::Rigid,
            ..robot
        },
        Fidelity {
            electrical: Electrical::VoltageSource,
            inductance: InductanceModel::Linear,
            load: Load::FreeShaft,
            ..robot
        },
        Fidelity {
            electrical: Electrical::VoltageSource,
            inductance: InductanceModel::Linear,
            load: Load::LockedShaft,
            ..robot
        },
    ];
    for (i, f) in cases.iter().enumerate() {
        for seed in 1..6 {
            let r = energy_residual(&p, f, seed * 7 + i as u64);
            assert!(r < 1e-6, "case {i} seed {seed}: residual {r}");
        }
    }
}

fn frictionless() -> Parameters {
    let mut p = Parameters::default();
    for k in [K::MotorFriction, K::BeltSmallDiscFriction, K::BeltLargeDiscFriction, K::ArmFriction] {
        p.set(k, 0.0).unwrap();
    }
    p
}

#[test]
fn two_body_eigenvalues_rigid_belt() {
    let p = frictionless();
    let run = run_with(Scenario::RobotCurrentStep, &[]);
    let mut run = run;
    run.params = p.clone();
    run.fidelity.belt = Compliance::Rigid;
    let an = measbot_sim::analysis::analyse(
        &run,
        measbot_sim::analysis::AnalysisOptions {
            sensitivity: true,
            solver_comparison: false,
            bode_points: 0,
        },
    )
    .unwrap();
    let g = gear(&p);
    let n = p.get(K::ScrewRatio);
    let m_drive = (p.get(K::MotorInertia) + p.get(K::BeltSmallDiscInertia)) * g * g
        + (p.get(K::BeltLargeDiscInertia) + p.get(K::ScrewInertia)) * n * n;
    let m = p.get(K::ArmMass);
    let w = (p.get(K::ArmSpringStiffness) * (1.0 / m_drive + 1.0 / m)).sqrt();
    assert_eq!(an.modes.len(), 1);
    assert!(
        rel(an.modes[0].frequency_hz, w / (2.0 * std::f64::consts::PI)) < 1e-9,
        "{} vs {}",
        an.modes[0].frequency_hz,
        w / std::f64::consts::TAU
    );
    assert!(an.modes[0].damping_ratio.abs() < 1e-9);
    // free two-body oscillation: the momenta cancel (m_drive·v_drive = −m·v_arm), so the kinetic
    // energies split inversely to the masses: the arm carries m_drive/(m_drive + m)
    let arm = an.modes[0].shape.iter().find(|s| s.body == "arm").unwrap();
    assert!(
        (arm.energy_share - m_drive / (m_drive + m)).abs() < 1e-9,
        "{} vs {}",
        arm.energy_share,
        m_drive / (m_drive + m)
    );
    assert!((arm.phase_deg.abs() < 1e-6) && an.modes[0].shape.iter().any(|s| (s.phase_deg.abs() - 180.0).abs() < 1e-6));
    // f ∝ √k: d f/d ln k = f/2
    let s = an.sensitivity.iter().find(|s| s.key == "arm.spring_stiffness").unwrap();
    assert!(rel(s.d_frequency_hz_per_ln_p, an.modes[0].frequency_hz / 2.0) < 1e-6);
}

#[test]
fn two_body_eigenvalues_rigid_arm_coupling() {
    let p = frictionless();
    let mut run = run_with(Scenario::RobotCurrentStep, &[]);
    run.params = p.clone();
    run.fidelity.arm_coupling = Compliance::Rigid;
    let an = measbot_sim::analysis::analyse(
        &run,
        measbot_sim::analysis::AnalysisOptions {
            sensitivity: false,
            solver_comparison: false,
            bode_points: 0,
        },
    )
    .unwrap();
    let (r1, r2, n) = (p.get(K::BeltSmallDiscRadius), p.get(K::BeltLargeDiscRadius), p.get(K::ScrewRatio));
    let ma = (p.get(K::MotorInertia) + p.get(K::BeltSmallDiscInertia)) / (r1 * r1);
    let mb = (p.get(K::BeltLargeDiscInertia) + p.get(K::ScrewInertia)) / (r2 * r2) + p.get(K::ArmMass) / (r2 * n).powi(2);
    let w = (p.get(K::BeltStiffness) * (1.0 / ma + 1.0 / mb)).sqrt();
    assert_eq!(an.modes.len(), 1);
    assert!(rel(an.modes[0].frequency_hz, w / (2.0 * std::f64::consts::PI)) < 1e-9);
}

#[test]
fn elastic_belt_converges_to_the_rigid_one_as_stiffness_grows() {
    let rigid = run_with(
        Scenario::RobotCurrentStep,
        &[("fidelity.belt", "rigid"), ("t-end", "3"), ("dt", "0.01")],
    )
    .simulate()
    .unwrap();
    let mut last = f64::INFINITY;
    for k in ["1e6", "1e8", "1e10"] {
        let el = run_with(Scenario::RobotCurrentStep, &[("belt.stiffness", k), ("t-end", "3"), ("dt", "0.01")])
            .simulate()
            .unwrap();
        let d = rel_diff(&rigid, &el, "arm.position");
        assert!(d < last, "k={k}: {d} not below {last}");
        last = d;
    }
    assert!(last < 1e-5, "{last}");
}

#[test]
fn two_inductors_in_series_equal_one_and_share_one_state() {
    let one = run_with(Scenario::MotorFreeShaft, &[]).simulate().unwrap();
    let two = run_with(Scenario::MotorTwoInductors, &[("motor.inductance_split", "0.3")])
        .simulate()
        .unwrap();
    assert_eq!(one.state_info.len(), two.state_info.len());
    assert!(two.notes.iter().any(|n| n.contains("merged into one current state")));
    for c in ["motor.current", "motor.speed"] {
        assert!(rel_diff(&one, &two, c) < 1e-12, "{c}");
    }
}

#[test]
fn nonlinear_inductor_is_linear_for_small_currents_and_saturates_for_large() {
    for (volts, linear_expected) in [("0.001", true), ("20", false)] {
        let lin = run_with(Scenario::MotorLockedRotor, &[("input.voltage", volts)])
            .simulate()
            .unwrap();
        let nl = run_with(
            Scenario::MotorLockedRotor,
            &[("input.voltage", volts), ("fidelity.inductance", "nonlinear")],
        )
        .simulate()
        .unwrap();
        let d = rel_diff(&lin, &nl, "motor.current");
        if linear_expected {
            assert!(d < 1e-6, "{d}");
        } else {
            assert!(d > 1e-2, "{d}");
        }
    }
}

/// Seed 001, Session 1 exercise 5, relation (1): Φ = k₁·atan(k₂·i) and dΦ/dt = k₃·u_L. With the
/// shaft held the loop is U = R·i + (1/k₃)·dΦ/dt, i.e. dt = L(i)/(U − R·i)·di with
/// L(i) = k₁k₂/(k₃·(1 + (k₂i)²)). By partial fractions, with a = k₂, A = R²/(R² + a²U²),
/// B = A·a²/R, C = B·U/R:
///
///   t(i) = (k₁k₂/k₃)·[−(A/R)·ln(1 − R·i/U) + (B/(2a²))·ln(1 + a²i²) + (C/a)·atan(a·i)].
///
/// At k₃ = 2.5 the simulated current is the inverse of t(i) at every sample (u = k₃·dΦ/dt, the
/// old reading, would make the coil k₃² = 6.25 times slower), and the stored magnetic energy is
/// the work ∫ i·u_L dt = ∫ (U·i − R·i²) dt done on the coil, and ∫ i·(1/k₃)·dΦ/di di.
#[test]
fn nonlinear_inductor_follows_the_seed_relation_at_k3_not_one() {
    let (k1, k2, k3, u) = (3.39e-3, 1.0, 2.5, 6.0);
    let res = run_with(
        Scenario::MotorLockedRotor,
        &[
            ("fidelity.inductance", "nonlinear"),
            ("inductor.k1", "3.39e-3"),
            ("inductor.k2", "1"),
            ("inductor.k3", "2.5"),
            ("input.voltage", "6"),
            ("t-end", "0.03"),
            ("dt", "1e-6"),
        ],
    )
    .simulate()
    .unwrap();
    let r = Parameters::default().get(K::MotorResistance);
    let t_step = 0.01;
    let a = k2;
    let ca = r * r / (r * r + a * a * u * u);
    let cb = ca * a * a / r;
    let cc = cb * u / r;
    let t_of_i =
        |i: f64| k1 * k2 / k3 * (-(ca / r) * (-r * i / u).ln_1p() + cb / (2.0 * a * a) * (a * a * i * i).ln_1p() + cc / a * (a * i).atan());
    // the inductance of the seed's relation, from Φ by differences (not the hand-derived L(i))
    let phi = |i: f64| k1 * (k2 * i).atan();
    let l_of_i = |i: f64| (phi(i + 1e-6) - phi(i - 1e-6)) / 2e-6 / k3;
    // the closed form is the integral it claims to be
    for i in [0.1, 1.0, 3.0, 5.0] {
        let dtdi = (t_of_i(i + 1e-6) - t_of_i(i - 1e-6)) / 2e-6;
        assert!(rel(dtdi, l_of_i(i) / (u - r * i)) < 1e-6, "i = {i}: {dtdi}");
    }
    let i_final = u / r;
    let i_exact = |t: f64| {
        if t <= 0.0 {
            return 0.0;
        }
        let (mut lo, mut hi) = (0.0, i_final);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if t_of_i(mid) < t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let i = res.channel("motor.current").unwrap();
    let mut worst = 0.0f64;
    for (t, v) in res.times.iter().zip(i).step_by(50) {
        worst = worst.max((v - i_exact(t - t_step)).abs());
    }
    assert!(worst < 1e-9 * i_final, "worst current error {worst:e} A");
    // the coil is nonlinear here: 1.5 ms after the step the current is not the linear coil's
    let tau0 = k1 * k2 / k3 / r;
    let k = res.times.iter().position(|&t| t >= t_step + 1.5e-3).unwrap();
    let linear = i_final * (1.0 - (-(res.times[k] - t_step) / tau0).exp());
    assert!(i[k] > 1.1 * linear, "{} vs linear {linear}", i[k]);
    // magnetic energy: the work done on the coil (trapezoid over the samples) …
    let w: f64 = i
        .windows(2)
        .zip(res.times.windows(2))
        .map(|(c, t)| 0.5 * ((u * c[0] - r * c[0] * c[0]) + (u * c[1] - r * c[1] * c[1])) * (t[1] - t[0]))
        .sum();
    let sys = &res.model.system;
    let t_last = *res.times.last().unwrap();
    let stored = sys.stored_energy(res.states.last().unwrap(), &sys.input(t_last));
    assert!(rel(stored, w) < 2e-5, "stored {stored} J vs work {w} J");
    // … and ∫₀^I i·(1/k₃)·dΦ/di di by Simpson's rule, at several currents
    let coil = measbot_sim::elements::Inductor::Nonlinear {
        name: "coil".into(),
        k1,
        k2,
        k3,
    };
    for big_i in [0.5, 2.0, i_final] {
        let n = 2000;
        let h = big_i / n as f64;
        let f = |x: f64| x * l_of_i(x);
        let simpson = h / 3.0 * (f(0.0) + f(big_i) + (1..n).map(|j| if j % 2 == 1 { 4.0 } else { 2.0 } * f(j as f64 * h)).sum::<f64>());
        assert!(
            rel(coil.energy(big_i), simpson) < 1e-8,
            "I = {big_i}: {} vs {simpson}",
            coil.energy(big_i)
        );
        assert!(rel(coil.inductance(big_i), l_of_i(big_i)) < 1e-8);
    }
}

#[test]
fn ideal_current_source_with_inductance_is_refused_with_the_reason() {
    for ind in ["linear", "two-in-series", "nonlinear"] {
        let e = run_with(Scenario::RobotCurrentStep, &[("fidelity.inductance", ind)])
            .simulate()
            .unwrap_err()
            .to_string();
        assert!(e.contains("Preparation 5") && e.contains("infinite voltage"), "{e}");
    }
}

#[test]
fn equilibrium_start_holds_the_arm_still_without_a_step() {
    for law in ["linear", "nonlinear"] {
        let run = run_with(
            Scenario::RobotCurrentStep,
            &[
                ("fidelity.start", "equilibrium"),
                ("input.current", "0"),
                ("fidelity.spring_law", law),
                ("t-end", "2"),
            ],
        );
        let model = run.model().unwrap();
        let p = &run.params;
        let hold = p.get(K::ArmMass) * p.get(K::ArmGravity) / (p.get(K::MotorTorqueConstant) * gear(p));
        assert!(rel(model.holding_input.unwrap(), hold) < 1e-12);
        let res = run.simulate().unwrap();
        let x = res.channel("arm.position").unwrap();
        assert!(
            x.iter().all(|v| v.abs() < 1e-9),
            "arm drifts: {:e}",
            x.iter().fold(0.0f64, |a, v| a.max(v.abs()))
        );
        let f = res.channel("spring.force").unwrap();
        assert!(rel(f[0], p.get(K::ArmMass) * p.get(K::ArmGravity)) < 1e-12);
    }
    let e = run_with(Scenario::MotorFreeShaft, &[("fidelity.start", "equilibrium")])
        .simulate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("fidelity.load=robot"), "{e}");
}

#[test]
fn nonlinear_spring_stiffens_and_its_singularity_is_a_clear_error() {
    let lin = run_with(Scenario::RobotCurrentStep, &[]).simulate().unwrap();
    let nl = run_with(Scenario::RobotNonlinearSpring, &[]).simulate().unwrap();
    let ka = 75e3;
    // the same force needs less deflection: δ = (w/π)·atan(π·F/(w·K)) < F/K
    let f = *nl.channel("spring.force").unwrap().last().unwrap();
    let d_nl = nl.states.last().unwrap()[nl.state_info.iter().position(|s| s.name == "arm.spring.deflection").unwrap()];
    assert!(
        rel(
            d_nl,
            0.0012 / std::f64::consts::PI * (std::f64::consts::PI * f / (0.0012 * ka)).atan()
        ) < 1e-9
    );
    assert!(d_nl < f / ka && d_nl < 0.0006);
    assert!(rel_diff(&lin, &nl, "spring.force") > 1e-3);
    // a state at the singularity is refused by name
    let model = run_with(Scenario::RobotNonlinearSpring, &[]).model().unwrap();
    let mut x = model.x0.clone();
    let k = model.system.state_index("arm.spring.deflection").unwrap();
    x[k] = 0.0006;
    let msg = measbot_sim::solve::Dynamics::domain_error(&model.system, &x).unwrap();
    assert!(msg.contains("arm.spring") && msg.contains("0.6 mm"), "{msg}");
}

#[test]
fn current_controller_tracks_the_reference_and_saturates_at_60_volts() {
    let res = run_with(Scenario::RobotCurrentController, &[]).simulate().unwrap();
    let t = &res.times;
    let i = res.channel("motor.current").unwrap();
    let u = res.channel("motor.voltage").unwrap();
    assert!(u.iter().all(|v| v.abs() <= 60.0 + 1e-9));
    // 2.5 ms = 5 closed-loop time constants after the step: the current has followed the step;
    // afterwards the growing back-EMF (a ramp disturbance) leaves a PI error of about k_τ·α/K_i
    let k = t.iter().position(|&x| x >= 2.0025).unwrap();
    assert!((i[k] - 3.9).abs() < 0.1, "i = {}", i[k]);
    let k = t.iter().position(|&x| x >= 2.02).unwrap();
    assert!((i[k] - 3.9).abs() < 0.15, "i = {}", i[k]);
    assert!((u.last().unwrap() - 60.0).abs() < 1e-9, "saturated at the end");
    assert!(*i.last().unwrap() < 3.8, "back-EMF limits the current once saturated");
}

/// The affine output map of a linear system gives the probes' values to rounding, at states far
/// from where it was probed; a rippled tachometer (not affine) has none.
#[test]
fn affine_outputs_equal_the_probes() {
    for scenario in [Scenario::RobotCurrentStep, Scenario::MotorFreeShaft, Scenario::MotorLockedRotor] {
        let run = Run::new(scenario);
        let res = run.simulate().unwrap();
        let sys = &res.model.system;
        let map = sys.affine_outputs().expect("linear, no ripple");
        let (mut a, mut b) = (vec![0.0; sys.probes.len()], vec![0.0; sys.probes.len()]);
        for k in (0..res.times.len()).step_by(97) {
            let u = sys.input(res.times[k]);
            map.apply(&res.states[k], &u, &mut a);
            sys.outputs(&res.states[k], &u, &mut b);
            for (p, (x, y)) in sys.probes.iter().zip(a.iter().zip(&b)) {
                assert!(
                    (x - y).abs() <= 1e-9 * y.abs().max(1e-6),
                    "{scenario:?} {} at k={k}: {x} vs {y}",
                    p.name
                );
            }
        }
    }
    let mut run = Run::new(Scenario::RobotCurrentStep);
    run.set("fidelity.tacho_ripple", "on").unwrap();
    assert!(run.model().unwrap().system.affine_outputs().is_none());
}
