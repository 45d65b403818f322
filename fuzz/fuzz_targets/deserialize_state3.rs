//! fmi3DeserializeFMUState with arbitrary bytes (the outer framing written over them when bit 0 of
//! the first byte is set, so that the parser of the body is reached), then restore, step and read.
//! See fuzz/src/state3.rs.
#![no_main]
extern crate asst;

use libfuzzer_sys::fuzz_target;

#[path = "../src/interp3.rs"]
mod interp3;

fuzz_target!(|data: &[u8]| {
    let n_vr = asst::VARIABLES.iter().map(|v| v.vr).max().unwrap_or(0) + 1;
    let _ = interp3::state3::deserialize_target(asst::TOKEN, n_vr, data);
});
