//! The Modelica text view (OMEdit's text layer): the document's file as text, edited in
//! place. Every edit that parses replaces the model and re-simulates it (components drawn
//! on the diagram, equations compiled by the equation compiler); a whole editing session is
//! one undo step. A syntax error is named with its line and column on the line under the
//! text — a line that is always there, so that no message moves the editor — and the last
//! model that parsed stays.

use crate::workbench::{Change, WorkbenchState};
use measbot_sim::workbench::Document;

/// The text view's own state, kept in egui's memory between frames.
#[derive(Clone, Debug, Default)]
struct TextView {
    /// The text being edited.
    buffer: String,
    /// Why the buffer is not the model (a syntax error with line and column), if it is not.
    error: Option<String>,
    /// The document revision the buffer was last synchronised with (None: never).
    synced_revision: Option<u64>,
}

/// Opens the buffer as the document, keeping the class being edited when the text still has it.
fn reopen(wb: &WorkbenchState, text: &str) -> Result<Document, String> {
    let file = measbot_sim::modelica::parse(text).map_err(|e| {
        format!(
            "line {}, column {}: syntax error: expected {}, found {}",
            e.line, e.column, e.expected, e.found
        )
    })?;
    let class = wb.doc().class_path().to_string();
    if file.find_class(&class).is_some() {
        Document::from_tree(file, &class).map_err(|e| e.to_string())
    } else {
        Document::open(text).map_err(|e| e.to_string())
    }
}

/// Draws the text view into `ui`.
pub fn show(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    let id = ui.make_persistent_id("wb_modelica_text");
    let focused = ui.memory(|m| m.has_focus(id));
    let revision = wb.revision;
    let mut view: TextView = ui.data_mut(|d| d.get_temp(id)).unwrap_or_default();
    // the diagram (or undo) changed the model: show its text, unless the student is typing
    if view.synced_revision != Some(revision) && !focused {
        view.buffer = wb.text();
        view.error = None;
        view.synced_revision = Some(revision);
    }
    let line_height = ui.text_style_height(&egui::TextStyle::Body) + 6.0;
    let editor_height = (ui.available_height() - line_height).max(60.0);
    let mut edited = None;
    egui::ScrollArea::both()
        .id_salt("wb_text_scroll")
        .max_height(editor_height)
        .auto_shrink([false, false])
        .show(ui, |ui| {
            let r = ui.add(
                egui::TextEdit::multiline(&mut view.buffer)
                    .id(id)
                    .code_editor()
                    .desired_width(f32::INFINITY)
                    .desired_rows(24),
            );
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::MultilineTextInput, true, "Modelica text"));
            if r.gained_focus() {
                // the whole editing session is one undo step
                wb.editor.checkpoint();
            }
            if r.changed() {
                edited = Some(view.buffer.clone());
            }
            if r.lost_focus() {
                wb.editor.drop_empty_checkpoint();
            }
        });
    if let Some(text) = edited {
        match reopen(wb, &text) {
            Ok(doc) => {
                let applied = wb.edit_in_place(Change::Model, |d| {
                    *d = doc;
                    Ok(())
                });
                view.error = applied.err();
                view.synced_revision = Some(wb.revision);
            }
            Err(e) => view.error = Some(e),
        }
    }
    // the message line: always the same height, under the text
    wb.text_error = view.error.clone();
    let (text, colour) = match (&view.error, &wb.problem) {
        (Some(e), _) => (
            format!("✖ {e} — the last model that parsed is simulated"),
            ui.visuals().error_fg_color,
        ),
        (None, Some(p)) => (
            format!("✖ the text is the model, and it cannot be simulated: {p}"),
            ui.visuals().error_fg_color,
        ),
        (None, None) => (
            "✔ the text is the model: every edit re-simulates".to_string(),
            ui.visuals().weak_text_color(),
        ),
    };
    ui.add_sized(
        [ui.available_width(), line_height],
        egui::Label::new(egui::RichText::new(text).color(colour)).truncate(),
    );
    ui.data_mut(|d| d.insert_temp(id, view));
}
