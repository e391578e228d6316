//! The workbench's autosave: the last [`KEEP`] versions of the model with the times they were
//! kept, and the session kept with the newest one (undo and redo history, the workbench's and
//! the scenarios' baselines), as JSON for the platform's storage (the browser's localStorage,
//! files under `$XDG_DATA_HOME/measbot/` on the desktop).
//!
//! The view is kept beside it ([`VIEW_KEY`]): the student's bond-graph drawing, the phone
//! layout's picks, the guide's step and whether it is docked, and the student's build package
//! while measbot's model is shown over it.
//!
//! A version is never overwritten by another model: an edit extends the newest version only
//! while the same model is being edited in one sitting ([`VERSION_SPAN_MS`]); a model opened
//! from a file or a link, a new one, a restored version or a new start begin a version of their
//! own, so the student's earlier work stays in the list.

use crate::state::AppState;
use measbot_sim::params::ParamKey;
use measbot_sim::scenario::Channel;
use measbot_sim::signals::Signal;
use measbot_sim::workbench::{Document, Editor};
use serde_json::{json, Value};

/// How many versions are kept.
pub const KEEP: usize = 20;

/// An edit within this time [ms] of the newest version's start extends that version.
pub const VERSION_SPAN_MS: f64 = 120_000.0;

/// How many undo (and redo) steps the session keeps across a reload.
pub const SESSION_UNDO: usize = 30;

/// Storage key of the versions (`measbot.workbench.versions.json` in localStorage, a file of
/// that name on the desktop).
pub const VERSIONS_KEY: &str = "workbench.versions.json";

/// Storage key of the session (undo history, baselines) of the newest version.
pub const SESSION_KEY: &str = "workbench.session.json";

/// Storage key of the view ([`view_json`]).
pub const VIEW_KEY: &str = "view.json";

/// Storage key of the single autosaved file of earlier measbot versions (read once, as the
/// oldest version).
pub const LEGACY_KEY: &str = "workbench.mo";

/// One kept version of the workbench file.
#[derive(Clone, Debug, PartialEq)]
pub struct Version {
    /// When it was first kept [ms since 1970-01-01 UTC] (0: unknown, an older autosave).
    pub started_ms: f64,
    /// When it was last kept [ms since 1970-01-01 UTC].
    pub saved_ms: f64,
    /// What it holds, for the list (`Lab.Motor, 7 components`).
    pub summary: String,
    /// The Modelica text.
    pub text: String,
}

/// The kept versions, oldest first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Versions(pub Vec<Version>);

impl Versions {
    /// Reads the stored JSON; what does not read is said.
    pub fn from_json(json: &str) -> Result<Versions, String> {
        let v: Value = serde_json::from_str(json).map_err(|e| format!("the kept versions do not read ({e})"))?;
        let list = v.as_array().ok_or("the kept versions are not a list")?;
        let mut out = Vec::new();
        for item in list {
            let text = item["text"].as_str().ok_or("a kept version has no text")?;
            out.push(Version {
                started_ms: item["started_ms"].as_f64().unwrap_or(0.0),
                saved_ms: item["saved_ms"].as_f64().unwrap_or(0.0),
                summary: item["summary"].as_str().unwrap_or_default().to_string(),
                text: text.to_string(),
            });
        }
        Ok(Versions(out))
    }

    /// The JSON to store.
    pub fn to_json(&self) -> String {
        let list: Vec<Value> = self
            .0
            .iter()
            .map(|v| json!({"started_ms": v.started_ms, "saved_ms": v.saved_ms, "summary": v.summary, "text": v.text}))
            .collect();
        Value::Array(list).to_string()
    }

    /// Keeps `text` at `now_ms`: as the newest version when `extend` (the same sitting on the
    /// same model, see [`VERSION_SPAN_MS`]) or when it equals the newest, else as a new one
    /// (the oldest dropped beyond [`KEEP`]).
    pub fn keep(&mut self, text: &str, summary: &str, now_ms: f64, extend: bool) {
        if let Some(newest) = self.0.last_mut() {
            if newest.text == text || (extend && now_ms - newest.started_ms < VERSION_SPAN_MS) {
                newest.text = text.to_string();
                newest.summary = summary.to_string();
                newest.saved_ms = now_ms;
                return;
            }
        }
        self.0.push(Version {
            started_ms: now_ms,
            saved_ms: now_ms,
            summary: summary.to_string(),
            text: text.to_string(),
        });
        if self.0.len() > KEEP {
            self.0.remove(0);
        }
    }
}

/// What a version holds, for the list: the edited model and how many components it has.
pub fn summary(doc: &Document) -> String {
    let n = doc.components().len();
    format!("{}, {n} component{}", doc.class_path(), if n == 1 { "" } else { "s" })
}

