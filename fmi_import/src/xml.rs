//! A small element tree over quick-xml.
//!
//! modelDescription.xml and SSP files are read once at load time, so a tree
//! is simpler to check than a streaming parser. They are untrusted input all
//! the same: the reader is linear in the document's length (line numbers are
//! counted incrementally, 40 000 variables read in well under a second) and
//! the nesting depth is capped ([`MAX_DEPTH`]), since the tree's drop and
//! comparison recurse and 10^5 levels would overflow the stack. Element names are stored
//! without their namespace prefix (`ssd:Component` becomes `Component`): SSP
//! files use several prefixes and tools choose them freely.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// One XML element with its attributes, children and the line it starts on.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub name: String,
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub text: String,
    pub line: usize,
}

/// Elements nested deeper than this are refused. modelDescription.xml needs
/// about 6 levels and SSP files a few per nested system.
pub const MAX_DEPTH: usize = 256;

/// Why a document could not be read as XML.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum XmlError {
    #[error("line {line}: {message}")]
    Syntax { line: usize, message: String },
    #[error("line {line}: elements nested deeper than {limit} levels")]
    TooDeep { line: usize, limit: usize },
}

impl XmlError {
    /// The line the error is on.
    pub fn line(&self) -> usize {
        match self {
            XmlError::Syntax { line, .. } | XmlError::TooDeep { line, .. } => *line,
        }
    }
}

impl Element {
    /// The attribute `name` (compared without namespace prefix).
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The first child named `name`.
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Every child named `name`.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

fn local(name: &[u8]) -> String {
    let s = String::from_utf8_lossy(name);
    match s.rfind(':') {
        Some(i) => s[i + 1..].to_string(),
        None => s.into_owned(),
    }
}

/// Line numbers of byte positions, counted from the last position asked
/// for: the reader asks in increasing order, so a document costs one pass.
struct Lines<'a> {
    text: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Lines<'a> {
        Lines {
            text: text.as_bytes(),
            pos: 0,
            line: 1,
        }
    }

    fn at(&mut self, pos: usize) -> usize {
        let pos = pos.min(self.text.len());
        if pos < self.pos {
            self.pos = 0;
            self.line = 1;
        }
        self.line += self.text[self.pos..pos]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.pos = pos;
        self.line
    }
}

fn syntax(line: usize, err: impl std::fmt::Display) -> XmlError {
    XmlError::Syntax {
        line,
        message: err.to_string(),
    }
}

fn start_element(e: &BytesStart, line: usize) -> Result<Element, XmlError> {
    let mut attributes = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| syntax(line, err))?;
        let key = local(a.key.as_ref());
        // Namespace declarations are not data.
        if a.key.as_ref().starts_with(b"xmlns") {
            continue;
        }
        let value = a
            .unescape_value()
            .map_err(|err| syntax(line, err))?
            .into_owned();
        attributes.push((key, value));
    }
    Ok(Element {
        name: local(e.name().as_ref()),
        attributes,
        children: Vec::new(),
        text: String::new(),
        line,
    })
}

/// A complete element goes to its parent, or becomes the root if it is the first.
fn attach(stack: &mut [Element], root: &mut Option<Element>, el: Element) -> Result<(), XmlError> {
    match stack.last_mut() {
        Some(parent) => parent.children.push(el),
        None if root.is_none() => *root = Some(el),
        None => return Err(syntax(el.line, "a second root element")),
    }
    Ok(())
}

/// Parses a whole document and returns its root element.
pub fn parse(text: &str) -> Result<Element, XmlError> {
    let mut reader = Reader::from_str(text);
    let mut lines = Lines::new(text);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let pos = reader.buffer_position() as usize;
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(err) => return Err(syntax(lines.at(reader.error_position() as usize), err)),
        };
        match event {
            Event::Start(e) => {
                let line = lines.at(pos);
                if stack.len() >= MAX_DEPTH {
                    return Err(XmlError::TooDeep {
                        line,
                        limit: MAX_DEPTH,
                    });
                }
                stack.push(start_element(&e, line)?);
            }
            Event::Empty(e) => {
                let el = start_element(&e, lines.at(pos))?;
                attach(&mut stack, &mut root, el)?;
            }
            Event::End(_) => {
                let el = stack
                    .pop()
                    .ok_or_else(|| syntax(lines.at(pos), "closing tag without opening tag"))?;
                attach(&mut stack, &mut root, el)?;
            }
            Event::Text(t) => {
                if let Some(top) = stack.last_mut() {
                    let s = t.decode().map_err(|err| syntax(lines.at(pos), err))?;
                    top.text.push_str(&s);
                }
            }
            Event::CData(t) => {
                if let Some(top) = stack.last_mut() {
                    top.text.push_str(&String::from_utf8_lossy(&t));
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(syntax(
            open.line,
            format!("element <{}> is not closed", open.name),
        ));
    }
    root.ok_or_else(|| syntax(1, "no root element"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_prefixes_and_keeps_lines() {
        let doc = "<?xml version=\"1.0\"?>\n<ssd:A xmlns:ssd=\"x\" b=\"1 &amp; 2\">\n  <ssc:C/>\n</ssd:A>";
        let root = parse(doc).unwrap();
        assert_eq!(root.name, "A");
        assert_eq!(root.attr("b"), Some("1 & 2"));
        assert_eq!(root.attributes.len(), 1);
        assert_eq!(root.children[0].name, "C");
        assert_eq!(root.children[0].line, 3);
    }

    #[test]
    fn unclosed_element_is_an_error_with_line() {
        let err = parse("<a>\n<b>\n</a>").unwrap_err();
        assert!(err.line() >= 2, "{err}");
    }

    #[test]
    fn deep_nesting_is_refused_by_name_not_by_stack_overflow() {
        let n = 200_000;
        let doc = format!("{}{}", "<a>".repeat(n), "</a>".repeat(n));
        let err = parse(&doc).unwrap_err();
        assert_eq!(
            err,
            XmlError::TooDeep {
                line: 1,
                limit: MAX_DEPTH
            }
        );
        let ok = format!("{}{}", "<a>".repeat(MAX_DEPTH), "</a>".repeat(MAX_DEPTH));
        parse(&ok).unwrap();
    }

    #[test]
    fn line_numbers_are_right_after_many_elements() {
        let doc = format!("<r>\n{}<bad x=\"1\" x=\"2\"/></r>", "<v/>\n".repeat(5000));
        assert_eq!(parse(&doc).unwrap_err().line(), 5002);
    }
}
