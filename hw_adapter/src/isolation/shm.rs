//! The page the loop and the controller host share (a `memfd` mapped by
//! both), and the futex calls on its sequence words.
//!
//! Protocol (version 2), strictly one request in flight:
//!
//! 1. setup: the parent writes `magic`/`version`, the host opens the FMU and
//!    writes the log column names and the first log values into `setup` /
//!    `response`, then sets `host_state` to READY (or FAILED with the error
//!    text in `response.error`) and wakes it;
//! 2. every cycle: the parent writes `request` (kind STEP, t, h, the 20
//!    inputs), then `request_seq = n` (release) and a futex wake; the host,
//!    waiting on `request_seq`, reads the request (acquire), steps, writes
//!    `response`, then `response_seq = n` (release) and a futex wake. The
//!    parent reads the response only once `response_seq == n` and never
//!    writes `request` while a request is unanswered, so neither side reads
//!    a block the other is writing (no torn reads, no locks);
//! 3. SET_PARAMETER (version 2), between two STEPs of a cycle: `request.vr`
//!    the parameter's value reference, `request.args[0]` the value
//!    (Integer and Boolean as whole numbers); the host reads the value,
//!    calls fmi2SetReal/Integer/Boolean (fmi3SetFloat64/Int32/Boolean),
//!    reads it back and answers `value_old`, `value_new` and STATUS_OK,
//!    or STATUS_REFUSED with the FMU's reason in `error` when the FMU
//!    refused it and kept the old value (the instance goes on stepping),
//!    or STATUS_ERROR when the controller failed (a fault, as for STEP);
//! 4. TERMINATE ends the host (fmi2Terminate, exit 0).
//!
//! New request kinds are added by a new `kind` and a version bump (the
//! host checks the version at open); a host answers an unknown kind with
//! STATUS_ERROR.
//!
//! Every field is plain data (f64, u32, bytes) read with volatile copies, so
//! whatever a broken host writes is at worst wrong numbers, which the loop
//! bounds-checks (`n_log`, `error_len`) and the safety layer judges.

use std::os::fd::{AsRawFd, FromRawFd, OwnedFd, RawFd};
use std::ptr::NonNull;
use std::sync::atomic::{AtomicU32, Ordering};

pub const MAGIC: u64 = 0x4857_4144_5348_4d31; // "HWADSHM1"
pub const VERSION: u32 = 2;
/// Most logged controller values (inputs, outputs, parameters).
pub const MAX_LOG: usize = 2048;
pub const MAX_NAMES: usize = 16 * 1024;
pub const MAX_ERROR: usize = 1024;

pub const HOST_STARTING: u32 = 0;
pub const HOST_READY: u32 = 1;
pub const HOST_FAILED: u32 = 2;

pub const KIND_STEP: u32 = 1;
pub const KIND_TERMINATE: u32 = 2;
pub const KIND_SET_PARAMETER: u32 = 3;

pub const STATUS_OK: u32 = 0;
/// The controller failed: a fault.
pub const STATUS_ERROR: u32 = 1;
/// SET_PARAMETER only: the FMU refused the value and kept the old one.
pub const STATUS_REFUSED: u32 = 2;

/// Parent to host: one request.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Request {
    pub kind: u32,
    /// SET_PARAMETER: the parameter's value reference.
    pub vr: u32,
    pub t: f64,
    pub h: f64,
    /// STEP: X_r, F_r, F_c, X_c, q_c (the controller's 20 inputs in order).
    /// SET_PARAMETER: the value in `args[0]`.
    pub args: [f64; 32],
}

impl Request {
    /// A request of `kind` with nothing else set.
    pub fn new(kind: u32) -> Request {
        Request {
            kind,
            vr: 0,
            t: 0.0,
            h: 0.0,
            args: [0.0; 32],
        }
    }
}

/// Host to parent: one answer.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Response {
    pub status: u32,
    /// Whether `q_d` holds the controller's joint command of this step.
    pub q_d_valid: u32,
    pub u: [f64; 4],
    pub q_d: [f64; 4],
    /// Time the host spent in set inputs, doStep and get outputs (ns).
    pub step_ns: u64,
    /// SET_PARAMETER: the value before and after (read back from the FMU).
    pub value_old: f64,
    pub value_new: f64,
    pub n_log: u32,
    pub error_len: u32,
    pub log: [f64; MAX_LOG],
    pub error: [u8; MAX_ERROR],
}

