//! Figures and reports: what a student hands in.
//!
//! * [`ticks`]: the 1-2-5 tick rule (the live plots use it too).
//! * [`figure`]: a figure (axes with units, series, baselines, legend) and its SVG.
//! * [`document`]: a generic report document and its self-contained, printable HTML.
//! * [`scenario_report`]: the report of a configured run — scenario and fidelity, the parameters
//!   that differ from the data sheet, the figures, modes and time constants, limits — which the
//!   app's Report button and `measbot-cli report` both write.

pub mod document;
pub mod figure;
pub mod ticks;

pub use document::{Block, ReportDocument, ReportSection, Table};
pub use figure::{channel_figure, BaselineRef, Figure};

use crate::analysis::Analysis;
use crate::params::{fmt_num, info_for, Parameters};
use crate::scenario::{Run, SimResult};
use crate::signals::Signal;

/// The channels a report shows when nobody chose: the ones the app plots at start.
pub const MAIN_CHANNELS: &[Signal] = &[Signal::ArmPosition, Signal::SpringForce, Signal::MotorSpeed, Signal::MotorCurrent];

/// The title of a channel's figure: `arm.position — robot-current-step`.
pub fn channel_title(channel: &str, scenario: &str) -> String {
    format!("{channel} — {scenario}")
}

/// The figures of the [`MAIN_CHANNELS`] that `res` has, over the whole run, without baselines.
pub fn main_figures(run: &Run, res: &SimResult, analysis: Option<&Analysis>) -> Vec<Figure> {
    let limits = analysis.map(|a| a.limits.as_slice()).unwrap_or(&[]);
    let before_step = run
        .before_step_note()
        .map(|_| run.params.get(crate::params::ParamKey::InputStepTime));
    MAIN_CHANNELS
        .iter()
        .filter_map(|s| {
            let values = res.signal(*s)?;
            Some(channel_figure(
                &channel_title(s.name(), run.scenario.name()),
                (s.name(), s.unit()),
                (&res.times, values),
                &[],
                limits,
                before_step,
                (0.0, run.t_end),
            ))
        })
        .collect()
}

fn table(caption: &str, header: &[&str], rows: Vec<Vec<String>>) -> Table {
    Table {
        caption: caption.into(),
        header: header.iter().map(|h| h.to_string()).collect(),
        rows,
    }
}

/// The configuration: scenario, description, modelling choices and the other settings.
fn configuration_section(run: &Run) -> ReportSection {
    let base = Run::new(run.scenario);
    let base_options = base.fidelity.options();
    let rows = run
        .fidelity
        .options()
        .into_iter()
        .zip(base_options)
        .map(|((k, v), (_, b))| {
            vec![
                k.to_string(),
                v.to_string(),
                if v == b {
                    "scenario default".into()
                } else {
                    format!("changed (default {b})")
                },
            ]
        })
        .collect();
    let mut settings = vec![
        vec!["simulated time t_end".into(), fmt_num(run.t_end), "s".into()],
        vec!["sample step dt".into(), fmt_num(run.dt), "s".into()],
        vec!["solver method".into(), run.method.as_str().into(), String::new()],
    ];
    if run.method != base.method || run.t_end != base.t_end || run.dt != base.dt {
        settings.push(vec![
            "scenario defaults".into(),
            format!(
                "t_end {} s, dt {} s, {}",
                fmt_num(base.t_end),
                fmt_num(base.dt),
                base.method.as_str()
            ),
            String::new(),
        ]);
    }
    ReportSection::new("Scenario and fidelity")
        .paragraph(format!("Scenario {}: {}", run.scenario.name(), run.description()))
        .table(table("Modelling choices (fidelity)", &["option", "value", ""], rows))
        .table(table("Simulation", &["setting", "value", "unit"], settings))
}

/// The parameters whose values differ from the data sheet, with value, unit and the data-sheet
/// value with its source.
fn parameters_section(run: &Run) -> ReportSection {
    let scenario_defaults = run.scenario.parameters();
    let sheet = Parameters::default();
    let changed = run.params.changed();
    let mut s = ReportSection::new("Parameters that differ from the data sheet");
    if changed.is_empty() {
        return s.paragraph("None: every parameter has its data-sheet value (see `measbot-cli params` for them and their derivations).");
    }
    let rows = changed
        .iter()
        .map(|&(k, v)| {
            let i = info_for(k);
            vec![
                k.as_str().to_string(),
                i.symbol.to_string(),
                fmt_num(v),
                i.unit.to_string(),
                fmt_num(sheet.get(k)),
                if v == scenario_defaults.get(k) {
                    "the scenario's value".to_string()
                } else {
                    "changed".to_string()
                },
                format!("{} (data sheet: {})", i.meaning, i.source),
            ]
        })
        .collect();
    s = s.table(table(
        "",
        &["key", "symbol", "value", "unit", "data sheet", "set by", "meaning and source"],
        rows,
    ));
    s
}

