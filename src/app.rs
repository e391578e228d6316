//! The `eframe::App`: draws [`crate::ui::show`] and carries out platform requests.

use crate::state::{AppState, Request};
use std::cell::RefCell;
use std::rc::Rc;

/// Platform services the app needs (different on web and desktop).
pub trait Platform {
    /// Saves the CSV text; returns a message for the user.
    fn save_csv(&self, file_name: &str, csv: &str) -> String;
    /// Called with the new URL fragment once the state has rested for [`FRAGMENT_DELAY`] after
    /// a successful recompute.
    fn state_changed(&self, _fragment: &str) {}
}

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
    /// Called once per frame after drawing (the native screenshot mode uses it).
    pub after_frame: Option<FrameHook>,
}

impl MeasbotApp {
    /// An app over a state.
    pub fn new(state: Rc<RefCell<AppState>>, platform: Box<dyn Platform>) -> Self {
        MeasbotApp {
            state,
            platform,
            seen_generation: 0,
            pending_fragment: None,
            frames: 0,
            after_frame: None,
        }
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
        {
            let mut st = self.state.borrow_mut();
            crate::ui::show(ui, &mut st);
            let requests: Vec<Request> = st.requests.drain(..).collect();
            for r in requests {
                match r {
                    Request::CopyLink => {
                        let link = st.link();
                        ui.ctx().copy_text(link.clone());
                        st.notices.push(format!("link copied: {link}"));
                    }
                    Request::ExportCsv => {
                        let msg = match st.csv() {
                            Some(csv) => self.platform.save_csv(&st.csv_file_name(), &csv),
                            None => "nothing to export yet".into(),
                        };
                        st.notices.push(msg);
                    }
                }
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
