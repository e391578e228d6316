//! `measbot-cli`: the measurement-robot simulator without a window.
//!
//! ```text
//! measbot-cli params    [--format text|json]
//! measbot-cli scenarios
//! measbot-cli simulate  --scenario NAME [--set KEY=VALUE]... [--t-end S] [--dt S] [--format csv|json] [--out FILE]
//! measbot-cli analyse   --scenario NAME [--set KEY=VALUE]... [--format text|json]
//! measbot-cli sweep     --scenario NAME --param KEY --from A --to B --steps N [--log] [--set ...] [--format csv|json]
//! measbot-cli simulate  --model FILE.mo [--class P.M] [--output PATH,...] [--t-end S] [--dt S] [--set C.P=V]... [--format csv|json]
//! measbot-cli export    --scenario NAME --format modelica [--set KEY=VALUE]... [--out FILE]
//! measbot-cli export    --format fmu (--scenario NAME [--set KEY=VALUE]... | --model FILE.mo [--class C]) --out FILE.fmu [--fmu-binary PATH]
//! measbot-cli linearize --scenario NAME | --model FILE.mo [--inputs ...] [--outputs ...] [--format text|json|matlab|numpy]
//! measbot-cli bondgraph --scenario NAME [--set KEY=VALUE]... | --model FILE.mo [--class C] [--format json|svg|text] [--out FILE]
//! measbot-cli report    --scenario NAME [--set KEY=VALUE]... [--out FILE.html]
//! ```
//! Bad input exits with status 2 and one line naming the key, the value and the allowed range.

mod args;
// --- linearize (state space) ---
mod linearize;
// --- end linearize ---
mod bondgraph;
mod fmu;
mod modelica;
mod report;

use args::{Args, Command, Format};
use measbot_sim::analysis::{analyse, analyse_result, AnalysisOptions};
use measbot_sim::params::{fmt_num, info_for, ParamKey, Parameters};
use measbot_sim::scenario::{Run, Scenario};
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        eprintln!("measbot-cli: internal error: {info}");
    }));
    let argv: Vec<String> = std::env::args().skip(1).collect();
    match std::panic::catch_unwind(|| run(&argv)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(msg)) => {
            eprintln!("measbot-cli: {msg}");
            ExitCode::from(2)
        }
        Err(_) => ExitCode::from(3),
    }
}

fn write_out(text: &str, out: Option<&str>) -> Result<(), String> {
    write_to(out, |w| w.write_all(text.as_bytes()))
}

/// Runs `write` on the `--out` file or, without one, on standard output, and says what failed.
/// A closed pipe (`| head`) is where the reader stopped, not an error.
fn write_to(out: Option<&str>, write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), String> {
    match out {
        Some(path) => {
            let mut file = std::fs::File::create(path).map_err(|e| format!("--out {path}: cannot create: {e}"))?;
            write(&mut file)
                .and_then(|()| file.flush())
                .map_err(|e| format!("--out {path}: cannot write: {e}"))
        }
        None => {
            let mut so = std::io::stdout().lock();
            match write(&mut so).and_then(|()| so.flush()) {
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                Err(e) => Err(format!("cannot write to standard output: {e}")),
                Ok(()) => Ok(()),
            }
        }
    }
}

fn configured(a: &Args) -> Result<Run, String> {
    let scenario = Scenario::parse(
        a.scenario
            .as_deref()
            .ok_or("missing --scenario NAME (see `measbot-cli scenarios`)")?,
    )
    .map_err(|e| e.to_string())?;
    let mut run = Run::new(scenario);
    for (k, v) in &a.sets {
        run.set(k, v).map_err(|e| e.to_string())?;
    }
    if let Some(t) = &a.t_end {
        run.set("t-end", t).map_err(|e| e.to_string())?;
    }
    if let Some(dt) = &a.dt {
        run.set("dt", dt).map_err(|e| e.to_string())?;
    }
    Ok(run)
}

