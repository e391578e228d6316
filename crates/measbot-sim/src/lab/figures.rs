//! The static-law plots of the guide as report [`Figure`]s: the same curves the Lab panel
//! draws, so they export as SVG/PNG and go into the report like every other plot.
//!
//! Keys: [`SPRING`] (seed 001 S2 ex. 6a), [`INDUCTOR_FLUX`] and [`INDUCTOR_INDUCTANCE`]
//! (seed 001 S1 ex. 5), [`super::friction::SWEEP_KEY`] (Preparation 4's b_m).

use super::laws::{self, Branch};
use crate::params::{fmt_num, Parameters};
use crate::report::figure::{Axis, Scale};
use crate::report::figure::{Dash, Figure, Rgb, Series, Span, LIMIT_RGB};

/// Key of the spring-law figure.
pub const SPRING: &str = "lab:spring";
/// Key of the coil's Φ(i) figure.
pub const INDUCTOR_FLUX: &str = "lab:inductor.flux";
/// Key of the coil's L(i) figure.
pub const INDUCTOR_INDUCTANCE: &str = "lab:inductor.inductance";

/// Colour of the nonlinear law.
const NONLINEAR_RGB: Rgb = [230, 140, 40];
/// Colour of the linear law.
const LINEAR_RGB: Rgb = [90, 160, 230];

/// Deflection range drawn [mm] (two singularities of the tan law on each side at ±0.6, ±1.8 mm
/// would crowd it: ±1.5 mm shows the first pair and the next branches).
const SPRING_RANGE_MM: f64 = 1.5;
/// Where the spring curves are cut [N].
const SPRING_FORCE_LIMIT_N: f64 = 300.0;

/// The branches joined into one polyline, a NaN between branches (a break in the line).
fn joined(branches: &[Branch]) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for (k, b) in branches.iter().enumerate() {
        if k > 0 {
            out.push([f64::NAN, f64::NAN]);
        }
        out.extend_from_slice(b);
    }
    out
}

fn axis(quantity: &str, unit: &str, range: Option<(f64, f64)>) -> Axis {
    Axis {
        scale: Scale::Linear,
        range,
        ..Axis::new(quantity, unit)
    }
}

/// Spring force against deflection for K = `arm.spring_stiffness`: the linear law F = K·δ and
/// the tan law of eq. (2), its singularities at ±w/2 (w = 1.2 mm, the tan's period) as dashed
/// vertical lines.
pub fn spring_figure(p: &Parameters) -> Figure {
    let c = laws::spring_curves(p, SPRING_RANGE_MM, 901, SPRING_FORCE_LIMIT_N);
    let half = c.period_mm / 2.0;
    let singular: Vec<Branch> = c
        .singularities_mm
        .iter()
        .map(|&s| vec![[s, -c.force_limit_n], [s, c.force_limit_n]])
        .collect();
    Figure {
        title: format!(
            "Spring force against deflection, K = {} N/m: linear and tan law (seed 001 eq. (2)), singular at δ = ±{} mm (tan period {} mm)",
            fmt_num(c.stiffness_n_per_m),
            fmt_num(half),
            fmt_num(c.period_mm)
        ),
        x: axis("deflection δ", "mm", Some((-SPRING_RANGE_MM, SPRING_RANGE_MM))),
        y: axis("spring force F", "N", Some((-c.force_limit_n, c.force_limit_n))),
        series: vec![
            Series::new("linear F = K·δ", "N", c.linear.clone(), LINEAR_RGB),
            Series::new("tan law, eq. (2)", "N", joined(&c.tangent), NONLINEAR_RGB),
            Series {
                dash: Dash::DenseDashed,
                width: 1.0,
                ..Series::new(
                    &format!("singular at δ = ±{} mm (tan period {} mm)", fmt_num(half), fmt_num(c.period_mm)),
                    "N",
                    joined(&singular),
                    LIMIT_RGB,
                )
            },
        ],
        spans: Vec::new(),
        size: (800.0, 380.0),
    }
}

/// The current range drawn [A]: 1.2 × the run's largest |i|, at least 5 A.
pub fn inductor_range_a(operating_range: Option<(f64, f64)>) -> f64 {
    operating_range.map_or(5.0_f64, |(lo, hi)| (1.2 * lo.abs().max(hi.abs())).max(5.0))
}

