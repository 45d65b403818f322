//! modelDescription.xml from the variable table (FMI 2.0, Co-Simulation), and the parts FMI 3.0's
//! writer (crate `fmi3`) shares with it: escaping, numbers, the unit definitions, the log
//! categories and GUIDs from a text.
//!
//! Compiled by `build.rs` as well as by the crate; it only uses [`super::variables`].

use crate::variables::{Causality, LOG_CATEGORIES, ModelInfo, Unit, VarType, Variable, find_by_name};
use std::fmt::Write;

/// `s` with the characters XML (and HTML) text or attributes may not hold raw, escaped.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A real number as XML text that parses back to the same f64 ("{:?}" is the shortest round trip).
pub fn num(v: f64, ty: VarType) -> String {
    match ty {
        VarType::Integer => format!("{}", v as i64),
        VarType::Real => format!("{v:?}"),
    }
}

/// The 1-based indices (into ModelVariables) of the named variables, ascending, space separated.
fn indices(info: &ModelInfo, names: &[&str]) -> String {
    let mut idx: Vec<usize> = names
        .iter()
        .map(|n| find_by_name(info.variables, n).expect("dependency names a variable") + 1)
        .collect();
    idx.sort_unstable();
    idx.dedup();
    idx.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
}

/// The text hashed into the GUID: the whole description with a placeholder GUID, and the version.
pub fn guid_seed(info: &ModelInfo) -> String {
    model_description(info, "{GUID}")
}

/// 64-bit FNV-1a.
pub const fn fnv1a64(bytes: &[u8], seed: u64) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64 ^ seed;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

/// A GUID in the usual 8-4-4-4-12 form, derived from the table content and the crate version.
pub fn guid(info: &ModelInfo) -> String {
    guid_of(&guid_seed(info))
}

