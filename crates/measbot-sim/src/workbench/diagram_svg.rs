//! The workbench diagram as a self-contained SVG (for the report): each component as its icon's
//! box at its `Placement` (name and class inside), its ports as dots coloured by domain, each
//! connection as its `Line` (or the route the canvas draws). Modelica's diagram y axis points
//! up, SVG's down: y is mirrored. Also the parameter table of the diagram.

use super::document::Document;
use super::placement::ICON_HALF;
use crate::elements::{Domain, PortKind};
use crate::report::figure::xml_escape;
use std::fmt::Write;

/// Diagram units to SVG pixels.
const SCALE: f64 = 3.0;
/// Margin around the drawing [diagram units].
const MARGIN: f64 = 12.0;

fn port_colour(kind: PortKind) -> &'static str {
    match kind {
        PortKind::Pin => "#1f5fbf",
        PortKind::Flange(Domain::Rotational) => "#555555",
        PortKind::Flange(Domain::Translational) => "#2e8b57",
        PortKind::Signal(_) => "#1f3fbf",
    }
}

/// The diagram of `doc`'s edited model as one `<svg>` element (no ids, no scripts), or `None`
/// when the model has no component.
pub fn diagram_svg(doc: &Document) -> Option<String> {
    let comps = doc.components();
    if comps.is_empty() {
        return None;
    }
    let wires = doc.wires();
    // the icon's corners in the diagram, for the bounds and the box
    let boxes: Vec<[[f64; 2]; 4]> = comps
        .iter()
        .map(|c| {
            let h = ICON_HALF;
            [[-h, -h], [h, -h], [h, h], [-h, h]].map(|p| c.placement.transform(p))
        })
        .collect();
    let all = boxes
        .iter()
        .flatten()
        .copied()
        .chain(wires.iter().flat_map(|w| w.points.iter().copied()))
        .filter(|p| p[0].is_finite() && p[1].is_finite());
    let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in all {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        return None;
    }
    let (x0, y0, x1, y1) = (x0 - MARGIN, y0 - MARGIN, x1 + MARGIN, y1 + MARGIN);
    // diagram → SVG: x right, y mirrored
    let at = |p: [f64; 2]| ((p[0] - x0) * SCALE, (y1 - p[1]) * SCALE);
    let (w, h) = ((x1 - x0) * SCALE, (y1 - y0) * SCALE);
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.1} {h:.1}\" font-family=\"DejaVu Sans, Verdana, sans-serif\"><title>{}</title><rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>",
        xml_escape(&format!("diagram of {}", doc.class_path()))
    );
    for wire in &wires {
        if wire.points.len() < 2 {
            continue;
        }
        let pts: Vec<String> = wire
            .points
            .iter()
            .map(|&p| {
                let (x, y) = at(p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = write!(
            s,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1.5\"><title>{}</title></polyline>",
            pts.join(" "),
            xml_escape(&format!("connect({}, {})", wire.a, wire.b))
        );
    }
    for (c, corners) in comps.iter().zip(&boxes) {
        let pts: Vec<String> = corners
            .iter()
            .map(|&p| {
                let (x, y) = at(p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let (cx, cy) = at(c.placement.centre());
        let half = c.placement.half_size();
        let font = (half[0].min(half[1]) * SCALE * 0.45).clamp(7.0, 12.0);
        let _ = write!(
            s,
            "<polygon points=\"{}\" fill=\"#f4f6fa\" stroke=\"#4a5a7a\" stroke-width=\"1.2\"/><text x=\"{cx:.1}\" y=\"{:.1}\" font-size=\"{font:.1}\" text-anchor=\"middle\" fill=\"#111111\">{}</text><text x=\"{cx:.1}\" y=\"{:.1}\" font-size=\"{:.1}\" text-anchor=\"middle\" fill=\"#555555\">{}</text>",
            pts.join(" "),
            cy - 0.2 * font,
            xml_escape(&c.name),
            cy + 1.0 * font,
            font * 0.85,
            xml_escape(c.class_name())
        );
        for p in &c.ports {
            let (x, y) = at(p.position);
            let _ = write!(
                s,
                "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3\" fill=\"{}\"><title>{}</title></circle>",
                port_colour(p.kind),
                xml_escape(&format!("{} ({})", c.port_ref(&p.name), p.kind.describe()))
            );
        }
    }
    s.push_str("</svg>");
    Some(s)
}

/// The diagram's parameters as rows `[name, value, unit]`: each component's parameters
/// (`resistor.R`, the modifier as written with its value when they differ, MSL's unit), then
/// the model's own declared parameters. A value that does not evaluate says why.
pub fn parameter_rows(doc: &Document) -> Vec<[String; 3]> {
    let value_text = |text: Option<&str>, value: &Result<f64, String>, elements: Option<&Result<Vec<f64>, String>>| -> String {
        let evaluated = match (elements, value) {
            (Some(Ok(v)), _) => format!(
                "{{{}}}",
                v.iter().map(|x| crate::params::fmt_num(*x)).collect::<Vec<_>>().join(", ")
            ),
            (Some(Err(e)), _) => format!("(does not evaluate: {e})"),
            (None, Ok(v)) => crate::params::fmt_num(*v),
            (None, Err(e)) => format!("(no value: {e})"),
        };
        match text {
            Some(t) if t.trim() != evaluated => format!("{t} = {evaluated}"),
            _ => evaluated,
        }
    };
    let mut rows = Vec::new();
    for c in doc.components() {
        for p in &c.params {
            rows.push([
                format!("{}.{}", c.name, p.name),
                value_text(p.text.as_deref(), &p.value, p.elements.as_ref()),
                p.unit.clone(),
            ]);
        }
    }
    for (name, value) in doc.model_parameters() {
        rows.push([name, value_text(None, &value, None), String::new()]);
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modelica::msl;

    #[test]
    fn the_diagram_has_a_box_per_component_a_line_per_connection_and_escaped_names() {
        let mut doc = Document::new("Lab", "Motor");
        assert!(diagram_svg(&doc).is_none(), "an empty model has no diagram");
        let r = doc.add(msl::lookup("Modelica.Electrical.Analog.Basic.Resistor").unwrap(), [0.0, 0.0]);
        let g = doc.add(msl::lookup("Modelica.Electrical.Analog.Basic.Ground").unwrap(), [40.0, -30.0]);
        doc.connect(&format!("{r}.n"), &format!("{g}.p")).unwrap();
        let svg = diagram_svg(&doc).unwrap();
        assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\"") && svg.ends_with("</svg>"));
        assert_eq!(svg.matches("<polygon").count(), 2);
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert!(svg.contains(&format!(">{r}</text>")) && svg.contains(">Resistor</text>"));
        assert!(svg.contains(&format!("connect({r}.n, {g}.p)")));
        // the resistor's two pins and the ground's one, drawn as dots
        assert_eq!(svg.matches("<circle").count(), 3);
        // the resistor at y = 0 lies above the ground at y = −30: a smaller SVG y
        let y_of = |name: &str| -> f64 {
            let i = svg.find(&format!(">{name}</text>")).unwrap();
            let head = &svg[..i];
            let y = head.rfind(" y=\"").unwrap();
            head[y + 4..].split('"').next().unwrap().parse().unwrap()
        };
        assert!(y_of(&r) < y_of(&g), "y is mirrored");
        let rows = parameter_rows(&doc);
        assert!(rows.iter().any(|row| row[0] == format!("{r}.R") && row[2] == "Ohm"), "{rows:?}");
    }
}
