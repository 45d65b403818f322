//! The interpreter's steps, FMU states, blobs and instantiation, and the deserializer target with
//! its helpers (the framing of a serialized state, the value references of the XML).

use super::*;

impl Interp {
    pub(super) fn do_step(&mut self, k: usize, inp: &mut Input) {
        let t0 = self.slots[k].t;
        let t = match inp.u8() {
            0..=220 => t0,
            221..=230 => t0 + 1e-13,
            231..=235 => t0 - 1e-3,
            236..=240 => t0 + 1e-3,
            241..=245 => f64::NAN,
            _ => inp.f64(),
        };
        let h = match inp.u8() {
            0..=150 => 1e-3,
            151..=180 => 1e-2,
            181..=200 => 0.1,
            201..=210 => 1.0,
            211..=215 => 0.0,
            216..=220 => -1e-3,
            221..=225 => f64::NAN,
            226..=228 => f64::INFINITY,
            229..=235 => 1e-9,
            236..=240 => 5.0,
            _ => {
                // bounded: an arbitrary step length is refused (tests/hostile/robust.rs)
                let x = inp.f64();
                if x.is_finite() { x % 100.0 } else { x }
            }
        };
        // SAFETY: a live instance.
        let rc = self.checked(k, "fmi2DoStep", |c| unsafe { fmi2DoStep(c, t, h, 1) });
        // fmi2Discard without fmi2Terminated = true makes FMPy retry forever (DESIGN s.4, pitfall
        // 7); this FMU never discards a step, so stepFailed is unreachable.
        assert_ne!(rc, DISCARD, "fmi2DoStep returned fmi2Discard");
        if rc == OK || rc == WARNING {
            let mut now = f64::NAN;
            // SAFETY: a live instance.
            let rc2 = self.checked(k, "fmi2GetRealStatus", |c| unsafe { fmi2GetRealStatus(c, 2, &mut now) });
            assert_eq!(rc2, OK);
            // The step was accepted, so t was the FMU's time within its tolerance, and the time
            // moved on from it (and from the shadow's time, where the shadow knows it).
            assert!(
                now.is_finite() && now > t - 1e-9 * t.abs().max(1.0) && (t0.is_nan() || now > t0),
                "time after a step from t = {t} (shadow {t0}): {now}"
            );
            self.slots[k].t = now;
            // every output is read after every successful step: never a NaN
            for vr in self.real_outputs.clone() {
                let mut v = f64::NAN;
                // SAFETY: a live instance, one element.
                let rc = self.checked(k, "fmi2GetReal", |c| unsafe { fmi2GetReal(c, &vr, 1, &mut v) });
                assert_eq!(rc, OK, "fmi2GetReal of output {vr} after a successful step");
                assert!(!v.is_nan(), "output vr {vr} is NaN after a step");
            }
        }
    }

