//! Tests of the instance logic with a small integrator model and an in-memory logger.

use crate::instance::{Instance, StatusKind, StatusValue};
use crate::lifecycle::{ALL_FUNCTIONS, ALL_STATES, Function, LifeCycle};
use crate::logging::{Logger, Sink, Status};
use crate::{Events, Experiment, Fmu, InstantiationContext, ModelError, StepOutcome};
use model_description::info::{ModelInfo, StartValue, VariableInfo};
use model_description::{Causality, Initial, ValueKind, Variability};
use serde::{Deserialize, Serialize};

/// y' = k u, with a panic switch and a terminate switch to exercise the boundary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Integrator {
    u: f64,
    y: f64,
    y0: f64,
    k: f64,
    panic_at: f64,
    terminate_at: f64,
    label: String,
    count: i32,
    enabled: bool,
}

const U: u32 = 0;
const Y: u32 = 1;
const Y0: u32 = 2;
const K: u32 = 3;
const PANIC_AT: u32 = 4;
const TERMINATE_AT: u32 = 5;

fn real(
    name: &'static str,
    vr: u32,
    causality: Causality,
    variability: Variability,
    start: Option<f64>,
) -> VariableInfo {
    VariableInfo {
        name,
        value_reference: vr,
        kind: ValueKind::Real,
        causality,
        variability,
        initial: if causality == Causality::Output {
            Some(Initial::Calculated)
        } else {
            None
        },
        start: start.map(StartValue::Real),
        min: None,
        max: None,
    }
}

static VARIABLES: std::sync::LazyLock<Vec<VariableInfo>> = std::sync::LazyLock::new(|| {
    let mut k = real(
        "k",
        K,
        Causality::Parameter,
        Variability::Tunable,
        Some(1.0),
    );
    k.min = Some(0.0);
    k.max = Some(10.0);
    let mut variables = vec![
        real("u", U, Causality::Input, Variability::Continuous, Some(0.0)),
        real("y", Y, Causality::Output, Variability::Continuous, None),
        real(
            "y0",
            Y0,
            Causality::Parameter,
            Variability::Fixed,
            Some(0.0),
        ),
        k,
        real(
            "panic_at",
            PANIC_AT,
            Causality::Parameter,
            Variability::Tunable,
            Some(1e9),
        ),
        real(
            "terminate_at",
            TERMINATE_AT,
            Causality::Parameter,
            Variability::Tunable,
            Some(1e9),
        ),
        VariableInfo {
            name: "count",
            value_reference: 0,
            kind: ValueKind::Integer,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: None,
            start: Some(StartValue::Integer(0)),
            min: Some(0.0),
            max: Some(5.0),
        },
        VariableInfo {
            name: "enabled",
            value_reference: 0,
            kind: ValueKind::Boolean,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: None,
            start: Some(StartValue::Boolean(true)),
            min: None,
            max: None,
        },
        VariableInfo {
            name: "label",
            value_reference: 0,
            kind: ValueKind::String,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: None,
            start: Some(StartValue::String("")),
            min: None,
            max: None,
        },
    ];
    variables.sort_by_key(|v| (v.kind, v.value_reference));
    variables
});

static INFO: std::sync::LazyLock<ModelInfo> = std::sync::LazyLock::new(|| ModelInfo {
    model_identifier: "Integrator",
    guid: "{test-guid}",
    variables: VARIABLES.as_slice(),
    log_categories: &["logEvents", "logCalls", "logStatusError"],
    by_reference: [None; 4],
});

