//! Variable values of every FMI 2.0 / 3.0 type, exact: integers as integers
//! of their signedness (UInt64 up to 2^64 - 1), Float32 as f32, Binary as
//! bytes, arrays as their elements in row-major order; and their text forms
//! (start values, command-line literals, hex for Binary).

use crate::model_description::VarType;

/// A variable's value, in its type's own representation.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// FMI 2 Real, FMI 3 Float64.
    Real(f64),
    /// FMI 3 Float32, exchanged through fmi3Get/SetFloat32.
    Float32(f32),
    /// FMI 2 Integer and Enumeration, FMI 3 Int8..Int64 and Enumeration.
    Integer(i64),
    /// FMI 3 UInt8..UInt64.
    UInt(u64),
    Boolean(bool),
    String(String),
    /// FMI 3 Binary.
    Binary(Vec<u8>),
    /// An FMI 3 array variable's elements, row-major, each of the variable's type.
    Array(Vec<Value>),
}

/// Whether `t` is one of FMI 3's unsigned integer types.
pub fn is_unsigned(t: VarType) -> bool {
    matches!(
        t,
        VarType::UInt8 | VarType::UInt16 | VarType::UInt32 | VarType::UInt64
    )
}

/// The range of an integer type (Enumeration: FMI 3's Int64, FMI 2's Int32
/// fits inside it and is checked where it is set).
pub fn integer_range(t: VarType) -> Option<(i128, i128)> {
    Some(match t {
        VarType::Int8 => (i8::MIN.into(), i8::MAX.into()),
        VarType::UInt8 => (0, u8::MAX.into()),
        VarType::Int16 => (i16::MIN.into(), i16::MAX.into()),
        VarType::UInt16 => (0, u16::MAX.into()),
        VarType::Int32 => (i32::MIN.into(), i32::MAX.into()),
        VarType::UInt32 => (0, u32::MAX.into()),
        VarType::Int64 | VarType::Enumeration => (i64::MIN.into(), i64::MAX.into()),
        VarType::UInt64 => (0, u64::MAX.into()),
        _ => return None,
    })
}

impl Value {
    /// Parses text (a start value, a `--set` argument) as a scalar value of
    /// type `t`; `None` when it is not one, integers out of the type's range
    /// included. Binary is hex (`0x` optional), String the text itself.
    pub fn parse(t: VarType, text: &str) -> Option<Value> {
        let s = text.trim();
        match t {
            VarType::Float64 => parse_float(s).map(Value::Real),
            VarType::Float32 => match s {
                "INF" | "inf" => Some(Value::Float32(f32::INFINITY)),
                "-INF" | "-inf" => Some(Value::Float32(f32::NEG_INFINITY)),
                // Parsed as f32 directly: no double rounding through f64.
                _ => s.parse::<f32>().ok().map(Value::Float32),
            },
            VarType::Boolean => match s {
                "true" | "1" => Some(Value::Boolean(true)),
                "false" | "0" => Some(Value::Boolean(false)),
                _ => None,
            },
            VarType::String => Some(Value::String(text.to_string())),
            VarType::Binary => parse_hex(s).map(Value::Binary),
            VarType::Clock => None,
            t => {
                let (lo, hi) = integer_range(t)?;
                let n: i128 = s.strip_prefix('+').unwrap_or(s).parse().ok()?;
                if n < lo || n > hi {
                    return None;
                }
                Some(if is_unsigned(t) {
                    Value::UInt(n as u64)
                } else {
                    Value::Integer(n as i64)
                })
            }
        }
    }

    /// Parses an FMI 3 array start value: the elements separated by white
    /// space, as modelDescription.xml writes them.
    pub fn parse_start_array(t: VarType, text: &str) -> Option<Vec<Value>> {
        text.split_whitespace()
            .map(|e| Value::parse(t, e))
            .collect()
    }

    /// Parses an array literal of type `t`: `[1, 2, 3]`, nested for more
    /// dimensions (`[[1, 2], [3, 4]]`), String elements in double quotes
    /// (`\"` and `\\` escaped). Returns the literal's shape (outermost
    /// first) and its elements in row-major order.
    pub fn parse_array(t: VarType, text: &str) -> Result<(Vec<usize>, Vec<Value>), String> {
        let mut p = ArrayParser {
            s: text.as_bytes(),
            text,
            at: 0,
            t,
            values: Vec::new(),
        };
        p.skip_ws();
        let shape = p.list()?;
        p.skip_ws();
        if p.at != p.s.len() {
            return Err(format!(
                "unexpected \"{}\" after the array literal",
                &text[p.at..]
            ));
        }
        Ok((shape, p.values))
    }

