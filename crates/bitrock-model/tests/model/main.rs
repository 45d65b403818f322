//! The bit-rock laws' tests, one test binary: law 0 (Karnopp/Stribeck) and law 1 (cutting and
//! wear flats) against their closed forms, and the state in parts round trips.

mod karnopp;
mod rgd;
mod state;
