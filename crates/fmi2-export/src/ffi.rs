//! The C side of every FMI 2.0 function, generic over the model.
//!
//! [`export_fmu!`](crate::export_fmu) emits the 44 `#[no_mangle]` symbols; each is one call of a
//! function here. These functions are the only place where C pointers are read or written.
//! Each one:
//! 1. looks its instance up in the [`Registry`] (a stale, freed or foreign handle is an error,
//!    never a dereference);
//! 2. checks every pointer argument for NULL before it makes a slice or a string of it;
//! 3. runs the call inside `catch_unwind`, so that a panic becomes fmi2Fatal and a log message
//!    instead of unwinding into the importer.

use crate::instance::{Instance, StateHandle, StatusKind, StatusValue};
use crate::lifecycle::Function;
use crate::logging::{Logger, Sink, Status};
use crate::model::Fmu;
use crate::types as c;
use std::collections::BTreeMap;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

/// The live instances of one FMU type in this process.
///
/// The handle given to the importer is an opaque number, never reused, not an address: a call
/// with a handle that was freed (or never issued) finds nothing and is answered with an error,
/// instead of touching freed memory. This is the only data shared between instances; it holds
/// no model state, so instances stay independent. Each instance has its own lock, so instances
/// step in parallel on different threads.
pub struct Registry<M: Fmu> {
    instances: Mutex<BTreeMap<usize, Arc<Mutex<Instance<M>>>>>,
    next_handle: AtomicUsize,
}

impl<M: Fmu + Send> Registry<M> {
    pub const fn new() -> Self {
        Registry {
            instances: Mutex::new(BTreeMap::new()),
            next_handle: AtomicUsize::new(0x1000),
        }
    }

    fn table(&self) -> MutexGuard<'_, BTreeMap<usize, Arc<Mutex<Instance<M>>>>> {
        // A panic never happens while this lock is held (only map operations run under it),
        // so a poisoned lock still holds a consistent map.
        self.instances
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn insert(&self, instance: Instance<M>) -> usize {
        let handle = self.next_handle.fetch_add(0x10, Ordering::Relaxed);
        self.table().insert(handle, Arc::new(Mutex::new(instance)));
        handle
    }

    fn find(&self, component: c::fmi2Component) -> Option<Arc<Mutex<Instance<M>>>> {
        self.table().get(&(component as usize)).cloned()
    }

    fn remove(&self, component: c::fmi2Component) -> Option<Arc<Mutex<Instance<M>>>> {
        self.table().remove(&(component as usize))
    }

    /// The number of live instances (for tests of leaks).
    pub fn live_instances(&self) -> usize {
        self.table().len()
    }
}

impl<M: Fmu + Send> Default for Registry<M> {
    fn default() -> Self {
        Self::new()
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic with a non-string payload".to_string())
}

/// Runs `body` on the instance behind `component`; fmi2Error for an unknown handle, fmi2Fatal
/// for a panic.
fn with_instance<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    function: Function,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> c::fmi2Status {
    let Some(instance) = registry.find(component) else {
        // Without an instance there is no logger to explain the error to.
        return Status::Error.to_c();
    };
    let mut instance = instance
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let outcome = catch_unwind(AssertUnwindSafe(|| body(&mut instance)));
    match outcome {
        Ok(status) => status.to_c(),
        Err(payload) => {
            instance.fatal(function, &panic_message(&*payload));
            Status::Fatal.to_c()
        }
    }
}

fn status_of(result: Result<(), Status>) -> Status {
    match result {
        Ok(()) => Status::Ok,
        Err(status) => status,
    }
}

/// Reads a C string; `None` for NULL or text that is not UTF-8.
///
/// # Safety
/// `text` is NULL or points to a NUL-terminated string that lives for `'a`.
unsafe fn c_str<'a>(text: c::fmi2String) -> Option<&'a str> {
    if text.is_null() {
        return None;
    }
    // SAFETY: non-NULL, and the caller guarantees NUL termination and lifetime.
    unsafe { CStr::from_ptr(text) }.to_str().ok()
}

/// A slice of `n` elements at `data`; empty for n = 0 whatever the pointer, `Err` for NULL.
///
/// # Safety
/// If `n > 0` and `data` is non-NULL, it points to `n` initialised, aligned values that live
/// for `'a` and are not written meanwhile.
unsafe fn input_slice<'a, T>(data: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if data.is_null() {
        return Err(format!("{what} is NULL but {n} values were announced"));
    }
    // SAFETY: non-NULL with n > 0; the caller guarantees extent, alignment and lifetime.
    Ok(unsafe { std::slice::from_raw_parts(data, n) })
}

