//! The model's tests, one test binary: the physics of the paper against closed forms, a second
//! method (an order-32 Taylor integrator, `common::reference`) and the paper's scenarios; the screw
//! model against its own reference; the energy accounting; step-size independence; robustness and
//! the bounded work of a call. `common` holds the paper's data by hand and the references.
#![allow(non_snake_case)]

mod bounded_work;
mod closed_form;
mod common;
mod energy;
mod energy_accounting;
mod events;
mod expm;
mod impulse;
mod paper;
mod params;
mod reference;
mod robustness;
mod rock_slopes;
mod screw;
mod screw_compare;
mod screw_reference;
mod step_independence;
mod top_inertia;
