//! The byte format of a serialized FMU state (`SerializeFMUState` /
//! `DeserializeFMUState`, both standards), little-endian throughout:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 8 | magic `FMUSTATE` |
//! | 8 | 4 | format version ([`FORMAT_VERSION`]) |
//! | 12 | 8 | layout hash: FNV-1a of every field's name, type and length (value store and model), and the model's `STATE_REVISION` |
//! | 20 | 8 | payload length `p` |
//! | 28 | 4 | CRC-32 (IEEE) of every byte of the state but these four |
//! | 32 | 2 | model name length `m` |
//! | 34 | 2 | instantiationToken / GUID length `g` |
//! | 36 | m | model name (UTF-8) |
//! | 36 + m | g | instantiationToken / GUID |
//! | 36 + m + g | p | payload |
//!
//! The payload: the instance's state-machine state, start and stop time,
//! whether the model must be rebuilt, every slot of the value store, and,
//! if a model exists, the fields its [`Model::state_fields`] lists. Reading
//! checks, in this order, the length against the header, the magic, the
//! version, the checksum, the model name, the token and the layout, then
//! reads the payload into a new state: a refused buffer changes nothing.

use crate::error::StateError;
use crate::instance::{Snapshot, State};
use crate::state_fields::{Fnv, StateFields};
use crate::table::Table;
use crate::Model;

/// The first eight bytes of every serialized state.
pub const MAGIC: [u8; 8] = *b"FMUSTATE";
/// The version of the format above this library writes and reads.
pub const FORMAT_VERSION: u32 = 1;

const FIXED_HEADER: usize = 36;
const CRC_AT: std::ops::Range<usize> = 28..32;

fn u16_at(b: &[u8], at: usize) -> usize {
    usize::from(u16::from_le_bytes([b[at], b[at + 1]]))
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    u64::from_le_bytes(a)
}

fn checksum(state: &[u8]) -> u32 {
    let mut h = crc32fast::Hasher::new();
    h.update(&state[..CRC_AT.start]);
    h.update(&state[CRC_AT.end..]);
    h.finalize()
}

/// The instance's part of the payload and then the model's: one list for
/// every pass (see [`StateFields`]).
fn visit<M: Model>(f: &mut StateFields, s: &mut Snapshot<M>) -> Result<(), StateError> {
    let mut code = s.state as usize;
    f.index("instance.state", &mut code, State::ALL.len())?;
    s.state = State::ALL[code];
    f.f64("instance.start_time", &mut s.start_time)?;
    f.option_f64("instance.stop_time", &mut s.stop_time)?;
    f.bool("instance.init_dirty", &mut s.init_dirty)?;
    s.values.state_fields(f)?;
    let mut has_model = s.model.is_some();
    f.bool("instance.has_model", &mut has_model)?;
    if f.is_reading() {
        if !has_model && matches!(s.state, State::StepMode | State::Terminated) {
            return Err(StateError::BadField {
                name: "instance.has_model",
                value: 0,
                reason: "an instance in step mode or terminated has a model",
            });
        }
        s.model = if has_model {
            Some(rebuild::<M>(s)?)
        } else {
            None
        };
    }
    if let Some(m) = s.model.as_mut() {
        m.state_fields(f)?;
    }
    Ok(())
}

fn rebuild<M: Model>(s: &Snapshot<M>) -> Result<M, StateError> {
    match M::rebuild(&s.values, s.start_time) {
        None => Err(StateError::NotSerializable),
        Some(Ok(m)) => Ok(m),
        Some(Err(e)) => Err(StateError::Rebuild {
            message: e.to_string(),
        }),
    }
}

/// A state as the FMU has it after instantiation (the start values, no model).
fn instantiated<M: Model>(table: &Table) -> Snapshot<M> {
    Snapshot {
        state: State::Instantiated,
        values: table.start.clone(),
        model: None,
        start_time: 0.0,
        stop_time: None,
        init_dirty: true,
    }
}

/// The same with the model built from the start values: the shape every
/// state of this FMU has.
fn shape<M: Model>(table: &Table) -> Result<Snapshot<M>, StateError> {
    let mut s = instantiated(table);
    s.model = Some(rebuild::<M>(&s)?);
    Ok(s)
}