/// Modes, real poles, time constants, step metrics and the limits crossed.
fn analysis_section(a: &Analysis) -> ReportSection {
    let mut s = ReportSection::new("Modes and time constants").paragraph(a.operating_point.clone());
    if a.modes.is_empty() {
        s = s.paragraph("No oscillatory mode.");
    } else {
        let rows = a
            .modes
            .iter()
            .enumerate()
            .map(|(k, m)| {
                vec![
                    format!("{:.4}", m.frequency_hz),
                    format!("{:.5}", m.damping_ratio),
                    format!("{:.4}", m.damped_frequency_hz),
                    format!(
                        "{}{}",
                        m.shape_text(),
                        if a.dominant_mode == Some(k) {
                            format!(" (dominant in {})", a.dominance_output)
                        } else {
                            String::new()
                        }
                    ),
                ]
            })
            .collect();
        s = s.table(table(
            "Oscillatory modes (eigenvalues of the linearised model)",
            &["f_n [Hz]", "ζ", "f_d [Hz]", "what moves (kinetic energy)"],
            rows,
        ));
    }
    if !a.real_poles.is_empty() {
        let rows = a
            .real_poles
            .iter()
            .map(|p| {
                vec![
                    format!("{:.6e}", p.eigenvalue),
                    p.time_constant_s.map_or("— (free position)".into(), fmt_num),
                ]
            })
            .collect();
        s = s.table(table("Real poles", &["λ [1/s]", "τ = −1/λ [s]"], rows));
    }
    let tc = &a.time_constants;
    s = s.table(table(
        &format!("Time constants (63.2 % of the final value; inductance {})", tc.inductance_model),
        &["", "simulated [ms]", "data sheet [ms]"],
        vec![
            vec![
                "electrical τe".into(),
                format!("{:.4}", tc.electrical_s * 1e3),
                format!("{:.2}", tc.datasheet_electrical_s * 1e3),
            ],
            vec![
                "mechanical τm".into(),
                format!("{:.4}", tc.mechanical_s * 1e3),
                format!("{:.1}", tc.datasheet_mechanical_s * 1e3),
            ],
        ],
    ));
    s = s.paragraph(tc.explanation.clone());
    if let Some(m) = &a.step_metrics {
        s = s.paragraph(m.summary());
    }
    let rows: Vec<Vec<String>> = a
        .limits
        .iter()
        .map(|l| vec![l.status().to_string(), l.description.clone(), l.outcome_text()])
        .collect();
    if !rows.is_empty() {
        s = s.table(table("Data-sheet limits (Task 9)", &["", "limit", "in this run"], rows));
    }
    s
}

/// Heading of the report's lab section.
pub const LAB_SECTION: &str = "Lab steps and answers";
/// How the report marks measbot's answer of a step.
pub const MEASBOT_ANSWER: &str = "measbot's answer (shown on the student's request, not the student's work)";

/// The steps the student worked on as the report's "Lab steps and answers" section: per step
/// its number and title, the question, the answer as typed, the checked numbers (typed,
/// verdict; measbot's value only where accepted or asked for), the student's own computations,
/// and measbot's answer only where the student showed it, marked as measbot's.
pub fn lab_section(steps: &[crate::lab::ReportStep]) -> ReportSection {
    let mut section = ReportSection::new(LAB_SECTION);
    if steps.is_empty() {
        return section.paragraph("No lab step was worked on: no answer typed, no number checked.");
    }
    for st in steps {
        let mut sub = ReportSection::new(&format!("{}: {}", st.number, st.title)).paragraph(st.question.clone());
        sub.blocks.push(if st.answer.trim().is_empty() {
            Block::Paragraph("Answer: (none)".into())
        } else {
            Block::Preformatted(st.answer.clone())
        });
        if !st.checks.is_empty() {
            let rows = st
                .checks
                .iter()
                .map(|c| {
                    vec![
                        c.quantity.clone(),
                        if c.student_text.trim().is_empty() {
                            "—".into()
                        } else {
                            c.student_text.clone()
                        },
                        c.verdict.clone(),
                        if c.measbot_shown {
                            format!("{} {}", fmt_num(c.measbot_value), c.unit)
                        } else {
                            "(not shown)".into()
                        },
                        c.tolerance.clone(),
                    ]
                })
                .collect();
            sub = sub.table(table(
                "Checked numbers",
                &["quantity", "your value", "verdict", "measbot's value", "tolerance"],
                rows,
            ));
        }
        for n in &st.notes {
            sub = sub.paragraph(n.clone());
        }
        if let Some(answer) = &st.measbot_answer {
            let mut text = if answer.is_empty() {
                vec!["(no answer text for this step)".to_string()]
            } else {
                answer.clone()
            };
            text.extend(
                st.checks
                    .iter()
                    .filter(|c| c.measbot_shown)
                    .map(|c| format!("{}: {}", c.quantity, c.derivation)),
            );
            sub.blocks.push(Block::Quoted {
                label: MEASBOT_ANSWER.into(),
                paragraphs: text,
            });
        }
        section.subsections.push(sub);
    }
    section
}

