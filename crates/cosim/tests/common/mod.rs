//! Helpers shared by the engine's integration tests, which run the kit's packed FMUs (each test
//! file uses some of them).
#![allow(dead_code)]

use cosim::execution::{Binding, Execution};
use cosim::ssp::SystemStructure;
use std::path::{Path, PathBuf};

/// The workspace root: the engine is crates/cosim.
pub const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// A fresh folder under the temporary directory, named after the test and this process.
pub fn scratch(prefix: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cosim-{prefix}-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The packed FMUs that the experiments' systems name.
pub fn packed_fmus_exist() {
    assert!(
        Path::new(ROOT)
            .join("target/fmu/RcsController.fmu")
            .exists(),
        "run `cargo xtask package` first"
    );
}

/// An experiment's system, loaded with h = 0.1 s.
pub fn load_experiment(id: &str) -> (Execution, Vec<Binding>) {
    packed_fmus_exist();
    let ssd = Path::new(ROOT)
        .join("experiments")
        .join(id)
        .join("SystemStructure.ssd");
    let structure = SystemStructure::from_path(ssd).unwrap();
    Execution::from_system(&structure, 0.1).unwrap()
}
