//! The lab guide as data: every Preparation, Task and exercise of both lab texts (seed 000, the
//! OpenModelica edition, and seed 001, the earlier TSRT62 edition) in the lab's order, each with
//! its number(s), the question in measbot's words, what to do in measbot and a [`Setup`] that
//! prepares it; numeric checks against measbot's own values ([`check`]); the "why" answered
//! from the simulator's numbers ([`why`]); the static laws to draw ([`laws`]); and the plain
//! per-step record a report is written from ([`ReportStep`]).
//!
//! Where both editions ask the same thing, one step names both (`Task 11 · 001 S2 Ex. 5a`).
//! The expected values come from measbot's core (the data-sheet derivations of
//! [`crate::params`], the time constants, modes and limits of [`crate::analysis`]).

pub mod check;
pub mod figures;
pub mod friction;
pub mod laws;
mod steps;
pub mod why;

#[cfg(test)]
mod tests;

pub use check::{NumericCheck, Tolerance, Verdict};

use crate::error::SimError;
use crate::scenario::{Run, Scenario};
use crate::workbench::starters::BuildStep;
use crate::workbench::Document;
use std::collections::BTreeMap;

/// Where a step's setup leaves the student.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The Lab itself, with the run's plots beside the guide.
    Lab,
    /// The Scenarios mode: sliders, analysis panel, plots.
    Scenarios,
    /// The scenario as a diagram in the workbench (`motor-block-diagram`: Preparation 1's
    /// integrators, gains and sums).
    Workbench,
    /// The scenario's bond graph (window), beside the guide.
    BondGraph,
    /// The Scenarios mode with the Task 10 solver comparison computed.
    SolverComparison,
    /// The student's own model of a build step in the workbench: the starter opens their
    /// earlier steps' work (their build package) and adds only what the step needs and is
    /// missing ([`crate::workbench::starters::open_step`]).
    Build(BuildStep),
    /// measbot's finished model of a build step in the workbench ("show measbot's",
    /// [`crate::workbench::starters::measbots`]); the student's own is kept aside.
    Measbots(BuildStep),
}

/// What a step's button sets up: a scenario with settings (`key=value` as the CLI's `--set`),
/// shown where [`Target`] says.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// The scenario.
    pub scenario: Scenario,
    /// Settings applied after the scenario's defaults.
    pub settings: &'static [(&'static str, &'static str)],
    /// Where the student lands.
    pub target: Target,
}

impl Setup {
    /// The button's text (`Open motor-locked-rotor`, `Open robot-current-step in the workbench`).
    pub fn label(&self) -> String {
        let settings = if self.settings.is_empty() {
            String::new()
        } else {
            format!(
                " ({})",
                self.settings.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(", ")
            )
        };
        let name = self.scenario.name();
        match self.target {
            Target::Lab | Target::Scenarios => format!("Open {name}{settings}"),
            Target::Workbench if self.scenario == Scenario::MotorBlockDiagram => {
                "Open Preparation 1's block diagram in the workbench".into()
            }
            Target::Workbench => format!("Open {name} in the workbench{settings}"),
            Target::BondGraph => format!("Open the bond graph of {name}{settings}"),
            Target::SolverComparison => format!("Open {name}{settings} and compare the solvers"),
            Target::Build(step) => step.label().into(),
            Target::Measbots(step) => step.measbots_label().into(),
        }
    }

    /// The configured run.
    pub fn run(&self) -> Result<Run, SimError> {
        let mut run = Run::new(self.scenario);
        for (k, v) in self.settings {
            run.set(k, v)?;
        }
        Ok(run)
    }

    /// The diagram the workbench opens (Preparation 1's block diagram for `motor-block-diagram`,
    /// else the scenario's components), for [`Target::Workbench`].
    pub fn document(&self) -> Result<Document, String> {
        let run = self.run().map_err(|e| e.to_string())?;
        if self.scenario == Scenario::MotorBlockDiagram {
            crate::workbench::starters::preparation1_motor(&run.params, false).map_err(|e| e.to_string())
        } else {
            Document::from_run(&run).map_err(|e| e.to_string())
        }
    }
}

