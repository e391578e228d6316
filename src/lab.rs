//! The Lab guide's state without drawing: the guide (built from the core on first use), the
//! student's answers (autosaved by the platform: browser storage, a desktop file), which
//! derivations and answers are shown, the Task 10 levels, and the setup of a step.

use crate::state::{AppState, Mode};
use measbot_sim::lab::{friction, why, Answers, Guide, Setup, Step, Target, Why};
use measbot_sim::params::Parameters;
use measbot_sim::workbench::{starters, Document};
use std::collections::BTreeSet;

/// The Lab's state.
#[derive(Default)]
pub struct LabState {
    /// The guide, or why it could not be built (built on first use: it simulates the lab's
    /// configurations once).
    guide: Option<Result<Guide, String>>,
    /// The student's answers.
    pub answers: Answers,
    /// Incremented on every edit of an answer (the autosave follows it).
    pub revision: u64,
    /// Check ids whose derivation is shown.
    pub derivations_shown: BTreeSet<String>,
    /// Step ids whose "why" is shown.
    pub why_shown: BTreeSet<String>,
    /// The Task 10 fidelity levels (computed on request), or why not.
    pub task10: Option<Result<Vec<why::Level>, String>>,
    /// The id of the step set up last.
    pub current: Option<String>,
    /// The student's build package (Preparation 9, Tasks 1–7), kept aside while the workbench
    /// shows something else (measbot's finished model, a scenario); the next build step's
    /// starter opens it again.
    pub build: Option<Document>,
    /// Counts the changes of `build` (the autosave of the view follows it).
    pub build_revision: u64,
    /// Preparation 4's b_m sweep for the parameters it was computed with, or why it failed.
    pub friction_sweep: Option<(Parameters, Result<Vec<friction::FrictionPoint>, String>)>,
}

impl LabState {
    /// The guide, built on first call; the error says why there is none.
    pub fn guide(&mut self) -> Result<&Guide, &str> {
        let g = self.guide.get_or_insert_with(|| Guide::new().map_err(|e| e.to_string()));
        g.as_ref().map_err(|e| e.as_str())
    }

    /// Takes the guide out (building it first) so that the UI can read it while it edits the
    /// rest of the state; [`LabState::put_guide`] puts it back.
    pub fn take_guide(&mut self) -> Result<Guide, String> {
        self.guide().ok();
        self.guide.take().unwrap_or_else(|| Err("the guide was not built".into()))
    }

    /// Puts back what [`LabState::take_guide`] took.
    pub fn put_guide(&mut self, guide: Result<Guide, String>) {
        self.guide = Some(guide);
    }

    /// The guide if it has been built.
    pub fn built_guide(&self) -> Option<&Guide> {
        self.guide.as_ref().and_then(|g| g.as_ref().ok())
    }

    /// Sets the text answer of step `id`.
    pub fn set_text(&mut self, id: &str, text: String) {
        if self.answers.text.get(id) != Some(&text) {
            self.answers.text.insert(id.to_string(), text);
            self.revision += 1;
        }
    }

    /// Sets the typed number of check `id`.
    pub fn set_number(&mut self, id: &str, text: String) {
        if self.answers.numbers.get(id) != Some(&text) {
            self.answers.numbers.insert(id.to_string(), text);
            self.revision += 1;
        }
    }

    /// The answers as the platform stores them.
    pub fn answers_json(&self) -> String {
        self.answers.to_json()
    }

    /// Restores stored answers (what [`LabState::answers_json`] wrote); a text that does not
    /// read is refused with the reason and changes nothing.
    pub fn restore(&mut self, json: &str) -> Result<(), String> {
        self.answers = Answers::from_json(json)?;
        Ok(())
    }

    /// Toggles whether a derivation (check id) or a why (step id) is shown.
    pub fn toggle(set: &mut BTreeSet<String>, id: &str) {
        if !set.remove(id) {
            set.insert(id.to_string());
        }
    }

    /// Shows or hides measbot's answer of step `id`; showing it is recorded in the answers (the
    /// report marks that step's answer as measbot's) and autosaved.
    pub fn toggle_why(&mut self, id: &str) {
        Self::toggle(&mut self.why_shown, id);
        if self.why_shown.contains(id) && self.answers.measbot_shown.insert(id.to_string()) {
            self.revision += 1;
        }
    }

