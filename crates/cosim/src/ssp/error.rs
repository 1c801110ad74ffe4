//! Why a system structure could not be read.

use super::DEFAULT_SSD_NAME;
use super::model::Position;
use std::io;
use std::path::PathBuf;

/// Why a system structure could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SspError {
    #[error("{}: {source}", .path.display())]
    Io { path: PathBuf, source: io::Error },
    #[error("{}: not a readable SSP (zip) archive: {source}", .path.display())]
    Archive {
        path: PathBuf,
        source: zip::result::ZipError,
    },
    #[error("{}: the archive has no {DEFAULT_SSD_NAME} at its root", .path.display())]
    MissingSsd { path: PathBuf },
    #[error("{}: the archive entry {name:?} {reason}", .path.display())]
    UnsafeEntry {
        path: PathBuf,
        name: String,
        reason: &'static str,
    },
    #[error("{}: the file is not UTF-8 text", .file.display())]
    NotUtf8 { file: PathBuf },
    #[error("{}, {position}: malformed XML: {message}", .file.display())]
    Xml {
        file: PathBuf,
        position: Position,
        message: String,
    },
    #[error("{}, {position}: expected <{expected}> as the root element, found <{found}>", .file.display())]
    WrongRoot {
        file: PathBuf,
        position: Position,
        expected: &'static str,
        found: String,
    },
    #[error("{}, {position}: <{element}> lacks the required attribute `{attribute}`", .file.display())]
    MissingAttribute {
        file: PathBuf,
        position: Position,
        element: String,
        attribute: &'static str,
    },
    #[error("{}, {position}: <{element}> lacks the required child <{child}>", .file.display())]
    MissingElement {
        file: PathBuf,
        position: Position,
        element: String,
        child: &'static str,
    },
    #[error("{}, {position}: attribute `{attribute}` of <{element}>: {value:?} is not {expected}", .file.display())]
    InvalidValue {
        file: PathBuf,
        position: Position,
        element: String,
        attribute: &'static str,
        value: String,
        expected: &'static str,
    },
    #[error("{}, {position}: {message}", .file.display())]
    Invalid {
        file: PathBuf,
        position: Position,
        message: String,
    },
    #[error("{}, {position}: {what} is not supported", .file.display())]
    Unsupported {
        file: PathBuf,
        position: Position,
        what: String,
    },
    #[error("{}, {position}: cannot read the parameter set {}: {source}", .file.display(), .path.display())]
    ParameterSource {
        file: PathBuf,
        position: Position,
        path: PathBuf,
        source: io::Error,
    },
}
