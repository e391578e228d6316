//! The robot's job (seed 000 chapter 1): "The robot arm is equipped with a sensor, which is
//! activated if it contacts an object. By moving the robot between two surfaces, the distance
//! between these can be computed."
//!
//! Two surfaces at x_1 < 0 < x_2 (arm positions, 0 = start, up positive), each a fixed frame
//! with an MSL 4.0 `ElastoGap` (c, d) to the arm flange — a stiff, damped contact that only
//! pushes. The speed loop ([`super::speed_loop`]) drives the motor at
//! ω_app = v_app·r_2·n_s/r_1 down towards x_1 until the contact sensor triggers (the arm
//! reaches x_1: the event g = x_arm − x_1 crosses 0, located by the solver), then up towards
//! x_2 until it triggers again (g = x_2 − x_arm), then stops (ω_ref = 0). Each phase is the same
//! network with its own speed reference; the solver restarts at each trigger
//! ([`crate::solve::integrate_switched`]).
//!
//! The lab does not say which angle the real robot reads; measbot takes the screw angle φ₂ (the
//! large disc) at the two triggers (reading the motor angle would add the belt's elongation):
//! d_meas = (φ₂,₂ − φ₂,₁)/n_s (lead 1 in/rev). The arm touches each surface exactly, but the
//! screw positions the nut, which leads the arm by the spring deflection δ = x_nut − x_arm, so
//! d_meas − d = δ₂ − δ₁. At a steady approach m·ẍ = 0 = F_s − b_a·ẋ − m·g gives
//! F_s = m·g ± b_a·v (up / down), δ = f⁻¹(F_s) — for the linear spring the error
//! 2·b_a·v/k_a; the arm oscillating on its spring at the triggers adds to it.

use super::{arm, compose_model, network_with_reference, Compliance, Fidelity, Model};
use crate::compose::{FlangeId, ProbeKind, System};
use crate::elements::{Domain, Fixed, Spring, SpringLaw, StepSignal};
use crate::error::SimError;
use crate::params::{fmt_num, ParamKey as K, Parameters};
use crate::signals::Signal;
use crate::solve::{EventHit, Switched};

/// The lower surface's contact (ElastoGap from its frame to the arm).
pub const LOWER: &str = "surface.lower.contact";
/// The upper surface's contact (ElastoGap from the arm to its frame).
pub const UPPER: &str = "surface.upper.contact";

/// One trigger of the contact sensor.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Trigger {
    /// `lower` or `upper`.
    pub surface: &'static str,
    /// Event time t_e [s].
    pub time_s: f64,
    /// Screw (large disc) angle φ₂ at t_e [rad]: what the robot reads.
    pub screw_angle_rad: f64,
    /// φ₂/n_s [m]: the nut position the robot infers.
    pub screw_position_m: f64,
    /// True arm position at t_e [m] (the surface's position, to the event's accuracy).
    pub arm_position_m: f64,
    /// Arm velocity at t_e [m/s].
    pub arm_velocity_m_per_s: f64,
    /// Spring deflection δ = x_nut − x_arm at t_e [m].
    pub spring_deflection_m: f64,
    /// Spring force at t_e [N].
    pub spring_force_n: f64,
}

/// The measurement of one run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DistanceMeasurement {
    /// x_1 [m].
    pub lower_surface_m: f64,
    /// x_2 [m].
    pub upper_surface_m: f64,
    /// x_2 − x_1 [m].
    pub true_distance_m: f64,
    /// v_app [m/s].
    pub approach_speed_m_per_s: f64,
    /// The triggers, in order (two when the run lasted long enough).
    pub triggers: Vec<Trigger>,
    /// (φ₂,₂ − φ₂,₁)/n_s [m], with both triggers.
    pub measured_distance_m: Option<f64>,
    /// measured − true [m].
    pub error_m: Option<f64>,
    /// δ₂ − δ₁ [m]: what the spring deflections at the triggers explain.
    pub deflection_difference_m: Option<f64>,
    /// The steady-approach error f⁻¹(m·g + b_a·v) − f⁻¹(m·g − b_a·v) [m] (2·b_a·v/k_a for the
    /// linear spring; 0 for a rigid arm).
    pub quasi_static_error_m: f64,
    /// In words.
    pub explanation: String,
}

