//! Generates modelDescription.xml and the GUID from the variable table (src/table.rs), the same
//! source that the FMU's get/set dispatch uses. The table is compiled here as a module of its own;
//! the layer (`fmi2`) and the model (`asst-model`) are build-dependencies.

#[allow(dead_code)]
#[path = "src/table.rs"]
mod table;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/table.rs");
    if let Err(e) = fmi2::variables::check_table(&table::VARIABLES) {
        panic!("the variable table breaks an FMI 2.0 rule: {e}");
    }
    let guid = fmi2::xml::guid(&table::MODEL_INFO);
    let text = fmi2::xml::model_description(&table::MODEL_INFO, &guid);
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    std::fs::write(out.join("modelDescription.xml"), text).expect("write modelDescription.xml");
    println!("cargo:rustc-env=ASST_GUID={guid}");
}
