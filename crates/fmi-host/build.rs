// The importer's logger (fmi2CallbackLogger) is a C variadic, which stable Rust cannot define: it
// lives in src/logger.c, with the counting memory callbacks, linked into every test that uses the
// host.
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .warnings_into_errors(true)
        .compile("fmi_host_logger");
}
