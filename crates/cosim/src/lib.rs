//! A fixed-step co-simulation engine for FMI 2.0 Co-Simulation FMUs.
//!
//! - [`ssp`]: systems in the System Structure and Parameterization format (an `.ssd`, an
//!   `.ssp` archive or a folder), read with positions and validated as a whole;
//! - [`scenario`]: timed events in the Open Simulation Platform's scenario format;
//! - [`slave`]: one FMU instance, loaded with the `fmi` crate;
//! - [`schedule`]: the order in which a Gauss-Seidel step visits the components;
//! - [`execution`]: the loaded system, its connections, the algorithms, the modifiers that
//!   scenario events put on variables, and the observers that see every communication point;
//! - [`timeseries`]: results in the CSV format fmpy reads and writes;
//! - [`Simulation`]: the one way every front end builds and runs a system.

pub mod errors;
pub mod execution;
pub mod scenario;
pub mod schedule;
pub mod simulation;
pub mod slave;
pub mod ssp;
pub mod timeseries;

pub use simulation::{Run, Simulation};
pub use slave::Value;
