//! Command-line parsing with one-line error messages (exit status 2 in `main`).

/// Usage text.
pub const HELP: &str = "measbot-cli — the measurement-robot simulator without a window

USAGE
  measbot-cli params    [--format text|json]
  measbot-cli scenarios
  measbot-cli simulate  --scenario NAME [--set KEY=VALUE]... [--t-end S] [--dt S] [--format csv|json] [--out FILE]
  measbot-cli simulate  --model FILE.mo [--class PACKAGE.MODEL] [--output PATH,PATH,...] [--t-end S] [--dt S]
                        [--set COMPONENT.PARAMETER=VALUE]... [--format csv|json] [--out FILE]
  measbot-cli export    --scenario NAME --format modelica [--set KEY=VALUE]... [--t-end S] [--dt S] [--out FILE]
  measbot-cli export    --format fmu (--scenario NAME [--set KEY=VALUE]... | --model FILE.mo [--class C] [--set C.P=V]...)
                        [--t-end S] [--dt S] --out FILE.fmu [--fmu-binary PATH]
  measbot-cli analyse   --scenario NAME [--set KEY=VALUE]... [--format text|json] [--out FILE]
  measbot-cli sweep     --scenario NAME --param KEY --from A --to B --steps N [--log] [--set KEY=VALUE]... [--format csv|json]
  measbot-cli linearize --scenario NAME [--set KEY=VALUE]... | --model FILE.mo [--class C] [--set PATH=VALUE]...
                        [--inputs u_m,T_load,...] [--outputs NAME,...] [--format text|json|matlab|numpy] [--out FILE]
  measbot-cli bondgraph --scenario NAME [--set KEY=VALUE]... | --model FILE.mo [--class PACKAGE.MODEL] [--set C.P=V]...
                        [--format json|svg|text] [--out FILE]
  measbot-cli report    --scenario NAME [--set KEY=VALUE]... [--t-end S] [--dt S] [--out FILE.html]
  measbot-cli check     --model FILE.mo [--class PACKAGE.MODEL] [--set C.P=V]... [--format text|json] [--out FILE]

KEYS for --set: every key of `measbot-cli params` (SI units; overrides exactly that constant), and
  fidelity.source=voltage|current|controller   fidelity.inductance=none|linear|two-in-series|nonlinear
  fidelity.belt=elastic|rigid   fidelity.arm_coupling=elastic|rigid   fidelity.spring_law=linear|nonlinear
  fidelity.load=free-shaft|locked-shaft|robot  fidelity.start=rest|equilibrium   fidelity.tacho_ripple=off|on
  solver.method=auto|exact|bdf|esdirk34|tr-bdf2|tsit45

MODELICA (--model): the file's last model unless --class names one; --output takes MSL paths
  (arm.s, arm.v, motor.rotor.w, inductor.i, resistor.v, spring.f, spring.s_rel, emf.i, tacho.u);
  by default every state; --t-end and --dt default to experiment(StopTime, Interval);
  --set motor.resistor.R=2.5 sets a component's parameter, --set Rhalf=0.8 a declared parameter.

STATE SPACE (linearize): A, B, C, D with the names and units of states, inputs and outputs
  (Preparation 1); a nonlinear model is linearised at its static equilibrium, else at the initial
  state with the input after the step, and says so. --inputs: the source (u_m [V], i [A] or
  i_ref [A]), each constant force (arm.gravity), T_load (load torque on the motor shaft), or a
  flange port (F@arm.flange_a, T@belt.large_disc.flange_a) for an external force or torque there;
  by default all but the flange forces. --outputs: channel names (scenario) or MSL paths (--model);
  by default every channel (every state variable for --model).
FMU (export --format fmu): an FMI 2.0 FMU (Model Exchange and Co-Simulation) of the configuration:
  every parameter tunable, the states, the plot channels as outputs. Its binary is
  libmeasbot_fmu.so (`cargo build --release -p measbot-fmu`), found next to measbot-cli, in
  $MEASBOT_FMU_BINARY or at --fmu-binary PATH.
BONDGRAPH: the model's bond graph (0- and 1-junctions, Se, Sf, R, C, I, TF, GY) with causality by
  SCAP, the states it implies, storages in derivative causality explained, and the states compared
  with the composer's; JSON by default, --format svg draws it, --format text lists it.
REPORT: one self-contained HTML file (figures inline as SVG, prints cleanly from a browser): the
  scenario and fidelity, the parameters that differ from the data sheet, the figures of the main
  channels (arm position, spring force, motor speed, motor current: those the scenario has), the
  modes, time constants and limits; the same report as the app's Report button.
CHECK: what the equation compiler does with the model (the workbench's Check model): equations and
  unknowns per instance, the trivial equations alias elimination removed, the states and why, each
  index reduction (the equations differentiated, the dummy derivatives), the algebraic loops and how
  they are solved; text by default, --format json for the same as data. Exit 2 naming the problem
  (file, line, column) when the model does not compile.
";

/// Sub-command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    /// Print usage.
    Help,
    /// List parameters.
    Params,
    /// List scenarios.
    Scenarios,
    /// Simulate.
    Simulate,
    /// Analyse.
    Analyse,
    /// Parameter sweep.
    Sweep,
    /// Export a scenario as Modelica.
    Export,
    // --- linearize (state space) ---
    /// State space A, B, C, D of a scenario or a Modelica model.
    Linearize,
    // --- end linearize ---
    /// The bond graph of a scenario or a Modelica model.
    Bondgraph,
    /// The HTML report of a configured scenario.
    Report,
    /// What the equation compiler does with a Modelica model (OMEdit's "Check model").
    Check,
}

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Human-readable.
    Text,
    /// CSV.
    Csv,
    /// JSON.
    Json,
    /// Modelica text.
    Modelica,
    /// SVG drawing (bondgraph).
    Svg,
    /// FMI 2.0 FMU (export).
    Fmu,
}

