//! The state space against closed forms: Preparation 1's motor by hand, a mass–spring–damper,
//! the robot's modes, C and D rows of the probes, the physical inputs against the solver's
//! u₁ column, the nonlinear spring at its static equilibrium, and the output formats.

use super::*;
use crate::analysis::{analyse, AnalysisOptions};
use crate::compose::{Network, ProbeKind};
use crate::elements::{ConstantForce, Damper, Domain, Fixed, Mass, Spring, SpringLaw};
use crate::params::{ParamKey as K, Parameters};
use crate::robot::{Compliance, Load};
use crate::scenario::{Run, Scenario};

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300) || (a == 0.0 && b == 0.0)
}

fn assert_entry(ss: &StateSpace, m: &DMatrix<f64>, what: &str, r: usize, c: usize, expected: f64) {
    let got = m[(r, c)];
    assert!(
        close(got, expected, 1e-12) || (expected == 0.0 && got.abs() < 1e-15),
        "{what}[{r},{c}] of {}: {got} ≠ {expected}",
        ss.model
    );
}

fn default_ss(scenario: Scenario) -> StateSpace {
    StateSpace::of_run(&Run::new(scenario), &Selection::default()).expect("state space")
}

/// Preparation 1 with x = (i, ω), u = (u_m, T_load):
/// L·di/dt = u_m − R·i − k_τ·ω,  J·dω/dt = k_τ·i − b·ω − T_load.
#[test]
fn motor_matches_preparation_1_by_hand() {
    let p = Parameters::default();
    let (r, l, k, j, b) = (
        p.get(K::MotorResistance),
        p.get(K::MotorInductance),
        p.get(K::MotorTorqueConstant),
        p.get(K::MotorInertia),
        p.get(K::MotorFriction),
    );
    let ss = default_ss(Scenario::MotorFreeShaft);
    let names: Vec<&str> = ss.inputs.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["u_m", "T_load"]);
    assert_eq!(ss.inputs[0].unit, "V");
    assert_eq!(ss.inputs[1].unit, "N·m");
    assert!(ss.linear && ss.operating_point.is_none());
    let i = ss.state_index("motor.current").expect("current state");
    let w = ss.state_index("motor.w").expect("speed state");
    let phi = ss.state_index("motor.phi").expect("angle state");
    assert_eq!(ss.states[i].unit, "A");
    assert_eq!(ss.states[w].unit, "rad/s");
    let a_hand = [[-r / l, -k / l], [k / j, -b / j]];
    let b_hand = [[1.0 / l, 0.0], [0.0, -1.0 / j]];
    for (row, sr) in [i, w].into_iter().enumerate() {
        for (col, sc) in [i, w].into_iter().enumerate() {
            assert_entry(&ss, &ss.a, "A", sr, sc, a_hand[row][col]);
        }
        for (col, &expected) in b_hand[row].iter().enumerate() {
            assert_entry(&ss, &ss.b, "B", sr, col, expected);
        }
        // nothing depends on the angle
        assert_entry(&ss, &ss.a, "A", sr, phi, 0.0);
    }
    // the angle integrates the speed
    assert_entry(&ss, &ss.a, "A", phi, w, 1.0);
    // the speed probe reads ω, the voltage probe under a voltage source is u_m itself
    let y_w = ss.output_index("motor.speed").expect("speed output");
    assert_entry(&ss, &ss.c, "C", y_w, w, 1.0);
    let y_u = ss.output_index("motor.voltage").expect("voltage output");
    assert_entry(&ss, &ss.d, "D", y_u, 0, 1.0);
    assert!(ss.c.row(y_u).iter().all(|v| v.abs() < 1e-12), "u = u_m does not depend on x");
}

