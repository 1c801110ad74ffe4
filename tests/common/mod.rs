//! The helpers of the application's integration tests (each test file uses some of them): the
//! engine's, with the root of this package.
#![allow(dead_code)]

#[path = "../../crates/cosim/tests/common/helpers.rs"]
mod helpers;

pub use helpers::*;

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");
