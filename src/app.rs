//! The `eframe::App`: draws [`crate::ui::show`] and carries out platform requests.

pub mod autosave;

use crate::state::{AppState, Request};
use autosave::{Versions, SESSION_KEY, VERSIONS_KEY, VIEW_KEY};
use std::cell::RefCell;
use std::rc::Rc;

/// Platform services the app needs (different on web and desktop).
pub trait Platform {
    /// Saves text as a file (`mime` its type: `text/csv`, `text/plain`); returns a message for
    /// the user. The web downloads it, the desktop writes it.
    fn save_text(&self, file_name: &str, mime: &str, text: &str) -> String;
    /// Saves a figure's SVG rasterized as PNG; returns a message for the user. The web lets
    /// the browser rasterize it and downloads the PNG, the desktop rasterizes and writes it.
    fn save_png(&self, file_name: &str, svg: &str) -> String;
    /// Saves `what` as an FMI 2.0 FMU named `file_name`; returns a message for the user. Only
    /// the desktop can: the FMU carries measbot's native binary.
    fn export_fmu(&self, _file_name: &str, _what: FmuOf) -> String {
        FMU_NOT_ON_WEB.into()
    }
    /// Asks for a Modelica file (the web's file picker; the desktop reads `path`); `done` gets
    /// its name and text, or why there is none — now or later.
    fn open_text(&self, path: &str, done: OpenDone);
    /// Keeps `text` under `key` (an [`autosave`] key) so that a reload or a closed window loses
    /// nothing: the web in its localStorage (`measbot.KEY`), the desktop in the file
    /// `$XDG_DATA_HOME/measbot/KEY`.
    fn keep(&self, _key: &str, _text: &str) {}
    /// The text kept under `key`, if any.
    fn kept(&self, _key: &str) -> Option<String> {
        None
    }
    /// Keeps the lab answers (JSON) so that a reload or a closed window loses nothing.
    fn save_lab_answers(&self, _json: &str) {}
    /// The kept lab answers, if any.
    fn restore_lab_answers(&self) -> Option<String> {
        None
    }
    /// Called with the new URL fragment once the state has rested for [`FRAGMENT_DELAY`] after
    /// a successful recompute.
    fn state_changed(&self, _fragment: &str) {}
}

/// What an FMU is exported of.
#[derive(Clone, Copy, Debug)]
pub enum FmuOf<'a> {
    /// A scenario configuration (the scenario bar's run).
    Run(&'a measbot_sim::scenario::Run),
    /// The workbench's model: its file name, Modelica text and class.
    Model {
        /// File name (`motor.mo`).
        file_name: &'a str,
        /// The whole file's text.
        text: &'a str,
        /// The class simulated (`MotorStep`).
        class: &'a str,
    },
}

/// Why the web page offers no FMU export.
pub const FMU_NOT_ON_WEB: &str = "FMU export needs the desktop app: an FMU carries measbot's native Linux binary, which a web page cannot provide (install measbot on a Linux PC and export there)";

/// What [`Platform::open_text`] calls with the chosen file: (name, text) or why there is none.
pub type OpenDone = Box<dyn FnOnce(Result<(String, String), String>)>;

/// How long the workbench must rest after an edit before it is autosaved.
pub const AUTOSAVE_DELAY: std::time::Duration = std::time::Duration::from_millis(800);

/// How long the state must rest before the URL fragment is updated.
pub const FRAGMENT_DELAY: std::time::Duration = std::time::Duration::from_millis(300);

/// What a frame hook learns about the frames so far.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameReport {
    /// Frames drawn so far, this one included.
    pub frames: u64,
    /// CPU time of the previous frame [ms] (logic, tessellation and paint calls; eframe's
    /// `frame.info().cpu_usage`), and that frame's number.
    pub previous_frame: Option<(u64, f64)>,
    /// Wall time of this frame's app code [ms]: the panels' layout (`ui::show`), without
    /// eframe's tessellation and paint.
    pub ui_ms: f64,
}

/// A hook run once per frame after drawing.
pub type FrameHook = Box<dyn FnMut(&egui::Context, FrameReport)>;

