//! The sequential causality assignment procedure (SCAP) on the simplified structure.
//!
//! Each bond gets a causal stroke at the element that receives its effort. The junction rules:
//! at a 0-junction exactly one bond brings the effort in (stroke at the junction), at a
//! 1-junction exactly one bond brings the flow in (stroke away from the junction); a TF passes
//! the stroke through (one stroke at it, one away), a GY turns it (both at it or both away).
//!
//! 1. Every source gets its causality (Se, MSe give effort: stroke away; Sf gives flow: stroke
//!    at the Sf), each followed by propagation through the rules.
//! 2. The storages, one at a time in the network's order: a storage whose bond is still free
//!    gets integral causality (I: stroke at the I, it integrates its effort, p = ∫e dt; C:
//!    stroke at the junction, q = ∫f dt), followed by propagation. A storage whose bond was
//!    already fixed by an earlier source or storage may end up in derivative causality: it is
//!    marked, with the element that fixed it and the reason.
//! 3. The R's whose bond is still free (e = R·f), with propagation.
//! 4. Bonds still free (an algebraic loop) are chosen arbitrarily and reported.
//!
//! The states follow: p of each I and q of each C in integral causality.

use super::build::Structure;
use super::{Bond, BondDomain, BondGraph, BondState, Causality, Conflict, ConflictKind, Element, ElementKind, StateComparison, StrokeEnd};
use crate::error::SimError;

struct Scap<'a> {
    elements: &'a [Element],
    bonds: &'a [(usize, usize, BondDomain)],
    at: Vec<Vec<usize>>,
    /// The element receiving each bond's effort, once assigned.
    effort_to: Vec<Option<usize>>,
    /// The source or storage whose assignment fixed each bond.
    cause: Vec<Option<usize>>,
}

impl Scap<'_> {
    fn other(&self, b: usize, n: usize) -> usize {
        let (f, t, _) = self.bonds[b];
        if f == n {
            t
        } else {
            f
        }
    }

    /// Whether bond b, assigned, brings the junction n's common variable in.
    fn determines(&self, b: usize, n: usize) -> bool {
        match (self.elements[n].kind, self.effort_to[b]) {
            (ElementKind::Zero, Some(e)) => e == n,
            (ElementKind::One, Some(e)) => e != n,
            _ => false,
        }
    }

    fn set(&mut self, b: usize, effort_to: usize, cause: Option<usize>) {
        if self.effort_to[b].is_some() {
            return;
        }
        self.effort_to[b] = Some(effort_to);
        self.cause[b] = cause;
        let (f, t, _) = self.bonds[b];
        self.propagate(f, cause);
        self.propagate(t, cause);
    }

    fn propagate(&mut self, n: usize, cause: Option<usize>) {
        let at = self.at[n].clone();
        match self.elements[n].kind {
            ElementKind::Zero | ElementKind::One => {
                let junction = self.elements[n].kind;
                let determining = at.iter().filter(|&&b| self.determines(b, n)).count();
                let free: Vec<usize> = at.iter().copied().filter(|&b| self.effort_to[b].is_none()).collect();
                // the effort (0) or flow (1) the junction passes on to its free bonds
                let passed_on = |s: &Self, b: usize| if junction == ElementKind::Zero { s.other(b, n) } else { n };
                let bringing_in = |s: &Self, b: usize| if junction == ElementKind::Zero { n } else { s.other(b, n) };
                if determining >= 1 {
                    for b in free {
                        let e = passed_on(self, b);
                        self.set(b, e, cause);
                    }
                } else if let [b] = free[..] {
                    let e = bringing_in(self, b);
                    self.set(b, e, cause);
                }
            }
            ElementKind::TF | ElementKind::GY => {
                let [b1, b2] = at[..] else { return };
                let (known, free) = match (self.effort_to[b1], self.effort_to[b2]) {
                    (Some(_), None) => (b1, b2),
                    (None, Some(_)) => (b2, b1),
                    _ => return,
                };
                let into_known = self.effort_to[known] == Some(n);
                let into_free = if self.elements[n].kind == ElementKind::TF {
                    !into_known
                } else {
                    into_known
                };
                let e = if into_free { n } else { self.other(free, n) };
                self.set(free, e, cause);
            }
            _ => {}
        }
    }
}

