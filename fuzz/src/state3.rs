//! The FMI 3.0 deserializer target (`fuzz/fuzz_targets/deserialize_state3.rs`; `tests/fmi3.rs`
//! replays it as `interp3::state3`): an instance in step mode (made with or without event mode and
//! early return, bits 1 and 2 of the first byte), then the rest of the bytes to
//! fmi3DeserializeFMUState; when bit 0 is set, the outer framing is written over them first (magic
//! `FMI3STAT`, format version 1, the hash of the instantiation token, the total length, the FNV-1a
//! checksum; from the layout of crates/fmi2/src/fmu_state.rs), so that the fuzzer reaches the
//! parser of the lifecycle state, the clock and the model's own section. If the bytes are
//! accepted, the state is set, stepped and every value reference read, under the oracles of
//! [`Interp::checked`](super::Interp): no fmi3Fatal, one error line naming the function for each
//! fmi3Error, no Float64 that is NaN or infinite, an early return only where allowed.

use super::*;

/// FNV-1a, 64 bit (the published algorithm: offset basis 0xcbf29ce484222325, prime 0x100000001b3).
fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Writes the outer framing of an FMI 3.0 FMU state of the FMU with `token` over `b` (made at
/// least 36 bytes long: the header and the checksum).
pub fn frame(b: &mut Vec<u8>, token: &str) {
    if b.len() < 36 {
        b.resize(36, 0);
    }
    b[..8].copy_from_slice(b"FMI3STAT");
    b[8..12].copy_from_slice(&1u32.to_le_bytes());
    b[12..20].copy_from_slice(&fnv1a64(token.as_bytes()).to_le_bytes());
    let n = b.len() as u64;
    b[20..28].copy_from_slice(&n.to_le_bytes());
    let at = b.len() - 8;
    let sum = fnv1a64(&b[..at]);
    b[at..].copy_from_slice(&sum.to_le_bytes());
}

/// One input of the target: see the module's documentation. Whether fmi3DeserializeFMUState
/// accepted the bytes.
pub fn deserialize_target(token: &str, n_vr: u32, data: &[u8]) -> bool {
    let flags = data.first().copied().unwrap_or(0);
    let (event_mode, early_return) = ((flags >> 1) & 1, (flags >> 2) & 1);
    let mut it = Interp::new(token, n_vr);
    // Interp::instantiate reads: eventModeUsed, earlyReturnAllowed, kind 0 (valid), a value
    // reference, loggingOn.
    it.instantiate(&mut Input::new(&[event_mode, early_return, 0, 0, 0]));
    assert_eq!(it.slots.len(), 1, "a valid instantiation");
    // SAFETY: the live instance of slot 0.
    unsafe {
        assert_eq!(
            it.checked(0, "fmi3EnterInitializationMode", |c| {
                fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0)
            }),
            OK
        );
        assert_eq!(
            it.checked(0, "fmi3ExitInitializationMode", |c| fmi3ExitInitializationMode(c)),
            OK
        );
        if event_mode == 1 {
            assert_eq!(it.checked(0, "fmi3EnterStepMode", |c| fmi3EnterStepMode(c)), OK);
        }
    }
    let mut bytes = data.get(1..).unwrap_or_default().to_vec();
    if flags & 1 == 1 {
        frame(&mut bytes, token);
    }
    let mut s = null_mut();
    // SAFETY: the live instance, bytes.len() readable bytes, an out pointer.
    let rc = it.checked(0, "fmi3DeserializeFMUState", |c| unsafe {
        fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut s)
    });
    if rc != OK {
        return false;
    }
    it.slots[0].states.push(s as usize);
    // SAFETY: the live instance and a state it gave out.
    if it.checked(0, "fmi3SetFMUState", |c| unsafe { fmi3SetFMUState(c, s) }) == OK {
        // The lifecycle state is the restored one, which the shadow does not know.
        it.slots[0].life = None;
        let mut t = f64::NAN;
        // SAFETY: the live instance, one value.
        if it.checked(0, "fmi3GetFloat64", |c| unsafe {
            fmi3GetFloat64(c, &TIME_VR, 1, &mut t, 1)
        }) == OK
        {
            assert!(t.is_finite(), "time {t} from a deserialized state");
            it.slots[0].t = t;
            // From the restored time, by 0.1 s, with every out pointer.
            it.step(0, &mut Input::new(&[1, 1]), false);
        }
    }
    for vr in (0..n_vr).chain([TIME_VR]) {
        let mut v = f64::NAN;
        // SAFETY: the live instance, one value.
        if it.checked(0, "fmi3GetFloat64", |c| unsafe { fmi3GetFloat64(c, &vr, 1, &mut v, 1) }) == OK {
            assert!(v.is_finite(), "value reference {vr} = {v} from a deserialized state");
        }
    }
    // Frees the states through fmi3FreeFMUState, with the oracles.
    it.run(&[]);
    true
}