    /// A state handle for slot `k`: one of its own, one of another instance, a freed one, NULL
    /// or garbage; and what is known of it.
    pub(super) fn some_state(&self, k: usize, inp: &mut Input) -> (usize, Meta) {
        let sel = inp.u8();
        let own = &self.slots[k].states;
        match sel {
            0..=199 if !own.is_empty() => own[sel as usize % own.len()],
            200..=219 => {
                let others: Vec<&(usize, Meta)> = self
                    .slots
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != k)
                    .flat_map(|(_, s)| s.states.iter())
                    .collect();
                if others.is_empty() {
                    (0, None)
                } else {
                    (others[sel as usize % others.len()].0, None)
                }
            }
            220..=239 if !self.freed.is_empty() => (self.freed[sel as usize % self.freed.len()], None),
            240..=247 => (0, None),
            248..=251 => (0x1000 + sel as usize * 8, None),
            _ => (self.slots[k].c as usize, None),
        }
    }

    /// Bytes for fmi2DeSerializeFMUstate: a stored serialization, mutated or not, or raw input.
    pub(super) fn blob(&self, inp: &mut Input) -> (Vec<u8>, Meta) {
        let sel = inp.u8();
        if self.blobs.is_empty() || sel >= 200 {
            let n = inp.u8() as usize * 4;
            return ((0..n).map(|_| inp.u8()).collect(), None);
        }
        let (b, meta) = &self.blobs[sel as usize % self.blobs.len()];
        let mut b = b.clone();
        match inp.u8() % 6 {
            0 | 1 => (b, *meta),
            2 => {
                let cut = inp.u32() as usize % (b.len() + 1);
                b.truncate(cut);
                (b, None)
            }
            3 => {
                for _ in 0..inp.u8() % 8 {
                    let i = inp.u32() as usize % b.len().max(1);
                    if let Some(x) = b.get_mut(i) {
                        *x ^= inp.u8() | 1;
                    }
                }
                (b, None)
            }
            4 => {
                // mutate and fix up the length and checksum so that the body parser runs
                for _ in 0..inp.u8() % 8 {
                    let i = inp.u32() as usize % b.len().max(1);
                    if let Some(x) = b.get_mut(i) {
                        *x = inp.u8();
                    }
                }
                fix_up(&mut b);
                (b, None)
            }
            _ => {
                b.extend((0..inp.u8()).map(|_| inp.u8()));
                fix_up(&mut b);
                (b, None)
            }
        }
    }

    pub(super) fn instantiate(&mut self, inp: &mut Input) {
        if self.slots.len() >= 4 {
            return;
        }
        let flaws = inp.u8();
        let bad = flaws >= 192; // a quarter of the calls get one flaw
        let which = flaws % 8;
        let name = CString::new(if bad && which == 1 { "" } else { "fuzz" }).unwrap();
        let wrong = CString::new("{not-the-guid}").unwrap();
        let guid = if bad && which == 2 {
            wrong.as_ptr()
        } else {
            self.guid.as_ptr()
        };
        let ty = if bad && which == 3 { inp.u8() as c_int - 128 } else { 1 };
        let ty = if bad && which == 3 && ty == 1 { 0 } else { ty };
        let mut env: Box<Counts> = Box::default();
        let mut cb = self.callbacks(&mut *env);
        if bad && which == 4 {
            cb.logger = None;
        }
        let res = CString::new("file:///tmp").unwrap();
        let res_p = if inp.u8() & 1 == 0 { null() } else { res.as_ptr() };
        let name_p = if bad && which == 5 { null() } else { name.as_ptr() };
        let guid_p = if bad && which == 6 { null() } else { guid };
        let cb_p: *const Callbacks = if bad && which == 7 { null() } else { &*cb };
        let logging = inp.u8() as c_int & 1;
        self.calls += 1;
        // SAFETY: strings and callbacks valid (or NULL) during the call; cb and env outlive the
        // instance (kept in its slot).
        let c = unsafe { fmi2Instantiate(name_p, ty, guid_p, res_p, cb_p, 0, logging) };
        let is_bad = bad && which != 0;
        assert_eq!(
            c.is_null(),
            is_bad,
            "fmi2Instantiate flaw {which} (bad = {is_bad}) gave {c:?}"
        );
        assert_eq!(env.violations, 0);
        if c.is_null() {
            // logged once where there was a logger
            if !(which == 4 || which == 7) {
                assert_eq!(
                    env.by_status[3], 1,
                    "a refused fmi2Instantiate logs one error line: {env:?}"
                );
            }
            return;
        }
        assert_eq!(env.by_status[3] + env.by_status[4], 0);
        self.slots.push(Slot {
            c,
            env,
            _cb: cb,
            _name: name,
            life: Some(St::Instantiated),
            t: self.default_start,
            states: Vec::new(),
            errors_logged: Some(true),
        });
    }
}