/// Noun for the energy variable of a storage in its domain.
fn energy_variable(e: &Element) -> &'static str {
    match (e.kind, e.domain) {
        (ElementKind::I, BondDomain::Electrical) => "flux linkage",
        (ElementKind::I, BondDomain::Rotational) => "angular momentum",
        (ElementKind::I, BondDomain::Translational) => "momentum",
        (_, BondDomain::Rotational) => "angular deflection",
        _ => "deflection",
    }
}

fn name(e: &Element) -> &str {
    e.component.as_deref().unwrap_or(e.label.as_str())
}

/// Why storage `x` ended in derivative causality, fixed by `by` (a source or a storage).
fn explain(x: &Element, by: &Element, shared_junction: bool) -> (ConflictKind, String) {
    let (xn, bn) = (name(x), name(by));
    if by.kind.is_source() {
        let text = if x.kind == ElementKind::I && x.domain == BondDomain::Electrical && by.kind.imposes_flow() {
            format!(
                "{xn} is in derivative causality: the ideal current source ({bn}) imposes the loop current i on the 1-junction it shares with the inductor, so the inductor cannot integrate its voltage — its voltage L·di/dt is algebraic, a derivative of the source current (infinite at a current step), and it has no state. This is Preparation 5's problem with an ideal current source and an inductance, and why measbot's composer refuses this model: leave the inductance out (the lab's choice) or drive the motor with a voltage source or the current controller"
            )
        } else {
            let what = if by.kind.imposes_flow() { "flow" } else { "effort" };
            format!(
                "{xn} is in derivative causality: the source {bn} imposes the {what} that {xn} would integrate, so its {} follows the source algebraically and it has no state",
                energy_variable(x)
            )
        };
        return (ConflictKind::ImposedBySource, text);
    }
    let text = match (x.kind, by.kind, x.domain, by.domain) {
        (ElementKind::I, ElementKind::I, BondDomain::Electrical, BondDomain::Electrical) => format!(
            "{xn} is in derivative causality: the inductors {bn} and {xn} are in series — one 1-junction, one current i — and {bn}, given integral causality first, already sets that current. {xn}'s flux linkage L·i is then fixed by {bn}'s state and its voltage L·di/dt is algebraic: the two inductors have one state, not two (seed 001, exercise 4). Replacing them by one inductor L = L₁ + L₂ removes the conflict; the composer does just that and keeps the one current i as the state"
        ),
        (ElementKind::I, ElementKind::I, _, _) => format!(
            "{xn} is in derivative causality: it moves rigidly with {bn} ({}), whose momentum, given integral causality first, already sets the velocity. {xn}'s {} is then fixed by {bn}'s: one state for both. The composer merges them into one body with the inertias reflected to {bn}",
            if shared_junction {
                "the same velocity, one 1-junction"
            } else {
                "coupled through a rigid transmission"
            },
            energy_variable(x)
        ),
        (ElementKind::C, ElementKind::C, _, _) => format!(
            "{xn} is in derivative causality: {bn} (integral causality, chosen first) already fixes its deflection rate — springs with nothing between them carry one force — so the two have one state"
        ),
        _ => format!(
            "{xn} is in derivative causality: {bn} (integral causality, chosen first) already fixes the variable {xn} would integrate, so its {} is algebraic and it has no state of its own",
            energy_variable(x)
        ),
    };
    (ConflictKind::DependentStorage, text)
}

