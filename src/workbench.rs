//! The workbench's app state (no drawing): the document with its undo history, the selection,
//! the check of the model and its last good simulation, what is plotted, the comparison with a
//! built-in scenario, and the canvas view. The UI (`ui::workbench`) reads it and edits through
//! it; every rule of the model lives in `measbot_sim::workbench`.

use measbot_sim::modelica::{ImportedModel, SimSettings, Simulation};
use measbot_sim::scenario::{Run, Scenario};
use measbot_sim::workbench::compare::{self, Compared};
use measbot_sim::workbench::{self, Check, Document, EditError, Editor, WorkbenchRun};
use std::collections::BTreeSet;
use web_time::Instant;

/// What an edit changes: only the drawing (no new check or simulation), or the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Change {
    /// Positions, rotations, lines.
    Layout,
    /// Components, connections, names, parameters, the experiment.
    Model,
}

/// The canvas's view: the diagram point at the canvas centre and the zoom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanvasView {
    /// Diagram point shown at the centre of the canvas.
    pub centre: [f64; 2],
    /// Screen points per diagram unit.
    pub zoom: f64,
}

impl Default for CanvasView {
    fn default() -> Self {
        CanvasView {
            centre: [0.0, 0.0],
            zoom: 2.5,
        }
    }
}

/// Which part of the workbench a narrow window shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NarrowTab {
    /// The canvas.
    #[default]
    Diagram,
    /// The palette.
    Library,
    /// The selected component's panel.
    Component,
    /// Check model.
    Check,
    /// The experiment and the plots.
    Plots,
}

impl NarrowTab {
    /// Every tab, in order.
    pub const ALL: [NarrowTab; 5] = [
        NarrowTab::Diagram,
        NarrowTab::Library,
        NarrowTab::Component,
        NarrowTab::Check,
        NarrowTab::Plots,
    ];

    /// The tab's title.
    pub fn title(self) -> &'static str {
        match self {
            NarrowTab::Diagram => "Diagram",
            NarrowTab::Library => "Library",
            NarrowTab::Component => "Component",
            NarrowTab::Check => "Check model",
            NarrowTab::Plots => "Plots",
        }
    }
}

/// The "make subsystem" dialog: the new model's name and which ports become connectors.
#[derive(Clone, Debug, PartialEq)]
pub struct SubsystemDialog {
    /// The components it will contain.
    pub members: Vec<String>,
    /// The new model's name.
    pub name: String,
    /// Every port of the members, and whether it becomes a connector.
    pub ports: Vec<(String, bool)>,
}

