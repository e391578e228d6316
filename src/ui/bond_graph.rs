//! The bond-graph view (seed 001, Session 1 Preparation 1 and exercises 3–4): the core's layout
//! drawn with egui's painter — junctions, elements with their component names, bonds with
//! half-arrows and causal strokes, storages in derivative causality boxed in red — with hover
//! linking to the components, then the states next to the composer's and the conflicts in words.
//!
//! [`bond_graph_ui`] only draws a [`BondGraph`] it is given (the state builds it when the
//! configuration changes); [`window`] is the Scenarios mode's window around it, with the button
//! that opens the student's own drawing ([`super::bond_graph_editor`]).

use crate::state::{AppState, Request};
use egui::{pos2, vec2, Align2, Color32, FontId, Pos2, Rect, Sense, Stroke};
use measbot_sim::analysis::bond_graph::{BondGraph, Causality, ANNOTATION_PX, JUNCTION_PX, NAME_PX, SYMBOL_PX};

/// The graph is drawn at most this much larger than its layout.
const MAX_SCALE: f32 = 1.2;
/// Below this scale the drawing keeps its size and scrolls sideways instead of shrinking.
const MIN_SCALE: f32 = 0.6;

/// Colours of the view: text, states (integral causality), derivative causality, highlight.
struct Palette {
    fg: Color32,
    state: Color32,
    derivative: Color32,
    derivative_fill: Color32,
    highlight: Color32,
}

impl Palette {
    fn of(visuals: &egui::Visuals) -> Self {
        let dark = visuals.dark_mode;
        Palette {
            fg: visuals.text_color(),
            state: if dark {
                Color32::from_rgb(120, 200, 120)
            } else {
                Color32::from_rgb(46, 125, 50)
            },
            derivative: if dark {
                Color32::from_rgb(255, 120, 110)
            } else {
                Color32::from_rgb(198, 40, 40)
            },
            derivative_fill: if dark {
                Color32::from_rgb(70, 32, 30)
            } else {
                Color32::from_rgb(253, 236, 234)
            },
            highlight: visuals.selection.bg_fill,
        }
    }
}

/// Draws the bond graph scaled to the available width, with hover linking, then the states
/// compared with the composer's and the conflicts.
///
/// `highlight`: the component whose element is drawn highlighted; set to the component of the
/// element under the pointer while there is one (junctions: none), left as it is otherwise,
/// so a caller can highlight that component elsewhere or pass in one hovered elsewhere.
pub fn bond_graph_ui(ui: &mut egui::Ui, graph: &BondGraph, highlight: &mut Option<String>) {
    let colours = Palette::of(ui.visuals());
    let available = ui.available_width().max(200.0);
    let scale = (available / graph.width.max(1.0) as f32).clamp(MIN_SCALE, MAX_SCALE);
    let size = vec2(graph.width as f32 * scale, graph.height as f32 * scale);
    egui::ScrollArea::horizontal().id_salt("bond_graph_canvas").show(ui, |ui| {
        let (rect, canvas) = ui.allocate_exact_size(size, Sense::hover());
        canvas.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Canvas, true, "bond graph"));
        let at = |x: f64, y: f64| rect.min + vec2(x as f32 * scale, y as f32 * scale);
        let boxes: Vec<Rect> = graph
            .elements
            .iter()
            .map(|e| Rect::from_center_size(at(e.x, e.y), vec2(e.width as f32 * scale, e.height as f32 * scale)))
            .collect();
        // the hovered element first, so that this frame draws its highlight
        let pointer = ui.input(|i| i.pointer.hover_pos()).filter(|p| rect.contains(*p));
        if let Some(k) = pointer.and_then(|p| boxes.iter().position(|b| b.expand(2.0).contains(p))) {
            if let Some(c) = &graph.elements[k].component {
                *highlight = Some(c.clone());
            }
        }
        let painter = ui.painter_at(rect);
        let line = Stroke::new(1.5, colours.fg);
        for b in &graph.bonds {
            let m = graph.bond_marks(b);
            let p = |q: (f64, f64)| at(q.0, q.1);
            painter.line_segment([p(m.line[0]), p(m.line[1])], line);
            painter.line_segment([p(m.half_arrow[0]), p(m.half_arrow[1])], line);
            painter.line_segment([p(m.stroke[0]), p(m.stroke[1])], Stroke::new(2.4, colours.fg));
        }
        for (e, &r) in graph.elements.iter().zip(&boxes) {
            let derivative = e.causality == Some(Causality::Derivative);
            let lit = e.component.is_some() && e.component == *highlight;
            if derivative {
                painter.rect_filled(r, 3.0, colours.derivative_fill);
                painter.rect_stroke(r, 3.0, Stroke::new(1.5, colours.derivative), egui::StrokeKind::Inside);
            }
            if lit {
                painter.rect_stroke(r.expand(2.0), 3.0, Stroke::new(2.0, colours.highlight), egui::StrokeKind::Outside);
            }
            let colour = match e.causality {
                Some(Causality::Derivative) => colours.derivative,
                Some(Causality::Integral) => colours.state,
                _ => colours.fg,
            };
            match &e.component {
                None => {
                    painter.text(
                        r.center(),
                        Align2::CENTER_CENTER,
                        e.kind.symbol(),
                        FontId::proportional(JUNCTION_PX as f32 * scale),
                        colours.fg,
                    );
                }
                Some(c) => {
                    // as in the SVG: symbol, name and the annotation of derivative causality
                    let line = |dy: f32| pos2(r.center().x, r.top() + dy * scale);
                    painter.text(
                        line(10.0),
                        Align2::CENTER_CENTER,
                        e.kind.symbol(),
                        FontId::proportional(SYMBOL_PX as f32 * scale),
                        colour,
                    );
                    painter.text(
                        line(26.0),
                        Align2::CENTER_CENTER,
                        c,
                        FontId::proportional(NAME_PX as f32 * scale),
                        colour,
                    );
                    if let Some(a) = graph.annotation(e.id) {
                        painter.text(
                            line(40.0),
                            Align2::CENTER_CENTER,
                            a,
                            FontId::proportional(ANNOTATION_PX as f32 * scale),
                            colours.derivative,
                        );
                    }
                }
            }
            // hover: the element's component, parameter, causality and note
            let id = ui.scope_id().with(("bond_graph_element", e.id));
            let response = ui.interact(r, id, Sense::hover());
            let label = e.label.clone();
            response.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &label));
            response.on_hover_ui(|ui| {
                ui.set_max_width(420.0);
                ui.label(graph.describe(e.id));
            });
        }
    });
    legend(ui, &colours);
    ui.add_space(6.0);
    states_table(ui, graph, &colours);
    ui.add_space(6.0);
    conflicts_list(ui, graph, &colours);
    if !graph.notes.is_empty() || !graph.signal_parts.is_empty() {
        egui::CollapsingHeader::new("Simplification and signal parts")
            .id_salt("bond_graph_notes")
            .show(ui, |ui| {
                for p in &graph.signal_parts {
                    ui.label(format!("signal part {}: {}", p.component, p.description));
                }
                for n in &graph.notes {
                    ui.label(format!("• {n}"));
                }
            });
    }
}

