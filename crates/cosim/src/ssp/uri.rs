//! Component sources: URI references resolved against the system structure's folder.

use std::path::{Path, PathBuf};

/// Resolves a source URI reference against `base`; see [`super::SystemStructure::component_file`].
pub(super) fn resolve_uri(base: &Path, uri: &str) -> Result<PathBuf, String> {
    if uri.is_empty() {
        return Err("the source is empty".to_string());
    }
    if uri.contains('#') {
        return Err("fragment identifiers (#...) are not supported".to_string());
    }
    let path = if let Some(rest) = uri.strip_prefix("file://") {
        let rest = rest.strip_prefix("localhost").unwrap_or(rest);
        if !rest.starts_with('/') {
            return Err("file URIs naming another host are not supported".to_string());
        }
        rest
    } else if let Some(rest) = uri.strip_prefix("file:") {
        rest
    } else if let Some(scheme) = uri_scheme(uri) {
        return Err(format!("the URI scheme {scheme:?} is not supported"));
    } else {
        uri
    };
    let decoded = percent_decode(path)?;
    let decoded = Path::new(&decoded);
    Ok(if decoded.is_absolute() {
        decoded.to_path_buf()
    } else {
        base.join(decoded)
    })
}

/// The scheme of an absolute URI (`http` in `http://...`), `None` for a relative reference.
pub(super) fn uri_scheme(uri: &str) -> Option<&str> {
    let colon = uri.find(':')?;
    let scheme = &uri[..colon];
    let mut chars = scheme.chars();
    let first = chars.next()?;
    let valid = first.is_ascii_alphabetic()
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'));
    valid.then_some(scheme)
}

/// Decodes percent-escapes; a `%` that does not start a two-digit hex escape is an error
/// (the lenient decoder would keep it as it is, and a malformed URI would name another file).
pub(super) fn percent_decode(text: &str) -> Result<String, String> {
    let bytes = text.as_bytes();
    let malformed = bytes.iter().enumerate().any(|(index, &byte)| {
        byte == b'%'
            && !bytes
                .get(index + 1..index + 3)
                .is_some_and(|hex| hex.iter().all(u8::is_ascii_hexdigit))
    });
    if malformed {
        return Err(format!("{text:?} has a malformed percent-escape"));
    }
    percent_encoding::percent_decode_str(text)
        .decode_utf8()
        .map(|decoded| decoded.into_owned())
        .map_err(|_| format!("{text:?} decodes to bytes that are not UTF-8"))
}