/// Adds the two surfaces and their contact-force probes to a robot network.
pub fn add_surfaces(net: &mut crate::compose::Network, p: &Parameters) -> Result<(), SimError> {
    let (c, d) = (p.get(K::DistanceContactStiffness), p.get(K::DistanceContactDamping));
    let gap = |s_rel0| Spring {
        domain: Domain::Translational,
        law: SpringLaw::ElastoGap {
            stiffness: c,
            damping: d,
            s_rel0,
        },
        damping: 0.0,
    };
    let frame = Fixed {
        domain: Domain::Translational,
    };
    // lower: s_rel = s_arm − 0, contact when x_arm < x_1
    net.add("surface.lower", frame)?;
    net.add(LOWER, gap(p.get(K::DistanceLowerSurface)))?;
    net.connect("surface.lower.flange", &format!("{LOWER}.flange_a"))?;
    net.connect(&format!("{LOWER}.flange_b"), arm::FLANGE)?;
    // upper: s_rel = 0 − s_arm, contact when −x_arm < −x_2
    net.add("surface.upper", frame)?;
    net.add(UPPER, gap(-p.get(K::DistanceUpperSurface)))?;
    net.connect(arm::FLANGE, &format!("{UPPER}.flange_a"))?;
    net.connect(&format!("{UPPER}.flange_b"), "surface.upper.flange")?;
    // the lower contact pushes the arm (its flange b) up: F ≥ 0; the upper one pushes its
    // frame (flange b) up with F ≥ 0, the arm down with −F
    net.probe(Signal::LowerContactForce.name(), ProbeKind::Force(LOWER.into()))?;
    net.probe(Signal::UpperContactForce.name(), ProbeKind::Force(UPPER.into()))
}

/// The three phases: towards the lower surface, towards the upper one, stop.
struct Phases {
    systems: Vec<System>,
    arm: Vec<FlangeId>,
    phase: usize,
    lower: f64,
    upper: f64,
}

impl Switched for Phases {
    fn dynamics(&self) -> &dyn crate::solve::Dynamics {
        &self.systems[self.phase]
    }
    fn event(&self, x: &[f64]) -> Option<f64> {
        let s = self.systems[self.phase].flange_position(self.arm[self.phase], x)?;
        match self.phase {
            0 => Some(s - self.lower),
            1 => Some(self.upper - s),
            _ => None,
        }
    }
    fn switch(&mut self, _t: f64, _x: &mut [f64]) -> Result<(), SimError> {
        self.phase = (self.phase + 1).min(self.systems.len() - 1);
        Ok(())
    }
}

/// The motor speed [rad/s] that moves the rigid robot's arm at `v` [m/s]: ω = v·r_2·n_s/r_1.
pub fn motor_speed_for(p: &Parameters, v: f64) -> f64 {
    v * p.get(K::BeltLargeDiscRadius) * p.get(K::ScrewRatio) / p.get(K::BeltSmallDiscRadius)
}

/// The composed phases (each the robot with the surfaces and its own speed reference) and the
/// initial state (phase 1's).
fn phases(p: &Parameters, f: &Fidelity) -> Result<(Phases, Model), SimError> {
    let (lower, upper) = (p.get(K::DistanceLowerSurface), p.get(K::DistanceUpperSurface));
    if !(lower < 0.0 && upper > 0.0) {
        return Err(SimError::invalid_model(
            "distance.lower_surface, distance.upper_surface",
            format!(
                "the arm starts at 0 between the surfaces: need lower < 0 < upper (got {} m and {} m)",
                fmt_num(lower),
                fmt_num(upper)
            ),
        ));
    }
    if f.speed_loop != super::SpeedLoop::Pi || f.load != super::Load::Robot {
        return Err(SimError::invalid_model(
            "scenario robot-distance-measurement",
            format!(
                "the arm approaches the surfaces at a set speed: it needs the whole robot with the speed loop, not fidelity.load={} with fidelity.speed_loop={} (set fidelity.load=robot, fidelity.speed_loop=pi)",
                f.load.as_str(),
                f.speed_loop.as_str()
            ),
        ));
    }
    let w = motor_speed_for(p, p.get(K::DistanceApproachSpeed));
    let references = [
        StepSignal {
            before: 0.0,
            after: -w,
            time: p.get(K::InputStepTime),
        },
        StepSignal {
            before: w,
            after: w,
            time: 0.0,
        },
        StepSignal {
            before: 0.0,
            after: 0.0,
            time: 0.0,
        },
    ];
    let mut systems = Vec::new();
    let mut arms = Vec::new();
    let mut first = None;
    for reference in references {
        let mut net = network_with_reference(p, f, reference)?;
        add_surfaces(&mut net, p)?;
        let model = compose_model(&net, p, f)?;
        arms.push(model.system.flange(arm::FLANGE)?);
        systems.push(model.system.clone());
        first.get_or_insert(model);
    }
    let model = first.ok_or_else(|| SimError::invalid_model("distance measurement", "no phase"))?;
    Ok((
        Phases {
            systems,
            arm: arms,
            phase: 0,
            lower,
            upper,
        },
        model,
    ))
}