/// FNV-1a, 64 bit (the published algorithm: offset basis 0xcbf29ce484222325, prime 0x100000001b3).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Makes mutated bytes pass the outer framing of the serialized layout (total length at bytes
/// 20..28, FNV-1a checksum of everything before the last 8 bytes), so that the fuzzer reaches the
/// parser of the body. Written from the layout of crates/fmi2/src/fmu_state.rs; harmless if it changes
/// (the bytes are then just refused earlier).
pub fn fix_up(b: &mut [u8]) {
    if b.len() < 36 {
        return;
    }
    let n = b.len() as u64;
    b[20..28].copy_from_slice(&n.to_le_bytes());
    let at = b.len() - 8;
    let sum = fnv1a64(&b[..at]);
    b[at..].copy_from_slice(&sum.to_le_bytes());
}

/// The deserializer target: instance in a legal state, then the bytes (framing fixed up on odd
/// first byte), then, if accepted, restore the state and step: outputs finite or a clean error.
pub fn deserialize_target(logger: LoggerFn, md: &str, data: &[u8]) {
    let mut it = Interp::new(logger, md);
    let mut warm = Input::new(&[0, 0, 0, 0]);
    it.instantiate(&mut warm);
    assert_eq!(it.slots.len(), 1);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(
            it.checked(0, "fmi2SetupExperiment", |c| fmi2SetupExperiment(
                c, 0, 0.0, 0.0, 0, 0.0
            )),
            OK
        );
        assert_eq!(
            it.checked(0, "fmi2EnterInitializationMode", |c| fmi2EnterInitializationMode(c)),
            OK
        );
        assert_eq!(
            it.checked(0, "fmi2ExitInitializationMode", |c| fmi2ExitInitializationMode(c)),
            OK
        );
    }
    let mut bytes = data.get(1..).unwrap_or_default().to_vec();
    if data.first().is_some_and(|b| b & 1 == 1) {
        fix_up(&mut bytes);
    }
    let mut p: *mut c_void = null_mut();
    // SAFETY: live instance, bytes valid.
    let rc = it.checked(0, "fmi2DeSerializeFMUstate", |c| unsafe {
        fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut p)
    });
    if rc != OK {
        assert!(p.is_null());
        return;
    }
    it.slots[0].states.push((p as usize, None));
    // SAFETY: live instance, our state.
    let rc = it.checked(0, "fmi2SetFMUstate", |c| unsafe { fmi2SetFMUstate(c, p) });
    if rc != OK {
        return;
    }
    it.slots[0].life = None;
    let mut t = f64::NAN;
    // SAFETY: live instance.
    let rc = it.checked(0, "fmi2GetRealStatus", |c| unsafe { fmi2GetRealStatus(c, 2, &mut t) });
    if rc == OK {
        it.slots[0].t = t;
        let mut inp = Input::new(&[0, 0, 0, 0]);
        it.do_step(0, &mut inp);
    }
    for vr in it.real_outputs.clone() {
        let mut v = f64::NAN;
        // SAFETY: live instance, one element.
        let rc = it.checked(0, "fmi2GetReal", |c| unsafe { fmi2GetReal(c, &vr, 1, &mut v) });
        if rc == OK {
            assert!(!v.is_nan(), "NaN output {vr} from a deserialized state");
        } else {
            break;
        }
    }
}

/// The GUID and the value references of the Real outputs, from modelDescription.xml.
pub fn model_description(xml: &str) -> (String, Vec<u32>) {
    let attr = |tag: &str, k: &str| -> Option<String> {
        let key = format!(" {k}=\"");
        let i = tag.find(&key)? + key.len();
        Some(tag[i..i + tag[i..].find('"')?].to_string())
    };
    let head = &xml[xml.find("<fmiModelDescription").expect("fmiModelDescription")..];
    let guid = attr(&head[..head.find('>').unwrap()], "guid").expect("guid");
    let mut outs = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find("<ScalarVariable") {
        rest = &rest[i + 1..];
        let tag = &rest[..rest.find('>').unwrap()];
        let body = &rest[rest.find('>').unwrap() + 1..];
        let child = body.trim_start();
        if attr(tag, "causality").as_deref() == Some("output") && child.starts_with("<Real") {
            outs.push(attr(tag, "valueReference").unwrap().parse().unwrap());
        }
    }
    (guid, outs)
}
