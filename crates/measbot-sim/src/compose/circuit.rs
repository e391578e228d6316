//! Step 3, the electrical loop: the electrical components must form one series loop (the lab's
//! motor circuit, Figure 1.5: source → R → L → EMF → source), so one current i flows through
//! all of them. The loop is walked from the source's pin `p`; a component met at its pin `n`
//! carries −i from `p` to `n`, which flips the sign of an EMF (resistors and inductors do not
//! care). The result is a `SeriesLoop`, elements in the order they were added.

use super::netlist::{ElectricalKind, Netlist};
use super::rigid::{FlangeLocation, RigidBodies};
use crate::elements::{Inductor, Source};
use crate::error::SimError;

/// The EMF of a loop, as seen by the loop current.
#[derive(Clone, Debug)]
pub(crate) struct LoopEmf {
    /// k_τ with the sign of its orientation in the loop: back-EMF k·ω, torque k·i.
    pub constant: f64,
    /// Mechanical node of its flange.
    pub node: usize,
    /// Where that flange moves.
    pub location: FlangeLocation,
}

/// One series loop.
#[derive(Clone, Debug)]
pub(crate) struct SeriesLoop {
    /// Name of the source component.
    pub source_name: String,
    /// What drives the loop.
    pub source: Source,
    /// R of every resistor, in the order they were added.
    pub resistances: Vec<f64>,
    /// The inductors with their names.
    pub inductors: Vec<(String, Inductor)>,
    /// The EMF, if the loop drives a motor.
    pub emf: Option<LoopEmf>,
    /// The signal node that sets a `SignalVoltage`/`SignalCurrent` source.
    pub source_input: Option<usize>,
    /// Current sensors in the loop: (output signal node, +1 when the loop current flows
    /// through it from `p` to `n`, else −1).
    pub current_sensors: Vec<(usize, f64)>,
}

impl SeriesLoop {
    /// Finds the loop in the netlist (`None` without electrical components).
    pub fn find(list: &Netlist, rigid: Option<&RigidBodies>) -> Result<Option<SeriesLoop>, SimError> {
        let parts = &list.electrical;
        if parts.is_empty() {
            return Ok(None);
        }
        let pins = |node: usize| list.electrical_nodes[node].join(", ");
        let sources: Vec<(usize, Source)> = parts
            .iter()
            .enumerate()
            .filter_map(|(k, e)| match e.kind {
                ElectricalKind::Source(s) => Some((k, s)),
                _ => None,
            })
            .collect();
        let (source, drive) = match sources.as_slice() {
            [s] => *s,
            [] => {
                return Err(SimError::invalid_model(
                    &parts[0].name,
                    "the electrical loop has no source (add a voltage source, current source or current controller)",
                ))
            }
            [(a, _), (b, _), ..] => {
                return Err(SimError::invalid_model(
                    &parts[*b].name,
                    format!(
                        "a second source in the loop of {} (the composer handles one source per loop)",
                        parts[*a].name
                    ),
                ))
            }
        };
        let emfs: Vec<usize> = (0..parts.len())
            .filter(|&k| matches!(parts[k].kind, ElectricalKind::Emf(..)))
            .collect();
        if let [a, b, ..] = emfs.as_slice() {
            return Err(SimError::invalid_model(
                &parts[*b].name,
                format!(
                    "a second EMF in the loop of {} (the composer handles one motor per loop)",
                    parts[*a].name
                ),
            ));
        }
        // every node joins exactly two pins of two-pin components
        let mut degree = vec![0usize; list.electrical_nodes.len()];
        for e in parts {
            if e.p == e.n {
                return Err(SimError::invalid_model(
                    &e.name,
                    format!("its pins p and n are connected to each other ({})", pins(e.p)),
                ));
            }
            degree[e.p] += 1;
            degree[e.n] += 1;
        }
        for (node, &d) in degree.iter().enumerate() {
            match d {
                0 | 2 => {}
                1 => {
                    return Err(SimError::invalid_model(
                        &list.electrical_nodes[node][0],
                        "the pin is connected to no other component: the loop is open",
                    ))
                }
                _ => {
                    return Err(SimError::invalid_model(
                        pins(node),
                        format!("{d} components meet at this node: the composer handles one series loop only"),
                    ))
                }
            }
        }
        let grounded: Vec<usize> = list.grounds.iter().map(|g| g.1).collect();
        if let Some(&other) = grounded.iter().find(|&&g| g != grounded[0]) {
            return Err(SimError::invalid_model(
                pins(other),
                format!(
                    "a second ground node besides {}: the grounds would short-circuit part of the loop",
                    pins(grounded[0])
                ),
            ));
        }
        // walk the loop from the source's pin p; orientation +1 when a component is entered at p
        let mut orientation = vec![0.0f64; parts.len()];
        orientation[source] = 1.0;
        let mut node = parts[source].p;
        let mut current = source;
        loop {
            // every node has degree 2, so exactly one other component meets the current one here
            let Some(next) = (0..parts.len()).find(|&k| k != current && (parts[k].p == node || parts[k].n == node)) else {
                return Err(SimError::invalid_model(pins(node), "the loop is open at this node"));
            };
            if next == source {
                break;
            }
            let entered_at_p = parts[next].p == node;
            orientation[next] = if entered_at_p { 1.0 } else { -1.0 };
            node = if entered_at_p { parts[next].n } else { parts[next].p };
            current = next;
        }
        if let Some(k) = (0..parts.len()).find(|&k| orientation[k] == 0.0) {
            return Err(SimError::invalid_model(
                &parts[k].name,
                format!(
                    "not in the loop of the source {}: the composer handles one series loop only",
                    parts[source].name
                ),
            ));
        }
        let mut resistances = Vec::new();
        let mut inductors = Vec::new();
        let mut emf = None;
        let mut current_sensors = Vec::new();
        for (k, e) in parts.iter().enumerate() {
            match &e.kind {
                ElectricalKind::Resistor(r) => resistances.push(*r),
                &ElectricalKind::CurrentSensor(output) => current_sensors.push((output, orientation[k])),
                ElectricalKind::Inductor(l) => inductors.push((e.name.clone(), l.clone())),
                ElectricalKind::Source(_) => {}
                &ElectricalKind::Emf(m, node) => {
                    emf = Some(LoopEmf {
                        constant: if orientation[k] > 0.0 { m.constant } else { -m.constant },
                        node,
                        location: rigid.map(|r| r.locations[node]).unwrap_or(FlangeLocation::Fixed),
                    })
                }
            }
        }
        Ok(Some(SeriesLoop {
            source_name: parts[source].name.clone(),
            source: drive,
            resistances,
            inductors,
            emf,
            source_input: parts[source].signal,
            current_sensors,
        }))
    }
}
