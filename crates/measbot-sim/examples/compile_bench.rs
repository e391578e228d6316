//! The equation compiler on the robot (robot-current-step exported to Modelica, every class
//! compiled from measbot's MSL 4.0 text): text → compiled model, a re-simulation after a
//! parameter change (compile with the new value + 10 s at 1 ms), and the right-hand side's cost
//! against the composer's `System` of the same model (issue 19's speed targets: ≤ 20 ms,
//! ≤ 5 ms, within 2×). Medians over repeated runs.
//! `cargo run --release -p measbot-sim --example compile_bench`
use measbot_sim::compile::compile_source;
use measbot_sim::modelica::SimSettings;
use measbot_sim::scenario::{Run, Scenario};
use measbot_sim::solve::Dynamics;
use measbot_sim::workbench::Document;
use std::time::Instant;

fn median_ms(n: usize, f: &mut dyn FnMut()) -> f64 {
    let mut v: Vec<f64> = (0..n)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[n / 2]
}

/// The mean time of one right-hand-side evaluation of `d` [ns].
fn rhs_ns(d: &dyn Dynamics) -> f64 {
    let n = d.n();
    let x: Vec<f64> = (0..n).map(|k| 1e-3 * (k as f64 + 1.0)).collect();
    let u = d.input(3.0);
    let mut dx = vec![0.0; n];
    let reps = 200_000;
    let t = Instant::now();
    for k in 0..reps {
        let mut xk = x.clone();
        xk[k % n] += 1e-9;
        d.rhs(&xk, &u, &mut dx);
        std::hint::black_box(&dx);
    }
    t.elapsed().as_secs_f64() * 1e9 / reps as f64
}

fn main() {
    let run = Run::new(Scenario::RobotCurrentStep);
    let text = measbot_sim::modelica::export_run(&run).expect("exports");
    let compile = median_ms(21, &mut || {
        compile_source(&text, None, &[]).expect("compiles");
    });
    let compiled = compile_source(&text, None, &[]).expect("compiles");
    let mut k = 0;
    let resimulate = median_ms(21, &mut || {
        k += 1;
        let m = compile_source(&text, None, &[("arm.m".into(), 5.0 + 0.01 * k as f64)]).expect("compiles");
        let settings = SimSettings::new(10.0, 1e-3);
        m.simulate(&["arm.s".into()], 10.0, 1e-3, settings.method, settings.tolerances)
            .expect("simulates");
    });
    let doc = Document::from_run(&run).expect("opens");
    let system = doc.check().system.expect("composes");
    let (rhs_compiled, rhs_composed) = (rhs_ns(&compiled), rhs_ns(&system));
    println!(
        "robot-current-step written in Modelica ({} bytes), {} states compiled, {} composed:",
        text.len(),
        compiled.n(),
        system.n()
    );
    println!("  linear (exact ZOH path): {}", compiled.is_affine());
    println!("  compile (text → compiled model): median {compile:.2} ms (target ≤ 20 ms in the browser)");
    println!("  re-simulate after a parameter change (compile + 10 s at 1 ms): median {resimulate:.2} ms (target ≤ 5 ms)");
    println!(
        "  right-hand side: compiled {rhs_compiled:.0} ns, composed {rhs_composed:.0} ns per evaluation: ratio {:.2} (target ≤ 2)",
        rhs_compiled / rhs_composed
    );
}
