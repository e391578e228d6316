//! `bondgraph --scenario NAME [--set KEY=VALUE]... | --model FILE.mo [--class C] [--format json|svg|text] [--out FILE]`:
//! the bond graph of a built-in scenario's network (with the `--set` changes) or of a Modelica
//! model, with SCAP causality, the states, the conflicts in words and the comparison with the
//! composer's states; JSON by default, SVG or text on request.

use crate::args::{Args, Format};
use crate::write_out;
use measbot_sim::analysis::bond_graph::BondGraph;
use measbot_sim::modelica::import_with;
use measbot_sim::robot;

/// Runs the command.
pub fn run(a: &Args) -> Result<(), String> {
    let graph = match (&a.scenario, &a.model) {
        (Some(_), Some(_)) => return Err("bondgraph: give --scenario or --model, not both".into()),
        (None, None) => return Err("bondgraph: missing --scenario NAME (see `measbot-cli scenarios`) or --model FILE.mo".into()),
        (Some(_), None) => {
            let run = crate::configured(a)?;
            let net = robot::network(&run.params, &run.fidelity).map_err(|e| e.to_string())?;
            BondGraph::from_network(&net).map_err(|e| e.to_string())?.with_title(title(&run))
        }
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
            let sets = crate::modelica::model_sets(a)?;
            let model = import_with(&text, a.class.as_deref(), &sets).map_err(|e| format!("{path}: {e}"))?;
            BondGraph::from_network(&model.network)
                .map_err(|e| format!("{path}: {e}"))?
                .with_title(format!("{} ({path})", model.class))
        }
    };
    let text = match a.format.unwrap_or(Format::Json) {
        Format::Json => serde_json::to_string_pretty(&graph).map_err(|e| e.to_string())? + "\n",
        Format::Svg => graph.to_svg(),
        Format::Text => graph.to_text(),
        Format::Csv | Format::Modelica | Format::Fmu => return Err("bondgraph: --format must be json, svg or text".into()),
    };
    write_out(&text, a.out.as_deref())
}

/// The scenario's name with the settings that differ from its defaults.
pub fn title(run: &measbot_sim::scenario::Run) -> String {
    let diff: Vec<String> = run.differences().into_iter().map(|(k, v)| format!("{k}={v}")).collect();
    if diff.is_empty() {
        run.scenario.name().to_string()
    } else {
        format!("{} ({})", run.scenario.name(), diff.join(", "))
    }
}