    /// Preparation 4's b_m sweep with the parameters `p` (other than b_m), computed when `p`
    /// differs from the last sweep's (six simulations of `robot-current-step`).
    pub fn friction_sweep(&mut self, p: &Parameters) -> &Result<Vec<friction::FrictionPoint>, String> {
        if self.friction_sweep.as_ref().is_some_and(|(q, _)| q != p) {
            self.friction_sweep = None;
        }
        let (_, points) = self.friction_sweep.get_or_insert_with(|| {
            let points = friction::sweep(p, &friction::sweep_values()).map_err(|e| e.to_string());
            (p.clone(), points)
        });
        points
    }

    /// Computes the Task 10 levels (twelve integrations of the robot).
    pub fn compute_task10(&mut self) {
        self.task10 = Some(why::task10_levels().map_err(|e| e.to_string()));
    }
}

impl AppState {
    /// A step's why paragraphs: fixed ones, or computed from the current state (Task 10's
    /// levels once compared, Task 12's changed run).
    pub fn lab_whys(&self, guide: &Guide, step: &Step) -> Vec<Why> {
        match step.id {
            "task10" => match &self.lab.task10 {
                Some(Ok(levels)) => why::task10(levels, &guide.facts),
                _ => Vec::new(),
            },
            "task12" => {
                let changed = self
                    .analysis
                    .as_ref()
                    .filter(|_| !self.run.scenario.is_motor())
                    .map(|a| (&self.run, a));
                why::task12(&guide.facts, changed)
            }
            _ => step.why.clone(),
        }
    }

    /// Sets up a step: opens its scenario with its settings in the Lab, the Scenarios mode, the
    /// workbench or the bond graph; a setting that is refused is said in the notices and
    /// changes nothing.
    pub fn lab_setup(&mut self, step_id: Option<&str>, setup: &Setup) {
        if let Some(id) = step_id {
            self.lab.current = Some(id.to_string());
        }
        if let Target::Build(step) | Target::Measbots(step) = setup.target {
            let params = setup.run().map(|r| r.params).unwrap_or_default();
            // the student's own work: the workbench's document when it is their build package,
            // else what was kept aside when something else was opened over it
            let current = self.workbench.doc().clone();
            let student = if starters::is_build_package(&current) {
                Some(current)
            } else {
                self.lab.build.take()
            };
            let opened = if matches!(setup.target, Target::Build(_)) {
                starters::open_step(step, student.as_ref(), &params)
            } else {
                starters::measbots(step, &params)
            };
            match opened {
                Ok(doc) => {
                    // measbot's model goes over the student's: theirs is kept aside (and Undo
                    // brings it back)
                    self.lab.build = if matches!(setup.target, Target::Measbots(_)) {
                        student
                    } else {
                        None
                    };
                    self.workbench.open_document(doc);
                    self.mode = Mode::Workbench;
                }
                Err(e) => {
                    self.lab.build = student;
                    self.notices.push(format!("{}: {e}", setup.label()));
                }
            }
            self.lab.build_revision += 1;
            self.generation += 1;
            return;
        }
        if setup.target == Target::Workbench {
            if self.workbench.is_build_package() {
                self.lab.build = Some(self.workbench.doc().clone());
                self.lab.build_revision += 1;
            }
            match setup.document() {
                Ok(_) => match self.workbench.open_scenario(setup.scenario) {
                    Ok(()) => self.mode = Mode::Workbench,
                    Err(e) => self.notices.push(format!("{}: {e}", setup.label())),
                },
                Err(e) => self.notices.push(format!("{}: {e}", setup.label())),
            }
            self.generation += 1;
            return;
        }
        let run = match setup.run() {
            Ok(r) => r,
            Err(e) => {
                self.notices.push(format!("{}: {e}", setup.label()));
                return;
            }
        };
        let before = std::mem::replace(&mut self.run, run);
        self.value_text.clear();
        self.cursor_s = 0.0;
        self.recompute();
        if let Some(e) = &self.error {
            self.notices.push(format!("{}: {e}", setup.label()));
            self.run = before;
            self.recompute();
            return;
        }
        self.mode = match setup.target {
            Target::Scenarios | Target::SolverComparison => Mode::Scenarios,
            _ => Mode::Lab,
        };
        match setup.target {
            Target::BondGraph if !self.show_bond_graph => self.toggle_bond_graph(),
            Target::SolverComparison => {
                self.compute_solver_comparison();
                self.open_all_panels = true;
            }
            _ => {}
        }
        self.generation += 1;
    }
}
