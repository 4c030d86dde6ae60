//! SIGINT and SIGTERM during a run: the first one asks the master to stop at
//! the next communication point (the rows so far are written and the file
//! is kept); the handler then resets itself, so a second one ends the process
//! at once, as usual.
//!
//! A supervised run counts them instead ([`install_counting`]): the
//! supervisor forwards the first to the simulation process and ends that
//! process on the second, and the simulation process, which may get each
//! signal twice (from the terminal and forwarded), only stops.

use std::sync::atomic::{AtomicBool, AtomicI32, AtomicU32, Ordering};

/// Set by the handler; the master polls it.
pub static REQUESTED: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicI32 = AtomicI32::new(0);
static COUNT: AtomicU32 = AtomicU32::new(0);

#[cfg(unix)]
extern "C" fn on_signal(sig: libc::c_int) {
    // Only async-signal-safe work: lock-free atomic operations.
    SIGNAL.store(sig, Ordering::Relaxed);
    REQUESTED.store(true, Ordering::Relaxed);
    COUNT.fetch_add(1, Ordering::Relaxed);
}

#[cfg(unix)]
fn set_handlers(flags: libc::c_int) {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: `sa` is fully initialised (zeroed, then the handler and
        // flags set); the handler does only atomic operations, which are
        // async-signal-safe.
        unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            sa.sa_flags = flags;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
    }
}

/// Installs the handlers for SIGINT and SIGTERM; SA_RESETHAND restores the
/// default action after the first delivery.
pub fn install() {
    #[cfg(unix)]
    set_handlers(libc::SA_RESETHAND | libc::SA_RESTART);
}

/// Installs handlers that count every SIGINT and SIGTERM and stay in place.
/// `restart`: whether interrupted system calls resume (the simulation
/// process) or return EINTR (the supervisor, which must notice at once).
#[cfg(unix)]
pub fn install_counting(restart: bool) {
    set_handlers(if restart { libc::SA_RESTART } else { 0 });
}

/// How many SIGINT/SIGTERM were received, and the last one's number.
pub fn count() -> (u32, i32) {
    (
        COUNT.load(Ordering::Relaxed),
        SIGNAL.load(Ordering::Relaxed),
    )
}

/// The signal received, by name.
pub fn received() -> Option<&'static str> {
    if !REQUESTED.load(Ordering::Relaxed) {
        return None;
    }
    #[cfg(unix)]
    {
        Some(match SIGNAL.load(Ordering::Relaxed) {
            libc::SIGINT => "SIGINT",
            libc::SIGTERM => "SIGTERM",
            _ => "a signal",
        })
    }
    #[cfg(not(unix))]
    {
        Some("a signal")
    }
}