/// A mutable slice of `n` elements at `data`, with the same rules as [`input_slice`].
///
/// # Safety
/// If `n > 0` and `data` is non-NULL, it points to `n` aligned values writable for `'a`.
unsafe fn output_slice<'a, T>(data: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if data.is_null() {
        return Err(format!("{what} is NULL but {n} values were requested"));
    }
    // SAFETY: non-NULL with n > 0; the caller guarantees extent, alignment and exclusivity.
    Ok(unsafe { std::slice::from_raw_parts_mut(data, n) })
}

/// Logs a malformed argument of `function` and answers fmi2Error.
fn bad_argument<M: Fmu>(instance: &mut Instance<M>, function: Function, message: &str) -> Status {
    instance.fail(function, message)
}

/// `fmi2Instantiate`.
///
/// # Safety
/// The string arguments are NULL or NUL-terminated; `functions` is NULL or points to a valid
/// `fmi2CallbackFunctions` whose logger may be called with the arguments of `fmi2CallbackLogger`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Fmu + Send>(
    registry: &Registry<M>,
    instance_name: c::fmi2String,
    fmu_type: c::fmi2Type,
    guid: c::fmi2String,
    resource_location: c::fmi2String,
    functions: *const c::fmi2CallbackFunctions,
    _visible: c::fmi2Boolean,
    logging_on: c::fmi2Boolean,
) -> c::fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL, and the importer passes a valid callback struct.
    let functions = unsafe { *functions };
    let Some(logger) = functions.logger else {
        // FMI 2.0 requires the logger; without it no error could ever be explained.
        return std::ptr::null_mut();
    };
    let sink = Sink::Callback {
        logger,
        environment: functions.componentEnvironment as usize,
    };
    // SAFETY: the strings are NULL or NUL-terminated and live during this call.
    let (name, guid, resources) =
        unsafe { (c_str(instance_name), c_str(guid), c_str(resource_location)) };
    let logger = Logger::new(
        sink,
        name.unwrap_or("?"),
        logging_on != 0,
        M::info().log_categories,
    );
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        Instance::<M>::instantiate(
            logger,
            name,
            fmu_type == c::fmi2Type_fmi2CoSimulation,
            guid,
            resources,
        )
    }));
    match outcome {
        Ok(Some(instance)) => registry.insert(instance) as c::fmi2Component,
        // The failure was logged by Instance::instantiate.
        Ok(None) => std::ptr::null_mut(),
        // The logger went down with the panic; the panic hook has printed the message.
        Err(_) => std::ptr::null_mut(),
    }
}

/// `fmi2FreeInstance`: drops the instance and every FMU state it still holds.
pub fn free_instance<M: Fmu + Send>(registry: &Registry<M>, component: c::fmi2Component) {
    // Checking the state first keeps the call-sequence rule; the instance goes in any case,
    // since a failed free would leak it.
    let _ = with_instance(registry, component, Function::FreeInstance, |instance| {
        status_of(instance.call(Function::FreeInstance, |_| Ok(())))
    });
    if let Some(instance) = registry.remove(component) {
        // Dropping inside catch_unwind: a panicking Drop of a model must not cross the ABI.
        let _ = catch_unwind(AssertUnwindSafe(move || drop(instance)));
    }
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// `categories` is NULL or points to `n` C strings.
pub unsafe fn set_debug_logging<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    logging_on: c::fmi2Boolean,
    n: usize,
    categories: *const c::fmi2String,
) -> c::fmi2Status {
    with_instance(registry, component, Function::SetDebugLogging, |instance| {
        // SAFETY: the importer passes n category pointers.
        let pointers = match unsafe { input_slice(categories, n, "categories") } {
            Ok(pointers) => pointers,
            Err(message) => return bad_argument(instance, Function::SetDebugLogging, &message),
        };
        let mut names = Vec::with_capacity(n);
        for (index, &pointer) in pointers.iter().enumerate() {
            // SAFETY: each entry is NULL or a NUL-terminated category name.
            match unsafe { c_str(pointer) } {
                Some(name) => names.push(name),
                None => {
                    let message = format!("categories[{index}] is NULL or not UTF-8");
                    return bad_argument(instance, Function::SetDebugLogging, &message);
                }
            }
        }
        status_of(instance.set_debug_logging(logging_on != 0, &names))
    })
}

