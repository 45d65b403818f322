//! Writes fmu/DrillString.fmu (with `--fmi3`, fmu/fmi3/DrillString.fmu) with the layer's
//! `fmi2::package::command_line`:
//! `cargo run -p drillstring --bin package-fmu-drillstring [-- [--fmi3] --binary PATH --out PATH]`.

fn main() {
    // The workspace root, two levels above this crate.
    let manifest = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = manifest.ancestors().nth(2).unwrap_or(manifest);
    use fmi2::package::{Description, Version};
    let packager = fmi2::package::Packager {
        info: &drillstring::MODEL_INFO,
        fmi2: Description {
            version: Version::Fmi2,
            text: drillstring::MODEL_DESCRIPTION,
            guid: drillstring::GUID,
        },
        fmi3: Some(Description {
            version: Version::Fmi3,
            text: drillstring::MODEL_DESCRIPTION3,
            guid: drillstring::TOKEN,
        }),
        root,
        package: "drillstring",
        library: "libdrillstring.so",
        documentation: None,
    };
    std::process::exit(fmi2::package::command_line(&packager, std::env::args().skip(1)));
}
