//! `run` in a supervised child process: an FMU that crashes (SIGSEGV,
//! abort) or calls `exit()` inside a call ends the child, not the command.
//! The supervisor, which loaded no FMU, keeps the rows, says what happened
//! and where, and exits non-zero.
//!
//! The child is forked once the arguments, the system and the output file
//! have been checked and before any FMU binary is loaded (binaries are
//! loaded at instantiation). Forking rather than starting the program again
//! means the arguments, the SSP and the model descriptions are read once,
//! every usage error is reported exactly as before, and the output's
//! temporary file, stdout and stderr are simply inherited. Forking is sound
//! here because the process has a single thread at that point (checked;
//! with more, the run stays in this process, as with `--in-process`), so
//! no lock is held by a thread that the child would not have; the child
//! never returns into the supervisor's code: it ends with `_exit` and so
//! runs none of the destructors of the supervisor's objects it has copies
//! of (the output's temporary file would be removed).
//!
//! The rows go through a buffer in memory shared with the supervisor
//! ([`ledger`]), which also records the rows written, the time of the last
//! one and the phase of the run. When the child ends without sending its
//! completion message (the summary, or the error of a failed run), the
//! supervisor writes what the buffer still holds, renames the output into
//! place, and reports the signal or the exit code, the FMU, the phase and
//! the rows kept. SIGINT and SIGTERM are forwarded to the child, which stops
//! at the next communication point as before; a second one kills it.

pub mod blame;
pub mod ledger;

use std::error::Error;
use std::os::fd::RawFd;
use std::panic::{catch_unwind, AssertUnwindSafe};

use self::ledger::{write_fd, Ledger, Ledgered, Phase};
use super::interrupt;
use super::output::{Format, Output};
use super::run::{simulate, Outcome, Tally};
use crate::{CsvSink, MatSink, RunOptions, SystemSpec};

/// Why a supervised run did not end as the simulation process reported.
#[derive(Debug, thiserror::Error)]
pub enum SupervisionError {
    #[error("cannot start the simulation process: {0}")]
    Start(#[source] std::io::Error),
    /// The child's own error, as it described it.
    #[error("{0}")]
    Reported(String),
    #[error("the simulation process {death} {during}, before the run completed: {cause}")]
    Died {
        death: Death,
        during: String,
        cause: String,
    },
}

/// How the simulation process ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Death {
    Signal {
        signal: i32,
        core_dumped: bool,
    },
    Exit(i32),
    /// Killed by the supervisor after a second SIGINT or SIGTERM.
    SecondInterrupt(i32),
}

/// A signal's name and what it usually means.
pub fn signal_name(sig: i32) -> (String, &'static str) {
    let (name, meaning) = match sig {
        libc::SIGSEGV => ("SIGSEGV", "segmentation fault: invalid memory access"),
        libc::SIGABRT => ("SIGABRT", "abort() called"),
        libc::SIGBUS => ("SIGBUS", "bus error: access beyond a mapped file"),
        libc::SIGFPE => ("SIGFPE", "arithmetic exception"),
        libc::SIGILL => ("SIGILL", "illegal instruction"),
        libc::SIGKILL => ("SIGKILL", "killed: out of memory, or by another process"),
        libc::SIGTERM => ("SIGTERM", "terminated"),
        libc::SIGINT => ("SIGINT", "interrupted"),
        libc::SIGPIPE => ("SIGPIPE", "wrote to a closed pipe"),
        libc::SIGXCPU => ("SIGXCPU", "CPU time limit exceeded"),
        _ => return (format!("signal {sig}"), "ended by a signal"),
    };
    (name.to_string(), meaning)
}

impl std::fmt::Display for Death {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Death::Signal {
                signal,
                core_dumped,
            } => {
                let (name, meaning) = signal_name(signal);
                let core = if core_dumped { ", core dumped" } else { "" };
                write!(f, "was killed by {name} ({meaning}{core})")
            }
            Death::Exit(code) => write!(f, "ended with exit code {code}"),
            Death::SecondInterrupt(sig) => {
                write!(f, "was killed at the second {}", signal_name(sig).0)
            }
        }
    }
}

fn single_threaded() -> bool {
    #[cfg(target_os = "linux")]
    {
        std::fs::read_dir("/proc/self/task").is_ok_and(|d| d.count() == 1)
    }
    #[cfg(not(target_os = "linux"))]
    {
        false
    }
}

