//! Helpers shared by the integration tests of the engine and of the application, which run the
//! kit's packed FMUs; `super::ROOT` is the workspace root, as each package's `common` module
//! finds it.

use super::ROOT;
use cosim::execution::{Binding, Execution};
use cosim::ssp::SystemStructure;
use std::path::{Path, PathBuf};

/// A fresh folder under the temporary directory, named after the test and this process.
pub fn scratch(prefix: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("{prefix}-{name}-{}", std::process::id()));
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
