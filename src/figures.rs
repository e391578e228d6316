//! The app's figures and its report, without drawing: what each plot shows (its channels,
//! baselines, limits and visible time range) as a [`Figure`] for the SVG/PNG export, the plots
//! marked for the report (kept in the link, see [`AppState::fragment`]), and the report itself.
//!
//! Figure keys name a plot: `plot:arm.position` (a time plot of the scenarios), `bode:magnitude`
//! and `bode:phase` (the analysis panel's Bode plot), `workbench:arm.s` (a workbench plot).

use crate::state::AppState;
use measbot_sim::report::figure::{self, Axis, BaselineRef, Dash, Figure, Scale, Series};
use measbot_sim::report::{self, ReportDocument, ReportSection};

/// The two image formats of a figure export.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// Scalable vector graphics (the figure itself).
    Svg,
    /// The same SVG rasterized at twice its size.
    Png,
}

impl ImageFormat {
    /// File extension.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Svg => "svg",
            ImageFormat::Png => "png",
        }
    }
}

/// What a plot's buttons ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FigureAction {
    /// Save it as SVG or PNG.
    Export(ImageFormat),
    /// Put it into the report, or take it out.
    ToggleMark,
}

/// The key of the time plot of `channel` (scenarios).
pub fn plot_key(channel: &str) -> String {
    format!("plot:{channel}")
}

/// The key of the Bode plot's magnitude.
pub const BODE_MAGNITUDE: &str = "bode:magnitude";

/// The key of the Bode plot's phase.
pub const BODE_PHASE: &str = "bode:phase";

/// The key of the distance measurement's sweep over the approach speed (analysis panel).
pub const DISTANCE_SWEEP: &str = "distance:sweep";

/// The key of the workbench plot of `variable`.
pub fn workbench_key(variable: &str) -> String {
    format!("workbench:{variable}")
}

/// Whether `key` has the form of a figure key (`plot:…`, `bode:magnitude|phase`, `workbench:…`,
/// the Lab's `lab:spring`, `lab:inductor.flux`, `lab:inductor.inductance`).
pub fn is_figure_key(key: &str) -> bool {
    key == BODE_MAGNITUDE
        || key == BODE_PHASE
        || key == DISTANCE_SWEEP
        || key.strip_prefix("plot:").is_some_and(|c| !c.is_empty())
        || key.strip_prefix("workbench:").is_some_and(|c| !c.is_empty())
        || matches!(
            key,
            measbot_sim::lab::figures::SPRING
                | measbot_sim::lab::figures::INDUCTOR_FLUX
                | measbot_sim::lab::figures::INDUCTOR_INDUCTANCE
                | measbot_sim::lab::friction::SWEEP_KEY
        )
}

