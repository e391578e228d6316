//! "Use the data-sheet value": which of measbot's catalogue constants ([`crate::params`]) a
//! parameter of a library class can take, with its derivation.

use crate::elements::Domain;
use crate::modelica::msl::{ClassRole, MslClass};
use crate::params::{derived_info, info_for, Derived as D, ParamInfo, ParamKey as K};

/// The catalogue constants that fit parameter `param` of `class` (same quantity, same unit),
/// most likely first: `Resistor.R` → R_r + R_I and R_r; `Inertia.J` → the rotor, the two
/// discs and the screw; `IdealGearR2T.ratio` → the screw's n_s and the belt discs' 1/r₁, 1/r₂;
/// `ConstantForce.f_constant` → the arm's weight −m·g; … Empty when the lab's data sheets give
/// no such number.
pub fn suggestions(class: &MslClass, param: &str) -> Vec<&'static ParamInfo> {
    let derived: &[D] = match (class.role, param) {
        (ClassRole::IdealGearR2T, "ratio") => &[D::SmallDiscRatio, D::LargeDiscRatio],
        (ClassRole::ConstantForce(Domain::Translational), "f_constant") => &[D::ArmWeight],
        _ => &[],
    };
    let mut out = catalogue_suggestions(class, param);
    out.extend(derived.iter().map(|d| derived_info(*d)));
    out
}

/// The suggestions that are catalogue parameters themselves.
fn catalogue_suggestions(class: &MslClass, param: &str) -> Vec<&'static ParamInfo> {
    let keys: &[K] = match (class.role, param) {
        (ClassRole::Resistor, "R") => &[K::MotorResistance, K::MotorArmatureResistance],
        (ClassRole::Inductor, "L") => &[K::MotorInductance],
        (ClassRole::Emf, "k") => &[K::MotorTorqueConstant],
        (ClassRole::Inertia, "J") => &[K::MotorInertia, K::BeltSmallDiscInertia, K::BeltLargeDiscInertia, K::ScrewInertia],
        (ClassRole::Damper(Domain::Rotational), "d") => &[K::MotorFriction, K::BeltSmallDiscFriction, K::BeltLargeDiscFriction],
        (ClassRole::Damper(Domain::Translational), "d") | (ClassRole::SpringDamper(Domain::Translational), "d") => {
            &[K::ArmSpringDamping, K::BeltDamping, K::ArmFriction]
        }
        (ClassRole::Spring(Domain::Translational), "c")
        | (ClassRole::SpringDamper(Domain::Translational), "c")
        | (ClassRole::TanSpring, "c") => &[K::ArmSpringStiffness, K::BeltStiffness],
        (ClassRole::TanSpring, "d") => &[K::ArmSpringDamping],
        (ClassRole::IdealGearR2T, "ratio") => &[K::ScrewRatio],
        (ClassRole::Mass, "m") => &[K::ArmMass],
        (ClassRole::StepCurrent, "I") | (ClassRole::ConstantCurrent, "I") | (ClassRole::PiController, "I") => &[K::InputCurrent],
        (ClassRole::StepVoltage, "V") | (ClassRole::ConstantVoltage, "V") => &[K::InputVoltage],
        (ClassRole::StepVoltage | ClassRole::StepCurrent | ClassRole::PiController, "startTime") => &[K::InputStepTime],
        (ClassRole::PiController, "Kp") => &[K::ControllerKp],
        (ClassRole::PiController, "Ki") => &[K::ControllerKi],
        (ClassRole::PiController, "Umax") => &[K::ControllerVoltageLimit],
        (ClassRole::Tachometer, "k") => &[K::TachoGradient],
        (ClassRole::Tachometer, "r") => &[K::TachoRipple],
        (ClassRole::Tachometer, "n") => &[K::TachoRippleCycles],
        _ => &[],
    };
    keys.iter().map(|k| info_for(*k)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modelica::msl::CLASSES;

    /// Each suggestion's unit is the parameter's unit (MSL writes `Ohm`, `kg.m2`, `N.m.s/rad`;
    /// the catalogue `Ω`, `kg·m²`, `N·m·s/rad`).
    #[test]
    fn suggestions_have_the_parameters_unit() {
        let same = |msl: &str, cat: &str| {
            let norm = |s: &str| {
                s.replace("Ohm", "Ω")
                    .replace("m2", "m²")
                    .replace(['.', '·'], "")
                    .replace("1/rev", "1")
                    .replace(' ', "")
            };
            norm(msl) == norm(cat) || (msl == "1" && cat.is_empty()) || (msl == "1" && cat == "1")
        };
        let mut checked = 0;
        for c in CLASSES {
            for p in c.params {
                for s in suggestions(c, p.name) {
                    assert!(same(p.unit, s.unit), "{}.{} [{}] vs {} [{}]", c.path, p.name, p.unit, s.key, s.unit);
                    checked += 1;
                }
            }
        }
        assert!(checked > 20, "{checked}");
    }

    /// The lab's belt is two IdealGearR2Ts of ratio 1/r (section 1.2.3: Ø20 mm and Ø80 mm discs)
    /// and the arm hangs under gravity (5.5 kg, g = 9.81 m/s²).
    #[test]
    fn the_belt_gears_and_the_arms_weight_have_their_data_sheet_values() {
        let class = |p: &str| crate::modelica::msl::lookup(p).unwrap_or_else(|| panic!("{p}"));
        let gear = suggestions(class("Modelica.Mechanics.Translational.Components.IdealGearR2T"), "ratio");
        let ratios: Vec<(&str, f64)> = gear.iter().map(|s| (s.symbol, s.value)).collect();
        let n_s = 2.0 * std::f64::consts::PI / 0.0254;
        assert_eq!(ratios, [("n_s", n_s), ("1/r_1", 100.0), ("1/r_2", 25.0)]);
        let force = suggestions(class("Modelica.Mechanics.Translational.Sources.ConstantForce"), "f_constant");
        assert_eq!(force.len(), 1);
        assert_eq!((force[0].symbol, force[0].value, force[0].unit), ("−m·g", -53.955, "N"));
        assert!(
            force[0].derivation.contains("5.5 kg · 9.81 m/s² = -53.955 N"),
            "{}",
            force[0].derivation
        );
    }
}
