//! The guide's steps in the lab's order: seed 000's Preparations 1–9 and Tasks 1–12 with seed
//! 001's preparations and exercises of Sessions 1–2 merged in where they ask the same thing
//! (one step naming both) and added where only 001 asks (bond graph, state choice, two
//! inductors, the nonlinear inductor, the nonlinear spring). Questions are in measbot's words.

use super::check::{NumericCheck, Tolerance};
use super::why::{self, Facts};
use super::{Figure, Setup, Step, Target, Why};
use crate::params::{fmt_num, info_for, ParamKey as K};
use crate::scenario::Scenario;
use crate::workbench::starters::BuildStep;

const fn setup(scenario: Scenario, settings: &'static [(&'static str, &'static str)], target: Target) -> Setup {
    Setup {
        scenario,
        settings,
        target,
    }
}

/// A check of a data-sheet constant: its value and derivation from the parameter catalogue.
fn constant(id: &'static str, quantity: &'static str, key: K, tolerance: f64) -> NumericCheck {
    let info = info_for(key);
    NumericCheck {
        id,
        quantity,
        unit: info.unit,
        expected: info.value,
        tolerance: Tolerance::Relative(tolerance),
        derivation: format!(
            "{} — {} (source: {}; parameter {})",
            info.symbol, info.derivation, info.source, info.key
        ),
    }
}

/// measbot's finished model of a build step behind its answer: `text` and the button that opens it.
fn measbots(text: &str, scenario: Scenario, settings: &'static [(&'static str, &'static str)], step: BuildStep) -> Why {
    Why {
        text: text.to_string(),
        show: Some(setup(scenario, settings, Target::Measbots(step))),
    }
}

fn why(texts: Vec<String>) -> Vec<Why> {
    texts.into_iter().map(|text| Why { text, show: None }).collect()
}

