//! Bond-graph tests, each against a graph derived by hand (the derivation in the test's comment).

use super::*;
use crate::elements::{ConstantForce, Damper, Domain, Emf, Fixed, Ground, Inductor, Inertia, Resistor, Source, StepSignal};
use crate::robot::{self, Electrical, InductanceModel, Load};
use crate::scenario::Scenario;
use std::collections::BTreeSet;

fn graph_of(s: Scenario) -> BondGraph {
    BondGraph::from_network(&robot::network(&s.parameters(), &s.fidelity()).unwrap()).unwrap()
}

fn element<'a>(g: &'a BondGraph, component: &str, kind: ElementKind) -> &'a Element {
    g.elements
        .iter()
        .find(|e| e.kind == kind && e.component.as_deref() == Some(component))
        .unwrap_or_else(|| panic!("no {} for {component} in\n{}", kind.symbol(), g.to_text()))
}

fn causality(g: &BondGraph, component: &str, kind: ElementKind) -> Causality {
    element(g, component, kind).causality.unwrap()
}

/// The components on the elements next to junction `j` (junctions as `0`/`1`).
fn around(g: &BondGraph, j: usize) -> BTreeSet<String> {
    g.neighbours(j)
        .into_iter()
        .map(|k| {
            g.elements[k]
                .component
                .clone()
                .unwrap_or_else(|| g.elements[k].kind.symbol().into())
        })
        .collect()
}

/// The junction of `kind` whose neighbours are exactly `expected`.
fn junction(g: &BondGraph, kind: ElementKind, expected: &[&str]) -> usize {
    let want: BTreeSet<String> = expected.iter().map(|s| s.to_string()).collect();
    g.elements
        .iter()
        .filter(|e| e.kind == kind)
        .find(|e| around(g, e.id) == want)
        .unwrap_or_else(|| panic!("no {}-junction with {want:?} in\n{}", kind.symbol(), g.to_text()))
        .id
}

fn count(g: &BondGraph, kind: ElementKind) -> usize {
    g.elements.iter().filter(|e| e.kind == kind).count()
}

fn state_names(g: &BondGraph) -> BTreeSet<&str> {
    g.states.iter().map(|s| s.name.as_str()).collect()
}

/// The motor alone with a voltage source (Preparation 1, `motor-free-shaft`).
///
/// By hand: the loop source → motor.R → motor.L → motor.emf → ground carries one current i:
/// every branch 1-junction merges into one 1-junction (the node 0-junctions are 2-port
/// pass-throughs, the ground's is removed) with `Se: source`, `R: motor.R`, `I: motor.L` and the
/// `GY: motor.emf`. The GY's other bond goes to the rotor's 1-junction ω with `I: motor` and
/// `R: motor.friction` (its frame end removed: zero velocity) and, the shaft being free, the load
/// torque `Se: T_load` = 0 (the lab's second effort source). 2 junctions, 8 bonds.
/// SCAP: Se gives u_m; I: motor first in the network's order gets integral causality and sets ω
/// → R: motor.friction gets ω (τ = b·ω), the GY gets ω and gives k_τ·ω to the loop; I: motor.L
/// is free → integral, sets i → R: motor.R gets i. Conflict free; states p of the rotor [N·m·s]
/// and p of the inductor [V·s] ↔ the composer's ω and i, plus its angle φ as a pure integrator.
///
/// With a load torque component on the shaft its `Se: load` takes the place of `Se: T_load`
/// and nothing else changes.
#[test]
fn the_motor_is_conflict_free_with_the_current_and_speed_as_states() {
    let g = graph_of(Scenario::MotorFreeShaft);
    assert_eq!(
        (count(&g, ElementKind::One), count(&g, ElementKind::Zero)),
        (2, 0),
        "{}",
        g.to_text()
    );
    assert_eq!(g.bonds.len(), 8);
    junction(&g, ElementKind::One, &["source", "motor.R", "motor.L", "motor.emf"]);
    junction(&g, ElementKind::One, &["motor", "motor.friction", "motor.emf", "T_load"]);
    assert_eq!(causality(&g, "source", ElementKind::Se), Causality::FlowIn);
    assert_eq!(causality(&g, "motor.L", ElementKind::I), Causality::Integral);
    assert_eq!(causality(&g, "motor", ElementKind::I), Causality::Integral);
    assert_eq!(causality(&g, "motor.R", ElementKind::R), Causality::FlowIn);
    assert_eq!(causality(&g, "motor.friction", ElementKind::R), Causality::FlowIn);
    assert!(g.conflicts.is_empty(), "{:?}", g.conflicts);
    assert_eq!(state_names(&g), BTreeSet::from(["motor.L.p", "motor.p"]));
    let units: Vec<(&str, &str)> = g.states.iter().map(|s| (s.name.as_str(), s.unit.as_str())).collect();
    assert!(
        units.contains(&("motor.L.p", "V·s")) && units.contains(&("motor.p", "N·m·s")),
        "{units:?}"
    );
    // the GY: both strokes away from it (it receives ω and i, gives k_τ·i and k_τ·ω)
    let gy = element(&g, "motor.emf", ElementKind::GY).id;
    assert!(g.bonds_at(gy).all(|b| b.effort_to() != gy));
    // exercise 3: the composer's i and ω match, its angle φ is the extra pure integrator
    let rows = &g.comparison.rows;
    let pair = |bg: &str| {
        rows.iter()
            .find(|r| r.bond_graph.as_deref() == Some(bg))
            .and_then(|r| r.composer.clone())
    };
    assert_eq!(pair("motor.L.p").as_deref(), Some("motor.current"));
    assert_eq!(pair("motor.p").as_deref(), Some("motor.w"));
    assert!(rows
        .iter()
        .any(|r| r.composer.as_deref() == Some("motor.phi") && !r.matched && r.explanation.contains("pure integrator")));

    // the lab's second Se: a load torque on the shaft
    let s = Scenario::MotorFreeShaft;
    let mut net = robot::network(&s.parameters(), &s.fidelity()).unwrap();
    net.add(
        "load",
        ConstantForce {
            domain: Domain::Rotational,
            force: -0.1,
        },
    )
    .unwrap();
    net.connect("load.flange", "motor.flange_a").unwrap();
    let g = BondGraph::from_network(&net).unwrap();
    junction(&g, ElementKind::One, &["motor", "motor.friction", "motor.emf", "load"]);
    assert_eq!(count(&g, ElementKind::Se), 2);
    assert_eq!(causality(&g, "load", ElementKind::Se), Causality::FlowIn);
    assert!(g.conflicts.is_empty());
    assert_eq!(state_names(&g), BTreeSet::from(["motor.L.p", "motor.p"]));
}

