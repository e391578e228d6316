//! Starting points a student can open and change: the motor of Preparation 1 drawn from
//! integrators, gains and sums (Task 2's block diagram), built through the same editing API
//! the diagram editor uses, with the motor's data-sheet values as the model's own parameters
//! (so `1/L` is visible in the gain, not a number that hides where it came from).
//!
//! The diagram is Preparation 1's state-space form in the lab's symbols:
//!
//! di/dt = (u_m − R·i − k_τ·ω)/L,   dω/dt = (k_τ·i − b·ω − T_load)/J,
//!
//! forward path left to right (u_m → Σ → 1/L → ∫ = i → k_τ → Σ → 1/J → ∫ = ω), the feedback
//! gains R, k_τ and b below it pointing back, T_load a constant, two scopes on i and ω.

use super::document::{Document, EditError};
use crate::modelica::msl;
use crate::params::{fmt_num, ParamKey as K, Parameters};

/// A block of a starting point: (name, class path, centre, mirrored, modifiers as text).
type Placed<'a> = (&'a str, &'a str, [f64; 2], bool, &'a [(&'a str, String)]);

/// Name of the Preparation 1 block model.
pub const PREPARATION1_MODEL: &str = "Preparation1Motor";

/// The block diagram of Preparation 1 with the motor parameters of `p` (R = `motor.resistance`,
/// L = `motor.inductance`, k_τ = `motor.torque_constant`, J = `motor.inertia`, b =
/// `motor.friction`) and the voltage step of the motor scenarios (`input.voltage` at 0.01 s).
/// T_load is a constant 0 N·m (Preparation 1's second input). `lock_shaft` sets 1/J's gain to
/// 0: Task 2's hint "by multiplying ω by zero the axle is fixed".
pub fn preparation1_motor(p: &Parameters, lock_shaft: bool) -> Result<Document, EditError> {
    let class = |path: &str| msl::lookup(path).ok_or_else(|| EditError::new(path, "not in the class table"));
    let mut d = Document::new("Lab", PREPARATION1_MODEL);
    for (name, key) in [
        ("R", K::MotorResistance),
        ("L", K::MotorInductance),
        ("k", K::MotorTorqueConstant),
        ("J", K::MotorInertia),
        ("b", K::MotorFriction),
    ] {
        d.add_model_parameter(name, p.get(key))?;
    }
    let blocks: [Placed; 14] = [
        (
            "um",
            "Modelica.Blocks.Sources.Step",
            [-100.0, 0.0],
            false,
            &[("height", fmt_num(p.get(K::InputVoltage))), ("startTime", "0.01".into())],
        ),
        (
            "uL",
            "Modelica.Blocks.Math.Add3",
            [-70.0, 0.0],
            false,
            &[("k2", "-1".into()), ("k3", "-1".into())],
        ),
        ("invL", "Modelica.Blocks.Math.Gain", [-40.0, 0.0], false, &[("k", "1/L".into())]),
        ("i", "Modelica.Blocks.Continuous.Integrator", [-10.0, 0.0], false, &[]),
        ("torque", "Modelica.Blocks.Math.Gain", [20.0, 0.0], false, &[("k", "k".into())]),
        (
            "net",
            "Modelica.Blocks.Math.Add3",
            [50.0, 0.0],
            false,
            &[("k2", "-1".into()), ("k3", "-1".into())],
        ),
        (
            "invJ",
            "Modelica.Blocks.Math.Gain",
            [80.0, 0.0],
            false,
            &[("k", if lock_shaft { "0".into() } else { "1/J".into() })],
        ),
        ("w", "Modelica.Blocks.Continuous.Integrator", [110.0, 0.0], false, &[]),
        ("Ri", "Modelica.Blocks.Math.Gain", [-40.0, -30.0], true, &[("k", "R".into())]),
        ("backEmf", "Modelica.Blocks.Math.Gain", [20.0, -60.0], true, &[("k", "k".into())]),
        ("friction", "Modelica.Blocks.Math.Gain", [80.0, -30.0], true, &[("k", "b".into())]),
        (
            "Tload",
            "Modelica.Blocks.Sources.Constant",
            [20.0, -90.0],
            false,
            &[("k", "0".into())],
        ),
        ("current", "Measbot.Scope", [10.0, 30.0], false, &[]),
        ("speed", "Measbot.Scope", [140.0, 30.0], false, &[]),
    ];
    for (name, path, at, mirrored, mods) in blocks {
        let placed = d.add(class(path)?, at);
        d.rename(&placed, name)?;
        if mirrored {
            d.flip(name)?;
        }
        for (param, text) in mods {
            d.set_param_text(name, param, text)?;
        }
    }
    for (a, b) in [
        ("um.y", "uL.u1"),
        ("Ri.y", "uL.u2"),
        ("backEmf.y", "uL.u3"),
        ("uL.y", "invL.u"),
        ("invL.y", "i.u"),
        ("i.y", "Ri.u"),
        ("i.y", "torque.u"),
        ("i.y", "current.u"),
        ("torque.y", "net.u1"),
        ("friction.y", "net.u2"),
        ("Tload.y", "net.u3"),
        ("net.y", "invJ.u"),
        ("invJ.y", "w.u"),
        ("w.y", "friction.u"),
        ("w.y", "backEmf.u"),
        ("w.y", "speed.u"),
    ] {
        d.connect(a, b)?;
    }
    d.set_experiment(0.1, 1e-4)?;
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modelica::SimSettings;

    #[test]
    fn the_preparation1_diagram_checks_clean_and_runs_the_motor() {
        let p = Parameters::default();
        let d = preparation1_motor(&p, false).expect("builds");
        let check = d.check();
        assert!(check.findings.is_empty(), "{:?}", check.findings);
        let model = check.model.expect("a model");
        let sim = model
            .simulate(&["i.y".into(), "w.y".into()], SimSettings::new(0.1, 1e-4))
            .expect("simulates");
        // the speed settles where k·i = b·ω: ω∞ = k·u/(R·b + k²)
        let (r, k, b, u) = (
            p.get(K::MotorResistance),
            p.get(K::MotorTorqueConstant),
            p.get(K::MotorFriction),
            p.get(K::InputVoltage),
        );
        let w_inf = k * u / (r * b + k * k);
        let w_end = *sim.channels[1].values.last().expect("samples");
        assert!((w_end - w_inf).abs() < 0.02 * w_inf, "{w_end} vs {w_inf}");
        // Preparation 1's A over x = (i, ω), from the same catalogue numbers
        let sys = model.compose().expect("composes");
        let (ki, kw) = (sys.state_index("i.y").expect("i"), sys.state_index("w.y").expect("ω"));
        let (a, _) = sys.jacobians(&vec![0.0; sys.n()], &sys.input(1.0));
        let (l, j) = (p.get(K::MotorInductance), p.get(K::MotorInertia));
        let expected = [[-r / l, -k / l], [k / j, -b / j]];
        for (row, &sr) in [ki, kw].iter().enumerate() {
            for (col, &sc) in [ki, kw].iter().enumerate() {
                let e = expected[row][col];
                assert!(
                    (a[(sr, sc)] - e).abs() <= 1e-12 * e.abs(),
                    "A[{row},{col}] = {} vs {e}",
                    a[(sr, sc)]
                );
            }
        }
        // Preparation 1's B over u = (u_m, T_load): the Step and Constant blocks are the inputs
        let ss = crate::analysis::StateSpace::of_imported(&model, &crate::analysis::Selection::default()).expect("state space");
        let names: Vec<&str> = ss.inputs.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["um", "Tload"]);
        let (si, sw) = (ss.state_index("i.y").expect("i"), ss.state_index("w.y").expect("ω"));
        let b_hand = [[1.0 / l, 0.0], [0.0, -1.0 / j]];
        for (&sr, hand) in [si, sw].iter().zip(&b_hand) {
            for (col, &e) in hand.iter().enumerate() {
                assert!(
                    (ss.b[(sr, col)] - e).abs() <= 1e-12 * e.abs(),
                    "B[{sr},{col}] = {} vs {e}",
                    ss.b[(sr, col)]
                );
            }
        }
        // Task 2's hint: 1/J = 0 holds the axle still
        let locked = preparation1_motor(&p, true).expect("builds").check().model.expect("a model");
        let sim = locked.simulate(&["w.y".into()], SimSettings::new(0.05, 1e-3)).expect("simulates");
        assert!(sim.channels[0].values.iter().all(|w| *w == 0.0));
        // the text opens again as the same diagram
        let again = Document::open(&d.text()).expect("reopens");
        assert_eq!(again.text(), d.text());
    }
}
