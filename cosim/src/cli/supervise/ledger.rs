//! The record the simulation process keeps in memory it shares with its
//! supervisor: the output buffer itself, how much of it reached the file,
//! the rows written and the time of the last, and the phase of the run.
//!
//! The rows' buffer lives in this shared mapping rather than in the
//! simulation process's own heap so that the rows an FMU crash would
//! otherwise take down with it (up to 256 kB of them, not yet written) are
//! still there for the supervisor to write out once the process is gone.
//!
//! Layout of the accounting, in bytes of the output stream:
//! `[0, written)` is in the file; the buffer holds `[base, base + len)`;
//! `base <= written <= base + len` while a flush is under way, and the
//! buffer is emptied by storing `len = 0` before `base = written`, so a
//! process stopped between any two of these stores leaves a state from
//! which [`Ledger::unwritten`] returns exactly the bytes not yet written
//! (never one twice). `committed` is the end of the last whole row (or of
//! the header), so only whole rows are handed back, whatever the format.

use std::io::{self, Write};
use std::os::fd::RawFd;
use std::ptr::NonNull;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

use crate::results::{Cell, RowSink};

/// Bytes of rows held before they are written (as `CsvSink`'s own buffer).
const BUFFER: usize = 1 << 18;

/// Where the run was when the record was last updated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Loading and instantiating the FMUs: nothing is kept if it fails.
    SettingUp,
    /// The system is instantiated; initializing, then stepping once the
    /// first row is written.
    Running,
    /// The last row is written; the instances are being terminated and freed.
    Ending,
}

#[repr(C)]
struct Header {
    phase: AtomicU32,
    rows: AtomicU64,
    last_time: AtomicU64,
    base: AtomicU64,
    len: AtomicU64,
    written: AtomicU64,
    committed: AtomicU64,
    /// 1 + the component whose FMU was running when the process died.
    culprit_component: AtomicU32,
    /// 1 + the index in `blame::FUNCTIONS` of the FMI function it was in.
    culprit_function: AtomicU32,
}

/// A shared anonymous mapping: the header, then the buffer.
pub struct Ledger {
    map: NonNull<u8>,
    size: usize,
}

const HEADER: usize = 4096;

impl Ledger {
    /// Maps the record, zeroed, shared with the processes forked after.
    pub fn new() -> io::Result<Ledger> {
        const _: () = assert!(std::mem::size_of::<Header>() <= HEADER);
        let size = HEADER + BUFFER;
        // SAFETY: an anonymous mapping with no address hint: it touches no
        // existing memory; the result is checked against MAP_FAILED.
        let p = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                size,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_SHARED | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        if p == libc::MAP_FAILED {
            return Err(io::Error::last_os_error());
        }
        let map = NonNull::new(p.cast::<u8>()).ok_or_else(io::Error::last_os_error)?;
        Ok(Ledger { map, size })
    }

    fn header(&self) -> &Header {
        // SAFETY: the mapping is page aligned, at least HEADER bytes, zeroed
        // by the kernel (a valid state of every atomic field), and lives as
        // long as `self`; `Header` has only atomics, so shared access from
        // both processes is through atomic operations alone.
        unsafe { &*self.map.as_ptr().cast::<Header>() }
    }

    fn buffer(&self) -> *mut u8 {
        // SAFETY: HEADER < size: the buffer starts inside the mapping.
        unsafe { self.map.as_ptr().add(HEADER) }
    }

    pub fn set_phase(&self, phase: Phase) {
        let v = match phase {
            Phase::SettingUp => 0,
            Phase::Running => 1,
            Phase::Ending => 2,
        };
        self.header().phase.store(v, Ordering::Release);
    }

    pub fn phase(&self) -> Phase {
        match self.header().phase.load(Ordering::Acquire) {
            0 => Phase::SettingUp,
            1 => Phase::Running,
            _ => Phase::Ending,
        }
    }

    /// Rows handed to the output (written or in the buffer).
    pub fn rows(&self) -> u64 {
        self.header().rows.load(Ordering::Acquire)
    }

    /// The time of the last row handed to the output.
    pub fn last_time(&self) -> Option<f64> {
        (self.rows() > 0).then(|| f64::from_bits(self.header().last_time.load(Ordering::Acquire)))
    }

