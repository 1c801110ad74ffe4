//! Shared helpers of the integration tests.

#![allow(dead_code)] // each test binary uses a different subset

use anfis::Anfis;

/// The trained identifier of the healthy gear, as the identification step wrote it.
pub fn identifier() -> Anfis {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../identification/steering_gear_anfis.json"
    );
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Anfis::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}
