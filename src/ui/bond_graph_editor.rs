//! The student's own bond graph (seed 001, Session 1 Preparation 1 and exercise 4: "Draw a
//! bond-graph of the motor and mark causality"): junctions and elements placed from a palette
//! and dragged, bonds drawn by dragging from one node to another, a click on a bond end sets or
//! removes the causal stroke there; "Check" lists what the core's rules find
//! ([`StudentGraph::check`]) and the comparison with measbot's SCAP graph
//! ([`StudentGraph::compare`]) beside the drawing. Only egui painter primitives; the rules live
//! in `measbot_sim::analysis::bond_graph::student`.

use crate::state::{AppState, Mode};
use egui::{pos2, vec2, Align2, Color32, FontId, Pos2, Rect, Sense, Stroke};
use measbot_sim::analysis::bond_graph::student::{Severity, StudentCheck, StudentComparison, StudentGraph, PALETTE};
use measbot_sim::analysis::bond_graph::{BondGraph, ElementKind, StrokeEnd, MARK_PX};

/// The hint on the empty canvas.
pub const EMPTY_HINT: &str = "Place junctions and elements with the + buttons, or start from measbot's graph";

/// What a drag on a node does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    /// Moves the node.
    #[default]
    Move,
    /// Draws a bond from it to the node where the drag ends.
    Bond,
}

/// What is selected on the drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selected {
    /// A junction or element, by id.
    Node(u32),
    /// A bond, by id.
    Bond(u32),
}

/// The editor: the drawing (kept with the lab answers as JSON, [`BondGraphEditor::json`]), the
/// last check and comparison, and what the pointer is doing.
#[derive(Clone, Debug, Default)]
pub struct BondGraphEditor {
    /// Whether the editor window is open.
    pub open: bool,
    /// The student's drawing.
    pub graph: StudentGraph,
    /// The last "Check": the rules' findings and the states.
    pub check: Option<StudentCheck>,
    /// The last check's comparison with measbot's graph (none when there was no graph), with
    /// the graph's title.
    pub comparison: Option<(String, StudentComparison)>,
    /// Whether the drawing changed since the last check.
    pub changed_since_check: bool,
    /// The drag tool.
    pub tool: Tool,
    /// The selection.
    pub selected: Option<Selected>,
    /// The last message (refused bond, replaced drawing): one line of fixed height.
    pub message: Option<String>,
    /// Drawings before "Start from measbot's graph", "Clear" and deletions (the last 20).
    pub undo: Vec<StudentGraph>,
    /// Counts every change of the drawing (the autosave can watch it).
    pub edits: u64,
    /// The name field of the selected node.
    name_text: String,
    /// The node a bond drag started at.
    bond_from: Option<u32>,
    /// Set when the window opens: it goes on top of measbot's graph.
    raise: bool,
}

impl BondGraphEditor {
    /// The drawing as JSON, for the autosave and the hand-in.
    pub fn json(&self) -> String {
        self.graph.to_json()
    }

    /// Restores a drawing from JSON; a text that cannot be read leaves the drawing as it is and
    /// says why.
    pub fn load_json(&mut self, json: &str) -> Result<(), String> {
        self.graph = StudentGraph::from_json(json)?;
        self.check = None;
        self.comparison = None;
        self.selected = None;
        Ok(())
    }

    fn remember(&mut self) {
        self.undo.push(self.graph.clone());
        if self.undo.len() > 20 {
            self.undo.remove(0);
        }
    }

    fn edited(&mut self) {
        self.edits += 1;
        self.changed_since_check = true;
    }

    /// Places a node of `kind` at a free spot of the drawing [px].
    pub fn place(&mut self, kind: ElementKind) -> u32 {
        let k = self.graph.nodes.len();
        let (x, y) = (50.0 + (k % 8) as f64 * 80.0, 40.0 + (k / 8 % 6) as f64 * 70.0);
        let id = self.graph.add_node(kind, "", x, y);
        self.selected = Some(Selected::Node(id));
        self.name_text = self.graph.node(id).map(|n| n.name.clone()).unwrap_or_default();
        self.edited();
        id
    }

