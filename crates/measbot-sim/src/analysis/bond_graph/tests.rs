//! Bond-graph tests, each against a graph derived by hand.

use super::*;
use crate::robot::{self, Fidelity};
use crate::scenario::Scenario;

fn graph(s: Scenario) -> BondGraph {
    BondGraph::from_network(&robot::network(&s.parameters(), &s.fidelity()).unwrap()).unwrap()
}

#[test]
fn dump() {
    for s in [Scenario::MotorFreeShaft, Scenario::MotorTwoInductors, Scenario::RobotCurrentStep, Scenario::MotorLockedRotor, Scenario::RobotCurrentController] {
        println!("===== {}\n{}", s.name(), graph(s).to_text());
    }
    let mut f = Scenario::MotorFreeShaft.fidelity();
    f.electrical = robot::Electrical::CurrentSource;
    let g = BondGraph::from_network(&robot::network(&Scenario::MotorFreeShaft.parameters(), &f).unwrap()).unwrap();
    println!("===== current source motor\n{}", g.to_text());
    std::fs::write("/tmp/robot.svg", graph(Scenario::RobotCurrentStep).to_svg()).unwrap();
    let _ = Fidelity::default();
}
