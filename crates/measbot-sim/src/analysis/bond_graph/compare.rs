//! The bond graph's states next to the composer's (seed 001, exercise 3: "compare with the
//! choice in the bond graph. Are they the same?").
//!
//! Matched: the composer's loop current i ↔ p of the inductor in integral causality (i = p/L);
//! a body's velocity v_b ↔ p of its inertia in integral causality (v = p/M); a spring's
//! deflection δ ↔ q of its C (the same variable). The composer also carries each body's position
//! q_b as a pure integrator (no energy variable), merges rigidly connected inertias into one
//! body and series inductors into one current (where the bond graph has derivative causality),
//! and a PI controller's integral z (a signal state).

use super::{BondDomain, BondGraph, Causality, ComparisonRow, ElementKind, StateComparison};
use crate::compose::{Network, StateRole};

/// Compares the graph's states with those [`Network::compose`] chooses for the same network.
pub(crate) fn compare(graph: &BondGraph, net: &Network) -> StateComparison {
    let sys = match net.compose() {
        Ok(sys) => sys,
        Err(e) => {
            let mut differences = vec![format!(
                "the composer refuses this network ({e}), so it has no states to compare; the bond graph is drawn all the same"
            )];
            if let Some(c) = graph.conflicts.iter().find(|c| c.kind == super::ConflictKind::ImposedBySource) {
                differences.push(format!(
                    "the reason shows in the bond graph: {} is in derivative causality, imposed by {}",
                    c.components[0],
                    c.components.get(1).map(String::as_str).unwrap_or("a source")
                ));
            }
            return StateComparison {
                rows: graph
                    .states
                    .iter()
                    .map(|s| ComparisonRow {
                        bond_graph: Some(s.name.clone()),
                        composer: None,
                        composer_unit: None,
                        matched: false,
                        explanation: format!("{} — the composer refused the model", s.quantity),
                    })
                    .collect(),
                composer_error: Some(e.to_string()),
                differences,
            };
        }
    };
    let derivative = |domain: BondDomain| -> Vec<String> {
        graph
            .elements
            .iter()
            .filter(|e| e.kind == ElementKind::I && e.domain == domain && e.causality == Some(Causality::Derivative))
            .filter_map(|e| e.component.clone())
            .collect()
    };
    let mut used = vec![false; graph.states.len()];
    let mut rows = Vec::new();
    let mut positions = Vec::new();
    for (k, st) in sys.states.iter().enumerate() {
        let mut row = ComparisonRow {
            bond_graph: None,
            composer: Some(st.name.clone()),
            composer_unit: Some(st.unit.to_string()),
            matched: false,
            explanation: String::new(),
        };
        let find = |pred: &dyn Fn(&super::BondState) -> bool| graph.states.iter().position(pred);
        let matched = match st.role {
            StateRole::Current => {
                let found = find(&|s| {
                    let e = &graph.elements[s.element];
                    e.kind == ElementKind::I && e.domain == BondDomain::Electrical
                });
                let merged = derivative(BondDomain::Electrical);
                row.explanation = match found {
                    Some(j) if merged.is_empty() => format!(
                        "i = p/L: the composer integrates the current instead of the flux linkage of {}",
                        graph.states[j].component
                    ),
                    Some(j) => format!(
                        "i = p/L: the composer merges the series inductors {} + {} into one L = Σ L_k with one current; the bond graph keeps {} in integral causality and {} in derivative causality",
                        graph.states[j].component,
                        merged.join(" + "),
                        graph.states[j].component,
                        merged.join(", ")
                    ),
                    None => "the loop current: no inductor in integral causality in the bond graph".into(),
                };
                found
            }
            StateRole::Block => {
                row.explanation = "a state of a signal block (an integrator's output, a transfer function's x_scaled): signal flow, not a bond-graph storage".into();
                None
            }
            StateRole::ControllerIntegral => {
                row.explanation = "the PI controller's integral z = ∫(i_ref − i) dt: a signal state of the controller (a signal part, not a bond-graph storage)".into();
                None
            }
            StateRole::BodyPosition => {
                positions.push(st.name.clone());
                row.explanation = "position: a pure integrator q̇ = v the composer keeps for positions (the arm's height); it stores no energy, so no bond-graph state".into();
                None
            }
            StateRole::BodyVelocity => {
                let body = sys.bodies.iter().find(|b| b.v == k);
                let members: Vec<String> = body.map(|b| b.members.clone()).unwrap_or_default();
                let found = find(&|s| graph.elements[s.element].kind == ElementKind::I && members.contains(&s.component));
                let others: Vec<String> = members
                    .iter()
                    .filter(|m| found.is_none_or(|j| graph.states[j].component != **m))
                    .cloned()
                    .collect();
                row.explanation = match found {
                    Some(j) if others.is_empty() => format!("v = p/M: velocity instead of the momentum of {}", graph.states[j].component),
                    Some(j) => format!(
                        "v = p/M: the composer merges the rigidly connected {} into one body (M = Σ J·ρ²); the bond graph keeps {} in integral and {} in derivative causality",
                        members.join(" + "),
                        graph.states[j].component,
                        others.join(", ")
                    ),
                    None => format!("velocity of the body {}: no inertia of it in integral causality", members.join(" + ")),
                };
                found
            }
            StateRole::SpringDeflection => {
                let spring = st.name.strip_suffix(".deflection").unwrap_or(&st.name);
                let found = find(&|s| graph.elements[s.element].kind == ElementKind::C && s.component == spring);
                row.explanation = if found.is_some() {
                    "δ = q: the same variable, the spring's deflection".into()
                } else {
                    format!("deflection of {spring}: its C is not in integral causality in the bond graph")
                };
                found
            }
        };
        if let Some(j) = matched {
            used[j] = true;
            row.bond_graph = Some(graph.states[j].name.clone());
            row.matched = true;
        }
        rows.push(row);
    }
    for (j, s) in graph.states.iter().enumerate() {
        if !used[j] {
            rows.push(ComparisonRow {
                bond_graph: Some(s.name.clone()),
                composer: None,
                composer_unit: None,
                matched: false,
                explanation: format!("{}: the composer has no state for it", s.quantity),
            });
        }
    }
    let matched = rows.iter().filter(|r| r.matched).count();
    let mut differences = vec![format!(
        "{} bond-graph states, {} composer states, {matched} matched",
        graph.states.len(),
        sys.states.len()
    )];
    if !positions.is_empty() {
        differences.push(format!(
            "the composer also carries {} body position{} ({}) as pure integrators: they store no energy, so the bond graph has no state for them",
            positions.len(),
            if positions.len() == 1 { "" } else { "s" },
            positions.join(", ")
        ));
    }
    for b in sys.bodies.iter().filter(|b| b.members.len() > 1) {
        differences.push(format!(
            "{} are rigidly connected: one body for the composer, one inertia in integral causality and {} in derivative causality in the bond graph",
            b.members.join(" + "),
            b.members.len() - 1
        ));
    }
    let merged = derivative(BondDomain::Electrical);
    if !merged.is_empty() {
        differences.push(format!(
            "the inductors in series are one current for the composer; the bond graph has {} in derivative causality (exercise 4)",
            merged.join(", ")
        ));
    }
    for n in &sys.notes {
        if n.starts_with("ideal current source") {
            differences.push(format!("composer: {n}"));
        }
    }
    StateComparison {
        rows,
        composer_error: None,
        differences,
    }
}