    fn commit_row(&self, time: f64) {
        let h = self.header();
        h.last_time.store(time.to_bits(), Ordering::Release);
        h.rows.fetch_add(1, Ordering::AcqRel);
    }

    /// Notes the component (and FMI function) the process died in; only
    /// atomic stores, for a signal handler.
    pub fn note_culprit(&self, component: u32, function: Option<u32>) {
        let h = self.header();
        h.culprit_function
            .store(function.map_or(0, |f| f + 1), Ordering::Release);
        h.culprit_component.store(component + 1, Ordering::Release);
    }

    /// The component and FMI function noted, if any.
    pub fn culprit(&self) -> Option<(usize, Option<usize>)> {
        let h = self.header();
        let c = h.culprit_component.load(Ordering::Acquire).checked_sub(1)?;
        let f = h.culprit_function.load(Ordering::Acquire).checked_sub(1);
        Some((c as usize, f.map(|f| f as usize)))
    }

    /// Marks everything handed to the writer so far as whole rows.
    fn commit(&self) {
        let h = self.header();
        let end = h.base.load(Ordering::Acquire) + h.len.load(Ordering::Acquire);
        h.committed.store(end, Ordering::Release);
    }

    /// The bytes the buffer holds that did not reach the output, up to the
    /// end of the last whole row. Only for the supervisor, once the process
    /// that wrote them has ended.
    pub fn unwritten(&self) -> &[u8] {
        let h = self.header();
        let base = h.base.load(Ordering::Acquire);
        let len = h.len.load(Ordering::Acquire).min(BUFFER as u64);
        let written = h.written.load(Ordering::Acquire);
        let committed = h.committed.load(Ordering::Acquire);
        let (Some(from), Some(to)) = (written.checked_sub(base), committed.checked_sub(base))
        else {
            return &[];
        };
        let to = to.min(len);
        if from >= to {
            return &[];
        }
        // SAFETY: `from < to <= len <= BUFFER`: inside the buffer; the writer
        // has ended (the caller's contract), so nothing changes these bytes.
        unsafe {
            std::slice::from_raw_parts(self.buffer().add(from as usize), (to - from) as usize)
        }
    }

    /// A writer to `fd` through the shared buffer.
    pub fn writer(&self, fd: RawFd) -> LedgerWriter<'_> {
        LedgerWriter { ledger: self, fd }
    }
}

impl Drop for Ledger {
    fn drop(&mut self) {
        // SAFETY: `map`/`size` are the mapping made in `new`, unmapped once.
        unsafe { libc::munmap(self.map.as_ptr().cast(), self.size) };
    }
}

/// Writes all of `data` to `fd`, calling `done(n)` after each successful
/// write of `n` bytes.
pub fn write_fd(fd: RawFd, mut data: &[u8], done: &mut dyn FnMut(usize)) -> io::Result<()> {
    while !data.is_empty() {
        // SAFETY: `data` is a live slice of `data.len()` bytes; `write`
        // only reads them.
        let n = unsafe { libc::write(fd, data.as_ptr().cast(), data.len()) };
        if n < 0 {
            let e = io::Error::last_os_error();
            if e.kind() == io::ErrorKind::Interrupted {
                continue;
            }
            return Err(e);
        }
        if n == 0 {
            return Err(io::ErrorKind::WriteZero.into());
        }
        let n = n as usize;
        done(n);
        data = &data[n..];
    }
    Ok(())
}

/// The simulation process's writer: bytes go into the shared buffer, which
/// is written to the file descriptor when full and on flush.
pub struct LedgerWriter<'a> {
    ledger: &'a Ledger,
    fd: RawFd,
}

impl LedgerWriter<'_> {
    fn drain(&mut self) -> io::Result<()> {
        let h = self.ledger.header();
        let base = h.base.load(Ordering::Acquire);
        let len = h.len.load(Ordering::Acquire) as usize;
        let from = (h.written.load(Ordering::Acquire) - base) as usize;
        if from < len {
            // SAFETY: `from < len <= BUFFER`, inside the buffer; only this
            // writer (of this process) changes it.
            let pending =
                unsafe { std::slice::from_raw_parts(self.ledger.buffer().add(from), len - from) };
            write_fd(self.fd, pending, &mut |n| {
                h.written.fetch_add(n as u64, Ordering::AcqRel);
            })?;
        }
        h.len.store(0, Ordering::Release);
        h.base
            .store(h.written.load(Ordering::Acquire), Ordering::Release);
        Ok(())
    }
}

