//! The `fmuResourceLocation` URI of fmi2Instantiate.

use percent_encoding::percent_decode_str;
use std::path::PathBuf;

/// Decodes a `file:` URI to a local path. Importers write it in the forms `file:///abs/path`,
/// `file://localhost/abs/path` and `file:/abs/path`, percent-encoded (a space is `%20`).
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| "only file: URIs are supported".to_string())?;
    let path = if let Some(authority_and_path) = rest.strip_prefix("//") {
        let slash = authority_and_path
            .find('/')
            .ok_or_else(|| "the URI has no path".to_string())?;
        let (authority, path) = authority_and_path.split_at(slash);
        if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
            return Err(format!("the host \"{authority}\" is not this machine"));
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err("the path is not absolute".to_string());
    }
    let decoded = percent_decode_str(path)
        .decode_utf8()
        .map_err(|_| "the decoded path is not UTF-8".to_string())?;
    Ok(PathBuf::from(decoded.as_ref()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_forms_and_percent_encoding() {
        let expected = PathBuf::from("/tmp/my fmu/resources/");
        assert_eq!(
            file_uri_to_path("file:///tmp/my%20fmu/resources/").unwrap(),
            expected
        );
        assert_eq!(
            file_uri_to_path("file://localhost/tmp/my%20fmu/resources/").unwrap(),
            expected
        );
        assert_eq!(
            file_uri_to_path("file:/tmp/my%20fmu/resources/").unwrap(),
            expected
        );
        assert_eq!(
            file_uri_to_path("file:///a/%C3%A9%25").unwrap(),
            PathBuf::from("/a/é%")
        );
    }

    #[test]
    fn other_schemes_hosts_and_relative_paths_are_refused() {
        assert!(file_uri_to_path("http://example.org/r").is_err());
        assert!(file_uri_to_path("file://server/share").is_err());
        assert!(file_uri_to_path("file:relative/path").is_err());
        assert!(file_uri_to_path("/plain/path").is_err());
        assert!(file_uri_to_path("file:///bad%FF").is_err());
    }
}
