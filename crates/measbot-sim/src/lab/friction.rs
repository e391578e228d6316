//! Preparation 4's viscous friction b_m. The lab text holds Figure A.3's caption and table but
//! not its torque–speed diagram, so measbot's b_m is an assumption
//! ([`crate::params::datasheet::MOTOR_FRICTION_RANGE_N_M_S_PER_RAD`] is its plausible range).
//! This module shows what the choice does — the mechanical time constant τm, Task 8's final arm
//! speed and the arm mode's ζ across the range ([`sweep`], [`sweep_figure`]) — and computes b_m
//! from two points a student reads off the real diagram's constant-current line
//! ([`from_line`]): b_m = (T0 − T1)/ω(n).

use super::check::read_value;
use crate::analysis::{self, AnalysisOptions};
use crate::error::SimError;
use crate::params::{datasheet, fmt_num, ParamKey as K, Parameters, RAD_PER_S_PER_RPM};
use crate::report::figure::{Axis, Dash, Figure, Rgb, Scale, Series, LIMIT_RGB};
use crate::scenario::{Run, Scenario};
use crate::signals::Signal;

/// Key of the b_m sweep figure.
pub const SWEEP_KEY: &str = "lab:motor_friction";
/// Number of b_m values in the sweep (evenly spaced over the plausible range).
pub const SWEEP_POINTS: usize = 6;

/// What one b_m gives.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionPoint {
    /// The motor's viscous friction [N·m·s/rad].
    pub b_m: f64,
    /// The mechanical time constant τm: the free shaft's speed reaches 63.2 % [s].
    pub tau_m_s: f64,
    /// Task 8: the arm's velocity at the end of `robot-current-step` [m/s].
    pub arm_final_velocity_m_per_s: f64,
    /// The damping ratio of the arm mode (the dominant mode in spring.force); None without one.
    pub arm_mode_damping_ratio: Option<f64>,
}

/// The b_m values of the sweep: [`SWEEP_POINTS`] evenly spaced over the plausible range.
pub fn sweep_values() -> Vec<f64> {
    let (lo, hi) = datasheet::MOTOR_FRICTION_RANGE_N_M_S_PER_RAD;
    (0..SWEEP_POINTS)
        .map(|k| lo + (hi - lo) * k as f64 / (SWEEP_POINTS - 1) as f64)
        .collect()
}

/// Simulates `robot-current-step` with `base` and each b_m of `values` and analyses it: τm
/// (the analysis's motor time constants), the arm's final velocity, the arm mode's ζ.
pub fn sweep(base: &Parameters, values: &[f64]) -> Result<Vec<FrictionPoint>, SimError> {
    let opts = AnalysisOptions {
        sensitivity: false,
        solver_comparison: false,
        bode_points: 0,
    };
    values
        .iter()
        .map(|&b_m| {
            let mut run = Run::new(Scenario::RobotCurrentStep);
            run.params = base.clone();
            run.params.set(K::MotorFriction, b_m)?;
            let res = run.simulate()?;
            let a = analysis::analyse_result(&run, &res, opts)?;
            let v = res
                .require(Signal::ArmVelocity)?
                .last()
                .copied()
                .ok_or_else(|| SimError::invalid_model("channel arm.velocity", "no samples"))?;
            Ok(FrictionPoint {
                b_m,
                tau_m_s: a.time_constants.mechanical_s,
                arm_final_velocity_m_per_s: v,
                arm_mode_damping_ratio: super::why::dominant(&a).map(|m| m.damping_ratio),
            })
        })
        .collect()
}

const TAU_RGB: Rgb = [90, 160, 230];
const SPEED_RGB: Rgb = [230, 140, 40];
const ZETA_RGB: Rgb = [60, 170, 90];

