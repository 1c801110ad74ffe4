//! Drives an FMU's shared library through the FMI 2.0 C ABI, as an importer would, for tests.
//!
//! The library is opened with `dlopen` and every function is called through its C symbol, so
//! the tests exercise exactly what fmpy or libcosim see. Log messages arrive through a real
//! variadic C callback and are recorded per instance.

use fmi_sys::fmi2 as c;
pub use fmi_sys::fmi2;
use std::ffi::{CStr, CString, c_char, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub const OK: c::fmi2Status = c::fmi2Status_fmi2OK;
pub const WARNING: c::fmi2Status = c::fmi2Status_fmi2Warning;
pub const DISCARD: c::fmi2Status = c::fmi2Status_fmi2Discard;
pub const ERROR: c::fmi2Status = c::fmi2Status_fmi2Error;
pub const FATAL: c::fmi2Status = c::fmi2Status_fmi2Fatal;

unsafe extern "C" {
    fn fmi2_harness_logger(
        environment: *mut c_void,
        instance_name: *const c_char,
        status: c::fmi2Status,
        category: *const c_char,
        format: *const c_char,
        ...
    );
}

/// One message received through the logger callback.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub status: c::fmi2Status,
    pub category: String,
    pub text: String,
}

type Log = Mutex<Vec<Message>>;

/// Called by the C logger.
///
/// # Safety
/// `environment` is the `Log` of a live [`Instance`]; the strings are NUL-terminated.
#[unsafe(no_mangle)]
unsafe extern "C" fn fmi2_harness_record(
    environment: *mut c_void,
    status: c::fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the environment is the address of a boxed Log owned by the instance (or by
    // `instantiate` while it runs), which outlives every call the FMU makes for it.
    let log = unsafe { &*(environment as *const Log) };
    let text = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_string()
        } else {
            // SAFETY: the C logger passes NUL-terminated strings.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let message = Message {
        status,
        category: text(category),
        text: text(message),
    };
    log.lock().unwrap_or_else(|p| p.into_inner()).push(message);
}

/// The path of a cdylib built in the same target directory as the running test.
pub fn cdylib_path(library_name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    // target/<profile>/deps/<test> -> target/<profile>/lib<name>.so
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>");
    profile_dir.join(format!("lib{library_name}.so"))
}

/// An FMU shared library, opened.
pub struct Library {
    pub binding: c::Fmi2Binding,
    /// The file it was opened from.
    pub path: PathBuf,
}

impl Library {
    pub fn load(path: impl AsRef<Path>) -> Library {
        let path = path.as_ref();
        // SAFETY: loading a library runs its initialisers; ours are Rust cdylibs of this project.
        let binding = unsafe { c::Fmi2Binding::new(path) }
            .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
        Library {
            binding,
            path: path.to_path_buf(),
        }
    }

    /// Calls fmi2Instantiate; `None` when the FMU answered NULL, with the messages it logged.
    pub fn instantiate(
        &self,
        name: Option<&str>,
        guid: Option<&str>,
        resource_uri: Option<&str>,
        logging_on: bool,
    ) -> Result<Instance<'_>, Vec<Message>> {
        self.instantiate_typed(
            name,
            c::fmi2Type_fmi2CoSimulation,
            guid,
            resource_uri,
            logging_on,
        )
    }

    pub fn instantiate_typed(
        &self,
        name: Option<&str>,
        fmu_type: c::fmi2Type,
        guid: Option<&str>,
        resource_uri: Option<&str>,
        logging_on: bool,
    ) -> Result<Instance<'_>, Vec<Message>> {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let functions = Box::new(c::fmi2CallbackFunctions {
            logger: Some(fmi2_harness_logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let name = name.map(|n| CString::new(n).unwrap());
        let guid = guid.map(|g| CString::new(g).unwrap());
        let resource = resource_uri.map(|r| CString::new(r).unwrap());
        let ptr = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
        // SAFETY: every pointer is NULL or valid for the call; the callback struct and the log
        // are boxed and live as long as the instance.
        let component = unsafe {
            self.binding.fmi2Instantiate(
                ptr(&name),
                fmu_type,
                ptr(&guid),
                ptr(&resource),
                &*functions,
                0,
                logging_on as c::fmi2Boolean,
            )
        };
        if component.is_null() {
            return Err(log.lock().unwrap().clone());
        }
        Ok(Instance {
            library: self,
            component,
            log,
            _functions: functions,
        })
    }
}