/// Every step, computed from `f`.
pub fn all(f: &Facts) -> Vec<Step> {
    let p = &f.params;
    let tc = &f.time_constants;
    let dom = why::dominant(&f.robot);
    let (f_n, zeta) = dom.map(|m| (m.frequency_hz, m.damping_ratio)).unwrap_or((f64::NAN, f64::NAN));
    let r = p.get(K::MotorResistance);
    let g = p.get(K::ArmGravity);
    let m = p.get(K::ArmMass);
    let n_s = p.get(K::ScrewRatio);
    let belt_ratio = p.get(K::BeltLargeDiscRadius) / p.get(K::BeltSmallDiscRadius);
    let i_step = p.get(K::InputCurrent);
    let b_small = p.get(K::MotorFriction) + p.get(K::BeltSmallDiscFriction);
    let b_large = p.get(K::BeltLargeDiscFriction);
    let b_a = p.get(K::ArmFriction);
    let w_tan = crate::robot::arm::TANGENT_PERIOD_M;
    vec![
        // ---------------- motor (000 §2.1, 001 Session 1) ----------------
        Step {
            id: "prep1",
            number: "Preparation 1",
            part: "Motor",
            title: "The motor in state-space form",
            question: "Write the DC motor (Figure 1.5) as ẋ = A·x + B·u with the current i and the speed ω as states and the terminal voltage u_m and the load torque T_load as inputs. Torque and back-EMF are linear (M = k_τ·i, U = k_u·ω), friction is viscous.",
            in_measbot: "Open the free-shaft motor; the analysis panel's \"State space (Preparation 1)\" shows A, B, C, D with names and units to compare with your matrices.",
            setup: setup(Scenario::MotorFreeShaft, &[], Target::Scenarios),
            checks: vec![NumericCheck {
                id: "prep1.a11",
                quantity: "A's first entry a₁₁ = −R/L",
                unit: "1/s",
                expected: -r / p.get(K::MotorInductance),
                tolerance: Tolerance::Relative(0.02),
                derivation: format!(
                    "∂(di/dt)/∂i = −R/L = −{} Ω / {} H = {:.2} 1/s (terminal resistance, armature inductance)",
                    fmt_num(r),
                    fmt_num(p.get(K::MotorInductance)),
                    -r / p.get(K::MotorInductance)
                ),
            }],
            why: why(vec![format!(
                "di/dt = (u_m − R·i − k_τ·ω)/L and dω/dt = (k_τ·i − b·ω − T_load)/J, so A = [[−R/L, −k_τ/L], [k_τ/J, −b/J]] = [[{:.1}, {:.2}], [{:.0}, {:.3}]] 1/s (in SI units), B = [[1/L, 0], [0, −1/J]].",
                -r / p.get(K::MotorInductance),
                -p.get(K::MotorTorqueConstant) / p.get(K::MotorInductance),
                p.get(K::MotorTorqueConstant) / p.get(K::MotorInertia),
                -p.get(K::MotorFriction) / p.get(K::MotorInertia)
            )]),
            figure: None,
        },
        Step {
            id: "s1prep1",
            number: "001 S1 Prep. 1",
            part: "Motor",
            title: "Bond graph, causality and states",
            question: "Draw the motor's bond graph with its two effort sources (the voltage and the load torque), mark the causality, say whether it is free of conflicts and which variables are suitable states.",
            in_measbot: "Open the bond graph of the free-shaft motor: storages in integral causality give the states; a conflict would be boxed in red.",
            setup: setup(Scenario::MotorFreeShaft, &[], Target::BondGraph),
            checks: vec![],
            why: why(vec![format!(
                "Both storages (the inductance's flux and the rotor's momentum) take integral causality: no conflict, and their energy variables i and ω are the states. measbot's composer keeps {} (the angle only integrates ω).",
                f.motor_states.join(", ")
            )]),
            figure: None,
        },
        Step {
            id: "prep2",
            number: "Preparation 2 · 001 S1 Prep. 2",
            part: "Motor",
            title: "The motor as a block diagram",
            question: "Build the state-space model of Preparation 1 from integrators, gains and sums (Simulink style).",
            in_measbot: "Build it in the workbench: the starter has the inputs u_m (the voltage step) and T_load, scopes on i and ω and the model parameters R, L, k, J, b; place the integrators, gains and sums from the palette (Blocks) and wire them. measbot's finished diagram is behind \"Show measbot's answer\".",
            setup: setup(Scenario::MotorBlockDiagram, &[], Target::Build(BuildStep::Prep2BlockDiagram)),
            checks: vec![],
            why: vec![measbots(
                "measbot's diagram: u_m → Σ → 1/L → ∫ = i → k_τ → Σ → 1/J → ∫ = ω, with R·i and k_τ·ω fed back into the first sum and b·ω and T_load into the second — Preparation 1's two equations.",
                Scenario::MotorBlockDiagram,
                &[],
                BuildStep::Prep2BlockDiagram,
            )],
            figure: None,
        },
        Step {
            id: "prep3",
            number: "Preparation 3 · 001 S1 Prep. 3",
            part: "Motor",
            title: "An object-oriented motor",
            question: "Which standard components does a component (Modelica-style) model of the motor need, and how are they connected?",
            in_measbot: "Open the free-shaft motor in the workbench: its diagram shows the components (source, resistor, inductor, EMF, inertia, damper, fixed, ground) and their connections.",
            setup: setup(Scenario::MotorFreeShaft, &[], Target::Workbench),
            checks: vec![],
            why: why(vec!["Modelica.Blocks.Sources.Step driving a SignalVoltage (or a VoltageStep), Resistor, Inductor, Ground, RotationalEMF, Inertia, and a Damper to a Fixed for the friction — the same list as Task 1's hint.".into()]),
            figure: None,
        },
        Step {
            id: "prep4",
            number: "Preparation 4 · 001 S1 Prep. 4",
            part: "Motor",
            title: "The motor's constants",
            question: "Find every numerical constant of the motor model in SI units: resistance, inductance, torque constant, rotor inertia and the viscous friction (from the slope of the constant-current line in the torque–speed diagram).",
            in_measbot: "Open the free-shaft motor: the parameter panel shows each constant with its source and derivation. Type your values below first.",
            setup: setup(Scenario::MotorFreeShaft, &[], Target::Scenarios),
            checks: vec![
                constant("prep4.resistance", "terminal resistance R_r + R_I", K::MotorResistance, 0.01),
                constant("prep4.inductance", "armature inductance l_I", K::MotorInductance, 0.01),
                constant("prep4.torque_constant", "torque constant k_τ", K::MotorTorqueConstant, 0.02),
                constant("prep4.inertia", "rotor inertia J_m", K::MotorInertia, 0.01),
                {
                    let info = info_for(K::MotorFriction);
                    let b_range = crate::params::datasheet::MOTOR_FRICTION_RANGE_N_M_S_PER_RAD;
                    NumericCheck {
                        id: "prep4.friction",
                        quantity: "viscous friction b_m",
                        unit: info.unit,
                        expected: info.value,
                        tolerance: Tolerance::Range(b_range.0, b_range.1),
                        derivation: format!("{} — {} (the diagram is not in the lab text, so any value in the assumed plausible range is accepted; a value computed from two points of the real diagram is shown below the figure)", info.symbol, info.derivation),
                    }
                },
            ],
            why: why(vec![
                format!(
                    "From Figure A.3's table: R = {} Ω (terminal resistance), l_I = {} H, k_τ = {} N·m/A, J_m = {} kg·m².",
                    fmt_num(r),
                    fmt_num(p.get(K::MotorInductance)),
                    fmt_num(p.get(K::MotorTorqueConstant)),
                    fmt_num(p.get(K::MotorInertia))
                ),
                format!("b_m = {} N·m·s/rad is not from the lab text: {}.", fmt_num(p.get(K::MotorFriction)), info_for(K::MotorFriction).derivation),
            ]),
            figure: Some(Figure::MotorFriction),
        },
        Step {
            id: "s1prep5",
            number: "001 S1 Prep. 5",
            part: "Motor",
            title: "Plan the nonlinear inductor",
            question: "Think through a model of the saturating coil Φ = k₁·atan(k₂·i), dΦ/dt = k₃·u, with k₁, k₂, k₃ as parameters. Which units should they have?",
            in_measbot: "Write your coil in the workbench: RobotLab.NonlinearInductor (extends OnePort) has k1, k2, k3 with their units and the flux Phi; write its two equations in the Text view. Ex5Motor runs it in the motor beside measbot's Measbot.SaturatingInductor, so the plot of myCoil.i and measbotCoil.i compares them; measbot's class is behind \"Show measbot's nonlinear inductor\".",
            setup: setup(Scenario::MotorNonlinearInductor, &[], Target::Build(BuildStep::Ex5NonlinearInductor)),
            checks: vec![],
            why: why(vec![format!(
                "Φ is a flux linkage, so k₁ is in Wb = V·s ({} {}); atan needs a pure number, so k₂ is in 1/A ({} {}); dΦ/dt = k₃·u makes k₃ a pure number ({}). The small-signal inductance is k₁·k₂/k₃ = {} mH, the linear coil's l_I.",
                fmt_num(p.get(K::InductorK1)),
                info_for(K::InductorK1).unit,
                fmt_num(p.get(K::InductorK2)),
                info_for(K::InductorK2).unit,
                fmt_num(p.get(K::InductorK3)),
                fmt_num(p.get(K::InductorK1) * p.get(K::InductorK2) / p.get(K::InductorK3) * 1e3)
            )]),
            figure: None,
        },
        Step {
            id: "task1",
            number: "Task 1 · 001 S1 Ex. 1",
            part: "Motor",
            title: "The time constants",
            question: "Simulate a voltage step with the shaft held (electrical time constant τe: the current's 63 % time) and with the shaft free and unloaded (mechanical τm: the speed's 63 % time). Compare with the data sheet's 2.95 ms and 10.2 ms. One agrees worse — why?",
            in_measbot: "Build your motor in the workbench (RobotLab.Task1Motor: the voltage step and the ground are placed; add Resistor, Inductor, RotationalEMF, Inertia, Damper and Fixed with the data-sheet values) and read the 63 % times off its plots; measbot's locked-rotor and free-shaft runs are in the Scenarios mode, its motor behind \"Show measbot's answer\".",
            setup: setup(Scenario::MotorLockedRotor, &[], Target::Build(BuildStep::Task1Motor)),
            checks: vec![
                NumericCheck {
                    id: "task1.tau_e",
                    quantity: "electrical time constant τe",
                    unit: "s",
                    expected: tc.electrical_s,
                    tolerance: Tolerance::Relative(0.03),
                    derivation: format!("simulated: the current's 63.2 % time after a voltage step with the shaft held = {:.4} ms; closed form L/R = {:.4} ms; data sheet {} ms", tc.electrical_s * 1e3, tc.electrical_closed_form_s * 1e3, fmt_num(tc.datasheet_electrical_s * 1e3)),
                },
                NumericCheck {
                    id: "task1.tau_m",
                    quantity: "mechanical time constant τm",
                    unit: "s",
                    expected: tc.mechanical_s,
                    tolerance: Tolerance::Relative(0.05),
                    derivation: format!("simulated: the speed's 63.2 % time after a voltage step, no load = {:.4} ms; first order J·R/(k_τ² + R·b) = {:.4} ms; the data sheet's {} ms matches J·R_I/k_τ² = {:.3} ms", tc.mechanical_s * 1e3, tc.mechanical_first_order_s * 1e3, fmt_num(tc.datasheet_mechanical_s * 1e3), tc.mechanical_datasheet_formula_s * 1e3),
                },
            ],
            why: {
                let mut w = why(vec![tc.explanation.clone()]);
                w.push(measbots("measbot's motor: the voltage step, R, L, the RotationalEMF, the rotor inertia and a damper to a Fixed, with the data-sheet values.", Scenario::MotorFreeShaft, &[], BuildStep::Task1Motor));
                w
            },
            figure: None,
        },
        Step {
            id: "task2",
            number: "Task 2 · 001 S1 Ex. 2",
            part: "Motor",
            title: "Block diagram against components",
            question: "Do the block-oriented model and the component model give the same time constants and responses? Why or why not?",
            in_measbot: "Open motor-block-diagram: both models run side by side; the analysis panel's \"Block diagram vs components (Task 2)\" gives the largest difference and why.",
            setup: setup(Scenario::MotorBlockDiagram, &[], Target::Lab),
            checks: vec![],
            why: why(vec!["They are the same equations, so the responses agree up to the solvers' tolerance; a difference comes from the block diagram's explicit solver and its tolerance (Simulink's default rtol 1e-3 makes it visible), or from a sign or a unit in a gain.".into()]),
            figure: None,
        },
        Step {
            id: "s1ex3",
            number: "001 S1 Ex. 3",
            part: "Motor",
            title: "Which states did the tool choose?",
            question: "Which variables did the Modelica tool pick as states? Compare with the bond graph's choice.",
            in_measbot: "Open the free-shaft motor; the analysis panel's \"Solver\" lists the composer's states with the reason for each.",
            setup: setup(Scenario::MotorFreeShaft, &[], Target::Scenarios),
            checks: vec![NumericCheck {
                id: "s1ex3.states",
                quantity: "number of states of the motor model",
                unit: "1",
                expected: f.motor_states.len() as f64,
                tolerance: Tolerance::Relative(0.0),
                derivation: format!("the composer's states: {}", f.motor_states.join(", ")),
            }],
            why: why(vec![format!("The composer keeps {}: the bond graph's i and ω, plus the shaft angle (a pure integrator the plots and the animation need).", f.motor_states.join(", "))]),
            figure: None,
        },
        Step {
            id: "s1ex4",
            number: "001 S1 Ex. 4",
            part: "Motor",
            title: "Two inductors in series",
            question: "Replace the inductance by two in series with the same total. Is the bond graph still free of conflicts? Can the model be simulated, and which states are chosen? Why?",
            in_measbot: "Open motor-two-inductors and its bond graph: the second inductor is in derivative causality (boxed in red); the composer merges the two.",
            setup: setup(Scenario::MotorTwoInductors, &[], Target::BondGraph),
            checks: vec![NumericCheck {
                id: "s1ex4.current_states",
                quantity: "number of current states with two inductors",
                unit: "1",
                expected: f.two_inductor_current_states as f64,
                tolerance: Tolerance::Relative(0.0),
                derivation: f.two_inductor_reason.clone(),
            }],
            why: why(vec![f.two_inductor_reason.clone()]),
            figure: None,
        },
        Step {
            id: "s1ex5",
            number: "001 S1 Ex. 5",
            part: "Motor",
            title: "The nonlinear inductor",
            question: "Use the saturating coil (k₁ = 3.39·10⁻³, k₂ = 1, k₃ = 1) in the motor and simulate different input voltages. How large must the input be before the nonlinearity shows?",
            in_measbot: "Open motor-nonlinear-inductor and raise input.voltage; the figure shows Φ(i) and L(i) with the run's current range. As a criterion, take the current at which L(i) is 10 % below k₁·k₂/k₃.",
            setup: setup(Scenario::MotorNonlinearInductor, &[], Target::Lab),
            checks: vec![NumericCheck {
                id: "s1ex5.voltage",
                quantity: "step voltage at which L(i) has fallen 10 % (current R-limited, u = R·i)",
                unit: "V",
                expected: r * f.inductor_ten_percent_current_a,
                tolerance: Tolerance::Relative(0.5),
                derivation: format!(
                    "L(i) = k₁k₂/(k₃·(1 + (k₂i)²)) is 10 % below k₁k₂/k₃ where (k₂i)² = 1/9: i = {:.4} A; with the current limited by R (shaft held, or early in the step) u = R·i = {} Ω · {:.4} A = {:.3} V. Judging by eye is rougher, hence ±50 %",
                    f.inductor_ten_percent_current_a,
                    fmt_num(r),
                    f.inductor_ten_percent_current_a,
                    r * f.inductor_ten_percent_current_a
                ),
            }],
            why: why(vec![format!(
                "The coil saturates on the scale 1/k₂ = {} A, while the motor draws amperes: at the continuous stall current {} A, L(i) is only {:.0} % of its small-signal value. So already a fraction of a volt makes the current's rise visibly faster than τe.",
                fmt_num(1.0 / p.get(K::InductorK2)),
                fmt_num(i_step),
                100.0 / (1.0 + (p.get(K::InductorK2) * i_step).powi(2))
            )]),
            figure: Some(Figure::InductorLaws),
        },
        Step {
            id: "task3",
            number: "Task 3 · 001 S1 Ex. 6",
            part: "Motor",
            title: "A reusable motor",
            question: "Make the motor a subsystem with flanges (and pins) so that the whole robot can reuse it.",
            in_measbot: "Open your Task 1 motor in the workbench, select R, L, the EMF, the rotor, the damper and the Fixed and use \"Make subsystem\" (name it Motor; tick the pins and the shaft flange): the Check panel says which data-sheet element is where. Your later steps (Tasks 4–7) reuse this Motor.",
            setup: setup(Scenario::MotorFreeShaft, &[], Target::Build(BuildStep::Task3Subsystem)),
            checks: vec![],
            why: vec![measbots(
                "measbot's Motor: pins p and n and the shaft flange_b as connectors; inside R, L, the RotationalEMF, the rotor J_m and its friction b_m to a Fixed; tested in Task1Motor on the voltage step.",
                Scenario::MotorFreeShaft,
                &[],
                BuildStep::Task3Subsystem,
            )],
            figure: None,
        },
        // ---------------- whole robot (000 §2.2, 001 Session 2) ----------------
        Step {
            id: "prep5",
            number: "Preparation 5 · 001 S2 Prep. 1",
            part: "Whole robot",
            title: "Ideal current source and inductance",
            question: "Why does an ideal current source together with an inductance cause trouble (section 1.2.1's \"Why?\")?",
            in_measbot: "Open the robot and try fidelity.inductance=linear with the ideal current source: measbot refuses it and says why.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Scenarios),
            checks: vec![],
            why: why(vec![format!(
                "The source fixes the inductor's current, so the inductor cannot choose it: u_L = L·di/dt is dictated, and a current step needs an infinite voltage (an impulse). In a bond graph the inductor gets derivative causality. measbot's composer: \"{}\"",
                f.current_source_refusal
            )]),
            figure: None,
        },
        Step {
            id: "prep6",
            number: "Preparation 6 · 001 S2 Prep. 2",
            part: "Whole robot",
            title: "The belt transmission's constants",
            question: "Find the belt's constants in SI units: the two discs' inertias (solid aluminium), the gear ratio of each disc to the belt, and the belt's stiffness from its elongation at maximum load.",
            in_measbot: "Open the robot; the parameter panel's \"Belt transmission\" shows each constant with its derivation.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Scenarios),
            checks: vec![
                constant("prep6.small_disc_inertia", "small disc inertia J_1", K::BeltSmallDiscInertia, 0.02),
                constant("prep6.large_disc_inertia", "large disc inertia J_2", K::BeltLargeDiscInertia, 0.02),
                NumericCheck {
                    id: "prep6.small_ratio",
                    quantity: "ratio of the small disc to the belt 1/r_1",
                    unit: "rad/m",
                    expected: 1.0 / p.get(K::BeltSmallDiscRadius),
                    tolerance: Tolerance::Relative(0.01),
                    derivation: info_for(K::BeltSmallDiscRadius).derivation.clone(),
                },
                NumericCheck {
                    id: "prep6.large_ratio",
                    quantity: "ratio of the large disc to the belt 1/r_2",
                    unit: "rad/m",
                    expected: 1.0 / p.get(K::BeltLargeDiscRadius),
                    tolerance: Tolerance::Relative(0.01),
                    derivation: info_for(K::BeltLargeDiscRadius).derivation.clone(),
                },
                constant("prep6.belt_stiffness", "belt stiffness k_b", K::BeltStiffness, 0.02),
            ],
            why: vec![],
            figure: None,
        },
        Step {
            id: "prep7",
            number: "Preparation 7 · 001 S2 Prep. 2",
            part: "Whole robot",
            title: "The screw transmission's constants",
            question: "Find the screw's constants in SI units: its ratio from the pitch of 1 revolution per inch, and the inertia of 1 m of B-8000 screw from Figure A.1 (given per inch, in ounce-inch units).",
            in_measbot: "Open the robot; the parameter panel's \"Screw B-8000\" shows the unit conversions.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Scenarios),
            checks: vec![
                constant("prep7.ratio", "screw ratio n_s", K::ScrewRatio, 0.01),
                constant("prep7.inertia", "screw inertia J_s (1 m)", K::ScrewInertia, 0.03),
            ],
            why: vec![],
            figure: None,
        },
        Step {
            id: "prep8",
            number: "Preparation 8 · 001 S2 Prep. 2",
            part: "Whole robot",
            title: "The arm's constants",
            question: "Find the arm's constants in SI units: the mass, the friction, the spring between screw and arm, and the weight the screw must carry.",
            in_measbot: "Open the robot; the parameter panel's \"Arm and spring\".",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Scenarios),
            checks: vec![
                constant("prep8.mass", "arm mass m", K::ArmMass, 0.01),
                constant("prep8.friction", "arm friction b_a", K::ArmFriction, 0.01),
                constant("prep8.spring", "spring stiffness k_a", K::ArmSpringStiffness, 0.01),
                NumericCheck {
                    id: "prep8.weight",
                    quantity: "the arm's weight m·g",
                    unit: "N",
                    expected: m * g,
                    tolerance: Tolerance::Relative(0.01),
                    derivation: format!("m·g = {} kg · {} m/s² = {:.3} N (ConstantForce −m·g on the arm)", fmt_num(m), fmt_num(g), m * g),
                },
            ],
            why: vec![],
            figure: None,
        },
        Step {
            id: "prep9",
            number: "Preparation 9 · 001 S2 Prep. 3",
            part: "Whole robot",
            title: "Plan the whole robot",
            question: "Plan the sub-models besides the motor and how they are assembled hierarchically into the whole robot, and in which order you extend the model (the hints: sub-models first, simple first, slow dynamics first).",
            in_measbot: "Open the plan in the workbench: your package RobotLab gets the subsystems Motor (your Task 3 motor, if you made it), Belt and ScrewArm with their flanges, and the top model Robot with the current source — connect them as figure 1.3 does; Tasks 4–7 fill them in.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Build(BuildStep::Prep9Plan)),
            checks: vec![],
            why: vec![measbots(
                "measbot's plan: current source → Motor (pins p, n; flange_b) → Belt (flange_a from the motor, flange_b to the screw) → ScrewArm (flange_a); each a model of its own, tested alone first.",
                Scenario::RobotCurrentStep,
                &[],
                BuildStep::Prep9Plan,
            )],
            figure: None,
        },
        Step {
            id: "task4",
            number: "Task 4",
            part: "Whole robot",
            title: "The motor on a current source",
            question: "Change the motor model to be driven by an ideal current source (and no inductance).",
            in_measbot: "Open your motor in the workbench: Task4Motor is a copy of your Task 1 test with your Motor; replace the voltage step by a StepCurrent and remove the inductor from Motor (the Check panel says what is left). measbot's free-shaft motor on the current source is fidelity.source=current, fidelity.inductance=none.",
            setup: setup(
                Scenario::MotorFreeShaft,
                &[("fidelity.source", "current"), ("fidelity.inductance", "none")],
                Target::Build(BuildStep::Task4CurrentSource),
            ),
            checks: vec![],
            why: vec![measbots(
                "measbot's motor on the current source: R, the RotationalEMF, J_m and b_m — no inductor (Preparation 5) — driven by a StepCurrent; the current is imposed, the circuit has no state.",
                Scenario::MotorFreeShaft,
                &[("fidelity.source", "current"), ("fidelity.inductance", "none")],
                BuildStep::Task4CurrentSource,
            )],
            figure: None,
        },
        Step {
            id: "task5",
            number: "Task 5",
            part: "Whole robot",
            title: "The belt transmission",
            question: "Model the belt transmission (two discs with friction, the belt as a spring between two rotation-to-translation gears).",
            in_measbot: "Build your Belt in the workbench (flange_a from the motor, flange_b to the screw): Inertia, Damper and Fixed per disc, an IdealGearR2T per disc to the belt, the belt as a translational Spring. The Check panel names what is missing or connected otherwise than figure 1.3.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Build(BuildStep::Task5Belt)),
            checks: vec![],
            why: vec![measbots(
                "measbot's belt: small disc J_1 (friction b_1) → IdealGearR2T 1/r_1 → belt spring k_b → IdealGearR2T 1/r_2 (flipped) → large disc J_2 (friction b_2).",
                Scenario::RobotCurrentStep,
                &[],
                BuildStep::Task5Belt,
            )],
            figure: None,
        },
        Step {
            id: "task6",
            number: "Task 6",
            part: "Whole robot",
            title: "The screw and the arm",
            question: "Model the screw and the arm (screw inertia, the screw as a rotation-to-translation gear, the spring, the arm's mass with friction and gravity).",
            in_measbot: "Build your ScrewArm in the workbench (flange_a from the belt): the screw's Inertia and IdealGearR2T, the spring to the arm's Mass, its Damper to a Fixed and the ConstantForce of its weight.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Build(BuildStep::Task6ScrewArm)),
            checks: vec![],
            why: vec![measbots(
                "measbot's screw and arm: screw J_s → IdealGearR2T n_s → spring k_a → arm m, with the arm's friction b_a to a Fixed and the ConstantForce −m·g on it.",
                Scenario::RobotCurrentStep,
                &[],
                BuildStep::Task6ScrewArm,
            )],
            figure: None,
        },
        Step {
            id: "task7",
            number: "Task 7 · 001 S2 Ex. 1",
            part: "Whole robot",
            title: "The whole robot",
            question: "Connect the sub-models into the whole robot.",
            in_measbot: "Open your Robot in the workbench: your Motor, Belt and ScrewArm with the current source; connect them as figure 1.3 does. The Check panel says which subsystem holds which data-sheet element; \"Compare with\" robot-current-step runs it against measbot's robot.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Build(BuildStep::Task7Robot)),
            checks: vec![],
            why: vec![measbots(
                "measbot's robot: the StepCurrent (3.9 A at 2 s) on Motor's pins, Motor.flange_b → Belt.flange_a, Belt.flange_b → ScrewArm.flange_a — figure 1.3's chain.",
                Scenario::RobotCurrentStep,
                &[],
                BuildStep::Task7Robot,
            )],
            figure: None,
        },
        Step {
            id: "task8",
            number: "Task 8",
            part: "Whole robot",
            title: "A current step of 3.9 A at t = 2 s",
            question: "Simulate a step in the current at t = 2 s of the continuous stall current. How does the arm behave?",
            in_measbot: "Open robot-current-step: the arm falls under gravity until the step, then oscillates on its spring while it accelerates to a constant speed.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Lab),
            checks: vec![
                NumericCheck {
                    id: "task8.arm_speed",
                    quantity: "the arm's final speed",
                    unit: "m/s",
                    expected: f.arm_final_velocity_m_per_s,
                    tolerance: Tolerance::Relative(0.03),
                    derivation: format!(
                        "arm.velocity at the end of the run: {:.4} m/s. By a power balance: k_τ·i·{}·n_s = ((b_m + b_1)·{}²·n_s² + b_2·n_s² + b_a)·v + m·g → v = {:.4} m/s",
                        f.arm_final_velocity_m_per_s,
                        fmt_num(belt_ratio),
                        fmt_num(belt_ratio),
                        (p.get(K::MotorTorqueConstant) * i_step * belt_ratio * n_s - m * g)
                            / (b_small * (belt_ratio * n_s).powi(2) + b_large * n_s * n_s + b_a)
                    ),
                },
                NumericCheck {
                    id: "task8.frequency",
                    quantity: "the arm's oscillation frequency",
                    unit: "Hz",
                    expected: f_n,
                    tolerance: Tolerance::Relative(0.03),
                    derivation: format!("the dominant mode's undamped natural frequency |λ|/2π = {f_n:.3} Hz (the peaks of spring.force give {})", f.robot.step_metrics.as_ref().and_then(|s| s.oscillation_frequency_hz).map(|x| format!("{x:.3} Hz")).unwrap_or_else(|| "—".into())),
                },
            ],
            why: why(vec![format!(
                "Before the step the arm falls (no holding current); after it the motor torque lifts the arm, which rings on its spring at about {f_n:.1} Hz while it speeds up to {:.2} m/s — past the screw's end and the motor's 6000 rpm: the model has no end stops or limits (Task 9).",
                f.arm_final_velocity_m_per_s
            )]),
            figure: None,
        },
        Step {
            id: "task9",
            number: "Task 9 · 001 S2 Ex. 2",
            part: "Whole robot",
            title: "Which simplifications?",
            question: "Which simplifications has the model made? (For example: all voltages are assumed within limits.)",
            in_measbot: "Open the robot; the line above the plots and the analysis panel's \"Limits\" show what the run crosses. Each item below says what measbot shows about it.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Scenarios),
            checks: vec![],
            why: why::task9(f),
            figure: None,
        },
        Step {
            id: "task10",
            number: "Task 10 · 001 S2 Ex. 3–4",
            part: "Whole robot",
            title: "Why simulations get slow",
            question: "A model with more dynamics simulates slower, sometimes much more than its size explains. What else explains it? Which dynamics should a model include first, the fast or the slow? Formulate the rule of thumb.",
            in_measbot: "Compare the solvers (the analysis panel's \"Solver\") and the four fidelity levels below: states, stiffness ratio, steps and right-hand-side evaluations.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::SolverComparison),
            checks: vec![NumericCheck {
                id: "task10.stiffness",
                quantity: "stiffness ratio max|λ|/min|λ| of the Task 7 robot",
                unit: "1",
                expected: f.stiffness_ratio,
                tolerance: Tolerance::Relative(0.05),
                derivation: format!(
                    "eigenvalues of the linear robot (the modes and the real pole of the analysis panel): fastest |λ| / slowest nonzero |λ| = {:.4e}",
                    f.stiffness_ratio
                ),
            }],
            why: vec![],
            figure: None,
        },
        Step {
            id: "task11",
            number: "Task 11 · 001 S2 Ex. 5a",
            part: "Whole robot",
            title: "The oscillation",
            question: "The real robot oscillates badly. Is it seen in the simulation? What causes it?",
            in_measbot: "Open robot-current-step and watch spring.force after the step; the analysis panel's \"Modes\" says what moves. Measure the frequency and the damping ratio (from two successive peaks: ζ ≈ δ/√(4π² + δ²) with δ = ln(A_k/A_k+1)).",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Lab),
            checks: vec![
                NumericCheck {
                    id: "task11.frequency",
                    quantity: "oscillation frequency f_n",
                    unit: "Hz",
                    expected: f_n,
                    tolerance: Tolerance::Relative(0.03),
                    derivation: format!("dominant mode: |λ|/2π = {f_n:.4} Hz"),
                },
                NumericCheck {
                    id: "task11.damping",
                    quantity: "damping ratio ζ",
                    unit: "1",
                    expected: zeta,
                    tolerance: Tolerance::Relative(0.2),
                    derivation: format!(
                        "dominant mode: ζ = −Re λ/|λ| = {zeta:.5}; from the simulated peaks (log decrement): {}. ±20 % allows for reading peaks off a plot",
                        f.robot.step_metrics.as_ref().and_then(|s| s.damping_ratio_from_decrement).map(|z| format!("{z:.5}")).unwrap_or_else(|| "—".into())
                    ),
                },
            ],
            why: why::task11(f),
            figure: None,
        },
        Step {
            id: "task12",
            number: "Task 12 · 001 S2 Ex. 5b",
            part: "Whole robot",
            title: "Reducing the oscillation",
            question: "Change parameters up and down: which ones reduce the oscillation? Why is it not suitable to make these changes on the real robot?",
            in_measbot: "Open the robot in the Scenarios mode: move the sliders; \"What reduces the oscillation?\" ranks the parameters; pin a baseline to compare. Your changed run's limits appear below.",
            setup: setup(Scenario::RobotCurrentStep, &[], Target::Scenarios),
            checks: vec![],
            why: why::task12(f, None),
            figure: None,
        },
        Step {
            id: "s2ex6a",
            number: "001 S2 Ex. 6a",
            part: "Whole robot",
            title: "Linear against nonlinear spring",
            question: "Draw the spring force against the deflection for the linear spring and for the tan law F = (0.0012·K/π)·tan(π/0.0012·(s − s0)) (K = 75 kN/m). What is alike, what differs?",
            in_measbot: "The figure draws both from measbot's own spring laws.",
            setup: setup(Scenario::RobotNonlinearSpring, &[], Target::Lab),
            checks: vec![NumericCheck {
                id: "s2ex6a.singularity",
                quantity: "deflection of the tan law's first singularity",
                unit: "m",
                expected: crate::robot::arm::TANGENT_PERIOD_M / 2.0,
                tolerance: Tolerance::Relative(0.01),
                derivation: format!(
                    "tan(π/{w}·δ) is singular where π/{w}·δ = ±π/2: δ = ±{} m = ±{} mm; the tan's period is {} mm, so it repeats at ±{} mm, …",
                    fmt_num(w_tan / 2.0),
                    fmt_num(w_tan / 2.0 * 1e3),
                    fmt_num(w_tan * 1e3),
                    fmt_num(1.5 * w_tan * 1e3),
                    w = fmt_num(w_tan)
                ),
            }],
            why: why(vec![format!(
                "Alike: both have the slope K = {} N/m at δ = 0 and are odd in δ. Different: the tan law stiffens without bound and is singular at δ = ±{half} mm (the tan's period is {} mm), so the deflection can never reach {half} mm whatever the force; the linear spring deflects in proportion.",
                fmt_num(p.get(K::ArmSpringStiffness)),
                fmt_num(w_tan * 1e3),
                half = fmt_num(w_tan / 2.0 * 1e3)
            )]),
            figure: Some(Figure::SpringLaws),
        },
        Step {
            id: "s2ex6b",
            number: "001 S2 Ex. 6b",
            part: "Whole robot",
            title: "The robot with the nonlinear spring",
            question: "How does the robot's behaviour change with the nonlinear spring?",
            in_measbot: "Open robot-nonlinear-spring; pin the linear robot first to compare. The static spring force at the end is the same; the deflection is not.",
            setup: setup(Scenario::RobotNonlinearSpring, &[], Target::Lab),
            checks: vec![
                NumericCheck {
                    id: "s2ex6b.linear_deflection",
                    quantity: "static spring deflection at the end force, linear spring",
                    unit: "m",
                    expected: f.linear_spring_deflection_m(),
                    tolerance: Tolerance::Relative(0.03),
                    derivation: format!("δ = F/K = {:.3} N / {} N/m = {:.4} mm (F: spring.force at the end of robot-current-step = m·g + b_a·v)", f.spring_final_force_n, fmt_num(p.get(K::ArmSpringStiffness)), f.linear_spring_deflection_m() * 1e3),
                },
                NumericCheck {
                    id: "s2ex6b.tan_deflection",
                    quantity: "static spring deflection at the end force, tan law",
                    unit: "m",
                    expected: f.tan_spring_deflection_m(),
                    tolerance: Tolerance::Relative(0.03),
                    derivation: format!("δ = (0.0012/π)·atan(F·π/(0.0012·K)) = {:.4} mm at F = {:.3} N", f.tan_spring_deflection_m() * 1e3, f.spring_final_force_n),
                },
            ],
            why: why(vec![format!(
                "Under the same end force {:.1} N the tan-law spring deflects {:.3} mm instead of {:.3} mm: near its singularity it is {:.0}× stiffer than K (dF/dδ = K/cos²(πδ/0.0012)), so the arm's oscillation is faster and smaller, and no longer sinusoidal; a large force drives it towards 0.6 mm, where the solver fails (try input.current = 100 A).",
                f.spring_final_force_n,
                f.tan_spring_deflection_m() * 1e3,
                f.linear_spring_deflection_m() * 1e3,
                1.0 / (std::f64::consts::PI * f.tan_spring_deflection_m() / crate::robot::arm::TANGENT_PERIOD_M).cos().powi(2)
            )]),
            figure: None,
        },
    ]
}
