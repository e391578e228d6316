//! Property test over the workbench's edits: any sequence of edits a user can make — place any
//! class anywhere, connect any two ports, remove, rename to any text, type any parameter text,
//! make a subsystem of any selection, undo, redo — leaves a document that checks, simulates or
//! says why, prints to text that opens again as the same document, and never panics.

use measbot_sim::modelica::msl::CLASSES;
use measbot_sim::workbench::{simulate, Document, Editor};
use proptest::prelude::*;

#[path = "support/seeded.rs"]
mod seeded;

#[derive(Clone, Debug)]
enum Op {
    Add(usize, i16, i16),
    Connect(usize, usize, usize, usize),
    Remove(usize),
    Rename(usize, String),
    Param(usize, usize, String),
    Subsystem(Vec<usize>, String),
    Move(usize, i16, i16),
    Rotate(usize),
    Flip(usize),
    Undo,
    Redo,
}

fn op() -> impl Strategy<Value = Op> {
    let text = prop_oneof![
        "[a-zA-Z_][a-zA-Z0-9_]{0,8}".prop_map(|s| s),
        any::<String>(),
        Just("1e300*1e300".to_string()),
        Just("2*Rhalf".to_string()),
        Just("-0".to_string()),
        Just("0".to_string()),
        Just("1/0".to_string()),
    ];
    prop_oneof![
        4 => (0..CLASSES.len(), -100i16..100, -100i16..100).prop_map(|(c, x, y)| Op::Add(c, x, y)),
        4 => (0..20usize, 0..4usize, 0..20usize, 0..4usize).prop_map(|(a, p, b, q)| Op::Connect(a, p, b, q)),
        1 => (0..20usize).prop_map(Op::Remove),
        1 => (0..20usize, text.clone()).prop_map(|(c, s)| Op::Rename(c, s)),
        2 => (0..20usize, 0..6usize, text.clone()).prop_map(|(c, p, s)| Op::Param(c, p, s)),
        1 => (proptest::collection::vec(0..20usize, 1..4), text).prop_map(|(v, s)| Op::Subsystem(v, s)),
        1 => (0..20usize, -30i16..30, -30i16..30).prop_map(|(c, x, y)| Op::Move(c, x, y)),
        1 => (0..20usize).prop_map(Op::Rotate),
        1 => (0..20usize).prop_map(Op::Flip),
        1 => Just(Op::Undo),
        1 => Just(Op::Redo),
    ]
}

fn apply(e: &mut Editor, op: &Op) {
    let comps = e.doc().components();
    let name = |k: usize| comps.get(k % comps.len().max(1)).map(|c| c.name.clone());
    // every refusal is an error value; the edit either applies whole or not at all
    match op {
        Op::Add(c, x, y) => {
            e.edit(|d| Ok(d.add(&CLASSES[*c], [f64::from(*x), f64::from(*y)]))).ok();
        }
        Op::Connect(a, p, b, q) => {
            let port = |k: usize, j: usize| {
                let c = comps.get(k % comps.len().max(1))?;
                let p = c.ports.get(j % c.ports.len().max(1))?;
                Some(c.port_ref(&p.name))
            };
            if let (Some(x), Some(y)) = (port(*a, *p), port(*b, *q)) {
                e.edit(|d| d.connect(&x, &y)).ok();
            }
        }
        Op::Remove(c) => {
            if let Some(n) = name(*c) {
                e.edit(|d| {
                    d.remove(&[n]);
                    Ok(())
                })
                .ok();
            }
        }
        Op::Rename(c, s) => {
            if let Some(n) = name(*c) {
                e.edit(|d| d.rename(&n, s)).ok();
            }
        }
        Op::Param(c, p, s) => {
            if let Some(comp) = comps.get(*c % comps.len().max(1)) {
                if let Some(param) = comp.params.get(*p % comp.params.len().max(1)) {
                    let (n, pn) = (comp.name.clone(), param.name.clone());
                    e.edit(|d| d.set_param_text(&n, &pn, s)).ok();
                }
            }
        }
        Op::Subsystem(v, s) => {
            let mut names: Vec<String> = v.iter().filter_map(|k| name(*k)).collect();
            names.sort();
            names.dedup();
            let exposed = e.doc().boundary_ports(&names);
            e.edit(|d| d.make_subsystem(&names, s, &exposed)).ok();
        }
        Op::Move(c, x, y) => {
            if let Some(n) = name(*c) {
                e.edit(|d| d.move_by(&[n], [f64::from(*x), f64::from(*y)])).ok();
            }
        }
        Op::Rotate(c) => {
            if let Some(n) = name(*c) {
                e.edit(|d| d.rotate(&n)).ok();
            }
        }
        Op::Flip(c) => {
            if let Some(n) = name(*c) {
                e.edit(|d| d.flip(&n)).ok();
            }
        }
        Op::Undo => {
            e.undo();
        }
        Op::Redo => {
            e.redo();
        }
    }
}