/// The app: shared state (the web scripting API holds the same `Rc`) and the platform.
pub struct MeasbotApp {
    /// The state, shared with the scripting API on the web.
    pub state: Rc<RefCell<AppState>>,
    platform: Box<dyn Platform>,
    seen_generation: u64,
    /// The URL fragment of the newest change, not yet handed to the platform, and when it came.
    pending_fragment: Option<(String, web_time::Instant)>,
    frames: u64,
    /// What was autosaved last (workbench revision, its baselines, the scenarios' baselines),
    /// and when the newest change was first seen.
    autosaved: (AutosaveKey, Option<web_time::Instant>),
    /// The workbench's `replacements` when this app last kept its newest version (an edit of
    /// the same model in the same sitting extends that version).
    sitting: Option<u64>,
    /// The same for the lab answers.
    lab_saved: (u64, Option<web_time::Instant>),
    /// The same for the view ([`autosave::view_json`]).
    view_saved: (autosave::ViewKey, Option<web_time::Instant>),
    /// Called once per frame after drawing (the native screenshot mode uses it).
    pub after_frame: Option<FrameHook>,
    /// Keyboard focus: the widget focused at the end of the last frame, whether Tab was
    /// pressed in it, the widget to scroll into view on the next frame, and the one with a
    /// focus ring (focused by the keyboard).
    focus: FocusTrack,
}

/// See [`MeasbotApp`]'s `focus`.
#[derive(Default)]
struct FocusTrack {
    last: Option<egui::Id>,
    tab: bool,
    reveal: Option<egui::Id>,
    ring: Option<egui::Id>,
}

impl MeasbotApp {
    /// An app over a state.
    pub fn new(state: Rc<RefCell<AppState>>, platform: Box<dyn Platform>) -> Self {
        let key = autosave_key(&state.borrow());
        let lab_revision = state.borrow().lab.revision;
        let view = autosave::view_key(&state.borrow());
        MeasbotApp {
            autosaved: (key, None),
            view_saved: (view, None),
            sitting: None,
            lab_saved: (lab_revision, None),
            state,
            platform,
            seen_generation: 0,
            pending_fragment: None,
            frames: 0,
            after_frame: None,
            focus: FocusTrack::default(),
        }
    }
}

/// What the autosave follows: the workbench's revision, how many workbench baselines there
/// are, and the scenarios' baselines (the newest id and how many).
type AutosaveKey = (u64, usize, u64, usize);

fn autosave_key(st: &AppState) -> AutosaveKey {
    (st.workbench.revision, st.workbench.pinned.len(), st.pins_made, st.pinned.len())
}

impl MeasbotApp {
    /// Brings back the autosaved workbench and the view ([`autosave::restore_view`]): the kept
    /// versions (listed under "Versions"), and —
    /// unless the start opened a model of its own ([`AppState::model_opened`]: a link's or a
    /// file's, which then never replaces the autosave) — the newest version that opens, with its
    /// undo history and baselines; the scenarios' baselines in any case. What does not open is
    /// said, and an older version is tried.
    pub fn restore_autosave(&mut self) {
        let mut st = self.state.borrow_mut();
        let st = &mut *st;
        let versions = match self.platform.kept(VERSIONS_KEY) {
            Some(json) => Versions::from_json(&json).unwrap_or_else(|e| {
                st.notices.push(format!("{e}: the workbench starts without its autosave"));
                Versions::default()
            }),
            None => Versions(
                self.platform
                    .kept(autosave::LEGACY_KEY)
                    .map(|text| autosave::Version {
                        started_ms: 0.0,
                        saved_ms: 0.0,
                        summary: String::new(),
                        text,
                    })
                    .into_iter()
                    .collect(),
            ),
        };
        let session: Option<serde_json::Value> = self.platform.kept(SESSION_KEY).and_then(|j| match serde_json::from_str(&j) {
            Ok(v) => Some(v),
            Err(e) => {
                st.notices
                    .push(format!("the kept undo history and baselines do not read ({e}); they start empty"));
                None
            }
        });
        if let Some(session) = &session {
            restore_scenario_baselines(st, &session["scenario_baselines"]);
        }
        let newest = versions.0.last().map(|v| autosave::format_time(v.saved_ms));
        if st.model_opened {
            if let Some(t) = newest {
                st.workbench.messages.push(format!(
                    "the link's model is open; your autosaved model ({t}) is kept under Versions"
                ));
            }
        } else {
            let mut failed = Vec::new();
            for (i, v) in versions.0.iter().enumerate().rev() {
                match measbot_sim::workbench::Document::open(&v.text) {
                    Ok(doc) => {
                        let newest = i + 1 == versions.0.len();
                        st.workbench = crate::workbench::WorkbenchState::new(doc);
                        let mut said = format!("the autosaved model of {} was restored", autosave::format_time(v.saved_ms));
                        if let (true, Some(session)) = (newest, &session) {
                            said += &restore_session(&mut st.workbench, session, &v.text);
                        }
                        failed.push(said);
                        break;
                    }
                    Err(e) => failed.push(format!(
                        "the autosaved version of {} does not open ({e}); an older one is tried",
                        autosave::format_time(v.saved_ms)
                    )),
                }
            }
            st.workbench.messages.extend(failed);
        }
        st.workbench.versions = versions;
        if let Some(json) = self.platform.kept(VIEW_KEY) {
            if let Err(e) = autosave::restore_view(st, &json) {
                st.notices.push(e);
            }
        }
        self.autosaved = (autosave_key(st), None);
        self.view_saved = (autosave::view_key(st), None);
        self.sitting = None;
    }