/// The horizon [s] a run needs to reach both triggers at a steady approach, with 1 s to spare:
/// t_step + (|x_1| + (x_2 − x_1))/v_app + 1.
pub fn time_needed(p: &Parameters) -> f64 {
    let (lower, upper) = (p.get(K::DistanceLowerSurface), p.get(K::DistanceUpperSurface));
    p.get(K::InputStepTime) + (lower.abs() + (upper - lower)) / p.get(K::DistanceApproachSpeed) + 1.0
}

/// The approach speeds of a sweep around `v` [m/s]: `n` log-spaced from v/4 to 4·v, within the
/// parameter's range.
pub fn sweep_speeds(v: f64, n: usize) -> Vec<f64> {
    let info = crate::params::info_for(K::DistanceApproachSpeed);
    let (lo, hi) = ((v / 4.0).max(info.min * 1.000_001), (4.0 * v).min(info.max));
    (0..n)
        .map(|k| {
            if n == 1 {
                v
            } else {
                lo * (hi / lo).powf(k as f64 / (n - 1) as f64)
            }
        })
        .collect()
}

/// One point of a sweep over the approach speed: `run` at v_app = `v`, its horizon lengthened to
/// [`time_needed`] when shorter (a slower approach takes longer to reach the surfaces).
pub fn at_approach_speed(run: &crate::scenario::Run, v: f64) -> Result<(crate::scenario::Run, DistanceMeasurement), SimError> {
    let mut r = run.clone();
    r.params.set(K::DistanceApproachSpeed, v)?;
    r.t_end = r.t_end.max(time_needed(&r.params));
    let (_, hits, systems, _) = integrate(&r)?;
    let m = measurement(&r, &hits, &systems)?;
    Ok((r, m))
}

/// Runs the measurement: the samples, the event hits, the phases' systems (for the outputs) and
/// phase 1's model.
pub(crate) fn integrate(run: &crate::scenario::Run) -> Result<(crate::solve::StateSamples, Vec<EventHit>, Vec<System>, Model), SimError> {
    let (mut phases, model) = phases(&run.params, &run.fidelity)?;
    crate::solve::check_horizon(run.t_end, run.dt)?;
    let (samples, hits) = crate::solve::integrate_switched(&mut phases, &model.x0, run.t_end, run.dt, run.method, run.tolerances())?;
    Ok((samples, hits, phases.systems, model))
}