/// A GUID in the 8-4-4-4-12 form from the hashes of `seed`.
pub fn guid_of(seed: &str) -> String {
    let a = fnv1a64(seed.as_bytes(), 0);
    let b = fnv1a64(seed.as_bytes(), 0x9e37_79b9_7f4a_7c15);
    let hex = format!("{a:016x}{b:016x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The attributes of a variable that both standards' variable elements have: name, value
/// reference, description, causality, variability and initial.
pub fn variable_attributes(v: &Variable) -> String {
    let mut head = format!(
        r#"name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
        esc(v.name),
        v.vr,
        esc(v.description),
        v.causality.xml(),
        v.variability.xml()
    );
    if let Some(init) = v.initial {
        let _ = write!(head, r#" initial="{}""#, init.xml());
    }
    head
}

/// The attributes of a variable's value, each with a space before it: declared type, unit (Real
/// only), range and start (FMI 2.0's `<Real>` element, FMI 3.0's `<Float64>` itself).
pub fn value_attributes(v: &Variable) -> String {
    let mut attrs = String::new();
    if !v.declared_type.is_empty() {
        let _ = write!(attrs, r#" declaredType="{}""#, esc(v.declared_type));
    }
    if !v.unit.is_empty() && v.ty == VarType::Real {
        let _ = write!(attrs, r#" unit="{}""#, esc(v.unit));
    }
    for (name, value) in [("min", v.min), ("max", v.max), ("start", v.start)] {
        if let Some(x) = value {
            let _ = write!(attrs, r#" {name}="{}""#, num(x, v.ty));
        }
    }
    attrs
}

/// The UnitDefinitions element (the same in FMI 2.0 and 3.0).
pub fn unit_definitions(w: &mut String, units: &[Unit]) {
    let _ = writeln!(w, "  <UnitDefinitions>");
    for u in units {
        let mut exps = String::new();
        for (name, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                let _ = write!(exps, r#" {name}="{e}""#);
            }
        }
        let _ = writeln!(w, r#"    <Unit name="{}">"#, esc(u.name));
        let _ = writeln!(w, "      <BaseUnit{exps}/>");
        let _ = writeln!(w, "    </Unit>");
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
}

/// The LogCategories element (the same in FMI 2.0 and 3.0).
pub fn log_categories(w: &mut String) {
    let _ = writeln!(w, "  <LogCategories>");
    for (name, d) in LOG_CATEGORIES {
        let _ = writeln!(w, r#"    <Category name="{}" description="{}"/>"#, esc(name), esc(d));
    }
    let _ = writeln!(w, "  </LogCategories>");
}

/// The complete modelDescription.xml.
pub fn model_description(info: &ModelInfo, guid: &str) -> String {
    let caps = &info.capabilities;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" author="{}" version="{}" generationTool="{}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        esc(info.model_name),
        esc(guid),
        esc(info.description),
        esc(info.author),
        esc(info.version),
        esc(info.generation_tool)
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="{}" canInterpolateInputs="{}" maxOutputDerivativeOrder="{}" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="{}" canSerializeFMUstate="{}" providesDirectionalDerivative="false"/>"#,
        esc(info.model_identifier),
        caps.variable_step,
        caps.max_input_derivative_order > 0,
        caps.max_output_derivative_order,
        caps.get_and_set_state,
        caps.serialize_state,
    );
    unit_definitions(w, info.units);
    let _ = writeln!(w, "  <TypeDefinitions>");
    for t in info.types {
        let _ = writeln!(
            w,
            r#"    <SimpleType name="{}" description="{}">"#,
            esc(t.name),
            esc(t.description)
        );
        let mut attrs = String::new();
        if !t.quantity.is_empty() {
            let _ = write!(attrs, r#" quantity="{}""#, esc(t.quantity));
        }
        if !t.unit.is_empty() {
            let _ = write!(attrs, r#" unit="{}""#, esc(t.unit));
        }
        if let Some(m) = t.min {
            let _ = write!(attrs, r#" min="{}""#, num(m, t.ty));
        }
        if let Some(m) = t.max {
            let _ = write!(attrs, r#" max="{}""#, num(m, t.ty));
        }
        let _ = writeln!(w, "      <{}{attrs}/>", t.ty.xml());
        let _ = writeln!(w, "    </SimpleType>");
    }
    let _ = writeln!(w, "  </TypeDefinitions>");
    log_categories(w);
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{:?}" stopTime="{:?}" stepSize="{:?}"/>"#,
        info.default_start, info.default_stop, info.default_step
    );
    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in info.variables.iter().enumerate() {
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = writeln!(w, "    <ScalarVariable {}>", variable_attributes(v));
        let _ = writeln!(w, "      <{}{}/>", v.ty.xml(), value_attributes(v));
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<_> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        let _ = writeln!(w, "    <Outputs>");
        for (i, v) in &outputs {
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}" dependencies="{}"/>"#,
                i + 1,
                indices(info, v.output_deps)
            );
        }
        let _ = writeln!(w, "    </Outputs>");
    }
    let initial: Vec<_> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_initial_unknown())
        .collect();
    if !initial.is_empty() {
        let _ = writeln!(w, "    <InitialUnknowns>");
        for (i, v) in &initial {
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}" dependencies="{}"/>"#,
                i + 1,
                indices(info, v.initial_deps)
            );
        }
        let _ = writeln!(w, "    </InitialUnknowns>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// The work of a model crate's `build.rs`: checks the table of `info` against the rules of
/// FMI 2.0, writes `$OUT_DIR/modelDescription.xml` and sets the environment variable `FMI2_GUID`
/// for the crate's compilation (`env!("FMI2_GUID")`). `sources` are the files the table comes
/// from, for cargo's change detection. Panics (fails the build) on a broken table.
pub fn build_script(info: &ModelInfo, sources: &[&str]) {
    for s in sources {
        println!("cargo:rerun-if-changed={s}");
    }
    if let Err(e) = crate::variables::check_table(info.variables) {
        panic!("the variable table of {} breaks an FMI 2.0 rule: {e}", info.model_name);
    }
    let guid = guid(info);
    let text = model_description(info, &guid);
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR is set by cargo"));
    std::fs::write(out.join("modelDescription.xml"), text).expect("write modelDescription.xml");
    println!("cargo:rustc-env=FMI2_GUID={guid}");
}
