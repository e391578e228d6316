//! The FMI 2.0 `modelDescription.xml` of a model: both interface types (Model Exchange and
//! Co-Simulation, one binary), every parameter tunable with its unit and description, the
//! states and their derivatives, the outputs, the unit definitions, the complete model
//! structure and the default experiment.

use crate::config::Source;
use crate::model::{Model, Role};
use std::fmt::Write;

/// The tool named in `generationTool`.
pub const GENERATION_TOOL: &str = concat!("measbot ", env!("CARGO_PKG_VERSION"));

/// XML text with `& < > " '` escaped (attribute values): the core's one escaper.
pub fn escape(text: &str) -> String {
    measbot_sim::report::figure::xml_escape(text)
}

/// A number as xs:double, the shortest text that reads back to the same value.
fn num(v: f64) -> String {
    format!("{v:?}")
}

/// The modelDescription.xml of `model` built from `source`.
pub fn model_description(source: &Source, model: &Model) -> String {
    let vars = model.variables();
    let id = source.model_identifier(&model.name);
    let mut x = String::new();
    // writing to a String cannot fail: `.ok()` throughout
    writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#).ok();
    writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="{}" variableNamingConvention="flat" numberOfEventIndicators="{}">"#,
        escape(&model.name),
        source.guid(),
        escape(&model.description),
        escape(GENERATION_TOOL),
        model.event_indicator_count()
    )
    .ok();
    let memory = r#"canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false""#;
    writeln!(
        x,
        r#"  <ModelExchange modelIdentifier="{id}" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" {memory}/>"#
    )
    .ok();
    writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" {memory}/>"#
    )
    .ok();
    let mut units: Vec<&str> = vars.iter().map(|v| v.unit.as_str()).filter(|u| !u.is_empty()).collect();
    units.sort_unstable();
    units.dedup();
    if !units.is_empty() {
        writeln!(x, "  <UnitDefinitions>").ok();
        for u in units {
            writeln!(x, r#"    <Unit name="{}"/>"#, escape(u)).ok();
        }
        writeln!(x, "  </UnitDefinitions>").ok();
    }
    writeln!(x, "  <LogCategories>").ok();
    for (name, what) in crate::instance::LOG_CATEGORIES {
        writeln!(x, r#"    <Category name="{name}" description="{}"/>"#, escape(what)).ok();
    }
    writeln!(x, "  </LogCategories>").ok();
    writeln!(
        x,
        r#"  <DefaultExperiment startTime="0.0" stopTime="{}" tolerance="{}" stepSize="{}"/>"#,
        num(model.t_end),
        num(model.tolerances().rtol),
        num(model.dt)
    )
    .ok();
    writeln!(x, "  <ModelVariables>").ok();
    // 1-based ModelVariables index of each variable: its value reference + 1
    let index = |vr: u32| vr + 1;
    let first_state = vars.iter().position(|v| matches!(v.role, Role::State(_))).unwrap_or(0) as u32;
    for v in &vars {
        let unit = if v.unit.is_empty() {
            String::new()
        } else {
            format!(r#" unit="{}""#, escape(&v.unit))
        };
        let (attrs, real) = match v.role {
            Role::Parameter(k) => {
                let p = &model.parameters[k];
                let min = p.min.map(|m| format!(r#" min="{}""#, num(m))).unwrap_or_default();
                let max = p.max.map(|m| format!(r#" max="{}""#, num(m))).unwrap_or_default();
                (
                    r#"causality="parameter" variability="tunable" initial="exact""#.to_string(),
                    format!(r#"<Real start="{}"{unit}{min}{max}/>"#, num(p.value)),
                )
            }
            Role::State(_) => (
                r#"causality="local" variability="continuous" initial="calculated""#.to_string(),
                format!(r#"<Real{unit} nominal="{}"/>"#, num(model.state_nominal())),
            ),
            Role::Derivative(k) => (
                r#"causality="local" variability="continuous" initial="calculated""#.to_string(),
                format!(r#"<Real{unit} derivative="{}"/>"#, index(first_state + k as u32)),
            ),
            Role::Output(_) => (
                r#"causality="output" variability="continuous" initial="calculated""#.to_string(),
                format!("<Real{unit}/>"),
            ),
        };
        writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" {attrs}>"#,
            escape(&v.name),
            v.vr,
            escape(&v.description)
        )
        .ok();
        writeln!(x, "      {real}").ok();
        writeln!(x, "    </ScalarVariable>").ok();
    }
    writeln!(x, "  </ModelVariables>").ok();
    // dependencies are left out: each unknown may depend on every known (FMI 2.0, 2.2.8)
    writeln!(x, "  <ModelStructure>").ok();
    let list = |x: &mut String, tag: &str, pick: &dyn Fn(Role) -> bool| {
        let picked: Vec<u32> = vars.iter().filter(|v| pick(v.role)).map(|v| index(v.vr)).collect();
        if !picked.is_empty() {
            writeln!(x, "    <{tag}>").ok();
            for i in picked {
                writeln!(x, r#"      <Unknown index="{i}"/>"#).ok();
            }
            writeln!(x, "    </{tag}>").ok();
        }
    };
    list(&mut x, "Outputs", &|r| matches!(r, Role::Output(_)));
    list(&mut x, "Derivatives", &|r| matches!(r, Role::Derivative(_)));
    list(&mut x, "InitialUnknowns", &|r| {
        matches!(r, Role::Output(_) | Role::State(_) | Role::Derivative(_))
    });
    writeln!(x, "  </ModelStructure>").ok();
    writeln!(x, "</fmiModelDescription>").ok();
    x
}