/// Runs the simulation in a child process and reports how it ended; an
/// in-process run when the process has more than one thread.
pub fn run(
    sys: &SystemSpec,
    opts: RunOptions,
    output: Output,
    prog: &str,
) -> Result<(), Box<dyn Error>> {
    if !single_threaded() {
        eprintln!("{prog}: simulating in this process: other threads are running, so a child process cannot be forked safely");
        return super::run::run_here(sys, opts, output, prog);
    }
    let ledger = Ledger::new().map_err(SupervisionError::Start)?;
    let mut ends = [0 as libc::c_int; 2];
    // SAFETY: `ends` has room for the two descriptors pipe2 writes.
    if unsafe { libc::pipe2(ends.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(SupervisionError::Start(std::io::Error::last_os_error()).into());
    }
    let (read_end, write_end) = (ends[0], ends[1]);
    interrupt::install_counting(false);
    let where_ = output.describe();
    let fd = output.raw_fd();
    // SAFETY: getpid only reads.
    let parent = unsafe { libc::getpid() };
    // SAFETY: the process is single-threaded (checked above), so the child
    // gets a consistent copy of every lock and of the allocator; it runs the
    // simulation and ends with `_exit` (see `child`), never returning here.
    let pid = unsafe { libc::fork() };
    if pid < 0 {
        let e = std::io::Error::last_os_error();
        close(read_end);
        close(write_end);
        return Err(SupervisionError::Start(e).into());
    }
    if pid == 0 {
        close(read_end);
        child(
            sys,
            opts,
            &ledger,
            fd,
            write_end,
            prog,
            &where_,
            output.format(),
            parent,
        );
    }
    close(write_end);
    let (message, status, forwarded) = watch(pid, read_end);
    close(read_end);
    match decode(&message) {
        Some(Message::SetUp(error)) => {
            drop(output);
            Err(SupervisionError::Reported(error).into())
        }
        Some(Message::Ran { report, error }) => {
            output.persist()?;
            for line in report {
                eprintln!("{line}");
            }
            error.map_or(Ok(()), |e| Err(SupervisionError::Reported(e).into()))
        }
        None => died(sys, &ledger, output, fd, status, forwarded, prog, &where_),
    }
}

fn close(fd: RawFd) {
    // SAFETY: `fd` is a descriptor this function's caller owns and no
    // longer uses.
    unsafe { libc::close(fd) };
}

/// The simulation process: never returns.
#[allow(clippy::too_many_arguments)]
fn child(
    sys: &SystemSpec,
    opts: RunOptions,
    ledger: &Ledger,
    fd: RawFd,
    report_to: RawFd,
    prog: &str,
    where_: &str,
    format: Format,
    parent: libc::pid_t,
) -> ! {
    // A supervisor killed outright (SIGKILL) takes the simulation with it
    // rather than leaving it running unwatched.
    #[cfg(target_os = "linux")]
    // SAFETY: prctl with PR_SET_PDEATHSIG takes a signal number and changes
    // nothing else; getppid only reads.
    unsafe {
        libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
        if libc::getppid() != parent {
            libc::_exit(1);
        }
    }
    // Restarted system calls here: the FMUs' reads and writes should not
    // see EINTR because a signal was forwarded.
    interrupt::install_counting(true);
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // Unbuffered sinks: the ledger's shared buffer is the only one.
        let w = ledger.writer(fd);
        let mut sink: Box<dyn Tally> = match format {
            Format::Csv => Box::new(Ledgered::new(CsvSink::with_buffer(w, 0), ledger)),
            Format::Mat => Box::new(Ledgered::new(MatSink::new(w), ledger)),
        };
        simulate(sys, opts, &mut *sink, prog, where_, &mut || {
            ledger.set_phase(Phase::Running);
            blame::arm(sys, ledger);
        })
    }));
    let message = match outcome {
        Ok(Outcome::SetUp(e)) => Message::SetUp(e.to_string()),
        Ok(Outcome::Ran { report, error }) => Message::Ran {
            report,
            error: error.map(|e| e.to_string()),
        },
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".into());
            let error = format!("the simulation stopped on an internal error: {what}");
            if ledger.phase() == Phase::SettingUp {
                Message::SetUp(error)
            } else {
                let _ = std::io::Write::flush(&mut ledger.writer(fd));
                Message::Ran {
                    report: Vec::new(),
                    error: Some(error),
                }
            }
        }
    };
    let _ = write_fd(report_to, &encode(&message), &mut |_| {});
    // SAFETY: ends this process at once, without unwinding into the
    // supervisor's frames or running its destructors and atexit handlers
    // (see the module comment); everything of the run is written above.
    unsafe { libc::_exit(0) }
}

