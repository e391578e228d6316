//! The diagram canvas: components drawn with their icons and names, ports, connection lines;
//! select (click, Shift+click, box), move (drag, snapped to a 2-unit grid), connect (drag
//! from a port to a port), edit a line (drag a selected line's inner segment), open a
//! subsystem (double-click), place from the palette (drop), pan (right- or middle-drag,
//! scroll) and zoom (Ctrl+scroll, pinch).

use super::icons;
use crate::workbench::{Change, WorkbenchState};
use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2};
use measbot_sim::elements::{PortKind, SignalDirection};
use measbot_sim::modelica::msl::MslClass;
use measbot_sim::workbench::{Kind, Placement};

/// What the palette hands to the canvas while dragging: the class to place.
#[derive(Clone, Copy, Debug)]
pub struct PaletteItem(pub &'static MslClass);

/// What the palette hands over for a subsystem model of the file.
#[derive(Clone, Debug)]
pub struct SubsystemItem(pub String);

/// The grid positions snap to [diagram units].
pub const GRID: f64 = 2.0;

/// The width a component's name may take [diagram units]: a little less than the layout's
/// column step, so that neighbours' names do not run into each other.
const NAME_ROOM: f64 = 36.0;

/// Port squares' half size [px].
const PORT_HALF_PX: f32 = 4.0;

/// A drag in progress.
#[derive(Clone, Debug, Default)]
enum Drag {
    #[default]
    None,
    /// Moving components: where the pointer started (diagram) and their placements then.
    Move {
        start: [f64; 2],
        originals: Vec<(String, Placement)>,
    },
    /// Drawing a connection from a port.
    Wire { from: String, start: Pos2 },
    /// Moving an inner segment of a line.
    Segment {
        index: usize,
        segment: usize,
        start: [f64; 2],
        points: Vec<[f64; 2]>,
    },
    /// Selecting by a box from this screen point.
    Box { start: Pos2 },
}

fn snap(v: f64) -> f64 {
    (v / GRID).round() * GRID
}

/// The mapping between diagram and screen coordinates (diagram y points up).
#[derive(Clone, Copy)]
pub struct Transform {
    rect: Rect,
    centre: [f64; 2],
    zoom: f64,
}

impl Transform {
    /// Diagram → screen.
    pub fn to_screen(&self, p: [f64; 2]) -> Pos2 {
        let c = self.rect.center();
        Pos2::new(
            c.x + ((p[0] - self.centre[0]) * self.zoom) as f32,
            c.y - ((p[1] - self.centre[1]) * self.zoom) as f32,
        )
    }

    /// Screen → diagram.
    pub fn to_diagram(&self, p: Pos2) -> [f64; 2] {
        let c = self.rect.center();
        [
            self.centre[0] + f64::from(p.x - c.x) / self.zoom,
            self.centre[1] - f64::from(p.y - c.y) / self.zoom,
        ]
    }
}

fn distance_to_segment(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = if ab.length_sq() > 0.0 {
        ((p - a).dot(ab) / ab.length_sq()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Draws the canvas into the rest of `ui` and applies the user's edits to `wb`.
pub fn show(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    let size = ui.available_size().max(Vec2::new(200.0, 150.0));
    let (rect, bg) = ui.allocate_exact_size(size, Sense::click_and_drag());
    bg.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Canvas, true, "diagram canvas"));
    let drag_id = ui.scope_id().with("workbench_drag");
    let mut drag: Drag = ui.data(|d| d.get_temp(drag_id)).unwrap_or_default();
    if wb.fit_pending {
        wb.fit_into(f64::from(rect.width()), f64::from(rect.height()));
    }
    // pan and zoom
    if bg.contains_pointer() {
        let (scroll, zoom, pointer) = ui.input(|i| (i.smooth_scroll_delta, i.zoom_delta(), i.pointer.hover_pos()));
        if zoom != 1.0 {
            if let Some(p) = pointer {
                let t = Transform {
                    rect,
                    centre: wb.view.centre,
                    zoom: wb.view.zoom,
                };
                let at = t.to_diagram(p);
                let z = (wb.view.zoom * f64::from(zoom)).clamp(0.3, 20.0);
                // keep the point under the pointer in place
                wb.view.centre = [
                    at[0] - (at[0] - wb.view.centre[0]) * wb.view.zoom / z,
                    at[1] - (at[1] - wb.view.centre[1]) * wb.view.zoom / z,
                ];
                wb.view.zoom = z;
            }
        } else if scroll != Vec2::ZERO {
            wb.view.centre[0] -= f64::from(scroll.x) / wb.view.zoom;
            wb.view.centre[1] += f64::from(scroll.y) / wb.view.zoom;
        }
    }
    if bg.dragged_by(egui::PointerButton::Secondary) || bg.dragged_by(egui::PointerButton::Middle) {
        let d = bg.drag_delta();
        wb.view.centre[0] -= f64::from(d.x) / wb.view.zoom;
        wb.view.centre[1] += f64::from(d.y) / wb.view.zoom;
    }
    let t = Transform {
        rect,
        centre: wb.view.centre,
        zoom: wb.view.zoom,
    };
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
    let comps = wb.doc().components();
    let wires = wb.doc().wires();
    let line_px = (wb.view.zoom as f32 * 0.6).clamp(1.0, 2.5);
    let font_px = (wb.view.zoom as f32 * 4.0).clamp(9.0, 15.0);
    let selected_colour = ui.visuals().selection.stroke.color;
    let hover_colour = ui.visuals().widgets.hovered.fg_stroke.color;
    // the line under the pointer (not over a body or a port, which lie on top): drawn
    // highlighted, with both its ends marked
    let hover = ui.input(|i| i.pointer.hover_pos()).filter(|_| bg.hovered());
    wb.hovered_wire = hover.and_then(|p| wire_at(&wires, &t, p));
    // lines
    for w in &wires {
        let kind = comps
            .iter()
            .find_map(|c| c.ports.iter().find(|p| c.port_ref(&p.name) == w.a).map(|p| p.kind));
        let colour = kind.map_or(Color32::GRAY, icons::port_colour);
        let selected = wb.selected_wire == Some(w.index);
        let hovered = wb.hovered_wire == Some(w.index);
        let stroke = Stroke::new(
            if selected || hovered { line_px + 2.0 } else { line_px },
            if selected {
                selected_colour
            } else if hovered {
                hover_colour
            } else {
                colour
            },
        );
        painter.add(egui::Shape::line(w.points.iter().map(|p| t.to_screen(*p)).collect(), stroke));
        // a signal line points at its input: an arrowhead there
        if let Some(PortKind::Signal(_)) = kind {
            let into_a = comps
                .iter()
                .find_map(|c| c.ports.iter().find(|p| c.port_ref(&p.name) == w.a).map(|p| p.kind))
                == Some(PortKind::Signal(SignalDirection::Input));
            let pts: Vec<Pos2> = w.points.iter().map(|p| t.to_screen(*p)).collect();
            let (tip, from) = if into_a {
                (pts.first(), pts.get(1))
            } else {
                (pts.last(), pts.len().checked_sub(2).and_then(|k| pts.get(k)))
            };
            if let (Some(&tip), Some(&from)) = (tip, from) {
                let dir = (tip - from).normalized();
                if dir.is_finite() {
                    let size = line_px * 4.0 + 2.0;
                    let side = Vec2::new(-dir.y, dir.x) * size * 0.5;
                    let base = tip - dir * size;
                    painter.add(egui::Shape::convex_polygon(
                        vec![tip, base + side, base - side],
                        stroke.color,
                        Stroke::NONE,
                    ));
                }
            }
        }
    }
    // components
    let pointer = ui.input(|i| i.pointer.interact_pos());
    let modifiers = ui.input(|i| i.modifiers);
    let mut clicked_component = false;
    let mut hovered_component = None;
    for c in &comps {
        let to_screen = |q: [f64; 2]| t.to_screen(c.placement.transform(q));
        let colour = icons::colour(&c.kind, &c.ports);
        let selected = wb.selection.contains(&c.name);
        // hovered in the bond graph: drawn in the selection colour
        let colour = if wb.bond_graph_highlight.as_deref() == Some(c.name.as_str()) {
            selected_colour
        } else {
            colour
        };
        icons::draw(&painter, &c.kind, &to_screen, colour, line_px, font_px * 0.8);
        let centre = t.to_screen(c.placement.centre());
        let half = c.placement.half_size();
        let half_px = Vec2::new((half[0] * wb.view.zoom) as f32, (half[1] * wb.view.zoom) as f32);
        let body = Rect::from_center_size(centre, half_px * 2.0);
        if let Kind::Subsystem(_) = &c.kind {
            // the class's name under its box (inside, a long name would cross the ports' lines),
            // shortened to the room a component has
            let room = (NAME_ROOM * wb.view.zoom) as f32;
            let galley = fitted(&painter, c.class_name(), egui::FontId::proportional(font_px * 0.85), room, colour);
            painter.galley(Pos2::new(centre.x - galley.size().x / 2.0, body.bottom() + 2.0), galley, colour);
        }
        // the name above the icon, shortened to the room a component has (its full name on hover)
        let room = (NAME_ROOM * wb.view.zoom) as f32;
        let galley = fitted(
            &painter,
            &c.name,
            egui::FontId::proportional(font_px),
            room,
            ui.visuals().text_color(),
        );
        painter.galley(
            Pos2::new(centre.x - galley.size().x / 2.0, body.top() - 2.0 - galley.size().y),
            galley,
            ui.visuals().text_color(),
        );
        if selected {
            painter.rect_stroke(body.expand(3.0), 0.0, Stroke::new(1.5, selected_colour), egui::StrokeKind::Outside);
        }
        let id = ui.scope_id().with(("wb_component", &c.name));
        let r = ui.interact(body, id, Sense::click_and_drag());
        let name = c.name.clone();
        let class = c.class_name().to_string();
        r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &name));
        let r = r.on_hover_text(format!("{} ({})", c.name, class));
        if r.hovered() {
            hovered_component = Some(c.name.clone());
        }
        if r.clicked() {
            clicked_component = true;
            click_select(wb, &c.name, modifiers);
        }
        if r.double_clicked() {
            if let Kind::Subsystem(path) = &c.kind {
                let path = path.clone();
                wb.open_class(&path);
                ui.data_mut(|d| d.insert_temp(drag_id, Drag::None));
                return;
            }
        }
        if r.drag_started_by(egui::PointerButton::Primary) {
            if !wb.selection.contains(&c.name) {
                wb.selection = [c.name.clone()].into();
            }
            let originals = comps
                .iter()
                .filter(|k| wb.selection.contains(&k.name))
                .map(|k| (k.name.clone(), k.placement))
                .collect();
            if let Some(p) = pointer {
                wb.editor.checkpoint();
                drag = Drag::Move {
                    start: t.to_diagram(p),
                    originals,
                };
            }
        }
    }
    // ports on top of the bodies
    for c in &comps {
        for p in &c.ports {
            let at = t.to_screen(p.position);
            let r = Rect::from_center_size(at, Vec2::splat(PORT_HALF_PX * 2.0));
            match p.kind {
                // MSL: a filled triangle for an input, a hollow one for an output, pointing
                // away from the block's centre (the direction the signal flows)
                PortKind::Signal(direction) => {
                    let centre = t.to_screen(c.placement.centre());
                    let mut dir = (at - centre).normalized();
                    if !dir.is_finite() {
                        dir = Vec2::X;
                    }
                    if direction == SignalDirection::Input {
                        dir = -dir;
                    }
                    let h = PORT_HALF_PX * 1.3;
                    let side = Vec2::new(-dir.y, dir.x) * h;
                    let pts = vec![at + dir * h, at - dir * h + side, at - dir * h - side];
                    let colour = icons::port_colour(p.kind);
                    let fill = if direction == SignalDirection::Input {
                        colour
                    } else {
                        ui.visuals().extreme_bg_color
                    };
                    painter.add(egui::Shape::convex_polygon(pts, fill, Stroke::new(1.5, colour)));
                }
                _ => {
                    painter.rect_filled(r, 0.0, icons::port_colour(p.kind));
                }
            }
            let port_ref = c.port_ref(&p.name);
            let id = ui.scope_id().with(("wb_port", &port_ref));
            let resp = ui.interact(r.expand(2.0), id, Sense::click_and_drag());
            let label = port_ref.clone();
            resp.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &label));
            let resp = resp.on_hover_text(format!("{port_ref}: {} — drag to another port to connect", p.kind.describe()));
            if resp.drag_started_by(egui::PointerButton::Primary) {
                drag = Drag::Wire {
                    from: port_ref.clone(),
                    start: at,
                };
            }
            // a click on a port selects its component (a Fixed's port covers its centre)
            if resp.clicked() {
                clicked_component = true;
                click_select(wb, &c.name, modifiers);
            }
        }
    }
    // a dot where each line meets its port (on top of the port's square), and rings round both
    // ends of the line under the pointer
    let dot = (line_px * 1.6).max(2.5);
    for w in &wires {
        let kind = comps
            .iter()
            .find_map(|c| c.ports.iter().find(|p| c.port_ref(&p.name) == w.a).map(|p| p.kind));
        let colour = kind.map_or(Color32::GRAY, icons::port_colour);
        for end in [w.points.first(), w.points.last()].into_iter().flatten() {
            let at = t.to_screen(*end);
            painter.circle(at, dot, colour, Stroke::new(1.0, ui.visuals().extreme_bg_color));
            if wb.hovered_wire == Some(w.index) {
                painter.circle_stroke(at, PORT_HALF_PX + 3.0, Stroke::new(2.0, hover_colour));
            }
        }
    }
    if let Some(w) = wb.hovered_wire.and_then(|i| wires.iter().find(|w| w.index == i)) {
        bg.clone()
            .on_hover_text(format!("connect({}, {}) — click to select the line", w.a, w.b));
    }
    // the background: deselect, select a line, box-select, edit a line's segment
    if bg.drag_started_by(egui::PointerButton::Primary) {
        if let Some(p) = pointer {
            drag = match segment_under(&wires, &t, p, wb.selected_wire) {
                Some((index, segment)) => {
                    wb.editor.checkpoint();
                    Drag::Segment {
                        index,
                        segment,
                        start: t.to_diagram(p),
                        points: wires[index].points.clone(),
                    }
                }
                None => Drag::Box { start: p },
            };
        }
    }
    // the component under the pointer is highlighted in the bond graph (whose own hover may
    // then take over, for the next frame's canvas)
    if wb.show_bond_graph {
        wb.bond_graph_highlight = hovered_component;
    }
    if bg.clicked() && !clicked_component {
        wb.selection.clear();
        wb.selected_wire = pointer.and_then(|p| wire_at(&wires, &t, p));
    }
    // the drag in progress
    let released = ui.input(|i| i.pointer.primary_released());
    match &drag {
        Drag::None => {}
        Drag::Move { start, originals } => {
            if let Some(p) = pointer {
                let now = t.to_diagram(p);
                let delta = [snap(now[0] - start[0]), snap(now[1] - start[1])];
                let originals = originals.clone();
                wb.edit_in_place(Change::Layout, |d| {
                    for (n, pl) in &originals {
                        let mut q = *pl;
                        q.origin = [pl.origin[0] + delta[0], pl.origin[1] + delta[1]];
                        d.set_placement(n, q)?;
                    }
                    Ok(())
                })
                .ok();
            }
            if released {
                wb.editor.drop_empty_checkpoint();
                drag = Drag::None;
            }
        }
        Drag::Wire { from, start } => {
            if let Some(p) = pointer {
                painter.line_segment([*start, p], Stroke::new(line_px, selected_colour));
            }
            if released {
                let from = from.clone();
                if let Some(p) = pointer {
                    let radius = (f64::from(PORT_HALF_PX) * 2.5 / wb.view.zoom).max(1.0);
                    match wb.doc().port_near(t.to_diagram(p), radius) {
                        Some((c, port)) => {
                            let to = wb.doc().component(&c).map_or(c.clone(), |k| k.port_ref(&port));
                            if to != from {
                                wb.edit(Change::Model, |d| d.connect(&from, &to)).ok();
                            }
                        }
                        None => wb.messages.push(format!("{from}: drop the line on a port to connect it")),
                    }
                }
                drag = Drag::None;
            }
        }
        Drag::Segment {
            index,
            segment,
            start,
            points,
        } => {
            if let Some(p) = pointer {
                let now = t.to_diagram(p);
                let (a, b) = (points[*segment], points[*segment + 1]);
                let mut moved = points.clone();
                if (a[0] - b[0]).abs() < 1e-9 {
                    let dx = snap(now[0] - start[0]);
                    moved[*segment][0] += dx;
                    moved[*segment + 1][0] += dx;
                } else {
                    let dy = snap(now[1] - start[1]);
                    moved[*segment][1] += dy;
                    moved[*segment + 1][1] += dy;
                }
                let index = *index;
                wb.edit_in_place(Change::Layout, |d| d.set_wire_points(index, moved)).ok();
            }
            if released {
                wb.editor.drop_empty_checkpoint();
                drag = Drag::None;
            }
        }
        Drag::Box { start } => {
            if let Some(p) = pointer {
                let r = Rect::from_two_pos(*start, p);
                painter.rect_stroke(r, 0.0, Stroke::new(1.0, selected_colour), egui::StrokeKind::Inside);
                if released {
                    if r.width() > 4.0 || r.height() > 4.0 {
                        wb.selection = comps
                            .iter()
                            .filter(|c| r.contains(t.to_screen(c.placement.centre())))
                            .map(|c| c.name.clone())
                            .collect();
                        wb.selected_wire = None;
                    }
                    drag = Drag::None;
                }
            } else if released {
                drag = Drag::None;
            }
        }
    }
    // a class dropped from the palette
    if let Some(item) = bg.dnd_release_payload::<PaletteItem>() {
        if let Some(p) = pointer {
            let at = t.to_diagram(p);
            let class = item.0;
            if let Ok(name) = wb.edit(Change::Model, |d| Ok(d.add(class, [snap(at[0]), snap(at[1])]))) {
                wb.selection = [name].into();
            }
        }
    }
    if let Some(item) = bg.dnd_release_payload::<SubsystemItem>() {
        if let Some(p) = pointer {
            let at = t.to_diagram(p);
            let model = item.0.clone();
            if let Ok(name) = wb.edit(Change::Model, |d| d.add_instance(&model, [snap(at[0]), snap(at[1])])) {
                wb.selection = [name].into();
            }
        }
    }
    if bg.dnd_hover_payload::<PaletteItem>().is_some() || bg.dnd_hover_payload::<SubsystemItem>().is_some() {
        painter.rect_stroke(rect.shrink(2.0), 0.0, Stroke::new(2.0, selected_colour), egui::StrokeKind::Inside);
    }
    if comps.is_empty() {
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "Drag components from the palette onto the canvas (or click them), then drag from port to port to connect.",
            egui::FontId::proportional(14.0),
            ui.visuals().weak_text_color(),
        );
    }
    ui.data_mut(|d| d.insert_temp(drag_id, drag));
}

