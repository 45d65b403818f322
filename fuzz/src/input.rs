//! The fuzz input: the byte stream the interpreter reads its calls and arguments from, and the
//! interesting values it picks among.

/// Interesting Reals: physical values of Table 2, boundaries, non-finite values.
pub const F64S: [f64; 30] = [
    0.0,
    1.0,
    -1.0,
    1e-3,
    0.5,
    std::f64::consts::PI,
    1e5,
    1e4,
    60.8,
    9.5e5,
    0.081,
    0.19,
    std::f64::consts::FRAC_PI_4,
    std::f64::consts::FRAC_PI_2,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e-9,
    1e9,
    -0.0,
    2.0,
    1e12,
    1.11e4,
    8e4,
    0.1887,
];

pub const CATEGORIES: [&str; 10] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
    "",
    "bogus",
    "%s%n%s",
    "LOGALL",
];

/// The byte stream, read from the front; zeros once exhausted.
pub struct Input<'a> {
    d: &'a [u8],
    i: usize,
}

impl<'a> Input<'a> {
    pub fn new(d: &'a [u8]) -> Self {
        Self { d, i: 0 }
    }
    pub fn done(&self) -> bool {
        self.i >= self.d.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.d.get(self.i).copied().unwrap_or(0);
        self.i += 1;
        b
    }
    pub fn bytes<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        for b in out.iter_mut() {
            *b = self.u8();
        }
        out
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.bytes())
    }
    /// A value reference: mostly small (the table's range), sometimes anything.
    pub fn vr(&mut self) -> u32 {
        match self.u8() {
            b @ 0..=199 => (b % 48) as u32,
            200..=250 => self.u32(),
            _ => u32::MAX,
        }
    }
    pub fn f64(&mut self) -> f64 {
        let s = self.u8() as usize;
        if s < F64S.len() * 7 {
            F64S[s % F64S.len()]
        } else {
            f64::from_le_bytes(self.bytes())
        }
    }
    /// A count of array elements, 0..=8.
    pub fn n(&mut self) -> usize {
        (self.u8() % 9) as usize
    }
}