/// What the host reports once, at setup.
#[repr(C)]
pub struct Setup {
    pub names_len: u32,
    /// How many of the log values change every step (the rest are the
    /// parameters, read once).
    pub n_varying: u32,
    /// The log column names (without the `controller.` prefix), '\n'-separated.
    pub names: [u8; MAX_NAMES],
}

#[repr(C)]
pub struct Region {
    pub magic: u64,
    pub version: u32,
    pub host_state: AtomicU32,
    pub request_seq: AtomicU32,
    pub response_seq: AtomicU32,
    pub request: Request,
    pub response: Response,
    pub setup: Setup,
}

/// A mapping of the shared region (creator or host side).
pub struct Shared {
    ptr: NonNull<Region>,
    fd: OwnedFd,
}

// SAFETY: the region is shared memory synchronised by the atomics; the
// mapping itself may move between threads.
unsafe impl Send for Shared {}

const LEN: usize = std::mem::size_of::<Region>();

impl Shared {
    /// A new zeroed region in a memfd (close-on-exec: it is passed to the
    /// host explicitly), with the magic and version written.
    pub fn create() -> std::io::Result<Shared> {
        // SAFETY: a valid C string; memfd_create has no other preconditions.
        let fd =
            unsafe { libc::memfd_create(c"hw_adapter-controller".as_ptr(), libc::MFD_CLOEXEC) };
        if fd < 0 {
            return Err(std::io::Error::last_os_error());
        }
        // SAFETY: fd was just created and is owned by nobody else.
        let fd = unsafe { OwnedFd::from_raw_fd(fd) };
        // SAFETY: plain syscall on an fd we own.
        if unsafe { libc::ftruncate(fd.as_raw_fd(), LEN as libc::off_t) } != 0 {
            return Err(std::io::Error::last_os_error());
        }
        let s = Shared::map(fd)?;
        // SAFETY: the mapping is LEN bytes of zeroed, writable memory that the
        // host cannot see yet (it is not started).
        unsafe {
            std::ptr::addr_of_mut!((*s.ptr.as_ptr()).magic).write_volatile(MAGIC);
            std::ptr::addr_of_mut!((*s.ptr.as_ptr()).version).write_volatile(VERSION);
        }
        Ok(s)
    }

    /// Maps the region passed by the parent as `fd` and checks its header.
    pub fn open(fd: RawFd) -> std::io::Result<Shared> {
        // SAFETY: the parent passed this fd to us for this purpose; we own it now.
        let fd = unsafe { OwnedFd::from_raw_fd(fd) };
        let s = Shared::map(fd)?;
        // SAFETY: the mapping is at least LEN bytes (checked in map).
        let (magic, version) = unsafe {
            (
                std::ptr::addr_of!((*s.ptr.as_ptr()).magic).read_volatile(),
                std::ptr::addr_of!((*s.ptr.as_ptr()).version).read_volatile(),
            )
        };
        if magic != MAGIC || version != VERSION {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("shared region magic {magic:#x} version {version}, expected {MAGIC:#x} version {VERSION}"),
            ));
        }
        Ok(s)
    }

    fn map(fd: OwnedFd) -> std::io::Result<Shared> {
        // SAFETY: fstat into a zeroed struct on an fd we own.
        let size = unsafe {
            let mut st: libc::stat = std::mem::zeroed();
            if libc::fstat(fd.as_raw_fd(), &mut st) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            st.st_size as usize
        };
        if size < LEN {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("shared region of {size} bytes, expected {LEN}"),
            ));
        }
        // SAFETY: a fresh shared mapping of the fd; the result is checked.
        let p = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                LEN,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_SHARED,
                fd.as_raw_fd(),
                0,
            )
        };
        if p == libc::MAP_FAILED {
            return Err(std::io::Error::last_os_error());
        }
        Ok(Shared {
            ptr: NonNull::new(p.cast()).expect("mmap returned a non-null mapping"),
            fd,
        })
    }

    pub fn fd(&self) -> RawFd {
        self.fd.as_raw_fd()
    }

    pub fn region(&self) -> *mut Region {
        self.ptr.as_ptr()
    }

    pub fn host_state(&self) -> &AtomicU32 {
        // SAFETY: the atomics live in the mapping for as long as self.
        unsafe { &(*self.ptr.as_ptr()).host_state }
    }
    pub fn request_seq(&self) -> &AtomicU32 {
        // SAFETY: as above.
        unsafe { &(*self.ptr.as_ptr()).request_seq }
    }
    pub fn response_seq(&self) -> &AtomicU32 {
        // SAFETY: as above.
        unsafe { &(*self.ptr.as_ptr()).response_seq }
    }

    /// Copies the request out (host side, after acquiring `request_seq`).
    pub fn read_request(&self) -> Request {
        // SAFETY: Request is plain data; the parent does not write it while
        // the request is unanswered.
        unsafe { std::ptr::addr_of!((*self.ptr.as_ptr()).request).read_volatile() }
    }

    /// Writes the request (parent side, while no request is in flight).
    pub fn write_request(&self, r: &Request) {
        // SAFETY: the host reads the request only after request_seq moves.
        unsafe { std::ptr::addr_of_mut!((*self.ptr.as_ptr()).request).write_volatile(*r) }
    }

    /// The response block (for field-wise volatile access).
    pub fn response(&self) -> *mut Response {
        // SAFETY: a field pointer inside the mapping.
        unsafe { std::ptr::addr_of_mut!((*self.ptr.as_ptr()).response) }
    }

    pub fn setup(&self) -> *mut Setup {
        // SAFETY: a field pointer inside the mapping.
        unsafe { std::ptr::addr_of_mut!((*self.ptr.as_ptr()).setup) }
    }
}

