//! The app's state and everything it does without drawing: the configured run and its results,
//! pinned baselines, the time cursor, the URL fragment and the scripting snapshot.
//! UI code reads this and edits parameters through it; the physics stays in `measbot-sim`.

use measbot_sim::analysis::bond_graph::BondGraph;
use measbot_sim::analysis::{self, Analysis, AnalysisOptions, Selection, SolverComparison, StateSpace};
use measbot_sim::params::{fmt_num, ParamKey, Parameters};
use measbot_sim::scenario::{Channel, Run, Scenario, SimResult};
use measbot_sim::signals::Signal;
use measbot_sim::SimError;
use std::collections::BTreeMap;
use web_time::Instant;

/// A run kept for comparison, drawn dashed.
#[derive(Clone, Debug)]
pub struct Pinned {
    /// Unique among the baselines of a session (pin order).
    pub id: u64,
    /// What differs from the scenario's defaults.
    pub label: String,
    /// Sample times.
    pub times: Vec<f64>,
    /// Its channels.
    pub channels: Vec<Channel>,
}

impl Pinned {
    /// Samples of one channel.
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        self.channels.iter().find(|c| c.name == name).map(|c| c.values.as_slice())
    }
}

/// Something only the platform layer can do (clipboard, downloads).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Request {
    /// Copy the shareable link.
    CopyLink,
    /// Save the current run as CSV.
    ExportCsv,
    /// Save the workbench's Modelica file.
    SaveModel,
    /// Open a Modelica file into the workbench.
    OpenModel,
    /// Save the workbench's run as CSV.
    ExportWorkbenchCsv,
    /// Copy a link that carries the workbench's model.
    CopyWorkbenchLink,
    /// Save the current configuration's bond graph as SVG.
    ExportBondGraphSvg,
    /// Save a plot (by its figure key, see [`crate::figures`]) as SVG or PNG.
    ExportFigure {
        /// Which plot.
        key: String,
        /// SVG or PNG.
        format: crate::figures::ImageFormat,
    },
    /// Save the report (HTML).
    SaveReport,
    /// Save the current configuration as an FMI 2.0 FMU (desktop only).
    ExportFmu,
    /// Save the workbench's model as an FMI 2.0 FMU (desktop only).
    ExportWorkbenchFmu,
}

/// Whether a URL fragment carries a workbench model (`…&model=…`): then it wins over the
/// autosaved one.
pub fn fragment_has_model(fragment: &str) -> bool {
    fragment
        .trim_start_matches('#')
        .split('&')
        .any(|p| p.split('=').next() == Some("model"))
}

/// The largest Modelica text a link carries [bytes, before percent-encoding].
pub const MAX_LINK_MODEL_BYTES: usize = 24 * 1024;

/// The app's modes: the lab guide, the built-in scenarios with their sliders, or the model
/// workbench.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The lab guide: every step of both lab texts with its setup, answers and checks.
    Lab,
    /// The lab's scenarios (Task 12's live sliders, modes, limits).
    Scenarios,
    /// Building models from components (Modelica).
    Workbench,
}

/// Channels offered for plotting, in panel order, and which are shown at start.
pub const PLOT_CHANNELS: &[(Signal, bool)] = &[
    (Signal::ArmPosition, true),
    (Signal::ArmVelocity, false),
    (Signal::SpringForce, true),
    (Signal::MotorSpeed, true),
    (Signal::MotorCurrent, true),
    (Signal::MotorVoltage, false),
    (Signal::BeltForce, false),
    (Signal::SpringDeflection, false),
    (Signal::BeltElongation, false),
    (Signal::TachoVoltage, false),
    (Signal::LowerContactForce, false),
    (Signal::UpperContactForce, false),
    (Signal::BlockDiagramMotorCurrent, false),
    (Signal::BlockDiagramMotorSpeed, false),
];

/// Which panel a narrow window shows (a wide one shows all three).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// The schematic and the plots.
    Plots,
    /// The parameter panel.
    Parameters,
    /// The analysis panel.
    Analysis,
}

impl View {
    /// Tab title.
    pub fn title(self) -> &'static str {
        match self {
            View::Plots => "Plots",
            View::Parameters => "Parameters",
            View::Analysis => "Analysis",
        }
    }
}