    /// Keeps the workbench now (its newest version and the session), whether or not it has
    /// rested: before the window closes, and for tests.
    pub fn flush_autosave(&mut self) {
        let mut st = self.state.borrow_mut();
        keep_workbench(self.platform.as_ref(), &mut self.sitting, &mut st);
        self.autosaved = (autosave_key(&st), None);
        self.platform.keep(VIEW_KEY, &autosave::view_json(&st));
        self.view_saved = (autosave::view_key(&st), None);
    }
}

/// Keeps the workbench on `platform`: its newest version (extending this sitting's, see
/// the app's `sitting`) and the session.
fn keep_workbench(platform: &dyn Platform, sitting: &mut Option<u64>, st: &mut AppState) {
    {
        let wb = &mut st.workbench;
        let extend = *sitting == Some(wb.replacements);
        wb.versions
            .keep(&wb.text(), &autosave::summary(wb.doc()), autosave::now_ms(), extend);
        *sitting = Some(wb.replacements);
        platform.keep(VERSIONS_KEY, &wb.versions.to_json());
        let baselines: Vec<serde_json::Value> = wb
            .pinned
            .iter()
            .map(|(label, sim)| serde_json::json!({"label": label, "run": autosave::channels_json(&sim.times, &sim.channels)}))
            .collect();
        let scenario: Vec<serde_json::Value> = st
            .pinned
            .iter()
            .map(|p| serde_json::json!({"label": p.label, "run": autosave::channels_json(&p.times, &p.channels)}))
            .collect();
        let session = serde_json::json!({
            "history": autosave::history_json(&wb.editor),
            "baselines": baselines,
            "scenario_baselines": scenario,
        });
        platform.keep(SESSION_KEY, &session.to_string());
    }
}

/// The unit of a kept baseline's channel: that of the same channel in `channels` (the live
/// run), else none (units are static names; a baseline is drawn in its live channel's plot).
fn unit_among(channels: &[measbot_sim::scenario::Channel], name: &str) -> &'static str {
    channels.iter().find(|c| c.name == name).map_or("", |c| c.unit)
}

