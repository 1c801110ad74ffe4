//! The application of the fault-tolerant ship steering co-simulation kit, on top of the
//! `cosim` engine: the command line, the paper's experiments, parallel parameter sweeps, the
//! ANFIS identification of the steering gear, and plots.

pub mod cli;
pub mod experiments;
pub mod identification;
pub mod inspect;
pub mod plot;
#[cfg(feature = "studio")]
pub mod studio;
pub mod sweep;
