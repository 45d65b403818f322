//! The drill string's tests, one test binary: natural frequencies against closed forms, the
//! exact step against an RK4 of the equations written out by hand, steady states against their
//! algebraic forms, the momentum of an impulse, the allocation-free paths against their
//! definitions, and every invalid parameter, input and state refused by name.

mod errors;
mod fast_paths;
mod frequencies;
mod impulse;
mod propagation;
mod steady;
