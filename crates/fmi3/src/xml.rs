//! modelDescription.xml for FMI 3.0 Co-Simulation from the same variable table as FMI 2.0's
//! (section 2.4 of the standard): Real variables as `<Float64>`, Integer ones as `<Int32>`, their
//! declared types as `<Float64Type>` and `<Int32Type>`, the independent variable `time`
//! ([`TIME_VR`]), and the ModelStructure's `<Output>` and `<InitialUnknown>` with their
//! dependencies as value references. The unit definitions, log categories and escaping are
//! FMI 2.0's writer's ([`fmi2::xml`]).
//!
//! Compiled by the FMUs' `build.rs` as a build-dependency as well as by the crate.

use crate::TIME_VR;
use fmi2::variables::{Causality, ModelInfo, VarType, Variable, find_by_name};
use fmi2::xml::{esc, guid_of, log_categories, num, unit_definitions, value_attributes, variable_attributes};
use std::fmt::Write;

/// What the FMI 3.0 description says about a model beyond its table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fmi3 {
    /// The model has events inside a step: with early return allowed, fmi3DoStep may end at one
    /// (mightReturnEarlyFromDoStep).
    pub events: bool,
}

fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
    }
}

/// The value references of the named variables, ascending, space separated.
fn references(info: &ModelInfo, names: &[&str]) -> String {
    let mut vrs: Vec<u32> = names
        .iter()
        .map(|n| info.variables[find_by_name(info.variables, n).expect("dependency names a variable")].vr)
        .collect();
    vrs.sort_unstable();
    vrs.dedup();
    vrs.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(" ")
}

fn variable(w: &mut String, v: &Variable) {
    let _ = writeln!(
        w,
        "    <{} {}{}/>",
        type_name(v.ty),
        variable_attributes(v),
        value_attributes(v)
    );
}

/// The complete FMI 3.0 modelDescription.xml with instantiation token `token`.
pub fn model_description(info: &ModelInfo, fmi3: Fmi3, token: &str) -> String {
    let caps = &info.capabilities;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{}" description="{}" author="{}" version="{}" generationTool="{}" variableNamingConvention="flat">"#,
        esc(info.model_name),
        esc(token),
        esc(info.description),
        esc(info.author),
        esc(info.version),
        esc(info.generation_tool)
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="{}" canSerializeFMUState="{}" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="{}" maxOutputDerivativeOrder="{}" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="{}" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="true" providesEvaluateDiscreteStates="false"/>"#,
        esc(info.model_identifier),
        caps.get_and_set_state,
        caps.serialize_state,
        caps.variable_step,
        caps.max_output_derivative_order,
        fmi3.events,
    );
    unit_definitions(w, info.units);
    let _ = writeln!(w, "  <TypeDefinitions>");
    for t in info.types {
        let mut attrs = format!(r#"name="{}""#, esc(t.name));
        if !t.quantity.is_empty() {
            let _ = write!(attrs, r#" quantity="{}""#, esc(t.quantity));
        }
        if !t.unit.is_empty() && t.ty == VarType::Real {
            let _ = write!(attrs, r#" unit="{}""#, esc(t.unit));
        }
        for (name, value) in [("min", t.min), ("max", t.max)] {
            if let Some(x) = value {
                let _ = write!(attrs, r#" {name}="{}""#, num(x, t.ty));
            }
        }
        let _ = write!(attrs, r#" description="{}""#, esc(t.description));
        let _ = writeln!(w, "    <{}Type {attrs}/>", type_name(t.ty));
    }
    let _ = writeln!(w, "  </TypeDefinitions>");
    log_categories(w);
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{:?}" stopTime="{:?}" stepSize="{:?}"/>"#,
        info.default_start, info.default_stop, info.default_step
    );
    let _ = writeln!(w, "  <ModelVariables>");
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{TIME_VR}" description="Simulation time" causality="independent" variability="continuous"/>"#
    );
    for v in info.variables {
        variable(w, v);
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    for v in info.variables.iter().filter(|v| v.causality == Causality::Output) {
        let deps = references(info, v.output_deps);
        let _ = writeln!(w, r#"    <Output valueReference="{}" dependencies="{deps}"/>"#, v.vr);
    }
    for v in info.variables.iter().filter(|v| v.is_initial_unknown()) {
        let deps = references(info, v.initial_deps);
        let _ = writeln!(
            w,
            r#"    <InitialUnknown valueReference="{}" dependencies="{deps}"/>"#,
            v.vr
        );
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// The instantiation token: a GUID of the description written with a placeholder token.
pub fn token(info: &ModelInfo, fmi3: Fmi3) -> String {
    guid_of(&model_description(info, fmi3, "{TOKEN}"))
}

/// The FMI 3.0 part of a model crate's `build.rs`, after [`fmi2::xml::build_script`]: refuses a
/// table that holds the value reference of `time`, writes `$OUT_DIR/fmi3/modelDescription.xml`
/// and sets `FMI3_TOKEN` for the crate's compilation (`env!("FMI3_TOKEN")`).
pub fn build_script(info: &ModelInfo, fmi3: Fmi3) {
    if info.variables.iter().any(|v| v.vr == TIME_VR) {
        panic!(
            "the variable table of {} uses value reference {TIME_VR}, FMI 3.0's time",
            info.model_name
        );
    }
    let token = token(info, fmi3);
    let text = model_description(info, fmi3, &token);
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR is set by cargo")).join("fmi3");
    std::fs::create_dir_all(&out).expect("create $OUT_DIR/fmi3");
    std::fs::write(out.join("modelDescription.xml"), text).expect("write fmi3/modelDescription.xml");
    println!("cargo:rustc-env=FMI3_TOKEN={token}");
}