/// What the marks mean, drawn with the same strokes.
fn legend(ui: &mut egui::Ui, colours: &Palette) {
    ui.horizontal_wrapped(|ui| {
        let mark = |ui: &mut egui::Ui, draw: &dyn Fn(&egui::Painter, Pos2)| {
            let (r, _) = ui.allocate_exact_size(vec2(36.0, 16.0), Sense::hover());
            draw(&ui.painter_at(r), r.left_center());
        };
        let line = Stroke::new(1.5, colours.fg);
        mark(ui, &|p, o| {
            p.line_segment([o + vec2(2.0, 0.0), o + vec2(34.0, 0.0)], line);
            p.line_segment([o + vec2(34.0, 0.0), o + vec2(24.0, -7.0)], line);
        });
        ui.label("power (half-arrow)");
        mark(ui, &|p, o| {
            p.line_segment([o + vec2(2.0, 0.0), o + vec2(32.0, 0.0)], line);
            p.line_segment([o + vec2(32.0, -7.0), o + vec2(32.0, 7.0)], Stroke::new(2.4, colours.fg));
        });
        ui.label("causal stroke: that end receives the effort");
        ui.label(egui::RichText::new("I, C: integral causality (a state)").color(colours.state));
        ui.label(
            egui::RichText::new("boxed: derivative causality")
                .color(colours.derivative)
                .background_color(colours.derivative_fill),
        );
    });
}

/// The bond graph's states next to the composer's, row by row, then the differences.
fn states_table(ui: &mut egui::Ui, graph: &BondGraph, colours: &Palette) {
    let cmp = &graph.comparison;
    ui.strong(format!("States: {} in the bond graph", graph.states.len()));
    for s in &graph.states {
        ui.label(egui::RichText::new(format!("{} [{}]: {} → {}", s.name, s.unit, s.quantity, s.gives)).color(colours.state));
    }
    ui.add_space(4.0);
    ui.strong("Compared with the composer's states (exercise 3)");
    if let Some(e) = &cmp.composer_error {
        ui.label(egui::RichText::new(format!("The composer refuses this model: {e}")).color(colours.derivative));
    }
    let column = |ui: &mut egui::Ui, width: f32, text: &str, strong: bool| {
        let t = egui::RichText::new(text);
        let label = egui::Label::new(if strong { t.strong() } else { t }).truncate();
        ui.allocate_ui_with_layout(vec2(width, 18.0), egui::Layout::left_to_right(egui::Align::Min), |ui| {
            ui.set_min_width(width);
            ui.add(label)
        });
    };
    ui.horizontal(|ui| {
        column(ui, 150.0, "bond graph", true);
        column(ui, 190.0, "composer", true);
        ui.strong("relation");
    });
    for r in &cmp.rows {
        ui.horizontal_top(|ui| {
            column(ui, 150.0, r.bond_graph.as_deref().unwrap_or("—"), false);
            let composer = match (&r.composer, &r.composer_unit) {
                (Some(c), Some(u)) => format!("{c} [{u}]"),
                (Some(c), None) => c.clone(),
                _ => "—".into(),
            };
            column(ui, 190.0, &composer, false);
            let text = egui::RichText::new(&r.explanation);
            ui.add(egui::Label::new(if r.matched { text } else { text.weak() }).wrap());
        });
    }
    for d in &cmp.differences {
        ui.label(format!("• {d}"));
    }
}