/// A figure a step shows beside its question.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Figure {
    /// Spring force against deflection, linear and tan law (seed 001 S2 ex. 6a).
    SpringLaws,
    /// Φ(i) and L(i) of the saturating coil with the run's current range (seed 001 S1 ex. 5).
    InductorLaws,
    /// What the assumed motor friction b_m does across its plausible range, and b_m from two
    /// points of the real data sheet's constant-current line (Preparation 4).
    MotorFriction,
}

/// One paragraph of a step's "why", with a setup that shows it when there is one.
#[derive(Clone, Debug)]
pub struct Why {
    /// The paragraph, with the simulator's numbers.
    pub text: String,
    /// What to open to see it (a limit crossed, a fidelity setting switched).
    pub show: Option<Setup>,
}

impl Why {
    fn text(text: String) -> Self {
        Why { text, show: None }
    }
}

/// One step of the guide.
#[derive(Clone, Debug)]
pub struct Step {
    /// Key of the step's saved answer (`task11`), unique.
    pub id: &'static str,
    /// Its number(s) in the lab texts (`Task 11 · 001 S2 Ex. 5a`).
    pub number: &'static str,
    /// The lab part (`Motor`, `Whole robot`).
    pub part: &'static str,
    /// Short title.
    pub title: &'static str,
    /// The question, in measbot's words.
    pub question: &'static str,
    /// What to do in measbot.
    pub in_measbot: &'static str,
    /// What the step's button sets up.
    pub setup: Setup,
    /// The numbers measbot checks.
    pub checks: Vec<NumericCheck>,
    /// The answer from the simulator's numbers (shown on request; empty where the question is
    /// the student's own design).
    pub why: Vec<Why>,
    /// A figure beside the question.
    pub figure: Option<Figure>,
}

/// The whole guide: the steps with the facts they were computed from.
#[derive(Clone, Debug)]
pub struct Guide {
    /// The steps in the lab's order.
    pub steps: Vec<Step>,
    /// The simulator's numbers the checks and why-texts quote.
    pub facts: why::Facts,
}

impl Guide {
    /// Builds the guide: simulates and analyses the lab's configurations once (the motor's
    /// time constants, the robot with the ideal current source and with a voltage drive).
    /// The Task 10 solver comparison is separate ([`why::task10_levels`]): it integrates the
    /// robot twelve times.
    pub fn new() -> Result<Guide, SimError> {
        let facts = why::Facts::compute()?;
        Ok(Guide {
            steps: steps::all(&facts),
            facts,
        })
    }

    /// The step with this id.
    pub fn step(&self, id: &str) -> Option<&Step> {
        self.steps.iter().find(|s| s.id == id)
    }

    /// Every numeric check of every step.
    pub fn checks(&self) -> impl Iterator<Item = &NumericCheck> {
        self.steps.iter().flat_map(|s| s.checks.iter())
    }
}

/// The student's answers, kept by the app (browser storage, desktop file) and written into the
/// report: the text answer of each step by step id, the typed numbers by check id (as typed,
/// with the unit), and the steps whose answer from measbot the student showed (files saved
/// before that was kept read as none shown).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Answers {
    /// Text answers by step id.
    #[serde(default)]
    pub text: BTreeMap<String, String>,
    /// Typed numbers by check id.
    #[serde(default)]
    pub numbers: BTreeMap<String, String>,
    /// Step ids whose measbot answer ("why") the student showed at least once.
    #[serde(default)]
    pub measbot_shown: std::collections::BTreeSet<String>,
}

/// Ids of the numbers Preparation 4 takes from the real data sheet's torque–speed diagram: T0
/// at 0 rpm, T1 at speed n, and n (see [`friction::from_line`]).
pub const FRICTION_LINE_IDS: [&str; 3] = ["prep4.line.t0", "prep4.line.t1", "prep4.line.n"];

impl Answers {
    /// The answers as JSON (what the app stores).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|_| "{}".into())
    }

    /// Answers read back from [`Answers::to_json`]; the error says why the text is not one.
    pub fn from_json(text: &str) -> Result<Answers, String> {
        serde_json::from_str(text).map_err(|e| format!("the saved lab answers could not be read: {e}"))
    }

    /// Whether nothing has been typed.
    pub fn is_empty(&self) -> bool {
        self.text.values().all(|t| t.trim().is_empty()) && self.numbers.values().all(|t| t.trim().is_empty())
    }
}

