//! Generates modelDescription.xml and the GUID, and FMI 3.0's modelDescription.xml and
//! instantiation token, from the variable table (src/table.rs), the same source that the FMU's
//! get/set dispatch uses. The table is compiled here as a module of its own;
//! the layer (`fmi2`) and the model (`asst-model`) are build-dependencies.

#[allow(dead_code)]
#[path = "src/table.rs"]
mod table;

fn main() {
    fmi2::xml::build_script(&table::MODEL_INFO, &["build.rs", "src/table.rs"]);
    // The tool's events end a step early where the importer allows it.
    fmi3::xml::build_script(&table::MODEL_INFO, fmi3::xml::Fmi3 { events: true });
}
