//! Issue 7's CLI target: the whole `measbot-cli simulate` process (start, simulate, format and
//! write the CSV to a file, as `> run.csv` does) against SUNDIALS CVODE's solve alone on the same run — Task 8, 10 s at 1 ms, the
//! `task8` bench's model, BDF with rtol 1e-8. Medians of repeated runs; prints the ratio
//! (target ≤ 0.1). Timings are printed, never asserted. Beside the wall-clock ratio, on Linux, the
//! same ratio in CPU time (the CLI processes' user + system time, CVODE's thread time): on a
//! machine shared with other work the wall clock counts the waits for a core, the CPU time not.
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

/// CPU time this thread has run [ms] (`/proc/thread-self/schedstat`, nanoseconds), on Linux.
fn thread_cpu_ms() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(s.split_whitespace().next()?.parse::<f64>().ok()? * 1e-6)
}

/// User + system CPU time of this process's finished children [ms] (`/proc/self/stat` fields
/// cutime and cstime, in clock ticks of 10 ms: precise over the sum of many runs), on Linux.
fn children_cpu_ms() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    // the fields after the command name in parentheses; cutime and cstime are fields 16 and 17
    let rest = s.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(13)?.parse::<f64>().ok()? + f.get(14)?.parse::<f64>().ok()?;
    Some(ticks * 10.0)
}

fn main() -> Result<(), String> {
    let cli = std::env::args().nth(1).unwrap_or_else(|| "target/release/measbot-cli".into());
    let run = Run::new(Scenario::RobotCurrentStep);
    let model = run.model().map_err(|e| e.to_string())?;
    let mut cvode_cpu = Vec::new();
    let cvode_ms = median(
        (0..7)
            .map(|_| {
                let c = thread_cpu_ms();
                let t = Instant::now();
                std::hint::black_box(cvode_task8::cvode_with_stats(&model.system, &model.x0, 10.0, 1e-3));
                if let (Some(a), Some(b)) = (c, thread_cpu_ms()) {
                    cvode_cpu.push(b - a);
                }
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
    let runs = 11;
    let children_before = children_cpu_ms();
    for _ in 0..runs {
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
    let cli_cpu = match (children_before, children_cpu_ms()) {
        (Some(a), Some(b)) => Some((b - a) / runs as f64),
        _ => None,
    };
    let bytes = std::fs::metadata(&csv).map(|m| m.len()).unwrap_or(0);
    std::fs::remove_file(&csv).ok();
    let cli_ms = median(cli_ms);
    println!(
        "measbot-cli simulate (whole process, {bytes} bytes of CSV): median {cli_ms:.1} ms; CVODE BDF rtol 1e-8 solve alone: median {cvode_ms:.1} ms; ratio {:.3} (target ≤ 0.1)",
        cli_ms / cvode_ms
    );
    if let (Some(cli), false) = (cli_cpu, cvode_cpu.is_empty()) {
        let cvode = median(cvode_cpu);
        println!(
            "CPU time: measbot-cli simulate mean {cli:.1} ms per process (user + system), CVODE solve median {cvode:.1} ms; ratio {:.3}",
            cli / cvode
        );
    }
    Ok(())
}