/// The workbench.
pub struct WorkbenchState {
    /// The document and its history.
    pub editor: Editor,
    /// Selected components, by name.
    pub selection: BTreeSet<String>,
    /// The selected connection (its index), if any.
    pub selected_wire: Option<usize>,
    /// The connection under the pointer in the canvas (its index), drawn highlighted with
    /// both ends marked.
    pub hovered_wire: Option<usize>,
    /// The check of the current model.
    pub check: Check,
    /// The last good simulation (kept, marked stale, while the model has problems).
    pub run: Option<WorkbenchRun>,
    /// Whether `run` is from an earlier version of the model.
    pub stale: bool,
    /// Why the current model was not simulated (a check error or a solver failure).
    pub problem: Option<String>,
    /// The variables chosen for plotting (MSL paths); empty: every state.
    pub outputs: Vec<String>,
    /// Every variable of the model that can be plotted.
    pub variables: Vec<String>,
    /// The components (name, class) `variables` was listed for.
    variables_of: Vec<(String, &'static str)>,
    /// The scenario compared with, and the comparison.
    pub compare_with: Option<CompareTarget>,
    /// The comparison's signals.
    pub comparison: Vec<Compared>,
    /// Whether the bond-graph window shows this model's graph.
    pub show_bond_graph: bool,
    /// The model's bond graph (built on every change while the window is open), or why there is
    /// none.
    pub bond_graph: Option<Result<measbot_sim::analysis::bond_graph::BondGraph, String>>,
    /// The component hovered in the canvas or in the bond graph: highlighted in both.
    pub bond_graph_highlight: Option<String>,
    /// A, B, C, D of the model (linearised when it is nonlinear), or why there is none.
    pub state_space: Option<Result<measbot_sim::analysis::StateSpace, String>>,
    /// The canvas's view.
    pub view: CanvasView,
    /// The open "make subsystem" dialog.
    pub subsystem_dialog: Option<SubsystemDialog>,
    /// Incremented on every change of the document (autosave follows it).
    pub revision: u64,
    /// Wall time of the last check + simulation [ms].
    pub update_ms: f64,
    /// Wall time of the last file opened: text → checked document [ms] (without its check
    /// and simulation, which `update_ms` has).
    pub open_ms: f64,
    /// The file name offered on save.
    pub file_name: String,
    /// Messages for the user (refused edits, opened files).
    pub messages: Vec<String>,
    /// Text typed into parameter and name fields, by field key, until accepted.
    pub field_text: std::collections::BTreeMap<String, String>,
    /// The path typed into the desktop's open/save field.
    pub path_text: String,
    /// Runs kept for comparison (label, samples).
    pub pinned: Vec<(String, Simulation)>,
    /// Whether the canvas should fit the diagram into view on its next frame.
    pub fit_pending: bool,
    /// The range of each value slider (label → low, high, logarithmic), fixed while it is
    /// dragged so that the value does not run away with a range centred on it.
    pub slider_ranges: std::collections::BTreeMap<String, (f64, f64, bool)>,
    /// The part a narrow window shows.
    pub narrow_tab: NarrowTab,
    /// The Modelica text view instead of the diagram.
    pub show_text: bool,
    /// Why the text being edited is not the model (a syntax error), while it is not.
    pub text_error: Option<String>,
    /// The autosaved versions of the file (oldest first), for "Versions".
    pub versions: crate::app::autosave::Versions,
    /// How many times the document was replaced as a whole (a file, a link, a scenario, New,
    /// a restored version): an autosave after one begins a version of its own.
    pub replacements: u64,
    /// Task 1's experiment on the built motor: as built, locked rotor or free shaft.
    pub shaft_test: workbench::ShaftTest,
    /// The run of `shaft_test` on a transformed copy of the model (or why there is none), with
    /// the revision of the document it is of.
    pub shaft_run: Option<(u64, Result<WorkbenchRun, String>)>,
}

impl Default for WorkbenchState {
    fn default() -> Self {
        WorkbenchState::new(Document::new("Lab", "MyModel"))
    }
}

impl WorkbenchState {
    /// A workbench on `doc`, checked and simulated.
    pub fn new(doc: Document) -> Self {
        let check = doc.check();
        let mut s = WorkbenchState {
            editor: Editor::new(doc),
            selection: BTreeSet::new(),
            selected_wire: None,
            hovered_wire: None,
            check,
            run: None,
            stale: false,
            problem: None,
            outputs: Vec::new(),
            variables: Vec::new(),
            variables_of: Vec::new(),
            show_text: false,
            text_error: None,
            compare_with: None,
            comparison: Vec::new(),
            state_space: None,
            show_bond_graph: false,
            bond_graph: None,
            bond_graph_highlight: None,
            view: CanvasView::default(),
            subsystem_dialog: None,
            revision: 0,
            update_ms: 0.0,
            open_ms: 0.0,
            file_name: "MyModel.mo".into(),
            messages: Vec::new(),
            field_text: Default::default(),
            path_text: "MyModel.mo".into(),
            pinned: Vec::new(),
            fit_pending: true,
            slider_ranges: Default::default(),
            narrow_tab: NarrowTab::Diagram,
            versions: Default::default(),
            replacements: 0,
            shaft_test: workbench::ShaftTest::AsBuilt,
            shaft_run: None,
        };
        s.update();
        s.fit_view();
        s
    }

    /// The document.
    pub fn doc(&self) -> &Document {
        self.editor.doc()
    }

    /// Applies an edit as one undo step; a refused edit changes nothing and its message is
    /// kept in `messages`.
    pub fn edit<T>(&mut self, change: Change, f: impl FnOnce(&mut Document) -> Result<T, EditError>) -> Result<T, String> {
        match self.editor.edit(f) {
            Ok(v) => {
                self.changed(change);
                Ok(v)
            }
            Err(e) => {
                let msg = e.to_string();
                self.messages.push(msg.clone());
                Err(msg)
            }
        }
    }

