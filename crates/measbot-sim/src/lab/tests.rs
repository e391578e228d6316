//! The guide's checks against values derived here independently: closed forms from the data-sheet
//! numbers typed from the lab texts, a hand-built mass–spring chain for the robot's modes, a power
//! balance for the arm's speed; the verdict logic; every setup resolving.

use super::*;
use nalgebra::{DMatrix, SymmetricEigen};
use std::f64::consts::PI;
use std::sync::OnceLock;

fn guide() -> &'static Guide {
    static G: OnceLock<Guide> = OnceLock::new();
    G.get_or_init(|| Guide::new().expect("the guide builds"))
}

fn check(id: &str) -> &'static NumericCheck {
    guide().checks().find(|c| c.id == id).unwrap_or_else(|| panic!("no check {id}"))
}

fn assert_rel(id: &str, independent: f64, rel: f64) {
    let c = check(id);
    let e = (c.expected - independent).abs() / independent.abs();
    assert!(
        e <= rel,
        "{id}: measbot {} vs independent {independent} ({:.2e} > {rel:.0e})",
        c.expected,
        e
    );
    // and the independent value passes the check itself when inside its tolerance
    if let Tolerance::Relative(t) = c.tolerance {
        if e < t {
            assert!(c.check(&format!("{independent:e}")).is_accepted(), "{id}");
        }
    }
}

// the data sheet's numbers, typed from seed 000 (Figure A.3, sections 1.2.3–1.2.5)
const R: f64 = 1.15;
const R_ARMATURE: f64 = 0.8;
const L: f64 = 3.39e-3;
const K_TAU: f64 = 0.056;
const J_M: f64 = 3.88e-5;
const B_M: f64 = 3.0e-5; // measbot's reading of the torque–speed diagram (an estimate)
const RHO: f64 = 2.7e3;
const B_1: f64 = 2e-5;
const B_2: f64 = 5e-5;
const M: f64 = 5.5;
const B_A: f64 = 25.0;
const K_A: f64 = 75e3;
const G: f64 = 9.81;
const I_STEP: f64 = 3.9;

fn j1() -> f64 {
    // m = ρ·π·r²·h, J = ½·m·r²
    let (r, h) = (0.010, 0.010);
    0.5 * (RHO * PI * r * r * h) * r * r
}
fn j2() -> f64 {
    let (r, h) = (0.040, 0.015);
    0.5 * (RHO * PI * r * r * h) * r * r
}
fn k_belt() -> f64 {
    200.0 / (0.004 * 0.750)
}
fn n_screw() -> f64 {
    2.0 * PI / 0.0254
}
fn j_screw() -> f64 {
    // 5.2e-5 oz·in·s² per inch; 16 oz = 0.45359 kp, 1 kp = 9.81 N; 1 m of screw
    let oz_in_newton_metre = 0.45359 / 16.0 * 9.81 * 0.0254;
    5.2e-5 * oz_in_newton_metre * (1.0 / 0.0254)
}

/// The arm's steady speed under the 3.9 A step by a power balance: the motor's power k_τ·i·ω_m
/// goes into the frictions and lifting the arm, with ω_m = 4·n_s·v and ω_2 = n_s·v.
fn arm_speed() -> f64 {
    let n = n_screw();
    let w_m = 4.0 * n; // motor rad per arm metre
    (K_TAU * I_STEP * w_m - M * G) / ((B_M + B_1) * w_m * w_m + B_2 * n * n + B_A)
}

/// The robot as a 3-degree-of-freedom chain (motor angle, large-disc angle, arm position):
/// mass matrix, stiffness matrix, damping matrix; the current source adds no stiffness.
fn chain(extra_motor_damping: f64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (r1, r2, n) = (0.010, 0.040, n_screw());
    let mass = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![J_M + j1(), j2() + j_screw(), M]));
    // belt: ½·k_b·(r1·θm − r2·θ2)²; arm spring: ½·k_a·(θ2/n − x)²
    let gb = [r1, -r2, 0.0];
    let ga = [0.0, 1.0 / n, -1.0];
    let mut k = DMatrix::zeros(3, 3);
    for i in 0..3 {
        for j in 0..3 {
            k[(i, j)] = k_belt() * gb[i] * gb[j] + K_A * ga[i] * ga[j];
        }
    }
    let c = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![B_M + B_1 + extra_motor_damping, B_2, B_A]));
    (mass, k, c)
}

