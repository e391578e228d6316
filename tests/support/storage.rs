//! The platform's storage for reload tests: what the app keeps (autosave, view) in a map shared
//! between "page loads", and a page load on it.
#![allow(dead_code)]

use egui_kittest::Harness;
use measbot::state::AppState;

/// The platform's storage, shared between "page loads" (a reload is a new app on it).
#[derive(Clone, Default)]
pub struct Storage(pub std::rc::Rc<std::cell::RefCell<std::collections::BTreeMap<String, String>>>);

impl measbot::app::Platform for Storage {
    fn save_text(&self, file_name: &str, _mime: &str, _text: &str) -> String {
        format!("downloaded {file_name}")
    }
    fn save_png(&self, file_name: &str, _svg: &str) -> String {
        format!("downloaded {file_name}")
    }
    fn open_text(&self, _path: &str, done: measbot::app::OpenDone) {
        done(Err("no file was chosen".into()));
    }
    fn keep(&self, key: &str, text: &str) {
        self.0.borrow_mut().insert(key.to_string(), text.to_string());
    }
    fn kept(&self, key: &str) -> Option<String> {
        self.0.borrow().get(key).cloned()
    }
}

/// A page load on `storage` with link `fragment` in a 1440×900 window: the app as the web
/// starts it.
pub fn load(storage: &Storage, fragment: &str) -> Harness<'static, measbot::MeasbotApp> {
    load_at(storage, fragment, egui::vec2(1440.0, 900.0))
}

/// A page load on `storage` with link `fragment` in a window of `size`.
pub fn load_at(storage: &Storage, fragment: &str, size: egui::Vec2) -> Harness<'static, measbot::MeasbotApp> {
    let st = AppState::from_fragment(fragment);
    let mut app = measbot::MeasbotApp::new(std::rc::Rc::new(std::cell::RefCell::new(st)), Box::new(storage.clone()));
    app.restore_autosave();
    let mut h = Harness::builder()
        .with_size(size)
        .with_max_steps(64)
        .build_ui_state(|ui, app: &mut measbot::MeasbotApp| app.frame(ui, None), app);
    h.run();
    h
}