/// The workbench's undo history and baselines from `session`, if it belongs to version
/// `text`; returns what was restored, for the message.
fn restore_session(wb: &mut crate::workbench::WorkbenchState, session: &serde_json::Value, text: &str) -> String {
    let mut said = String::new();
    match autosave::history_from_json(&session["history"], text) {
        Ok(Some(editor)) => {
            // the same file, perhaps another of its models (a subsystem's inside) edited
            wb.editor = editor;
            wb.update();
            wb.fit_view();
            said += " with its undo history";
        }
        Ok(None) => said += " (its undo history belongs to another version)",
        Err(e) => said += &format!(" (its undo history does not read: {e})"),
    }
    let live = wb.run.as_ref().map(|r| r.simulation.channels.clone()).unwrap_or_default();
    for b in session["baselines"].as_array().into_iter().flatten() {
        if let Some((times, channels)) = autosave::channels_from_json(&b["run"], |n, _| unit_among(&live, n)) {
            let label = b["label"].as_str().unwrap_or("baseline").to_string();
            wb.pinned.push((label, measbot_sim::modelica::Simulation { times, channels }));
        }
    }
    if !wb.pinned.is_empty() {
        said += &format!(" and {} baseline{}", wb.pinned.len(), if wb.pinned.len() == 1 { "" } else { "s" });
    }
    said + " (Versions lists the earlier ones)"
}

/// The scenarios' baselines kept with the autosave.
fn restore_scenario_baselines(st: &mut AppState, list: &serde_json::Value) {
    let live = st.result.as_ref().map(|r| r.channels.clone()).unwrap_or_default();
    for b in list.as_array().into_iter().flatten() {
        if let Some((times, channels)) = autosave::channels_from_json(&b["run"], |n, _| unit_among(&live, n)) {
            st.pins_made += 1;
            st.pinned.push(crate::state::Pinned {
                id: st.pins_made,
                label: b["label"].as_str().unwrap_or("baseline").to_string(),
                times,
                channels,
            });
        }
    }
}

/// Whether something at `revision`, last saved at `saved.0`, has rested [`AUTOSAVE_DELAY`] since
/// the change was first seen (then it counts as saved); otherwise asks for a frame when it will have.
fn rested<K: PartialEq>(saved: &mut (K, Option<web_time::Instant>), revision: K, ctx: &egui::Context) -> bool {
    if revision == saved.0 {
        return false;
    }
    let waited = saved.1.get_or_insert_with(web_time::Instant::now).elapsed();
    if waited >= AUTOSAVE_DELAY {
        *saved = (revision, None);
        true
    } else {
        ctx.request_repaint_after(AUTOSAVE_DELAY - waited);
        false
    }
}

impl MeasbotApp {
    /// Brings back the kept lab answers, if the platform has them (answers that no longer read
    /// are left alone and said so).
    pub fn restore_lab_answers(&mut self) {
        let Some(json) = self.platform.restore_lab_answers() else { return };
        let mut st = self.state.borrow_mut();
        if let Err(e) = st.lab.restore(&json) {
            st.notices.push(format!("{e}; the guide starts without them"));
        }
        self.lab_saved = (st.lab.revision, None);
    }
}

