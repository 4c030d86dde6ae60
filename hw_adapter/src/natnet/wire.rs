//! The NatNet wire format (OptiTrack Motive's streaming protocol), as far as
//! this adapter needs it: the packet header, the connect/server-info exchange,
//! and `NAT_FRAMEOFDATA` frames of bitstream versions 3.x and 4.x, decoded up
//! to and including the rigid bodies and encoded in full (for the loopback
//! server the tests use).
//!
//! Layout sources (read, not copied): the NatNet SDK 3.1 `PacketClient.cpp`
//! and `NatNetTypes.h`, the SDK 4.x `NatNetClient.py`, and the PyPI `natnet`
//! package's `data_frame.py`. All integers and floats are little-endian.
//! From 4.1 on, every data set count is followed by its size in bytes.

/// Message ids (`iMessage`).
pub const NAT_CONNECT: u16 = 0;
pub const NAT_SERVERINFO: u16 = 1;
pub const NAT_REQUEST: u16 = 2;
pub const NAT_RESPONSE: u16 = 3;
pub const NAT_FRAMEOFDATA: u16 = 7;
pub const NAT_KEEPALIVE: u16 = 10;

/// Default ports and multicast group of Motive.
pub const DEFAULT_COMMAND_PORT: u16 = 1510;
pub const DEFAULT_DATA_PORT: u16 = 1511;
pub const DEFAULT_MULTICAST_GROUP: &str = "239.255.42.99";

/// Bit 0 of a rigid body's `params`: tracked successfully in this frame.
pub const RIGID_BODY_TRACKING_VALID: u16 = 0x01;

/// Size of `sSender` (name\[256\], Version\[4\], NatNetVersion\[4\]).
pub const SENDER_LEN: usize = 264;
/// Size of the NatNet 4 `sSender_Server` (sSender + clock u64 + data port u16
/// + multicast flag u8 + group address \[4\]), packed.
pub const SENDER_SERVER_LEN: usize = SENDER_LEN + 8 + 2 + 1 + 4;

/// A bitstream version `major.minor`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Version {
    pub major: u8,
    pub minor: u8,
}

impl Version {
    pub const fn new(major: u8, minor: u8) -> Version {
        Version { major, minor }
    }
    /// Data set sizes in bytes follow every count from 4.1 on.
    fn has_dataset_sizes(self) -> bool {
        self >= Version::new(4, 1)
    }
    /// Whether this decoder knows the layout (3.0 up to 4.x).
    pub fn is_supported(self) -> bool {
        self.major == 3 || self.major == 4
    }
}

impl std::fmt::Display for Version {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.major, self.minor)
    }
}

/// Why a datagram is not a valid NatNet packet.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WireError {
    #[error("datagram of {0} bytes is shorter than the 4-byte NatNet header")]
    NoHeader(usize),
    #[error("header announces {announced} payload bytes but the datagram carries {actual}")]
    LengthMismatch { announced: usize, actual: usize },
    #[error("frame truncated while reading {what} at byte {at}")]
    Truncated { what: &'static str, at: usize },
    #[error("implausible {what} count {count}")]
    BadCount { what: &'static str, count: i64 },
    #[error("data set size {announced} of {what} disagrees with its content ({actual} bytes)")]
    DatasetSize {
        what: &'static str,
        announced: usize,
        actual: usize,
    },
    #[error("NatNet bitstream version {0} is not supported (3.x and 4.x are)")]
    Unsupported(Version),
    #[error("message id {0} where {1} was expected")]
    UnexpectedMessage(u16, u16),
}

/// One rigid body of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    pub id: i32,
    pub position: [f32; 3],
    /// Quaternion in NatNet's order (qx, qy, qz, qw).
    pub orientation: [f32; 4],
    pub mean_error: f32,
    pub params: u16,
}

impl RigidBody {
    pub fn tracking_valid(&self) -> bool {
        self.params & RIGID_BODY_TRACKING_VALID != 0
    }
}

/// What the adapter takes from a `NAT_FRAMEOFDATA` message.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub frame_number: i32,
    pub rigid_bodies: Vec<RigidBody>,
}

impl Frame {
    pub fn empty() -> Frame {
        Frame {
            frame_number: 0,
            rigid_bodies: Vec::new(),
        }
    }
    pub fn with_capacity(bodies: usize) -> Frame {
        Frame {
            frame_number: 0,
            rigid_bodies: Vec::with_capacity(bodies),
        }
    }
}

/// The server's answer to `NAT_CONNECT`.
#[derive(Debug, Clone, PartialEq)]
pub struct ServerInfo {
    pub application: String,
    pub server_version: [u8; 4],
    pub natnet_version: [u8; 4],
}

impl ServerInfo {
    pub fn version(&self) -> Version {
        Version::new(self.natnet_version[0], self.natnet_version[1])
    }
}