impl Fmu for Integrator {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn instantiate(_: &InstantiationContext) -> Result<Self, ModelError> {
        Ok(Integrator {
            u: 0.0,
            y: 0.0,
            y0: 0.0,
            k: 1.0,
            panic_at: 1e9,
            terminate_at: 1e9,
            label: String::new(),
            count: 0,
            enabled: true,
        })
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        Ok(match vr {
            U => self.u,
            Y => self.y,
            Y0 => self.y0,
            K => self.k,
            PANIC_AT => self.panic_at,
            TERMINATE_AT => self.terminate_at,
            _ => return Err(ModelError::new("no such variable")),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        match vr {
            U => self.u = value,
            Y0 => self.y0 = value,
            K => self.k = value,
            PANIC_AT => self.panic_at = value,
            TERMINATE_AT => self.terminate_at = value,
            _ => return Err(ModelError::new("no such variable")),
        }
        Ok(())
    }

    fn get_integer(&self, _: u32) -> Result<i32, ModelError> {
        Ok(self.count)
    }
    fn set_integer(&mut self, _: u32, value: i32) -> Result<(), ModelError> {
        self.count = value;
        Ok(())
    }
    fn get_boolean(&self, _: u32) -> Result<bool, ModelError> {
        Ok(self.enabled)
    }
    fn set_boolean(&mut self, _: u32, value: bool) -> Result<(), ModelError> {
        self.enabled = value;
        Ok(())
    }
    fn get_string(&self, _: u32) -> Result<String, ModelError> {
        Ok(self.label.clone())
    }
    fn set_string(&mut self, _: u32, value: &str) -> Result<(), ModelError> {
        self.label = value.to_string();
        Ok(())
    }

    fn enter_initialization_mode(&mut self, _: &Experiment) -> Result<(), ModelError> {
        self.y = self.y0;
        Ok(())
    }

    fn exit_initialization_mode(&mut self, _: &Experiment) -> Result<(), ModelError> {
        self.y = self.y0;
        Ok(())
    }

    fn do_step(
        &mut self,
        time: f64,
        step: f64,
        events: &mut Events,
    ) -> Result<StepOutcome, ModelError> {
        if time >= self.panic_at {
            panic!("deliberate panic at t = {time}");
        }
        if time >= self.terminate_at {
            return Ok(StepOutcome::Terminate(
                "the integrator reached its end".into(),
            ));
        }
        self.y += self.k * self.u * step;
        events.report(|| format!("stepped to {}", time + step));
        Ok(StepOutcome::Completed)
    }
}

fn new_instance() -> Instance<Integrator> {
    let logger = Logger::new(
        Sink::Memory(Vec::new()),
        "test",
        false,
        Integrator::info().log_categories,
    );
    Instance::instantiate(logger, Some("test"), true, Some("{test-guid}"), None)
        .expect("instantiates")
}

fn stepping() -> Instance<Integrator> {
    let mut instance = new_instance();
    instance.setup_experiment(None, 0.0, Some(10.0)).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}

fn last_error(instance: &Instance<Integrator>) -> String {
    instance
        .logger
        .messages()
        .iter()
        .rev()
        .find(|(status, _, _)| *status >= Status::Error)
        .map(|(_, _, message)| message.clone())
        .unwrap_or_default()
}

#[test]
fn instantiate_refuses_wrong_guid_null_name_and_model_exchange() {
    let categories = Integrator::info().log_categories;
    let logger = || Logger::new(Sink::Memory(Vec::new()), "t", false, categories);
    assert!(
        Instance::<Integrator>::instantiate(logger(), Some("t"), true, Some("{other}"), None)
            .is_none()
    );
    assert!(
        Instance::<Integrator>::instantiate(logger(), None, true, Some("{test-guid}"), None)
            .is_none()
    );
    assert!(
        Instance::<Integrator>::instantiate(logger(), Some(""), true, Some("{test-guid}"), None)
            .is_none()
    );
    assert!(
        Instance::<Integrator>::instantiate(logger(), Some("t"), false, Some("{test-guid}"), None)
            .is_none()
    );
    assert!(Instance::<Integrator>::instantiate(logger(), Some("t"), true, None, None).is_none());
}

#[test]
fn a_normal_run_integrates_and_keeps_time() {
    let mut instance = stepping();
    instance.set_real(&[U], &[2.0]).unwrap();
    let mut t = 0.0;
    for n in 0..100 {
        instance.do_step(t, 0.1).unwrap();
        t = (n + 1) as f64 * 0.1;
    }
    let mut y = [0.0];
    instance.get_real(&[Y], &mut y).unwrap();
    assert!((y[0] - 20.0).abs() < 1e-12, "{}", y[0]);
    assert_eq!(instance.time(), 10.0);
}

#[test]
fn every_function_is_refused_in_every_state_the_table_forbids() {
    for &state in ALL_STATES {
        for &function in ALL_FUNCTIONS {
            if function.allowed_in(state) {
                continue;
            }
            let mut instance = instance_in(state);
            let status = call_any(&mut instance, function);
            assert_eq!(status, Status::Error, "{function:?} in {state:?}");
            if state != LifeCycle::Fatal {
                assert_eq!(
                    instance.state(),
                    LifeCycle::Error,
                    "{function:?} in {state:?}"
                );
                assert!(
                    last_error(&instance).contains("Illegal call sequence"),
                    "{function:?} in {state:?}"
                );
            }
        }
    }
}

/// An instance driven into `state` by legal calls.
fn instance_in(state: LifeCycle) -> Instance<Integrator> {
    let mut instance = new_instance();
    match state {
        LifeCycle::Instantiated => {}
        LifeCycle::InitializationMode => instance.enter_initialization_mode().unwrap(),
        LifeCycle::StepComplete => instance = stepping(),
        LifeCycle::StepFailed => {
            instance = stepping();
            instance.set_real(&[TERMINATE_AT], &[0.0]).unwrap();
            assert_eq!(instance.do_step(0.0, 0.1), Ok(Status::Discard));
        }
        LifeCycle::Terminated => {
            instance = stepping();
            instance.terminate().unwrap();
        }
        LifeCycle::Error => {
            let _ = instance.do_step(0.0, 0.1);
        }
        LifeCycle::Fatal => instance.fatal(Function::DoStep, "test"),
    }
    assert_eq!(instance.state(), state);
    instance
}

/// Calls `function` with harmless arguments; the status it answers.
fn call_any(instance: &mut Instance<Integrator>, function: Function) -> Status {
    let status = |r: Result<(), Status>| r.err().unwrap_or(Status::Ok);
    match function {
        Function::SetDebugLogging => status(instance.set_debug_logging(true, &[])),
        Function::FreeInstance => status(instance.call(Function::FreeInstance, |_| Ok(()))),
        Function::SetupExperiment => status(instance.setup_experiment(None, 0.0, None)),
        Function::EnterInitializationMode => status(instance.enter_initialization_mode()),
        Function::ExitInitializationMode => status(instance.exit_initialization_mode()),
        Function::Terminate => status(instance.terminate()),
        Function::Reset => status(instance.reset()),
        Function::GetReal => status(instance.get_real(&[Y], &mut [0.0])),
        Function::GetInteger => status(instance.get_integer(&[0], &mut [0])),
        Function::GetBoolean => status(instance.get_boolean(&[0], &mut [false])),
        Function::GetString => status(instance.get_string(&[0]).map(|_| ())),
        Function::SetReal => status(instance.set_real(&[U], &[1.0])),
        Function::SetInteger => status(instance.set_integer(&[0], &[1])),
        Function::SetBoolean => status(instance.set_boolean(&[0], &[1])),
        Function::SetString => status(instance.set_string(&[0], &[Some("x")])),
        Function::GetFmuState => status(instance.get_fmu_state(None).map(|_| ())),
        Function::SetFmuState => status(instance.set_fmu_state(1)),
        Function::FreeFmuState => status(instance.free_fmu_state(1)),
        Function::SerializedFmuStateSize | Function::SerializeFmuState => {
            status(instance.serialize_fmu_state(function, 1).map(|_| ()))
        }
        Function::DeSerializeFmuState => {
            status(instance.deserialize_fmu_state(&[], None).map(|_| ()))
        }
        Function::DoStep => {
            let t = instance.time();
            instance
                .do_step(t, 0.1)
                .map(|_| ())
                .err()
                .unwrap_or(Status::Ok)
        }
        Function::GetStatus | Function::GetIntegerStatus | Function::GetStringStatus => status(
            instance
                .get_status(function, StatusKind::DoStepStatus)
                .map(|_| ()),
        ),
        Function::GetRealStatus => status(
            instance
                .get_status(function, StatusKind::LastSuccessfulTime)
                .map(|_| ()),
        ),
        Function::GetBooleanStatus => status(
            instance
                .get_status(function, StatusKind::Terminated)
                .map(|_| ()),
        ),
        _ => instance.unsupported(function, "not supported"),
    }
}

#[test]
fn bad_value_references_and_types_are_errors_naming_the_reference() {
    let mut instance = stepping();
    assert_eq!(instance.get_real(&[99], &mut [0.0]), Err(Status::Error));
    assert!(
        last_error(&instance).contains("value reference 99"),
        "{}",
        last_error(&instance)
    );
    let mut instance = stepping();
    // Integer 0 exists, Integer 7 does not.
    assert_eq!(instance.set_integer(&[7], &[1]), Err(Status::Error));
    assert!(
        last_error(&instance).contains("Integer"),
        "{}",
        last_error(&instance)
    );
}

#[test]
fn non_finite_and_out_of_range_values_are_refused_and_change_nothing() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut instance = stepping();
        assert_eq!(instance.set_real(&[U, K], &[3.0, bad]), Err(Status::Error));
        assert!(
            last_error(&instance).contains("\"k\""),
            "{}",
            last_error(&instance)
        );
        assert_eq!(
            instance.model().u,
            0.0,
            "a rejected call must not apply its first value"
        );
    }
    let mut instance = stepping();
    assert_eq!(instance.set_real(&[K], &[11.0]), Err(Status::Error));
    assert!(
        last_error(&instance).contains("above its max 10"),
        "{}",
        last_error(&instance)
    );
    let mut instance = new_instance();
    assert_eq!(instance.set_integer(&[0], &[6]), Err(Status::Error));
    let mut instance = new_instance();
    assert_eq!(instance.set_boolean(&[0], &[2]), Err(Status::Error));
    let mut instance = new_instance();
    assert_eq!(instance.set_string(&[0], &[None]), Err(Status::Error));
}