/// Parsed arguments.
#[derive(Clone, Debug)]
pub struct Args {
    pub command: Command,
    pub scenario: Option<String>,
    pub sets: Vec<(String, String)>,
    pub t_end: Option<String>,
    pub dt: Option<String>,
    pub format: Option<Format>,
    pub out: Option<String>,
    pub param: Option<String>,
    pub from: Option<String>,
    pub to: Option<String>,
    pub steps: Option<String>,
    pub log: bool,
    pub model: Option<String>,
    pub class: Option<String>,
    pub outputs: Option<String>,
    /// `--fmu-binary` of `export --format fmu`: the built libmeasbot_fmu.so.
    pub fmu_binary: Option<String>,
    // --- linearize (state space) ---
    /// `--inputs` of `linearize`.
    pub ss_inputs: Option<String>,
    /// `--outputs` of `linearize`.
    pub ss_outputs: Option<String>,
    /// `--format` of `linearize` (text, json, matlab, numpy).
    pub ss_format: Option<String>,
    // --- end linearize ---
}

/// Parses argv (without the program name).
pub fn parse(argv: &[String]) -> Result<Args, String> {
    let mut it = argv.iter();
    let command = match it.next().map(|s| s.as_str()) {
        None | Some("help") | Some("--help") | Some("-h") => Command::Help,
        Some("params") => Command::Params,
        Some("scenarios") => Command::Scenarios,
        Some("simulate") => Command::Simulate,
        Some("analyse") | Some("analyze") => Command::Analyse,
        Some("sweep") => Command::Sweep,
        Some("export") => Command::Export,
        Some("linearize") | Some("linearise") => Command::Linearize,
        Some("bondgraph") => Command::Bondgraph,
        Some("report") => Command::Report,
        Some("check") => Command::Check,
        Some(other) => {
            return Err(format!(
                "unknown command '{other}': use params, scenarios, simulate, analyse, sweep, export, linearize, bondgraph, report or check (see --help)"
            ))
        }
    };
    let mut a = Args {
        command,
        scenario: None,
        sets: Vec::new(),
        t_end: None,
        dt: None,
        format: None,
        out: None,
        param: None,
        from: None,
        to: None,
        steps: None,
        log: false,
        model: None,
        class: None,
        outputs: None,
        fmu_binary: None,
        ss_inputs: None,
        ss_outputs: None,
        ss_format: None,
    };
    while let Some(flag) = it.next() {
        let (name, inline) = match flag.split_once('=') {
            Some((n, v)) if n.starts_with("--") && n != "--set" => (n.to_string(), Some(v.to_string())),
            _ => (flag.clone(), None),
        };
        let mut value = |what: &str| -> Result<String, String> {
            match &inline {
                Some(v) => Ok(v.clone()),
                None => it.next().cloned().ok_or(format!("{name} needs a value ({what})")),
            }
        };
        // --- linearize (state space) ---
        if a.command == Command::Linearize {
            match name.as_str() {
                "--inputs" => {
                    a.ss_inputs = Some(value("input names separated by commas")?);
                    continue;
                }
                "--outputs" => {
                    a.ss_outputs = Some(value("output names separated by commas")?);
                    continue;
                }
                "--format" => {
                    a.ss_format = Some(value("text, json, matlab or numpy")?);
                    continue;
                }
                _ => {}
            }
        }
        // --- end linearize ---
        match name.as_str() {
            "--help" | "-h" => a.command = Command::Help,
            "--scenario" => a.scenario = Some(value("a scenario name")?),
            "--set" => {
                let kv = value("KEY=VALUE")?;
                let (k, v) = kv.split_once('=').ok_or(format!("--set '{kv}': expected KEY=VALUE"))?;
                a.sets.push((k.trim().to_string(), v.trim().to_string()));
            }
            "--t-end" => a.t_end = Some(value("seconds")?),
            "--dt" => a.dt = Some(value("seconds")?),
            "--out" => a.out = Some(value("a file path")?),
            "--param" => a.param = Some(value("a parameter key")?),
            "--from" => a.from = Some(value("a number")?),
            "--to" => a.to = Some(value("a number")?),
            "--steps" => a.steps = Some(value("a whole number")?),
            "--log" => a.log = true,
            "--model" => a.model = Some(value("a Modelica file")?),
            "--class" => a.class = Some(value("a class path such as Measbot.RobotCurrentStep")?),
            "--fmu-binary" => a.fmu_binary = Some(value("the path of libmeasbot_fmu.so")?),
            "--output" => a.outputs = Some(value("variable paths separated by commas")?),
            "--format" => {
                let f = value("text, csv, json, modelica or svg")?;
                a.format = Some(match f.as_str() {
                    "text" => Format::Text,
                    "csv" => Format::Csv,
                    "json" => Format::Json,
                    "modelica" => Format::Modelica,
                    "svg" => Format::Svg,
                    "fmu" => Format::Fmu,
                    _ => return Err(format!("--format '{f}' is not one of text | csv | json | modelica | svg | fmu")),
                });
            }
            other => return Err(format!("unknown option '{other}' (see --help)")),
        }
    }
    Ok(a)
}