#[test]
fn locked_rotor_keeps_only_the_current_and_t_load_moves_nothing() {
    let p = Parameters::default();
    let (r, l) = (p.get(K::MotorResistance), p.get(K::MotorInductance));
    let ss = default_ss(Scenario::MotorLockedRotor);
    assert_eq!(ss.states.len(), 1);
    assert_entry(&ss, &ss.a, "A", 0, 0, -r / l);
    assert_entry(&ss, &ss.b, "B", 0, 0, 1.0 / l);
    assert_eq!(ss.b[(0, 1)], 0.0);
    assert!(ss.input_descriptions[1].contains("held"), "{}", ss.input_descriptions[1]);
}

/// m·s̈ = −c·s − d·ṡ + F with the states (s, v, δ = s_frame − s = −s) of the composer.
#[test]
fn mass_spring_damper_from_the_network_api() {
    let (m, c, d) = (2.0, 800.0, 4.0);
    let mut net = Network::new();
    net.add("mass1", Mass { mass: m }).unwrap();
    net.add(
        "spring1",
        Spring {
            domain: Domain::Translational,
            law: SpringLaw::Linear { stiffness: c },
            damping: 0.0,
        },
    )
    .unwrap();
    net.add(
        "damper1",
        Damper {
            domain: Domain::Translational,
            damping: d,
        },
    )
    .unwrap();
    net.add(
        "fixed",
        Fixed {
            domain: Domain::Translational,
        },
    )
    .unwrap();
    net.connect("fixed.flange", "spring1.flange_a").unwrap();
    net.connect("spring1.flange_b", "mass1.flange_a").unwrap();
    net.connect("mass1.flange_b", "damper1.flange_a").unwrap();
    net.connect("damper1.flange_b", "fixed.flange").unwrap();
    net.probe("mass1.s", ProbeKind::Position("mass1.flange_a".into())).unwrap();
    net.probe("spring1.f", ProbeKind::Force("spring1".into())).unwrap();
    let sys = net.compose().unwrap();
    // no source and no constant force: no inputs unless one is named
    let none = StateSpace::build("msd", &net, &sys, &vec![0.0; sys.n()], &Selection::default()).unwrap();
    assert!(none.inputs.is_empty() && none.b.ncols() == 0);
    let sel = Selection::from_lists(Some("F@mass1.flange_a"), None);
    let ss = StateSpace::build("msd", &net, &sys, &vec![0.0; sys.n()], &sel).unwrap();
    assert_eq!(ss.inputs[0].unit, "N");
    let s = ss.state_index("mass1.s").unwrap();
    let v = ss.state_index("mass1.v").unwrap();
    let dl = ss.state_index("spring1.deflection").unwrap();
    // ṡ = v, v̇ = (c·δ − d·v + F)/m, δ̇ = −v
    let expect = |r: usize, col: usize, val: f64| assert_entry(&ss, &ss.a, "A", r, col, val);
    expect(s, v, 1.0);
    expect(v, dl, c / m);
    expect(v, v, -d / m);
    expect(v, s, 0.0);
    expect(dl, v, -1.0);
    assert_entry(&ss, &ss.b, "B", v, 0, 1.0 / m);
    assert_entry(&ss, &ss.b, "B", s, 0, 0.0);
    // the spring force probe f = c·δ, the position probe s
    let yf = ss.output_index("spring1.f").unwrap();
    assert_entry(&ss, &ss.c, "C", yf, dl, c);
    let ys = ss.output_index("mass1.s").unwrap();
    assert_entry(&ss, &ss.c, "C", ys, s, 1.0);
    // ω₀ = √(c/m) = 20 rad/s, ζ = d/(2·√(c·m)) = 0.05
    let eig = ss.a.complex_eigenvalues();
    let wn = (c / m).sqrt();
    let zeta = d / (2.0 * (c * m).sqrt());
    assert!(eig
        .iter()
        .any(|l| (l.norm() - wn).abs() < 1e-9 && (-l.re / l.norm() - zeta).abs() < 1e-9));
    // a bad name lists the valid ones
    let err = StateSpace::build("msd", &net, &sys, &vec![0.0; sys.n()], &Selection::from_lists(Some("F_ext"), None))
        .unwrap_err()
        .to_string();
    assert!(err.contains("F_ext") && err.contains("flange port"), "{err}");
    let err = StateSpace::build(
        "msd",
        &net,
        &sys,
        &vec![0.0; sys.n()],
        &Selection::from_lists(None, Some("mass1.v")),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("mass1.v") && err.contains("mass1.s, spring1.f"), "{err}");
}

