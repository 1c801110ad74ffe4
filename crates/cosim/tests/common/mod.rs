//! The helpers of the engine's integration tests (each test file uses some of them).
#![allow(dead_code)]

mod helpers;

pub use helpers::*;

/// The workspace root: the engine is crates/cosim.
pub const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
