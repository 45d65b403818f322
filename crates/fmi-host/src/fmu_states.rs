//! The FMU-state categories: bad serialized states (empty, truncated at every length, random
//! bytes, a byte changed at every position, as sent and with the layer's length and checksum
//! fields made consistent again so that the model's own reader sees the change) and FMU states
//! freed twice or foreign. Never a crash, never a hang: a state is refused with one line, or
//! accepted as a state that then steps finitely (or refuses the step with one line).

use crate::c_api::*;
use crate::case::{Case, assert_in_state, snapshot};
use crate::category::{Category, Rng, w};
use crate::fmi2_table::St::*;
use crate::fmu::Fmu;
use crate::inst::{DT, Inst};
use std::ffi::c_void;
use std::ptr::null_mut;

/// Where a serialized state comes from: parameters set in initialization mode, and the host's
/// calls from then on (inputs, steps, input derivatives), ending in stepComplete.
pub struct Source {
    pub params: &'static [(&'static str, f64)],
    pub drive: fn(&Inst),
}

/// The layer's header before the model's section: magic 8, version 4, GUID hash 8, length 8,
/// state 1, stop defined 1, five times 8, steps 8, the model's length 8.
const HEADER: usize = 86;

fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The length fields and the checksum made consistent with the bytes (a host that knows the
/// format and forges a state).
pub fn reseal(b: &mut [u8]) {
    if b.len() < HEADER + 8 {
        return;
    }
    let n = b.len();
    b[20..28].copy_from_slice(&(n as u64).to_le_bytes());
    b[HEADER - 8..HEADER].copy_from_slice(&((n - HEADER - 8) as u64).to_le_bytes());
    let sum = fnv1a64(&b[..n - 8]);
    b[n - 8..].copy_from_slice(&sum.to_le_bytes());
}

/// The bytes of a serialized FMU state: of `source`, or of a fresh instance after the host's
/// ordinary first step.
pub fn serialized_snapshot(fmu: &'static Fmu, source: Option<&Source>) -> Vec<u8> {
    let i = fmu.initialized("snapshot-source", None, source.map_or(&[], |s| s.params));
    match source {
        Some(s) => (s.drive)(&i),
        None => assert_eq!(i.step_from(0.0), OK),
    }
    let mut s = snapshot(&i);
    let mut n = 0;
    // SAFETY: the instance's own state, a buffer of its size.
    unsafe {
        let f = &fmu.f;
        assert_eq!((f.serialized_fmu_state_size)(i.c, s, &mut n), OK);
        let mut buf = vec![0u8; n];
        assert_eq!((f.serialize_fmu_state)(i.c, s, buf.as_mut_ptr(), n), OK);
        assert_eq!((f.free_fmu_state)(i.c, &mut s), OK);
        buf
    }
}

/// After a state was accepted: restoring it and stepping gives finite outputs, or an error with
/// one line; never a crash, a hang or a NaN.
fn exercise(case: &Case, st: *mut c_void) -> Result<(), String> {
    let i = &case.inst;
    i.take_log();
    // SAFETY: a state handle this instance just made.
    let rc = i.call("fmi2SetFMUstate", |f, c| unsafe { (f.set_fmu_state)(c, st) });
    if rc != OK {
        return Err(format!("its own state refused by fmi2SetFMUstate: {:?}", i.log()));
    }
    let (rc, y) = i.outputs();
    if rc == OK && y.iter().any(|v| !v.is_finite()) {
        return Err(format!("restored outputs {y:?}"));
    }
    let mut t = 0.0;
    // SAFETY: a valid out pointer.
    let rc = i.call("fmi2GetRealStatus", |f, c| unsafe {
        (f.get_real_status)(c, LAST_SUCCESSFUL_TIME, &mut t)
    });
    if rc != OK {
        return Ok(()); // restored into a state without a time (error, instantiated, ...)
    }
    i.take_log();
    let rc = i.do_step(t, DT);
    let log = i.take_log();
    if rc == OK {
        let (rc, y) = i.outputs();
        if rc == OK && y.iter().any(|v| !v.is_finite()) {
            return Err(format!("outputs after a step {y:?}"));
        }
    } else if rc != ERROR || log.len() != 1 {
        return Err(format!(
            "step from the restored state: {} with log {log:?}",
            status_name(rc)
        ));
    }
    Ok(())
}

/// The bad bytes made of `good`: (what, bytes, must be refused). Those that need not be refused
/// (a change a forger made consistent, a byte of the header that may be no field's) must be
/// harmless.
fn forgeries(good: &[u8]) -> Vec<(String, Vec<u8>, bool)> {
    let n = good.len();
    let mut inputs: Vec<(String, Vec<u8>, bool)> = Vec::new();
    for k in 0..n {
        inputs.push((format!("truncated to {k} of {n} bytes"), good[..k].to_vec(), true));
    }
    for k in HEADER..n - 8 {
        let mut b = [&good[..k], &good[n - 8..]].concat();
        reseal(&mut b);
        inputs.push((
            format!("model section truncated to {} bytes, resealed", k - HEADER),
            b,
            true,
        ));
    }
    for extra in [1usize, 7, 8, 1000] {
        let mut b = good.to_vec();
        b.extend(std::iter::repeat_n(0xA5u8, extra));
        inputs.push((format!("oversized by {extra} bytes"), b.clone(), true));
        let tail = b.split_off(n - 8);
        b.extend(std::iter::repeat_n(0u8, extra));
        b.extend(tail);
        reseal(&mut b);
        inputs.push((format!("model section longer by {extra} zero bytes, resealed"), b, true));
    }
    // The magic and the version: every byte of the first 16 set to 0, 0xFF, one bit off and one
    // more.
    for k in 0..n.min(16) {
        for x in [0x00u8, 0xFF, good[k] ^ 0x01, good[k].wrapping_add(1)] {
            if x != good[k] {
                let mut b = good.to_vec();
                b[k] = x;
                inputs.push((format!("header byte {k} = {x:#04x}"), b, false));
            }
        }
    }
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for k in 0..300 {
        let len = rng.below(2 * n as u64 + 16) as usize;
        let mut b: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
        inputs.push((format!("random #{k} ({len} bytes)"), b.clone(), true));
        if k % 2 == 1 && len >= 8 {
            b[..8].copy_from_slice(b"FMI2STAT"); // past the magic
            inputs.push((format!("random #{k} ({len} bytes) after the magic"), b, true));
        }
    }
    for k in 0..400 {
        let mut b = good.to_vec();
        let bit = rng.below(8 * n as u64) as usize;
        b[bit / 8] ^= 1 << (bit % 8);
        inputs.push((format!("bit flip #{k} at bit {bit}"), b, false));
    }
    for k in 0..n {
        let mut b = good.to_vec();
        b[k] ^= 0xFF;
        inputs.push((format!("byte {k} flipped"), b.clone(), true));
        if (28..n - 8).contains(&k) {
            // past the layer's identity and length fields, made consistent: any outcome but harm
            reseal(&mut b);
            inputs.push((format!("byte {k} flipped, resealed"), b, false));
            let mut b = good.to_vec();
            b[k] ^= 0x01;
            reseal(&mut b);
            inputs.push((format!("bit 0 of byte {k} flipped, resealed"), b, false));
        }
    }
    inputs
}

/// Bad serialized states of `source` (a snapshot with what the FMU holds at its richest), or of
/// the host's ordinary first step.
pub fn bad_serialized_states(fmu: &'static Fmu, source: Option<&Source>) {
    let mut cat = Category::new(fmu, "bad serialized states");
    let good = serialized_snapshot(fmu, source);
    let n = good.len();
    let mut resealed = good.clone();
    reseal(&mut resealed);
    assert_eq!(resealed, good, "the layout of the layer's header as this host knows it");
    let mut accepted = 0;
    for (id, bytes, must_refuse) in &forgeries(&good) {
        let case = fmu.at(StepComplete, id);
        let mut st = null_mut();
        // SAFETY: bytes.len() readable bytes, a valid out pointer.
        let rc = case.inst.call("fmi2DeSerializeFMUstate", |f, c| unsafe {
            (f.de_serialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut st)
        });
        let log = case.inst.take_log();
        if rc == OK && !must_refuse {
            cat.tried += 1;
            accepted += 1;
            if let Err(e) = exercise(&case, st) {
                cat.fail(id, e);
            }
            continue;
        }
        if cat.check(id, rc, &[ERROR], &log, "fmi2DeSerializeFMUstate", &[]) {
            if !st.is_null() {
                cat.fail(id, "refused, but the out pointer was set".into());
            }
            cat.check_state(id, &case, Error);
        }
    }
    eprintln!("serialized state of {n} bytes: {accepted} forged changes accepted as valid states (and harmless)");
    // The good bytes restore into a fresh instance, which steps on.
    let case = fmu.at(StepComplete, "good bytes");
    let mut st = null_mut();
    // SAFETY: n readable bytes, a valid out pointer.
    let rc = unsafe { (fmu.f.de_serialize_fmu_state)(case.inst.c, good.as_ptr(), n, &mut st) };
    assert_eq!(rc, OK, "{:?}", case.inst.log());
    exercise(&case, st).unwrap();
    // Serialize into a buffer that is too small.
    for short in [0, 1, n / 2, n - 1] {
        let id = format!("SerializeFMUstate into {short} bytes of {n}");
        cat.on(
            &id,
            StepComplete,
            "fmi2SerializeFMUstate",
            &[w(&[&short.to_string()])],
            |case| {
                let mut buf = vec![0u8; n];
                // SAFETY: a buffer of at least `short` bytes.
                case.inst.call("fmi2SerializeFMUstate", |f, c| unsafe {
                    (f.serialize_fmu_state)(c, case.snapshot, buf.as_mut_ptr(), short)
                })
            },
        );
    }
    cat.finish();
}

/// FMU states freed twice, used after being freed, of another instance, or garbage pointers.
pub fn fmu_states_freed_twice_or_foreign(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "double free / foreign state");
    let f = &fmu.f;
    // Freed twice through the same variable: the first free sets it to NULL, freeing NULL is
    // ignored.
    let case = fmu.at(StepComplete, "free twice via the same pointer");
    let mut st = snapshot(&case.inst);
    // SAFETY: the instance's own state, then NULL.
    unsafe {
        assert_eq!((f.free_fmu_state)(case.inst.c, &mut st), OK);
        assert!(st.is_null(), "fmi2FreeFMUstate sets *FMUstate = NULL");
        assert_eq!((f.free_fmu_state)(case.inst.c, &mut st), OK, "freeing NULL is ignored");
    }
    cat.tried += 1;
    assert_in_state(&case, StepComplete, "free twice via the same pointer");
    let call = |what: &str, c: Component, st: *mut c_void| -> (&'static str, Status) {
        let (mut copy, mut size, mut buf) = (st, 0usize, vec![0u8; 1 << 16]);
        // SAFETY: a handle that is not (or no longer) this instance's; valid out pointers.
        unsafe {
            match what {
                "free" => ("fmi2FreeFMUstate", (f.free_fmu_state)(c, &mut copy)),
                "set" => ("fmi2SetFMUstate", (f.set_fmu_state)(c, st)),
                "size" => (
                    "fmi2SerializedFMUstateSize",
                    (f.serialized_fmu_state_size)(c, st, &mut size),
                ),
                _ => (
                    "fmi2SerializeFMUstate",
                    (f.serialize_fmu_state)(c, st, buf.as_mut_ptr(), buf.len()),
                ),
            }
        }
    };
    for what in ["free", "set", "size", "serialize"] {
        // A stale copy of a freed handle (a second live state first, so that its address is not
        // the freed one's).
        let id = format!("{what} a state already freed");
        let case = fmu.at(StepComplete, &id);
        let keep = snapshot(&case.inst);
        let mut st = snapshot(&case.inst);
        let stale = st;
        // SAFETY: the instance's own state.
        assert_eq!(unsafe { (f.free_fmu_state)(case.inst.c, &mut st) }, OK);
        assert_ne!(stale, keep);
        let (fname, rc) = call(what, case.inst.c, stale);
        let log = case.inst.take_log();
        if cat.check(&id, rc, &[ERROR], &log, fname, &[]) {
            cat.check_state(&id, &case, Error);
        }
        // A state of instance A handed to instance B; A keeps it intact.
        let id = format!("{what} a state of another instance");
        let a = fmu.at(StepComplete, &format!("{id} (owner)"));
        let b = fmu.at(StepComplete, &id);
        let mut st = snapshot(&a.inst);
        let (fname, rc) = call(what, b.inst.c, st);
        let log = b.inst.take_log();
        if cat.check(&id, rc, &[ERROR], &log, fname, &[]) {
            cat.check_state(&id, &b, Error);
        }
        // SAFETY: A's own state.
        unsafe {
            assert_eq!(
                (f.set_fmu_state)(a.inst.c, st),
                OK,
                "{id}: the owner still has it: {:?}",
                a.inst.log()
            );
            assert_eq!((f.free_fmu_state)(a.inst.c, &mut st), OK);
        }
    }
    // Garbage: heap memory, a misaligned pointer, the instance itself as a state.
    for what in ["heap garbage", "misaligned", "the instance itself"] {
        let id = format!("SetFMUstate with {what}");
        let mut junk = vec![0x5Au8; 4096];
        cat.on(&id, StepComplete, "fmi2SetFMUstate", &[], |case| {
            let p: *mut c_void = match what {
                "heap garbage" => junk.as_mut_ptr() as *mut c_void,
                "misaligned" => junk[1..].as_mut_ptr() as *mut c_void,
                _ => case.inst.c,
            };
            // SAFETY: the handle is only looked up, never dereferenced.
            case.inst
                .call("fmi2SetFMUstate", |f, c| unsafe { (f.set_fmu_state)(c, p) })
        });
    }
    cat.finish();
}