impl<S: Tally> Tally for Ledgered<'_, S> {
    fn rows(&self) -> u64 {
        self.inner.rows()
    }
    fn last_time(&self) -> Option<f64> {
        self.inner.last_time()
    }
}

/// Reads the child's message until it ends, forwarding SIGINT/SIGTERM;
/// returns the message, the wait status and the signals forwarded.
fn watch(pid: libc::pid_t, read_end: RawFd) -> (Vec<u8>, libc::c_int, u32) {
    // SAFETY: `read_end` is this process's open pipe end.
    unsafe {
        let flags = libc::fcntl(read_end, libc::F_GETFL);
        libc::fcntl(read_end, libc::F_SETFL, flags | libc::O_NONBLOCK);
    }
    let mut message = Vec::new();
    let mut open = true;
    let mut forwarded = 0;
    loop {
        let (count, sig) = interrupt::count();
        if count > forwarded {
            // SAFETY: `pid` is this process's child, not yet reaped.
            unsafe {
                if forwarded == 0 {
                    libc::kill(pid, sig);
                }
                if count >= 2 {
                    libc::kill(pid, libc::SIGKILL);
                }
            }
            forwarded = count;
        }
        if open {
            let mut p = libc::pollfd {
                fd: read_end,
                events: libc::POLLIN,
                revents: 0,
            };
            // SAFETY: one valid pollfd; a signal ends the wait with EINTR.
            unsafe { libc::poll(&mut p, 1, 200) };
            open = drain(read_end, &mut message);
        }
        let mut status = 0;
        let flags = if open { libc::WNOHANG } else { 0 };
        // SAFETY: waits for this process's own child; `status` is writable.
        let r = unsafe { libc::waitpid(pid, &mut status, flags) };
        if r == pid {
            if open {
                drain(read_end, &mut message);
            }
            return (message, status, forwarded);
        }
        if r < 0 && std::io::Error::last_os_error().kind() != std::io::ErrorKind::Interrupted {
            // Not our child any more (cannot happen): report it as lost.
            return (message, status, forwarded);
        }
    }
}

/// Reads what is available; false at end of file.
fn drain(fd: RawFd, into: &mut Vec<u8>) -> bool {
    let mut chunk = [0u8; 16 * 1024];
    loop {
        // SAFETY: `chunk` is writable for its length.
        let n = unsafe { libc::read(fd, chunk.as_mut_ptr().cast(), chunk.len()) };
        match n {
            0 => return false,
            n if n > 0 => into.extend_from_slice(&chunk[..n as usize]),
            _ => {
                let e = std::io::Error::last_os_error();
                match e.kind() {
                    std::io::ErrorKind::Interrupted => continue,
                    std::io::ErrorKind::WouldBlock => return true,
                    _ => return false,
                }
            }
        }
    }
}

/// The child's completion message.
#[derive(Debug, PartialEq)]
enum Message {
    SetUp(String),
    Ran {
        report: Vec<String>,
        error: Option<String>,
    },
}

/// Length-prefixed: a message cut short by the child's death is no message.
fn encode(m: &Message) -> Vec<u8> {
    let mut body = Vec::new();
    match m {
        Message::SetUp(e) => {
            body.push(b'S');
            body.extend_from_slice(e.as_bytes());
        }
        Message::Ran { report, error } => {
            body.push(b'R');
            body.extend_from_slice(report.join("\n").as_bytes());
            body.push(0);
            if let Some(e) = error {
                body.push(b'E');
                body.extend_from_slice(e.as_bytes());
            }
        }
    }
    let mut out = (body.len() as u64).to_le_bytes().to_vec();
    out.extend(body);
    out
}

fn decode(bytes: &[u8]) -> Option<Message> {
    let len = u64::from_le_bytes(bytes.get(..8)?.try_into().ok()?) as usize;
    let body = bytes.get(8..)?;
    if body.len() != len {
        return None;
    }
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    match body.split_first()? {
        (b'S', e) => Some(Message::SetUp(text(e))),
        (b'R', rest) => {
            let nul = rest.iter().position(|&b| b == 0)?;
            let report = text(&rest[..nul]);
            let report = if report.is_empty() {
                Vec::new()
            } else {
                report.lines().map(str::to_string).collect()
            };
            let error = match rest[nul + 1..].split_first() {
                None => None,
                Some((b'E', e)) => Some(text(e)),
                Some(_) => return None,
            };
            Some(Message::Ran { report, error })
        }
        _ => None,
    }
}