fn run(argv: &[String]) -> Result<(), String> {
    let a = args::parse(argv)?;
    match a.command {
        Command::Help => {
            print!("{}", args::HELP);
            Ok(())
        }
        Command::Scenarios => {
            let mut s = String::new();
            for sc in Scenario::ALL {
                s.push_str(&format!("{:<26} {}\n", sc.name(), sc.description()));
            }
            write_out(&s, a.out.as_deref())
        }
        Command::Params => {
            let p = Parameters::default();
            let text = match a.format.unwrap_or(Format::Text) {
                Format::Json => serde_json::to_string_pretty(&p.list()).map_err(|e| e.to_string())? + "\n",
                Format::Text => report::params_text(&p),
                Format::Csv | Format::Modelica | Format::Svg | Format::Fmu => return Err("params: --format must be text or json".into()),
            };
            write_out(&text, a.out.as_deref())
        }
        Command::Simulate if a.model.is_some() => modelica::simulate(&a),
        Command::Check => modelica::check(&a),
        Command::Export => modelica::export(&a),
        // --- linearize (state space) ---
        Command::Linearize => linearize::run(&a),
        // --- end linearize ---
        Command::Bondgraph => bondgraph::run(&a),
        Command::Report => {
            if a.format.is_some() {
                return Err("report: writes HTML only (no --format)".into());
            }
            let run = configured(&a)?;
            let res = run.simulate().map_err(|e| e.to_string())?;
            let an = analyse_result(&run, &res, AnalysisOptions::default()).map_err(|e| e.to_string())?;
            let figures = measbot_sim::report::main_figures(&run, &res, Some(&an));
            let made_by = format!("Written by measbot-cli {} (report).", env!("CARGO_PKG_VERSION"));
            let doc = measbot_sim::report::scenario_report(&run, Some(&an), figures, Vec::new(), &made_by);
            write_out(&doc.to_html(), a.out.as_deref())
        }
        Command::Simulate => {
            let run = configured(&a)?;
            let res = run.simulate().map_err(|e| e.to_string())?;
            let text = match a.format.unwrap_or(Format::Csv) {
                Format::Csv => {
                    return write_to(a.out.as_deref(), |w| {
                        measbot_sim::scenario::write_channels_csv(w, &res.times, &res.channels)
                    })
                }
                Format::Json => report::simulate_json(&run, &res) + "\n",
                Format::Text | Format::Modelica | Format::Svg | Format::Fmu => return Err("simulate: --format must be csv or json".into()),
            };
            write_out(&text, a.out.as_deref())
        }
        Command::Analyse => {
            let run = configured(&a)?;
            let res = run.simulate().map_err(|e| e.to_string())?;
            let an = analyse_result(&run, &res, AnalysisOptions::default()).map_err(|e| e.to_string())?;
            let text = match a.format.unwrap_or(Format::Text) {
                Format::Json => serde_json::to_string_pretty(&an).map_err(|e| e.to_string())? + "\n",
                Format::Text => report::analysis_text(&run, &an),
                Format::Csv | Format::Modelica | Format::Svg | Format::Fmu => return Err("analyse: --format must be text or json".into()),
            };
            write_out(&text, a.out.as_deref())
        }
        Command::Sweep => {
            let base = configured(&a)?;
            let key: ParamKey = a
                .param
                .as_deref()
                .ok_or("sweep: missing --param KEY")?
                .parse()
                .map_err(|e: measbot_sim::SimError| e.to_string())?;
            let info = info_for(key);
            let num = |name: &str, v: &Option<String>| -> Result<f64, String> {
                let s = v.as_deref().ok_or(format!("sweep: missing --{name}"))?;
                s.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or(format!("sweep: --{name} '{s}' is not a finite number"))
            };
            let from = num("from", &a.from)?;
            let to = num("to", &a.to)?;
            let steps: usize = a
                .steps
                .as_deref()
                .ok_or("sweep: missing --steps N")?
                .parse()
                .ok()
                .filter(|n| (1..=10_000).contains(n))
                .ok_or(format!(
                    "sweep: --steps '{}' must be a whole number from 1 to 10000",
                    a.steps.as_deref().unwrap_or("")
                ))?;
            info.check(from).map_err(|e| format!("sweep --from: {e}"))?;
            info.check(to).map_err(|e| format!("sweep --to: {e}"))?;
            let log = a.log;
            if log && (from <= 0.0 || to <= 0.0) {
                return Err(format!(
                    "sweep --log: --from and --to must be > 0 (got {} and {})",
                    fmt_num(from),
                    fmt_num(to)
                ));
            }
            let mut rows = Vec::new();
            for k in 0..steps {
                let s = if steps == 1 { 0.0 } else { k as f64 / (steps - 1) as f64 };
                let v = if log { from * (to / from).powf(s) } else { from + (to - from) * s };
                let mut run = base.clone();
                run.params.set(key, v).map_err(|e| e.to_string())?;
                if run.scenario == measbot_sim::scenario::Scenario::RobotDistanceMeasurement {
                    // a slower approach needs longer to reach both surfaces
                    run.t_end = run.t_end.max(measbot_sim::robot::distance::time_needed(&run.params));
                }
                let an = analyse(
                    &run,
                    AnalysisOptions {
                        sensitivity: false,
                        solver_comparison: false,
                        bode_points: 0,
                    },
                )
                .map_err(|e| format!("{key} = {}: {e}", fmt_num(v)))?;
                rows.push((v, an));
            }
            let text = match a.format.unwrap_or(Format::Csv) {
                Format::Csv => report::sweep_csv(key, &rows),
                Format::Json => report::sweep_json(key, &rows) + "\n",
                Format::Text | Format::Modelica | Format::Svg | Format::Fmu => return Err("sweep: --format must be csv or json".into()),
            };
            write_out(&text, a.out.as_deref())
        }
    }
}
