//! Log messages through the importer's `fmi2CallbackLogger`.
//!
//! Messages with a status of warning or worse are always delivered, whatever the debug-logging
//! switches say: they explain a non-OK return value, and an importer that gets fmi2Error with no
//! reason cannot tell its user what went wrong. Messages with status OK (events, a trace of the
//! calls) are delivered only when debug logging is on for their category.

use crate::types as c;
use std::ffi::{CString, c_char};

/// The FMI status of a call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Status {
    pub fn to_c(self) -> c::fmi2Status {
        match self {
            Status::Ok => c::fmi2Status_fmi2OK,
            Status::Warning => c::fmi2Status_fmi2Warning,
            Status::Discard => c::fmi2Status_fmi2Discard,
            Status::Error => c::fmi2Status_fmi2Error,
            Status::Fatal => c::fmi2Status_fmi2Fatal,
        }
    }

    fn category(self) -> &'static str {
        match self {
            Status::Ok => "logEvents",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        }
    }
}

/// The category of the trace of every call (`fmi2DoStep(t = 1, h = 0.1)`).
pub const CALLS: &str = "logCalls";
/// The category of model events.
pub const EVENTS: &str = "logEvents";

/// Where messages go: the importer's C callback, or a buffer in tests of the layer itself.
pub(crate) enum Sink {
    Callback {
        logger: unsafe extern "C" fn(
            c::fmi2ComponentEnvironment,
            c::fmi2String,
            c::fmi2Status,
            c::fmi2String,
            c::fmi2String,
            ...
        ),
        /// The importer's `componentEnvironment`, kept as an address: it is opaque to the FMU
        /// and only handed back to the callback.
        environment: usize,
    },
    #[cfg(test)]
    Memory(Vec<(Status, String, String)>),
}

/// The logger of one instance.
pub(crate) struct Logger {
    sink: Sink,
    instance_name: CString,
    logging_on: bool,
    categories: &'static [&'static str],
    enabled: Vec<bool>,
}

/// Makes a C string of any message: an interior NUL would cut it short, so it is replaced.
pub(crate) fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).unwrap_or_default()
}

impl Logger {
    pub(crate) fn new(
        sink: Sink,
        instance_name: &str,
        logging_on: bool,
        categories: &'static [&'static str],
    ) -> Self {
        Logger {
            sink,
            instance_name: c_string(instance_name),
            logging_on,
            categories,
            enabled: vec![logging_on; categories.len()],
        }
    }

    /// `fmi2SetDebugLogging`: with no categories, all of them follow `on`.
    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[&str],
    ) -> Result<(), String> {
        let mut indices = Vec::with_capacity(categories.len());
        for name in categories {
            match self.categories.iter().position(|c| c == name) {
                Some(index) => indices.push(index),
                None => {
                    return Err(format!(
                        "unknown log category \"{name}\"; this FMU has {}",
                        self.categories.join(", ")
                    ));
                }
            }
        }
        self.logging_on = on;
        if indices.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
        } else {
            for index in indices {
                self.enabled[index] = on;
            }
        }
        Ok(())
    }

    /// Whether an OK-status message of `category` would be delivered.
    pub(crate) fn wants(&self, category: &str) -> bool {
        self.logging_on
            && self
                .categories
                .iter()
                .position(|c| *c == category)
                .is_some_and(|i| self.enabled[i])
    }

    /// Logs `message` with `status`; the category follows from the status.
    pub(crate) fn log(&mut self, status: Status, message: &str) {
        self.log_in(status, status.category(), message);
    }

    /// Logs an OK-status message of `category` if debug logging wants it.
    pub(crate) fn debug(&mut self, category: &str, message: impl FnOnce() -> String) {
        if self.wants(category) {
            self.log_in(Status::Ok, category, &message());
        }
    }

    fn log_in(&mut self, status: Status, category: &str, message: &str) {
        match &mut self.sink {
            Sink::Callback {
                logger,
                environment,
            } => {
                let category = c_string(category);
                let message = c_string(message);
                const FORMAT: &std::ffi::CStr = c"%s";
                // SAFETY: `logger` is the non-NULL callback the importer passed to
                // fmi2Instantiate, to be called with the environment it passed; the format
                // "%s" consumes exactly one argument, a NUL-terminated string that outlives the
                // call, so a '%' in the message cannot be misread as a conversion.
                unsafe {
                    logger(
                        *environment as c::fmi2ComponentEnvironment,
                        self.instance_name.as_ptr(),
                        status.to_c(),
                        category.as_ptr(),
                        FORMAT.as_ptr(),
                        message.as_ptr() as *const c_char,
                    );
                }
            }
            #[cfg(test)]
            Sink::Memory(messages) => {
                messages.push((status, category.to_string(), message.to_string()))
            }
        }
    }

    #[cfg(test)]
    pub(crate) fn messages(&self) -> &[(Status, String, String)] {
        match &self.sink {
            Sink::Memory(messages) => messages,
            Sink::Callback { .. } => &[],
        }
    }
}