/// A live instance; freed on drop.
pub struct Instance<'a> {
    pub library: &'a Library,
    pub component: c::fmi2Component,
    log: Box<Log>,
    _functions: Box<c::fmi2CallbackFunctions>,
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        if !self.component.is_null() {
            // SAFETY: the component came from fmi2Instantiate and is freed once.
            unsafe { self.library.binding.fmi2FreeInstance(self.component) };
        }
    }
}

impl Instance<'_> {
    fn b(&self) -> &c::Fmi2Binding {
        &self.library.binding
    }

    /// All messages logged so far.
    pub fn messages(&self) -> Vec<Message> {
        self.log.lock().unwrap().clone()
    }

    /// The text of the last message with status error or worse.
    pub fn last_error(&self) -> String {
        self.messages()
            .iter()
            .rev()
            .find(|m| m.status >= ERROR)
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> c::fmi2Status {
        // SAFETY: a live component.
        unsafe {
            self.b().fmi2SetupExperiment(
                self.component,
                0,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&self) -> c::fmi2Status {
        // SAFETY: a live component.
        unsafe { self.b().fmi2EnterInitializationMode(self.component) }
    }
    pub fn exit_init(&self) -> c::fmi2Status {
        // SAFETY: a live component.
        unsafe { self.b().fmi2ExitInitializationMode(self.component) }
    }
    /// Setup, enter and exit initialisation: the instance is ready to step.
    pub fn initialize(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), OK, "{}", self.last_error());
        assert_eq!(self.enter_init(), OK, "{}", self.last_error());
        assert_eq!(self.exit_init(), OK, "{}", self.last_error());
    }
    pub fn do_step(&self, t: f64, h: f64) -> c::fmi2Status {
        // SAFETY: a live component.
        unsafe { self.b().fmi2DoStep(self.component, t, h, 1) }
    }
    pub fn terminate(&self) -> c::fmi2Status {
        // SAFETY: a live component.
        unsafe { self.b().fmi2Terminate(self.component) }
    }
    pub fn reset(&self) -> c::fmi2Status {
        // SAFETY: a live component.
        unsafe { self.b().fmi2Reset(self.component) }
    }
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> c::fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both arrays hold vrs.len() elements.
        unsafe {
            self.b()
                .fmi2SetReal(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, c::fmi2Status> {
        let mut values = vec![f64::NAN; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let status = unsafe {
            self.b()
                .fmi2GetReal(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        if status == OK {
            Ok(values)
        } else {
            Err(status)
        }
    }
    /// The value of one Real variable.
    ///
    /// # Panics
    /// When fmi2GetReal does not answer fmi2OK, with the reason the FMU logged.
    pub fn real(&self, vr: u32) -> f64 {
        match self.get_real(&[vr]) {
            Ok(values) => values[0],
            Err(status) => panic!(
                "fmi2GetReal of {vr} answered {status}: {}",
                self.last_error()
            ),
        }
    }
    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> c::fmi2Status {
        // SAFETY: both arrays hold vrs.len() elements.
        unsafe {
            self.b()
                .fmi2SetInteger(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    pub fn get_integer(&self, vrs: &[u32]) -> Result<Vec<i32>, c::fmi2Status> {
        let mut values = vec![0; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let status = unsafe {
            self.b()
                .fmi2GetInteger(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        if status == OK {
            Ok(values)
        } else {
            Err(status)
        }
    }
    pub fn set_boolean(&self, vrs: &[u32], values: &[i32]) -> c::fmi2Status {
        // SAFETY: both arrays hold vrs.len() elements.
        unsafe {
            self.b()
                .fmi2SetBoolean(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<i32>, c::fmi2Status> {
        let mut values = vec![0; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let status = unsafe {
            self.b()
                .fmi2GetBoolean(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        if status == OK {
            Ok(values)
        } else {
            Err(status)
        }
    }
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> c::fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let pointers: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `pointers` holds categories.len() valid strings.
        unsafe {
            self.b().fmi2SetDebugLogging(
                self.component,
                on as i32,
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }
    /// fmi2GetFMUstate into a new state.
    pub fn get_state(&self) -> Result<c::fmi2FMUstate, c::fmi2Status> {
        let mut state: c::fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `state` is a writable fmi2FMUstate.
        let status = unsafe { self.b().fmi2GetFMUstate(self.component, &mut state) };
        if status == OK { Ok(state) } else { Err(status) }
    }
    // The state is an opaque handle that only the FMU interprets.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, state: c::fmi2FMUstate) -> c::fmi2Status {
        // SAFETY: the FMU checks the handle.
        unsafe { self.b().fmi2SetFMUstate(self.component, state) }
    }
    pub fn free_state(&self, state: &mut c::fmi2FMUstate) -> c::fmi2Status {
        // SAFETY: `state` is a writable fmi2FMUstate.
        unsafe { self.b().fmi2FreeFMUstate(self.component, state) }
    }
    /// fmi2SerializedFMUstateSize and fmi2SerializeFMUstate.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, state: c::fmi2FMUstate) -> Result<Vec<u8>, c::fmi2Status> {
        let mut size = 0usize;
        // SAFETY: `size` is writable.
        let status = unsafe {
            self.b()
                .fmi2SerializedFMUstateSize(self.component, state, &mut size)
        };
        if status != OK {
            return Err(status);
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` holds `size` bytes.
        let status = unsafe {
            self.b()
                .fmi2SerializeFMUstate(self.component, state, bytes.as_mut_ptr().cast(), size)
        };
        if status == OK { Ok(bytes) } else { Err(status) }
    }
    /// fmi2DeSerializeFMUstate into a new state.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<c::fmi2FMUstate, c::fmi2Status> {
        let mut state: c::fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `bytes` holds bytes.len() bytes, `state` is writable.
        let status = unsafe {
            self.b().fmi2DeSerializeFMUstate(
                self.component,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut state,
            )
        };
        if status == OK { Ok(state) } else { Err(status) }
    }
    pub fn boolean_status(&self, kind: c::fmi2StatusKind) -> Result<bool, c::fmi2Status> {
        let mut value = 0;
        // SAFETY: `value` is writable.
        let status = unsafe {
            self.b()
                .fmi2GetBooleanStatus(self.component, kind, &mut value)
        };
        if status == OK {
            Ok(value != 0)
        } else {
            Err(status)
        }
    }
    pub fn real_status(&self, kind: c::fmi2StatusKind) -> Result<f64, c::fmi2Status> {
        let mut value = 0.0;
        // SAFETY: `value` is writable.
        let status = unsafe { self.b().fmi2GetRealStatus(self.component, kind, &mut value) };
        if status == OK { Ok(value) } else { Err(status) }
    }
}

/// The symbols a library exports, read with `nm -D --defined-only`.
pub fn exported_symbols(path: &Path) -> Result<Vec<String>, String> {
    let output = std::process::Command::new("nm")
        .args(["-D", "--defined-only", "--format=posix"])
        .arg(path)
        .output()
        .map_err(|e| format!("cannot run nm: {e}"))?;
    if !output.status.success() {
        return Err(String::from_utf8_lossy(&output.stderr).into_owned());
    }
    Ok(String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|line| {
            let mut fields = line.split_whitespace();
            let name = fields.next()?;
            let kind = fields.next()?;
            // Text (code) and data symbols only; the dynamic loader's own entries are not ours.
            matches!(kind, "T" | "D" | "B" | "R" | "W").then(|| name.to_string())
        })
        .collect())
}

pub use model_description::codegen::FMI2_FUNCTIONS;

pub mod conformance;
mod fmu;
pub mod fuzz;

pub use fmu::{Fmu, every_tenth, largest_difference, logged_error, resource_uri, workspace_root};
