//! The master side of the fault-tolerant ship steering co-simulation kit: SSP systems loaded
//! with the `fmi` crate, fixed-step co-simulation (Jacobi, Gauss-Seidel) with OSP scenarios,
//! the paper's experiments, parallel parameter sweeps, results in fmpy's CSV format and plots.

pub mod execution;
pub mod experiments;
pub mod identification;
pub mod plot;
pub mod results;
pub mod scenario;
pub mod slave;
pub mod ssp;
pub mod sweep;
