//! Layout: coordinates for every element, computed once here so that the SVG and the app draw
//! the same picture.
//!
//! The spine — junctions, TF, GY and the root source — runs left to right in breadth-first
//! order from the source along the power path (as the lab's Figure 1.3: source, motor
//! circuit, GY, motor inertia, belt TF, …, arm); branches of the spine take further rows. The
//! one-ports on a junction sit above it (storages I, C) and below it (R and other sources),
//! side by side; each column is as wide as its widest row, so no two label boxes overlap.

use super::{Bond, BondGraph, ElementKind};
use std::collections::VecDeque;

/// Font size of an element's symbol (`I`, `TF`) [px].
pub const SYMBOL_PX: f64 = 14.0;
/// Font size of an element's component name [px].
pub const NAME_PX: f64 = 11.0;
/// Font size of a junction's symbol (`0`, `1`) [px].
pub const JUNCTION_PX: f64 = 16.0;
/// Font size of the annotation under a storage in derivative causality [px].
pub const ANNOTATION_PX: f64 = 10.0;
/// Estimated advance of one character at [`ANNOTATION_PX`] [px].
const ANNOTATION_CHAR: f64 = 5.9;
/// Estimated advance of one character at [`NAME_PX`] [px] (DejaVu Sans, generous).
const NAME_CHAR: f64 = 6.4;
/// Estimated advance of one character at [`SYMBOL_PX`], bold [px].
const SYMBOL_CHAR: f64 = 9.5;
/// Horizontal gap between columns (room for a bond with its half-arrow) [px].
const COLUMN_GAP: f64 = 46.0;
/// Gap between one-ports side by side [px].
const SIDE_GAP: f64 = 14.0;
/// Vertical distance from a junction to its one-ports [px].
const SATELLITE_DY: f64 = 78.0;
/// Distance between spine rows [px].
const ROW_DY: f64 = 230.0;
/// Margin around the drawing [px].
const MARGIN: f64 = 20.0;
/// Length of a half-arrow's barb and half the causal stroke [px].
pub const MARK_PX: f64 = 8.0;

/// The box size of an element's label: a junction's symbol, or the symbol over the component
/// name (and under it the annotation of derivative causality).
fn box_size(kind: ElementKind, component: Option<&str>, annotation: Option<&str>) -> (f64, f64) {
    if kind.is_junction() {
        return (30.0, 30.0);
    }
    let symbol = kind.symbol().chars().count() as f64 * SYMBOL_CHAR;
    let name = component.map_or(0.0, |c| c.chars().count() as f64 * NAME_CHAR);
    let note = annotation.map_or(0.0, |a| a.chars().count() as f64 * ANNOTATION_CHAR);
    let height = if component.is_some() { 36.0 } else { 22.0 } + if annotation.is_some() { 13.0 } else { 0.0 };
    (symbol.max(name).max(note) + 10.0, height)
}

/// Which side of its junction a one-port goes: storages above, the rest below.
fn above(kind: ElementKind) -> bool {
    kind.is_storage()
}

