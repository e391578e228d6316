//! Tests of the network-building API: small networks built by names against closed forms, and
//! every kind of bad reference.

use super::*;
use crate::elements::*;
use crate::error::InvalidConfig;
use nalgebra::DMatrix;

/// The element and problem of an invalid-model error.
fn model_error(e: SimError) -> (String, String) {
    match e {
        SimError::Invalid(InvalidConfig::Model { element, problem }) => (element, problem),
        e => panic!("not an invalid-model error: {e}"),
    }
}

/// Eigenvalues of the dynamic part of A (body positions removed), sorted by imaginary part.
fn dynamic_eigenvalues(sys: &System) -> Vec<nalgebra::Complex<f64>> {
    let (a, _) = sys.jacobians(&vec![0.0; sys.n()], &sys.input(1.0));
    let idx = sys.dynamic_states();
    let ar = DMatrix::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])]);
    let mut eig: Vec<_> = ar.complex_eigenvalues().iter().copied().collect();
    eig.sort_by(|x, y| x.im.partial_cmp(&y.im).unwrap());
    eig
}

fn mass_spring_damper(m: f64, c: f64, d: f64) -> Network {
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
    net.probe("mass1.position", ProbeKind::Position("mass1.flange_a".into())).unwrap();
    net.probe("spring1.force", ProbeKind::Force("spring1".into())).unwrap();
    net
}

#[test]
fn mass_spring_damper_by_names_has_the_closed_form_eigenvalues() {
    let (m, c, d) = (2.0, 800.0, 4.0);
    let sys = mass_spring_damper(m, c, d).compose().unwrap();
    let roles: Vec<StateRole> = sys.states.iter().map(|s| s.role).collect();
    assert_eq!(
        roles,
        [StateRole::BodyPosition, StateRole::BodyVelocity, StateRole::SpringDeflection]
    );
    assert_eq!(sys.states[0].name, "mass1.s");
    assert_eq!(sys.probes[0].unit, "m");
    assert_eq!(sys.probes[1].unit, "N");
    // m·s̈ + d·ṡ + c·s = 0: λ = −d/(2m) ± j·√(c/m − (d/(2m))²)
    let sigma = -d / (2.0 * m);
    let omega = (c / m - sigma * sigma).sqrt();
    let eig = dynamic_eigenvalues(&sys);
    assert_eq!(eig.len(), 2);
    for (l, im) in eig.iter().zip([-omega, omega]) {
        assert!(
            (l.re - sigma).abs() < 1e-12 && (l.im - im).abs() < 1e-9,
            "{l} vs {sigma} ± {omega}j"
        );
    }
    // the spring force at a deflection: δ = s_a − s_b = −s, F = c·δ
    let mut x = vec![0.0; 3];
    x[sys.states_with_role(StateRole::SpringDeflection).next().unwrap()] = -0.01;
    x[0] = 0.01;
    let mut y = vec![0.0; 2];
    sys.outputs(&x, &sys.input(0.0), &mut y);
    assert!((y[0] - 0.01).abs() < 1e-15 && (y[1] + 8.0).abs() < 1e-12, "{y:?}");
}

/// A motor loop by names: voltage source → R → L → EMF → source, the EMF driving an inertia J
/// with a damper b to the frame.
fn motor(reverse_emf: bool) -> Network {
    let (r, l, k, j, b): (f64, f64, f64, f64, f64) = (1.15, 3.39e-3, 0.056, 3.88e-5, 3e-5);
    let mut net = Network::new();
    let step = StepSignal {
        before: 0.0,
        after: 10.0,
        time: 0.0,
    };
    net.add("source", Source::Voltage(step)).unwrap();
    net.add("R", Resistor { resistance: r }).unwrap();
    net.add(
        "L",
        Inductor::Linear {
            name: "L".into(),
            inductance: l,
        },
    )
    .unwrap();
    net.add("emf", Emf { constant: k }).unwrap();
    net.add("ground", Ground).unwrap();
    net.add("rotor", Inertia { inertia: j }).unwrap();
    net.add(
        "friction",
        Damper {
            domain: Domain::Rotational,
            damping: b,
        },
    )
    .unwrap();
    net.add(
        "frame",
        Fixed {
            domain: Domain::Rotational,
        },
    )
    .unwrap();
    net.connect("source.p", "R.p").unwrap();
    net.connect("R.n", "L.p").unwrap();
    let (to_emf, from_emf) = if reverse_emf { ("emf.n", "emf.p") } else { ("emf.p", "emf.n") };
    net.connect("L.n", to_emf).unwrap();
    net.connect(from_emf, "source.n").unwrap();
    net.connect("source.n", "ground.p").unwrap();
    net.connect("emf.flange", "rotor.flange_a").unwrap();
    net.connect("rotor.flange_b", "friction.flange_a").unwrap();
    net.connect("friction.flange_b", "frame.flange").unwrap();
    net.probe("speed", ProbeKind::Velocity("rotor.flange_a".into())).unwrap();
    net.probe("current", ProbeKind::Current).unwrap();
    net
}

