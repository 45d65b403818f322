//! The variable table of an FMU as Markdown (`docs/variables/<model>.md`): every variable with its
//! value reference, causality, variability, type, unit, start and range, and its description, in
//! the order of the table, so that the documentation is generated from the same declaration as
//! modelDescription.xml and cannot drift from it.

use crate::variables::{Causality, ModelInfo, VarType, Variable};

fn number(v: f64) -> String {
    if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v}")
    }
}

/// "min ... max" of a variable, empty without either.
fn range(v: &Variable) -> String {
    match (v.min, v.max) {
        (None, None) => String::new(),
        (Some(lo), None) => format!(">= {}", number(lo)),
        (None, Some(hi)) => format!("<= {}", number(hi)),
        (Some(lo), Some(hi)) => format!("{} to {}", number(lo), number(hi)),
    }
}

/// The Markdown page of `info`'s variables, one table per causality.
pub fn variables_markdown(info: &ModelInfo) -> String {
    let mut out = format!(
        "# {} variables\n\nGenerated from the FMU's variable table (the source of its modelDescription.xml) by \
         `fmi2::docs::variables_markdown`; a test fails when this page is stale. Value references never move.\n",
        info.model_name
    );
    for (causality, title) in [
        (Causality::Input, "Inputs"),
        (Causality::Output, "Outputs"),
        (Causality::Parameter, "Parameters"),
        (Causality::CalculatedParameter, "Calculated parameters"),
        (Causality::Local, "Locals"),
    ] {
        let vars: Vec<&Variable> = info.variables.iter().filter(|v| v.causality == causality).collect();
        if vars.is_empty() {
            continue;
        }
        out.push_str(&format!(
            "\n## {title}\n\n| vr | name | type | unit | start | range | description |\n| --- | --- | --- | --- | --- | --- | --- |\n"
        ));
        for v in vars {
            let ty = match v.ty {
                VarType::Real => format!("Real, {}", v.variability.xml()),
                VarType::Integer => format!("Integer, {}", v.variability.xml()),
            };
            let start = v.start.map(number).unwrap_or_default();
            let description = v.description.replace('|', "\\|");
            out.push_str(&format!(
                "| {} | `{}` | {ty} | {} | {start} | {} | {description} |\n",
                v.vr,
                v.name,
                v.unit,
                range(v)
            ));
        }
    }
    out
}

/// Checks that the file at `path` holds `text`; with the environment variable `update` set it
/// writes it instead. The error says how to regenerate it.
pub fn check_generated(path: &std::path::Path, text: &str, update: &str) -> Result<(), String> {
    if std::env::var_os(update).is_some() {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
        }
        return std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()));
    }
    match std::fs::read_to_string(path) {
        Ok(old) if old == text => Ok(()),
        _ => Err(format!(
            "{} is stale: regenerate it with {update}=1 cargo test",
            path.display()
        )),
    }
}