/// Frequencies of the Bode plot (log-spaced, 0.1 Hz…1 kHz).
pub const BODE_POINTS: usize = 160;

/// Playback speeds of the animation (1 = real time).
pub const SPEEDS: &[f64] = &[1.0, 0.25, 0.1, 0.01];

/// The whole app state.
pub struct AppState {
    /// Scenario, parameters, modelling choices, horizon and method.
    pub run: Run,
    /// The last successful simulation.
    pub result: Option<SimResult>,
    /// Its analysis (modes, dominant-mode sensitivities, time constants, limits, metrics, Bode):
    /// everything the visible panels show, computed with the simulation.
    pub analysis: Option<Analysis>,
    /// What the analyses reuse between changes (the time constants).
    analysis_cache: analysis::Cache,
    /// Task 10 comparison (computed on request).
    pub solver_comparison: Option<Vec<SolverComparison>>,
    /// Why the current settings were not simulated: a solver failure on valid settings (an
    /// invalid change is refused and reverted by [`AppState::set`]); the last valid result stays
    /// on screen.
    pub error: Option<SimError>,
    /// Messages for the user: refused values, ignored link parts, saved files.
    pub notices: Vec<String>,
    /// Baselines.
    pub pinned: Vec<Pinned>,
    /// Time cursor [s], shared by plots and animation.
    pub cursor_s: f64,
    /// Whether the animation plays.
    pub playing: bool,
    /// Playback speed factor.
    pub speed: f64,
    /// Which channels are plotted.
    pub shown: Vec<(Signal, bool)>,
    /// Text typed into the value fields (kept until accepted or refused).
    pub value_text: BTreeMap<ParamKey, String>,
    /// Wall time of the last recompute [ms]: simulation and every analysis the panels show.
    pub solve_ms: f64,
    /// Of `solve_ms`, the simulation alone [ms] (the rest is the analyses).
    pub simulate_ms: f64,
    /// Page address (web) used to build the shareable link.
    pub base_url: String,
    /// Pending platform requests.
    pub requests: Vec<Request>,
    /// Incremented on every successful recompute (lets the platform layer update the URL).
    pub generation: u64,
    /// The panel shown in a narrow window.
    pub view: View,
    /// The phone's Plots tab: the plot picked to show large (none: the first one plotted) and
    /// the slider picked under it (none: the scenario's default); kept across a reload.
    pub phone_picks: (Option<Signal>, Option<ParamKey>),
    /// Baselines pinned so far (their ids).
    pub pins_made: u64,
    /// Set to open every collapsible section of the analysis panel on the next frame
    /// (the scripting API's `openAllPanels()`).
    pub open_all_panels: bool,
    /// Scenarios or workbench.
    pub mode: Mode,
    /// The model workbench.
    pub workbench: crate::workbench::WorkbenchState,
    /// The lab guide and the student's answers.
    pub lab: crate::lab::LabState,
    /// The state space A, B, C, D of the current configuration (Preparation 1), computed with
    /// the simulation; the error says why there is none.
    pub state_space: Option<Result<StateSpace, String>>,
    // --- bond graph (Scenarios mode) ---
    /// Whether the bond-graph window is open.
    pub show_bond_graph: bool,
    /// The bond graph of the current parameters and modelling choices (or why there is none),
    /// built by [`AppState::refresh_bond_graph`] when the configuration changes, not per frame.
    pub bond_graph: Option<Result<BondGraph, String>>,
    /// The configuration `bond_graph` was built for.
    bond_graph_for: Option<(Parameters, measbot_sim::robot::Fidelity)>,
    /// The component whose element the pointer is on in the bond graph.
    pub bond_graph_highlight: Option<String>,
    /// How many times the bond graph was built this session.
    pub bond_graph_builds: u64,
    // --- figures and report ---
    /// The plots marked for the report (figure keys, in marking order; kept in the link).
    pub report_marks: Vec<String>,
    /// Each plot's visible x range, as last drawn (a plot drawn over its whole run has none).
    pub plot_ranges: BTreeMap<String, (f64, f64)>,
    /// The distance measurement's sweep over the approach speed (started from the analysis
    /// panel; cleared when the settings change).
    pub distance_sweep: Option<crate::distance_sweep::DistanceSweep>,
    /// How many notices and workbench messages the status line has seen, and whether the
    /// newest message is the workbench's (see [`AppState::newest_message_is_workbench`]).
    messages_seen: ([usize; 2], bool),
    /// Whether the start opened a model of its own (a link's or a file's that opened): then
    /// the autosave does not replace it (it stays under Versions).
    pub model_opened: bool,
    /// Whether the Lab guide's current step is shown beside the Scenarios and the workbench
    /// (the split view; the student collapses it, and it stays so until opened again).
    pub guide_docked: bool,
    /// The student's own bond graph (seed 001 S1 Prep. 1, ex. 4) with its editor; its drawing
    /// is kept as JSON by [`crate::ui::bond_graph_editor::BondGraphEditor::json`].
    pub bond_graph_editor: crate::ui::bond_graph_editor::BondGraphEditor,
}