/// Lays the graph out: sets every element's x, y, width, height and the graph's size.
pub(crate) fn layout(g: &mut BondGraph) {
    let n = g.elements.len();
    let annotations: Vec<Option<String>> = (0..n).map(|k| g.annotation(k)).collect();
    for (e, a) in g.elements.iter_mut().zip(&annotations) {
        let (w, h) = box_size(e.kind, e.component.as_deref(), a.as_deref());
        e.width = w;
        e.height = h;
    }
    let neighbours: Vec<Vec<usize>> = (0..n).map(|k| g.neighbours(k)).collect();
    let root = g
        .elements
        .iter()
        .filter(|e| e.kind.is_source() && neighbours[e.id].len() == 1)
        .find(|e| e.domain == super::BondDomain::Electrical)
        .or_else(|| g.elements.iter().find(|e| e.kind.is_source()))
        .map(|e| e.id);
    // satellites: one-ports on a junction (the root source stays on the spine)
    let mut host: Vec<Option<usize>> = vec![None; n];
    for e in &g.elements {
        let one_port = !e.kind.is_junction() && !e.kind.is_two_port();
        if one_port && Some(e.id) != root {
            if let [j] = neighbours[e.id][..] {
                if g.elements[j].kind.is_junction() {
                    host[e.id] = Some(j);
                }
            }
        }
    }
    // spine: breadth-first from the root, column = depth, a new row for each branch
    let mut column = vec![usize::MAX; n];
    let mut row = vec![0usize; n];
    let mut next_row = 0usize;
    let mut order: Vec<usize> = Vec::new();
    let starts: Vec<usize> = root.into_iter().chain(0..n).collect();
    for start in starts {
        if column[start] != usize::MAX || host[start].is_some() {
            continue;
        }
        let base_row = next_row;
        let mut rows_used_at: Vec<usize> = Vec::new();
        column[start] = 0;
        row[start] = base_row;
        rows_used_at.push(1);
        next_row = base_row + 1;
        let mut queue = VecDeque::from([start]);
        while let Some(v) = queue.pop_front() {
            order.push(v);
            // the continuation keeps the row; further branches go to new rows
            let mut first = true;
            for &w in &neighbours[v] {
                if column[w] != usize::MAX || host[w].is_some() {
                    continue;
                }
                let c = column[v] + 1;
                column[w] = c;
                if rows_used_at.len() <= c {
                    rows_used_at.resize(c + 1, 0);
                }
                let r = if first && rows_used_at[c] == 0 {
                    row[v]
                } else {
                    next_row += 1;
                    next_row - 1
                };
                rows_used_at[c] += 1;
                row[w] = r;
                first = false;
                queue.push_back(w);
            }
        }
    }
    // satellites of each junction, above and below, in element order
    let mut up: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut down: Vec<Vec<usize>> = vec![Vec::new(); n];
    for e in &g.elements {
        if let Some(j) = host[e.id] {
            if above(e.kind) {
                up[j].push(e.id);
            } else {
                down[j].push(e.id);
            }
        }
    }
    let row_width = |list: &[usize], g: &BondGraph| -> f64 {
        list.iter().map(|&k| g.elements[k].width).sum::<f64>() + SIDE_GAP * list.len().saturating_sub(1) as f64
    };
    // columns left to right: each as far left as its spine box, and its satellite rows above
    // and below, allow next to what the earlier columns put in the same row and band
    let columns = order.iter().map(|&k| column[k]).max().map_or(0, |c| c + 1);
    let rows = order.iter().map(|&k| row[k]).max().map_or(0, |r| r + 1);
    // right edge so far per row: [spine, above, below]
    let mut right = vec![[f64::NEG_INFINITY; 3]; rows];
    let mut centre = vec![0.0f64; columns];
    for (c, centre) in centre.iter_mut().enumerate() {
        let mut x = MARGIN;
        for &k in order.iter().filter(|&&k| column[k] == c) {
            let bands = [
                (g.elements[k].width, COLUMN_GAP),
                (row_width(&up[k], g), 2.0 * SIDE_GAP),
                (row_width(&down[k], g), 2.0 * SIDE_GAP),
            ];
            for (band, &(w, gap)) in bands.iter().enumerate() {
                if w > 0.0 {
                    x = x.max(right[row[k]][band] + gap + w / 2.0).max(MARGIN + w / 2.0);
                }
            }
        }
        *centre = x;
        for &k in order.iter().filter(|&&k| column[k] == c) {
            let widths = [g.elements[k].width, row_width(&up[k], g), row_width(&down[k], g)];
            for (band, w) in widths.into_iter().enumerate() {
                if w > 0.0 {
                    right[row[k]][band] = x + w / 2.0;
                }
            }
        }
    }
    let top = MARGIN + SATELLITE_DY + 20.0;
    for &k in &order {
        g.elements[k].x = centre[column[k]];
        g.elements[k].y = top + row[k] as f64 * ROW_DY;
    }
    for j in 0..n {
        for (list, dy) in [(&up[j], -SATELLITE_DY), (&down[j], SATELLITE_DY)] {
            let total = row_width(list, g);
            let mut x = g.elements[j].x - total / 2.0;
            for &k in list.iter() {
                let w = g.elements[k].width;
                g.elements[k].x = x + w / 2.0;
                g.elements[k].y = g.elements[j].y + dy;
                x += w + SIDE_GAP;
            }
        }
    }
    // to a tenth of a pixel: the JSON carries short numbers
    let tenth = |v: f64| (v * 10.0).round() / 10.0;
    for e in g.elements.iter_mut() {
        e.x = tenth(e.x);
        e.y = tenth(e.y);
        e.width = tenth(e.width);
        e.height = tenth(e.height);
    }
    let (mut max_x, mut max_y) = (0.0f64, 0.0f64);
    for e in &g.elements {
        max_x = max_x.max(e.x + e.width / 2.0);
        max_y = max_y.max(e.y + e.height / 2.0);
    }
    g.width = tenth(max_x + MARGIN);
    g.height = tenth(max_y + MARGIN);
}