/// The measurement from the triggers.
pub(crate) fn measurement(run: &crate::scenario::Run, hits: &[EventHit], systems: &[System]) -> Result<DistanceMeasurement, SimError> {
    let p = &run.params;
    let (lower, upper) = (p.get(K::DistanceLowerSurface), p.get(K::DistanceUpperSurface));
    let v = p.get(K::DistanceApproachSpeed);
    let n_s = p.get(K::ScrewRatio);
    let mut triggers = Vec::new();
    for (k, hit) in hits.iter().enumerate().take(2) {
        let sys = &systems[k];
        let mut out = vec![0.0; sys.probes.len()];
        sys.outputs(&hit.state, &sys.input(hit.time), &mut out);
        let get = |s: Signal| {
            sys.probes
                .iter()
                .position(|q| q.name == s.name())
                .map(|i| out[i])
                .ok_or_else(|| SimError::invalid_model(format!("channel {s}"), "the robot has no such output"))
        };
        let phi2 = get(Signal::LargeDiscAngle)?;
        triggers.push(Trigger {
            surface: if k == 0 { "lower" } else { "upper" },
            time_s: hit.time,
            screw_angle_rad: phi2,
            screw_position_m: phi2 / n_s,
            arm_position_m: get(Signal::ArmPosition)?,
            arm_velocity_m_per_s: get(Signal::ArmVelocity)?,
            spring_deflection_m: get(Signal::SpringDeflection)?,
            spring_force_n: get(Signal::SpringForce)?,
        });
    }
    // the steady approach: F_s = m·g ± b_a·v through the spring law
    let m_g = p.get(K::ArmMass) * p.get(K::ArmGravity);
    let b_v = p.get(K::ArmFriction) * v;
    let quasi_static_error_m = match run.fidelity.arm_coupling {
        Compliance::Rigid => 0.0,
        Compliance::Elastic => {
            let k = p.get(K::ArmSpringStiffness);
            let law = match run.fidelity.spring_law {
                super::SpringLawChoice::Linear => SpringLaw::Linear { stiffness: k },
                super::SpringLawChoice::Nonlinear => SpringLaw::Tangent {
                    stiffness: k,
                    period_m: arm::TANGENT_PERIOD_M,
                },
            };
            law.deflection_for_force(m_g + b_v) - law.deflection_for_force(m_g - b_v)
        }
    };
    let true_distance_m = upper - lower;
    let (measured, error, explained) = match triggers.as_slice() {
        [a, b] => {
            let measured = (b.screw_angle_rad - a.screw_angle_rad) / n_s;
            (
                Some(measured),
                Some(measured - true_distance_m),
                Some(b.spring_deflection_m - a.spring_deflection_m),
            )
        }
        _ => (None, None, None),
    };
    let mut explanation = match (measured, error, explained) {
        (Some(m), Some(e), Some(d)) => format!(
            "measured (φ₂,₂ − φ₂,₁)/n_s = {:.6} mm, true {:.6} mm: error {:+.3} µm. The sensor triggers when the arm touches each surface, but the screw angle gives the nut, which leads the arm by the spring deflection δ = x_nut − x_arm: δ₂ − δ₁ = {:+.3} µm. At a steady approach at v = {} m/s the spring carries m·g ± b_a·v = {} ± {} N, so δ₂ − δ₁ = {:+.3} µm; the remaining {:+.3} µm is the arm oscillating on its spring at the triggers (its transient after the start and after the reversal at the lower surface).",
            m * 1e3,
            true_distance_m * 1e3,
            e * 1e6,
            d * 1e6,
            fmt_num(v),
            fmt_num(m_g),
            fmt_num(b_v),
            quasi_static_error_m * 1e6,
            (d - quasi_static_error_m) * 1e6
        ),
        _ => format!(
            "the sensor triggered {} of 2 times within t-end = {} s: lengthen the run (t-end) or raise distance.approach_speed",
            triggers.len(),
            fmt_num(run.t_end)
        ),
    };
    // a surface within the arm's initial sag is touched before the approach begins: the first
    // trigger then measures the sag, not an approach (say so rather than call it steady)
    let approach_starts_s = p.get(K::InputStepTime);
    if let Some(first) = triggers.first().filter(|t| t.time_s < approach_starts_s) {
        explanation = format!(
            "warning: the {} surface was touched at t = {:.4} s, before the approach starts at input.step_time = {} s — the arm sagging under gravity from rest reached it; move distance.{}_surface further from the start. {explanation}",
            first.surface,
            first.time_s,
            fmt_num(approach_starts_s),
            first.surface
        );
    }
    Ok(DistanceMeasurement {
        lower_surface_m: lower,
        upper_surface_m: upper,
        true_distance_m,
        approach_speed_m_per_s: v,
        triggers,
        measured_distance_m: measured,
        error_m: error,
        deflection_difference_m: explained,
        quasi_static_error_m,
        explanation,
    })
}

#[cfg(test)]
mod tests {
    use crate::params::ParamKey as K;
    use crate::robot::Compliance;
    use crate::scenario::{Run, Scenario};

    fn run_with(v: f64, lower: f64, upper: f64, t_end: f64) -> Run {
        let mut run = Run::new(Scenario::RobotDistanceMeasurement);
        run.params.set(K::DistanceApproachSpeed, v).unwrap();
        run.params.set(K::DistanceLowerSurface, lower).unwrap();
        run.params.set(K::DistanceUpperSurface, upper).unwrap();
        run.t_end = t_end;
        run.dt = 1e-3;
        run
    }

    /// Rigid arm: the screw positions the arm itself, so φ₂/n_s at a trigger is the surface's
    /// position and the error is 0 at any approach speed (to the event's accuracy); the arm is at
    /// the surface at each trigger.
    #[test]
    fn rigid_arm_measures_the_true_distance() {
        for v in [0.005, 0.02, 0.1] {
            let mut run = run_with(v, -0.02, 0.03, 0.1 + 0.07 / v + 1.0);
            run.fidelity.arm_coupling = Compliance::Rigid;
            let res = run.simulate().unwrap();
            let d = res.distance.unwrap();
            assert_eq!(d.triggers.len(), 2, "v = {v}: {}", d.explanation);
            assert_eq!(d.quasi_static_error_m, 0.0);
            assert!(d.error_m.unwrap().abs() < 1e-10, "v = {v}: error {} m", d.error_m.unwrap());
            assert!((d.triggers[0].arm_position_m + 0.02).abs() < 1e-12);
            assert!((d.triggers[1].arm_position_m - 0.03).abs() < 1e-12);
        }
    }

