//! The `eframe::App`: draws [`crate::ui::show`] and carries out platform requests.

use crate::state::{AppState, Request};
use std::cell::RefCell;
use std::rc::Rc;

/// Platform services the app needs (different on web and desktop).
pub trait Platform {
    /// Saves text as a file (`mime` its type: `text/csv`, `text/plain`); returns a message for
    /// the user. The web downloads it, the desktop writes it.
    fn save_text(&self, file_name: &str, mime: &str, text: &str) -> String;
    /// Saves `what` as an FMI 2.0 FMU named `file_name`; returns a message for the user. Only
    /// the desktop can: the FMU carries measbot's native binary.
    fn export_fmu(&self, _file_name: &str, _what: FmuOf) -> String {
        FMU_NOT_ON_WEB.into()
    }
    /// Asks for a Modelica file (the web's file picker; the desktop reads `path`); `done` gets
    /// its name and text, or why there is none — now or later.
    fn open_text(&self, path: &str, done: OpenDone);
    /// Keeps the workbench's file so that a reload or a closed window loses nothing.
    fn autosave(&self, _text: &str) {}
    /// The autosaved workbench file, if any.
    fn restore(&self) -> Option<String> {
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
pub const FMU_NOT_ON_WEB: &str = "FMU export needs the desktop app: an FMU carries measbot's native Linux binary, which a web page cannot provide (or run `measbot-cli export --format fmu`)";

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
    /// The workbench revision autosaved last, and when the newest revision was first seen.
    autosaved: (u64, Option<web_time::Instant>),
    /// The same for the lab answers.
    lab_saved: (u64, Option<web_time::Instant>),
    /// Called once per frame after drawing (the native screenshot mode uses it).
    pub after_frame: Option<FrameHook>,
}

impl MeasbotApp {
    /// An app over a state.
    pub fn new(state: Rc<RefCell<AppState>>, platform: Box<dyn Platform>) -> Self {
        let revision = state.borrow().workbench.revision;
        let lab_revision = state.borrow().lab.revision;
        MeasbotApp {
            autosaved: (revision, None),
            lab_saved: (lab_revision, None),
            state,
            platform,
            seen_generation: 0,
            pending_fragment: None,
            frames: 0,
            after_frame: None,
        }
    }
}

impl MeasbotApp {
    /// Brings back the autosaved workbench model, if the platform has one (a file that no
    /// longer opens is left alone and said so).
    pub fn restore_autosave(&mut self) {
        let Some(text) = self.platform.restore() else { return };
        let mut st = self.state.borrow_mut();
        match measbot_sim::workbench::Document::open(&text) {
            Ok(doc) => {
                st.workbench = crate::workbench::WorkbenchState::new(doc);
                st.workbench
                    .messages
                    .push("the autosaved model was restored (Undo is empty; New starts afresh)".into());
            }
            Err(e) => st
                .notices
                .push(format!("the autosaved workbench model did not open ({e}); a new one was started")),
        }
        self.autosaved = (st.workbench.revision, None);
    }
}

/// Whether something at `revision`, last saved at `saved.0`, has rested [`AUTOSAVE_DELAY`] since
/// the change was first seen (then it counts as saved); otherwise asks for a frame when it will have.
fn rested(saved: &mut (u64, Option<web_time::Instant>), revision: u64, ctx: &egui::Context) -> bool {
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
        self.frames += 1;
        let started = web_time::Instant::now();
        let mut report = FrameReport {
            frames: self.frames,
            previous_frame: frame.info().cpu_usage.map(|s| (self.frames - 1, f64::from(s) * 1e3)),
            ui_ms: 0.0,
        };
        let mut open_model = false;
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
            if rested(&mut self.autosaved, st.workbench.revision, ui.ctx()) {
                self.platform.autosave(&st.workbench.text());
            }
            if rested(&mut self.lab_saved, st.lab.revision, ui.ctx()) {
                self.platform.save_lab_answers(&st.lab.answers_json());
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
        report.ui_ms = started.elapsed().as_secs_f64() * 1e3;
        if let Some(f) = self.after_frame.as_mut() {
            f(ui.ctx(), report);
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