#[test]
fn fixed_parameters_and_outputs_cannot_be_set_while_stepping() {
    let mut instance = stepping();
    assert_eq!(instance.set_real(&[Y0], &[1.0]), Err(Status::Error));
    assert!(
        last_error(&instance).contains("fixed parameter"),
        "{}",
        last_error(&instance)
    );
    let mut instance = stepping();
    assert_eq!(instance.set_real(&[Y], &[1.0]), Err(Status::Error));
    let mut instance = stepping();
    assert_eq!(
        instance.set_real(&[K], &[2.0]),
        Ok(()),
        "tunable parameters may change"
    );
    let mut instance = new_instance();
    assert_eq!(instance.set_real(&[Y0], &[1.0]), Ok(()));
}

#[test]
fn do_step_checks_time_step_and_stop_time() {
    let mut instance = stepping();
    assert_eq!(instance.do_step(0.0, 0.0), Err(Status::Error));
    let mut instance = stepping();
    assert_eq!(instance.do_step(0.0, -0.1), Err(Status::Error));
    let mut instance = stepping();
    assert_eq!(instance.do_step(0.0, f64::NAN), Err(Status::Error));
    let mut instance = stepping();
    assert_eq!(instance.do_step(0.5, 0.1), Err(Status::Error));
    assert!(
        last_error(&instance).contains("not the FMU's time"),
        "{}",
        last_error(&instance)
    );
    let mut instance = stepping();
    assert_eq!(instance.do_step(0.0, 10.5), Err(Status::Error));
    assert!(
        last_error(&instance).contains("stop time"),
        "{}",
        last_error(&instance)
    );
    // fmpy's own arithmetic: a point off by a few ulp is the same point.
    let mut instance = stepping();
    instance.do_step(0.0, 0.1).unwrap();
    instance.do_step(0.1, 0.2).unwrap();
    assert_eq!(instance.do_step(0.30000000000000004, 0.05), Ok(Status::Ok));
    assert_eq!(
        instance.do_step(0.35000000000000003, 9.65),
        Ok(Status::Ok),
        "ends exactly at the stop time"
    );
}

