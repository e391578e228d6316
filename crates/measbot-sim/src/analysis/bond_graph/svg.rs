//! SVG export: the layout drawn as a standalone SVG document — title, junctions and elements
//! with their component names, bonds with half-arrows and causal strokes, storages in derivative
//! causality in red, a legend, the states and the conflicts in words below the drawing.

use super::layout::{ANNOTATION_PX, JUNCTION_PX, NAME_PX, SYMBOL_PX};
use super::{BondGraph, Causality};
use std::fmt::Write;

/// Height of the title band [px].
const TITLE_H: f64 = 34.0;
/// Line height of the texts below the drawing [px].
const LINE_H: f64 = 16.0;
/// Colour of derivative causality.
const RED: &str = "#c62828";
/// Colour of integral causality (states).
const GREEN: &str = "#2e7d32";

/// Escapes text for XML (the one escaper of the core's SVGs and reports).
use crate::report::figure::xml_escape as esc;

impl BondGraph {
    /// The graph as an SVG document (UTF-8 text starting with `<svg`).
    pub fn to_svg(&self) -> String {
        let mut texts: Vec<(String, &str)> = Vec::new();
        texts.push((format!("States ({}):", self.states.len()), "#000"));
        for s in &self.states {
            texts.push((format!("  {} [{}]: {} → {}", s.name, s.unit, s.quantity, s.gives), GREEN));
        }
        if self.conflicts.is_empty() {
            texts.push(("Conflicts: none — every storage is in integral causality.".into(), "#000"));
        } else {
            texts.push(("Conflicts:".into(), "#000"));
            for c in &self.conflicts {
                texts.push((format!("  • {}", c.explanation), RED));
            }
        }
        if let Some(e) = &self.comparison.composer_error {
            texts.push((format!("The composer refuses this model: {e}"), "#000"));
        }
        // long lines wrap at the drawing's width (at least the legend's)
        let width = self.width.max(920.0);
        let chars = ((width - 40.0) / 6.4).max(40.0) as usize;
        let mut lines: Vec<(String, &str)> = Vec::new();
        for (t, colour) in texts {
            for l in wrap(&t, chars) {
                lines.push((l, colour));
            }
        }
        let legend_y = TITLE_H + self.height + 10.0;
        let text_y = legend_y + 30.0;
        let height = text_y + lines.len() as f64 * LINE_H + 14.0;
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="DejaVu Sans, Verdana, sans-serif">"#,
            w = width,
            h = height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let title = if self.title.is_empty() {
            "Bond graph".to_string()
        } else {
            format!("Bond graph — {}", self.title)
        };
        let _ = writeln!(s, r#"<text x="20" y="22" font-size="16" font-weight="bold">{}</text>"#, esc(&title));
        let _ = writeln!(s, r#"<g transform="translate(0,{TITLE_H})" stroke-linecap="round">"#);
        for b in &self.bonds {
            let m = self.bond_marks(b);
            let [(x1, y1), (x2, y2)] = m.line;
            let [(hx1, hy1), (hx2, hy2)] = m.half_arrow;
            let [(sx1, sy1), (sx2, sy2)] = m.stroke;
            let _ = writeln!(
                s,
                r##"<g class="bond" stroke="#222" stroke-width="1.6"><title>{}</title><line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}"/><line x1="{hx1:.1}" y1="{hy1:.1}" x2="{hx2:.1}" y2="{hy2:.1}"/><line x1="{sx1:.1}" y1="{sy1:.1}" x2="{sx2:.1}" y2="{sy2:.1}" stroke-width="2.4"/></g>"##,
                esc(&format!(
                    "{} → {}: {}, {}",
                    self.elements[b.from].label,
                    self.elements[b.to].label,
                    b.domain.effort(),
                    b.domain.flow()
                ))
            );
        }
        for e in &self.elements {
            let derivative = e.causality == Some(Causality::Derivative);
            let state = e.causality == Some(Causality::Integral);
            let colour = if derivative {
                RED
            } else if state {
                GREEN
            } else {
                "#000"
            };
            let (x, y) = (e.x, e.y);
            let _ = write!(
                s,
                r#"<g class="element"><title>{}</title>"#,
                esc(&format!("{}\n{}", e.label, self.describe(e.id)))
            );
            if derivative {
                let _ = write!(
                    s,
                    r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#fdecea" stroke="{RED}" stroke-width="1.5" rx="3"/>"##,
                    x - e.width / 2.0,
                    y - e.height / 2.0,
                    e.width,
                    e.height
                );
            }
            match &e.component {
                None => {
                    let _ = write!(
                        s,
                        r#"<text x="{x:.1}" y="{:.1}" font-size="{JUNCTION_PX}" font-weight="bold" text-anchor="middle">{}</text>"#,
                        y + JUNCTION_PX * 0.36,
                        e.kind.symbol()
                    );
                }
                Some(c) => {
                    // the symbol and the name centred in the box, the annotation in a last line
                    let top = y - e.height / 2.0;
                    let _ = write!(
                        s,
                        r#"<text x="{x:.1}" y="{:.1}" font-size="{SYMBOL_PX}" font-weight="bold" text-anchor="middle" fill="{colour}">{}</text><text x="{x:.1}" y="{:.1}" font-size="{NAME_PX}" text-anchor="middle" fill="{colour}">{}</text>"#,
                        top + 15.0,
                        e.kind.symbol(),
                        top + 30.0,
                        esc(c)
                    );
                    if let Some(a) = self.annotation(e.id) {
                        let _ = write!(
                            s,
                            r#"<text x="{x:.1}" y="{:.1}" font-size="{ANNOTATION_PX}" font-style="italic" text-anchor="middle" fill="{RED}">{}</text>"#,
                            top + 43.0,
                            esc(&a)
                        );
                    }
                }
            }
            let _ = writeln!(s, "</g>");
        }
        let _ = writeln!(s, "</g>");
        // legend
        let _ = writeln!(
            s,
            r##"<g font-size="12" transform="translate(20,{legend_y:.1})"><line x1="0" y1="0" x2="34" y2="0" stroke="#222" stroke-width="1.6"/><line x1="34" y1="0" x2="23.6" y2="-8" stroke="#222" stroke-width="1.6"/><text x="42" y="4">power (half-arrow)</text><line x1="180" y1="0" x2="214" y2="0" stroke="#222" stroke-width="1.6"/><line x1="214" y1="-8" x2="214" y2="8" stroke="#222" stroke-width="2.4"/><text x="222" y="4">causal stroke: that end receives the effort</text><text x="520" y="4" fill="{GREEN}" font-weight="bold">I, C: integral causality (state)</text><rect x="740" y="-9" width="16" height="16" fill="#fdecea" stroke="{RED}"/><text x="762" y="4" fill="{RED}" font-weight="bold">derivative causality</text></g>"##
        );
        for (k, (l, colour)) in lines.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<text x="20" y="{:.1}" font-size="12" fill="{colour}" xml:space="preserve">{}</text>"#,
                text_y + k as f64 * LINE_H,
                esc(l)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

/// Splits text into lines of at most `width` characters at spaces (continuations indented).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let indent: String = text.chars().take_while(|c| *c == ' ').collect();
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        let len = line.chars().count();
        if len > 0 && len + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if line.is_empty() {
            line.push_str(&indent);
            if !lines.is_empty() {
                line.push_str("   ");
            }
        } else {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}
