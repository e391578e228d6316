//! Issue 7's CLI target: the whole `measbot-cli simulate` process (start, simulate, format and
//! write the CSV to a file, as `> run.csv` does) against SUNDIALS CVODE's solve alone on the same run — Task 8, 10 s at 1 ms, the
//! `task8` bench's model, BDF with rtol 1e-8. Medians of repeated runs; prints the ratio
//! (target ≤ 0.1). Timings are printed, never asserted.
//!
//!   cargo run --release -p measbot-cvode --example cli_vs_cvode -- target/release/measbot-cli

#[path = "../benches/support/cvode_task8.rs"]
mod cvode_task8;

use measbot_sim::scenario::{Run, Scenario};
use std::process::{Command, Stdio};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), String> {
    let cli = std::env::args().nth(1).unwrap_or_else(|| "target/release/measbot-cli".into());
    let run = Run::new(Scenario::RobotCurrentStep);
    let model = run.model().map_err(|e| e.to_string())?;
    let cvode_ms = median(
        (0..7)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(cvode_task8::cvode_with_stats(&model.system, &model.x0, 10.0, 1e-3));
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    );
    let args = [
        "simulate",
        "--scenario",
        "robot-current-step",
        "--t-end",
        "10",
        "--dt",
        "0.001",
        "--format",
        "csv",
    ];
    let csv = std::env::temp_dir().join(format!("measbot-cli-vs-cvode-{}.csv", std::process::id()));
    let mut cli_ms = Vec::new();
    for _ in 0..11 {
        let file = std::fs::File::create(&csv).map_err(|e| format!("{}: {e}", csv.display()))?;
        let t = Instant::now();
        let status = Command::new(&cli)
            .args(args)
            .stdout(Stdio::from(file))
            .status()
            .map_err(|e| format!("cannot run {cli}: {e}"))?;
        cli_ms.push(t.elapsed().as_secs_f64() * 1e3);
        if !status.success() {
            return Err(format!("{cli} failed: {status}"));
        }
    }
    let bytes = std::fs::metadata(&csv).map(|m| m.len()).unwrap_or(0);
    std::fs::remove_file(&csv).ok();
    let cli_ms = median(cli_ms);
    println!(
        "measbot-cli simulate (whole process, {bytes} bytes of CSV): median {cli_ms:.1} ms; CVODE BDF rtol 1e-8 solve alone: median {cvode_ms:.1} ms; ratio {:.3} (target ≤ 0.1)",
        cli_ms / cvode_ms
    );
    Ok(())
}