/// The state of a storage in integral causality.
fn state_of(e: &Element) -> BondState {
    let c = name(e).to_string();
    let nonlinear = e.parameter.as_ref().is_some_and(|p| p.law.starts_with("nonlinear"));
    let (suffix, quantity, unit, gives) = match (e.kind, e.domain) {
        (ElementKind::I, BondDomain::Electrical) if nonlinear => (
            "p",
            format!("flux linkage p = Φ/k₃ of {c} (Φ = k₁·atan(k₂·i))"),
            "V·s",
            "current i = tan(k₃·p/k₁)/k₂ [A]".to_string(),
        ),
        (ElementKind::I, BondDomain::Electrical) => ("p", format!("flux linkage p = L·i of {c}"), "V·s", "current i = p/L [A]".into()),
        (ElementKind::I, BondDomain::Rotational) => (
            "p",
            format!("angular momentum p = J·ω of {c}"),
            "N·m·s",
            "angular velocity ω = p/J [rad/s]".into(),
        ),
        (ElementKind::I, BondDomain::Translational) => ("p", format!("momentum p = m·v of {c}"), "N·s", "velocity v = p/m [m/s]".into()),
        (_, BondDomain::Rotational) => (
            "q",
            format!("angular deflection q = δ of {c}"),
            "rad",
            "torque τ = k·δ [N·m]".into(),
        ),
        (_, BondDomain::Translational) => ("q", format!("deflection q = δ of {c}"), "m", "force F = k·δ [N]".into()),
        (_, BondDomain::Electrical) => ("q", format!("charge q of {c}"), "A·s", "voltage u = q/C [V]".into()),
    };
    BondState {
        name: format!("{c}.{suffix}"),
        element: e.id,
        component: c,
        quantity,
        unit: unit.into(),
        gives,
    }
}

