//! SIGINT and SIGTERM end the run (zero volts written) within a cycle,
//! whatever the controller does (the loop never blocks on it); SIGUSR1 asks
//! the safety layer for a reset. The handlers only set atomics.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

static STOP: AtomicI32 = AtomicI32::new(0);
static RESET: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(sig: libc::c_int) {
    if sig == libc::SIGUSR1 {
        RESET.store(true, Ordering::SeqCst);
    } else {
        STOP.store(sig, Ordering::SeqCst);
    }
}

/// Installs the handlers (without SA_RESTART, so sleeps wake up), and
/// ignores SIGXFSZ: a log beyond the file-size limit is a `log_write`
/// fault of the run (the write fails with EFBIG), not the adapter's death.
pub fn install() -> std::io::Result<()> {
    ignore_file_size_limit();
    for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGUSR1] {
        // SAFETY: sigaction with a handler that only touches atomics.
        unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as usize;
            libc::sigemptyset(&mut sa.sa_mask);
            sa.sa_flags = 0;
            if libc::sigaction(sig, &sa, std::ptr::null_mut()) != 0 {
                return Err(std::io::Error::last_os_error());
            }
        }
    }
    Ok(())
}

/// Ignores SIGXFSZ, so that a file beyond RLIMIT_FSIZE fails its write
/// (EFBIG, reported) instead of killing the adapter.
pub fn ignore_file_size_limit() {
    // SAFETY: setting a disposition to SIG_IGN has no preconditions.
    unsafe { libc::signal(libc::SIGXFSZ, libc::SIG_IGN) };
}

/// The stop signal received, if any.
pub fn stop_signal() -> Option<&'static str> {
    match STOP.load(Ordering::SeqCst) {
        0 => None,
        s if s == libc::SIGINT => Some("SIGINT"),
        s if s == libc::SIGTERM => Some("SIGTERM"),
        _ => Some("signal"),
    }
}

/// Takes a pending reset request.
pub fn take_reset() -> bool {
    RESET.swap(false, Ordering::SeqCst)
}