    /// The value as f64 (booleans as 0/1; integers beyond 2^53 rounded),
    /// `None` for strings, binaries and arrays.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Real(x) => Some(*x),
            Value::Float32(x) => Some(f64::from(*x)),
            Value::Integer(i) => Some(*i as f64),
            Value::UInt(u) => Some(*u as f64),
            Value::Boolean(b) => Some(f64::from(u8::from(*b))),
            Value::String(_) | Value::Binary(_) | Value::Array(_) => None,
        }
    }

    /// An integer value, whatever its signedness.
    pub fn as_i128(&self) -> Option<i128> {
        match self {
            Value::Integer(i) => Some((*i).into()),
            Value::UInt(u) => Some((*u).into()),
            _ => None,
        }
    }

    /// The number of elements: an array's length, 1 for a scalar.
    pub fn len(&self) -> usize {
        match self {
            Value::Array(v) => v.len(),
            _ => 1,
        }
    }

    /// An empty array.
    pub fn is_empty(&self) -> bool {
        matches!(self, Value::Array(v) if v.is_empty())
    }
}

fn parse_float(s: &str) -> Option<f64> {
    match s {
        "INF" | "inf" => Some(f64::INFINITY),
        "-INF" | "-inf" => Some(f64::NEG_INFINITY),
        _ => s.parse().ok(),
    }
}

/// Hex digits (an optional `0x`, white space ignored) as bytes.
// `is_multiple_of` needs Rust 1.87; the workspace's MSRV is 1.80.
#[allow(clippy::manual_is_multiple_of)]
pub fn parse_hex(s: &str) -> Option<Vec<u8>> {
    let s = s
        .strip_prefix("0x")
        .or_else(|| s.strip_prefix("0X"))
        .unwrap_or(s);
    let digits: Vec<u8> = s.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    if digits.len() % 2 != 0 {
        return None;
    }
    digits
        .chunks(2)
        .map(|pair| {
            let hi = (pair[0] as char).to_digit(16)?;
            let lo = (pair[1] as char).to_digit(16)?;
            Some((hi * 16 + lo) as u8)
        })
        .collect()
}

/// Bytes as lowercase hex digits (as `xs:hexBinary` start values and FMPy write them).
pub fn to_hex(bytes: &[u8]) -> String {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(bytes.len() * 2);
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

struct ArrayParser<'a> {
    s: &'a [u8],
    text: &'a str,
    at: usize,
    t: VarType,
    values: Vec<Value>,
}

impl ArrayParser<'_> {
    fn skip_ws(&mut self) {
        while self.at < self.s.len() && self.s[self.at].is_ascii_whitespace() {
            self.at += 1;
        }
    }

    fn peek(&self) -> Option<u8> {
        self.s.get(self.at).copied()
    }

    /// `[ item, item, ... ]`: the shape below and including this list.
    fn list(&mut self) -> Result<Vec<usize>, String> {
        if self.peek() != Some(b'[') {
            return Err("an array literal starts with '['".into());
        }
        self.at += 1;
        let mut count = 0usize;
        let mut inner: Option<Vec<usize>> = None;
        loop {
            self.skip_ws();
            if self.peek() == Some(b']') && count == 0 {
                self.at += 1;
                return Ok(vec![0]);
            }
            let shape = if self.peek() == Some(b'[') {
                self.list()?
            } else {
                self.scalar()?;
                Vec::new()
            };
            match &inner {
                None => inner = Some(shape),
                Some(first) if *first != shape => {
                    return Err(format!(
                        "ragged array literal: element {} has shape {}, the first {}",
                        count + 1,
                        shape_text(&shape),
                        shape_text(first)
                    ))
                }
                Some(_) => {}
            }
            count += 1;
            self.skip_ws();
            match self.peek() {
                Some(b',') => self.at += 1,
                Some(b']') => {
                    self.at += 1;
                    let mut shape = vec![count];
                    shape.extend(inner.unwrap_or_default());
                    return Ok(shape);
                }
                _ => return Err("expected ',' or ']' in the array literal".into()),
            }
        }
    }

    fn scalar(&mut self) -> Result<(), String> {
        let start = self.at;
        let value = if self.t == VarType::String {
            if self.peek() != Some(b'"') {
                return Err("String elements are written in double quotes".into());
            }
            self.at += 1;
            let mut out = String::new();
            loop {
                let rest = &self.text[self.at..];
                let mut chars = rest.chars();
                match chars.next() {
                    None => return Err("unterminated string in the array literal".into()),
                    Some('"') => {
                        self.at += 1;
                        break;
                    }
                    Some('\\') => match chars.next() {
                        Some(c @ ('"' | '\\')) => {
                            out.push(c);
                            self.at += 2;
                        }
                        _ => return Err("only \\\" and \\\\ are escapes in a string".into()),
                    },
                    Some(c) => {
                        out.push(c);
                        self.at += c.len_utf8();
                    }
                }
            }
            Value::String(out)
        } else {
            while self.at < self.s.len() && !matches!(self.s[self.at], b',' | b']' | b'[') {
                self.at += 1;
            }
            let token = self.text[start..self.at].trim();
            Value::parse(self.t, token)
                .ok_or_else(|| format!("\"{token}\" is not a valid {:?} value", self.t))?
        };
        self.values.push(value);
        Ok(())
    }
}