/// Undamped natural frequencies [rad/s] with their mode shapes, and each mode's damping ratio
/// by light-damping perturbation ζ = φᵀCφ/(2ω·φᵀMφ).
fn chain_modes(extra_motor_damping: f64) -> Vec<(f64, f64, f64)> {
    let (m, k, c) = chain(extra_motor_damping);
    let m_half_inv = DMatrix::from_diagonal(&m.diagonal().map(|x| 1.0 / x.sqrt()));
    let eig = SymmetricEigen::new(&m_half_inv * &k * &m_half_inv);
    let mut out = Vec::new();
    for j in 0..3 {
        let w2 = eig.eigenvalues[j];
        if w2 < 1e-6 {
            continue; // the rigid-body mode
        }
        let phi = &m_half_inv * eig.eigenvectors.column(j);
        let w = w2.sqrt();
        let zeta = (phi.transpose() * &c * &phi)[(0, 0)] / (2.0 * w * (phi.transpose() * &m * &phi)[(0, 0)]);
        // share of the arm in the mode's kinetic energy
        let energy: Vec<f64> = (0..3).map(|i| m[(i, i)] * phi[i] * phi[i]).collect();
        let arm = energy[2] / energy.iter().sum::<f64>();
        out.push((w, zeta, arm));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

#[test]
fn motor_constants_and_time_constants() {
    assert_rel("prep1.a11", -R / L, 1e-12);
    assert!(check("prep1.a11").check("-339 1/s").is_accepted() && !check("prep1.a11").check("339").is_accepted());
    assert_rel("prep4.resistance", R, 1e-12);
    assert_rel("prep4.inductance", L, 1e-12);
    assert_rel("prep4.torque_constant", K_TAU, 1e-12);
    assert_rel("prep4.inertia", J_M, 1e-12);
    let b = check("prep4.friction");
    assert!(b.check("3e-5").is_accepted() && b.check("5.5e-5 Nms/rad").is_accepted());
    assert!(!b.check("3e-3").is_accepted(), "a reading 100× off is refused");
    // τe: with the shaft held the current is first order, τe = L/R
    assert_rel("task1.tau_e", L / R, 2e-3);
    // τm: the speed's 63 % time of the second-order motor, from its two real poles
    // (L·s + R)(J·s + b) + k² = 0 and ω(t) ∝ 1 + (p2·e^(p1·t) − p1·e^(p2·t))/(p1 − p2)
    let (a2, a1, a0) = (L * J_M, L * B_M + R * J_M, R * B_M + K_TAU * K_TAU);
    let disc = (a1 * a1 - 4.0 * a2 * a0).sqrt();
    let (p1, p2) = ((-a1 + disc) / (2.0 * a2), (-a1 - disc) / (2.0 * a2));
    let step = |t: f64| 1.0 + (p2 * (p1 * t).exp() - p1 * (p2 * t).exp()) / (p1 - p2);
    let target = 1.0 - (-1.0f64).exp();
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if step(mid) < target {
            lo = mid
        } else {
            hi = mid
        }
    }
    assert_rel("task1.tau_m", lo, 1e-4);
    // the data sheet's 10.2 ms is refused with a message: it is the J·R_I/k² reading
    let tm = check("task1.tau_m");
    assert!(!tm.check("10.2 ms").is_accepted());
    assert!((J_M * R_ARMATURE / (K_TAU * K_TAU) - 9.9e-3).abs() < 1e-4);
}

#[test]
fn belt_screw_and_arm_constants() {
    assert_rel("prep6.small_disc_inertia", j1(), 1e-9);
    assert_rel("prep6.large_disc_inertia", j2(), 1e-9);
    assert_rel("prep6.small_ratio", 100.0, 1e-12);
    assert_rel("prep6.large_ratio", 25.0, 1e-12);
    assert_rel("prep6.belt_stiffness", 66_666.666_7, 1e-9);
    assert_rel("prep7.ratio", 247.3695, 1e-6);
    assert_rel("prep7.inertia", j_screw(), 1e-9);
    assert!((j_screw() - 1.4462e-5).abs() < 1e-8, "{}", j_screw());
    assert_rel("prep8.mass", M, 0.0);
    assert_rel("prep8.friction", B_A, 0.0);
    assert_rel("prep8.spring", K_A, 0.0);
    assert_rel("prep8.weight", M * G, 1e-12);
}

#[test]
fn the_robots_numbers_against_a_hand_built_chain() {
    // Task 8: the arm's final speed, by the power balance (the run ends 8 s after the step,
    // 11 time constants of the slow pole)
    assert_rel("task8.arm_speed", arm_speed(), 2e-3);
    // Task 8 and 11: the arm mode's frequency and damping from the 3-DOF chain
    let modes = chain_modes(0.0);
    assert_eq!(modes.len(), 2);
    let (w_arm, z_arm, share) = modes[0];
    assert_rel("task8.frequency", w_arm / (2.0 * PI), 5e-3);
    assert_rel("task11.frequency", w_arm / (2.0 * PI), 5e-3);
    assert_rel("task11.damping", z_arm, 0.02);
    let f = &guide().facts;
    let dom = why::dominant(&f.robot).expect("a dominant mode");
    assert!((why::arm_share(dom) - share).abs() < 0.01, "{} vs {share}", why::arm_share(dom));
    assert!((0.85..0.95).contains(&share), "the arm carries ~90 % of the mode's energy: {share}");
    // the voltage drive: the back-EMF adds k²/R on the motor shaft
    let (_, z_volt, _) = chain_modes(K_TAU * K_TAU / R)[0];
    let zv = why::dominant(&f.voltage_drive).expect("mode").damping_ratio;
    assert!((zv - z_volt).abs() / z_volt < 0.05, "voltage drive ζ {zv} vs {z_volt}");
    let texts: String = why::task11(f).iter().map(|w| w.text.clone()).collect();
    assert!(
        texts.contains(&format!("{:.4}", dom.damping_ratio)) && texts.contains(&format!("{zv:.4}")),
        "{texts}"
    );
    // Task 10: fastest |λ| (the belt mode, lightly damped: |λ| ≈ ω) over the slowest (the whole
    // robot as one body: −B_total/M_total in arm coordinates)
    let (w_belt, _, _) = modes[1];
    let n = n_screw();
    let m_total = M + (J_M + j1()) * (4.0 * n).powi(2) + (j2() + j_screw()) * n * n;
    let b_total = B_A + (B_M + B_1) * (4.0 * n).powi(2) + B_2 * n * n;
    assert_rel("task10.stiffness", w_belt / (b_total / m_total), 5e-3);
}

#[test]
fn the_springs_and_the_coils_numbers() {
    let v = arm_speed();
    let force = M * G + B_A * v; // the spring carries the weight and the arm's friction
    let w = 0.0012;
    assert_rel("s2ex6b.linear_deflection", force / K_A, 3e-3);
    assert_rel("s2ex6b.tan_deflection", w / PI * (force * PI / (w * K_A)).atan(), 3e-3);
    assert_rel("s2ex6a.singularity", 0.6e-3, 1e-12);
    // L(i) = k1·k2/(1 + (k2·i)²) is 10 % down at k2·i = 1/3: u = R/3 with k2 = 1 A⁻¹
    assert_rel("s1ex5.voltage", R / 3.0, 1e-9);
    assert_rel("s1ex4.current_states", 1.0, 0.0);
    assert_rel("s1ex3.states", 3.0, 0.0);
}

#[test]
fn verdicts_inside_and_outside_the_tolerance_with_units() {
    let c = NumericCheck {
        id: "t",
        quantity: "electrical time constant τe",
        unit: "s",
        expected: 2.9478e-3,
        tolerance: Tolerance::Relative(0.03),
        derivation: String::new(),
    };
    assert_eq!(c.check("  "), Verdict::Empty);
    assert!(c.check("2.95e-3").is_accepted());
    assert!(c.check("2,95 ms").is_accepted(), "decimal comma and milliseconds");
    assert!(c.check("2950 µs").is_accepted() && c.check("2950 us").is_accepted());
    // 3 % of 2.9478 ms is 0.0884 ms: 3.03 ms is inside, 3.04 ms outside
    assert!(c.check("3.03 ms").is_accepted());
    assert!(matches!(c.check("3.04 ms"), Verdict::Rejected { .. }));
    assert!(
        matches!(c.check("2.95"), Verdict::Rejected { .. }),
        "2.95 s is a thousand times too long"
    );
    match c.check("2.95 kg") {
        Verdict::Unreadable(m) => assert!(m.contains("'kg'") && m.contains(" s "), "{m}"),
        v => panic!("{v:?}"),
    }
    match c.check("fast") {
        Verdict::Unreadable(m) => assert!(m.contains("τe") && m.contains("'fast'"), "{m}"),
        v => panic!("{v:?}"),
    }
    assert!(matches!(c.check("inf"), Verdict::Unreadable(_)));
    let v = c.check("3.2 ms");
    assert!(c.verdict_text(&v).contains("+8.6 %"), "{}", c.verdict_text(&v));
    let k = check("prep8.spring");
    for typed in ["75000", "75 kN/m", "75 N/mm", "75e3 N/m", "75 000 N·m⁻¹"] {
        let verdict = k.check(typed);
        if typed.contains('⁻') {
            assert!(matches!(verdict, Verdict::Unreadable(_)), "{typed}: {verdict:?}");
        } else {
            assert!(verdict.is_accepted(), "{typed}: {verdict:?}");
        }
    }
    let j = check("prep6.large_disc_inertia");
    assert!(j.check("1.6286e-4 kg·m²").is_accepted() && j.check("1.6286e-4 kg m^2").is_accepted());
    let zeta = check("task11.damping");
    assert!(zeta.check("0.0167").is_accepted(), "the log-decrement reading passes");
    assert!(!zeta.check("0.04").is_accepted(), "the voltage drive's ζ does not");
}

#[test]
fn both_editions_in_the_labs_order_with_unique_keys() {
    let g = guide();
    let mut ids = std::collections::BTreeSet::new();
    for s in &g.steps {
        assert!(ids.insert(s.id), "step id {} twice", s.id);
        for c in &s.checks {
            assert!(ids.insert(c.id), "check id {} twice", c.id);
            assert!(c.expected.is_finite() && !c.derivation.is_empty(), "{}", c.id);
        }
        assert!(!s.question.is_empty() && !s.in_measbot.is_empty());
    }
    let position = |label: &str| {
        g.steps
            .iter()
            .position(|s| s.number.split(" · ").any(|n| n == label))
            .unwrap_or_else(|| panic!("no step numbered {label}"))
    };
    let mut last = 0;
    for k in 1..=9 {
        let p = position(&format!("Preparation {k}"));
        assert!(k == 1 || p > last, "Preparation {k} out of order");
        last = p;
    }
    let mut last = 0;
    for k in 1..=12 {
        let p = position(&format!("Task {k}"));
        assert!(k == 1 || p > last, "Task {k} out of order");
        last = p;
    }
    for label in [
        "001 S1 Prep. 1",
        "001 S1 Prep. 2",
        "001 S1 Prep. 3",
        "001 S1 Prep. 4",
        "001 S1 Prep. 5",
        "001 S1 Ex. 1",
        "001 S1 Ex. 2",
        "001 S1 Ex. 3",
        "001 S1 Ex. 4",
        "001 S1 Ex. 5",
        "001 S1 Ex. 6",
        "001 S2 Prep. 1",
        "001 S2 Prep. 2",
        "001 S2 Prep. 3",
        "001 S2 Ex. 1",
        "001 S2 Ex. 2",
        "001 S2 Ex. 3–4",
        "001 S2 Ex. 5a",
        "001 S2 Ex. 5b",
        "001 S2 Ex. 6a",
        "001 S2 Ex. 6b",
    ] {
        position(label);
    }
    // where the editions ask the same thing, one step names both
    assert_eq!(g.steps[position("Task 11")].number, "Task 11 · 001 S2 Ex. 5a");
}

#[test]
fn every_setup_resolves() {
    let g = guide();
    let mut setups: Vec<Setup> = g.steps.iter().map(|s| s.setup).collect();
    setups.extend(g.steps.iter().flat_map(|s| s.why.iter().filter_map(|w| w.show)));
    for s in setups {
        let run = s.run().unwrap_or_else(|e| panic!("{}: {e}", s.label()));
        run.simulate().unwrap_or_else(|e| panic!("{}: {e}", s.label()));
        if s.target == Target::Workbench {
            let doc = s.document().unwrap_or_else(|e| panic!("{}: {e}", s.label()));
            let checked = doc.check();
            assert!(checked.model.is_some(), "{}: the diagram does not import", s.label());
        }
        if s.target == Target::BondGraph {
            crate::robot::network(&run.params, &run.fidelity)
                .and_then(|net| crate::analysis::bond_graph::BondGraph::from_network(&net))
                .unwrap_or_else(|e| panic!("{}: {e}", s.label()));
        }
    }
}

#[test]
fn task10_levels_show_the_cost_of_the_fast_belt() {
    let levels = why::task10_levels().expect("levels");
    assert_eq!(levels.len(), 4);
    let states: Vec<usize> = levels.iter().map(|l| l.explicit.states).collect();
    assert!(states.windows(2).all(|w| w[0] <= w[1]), "{states:?}");
    let rhs = |k: usize| levels[k].explicit.solver.rhs_evaluations as f64;
    // the belt multiplies the explicit solver's work by more than the states
    assert!(rhs(2) / rhs(1) > states[2] as f64 / states[1] as f64, "{} {}", rhs(2), rhs(1));
    let text: String = why::task10(&levels, &guide().facts).iter().map(|w| w.text.clone()).collect();
    assert!(text.contains("slow dynamics first") && text.contains("stiffness"), "{text}");
    // the belt's cost is accuracy on its barely damped mode, not stability: the step counts of
    // the Task 7 model as computed, and BDF (no stability limit) taking more steps than Tsit45
    let (bdf, tsit) = (levels[2].implicit.solver.steps, levels[2].explicit.solver.steps);
    assert!(bdf >= tsit, "BDF {bdf} steps, Tsit45 {tsit}");
    assert!(text.contains(&format!("takes {bdf} steps against Tsit45's {tsit}")), "{text}");
    assert!(text.contains("It is accuracy") && text.contains("It is not stability"), "{text}");
    assert!(!text.contains("for stability"), "{text}");
    // the belt mode's frequency as the text states it, against the hand-built chain's
    let (w_belt, z_belt, _) = chain_modes(0.0)[1];
    let after = text.split("the belt adds a mode at ").nth(1).expect("the belt mode named");
    let hz: f64 = after.split(' ').next().unwrap().parse().unwrap();
    assert!((hz - w_belt / (2.0 * PI)).abs() < 0.1, "{hz} Hz vs {}", w_belt / (2.0 * PI));
    assert!(z_belt < 1e-3, "almost undamped: ζ = {z_belt}");
    let periods = levels[2].t_end_s * w_belt / (2.0 * PI);
    let per_period: f64 = text
        .split("Tsit45 takes ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .expect("steps per period");
    assert!(
        (per_period - tsit as f64 / periods).abs() < 0.1,
        "{per_period} vs {}",
        tsit as f64 / periods
    );
}

#[test]
fn task9_and_task12_quote_the_runs_limits() {
    let f = &guide().facts;
    let t9: Vec<String> = why::task9(f).into_iter().map(|w| w.text).collect();
    let voltage = why::limit(&f.robot, "motor.voltage").expect("voltage check");
    assert!(voltage.exceeded && t9[0].contains(&fmt(voltage.extreme_value)), "{}", t9[0]);
    assert!(t9.iter().any(|t| t.contains("0.076") && t.contains("0.254")), "backlash in mm");
    // the data-sheet numbers through params: 5.8 V/krpm = 5.8/(1000·2π/60) V·s/rad; copper at
    // 155 °C from 25 °C with MSL's alpha20Copper = 3.92e-3 1/K converted to 25 °C
    let k_u = 5.8 / (1000.0 * 2.0 * PI / 60.0);
    assert!(t9.iter().any(|t| t.contains(&format!("5.8 V/krpm = {k_u:.5} V·s/rad"))), "{t9:?}");
    let alpha25 = 3.92e-3 / (1.0 + 3.92e-3 * 5.0);
    let r_hot = R * (1.0 + alpha25 * 130.0);
    assert!(
        t9.iter().any(|t| t.contains(&format!("155 °C R would be about {r_hot:.2} Ω"))),
        "{t9:?}"
    );
    let mut run = Run::new(Scenario::RobotCurrentStep);
    run.set("arm.friction", "100").unwrap();
    let res = run.simulate().unwrap();
    let a = crate::analysis::analyse_result(&run, &res, crate::analysis::AnalysisOptions::default()).unwrap();
    let t12: Vec<String> = why::task12(f, Some((&run, &a))).into_iter().map(|w| w.text).collect();
    let last = t12.last().unwrap();
    assert!(last.contains("arm.friction=100") && last.contains("motor.speed"), "{last}");
    assert!(t12[0].contains("arm.spring_damping"), "the strongest lever first: {}", t12[0]);
}

fn fmt(v: f64) -> String {
    crate::params::fmt_num(v)
}

#[test]
fn answers_round_trip_into_the_report() {
    let mut a = Answers::default();
    a.text.insert("task11".into(), "the arm on its spring".into());
    a.numbers.insert("task1.tau_e".into(), "2.95 ms".into());
    a.numbers.insert("task1.tau_m".into(), "10.2 ms".into());
    let back = Answers::from_json(&a.to_json()).unwrap();
    assert_eq!(back, a);
    assert!(Answers::from_json("not json").unwrap_err().contains("lab answers"));
    let report = guide().report(&back);
    let t1 = report.iter().find(|s| s.number.starts_with("Task 1 ")).unwrap();
    assert!(t1.checks[0].accepted && !t1.checks[1].accepted);
    assert!((t1.checks[0].student_value.unwrap() - 2.95e-3).abs() < 1e-15);
    // measbot's value only for the accepted number, its answer not asked for
    assert!(t1.checks[0].measbot_shown && !t1.checks[1].measbot_shown);
    assert_eq!(t1.measbot_answer, None);
    let t11 = report.iter().find(|s| s.number.starts_with("Task 11")).unwrap();
    assert_eq!(t11.answer, "the arm on its spring");
    assert_eq!(t11.checks[0].verdict, "not answered");
    assert_eq!(report.len(), 2, "only the steps worked on");
    // measbot's answer asked for on a step otherwise untouched: it is in, marked as shown
    let mut asked = back.clone();
    asked.measbot_shown.insert("prep1".into());
    let asked = Answers::from_json(&asked.to_json()).unwrap();
    let report = guide().report(&asked);
    let p1 = report.iter().find(|s| s.number == "Preparation 1").unwrap();
    assert!(p1.measbot_answer.as_ref().is_some_and(|w| w[0].contains("di/dt")), "{p1:?}");
    assert!(p1.checks[0].measbot_shown);
    // the b_m computed from two points of the diagram goes in as the student's own work
    let mut line = Answers::default();
    for (id, v) in FRICTION_LINE_IDS.iter().zip(["0.2184 N·m", "205.8 mN·m", "420 rad/s"]) {
        line.numbers.insert(id.to_string(), v.into());
    }
    let report = guide().report(&line);
    assert_eq!(report.len(), 1);
    assert!(report[0].notes[0].contains("= 3e-5 N·m·s/rad (inside"), "{:?}", report[0].notes);
}

#[test]
fn the_static_laws_from_the_elements() {
    let p = crate::params::Parameters::default();
    let s = laws::spring_curves(&p, 1.5, 601, 400.0);
    assert_eq!(
        s.singularities_mm,
        vec![-0.6, 0.6],
        "the tan's period is 1.2 mm: singular at ±0.6 mm"
    );
    assert!((s.period_mm - 1.2).abs() < 1e-12);
    assert_eq!(s.tangent.len(), 3, "three branches between −1.5 and 1.5 mm");
    // linear: 75 N per mm; tan law: (0.0012·K/π)·tan(π/0.0012·δ) at δ = 0.3 mm = (90/π)·tan(π/4)
    let lin = s.linear.iter().find(|p| (p[0] - 1.0).abs() < 1e-9).unwrap();
    assert!((lin[1] - 75.0).abs() < 1e-9);
    let mid = s.tangent[1].iter().find(|p| (p[0] - 0.3).abs() < 1e-9).unwrap();
    assert!((mid[1] - 0.0012 * K_A / PI).abs() < 1e-9, "{mid:?}");
    assert!(s.tangent.iter().flatten().all(|p| p[1].abs() <= 400.0 && p[1].is_finite()));
    let c = laws::inductor_curves(&p, 5.0, 101);
    let at1 = c.flux.iter().find(|p| (p[0] - 1.0).abs() < 1e-9).unwrap();
    assert!((at1[1] - 3.39 * PI / 4.0).abs() < 1e-9, "Φ(1 A) = k1·atan(1) in mWb: {at1:?}");
    let l1 = c.inductance.iter().find(|p| (p[0] - 1.0).abs() < 1e-9).unwrap();
    assert!((l1[1] - 3.39 / 2.0).abs() < 1e-9, "L(1 A) = k1·k2/2 in mH");
    assert!((c.small_signal_mh - 3.39).abs() < 1e-12);
    assert_eq!(laws::operating_range(&[0.5, f64::NAN, -2.0, 3.9]), Some((-2.0, 3.9)));
    assert_eq!(laws::operating_range(&[]), None);
}