/// What is drawn for one bond, in layout coordinates: the line between the two label boxes, the
/// half-arrow at the end power flows to, the causal stroke at the end receiving the effort.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondMarks {
    /// Start (at `from`) and end (at `to`) of the line.
    pub line: [(f64, f64); 2],
    /// The half-arrow: from the tip (the line's end) back to the barb, on the left of the
    /// power direction.
    pub half_arrow: [(f64, f64); 2],
    /// The causal stroke: perpendicular to the line at the end receiving the effort.
    pub stroke: [(f64, f64); 2],
}

/// Where the segment from the centre of box a towards point b leaves the box (with a gap).
fn exit(x: f64, y: f64, w: f64, h: f64, to: (f64, f64)) -> (f64, f64) {
    let (dx, dy) = (to.0 - x, to.1 - y);
    let (hw, hh) = (w / 2.0 + 3.0, h / 2.0 + 3.0);
    let tx = if dx.abs() > 1e-9 { hw / dx.abs() } else { f64::INFINITY };
    let ty = if dy.abs() > 1e-9 { hh / dy.abs() } else { f64::INFINITY };
    let t = tx.min(ty).min(1.0);
    (x + dx * t, y + dy * t)
}

impl BondGraph {
    /// The line, half-arrow and causal stroke of a bond in layout coordinates (both the SVG and
    /// the app draw these).
    pub fn bond_marks(&self, bond: &Bond) -> BondMarks {
        let (a, b) = (&self.elements[bond.from], &self.elements[bond.to]);
        let p1 = exit(a.x, a.y, a.width, a.height, (b.x, b.y));
        let p2 = exit(b.x, b.y, b.width, b.height, (a.x, a.y));
        let (dx, dy) = (p2.0 - p1.0, p2.1 - p1.1);
        let len = dx.hypot(dy).max(1e-9);
        let (ux, uy) = (dx / len, dy / len);
        // left of the direction of power, y down: (uy, −ux)
        let (nx, ny) = (uy, -ux);
        let barb = (p2.0 - ux * MARK_PX * 1.3 + nx * MARK_PX, p2.1 - uy * MARK_PX * 1.3 + ny * MARK_PX);
        let at = if bond.effort_to() == bond.to { p2 } else { p1 };
        BondMarks {
            line: [p1, p2],
            half_arrow: [p2, barb],
            stroke: [
                (at.0 - nx * MARK_PX, at.1 - ny * MARK_PX),
                (at.0 + nx * MARK_PX, at.1 + ny * MARK_PX),
            ],
        }
    }
}