/// The layout hash of `M`'s states, computed once per process.
fn layout<M: Model>(table: &Table) -> Result<u64, StateError> {
    table
        .state_layout
        .get_or_init(|| {
            let mut s = shape::<M>(table)?;
            let mut f = StateFields::layout();
            visit(&mut f, &mut s)?;
            let mut h = Fnv::new();
            h.bytes(&f.layout_hash().to_le_bytes());
            h.bytes(&M::STATE_REVISION.to_le_bytes());
            Ok(h.finish())
        })
        .clone()
}

fn identity(table: &Table) -> (&'static str, &str) {
    (table.description.info.model_name, table.guid())
}

/// The length of `s` serialized.
pub(crate) fn size<M: Model>(table: &Table, s: &mut Snapshot<M>) -> Result<usize, StateError> {
    layout::<M>(table)?;
    let (name, token) = identity(table);
    let mut f = StateFields::size();
    visit(&mut f, s)?;
    Ok(FIXED_HEADER + name.len() + token.len() + f.position())
}

/// Write `s` into `out` (at least [`size`] bytes); returns the length written.
pub(crate) fn write<M: Model>(
    table: &Table,
    s: &mut Snapshot<M>,
    out: &mut [u8],
) -> Result<usize, StateError> {
    let needed = size(table, s)?;
    if out.len() < needed {
        return Err(StateError::BufferTooSmall {
            size: out.len(),
            needed,
        });
    }
    let out = &mut out[..needed];
    let (name, token) = identity(table);
    let payload_at = FIXED_HEADER + name.len() + token.len();
    let mut f = StateFields::writer(&mut out[payload_at..]);
    visit(&mut f, s)?;
    let payload = f.position();
    out[0..8].copy_from_slice(&MAGIC);
    out[8..12].copy_from_slice(&FORMAT_VERSION.to_le_bytes());
    out[12..20].copy_from_slice(&layout::<M>(table)?.to_le_bytes());
    out[20..28].copy_from_slice(&(payload as u64).to_le_bytes());
    // Model names and tokens are short identifiers; the table validates them.
    out[32..34].copy_from_slice(&(name.len() as u16).to_le_bytes());
    out[34..36].copy_from_slice(&(token.len() as u16).to_le_bytes());
    out[FIXED_HEADER..FIXED_HEADER + name.len()].copy_from_slice(name.as_bytes());
    out[FIXED_HEADER + name.len()..payload_at].copy_from_slice(token.as_bytes());
    let crc = checksum(out);
    out[CRC_AT].copy_from_slice(&crc.to_le_bytes());
    Ok(needed)
}