impl eframe::App for MeasbotApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.frame(ui, frame.info().cpu_usage);
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn on_exit(&mut self) {
        // an edit of the last moments, not yet rested
        if self.autosaved.1.is_some() || self.view_saved.1.is_some() {
            self.flush_autosave();
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        crate::ui::clear_colour(visuals)
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}

impl MeasbotApp {
    /// One frame: draws the app into `ui`, carries out its requests and keeps what rested;
    /// `cpu_usage` is the previous frame's CPU time [s] when the platform measured it (what
    /// eframe's `App::ui` does; tests call this with a fake platform).
    pub fn frame(&mut self, ui: &mut egui::Ui, cpu_usage: Option<f32>) {
        self.frames += 1;
        let started = web_time::Instant::now();
        let mut report = FrameReport {
            frames: self.frames,
            previous_frame: cpu_usage.map(|s| (self.frames - 1, f64::from(s) * 1e3)),
            ui_ms: 0.0,
        };
        let mut open_model = false;
        self.reveal_focus(ui.ctx());
        {
            let mut st = self.state.borrow_mut();
            crate::ui::show(ui, &mut st);
            let requests: Vec<Request> = st.requests.drain(..).collect();
            for r in requests {
                if r == Request::OpenModel {
                    open_model = true;
                    continue;
                }
                match r {
                    Request::CopyLink => {
                        let link = st.link();
                        ui.ctx().copy_text(link.clone());
                        st.notices.push(format!("link copied: {link}"));
                    }
                    Request::ExportCsv => {
                        let msg = match st.csv() {
                            Some(csv) => self.platform.save_text(&st.csv_file_name(), "text/csv", &csv),
                            None => "nothing to export yet".into(),
                        };
                        st.notices.push(msg);
                    }
                    Request::ExportFmu => {
                        let msg = self.platform.export_fmu(&st.fmu_file_name(), FmuOf::Run(&st.run));
                        st.notices.push(msg);
                    }
                    Request::ExportWorkbenchFmu => {
                        let wb = &mut st.workbench;
                        let text = wb.text();
                        let class = wb.doc().class_path().to_string();
                        let stem = wb.file_name.strip_suffix(".mo").unwrap_or(&wb.file_name).to_string();
                        let what = FmuOf::Model {
                            file_name: &wb.file_name,
                            text: &text,
                            class: &class,
                        };
                        let msg = self.platform.export_fmu(&format!("{stem}.fmu"), what);
                        wb.messages.push(msg);
                    }
                    Request::ExportWorkbenchCsv => {
                        let wb = &mut st.workbench;
                        let msg = match wb.csv() {
                            Some(csv) => {
                                let stem = wb.file_name.strip_suffix(".mo").unwrap_or(&wb.file_name);
                                self.platform.save_text(&format!("{stem}.csv"), "text/csv", &csv)
                            }
                            None => "nothing simulated to export yet".into(),
                        };
                        wb.messages.push(msg);
                    }
                    Request::SaveModel => {
                        let wb = &mut st.workbench;
                        let name = if cfg!(target_arch = "wasm32") {
                            wb.file_name.clone()
                        } else {
                            wb.path_text.clone()
                        };
                        let msg = self.platform.save_text(&name, "text/plain", &wb.text());
                        wb.messages.push(msg);
                    }
                    Request::ExportBondGraphSvg => {
                        let msg = match st.bond_graph_svg() {
                            Some(svg) => self.platform.save_text(&st.bond_graph_file_name(), "image/svg+xml", &svg),
                            None => "no bond graph to export (open it first)".into(),
                        };
                        st.notices.push(msg);
                    }
                    Request::ExportFigure { key, format } => {
                        let msg = match st.figure(&key) {
                            Some(f) => {
                                let svg = f.to_svg();
                                let name = st.figure_file_name(&key, format);
                                match format {
                                    crate::figures::ImageFormat::Svg => self.platform.save_text(&name, "image/svg+xml", &svg),
                                    crate::figures::ImageFormat::Png => self.platform.save_png(&name, &svg),
                                }
                            }
                            None => format!("{key}: there is no such plot to export now"),
                        };
                        if key.starts_with("workbench:") {
                            st.workbench.messages.push(msg);
                        } else {
                            st.notices.push(msg);
                        }
                    }
                    Request::SaveReport => {
                        // the lab section needs the guide (built on first use)
                        if let Err(e) = st.lab.guide() {
                            let msg = format!("the report has no lab section: {e}");
                            st.notices.push(msg);
                        }
                        let html = st.report_html();
                        let msg = self.platform.save_text(&st.report_file_name(), "text/html", &html);
                        st.notices.push(msg);
                    }
                    Request::OpenModel => {}
                    Request::CopyWorkbenchLink => match st.workbench_link() {
                        Ok(link) => {
                            ui.ctx().copy_text(link.clone());
                            st.workbench
                                .messages
                                .push(format!("link copied ({} characters): it opens this model", link.len()));
                        }
                        Err(e) => st.workbench.messages.push(e),
                    },
                }
            }
            // autosave once the workbench rests after an edit, the lab answers once the typing rests
            if rested(&mut self.autosaved, autosave_key(&st), ui.ctx()) {
                keep_workbench(self.platform.as_ref(), &mut self.sitting, &mut st);
            }
            if rested(&mut self.lab_saved, st.lab.revision, ui.ctx()) {
                self.platform.save_lab_answers(&st.lab.answers_json());
            }
            if rested(&mut self.view_saved, autosave::view_key(&st), ui.ctx()) {
                self.platform.keep(VIEW_KEY, &autosave::view_json(&st));
            }
            if st.generation != self.seen_generation {
                self.seen_generation = st.generation;
                self.pending_fragment = Some((st.fragment(), web_time::Instant::now()));
                // one more frame, so that this one's CPU time is reported (eframe measures a
                // frame after it is painted)
                ui.ctx().request_repaint();
            }
            // the link follows a moving slider once it rests: `history.replaceState` costs
            // several milliseconds a call in Chromium, too much for every step of a drag
            if let Some((fragment, at)) = &self.pending_fragment {
                let waited = at.elapsed();
                if waited >= FRAGMENT_DELAY {
                    self.platform.state_changed(fragment);
                    self.pending_fragment = None;
                } else {
                    ui.ctx().request_repaint_after(FRAGMENT_DELAY - waited);
                }
            }
        }
        if open_model {
            // outside the borrow: the desktop answers at once
            let path = self.state.borrow().workbench.path_text.clone();
            let state = self.state.clone();
            let ctx = ui.ctx().clone();
            self.platform.open_text(
                &path,
                Box::new(move |r| {
                    let mut st = state.borrow_mut();
                    match r {
                        Ok((name, text)) => {
                            st.workbench.open_text(&name, &text).ok();
                        }
                        Err(e) => st.workbench.messages.push(e),
                    }
                    ctx.request_repaint();
                }),
            );
        }
        self.track_focus(ui.ctx());
        report.ui_ms = started.elapsed().as_secs_f64() * 1e3;
        if let Some(f) = self.after_frame.as_mut() {
            f(ui.ctx(), report);
        }
    }
}

impl MeasbotApp {
    /// Before drawing: the widget that Tab moved the focus to, if it lies (partly) outside its
    /// scroll area's view, is scrolled into view (an AccessKit "scroll into view" request,
    /// which egui carries out where the widget is laid out — on the web too, where eframe has
    /// no AccessKit adapter: egui reads the request from its input either way).
    fn reveal_focus(&mut self, ctx: &egui::Context) {
        let Some(id) = self.focus.reveal.take() else { return };
        ctx.input_mut(|i| {
            i.events.push(egui::Event::AccessKitActionRequest(egui::accesskit::ActionRequest {
                action: egui::accesskit::Action::ScrollIntoView,
                target_node: id.accesskit_id(),
                target_tree: egui::accesskit::TreeId::ROOT,
                data: None,
            }));
        });
        ctx.request_repaint();
    }

    /// After drawing: notes a focus that Tab moved (to scroll it into view next frame if it is
    /// out of view) and draws a ring round the widget the keyboard focused, on top of
    /// everything and clipped to what is visible of it.
    fn track_focus(&mut self, ctx: &egui::Context) {
        let focused = ctx.memory(|m| m.focused());
        // egui moves the focus in the pass that reads the Tab (from the previous pass's
        // widgets), so the Tab of this frame counts, and the last frame's in case a platform
        // delivers the key a frame before the move
        let tab = ctx.input(|i| i.key_pressed(egui::Key::Tab));
        if focused != self.focus.last {
            self.focus.last = focused;
            self.focus.ring = focused.filter(|_| tab || self.focus.tab);
            if let Some(r) = self.focus.ring.and_then(|id| ctx.read_response(id)) {
                // what of it is visible (its interact rectangle is clipped to the view)
                if r.interact_rect.height() + 0.5 < r.rect.height() || r.interact_rect.width() + 0.5 < r.rect.width() {
                    self.focus.reveal = Some(r.id);
                    ctx.request_repaint();
                }
            }
        }
        self.focus.tab = tab;
        if let Some(r) = self.focus.ring.and_then(|id| ctx.read_response(id)) {
            if r.interact_rect.is_positive() {
                let colour = ctx.global_style().visuals.selection.stroke.color;
                ctx.layer_painter(egui::LayerId::new(egui::Order::Foreground, egui::Id::unique("focus ring")))
                    .rect_stroke(
                        r.interact_rect.expand(2.0),
                        0.0,
                        egui::Stroke::new(2.0, colour),
                        egui::StrokeKind::Outside,
                    );
            }
        }
    }
}