/// The sweep as a figure: each quantity's change from its value at the assumed b_m [%] against
/// b_m [µN·m·s/rad], the assumed value marked; the legend names the quantities' ranges.
pub fn sweep_figure(points: &[FrictionPoint], assumed_b_m: f64) -> Figure {
    let at = points
        .iter()
        .min_by(|a, b| (a.b_m - assumed_b_m).abs().total_cmp(&(b.b_m - assumed_b_m).abs()));
    let rel = |get: &dyn Fn(&FrictionPoint) -> Option<f64>| -> Vec<[f64; 2]> {
        let reference = at.and_then(get);
        points
            .iter()
            .filter_map(|p| match (get(p), reference) {
                (Some(v), Some(r)) if r != 0.0 => Some([p.b_m * 1e6, (v / r - 1.0) * 100.0]),
                _ => None,
            })
            .collect()
    };
    let span_of = |get: &dyn Fn(&FrictionPoint) -> Option<f64>, scale: f64| -> String {
        let vals: Vec<f64> = points.iter().filter_map(get).collect();
        match (vals.first(), vals.last()) {
            (Some(a), Some(b)) => format!("{}…{}", fmt_num(a * scale), fmt_num(b * scale)),
            _ => "—".into(),
        }
    };
    let tau = |p: &FrictionPoint| Some(p.tau_m_s);
    let speed = |p: &FrictionPoint| Some(p.arm_final_velocity_m_per_s);
    let zeta = |p: &FrictionPoint| p.arm_mode_damping_ratio;
    let (lo, hi) = datasheet::MOTOR_FRICTION_RANGE_N_M_S_PER_RAD;
    let mut series = vec![
        Series::new(&format!("τm ({} ms)", span_of(&tau, 1e3)), "%", rel(&tau), TAU_RGB),
        Series::new(
            &format!("Task 8 final arm speed ({} m/s)", span_of(&speed, 1.0)),
            "%",
            rel(&speed),
            SPEED_RGB,
        ),
        Series::new(&format!("ζ of the arm mode ({})", span_of(&zeta, 1.0)), "%", rel(&zeta), ZETA_RGB),
    ];
    let ys = series.iter().flat_map(|s| s.points.iter().map(|p| p[1]));
    let (y_lo, y_hi) = ys.fold((0.0_f64, 0.0_f64), |(a, b), y| (a.min(y), b.max(y)));
    series.push(Series {
        dash: Dash::DenseDashed,
        width: 1.0,
        ..Series::new(
            &format!("assumed b_m = {} N·m·s/rad", fmt_num(assumed_b_m)),
            "%",
            vec![[assumed_b_m * 1e6, y_lo], [assumed_b_m * 1e6, y_hi]],
            LIMIT_RGB,
        )
    });
    Figure {
        title: format!(
            "What the assumed b_m does: change from its value at b_m = {} N·m·s/rad across the plausible range {}…{} N·m·s/rad (robot-current-step)",
            fmt_num(assumed_b_m),
            fmt_num(lo),
            fmt_num(hi)
        ),
        x: Axis {
            scale: Scale::Linear,
            range: Some((lo * 1e6, hi * 1e6)),
            ..Axis::new("motor friction b_m", "µN·m·s/rad")
        },
        y: Axis::new("change from the assumed b_m", "%"),
        series,
        spans: Vec::new(),
        size: (800.0, 320.0),
    }
}

/// b_m from two points of a constant-current line, with its derivation.
#[derive(Clone, Debug, PartialEq)]
pub struct LineFriction {
    /// b_m [N·m·s/rad].
    pub b_m: f64,
    /// The computation with the typed numbers and units.
    pub derivation: String,
}