#[test]
fn robot_inputs_eigenvalues_and_output_rows() {
    let run = Run::new(Scenario::RobotCurrentStep);
    let ss = StateSpace::of_run(&run, &Selection::default()).unwrap();
    let names: Vec<&str> = ss.inputs.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["i", "arm.gravity", "T_load"]);
    assert_eq!(ss.inputs[1].unit, "N");
    assert!(ss.input_descriptions[2].contains("motor.flange_b"));
    // the modes of the analysis panel are eigenvalues of A
    let an = analyse(
        &run,
        AnalysisOptions {
            sensitivity: false,
            solver_comparison: false,
            bode_points: 0,
        },
    )
    .unwrap();
    let eig = ss.a.complex_eigenvalues();
    assert!(!an.modes.is_empty());
    for mode in &an.modes {
        let hit = eig
            .iter()
            .any(|l| (l.re - mode.eigenvalue_re).abs() <= 1e-6 * l.norm() && (l.im - mode.eigenvalue_im).abs() <= 1e-6 * l.norm());
        assert!(hit, "mode {} ± {}j not among {eig:?}", mode.eigenvalue_re, mode.eigenvalue_im);
    }
    // C rows: the arm position is the arm's position state, the motor speed the motor's velocity
    let p = &run.params;
    let m = p.get(K::ArmMass);
    let arm_s = ss.state_index("arm.s").unwrap();
    let y = ss.output_index("arm.position").unwrap();
    for j in 0..ss.states.len() {
        assert_entry(&ss, &ss.c, "C", y, j, if j == arm_s { 1.0 } else { 0.0 });
    }
    // gravity acts on the arm alone: B[arm.v, arm.gravity] = 1/m
    let arm_v = ss.state_index("arm.v").unwrap();
    for r in 0..ss.states.len() {
        assert_entry(&ss, &ss.b, "B", r, 1, if r == arm_v { 1.0 / m } else { 0.0 });
    }
    // D: under the ideal current source u = R·i + k_τ·ω, so ∂u/∂i = R and ∂i_probe/∂i = 1
    let yu = ss.output_index("motor.voltage").unwrap();
    assert_entry(&ss, &ss.d, "D", yu, 0, p.get(K::MotorResistance));
    let motor_w = ss.state_index("motor.w").unwrap();
    assert_entry(&ss, &ss.c, "C", yu, motor_w, p.get(K::MotorTorqueConstant));
    let yi = ss.output_index("motor.current").unwrap();
    assert_entry(&ss, &ss.d, "D", yi, 0, 1.0);
}