/// A motor built with the Network API: `source` → `resistor` → `first` → `second` → `emf` →
/// `source`, grounded, the EMF driving `rotor` with `bearing` friction to the frame.
fn two_inductor_motor(first: &str, second: &str) -> Network {
    let mut net = Network::new();
    let step = StepSignal {
        before: 0.0,
        after: 10.0,
        time: 0.0,
    };
    net.add("source", Source::Voltage(step)).unwrap();
    net.add("resistor", Resistor { resistance: 1.15 }).unwrap();
    for (name, l) in [(first, 1.0e-3), (second, 2.39e-3)] {
        net.add(
            name,
            Inductor::Linear {
                name: name.into(),
                inductance: l,
            },
        )
        .unwrap();
    }
    net.add("emf", Emf { constant: 0.056 }).unwrap();
    net.add("ground", Ground).unwrap();
    net.add("rotor", Inertia { inertia: 3.88e-5 }).unwrap();
    net.add(
        "bearing",
        Damper {
            domain: Domain::Rotational,
            damping: 3e-5,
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
    for (a, b) in [
        ("source.p", "resistor.p"),
        ("resistor.n", &format!("{first}.p")),
        (&format!("{first}.n"), &format!("{second}.p")),
        (&format!("{second}.n"), "emf.p"),
        ("emf.n", "source.n"),
        ("source.n", "ground.p"),
        ("emf.flange", "rotor.flange_a"),
        ("rotor.flange_b", "bearing.flange_a"),
        ("bearing.flange_b", "frame.flange"),
    ] {
        net.connect(a, b).unwrap();
    }
    net
}

/// Seed 001, exercise 4: two inductors in series with the same total inductance.
///
/// By hand: both inductors sit on the loop's one 1-junction (one current i) with Se, R and the
/// GY. SCAP takes the storages one at a time in the network's order: the first inductor is free
/// → integral causality, it sets i; the 1-junction then passes i to every other bond, so the
/// second inductor receives its flow: derivative causality, u₂ = L₂·di/dt is algebraic. One
/// electrical state (the first inductor's p) instead of two; added the other way round, the
/// other inductor gets it. The composer merges them into one current, matched with that p.
#[test]
fn two_inductors_in_series_leave_one_state_and_the_second_in_derivative_causality() {
    let g = BondGraph::from_network(&two_inductor_motor("inductor1", "inductor2")).unwrap();
    junction(&g, ElementKind::One, &["source", "resistor", "inductor1", "inductor2", "emf"]);
    junction(&g, ElementKind::One, &["rotor", "bearing", "emf", "T_load"]);
    assert_eq!(causality(&g, "inductor1", ElementKind::I), Causality::Integral);
    assert_eq!(causality(&g, "inductor2", ElementKind::I), Causality::Derivative);
    assert_eq!(causality(&g, "rotor", ElementKind::I), Causality::Integral);
    assert_eq!(state_names(&g), BTreeSet::from(["inductor1.p", "rotor.p"]));
    assert_eq!(g.conflicts.len(), 1, "{:?}", g.conflicts);
    let c = &g.conflicts[0];
    assert_eq!(c.kind, ConflictKind::DependentStorage);
    assert_eq!(c.components, ["inductor2", "inductor1"]);
    assert!(
        c.explanation.contains("in series") && c.explanation.contains("exercise 4"),
        "{}",
        c.explanation
    );
    let marked = element(&g, "inductor2", ElementKind::I);
    assert_eq!(marked.note.as_deref(), Some(c.explanation.as_str()));
    // the composer's one current ↔ the first inductor's flux linkage; the merge is said
    let row = g
        .comparison
        .rows
        .iter()
        .find(|r| r.composer.as_deref().is_some_and(|c| c.ends_with("current")))
        .unwrap();
    assert_eq!(row.bond_graph.as_deref(), Some("inductor1.p"));
    assert!(
        row.explanation.contains("merges") && row.explanation.contains("inductor2"),
        "{}",
        row.explanation
    );
    // the other order: the inductor added first keeps the state
    let g = BondGraph::from_network(&two_inductor_motor("inductor2", "inductor1")).unwrap();
    assert_eq!(causality(&g, "inductor2", ElementKind::I), Causality::Integral);
    assert_eq!(causality(&g, "inductor1", ElementKind::I), Causality::Derivative);
    // the built-in scenario says the same about motor.L1 and motor.L2
    let g = graph_of(Scenario::MotorTwoInductors);
    assert_eq!(causality(&g, "motor.L2", ElementKind::I), Causality::Derivative);
    assert_eq!(state_names(&g), BTreeSet::from(["motor.L1.p", "motor.p"]));
}

/// Preparation 5: an ideal current source driving the motor with its inductance.
///
/// By hand: `Sf: source` on the loop's 1-junction with R, I: motor.L and the GY. The Sf is
/// assigned first: it sets the flow i of the junction, so every other bond there receives i —
/// the inductor too: derivative causality, its voltage L·di/dt is algebraic (infinite at the
/// step); the GY gets i and gives τ = k_τ·i to the rotor, whose I is then free → integral.
/// One state, the rotor's p; the composer refuses the model, the graph is built all the same.
#[test]
fn a_current_source_puts_the_inductor_in_derivative_causality_and_the_composer_refuses() {
    let s = Scenario::MotorFreeShaft;
    let mut f = s.fidelity();
    f.electrical = Electrical::CurrentSource;
    f.inductance = InductanceModel::Linear;
    let net = robot::network(&s.parameters(), &f).unwrap();
    assert!(
        net.compose().is_err(),
        "the composer refuses an ideal current source with inductance"
    );
    let g = BondGraph::from_network(&net).unwrap();
    junction(&g, ElementKind::One, &["source", "motor.R", "motor.L", "motor.emf"]);
    assert_eq!(causality(&g, "source", ElementKind::Sf), Causality::EffortIn);
    assert_eq!(causality(&g, "motor.L", ElementKind::I), Causality::Derivative);
    assert_eq!(causality(&g, "motor", ElementKind::I), Causality::Integral);
    assert_eq!(state_names(&g), BTreeSet::from(["motor.p"]));
    let c = g.conflicts.iter().find(|c| c.kind == ConflictKind::ImposedBySource).unwrap();
    assert_eq!(c.components, ["motor.L", "source"]);
    for word in ["Preparation 5", "L·di/dt", "algebraic", "refuses"] {
        assert!(c.explanation.contains(word), "{word}: {}", c.explanation);
    }
    let cmp = &g.comparison;
    assert!(
        cmp.composer_error.as_deref().is_some_and(|e| e.contains("current source")),
        "{cmp:?}"
    );
    assert!(cmp.rows.iter().all(|r| r.composer.is_none() && !r.matched));
    assert!(cmp.differences.iter().any(|d| d.contains("motor.L") && d.contains("derivative")));
    // without the inductance (the lab's choice) nothing is in derivative causality
    f.inductance = InductanceModel::None;
    let g = BondGraph::from_network(&robot::network(&s.parameters(), &f).unwrap()).unwrap();
    assert!(g.conflicts.is_empty() && g.comparison.composer_error.is_none());
}

/// The whole robot of `robot-current-step` (ideal current source, no inductance, elastic belt
/// and arm spring, damping 0).
///
/// By hand, along the power path: `Sf: source` → 1(i){R: motor.R} → GY: motor.emf →
/// 1(ω₁){I: motor, I: belt.small_disc, R: motor.friction, R: belt.small_disc.friction} — the
/// motor and the small disc share one shaft node — → TF: belt.small_disc.gear (n = 1/r₁) →
/// 0(belt force){C: belt} → TF: belt.large_disc.gear → 1(ω₂){I: belt.large_disc, I: screw,
/// R: belt.large_disc.friction} → TF: screw.gear → 0(spring force){C: arm.spring} →
/// 1(v){I: arm, R: arm.friction, Se: arm.gravity}. The belt's and the nut's velocity
/// 1-junctions are 2-port pass-throughs (removed), the frames' 1-junctions too. 6 junctions
/// (4 one, 2 zero), 24 elements, 23 bonds (a tree).
/// SCAP: Sf sets i: R and GY receive it, the GY gives τ to 1(ω₁); Se gives −m·g. Storages in
/// the network's order: I: motor free → integral, sets ω₁ → I: belt.small_disc derivative,
/// the R's receive ω₁, TF small receives ω₁ and gives its flow to 0(belt); I: belt.large_disc
/// free → integral, sets ω₂ → I: screw derivative, TF large and TF screw give flows to the
/// 0-junctions; C: belt free → integral (the one effort of 0(belt)); I: arm → integral;
/// C: arm.spring → integral. States 5: p of motor, belt.large_disc, arm; q of belt, arm.spring.
/// The composer has 8: those 5 (as v and δ) and the 3 body positions.
#[test]
fn the_whole_robot_has_five_states_and_two_inertias_in_derivative_causality() {
    let g = graph_of(Scenario::RobotCurrentStep);
    assert_eq!(
        (count(&g, ElementKind::One), count(&g, ElementKind::Zero)),
        (4, 2),
        "{}",
        g.to_text()
    );
    assert_eq!(g.elements.len(), 24);
    assert_eq!(g.bonds.len(), 23);
    let loop_junction = junction(&g, ElementKind::One, &["source", "motor.R", "motor.emf"]);
    let shaft = junction(
        &g,
        ElementKind::One,
        &[
            "motor",
            "belt.small_disc",
            "motor.friction",
            "belt.small_disc.friction",
            "motor.emf",
            "belt.small_disc.gear",
        ],
    );
    junction(&g, ElementKind::Zero, &["belt.small_disc.gear", "belt", "belt.large_disc.gear"]);
    junction(
        &g,
        ElementKind::One,
        &[
            "belt.large_disc.gear",
            "belt.large_disc",
            "screw",
            "belt.large_disc.friction",
            "screw.gear",
        ],
    );
    let spring = junction(&g, ElementKind::Zero, &["screw.gear", "arm.spring", "1"]);
    let arm = junction(&g, ElementKind::One, &["0", "arm", "arm.friction", "arm.gravity"]);
    assert!(g.neighbours(spring).contains(&arm));
    use Causality::*;
    use ElementKind as K;
    for (component, kind, expected) in [
        ("source", K::Sf, EffortIn),
        ("motor.R", K::R, FlowIn),
        ("motor", K::I, Integral),
        ("belt.small_disc", K::I, Derivative),
        ("motor.friction", K::R, FlowIn),
        ("belt.small_disc.friction", K::R, FlowIn),
        ("belt", K::C, Integral),
        ("belt.large_disc", K::I, Integral),
        ("screw", K::I, Derivative),
        ("belt.large_disc.friction", K::R, FlowIn),
        ("arm.spring", K::C, Integral),
        ("arm", K::I, Integral),
        ("arm.friction", K::R, FlowIn),
        ("arm.gravity", K::Se, FlowIn),
    ] {
        assert_eq!(causality(&g, component, kind), expected, "{component}");
    }
    // the junction rules hold at every junction: one bond brings the common variable in
    for e in g.elements.iter().filter(|e| e.kind.is_junction()) {
        let bringing = g.bonds_at(e.id).filter(|b| (b.effort_to() == e.id) == (e.kind == K::Zero)).count();
        assert_eq!(bringing, 1, "junction #{} {:?}", e.id, around(&g, e.id));
    }
    // the Sf sets the loop current: its stroke at the Sf
    let sf = element(&g, "source", K::Sf).id;
    assert!(g
        .bonds_at(loop_junction)
        .any(|b| b.other(loop_junction) == sf && b.effort_to() == sf));
    // the motor's I sets ω₁: its bond's stroke at the I
    let motor = element(&g, "motor", K::I).id;
    assert!(g.bonds_at(shaft).any(|b| b.other(shaft) == motor && b.effort_to() == motor));
    assert_eq!(
        state_names(&g),
        BTreeSet::from(["motor.p", "belt.large_disc.p", "belt.q", "arm.p", "arm.spring.q"])
    );
    let deflections: Vec<&str> = g
        .states
        .iter()
        .filter(|s| s.name.ends_with(".q"))
        .map(|s| s.unit.as_str())
        .collect();
    assert_eq!(deflections, ["m", "m"]);
    let kinds: Vec<ConflictKind> = g.conflicts.iter().map(|c| c.kind).collect();
    assert_eq!(kinds, [ConflictKind::DependentStorage; 2]);
    assert!(g.conflicts[0].explanation.contains("belt.small_disc") && g.conflicts[0].explanation.contains("rigidly"));
    // exercise 3: 8 composer states, the 5 energy variables matched, 3 positions extra
    let cmp = &g.comparison;
    assert_eq!(cmp.rows.iter().filter(|r| r.composer.is_some()).count(), 8);
    let matched: BTreeSet<(String, String)> = cmp
        .rows
        .iter()
        .filter(|r| r.matched)
        .map(|r| (r.bond_graph.clone().unwrap(), r.composer.clone().unwrap()))
        .collect();
    let expected: BTreeSet<(String, String)> = [
        ("motor.p", "motor.w"),
        ("belt.large_disc.p", "belt.large_disc.w"),
        ("arm.p", "arm.v"),
        ("belt.q", "belt.deflection"),
        ("arm.spring.q", "arm.spring.deflection"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    assert_eq!(matched, expected);
    let unmatched: BTreeSet<&str> = cmp
        .rows
        .iter()
        .filter(|r| !r.matched)
        .filter_map(|r| r.composer.as_deref())
        .collect();
    assert_eq!(unmatched, BTreeSet::from(["motor.phi", "belt.large_disc.phi", "arm.s"]));
    assert!(cmp.differences.iter().any(|d| d.contains("motor + belt.small_disc")));
}

/// The locked rotor (`motor-locked-rotor`): the shaft is held, ω = 0.
///
/// By hand: the rotor's 1-junction is the frame (zero flow), removed with the I: motor and the
/// friction; the GY then has zero flow on its shaft side, so zero effort (no back-EMF) on the
/// loop side: it carries no power and goes. Left: Se, R, I: motor.L on one 1-junction, one state.
#[test]
fn the_locked_rotor_leaves_the_loop_alone() {
    let g = graph_of(Scenario::MotorLockedRotor);
    assert_eq!(g.elements.len(), 4, "{}", g.to_text());
    junction(&g, ElementKind::One, &["source", "motor.R", "motor.L"]);
    assert_eq!(state_names(&g), BTreeSet::from(["motor.L.p"]));
    assert!(g.notes.iter().any(|n| n.starts_with("motor.emf") && n.contains("no back-EMF")));
    assert!(g.notes.iter().any(|n| n.starts_with("motor:") && n.contains("held by the frame")));
    assert!(g.comparison.rows.iter().all(|r| r.matched), "{:?}", g.comparison.rows);
}

/// The PI controller (`robot-current-controller`): a modulated effort source MSe with its PI
/// law as a signal part; its integral z is the composer's extra signal state.
///
/// By hand: like the robot with MSe instead of Sf and the inductor on the loop's 1-junction;
/// the MSe gives effort, so the inductor is free → integral: 6 states.
#[test]
fn the_current_controller_is_a_modulated_source_with_a_signal_part() {
    let g = graph_of(Scenario::RobotCurrentController);
    assert_eq!(causality(&g, "controller", ElementKind::MSe), Causality::FlowIn);
    assert_eq!(causality(&g, "motor.L", ElementKind::I), Causality::Integral);
    assert_eq!(g.states.len(), 6);
    assert_eq!(g.signal_parts.len(), 1);
    assert_eq!(g.signal_parts[0].states, ["controller.integral"]);
    let row = g
        .comparison
        .rows
        .iter()
        .find(|r| r.composer.as_deref() == Some("controller.integral"))
        .unwrap();
    assert!(!row.matched && row.explanation.contains("signal"));
}

/// A Modelica model (OMEdit's motor: step voltage, resistor, inductor, EMF, free inertia).
///
/// By hand: Se, R, I: inductor and the GY on the loop's 1-junction; the inertia's 1-junction
/// holds the GY's bond, the I's and the free shaft's load torque `Se: T_load` = 0.
/// SCAP: the inductor integral → GY gets i → gives τ to the inertia, which integrates it.
#[test]
fn an_imported_model_gets_its_bond_graph() {
    let model = crate::modelica::import(include_str!("../../modelica/testdata/omedit_motor_step.mo"), None).unwrap();
    let g = BondGraph::from_network(&model.network).unwrap();
    junction(&g, ElementKind::One, &["stepVoltage", "resistor", "inductor", "emf"]);
    let gy = element(&g, "emf", ElementKind::GY).id;
    let inertia = element(&g, "inertia", ElementKind::I).id;
    let rotor = junction(&g, ElementKind::One, &["emf", "inertia", "T_load"]);
    assert!(g.neighbours(gy).contains(&rotor) && g.neighbours(rotor).contains(&inertia));
    assert_eq!(state_names(&g), BTreeSet::from(["inductor.p", "inertia.p"]));
    assert!(g.conflicts.is_empty());
}

/// Two ideal current sources in series: both would set the loop's one current.
#[test]
fn two_current_sources_in_series_are_a_conflict_between_sources() {
    let mut net = Network::new();
    let step = StepSignal {
        before: 0.0,
        after: 1.0,
        time: 0.0,
    };
    net.add("s1", Source::Current(step)).unwrap();
    net.add("s2", Source::Current(step)).unwrap();
    net.add("r", Resistor { resistance: 2.0 }).unwrap();
    net.connect("s1.p", "s2.n").unwrap();
    net.connect("s2.p", "r.p").unwrap();
    net.connect("r.n", "s1.n").unwrap();
    let g = BondGraph::from_network(&net).unwrap();
    let c = g.conflicts.iter().find(|c| c.kind == ConflictKind::Sources).unwrap();
    assert_eq!(c.components, ["s2", "s1"]);
    assert!(g.notes.iter().any(|n| n.contains("no ground")), "{:?}", g.notes);
}

#[test]
fn bad_networks_are_errors_naming_the_problem() {
    let e = BondGraph::from_network(&Network::new()).unwrap_err().to_string();
    assert!(e.contains("no components"), "{e}");
    let mut net = two_inductor_motor("l1", "l2");
    net.add("bad", Resistor { resistance: f64::NAN }).unwrap();
    let e = BondGraph::from_network(&net).unwrap_err().to_string();
    assert!(e.contains("bad") && e.contains("finite"), "{e}");
}

/// The SVG: a document with every element's label, one group per element, the derivative
/// ones boxed in red, the legend and the states.
#[test]
fn the_svg_has_every_label_and_marks_derivative_causality() {
    let g = graph_of(Scenario::RobotCurrentStep).with_title("robot-current-step");
    let svg = g.to_svg();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("Bond graph — robot-current-step"));
    for e in &g.elements {
        assert!(svg.contains(&e.label), "{}", e.label);
    }
    assert_eq!(svg.matches(r#"<g class="element">"#).count(), g.elements.len());
    assert_eq!(svg.matches(r#"<g class="bond""#).count(), g.bonds.len());
    assert_eq!(svg.matches(r##"fill="#fdecea" stroke="#c62828" stroke-width"##).count(), 2);
    assert!(svg.contains("derivative causality") && svg.contains("arm.spring.q"));
    // on the graph: what fixed each storage in derivative causality
    assert!(svg.contains("derivative: set by motor<") && svg.contains("derivative: set by belt.large_disc<"));
    assert_eq!(
        g.annotation(element(&g, "screw", ElementKind::I).id).as_deref(),
        Some("derivative: set by belt.large_disc")
    );
    assert_eq!(g.annotation(element(&g, "motor", ElementKind::I).id), None);
    assert_eq!(svg.matches("<g").count(), svg.matches("</g>").count());
    assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
}

/// Equal JSON trees, numbers to 1e-14 relative (serde_json parses the last digit of some floats
/// differently).
fn same(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value as V;
    match (a, b) {
        (V::Number(x), V::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap_or(f64::NAN), y.as_f64().unwrap_or(f64::NAN));
            x == y || (x - y).abs() <= 1e-14 * x.abs().max(y.abs())
        }
        (V::Array(x), V::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same(x, y)),
        (V::Object(x), V::Object(y)) => x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w))),
        _ => a == b,
    }
}

#[test]
fn the_json_round_trips() {
    for s in [
        Scenario::RobotCurrentStep,
        Scenario::MotorTwoInductors,
        Scenario::RobotCurrentController,
    ] {
        let g = graph_of(s);
        let text = serde_json::to_string(&g).unwrap();
        let back: BondGraph = serde_json::from_str(&text).unwrap();
        assert_eq!(
            (&back.elements.len(), &back.bonds, &back.states, &back.conflicts),
            (&g.elements.len(), &g.bonds, &g.states, &g.conflicts)
        );
        let (v, w) = (serde_json::to_value(&g).unwrap(), serde_json::to_value(&back).unwrap());
        assert!(same(&v, &w), "{}", s.name());
        assert!(v["elements"][0]["kind"].is_string() && v["bonds"][0]["stroke"].is_string());
        // and a changed graph is not the same
        let mut other = back.clone();
        other.elements[3].causality = Some(Causality::Derivative);
        assert!(!same(&v, &serde_json::to_value(&other).unwrap()));
    }
}

/// The layout: left to right along the power path, and no two label boxes overlap (the
/// whole robot, with the controller's extra inductor, with the rigid belt).
#[test]
fn the_layout_runs_along_the_power_path_without_overlaps() {
    // the rigid belt puts the large disc and the screw side by side in derivative causality
    let mut rigid = Scenario::RobotCurrentStep.fidelity();
    rigid.belt = robot::Compliance::Rigid;
    let rigid = BondGraph::from_network(&robot::network(&Scenario::RobotCurrentStep.parameters(), &rigid).unwrap()).unwrap();
    assert_eq!(rigid.derivative_elements().count(), 3, "{}", rigid.to_text());
    let graphs = [
        ("robot-current-step", graph_of(Scenario::RobotCurrentStep)),
        ("robot-current-controller", graph_of(Scenario::RobotCurrentController)),
        ("motor-two-inductors", graph_of(Scenario::MotorTwoInductors)),
        ("rigid belt", rigid),
    ];
    for (s, g) in graphs {
        for (i, a) in g.elements.iter().enumerate() {
            assert!(a.x - a.width / 2.0 >= 0.0 && a.x + a.width / 2.0 <= g.width, "{}", a.label);
            assert!(a.y - a.height / 2.0 >= 0.0 && a.y + a.height / 2.0 <= g.height, "{}", a.label);
            for b in &g.elements[i + 1..] {
                let apart = (a.x - b.x).abs() >= (a.width + b.width) / 2.0 || (a.y - b.y).abs() >= (a.height + b.height) / 2.0;
                assert!(apart, "{s}: {} overlaps {}", a.label, b.label);
            }
        }
    }
    let g = graph_of(Scenario::RobotCurrentStep);
    let x = |c: &str, k: ElementKind| element(&g, c, k).x;
    let path = [
        x("source", ElementKind::Sf),
        x("motor.emf", ElementKind::GY),
        x("belt.small_disc.gear", ElementKind::TF),
        x("belt.large_disc.gear", ElementKind::TF),
        x("screw.gear", ElementKind::TF),
        x("arm", ElementKind::I),
    ];
    assert!(path.windows(2).all(|w| w[0] < w[1]), "{path:?}");
    // one row: the spine at one height
    let spine: BTreeSet<i64> = g
        .elements
        .iter()
        .filter(|e| e.kind.is_junction() || e.kind.is_two_port())
        .map(|e| e.y.round() as i64)
        .collect();
    assert_eq!(spine.len(), 1);
    // a bond's marks: the half-arrow at `to`, the stroke at the end receiving the effort
    for b in &g.bonds {
        let m = g.bond_marks(b);
        assert_eq!(m.half_arrow[0], m.line[1]);
        let at = if b.stroke == StrokeEnd::To { m.line[1] } else { m.line[0] };
        let mid = ((m.stroke[0].0 + m.stroke[1].0) / 2.0, (m.stroke[0].1 + m.stroke[1].1) / 2.0);
        assert!((mid.0 - at.0).abs() < 1e-9 && (mid.1 - at.1).abs() < 1e-9);
    }
}

#[test]
fn every_scenario_gets_a_graph_and_free_shaft_motors_differ_from_the_robot() {
    for &s in Scenario::ALL {
        let g = graph_of(s);
        assert!(!g.elements.is_empty() && !g.states.is_empty(), "{}", s.name());
        assert!(g.to_text().contains("STATES"));
    }
    let mut f = Scenario::RobotCurrentStep.fidelity();
    f.load = Load::FreeShaft;
    let g = BondGraph::from_network(&robot::network(&Scenario::RobotCurrentStep.parameters(), &f).unwrap()).unwrap();
    assert_eq!(state_names(&g), BTreeSet::from(["motor.p"]));
}

/// Random networks (a fixed-seed generator over every component type and random connections
/// of matching ports, including parallel branches, loops and dangling ports): the graph is
/// built or refused with an error, never a panic; when built, every junction obeys its rule
/// unless a conflict between sources or an algebraic loop is reported, every storage has a
/// causality, and no two label boxes overlap.
#[test]
fn random_networks_never_panic_and_keep_the_junction_rules() {
    use crate::elements::{Component, IdealGear, IdealGearR2T, Mass, RigidConnection, Spring, SpringLaw};
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = |n: usize| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % n as u64) as usize
    };
    let step = StepSignal {
        before: 0.0,
        after: 1.0,
        time: 0.0,
    };
    let (mut built, mut refused, mut ruleless_count) = (0, 0, 0usize);
    for _ in 0..3000 {
        let mut net = Network::new();
        let mut ports: Vec<(String, crate::elements::PortKind)> = Vec::new();
        for k in 0..2 + next(9) {
            let d = if next(2) == 0 { Domain::Rotational } else { Domain::Translational };
            let c: Component = match next(14) {
                0 => Inertia { inertia: 1.0 }.into(),
                1 => Mass { mass: 2.0 }.into(),
                2 => Damper { domain: d, damping: 0.5 }.into(),
                3 => Spring {
                    domain: d,
                    law: SpringLaw::Linear { stiffness: 10.0 },
                    damping: next(2) as f64,
                }
                .into(),
                4 => RigidConnection { domain: d }.into(),
                5 => IdealGearR2T { ratio_rad_per_m: 3.0 }.into(),
                6 => IdealGear { ratio: 2.0 }.into(),
                7 => Fixed { domain: d }.into(),
                8 => ConstantForce { domain: d, force: 1.0 }.into(),
                9 => Resistor { resistance: 1.0 }.into(),
                10 => Inductor::Linear {
                    name: String::new(),
                    inductance: 0.1,
                }
                .into(),
                11 => Emf { constant: 0.05 }.into(),
                12 => if next(2) == 0 {
                    Source::Voltage(step)
                } else {
                    Source::Current(step)
                }
                .into(),
                _ => Ground.into(),
            };
            let name = format!("c{k}");
            for p in c.ports() {
                ports.push((format!("{name}.{}", p.name), p.kind));
            }
            net.add(&name, c).unwrap();
        }
        for _ in 0..next(2 * ports.len() + 1) {
            let (a, b) = (next(ports.len()), next(ports.len()));
            if a != b && ports[a].1 == ports[b].1 {
                net.connect(&ports[a].0, &ports[b].0).unwrap();
            }
        }
        let g = match BondGraph::from_network(&net) {
            Ok(g) => g,
            Err(e) => {
                // only the refusals of an unsatisfiable source
                let e = e.to_string();
                assert!(
                    e.contains("cannot impose its"),
                    "{e}\n{:?}\n{:?}",
                    net.components().map(|(n, c)| format!("{n}: {}", c.type_name())).collect::<Vec<_>>(),
                    net.connections().collect::<Vec<_>>()
                );
                refused += 1;
                continue;
            }
        };
        built += 1;
        let ruleless: bool = g.conflicts.iter().any(|c| {
            matches!(
                c.kind,
                ConflictKind::Sources | ConflictKind::AlgebraicLoop | ConflictKind::OverDetermined
            )
        });
        ruleless_count += usize::from(ruleless);
        for e in &g.elements {
            if e.kind.is_junction() && !ruleless {
                let bringing = g
                    .bonds_at(e.id)
                    .filter(|b| (b.effort_to() == e.id) == (e.kind == ElementKind::Zero))
                    .count();
                assert_eq!(bringing, 1, "junction #{}\n{}", e.id, g.to_text());
            }
            if e.kind.is_storage() {
                assert!(e.causality.is_some(), "{}", e.label);
            }
        }
        for (i, a) in g.elements.iter().enumerate() {
            for b in &g.elements[i + 1..] {
                let apart =
                    (a.x - b.x).abs() >= (a.width + b.width) / 2.0 - 1e-6 || (a.y - b.y).abs() >= (a.height + b.height) / 2.0 - 1e-6;
                assert!(apart, "{} overlaps {}\n{}", a.label, b.label, g.to_text());
            }
        }
        let _ = g.to_svg();
    }
    println!("random networks: {built} built, {refused} refused, {ruleless_count} with a loop or source conflict");
    assert!(built > 1000, "built {built}, refused {refused}");
}

/// The arm spring with parallel damping (`arm.spring_damping` = 40 N·s/m) and the saturating
/// inductor of exercise 5.
///
/// By hand: spring and damper in parallel share the relative velocity v_nut − v_arm and their
/// forces add, so the spring's 0-junction (its force) bonds to a 1-junction of the relative
/// velocity carrying `C: arm.spring` and `R: arm.spring`. SCAP: the C is free → integral (it
/// receives v_rel, gives k·δ), the R then receives v_rel too (F_d = d·v_rel); the 1-junction's
/// flow comes from the 0-junction. Still 5 states. The saturating coil is one nonlinear I:
/// its state is p = Φ/k₃ with Φ = k₁·atan(k₂·i).
#[test]
fn a_damped_spring_and_a_saturating_inductor() {
    let s = Scenario::RobotCurrentStep;
    let mut p = s.parameters();
    p.set(crate::params::ParamKey::ArmSpringDamping, 40.0).unwrap();
    let g = BondGraph::from_network(&robot::network(&p, &s.fidelity()).unwrap()).unwrap();
    let relative = junction(&g, ElementKind::One, &["0", "arm.spring"]);
    let parts: Vec<ElementKind> = g.neighbours(relative).iter().map(|&k| g.elements[k].kind).collect();
    assert_eq!(parts.iter().filter(|k| **k == ElementKind::C).count(), 1);
    assert_eq!(parts.iter().filter(|k| **k == ElementKind::R).count(), 1);
    let r = g
        .neighbours(relative)
        .into_iter()
        .find(|&k| g.elements[k].kind == ElementKind::R)
        .unwrap();
    assert_eq!(g.elements[r].causality, Some(Causality::FlowIn));
    assert_eq!(g.elements[r].parameter.as_ref().map(|p| p.value), Some(40.0));
    assert_eq!(causality(&g, "arm.spring", ElementKind::C), Causality::Integral);
    assert_eq!(g.states.len(), 5);
    // the force junction: the screw's TF, the relative velocity's 1 and the arm's 1
    let force = junction(&g, ElementKind::Zero, &["screw.gear", "1"]);
    assert_eq!(g.neighbours(force).len(), 3);
    assert!(g.neighbours(force).contains(&relative));

    let g = graph_of(Scenario::MotorNonlinearInductor);
    let l = element(&g, "motor.L(i)", ElementKind::I);
    assert_eq!(l.causality, Some(Causality::Integral));
    assert!(l.parameter.as_ref().is_some_and(|p| p.law.starts_with("nonlinear I")));
    let st = g.states.iter().find(|s| s.component == "motor.L(i)").unwrap();
    assert!(st.quantity.contains("Φ = k₁·atan(k₂·i)") && st.unit == "V·s", "{st:?}");
}

/// A block-driven model: a speed loop on a shaft, ω_ref − ω through a gain into a `Torque`.
/// By hand: the torque source is an MSe on the shaft's 1-junction with the inertia I and the
/// bearing R (1{MSe, I, R}); the reference, the feedback, the gain and the speed sensor are
/// signal flow (signal parts, no bonds); one state, p of the shaft, in integral causality. The
/// composer's states: the shaft's φ (a pure integrator) and ω (matched to p).
#[test]
fn a_signal_driven_torque_is_a_modulated_source_and_the_blocks_are_signal_parts() {
    let src = r#"model SpeedLoop
  Modelica.Mechanics.Rotational.Components.Inertia shaft(J = 0.01);
  Modelica.Mechanics.Rotational.Components.Damper bearing(d = 0.1);
  Modelica.Mechanics.Rotational.Components.Fixed fixed;
  Modelica.Mechanics.Rotational.Sensors.SpeedSensor sensor;
  Modelica.Mechanics.Rotational.Sources.Torque drive;
  Modelica.Blocks.Sources.Step reference(height = 100);
  Modelica.Blocks.Math.Feedback error;
  Modelica.Blocks.Continuous.Integrator controller(k = 0.5);
equation
  connect(reference.y, error.u1);
  connect(sensor.w, error.u2);
  connect(error.y, controller.u);
  connect(controller.y, drive.tau);
  connect(drive.flange, shaft.flange_a);
  connect(shaft.flange_b, sensor.flange);
  connect(shaft.flange_b, bearing.flange_a);
  connect(bearing.flange_b, fixed.flange);
end SpeedLoop;
"#;
    let model = crate::modelica::import(src, None).unwrap();
    let g = BondGraph::from_network(&model.network).unwrap();
    let j = junction(&g, ElementKind::One, &["drive", "shaft", "bearing"]);
    assert_eq!(g.elements[j].kind, ElementKind::One);
    assert_eq!(causality(&g, "shaft", ElementKind::I), Causality::Integral);
    assert_eq!(state_names(&g), ["shaft.p"].into_iter().collect());
    let parts: BTreeSet<&str> = g.signal_parts.iter().map(|p| p.component.as_str()).collect();
    assert_eq!(parts, ["controller", "error", "reference", "sensor"].into_iter().collect());
    let integrator = g.signal_parts.iter().find(|p| p.component == "controller").unwrap();
    assert_eq!(integrator.states, ["controller.y"]);
    // the composer's integrator state is explained as a signal state
    let row = g
        .comparison
        .rows
        .iter()
        .find(|r| r.composer.as_deref() == Some("controller.y"))
        .unwrap();
    assert!(!row.matched && row.explanation.contains("signal block"), "{}", row.explanation);
}

/// A signal-driven current source is an MSf: it imposes the loop current, so an inductor it
/// drives is in derivative causality, as under the ideal current source (Preparation 5).
#[test]
fn a_signal_current_is_a_modulated_flow_source() {
    let src = r#"model Driven
  Modelica.Blocks.Sources.Step s(height = 2);
  Modelica.Electrical.Analog.Sources.SignalCurrent source;
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 2);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 0.1);
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(s.y, source.i);
  connect(source.n, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, source.p);
  connect(source.p, ground.p);
end Driven;
"#;
    let model = crate::modelica::import(src, None).unwrap();
    let g = BondGraph::from_network(&model.network).unwrap();
    assert_eq!(count(&g, ElementKind::MSf), 1);
    assert_eq!(causality(&g, "inductor", ElementKind::I), Causality::Derivative);
    assert!(state_names(&g).is_empty());
}
