//! `export --format fmu`: an FMI 2.0 FMU (Model Exchange and Co-Simulation) of a scenario
//! configuration or a Modelica model (the crate measbot-fmu writes it).

use crate::args::Args;
use measbot_fmu::package::find_binary;
use measbot_fmu::Source;

/// `export --format fmu (--scenario NAME [--set K=V]... | --model FILE.mo [--class C] [--set C.P=V]...) --out FILE.fmu [--fmu-binary PATH]`.
pub fn export(a: &Args) -> Result<(), String> {
    let out = a.out.as_deref().ok_or("export --format fmu: give --out FILE.fmu")?;
    let source = match (&a.scenario, &a.model) {
        (Some(_), Some(_)) => return Err("export: give --scenario or --model, not both".into()),
        (None, None) => return Err("export --format fmu: give --scenario NAME or --model FILE.mo".into()),
        (Some(name), None) => {
            let mut sets = a.sets.clone();
            if let Some(t) = &a.t_end {
                sets.push(("t-end".into(), t.clone()));
            }
            if let Some(dt) = &a.dt {
                sets.push(("dt".into(), dt.clone()));
            }
            Source::scenario(name, &sets)
        }
        (None, Some(path)) => {
            if a.t_end.is_some() || a.dt.is_some() {
                return Err(format!(
                    "export --model {path}: the FMU's default experiment is the model's experiment(StopTime, Interval); --t-end and --dt are for simulate"
                ));
            }
            let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
            let sets = crate::modelica::model_sets(a)?;
            let file = std::path::Path::new(path)
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_else(|| path.clone());
            Source::model(&file, &text, a.class.as_deref(), &sets)
        }
    };
    let binary_path = find_binary(a.fmu_binary.as_deref().map(std::path::Path::new))?;
    let binary = std::fs::read(&binary_path).map_err(|e| format!("{}: cannot read: {e}", binary_path.display()))?;
    let bytes = measbot_fmu::fmu_archive(&source, &binary)?;
    std::fs::write(out, &bytes).map_err(|e| format!("--out {out}: cannot write: {e}"))?;
    eprintln!("measbot-cli: wrote {out} ({} bytes, GUID {})", bytes.len(), source.guid());
    Ok(())
}
