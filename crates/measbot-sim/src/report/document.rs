//! A report as a generic document — a title and sections of paragraphs, tables and figures —
//! and its rendering as one self-contained HTML file (figures inline as SVG, print CSS: page
//! breaks between sections where needed, no figure or table row split across pages).
//!
//! The scenario report ([`super::scenario_report`]) and the lab guide's steps and answers are
//! both written as [`ReportSection`]s.

use super::figure::{xml_escape, Figure};
use std::fmt::Write;

/// A table: caption, header row, body rows (cells as text).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Table {
    /// Caption above the table (may be empty).
    pub caption: String,
    /// Column headings.
    pub header: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

/// One block of a section, in reading order.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A paragraph of text.
    Paragraph(String),
    /// Text kept as typed (a student's answer): line breaks kept, not reflowed.
    Preformatted(String),
    /// A table.
    Table(Table),
    /// A figure (inlined as SVG).
    Figure(Figure),
    /// A drawing that is already SVG (the workbench diagram), inlined with a caption.
    Svg {
        /// One `<svg>` element, self-contained, without ids.
        svg: String,
        /// Its caption.
        caption: String,
    },
    /// Text that is not the student's (measbot's answer), set apart under a label.
    Quoted {
        /// The label above it.
        label: String,
        /// The paragraphs.
        paragraphs: Vec<String>,
    },
}

/// A section: heading, blocks, and subsections one heading level down.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ReportSection {
    /// Heading.
    pub heading: String,
    /// Its content in order.
    pub blocks: Vec<Block>,
    /// Subsections (a lab step within the lab section).
    pub subsections: Vec<ReportSection>,
}

impl ReportSection {
    /// An empty section with a heading.
    pub fn new(heading: &str) -> Self {
        ReportSection {
            heading: heading.into(),
            ..Default::default()
        }
    }

    /// Adds a paragraph.
    pub fn paragraph(mut self, text: impl Into<String>) -> Self {
        self.blocks.push(Block::Paragraph(text.into()));
        self
    }

    /// Adds a table.
    pub fn table(mut self, table: Table) -> Self {
        self.blocks.push(Block::Table(table));
        self
    }

    /// Adds a figure.
    pub fn figure(mut self, figure: Figure) -> Self {
        self.blocks.push(Block::Figure(figure));
        self
    }

    /// The figures of this section and its subsections, in order.
    pub fn figures(&self) -> Vec<&Figure> {
        let mut out: Vec<&Figure> = self
            .blocks
            .iter()
            .filter_map(|b| match b {
                Block::Figure(f) => Some(f),
                _ => None,
            })
            .collect();
        for s in &self.subsections {
            out.extend(s.figures());
        }
        out
    }
}

/// A whole report.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ReportDocument {
    /// Title (the page's `<title>` and its heading).
    pub title: String,
    /// Lines under the title (what made it, when, from which configuration).
    pub subtitle: Vec<String>,
    /// The sections in order.
    pub sections: Vec<ReportSection>,
}

