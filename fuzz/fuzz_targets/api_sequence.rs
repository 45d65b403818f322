//! Random sequences of FMI 2.0 calls with random arguments against the exported functions.
//! The interpreter and its oracles: fuzz/src/interp.rs.
#![no_main]
extern crate asst;

use libfuzzer_sys::fuzz_target;

#[path = "../src/interp.rs"]
mod interp;

unsafe extern "C" {
    fn fuzz_logger(
        env: *mut std::ffi::c_void,
        inst: *const std::ffi::c_char,
        status: std::ffi::c_int,
        cat: *const std::ffi::c_char,
        msg: *const std::ffi::c_char,
        ...
    );
}

const MD: &str = asst::MODEL_DESCRIPTION;

fuzz_target!(|data: &[u8]| {
    let mut it = interp::Interp::new(fuzz_logger, MD);
    it.run(data);
});