#[test]
fn discard_comes_only_with_terminated_true() {
    let mut instance = stepping();
    instance.set_real(&[TERMINATE_AT], &[0.2]).unwrap();
    assert_eq!(instance.do_step(0.0, 0.1), Ok(Status::Ok));
    assert_eq!(instance.do_step(0.1, 0.1), Ok(Status::Ok));
    assert_eq!(instance.do_step(0.2, 0.1), Ok(Status::Discard));
    assert_eq!(
        instance.get_status(Function::GetBooleanStatus, StatusKind::Terminated),
        Ok(StatusValue::Boolean(true))
    );
    assert_eq!(
        instance.get_status(Function::GetRealStatus, StatusKind::LastSuccessfulTime),
        Ok(StatusValue::Real(0.2))
    );
    assert_eq!(instance.state(), LifeCycle::StepFailed);
    assert_eq!(instance.terminate(), Ok(()));
}

#[test]
fn fmu_state_round_trip_gives_an_identical_continuation() {
    let mut instance = stepping();
    instance.set_real(&[U], &[0.7]).unwrap();
    for n in 0..10 {
        instance.do_step(n as f64 * 0.1, 0.1).unwrap();
    }
    let handle = instance.get_fmu_state(None).unwrap();
    let bytes = instance
        .serialize_fmu_state(Function::SerializeFmuState, handle)
        .unwrap();
    let mut reference = Vec::new();
    for n in 10..20 {
        instance.do_step(n as f64 * 0.1, 0.1).unwrap();
        reference.push(instance.model().y);
    }
    // Restore from the deserialised copy, in a fresh instance.
    let mut other = new_instance();
    let restored = other.deserialize_fmu_state(&bytes, None).unwrap();
    other.set_fmu_state(restored).unwrap();
    assert_eq!(other.state(), LifeCycle::StepComplete);
    let mut continuation = Vec::new();
    for n in 10..20 {
        other.do_step(n as f64 * 0.1, 0.1).unwrap();
        continuation.push(other.model().y);
    }
    assert_eq!(continuation, reference, "bit-for-bit identical");
    // Roll back and redo with a smaller step: time follows the state.
    instance.set_fmu_state(handle).unwrap();
    assert_eq!(instance.time(), 1.0);
    instance.do_step(1.0, 0.05).unwrap();
    instance.free_fmu_state(handle).unwrap();
    assert_eq!(
        instance.set_fmu_state(handle),
        Err(Status::Error),
        "a freed state is gone"
    );
}