/// The message id and payload of a datagram, after checking the header.
pub fn split_header(datagram: &[u8]) -> Result<(u16, &[u8]), WireError> {
    if datagram.len() < 4 {
        return Err(WireError::NoHeader(datagram.len()));
    }
    let id = u16::from_le_bytes([datagram[0], datagram[1]]);
    let announced = u16::from_le_bytes([datagram[2], datagram[3]]) as usize;
    let payload = &datagram[4..];
    // nDataBytes is a u16: large frames wrap it, so only a payload shorter
    // than announced is an error; a longer one must agree modulo 65536.
    if payload.len() < announced || (payload.len() & 0xFFFF) != announced {
        return Err(WireError::LengthMismatch {
            announced,
            actual: payload.len(),
        });
    }
    Ok((id, payload))
}

fn packet(id: u16, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + 4);
    out.extend_from_slice(&id.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u16).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

/// `NAT_CONNECT` as the NatNet 4 clients send it: "Ping", zero padding, and the
/// requested bitstream version at bytes 265..269 of the payload.
pub fn encode_connect(requested: Version) -> Vec<u8> {
    let mut payload = vec![0u8; 271];
    payload[..4].copy_from_slice(b"Ping");
    payload[265] = requested.major;
    payload[266] = requested.minor;
    packet(NAT_CONNECT, &payload)
}

/// `NAT_KEEPALIVE`, sent by unicast clients so the server keeps streaming.
pub fn encode_keepalive() -> Vec<u8> {
    packet(NAT_KEEPALIVE, &[0])
}

/// `NAT_SERVERINFO`: `sSender`, and for NatNet 4 the `sSender_Server` tail.
pub fn encode_server_info(
    info: &ServerInfo,
    data_port: u16,
    multicast: Option<[u8; 4]>,
) -> Vec<u8> {
    let mut payload = vec![0u8; SENDER_LEN];
    let name = info.application.as_bytes();
    let n = name.len().min(255);
    payload[..n].copy_from_slice(&name[..n]);
    payload[256..260].copy_from_slice(&info.server_version);
    payload[260..264].copy_from_slice(&info.natnet_version);
    if info.natnet_version[0] >= 4 {
        payload.extend_from_slice(&1_000_000_000u64.to_le_bytes());
        payload.extend_from_slice(&data_port.to_le_bytes());
        payload.push(u8::from(multicast.is_some()));
        payload.extend_from_slice(&multicast.unwrap_or([0; 4]));
    }
    packet(NAT_SERVERINFO, &payload)
}

pub fn decode_server_info(datagram: &[u8]) -> Result<ServerInfo, WireError> {
    let (id, payload) = split_header(datagram)?;
    if id != NAT_SERVERINFO {
        return Err(WireError::UnexpectedMessage(id, NAT_SERVERINFO));
    }
    if payload.len() < SENDER_LEN {
        return Err(WireError::Truncated {
            what: "sSender",
            at: payload.len(),
        });
    }
    let name_end = payload[..256].iter().position(|&b| b == 0).unwrap_or(256);
    let mut server_version = [0u8; 4];
    server_version.copy_from_slice(&payload[256..260]);
    let mut natnet_version = [0u8; 4];
    natnet_version.copy_from_slice(&payload[260..264]);
    Ok(ServerInfo {
        application: String::from_utf8_lossy(&payload[..name_end]).into_owned(),
        server_version,
        natnet_version,
    })
}