proptest! {
    #![proptest_config(seeded::config(256))]

    #[test]
    fn any_edit_sequence_checks_prints_and_reopens(ops in proptest::collection::vec(op(), 1..40)) {
        let mut e = Editor::new(Document::new("Lab", "Fuzz"));
        for op in &ops {
            apply(&mut e, op);
        }
        let doc = e.doc();
        let check = doc.check();
        if let (true, Some(model)) = (check.is_ok(), check.model.as_ref()) {
            // a short horizon: the property is "no panic, no silent non-finite number"
            match simulate(model, &[], 0.01, 1e-3) {
                Ok(run) => {
                    for c in &run.simulation.channels {
                        prop_assert!(c.values.iter().all(|v| v.is_finite()), "{} not finite", c.name);
                    }
                }
                Err(err) => prop_assert!(!err.to_string().is_empty()),
            }
        } else {
            prop_assert!(check.findings.iter().any(|f| !f.text.is_empty()) || check.model.is_none());
        }
        let text = doc.text();
        let again = Document::open(&text);
        prop_assert!(again.is_ok(), "the saved text does not open: {:?}\n{}", again.err(), text);
        let again = again.unwrap_or_else(|_| Document::new("Lab", "Fuzz"));
        prop_assert_eq!(again.components(), doc.components());
        prop_assert_eq!(again.text(), text);
    }
}

/// The ops above build real models: a source, a resistor, an inductor and a ground placed and
/// wired by ops simulate (so the property is not about empty documents only).
#[test]
fn the_ops_build_a_model_that_simulates() {
    let idx = |path: &str| CLASSES.iter().position(|c| c.path == path).expect("in the table");
    let mut e = Editor::new(Document::new("Lab", "Fuzz"));
    for (k, p) in [
        "Modelica.Electrical.Analog.Sources.StepVoltage",
        "Modelica.Electrical.Analog.Basic.Resistor",
        "Modelica.Electrical.Analog.Basic.Inductor",
        "Modelica.Electrical.Analog.Basic.Ground",
    ]
    .iter()
    .enumerate()
    {
        apply(&mut e, &Op::Add(idx(p), 30 * k as i16, 0));
    }
    // source.p–resistor.p, resistor.n–inductor.p, inductor.n–ground.p, source.n–ground.p
    for (a, p, b, q) in [(0, 0, 1, 0), (1, 1, 2, 0), (2, 1, 3, 0), (0, 1, 3, 0)] {
        apply(&mut e, &Op::Connect(a, p, b, q));
    }
    let check = e.doc().check();
    assert!(check.is_ok(), "{:?}", check.findings);
    let run = simulate(check.model.as_ref().expect("imports"), &[], 0.01, 1e-3).expect("simulates");
    assert!(!run.simulation.channels.is_empty());
}