impl Drop for Shared {
    fn drop(&mut self) {
        // SAFETY: unmaps the mapping made in `map`; nothing refers to it after.
        unsafe { libc::munmap(self.ptr.as_ptr().cast(), LEN) };
    }
}

/// Writes `text` (truncated) into a byte field and returns its length.
///
/// # Safety
/// `dst` must point to `cap` writable bytes.
pub unsafe fn write_bytes(dst: *mut u8, cap: usize, text: &[u8]) -> u32 {
    let n = text.len().min(cap);
    for (i, &b) in text[..n].iter().enumerate() {
        // SAFETY: i < n <= cap.
        unsafe { dst.add(i).write_volatile(b) };
    }
    n as u32
}

/// Reads `len` (clamped to `cap`) bytes as lossy UTF-8.
///
/// # Safety
/// `src` must point to `cap` readable bytes.
pub unsafe fn read_text(src: *const u8, cap: usize, len: u32) -> String {
    let n = (len as usize).min(cap);
    // SAFETY: i < n <= cap.
    let bytes: Vec<u8> = (0..n)
        .map(|i| unsafe { src.add(i).read_volatile() })
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// What a futex wait ended with.
#[derive(Debug, PartialEq, Eq)]
pub enum Wait {
    /// Woken, or the word already differed, or a signal: look again.
    Again,
    TimedOut,
}

/// Sleeps while `word == expected`, at most `timeout_ns` (None: no limit).
/// A shared (not private) futex: the word is in memory of two processes.
pub fn futex_wait(word: &AtomicU32, expected: u32, timeout_ns: Option<i64>) -> Wait {
    let ts = timeout_ns.map(|ns| libc::timespec {
        tv_sec: (ns.max(0) / 1_000_000_000) as libc::time_t,
        tv_nsec: (ns.max(0) % 1_000_000_000) as libc::c_long,
    });
    let tsp = ts
        .as_ref()
        .map_or(std::ptr::null(), |t| t as *const libc::timespec);
    // SAFETY: FUTEX_WAIT on a valid, aligned u32 in a live mapping; ts (if
    // any) outlives the call.
    let rc = unsafe {
        libc::syscall(
            libc::SYS_futex,
            word.as_ptr(),
            libc::FUTEX_WAIT,
            expected,
            tsp,
            std::ptr::null::<u32>(),
            0,
        )
    };
    if rc == -1 && std::io::Error::last_os_error().raw_os_error() == Some(libc::ETIMEDOUT) {
        Wait::TimedOut
    } else {
        Wait::Again
    }
}

/// Wakes every waiter on `word`.
pub fn futex_wake(word: &AtomicU32) {
    // SAFETY: FUTEX_WAKE on a valid, aligned u32 in a live mapping.
    unsafe {
        libc::syscall(
            libc::SYS_futex,
            word.as_ptr(),
            libc::FUTEX_WAKE,
            i32::MAX,
            std::ptr::null::<libc::timespec>(),
            std::ptr::null::<u32>(),
            0,
        )
    };
}

/// Publishes `value` in `word` and wakes its waiter.
pub fn publish(word: &AtomicU32, value: u32) {
    word.store(value, Ordering::Release);
    futex_wake(word);
}