pub fn setup_experiment<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    tolerance_defined: c::fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: c::fmi2Boolean,
    stop_time: f64,
) -> c::fmi2Status {
    with_instance(registry, component, Function::SetupExperiment, |instance| {
        let tolerance = (tolerance_defined != 0).then_some(tolerance);
        let stop_time = (stop_time_defined != 0).then_some(stop_time);
        status_of(instance.setup_experiment(tolerance, start_time, stop_time))
    })
}

/// The functions that take nothing but the instance.
pub fn simple_call<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    function: Function,
) -> c::fmi2Status {
    with_instance(registry, component, function, |instance| match function {
        Function::EnterInitializationMode => status_of(instance.enter_initialization_mode()),
        Function::ExitInitializationMode => status_of(instance.exit_initialization_mode()),
        Function::Terminate => status_of(instance.terminate()),
        Function::Reset => status_of(instance.reset()),
        Function::CancelStep => {
            instance.unsupported(function, "there is no asynchronous step to cancel")
        }
        _ => instance.unsupported(function, "not available in Co-Simulation"),
    })
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $ctype:ty, $function:expr, $method:ident, $convert:expr, $rust:ty, $default:expr) => {
        $(#[$doc])*
        /// # Safety
        /// `vr` points to `nvr` value references and `value` to room for `nvr` values
        /// (either may be NULL when `nvr` is 0).
        pub unsafe fn $name<M: Fmu + Send>(
            registry: &Registry<M>,
            component: c::fmi2Component,
            vr: *const c::fmi2ValueReference,
            nvr: usize,
            value: *mut $ctype,
        ) -> c::fmi2Status {
            with_instance(registry, component, $function, |instance| {
                // SAFETY: the importer passes nvr value references and room for nvr values.
                let slices = unsafe { input_slice(vr, nvr, "vr").and_then(|vrs| Ok((vrs, output_slice(value, nvr, "value")?))) };
                let (vrs, out) = match slices {
                    Ok(slices) => slices,
                    Err(message) => return bad_argument(instance, $function, &message),
                };
                let mut values: Vec<$rust> = vec![$default; nvr];
                let status = status_of(instance.$method(vrs, &mut values));
                if status == Status::Ok {
                    for (slot, value) in out.iter_mut().zip(values) {
                        *slot = $convert(value);
                    }
                }
                status
            })
        }
    };
}

getter!(
    get_real,
    c::fmi2Real,
    Function::GetReal,
    get_real,
    |v: f64| v,
    f64,
    0.0
);
getter!(
    get_integer,
    c::fmi2Integer,
    Function::GetInteger,
    get_integer,
    |v: i32| v,
    i32,
    0
);
getter!(
    get_boolean,
    c::fmi2Boolean,
    Function::GetBoolean,
    get_boolean,
    |v: bool| v as c::fmi2Boolean,
    bool,
    false
);

