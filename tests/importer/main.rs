//! The packaged FMU through a real importer, one test binary: the `fmi` crate unzips the archive
//! package-fmu writes, parses its XML and loads its binary (`fmu_host`). Against the model library
//! driven by the same inputs (`fmu_import`), in closed loop with a small master (`closed_loop`,
//! `fmu_closed_loop`, with the model's closed forms of `common`), and the archive's platforms
//! (`fmu_package`).

mod closed_loop;
#[path = "../../crates/asst-model/tests/model/common/mod.rs"]
mod common;
mod fmu_closed_loop;
mod fmu_host;
mod fmu_import;
mod fmu_package;