    /// A step of a continuous edit (a drag) after [`Editor::checkpoint`]: no new undo step.
    pub fn edit_in_place<T>(&mut self, change: Change, f: impl FnOnce(&mut Document) -> Result<T, EditError>) -> Result<T, String> {
        let r = self.editor.edit_in_place(f).map_err(|e| e.to_string());
        if r.is_ok() {
            self.changed(change);
        }
        r
    }

    /// After any change of the document: a new revision; for a model change, a new check and
    /// simulation.
    pub fn changed(&mut self, change: Change) {
        self.revision += 1;
        // a selection of removed components or connections goes
        let names: BTreeSet<String> = self.doc().components().into_iter().map(|c| c.name).collect();
        self.selection.retain(|n| names.contains(n));
        // a connection is selected by its index: any model change may renumber them
        if change == Change::Model || self.selected_wire.is_some_and(|w| w >= self.doc().wires().len()) {
            self.selected_wire = None;
        }
        if change == Change::Model {
            self.update();
        }
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        if self.editor.undo() {
            self.changed(Change::Model);
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if self.editor.redo() {
            self.changed(Change::Model);
        }
    }

    /// Checks and simulates the current model. With problems, the last good run stays, stale.
    pub fn update(&mut self) {
        let start = Instant::now();
        self.check = self.doc().check();
        if let Some(e) = self.check.errors().next() {
            self.problem = Some(if e.element.is_empty() {
                e.text.clone()
            } else {
                format!("{}: {}", e.element, e.text)
            });
            self.stale = self.run.is_some();
            self.update_ms = start.elapsed().as_secs_f64() * 1e3;
            return;
        }
        let Some(model) = self.check.model.clone() else {
            match self.check.compiled.clone() {
                Some(compiled) => self.update_compiled(&compiled),
                None => {
                    self.problem = Some("the model could not be imported".into());
                    self.stale = self.run.is_some();
                }
            }
            self.update_ms = start.elapsed().as_secs_f64() * 1e3;
            return;
        };
        self.refresh_bond_graph(&model);
        // the variables follow the components and their classes, not the parameters
        let structure: Vec<(String, &'static str)> = model.components.iter().map(|c| (c.name.clone(), c.class.path)).collect();
        if structure != self.variables_of {
            self.variables = Document::variables(&model);
            self.variables_of = structure;
        }
        self.outputs.retain(|o| self.variables.contains(o));
        if self.outputs.is_empty() {
            self.outputs = default_plots(&model);
        }
        let (stop, interval) = self.doc().experiment();
        if let Err(e) = measbot_sim::workbench::check_experiment(stop, interval) {
            self.problem = Some(format!("{e} (set it under the plots)"));
            self.stale = self.run.is_some();
            self.update_ms = start.elapsed().as_secs_f64() * 1e3;
            return;
        }
        self.take_run(workbench::simulate_composed(
            &model,
            self.check.system.as_ref(),
            &self.outputs,
            stop,
            interval,
        ));
        self.state_space = Some(
            measbot_sim::analysis::StateSpace::of_imported(&model, &measbot_sim::analysis::Selection::default()).map_err(|e| e.to_string()),
        );
        self.update_comparison(&model);
        self.update_ms = start.elapsed().as_secs_f64() * 1e3;
    }

    /// A finished run becomes the one shown; a failed one leaves the last good run, stale.
    fn take_run<E: std::fmt::Display>(&mut self, run: Result<WorkbenchRun, E>) {
        match run {
            Ok(run) => {
                self.run = Some(run);
                self.stale = false;
                self.problem = None;
            }
            Err(e) => {
                self.problem = Some(format!("the solver failed: {e}"));
                self.stale = self.run.is_some();
            }
        }
    }

    /// [`update`](Self::update) of a model compiled from its equations (the student's own
    /// components, `extends`): its variables, the run, its poles; no state space, bond graph
    /// or comparison yet (they read the composer's network).
    fn update_compiled(&mut self, compiled: &measbot_sim::compile::CompiledModel) {
        let names = compiled.variable_names();
        if names != self.variables {
            self.variables = names;
            self.variables_of.clear();
        }
        self.outputs.retain(|o| self.variables.contains(o));
        if self.outputs.is_empty() {
            self.outputs = compiled_default_plots(&compiled.state_names(), &self.variables);
        }
        let (stop, interval) = self.doc().experiment();
        if let Err(e) = measbot_sim::workbench::check_experiment(stop, interval) {
            self.problem = Some(format!("{e} (set it under the plots)"));
            self.stale = self.run.is_some();
            return;
        }
        self.take_run(workbench::simulate_compiled(compiled, &self.outputs, stop, interval));
        self.state_space = None;
        self.bond_graph = None;
        self.comparison.clear();
    }

    /// Opens or closes the bond-graph window of the edited model.
    pub fn toggle_bond_graph(&mut self) {
        self.show_bond_graph = !self.show_bond_graph;
        if self.show_bond_graph {
            self.update();
        }
    }

    /// Builds the bond graph of `model` while the window is open (0.2 ms for the robot).
    fn refresh_bond_graph(&mut self, model: &ImportedModel) {
        if !self.show_bond_graph {
            return;
        }
        self.bond_graph = Some(
            measbot_sim::analysis::bond_graph::BondGraph::from_network(&model.network)
                .map(|g| g.with_title(self.doc().class_path().to_string()))
                .map_err(|e| e.to_string()),
        );
    }

    fn update_comparison(&mut self, ours: &ImportedModel) {
        self.comparison.clear();
        let Some(target) = self.compare_with.clone() else { return };
        let reference = match &target {
            CompareTarget::Scenario(s) => match Document::from_run(&Run::new(*s)) {
                Ok(d) => d.check().model,
                Err(e) => {
                    self.messages.push(format!("compare with {}: {e}", s.name()));
                    return;
                }
            },
            CompareTarget::Model(class) => match measbot_sim::modelica::import(&self.doc().text(), Some(class)) {
                Ok(m) => Some(m),
                Err(e) => {
                    self.messages.push(format!("compare with {class}: {e}"));
                    return;
                }
            },
        };
        let Some(theirs) = reference else { return };
        let (stop, interval) = self.doc().experiment();
        match compare::compare(ours, &theirs, SimSettings::new(stop, interval)) {
            Ok(c) => self.comparison = c,
            Err(e) => self.messages.push(format!("compare with {}: {e}", target.name())),
        }
    }

    /// Compares with `target` (or stops comparing).
    pub fn set_compare(&mut self, target: Option<CompareTarget>) {
        self.compare_with = target;
        self.update();
    }

    /// Opens Modelica text as the document (undoable); a refused file leaves the diagram as
    /// it was and the message names the line and column.
    pub fn open_text(&mut self, file_name: &str, text: &str) -> Result<(), String> {
        let start = Instant::now();
        let opened = Document::open(text);
        self.open_ms = start.elapsed().as_secs_f64() * 1e3;
        match opened {
            Ok(doc) => {
                self.editor.replace(doc);
                self.replacements += 1;
                self.selection.clear();
                self.selected_wire = None;
                // another model: its own default plots, not the last model's names that it
                // happens to share (`source.i` of a current source and of a voltage source)
                self.outputs.clear();
                // a name to save under: the file's, or the model's when it came from a link
                self.file_name = if file_name.ends_with(".mo") {
                    file_name.to_string()
                } else {
                    format!("{}.mo", self.doc().class_path().rsplit('.').next().unwrap_or("Model"))
                };
                if !cfg!(target_arch = "wasm32") {
                    self.path_text = self.file_name.clone();
                }
                self.changed(Change::Model);
                self.fit_view();
                self.messages
                    .push(format!("opened {file_name} (Undo brings back the model before)"));
                Ok(())
            }
            Err(e) => {
                let msg = format!("{file_name}: {e} — the diagram was kept");
                self.messages.push(msg.clone());
                Err(msg)
            }
        }
    }

    /// Opens built-in scenario `s` as a diagram, and compares with it; Task 2's
    /// `motor-block-diagram` opens as Preparation 1's block diagram, compared with the
    /// component motor.
    pub fn open_scenario(&mut self, s: Scenario) -> Result<(), String> {
        let doc = if s == Scenario::MotorBlockDiagram {
            measbot_sim::workbench::starters::preparation1_motor(&Run::new(s).params, false).map_err(|e| e.to_string())?
        } else {
            Document::from_run(&Run::new(s)).map_err(|e| e.to_string())?
        };
        self.editor.replace(doc);
        self.replacements += 1;
        self.selection.clear();
        self.selected_wire = None;
        self.file_name = format!("{}.mo", doc_model_name(self.doc(), s));
        self.path_text = self.file_name.clone();
        self.compare_with = Some(CompareTarget::Scenario(s));
        self.changed(Change::Model);
        self.fit_view();
        Ok(())
    }

    /// A new, empty model: undoable, and said so (the old one stays in Versions too).
    pub fn new_model(&mut self) {
        let old = self.doc().class_path().to_string();
        let had = self.doc().components().len();
        self.editor.replace(Document::new("Lab", "MyModel"));
        self.replacements += 1;
        self.messages.push(format!(
            "a new, empty model — Undo (Ctrl+Z) brings back {old} ({had} component{})",
            if had == 1 { "" } else { "s" }
        ));
        self.selection.clear();
        self.selected_wire = None;
        self.compare_with = None;
        self.file_name = "MyModel.mo".into();
        self.path_text = self.file_name.clone();
        self.changed(Change::Model);
        self.view = CanvasView::default();
    }

    /// Brings back kept version `index` (of [`WorkbenchState::versions`]) as the document:
    /// undoable, and said so; a version that no longer opens is named and changes nothing.
    pub fn restore_version(&mut self, index: usize) -> Result<(), String> {
        let Some(v) = self.versions.0.get(index) else {
            return Err(format!("there is no kept version {}", index + 1));
        };
        let when = crate::app::autosave::format_time(v.saved_ms);
        match Document::open(&v.text) {
            Ok(doc) => {
                self.editor.replace(doc);
                self.replacements += 1;
                self.selection.clear();
                self.selected_wire = None;
                self.changed(Change::Model);
                self.fit_view();
                self.messages.push(format!(
                    "restored the version of {when} — Undo (Ctrl+Z) brings back the model before"
                ));
                Ok(())
            }
            Err(e) => {
                let msg = format!("the version of {when} does not open: {e}; the diagram was kept");
                self.messages.push(msg.clone());
                Err(msg)
            }
        }
    }

    /// The Modelica text to save.
    pub fn text(&self) -> String {
        self.doc().text()
    }

    /// Asks the canvas to fit the diagram into view on its next frame.
    pub fn fit_view(&mut self) {
        self.fit_pending = true;
    }

    /// Fits the diagram into a canvas `width` × `height` [px]: centred, zoomed so that it
    /// fills it with a margin (at most 6 px per unit).
    pub fn fit_into(&mut self, width: f64, height: f64) {
        self.fit_pending = false;
        let comps = self.doc().components();
        if comps.is_empty() {
            self.view = CanvasView::default();
            return;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for c in &comps {
            let p = c.placement.centre();
            let h = c.placement.half_size();
            for k in 0..2 {
                lo[k] = lo[k].min(p[k] - h[k]);
                hi[k] = hi[k].max(p[k] + h[k]);
            }
        }
        // names above the icons need room too
        hi[1] += 8.0;
        self.view.centre = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
        let margin = 20.0;
        let zoom = (width / (hi[0] - lo[0] + margin)).min(height / (hi[1] - lo[1] + margin));
        self.view.zoom = zoom.clamp(0.3, 6.0);
    }

    /// Opens the "make subsystem" dialog for the selection: its ports, those connected outside
    /// ticked.
    pub fn begin_subsystem(&mut self) {
        let members: Vec<String> = self.selection.iter().cloned().collect();
        if members.is_empty() {
            self.messages
                .push("make subsystem: select the components it should contain first".into());
            return;
        }
        let boundary = self.doc().boundary_ports(&members);
        let mut ports = Vec::new();
        for c in self.doc().components().into_iter().filter(|c| members.contains(&c.name)) {
            for p in &c.ports {
                let r = c.port_ref(&p.name);
                let on = boundary.contains(&r);
                ports.push((r, on));
            }
        }
        let taken = self.doc().models();
        let name = (1..)
            .map(|k| if k == 1 { "Subsystem".to_string() } else { format!("Subsystem{k}") })
            .find(|n| !taken.iter().any(|m| m.rsplit('.').next() == Some(n)))
            .unwrap_or_else(|| "Subsystem".into());
        self.subsystem_dialog = Some(SubsystemDialog { members, name, ports });
    }

    /// Makes the dialog's subsystem.
    pub fn finish_subsystem(&mut self) -> Result<String, String> {
        let Some(d) = self.subsystem_dialog.clone() else {
            return Err("no subsystem dialog open".into());
        };
        let exposed: Vec<String> = d.ports.iter().filter(|p| p.1).map(|p| p.0.clone()).collect();
        let dropped: Vec<String> = self
            .doc()
            .boundary_ports(&d.members)
            .into_iter()
            .filter(|p| !exposed.contains(p))
            .collect();
        let r = self.edit(Change::Model, |doc| doc.make_subsystem(&d.members, &d.name, &exposed));
        if let Ok(inst) = &r {
            self.subsystem_dialog = None;
            self.selection = [inst.clone()].into();
            if !dropped.is_empty() {
                self.messages.push(format!(
                    "{inst}: the connections of {} to the outside were dropped (those ports did not become connectors; Undo brings them back)",
                    dropped.join(", ")
                ));
            }
        }
        r
    }

    /// Edits model `class` of the file (a subsystem's inside, or back to the top).
    pub fn open_class(&mut self, class: &str) {
        let class = class.to_string();
        if self.editor.edit_in_place(|d| d.open_class(&class)).is_ok() {
            self.selection.clear();
            self.selected_wire = None;
            self.changed(Change::Model);
            self.fit_view();
        }
    }

    /// Removes the selected components, or the selected connection.
    pub fn delete_selection(&mut self) {
        if !self.selection.is_empty() {
            let names: Vec<String> = self.selection.iter().cloned().collect();
            self.edit(Change::Model, |d| {
                d.remove(&names);
                Ok(())
            })
            .ok();
            self.selection.clear();
        } else if let Some(w) = self.selected_wire.take() {
            self.edit(Change::Model, |d| d.disconnect(w)).ok();
        }
    }

    /// Duplicates the selection and selects the copies.
    pub fn duplicate_selection(&mut self) {
        let names: Vec<String> = self.selection.iter().cloned().collect();
        if let Ok(copies) = self.edit(Change::Model, |d| Ok(d.duplicate(&names))) {
            self.selection = copies.into_iter().collect();
        }
    }

    /// The variables plotted: the chosen ones, else those of the last run (every state).
    pub fn shown_variables(&self) -> Vec<String> {
        if !self.outputs.is_empty() {
            return self.outputs.clone();
        }
        self.run
            .as_ref()
            .map(|r| r.simulation.channels.iter().map(|c| c.name.clone()).collect())
            .unwrap_or_default()
    }

    /// Keeps the current run as a baseline, labelled with the document's revision.
    pub fn pin(&mut self) {
        let Some(run) = &self.run else {
            self.messages.push("nothing to pin yet".into());
            return;
        };
        let label = format!("revision {}", self.revision);
        self.pinned.push((label, run.simulation.clone()));
    }

    /// The CSV of the last run (time and every plotted variable).
    pub fn csv(&self) -> Option<String> {
        let run = self.run.as_ref()?;
        Some(measbot_sim::scenario::channels_csv(&run.simulation.times, &run.simulation.channels))
    }

    /// The samples of variable `name` in the last run, if plotted.
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        let run = self.run.as_ref()?;
        run.simulation.channels.iter().find(|c| c.name == name).map(|c| c.values.as_slice())
    }

    /// A JSON summary for the scripting API and the e2e test: components, connections, check,
    /// states, poles, timings.
    pub fn snapshot(&self) -> serde_json::Value {
        let run = self.run.as_ref();
        serde_json::json!({
            "class": self.doc().class_path(),
            "components": self.doc().components().iter().map(|c| c.name.clone()).collect::<Vec<_>>(),
            "connections": self.doc().wires().len(),
            "ok": self.check.is_ok(),
            "errors": self.check.errors().map(|f| format!("{}: {}", f.element, f.text)).collect::<Vec<_>>(),
            "states": self.check.states.iter().map(|s| s.name.clone()).collect::<Vec<_>>(),
            "time_constants_s": run.map(|r| r.poles.iter().filter_map(|p| p.time_constant_s()).collect::<Vec<_>>()).unwrap_or_default(),
            "stale": self.stale,
            "update_ms": self.update_ms,
            "open_ms": self.open_ms,
            "variables": self.shown_variables(),
            "revision": self.revision,
        })
    }

    /// Opens `doc` (a build step's starter or measbot's finished model) as the document,
    /// undoable, with no comparison; the file is offered as `<package>.mo`.
    pub fn open_document(&mut self, doc: Document) {
        let package = doc.class_path().split('.').next().unwrap_or("Model").to_string();
        self.editor.replace(doc);
        self.selection.clear();
        self.selected_wire = None;
        self.compare_with = None;
        self.file_name = format!("{package}.mo");
        self.path_text = self.file_name.clone();
        self.changed(Change::Model);
        self.fit_view();
    }

    /// Whether the document is the student's build package (Preparation 9, Tasks 1–7).
    pub fn is_build_package(&self) -> bool {
        measbot_sim::workbench::starters::is_build_package(self.doc())
    }

    /// Compares the edited subsystem of the student's build package (or, in a test model, the
    /// one the step builds) with measbot's, both on one test bench ("Compare with measbot's",
    /// part by part); the signals are shown as the comparison until the next change.
    pub fn compare_part_with_measbots(&mut self) {
        match self.part_comparison() {
            Ok(c) => {
                self.messages.push(format!(
                    "{} against measbot's {}: {}; largest difference {:.3e} of the signal's peak",
                    c.student,
                    c.part.name(),
                    c.bench,
                    c.largest_relative_difference()
                ));
                self.comparison = c.signals;
            }
            Err(e) => self.messages.push(e),
        }
    }

    /// The comparison [`WorkbenchState::compare_part_with_measbots`] shows, or why there is none.
    pub fn part_comparison(&self) -> Result<measbot_sim::workbench::compare::PartComparison, String> {
        use measbot_sim::workbench::{compare, decomposition, starters};
        let p = measbot_sim::params::Parameters::default();
        let step = starters::step_of(self.doc()).ok_or("compare part by part: open a model of your RobotLab package first")?;
        let part = step.part().ok_or_else(|| {
            format!(
                "compare part by part: {} is the whole model — pick robot-current-step under \"Compare with\"",
                self.doc().class_path()
            )
        })?;
        let class = decomposition::find_part(self.doc(), part, &p)
            .ok_or_else(|| format!("compare part by part: your package has no model of {} yet", part.name()))?;
        compare::part(self.doc(), &class, part, step == starters::BuildStep::Task4CurrentSource, &p)
    }

    /// Chooses Task 1's experiment (the student's diagram stays as it is) and runs it.
    pub fn set_shaft_test(&mut self, test: workbench::ShaftTest) {
        self.shaft_test = test;
        self.shaft_run = None;
        self.refresh_shaft_test();
    }

    /// Runs the chosen experiment on a transformed copy of the current model, unless it already
    /// ran on this revision: the copy is checked and simulated with the plotted variables it
    /// still has, over the model's experiment.
    pub fn refresh_shaft_test(&mut self) {
        if self.shaft_test == workbench::ShaftTest::AsBuilt {
            self.shaft_run = None;
            return;
        }
        if matches!(&self.shaft_run, Some((r, _)) if *r == self.revision) {
            return;
        }
        let test = self.shaft_test;
        let run = (|| -> Result<WorkbenchRun, String> {
            let doc = self.doc().shaft_test(test).map_err(|e| e.to_string())?;
            let check = doc.check();
            if let Some(e) = check.errors().next() {
                return Err(format!("{}: {} {}", test.label(), e.element, e.text));
            }
            let model = check
                .model
                .as_ref()
                .ok_or_else(|| format!("{}: the copy could not be imported", test.label()))?;
            let outputs: Vec<String> = self.outputs.iter().filter(|o| model.output(o).is_ok()).cloned().collect();
            let (stop, interval) = doc.experiment();
            workbench::simulate_composed(model, check.system.as_ref(), &outputs, stop, interval)
                .map_err(|e| format!("{}: the solver failed: {e}", test.label()))
        })();
        self.shaft_run = Some((self.revision, run));
    }

    /// The run the plots show: the chosen experiment's when it ran, else the model's own.
    pub fn shown_run(&self) -> Option<&WorkbenchRun> {
        match (&self.shaft_test, &self.shaft_run) {
            (workbench::ShaftTest::AsBuilt, _) => self.run.as_ref(),
            (_, Some((_, Ok(run)))) => Some(run),
            _ => None,
        }
    }
}

/// What the edited model is compared with: a built-in scenario's model, or another model of the
/// same file (a block diagram next to the component model it should equal).
#[derive(Clone, Debug, PartialEq)]
pub enum CompareTarget {
    /// The built-in scenario's model, as its diagram.
    Scenario(Scenario),
    /// A model of the file, by its full path (`Lab.ComponentMotor`).
    Model(String),
}

impl CompareTarget {
    /// The name shown for it (`robot-current-step`, `Lab.ComponentMotor`).
    pub fn name(&self) -> String {
        match self {
            CompareTarget::Scenario(s) => s.name().to_string(),
            CompareTarget::Model(m) => m.clone(),
        }
    }
}

/// The file name a scenario's diagram is saved under: its model's name.
fn doc_model_name(doc: &Document, s: Scenario) -> String {
    match doc.class_path().rsplit('.').next() {
        Some(m) if s == Scenario::MotorBlockDiagram => m.to_string(),
        _ => measbot_sim::modelica::model_name(s.name()),
    }
}

/// At most this many variables are plotted when a model opens.
pub const DEFAULT_PLOTS: usize = 4;

/// What a model compiled from its equations opens with in the plots, from its `states` and
/// all its `variables`: the currents of its coils (a state `x.i`, or the current `x.i` of a
/// coil whose state is its flux `x.Phi`), the masses' positions, the first speed, then the
/// other states — at most [`DEFAULT_PLOTS`].
pub fn compiled_default_plots(states: &[String], variables: &[String]) -> Vec<String> {
    let has = |v: &str| variables.iter().any(|x| x == v);
    let mut picked: Vec<String> = Vec::new();
    let add = |v: String, picked: &mut Vec<String>| {
        if has(&v) && !picked.contains(&v) {
            picked.push(v);
        }
    };
    for s in states.iter().filter(|s| s.as_str() != "time") {
        match s.rsplit_once('.') {
            Some((c, "Phi")) => add(format!("{c}.i"), &mut picked),
            Some((_, "i" | "s")) => add(s.clone(), &mut picked),
            _ => {}
        }
    }
    // the first speed: a state's (an inertia's w), else the first variable's
    if let Some(w) = states.iter().chain(variables).find(|v| v.ends_with(".w")) {
        add(w.clone(), &mut picked);
    }
    for s in states.iter().filter(|s| s.as_str() != "time") {
        add(s.clone(), &mut picked);
    }
    picked.truncate(DEFAULT_PLOTS);
    picked
}

/// What a model opens with in the plots: of its states, the masses' positions, the first
/// speed, the currents and the sensors' outputs (the rest is a click away), at most
/// [`DEFAULT_PLOTS`].
pub fn default_plots(model: &ImportedModel) -> Vec<String> {
    let all = model.default_outputs();
    // the positions of masses (the arm), the first speed, the currents, the sensors
    let mut picked: Vec<String> = all.iter().filter(|v| v.ends_with(".s")).cloned().collect();
    picked.extend(all.iter().find(|v| v.ends_with(".w")).cloned());
    picked.extend(all.iter().filter(|v| v.ends_with(".i") || v.ends_with(".u")).cloned());
    picked.truncate(DEFAULT_PLOTS);
    if picked.is_empty() {
        picked = all.into_iter().take(DEFAULT_PLOTS).collect();
    }
    picked
}