/// The report's style: screen and print.
const CSS: &str = "body{font-family:'DejaVu Sans',Verdana,Arial,sans-serif;color:#111;max-width:860px;margin:2em auto;padding:0 1em;line-height:1.4}
h1{font-size:1.6em;margin-bottom:.2em}h2{font-size:1.25em;border-bottom:1px solid #999;margin-top:1.6em}h3{font-size:1.05em;margin-top:1.2em}
.subtitle{color:#444;margin:0}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}caption{text-align:left;font-weight:bold;padding:.2em 0}
th,td{border:1px solid #bbb;padding:2px 6px;text-align:left;vertical-align:top}th{background:#f0f0f0}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
figure{margin:1em 0}figure svg{max-width:100%;height:auto;display:block}figcaption{font-size:.85em;color:#333}
pre{white-space:pre-wrap;background:#f7f7f7;border-left:3px solid #bbb;padding:.4em .6em;font-family:inherit}
blockquote.measbot{margin:.6em 0;padding:.3em .8em;border:1px dashed #8a6d00;background:#fffbea}blockquote.measbot .label{font-weight:bold;color:#6b5400;margin:.2em 0}
@page{size:A4;margin:16mm}
@media print{body{max-width:none;margin:0;padding:0;font-size:10.5pt}h2{break-after:avoid;page-break-after:avoid}
h3{break-after:avoid;page-break-after:avoid}figure,tr,pre,blockquote{break-inside:avoid;page-break-inside:avoid}
section.figures{break-before:page;page-break-before:always}a{color:inherit;text-decoration:none}}";

/// Whether a cell is a number (right-aligned): digits, sign, decimal point, exponent.
fn is_numeric(cell: &str) -> bool {
    let c = cell.trim();
    !c.is_empty() && c.chars().any(|ch| ch.is_ascii_digit()) && c.chars().all(|ch| ch.is_ascii_digit() || "+-−.eE ".contains(ch))
}

impl ReportDocument {
    /// The document as one self-contained HTML page: no scripts, no external files; every
    /// figure an inline `<svg>` with its own clip-path id.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{}</title><style>{CSS}</style></head><body>\n<header><h1>{}</h1>",
            xml_escape(&self.title),
            xml_escape(&self.title)
        );
        for line in &self.subtitle {
            let _ = write!(h, "<p class=\"subtitle\">{}</p>", xml_escape(line));
        }
        h.push_str("</header>\n");
        let mut figure_no = 0;
        for s in &self.sections {
            section_html(&mut h, s, 2, &mut figure_no);
        }
        h.push_str("</body></html>\n");
        h
    }
}

fn section_html(h: &mut String, s: &ReportSection, level: usize, figure_no: &mut usize) {
    let level = level.min(6);
    let class = if level == 2 && s.blocks.iter().filter(|b| matches!(b, Block::Figure(_))).count() > 1 {
        " class=\"figures\""
    } else {
        ""
    };
    let _ = writeln!(h, "<section{class}><h{level}>{}</h{level}>", xml_escape(&s.heading));
    for b in &s.blocks {
        match b {
            Block::Paragraph(p) => {
                let _ = writeln!(h, "<p>{}</p>", xml_escape(p));
            }
            Block::Preformatted(p) => {
                let _ = writeln!(h, "<pre>{}</pre>", xml_escape(p));
            }
            Block::Table(t) => {
                h.push_str("<table>");
                if !t.caption.is_empty() {
                    let _ = write!(h, "<caption>{}</caption>", xml_escape(&t.caption));
                }
                if !t.header.is_empty() {
                    h.push_str("<thead><tr>");
                    for c in &t.header {
                        let _ = write!(h, "<th>{}</th>", xml_escape(c));
                    }
                    h.push_str("</tr></thead>");
                }
                h.push_str("<tbody>");
                for r in &t.rows {
                    h.push_str("<tr>");
                    for c in r {
                        let class = if is_numeric(c) { " class=\"num\"" } else { "" };
                        let _ = write!(h, "<td{class}>{}</td>", xml_escape(c));
                    }
                    h.push_str("</tr>");
                }
                h.push_str("</tbody></table>\n");
            }
            Block::Svg { svg, caption } => {
                *figure_no += 1;
                let n = *figure_no;
                let _ = writeln!(
                    h,
                    "<figure id=\"figure-{n}\" class=\"diagram\">{svg}<figcaption>Figure {n}: {}</figcaption></figure>",
                    xml_escape(caption)
                );
            }
            Block::Quoted { label, paragraphs } => {
                let _ = write!(h, "<blockquote class=\"measbot\"><p class=\"label\">{}</p>", xml_escape(label));
                for p in paragraphs {
                    let _ = write!(h, "<p>{}</p>", xml_escape(p));
                }
                h.push_str("</blockquote>\n");
            }
            Block::Figure(f) => {
                *figure_no += 1;
                let n = *figure_no;
                let _ = writeln!(
                    h,
                    "<figure id=\"figure-{n}\">{}<figcaption>Figure {n}: {}</figcaption></figure>",
                    f.to_svg_with_id(&format!("figure-{n}-area")),
                    xml_escape(&f.title),
                );
            }
        }
    }
    for sub in &s.subsections {
        section_html(h, sub, level + 1, figure_no);
    }
    h.push_str("</section>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figure::{Axis, Series, LIVE_RGB};

    fn fig(title: &str) -> Figure {
        Figure {
            title: title.into(),
            x: Axis::new("time", "s"),
            y: Axis::new("motor.current", "A"),
            series: vec![Series::new("motor.current (live)", "A", vec![[0.0, 0.0], [1.0, 3.9]], LIVE_RGB)],
            spans: vec![],
            size: (600.0, 300.0),
        }
    }

    #[test]
    fn the_html_inlines_each_figure_with_its_own_clip_id_and_escapes_text() {
        let doc = ReportDocument {
            title: "Lab <1>".into(),
            subtitle: vec!["made by measbot".into()],
            sections: vec![
                ReportSection::new("Figures")
                    .figure(fig("a"))
                    .figure(fig("b"))
                    .paragraph("x < y & z"),
                ReportSection {
                    heading: "Lab".into(),
                    blocks: vec![],
                    subsections: vec![ReportSection {
                        heading: "Task 1".into(),
                        blocks: vec![Block::Preformatted("line one\nline two".into())],
                        subsections: vec![],
                    }],
                }
                .table(Table {
                    caption: "t".into(),
                    header: vec!["key".into(), "value".into()],
                    rows: vec![vec!["arm.mass".into(), "6.5".into()]],
                }),
            ],
        };
        let html = doc.to_html();
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert_eq!(html.matches("<svg").count(), 2);
        assert!(html.contains("id=\"figure-1-area\"") && html.contains("url(#figure-2-area)"));
        assert!(!html.contains("id=\"plot-area\""));
        assert!(html.contains("<title>Lab &lt;1&gt;</title>") && html.contains("x &lt; y &amp; z"));
        assert!(html.contains("<h3>Task 1</h3>") && html.contains("<pre>line one\nline two</pre>"));
        assert!(html.contains("<td class=\"num\">6.5</td>") && html.contains("<td>arm.mass</td>"));
        assert!(html.contains("@media print") && html.contains("break-inside:avoid"));
        assert!(!html.contains("<script"), "self-contained, no scripts");
        assert!(html.contains("<figcaption>Figure 2: b</figcaption>"));
    }
}
