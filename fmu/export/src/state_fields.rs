//! The fields of a model's internal state, visited once for every use: a
//! model lists its state in one method, [`crate::Model::state_fields`],
//! calling one [`StateFields`] method per field in a fixed order, and that
//! one list counts the serialized size, writes the bytes, reads them back
//! and hashes the layout (every field's name, type and length), so the four
//! can never disagree.
//!
//! Every field is written explicitly, little-endian, at a fixed size: an
//! `Option` is a tag byte and its value (zeros when `None`), so a model's
//! state has the same length whatever its values. The list must not depend
//! on the values (no field visited only sometimes): the layout hash is
//! computed once, from a model built from the start values.

use crate::error::StateError;

/// FNV-1a, 64 bit: the layout hash (not a checksum; the format has CRC-32 for that).
pub(crate) struct Fnv(u64);

impl Fnv {
    pub(crate) const fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    pub(crate) fn bytes(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// A field: its name, type and element count, with separators so that
    /// `("ab", "c")` and `("a", "bc")` differ.
    pub(crate) fn field(&mut self, name: &str, ty: &str, n: usize) {
        self.bytes(name.as_bytes());
        self.bytes(b"\x1f");
        self.bytes(ty.as_bytes());
        self.bytes(&(n as u64).to_le_bytes());
        self.bytes(b"\x1e");
    }

    pub(crate) fn finish(&self) -> u64 {
        self.0
    }
}

enum Mode<'a> {
    /// Count the bytes the fields take.
    Size(usize),
    /// Write them at `pos` into the buffer (sized by a `Size` pass before).
    Write { buf: &'a mut [u8], pos: usize },
    /// Read them from `pos`.
    Read { buf: &'a [u8], pos: usize },
    /// Hash names, types and lengths; no value is touched.
    Layout(Fnv),
}

/// The visitor a model's [`crate::Model::state_fields`] calls once per
/// field. In the write, size and layout passes a field is only read; in the
/// read pass it is overwritten with the value from the buffer.
pub struct StateFields<'a> {
    mode: Mode<'a>,
}

/// A fixed-size value the format stores: its type name (for the layout
/// hash), its byte length, and its little-endian encoding.
trait Field: Copy {
    const TYPE: &'static str;
    const SIZE: usize;
    fn put(self, out: &mut [u8]);
    fn take(name: &'static str, bytes: &[u8]) -> Result<Self, StateError>;
}

macro_rules! number_field {
    ($t:ty, $name:literal) => {
        impl Field for $t {
            const TYPE: &'static str = $name;
            const SIZE: usize = std::mem::size_of::<$t>();
            fn put(self, out: &mut [u8]) {
                out.copy_from_slice(&self.to_le_bytes());
            }
            fn take(_: &'static str, bytes: &[u8]) -> Result<Self, StateError> {
                let mut b = [0u8; std::mem::size_of::<$t>()];
                b.copy_from_slice(bytes);
                Ok(<$t>::from_le_bytes(b))
            }
        }
    };
}

number_field!(f64, "f64");
number_field!(u64, "u64");
number_field!(u32, "u32");
number_field!(i32, "i32");
number_field!(u8, "u8");

impl Field for bool {
    const TYPE: &'static str = "bool";
    const SIZE: usize = 1;
    fn put(self, out: &mut [u8]) {
        out[0] = u8::from(self);
    }
    fn take(name: &'static str, bytes: &[u8]) -> Result<Self, StateError> {
        match bytes[0] {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(StateError::BadField {
                name,
                value: u64::from(other),
                reason: "a boolean is stored as 0 or 1",
            }),
        }
    }
}

impl<'a> StateFields<'a> {
    pub(crate) fn size() -> Self {
        StateFields {
            mode: Mode::Size(0),
        }
    }

    pub(crate) fn writer(buf: &'a mut [u8]) -> Self {
        StateFields {
            mode: Mode::Write { buf, pos: 0 },
        }
    }

    pub(crate) fn reader(buf: &'a [u8]) -> Self {
        StateFields {
            mode: Mode::Read { buf, pos: 0 },
        }
    }

    pub(crate) fn layout() -> Self {
        StateFields {
            mode: Mode::Layout(Fnv::new()),
        }
    }

    /// Bytes counted, written or read so far.
    pub(crate) fn position(&self) -> usize {
        match &self.mode {
            Mode::Size(n) => *n,
            Mode::Write { pos, .. } | Mode::Read { pos, .. } => *pos,
            Mode::Layout(_) => 0,
        }
    }

    pub(crate) fn layout_hash(&self) -> u64 {
        match &self.mode {
            Mode::Layout(h) => h.finish(),
            _ => 0,
        }
    }

    /// `n` consecutive values of one type under one name.
    fn values<T: Field>(&mut self, name: &'static str, xs: &mut [T]) -> Result<(), StateError> {
        let len = T::SIZE * xs.len();
        match &mut self.mode {
            Mode::Size(n) => *n += len,
            Mode::Layout(h) => h.field(name, T::TYPE, xs.len()),
            Mode::Write { buf, pos } => {
                let out = buf
                    .get_mut(*pos..*pos + len)
                    .ok_or(StateError::Overrun { name })?;
                for (x, o) in xs.iter().zip(out.chunks_exact_mut(T::SIZE)) {
                    x.put(o);
                }
                *pos += len;
            }
            Mode::Read { buf, pos } => {
                let bytes = buf
                    .get(*pos..*pos + len)
                    .ok_or(StateError::Overrun { name })?;
                for (x, b) in xs.iter_mut().zip(bytes.chunks_exact(T::SIZE)) {
                    *x = T::take(name, b)?;
                }
                *pos += len;
            }
        }
        Ok(())
    }

