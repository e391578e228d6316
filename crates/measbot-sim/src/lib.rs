//! # measbot-sim — the physics core of measbot
//!
//! A simulator of the measurement robot of the Linköping modelling lab: a DC servo motor
//! (M 586 0585) drives, through a toothed belt, a lead screw (B-8000) that lifts a 5.5 kg arm
//! through a 75 kN/m spring.
//!
//! * [`params`]: every constant, derived from the data sheets, with its source and derivation.
//! * [`quantity`]: the one reader of typed numbers (decimal comma, SI prefix, the field's unit).
//! * [`elements`]: the component library (inertia, damper, spring, ideal gear R2T, mass,
//!   constant force, resistor, inductor, EMF, sources; signal blocks and sensors).
//! * [`robot`]: the robot's components (motor, belt, screw, arm, sources) built from elements.
//! * [`compile`]: the equation compiler: Modelica equations, `extends`, connection sets, index reduction → a simulation.
//! * [`compose`]: the composer, which connects components through flanges and chooses states.
//! * [`solve`]: exact zero-order-hold and adaptive (diffsol) solvers.
//! * [`analysis`]: time constants, modes, step metrics, sensitivities, Bode, limit checks.
//! * [`scenario`]: the lab scenarios, runnable by name.
//! * [`signals`]: the names of the output channels, defined once.
//! * [`modelica`]: Modelica source text ⇄ syntax tree (the workbench's file format), constant evaluation.
//! * [`report`]: figures (SVG) and reports (HTML) a student hands in.
//! * [`lab`]: the lab guide as data: every step of both lab texts, numeric checks, the why from the simulator's numbers.
//! * [`workbench`]: a Modelica file edited as a diagram: components, connections, undo, check model.
//!
//! ```
//! use measbot_sim::scenario::{Run, Scenario};
//! let run = Run::new(Scenario::RobotCurrentStep);
//! let result = run.simulate().unwrap();
//! let x = result.channel("arm.position").unwrap();
//! assert_eq!(x.len(), result.times.len());
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analysis;
mod choice;
pub mod compile;
pub mod compose;
pub mod dual;
pub mod elements;
pub mod error;
pub mod lab;
pub mod modelica;
pub mod params;
pub mod quantity;
pub mod report;
pub mod robot;
pub mod scenario;
pub mod signals;
pub mod solve;
pub mod workbench;

pub use error::{InvalidConfig, SimError, SolveFailure, SolveStage};
