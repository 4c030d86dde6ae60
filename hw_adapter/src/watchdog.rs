//! The last line of defence: a process forked from the loop's thread after
//! the cards are open and before the drives are energised, independent of
//! every thread of the adapter. It shares two things with the loop: an
//! anonymous shared page with the loop's heartbeat (one increment per
//! cycle), and the analog output card's open handle (the fork's copy of the
//! vendor library's state and of the driver's file descriptor). It polls
//! every millisecond; when the heartbeat has not moved for
//! `watchdog.timeout_s` (timed from the first heartbeat), or the adapter has died (it is re-parented), it
//! writes zero volts through that handle and flags the page; it goes on
//! writing zero every millisecond while the heartbeat stays silent, and
//! the loop, should it resume, sees the flag and latches the `watchdog`
//! fault (zero volts) before its next write. SIGKILL of the adapter therefore ends with the drives at
//! zero about 1 ms later.
//!
//! The child of a multi-threaded process may only run async-signal-safe
//! code: its loop uses atomics, `clock_nanosleep`, `getppid`, `write(2)`
//! and the card's write call, nothing that allocates or takes a lock of
//! the parent's.

use std::sync::atomic::{AtomicI64, AtomicU32, AtomicU64, Ordering};

use crate::rt::clock;

// The page starts zeroed: state 0 is "armed".
const FINISHED: u32 = 1;
const TRIPPED: u32 = 2;
const POLL_NS: i64 = 1_000_000;

#[repr(C)]
struct Page {
    heartbeat: AtomicU64,
    state: AtomicU32,
    silent_ns: AtomicI64,
}

pub struct Watchdog {
    page: *mut Page,
    pid: libc::pid_t,
}

// SAFETY: the page is shared memory accessed only through atomics.
unsafe impl Send for Watchdog {}

/// Writes a fixed message to stderr without allocating or locking.
fn say(msg: &[u8]) {
    // SAFETY: write(2) of a valid buffer; the result does not matter.
    unsafe { libc::write(2, msg.as_ptr().cast(), msg.len()) };
}

impl Watchdog {
    /// Forks the watchdog. `zero` writes zero volts to the drives; it runs
    /// only in the child. Call it from the thread that runs the loop,
    /// before any non-zero volts are written.
    pub fn start(timeout_s: f64, zero: &mut dyn FnMut() -> bool) -> std::io::Result<Watchdog> {
        // SAFETY: a fresh anonymous shared mapping; the result is checked.
        let p = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                std::mem::size_of::<Page>(),
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_SHARED | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        if p == libc::MAP_FAILED {
            return Err(std::io::Error::last_os_error());
        }
        let page = p.cast::<Page>();
        let parent = std::process::id() as libc::pid_t;
        // SAFETY: fork; the child runs only `watch` (async-signal-safe, see
        // the module documentation) and leaves with _exit, never returning
        // into the parent's code or running its destructors.
        let pid = unsafe { libc::fork() };
        if pid < 0 {
            let e = std::io::Error::last_os_error();
            // SAFETY: unmaps the page made above.
            unsafe { libc::munmap(p, std::mem::size_of::<Page>()) };
            return Err(e);
        }
        if pid == 0 {
            // SAFETY: the page stays mapped in the child.
            let page = unsafe { &*page };
            watch(page, parent, (timeout_s * 1e9) as i64, zero);
            // SAFETY: leaves the child without unwinding or atexit handlers.
            unsafe { libc::_exit(0) };
        }
        Ok(Watchdog { page, pid })
    }

    fn page(&self) -> &Page {
        // SAFETY: mapped for the lifetime of self.
        unsafe { &*self.page }
    }

    /// One heartbeat (call once per cycle, after the drives are written).
    pub fn beat(&self) {
        self.page().heartbeat.fetch_add(1, Ordering::Release);
    }

    /// The silence (ms) after which the watchdog zeroed the drives, if it
    /// did (the loop then latches the `watchdog` fault: zero volts).
    pub fn tripped(&self) -> Option<f64> {
        let p = self.page();
        (p.state.load(Ordering::Acquire) == TRIPPED)
            .then(|| p.silent_ns.load(Ordering::Relaxed) as f64 / 1e6)
    }

    /// Ends the watchdog after the loop has written zero volts, and reaps it.
    pub fn finish(self) {
        self.page().state.store(FINISHED, Ordering::Release);
        // The child polls every millisecond; wait for it at most 1 s.
        let until = clock::now_ns() + 1_000_000_000;
        while clock::now_ns() < until {
            let mut status = 0;
            // SAFETY: waitpid on our own child.
            let rc = unsafe { libc::waitpid(self.pid, &mut status, libc::WNOHANG) };
            if rc == self.pid || rc < 0 {
                return;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        // SAFETY: our own child, which did not end when asked.
        unsafe {
            libc::kill(self.pid, libc::SIGKILL);
            libc::waitpid(self.pid, std::ptr::null_mut(), 0);
        }
    }

    pub fn pid(&self) -> u32 {
        self.pid as u32
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        // SAFETY: unmaps the page of `start` (the child has its own mapping).
        unsafe { libc::munmap(self.page.cast(), std::mem::size_of::<Page>()) };
    }
}

fn sleep_ns(ns: i64) {
    let ts = libc::timespec {
        tv_sec: (ns / 1_000_000_000) as libc::time_t,
        tv_nsec: (ns % 1_000_000_000) as libc::c_long,
    };
    // SAFETY: a relative sleep with a valid timespec; EINTR just ends it early.
    unsafe { libc::clock_nanosleep(libc::CLOCK_MONOTONIC, 0, &ts, std::ptr::null_mut()) };
}

fn watch(page: &Page, parent: libc::pid_t, timeout_ns: i64, zero: &mut dyn FnMut() -> bool) {
    // The silence is timed from the first heartbeat, which follows the
    // loop's first write: before it the card holds the 0 V of its open.
    let mut last_beat = page.heartbeat.load(Ordering::Acquire);
    let mut last_change: Option<i64> = None;
    let mut tripped = false;
    loop {
        sleep_ns(POLL_NS);
        let state = page.state.load(Ordering::Acquire);
        if state == FINISHED {
            return;
        }
        let now = clock::now_ns();
        let beat = page.heartbeat.load(Ordering::Acquire);
        if beat != last_beat {
            last_beat = beat;
            last_change = Some(now);
        }
        // SAFETY: getppid has no preconditions.
        let orphaned = unsafe { libc::getppid() } != parent;
        let silent = last_change.map_or(0, |t| now - t);
        if orphaned || silent > timeout_ns {
            if !zero() {
                say(b"hw_adapter watchdog: writing zero volts failed\n");
            }
            if !tripped {
                tripped = true;
                page.silent_ns.store(silent, Ordering::Relaxed);
                page.state.store(TRIPPED, Ordering::Release);
                say(if orphaned {
                    b"hw_adapter watchdog: the adapter is gone: drives set to zero volts\n"
                } else {
                    b"hw_adapter watchdog: loop heartbeat stopped: drives set to zero volts\n"
                });
            }
            if orphaned {
                return;
            }
        }
    }
}