    fn one<T: Field>(&mut self, name: &'static str, x: &mut T) -> Result<(), StateError> {
        self.values(name, std::slice::from_mut(x))
    }

    pub fn f64(&mut self, name: &'static str, x: &mut f64) -> Result<(), StateError> {
        self.one(name, x)
    }

    pub fn u64(&mut self, name: &'static str, x: &mut u64) -> Result<(), StateError> {
        self.one(name, x)
    }

    pub fn u32(&mut self, name: &'static str, x: &mut u32) -> Result<(), StateError> {
        self.one(name, x)
    }

    pub fn i32(&mut self, name: &'static str, x: &mut i32) -> Result<(), StateError> {
        self.one(name, x)
    }

    pub fn u8(&mut self, name: &'static str, x: &mut u8) -> Result<(), StateError> {
        self.one(name, x)
    }

    pub fn bool(&mut self, name: &'static str, x: &mut bool) -> Result<(), StateError> {
        self.one(name, x)
    }

    pub fn f64s(&mut self, name: &'static str, xs: &mut [f64]) -> Result<(), StateError> {
        self.values(name, xs)
    }

    pub fn u64s(&mut self, name: &'static str, xs: &mut [u64]) -> Result<(), StateError> {
        self.values(name, xs)
    }

    pub fn i32s(&mut self, name: &'static str, xs: &mut [i32]) -> Result<(), StateError> {
        self.values(name, xs)
    }

    pub fn bools(&mut self, name: &'static str, xs: &mut [bool]) -> Result<(), StateError> {
        self.values(name, xs)
    }

    /// An index or count stored as `u64` that must be below `bound` (a
    /// queue's head, a ring buffer's length, an enum's code): a value out of
    /// range is refused by name instead of indexing out of bounds later.
    pub fn index(
        &mut self,
        name: &'static str,
        x: &mut usize,
        bound: usize,
    ) -> Result<(), StateError> {
        let mut v = *x as u64;
        self.one(name, &mut v)?;
        if v >= bound as u64 {
            return Err(StateError::BadField {
                name,
                value: v,
                reason: "index out of range",
            });
        }
        *x = v as usize;
        Ok(())
    }

    /// An optional block of `N` floats: a tag byte (0 = `None`, 1 = `Some`)
    /// and always `N` values (zeros for `None`), so the size is fixed.
    pub fn option_f64s<const N: usize>(
        &mut self,
        name: &'static str,
        x: &mut Option<[f64; N]>,
    ) -> Result<(), StateError> {
        let mut some = x.is_some();
        let mut v = x.unwrap_or([0.0; N]);
        self.one(name, &mut some)?;
        self.values(name, &mut v)?;
        if matches!(self.mode, Mode::Read { .. }) {
            *x = some.then_some(v);
        }
        Ok(())
    }

    /// An optional float, stored as [`StateFields::option_f64s`] with `N = 1`.
    pub fn option_f64(
        &mut self,
        name: &'static str,
        x: &mut Option<f64>,
    ) -> Result<(), StateError> {
        let mut a = x.map(|v| [v]);
        self.option_f64s(name, &mut a)?;
        *x = a.map(|[v]| v);
        Ok(())
    }

    /// Whether this pass reads: the model then rebuilds what it derives
    /// from the fields (a cache) after the last one.
    pub fn is_reading(&self) -> bool {
        matches!(self.mode, Mode::Read { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn visit(f: &mut StateFields, s: &mut (f64, [i32; 2], bool, Option<[f64; 2]>, usize)) {
        f.f64("a", &mut s.0).unwrap();
        f.i32s("b", &mut s.1).unwrap();
        f.bool("c", &mut s.2).unwrap();
        f.option_f64s("d", &mut s.3).unwrap();
        f.index("e", &mut s.4, 8).unwrap();
    }

    #[test]
    fn one_list_sizes_writes_reads_and_hashes() {
        let mut s = (-1.5, [3, -4], true, Some([2.0, f64::MIN_POSITIVE]), 7);
        let mut size = StateFields::size();
        visit(&mut size, &mut s);
        let n = size.position();
        assert_eq!(n, 8 + 8 + 1 + 1 + 16 + 8);
        let mut buf = vec![0u8; n];
        let mut w = StateFields::writer(&mut buf);
        visit(&mut w, &mut s);
        assert_eq!(w.position(), n);
        assert_eq!(&buf[..8], &(-1.5f64).to_le_bytes());
        let mut back = (0.0, [0; 2], false, None, 0);
        let mut r = StateFields::reader(&buf);
        visit(&mut r, &mut back);
        assert_eq!(back, s);
        let mut none = (0.0, [0; 2], false, None, 0);
        let mut l = StateFields::layout();
        visit(&mut l, &mut none);
        let mut l2 = StateFields::layout();
        visit(&mut l2, &mut s);
        assert_eq!(
            l.layout_hash(),
            l2.layout_hash(),
            "values do not enter the layout"
        );
    }

    #[test]
    fn bad_values_and_short_buffers_are_named() {
        let mut x = false;
        let e = StateFields::reader(&[2]).bool("flag", &mut x).unwrap_err();
        assert!(e.to_string().contains("flag"), "{e}");
        let mut i = 0usize;
        let e = StateFields::reader(&9u64.to_le_bytes())
            .index("head", &mut i, 4)
            .unwrap_err();
        assert!(e.to_string().contains("head"), "{e}");
        let mut f = 0.0;
        let e = StateFields::reader(&[0; 4]).f64("y", &mut f).unwrap_err();
        assert_eq!(e, StateError::Overrun { name: "y" });
    }
}
