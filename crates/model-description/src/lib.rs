//! FMI 2.0 `modelDescription.xml`, read into typed Rust values.
//!
//! The XML files in `model-descriptions/` are the single source of truth of every FMU's
//! interface: each FMU crate's build script reads its file with this crate and generates the
//! value-reference constants and the variable table that the export layer checks calls against
//! ([`codegen`]). The packer, the documentation generator and the master's `inspect` command read
//! the same files with the same code, so the interface cannot drift between them.
//!
//! The reader takes what other tools export too: every base type including Enumeration (with
//! the items of its declared type), simple types of every kind, units with base-unit exponents
//! and display-unit offsets, vendor and variable annotations (their content is skipped), alias
//! variables, state derivatives, and absent optional attributes (the standard's defaults).
//! Unknown elements and attributes are ignored on read.

pub mod check;
pub mod codegen;
pub mod info;
#[cfg(test)]
mod read_tests;
mod types;
mod value;

pub use types::*;
pub use value::{CoercionError, Value, coerce};

use std::path::{Path, PathBuf};

/// The file of the interface contract of the kit's FMU `model_identifier`:
/// `model-descriptions/<model_identifier>.xml` at the root of the workspace. Build scripts,
/// tests and benchmarks reach the contracts through this one path.
pub fn contract(model_identifier: &str) -> PathBuf {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    // This crate lives in crates/model-description/ of the workspace.
    let workspace = crate_dir
        .parent()
        .and_then(Path::parent)
        .expect("the model-description crate sits two folders below the workspace root");
    workspace
        .join("model-descriptions")
        .join(format!("{model_identifier}.xml"))
}

/// Why a model description could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("cannot read {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: malformed modelDescription: {source}")]
    Xml {
        path: String,
        source: quick_xml::DeError,
    },
    #[error("{path}: {message}")]
    Invalid { path: String, message: String },
}

/// Reads and parses a `modelDescription.xml` file.
pub fn read(path: impl AsRef<Path>) -> Result<ModelDescription, ReadError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| ReadError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse(&text, &path.display().to_string())
}

/// Parses the text of a `modelDescription.xml`; `origin` names it in error messages.
pub fn parse(text: &str, origin: &str) -> Result<ModelDescription, ReadError> {
    let description: ModelDescription =
        quick_xml::de::from_str(text).map_err(|source| ReadError::Xml {
            path: origin.to_string(),
            source,
        })?;
    if description.fmi_version != "2.0" {
        return Err(ReadError::Invalid {
            path: origin.to_string(),
            message: format!(
                "fmiVersion is \"{}\", only FMI 2.0 is supported",
                description.fmi_version
            ),
        });
    }
    Ok(description)
}