/// A file-name-safe form of `s` (letters, digits, `.`, `-`, `_`; the rest becomes `_`).
fn file_safe(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

impl AppState {
    /// What the configuration changes, for titles: `robot-current-step (arm.mass=6.5)`.
    fn configuration_title(&self) -> String {
        let diff: Vec<String> = self.differences().into_iter().map(|(k, v)| format!("{k}={v}")).collect();
        if diff.is_empty() {
            self.run.scenario.name().to_string()
        } else {
            format!("{} ({})", self.run.scenario.name(), diff.join(", "))
        }
    }

    /// The figure of a plot as it is shown (its channels, baselines, limits and visible time
    /// range), or `None` when there is no such plot now (a channel this scenario lacks, nothing
    /// simulated yet).
    pub fn figure(&self, key: &str) -> Option<Figure> {
        if key == DISTANCE_SWEEP {
            return self.distance_sweep_figure();
        }
        if key.starts_with("lab:") {
            return measbot_sim::lab::figures::figure(key, &self.run.params, self.lab_current_range());
        }
        if let Some(channel) = key.strip_prefix("plot:") {
            let res = self.result.as_ref()?;
            let ch = res.channels.iter().find(|c| c.name == channel)?;
            let baselines: Vec<BaselineRef> = self
                .pinned
                .iter()
                .filter_map(|p| {
                    p.channel(channel).map(|values| BaselineRef {
                        label: &p.label,
                        times: &p.times,
                        values,
                    })
                })
                .collect();
            let limits = self.analysis.as_ref().map(|a| a.limits.as_slice()).unwrap_or(&[]);
            let before_step = self
                .run
                .before_step_note()
                .map(|_| self.run.params.get(measbot_sim::params::ParamKey::InputStepTime));
            let range = self.plot_ranges.get(key).copied().unwrap_or((0.0, self.run.t_end));
            return Some(figure::channel_figure(
                &report::channel_title(channel, &self.configuration_title()),
                (channel, ch.unit),
                (&res.times, &ch.values),
                &baselines,
                limits,
                before_step,
                range,
            ));
        }
        if key == BODE_MAGNITUDE || key == BODE_PHASE {
            let b = self.analysis.as_ref()?.bode.as_ref()?;
            let (what, quantity, unit, values) = if key == BODE_MAGNITUDE {
                ("magnitude", "|G|", "dB", &b.magnitude_db)
            } else {
                ("phase", "∠G", "deg", &b.phase_deg)
            };
            let points = b.frequency_hz.iter().zip(values).map(|(f, v)| [*f, *v]).collect();
            return Some(Figure {
                title: format!("Bode {what}: {} to {} — {}", b.input, b.output, self.configuration_title()),
                x: Axis {
                    scale: Scale::Log10,
                    ..Axis::new("frequency", "Hz")
                },
                y: Axis::new(quantity, unit),
                series: vec![Series::new(&format!("{quantity} (live)"), unit, points, figure::LIVE_RGB)],
                spans: Vec::new(),
                size: (800.0, 360.0),
            });
        }
        let variable = key.strip_prefix("workbench:")?;
        let wb = &self.workbench;
        let run = wb.run.as_ref()?;
        let sim = &run.simulation;
        let ch = sim.channels.iter().find(|c| c.name == variable)?;
        let baselines: Vec<BaselineRef> = wb
            .pinned
            .iter()
            .filter_map(|(label, base)| {
                base.channels.iter().find(|c| c.name == variable).map(|c| BaselineRef {
                    label,
                    times: &base.times,
                    values: &c.values,
                })
            })
            .collect();
        let limits: Vec<measbot_sim::analysis::LimitCheck> = run
            .limits
            .iter()
            .filter(|(v, _)| v == variable)
            .map(|(v, l)| measbot_sim::analysis::LimitCheck {
                channel: v.clone(),
                ..l.clone()
            })
            .collect();
        let t_end = sim.times.last().copied().unwrap_or(1.0);
        let range = self.plot_ranges.get(key).copied().unwrap_or((0.0, t_end));
        let model = wb.doc().class_path().to_string();
        let mut f = figure::channel_figure(
            &report::channel_title(variable, &model),
            (variable, ch.unit),
            (&sim.times, &ch.values),
            &baselines,
            &limits,
            None,
            range,
        );
        if let (Some(r), Some(target)) = (wb.comparison.iter().find(|c| c.ours == variable), &wb.compare_with) {
            let reference = Series {
                dash: Dash::Dotted,
                width: 2.0,
                ..Series::new(
                    &format!("{}: {}", target.name(), r.theirs),
                    ch.unit,
                    figure::envelope(&sim.times, &r.reference, range, figure::EXPORT_COLUMNS),
                    figure::REFERENCE_RGB,
                )
            };
            // under the live trace, which is last
            let at = f.series.len().saturating_sub(1);
            f.series.insert(at, reference);
        }
        Some(f)
    }

    /// Suggested file name of a figure's export: `measbot-robot-current-step-arm.position.svg`.
    pub fn figure_file_name(&self, key: &str, format: ImageFormat) -> String {
        let what = key.split_once(':').map_or(key, |(_, rest)| rest);
        let source = if key.starts_with("workbench:") {
            self.workbench.doc().class_path().rsplit('.').next().unwrap_or("model").to_string()
        } else if key.starts_with("lab:") {
            "lab".to_string()
        } else {
            self.run.scenario.name().to_string()
        };
        let bode = if key.starts_with("bode:") { "bode-" } else { "" };
        format!("measbot-{}-{bode}{}.{}", file_safe(&source), file_safe(what), format.extension())
    }

    /// The distance measurement's error against the approach speed, from the sweep's runs so
    /// far (measured error = δ₂ − δ₁, the steady-approach 2·b_a·v/k_a dashed, the current v_app
    /// as a dotted vertical line); `None` before a sweep.
    pub fn distance_sweep_figure(&self) -> Option<Figure> {
        let sweep = self.distance_sweep.as_ref()?;
        let measured: Vec<[f64; 2]> = sweep
            .points
            .iter()
            .filter_map(|(v, m)| m.error_m.map(|e| [v * 1e3, e * 1e6]))
            .collect();
        let steady: Vec<[f64; 2]> = sweep.points.iter().map(|(v, m)| [v * 1e3, m.quasi_static_error_m * 1e6]).collect();
        let v_now_mm_per_s = self.run.params.get(measbot_sim::params::ParamKey::DistanceApproachSpeed) * 1e3;
        let (lo, hi) = measured
            .iter()
            .chain(&steady)
            .fold((0.0_f64, 0.0_f64), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])));
        Some(Figure {
            title: format!("Distance error against approach speed — {}", self.configuration_title()),
            x: Axis::new("approach speed v_app", "mm/s"),
            y: Axis::new("distance error", "µm"),
            series: vec![
                Series {
                    dash: Dash::Dashed,
                    ..Series::new("steady approach 2·b_a·v/k_a", "µm", steady, figure::REFERENCE_RGB)
                },
                Series {
                    dash: Dash::Dotted,
                    width: 1.0,
                    ..Series::new(
                        "current v_app",
                        "µm",
                        vec![[v_now_mm_per_s, lo], [v_now_mm_per_s, hi]],
                        figure::baseline_rgb(1),
                    )
                },
                Series::new("measured error (= δ₂ − δ₁)", "µm", measured, figure::LIVE_RGB),
            ],
            spans: Vec::new(),
            size: (800.0, 360.0),
        })
    }

    /// The current run's range of the motor current [A] (the Lab's inductor figures shade it).
    pub fn lab_current_range(&self) -> Option<(f64, f64)> {
        self.result
            .as_ref()
            .and_then(|r| r.signal(measbot_sim::signals::Signal::MotorCurrent))
            .and_then(measbot_sim::lab::laws::operating_range)
    }

    /// Whether the plot `key` is marked for the report.
    pub fn is_marked(&self, key: &str) -> bool {
        self.report_marks.iter().any(|k| k == key)
    }

    /// Carries out a plot button: an export request for the platform, or (un)marking it for
    /// the report (the link follows, as for any other change).
    pub fn figure_action(&mut self, key: &str, action: FigureAction) {
        match action {
            FigureAction::Export(format) => self.requests.push(crate::state::Request::ExportFigure {
                key: key.to_string(),
                format,
            }),
            FigureAction::ToggleMark => {
                if self.is_marked(key) {
                    self.report_marks.retain(|k| k != key);
                } else {
                    self.report_marks.push(key.to_string());
                }
                // the platform layer updates the URL fragment on a new generation
                self.generation += 1;
            }
        }
    }

    /// The report: configuration, changed parameters, the marked figures (in marking order),
    /// modes and time constants, and the lab section.
    pub fn report_document(&self) -> ReportDocument {
        let mut figures = Vec::new();
        let mut missing = Vec::new();
        for key in &self.report_marks {
            match self.figure(key) {
                Some(f) => figures.push(f),
                None => missing.push(key.clone()),
            }
        }
        let mut made_by = format!("Written by measbot {} from the app.", env!("CARGO_PKG_VERSION"));
        if !self.base_url.is_empty() {
            made_by.push_str(&format!(" The configuration's link: {}", self.link()));
        }
        let mut doc = report::scenario_report(&self.run, self.analysis.as_ref(), figures, self.lab_sections(), &made_by);
        if !missing.is_empty() {
            if let Some(s) = doc.sections.iter_mut().find(|s| s.heading == "Figures") {
                s.blocks.push(report::Block::Paragraph(format!(
                    "Marked but not available in this configuration (not part of the report): {}.",
                    missing.join(", ")
                )));
            }
        }
        doc
    }

    /// The report's lab sections: the steps the student worked on with the answers, checked
    /// numbers and (where the student showed it) measbot's answer — a line saying there are none
    /// while the guide is not built (the Report button builds it) — then the student's
    /// workbench model (diagram, parameters, plots) when it has components.
    pub fn lab_sections(&self) -> Vec<ReportSection> {
        let mut out = vec![match self.lab.built_guide() {
            Some(g) => {
                let whys = |s: &measbot_sim::lab::Step| -> Vec<String> { self.lab_whys(g, s).into_iter().map(|w| w.text).collect() };
                report::lab_section(&g.report_with(&self.lab.answers, &whys))
            }
            None => ReportSection::new(report::LAB_SECTION).paragraph("No lab steps or answers are part of this report."),
        }];
        let doc = self.workbench.doc();
        if !doc.components().is_empty() {
            let plots = self
                .workbench
                .shown_variables()
                .iter()
                .filter_map(|v| self.figure(&workbench_key(v)))
                .collect();
            out.push(report::workbench_section(doc, plots));
        }
        out
    }

    /// The report as one self-contained HTML file.
    pub fn report_html(&self) -> String {
        self.report_document().to_html()
    }

    /// Suggested file name of the report.
    pub fn report_file_name(&self) -> String {
        format!("measbot-report-{}.html", self.run.scenario.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use measbot_sim::scenario::Scenario;

    #[test]
    fn the_report_carries_the_lab_steps_with_the_student_s_answers_once_the_guide_is_built() {
        let mut s = AppState::new(Scenario::RobotCurrentStep);
        s.lab.set_text("prep1", "x' = A x + B u, with the states i, ω".into());
        assert!(s.report_html().contains("No lab steps or answers"), "the guide is not built yet");
        s.lab.guide().unwrap();
        let html = s.report_html();
        assert!(html.contains("<h2>Lab steps and answers</h2>") && !html.contains("No lab steps"));
        assert!(html.contains("<pre>x&#39; = A x + B u, with the states i, ω</pre>"));
        assert!(html.contains("<h3>Preparation 1: "), "the step worked on");
        assert!(!html.contains("<h3>Task 1"), "a step never worked on is left out");
    }

    #[test]
    fn the_report_s_default_figures_are_the_plots_shown_at_start() {
        let at_start: Vec<_> = crate::state::PLOT_CHANNELS.iter().filter(|(_, on)| *on).map(|(s, _)| *s).collect();
        assert_eq!(at_start, measbot_sim::report::MAIN_CHANNELS);
    }

    #[test]
    fn a_figure_shows_what_the_plot_shows_and_the_marks_go_into_the_report_and_the_link() {
        let mut s = AppState::new(Scenario::RobotCurrentStep);
        s.set("arm.mass", "6.5").unwrap();
        s.pin();
        s.set("arm.mass", "7").unwrap();
        s.plot_ranges.insert(plot_key("spring.force"), (2.0, 3.0));
        let f = s.figure(&plot_key("spring.force")).unwrap();
        assert_eq!(f.x.range, Some((2.0, 3.0)), "the visible time range");
        assert!(f
            .series
            .iter()
            .any(|x| x.name == "baseline 1: arm.mass=6.5" && x.dash == Dash::Dashed));
        assert!(f.series.last().is_some_and(|x| x.name == "spring.force (live)"));
        assert!(f
            .series
            .iter()
            .all(|x| x.points.iter().all(|p| p[0].is_nan() || (1.9..=3.1).contains(&p[0]))));
        assert!(f.title.contains("arm.mass=7"));
        assert!(s.figure("plot:nope").is_none() && s.figure("bode:nope").is_none());
        let b = s.figure(BODE_MAGNITUDE).unwrap();
        assert_eq!((b.x.scale, b.y.label().as_str()), (Scale::Log10, "|G| [dB]"));
        s.figure_action(&plot_key("spring.force"), FigureAction::ToggleMark);
        s.figure_action(BODE_MAGNITUDE, FigureAction::ToggleMark);
        s.figure_action(&plot_key("motor.current"), FigureAction::ToggleMark);
        s.figure_action(&plot_key("motor.current"), FigureAction::ToggleMark);
        assert_eq!(s.report_marks, vec![plot_key("spring.force"), BODE_MAGNITUDE.to_string()]);
        let html = s.report_html();
        assert_eq!(html.matches("<svg").count(), 2);
        assert!(html.contains(">spring.force [N]</text>") && html.contains(">|G| [dB]</text>"));
        assert!(html.contains("<td>arm.mass</td>") && html.contains("<td class=\"num\">7</td><td>kg</td>"));
        // the marks travel in the link and come back
        let f = s.fragment();
        assert!(f.ends_with("&report=plot:spring.force,bode:magnitude"), "{f}");
        let r = AppState::from_fragment(&f);
        assert_eq!(r.report_marks, s.report_marks);
        assert!(r.notices.is_empty(), "{:?}", r.notices);
        let bad = AppState::from_fragment("scenario=robot-current-step&report=plot:arm.position,colour");
        assert_eq!(bad.report_marks, vec![plot_key("arm.position")]);
        assert!(bad.notices.iter().any(|n| n.contains("colour")), "{:?}", bad.notices);
        // a mark the scenario has no plot for is named in the report, not dropped silently
        let mut m = AppState::from_fragment("scenario=motor-free-shaft&report=plot:arm.position,plot:motor.speed");
        m.base_url = "http://x/".into();
        let html = m.report_html();
        assert_eq!(html.matches("<svg").count(), 1);
        assert!(html.contains("not part of the report): plot:arm.position."));
        assert!(html.contains("http://x/#scenario=motor-free-shaft"));
        assert_eq!(
            m.figure_file_name(&plot_key("motor.speed"), ImageFormat::Png),
            "measbot-motor-free-shaft-motor.speed.png"
        );
    }
}
