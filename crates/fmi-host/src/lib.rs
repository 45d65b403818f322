//! A hostile FMI 2.0 Co-Simulation host for the tests of every FMU of the workspace, a
//! dev-dependency of the FMU crates. It loads the FMU's binary (`lib<package>.so`, next to the
//! test binary) with `libloading` exactly as a C importer does, with the C types written from the
//! FMI 2.0 headers (`c_api`, not taken from the layer), logs through a logger written in C
//! (`src/logger.c`) that records each instance's lines, and reads the variables from the FMU's
//! own modelDescription.xml (`description`). Nothing here trusts the layer's Rust API, and
//! nothing here knows one FMU from another: what a crate's FMU is comes from that crate, at its
//! compile time, through [`fmu_under_test!`].
//!
//! A test binary of an FMU crate:
//!
//! ```ignore
//! fmi_host::fmu_under_test!();                 // defines fn fmu() -> &'static fmi_host::Fmu
//! fmi_host::generic_tests!(fmu);               // the categories that need nothing of the FMU
//! ```
//!
//! The categories: `suite` (pointers, value references, the log, panics), `values` (bad values,
//! bad arguments), `fmu_states` (serialized states, freed or foreign states), `state_machine`
//! (the standard's table, `fmi2_table`), `derivatives` (what canInterpolateInputs and
//! maxOutputDerivativeOrder promise).

pub mod c_api;
pub mod case;
pub mod category;
pub mod derivatives;
pub mod description;
pub mod fmi2_table;
pub mod fmu;
pub mod fmu_states;
pub mod inst;
pub mod log;
pub mod state_machine;
pub mod suite;
pub mod values;

pub use c_api::*;
pub use case::{Case, PANIC_CATEGORY, assert_in_state, snapshot, trigger_panic};
pub use category::{Category, Rng, name_words, panic_text, value_words, w};
pub use description::{ModelDescription, Var};
pub use fmi2_table::{A, St, St::*};
pub use fmu::{Fmu, Settings, Target};
pub use inst::{DT, Inst};
pub use log::{LogLine, Recorder, assert_no_violations, callbacks, slowest_call, violations};

/// The categories of bad calls and the state machine, which need nothing of the FMU but its XML,
/// as `#[test]` functions of the calling test binary; `$fmu` is the function
/// [`fmu_under_test!`] defined.
#[macro_export]
macro_rules! generic_tests {
    ($fmu:ident) => {
        $crate::generic_tests!(@tests $fmu;
            suite::null_component,
            suite::null_arrays,
            suite::unknown_and_wrong_type_value_references,
            suite::setting_what_may_not_be_set,
            suite::unknown_log_categories,
            suite::an_internal_panic_is_fatal_not_a_crash,
            suite::one_error_line_also_with_debug_logging_on,
            suite::the_trace_says_the_experiment_as_numbers,
            values::non_finite_inputs_and_parameters,
            values::bad_do_step_arguments,
            values::bad_instantiate_arguments,
            fmu_states::fmu_states_freed_twice_or_foreign,
            state_machine::the_table_lists_exactly_the_34_exported_functions,
            state_machine::every_function_in_every_state,
            state_machine::set_conditions_of_the_table,
            state_machine::set_fmu_state_recovers_from_error_bit_for_bit,
            derivatives::every_real_input_takes_a_first_derivative,
        );
    };
    (@tests $fmu:ident; $($module:ident::$test:ident,)*) => {
        $(
            #[test]
            fn $test() {
                $crate::$module::$test($fmu());
            }
        )*
    };
}