    /// Deletes the selection (undoable).
    pub fn delete_selected(&mut self) {
        let Some(sel) = self.selected.take() else { return };
        self.remember();
        match sel {
            Selected::Node(id) => self.graph.remove_node(id),
            Selected::Bond(id) => self.graph.remove_bond(id),
        }
        self.edited();
    }

    /// Replaces the drawing by measbot's graph with the strokes hidden (undoable).
    pub fn start_from(&mut self, graph: &BondGraph) {
        self.remember();
        self.graph = StudentGraph::from_measbot(graph);
        self.selected = None;
        self.message = Some(format!(
            "Started from measbot's graph of {} with the strokes hidden: click each bond's end that receives the effort (Undo brings your drawing back)",
            graph.title
        ));
        self.edited();
    }

    /// Runs the rules and, when measbot's graph is given, the comparison.
    pub fn run_check(&mut self, measbot: Option<&BondGraph>, params: &measbot_sim::params::Parameters) {
        self.check = Some(self.graph.check());
        self.comparison = measbot.map(|m| (m.title.clone(), self.graph.compare(m, params)));
        self.changed_since_check = false;
    }
}

/// The editor window (drawn while [`BondGraphEditor::open`]).
pub fn window(ctx: &egui::Context, state: &mut AppState) {
    if !state.bond_graph_editor.open {
        return;
    }
    let screen = ctx.content_rect();
    let left = if state.mode == Mode::Lab {
        super::lab::guide_width(screen.width()) + 20.0
    } else {
        30.0
    };
    let mut open = true;
    let id = egui::Id::unique("student_bond_graph_window");
    if std::mem::take(&mut state.bond_graph_editor.raise) {
        ctx.move_to_top(egui::LayerId::new(egui::Order::Middle, id));
    }
    egui::Window::new("Your bond graph")
        .id(id)
        .open(&mut open)
        .default_pos(pos2(left, 90.0))
        .default_size([
            (screen.width() - left - 20.0).clamp(360.0, 1200.0),
            (screen.height() - 150.0).clamp(300.0, 700.0),
        ])
        .resizable(true)
        .show(ctx, |ui| editor_ui(ui, state));
    if !open {
        state.bond_graph_editor.open = false;
    }
}

/// measbot's graph of what the student is drawing: the workbench's model in the workbench, the
/// current configuration elsewhere (built by opening its window when it is not shown).
fn measbot_graph(state: &mut AppState) -> Option<BondGraph> {
    if state.mode == Mode::Workbench {
        if !state.workbench.show_bond_graph {
            state.workbench.toggle_bond_graph();
        }
        return state.workbench.bond_graph.as_ref().and_then(|g| g.as_ref().ok()).cloned();
    }
    if !state.show_bond_graph {
        state.toggle_bond_graph();
    }
    state.bond_graph.as_ref().and_then(|g| g.as_ref().ok()).cloned()
}

