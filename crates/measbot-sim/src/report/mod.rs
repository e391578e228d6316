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

/// The lab guide's steps with the student's answers as the report's "Lab steps and answers"
/// section: per step its number and title, the question, the answer as typed, the checked
/// numbers (typed, measbot's value, unit, tolerance, verdict) and the why paragraphs.
pub fn lab_section(steps: &[crate::lab::ReportStep]) -> ReportSection {
    let mut section = ReportSection::new("Lab steps and answers");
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
                        fmt_num(c.measbot_value),
                        c.unit.clone(),
                        c.tolerance.clone(),
                        c.verdict.clone(),
                    ]
                })
                .collect();
            sub = sub.table(table(
                "Checked numbers",
                &["quantity", "your value", "measbot", "unit", "tolerance", "verdict"],
                rows,
            ));
        }
        for w in &st.why {
            sub = sub.paragraph(format!("Why: {w}"));
        }
        section.subsections.push(sub);
    }
    section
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
        sections.push(ReportSection::new("Lab steps and answers").paragraph("No lab steps or answers are part of this report."));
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
        let steps = vec![crate::lab::ReportStep {
            number: "Task 1".into(),
            title: "time constants".into(),
            question: "What are τe and τm?".into(),
            answer: "τe from L/R\nτm from J·R/k²".into(),
            checks: vec![crate::lab::ReportCheck {
                quantity: "τe".into(),
                student_text: "3 ms".into(),
                student_value: Some(0.003),
                measbot_value: 0.0029478,
                unit: "s".into(),
                tolerance: "±5 %".into(),
                verdict: "accepted".into(),
                accepted: true,
                derivation: "L/R".into(),
            }],
            why: vec!["L/R = 3.39 mH / 1.15 Ω".into()],
        }];
        let run = Run::new(Scenario::RobotCurrentStep);
        let html = scenario_report(&run, None, vec![], vec![lab_section(&steps)], "test").to_html();
        assert!(html.contains("<h2>Lab steps and answers</h2>") && html.contains("<h3>Task 1: time constants</h3>"));
        assert!(html.contains("<pre>τe from L/R\nτm from J·R/k²</pre>"));
        assert!(
            html.contains("<td>τe</td><td>3 ms</td><td class=\"num\">0.002948</td><td>s</td><td>±5 %</td><td>accepted</td>"),
            "{html}"
        );
        assert!(html.contains("Why: L/R = 3.39 mH / 1.15 Ω") && !html.contains("No lab steps"));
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