impl Write for LedgerWriter<'_> {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        let h = self.ledger.header();
        let len = h.len.load(Ordering::Acquire) as usize;
        if len + data.len() > BUFFER {
            self.drain()?;
        }
        if data.len() > BUFFER {
            // Larger than the whole buffer: straight through (it is empty).
            write_fd(self.fd, data, &mut |n| {
                h.written.fetch_add(n as u64, Ordering::AcqRel);
            })?;
            h.base
                .store(h.written.load(Ordering::Acquire), Ordering::Release);
            return Ok(data.len());
        }
        let len = h.len.load(Ordering::Acquire) as usize;
        // SAFETY: `len + data.len() <= BUFFER` (drained above otherwise):
        // inside the buffer, and `data` cannot overlap the mapping's buffer
        // (callers hand in their own row text).
        unsafe {
            std::ptr::copy_nonoverlapping(data.as_ptr(), self.ledger.buffer().add(len), data.len())
        };
        h.len.store((len + data.len()) as u64, Ordering::Release);
        Ok(data.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.drain()
    }
}

/// A row sink that records in the ledger each row it has handed on, and the
/// end of the rows (the instances are then terminated and freed).
pub struct Ledgered<'a, S> {
    pub inner: S,
    ledger: &'a Ledger,
}

impl<'a, S: RowSink> Ledgered<'a, S> {
    pub fn new(inner: S, ledger: &'a Ledger) -> Self {
        Ledgered { inner, ledger }
    }
}

impl<S: RowSink> RowSink for Ledgered<'_, S> {
    fn begin(&mut self, columns: &[String]) -> io::Result<()> {
        self.inner.begin(columns)?;
        self.ledger.commit();
        Ok(())
    }

    fn write_row(&mut self, time: f64, values: &[Cell]) -> io::Result<()> {
        self.inner.write_row(time, values)?;
        self.ledger.commit();
        self.ledger.commit_row(time);
        Ok(())
    }

    fn finish(&mut self) -> io::Result<()> {
        self.ledger.set_phase(Phase::Ending);
        self.inner.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::fd::AsRawFd;

    fn temp_file(tag: &str) -> (std::path::PathBuf, std::fs::File) {
        let p = std::env::temp_dir().join(format!("cosim_ledger_{tag}_{}", std::process::id()));
        let f = std::fs::OpenOptions::new()
            .create(true)
            .truncate(true)
            .read(true)
            .write(true)
            .open(&p)
            .unwrap();
        (p, f)
    }

    #[test]
    fn bytes_not_yet_written_are_handed_back_whole_rows_only() {
        let (p, f) = temp_file("unwritten");
        let ledger = Ledger::new().unwrap();
        let mut w = ledger.writer(f.as_raw_fd());
        let line = b"0.001,1,2,3\n";
        let mut expected = Vec::new();
        // More than one buffer: some of it drained, the rest held.
        let n = BUFFER / line.len() + 100;
        for _ in 0..n {
            w.write_all(line).unwrap();
            ledger.commit();
            expected.extend_from_slice(line);
        }
        w.write_all(b"0.002,half a ro").unwrap();
        let on_disk = std::fs::metadata(&p).unwrap().len() as usize;
        assert!(on_disk > 0 && on_disk < expected.len(), "{on_disk}");
        let rest = ledger.unwritten();
        assert_eq!(on_disk + rest.len(), expected.len());
        assert_eq!(&expected[on_disk..], rest);
        let _ = std::fs::remove_file(p);
    }

    #[test]
    fn a_flushed_buffer_leaves_nothing_to_hand_back_and_large_writes_pass_through() {
        let (p, f) = temp_file("flushed");
        let ledger = Ledger::new().unwrap();
        let mut w = ledger.writer(f.as_raw_fd());
        w.write_all(b"time,y\n").unwrap();
        let big = vec![b'7'; BUFFER + 10];
        w.write_all(&big).unwrap();
        w.write_all(b"\n").unwrap();
        ledger.commit();
        w.flush().unwrap();
        assert!(ledger.unwritten().is_empty());
        let mut p2 = std::fs::read(&p).unwrap();
        assert_eq!(p2.len(), 7 + BUFFER + 11);
        p2.truncate(7);
        assert_eq!(p2, b"time,y\n");
        let _ = std::fs::remove_file(p);
    }
}