/// The solver's u₁ column (every constant force at once) is Σ F_k·column_k of the physical
/// force inputs, in B and in D (with the arm coupling rigid, the spring force is a force through
/// a rigid element, which the forces enter directly).
#[test]
fn force_inputs_add_up_to_the_solvers_unit_column() {
    let mut run = Run::new(Scenario::RobotCurrentStep);
    run.fidelity.arm_coupling = Compliance::Rigid;
    let model = run.model().unwrap();
    let net = crate::robot::network(&run.params, &run.fidelity).unwrap();
    let sys = &model.system;
    let x: Vec<f64> = (0..sys.n()).map(|k| 0.01 * (k as f64 + 1.0)).collect();
    let u = sys.input(10.0);
    let (_, b_solver) = sys.jacobians(&x, &u);
    let forces: Vec<_> = sys
        .external_inputs(&net)
        .unwrap()
        .into_iter()
        .filter(|i| matches!(i.kind, InputKind::ConstantForce { .. }))
        .collect();
    assert_eq!(forces.len(), 1);
    let mut sum_b = vec![0.0; sys.n()];
    let mut sum_d = vec![0.0; sys.probes.len()];
    for f in &forces {
        let value = sys.input_value(f, &u);
        assert_eq!(value, -run.params.get(K::ArmMass) * run.params.get(K::ArmGravity));
        for (s, c) in sum_b.iter_mut().zip(sys.input_column(f, &x, &u).unwrap()) {
            *s += value * c;
        }
        for (s, c) in sum_d.iter_mut().zip(sys.input_output_column(f, &x, &u).unwrap()) {
            *s += value * c;
        }
    }
    for r in 0..sys.n() {
        assert!(
            close(sum_b[r], b_solver[(r, 1)], 1e-12),
            "B row {r}: {} ≠ {}",
            sum_b[r],
            b_solver[(r, 1)]
        );
    }
    // D column of u₁ by the composer's own outputs: y(u₁ = 1) − y(u₁ = 0)
    let (mut y1, mut y0) = (vec![0.0; sys.probes.len()], vec![0.0; sys.probes.len()]);
    let mut u0 = u;
    u0[1] = 0.0;
    sys.outputs(&x, &u, &mut y1);
    sys.outputs(&x, &u0, &mut y0);
    let spring = sys.probes.iter().position(|p| p.name == "spring.force").unwrap();
    assert!(sum_d[spring].abs() > 1.0, "gravity acts through the rigid coupling");
    for k in 0..sys.probes.len() {
        let want = y1[k] - y0[k];
        assert!(
            (sum_d[k] - want).abs() <= 1e-9 * want.abs().max(1.0),
            "D {}: {} ≠ {want}",
            sys.probes[k].name,
            sum_d[k]
        );
    }
}

/// An external torque at a flange acts like a `ConstantTorque` component placed there: the
/// composed model with one of value τ changes ẋ by τ·B_k and y by τ·D_k (here through the
/// rigid belt, whose force the torque enters directly).
#[test]
fn flange_torque_matches_a_constant_torque_component() {
    let mut run = Run::new(Scenario::RobotCurrentStep);
    run.fidelity.belt = Compliance::Rigid;
    run.fidelity.arm_coupling = Compliance::Rigid;
    let model = run.model().unwrap();
    let net = crate::robot::network(&run.params, &run.fidelity).unwrap();
    let sys = &model.system;
    let tau = 0.05;
    let mut net2 = net.clone();
    net2.add(
        "test.torque",
        ConstantForce {
            domain: Domain::Rotational,
            force: tau,
        },
    )
    .unwrap();
    net2.connect("test.torque.flange", "belt.large_disc.flange_a").unwrap();
    let sys2 = net2.compose().unwrap();
    assert_eq!(sys.n(), sys2.n());
    let x: Vec<f64> = (0..sys.n()).map(|k| 0.02 * (k as f64) - 0.01).collect();
    let u = sys.input(10.0);
    let input = sys.external_input(&net, "T@belt.large_disc.flange_a").unwrap();
    assert_eq!(input.unit, "N·m");
    let (mut f1, mut f2) = (vec![0.0; sys.n()], vec![0.0; sys.n()]);
    sys.rhs(&x, &u, &mut f1);
    sys2.rhs(&x, &u, &mut f2);
    let col = sys.input_column(&input, &x, &u).unwrap();
    for r in 0..sys.n() {
        let want = f2[r] - f1[r];
        assert!(
            (tau * col[r] - want).abs() <= 1e-9 * want.abs().max(1e-9),
            "ẋ {r}: {} ≠ {want}",
            tau * col[r]
        );
    }
    let m = sys.probes.len();
    let (mut y1, mut y2) = (vec![0.0; m], vec![0.0; m]);
    sys.outputs(&x, &u, &mut y1);
    sys2.outputs(&x, &u, &mut y2);
    let dcol = sys.input_output_column(&input, &x, &u).unwrap();
    let belt = sys.probes.iter().position(|p| p.name == "belt.force").unwrap();
    assert!((y2[belt] - y1[belt]).abs() > 1e-3, "the torque changes the rigid belt's force");
    for k in 0..m {
        let want = y2[k] - y1[k];
        assert!(
            (tau * dcol[k] - want).abs() <= 1e-9 * want.abs().max(1e-6),
            "y {}: {} ≠ {want}",
            sys.probes[k].name,
            tau * dcol[k]
        );
    }
    // T_load is the same torque with the opposite sign, on the motor shaft
    let t_load = sys.external_input(&net, "T_load").unwrap();
    let t_drive = sys.external_input(&net, "motor.flange_b").unwrap();
    let (a, b) = (
        sys.input_column(&t_load, &x, &u).unwrap(),
        sys.input_column(&t_drive, &x, &u).unwrap(),
    );
    assert!(a.iter().zip(&b).all(|(p, q)| *p == -q) && a.iter().any(|v| *v != 0.0));
}

