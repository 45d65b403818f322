//! The layer alone, on a model of its own: a panic inside the model's step is caught at the
//! export, fmi2Fatal with one line at logStatusFatal, and never unwinds into the host, the
//! instance refusing everything after; the capabilities the model declares are those of its XML,
//! and the layer refuses what it does not declare. The host's C logger (`fmi_host`) records what
//! the layer logs.

use fmi_host::{CallbackFunctions, Recorder, assert_no_violations, callbacks};
use fmi2::ffi::*;

/// A model whose step panics: the generic layer turns the panic into fmi2Fatal.
#[derive(Clone)]
struct Panicky;

static NO_VARIABLES: [fmi2::Variable; 0] = [];
static PANICKY_INFO: fmi2::ModelInfo = fmi2::ModelInfo {
    model_name: "Panicky",
    model_identifier: "Panicky",
    description: "",
    author: "",
    version: "0",
    generation_tool: "",
    default_start: 0.0,
    default_stop: 1.0,
    default_step: 0.1,
    capabilities: fmi2::variables::Capabilities {
        variable_step: true,
        max_input_derivative_order: 0,
        max_output_derivative_order: 0,
        get_and_set_state: false,
        serialize_state: false,
    },
    units: &[],
    types: &[],
    variables: &NO_VARIABLES,
};

impl fmi2::FmuModel for Panicky {
    const INFO: &'static fmi2::ModelInfo = &PANICKY_INFO;
    const GUID: &'static str = "{panicky}";
    fn new() -> Self {
        Panicky
    }
    fn setup(&mut self, _t0: f64) {}
    fn set_real(&mut self, _: &fmi2::Variable, _: f64) -> Result<(), String> {
        Ok(())
    }
    fn set_integer(&mut self, _: &fmi2::Variable, _: i32) -> Result<(), String> {
        Ok(())
    }
    fn set_input_derivative(&mut self, _: &fmi2::Variable, _: i32, _: f64) -> Result<fmi2::Taken, String> {
        Ok(fmi2::Taken::Used)
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn get_real(&mut self, _: &fmi2::Variable) -> Result<f64, String> {
        Ok(0.0)
    }
    fn get_integer(&mut self, _: &fmi2::Variable) -> Result<i32, String> {
        Ok(0)
    }
    fn output_derivative(&mut self, _: &fmi2::Variable, _: i32) -> Result<f64, String> {
        Ok(0.0)
    }
    fn do_step(&mut self, _t: f64, _t_end: f64) -> Result<(), String> {
        panic!("deliberate panic inside a step")
    }
    fn drain_events(&mut self, _: &mut dyn FnMut(&dyn std::fmt::Display)) {}
    fn write_state(&self, _: &mut fmi2::StateWriter) {}
    fn read_state(_: &mut fmi2::StateReader<'_>) -> Result<Self, String> {
        Ok(Panicky)
    }
}

#[test]
fn a_panic_inside_the_model_is_fmi2_fatal_and_never_unwinds_into_the_host() {
    // The export macro's functions run every call through `with`; a second model in this test
    // binary cannot have C symbols of its own, so the test calls `with` as they do.
    use fmi2::exports::with;
    let rec = Recorder::new();
    let cb = callbacks(&rec);
    // SAFETY: the host's callbacks are the C struct of fmi2FunctionTypes.h, field for field.
    let cb = unsafe { &*(&*cb as *const CallbackFunctions as *const fmi2CallbackFunctions) };
    let inst = fmi2::Instance::<Panicky>::instantiate(Some("p"), fmi2CoSimulation, Some("{panicky}"), Some(cb), false)
        .expect("instantiate");
    let c = Box::into_raw(inst) as fmi2Component;
    // SAFETY: c is the instance just made, freed once at the end.
    unsafe {
        let call =
            |f: &str, body: fn(&mut fmi2::Instance<Panicky>) -> Result<(), fmi2Status>| with::<Panicky>(c, f, body);
        assert_eq!(
            call("fmi2EnterInitializationMode", |i| i.enter_initialization_mode()),
            fmi2Status::fmi2OK
        );
        assert_eq!(
            call("fmi2ExitInitializationMode", |i| i.exit_initialization_mode()),
            fmi2Status::fmi2OK
        );
        assert_eq!(call("fmi2DoStep", |i| i.do_step(0.0, 0.1)), fmi2Status::fmi2Fatal);
        // Fatal: nothing but fmi2FreeInstance.
        assert_eq!(call("fmi2Reset", |i| i.reset()), fmi2Status::fmi2Error);
        drop(Box::from_raw(c as *mut fmi2::Instance<Panicky>));
    }
    let lines = rec.take();
    assert_eq!(lines[0].status, fmi2Status::fmi2Fatal as i32);
    assert_eq!(lines[0].category, "logStatusFatal");
    assert!(
        lines[0].text.contains("fmi2DoStep") && lines[0].text.contains("deliberate panic"),
        "{lines:?}"
    );
    assert_no_violations();
}

/// A model declares its capabilities; the layer writes them into the XML and refuses what the
/// model does not declare (here FMU states, for the test model that declares none).
#[test]
fn capabilities_come_from_the_model_and_the_layer_keeps_to_them() {
    let xml = fmi2::xml::model_description(&PANICKY_INFO, "{panicky}");
    for attr in [
        r#"canHandleVariableCommunicationStepSize="true""#,
        r#"canInterpolateInputs="false""#,
        r#"maxOutputDerivativeOrder="0""#,
        r#"canGetAndSetFMUstate="false""#,
        r#"canSerializeFMUstate="false""#,
    ] {
        assert!(xml.contains(attr), "{attr} missing from\n{xml}");
    }
    let rec = Recorder::new();
    let cb = callbacks(&rec);
    // SAFETY: the host's callbacks are the C struct of fmi2FunctionTypes.h, field for field.
    let cb = unsafe { &*(&*cb as *const CallbackFunctions as *const fmi2CallbackFunctions) };
    let mut inst =
        fmi2::Instance::<Panicky>::instantiate(Some("p"), fmi2CoSimulation, Some("{panicky}"), Some(cb), false)
            .expect("instantiate");
    assert_eq!(inst.get_fmu_state(None), Err(fmi2Status::fmi2Error));
    let lines = rec.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        lines[0].text.contains("fmi2GetFMUstate") && lines[0].text.contains("canGetAndSetFMUstate = false"),
        "{lines:?}"
    );
    assert_no_violations();
}