/// Φ(i) = k₁·atan(k₂·i) (with the linear coil's l_I·i) and L(i) = (1/k₃)·dΦ/di of seed 001 ex. 5,
/// the current run's range of i (`operating_range`, [A]) shaded when there is one.
pub fn inductor_figures(p: &Parameters, operating_range: Option<(f64, f64)>) -> [Figure; 2] {
    let span_a = inductor_range_a(operating_range);
    let c = laws::inductor_curves(p, span_a, 801);
    let spans: Vec<Span> = operating_range
        .map(|(lo, hi)| Span {
            label: "the run's current range".into(),
            from: lo,
            to: hi,
        })
        .into_iter()
        .collect();
    let flux = Figure {
        title: format!(
            "Saturating coil: flux Φ(i) = k₁·atan(k₂·i), small-signal L = {} mH",
            fmt_num(c.small_signal_mh)
        ),
        x: axis("current i", "A", Some((-span_a, span_a))),
        y: axis("flux Φ", "mWb", None),
        series: vec![
            Series {
                dash: Dash::Dashed,
                ..Series::new("linear l_I·i", "mWb", c.linear_flux.clone(), LINEAR_RGB)
            },
            Series::new("Φ = k₁·atan(k₂·i)", "mWb", c.flux.clone(), NONLINEAR_RGB),
        ],
        spans: spans.clone(),
        size: (800.0, 320.0),
    };
    let inductance = Figure {
        title: "Saturating coil: inductance L(i) = k₁k₂/(k₃·(1 + (k₂i)²))".into(),
        x: axis("current i", "A", Some((-span_a, span_a))),
        y: axis("inductance L", "mH", None),
        series: vec![Series::new(
            "L(i) = k₁k₂/(k₃·(1 + (k₂i)²))",
            "mH",
            c.inductance.clone(),
            NONLINEAR_RGB,
        )],
        spans,
        size: (800.0, 320.0),
    };
    [flux, inductance]
}

/// The figure of a Lab key, `None` for another key (or a b_m sweep that does not simulate).
pub fn figure(key: &str, p: &Parameters, operating_range: Option<(f64, f64)>) -> Option<Figure> {
    match key {
        SPRING => Some(spring_figure(p)),
        INDUCTOR_FLUX => Some(inductor_figures(p, operating_range)[0].clone()),
        INDUCTOR_INDUCTANCE => Some(inductor_figures(p, operating_range)[1].clone()),
        super::friction::SWEEP_KEY => {
            let points = super::friction::sweep(p, &super::friction::sweep_values()).ok()?;
            Some(super::friction::sweep_figure(
                &points,
                p.get(crate::params::ParamKey::MotorFriction),
            ))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spring figure's SVG carries both axis labels with units, the legend names the
    /// singularity where eq. (2) puts it (π/0.0012·δ = ±π/2 ⇒ δ = ±0.6 mm), and the dashed
    /// singularity lines stand at ±0.6 mm.
    #[test]
    fn spring_figure_marks_the_singularities() {
        let f = spring_figure(&Parameters::default());
        let svg = f.to_svg();
        assert!(
            svg.contains("deflection δ [mm]") && svg.contains("spring force F [N]"),
            "axis labels"
        );
        assert!(svg.contains("±0.6 mm"), "singularity in the legend");
        let xs: Vec<f64> = f.series[2].points.iter().map(|p| p[0]).filter(|x| x.is_finite()).collect();
        assert!(
            xs.iter().any(|x| (x - 0.6).abs() < 1e-9) && xs.iter().any(|x| (x + 0.6).abs() < 1e-9),
            "{xs:?}"
        );
        // the linear law through the origin with slope K = 75 kN/m = 75 N/mm
        let lin = &f.series[0].points;
        let end = lin.last().copied().unwrap_or([0.0, 0.0]);
        assert!((end[1] - 75.0 * end[0]).abs() < 1e-9, "{end:?}");
    }

    /// The inductor figures shade exactly the run's range and keep their units.
    #[test]
    fn inductor_figures_shade_the_run() {
        let [flux, l] = inductor_figures(&Parameters::default(), Some((-0.5, 3.9)));
        assert_eq!((flux.spans[0].from, flux.spans[0].to), (-0.5, 3.9));
        assert_eq!(l.spans.len(), 1);
        assert!(flux.to_svg().contains("flux Φ [mWb]") && l.to_svg().contains("inductance L [mH]"));
        // 1.2 × 3.9 A = 4.68 A < the 5 A floor
        assert_eq!(flux.x.range, Some((-5.0, 5.0)));
        assert!(inductor_figures(&Parameters::default(), None)[0].spans.is_empty());
    }
}
