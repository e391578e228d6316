//! Every derived constant against the numbers the lab's data sheets give (Preparations 4, 6–8).

use measbot_sim::params::{catalogue, info_for, ParamKey as K, Parameters};

fn close(key: K, expected: f64, rel: f64) {
    let v = Parameters::default().get(key);
    assert!((v - expected).abs() <= rel * expected.abs(), "{key}: {v} vs {expected}");
}

#[test]
fn motor_constants_from_figure_a3() {
    close(K::MotorTorqueConstant, 0.056, 0.0);
    close(K::MotorResistance, 1.15, 0.0);
    close(K::MotorArmatureResistance, 0.8, 0.0);
    close(K::MotorInductance, 3.39e-3, 0.0);
    close(K::MotorInertia, 3.88e-5, 0.0);
    let b = Parameters::default().get(K::MotorFriction);
    assert!((1e-5..=6e-5).contains(&b), "friction estimate {b}");
    let info = info_for(K::MotorFriction);
    assert!(info.estimate && info.source.contains("ESTIMATE"));
    // the back-EMF constant is noted: 5.8 V/krpm = 0.0554 V·s/rad
    assert!(info_for(K::MotorTorqueConstant).derivation.contains("0.05539"));
}

#[test]
fn belt_constants_from_section_1_2_3() {
    close(K::BeltSmallDiscInertia, 4.2412e-7, 1e-4);
    close(K::BeltLargeDiscInertia, 1.62860e-4, 1e-5);
    close(K::BeltSmallDiscRadius, 0.010, 0.0);
    close(K::BeltLargeDiscRadius, 0.040, 0.0);
    close(K::BeltSmallDiscFriction, 2e-5, 0.0);
    close(K::BeltLargeDiscFriction, 5e-5, 0.0);
    close(K::BeltStiffness, 66_666.666_666, 1e-9);
    close(K::BeltDamping, 0.0, 0.0);
}

#[test]
fn screw_and_arm_constants() {
    close(K::ScrewInertia, 1.44616e-5, 1e-5);
    close(K::ScrewRatio, 247.3695, 1e-6);
    close(K::ArmSpringStiffness, 75e3, 0.0);
    close(K::ArmSpringDamping, 0.0, 0.0);
    close(K::ArmMass, 5.5, 0.0);
    close(K::ArmFriction, 25.0, 0.0);
    close(K::ArmGravity, 9.81, 0.0);
}

#[test]
fn inputs_and_limits() {
    close(K::InputCurrent, 3.9, 0.0);
    close(K::InputStepTime, 2.0, 0.0);
    close(K::LimitSpeed, 628.318_530_7, 1e-9);
    close(K::LimitPeakTorque, 1.05, 0.0);
    close(K::LimitContinuousTorque, 0.2, 0.0);
    close(K::LimitPulseCurrent, 18.7, 0.0);
    close(K::LimitContinuousCurrent, 3.9, 0.0);
    close(K::LimitVoltage, 60.0, 0.0);
    close(K::LimitBeltLoad, 200.0, 0.0);
    close(K::LimitArmTravel, 0.5, 0.0);
    close(K::TachoGradient, 14.0 / (1000.0 * std::f64::consts::PI / 30.0), 1e-12);
}

#[test]
fn catalogue_is_complete_and_consistent() {
    let c = catalogue();
    assert_eq!(c.len(), K::ALL.len());
    for (p, k) in c.iter().zip(K::ALL) {
        assert_eq!(p.key, k.as_str());
        assert_eq!(p.key.parse::<K>().unwrap(), *k);
        assert!(
            !p.unit.is_empty() && !p.source.is_empty() && !p.derivation.is_empty() && !p.meaning.is_empty(),
            "{}",
            p.key
        );
        assert!(p.check(p.value).is_ok(), "default of {} outside its own range", p.key);
    }
}

#[test]
fn bad_values_are_refused_and_the_old_value_stays() {
    let mut p = Parameters::default();
    for (k, v) in [
        ("arm.mass", "0"),
        ("arm.mass", "-1"),
        ("belt.stiffness", "-5"),
        ("motor.friction", "-1e-6"),
        ("arm.mass", "NaN"),
        ("arm.mass", "inf"),
    ] {
        let e = p.set_str(k, v).unwrap_err().to_string();
        assert!(e.contains(k) && e.contains("allowed"), "{e}");
    }
    assert!(p.set_str("arm.mass", "heavy").unwrap_err().to_string().contains("not a number"));
    assert!(p.set_str("arm.colour", "1").unwrap_err().to_string().contains("unknown"));
    assert_eq!(p, Parameters::default());
    p.set_str("arm.mass", "6.5").unwrap();
    assert_eq!(p.changed(), vec![(K::ArmMass, 6.5)]);
}

#[test]
fn numbers_are_read_as_people_type_them() {
    use measbot_sim::params::parse_number;
    for (text, v) in [
        ("2.5e5", 2.5e5),
        ("2,5e5", 2.5e5),
        ("300 000", 3e5),
        ("300\u{2009}000", 3e5),
        ("1'000", 1e3),
        ("7_500", 7.5e3),
        (" +0,125 ", 0.125),
        ("−3", -3.0),
    ] {
        assert_eq!(parse_number("k", text).unwrap(), v, "{text}");
    }
    for text in ["1.000,5", "1,000,000", "75,000", "-1,500", "abc", "", "2,5e"] {
        let e = parse_number("arm.mass", text).unwrap_err().to_string();
        assert!(e.contains("arm.mass") && e.contains("not a number"), "{text}: {e}");
    }
    let mut p = Parameters::default();
    p.set_str("arm.spring_stiffness", "2,5e5").unwrap();
    assert_eq!(p.get(K::ArmSpringStiffness), 2.5e5);
}
