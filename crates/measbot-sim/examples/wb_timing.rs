//! Where a workbench update's time goes, on the exported robot: check (import + compose),
//! the variable list, the simulation and the poles. `cargo run --release -p measbot-sim --example wb_timing`
use measbot_sim::scenario::{Run, Scenario};
use measbot_sim::workbench::{self, Document};
use std::time::Instant;

fn main() {
    let doc = Document::from_run(&Run::new(Scenario::RobotCurrentStep)).expect("opens");
    let n = 50;
    let time = |label: &str, f: &mut dyn FnMut()| {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        println!("{label}: {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / n as f64);
    };
    let check = doc.check();
    let model = check.model.clone().expect("imports");
    time("check (import + compose)", &mut || {
        doc.check();
    });
    time("variables", &mut || {
        Document::variables(&model);
    });
    let outputs = vec![
        "arm.s".to_string(),
        "motor.w".to_string(),
        "tacho.u".to_string(),
        "source.i".to_string(),
    ];
    time("simulate + poles", &mut || {
        workbench::simulate(&model, &outputs, 10.0, 1e-3).expect("simulates");
    });
    time("model.simulate alone", &mut || {
        model
            .simulate(&outputs, measbot_sim::modelica::SimSettings::new(10.0, 1e-3))
            .expect("simulates");
    });
    time("components()", &mut || {
        doc.components();
    });
}
