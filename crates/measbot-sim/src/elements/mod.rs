//! The component library: one type per physical element, in the lab's symbols, mirroring the
//! Modelica Standard Library blocks the lab names (Inertia, Damper, Spring, IdealGearR2T, Mass,
//! ConstantForce, Resistor, Inductor, RotationalEMF, VoltageStep / current source).
//!
//! Mechanical elements connect through flanges ([`FlangeId`]); the [`crate::compose`] module
//! turns a set of elements into a state-space system.

pub mod electrical;
pub mod mechanical;

pub use electrical::{Circuit, Emf, Inductor, Resistor, Source, StepSignal};
pub use mechanical::{ConstantForce, Damper, Domain, FlangeId, IdealGearR2T, Inertia, Spring, SpringLaw};
