// The logger of the fuzz interpreter is a C variadic (fmi2CallbackLogger), which stable and
// nightly Rust without c_variadic cannot define: it lives in src/logger.c.
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .compile("fuzz_logger");
}