/// Runs SCAP on the structure and derives states and conflicts.
pub(crate) fn assign(s: Structure) -> Result<BondGraph, SimError> {
    let Structure {
        mut elements,
        bonds,
        mut notes,
        signal_parts,
    } = s;
    let mut at = vec![Vec::new(); elements.len()];
    for (k, &(f, t, _)) in bonds.iter().enumerate() {
        at[f].push(k);
        at[t].push(k);
    }
    for e in &elements {
        if !e.kind.is_junction() && !e.kind.is_two_port() && at[e.id].len() > 1 {
            return Err(SimError::invalid_model(
                name(e),
                format!(
                    "a one-port {} with {} bonds: the junction structure is inconsistent",
                    e.kind.symbol(),
                    at[e.id].len()
                ),
            ));
        }
        if e.kind.is_two_port() && at[e.id].len() != 2 {
            return Err(SimError::invalid_model(
                name(e),
                format!("the {} has {} bonds instead of 2", e.kind.symbol(), at[e.id].len()),
            ));
        }
    }
    let mut scap = Scap {
        elements: &elements,
        bonds: &bonds,
        at,
        effort_to: vec![None; bonds.len()],
        cause: vec![None; bonds.len()],
    };
    let mut conflicts = Vec::new();
    // 1. sources
    for e in elements.iter().filter(|e| e.kind.is_source()) {
        let Some(&b) = scap.at[e.id].first() else { continue };
        let wanted = if e.kind.imposes_flow() { e.id } else { scap.other(b, e.id) };
        match scap.effort_to[b] {
            None => scap.set(b, wanted, Some(e.id)),
            Some(got) if got != wanted => {
                let by = scap.cause[b].map(|c| name(&elements[c]).to_string()).unwrap_or_default();
                let what = if e.kind.imposes_flow() { "flow" } else { "effort" };
                conflicts.push(Conflict {
                    kind: ConflictKind::Sources,
                    element: e.id,
                    components: vec![name(e).to_string(), by.clone()],
                    explanation: format!(
                        "{} cannot impose its {what}: {by} already imposes it at the same junction (two ideal sources fixing one variable, e.g. two current sources in series): no model can satisfy both",
                        name(e)
                    ),
                });
            }
            Some(_) => {}
        }
    }
    // 2. storages, one at a time, preferring integral causality
    for e in elements.iter().filter(|e| e.kind.is_storage()) {
        let Some(&b) = scap.at[e.id].first() else { continue };
        if scap.effort_to[b].is_none() {
            let integral = if e.kind == ElementKind::I { e.id } else { scap.other(b, e.id) };
            scap.set(b, integral, Some(e.id));
        }
    }
    // 3. resistors: e = R·f
    for e in elements.iter().filter(|e| e.kind == ElementKind::R) {
        let Some(&b) = scap.at[e.id].first() else { continue };
        let junction = scap.other(b, e.id);
        scap.set(b, junction, Some(e.id));
    }
    // 4. whatever is still free: an algebraic loop
    for (b, &(f, t, _)) in bonds.iter().enumerate() {
        if scap.effort_to[b].is_none() {
            scap.set(b, t, None);
            conflicts.push(Conflict {
                kind: ConflictKind::AlgebraicLoop,
                element: f,
                components: [f, t].iter().filter_map(|&k| elements[k].component.clone()).collect(),
                explanation: format!(
                    "the bond {} → {} got no causality from sources, storages or resistors (an algebraic loop): its causality was chosen arbitrarily",
                    elements[f].label, elements[t].label
                ),
            });
        }
    }
    // every junction's variable set by exactly one bond, or the loop that prevents it said
    for j in elements.iter().filter(|e| e.kind.is_junction()) {
        let setting = scap.at[j.id].iter().filter(|&&b| scap.determines(b, j.id)).count();
        if setting != 1 {
            let (what, names) = if j.kind == ElementKind::Zero {
                ("effort", "0")
            } else {
                ("flow", "1")
            };
            let components: Vec<String> = scap.at[j.id]
                .iter()
                .filter_map(|&b| elements[scap.other(b, j.id)].component.clone())
                .collect();
            conflicts.push(Conflict {
                kind: ConflictKind::OverDetermined,
                element: j.id,
                components: components.clone(),
                explanation: format!(
                    "a {names}-junction ({}) gets its common {what} from {setting} bonds instead of one: a loop in the junction structure with no storage to break it (e.g. a spring or gear with both ends on one massless node), so no causality satisfies it",
                    if components.is_empty() { "between junctions".to_string() } else { components.join(", ") }
                ),
            });
        }
    }
    let effort_to: Vec<usize> = scap.effort_to.iter().map(|e| e.unwrap_or(usize::MAX)).collect();
    let cause = scap.cause.clone();
    let at = scap.at.clone();
    // the causality of each one-port, the states, the storages in derivative causality
    let mut states = Vec::new();
    for k in 0..elements.len() {
        let kind = elements[k].kind;
        if kind.is_junction() || kind.is_two_port() {
            continue;
        }
        let Some(&b) = at[k].first() else {
            if kind.is_storage() {
                elements[k].causality = Some(Causality::Integral);
                states.push(state_of(&elements[k]));
            }
            continue;
        };
        let receives_effort = effort_to[b] == k;
        let causality = match kind {
            ElementKind::I if receives_effort => Causality::Integral,
            ElementKind::C if !receives_effort => Causality::Integral,
            ElementKind::I | ElementKind::C => Causality::Derivative,
            _ if receives_effort => Causality::EffortIn,
            _ => Causality::FlowIn,
        };
        elements[k].causality = Some(causality);
        match causality {
            Causality::Integral => states.push(state_of(&elements[k])),
            Causality::Derivative => {
                let by = cause[b].unwrap_or(k);
                let junction = bonds[b].0 + bonds[b].1 - k;
                let shared = at[junction].iter().any(|&c| {
                    let o = if bonds[c].0 == junction { bonds[c].1 } else { bonds[c].0 };
                    o == by
                });
                let (kind, text) = explain(&elements[k], &elements[by], shared);
                elements[k].note = Some(text.clone());
                conflicts.push(Conflict {
                    kind,
                    element: k,
                    components: vec![name(&elements[k]).to_string(), name(&elements[by]).to_string()],
                    explanation: text,
                });
            }
            _ => {}
        }
    }
    for st in &states {
        let e = &mut elements[st.element];
        e.note = Some(format!("state {} [{}]: {} → {}", st.name, st.unit, st.quantity, st.gives));
    }
    if conflicts.iter().all(|c| c.kind != ConflictKind::AlgebraicLoop) && !bonds.is_empty() {
        notes.push(format!(
            "SCAP: every bond's causality followed from the sources, the storages and the resistors ({} bonds)",
            bonds.len()
        ));
    }
    let bonds = bonds
        .iter()
        .enumerate()
        .map(|(k, &(from, to, domain))| Bond {
            id: k,
            from,
            to,
            domain,
            stroke: if effort_to[k] == from { StrokeEnd::From } else { StrokeEnd::To },
        })
        .collect();
    Ok(BondGraph {
        title: String::new(),
        elements,
        bonds,
        states,
        conflicts,
        signal_parts,
        notes,
        comparison: StateComparison {
            rows: Vec::new(),
            composer_error: None,
            differences: Vec::new(),
        },
        width: 0.0,
        height: 0.0,
    })
}