/// What to blame: the FMU of a single-FMU run, else the system's FMUs.
fn culprit(sys: &SystemSpec) -> String {
    match sys.components.as_slice() {
        [one] => format!("FMU {}", one.model.location().display()),
        many => format!(
            "one of the components {}",
            many.iter()
                .map(|c| format!("{} ({})", c.name, c.model.location().display()))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The FMU of component `ci`, with every component that shares its binary.
fn named_culprit(sys: &SystemSpec, ci: usize) -> String {
    let names = blame::component_names(sys, ci);
    let location = sys.components[ci].model.location().display().to_string();
    if sys.components.len() == 1 {
        return format!("FMU {location}");
    }
    let names: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    let s = if names.len() == 1 { "" } else { "s" };
    format!("FMU {location} (component{s} {})", names.join(", "))
}

/// The child ended without its completion message.
#[allow(clippy::too_many_arguments)]
fn died(
    sys: &SystemSpec,
    ledger: &Ledger,
    output: Output,
    fd: RawFd,
    status: libc::c_int,
    forwarded: u32,
    prog: &str,
    where_: &str,
) -> Result<(), Box<dyn Error>> {
    let death = if libc::WIFSIGNALED(status) {
        let signal = libc::WTERMSIG(status);
        if signal == libc::SIGKILL && forwarded >= 2 {
            Death::SecondInterrupt(interrupt::count().1)
        } else {
            Death::Signal {
                signal,
                core_dumped: libc::WCOREDUMP(status),
            }
        }
    } else {
        Death::Exit(libc::WEXITSTATUS(status))
    };
    let (who, in_function) = match ledger.culprit() {
        Some((ci, function)) => (
            named_culprit(sys, ci),
            function.map_or(String::new(), |f| format!(" in {}", blame::FUNCTIONS[f])),
        ),
        None => (culprit(sys), String::new()),
    };
    let cause = match death {
        Death::Signal { .. } => {
            format!("{who} crashed{in_function} (`--in-process` under a debugger shows where)")
        }
        Death::Exit(code) => format!("exit({code}) was called inside {who}{in_function}"),
        Death::SecondInterrupt(sig) => format!(
            "{who} had not returned to the master since the first {}",
            signal_name(sig).0
        ),
    };
    let phase = ledger.phase();
    let (rows, last) = (ledger.rows(), ledger.last_time());
    let during = match (phase, last) {
        (Phase::SettingUp, _) => "while loading and instantiating the FMUs".to_string(),
        (Phase::Running, None) => "while initializing".to_string(),
        (Phase::Running, Some(t)) => format!("in a step after the row at t = {t} s"),
        (Phase::Ending, _) => {
            "after the last row, while terminating and freeing the instances".to_string()
        }
    };
    let error = SupervisionError::Died {
        death,
        during,
        cause,
    };
    if phase == Phase::SettingUp {
        // Nothing ran: as for any set-up error, the output is not touched.
        drop(output);
        return Err(error.into());
    }
    // The rows computed but not yet written; the process that held them is
    // gone, so nothing else writes to the output now.
    let written = write_fd(fd, ledger.unwritten(), &mut |_| {});
    output.persist()?;
    written.map_err(|e| crate::CosimError::File {
        path: where_.into(),
        message: e.to_string(),
    })?;
    let upto = last.map_or(String::new(), |t| format!(" up to t = {t} s"));
    eprintln!("{prog}: the run stopped by the error below; the {rows} rows{upto} are in {where_}");
    Err(error.into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_round_trip_and_a_cut_one_is_none() {
        for m in [
            Message::SetUp("no such variable".into()),
            Message::Ran {
                report: vec!["a".into(), "b c".into()],
                error: None,
            },
            Message::Ran {
                report: Vec::new(),
                error: Some("bad".into()),
            },
        ] {
            let bytes = encode(&m);
            assert_eq!(decode(&bytes), Some(m));
            assert_eq!(decode(&bytes[..bytes.len() - 1]), None);
        }
        assert_eq!(decode(&[]), None);
    }

    #[test]
    fn deaths_are_named() {
        let d = Death::Signal {
            signal: libc::SIGSEGV,
            core_dumped: false,
        };
        assert_eq!(
            d.to_string(),
            "was killed by SIGSEGV (segmentation fault: invalid memory access)"
        );
        assert_eq!(Death::Exit(3).to_string(), "ended with exit code 3");
        assert_eq!(signal_name(64).0, "signal 64");
    }
}
