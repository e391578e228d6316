//! The "why" of the lab's questions from the simulator's own numbers: the facts the checks
//! compare with ([`Facts`]), Task 9's simplifications with what measbot shows about each,
//! Task 10's cost per fidelity level and the rule they show, Task 11's cause with the current
//! source's and a voltage drive's ζ side by side, Task 12's ranking and why not on the real robot.

use super::{Setup, Target, Why};
use crate::analysis::{self, Analysis, AnalysisOptions, LimitCheck, Mode, SolverComparison, TimeConstants};
use crate::elements::{Inductor, SpringLaw};
use crate::error::SimError;
use crate::params::{datasheet, fmt_num, info_for, ParamKey as K, Parameters};
use crate::robot::arm::TANGENT_PERIOD_M;
use crate::scenario::{Run, Scenario};
use crate::signals::Signal;

/// The numbers the guide quotes, computed once from the lab's configurations.
#[derive(Clone, Debug)]
pub struct Facts {
    /// The data-sheet parameters.
    pub params: Parameters,
    /// Task 1: the motor's time constants (voltage step, linear inductance).
    pub time_constants: TimeConstants,
    /// Tasks 8–12: the analysis of `robot-current-step` with its defaults.
    pub robot: Analysis,
    /// Task 8: the arm's velocity at the end of `robot-current-step` [m/s].
    pub arm_final_velocity_m_per_s: f64,
    /// Task 8: the spring force at the end of `robot-current-step` [N].
    pub spring_final_force_n: f64,
    /// Task 11: the same robot driven by a voltage source through R and L (back-EMF active).
    pub voltage_drive: Analysis,
    /// Task 10: stiffness ratio max|λ|/min|λ| of the robot with the elastic belt.
    pub stiffness_ratio: f64,
    /// Preparation 5: what the composer says to an ideal current source with the inductance.
    pub current_source_refusal: String,
    /// Seed 001 S1 ex. 4: current states of the motor with two inductors in series.
    pub two_inductor_current_states: usize,
    /// Seed 001 S1 ex. 4: why (the composer's reason for the state it kept).
    pub two_inductor_reason: String,
    /// Seed 001 S1 ex. 3: the states the composer chooses for the motor alone, with units.
    pub motor_states: Vec<String>,
    /// Seed 001 S1 ex. 5: the current at which L(i) is 10 % below its small-signal value [A].
    pub inductor_ten_percent_current_a: f64,
}

/// Analysis options of the guide: modes and sensitivities, no Bode, no solver comparison.
const OPTIONS: AnalysisOptions = AnalysisOptions {
    sensitivity: true,
    solver_comparison: false,
    bode_points: 0,
};

fn analyse(run: &Run, sensitivity: bool) -> Result<(Analysis, crate::scenario::SimResult), SimError> {
    let res = run.simulate()?;
    let opts = AnalysisOptions { sensitivity, ..OPTIONS };
    Ok((analysis::analyse_result(run, &res, opts)?, res))
}

/// The dominant mode of an analysis.
pub fn dominant(a: &Analysis) -> Option<&Mode> {
    a.dominant_mode.and_then(|k| a.modes.get(k))
}

/// The share of a mode's kinetic energy in the arm (0…1).
pub fn arm_share(m: &Mode) -> f64 {
    m.shape.iter().filter(|e| e.body == "arm").map(|e| e.energy_share).sum()
}

/// The limit check with this key.
pub fn limit<'a>(a: &'a Analysis, key: &str) -> Option<&'a LimitCheck> {
    a.limits.iter().find(|l| l.key == key)
}