impl AppState {
    /// A fresh state on a scenario, simulated.
    pub fn new(scenario: Scenario) -> Self {
        let mut s = AppState {
            run: Run::new(scenario),
            result: None,
            analysis: None,
            analysis_cache: analysis::Cache::default(),
            solver_comparison: None,
            error: None,
            notices: Vec::new(),
            pinned: Vec::new(),
            cursor_s: 0.0,
            playing: false,
            speed: 1.0,
            shown: PLOT_CHANNELS.to_vec(),
            value_text: BTreeMap::new(),
            solve_ms: 0.0,
            simulate_ms: 0.0,
            base_url: String::new(),
            requests: Vec::new(),
            generation: 0,
            view: View::Plots,
            phone_picks: (None, None),
            open_all_panels: false,
            pins_made: 0,
            mode: Mode::Scenarios,
            workbench: Default::default(),
            lab: Default::default(),
            state_space: None,
            show_bond_graph: false,
            bond_graph: None,
            bond_graph_for: None,
            bond_graph_highlight: None,
            bond_graph_builds: 0,
            report_marks: Vec::new(),
            plot_ranges: BTreeMap::new(),
            distance_sweep: None,
            messages_seen: ([0, 0], false),
            model_opened: false,
            guide_docked: true,
            bond_graph_editor: Default::default(),
        };
        s.recompute();
        s
    }

    /// A state restored from a URL fragment (`scenario=…&key=value…`); unknown or invalid parts
    /// are listed in `notices` and ignored, the rest applies.
    pub fn from_fragment(fragment: &str) -> Self {
        let frag = fragment.trim_start_matches('#');
        let pairs: Vec<(String, String)> = frag
            .split('&')
            .filter(|p| !p.is_empty())
            .map(|p| match p.split_once('=') {
                Some((k, v)) => (crate::link::decode(k), crate::link::decode(v)),
                None => (crate::link::decode(p), String::new()),
            })
            .collect();
        let mut ignored = Vec::new();
        let scenario = match pairs.iter().find(|(k, _)| k == "scenario") {
            Some((_, v)) => match Scenario::parse(v) {
                Ok(s) => s,
                Err(e) => {
                    ignored.push(e.to_string());
                    Scenario::RobotCurrentStep
                }
            },
            None => Scenario::RobotCurrentStep,
        };
        let mut run = Run::new(scenario);
        let mode = match pairs.iter().find(|(k, _)| k == "mode").map(|(_, v)| v.as_str()) {
            Some("workbench") => Mode::Workbench,
            Some("lab") => Mode::Lab,
            Some("scenarios") | None => Mode::Scenarios,
            Some(other) => {
                ignored.push(format!("mode: '{other}' is not a mode (lab, workbench, scenarios)"));
                Mode::Scenarios
            }
        };
        let mut report_marks = Vec::new();
        if let Some((_, marks)) = pairs.iter().find(|(k, _)| k == "report") {
            for m in marks.split(',').filter(|m| !m.is_empty()) {
                if crate::figures::is_figure_key(m) {
                    report_marks.push(m.to_string());
                } else {
                    ignored.push(format!(
                        "report: '{m}' is not a plot (plot:CHANNEL, bode:magnitude, bode:phase, workbench:VARIABLE)"
                    ));
                }
            }
        }
        for (k, v) in pairs
            .iter()
            .filter(|(k, _)| k != "scenario" && k != "mode" && k != "model" && k != "report")
        {
            if let Err(e) = run.set(k, v) {
                ignored.push(e.to_string());
            }
        }
        // the combination may still be invalid (e.g. current source with inductance): then keep defaults
        let mut s = AppState::new(scenario);
        if run != s.run {
            let old = std::mem::replace(&mut s.run, run);
            s.recompute();
            if let Some(e) = s.error.take() {
                ignored.push(format!("the link's settings could not be simulated ({e}); defaults kept"));
                s.run = old;
                s.recompute();
            }
        }
        s.mode = mode;
        s.report_marks = report_marks;
        if let Some((_, text)) = pairs.iter().find(|(k, _)| k == "model") {
            match s.workbench.open_text("the link's model", text) {
                Ok(()) => {
                    s.mode = Mode::Workbench;
                    s.model_opened = true;
                }
                Err(e) => ignored.push(format!("model: {e}")),
            }
        }
        // one message for the whole link, so that no ignored part hides behind another
        if !ignored.is_empty() {
            s.notices.push(format!(
                "link: ignored {} part{}: {}",
                ignored.len(),
                if ignored.len() == 1 { "" } else { "s" },
                ignored.join("; ")
            ));
        }
        s
    }

