//! The Modelica text view (OMEdit's text layer): the document's file as text, edited in
//! place. Every edit that parses replaces the model and re-simulates it (components drawn
//! on the diagram, equations compiled by the equation compiler); a whole editing session is
//! one undo step. A syntax error is named with its line and column on the line under the
//! text — a line that is always there, so that no message moves the editor — and the last
//! model that parsed stays.

use crate::workbench::{Change, WorkbenchState};
use measbot_sim::modelica::highlight::SpanKind;
use measbot_sim::workbench::Document;

/// The text view's own state, kept in egui's memory between frames.
#[derive(Clone, Debug, Default)]
struct TextView {
    /// The text being edited.
    buffer: String,
    /// Why the buffer is not the model (a syntax error with line and column), if it is not.
    error: Option<String>,
    /// The line of that error (1-based), underlined in the text.
    error_line: Option<usize>,
    /// The document revision the buffer was last synchronised with (None: never).
    synced_revision: Option<u64>,
}

/// Opens the buffer as the document, keeping the class being edited when the text still has it;
/// or why not, with the line concerned (when known).
fn reopen(wb: &WorkbenchState, text: &str) -> Result<Document, (String, Option<usize>)> {
    let file = measbot_sim::modelica::parse(text).map_err(|e| {
        (
            format!(
                "line {}, column {}: syntax error: expected {}, found {}",
                e.line, e.column, e.expected, e.found
            ),
            Some(e.line),
        )
    })?;
    let class = wb.doc().class_path().to_string();
    let opened = if file.find_class(&class).is_some() {
        Document::from_tree(file, &class)
    } else {
        Document::open(text)
    };
    opened.map_err(|e| (e.to_string(), (e.line > 0).then_some(e.line)))
}

/// The colour of a coloured span of Modelica text, for dark or light visuals.
fn span_colour(kind: SpanKind, dark: bool) -> egui::Color32 {
    use egui::Color32 as C;
    match (kind, dark) {
        (SpanKind::Keyword, true) => C::from_rgb(0xC5, 0x86, 0xC0),
        (SpanKind::Keyword, false) => C::from_rgb(0x80, 0x20, 0x90),
        (SpanKind::Builtin, true) => C::from_rgb(0x4E, 0xC9, 0xB0),
        (SpanKind::Builtin, false) => C::from_rgb(0x10, 0x70, 0x70),
        (SpanKind::Number, true) => C::from_rgb(0xB5, 0xCE, 0xA8),
        (SpanKind::Number, false) => C::from_rgb(0x20, 0x70, 0x20),
        (SpanKind::String, true) => C::from_rgb(0xCE, 0x91, 0x78),
        (SpanKind::String, false) => C::from_rgb(0xA0, 0x40, 0x10),
        (SpanKind::Comment, true) => C::from_rgb(0x6A, 0x99, 0x55),
        (SpanKind::Comment, false) => C::from_rgb(0x50, 0x80, 0x40),
    }
}

/// The text laid out with its syntax coloured ([`measbot_sim::modelica::highlight`]) and the
/// line `look.error_line` (1-based) underlined in the error colour.
/// What the colouring of a text depends on besides the text: the error line, the monospace
/// font's size (its bits, to hash), the plain and error colours, dark or light visuals.
#[derive(Clone, Copy, Hash)]
struct Look {
    error_line: Option<usize>,
    font_size_bits: u32,
    plain: egui::Color32,
    error: egui::Color32,
    dark: bool,
}

/// [`coloured`] as an egui frame cache computer: the layout job is built once per change of
/// the text or its look, not every frame.
#[derive(Default)]
struct Colouring;

impl egui::cache::ComputerMut<(&str, Look), egui::text::LayoutJob> for Colouring {
    fn compute(&mut self, (text, look): (&str, Look)) -> egui::text::LayoutJob {
        coloured(text, look)
    }
}

fn coloured(text: &str, look: Look) -> egui::text::LayoutJob {
    let font = egui::FontId::monospace(f32::from_bits(look.font_size_bits));
    let (plain, error_line) = (look.plain, look.error_line);
    let underline = egui::Stroke::new(1.5, look.error);
    let spans = measbot_sim::modelica::highlight::spans(text);
    // the error line's byte range
    let bad = error_line.and_then(|l| {
        let start = if l <= 1 { 0 } else { text.match_indices('\n').nth(l - 2)?.0 + 1 };
        let end = text[start..].find('\n').map_or(text.len(), |k| start + k);
        Some(start..end)
    });
    let mut cuts: Vec<usize> = vec![0, text.len()];
    for s in &spans {
        cuts.extend([s.range.start, s.range.end]);
    }
    if let Some(b) = &bad {
        cuts.extend([b.start, b.end]);
    }
    cuts.sort_unstable();
    cuts.dedup();
    let mut job = egui::text::LayoutJob::default();
    let mut k = 0;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a >= b || !text.is_char_boundary(a) || !text.is_char_boundary(b) {
            continue;
        }
        while k < spans.len() && spans[k].range.end <= a {
            k += 1;
        }
        let colour = spans
            .get(k)
            .filter(|s| s.range.start <= a)
            .map_or(plain, |s| span_colour(s.kind, look.dark));
        let format = egui::TextFormat {
            font_id: font.clone(),
            color: colour,
            underline: if bad.as_ref().is_some_and(|r| r.start <= a && b <= r.end) {
                underline
            } else {
                egui::Stroke::NONE
            },
            ..Default::default()
        };
        job.append(&text[a..b], 0.0, format);
    }
    job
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
        view.error_line = None;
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
            let error_line = view.error_line;
            let look = Look {
                error_line,
                font_size_bits: egui::TextStyle::Monospace.resolve(ui.style()).size.to_bits(),
                plain: ui.visuals().text_color(),
                error: ui.visuals().error_fg_color,
                dark: ui.visuals().dark_mode,
            };
            let mut layouter = |ui: &egui::Ui, buf: &dyn egui::TextBuffer, wrap_width: f32| {
                let mut job = ui.ctx().memory_mut(|m| {
                    m.caches
                        .cache::<egui::cache::FrameCache<egui::text::LayoutJob, Colouring>>()
                        .get((buf.as_str(), look))
                        .clone()
                });
                job.wrap.max_width = wrap_width;
                ui.fonts_mut(|f| f.layout_job(job))
            };
            let r = ui.add(
                egui::TextEdit::multiline(&mut view.buffer)
                    .id(id)
                    .code_editor()
                    .desired_width(f32::INFINITY)
                    .desired_rows(24)
                    .layouter(&mut layouter),
            );
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::MultilineTextInput, true, "Modelica text"));
            crate::ui::remember_rect(ui.ctx(), "Modelica text", r.rect);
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
                view.error_line = None;
                view.synced_revision = Some(wb.revision);
            }
            Err((e, line)) => {
                view.error = Some(e);
                view.error_line = line;
            }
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
