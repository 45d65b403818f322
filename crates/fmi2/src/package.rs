//! Writing a `.fmu` archive (feature `package`), the same way for every FMU of the workspace:
//! modelDescription.xml, `binaries/linux64/<modelIdentifier>.so` and `documentation/`.

use crate::variables::ModelInfo;
use crate::xml::esc;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// What goes into one archive.
pub struct Fmu<'a> {
    pub info: &'a ModelInfo,
    /// The text of modelDescription.xml, with `guid` in it.
    pub model_description: &'a str,
    pub guid: &'a str,
    /// The cdylib, which must have been built from the same table: it holds `guid`.
    pub binary: &'a [u8],
    /// The documentation directory; without an index.html in it, [`minimal_index`] is shipped.
    pub documentation: Option<&'a Path>,
}

/// An HTML page listing the variables of `info`: name, causality, unit and description.
pub fn minimal_index(info: &ModelInfo) -> String {
    let mut rows = String::new();
    for v in info.variables {
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.causality.xml(),
            v.unit,
            esc(v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name} FMU</title></head><body>\n\
         <h1>{name}, FMI 2.0 Co-Simulation</h1>\n<p>{description}</p>\n\
         <table border=\"1\"><tr><th>name</th><th>causality</th><th>unit</th><th>description</th></tr>\n{rows}</table>\n\
         </body></html>\n",
        name = esc(info.model_name),
        description = esc(info.description),
    )
}

fn files_under(dir: &Path, prefix: &str, out: &mut Vec<(String, PathBuf)>) -> std::io::Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<Result<_, _>>()?;
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = format!("{prefix}{}", e.file_name().to_string_lossy());
        if e.file_type()?.is_dir() {
            files_under(&e.path(), &format!("{name}/"), out)?;
        } else {
            out.push((name, e.path()));
        }
    }
    Ok(())
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

/// Writes the archive to `out` (its directory created if missing). Entries are deflated with a
/// fixed timestamp, so the same inputs give the same bytes. Refuses a binary without the GUID.
pub fn write(fmu: &Fmu<'_>, out: &Path) -> Result<(), String> {
    if !contains(fmu.binary, fmu.guid.as_bytes()) {
        return Err(format!(
            "the binary does not contain the GUID {} of this modelDescription.xml: built from other sources?",
            fmu.guid
        ));
    }
    let mut docs = Vec::new();
    if let Some(dir) = fmu.documentation {
        files_under(dir, "documentation/", &mut docs).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    }
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    }
    let file = std::fs::File::create(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    let err = |e: zip::result::ZipError| e.to_string();
    let io = |e: std::io::Error| e.to_string();
    zip.start_file("modelDescription.xml", opts).map_err(err)?;
    zip.write_all(fmu.model_description.as_bytes()).map_err(io)?;
    let so = format!("binaries/linux64/{}.so", fmu.info.model_identifier);
    zip.start_file(so, opts.unix_permissions(0o755)).map_err(err)?;
    zip.write_all(fmu.binary).map_err(io)?;
    if docs.iter().any(|(n, _)| n == "documentation/index.html") {
        for (name, path) in &docs {
            let bytes = std::fs::read(path).map_err(io)?;
            zip.start_file(name.as_str(), opts).map_err(err)?;
            zip.write_all(&bytes).map_err(io)?;
        }
    } else {
        zip.start_file("documentation/index.html", opts).map_err(err)?;
        zip.write_all(minimal_index(fmu.info).as_bytes()).map_err(io)?;
    }
    zip.finish().map_err(err)?;
    Ok(())
}
