// The importer's logger (fmi2CallbackLogger) is a C variadic, which stable Rust cannot define: it
// lives in src/logger.c, which formats each message as a C importer would and hands the text on.
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .compile("cosim_logger");
}