/// Seed 001 eq. (2), F = (w·K/π)·tan(π·δ/w): held still, the spring carries m·g, so
/// δ₀ = (w/π)·atan(π·m·g/(w·K)) and the arm row of A has the local stiffness K/cos²(π·δ₀/w).
#[test]
fn nonlinear_spring_is_linearised_at_its_static_equilibrium() {
    let run = Run::new(Scenario::RobotNonlinearSpring);
    let ss = StateSpace::of_run(&run, &Selection::default()).unwrap();
    assert!(!ss.linear);
    let op = ss.operating_point.as_ref().expect("linearised");
    assert!(op.why.contains("static equilibrium") && op.why.contains("arm.spring"), "{}", op.why);
    let p = &run.params;
    let (m, g, k) = (p.get(K::ArmMass), p.get(K::ArmGravity), p.get(K::ArmSpringStiffness));
    let w = crate::robot::arm::TANGENT_PERIOD_M;
    let pi = std::f64::consts::PI;
    let d0 = w / pi * (pi * m * g / (w * k)).atan();
    let dl = ss.state_index("arm.spring.deflection").unwrap();
    assert!(close(op.states[dl], d0, 1e-9), "δ₀ = {} ≠ {d0}", op.states[dl]);
    let arm_v = ss.state_index("arm.v").unwrap();
    let k_local = k / (pi * d0 / w).cos().powi(2);
    assert!(
        close(ss.a[(arm_v, dl)], k_local / m, 1e-9),
        "{} ≠ {}",
        ss.a[(arm_v, dl)],
        k_local / m
    );
    assert!(k_local > 1.0001 * k, "the tangent spring is stiffer there than its linear part");
    // the operating input of gravity is its force, of T_load zero
    let g_in = ss.input_index("arm.gravity").unwrap();
    assert_eq!(op.inputs[g_in], -m * g);
    assert_eq!(op.inputs[ss.input_index("T_load").unwrap()], 0.0);
}

#[test]
fn pi_controller_and_nonlinear_inductor_say_where_they_were_linearised() {
    let ss = default_ss(Scenario::RobotCurrentController);
    assert_eq!(ss.inputs[0].name, "i_ref");
    let op = ss.operating_point.as_ref().unwrap();
    assert!(op.why.contains("saturation") && op.why.contains("static equilibrium"), "{}", op.why);
    let mut run = Run::new(Scenario::MotorNonlinearInductor);
    run.fidelity.load = Load::LockedShaft;
    let ss = StateSpace::of_run(&run, &Selection::default()).unwrap();
    let op = ss.operating_point.as_ref().unwrap();
    assert!(op.why.contains("initial state") && op.why.contains("u_m ="), "{}", op.why);
    // L(0) = k₁·k₂/k₃ at the initial state i = 0: B = 1/L(0)
    let p = &run.params;
    let l0 = p.get(K::InductorK1) * p.get(K::InductorK2) / p.get(K::InductorK3);
    assert!(close(ss.b[(0, 0)], 1.0 / l0, 1e-12));
    assert!(close(ss.a[(0, 0)], -p.get(K::MotorResistance) / l0, 1e-12));
}