/// The student's workbench model as a report section: its diagram (SVG), its parameters
/// (name, value, unit) and `plots` (the workbench run's plotted variables as figures).
pub fn workbench_section(doc: &crate::workbench::Document, plots: Vec<Figure>) -> ReportSection {
    let mut s = ReportSection::new("Your workbench model").paragraph(format!("Model {}.", doc.class_path()));
    match crate::workbench::diagram_svg::diagram_svg(doc) {
        Some(svg) => s.blocks.push(Block::Svg {
            svg,
            caption: format!("Diagram of {}", doc.class_path()),
        }),
        None => s = s.paragraph("The model has no component."),
    }
    let rows: Vec<Vec<String>> = crate::workbench::diagram_svg::parameter_rows(doc)
        .into_iter()
        .map(|r| r.to_vec())
        .collect();
    if rows.is_empty() {
        s = s.paragraph("No parameters.");
    } else {
        s = s.table(table("Parameters", &["name", "value", "unit"], rows));
    }
    if plots.is_empty() {
        s = s.paragraph("No plot: the model was not simulated (see the workbench's messages).");
    }
    for f in plots {
        s = s.figure(f);
    }
    s
}

/// The report of a configured run: configuration, changed parameters, `figures` (the ones the
/// student marked, or [`main_figures`]), modes and time constants, then `lab` (the lab guide's
/// steps and answers; when empty, a line says that none are part of this report).
pub fn scenario_report(
    run: &Run,
    analysis: Option<&Analysis>,
    figures: Vec<Figure>,
    lab: Vec<ReportSection>,
    made_by: &str,
) -> ReportDocument {
    let changed = run.differences();
    let mut subtitle = vec![made_by.to_string()];
    subtitle.push(if changed.is_empty() {
        format!("Configuration: scenario {} with its defaults.", run.scenario.name())
    } else {
        format!(
            "Configuration: scenario {} with {}.",
            run.scenario.name(),
            changed.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(", ")
        )
    });
    let mut sections = vec![configuration_section(run), parameters_section(run)];
    let mut figs = ReportSection::new("Figures");
    if figures.is_empty() {
        figs = figs.paragraph("No figure was marked for the report.");
    }
    for f in figures {
        figs = figs.figure(f);
    }
    sections.push(figs);
    match analysis {
        Some(a) => sections.push(analysis_section(a)),
        None => sections.push(
            ReportSection::new("Modes and time constants")
                .paragraph("Not available: the configuration has no analysis (it did not simulate)."),
        ),
    }
    if lab.is_empty() {
        sections.push(ReportSection::new(LAB_SECTION).paragraph("No lab steps or answers are part of this report."));
    } else {
        sections.extend(lab);
    }
    ReportDocument {
        title: format!("measbot report: {}", run.scenario.name()),
        subtitle,
        sections,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{analyse_result, AnalysisOptions};
    use crate::scenario::Scenario;

    #[test]
    fn the_report_names_the_changed_parameters_the_modes_and_carries_the_figures() {
        let mut run = Run::new(Scenario::RobotCurrentStep);
        run.set("arm.mass", "6.5").unwrap();
        run.set("fidelity.belt", "rigid").unwrap();
        let res = run.simulate().unwrap();
        let a = analyse_result(&run, &res, AnalysisOptions::default()).unwrap();
        let figs = main_figures(&run, &res, Some(&a));
        assert_eq!(figs.len(), 4, "arm position, spring force, motor speed, current");
        let html = scenario_report(&run, Some(&a), figs, vec![], "test").to_html();
        assert_eq!(html.matches("<svg").count(), 4);
        assert!(html.contains(">arm.position [m]</text>") && html.contains(">motor.current [A]</text>"));
        // the changed parameter with its value, unit and data-sheet value (5.5 kg)
        assert!(html.contains("<td>arm.mass</td>"), "{html}");
        assert!(html.contains("<td class=\"num\">6.5</td><td>kg</td><td class=\"num\">5.5</td>"));
        assert!(html.contains("fidelity.belt") && html.contains("changed (default elastic)"));
        // the dominant mode, as the analysis has it, and the time constants
        let m = &a.modes[a.dominant_mode.unwrap()];
        assert!(html.contains(&format!(
            "<td class=\"num\">{:.4}</td><td class=\"num\">{:.5}</td>",
            m.frequency_hz, m.damping_ratio
        )));
        assert!(html.contains("electrical τe") && html.contains("mechanical τm"));
        assert!(html.contains("No lab steps or answers"));
    }

    #[test]
    fn the_lab_section_carries_the_question_the_answer_as_typed_and_the_checked_numbers() {
        let check = |measbot_shown: bool| crate::lab::ReportCheck {
            quantity: "τe".into(),
            student_text: "3 ms".into(),
            student_value: Some(0.003),
            measbot_value: 0.0029478,
            measbot_shown,
            unit: "s".into(),
            tolerance: "±5 %".into(),
            verdict: "accepted".into(),
            accepted: true,
            derivation: "L/R".into(),
        };
        let step = |number: &str, shown: bool| crate::lab::ReportStep {
            number: number.into(),
            title: "time constants".into(),
            question: "What are τe and τm?".into(),
            answer: "τe from L/R\nτm from J·R/k²".into(),
            checks: vec![check(shown)],
            notes: vec!["my own b_m".into()],
            measbot_answer: shown.then(|| vec!["L/R = 3.39 mH / 1.15 Ω".into()]),
        };
        let steps = vec![step("Task 1", true), step("Task 2", false)];
        let run = Run::new(Scenario::RobotCurrentStep);
        let html = scenario_report(&run, None, vec![], vec![lab_section(&steps)], "test").to_html();
        assert!(html.contains("<h2>Lab steps and answers</h2>") && html.contains("<h3>Task 1: time constants</h3>"));
        assert!(html.contains("<pre>τe from L/R\nτm from J·R/k²</pre>") && html.contains("<p>my own b_m</p>"));
        assert!(
            html.contains("<td>τe</td><td>3 ms</td><td>accepted</td><td>0.002948 s</td><td>±5 %</td>"),
            "{html}"
        );
        // measbot's answer only on the step that asked, set apart and labelled as measbot's
        assert_eq!(html.matches("<blockquote class=\"measbot\">").count(), 1);
        assert!(html.contains(&format!(
            "<p class=\"label\">{}</p><p>L/R = 3.39 mH / 1.15 Ω</p><p>τe: L/R</p>",
            super::figure::xml_escape(MEASBOT_ANSWER)
        )));
        assert!(html.contains("<td>τe</td><td>3 ms</td><td>accepted</td><td>(not shown)</td>"));
        assert!(!html.contains("No lab steps") && !html.contains("Why:"));
        let none = lab_section(&[]);
        assert!(matches!(&none.blocks[0], Block::Paragraph(p) if p.starts_with("No lab step was worked on")));
    }

    #[test]
    fn the_workbench_section_has_the_diagram_the_parameters_and_the_plots() {
        let mut doc = crate::workbench::Document::new("Lab", "Motor");
        let r = doc.add(
            crate::modelica::msl::lookup("Modelica.Electrical.Analog.Basic.Resistor").unwrap(),
            [0.0, 0.0],
        );
        let plot = Figure {
            title: "resistor.i — Lab.Motor".into(),
            x: figure::Axis::new("time", "s"),
            y: figure::Axis::new("resistor.i", "A"),
            series: vec![figure::Series::new(
                "resistor.i (live)",
                "A",
                vec![[0.0, 0.0], [1.0, 1.0]],
                figure::LIVE_RGB,
            )],
            spans: vec![],
            size: (600.0, 300.0),
        };
        let doc_html = ReportDocument {
            title: "t".into(),
            subtitle: vec![],
            sections: vec![workbench_section(&doc, vec![plot])],
        }
        .to_html();
        assert!(doc_html.contains("<h2>Your workbench model</h2>") && doc_html.contains("Model Lab.Motor."));
        assert!(doc_html.contains("<figure id=\"figure-1\" class=\"diagram\"><svg") && doc_html.contains(&format!(">{r}</text>")));
        assert!(doc_html.contains("<figcaption>Figure 1: Diagram of Lab.Motor</figcaption>"));
        assert!(doc_html.contains(&format!("<td>{r}.R</td>")) && doc_html.contains("<td>Ohm</td>"));
        assert!(doc_html.contains("<figcaption>Figure 2: resistor.i — Lab.Motor</figcaption>"));
    }

    #[test]
    fn the_motor_scenario_s_step_time_is_its_own_value_not_a_change() {
        let run = Run::new(Scenario::MotorFreeShaft);
        let html = scenario_report(&run, None, vec![], vec![], "test").to_html();
        // 0.01 s differs from the data sheet's step time but is the scenario's value
        assert!(html.contains("<td>input.step_time</td>") && html.contains("the scenario&#39;s value"));
        assert!(html.contains("No figure was marked") && html.contains("did not simulate"));
    }
}