/// A new state from `bytes`, every check passed; nothing else changes.
pub(crate) fn read<M: Model>(table: &Table, bytes: &[u8]) -> Result<Snapshot<M>, StateError> {
    let truncated = |needed| StateError::Truncated {
        size: bytes.len(),
        needed,
    };
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return Err(StateError::NotAState {
            expected: "FMUSTATE",
        });
    }
    if bytes.len() < FIXED_HEADER {
        return Err(truncated(FIXED_HEADER));
    }
    let version = u32_at(bytes, 8);
    if version != FORMAT_VERSION {
        return Err(StateError::FormatVersion {
            found: version,
            supported: FORMAT_VERSION,
        });
    }
    let (name_len, token_len) = (u16_at(bytes, 32), u16_at(bytes, 34));
    let payload_len = u64_at(bytes, 20);
    let payload_at = FIXED_HEADER + name_len + token_len;
    let needed = usize::try_from(payload_len)
        .ok()
        .and_then(|p| p.checked_add(payload_at))
        .unwrap_or(usize::MAX);
    if bytes.len() < needed {
        return Err(truncated(needed));
    }
    if bytes.len() > needed {
        return Err(StateError::TooLong {
            size: bytes.len(),
            needed,
        });
    }
    let stored = u32_at(bytes, CRC_AT.start);
    let computed = checksum(bytes);
    if stored != computed {
        return Err(StateError::Corrupted { stored, computed });
    }
    let (name, token) = identity(table);
    let found_name = &bytes[FIXED_HEADER..FIXED_HEADER + name_len];
    if found_name != name.as_bytes() {
        return Err(StateError::OtherModel {
            found: String::from_utf8_lossy(found_name).into_owned(),
            expected: name,
        });
    }
    let found_token = &bytes[FIXED_HEADER + name_len..payload_at];
    if found_token != token.as_bytes() {
        return Err(StateError::OtherVersion {
            model: name,
            found: String::from_utf8_lossy(found_token).into_owned(),
            expected: token.to_string(),
        });
    }
    let expected = layout::<M>(table)?;
    let found = u64_at(bytes, 12);
    if found != expected {
        return Err(StateError::Layout {
            model: name,
            found,
            expected,
        });
    }
    let payload = &bytes[payload_at..];
    let mut s = instantiated(table);
    let mut f = StateFields::reader(payload);
    visit(&mut f, &mut s)?;
    if f.position() != payload.len() {
        return Err(StateError::PayloadLength {
            declared: payload.len(),
            used: f.position(),
        });
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampled_lag::SampledLag;
    use crate::{Model, Values};

    /// SampledLag with one more field in its state: what a later build
    /// with a changed internal state would be.
    struct Extended(SampledLag, f64);

    impl Model for Extended {
        type Error = <SampledLag as Model>::Error;
        fn description() -> model_description::FmuDescription {
            SampledLag::description()
        }
        fn initialize(v: &mut Values, start: f64) -> Result<Self, Self::Error> {
            SampledLag::initialize(v, start).map(|m| Extended(m, 0.0))
        }
        fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> Result<(), Self::Error> {
            self.0.do_step(v, t, h)
        }
        fn rebuild(v: &Values, start: f64) -> Option<Result<Self, Self::Error>> {
            SampledLag::rebuild(v, start).map(|r| r.map(|m| Extended(m, 0.0)))
        }
        fn state_fields(&mut self, f: &mut StateFields) -> Result<(), StateError> {
            self.0.state_fields(f)?;
            f.f64("extra", &mut self.1)
        }
    }

    /// The same fields as SampledLag, their meaning changed.
    struct Revised(SampledLag);

    impl Model for Revised {
        type Error = <SampledLag as Model>::Error;
        const STATE_REVISION: u32 = 2;
        fn description() -> model_description::FmuDescription {
            SampledLag::description()
        }
        fn initialize(v: &mut Values, start: f64) -> Result<Self, Self::Error> {
            SampledLag::initialize(v, start).map(Revised)
        }
        fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> Result<(), Self::Error> {
            self.0.do_step(v, t, h)
        }
        fn rebuild(v: &Values, start: f64) -> Option<Result<Self, Self::Error>> {
            SampledLag::rebuild(v, start).map(|r| r.map(Revised))
        }
        fn state_fields(&mut self, f: &mut StateFields) -> Result<(), StateError> {
            self.0.state_fields(f)
        }
    }

    fn table() -> Table {
        Table::new(SampledLag::description()).unwrap()
    }

    fn bytes_of<M: Model>(t: &Table) -> Vec<u8> {
        let mut s = shape::<M>(t).unwrap();
        let mut out = vec![0u8; size(t, &mut s).unwrap()];
        write(t, &mut s, &mut out).unwrap();
        out
    }

    #[test]
    fn a_changed_internal_state_is_another_layout() {
        let (a, b, c) = (table(), table(), table());
        let lag = layout::<SampledLag>(&a).unwrap();
        assert_ne!(lag, layout::<Extended>(&b).unwrap(), "a field added");
        assert_ne!(lag, layout::<Revised>(&c).unwrap(), "STATE_REVISION raised");
        // The GUID is the same (the interface did not change); the layout refuses.
        let old = bytes_of::<SampledLag>(&a);
        for e in [
            read::<Extended>(&b, &old).err().unwrap(),
            read::<Revised>(&c, &old).err().unwrap(),
        ] {
            assert!(
                matches!(
                    e,
                    StateError::Layout {
                        model: "SampledLag",
                        ..
                    }
                ),
                "{e}"
            );
            assert!(
                e.to_string()
                    .contains("another version of its internal state"),
                "{e}"
            );
        }
        assert!(read::<SampledLag>(&table(), &old).is_ok());
    }

    #[test]
    fn every_state_of_a_model_has_one_size_once_it_has_a_model() {
        let t = table();
        let mut s = shape::<SampledLag>(&t).unwrap();
        let n = size(&t, &mut s).unwrap();
        s.stop_time = Some(10.0);
        s.values.set_real(crate::sampled_lag::table::U, 3.0);
        assert_eq!(size(&t, &mut s).unwrap(), n);
    }
}