    /// Whether the newest message is in the workbench's list rather than in `notices`: the list
    /// that grew last since the previous call (the status line shows that one's newest);
    /// without news, the workbench's in the workbench and the notices elsewhere.
    pub fn newest_message_is_workbench(&mut self) -> bool {
        let lens = [self.notices.len(), self.workbench.messages.len()];
        let (seen, newest) = &mut self.messages_seen;
        if lens[1] > seen[1] {
            *newest = true;
        } else if lens[0] > seen[0] {
            *newest = false;
        } else if lens != *seen {
            // one was dismissed or cleared: the mode's own list
            *newest = self.mode == Mode::Workbench;
        }
        *seen = lens;
        match (lens[0], lens[1]) {
            (0, _) => true,
            (_, 0) => false,
            _ => *newest,
        }
    }

    /// Switches scenario: its defaults replace parameters and modelling choices; baselines stay.
    pub fn select_scenario(&mut self, scenario: Scenario) {
        self.run = Run::new(scenario);
        self.value_text.clear();
        self.cursor_s = 0.0;
        self.recompute();
    }

    /// Applies `key=value` exactly as the CLI's `--set` (parameter, fidelity option, solver
    /// method, `t-end`, `dt`). An invalid value or combination changes nothing and the message
    /// is kept in `notices`; valid settings on which the solver fails are kept, with `error`
    /// saying why (the last valid run stays on screen), so the user sees what failed.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let before = self.run.clone();
        match self.run.set(key, value) {
            Ok(()) => {
                self.recompute();
                match &self.error {
                    Some(e) if e.is_invalid() => {
                        // a combination that cannot be built: refuse it, keep the previous settings
                        let msg = format!("{key}={value} refused: {e}");
                        self.run = before;
                        self.recompute();
                        self.notices.push(msg.clone());
                        Err(msg)
                    }
                    Some(e) => Err(format!("{key}={value}: {e}")),
                    None => Ok(()),
                }
            }
            Err(e) => {
                let msg = e.to_string();
                self.notices.push(msg.clone());
                Err(msg)
            }
        }
    }

    /// Sets a parameter value (slider moves).
    pub fn set_param(&mut self, key: ParamKey, value: f64) -> Result<(), String> {
        self.set(key.as_str(), &format!("{value:e}"))
    }

    /// Back to the scenario's default for one parameter.
    pub fn reset_param(&mut self, key: ParamKey) {
        let d = self.run.scenario.parameters().get(key);
        self.value_text.remove(&key);
        let _ = self.set_param(key, d);
    }

    /// Back to the scenario's defaults for everything.
    pub fn reset_all(&mut self) {
        self.select_scenario(self.run.scenario);
        self.notices.clear();
    }

    /// Simulates and analyses the current settings. On failure the previous result stays and
    /// `error` says why.
    pub fn recompute(&mut self) {
        let start = Instant::now();
        self.solver_comparison = None;
        let opts = AnalysisOptions {
            sensitivity: true,
            solver_comparison: false,
            bode_points: BODE_POINTS,
        };
        let cache = &mut self.analysis_cache;
        let simulated = self.run.simulate();
        self.simulate_ms = start.elapsed().as_secs_f64() * 1e3;
        match simulated.and_then(|res| analysis::analyse_result_cached(&self.run, &res, opts, cache).map(|a| (res, a))) {
            Ok((res, a)) => {
                self.result = Some(res);
                self.analysis = Some(a);
                self.state_space = Some(StateSpace::of_run(&self.run, &Selection::default()).map_err(|e| e.to_string()));
                self.error = None;
                self.generation += 1;
            }
            Err(e) => self.error = Some(e),
        }
        self.cursor_s = self.cursor_s.clamp(0.0, self.run.t_end);
        if self.distance_sweep.as_ref().is_some_and(|s| s.run != self.run) {
            self.distance_sweep = None;
        }
        self.refresh_bond_graph();
        self.solve_ms = start.elapsed().as_secs_f64() * 1e3;
    }

    /// Opens Task 2's block diagram (Preparation 1's integrators, gains and sums) in the
    /// workbench, compared with the component motor.
    pub fn open_block_diagram(&mut self) {
        match self.workbench.open_scenario(measbot_sim::scenario::Scenario::MotorBlockDiagram) {
            Ok(()) => self.mode = Mode::Workbench,
            Err(e) => self.workbench.messages.push(e),
        }
    }

    /// Opens or closes the bond-graph window (building the graph when it opens).
    pub fn toggle_bond_graph(&mut self) {
        self.show_bond_graph = !self.show_bond_graph;
        self.refresh_bond_graph();
    }

    /// Builds the bond graph of the current parameters and modelling choices when the window is
    /// open and they changed since it was built; a network the graph cannot represent leaves
    /// the reason instead.
    pub fn refresh_bond_graph(&mut self) {
        if !self.show_bond_graph {
            return;
        }
        let config = (self.run.params.clone(), self.run.fidelity);
        if self.bond_graph_for.as_ref() == Some(&config) {
            return;
        }
        let title = {
            let diff: Vec<String> = self.differences().into_iter().map(|(k, v)| format!("{k}={v}")).collect();
            if diff.is_empty() {
                self.run.scenario.name().to_string()
            } else {
                format!("{} ({})", self.run.scenario.name(), diff.join(", "))
            }
        };
        self.bond_graph = Some(
            measbot_sim::robot::network(&self.run.params, &self.run.fidelity)
                .and_then(|net| BondGraph::from_network(&net))
                .map(|g| g.with_title(title))
                .map_err(|e| e.to_string()),
        );
        self.bond_graph_for = Some(config);
        self.bond_graph_builds += 1;
    }

    /// The bond graph as SVG, when there is one.
    pub fn bond_graph_svg(&self) -> Option<String> {
        let graph = if self.mode == Mode::Workbench {
            &self.workbench.bond_graph
        } else {
            &self.bond_graph
        };
        match graph {
            Some(Ok(g)) => Some(g.to_svg()),
            _ => None,
        }
    }

    /// Suggested file name for the bond graph's SVG.
    pub fn bond_graph_file_name(&self) -> String {
        if self.mode == Mode::Workbench {
            let model = self.workbench.doc().class_path().rsplit('.').next().unwrap_or("model").to_string();
            return format!("{model}-bond-graph.svg");
        }
        format!("measbot-{}-bond-graph.svg", self.run.scenario.name())
    }

    /// Runs the Task 10 solver comparison.
    pub fn compute_solver_comparison(&mut self) {
        match analysis::solver_comparison(&self.run) {
            Ok(rows) => self.solver_comparison = Some(rows),
            Err(e) => self.notices.push(format!("solver comparison: {e}")),
        }
    }

    /// The settings that differ from the scenario's defaults, as `key=value` pairs.
    pub fn differences(&self) -> Vec<(String, String)> {
        self.run.differences()
    }

    /// The URL fragment for the current state (without `#`).
    pub fn fragment(&self) -> String {
        let mut s = format!("scenario={}", self.run.scenario.name());
        for (k, v) in self.differences() {
            s.push('&');
            s.push_str(&k);
            s.push('=');
            s.push_str(&v);
        }
        match self.mode {
            Mode::Workbench => s.push_str("&mode=workbench"),
            Mode::Lab => s.push_str("&mode=lab"),
            Mode::Scenarios => {}
        }
        if !self.report_marks.is_empty() {
            s.push_str("&report=");
            s.push_str(&crate::link::encode(&self.report_marks.join(",")));
        }
        s
    }

    /// The shareable link.
    pub fn link(&self) -> String {
        format!("{}#{}", self.base_url, self.fragment())
    }

    /// A link that opens the workbench's model (its Modelica text in the fragment), or why
    /// the model is too large for one (then Save it as a file).
    pub fn workbench_link(&self) -> Result<String, String> {
        let text = self.workbench.text();
        if text.len() > MAX_LINK_MODEL_BYTES {
            return Err(format!(
                "the model's text is {} kB, more than a link carries ({} kB): save it as a file instead",
                text.len() / 1024,
                MAX_LINK_MODEL_BYTES / 1024
            ));
        }
        Ok(format!("{}#mode=workbench&model={}", self.base_url, crate::link::encode(&text)))
    }

    /// Keeps the current run as a baseline, labelled by what differs from the defaults.
    pub fn pin(&mut self) {
        let Some(res) = &self.result else { return };
        let diff = self.differences();
        let label = if diff.is_empty() {
            "defaults".to_string()
        } else {
            diff.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(", ")
        };
        self.pins_made += 1;
        self.pinned.push(Pinned {
            id: self.pins_made,
            label,
            times: res.times.clone(),
            channels: res.channels.clone(),
        });
    }

    /// CSV of the current run.
    pub fn csv(&self) -> Option<String> {
        self.result.as_ref().map(|r| r.to_csv())
    }

    /// Suggested file name for the CSV export.
    pub fn csv_file_name(&self) -> String {
        format!("measbot-{}.csv", self.run.scenario.name())
    }

    /// File name of the FMU export.
    pub fn fmu_file_name(&self) -> String {
        format!("measbot-{}.fmu", self.run.scenario.name())
    }

    /// Moves the time cursor by `wall_dt` seconds of wall time when playing (wraps at the end).
    pub fn advance(&mut self, wall_dt: f64) {
        if self.playing {
            self.cursor_s += wall_dt * self.speed;
            if self.cursor_s > self.run.t_end {
                self.cursor_s = 0.0;
            }
        }
    }

    /// Index of the sample at or before the cursor.
    pub fn cursor_index(&self) -> Option<usize> {
        let r = self.result.as_ref()?;
        let k = (self.cursor_s / self.run.dt).floor().max(0.0) as usize;
        Some(k.min(r.times.len().saturating_sub(1)))
    }

    /// The scripting snapshot: the same keys and numbers as `measbot-cli analyse --format json`
    /// (`modes`, `time_constants`, `limits`, …) plus `scenario`, `params`, `last` and `solve_ms`.
    pub fn snapshot_json(&self) -> String {
        let mut error = self.error.as_ref().map(|e| {
            serde_json::json!({
                "kind": if e.is_invalid() { "invalid configuration" } else { "solver failed" },
                "message": e.to_string(),
            })
        });
        let mut v = match self.analysis.as_ref().map(serde_json::to_value) {
            Some(Ok(a)) => a,
            Some(Err(e)) => {
                error =
                    Some(serde_json::json!({ "kind": "snapshot", "message": format!("the analysis could not be written as JSON: {e}") }));
                serde_json::json!({})
            }
            None => serde_json::json!({}),
        };
        if let Some(obj) = v.as_object_mut() {
            obj.insert("scenario".into(), serde_json::json!(self.run.scenario.name()));
            obj.insert("solve_ms".into(), serde_json::json!(self.solve_ms));
            obj.insert("simulate_ms".into(), serde_json::json!(self.simulate_ms));
            obj.insert("error".into(), serde_json::json!(error));
            obj.insert("notices".into(), serde_json::json!(self.notices));
            obj.insert("fragment".into(), serde_json::json!(self.fragment()));
            obj.insert(
                "pinned".into(),
                serde_json::json!(self.pinned.iter().map(|p| p.label.clone()).collect::<Vec<_>>()),
            );
        }
        // a Value's Display is its JSON text (infallible, unlike `to_string` on a generic value)
        v.to_string()
    }

    /// The first data-sheet limit the run crosses, in words with its time (Task 9).
    pub fn first_limit_crossed(&self) -> Option<String> {
        let a = self.analysis.as_ref()?;
        let first = a
            .limits
            .iter()
            .filter_map(|l| l.first_time_s.map(|t| (t, l)))
            .min_by(|x, y| x.0.total_cmp(&y.0))?;
        let (t, l) = first;
        let others = a.limits.iter().filter(|l| l.exceeded).count() - 1;
        Some(format!(
            "first limit crossed: {} (|value| > {} {}) at t = {} s{}",
            l.description,
            fmt_num(l.limit),
            l.unit,
            fmt_num(t),
            if others > 0 {
                format!("; {others} more in the Limits list")
            } else {
                String::new()
            }
        ))
    }

    /// Whether a parameter differs from the scenario default.
    pub fn is_changed(&self, key: ParamKey) -> bool {
        self.run.params.get(key) != self.run.scenario.parameters().get(key)
    }

    /// Scenario defaults (for marks on the sliders).
    pub fn defaults(&self) -> Parameters {
        self.run.scenario.parameters()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fragment_round_trip_and_bad_links() {
        let mut s = AppState::new(Scenario::RobotCurrentStep);
        s.set("arm.spring_stiffness", "30000").unwrap();
        s.set("fidelity.belt", "rigid").unwrap();
        let f = s.fragment();
        assert_eq!(f, "scenario=robot-current-step&arm.spring_stiffness=30000&fidelity.belt=rigid");
        let r = AppState::from_fragment(&format!("#{f}"));
        assert_eq!(r.run, s.run);
        assert!(r.notices.is_empty());
        let bad = AppState::from_fragment("#scenario=robot-current-step&arm.mass=-3&foo=1&arm.friction=50");
        assert_eq!(bad.run.params.get(ParamKey::ArmFriction), 50.0);
        assert_eq!(bad.run.params.get(ParamKey::ArmMass), 5.5);
        assert_eq!(bad.notices.len(), 1, "{:?}", bad.notices);
        assert!(
            bad.notices[0].contains("2 parts") && bad.notices[0].contains("arm.mass") && bad.notices[0].contains("foo"),
            "both bad parts are named in one message: {:?}",
            bad.notices
        );
        let inv = AppState::from_fragment("#scenario=robot-current-step&fidelity.inductance=linear");
        assert!(inv.error.is_none() && inv.notices[0].contains("defaults kept"));
        assert_eq!(crate::link::decode("a%3Db+c"), "a=b+c");
    }

    #[test]
    fn the_lab_mode_is_in_the_link() {
        let mut s = AppState::from_fragment("#scenario=motor-free-shaft&mode=lab");
        assert_eq!(s.mode, Mode::Lab);
        assert_eq!(s.fragment(), "scenario=motor-free-shaft&mode=lab");
        s.mode = Mode::Scenarios;
        assert_eq!(s.fragment(), "scenario=motor-free-shaft");
        let bad = AppState::from_fragment("#mode=guide");
        assert!(
            bad.notices[0].contains("'guide' is not a mode (lab, workbench, scenarios)"),
            "{:?}",
            bad.notices
        );
    }

    #[test]
    fn a_solver_failure_keeps_the_settings_and_says_so() {
        // 100 A drives the tan-law spring into its singularity: valid settings, failed solve
        let mut s = AppState::new(Scenario::RobotNonlinearSpring);
        let last_valid = s.result.as_ref().map(|r| r.times.len());
        let e = s.set("input.current", "100").unwrap_err();
        assert!(e.contains("failed at t ="), "{e}");
        assert_eq!(s.run.params.get(ParamKey::InputCurrent), 100.0, "the user's value stays");
        let err = s.error.as_ref().expect("the failure is shown");
        assert!(!err.is_invalid(), "{err}");
        assert_eq!(
            s.result.as_ref().map(|r| r.times.len()),
            last_valid,
            "the last valid run stays on screen"
        );
        let snap: serde_json::Value = serde_json::from_str(&s.snapshot_json()).unwrap();
        assert_eq!(snap["error"]["kind"], "solver failed");
        s.set("input.current", "3.9").unwrap();
        assert!(s.error.is_none());
    }

    #[test]
    fn refused_combination_keeps_the_previous_settings() {
        let mut s = AppState::new(Scenario::RobotCurrentStep);
        let before = s.run.clone();
        assert!(s.set("fidelity.inductance", "linear").is_err());
        assert_eq!(s.run, before);
        assert!(s.error.is_none() && s.result.is_some());
    }
}
