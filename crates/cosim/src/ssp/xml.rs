//! A small XML element tree with positions (line and column of every element and
//! attribute), built with quick-xml's event reader.

use super::SspError;
use super::model::Position;
use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};
use std::path::Path;

#[derive(Debug)]
pub(super) struct XmlElement {
    /// The local name (`Component` for `<ssd:Component>`).
    pub(super) name: String,
    /// The name as written, for messages.
    pub(super) qualified_name: String,
    pub(super) attributes: Vec<XmlAttribute>,
    pub(super) children: Vec<XmlElement>,
    pub(super) position: Position,
}

#[derive(Debug)]
pub(super) struct XmlAttribute {
    /// The local name.
    pub(super) name: String,
    pub(super) value: String,
    pub(super) position: Position,
}

impl XmlElement {
    pub(super) fn attribute(&self, name: &str) -> Option<&XmlAttribute> {
        self.attributes.iter().find(|a| a.name == name)
    }

    pub(super) fn child(&self, name: &str) -> Option<&XmlElement> {
        self.children.iter().find(|c| c.name == name)
    }

    pub(super) fn children_named<'a>(
        &'a self,
        name: &'a str,
    ) -> impl Iterator<Item = &'a XmlElement> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// The `item` children of every `list` child: `<Connectors><Connector/>...`.
    pub(super) fn items<'a>(
        &'a self,
        list: &'a str,
        item: &'a str,
    ) -> impl Iterator<Item = &'a XmlElement> {
        self.children_named(list)
            .flat_map(move |l| l.children_named(item))
    }
}

/// Byte offset to line and column.
pub(super) struct LineIndex<'a> {
    pub(super) text: &'a str,
    pub(super) line_starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    pub(super) fn new(text: &'a str) -> Self {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        LineIndex { text, line_starts }
    }

    pub(super) fn position(&self, offset: usize) -> Position {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&start| start <= offset);
        let start = self.line_starts[line - 1];
        let column = match self.text.get(start..offset) {
            Some(prefix) => prefix.chars().count() + 1,
            None => offset - start + 1,
        };
        Position { line, column }
    }
}

pub(super) fn parse_xml(text: &str, file: &Path) -> Result<XmlElement, SspError> {
    let lines = LineIndex::new(text);
    let xml_error = |offset: u64, message: String| SspError::Xml {
        file: file.to_path_buf(),
        position: lines.position(offset as usize),
        message,
    };
    let mut reader = Reader::from_str(text);
    let mut open: Vec<XmlElement> = Vec::new();
    let mut root: Option<XmlElement> = None;
    loop {
        let start = reader.buffer_position();
        let event = reader
            .read_event()
            .map_err(|error| xml_error(reader.error_position(), error.to_string()))?;
        let end = reader.buffer_position();
        let tag_text = text.get(start as usize..end as usize).unwrap_or("");
        let complete = match event {
            Event::Start(tag) => {
                open.push(element(
                    &tag,
                    tag_text,
                    start as usize,
                    &lines,
                    &reader,
                    file,
                )?);
                None
            }
            Event::Empty(tag) => Some(element(
                &tag,
                tag_text,
                start as usize,
                &lines,
                &reader,
                file,
            )?),
            Event::End(_) => match open.pop() {
                Some(element) => Some(element),
                None => {
                    return Err(xml_error(
                        start,
                        "a closing tag without an opening one".into(),
                    ));
                }
            },
            Event::Eof => break,
            _ => None,
        };
        if let Some(element) = complete {
            match open.last_mut() {
                Some(parent) => parent.children.push(element),
                None if root.is_none() => root = Some(element),
                None => {
                    return Err(SspError::Xml {
                        file: file.to_path_buf(),
                        position: element.position,
                        message: format!(
                            "a second root element <{}> after the first",
                            element.qualified_name
                        ),
                    });
                }
            }
        }
    }
    if let Some(unclosed) = open.last() {
        return Err(xml_error(
            text.len() as u64,
            format!(
                "the file ends before <{}> (opened at {}) is closed",
                unclosed.qualified_name, unclosed.position
            ),
        ));
    }
    root.ok_or_else(|| xml_error(text.len() as u64, "the file has no root element".into()))
}

pub(super) fn element(
    tag: &BytesStart<'_>,
    tag_text: &str,
    start: usize,
    lines: &LineIndex<'_>,
    reader: &Reader<&[u8]>,
    file: &Path,
) -> Result<XmlElement, SspError> {
    let lt = tag_text.find('<').unwrap_or(0);
    let position = lines.position(start + lt);
    let utf8 = |bytes: &[u8]| String::from_utf8_lossy(bytes).into_owned();
    let offsets = attribute_offsets(&tag_text[lt..]);
    let mut attributes = Vec::new();
    for (index, attribute) in tag.attributes().enumerate() {
        let attribute = attribute.map_err(|error| SspError::Xml {
            file: file.to_path_buf(),
            position,
            message: error.to_string(),
        })?;
        if attribute.key.as_namespace_binding().is_some() {
            continue;
        }
        let value = attribute
            .decoded_and_normalized_value(XmlVersion::Implicit1_0, reader.decoder())
            .map_err(|error| SspError::Xml {
                file: file.to_path_buf(),
                position,
                message: error.to_string(),
            })?;
        attributes.push(XmlAttribute {
            name: utf8(attribute.key.local_name().as_ref()),
            value: value.into_owned(),
            position: offsets
                .get(index)
                .map_or(position, |&offset| lines.position(start + lt + offset)),
        });
    }
    Ok(XmlElement {
        name: utf8(tag.local_name().as_ref()),
        qualified_name: utf8(tag.name().as_ref()),
        attributes,
        children: Vec::new(),
        position,
    })
}

/// The byte offsets of the attribute names in a start tag (`<name a="1" b='2'>`), in order.
/// quick-xml has already checked the syntax; this only finds where each attribute begins.
pub(super) fn attribute_offsets(tag: &str) -> Vec<usize> {
    let bytes = tag.as_bytes();
    let mut offsets = Vec::new();
    let mut i = 1;
    while i < bytes.len() && !bytes[i].is_ascii_whitespace() && !matches!(bytes[i], b'/' | b'>') {
        i += 1;
    }
    loop {
        while i < bytes.len() && bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        if i >= bytes.len() || matches!(bytes[i], b'/' | b'>') {
            return offsets;
        }
        offsets.push(i);
        while i < bytes.len() && !matches!(bytes[i], b'"' | b'\'') {
            i += 1;
        }
        let Some(&quote) = bytes.get(i) else {
            return offsets;
        };
        i += 1;
        while i < bytes.len() && bytes[i] != quote {
            i += 1;
        }
        i += 1;
    }
}