#[test]
fn corrupt_and_foreign_state_buffers_are_errors() {
    let mut instance = stepping();
    let handle = instance.get_fmu_state(None).unwrap();
    let mut bytes = instance
        .serialize_fmu_state(Function::SerializeFmuState, handle)
        .unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0x20;
    assert_eq!(
        instance.deserialize_fmu_state(&bytes, None),
        Err(Status::Error)
    );
    assert!(
        last_error(&instance).contains("corrupt"),
        "{}",
        last_error(&instance)
    );
    let mut instance = stepping();
    assert_eq!(
        instance.deserialize_fmu_state(b"\x00\x01garbage", None),
        Err(Status::Error)
    );
    let mut instance = stepping();
    assert_eq!(instance.set_fmu_state(0xdead), Err(Status::Error));
}

#[test]
fn reset_returns_to_start_values() {
    let mut instance = stepping();
    instance.set_real(&[U, K], &[1.0, 3.0]).unwrap();
    instance.do_step(0.0, 1.0).unwrap();
    instance.reset().unwrap();
    assert_eq!(instance.state(), LifeCycle::Instantiated);
    assert_eq!(
        instance.model(),
        &Integrator::instantiate(&InstantiationContext::default()).unwrap()
    );
    // And an instance in the error state can be reset too.
    let _ = instance.do_step(0.0, 1.0);
    assert_eq!(instance.state(), LifeCycle::Error);
    assert_eq!(instance.reset(), Ok(()));
}

#[test]
fn debug_logging_categories() {
    let mut instance = stepping();
    assert_eq!(
        instance.set_debug_logging(true, &["logNothing"]),
        Err(Status::Error)
    );
    let mut instance = stepping();
    instance.set_debug_logging(true, &["logEvents"]).unwrap();
    instance.do_step(0.0, 0.1).unwrap();
    let messages = instance.logger.messages();
    assert!(
        messages
            .iter()
            .any(|(s, c, m)| *s == Status::Ok && c == "logEvents" && m.contains("stepped"))
    );
    assert!(
        !messages.iter().any(|(_, c, _)| c == "logCalls"),
        "logCalls stays off"
    );
    instance.set_debug_logging(false, &[]).unwrap();
    let before = instance.logger.messages().len();
    instance.do_step(0.1, 0.1).unwrap();
    assert_eq!(instance.logger.messages().len(), before, "all off");
}

#[test]
fn a_model_panic_is_not_an_answer_of_the_instance_logic() {
    // The panic itself is caught in ffi::with_instance (tested through the C ABI); here the
    // fatal state is checked to refuse everything but freeing.
    let mut instance = stepping();
    instance.fatal(Function::DoStep, "boom");
    assert_eq!(instance.state(), LifeCycle::Fatal);
    assert_eq!(instance.get_real(&[Y], &mut [0.0]), Err(Status::Error));
    assert_eq!(instance.reset(), Err(Status::Error));
}