/// One checked number in a report.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ReportCheck {
    /// What was asked for, with its symbol.
    pub quantity: String,
    /// What the student typed (with the unit, as typed; empty if nothing).
    pub student_text: String,
    /// The student's value in `unit`, when it could be read.
    pub student_value: Option<f64>,
    /// measbot's value in `unit`.
    pub measbot_value: f64,
    /// Whether the report shows measbot's value and derivation: the number was accepted, or
    /// the student showed measbot's answer of the step.
    pub measbot_shown: bool,
    /// SI unit.
    pub unit: String,
    /// The tolerance in words.
    pub tolerance: String,
    /// Accepted, rejected, unreadable or not answered, in words.
    pub verdict: String,
    /// Whether the value was accepted.
    pub accepted: bool,
    /// measbot's derivation.
    pub derivation: String,
}

/// One step the student worked on, as a report records it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ReportStep {
    /// Number(s) in the lab texts.
    pub number: String,
    /// Title.
    pub title: String,
    /// The question.
    pub question: String,
    /// The student's text answer (empty if none).
    pub answer: String,
    /// The checked numbers.
    pub checks: Vec<ReportCheck>,
    /// The student's own computations (Preparation 4's b_m from two points of the diagram).
    pub notes: Vec<String>,
    /// measbot's answer ("why" paragraphs), only when the student showed it.
    pub measbot_answer: Option<Vec<String>>,
}

impl Guide {
    /// The steps the student worked on (a text answer, a typed number, or measbot's answer
    /// shown) with the answers, verdicts and the why paragraphs of [`Step::why`].
    pub fn report(&self, answers: &Answers) -> Vec<ReportStep> {
        self.report_with(answers, &|s: &Step| s.why.iter().map(|w| w.text.clone()).collect())
    }

    /// [`Guide::report`] with the why paragraphs of each step from `whys` (Task 10's levels and
    /// Task 12's changed run are computed by the app). Steps not worked on are left out;
    /// measbot's answer is carried only where the student showed it.
    pub fn report_with(&self, answers: &Answers, whys: &dyn Fn(&Step) -> Vec<String>) -> Vec<ReportStep> {
        let typed = |id: &str| answers.numbers.get(id).map(|t| t.trim()).filter(|t| !t.is_empty());
        self.steps
            .iter()
            .filter_map(|s| {
                let answer = answers.text.get(s.id).cloned().unwrap_or_default();
                let shown = answers.measbot_shown.contains(s.id);
                let line: Vec<&str> = if s.figure == Some(Figure::MotorFriction) {
                    FRICTION_LINE_IDS.iter().filter_map(|id| typed(id)).collect()
                } else {
                    Vec::new()
                };
                let worked = !answer.trim().is_empty() || shown || !line.is_empty() || s.checks.iter().any(|c| typed(c.id).is_some());
                if !worked {
                    return None;
                }
                let notes = if line.is_empty() {
                    Vec::new()
                } else {
                    let [t0, t1, n] = FRICTION_LINE_IDS.map(|id| typed(id).unwrap_or(""));
                    vec![match friction::from_line(t0, t1, n) {
                        Ok(f) => format!(
                            "Your b_m from two points of the constant-current line (T0 = {t0}, T1 = {t1}, n = {n}): {}",
                            f.derivation
                        ),
                        Err(e) => format!("Your b_m from two points of the constant-current line: not computed — {e}"),
                    }]
                };
                Some(ReportStep {
                    number: s.number.into(),
                    title: s.title.into(),
                    question: s.question.into(),
                    answer,
                    checks: s
                        .checks
                        .iter()
                        .map(|c| {
                            let typed = answers.numbers.get(c.id).cloned().unwrap_or_default();
                            let v = c.check(&typed);
                            ReportCheck {
                                quantity: c.quantity.into(),
                                student_value: v.value(),
                                measbot_value: c.expected,
                                measbot_shown: shown || v.is_accepted(),
                                unit: c.unit.into(),
                                tolerance: c.tolerance.text(c.unit),
                                verdict: if v == Verdict::Empty {
                                    "not answered".into()
                                } else {
                                    c.verdict_text(&v)
                                },
                                accepted: v.is_accepted(),
                                derivation: c.derivation.clone(),
                                student_text: typed,
                            }
                        })
                        .collect(),
                    notes,
                    measbot_answer: shown.then(|| whys(s)),
                })
            })
            .collect()
    }
}