#[test]
fn bad_names_are_errors_naming_them_and_the_valid_ones() {
    let run = Run::new(Scenario::MotorFreeShaft);
    let err = StateSpace::of_run(&run, &Selection::from_lists(Some("u_m,T_lode"), None))
        .unwrap_err()
        .to_string();
    assert!(err.contains("T_lode") && err.contains("u_m, T_load"), "{err}");
    let err = StateSpace::of_run(&run, &Selection::from_lists(Some("u_m,u_m"), None))
        .unwrap_err()
        .to_string();
    assert!(err.contains("twice"), "{err}");
    let err = StateSpace::of_run(&run, &Selection::from_lists(Some("F@motor.flange_b"), None))
        .unwrap_err()
        .to_string();
    assert!(err.contains("T@motor.flange_b"), "{err}");
    let err = StateSpace::of_run(&run, &Selection::from_lists(None, Some("arm.position")))
        .unwrap_err()
        .to_string();
    assert!(err.contains("arm.position") && err.contains("motor.speed"), "{err}");
}

#[test]
fn text_json_and_matlab_carry_names_units_and_the_numbers() {
    let run = Run::new(Scenario::MotorFreeShaft);
    let ss = StateSpace::of_run(&run, &Selection::from_lists(None, Some("motor.speed,motor.current"))).unwrap();
    let text = ss.to_text();
    for needle in [
        "u_m [V]",
        "T_load [N·m]",
        "motor.w [rad/s]",
        "dmotor.current/dt [A/s]",
        "motor.speed [rad/s]",
    ] {
        assert!(text.contains(needle), "{needle} missing in\n{text}");
    }
    assert!(text.contains(&entry_text(ss.a[(0, 0)])), "{text}");
    let json: serde_json::Value = serde_json::from_str(&ss.to_json().unwrap()).unwrap();
    assert_eq!(json["inputs"][1]["name"], "T_load");
    assert_eq!(json["a"][0][0].as_f64().unwrap(), ss.a[(0, 0)]);
    assert_eq!(json["d"].as_array().unwrap().len(), 2);
    // MATLAB: read A back from its literal
    let mat = ss.to_matlab();
    assert!(
        mat.contains("sys = ss(A, B, C, D);") && mat.contains("sys.InputName = {'u_m'; 'T_load'};"),
        "{mat}"
    );
    let a_lit = mat.split("A = [").nth(1).unwrap().split("];").next().unwrap();
    let rows: Vec<Vec<f64>> = a_lit
        .split(';')
        .map(|r| r.replace("...", "").split(',').map(|v| v.trim().parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), ss.states.len());
    for (r, row) in rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            assert_eq!(*v, ss.a[(r, c)], "A[{r},{c}] reads back exactly");
        }
    }
}

/// The NumPy text runs in Python and gives back the same matrices (skipped, with a note, where
/// python3 with numpy is missing).
#[test]
fn numpy_output_runs_in_python() {
    let ss = default_ss(Scenario::RobotNonlinearSpring);
    let code = ss.to_numpy();
    // the largest entry of A, so that the round trip checks a real number
    let (r, c) = (0..ss.states.len())
        .flat_map(|r| (0..ss.states.len()).map(move |c| (r, c)))
        .max_by(|p, q| ss.a[*p].abs().total_cmp(&ss.a[*q].abs()))
        .unwrap();
    let check = format!(
        "{code}\nassert A.shape == ({n}, {n}) and B.shape == ({n}, {m}) and C.shape == ({p}, {n}) and D.shape == ({p}, {m})\n\
         assert input_names == {inputs:?}\nassert x0.shape == ({n},)\n\
         print(repr(float(A[{r}, {c}])))\n",
        n = ss.states.len(),
        m = ss.inputs.len(),
        p = ss.outputs.len(),
        inputs = ss.inputs.iter().map(|v| v.name.clone()).collect::<Vec<_>>(),
    );
    let out = match std::process::Command::new("python3").arg("-c").arg(&check).output() {
        Ok(o) => o,
        Err(e) => {
            println!("note: python3 not available ({e}); the NumPy output was not run");
            return;
        }
    };
    let stderr = String::from_utf8_lossy(&out.stderr);
    if stderr.contains("No module named 'numpy'") {
        println!("note: numpy not installed; the NumPy output was not run");
        return;
    }
    assert!(out.status.success(), "python failed: {stderr}\n{code}");
    let printed: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
    assert_eq!(printed, ss.a[(r, c)], "A[{r},{c}] survives the round trip exactly");
}

