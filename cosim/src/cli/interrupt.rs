//! SIGINT and SIGTERM during a run: the first one asks the master to stop at
//! the next communication point (the rows so far are written and the file
//! is kept); the handler then resets itself, so a second one ends the process
//! at once, as usual.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

/// Set by the handler; the master polls it.
pub static REQUESTED: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicI32 = AtomicI32::new(0);

#[cfg(unix)]
extern "C" fn on_signal(sig: libc::c_int) {
    // Only async-signal-safe work: two atomic stores.
    SIGNAL.store(sig, Ordering::Relaxed);
    REQUESTED.store(true, Ordering::Relaxed);
}

/// Installs the handlers for SIGINT and SIGTERM.
pub fn install() {
    #[cfg(unix)]
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: `sa` is fully initialised (zeroed, then the handler and
        // flags set); the handler does only atomic stores, which are
        // async-signal-safe; SA_RESETHAND restores the default action after
        // the first delivery.
        unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            sa.sa_flags = libc::SA_RESETHAND | libc::SA_RESTART;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
    }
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