    /// Elastic arm, slow approach after the start transient has died out: the nut leads the arm
    /// by δ = f⁻¹(F_s)/… with F_s = m·g − b_a·v on the way down and m·g + b_a·v on the way up
    /// (m·ẍ = 0 = F_s − b_a·ẋ − m·g), so the error is 2·b_a·v/k_a (derived here from the
    /// parameters, not taken from the measurement's own field), growing linearly with v; and it
    /// is exactly the deflection difference at the triggers (the arm is at the surfaces there).
    #[test]
    fn elastic_arm_error_is_the_spring_deflection_at_contact() {
        for v in [0.0025, 0.005] {
            let run = run_with(v, -0.02, 0.005, 0.1 + 0.045 / v + 0.5);
            let p = &run.params;
            let expected = 2.0 * p.get(K::ArmFriction) * v / p.get(K::ArmSpringStiffness);
            let d = run.simulate().unwrap().distance.unwrap();
            let e = d.error_m.unwrap_or_else(|| panic!("{}", d.explanation));
            assert!(
                (e - expected).abs() < 1e-3 * expected,
                "v = {v}: error {e} m vs 2·b_a·v/k_a = {expected} m"
            );
            assert!((e - d.deflection_difference_m.unwrap()).abs() < 1e-12, "error = δ₂ − δ₁");
            assert!((d.quasi_static_error_m - expected).abs() < 1e-15);
            // each trigger's spring force is the steady m·g ∓ b_a·v
            let m_g = p.get(K::ArmMass) * p.get(K::ArmGravity);
            let b_v = p.get(K::ArmFriction) * v;
            assert!((d.triggers[0].spring_force_n - (m_g - b_v)).abs() < 1e-3 * b_v);
            assert!((d.triggers[1].spring_force_n - (m_g + b_v)).abs() < 1e-3 * b_v);
        }
    }

    /// The triggers are located on the solver's steps, not on the output grid: other sample
    /// steps give the same event times and the same measured distance.
    #[test]
    fn event_location_does_not_depend_on_the_output_step() {
        let mut out = Vec::new();
        for dt in [2e-4, 1.3e-3, 0.05] {
            let mut run = Run::new(Scenario::RobotDistanceMeasurement);
            run.dt = dt;
            let d = run.simulate().unwrap().distance.unwrap();
            out.push((d.triggers[0].time_s, d.triggers[1].time_s, d.measured_distance_m.unwrap()));
        }
        for o in &out[1..] {
            assert!((o.0 - out[0].0).abs() < 1e-12 && (o.1 - out[0].1).abs() < 1e-12, "{out:?}");
            assert!((o.2 - out[0].2).abs() < 1e-12, "{out:?}");
        }
        // the trigger does not fall on a grid point of the coarsest grid
        assert!((out[0].0 / 0.05 - (out[0].0 / 0.05).round()).abs() > 1e-3);
    }

    /// Started from rest (`fidelity.start=rest`, not the scenario's equilibrium), a lower surface
    /// within the arm's drop under gravity (m·g/k_a ≈ 0.72 mm, plus the drop's overshoot) is
    /// touched before the approach starts: the explanation warns and
    /// names the parameter instead of calling it a steady approach.
    #[test]
    fn a_surface_within_the_initial_sag_is_flagged() {
        let mut run = run_with(0.02, -0.0005, 0.03, 4.0);
        run.fidelity.start = crate::robot::Start::Rest;
        let d = run.simulate().unwrap().distance.unwrap();
        let first = &d.triggers[0];
        assert!(
            first.time_s < run.params.get(K::InputStepTime),
            "first trigger at {} s",
            first.time_s
        );
        assert!(
            d.explanation.starts_with("warning:") && d.explanation.contains("distance.lower_surface"),
            "{}",
            d.explanation
        );
        // the default surfaces are reached during the approach: no warning
        let d = Run::new(Scenario::RobotDistanceMeasurement).simulate().unwrap().distance.unwrap();
        assert!(!d.explanation.contains("warning"), "{}", d.explanation);
    }

    /// Surfaces that do not bracket the start are refused with a message naming them.
    #[test]
    fn surfaces_must_bracket_the_start() {
        let mut run = Run::new(Scenario::RobotDistanceMeasurement);
        run.params.set(K::DistanceLowerSurface, 0.0).unwrap();
        let e = run.simulate().unwrap_err().to_string();
        assert!(e.contains("distance.lower_surface") && e.contains("lower < 0 < upper"), "{e}");
    }
}