/// b_m = (T0 − T1)/ω(n) from the torque T0 at 0 rpm and T1 at n on one constant-current line of
/// the real data sheet's torque–speed diagram. Torques are typed in N·m (or with a prefix:
/// `218 mN·m`, `0,2 Nm`), the speed in rpm (`6000`, `6 krpm`) or rad/s (`628 rad/s`). The error
/// names the field and what is wrong.
pub fn from_line(t0_text: &str, t1_text: &str, n_text: &str) -> Result<LineFriction, String> {
    let t0 = read_value("torque T0 at 0 rpm", t0_text, "N·m")?;
    let t1 = read_value("torque T1 at speed n", t1_text, "N·m")?;
    let omega = match read_value("speed n", n_text, "rpm") {
        Ok(rpm) => rpm * RAD_PER_S_PER_RPM,
        Err(e) => read_value("speed n", n_text, "rad/s").map_err(|_| format!("{e} (or rad/s)"))?,
    };
    if omega <= 0.0 {
        return Err(format!(
            "speed n: '{}' must be above 0 rpm (b_m is the torque lost per rad/s of speed)",
            n_text.trim()
        ));
    }
    if t0 <= 0.0 {
        return Err(format!(
            "torque T0 at 0 rpm: '{}' must be above 0 N·m (the line's stall torque k_τ·i)",
            t0_text.trim()
        ));
    }
    if t1 > t0 {
        return Err(format!(
            "torque T1 at speed n: {} N·m is above T0 = {} N·m; on a constant-current line the torque falls with speed (friction takes b_m·ω), so T1 ≤ T0",
            fmt_num(t1),
            fmt_num(t0)
        ));
    }
    let b_m = (t0 - t1) / omega;
    let (lo, hi) = datasheet::MOTOR_FRICTION_RANGE_N_M_S_PER_RAD;
    let verdict = if (lo..=hi).contains(&b_m) {
        "inside measbot's assumed plausible range"
    } else {
        "outside measbot's assumed plausible range"
    };
    Ok(LineFriction {
        b_m,
        derivation: format!(
            "ω(n) = n·2π/60 = {} rad/s; b_m = (T0 − T1)/ω(n) = ({} N·m − {} N·m) / {} rad/s = {} N·m / {} rad/s = {} N·m·s/rad ({verdict} {}…{}; measbot assumes {})",
            fmt_num(omega),
            fmt_num(t0),
            fmt_num(t1),
            fmt_num(omega),
            fmt_num(t0 - t1),
            fmt_num(omega),
            fmt_num(b_m),
            fmt_num(lo),
            fmt_num(hi),
            fmt_num(Parameters::default().get(K::MotorFriction))
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn b_m_from_two_points_of_the_line_with_prefixed_units() {
        // independent: a line from 250 mN·m at 0 rpm down to 0.2 N·m at 3000 rpm:
        // 0.05 N·m / (3000·2π/60 = 314.159 rad/s) = 1.5915e-4 N·m·s/rad
        let f = from_line("250 mN·m", "0,2 Nm", "3 krpm").unwrap();
        assert!((f.b_m - 0.05 / (100.0 * std::f64::consts::PI)).abs() < 1e-12, "{}", f.b_m);
        assert!(
            f.derivation.contains("= 314.159") && f.derivation.contains("outside"),
            "{}",
            f.derivation
        );
        // the same speed in rad/s, a value inside the range: 0.0126 N·m at 420 rad/s = 3e-5
        let g = from_line("0.2184", "0.2058", "420 rad/s").unwrap();
        assert!((g.b_m - 3.0e-5).abs() < 1e-12 && g.derivation.contains("inside"), "{g:?}");
    }

    #[test]
    fn wrong_points_are_refused_by_name() {
        let e = from_line("0.2", "0.3", "6000").unwrap_err();
        assert!(e.starts_with("torque T1 at speed n") && e.contains("T1 ≤ T0"), "{e}");
        assert!(from_line("0.2", "0.1", "0 rpm").unwrap_err().starts_with("speed n"));
        assert!(from_line("0.2 kg", "0.1", "6000").unwrap_err().starts_with("torque T0 at 0 rpm"));
        assert!(from_line("0.2", "0.1", "fast").unwrap_err().contains("rad/s"));
    }
}