/// The causality conflicts in words.
fn conflicts_list(ui: &mut egui::Ui, graph: &BondGraph, colours: &Palette) {
    if graph.conflicts.is_empty() {
        ui.label("Conflicts: none — every storage is in integral causality.");
        return;
    }
    ui.strong(format!("Conflicts ({})", graph.conflicts.len()));
    for c in &graph.conflicts {
        ui.add(egui::Label::new(egui::RichText::new(format!("• {}", c.explanation)).color(colours.derivative)).wrap());
    }
}

/// The bond-graph window, with an "Export SVG" button: in the Scenarios mode of the current
/// configuration (opened from the scenario bar), in the Workbench of the edited model (opened
/// from its toolbar; hovering a component in either highlights it in both).
pub fn window(ctx: &egui::Context, state: &mut AppState) {
    super::bond_graph_editor::window(ctx, state);
    let workbench = state.mode == crate::state::Mode::Workbench;
    let shown = if workbench {
        state.workbench.show_bond_graph
    } else {
        state.show_bond_graph
    };
    if !shown {
        return;
    }
    let mut open = true;
    let mut export = false;
    let graph = if workbench {
        &state.workbench.bond_graph
    } else {
        &state.bond_graph
    };
    let title = match graph {
        Some(Ok(g)) => format!("Bond graph of {}", g.title),
        _ => "Bond graph of the model".to_string(),
    };
    // the workbench's canvas sets the highlight of the component under the pointer first
    if !workbench {
        state.bond_graph_highlight = None;
    }
    let screen = ctx.content_rect();
    // in the workbench the window starts in the lower right, leaving the diagram in view
    let (id, size, pos) = if workbench {
        (
            egui::Id::unique("workbench_bond_graph_window"),
            [
                (screen.width() * 0.55).clamp(320.0, 1000.0),
                (screen.height() * 0.45).clamp(240.0, 600.0),
            ],
            pos2(screen.width() * 0.42, screen.height() * 0.5),
        )
    } else if state.mode == crate::state::Mode::Lab {
        // beside the lab guide, which stays usable
        let guide = super::lab::guide_width(screen.width()) + 12.0;
        (
            egui::Id::unique("lab_bond_graph_window"),
            [
                (screen.width() - guide - 16.0).max(320.0),
                (screen.height() * 0.6).clamp(240.0, 720.0),
            ],
            pos2(guide, 60.0),
        )
    } else {
        (
            egui::Id::unique("bond_graph_window"),
            [
                (screen.width() - 80.0).clamp(320.0, 1260.0),
                (screen.height() - 120.0).clamp(240.0, 720.0),
            ],
            pos2(40.0, 80.0),
        )
    };
    egui::Window::new(title)
        .id(id)
        .open(&mut open)
        .default_size(size)
        .default_pos(pos)
        .resizable(true)
        .vscroll(true)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                export = ui
                    .button("Export SVG")
                    .on_hover_text("the drawing with the states and conflicts, as an SVG file")
                    .clicked();
                super::bond_graph_editor::open_button(ui, state);
                ui.label(
                    egui::RichText::new("hover an element: its component, parameter and causality")
                        .weak()
                        .italics(),
                );
            });
            let (graph, highlight) = if workbench {
                (&state.workbench.bond_graph, &mut state.workbench.bond_graph_highlight)
            } else {
                (&state.bond_graph, &mut state.bond_graph_highlight)
            };
            match graph {
                Some(Ok(graph)) => bond_graph_ui(ui, graph, highlight),
                Some(Err(e)) => {
                    ui.label(egui::RichText::new(format!("No bond graph: {e}")).color(ui.visuals().error_fg_color));
                }
                None => {
                    ui.label("building…");
                }
            }
        });
    if export {
        state.requests.push(Request::ExportBondGraphSvg);
    }
    if !open {
        if workbench {
            state.workbench.toggle_bond_graph();
        } else {
            state.toggle_bond_graph();
        }
    }
}