fn editor_ui(ui: &mut egui::Ui, state: &mut AppState) {
    let mut start = false;
    let mut check = false;
    {
        let ed = &mut state.bond_graph_editor;
        ui.horizontal_wrapped(|ui| {
            ui.label("Place:");
            for kind in PALETTE {
                let text = format!("+{}", kind.symbol());
                if ui.button(text).on_hover_text(kind_words(kind)).clicked() {
                    ed.place(kind);
                }
            }
            ui.separator();
            ui.selectable_value(&mut ed.tool, Tool::Move, "Move")
                .on_hover_text("drag a junction or element to move it");
            ui.selectable_value(&mut ed.tool, Tool::Bond, "Draw bonds")
                .on_hover_text("drag from one node to another: a bond, power in that direction");
        });
        ui.horizontal_wrapped(|ui| {
            check = ui
                .button("Check")
                .on_hover_text("the junction, source, TF/GY and storage rules, the states, and SCAP's strokes")
                .clicked();
            start = ui
                .button("Start from measbot's graph (strokes hidden)")
                .on_hover_text("measbot's junctions, elements and bonds without causal strokes; your drawing stays under Undo")
                .clicked();
            if ui.add_enabled(!ed.undo.is_empty(), egui::Button::new("Undo")).clicked() {
                if let Some(g) = ed.undo.pop() {
                    ed.graph = g;
                    ed.selected = None;
                    ed.edited();
                }
            }
            if ui.add_enabled(!ed.graph.nodes.is_empty(), egui::Button::new("Clear")).clicked() {
                ed.remember();
                ed.graph = StudentGraph::new();
                ed.selected = None;
                ed.message = Some("Cleared (Undo brings the drawing back)".into());
                ed.edited();
            }
        });
        // one line of fixed height: a message never moves the drawing
        let (line, _) = ui.allocate_exact_size(vec2(ui.available_width(), 18.0), Sense::hover());
        let text = ed.message.clone().unwrap_or_else(|| {
            "Click a bond's end to put the causal stroke there (the element at the stroke receives the effort); click again to remove it".into()
        });
        ui.painter_at(line).text(
            line.left_center(),
            Align2::LEFT_CENTER,
            text,
            FontId::proportional(12.0),
            ui.visuals().weak_text_color(),
        );
    }
    if start {
        match measbot_graph(state) {
            Some(g) => state.bond_graph_editor.start_from(&g),
            None => state.bond_graph_editor.message = Some("measbot has no bond graph of this model (its window says why)".into()),
        }
    }
    if check {
        let m = measbot_graph(state);
        let params = state.run.params.clone();
        state.bond_graph_editor.run_check(m.as_ref(), &params);
    }
    let ed = &mut state.bond_graph_editor;
    let side = 380.0f32.min(ui.available_width() * 0.45);
    ui.horizontal_top(|ui| {
        let canvas_w = (ui.available_width() - side - 12.0).max(240.0);
        canvas(ui, ed, canvas_w);
        ui.vertical(|ui| {
            ui.set_width(side);
            egui::ScrollArea::vertical().id_salt("student_bond_graph_side").show(ui, |ui| {
                selection_ui(ui, ed);
                ui.separator();
                results_ui(ui, ed);
            });
        });
    });
}

fn kind_words(kind: ElementKind) -> &'static str {
    match kind {
        ElementKind::Se => "effort source Se (a voltage, a load torque)",
        ElementKind::Sf => "flow source Sf (an ideal current source)",
        ElementKind::R => "resistor R: e = R·f (resistance, friction)",
        ElementKind::C => "capacitor C: q = ∫f dt, e = q/C (a spring, C = 1/k)",
        ElementKind::I => "inertia I: p = ∫e dt, f = p/I (an inductance, an inertia)",
        ElementKind::TF => "transformer TF: e₁ = n·e₂, f₂ = n·f₁ (a gear, the screw)",
        ElementKind::GY => "gyrator GY: e₁ = r·f₂, e₂ = r·f₁ (the motor's EMF)",
        ElementKind::Zero => "0-junction: common effort, flows sum to zero",
        _ => "1-junction: common flow, efforts sum to zero",
    }
}

/// Colours: drawing, error, warning, selection.
fn colours(ui: &egui::Ui) -> (Color32, Color32, Color32, Color32) {
    let v = ui.visuals();
    (v.text_color(), v.error_fg_color, v.warn_fg_color, v.selection.bg_fill)
}

/// Where the segment from the centre of `r` towards `to` leaves the box (with a gap).
fn exit(r: Rect, to: Pos2) -> Pos2 {
    let d = to - r.center();
    let (hw, hh) = (r.width() / 2.0 + 3.0, r.height() / 2.0 + 3.0);
    let tx = if d.x.abs() > 1e-3 { hw / d.x.abs() } else { f32::INFINITY };
    let ty = if d.y.abs() > 1e-3 { hh / d.y.abs() } else { f32::INFINITY };
    r.center() + d * tx.min(ty).min(1.0)
}

