//! The opening every FMU's C-interface tests share: the FMU's shared library, loaded from the
//! target directory of the running test, the interface table generated from its contract, the
//! resources folder it is instantiated with, and helpers for runs on a time grid.

use crate::{Instance, Library, Message, OK};
use model_description::info::ModelInfo;
use std::path::{Path, PathBuf};

/// An FMU of the kit under test.
pub struct Fmu {
    pub library: Library,
    /// The table generated from the FMU's model description (`MODEL_INFO` of its crate): the
    /// GUID, the model identifier that names the contract, the variables.
    pub info: &'static ModelInfo,
    /// The `fmuResourceLocation` every instantiation passes.
    pub resource_uri: Option<String>,
}

impl Fmu {
    /// The FMU whose cdylib is `lib<library_name>.so` next to the running test, with the
    /// generated table `info` of its crate and no resources.
    pub fn load(library_name: &str, info: &'static ModelInfo) -> Fmu {
        Fmu {
            library: Library::load(crate::cdylib_path(library_name)),
            info,
            resource_uri: None,
        }
    }

    /// The same FMU instantiated with the resources folder `dir`.
    pub fn with_resources(mut self, dir: &Path) -> Fmu {
        self.resource_uri = Some(resource_uri(dir));
        self
    }

    pub fn guid(&self) -> &'static str {
        self.info.guid
    }

    /// The model description the FMU was generated from (`model-descriptions/<Id>.xml`).
    pub fn contract(&self) -> PathBuf {
        model_description::contract(self.info.model_identifier)
    }

    /// A co-simulation instance named `name`, with the FMU's GUID and resources, logging off.
    ///
    /// # Panics
    /// When fmi2Instantiate answers NULL, with the messages the FMU logged.
    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        self.try_instantiate(name, self.resource_uri.as_deref())
            .unwrap_or_else(|messages| panic!("fmi2Instantiate failed: {messages:?}"))
    }

    /// fmi2Instantiate with the FMU's GUID and the resource location `resource_uri`: the
    /// instance, or the messages logged with the NULL it answered.
    pub fn try_instantiate(
        &self,
        name: &str,
        resource_uri: Option<&str>,
    ) -> Result<Instance<'_>, Vec<Message>> {
        self.library
            .instantiate(Some(name), Some(self.guid()), resource_uri, false)
    }
}

/// The folder of the workspace this crate is built in.
pub fn workspace_root() -> PathBuf {
    // This crate lives in crates/fmi2-harness/ of the workspace.
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .and_then(Path::parent)
        .expect("the harness sits two folders below the workspace root")
        .to_path_buf()
}

/// The `file:` URI of the folder `dir` (made absolute), with a trailing slash, as an importer
/// writes `fmuResourceLocation`: every byte but the unreserved ones and `/` percent-encoded.
pub fn resource_uri(dir: &Path) -> String {
    let dir = dir
        .canonicalize()
        .unwrap_or_else(|e| panic!("resources folder {}: {e}", dir.display()));
    let mut uri = String::from("file://");
    for &byte in dir.as_os_str().as_encoded_bytes() {
        if byte.is_ascii_alphanumeric() || b"/-._~".contains(&byte) {
            uri.push(char::from(byte));
        } else {
            uri.push_str(&format!("%{byte:02X}"));
        }
    }
    if !uri.ends_with('/') {
        uri.push('/');
    }
    uri
}

/// Steps `instance` (initialised at t = 0) with communication step `h` through `tenths`
/// periods of 0.1 s. Before each step `inputs(instance, k)` sets the inputs of period `k`, so
/// that runs with different `h` see the same input; after the last step of each period
/// `sample(instance)` is recorded. Every set and step must answer fmi2OK.
pub fn every_tenth<T>(
    instance: &Instance<'_>,
    h: f64,
    tenths: usize,
    mut inputs: impl FnMut(&Instance<'_>, usize),
    mut sample: impl FnMut(&Instance<'_>) -> T,
) -> Vec<T> {
    let per_tenth = (0.1 / h).round() as usize;
    assert!(
        per_tenth >= 1 && (per_tenth as f64 * h - 0.1).abs() < 1e-12,
        "{h} s does not divide 0.1 s"
    );
    let mut samples = Vec::with_capacity(tenths);
    for n in 0..tenths * per_tenth {
        inputs(instance, n / per_tenth);
        let t = n as f64 * h;
        assert_eq!(
            instance.do_step(t, h),
            OK,
            "at t = {t}: {}",
            instance.last_error()
        );
        if (n + 1) % per_tenth == 0 {
            samples.push(sample(instance));
        }
    }
    samples
}

/// The largest absolute difference between two series of the same length.
pub fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "series of different lengths");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Whether `messages` hold an error whose text contains `needle`.
pub fn logged_error(messages: &[Message], needle: &str) -> bool {
    messages
        .iter()
        .any(|m| m.status >= crate::ERROR && m.text.contains(needle))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_are_absolute_encoded_and_end_with_a_slash() {
        let dir = std::env::temp_dir().join(format!("harness uri é%-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let uri = resource_uri(&dir);
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(uri.starts_with("file:///"), "{uri}");
        assert!(uri.ends_with('/'), "{uri}");
        assert!(uri.contains("harness%20uri%20%C3%A9%25-"), "{uri}");
    }

    #[test]
    fn the_workspace_root_holds_the_contracts() {
        assert!(workspace_root().join("model-descriptions").is_dir());
    }

    #[test]
    fn largest_difference_is_the_largest_gap() {
        assert_eq!(largest_difference(&[1.0, 2.0, 3.0], &[1.0, 2.5, 2.0]), 1.0);
        assert_eq!(largest_difference(&[], &[]), 0.0);
    }
}