/// `fmi2GetString`: the strings stay valid until the next fmi2GetString on this instance.
///
/// # Safety
/// `vr` points to `nvr` value references, `value` to room for `nvr` pointers.
pub unsafe fn get_string<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    vr: *const c::fmi2ValueReference,
    nvr: usize,
    value: *mut c::fmi2String,
) -> c::fmi2Status {
    with_instance(registry, component, Function::GetString, |instance| {
        // SAFETY: the importer passes nvr value references and room for nvr pointers.
        let slices = unsafe {
            input_slice(vr, nvr, "vr").and_then(|vrs| Ok((vrs, output_slice(value, nvr, "value")?)))
        };
        let (vrs, out) = match slices {
            Ok(slices) => slices,
            Err(message) => return bad_argument(instance, Function::GetString, &message),
        };
        match instance.get_string(vrs) {
            Ok(strings) => {
                for (slot, string) in out.iter_mut().zip(strings) {
                    *slot = string.as_ptr();
                }
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

macro_rules! setter {
    ($name:ident, $ctype:ty, $function:expr, $method:ident) => {
        /// # Safety
        /// `vr` and `value` point to `nvr` elements each (either may be NULL when `nvr` is 0).
        pub unsafe fn $name<M: Fmu + Send>(
            registry: &Registry<M>,
            component: c::fmi2Component,
            vr: *const c::fmi2ValueReference,
            nvr: usize,
            value: *const $ctype,
        ) -> c::fmi2Status {
            with_instance(registry, component, $function, |instance| {
                // SAFETY: the importer passes nvr value references and nvr values.
                let slices = unsafe {
                    input_slice(vr, nvr, "vr")
                        .and_then(|vrs| Ok((vrs, input_slice(value, nvr, "value")?)))
                };
                match slices {
                    Ok((vrs, values)) => status_of(instance.$method(vrs, values)),
                    Err(message) => bad_argument(instance, $function, &message),
                }
            })
        }
    };
}

setter!(set_real, c::fmi2Real, Function::SetReal, set_real);
setter!(
    set_integer,
    c::fmi2Integer,
    Function::SetInteger,
    set_integer
);
setter!(
    set_boolean,
    c::fmi2Boolean,
    Function::SetBoolean,
    set_boolean
);

/// `fmi2SetString`.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements; each string is NULL or NUL-terminated.
pub unsafe fn set_string<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    vr: *const c::fmi2ValueReference,
    nvr: usize,
    value: *const c::fmi2String,
) -> c::fmi2Status {
    with_instance(registry, component, Function::SetString, |instance| {
        // SAFETY: the importer passes nvr value references and nvr string pointers.
        let slices = unsafe {
            input_slice(vr, nvr, "vr").and_then(|vrs| Ok((vrs, input_slice(value, nvr, "value")?)))
        };
        match slices {
            Ok((vrs, pointers)) => {
                // SAFETY: each pointer is NULL or a NUL-terminated string.
                let strings: Vec<Option<&str>> =
                    pointers.iter().map(|&p| unsafe { c_str(p) }).collect();
                status_of(instance.set_string(vrs, &strings))
            }
            Err(message) => bad_argument(instance, Function::SetString, &message),
        }
    })
}

pub fn do_step<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: c::fmi2Boolean,
) -> c::fmi2Status {
    with_instance(
        registry,
        component,
        Function::DoStep,
        |instance| match instance.do_step(current_communication_point, communication_step_size) {
            Ok(status) | Err(status) => status,
        },
    )
}

fn status_kind(kind: c::fmi2StatusKind) -> StatusKind {
    match kind {
        c::fmi2StatusKind_fmi2DoStepStatus => StatusKind::DoStepStatus,
        c::fmi2StatusKind_fmi2PendingStatus => StatusKind::PendingStatus,
        c::fmi2StatusKind_fmi2LastSuccessfulTime => StatusKind::LastSuccessfulTime,
        c::fmi2StatusKind_fmi2Terminated => StatusKind::Terminated,
        other => StatusKind::Unknown(other),
    }
}

/// `fmi2GetStatus`, `fmi2GetRealStatus`, `fmi2GetIntegerStatus`, `fmi2GetBooleanStatus`,
/// `fmi2GetStringStatus`: `write` stores the answer through the caller's pointer.
///
/// # Safety
/// `value` is NULL or points to a writable value of the type `write` expects.
pub unsafe fn get_status<M: Fmu + Send, T>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    function: Function,
    kind: c::fmi2StatusKind,
    value: *mut T,
    write: impl FnOnce(StatusValue) -> Option<T>,
) -> c::fmi2Status {
    with_instance(registry, component, function, |instance| {
        if value.is_null() {
            return bad_argument(instance, function, "value is NULL");
        }
        match instance.get_status(function, status_kind(kind)) {
            Ok(answer) => match write(answer) {
                Some(converted) => {
                    // SAFETY: non-NULL, and the importer passes room for one value.
                    unsafe { value.write(converted) };
                    Status::Ok
                }
                None => bad_argument(instance, function, "internal mismatch of status type"),
            },
            Err(status) => status,
        }
    })
}

/// `fmi2GetFMUstate`: a new state when `*state` is NULL, else an update of that state.
///
/// # Safety
/// `state` is NULL or points to a writable `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    state: *mut c::fmi2FMUstate,
) -> c::fmi2Status {
    with_instance(registry, component, Function::GetFmuState, |instance| {
        if state.is_null() {
            return bad_argument(instance, Function::GetFmuState, "FMUstate is NULL");
        }
        // SAFETY: non-NULL, points to the importer's fmi2FMUstate variable.
        let existing = unsafe { state.read() };
        let existing = (!existing.is_null()).then_some(existing as StateHandle);
        match instance.get_fmu_state(existing) {
            Ok(handle) => {
                // SAFETY: as above.
                unsafe { state.write(handle as c::fmi2FMUstate) };
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

pub fn set_fmu_state<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    state: c::fmi2FMUstate,
) -> c::fmi2Status {
    with_instance(registry, component, Function::SetFmuState, |instance| {
        if state.is_null() {
            return bad_argument(instance, Function::SetFmuState, "FMUstate is NULL");
        }
        status_of(instance.set_fmu_state(state as StateHandle))
    })
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL; a NULL `*state` is a no-op.
///
/// # Safety
/// `state` is NULL or points to a writable `fmi2FMUstate`.
pub unsafe fn free_fmu_state<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    state: *mut c::fmi2FMUstate,
) -> c::fmi2Status {
    with_instance(registry, component, Function::FreeFmuState, |instance| {
        if state.is_null() {
            return bad_argument(instance, Function::FreeFmuState, "FMUstate is NULL");
        }
        // SAFETY: non-NULL, points to the importer's fmi2FMUstate variable.
        let handle = unsafe { state.read() };
        if handle.is_null() {
            return Status::Ok;
        }
        let status = status_of(instance.free_fmu_state(handle as StateHandle));
        if status == Status::Ok {
            // SAFETY: as above.
            unsafe { state.write(std::ptr::null_mut()) };
        }
        status
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `size` is NULL or points to a writable `size_t`.
pub unsafe fn serialized_fmu_state_size<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    state: c::fmi2FMUstate,
    size: *mut usize,
) -> c::fmi2Status {
    with_instance(
        registry,
        component,
        Function::SerializedFmuStateSize,
        |instance| {
            if size.is_null() {
                return bad_argument(instance, Function::SerializedFmuStateSize, "size is NULL");
            }
            match instance
                .serialize_fmu_state(Function::SerializedFmuStateSize, state as StateHandle)
            {
                Ok(bytes) => {
                    // SAFETY: non-NULL, points to the importer's size_t.
                    unsafe { size.write(bytes.len()) };
                    Status::Ok
                }
                Err(status) => status,
            }
        },
    )
}

/// `fmi2SerializeFMUstate`: `size` must be at least fmi2SerializedFMUstateSize.
///
/// # Safety
/// `buffer` is NULL or points to `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    state: c::fmi2FMUstate,
    buffer: *mut c::fmi2Byte,
    size: usize,
) -> c::fmi2Status {
    with_instance(
        registry,
        component,
        Function::SerializeFmuState,
        |instance| {
            let bytes = match instance
                .serialize_fmu_state(Function::SerializeFmuState, state as StateHandle)
            {
                Ok(bytes) => bytes,
                Err(status) => return status,
            };
            if size < bytes.len() {
                let message = format!(
                    "the buffer holds {size} bytes, the state needs {}",
                    bytes.len()
                );
                return bad_argument(instance, Function::SerializeFmuState, &message);
            }
            // SAFETY: the importer passes `size` writable bytes (NULL is refused, size > 0 here).
            match unsafe { output_slice(buffer.cast::<u8>(), bytes.len(), "serializedState") } {
                Ok(out) => {
                    out.copy_from_slice(&bytes);
                    Status::Ok
                }
                Err(message) => bad_argument(instance, Function::SerializeFmuState, &message),
            }
        },
    )
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// `buffer` is NULL or points to `size` readable bytes; `state` is NULL or points to a writable
/// `fmi2FMUstate`.
pub unsafe fn deserialize_fmu_state<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    buffer: *const c::fmi2Byte,
    size: usize,
    state: *mut c::fmi2FMUstate,
) -> c::fmi2Status {
    with_instance(
        registry,
        component,
        Function::DeSerializeFmuState,
        |instance| {
            if state.is_null() {
                return bad_argument(instance, Function::DeSerializeFmuState, "FMUstate is NULL");
            }
            // SAFETY: the importer passes `size` readable bytes.
            let bytes = match unsafe { input_slice(buffer.cast::<u8>(), size, "serializedState") } {
                Ok(bytes) => bytes,
                Err(message) => {
                    return bad_argument(instance, Function::DeSerializeFmuState, &message);
                }
            };
            // SAFETY: non-NULL, points to the importer's fmi2FMUstate variable.
            let existing = unsafe { state.read() };
            let existing = (!existing.is_null()).then_some(existing as StateHandle);
            match instance.deserialize_fmu_state(bytes, existing) {
                Ok(handle) => {
                    // SAFETY: as above.
                    unsafe { state.write(handle as c::fmi2FMUstate) };
                    Status::Ok
                }
                Err(status) => status,
            }
        },
    )
}

/// A function this FMU does not provide: its capability flag in the model description is false.
pub fn unsupported<M: Fmu + Send>(
    registry: &Registry<M>,
    component: c::fmi2Component,
    function: Function,
    reason: &str,
) -> c::fmi2Status {
    with_instance(registry, component, function, |instance| {
        instance.unsupported(function, reason)
    })
}

/// `fmi2GetTypesPlatform`.
pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}
