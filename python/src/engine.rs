//! A thread that owns an engine object and runs jobs on it.
//!
//! The engine's simulations are not `Send`: an FMU instance belongs to the thread that made it.
//! A Python object, though, may be used from any Python thread. So each simulation lives on a
//! thread of its own, made for it, and the Python object holds only a handle that sends it
//! jobs. While a job runs, the calling thread waits with the GIL released, so other Python
//! threads (another simulation, say) run meanwhile.
//!
//! A panic inside a job is caught on the engine thread and raised in Python as
//! `pyo3_runtime.PanicException` with its message; the engine is then marked broken, and
//! every later call says so instead of touching a state a panic left half-changed.

use pyo3::panic::PanicException;
use pyo3::prelude::*;
use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::thread::JoinHandle;

type Job<T> = Box<dyn FnOnce(&mut T) + Send>;

/// The handle of an engine thread owning a `T`.
pub struct Engine<T> {
    jobs: Mutex<Option<mpsc::Sender<Job<T>>>>,
    thread: Mutex<Option<JoinHandle<()>>>,
    broken: Arc<AtomicBool>,
}

/// The text of a panic's payload.
fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        (*text).to_string()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "a panic without a message".to_string()
    }
}

fn panic_error(payload: &(dyn Any + Send)) -> PyErr {
    PanicException::new_err(format!(
        "the simulation engine panicked: {}",
        panic_message(payload)
    ))
}

impl<T: 'static> Engine<T> {
    /// Starts a thread named `name` that makes its `T` with `make` and then waits for jobs.
    /// The GIL is released while `make` runs (loading FMUs takes a while).
    pub fn start<E: Send + 'static>(
        py: Python<'_>,
        name: &str,
        make: impl FnOnce() -> Result<T, E> + Send + 'static,
    ) -> PyResult<Result<Self, E>> {
        let (jobs, receive) = mpsc::channel::<Job<T>>();
        let (ready, made) = mpsc::channel::<Result<(), E>>();
        let (started, start_error) = mpsc::channel::<Box<dyn Any + Send>>();
        let thread = std::thread::Builder::new()
            .name(name.to_string())
            .spawn(move || {
                let mut state = match catch_unwind(AssertUnwindSafe(make)) {
                    Ok(Ok(state)) => state,
                    Ok(Err(error)) => {
                        let _ = ready.send(Err(error));
                        return;
                    }
                    Err(payload) => {
                        let _ = started.send(payload);
                        return;
                    }
                };
                if ready.send(Ok(())).is_err() {
                    return;
                }
                // Until every handle is gone: each job catches its own panics.
                while let Ok(job) = receive.recv() {
                    job(&mut state);
                }
            })
            .map_err(|e| {
                pyo3::exceptions::PyRuntimeError::new_err(format!(
                    "cannot start the engine thread: {e}"
                ))
            })?;
        let outcome = py.detach(move || made.recv());
        match outcome {
            Ok(Ok(())) => Ok(Ok(Engine {
                jobs: Mutex::new(Some(jobs)),
                thread: Mutex::new(Some(thread)),
                broken: Arc::new(AtomicBool::new(false)),
            })),
            Ok(Err(error)) => {
                let _ = thread.join();
                Ok(Err(error))
            }
            Err(_) => {
                let payload = start_error.recv().ok();
                let _ = thread.join();
                Err(match payload {
                    Some(payload) => panic_error(payload.as_ref()),
                    None => pyo3::exceptions::PyRuntimeError::new_err(
                        "the engine thread ended before it was ready",
                    ),
                })
            }
        }
    }

    /// Runs `job` on the engine thread and returns its result; the GIL is released while it
    /// runs.
    pub fn call<R: Send + 'static>(
        &self,
        py: Python<'_>,
        job: impl FnOnce(&mut T) -> R + Send + 'static,
    ) -> PyResult<R> {
        if self.broken.load(Ordering::SeqCst) {
            return Err(PanicException::new_err(
                "the simulation engine panicked earlier; load the system again",
            ));
        }
        let (answer, result) = mpsc::channel::<Result<R, Box<dyn Any + Send>>>();
        let broken = Arc::clone(&self.broken);
        let wrapped: Job<T> = Box::new(move |state: &mut T| {
            let outcome = catch_unwind(AssertUnwindSafe(|| job(state)));
            if outcome.is_err() {
                broken.store(true, Ordering::SeqCst);
            }
            let _ = answer.send(outcome);
        });
        {
            let jobs = self.jobs.lock().unwrap_or_else(|p| p.into_inner());
            let sender = jobs.as_ref().ok_or_else(|| {
                pyo3::exceptions::PyRuntimeError::new_err("the simulation was closed")
            })?;
            sender.send(wrapped).map_err(|_| {
                pyo3::exceptions::PyRuntimeError::new_err("the engine thread has ended")
            })?;
        }
        match py.detach(move || result.recv()) {
            Ok(Ok(value)) => Ok(value),
            Ok(Err(payload)) => Err(panic_error(payload.as_ref())),
            Err(_) => Err(pyo3::exceptions::PyRuntimeError::new_err(
                "the engine thread ended during the call",
            )),
        }
    }

    /// Ends the engine thread: its `T` (and so its FMUs) is dropped there.
    pub fn close(&self) {
        self.jobs.lock().unwrap_or_else(|p| p.into_inner()).take();
        if let Some(thread) = self.thread.lock().unwrap_or_else(|p| p.into_inner()).take() {
            let _ = thread.join();
        }
    }
}

impl<T> Drop for Engine<T> {
    fn drop(&mut self) {
        self.jobs
            .get_mut()
            .unwrap_or_else(|p| p.into_inner())
            .take();
        if let Some(thread) = self
            .thread
            .get_mut()
            .unwrap_or_else(|p| p.into_inner())
            .take()
        {
            let _ = thread.join();
        }
    }
}