fn canvas(ui: &mut egui::Ui, ed: &mut BondGraphEditor, width: f32) {
    let (fg, error, warning, highlight) = colours(ui);
    let g = &ed.graph;
    let extent = g
        .nodes
        .iter()
        .fold((480.0f64, 320.0f64), |(w, h), n| (w.max(n.x + 70.0), h.max(n.y + 50.0)));
    let scale = (width / extent.0 as f32).clamp(0.5, 1.2);
    let height = (extent.1 as f32 * scale).max(300.0);
    let (rect, response) = ui.allocate_exact_size(vec2(width, height), Sense::click());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Canvas, true, "your bond graph"));
    let painter = ui.painter_at(rect);
    painter.rect_stroke(
        rect,
        0.0,
        Stroke::new(1.0, ui.visuals().widgets.noninteractive.bg_stroke.color),
        egui::StrokeKind::Inside,
    );
    let at = |x: f64, y: f64| rect.min + vec2(x as f32 * scale, y as f32 * scale);
    let font = FontId::proportional(13.0 * scale.max(0.8));
    // what the last check found, to draw in its colours
    let (mut bad_nodes, mut bad_bonds, mut warn_nodes) = (Vec::new(), Vec::new(), Vec::new());
    if let Some(c) = &ed.check {
        for f in &c.findings {
            match f.severity {
                Severity::Error => {
                    bad_nodes.extend(f.node);
                    bad_bonds.extend(f.bonds.iter().copied());
                }
                Severity::Warning => warn_nodes.extend(f.node),
            }
        }
    }
    let boxes: Vec<(u32, Rect, String)> = g
        .nodes
        .iter()
        .map(|n| {
            let text = if n.kind.is_junction() {
                n.name.clone()
            } else {
                format!("{}: {}", n.kind.symbol(), n.name)
            };
            let galley = painter.layout_no_wrap(text.clone(), font.clone(), fg);
            let size = galley.size() + vec2(12.0, 8.0);
            (n.id, Rect::from_center_size(at(n.x, n.y), size.max(vec2(26.0, 22.0))), text)
        })
        .collect();
    let box_of = |id: u32| boxes.iter().find(|b| b.0 == id).map(|b| b.1);
    let mut actions: Vec<Action> = Vec::new();
    // bonds: line, half-arrow at `to`, stroke at the end receiving the effort, click targets
    for b in &g.bonds {
        let (Some(ra), Some(rb)) = (box_of(b.from), box_of(b.to)) else {
            continue;
        };
        let (p1, p2) = (exit(ra, rb.center()), exit(rb, ra.center()));
        let u = (p2 - p1).normalized();
        let n = vec2(u.y, -u.x);
        let m = MARK_PX as f32 * scale.max(0.8);
        let lit = ed.selected == Some(Selected::Bond(b.id));
        let colour = if bad_bonds.contains(&b.id) { error } else { fg };
        let line = Stroke::new(if lit { 3.0 } else { 1.5 }, colour);
        painter.line_segment([p1, p2], line);
        painter.line_segment([p2, p2 - u * m * 1.3 + n * m], line);
        if let Some(end) = b.stroke {
            let p = if end == StrokeEnd::To { p2 } else { p1 };
            painter.line_segment([p - n * m, p + n * m], Stroke::new(2.6, colour));
        }
        painter.text(
            p1 + (p2 - p1) * 0.5 - n * 10.0,
            Align2::CENTER_CENTER,
            b.name(),
            FontId::proportional(10.0),
            ui.visuals().weak_text_color(),
        );
        for (end, p) in [(StrokeEnd::From, p1), (StrokeEnd::To, p2)] {
            let towards = if end == StrokeEnd::From { u } else { -u };
            let target = Rect::from_center_size(p + towards * 7.0, vec2(16.0, 16.0));
            let r = ui.interact(target, ui.scope_id().with(("bond_end", b.id, end == StrokeEnd::To)), Sense::click());
            let label = g.end_label(b, end);
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &label));
            if r.hovered() {
                painter.circle_stroke(target.center(), 7.0, Stroke::new(1.0, highlight));
            }
            if r.on_hover_text("click: the causal stroke at this end (again: remove it)").clicked() {
                actions.push(Action::Stroke(b.id, end));
            }
        }
        let middle = Rect::from_center_size(p1 + (p2 - p1) * 0.5, vec2(18.0, 18.0));
        let r = ui.interact(middle, ui.scope_id().with(("bond", b.id)), Sense::click());
        let label = g.describe_bond(b);
        r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &label));
        if r.clicked() {
            actions.push(Action::Select(Selected::Bond(b.id)));
        }
    }
    // nodes
    let pointer = ui.input(|i| i.pointer.interact_pos());
    for (id, r, text) in &boxes {
        let resp = ui.interact(*r, ui.scope_id().with(("student_node", *id)), Sense::click_and_drag());
        let label = g.title(*id);
        resp.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &label));
        let colour = if bad_nodes.contains(id) {
            error
        } else if warn_nodes.contains(id) {
            warning
        } else {
            fg
        };
        if ed.selected == Some(Selected::Node(*id)) || resp.hovered() {
            painter.rect_stroke(r.expand(2.0), 3.0, Stroke::new(2.0, highlight), egui::StrokeKind::Outside);
        }
        if !g.node(*id).is_some_and(|n| n.kind.is_junction()) {
            painter.rect_stroke(*r, 3.0, Stroke::new(1.0, colour), egui::StrokeKind::Inside);
        }
        painter.text(r.center(), Align2::CENTER_CENTER, text, font.clone(), colour);
        if resp.clicked() {
            actions.push(Action::Select(Selected::Node(*id)));
        }
        match ed.tool {
            Tool::Move if resp.dragged() => {
                let d = resp.drag_delta() / scale;
                actions.push(Action::Move(*id, d.x as f64, d.y as f64));
            }
            Tool::Bond => {
                if resp.drag_started() {
                    actions.push(Action::BondFrom(*id));
                }
                if resp.dragged() {
                    if let Some(p) = pointer {
                        painter.line_segment([r.center(), p], Stroke::new(1.5, highlight));
                    }
                }
                if resp.drag_stopped() {
                    let target = pointer.and_then(|p| boxes.iter().find(|b| b.1.expand(4.0).contains(p)).map(|b| b.0));
                    actions.push(Action::BondTo(target));
                }
            }
            _ => {}
        }
    }
    if g.nodes.is_empty() {
        // wrapped to the canvas (a narrow window's canvas is narrower than the sentence), centred
        let mut job = egui::text::LayoutJob::simple(
            EMPTY_HINT.to_string(),
            FontId::proportional(13.0),
            ui.visuals().weak_text_color(),
            (rect.width() - 24.0).max(40.0),
        );
        job.halign = egui::Align::Center;
        let galley = painter.layout_job(job);
        let top = rect.center().y - galley.size().y / 2.0;
        painter.galley(egui::pos2(rect.center().x, top), galley, ui.visuals().weak_text_color());
    }
    if response.clicked() {
        actions.push(Action::Deselect);
    }
    if ed.selected.is_some() && ui.input(|i| i.key_pressed(egui::Key::Delete)) && !ui.ctx().egui_wants_keyboard_input() {
        actions.push(Action::Delete);
    }
    for a in actions {
        apply(ed, a);
    }
}

