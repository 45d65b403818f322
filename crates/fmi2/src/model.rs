//! The one trait between the layer and a model.

use crate::bytes::{StateReader, StateWriter};
use crate::variables::{ModelInfo, Variable};

/// What a model did with an input derivative ([`FmuModel::set_input_derivative`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Taken {
    /// It shapes the input over the next step.
    Used,
    /// The model has no use for it, for the reason given (the layer logs it at the debug
    /// category logAll).
    Ignored(&'static str),
}

/// Where a step that may stop at the model's first event ended ([`FmuModel::step_to_event`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reached {
    /// The end of the step.
    End,
    /// The model's first event after the step's start and before its end, at that time: the
    /// model is there, the event carried out.
    Event(f64),
}

/// What the FMI layer needs from a model.
///
/// The layer checks value references, types, causality, the lifecycle and the time; the model
/// sees only calls that are legal, with finite arguments, for variables of its own table.
/// Errors are messages that name the variable and the value; the layer logs them and returns
/// fmi2Error.
pub trait FmuModel: Clone + Send + Sized + 'static {
    /// Static description: variables (sorted by value reference), units, types, experiment.
    const INFO: &'static ModelInfo;
    /// The GUID of the XML, derived from `INFO` by `build.rs` and embedded in the binary.
    const GUID: &'static str;
    /// The instantiationToken of the FMI 3.0 modelDescription.xml (the GUID unless the model says
    /// otherwise).
    const TOKEN: &'static str = Self::GUID;

    /// A fresh model with every variable at its start value.
    fn new() -> Self;
    /// The start time of the experiment (fmi2SetupExperiment; the default experiment otherwise).
    fn setup(&mut self, t0: f64);
    /// Sets a parameter or an input (Real).
    fn set_real(&mut self, var: &Variable, value: f64) -> Result<(), String>;
    /// Sets a parameter or an input (Integer).
    fn set_integer(&mut self, var: &Variable, value: i32) -> Result<(), String>;
    /// Sets the `order`-th time derivative of a Real input, used over the next step; the layer
    /// passes only orders 1 to the model's `max_input_derivative_order`, for every Real input
    /// (canInterpolateInputs promises them all). A derivative the model has no use for (an input
    /// it holds constant over a step) is [`Taken::Ignored`], never an error.
    fn set_input_derivative(&mut self, var: &Variable, order: i32, value: f64) -> Result<Taken, String>;
    /// End of initialization: the parameters are fixed from now on and checked here.
    fn exit_initialization(&mut self) -> Result<(), String>;
    fn get_real(&mut self, var: &Variable) -> Result<f64, String>;
    fn get_integer(&mut self, var: &Variable) -> Result<i32, String>;
    /// Reads the values of `vrs` at once, where the model can do it without a lookup per value
    /// (its outputs after a step). The layer has checked the instance's state. The model writes
    /// only finite values of its own Real variables; at any other value reference or value it
    /// returns `false`, and the layer reads value by value (overwriting what was written) and says
    /// what is wrong. The default takes nothing.
    fn get_reals(&mut self, _vrs: &[u32], _out: &mut [f64]) -> bool {
        false
    }
    /// As [`FmuModel::get_reals`], for Integer variables.
    fn get_integers(&mut self, _vrs: &[u32], _out: &mut [i32]) -> bool {
        false
    }
    /// The `order`-th time derivative of a Real output at the current time; the layer asks only
    /// for orders 1 to the model's `max_output_derivative_order`.
    fn output_derivative(&mut self, var: &Variable, order: i32) -> Result<f64, String>;
    /// The model's own time, if it keeps one: the layer refuses a restored FMU state whose model
    /// time differs from the layer's clock.
    fn time(&self) -> Option<f64> {
        None
    }
    /// Advances from `t` to `t_end` (> t; the layer keeps the time).
    fn do_step(&mut self, t: f64, t_end: f64) -> Result<(), String>;
    /// As [`FmuModel::do_step`], but stops at the model's first event after `t`, if there is one
    /// before `t_end`: FMI 3.0's early return (section 4.1.3). A model without events takes the
    /// whole step (the default). An event at `t` itself, the step's start, is carried out there
    /// and does not stop the step.
    fn step_to_event(&mut self, t: f64, t_end: f64) -> Result<Reached, String> {
        self.do_step(t, t_end).map(|()| Reached::End)
    }
    /// Hands every model event since the last call to `sink` (one line each) and forgets it.
    fn drain_events(&mut self, sink: &mut dyn FnMut(&dyn std::fmt::Display));
    /// Appends the model's state in an explicit, versioned little-endian layout.
    fn write_state(&self, out: &mut StateWriter);
    /// The model from bytes written by `write_state`; anything else is an error.
    fn read_state(input: &mut StateReader<'_>) -> Result<Self, String>;
}