/// A shape as a user reads it: `[2,3]`, `scalar` for none.
pub fn shape_text(shape: &[usize]) -> String {
    if shape.is_empty() {
        return "scalar".into();
    }
    let dims: Vec<String> = shape.iter().map(|n| n.to_string()).collect();
    format!("[{}]", dims.join(","))
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            // Shortest representation that reads back to the same f64 / f32.
            Value::Real(x) => write!(f, "{x:?}"),
            Value::Float32(x) => write!(f, "{x:?}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::UInt(u) => write!(f, "{u}"),
            Value::Boolean(b) => write!(f, "{}", if *b { 1 } else { 0 }),
            Value::String(s) => f.write_str(s),
            Value::Binary(b) => f.write_str(&to_hex(b)),
            Value::Array(items) => {
                f.write_str("[")?;
                for (k, v) in items.iter().enumerate() {
                    if k > 0 {
                        f.write_str(", ")?;
                    }
                    match v {
                        Value::String(s) => {
                            write!(f, "\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))?
                        }
                        other => write!(f, "{other}")?,
                    }
                }
                f.write_str("]")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_parse_exactly_within_their_type() {
        assert_eq!(
            Value::parse(VarType::UInt64, "18446744073709551615"),
            Some(Value::UInt(u64::MAX))
        );
        assert_eq!(
            Value::parse(VarType::UInt64, "9223372036854775808"),
            Some(Value::UInt(1 << 63))
        );
        assert_eq!(Value::parse(VarType::UInt64, "18446744073709551616"), None);
        assert_eq!(Value::parse(VarType::UInt64, "-1"), None);
        assert_eq!(
            Value::parse(VarType::Int64, "-9223372036854775808"),
            Some(Value::Integer(i64::MIN))
        );
        assert_eq!(Value::parse(VarType::Int8, "-129"), None);
        assert_eq!(Value::parse(VarType::UInt8, "255"), Some(Value::UInt(255)));
        assert_eq!(Value::parse(VarType::Int32, "1.5"), None);
    }

    #[test]
    fn float32_is_parsed_and_shown_as_f32() {
        let v = Value::parse(VarType::Float32, "0.1").unwrap();
        assert_eq!(v, Value::Float32(0.1f32));
        assert_eq!(v.to_string(), "0.1");
        assert_eq!(v.as_f64(), Some(f64::from(0.1f32)));
    }

    #[test]
    fn binary_is_hex() {
        assert_eq!(
            Value::parse(VarType::Binary, "0x00ff10"),
            Some(Value::Binary(vec![0, 255, 16]))
        );
        assert_eq!(Value::parse(VarType::Binary, "abc"), None);
        assert_eq!(Value::Binary(vec![0xde, 0xad]).to_string(), "dead");
    }

    #[test]
    fn array_literals_nested_and_checked() {
        let (shape, v) = Value::parse_array(VarType::Float64, "[[1, 2], [3, 4.5]]").unwrap();
        assert_eq!(shape, [2, 2]);
        assert_eq!(v[3], Value::Real(4.5));
        let (shape, v) = Value::parse_array(VarType::UInt64, " [18446744073709551615] ").unwrap();
        assert_eq!((shape, v), (vec![1], vec![Value::UInt(u64::MAX)]));
        let err = Value::parse_array(VarType::Float64, "[[1, 2], [3]]").unwrap_err();
        assert!(err.contains("ragged"), "{err}");
        let err = Value::parse_array(VarType::Int8, "[1, 300]").unwrap_err();
        assert!(err.contains("\"300\""), "{err}");
        assert!(Value::parse_array(VarType::Float64, "[1, 2] x").is_err());
        let (_, s) = Value::parse_array(VarType::String, r#"["a,b", "q\"x"]"#).unwrap();
        assert_eq!(
            s,
            [Value::String("a,b".into()), Value::String("q\"x".into())]
        );
        assert_eq!(Value::Array(s).to_string(), r#"["a,b", "q\"x"]"#);
    }

    #[test]
    fn start_arrays_are_space_separated() {
        assert_eq!(
            Value::parse_start_array(VarType::Float64, "1 0\n 2"),
            Some(vec![Value::Real(1.0), Value::Real(0.0), Value::Real(2.0)])
        );
    }
}