/// An edit found while drawing, applied after it.
enum Action {
    Stroke(u32, StrokeEnd),
    Select(Selected),
    Deselect,
    Move(u32, f64, f64),
    BondFrom(u32),
    BondTo(Option<u32>),
    Delete,
}

fn apply(ed: &mut BondGraphEditor, a: Action) {
    match a {
        Action::Stroke(b, end) => {
            ed.graph.toggle_stroke(b, end);
            ed.edited();
        }
        Action::Select(s) => {
            ed.selected = Some(s);
            if let Selected::Node(id) = s {
                ed.name_text = ed.graph.node(id).map(|n| n.name.clone()).unwrap_or_default();
            }
        }
        Action::Deselect => ed.selected = None,
        Action::Move(id, dx, dy) => {
            if let Some(n) = ed.graph.node(id) {
                let (x, y) = ((n.x + dx).max(10.0), (n.y + dy).max(10.0));
                ed.graph.move_node(id, x, y);
                ed.edits += 1;
            }
        }
        Action::BondFrom(id) => ed.bond_from = Some(id),
        Action::BondTo(target) => {
            let from = ed.bond_from.take();
            match (from, target) {
                (Some(f), Some(t)) if f != t => match ed.graph.add_bond(f, t) {
                    Ok(b) => {
                        ed.selected = Some(Selected::Bond(b));
                        ed.message = Some(format!("Drew b{b}: power from {} to {}", ed.graph.short(f), ed.graph.short(t)));
                        ed.edited();
                    }
                    Err(e) => ed.message = Some(e),
                },
                (Some(_), _) => ed.message = Some("No bond: end the drag on another junction or element".into()),
                _ => {}
            }
        }
        Action::Delete => ed.delete_selected(),
    }
}

