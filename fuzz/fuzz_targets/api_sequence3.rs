//! Random sequences of FMI 3.0 calls with random arguments against the exported fmi3* functions.
//! The interpreter and its oracles: fuzz/src/interp3.rs.
#![no_main]
extern crate asst;

use libfuzzer_sys::fuzz_target;

#[path = "../src/interp3.rs"]
mod interp3;

fuzz_target!(|data: &[u8]| {
    let n_vr = asst::VARIABLES.iter().map(|v| v.vr).max().unwrap_or(0) + 1;
    let mut it = interp3::Interp::new(asst::TOKEN, n_vr);
    it.run(data);
});