/// Now [ms since 1970-01-01 UTC].
pub fn now_ms() -> f64 {
    web_time::SystemTime::now()
        .duration_since(web_time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64() * 1e3)
}

/// A time for the list: `2026-12-19 20:31:05 UTC` (unknown for 0).
pub fn format_time(unix_ms: f64) -> String {
    if unix_ms <= 0.0 {
        return "an earlier autosave (time unknown)".into();
    }
    let secs = (unix_ms / 1e3).floor() as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // civil date from days since 1970-01-01 (H. Hinnant's algorithm)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// A document as the session stores it: its file's text and the edited model.
fn doc_json(doc: &Document) -> Value {
    json!({"text": doc.text(), "class": doc.class_path()})
}

/// A stored document back, editing the same model.
fn doc_from_json(v: &Value) -> Result<Document, String> {
    let text = v["text"].as_str().ok_or("a kept document has no text")?;
    let mut doc = Document::open(text).map_err(|e| e.to_string())?;
    if let Some(class) = v["class"].as_str() {
        doc.open_class(class).map_err(|e| e.to_string())?;
    }
    Ok(doc)
}

/// Baseline channels as JSON (name, unit, samples).
pub fn channels_json(times: &[f64], channels: &[Channel]) -> Value {
    json!({
        "times": times,
        "channels": channels.iter().map(|c| json!({"name": c.name, "unit": c.unit, "values": c.values})).collect::<Vec<_>>(),
    })
}

/// Baseline channels back: times and channels; each channel's unit is `unit_of(name, stored
/// unit)` (units are static names; the caller finds them among its own channels').
pub fn channels_from_json(v: &Value, unit_of: impl Fn(&str, &str) -> &'static str) -> Option<(Vec<f64>, Vec<Channel>)> {
    let floats = |v: &Value| -> Option<Vec<f64>> { v.as_array()?.iter().map(Value::as_f64).collect() };
    let times = floats(&v["times"])?;
    let mut channels = Vec::new();
    for c in v["channels"].as_array()? {
        let name = c["name"].as_str()?.to_string();
        let values = floats(&c["values"])?;
        if values.len() != times.len() {
            return None;
        }
        let unit = unit_of(&name, c["unit"].as_str().unwrap_or_default());
        channels.push(Channel { name, unit, values });
    }
    Some((times, channels))
}

/// The undo history as JSON: the document and the newest [`SESSION_UNDO`] steps each way.
pub fn history_json(editor: &Editor) -> Value {
    let (undo, redo) = editor.history();
    let last = |v: &[Document]| v[v.len().saturating_sub(SESSION_UNDO)..].iter().map(doc_json).collect::<Vec<_>>();
    json!({"doc": doc_json(editor.doc()), "undo": last(undo), "redo": last(redo)})
}

/// The editor back from [`history_json`], if its document is `text` (the session belongs to
/// that version); what does not read is said.
pub fn history_from_json(v: &Value, text: &str) -> Result<Option<Editor>, String> {
    if v["doc"]["text"].as_str() != Some(text) {
        return Ok(None);
    }
    let doc = doc_from_json(&v["doc"])?;
    let list =
        |k: &str| -> Result<Vec<Document>, String> { v[k].as_array().map_or(Ok(Vec::new()), |a| a.iter().map(doc_from_json).collect()) };
    Ok(Some(Editor::with_history(doc, list("undo")?, list("redo")?)))
}

/// What the view's autosave follows: the bond-graph drawing's edits, the phone's picks, the
/// guide's step and whether it is docked, and the build package kept aside (its revision).
pub type ViewKey = (u64, (Option<Signal>, Option<ParamKey>), Option<String>, bool, u64);

/// The view's [`ViewKey`] now.
pub fn view_key(st: &AppState) -> ViewKey {
    (
        st.bond_graph_editor.edits,
        st.phone_picks,
        st.lab.current.clone(),
        st.guide_docked,
        st.lab.build_revision,
    )
}

/// The view as the platform stores it under [`VIEW_KEY`].
pub fn view_json(st: &AppState) -> String {
    json!({
        "bond_graph": st.bond_graph_editor.json(),
        "phone": {
            "plot": st.phone_picks.0.map(Signal::name),
            "slider": st.phone_picks.1.map(ParamKey::as_str),
        },
        "guide": {"step": st.lab.current, "docked": st.guide_docked},
        "build_aside": st.lab.build.as_ref().map(doc_json),
    })
    .to_string()
}

/// Brings back the view that [`view_json`] wrote; what does not read is said (each part in
/// one message) and left as it is, the rest is restored.
pub fn restore_view(st: &mut AppState, json: &str) -> Result<(), String> {
    let v: Value = serde_json::from_str(json).map_err(|e| format!("the kept view does not read ({e}); it starts afresh"))?;
    let mut refused = Vec::new();
    if let Some(graph) = v["bond_graph"].as_str() {
        if let Err(e) = st.bond_graph_editor.load_json(graph) {
            refused.push(format!("{e}; the drawing starts empty"));
        }
    }
    st.phone_picks.0 = match v["phone"]["plot"].as_str() {
        Some(name) => {
            let signal = Signal::from_name(name);
            if signal.is_none() {
                refused.push(format!("the phone's picked plot '{name}' is not one of measbot's signals"));
            }
            signal
        }
        None => None,
    };
    st.phone_picks.1 = match v["phone"]["slider"].as_str().map(str::parse::<ParamKey>) {
        Some(Ok(key)) => Some(key),
        Some(Err(e)) => {
            refused.push(format!("the phone's picked slider: {e}"));
            None
        }
        None => None,
    };
    st.lab.current = v["guide"]["step"].as_str().map(str::to_string);
    st.guide_docked = v["guide"]["docked"].as_bool().unwrap_or(true);
    if !v["build_aside"].is_null() {
        match doc_from_json(&v["build_aside"]) {
            Ok(doc) => st.lab.build = Some(doc),
            Err(e) => refused.push(format!(
                "your build package kept aside does not open ({e}); look for it under Versions"
            )),
        }
    }
    if refused.is_empty() {
        Ok(())
    } else {
        Err(refused.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_comes_back_and_what_does_not_read_is_said_the_rest_kept() {
        let mut st = AppState::new(measbot_sim::scenario::Scenario::RobotCurrentStep);
        st.phone_picks = (Some(Signal::MotorCurrent), Some(ParamKey::BeltStiffness));
        st.guide_docked = false;
        st.lab.current = Some("task12".into());
        let json = view_json(&st);
        let mut back = AppState::new(measbot_sim::scenario::Scenario::RobotCurrentStep);
        restore_view(&mut back, &json).expect("reads");
        assert_eq!(back.phone_picks, st.phone_picks);
        assert_eq!((back.lab.current.as_deref(), back.guide_docked), (Some("task12"), false));
        // an unknown plot and a drawing that does not read are said; the slider still comes back
        let bad = json
            .replace("motor.current", "motor.nope")
            .replace(r#""bond_graph":""#, r#""bond_graph":"{"#);
        let mut back = AppState::new(measbot_sim::scenario::Scenario::RobotCurrentStep);
        let e = restore_view(&mut back, &bad).expect_err("refused parts");
        assert!(e.contains("'motor.nope'") && e.contains("the drawing starts empty"), "{e}");
        assert_eq!(back.phone_picks, (None, Some(ParamKey::BeltStiffness)));
        assert!(restore_view(&mut back, "{").unwrap_err().contains("does not read"));
    }

    #[test]
    fn times_read_as_calendar_dates() {
        // 2000-03-01 00:00:00 UTC is 951 868 800 s after the epoch (a leap year's 1 March)
        assert_eq!(format_time(951_868_800_000.0), "2000-03-01 00:00:00 UTC");
        assert_eq!(format_time(1_000.0), "1970-01-01 00:00:01 UTC");
        // 2026-12-19 20:31:05 UTC: 20 806 days and 73 865 s
        assert_eq!(format_time((20_806.0 * 86_400.0 + 73_865.0) * 1e3), "2026-12-19 20:31:05 UTC");
        assert!(format_time(0.0).contains("unknown"));
    }

    #[test]
    fn a_sitting_extends_its_version_and_the_oldest_go_beyond_keep() {
        let mut v = Versions::default();
        v.keep("a", "A", 1_000.0, false);
        v.keep("b", "B", 2_000.0, true);
        assert_eq!(v.0.len(), 1, "the same sitting");
        assert_eq!(v.0[0].text, "b");
        v.keep("c", "C", 3_000.0, false);
        assert_eq!(v.0.len(), 2, "a new model starts a version");
        v.keep("d", "D", 3_000.0 + VERSION_SPAN_MS + 1.0, true);
        assert_eq!(v.0.len(), 3, "a long sitting is cut into versions");
        for k in 0..KEEP {
            v.keep(&format!("x{k}"), "X", 1e7 + k as f64, false);
        }
        assert_eq!(v.0.len(), KEEP);
        assert_eq!(v.0[0].text, "x0");
        let back = Versions::from_json(&v.to_json()).expect("reads");
        assert_eq!(back, v);
        assert!(Versions::from_json("{").unwrap_err().contains("do not read"));
    }
}
