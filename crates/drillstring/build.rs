//! modelDescription.xml and the GUID (and FMI 3.0's modelDescription.xml and instantiation token)
//! from the variable table (src/table.rs), which is compiled
//! here as a module of its own, with the layer's writer.

#[allow(dead_code)]
#[path = "src/table.rs"]
mod table;

fn main() {
    fmi2::xml::build_script(&table::MODEL_INFO, &["build.rs", "src/table.rs"]);
    // No events inside a step: fmi3DoStep always reaches its end.
    fmi3::xml::build_script(&table::MODEL_INFO, fmi3::xml::Fmi3 { events: false });
}
