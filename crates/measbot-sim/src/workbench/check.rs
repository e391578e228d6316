//! Check model: what the composer makes of the diagram, updated on every edit — equations
//! and unknowns, the states it chose and why, and every problem in words naming the
//! component. The same import and composer as `measbot-cli simulate --model`.

use super::document::{Document, Kind};
use crate::compile::{compile_file, prefer_importers_message, CompiledModel};
use crate::compose::{StateInfo, System};
use crate::elements::PortKind;
use crate::modelica::msl::ClassRole;
use crate::modelica::{import_file, ImportedModel};
use std::rc::Rc;

/// A problem with its place: `what (line 7, column 5)`.
fn located(problem: &dyn std::fmt::Display, line: usize, column: usize) -> String {
    if line > 0 {
        format!("{problem} (line {line}, column {column})")
    } else {
        problem.to_string()
    }
}

/// How serious a [`Finding`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// The model cannot be simulated.
    Error,
    /// It can, but probably not as meant (an open port).
    Warning,
}

/// One finding of the check.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// Error or warning.
    pub severity: Severity,
    /// The component, port or connection concerned (empty for the whole model).
    pub element: String,
    /// What is wrong, in words.
    pub text: String,
}

/// The check of a document's model.
#[derive(Clone, Debug)]
pub struct Check {
    /// Errors first, then warnings.
    pub findings: Vec<Finding>,
    /// Connector variables (a potential and a flow per port of the flattened model) — the
    /// unknowns at the connectors.
    pub unknowns: usize,
    /// Equations at the connectors: one per port from its component (every MSL component is
    /// balanced) and, per connection set of k ports, k − 1 equal potentials and one flow sum
    /// (an open port: its flow is 0).
    pub equations: usize,
    /// The states the composer chose, each with its reason.
    pub states: Vec<StateInfo>,
    /// The imported model, when it imports.
    pub model: Option<ImportedModel>,
    /// The composed system, when it composes.
    pub system: Option<System>,
    /// The model compiled from its equations ([`crate::compile`]), when the importer does not
    /// map it (equations, `extends`, the student's own components) and the compiler takes it.
    pub compiled: Option<Rc<CompiledModel>>,
}

impl Check {
    /// Whether the model can be simulated (no error).
    pub fn is_ok(&self) -> bool {
        (self.system.is_some() || self.compiled.is_some()) && !self.findings.iter().any(|f| f.severity == Severity::Error)
    }

    /// The errors.
    pub fn errors(&self) -> impl Iterator<Item = &Finding> {
        self.findings.iter().filter(|f| f.severity == Severity::Error)
    }
}

impl Document {
    /// Checks the edited model (see the [module documentation](self)).
    pub fn check(&self) -> Check {
        let mut findings = Vec::new();
        let comps = self.components();
        let wires = self.wires();
        // open ports of this model's diagram
        for c in &comps {
            if matches!(c.kind, Kind::Table(k) if matches!(k.role, ClassRole::Connector(_))) && self.class_is_top() {
                findings.push(Finding {
                    severity: Severity::Warning,
                    element: c.name.clone(),
                    text: "a connector at the top level is only useful in a subsystem".into(),
                });
            }
            for p in &c.ports {
                let r = c.port_ref(&p.name);
                // an output that feeds nothing is fine: its value can still be plotted
                let dangling_output = p.kind == PortKind::Signal(crate::elements::SignalDirection::Output);
                if !dangling_output && !wires.iter().any(|w| w.a == r || w.b == r) {
                    let what = match p.kind {
                        PortKind::Pin => "no current flows through it (the circuit is open there)",
                        PortKind::Flange(_) => "a free end: no force or torque acts there",
                        PortKind::Signal(crate::elements::SignalDirection::Input) => {
                            "an input needs a line from an output (a block's y or a sensor)"
                        }
                        PortKind::Signal(crate::elements::SignalDirection::Output) => "",
                    };
                    findings.push(Finding {
                        severity: Severity::Warning,
                        element: r,
                        text: format!("unconnected {}: {what}", p.kind.describe()),
                    });
                }
            }
        }
        let mut unknowns = 0;
        let mut equations = 0;
        let mut states = Vec::new();
        let mut system = None;
        let mut compiled = None;
        let model = match import_file(&self.file, Some(&self.class), &[]) {
            Ok(m) => Some(m),
            Err(e) => {
                match compile_file(&self.file, Some(&self.class), &[]) {
                    Ok(c) => {
                        unknowns = c.structure.vars.len();
                        equations = unknowns;
                        compiled = Some(Rc::new(c));
                    }
                    Err(ce) => {
                        let (element, text) = if prefer_importers_message(&e, &ce) {
                            (e.element.clone(), located(&e.problem, e.line, e.column))
                        } else {
                            (ce.element.clone(), located(&ce.problem, ce.line, ce.column))
                        };
                        findings.insert(
                            0,
                            Finding {
                                severity: Severity::Error,
                                element,
                                text,
                            },
                        );
                    }
                }
                None
            }
        };
        if let Some(m) = &model {
            // the connector-level count, over the flattened model
            // a flange or pin carries a potential and a flow, a signal port one value (its
            // line's driver gives the equation, each further port on the line an equality)
            let (mut physical, mut signal) = (m.sensors.len(), 0);
            for c in &m.components {
                for (_, kind) in c.class.ports {
                    match kind {
                        PortKind::Signal(_) => signal += 1,
                        _ => physical += 1,
                    }
                }
            }
            unknowns = 2 * physical + signal;
            equations = 2 * physical + signal;
            match m.compose() {
                Ok(sys) => {
                    states = sys.states.clone();
                    system = Some(sys);
                }
                // what the composer refuses that equations express (an algebraic loop): compiled
                Err(e) if e.is_outside_the_importer() => match compile_file(&self.file, Some(&self.class), &[]) {
                    Ok(c) => compiled = Some(Rc::new(c)),
                    Err(_compiler_refuses_too) => findings.insert(
                        0,
                        Finding {
                            severity: Severity::Error,
                            element: e.element.clone(),
                            text: e.problem.clone(),
                        },
                    ),
                },
                Err(e) => findings.insert(
                    0,
                    Finding {
                        severity: Severity::Error,
                        element: e.element.clone(),
                        text: e.problem.clone(),
                    },
                ),
            }
        }
        // a model the compiler took is simulated through it, not the importer's network
        let model = if compiled.is_some() { None } else { model };
        // the student's build path: the decomposition of the step's model, as advice (it never
        // stops a model that simulates)
        if let Some(step) = super::starters::step_of(self) {
            for f in super::decomposition::check(self, step, &crate::params::Parameters::default()).findings {
                findings.push(Finding {
                    severity: Severity::Warning,
                    element: f.element,
                    text: format!("{} (figure 1.3): {}", step.number(), f.text),
                });
            }
        }
        findings.sort_by_key(|f| f.severity != Severity::Error);
        Check {
            findings,
            unknowns,
            equations,
            states,
            model,
            system,
            compiled,
        }
    }

    /// Whether the edited model is the file's last model (the one simulated by default).
    fn class_is_top(&self) -> bool {
        self.file.last_model().is_some_and(|(p, _)| p == self.class)
    }
}