/// A bounds-checked little-endian reader over a payload.
struct Reader<'a> {
    buf: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], WireError> {
        if self.buf.len() - self.at < n {
            return Err(WireError::Truncated { what, at: self.at });
        }
        let s = &self.buf[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn i32(&mut self, what: &'static str) -> Result<i32, WireError> {
        let b = self.take(4, what)?;
        Ok(i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn u16(&mut self, what: &'static str) -> Result<u16, WireError> {
        let b = self.take(2, what)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }
    fn f32(&mut self, what: &'static str) -> Result<f32, WireError> {
        let b = self.take(4, what)?;
        Ok(f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn count(&mut self, what: &'static str, per_item_min: usize) -> Result<usize, WireError> {
        let n = self.i32(what)?;
        let remaining = self.buf.len() - self.at;
        if n < 0 || (n as usize).saturating_mul(per_item_min) > remaining {
            return Err(WireError::BadCount {
                what,
                count: n as i64,
            });
        }
        Ok(n as usize)
    }
    fn cstring(&mut self, what: &'static str) -> Result<(), WireError> {
        let rest = &self.buf[self.at..];
        let end = rest
            .iter()
            .position(|&b| b == 0)
            .ok_or(WireError::Truncated { what, at: self.at })?;
        self.at += end + 1;
        Ok(())
    }
    /// Reads a data set count and, from 4.1 on, its byte size; returns the
    /// count and the offset where the set must end (if the size is known).
    fn dataset(
        &mut self,
        v: Version,
        what: &'static str,
        per_item_min: usize,
    ) -> Result<(usize, Option<usize>), WireError> {
        let n = self.count(what, 0)?;
        let end = if v.has_dataset_sizes() {
            let size = self.i32(what)?;
            if size < 0 || size as usize > self.buf.len() - self.at {
                return Err(WireError::BadCount {
                    what,
                    count: size as i64,
                });
            }
            Some(self.at + size as usize)
        } else {
            None
        };
        if n.saturating_mul(per_item_min) > self.buf.len() - self.at {
            return Err(WireError::BadCount {
                what,
                count: n as i64,
            });
        }
        Ok((n, end))
    }
    fn check_end(
        &self,
        what: &'static str,
        start: usize,
        end: Option<usize>,
    ) -> Result<(), WireError> {
        match end {
            Some(e) if e != self.at => Err(WireError::DatasetSize {
                what,
                announced: e - start,
                actual: self.at - start,
            }),
            _ => Ok(()),
        }
    }
}

/// Bytes of one rigid body in a 3.x/4.x frame: id, position, quaternion,
/// mean error, params.
const RIGID_BODY_LEN: usize = 4 + 12 + 16 + 4 + 2;

/// Decodes a `NAT_FRAMEOFDATA` datagram up to its rigid bodies.
pub fn decode_frame(datagram: &[u8], v: Version) -> Result<Frame, WireError> {
    let mut f = Frame {
        frame_number: 0,
        rigid_bodies: Vec::new(),
    };
    decode_frame_into(datagram, v, &mut f)?;
    Ok(f)
}

/// As [`decode_frame`], into `out`, reusing its rigid-body buffer (the loop
/// decodes every frame without allocating once the buffer is big enough).
/// On error `out` holds a partial frame and must not be used.
pub fn decode_frame_into(datagram: &[u8], v: Version, out: &mut Frame) -> Result<(), WireError> {
    if !v.is_supported() {
        return Err(WireError::Unsupported(v));
    }
    let (id, payload) = split_header(datagram)?;
    if id != NAT_FRAMEOFDATA {
        return Err(WireError::UnexpectedMessage(id, NAT_FRAMEOFDATA));
    }
    let mut r = Reader {
        buf: payload,
        at: 0,
    };
    let frame_number = r.i32("frame number")?;

    // Marker sets: name, then marker positions.
    let start = r.at;
    let (n_sets, end) = r.dataset(v, "marker set", 5)?;
    let set_start = r.at;
    for _ in 0..n_sets {
        r.cstring("marker set name")?;
        let n = r.count("marker", 12)?;
        r.take(12 * n, "marker positions")?;
    }
    let _ = start;
    r.check_end("marker sets", set_start, end)?;

    // Legacy "other" (unlabeled) markers.
    let (n_other, end) = r.dataset(v, "other marker", 12)?;
    let other_start = r.at;
    r.take(12 * n_other, "other markers")?;
    r.check_end("other markers", other_start, end)?;

    // Rigid bodies.
    let (n_bodies, end) = r.dataset(v, "rigid body", RIGID_BODY_LEN)?;
    let rb_start = r.at;
    let rigid_bodies = &mut out.rigid_bodies;
    rigid_bodies.clear();
    for _ in 0..n_bodies {
        let id = r.i32("rigid body id")?;
        let mut position = [0f32; 3];
        for p in &mut position {
            *p = r.f32("rigid body position")?;
        }
        let mut orientation = [0f32; 4];
        for q in &mut orientation {
            *q = r.f32("rigid body orientation")?;
        }
        let mean_error = r.f32("rigid body mean error")?;
        let params = r.u16("rigid body params")?;
        rigid_bodies.push(RigidBody {
            id,
            position,
            orientation,
            mean_error,
            params,
        });
    }
    r.check_end("rigid bodies", rb_start, end)?;
    out.frame_number = frame_number;
    Ok(())
}

/// Encodes a complete `NAT_FRAMEOFDATA` message with the given rigid bodies
/// and empty other data sets, in the layout Motive streams for version `v`
/// (frame suffix: timecode, timecode sub, timestamp f64, three u64 high-res
/// stamps, for 4.x the precision timestamp pair, params u16, end-of-data tag).
pub fn encode_frame(
    v: Version,
    frame_number: i32,
    timestamp: f64,
    bodies: &[RigidBody],
) -> Vec<u8> {
    let mut p = Vec::with_capacity(128 + bodies.len() * RIGID_BODY_LEN);
    p.extend_from_slice(&frame_number.to_le_bytes());
    let empty_set = |p: &mut Vec<u8>| {
        p.extend_from_slice(&0i32.to_le_bytes());
        if v.has_dataset_sizes() {
            p.extend_from_slice(&0i32.to_le_bytes());
        }
    };
    empty_set(&mut p); // marker sets
    empty_set(&mut p); // legacy other markers
    p.extend_from_slice(&(bodies.len() as i32).to_le_bytes());
    if v.has_dataset_sizes() {
        p.extend_from_slice(&((bodies.len() * RIGID_BODY_LEN) as i32).to_le_bytes());
    }
    for b in bodies {
        p.extend_from_slice(&b.id.to_le_bytes());
        for x in b.position {
            p.extend_from_slice(&x.to_le_bytes());
        }
        for q in b.orientation {
            p.extend_from_slice(&q.to_le_bytes());
        }
        p.extend_from_slice(&b.mean_error.to_le_bytes());
        p.extend_from_slice(&b.params.to_le_bytes());
    }
    empty_set(&mut p); // skeletons
    if v.has_dataset_sizes() {
        empty_set(&mut p); // assets (4.1+)
    }
    empty_set(&mut p); // labeled markers
    empty_set(&mut p); // force plates
    empty_set(&mut p); // devices
    p.extend_from_slice(&0u32.to_le_bytes()); // timecode
    p.extend_from_slice(&0u32.to_le_bytes()); // timecode sub
    p.extend_from_slice(&timestamp.to_le_bytes());
    let ticks = (timestamp * 1e9) as u64;
    for _ in 0..3 {
        p.extend_from_slice(&ticks.to_le_bytes()); // mid-exposure, received, transmit
    }
    if v.major >= 4 {
        p.extend_from_slice(&(timestamp.trunc() as u32).to_le_bytes());
        p.extend_from_slice(&((timestamp.fract() * 4_294_967_296.0) as u32).to_le_bytes());
    }
    p.extend_from_slice(&0u16.to_le_bytes()); // frame params
    p.extend_from_slice(&0i32.to_le_bytes()); // end-of-data tag
    packet(NAT_FRAMEOFDATA, &p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(id: i32, valid: bool) -> RigidBody {
        RigidBody {
            id,
            position: [0.1 * id as f32, 0.75, -0.2],
            orientation: [0.0, 0.0, 0.0, 1.0],
            mean_error: 1e-4,
            params: if valid { RIGID_BODY_TRACKING_VALID } else { 0 },
        }
    }

    #[test]
    fn frames_round_trip_in_3_and_4() {
        for v in [
            Version::new(3, 0),
            Version::new(3, 1),
            Version::new(4, 0),
            Version::new(4, 1),
        ] {
            let bytes = encode_frame(v, 42, 1.25, &[body(1, true), body(2, false)]);
            let f = decode_frame(&bytes, v).unwrap();
            assert_eq!(f.frame_number, 42);
            assert_eq!(f.rigid_bodies, vec![body(1, true), body(2, false)]);
            assert!(f.rigid_bodies[0].tracking_valid());
            assert!(!f.rigid_bodies[1].tracking_valid());
        }
    }

    #[test]
    fn truncation_and_bad_lengths_are_errors() {
        let v = Version::new(4, 1);
        let bytes = encode_frame(v, 1, 0.0, &[body(1, true)]);
        assert!(matches!(
            decode_frame(&bytes[..3], v),
            Err(WireError::NoHeader(3))
        ));
        // Cut the datagram but keep the header's length: a length mismatch.
        assert!(matches!(
            decode_frame(&bytes[..40], v),
            Err(WireError::LengthMismatch { .. })
        ));
        // A consistent header over a payload cut inside the rigid bodies.
        let mut cut = bytes[..40].to_vec();
        let n = (cut.len() - 4) as u16;
        cut[2..4].copy_from_slice(&n.to_le_bytes());
        assert!(decode_frame(&cut, v).is_err());
        // Wrong data set size in 4.1.
        let mut wrong = bytes.clone();
        // rigid body data set size sits after frame no (4), two empty sets (16), count (4)
        wrong[4 + 4 + 16 + 4] ^= 0x01;
        assert!(matches!(
            decode_frame(&wrong, v),
            Err(WireError::DatasetSize { .. }) | Err(WireError::BadCount { .. })
        ));
        assert!(matches!(
            decode_frame(&bytes, Version::new(2, 9)),
            Err(WireError::Unsupported(_))
        ));
    }

    #[test]
    fn server_info_round_trip() {
        let info = ServerInfo {
            application: "Motive".into(),
            server_version: [3, 1, 0, 0],
            natnet_version: [4, 1, 0, 0],
        };
        let bytes = encode_server_info(&info, 1511, None);
        assert_eq!(bytes.len(), 4 + SENDER_SERVER_LEN);
        assert_eq!(decode_server_info(&bytes).unwrap(), info);
        assert_eq!(
            decode_server_info(&bytes).unwrap().version(),
            Version::new(4, 1)
        );
    }
}
