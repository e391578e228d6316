//! The `eframe::App`: draws [`crate::ui::show`] and carries out platform requests.

use crate::state::{AppState, Request};
use std::cell::RefCell;
use std::rc::Rc;

/// Platform services the app needs (different on web and desktop).
pub trait Platform {
    /// Saves the CSV text; returns a message for the user.
    fn save_csv(&self, file_name: &str, csv: &str) -> String;
    /// Called after every successful recompute with the new URL fragment.
    fn state_changed(&self, _fragment: &str) {}
}

/// A hook run once per frame after drawing.
pub type FrameHook = Box<dyn FnMut(&egui::Context)>;

/// The app: shared state (the web scripting API holds the same `Rc`) and the platform.
pub struct MeasbotApp {
    /// The state, shared with the scripting API on the web.
    pub state: Rc<RefCell<AppState>>,
    platform: Box<dyn Platform>,
    seen_generation: u64,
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
            after_frame: None,
        }
    }
}

impl eframe::App for MeasbotApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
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
                self.platform.state_changed(&st.fragment());
            }
        }
        if let Some(f) = self.after_frame.as_mut() {
            f(ui.ctx());
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