#[test]
fn motor_loop_by_names_has_the_closed_form_eigenvalues() {
    let (r, l, k, j, b): (f64, f64, f64, f64, f64) = (1.15, 3.39e-3, 0.056, 3.88e-5, 3e-5);
    let sys = motor(false).compose().unwrap();
    assert_eq!(sys.current_state(), Some(0));
    assert_eq!(sys.states[0].role, StateRole::Current);
    assert_eq!(sys.states[0].name, "L.current");
    // [di/dt; dω/dt] = [−R/L, −k/L; k/J, −b/J]·[i; ω] + …: λ² − tr·λ + det = 0
    let tr = -r / l - b / j;
    let det = (r * b + k * k) / (l * j);
    let disc = tr * tr / 4.0 - det;
    assert!(disc > 0.0, "two real poles");
    let expected = [tr / 2.0 - disc.sqrt(), tr / 2.0 + disc.sqrt()];
    let mut eig: Vec<f64> = dynamic_eigenvalues(&sys).iter().map(|l| l.re).collect();
    eig.sort_by(|a, b| a.partial_cmp(b).unwrap());
    for (l, e) in eig.iter().zip(expected) {
        assert!((l - e).abs() < 1e-9 * e.abs(), "{l} vs {e}");
    }
    // steady state: ω = k·u/(R·b + k²)
    let (a, bm) = sys.jacobians(&[0.0; 3], &sys.input(1.0));
    let idx = sys.dynamic_states();
    let ar = DMatrix::from_fn(2, 2, |p, q| a[(idx[p], idx[q])]);
    let br = DMatrix::from_fn(2, 1, |p, _| bm[(idx[p], 0)]);
    let xs = -ar.lu().solve(&(br * 10.0)).unwrap();
    assert!((xs[1] - k * 10.0 / (r * b + k * k)).abs() < 1e-9 * xs[1].abs());
}

#[test]
fn a_reversed_emf_turns_the_motor_the_other_way() {
    let fwd = motor(false).compose().unwrap();
    let rev = motor(true).compose().unwrap();
    let x = [2.0, 0.0, 0.0];
    let u = fwd.input(1.0);
    let (mut df, mut dr) = ([0.0; 3], [0.0; 3]);
    fwd.rhs(&x, &u, &mut df);
    rev.rhs(&x, &u, &mut dr);
    let w = fwd.bodies[0].v;
    assert!(df[w] > 0.0 && (dr[w] + df[w]).abs() < 1e-12 * df[w]);
}

#[test]
fn every_bad_reference_is_an_error_naming_it() {
    let mut net = mass_spring_damper(1.0, 1.0, 1.0);
    net.add("inertia1", Inertia { inertia: 1.0 }).unwrap();
    net.add("R1", Resistor { resistance: 1.0 }).unwrap();

    let (element, problem) = model_error(net.add("mass1", Mass { mass: 3.0 }).unwrap_err());
    assert_eq!(element, "mass1");
    assert!(problem.contains("exists already") && problem.contains("Mass"), "{problem}");

    let (element, problem) = model_error(net.connect("nobody.flange_a", "mass1.flange_a").unwrap_err());
    assert_eq!(element, "nobody.flange_a");
    assert!(problem.contains("no component named 'nobody'"), "{problem}");

    let (element, problem) = model_error(net.connect("mass1.flange_a", "mass1.flange_c").unwrap_err());
    assert_eq!(element, "mass1.flange_c");
    assert!(
        problem.contains("no port 'flange_c'") && problem.contains("flange_a, flange_b"),
        "{problem}"
    );

    let (element, problem) = model_error(net.connect("inertia1.flange_a", "mass1.flange_a").unwrap_err());
    assert_eq!(element, "connect(inertia1.flange_a, mass1.flange_a)");
    assert!(
        problem.contains("rotational flange") && problem.contains("translational flange"),
        "{problem}"
    );

    let (element, problem) = model_error(net.connect("R1.p", "inertia1.flange_b").unwrap_err());
    assert!(element.contains("R1.p") && problem.contains("electrical pin"), "{problem}");

    let (element, problem) = model_error(net.connect("inertia1", "mass1.flange_a").unwrap_err());
    assert_eq!(element, "inertia1");
    assert!(problem.contains("not a port"), "{problem}");

    let (element, _) = model_error(net.connect("fixed", "mass1.flange_a").unwrap_err());
    assert_eq!(element, "fixed");
    let (element, _) = model_error(net.connect("noport", "mass1.flange_a").unwrap_err());
    assert_eq!(element, "noport");

    let (element, problem) = model_error(net.probe("p1", ProbeKind::Velocity("mass1.flange_x".into())).unwrap_err());
    assert_eq!(element, "mass1.flange_x");
    assert!(problem.contains("no port"), "{problem}");
    let (element, problem) = model_error(net.probe("p2", ProbeKind::Force("mass1".into())).unwrap_err());
    assert_eq!(element, "probe p2");
    assert!(problem.contains("'mass1' is a Mass"), "{problem}");
    let (element, _) = model_error(
        net.probe("mass1.position", ProbeKind::Position("mass1.flange_b".into()))
            .unwrap_err(),
    );
    assert_eq!(element, "probe mass1.position");
    let (element, problem) = model_error(net.probe("p3", ProbeKind::Position("R1.p".into())).unwrap_err());
    assert_eq!(element, "R1.p");
    assert!(problem.contains("electrical pin"), "{problem}");
    let tacho = ProbeKind::Tachometer {
        port: "mass1.flange_a".into(),
        gradient: 1.0,
        ripple: 0.0,
        cycles_per_rev: 1.0,
    };
    assert!(model_error(net.probe("p4", tacho).unwrap_err()).1.contains("rotational"));

    // nothing of the refused calls was kept
    assert_eq!(net.components().count(), 6);
    assert_eq!(net.connections().count(), 4);
    assert_eq!(net.probes().len(), 2);
}