/// A click on component `name`: selects it alone, or with Shift/Ctrl adds or removes it.
fn click_select(wb: &mut WorkbenchState, name: &str, modifiers: egui::Modifiers) {
    if modifiers.shift || modifiers.command {
        if !wb.selection.remove(name) {
            wb.selection.insert(name.to_string());
        }
    } else {
        wb.selection = [name.to_string()].into();
    }
    wb.selected_wire = None;
}

/// The line (its index) under screen point `p`: within 5 px of one of its segments.
fn wire_at(wires: &[measbot_sim::workbench::Wire], t: &Transform, p: Pos2) -> Option<usize> {
    wires
        .iter()
        .find(|w| {
            w.points
                .windows(2)
                .any(|s| distance_to_segment(p, t.to_screen(s[0]), t.to_screen(s[1])) <= 5.0)
        })
        .map(|w| w.index)
}

/// The inner segment (not touching a port) of the selected line under `p`, if any.
fn segment_under(wires: &[measbot_sim::workbench::Wire], t: &Transform, p: Pos2, selected: Option<usize>) -> Option<(usize, usize)> {
    let w = wires.iter().find(|w| Some(w.index) == selected)?;
    let n = w.points.len();
    (1..n.saturating_sub(2))
        .find(|&s| distance_to_segment(p, t.to_screen(w.points[s]), t.to_screen(w.points[s + 1])) <= 5.0)
        .map(|s| (w.index, s))
}

/// `text` laid out in `font`, shortened with "…" until it fits `room` points (at least three
/// characters stay).
fn fitted(painter: &egui::Painter, text: &str, font: egui::FontId, room: f32, colour: egui::Color32) -> std::sync::Arc<egui::Galley> {
    let mut label = text.to_string();
    let mut galley = painter.layout_no_wrap(label.clone(), font.clone(), colour);
    while galley.size().x > room && label.chars().count() > 3 {
        label.pop();
        let shown = format!("{}…", label.trim_end_matches('_'));
        galley = painter.layout_no_wrap(shown, font.clone(), colour);
    }
    galley
}