impl Facts {
    /// Simulates and analyses the lab's configurations.
    pub fn compute() -> Result<Facts, SimError> {
        let params = Parameters::default();
        let motor = Run::new(Scenario::MotorFreeShaft);
        let time_constants = analysis::time_constants::compute(&motor.params, &motor.fidelity)?;
        let run = Run::new(Scenario::RobotCurrentStep);
        let (robot, res) = analyse(&run, true)?;
        let last = |s: Signal| -> Result<f64, SimError> {
            res.require(s)?
                .last()
                .copied()
                .ok_or_else(|| SimError::invalid_model(format!("channel {s}"), "no samples"))
        };
        let arm_final_velocity_m_per_s = last(Signal::ArmVelocity)?;
        let spring_final_force_n = last(Signal::SpringForce)?;
        let mut vrun = run.clone();
        vrun.set("fidelity.source", "voltage")?;
        vrun.set("fidelity.inductance", "linear")?;
        let (voltage_drive, _) = analyse(&vrun, false)?;
        let model = run.model()?;
        let stiffness_ratio = crate::solve::stiffness(&model.system, &model.x0).ratio.unwrap_or(f64::NAN);
        let mut bad = run.clone();
        bad.set("fidelity.inductance", "linear")?;
        let current_source_refusal = match bad.model() {
            Err(e) => e.to_string(),
            Ok(_) => "the composer accepted the ideal current source with the inductance".into(),
        };
        let two = Run::new(Scenario::MotorTwoInductors).model()?;
        let currents: Vec<_> = two.system.states.iter().filter(|s| s.unit == "A").collect();
        let two_inductor_reason = currents.first().map(|s| s.reason.clone()).unwrap_or_default();
        let motor_model = motor.model()?;
        let motor_states = motor_model
            .system
            .states
            .iter()
            .map(|s| format!("{} [{}]", s.name, s.unit))
            .collect();
        let coil = Inductor::Nonlinear {
            name: "motor.L(i)".into(),
            k1: params.get(K::InductorK1),
            k2: params.get(K::InductorK2),
            k3: params.get(K::InductorK3),
        };
        // L(i) falls monotonically for i > 0: bisect L(i) = 0.9·L(0)
        let target = 0.9 * coil.inductance(0.0);
        let (mut lo, mut hi) = (0.0, 1.0);
        while coil.inductance(hi) > target && hi < 1e9 {
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if coil.inductance(mid) > target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(Facts {
            params,
            time_constants,
            robot,
            arm_final_velocity_m_per_s,
            spring_final_force_n,
            voltage_drive,
            stiffness_ratio,
            current_source_refusal,
            two_inductor_current_states: currents.len(),
            two_inductor_reason,
            motor_states,
            inductor_ten_percent_current_a: 0.5 * (lo + hi),
        })
    }

    /// The arm spring's static deflection under the Task 8 end force, linear law [m].
    pub fn linear_spring_deflection_m(&self) -> f64 {
        SpringLaw::Linear {
            stiffness: self.params.get(K::ArmSpringStiffness),
        }
        .deflection_for_force(self.spring_final_force_n)
    }

    /// The same with the tan law of seed 001 eq. (2) [m].
    pub fn tan_spring_deflection_m(&self) -> f64 {
        SpringLaw::Tangent {
            stiffness: self.params.get(K::ArmSpringStiffness),
            period_m: TANGENT_PERIOD_M,
        }
        .deflection_for_force(self.spring_final_force_n)
    }
}

fn setup(scenario: Scenario, settings: &'static [(&'static str, &'static str)], target: Target) -> Option<Setup> {
    Some(Setup {
        scenario,
        settings,
        target,
    })
}

fn limit_text(a: &Analysis, key: &str) -> String {
    match limit(a, key) {
        Some(l) => format!("{} — {} ({})", l.description, l.outcome_text(), l.status()),
        None => format!("(no limit check {key} in this run)"),
    }
}

/// Task 9: the simplifications of the Task 7–8 model, each with what measbot shows about it.
pub fn task9(f: &Facts) -> Vec<Why> {
    let p = &f.params;
    let a = &f.robot;
    let k_tau = p.get(K::MotorTorqueConstant);
    let k_emf = datasheet::back_emf_v_s_per_rad();
    let r = p.get(K::MotorResistance);
    let (backlash_lo_in, backlash_hi_in) = datasheet::SCREW_BACKLASH_IN;
    let in_mm = crate::params::imperial::INCH_M * 1e3;
    let backlash_mm = (backlash_lo_in * in_mm, backlash_hi_in * in_mm);
    let (t_ref, t_max) = (datasheet::WINDING_DATA_TEMPERATURE_C, datasheet::MAX_ARMATURE_TEMPERATURE_C);
    let r_hot = datasheet::copper_resistance_ohm(r, t_ref, t_max);
    let alpha_ref = (datasheet::copper_resistance_ohm(1.0, t_ref, t_ref + 1.0) - 1.0) * 100.0;
    let belt_mode = a
        .modes
        .iter()
        .find(|m| m.shape.iter().any(|e| e.body == "belt.large_disc" && e.energy_share > 0.5));
    vec![
        Why {
            text: format!(
                "An ideal current source: the current follows the reference whatever voltage that takes, so the controller's ±60 V never limits it. measbot: {}.",
                limit_text(a, "motor.voltage")
            ),
            show: setup(Scenario::RobotCurrentController, &[], Target::Scenarios),
        },
        Why {
            text: format!(
                "No inductance (Preparation 5): with it, the ideal current step would need an infinite voltage. The composer refuses the combination: \"{}\". The current controller with R and L shows what the inductance does.",
                f.current_source_refusal
            ),
            show: setup(Scenario::RobotCurrentController, &[], Target::Scenarios),
        },
        Why::text(format!(
            "No backlash in the screw: Figure A.1 gives {}–{} in. = {:.3}–{:.3} mm for the B-8000, which is {:.0}–{:.0} % of the spring's static deflection at the Task 8 load ({:.3} mm). measbot has no backlash element: the arm's position is exact through the screw.",
            fmt_num(backlash_lo_in),
            fmt_num(backlash_hi_in),
            backlash_mm.0,
            backlash_mm.1,
            backlash_mm.0 / (f.linear_spring_deflection_m() * 1e3) * 100.0,
            backlash_mm.1 / (f.linear_spring_deflection_m() * 1e3) * 100.0,
            f.linear_spring_deflection_m() * 1e3
        )),
        Why {
            text: format!(
                "No static friction and no end stops: friction is viscous only, and the arm may run off the 1 m screw. measbot: {}.",
                limit_text(a, "arm.position")
            ),
            show: setup(Scenario::RobotCurrentStep, &[], Target::Scenarios),
        },
        Why::text(format!(
            "The winding data hold at {} °C (Figure A.3, note 4) and the ambient is up to {} °C: copper's resistance rises {:.3} %/K there (MSL's alpha20Copper = {} 1/K at 20 °C, converted to {} °C), so at the armature's maximal {} °C R would be about {:.2} Ω instead of {} Ω. Under the ideal current source R changes nothing mechanical (it only sets the voltage u = R·i + k_τ·ω); with a voltage drive or the controller it does: change motor.resistance there.",
            fmt_num(t_ref),
            fmt_num(datasheet::AMBIENT_TEMPERATURE_C),
            alpha_ref,
            fmt_num(datasheet::ALPHA20_COPPER_PER_K),
            fmt_num(t_ref),
            fmt_num(t_max),
            r_hot,
            fmt_num(r)
        )),
        Why {
            text: format!(
                "A linear, lossless belt: a spring k_b = {:.0} N/m with no damping, so its mode{} barely decays. measbot: {}. Switch fidelity.belt=rigid to remove it, or give belt.damping a value.",
                p.get(K::BeltStiffness),
                belt_mode
                    .map(|m| format!(" at {:.1} Hz has ζ = {:.5} and", m.frequency_hz, m.damping_ratio))
                    .unwrap_or_default(),
                limit_text(a, "belt.force")
            ),
            show: setup(Scenario::RobotCurrentStep, &[("fidelity.belt", "rigid")], Target::Scenarios),
        },
        Why::text(format!(
            "One constant for torque and back-EMF: the ideal EMF needs k_τ = k_u; the data sheet gives k_τ = {} N·m/A and {} V/krpm = {:.5} V·s/rad, {:.1} % apart (both carry ±10 %).",
            fmt_num(k_tau),
            fmt_num(datasheet::BACK_EMF_V_PER_KRPM),
            k_emf,
            (k_tau - k_emf) / k_tau * 100.0
        )),
        Why {
            text: format!(
                "The motor's ratings are not in the model: {}; {}.",
                limit_text(a, "motor.speed"),
                limit_text(a, "motor.torque_continuous")
            ),
            show: setup(Scenario::RobotCurrentStep, &[], Target::Scenarios),
        },
        Why::text(format!(
            "The motor's viscous friction b_m = {} N·m·s/rad is read from the torque–speed diagram (an estimate, {}); every disc is a solid aluminium cylinder; the screw, the discs and the frame are rigid; motion is along one axis; gravity is constant.",
            fmt_num(p.get(K::MotorFriction)),
            if info_for(K::MotorFriction).estimate { "marked as such in the parameter panel" } else { "from the data sheet" }
        )),
        Why {
            text: "The tachometer is ideal: its 5 % ripple at 11 cycles per revolution is off by default (fidelity.tacho_ripple=on switches it on).".into(),
            show: setup(Scenario::RobotCurrentStep, &[("fidelity.tacho_ripple", "on")], Target::Scenarios),
        },
    ]
}

/// One fidelity level of the Task 10 comparison: the model and its cost with an implicit and an
/// explicit method.
#[derive(Clone, Debug)]
pub struct Level {
    /// What the level contains.
    pub name: String,
    /// The BDF row.
    pub implicit: SolverComparison,
    /// The Tsit45 row.
    pub explicit: SolverComparison,
    /// The simulated time both integrated [s].
    pub t_end_s: f64,
}

/// Task 10: the robot at four fidelity levels — everything rigid, the arm spring added, the belt
/// added (the Task 7 model), and the current controller with R and L — each solved by BDF and
/// Tsit45 at rtol 1e-6 ([`analysis::solver_comparison`]).
pub fn task10_levels() -> Result<Vec<Level>, SimError> {
    let pick = |rows: &[SolverComparison], belt: &str| -> Result<(SolverComparison, SolverComparison), SimError> {
        let find = |kind: &str| {
            rows.iter()
                .find(|r| r.configuration.starts_with(&format!("belt {belt}")) && r.configuration.contains(kind))
                .cloned()
                .ok_or_else(|| SimError::invalid_model("Task 10 comparison", format!("no row for belt {belt} ({kind})")))
        };
        Ok((find("implicit")?, find("explicit")?))
    };
    let mut rigid_arm = Run::new(Scenario::RobotCurrentStep);
    rigid_arm.set("fidelity.arm_coupling", "rigid")?;
    let step = Run::new(Scenario::RobotCurrentStep);
    let controller = Run::new(Scenario::RobotCurrentController);
    let a = analysis::solver_comparison(&rigid_arm)?;
    let b = analysis::solver_comparison(&step)?;
    let c = analysis::solver_comparison(&controller)?;
    let mut levels = Vec::new();
    for (name, rows, belt, t_end_s) in [
        ("1. all rigid (motor, belt, screw and arm one body)", &a, "rigid", rigid_arm.t_end),
        ("2. + the arm spring (belt rigid)", &b, "rigid", step.t_end),
        ("3. + the elastic belt (the Task 7 model)", &b, "elastic", step.t_end),
        ("4. + current controller with R and L", &c, "elastic", controller.t_end),
    ] {
        let (implicit, explicit) = pick(rows, belt)?;
        levels.push(Level {
            name: name.into(),
            implicit,
            explicit,
            t_end_s,
        });
    }
    Ok(levels)
}

/// Task 10's answer from the levels: states, stiffness ratio, steps and right-hand-side
/// evaluations per level, and the rule of thumb they show.
pub fn task10(levels: &[Level], f: &Facts) -> Vec<Why> {
    let mut out: Vec<Why> = levels
        .iter()
        .map(|l| {
            Why::text(format!(
                "{}: {} states, stiffness ratio {}, fastest |λ| = {:.0} 1/s; BDF {} steps / {} RHS, Tsit45 {} steps / {} RHS.",
                l.name,
                l.explicit.states,
                l.explicit.stiffness_text(),
                l.explicit.fastest_eigenvalue_per_s,
                l.implicit.solver.steps,
                l.implicit.solver.rhs_evaluations,
                l.explicit.solver.steps,
                l.explicit.solver.rhs_evaluations
            ))
        })
        .collect();
    if let (Some(two), Some(three)) = (levels.get(1), levels.get(2)) {
        let states = three.explicit.states as f64 / two.explicit.states as f64;
        let rhs = three.explicit.solver.rhs_evaluations as f64 / two.explicit.solver.rhs_evaluations.max(1) as f64;
        // the belt mode: the fastest oscillatory mode of the Task 7–8 robot (level 3's model)
        let belt_mode = f.robot.modes.iter().max_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        let arm_in_belt_mode = belt_mode.map(arm_share).unwrap_or(0.0);
        let (bdf, tsit) = (three.implicit.solver.steps, three.explicit.solver.steps);
        out.push(Why::text(format!(
            "Adding the belt multiplies the states by {states:.1} but the explicit solver's work by {rhs:.1}. {} the stiffness ratio is {}, and the implicit BDF, which no stability limit holds back, takes {bdf} steps against Tsit45's {tsit}{}",
            if bdf >= tsit { "It is not stability:" } else { "Stability may share in it:" },
            three.explicit.stiffness_text(),
            if bdf >= tsit {
                " — if stability set the explicit step, BDF would need far fewer."
            } else {
                " — fewer, so part of Tsit45's cost is its stability limit."
            }
        )));
        if let Some(m) = belt_mode {
            let periods = three.t_end_s * m.damped_frequency_hz;
            let rtol = three.explicit.solver.rtol.map(fmt_num).unwrap_or_else(|| "—".into());
            out.push(Why::text(format!(
                "It is accuracy: the belt adds a mode at {:.1} Hz with ζ = {:.5}, almost undamped, so it rings through the whole {} s run ({periods:.0} periods). To follow that oscillation to the relative tolerance {rtol}, Tsit45 takes {:.1} steps per belt period and BDF {:.1}. The cost of the belt is resolving its fast, barely damped mode accurately, even where it hardly moves the arm.",
                m.frequency_hz,
                m.damping_ratio,
                fmt_num(three.t_end_s),
                tsit as f64 / periods,
                bdf as f64 / periods
            )));
        }
        out.push(Why::text(format!(
            "The rule of thumb (001 S2 Ex. 4, and the hint \"slow dynamics first\"): include the slow dynamics first, the fast ones only when the question needs them. The arm on its spring (the {:.1} Hz mode) decides what the arm does; the belt adds a mode in which the arm has {:.1} % of the kinetic energy, and it costs the solver most. With it, the implicit BDF needs {} right-hand-side evaluations against Tsit45's {}, but each of its steps also factorises a Jacobian.",
            dominant(&f.robot).map(|m| m.frequency_hz).unwrap_or(f64::NAN),
            arm_in_belt_mode * 100.0,
            three.implicit.solver.rhs_evaluations,
            three.explicit.solver.rhs_evaluations
        )));
    }
    out
}

/// Task 11: the cause of the oscillation, and the ideal current source's ζ against a voltage
/// drive's.
pub fn task11(f: &Facts) -> Vec<Why> {
    let p = &f.params;
    let (k, r, b) = (p.get(K::MotorTorqueConstant), p.get(K::MotorResistance), p.get(K::MotorFriction));
    let mut out = Vec::new();
    if let Some(m) = dominant(&f.robot) {
        out.push(Why {
            text: format!(
                "Yes: after the step the spring force rings at {:.2} Hz and decays slowly (ζ = {:.4}, log decrement {}). The cause is the arm (m = {} kg) on its spring (k_a = {} N/m): {:.0} % of the mode's kinetic energy is in the arm (what moves: {}); √(k_a/m)/2π = {:.2} Hz alone is close. Only the arm's friction (b_a = {} N·s/m) damps it.",
                m.frequency_hz,
                m.damping_ratio,
                f.robot
                    .step_metrics
                    .as_ref()
                    .and_then(|s| s.logarithmic_decrement)
                    .map(|d| format!("{d:.3}"))
                    .unwrap_or_else(|| "—".into()),
                fmt_num(p.get(K::ArmMass)),
                fmt_num(p.get(K::ArmSpringStiffness)),
                arm_share(m) * 100.0,
                m.shape_text(),
                (p.get(K::ArmSpringStiffness) / p.get(K::ArmMass)).sqrt() / std::f64::consts::TAU,
                fmt_num(p.get(K::ArmFriction))
            ),
            show: Some(Setup {
                scenario: Scenario::RobotCurrentStep,
                settings: &[],
                target: Target::Lab,
            }),
        });
    }
    if let (Some(ci), Some(vd)) = (dominant(&f.robot), dominant(&f.voltage_drive)) {
        out.push(Why {
            text: format!(
                "The ideal current source removes the back-EMF damping: the torque k_τ·i no longer depends on the speed. Driven by a voltage through R, the back-EMF acts like a damper k_τ²/R = {:.2e} N·m·s/rad on the motor shaft, {:.0}× its friction b_m. Side by side: ζ = {:.4} with the current source, ζ = {:.4} with a voltage drive ({:.1}×). The real robot's current controller behaves like the current source while it is not saturated, hence the oscillation.",
                k * k / r,
                k * k / r / b,
                ci.damping_ratio,
                vd.damping_ratio,
                vd.damping_ratio / ci.damping_ratio
            ),
            show: Some(Setup {
                scenario: Scenario::RobotCurrentStep,
                settings: &[("fidelity.source", "voltage"), ("fidelity.inductance", "linear")],
                target: Target::Scenarios,
            }),
        });
    }
    out
}

/// The sensitivity ranking of a run's dominant mode in words (the `n` strongest).
fn ranking(a: &Analysis, n: usize) -> String {
    a.sensitivity
        .iter()
        .take(n)
        .map(|s| format!("{} ({}: Δζ = {:+.2e})", s.key, s.stated_change_text, s.d_damping_ratio_for_change))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Task 12: which parameters reduce the oscillation and why not on the real robot, from the
/// default run; `changed`: the student's current run and its analysis (its differences and the
/// limits it crosses).
pub fn task12(f: &Facts, changed: Option<(&Run, &Analysis)>) -> Vec<Why> {
    let p = &f.params;
    let v = f.arm_final_velocity_m_per_s;
    let b_a = p.get(K::ArmFriction);
    let k_a = p.get(K::ArmSpringStiffness);
    let mut out = vec![
        Why {
            text: format!(
                "What reduces it, strongest first (the bars of \"What reduces the oscillation?\", Δζ for the stated change): {}.",
                ranking(&f.robot, 5)
            ),
            show: Some(Setup {
                scenario: Scenario::RobotCurrentStep,
                settings: &[],
                target: Target::Scenarios,
            }),
        },
        Why::text(format!(
            "Why not on the real robot: the mass, the spring, the screw and the discs are hardware — changing {} means new parts. More friction damps, but it costs accuracy and power: at the Task 8 speed v = {:.2} m/s the arm friction takes b_a·v² = {:.0} W and pulls the arm b_a·v/k_a = {:.2} mm behind the nut through the spring; at a fixed speed doubling b_a doubles both (under the Task 8 current step the speed falls instead, so the power rises less and the lag more). A damper across the spring adds parts and heat. And a changed robot may cross limits the model ignores (below).",
            [K::ArmMass, K::ArmSpringStiffness, K::ArmFriction, K::ScrewRatio]
                .iter()
                .map(|k| k.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            v,
            b_a * v * v,
            b_a * v / k_a * 1e3
        )),
    ];
    match changed {
        Some((run, a)) if !run.differences().is_empty() => {
            let diff = run
                .differences()
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(", ");
            let crossed: Vec<String> = a
                .limits
                .iter()
                .filter(|l| l.exceeded)
                .map(|l| format!("{} — {} ({})", l.key, l.description, l.outcome_text()))
                .collect();
            let z = dominant(a)
                .map(|m| format!("ζ = {:.4} at {:.2} Hz", m.damping_ratio, m.frequency_hz))
                .unwrap_or_else(|| "no oscillatory mode".into());
            let z0 = dominant(&f.robot).map(|m| format!("{:.4}", m.damping_ratio)).unwrap_or_default();
            out.push(Why::text(format!(
                "Your changed run ({} with {diff}): {z} (defaults: ζ = {z0}). Limits it crosses: {}.",
                run.scenario.name(),
                if crossed.is_empty() {
                    "none".to_string()
                } else {
                    crossed.join("; ")
                }
            )));
        }
        _ => out.push(Why::text(
            "Change a parameter in the Scenarios mode (the sliders): the changed run's ζ and the limits it crosses appear here.".into(),
        )),
    }
    out
}