/// Preparation 2's motor drawn from blocks (Modelica.Blocks: Step, Add3, Gain, Integrator):
/// the same A as Preparation 1 over the integrators' outputs (i, ω), and the Step block's unit
/// step as the input, B = (height/L, 0).
#[test]
fn block_diagram_motor_has_preparation_1_a_and_the_step_as_input() {
    let (r, l, k, j, b, height) = (1.9, 0.0031, 0.0487, 5.2e-5, 1.8e-5, 10.0);
    let src = format!(
        r#"model BlockMotor
  Modelica.Blocks.Sources.Step um(height = {height}, startTime = 0.01);
  Modelica.Blocks.Math.Add3 uL(k1 = 1, k2 = -1, k3 = -1);
  Modelica.Blocks.Math.Gain invL(k = 1/{l});
  Modelica.Blocks.Continuous.Integrator i;
  Modelica.Blocks.Math.Gain Ri(k = {r});
  Modelica.Blocks.Math.Gain emf(k = {k});
  Modelica.Blocks.Math.Gain torque(k = {k});
  Modelica.Blocks.Math.Add net(k1 = 1, k2 = -1);
  Modelica.Blocks.Math.Gain invJ(k = 1/{j});
  Modelica.Blocks.Continuous.Integrator w;
  Modelica.Blocks.Math.Gain friction(k = {b});
equation
  connect(um.y, uL.u1);
  connect(Ri.y, uL.u2);
  connect(emf.y, uL.u3);
  connect(uL.y, invL.u);
  connect(invL.y, i.u);
  connect(i.y, Ri.u);
  connect(w.y, emf.u);
  connect(i.y, torque.u);
  connect(torque.y, net.u1);
  connect(friction.y, net.u2);
  connect(net.y, invJ.u);
  connect(invJ.y, w.u);
  connect(w.y, friction.u);
end BlockMotor;
"#
    );
    let model = crate::modelica::import(&src, None).unwrap();
    let ss = StateSpace::of_imported(&model, &Selection::default()).unwrap();
    assert!(ss.linear);
    let names: Vec<&str> = ss.inputs.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["um"], "the Step block's output is the input u_m");
    let (si, sw) = (ss.state_index("i.y").unwrap(), ss.state_index("w.y").unwrap());
    assert_eq!(ss.states[si].unit, "1", "a block's signal is a plain number");
    let a_hand = [[-r / l, -k / l], [k / j, -b / j]];
    for (row, sr) in [si, sw].into_iter().enumerate() {
        for (col, sc) in [si, sw].into_iter().enumerate() {
            assert!(close(ss.a[(sr, sc)], a_hand[row][col], 1e-12), "A[{sr},{sc}] = {}", ss.a[(sr, sc)]);
        }
    }
    assert!(close(ss.b[(si, 0)], 1.0 / l, 1e-12), "B = {}", ss.b[(si, 0)]);
    assert_eq!(ss.b[(sw, 0)], 0.0);
    // the unit step stays selectable: its column is the height times u_m's
    let step = StateSpace::of_imported(&model, &Selection::from_lists(Some("step"), None)).unwrap();
    assert!(close(step.b[(si, 0)], height / l, 1e-12), "B = {}", step.b[(si, 0)]);
}