#[test]
fn a_flange_handle_of_another_system_is_refused() {
    let a = mass_spring_damper(1.0, 1.0, 1.0).compose().unwrap();
    let b = mass_spring_damper(1.0, 1.0, 1.0).compose().unwrap();
    let fa = a.flange("mass1.flange_a").unwrap();
    assert!(matches!(a.flange_location(fa), Ok(FlangeLocation::OnBody { body: 0, .. })));
    assert_eq!(a.flange_name(fa), Some("mass1.flange_a"));
    let (element, problem) = model_error(b.flange_location(fa).unwrap_err());
    assert!(
        element.starts_with("flange #") && problem.contains("another composed system"),
        "{problem}"
    );
    assert_eq!(b.flange_body(fa), None);
    assert_eq!(b.flange_name(fa), None);
    assert!(b.static_equilibrium(fa).is_err());
    // a clone is the same system
    assert!(a.clone().flange_location(fa).is_ok());
    let (element, _) = model_error(a.flange("mass1.flange_q").unwrap_err());
    assert_eq!(element, "mass1.flange_q");
}

#[test]
fn structural_errors_name_the_component() {
    // a spring end connected to nothing is a massless node
    let mut net = Network::new();
    net.add("m", Mass { mass: 1.0 }).unwrap();
    net.add(
        "k",
        Spring {
            domain: Domain::Translational,
            law: SpringLaw::Linear { stiffness: 1.0 },
            damping: 0.0,
        },
    )
    .unwrap();
    net.connect("m.flange_b", "k.flange_a").unwrap();
    let (element, problem) = model_error(net.compose().unwrap_err());
    assert_eq!(element, "k.flange_b");
    assert!(problem.contains("no inertia"), "{problem}");

    // an ideal current source with an inductance: the causality conflict, once for everyone
    let mut net = motor(false);
    let mut changed = Network::new();
    for (name, c) in net.components() {
        let c = match c {
            Component::Source(_) => Component::Source(Source::Current(StepSignal {
                before: 0.0,
                after: 1.0,
                time: 0.0,
            })),
            c => c.clone(),
        };
        changed.add(name, c).unwrap();
    }
    for (a, b) in net.connections() {
        changed.connect(&a, &b).unwrap();
    }
    let conflict = changed.causality_conflict().unwrap().unwrap();
    assert_eq!(
        conflict,
        CausalityConflict::CurrentSourceWithInductance {
            source: "source".into(),
            inductors: vec!["L".into()]
        }
    );
    let (element, problem) = model_error(changed.compose().unwrap_err());
    assert_eq!(element, "source");
    assert!(
        problem.contains("Preparation 5") && problem.contains("infinite voltage"),
        "{problem}"
    );

    // an open loop, and a second source
    net.add(
        "V2",
        Source::Voltage(StepSignal {
            before: 0.0,
            after: 1.0,
            time: 0.0,
        }),
    )
    .unwrap();
    let (element, problem) = model_error(net.compose().unwrap_err());
    assert_eq!(element, "V2");
    assert!(problem.contains("second source"), "{problem}");
    let mut open = Network::new();
    open.add(
        "V",
        Source::Voltage(StepSignal {
            before: 0.0,
            after: 1.0,
            time: 0.0,
        }),
    )
    .unwrap();
    open.add(
        "L",
        Inductor::Linear {
            name: "L".into(),
            inductance: 1.0,
        },
    )
    .unwrap();
    open.connect("V.p", "L.p").unwrap();
    let (element, problem) = model_error(open.compose().unwrap_err());
    assert_eq!(element, "V.n");
    assert!(problem.contains("open"), "{problem}");
}
