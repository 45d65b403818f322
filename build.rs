//! Generates modelDescription.xml and the GUID from the variable table (src/tool_fmu/table.rs),
//! the same source that the FMU's get/set dispatch uses.

#[allow(dead_code)]
#[path = "src/fmi2/variables.rs"]
mod variables;
#[allow(dead_code)]
#[path = "src/fmi2/xml.rs"]
mod xml;

#[allow(dead_code)]
mod table {
    use super::variables::*;
    include!("src/tool_fmu/table.rs");
}

fn main() {
    for f in [
        "build.rs",
        "src/fmi2/variables.rs",
        "src/fmi2/xml.rs",
        "src/tool_fmu/table.rs",
    ] {
        println!("cargo:rerun-if-changed={f}");
    }
    if let Err(e) = variables::check_table(&table::VARIABLES) {
        panic!("the variable table breaks an FMI 2.0 rule: {e}");
    }
    let guid = xml::guid(&table::MODEL_INFO);
    let text = xml::model_description(&table::MODEL_INFO, &guid);
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    std::fs::write(out.join("modelDescription.xml"), text).expect("write modelDescription.xml");
    println!("cargo:rustc-env=ASST_GUID={guid}");
}
