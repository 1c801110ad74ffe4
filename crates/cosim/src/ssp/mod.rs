//! System Structure and Parameterization (SSP 1.0): a `SystemStructure.ssd`, or an `.ssp`
//! archive holding one together with its FMUs, read into a [`SystemStructure`].
//!
//! Reading and checking are two steps. [`SystemStructure::from_path`] fails only on what makes
//! the files unreadable: malformed XML, a missing required attribute, a number that is not one,
//! a parameter file that cannot be read. [`SystemStructure::validate`] then checks the system as
//! a whole — names, connections, types, causalities, FMU files — and reports every problem it
//! finds, not just the first. Every error names the file and the line (and column) it concerns.
//!
//! Elements and attributes are matched on their local names, so any namespace prefix works.
//! Elements the master has no use for (geometry, annotations, units, signal dictionaries, meta
//! data) are skipped. Constructs whose omission would change what the system computes — nested
//! systems, signal dictionary references, parameter mappings, non-linear connection
//! transformations — are refused with [`SspError::Unsupported`] rather than silently ignored.
//!
//! The module is in layers: [`model`] holds the data types; `xml` builds an element tree with
//! positions; `reader` turns it into the model; `archive` unpacks `.ssp` files and names their
//! entries in messages; `uri` resolves component sources; [`validation`] checks the whole.
//! The order in which a Gauss-Seidel master steps the components is the engine's business,
//! not the file format's: see [`crate::schedule`].

pub(crate) mod archive;
mod error;
pub mod model;
mod reader;
mod uri;
pub mod validation;
mod xml;

#[cfg(test)]
mod tests;

pub use error::SspError;
pub use model::*;
pub use validation::{ValidationError, ValidationErrors};

/// The MIME type of an FMU component, the default of the `type` attribute of `<ssd:Component>`.
pub const FMU_MIME_TYPE: &str = "application/x-fmu-sharedlibrary";
/// The name of the default system structure at the root of an `.ssp` archive.
pub const DEFAULT_SSD_NAME: &str = "SystemStructure.ssd";
pub(crate) const PARAMETER_SET_MIME_TYPE: &str = "application/x-ssp-parameter-set";