/// The selected node's name, or the selected bond's direction, with Delete.
fn selection_ui(ui: &mut egui::Ui, ed: &mut BondGraphEditor) {
    match ed.selected {
        Some(Selected::Node(id)) => {
            ui.strong(ed.graph.title(id));
            ui.horizontal(|ui| {
                let label = ui.label("name");
                let r = ui
                    .add(egui::TextEdit::singleline(&mut ed.name_text).desired_width(140.0))
                    .labelled_by(label.id);
                if r.changed() {
                    let text = ed.name_text.clone();
                    match ed.graph.rename(id, &text) {
                        Ok(()) => ed.edited(),
                        Err(e) => ed.message = Some(e),
                    }
                }
                if ui.button("Delete").clicked() {
                    ed.delete_selected();
                }
            });
        }
        Some(Selected::Bond(id)) => {
            let Some(b) = ed.graph.bond(id) else { return };
            ui.strong(ed.graph.describe_bond(b));
            ui.horizontal(|ui| {
                if ui
                    .button("Reverse power")
                    .on_hover_text("turn the half-arrow round (the stroke stays where it is)")
                    .clicked()
                {
                    ed.graph.reverse(id);
                    ed.edited();
                }
                if ui.button("Delete").clicked() {
                    ed.delete_selected();
                }
            });
        }
        None => {
            ui.weak("Click a node or a bond's middle to select it (rename, reverse, delete)");
        }
    }
}

/// The last check: verdict, findings, states and the comparison with SCAP.
fn results_ui(ui: &mut egui::Ui, ed: &BondGraphEditor) {
    let (_, error, warning, _) = colours(ui);
    let Some(c) = &ed.check else {
        ui.weak(
            "Check lists the causality rules your strokes break, the states they imply and how they compare with measbot's SCAP result.",
        );
        return;
    };
    if ed.changed_since_check {
        ui.weak("The drawing changed since this check: press Check again.");
    }
    let ok = ui.visuals().text_color();
    ui.colored_label(if c.passed() { ok } else { error }, egui::RichText::new(c.verdict()).strong());
    for f in &c.findings {
        let colour = if f.severity == Severity::Error { error } else { warning };
        ui.add(egui::Label::new(egui::RichText::new(format!("• {}", f.text)).color(colour)).wrap());
    }
    if !c.states.is_empty() {
        ui.label(format!(
            "States: {}",
            c.states.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
        ));
        for s in &c.states {
            ui.add(egui::Label::new(egui::RichText::new(format!("  {}: {}", s.name, s.text)).weak()).wrap());
        }
    }
    ui.add_space(4.0);
    match &ed.comparison {
        Some((title, cmp)) => {
            ui.strong(format!("Compared with measbot's SCAP graph of {title}"));
            for l in &cmp.lines {
                ui.add(egui::Label::new(l.as_str()).wrap());
            }
        }
        None => {
            ui.weak("No measbot graph to compare with.");
        }
    }
}

/// The button in measbot's bond-graph window that opens the editor.
pub fn open_button(ui: &mut egui::Ui, state: &mut AppState) {
    let ed = &mut state.bond_graph_editor;
    if ui
        .selectable_label(ed.open, "Draw your own bond graph")
        .on_hover_text("place junctions and elements, draw bonds and causal strokes, and check them against the rules and SCAP")
        .clicked()
    {
        ed.open = !ed.open;
        ed.raise = ed.open;
    }
}
