//! fmi2DeSerializeFMUstate with arbitrary bytes (framing fixed up when the first byte is odd, so
//! that the body parser is reached), then restore and step. See fuzz/src/interp.rs.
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
    interp::deserialize_target(fuzz_logger, MD, data);
});
