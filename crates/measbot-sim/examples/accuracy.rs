//! Measures the adaptive methods' error against the exact ZOH solution on the linear robot
//! (Task 8 over 10 s, 1 ms samples) for several tolerances.
use measbot_sim::scenario::{Run, Scenario};

fn main() {
    let exact = Run::new(Scenario::RobotCurrentStep).simulate().unwrap();
    for method in ["bdf", "esdirk34", "tr-bdf2", "tsit45"] {
        for rtol in ["1e-8", "1e-10", "1e-12"] {
            let mut run = Run::new(Scenario::RobotCurrentStep);
            run.set("solver.method", method).unwrap();
            run.set("solver.rtol", rtol).unwrap();
            run.set("solver.atol", &format!("{:e}", rtol.parse::<f64>().unwrap() * 1e-2))
                .unwrap();
            match run.simulate() {
                Ok(r) => {
                    let mut worst = 0.0f64;
                    let mut worst_ch = String::new();
                    for c in &exact.channels {
                        let got = r.channel(&c.name).unwrap();
                        let scale = c.values.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1e-300);
                        let e = c.values.iter().zip(got).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
                        if e > worst {
                            worst = e;
                            worst_ch = c.name.clone();
                        }
                    }
                    println!(
                        "{method:<9} rtol {rtol:<6} steps {:>8} rhs {:>8} {:>8.1} ms  max err/scale {worst:.2e} ({worst_ch})",
                        r.stats.steps, r.stats.rhs_evaluations, r.stats.wall_ms
                    );
                }
                Err(e) => println!("{method} {rtol}: {e}"),
            }
        }
    }
}
