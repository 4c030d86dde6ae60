//! The loop's side of the hosted controller: starts `hw_adapter
//! host-controller` with the shared region as fd 3, and steps it once per
//! cycle with a deadline. It never blocks on the host: it spins briefly for
//! the answer (the usual step takes tens of microseconds), then sleeps on
//! the answer's futex in slices of at most 1 ms, looking at the stop signal
//! and at the host's exit status between slices. A host that dies, exits,
//! misses the deadline, reports an error or outputs NaN is killed, reaped
//! without waiting, and never stepped again.

use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::Ordering;

use crate::backend::Reading;
use crate::config::{Config, ReferenceConfig};
use crate::isolation::shm::{self, Shared};
use crate::isolation::{
    pack_inputs, signal_name, ControllerLink, ExchangeSummary, ExchangeTiming, Reason, SetOutcome,
    StepOutcome,
};
use crate::rt::clock;
use crate::safety::Fault;

/// Spin this long for the answer before sleeping on the futex (the
/// controller's step takes about 25 us; sleeping would add the cost of a
/// wake-up, tens of microseconds, to every exchange).
const SPIN_NS: i64 = 300_000;
/// Longest futex sleep between looks at the stop flag and the host.
const SLICE_NS: i64 = 1_000_000;
/// The first step may take this long: an FMU's first doStep often does
/// its lazy set-up (first-touch pages, caches), and nothing is energised
/// before it answers (the card holds the 0 V written when it was opened).
const FIRST_STEP_NS: i64 = 1_000_000_000;
/// How long the host may take to open the FMU.
const SETUP_TIMEOUT_NS: i64 = 60_000_000_000;

#[derive(Debug, thiserror::Error)]
pub enum HostedError {
    #[error("controller host: cannot create the shared region: {0}")]
    Shared(std::io::Error),
    #[error("controller host: cannot start {exe}: {source}")]
    Spawn { exe: String, source: std::io::Error },
    #[error("controller host: {0}")]
    Setup(String),
    #[error("controller host: ended during setup ({0})")]
    Died(String),
    #[error("controller host: no answer within {0} s of starting")]
    SetupTimeout(f64),
}

pub struct Hosted {
    child: Option<Child>,
    /// Killed (or gone) but not yet reaped.
    reaping: bool,
    shared: Shared,
    seq: u32,
    /// A step has been answered (the first one gets a longer deadline).
    stepped: bool,
    columns: Vec<String>,
    log_values: Vec<f64>,
    n_varying: usize,
    joint_command: Option<[f64; 4]>,
    deadline_ms: f64,
    timing: ExchangeTiming,
}

fn describe(status: std::process::ExitStatus) -> Fault {
    match (status.signal(), status.code()) {
        (Some(sig), _) => Fault::ControllerCrashed {
            signal: signal_name(sig),
        },
        (None, Some(code)) => Fault::ControllerExited { status: code },
        (None, None) => Fault::ControllerExited { status: -1 },
    }
}

impl Hosted {
    /// Starts `exe host-controller` on `cfg`'s file and waits for the FMU
    /// to be open. Nothing is energised yet when this runs.
    pub fn spawn(cfg: &Config, exe: &Path) -> Result<Hosted, HostedError> {
        let shared = Shared::create().map_err(HostedError::Shared)?;
        let fd = shared.fd();
        let parent = std::process::id() as libc::pid_t;
        let mut cmd = Command::new(exe);
        cmd.arg("host-controller")
            .arg("--config")
            .arg(&cfg.source)
            .arg("--shm-fd")
            .arg("3")
            .stdin(Stdio::null());
        // SAFETY: between fork and exec only async-signal-safe calls (dup2,
        // fcntl, prctl, getppid, _exit) run.
        unsafe {
            cmd.pre_exec(move || {
                if fd == 3 {
                    if libc::fcntl(3, libc::F_SETFD, 0) != 0 {
                        return Err(std::io::Error::last_os_error());
                    }
                } else if libc::dup2(fd, 3) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                // The host dies with the loop's thread, and never outlives it.
                libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                if libc::getppid() != parent {
                    libc::_exit(1);
                }
                Ok(())
            });
        }
        let child = cmd.spawn().map_err(|source| HostedError::Spawn {
            exe: exe.display().to_string(),
            source,
        })?;
        let mut me = Hosted {
            child: Some(child),
            reaping: false,
            shared,
            seq: 0,
            stepped: false,
            columns: Vec::new(),
            log_values: Vec::new(),
            n_varying: 0,
            joint_command: None,
            deadline_ms: cfg.controller.deadline(cfg.r#loop.period_s) * 1e3,
            timing: ExchangeTiming::default(),
        };
        if let Err(e) = me.await_setup() {
            me.kill_and_reap_blocking();
            return Err(e);
        }
        Ok(me)
    }

    fn await_setup(&mut self) -> Result<(), HostedError> {
        let start = clock::now_ns();
        loop {
            match self.shared.host_state().load(Ordering::Acquire) {
                shm::HOST_READY => break,
                shm::HOST_FAILED => {
                    // SAFETY: the host wrote the error before publishing FAILED.
                    let text = unsafe {
                        let r = self.shared.response();
                        shm::read_text(
                            std::ptr::addr_of!((*r).error).cast(),
                            shm::MAX_ERROR,
                            std::ptr::addr_of!((*r).error_len).read_volatile(),
                        )
                    };
                    return Err(HostedError::Setup(text));
                }
                _ => {}
            }
            if let Some(status) = self
                .child
                .as_mut()
                .and_then(|c| c.try_wait().ok().flatten())
            {
                self.child = None;
                return Err(HostedError::Died(describe(status).to_string()));
            }
            if clock::now_ns() - start > SETUP_TIMEOUT_NS {
                return Err(HostedError::SetupTimeout(SETUP_TIMEOUT_NS as f64 / 1e9));
            }
            shm::futex_wait(
                self.shared.host_state(),
                shm::HOST_STARTING,
                Some(10_000_000),
            );
        }
        // SAFETY: the host wrote setup and the first log values before READY.
        unsafe {
            let s = self.shared.setup();
            let names = shm::read_text(
                std::ptr::addr_of!((*s).names).cast(),
                shm::MAX_NAMES,
                std::ptr::addr_of!((*s).names_len).read_volatile(),
            );
            self.columns = names
                .split('\n')
                .filter(|n| !n.is_empty())
                .map(|n| format!("controller.{n}"))
                .collect();
            let r = self.shared.response();
            let n = (std::ptr::addr_of!((*r).n_log).read_volatile() as usize).min(shm::MAX_LOG);
            let log = std::ptr::addr_of!((*r).log).cast::<f64>();
            self.log_values = (0..n).map(|i| log.add(i).read_volatile()).collect();
            self.n_varying = (std::ptr::addr_of!((*s).n_varying).read_volatile() as usize).min(n);
        }
        if self.columns.len() != self.log_values.len() {
            return Err(HostedError::Setup(format!(
                "{} log columns but {} values",
                self.columns.len(),
                self.log_values.len()
            )));
        }
        Ok(())
    }

    /// The host's process id while it runs.
    pub fn pid(&self) -> Option<u32> {
        self.child
            .as_ref()
            .filter(|_| !self.reaping)
            .map(|c| c.id())
    }

    /// Whether the host is still stepped.
    pub fn alive(&self) -> bool {
        self.child.is_some() && !self.reaping
    }

    /// SIGKILL, then reap if it is already gone (never waits: a later
    /// cycle or `finish` reaps it otherwise).
    fn kill(&mut self) {
        if let Some(c) = self.child.as_mut() {
            let _ = c.kill();
            self.reaping = true;
            self.try_reap();
        }
        self.joint_command = None;
        for v in &mut self.log_values[..self.n_varying] {
            *v = f64::NAN;
        }
    }

    fn try_reap(&mut self) {
        if let Some(c) = self.child.as_mut() {
            if let Ok(Some(_)) = c.try_wait() {
                self.child = None;
                self.reaping = false;
            }
        }
    }

    fn kill_and_reap_blocking(&mut self) {
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
        self.reaping = false;
    }

    /// Fails the step: the host is killed and the fault returned.
    fn fail(&mut self, f: Fault) -> StepOutcome {
        self.kill();
        StepOutcome::Failed(f)
    }

    fn fail_fault(&mut self, f: Fault) -> Fault {
        self.kill();
        f
    }

    /// Publishes `req` and waits for its answer until `deadline_ns`
    /// (spinning first, then futex slices, looking at the stop signal and
    /// the host between them). Ok: the round trip (ns), the answer is in
    /// the response block. Err: what the cycle ends with (the host is
    /// killed when it failed).
    fn exchange(
        &mut self,
        req: &shm::Request,
        deadline_ns: i64,
        stop: &dyn Fn() -> Option<&'static str>,
    ) -> Result<i64, StepOutcome> {
        self.shared.write_request(req);
        self.seq = self.seq.wrapping_add(1);
        let seq = self.seq;
        let sent = clock::now_ns();
        // Until the first step is answered, the FMU's cold start is allowed for.
        let deadline_ns = if self.stepped {
            deadline_ns
        } else {
            deadline_ns.max(sent + FIRST_STEP_NS)
        };
        shm::publish(self.shared.request_seq(), seq);
        let spin_until = sent + SPIN_NS;
        loop {
            let answered = self.shared.response_seq().load(Ordering::Acquire);
            if answered == seq {
                return Ok(clock::now_ns() - sent);
            }
            let now = clock::now_ns();
            if now < spin_until && now < deadline_ns {
                std::hint::spin_loop();
                continue;
            }
            if let Some(sig) = stop() {
                return Err(StepOutcome::Stopped(sig));
            }
            let exited = self
                .child
                .as_mut()
                .and_then(|c| c.try_wait().ok().flatten());
            if let Some(status) = exited {
                self.child = None;
                let f = describe(status);
                return Err(self.fail(f));
            }
            if now >= deadline_ns {
                return Err(self.fail(Fault::ControllerHung {
                    deadline_ms: self.deadline_ms,
                }));
            }
            shm::futex_wait(
                self.shared.response_seq(),
                answered,
                Some((deadline_ns - now).min(SLICE_NS)),
            );
        }
    }

    /// Copies the answer's log values (the count must be the announced one).
    fn read_log(&mut self) -> Result<(), Fault> {
        let r = self.shared.response();
        // SAFETY: called only once the answer is published (see `exchange`).
        unsafe {
            let n = std::ptr::addr_of!((*r).n_log).read_volatile() as usize;
            if n != self.log_values.len() {
                return Err(Fault::Controller {
                    detail: format!(
                        "the host answered {n} log values, {} were announced",
                        self.log_values.len()
                    ),
                });
            }
            let log = std::ptr::addr_of!((*r).log).cast::<f64>();
            for (i, v) in self.log_values.iter_mut().enumerate() {
                *v = log.add(i).read_volatile();
            }
        }
        Ok(())
    }
}

impl ControllerLink for Hosted {
    fn isolation(&self) -> &'static str {
        "process"
    }

    fn log_columns(&self) -> Vec<String> {
        self.columns.clone()
    }

    fn step(
        &mut self,
        t: f64,
        h: f64,
        reference: &ReferenceConfig,
        reading: &Reading,
        deadline_ns: i64,
        stop: &dyn Fn() -> Option<&'static str>,
    ) -> StepOutcome {
        if !self.alive() {
            self.try_reap();
            return StepOutcome::Unavailable;
        }
        let mut req = shm::Request::new(shm::KIND_STEP);
        req.t = t;
        req.h = h;
        req.args[..20].copy_from_slice(&pack_inputs(reference, reading));
        let round_trip = match self.exchange(&req, deadline_ns, stop) {
            Ok(ns) => ns,
            Err(outcome) => return outcome,
        };
        self.stepped = true;
        let r = self.shared.response();
        // SAFETY: the host published response_seq == seq after writing the
        // response and writes nothing until the next request.
        unsafe {
            let status = std::ptr::addr_of!((*r).status).read_volatile();
            if status != shm::STATUS_OK {
                let text = shm::read_text(
                    std::ptr::addr_of!((*r).error).cast(),
                    shm::MAX_ERROR,
                    std::ptr::addr_of!((*r).error_len).read_volatile(),
                );
                return self.fail(Fault::Controller { detail: text });
            }
            if let Err(f) = self.read_log() {
                return self.fail(f);
            }
            let step_ns = std::ptr::addr_of!((*r).step_ns).read_volatile() as i64;
            self.timing.record(round_trip, step_ns);
            self.joint_command = (std::ptr::addr_of!((*r).q_d_valid).read_volatile() == 1)
                .then(|| std::ptr::addr_of!((*r).q_d).read_volatile());
            let u = std::ptr::addr_of!((*r).u).read_volatile();
            if let Some(i) = u.iter().position(|v| !v.is_finite()) {
                // A controller that outputs NaN is broken: not stepped again.
                return self.fail(Fault::NonFinite {
                    what: format!("u{}", i + 1),
                });
            }
            StepOutcome::Volts(u)
        }
    }

    fn set_parameter(
        &mut self,
        vr: u32,
        value: f64,
        deadline_ns: i64,
        stop: &dyn Fn() -> Option<&'static str>,
    ) -> SetOutcome {
        if !self.alive() {
            self.try_reap();
            return SetOutcome::Unavailable;
        }
        let mut req = shm::Request::new(shm::KIND_SET_PARAMETER);
        req.vr = vr;
        req.args[0] = value;
        if let Err(outcome) = self.exchange(&req, deadline_ns, stop) {
            return match outcome {
                StepOutcome::Failed(f) => SetOutcome::Failed(f),
                StepOutcome::Stopped(sig) => SetOutcome::Stopped(sig),
                StepOutcome::Volts(_) | StepOutcome::Unavailable => SetOutcome::Unavailable,
            };
        }
        let r = self.shared.response();
        // SAFETY: as in `step`: the answer is complete and the host waits.
        unsafe {
            let status = std::ptr::addr_of!((*r).status).read_volatile();
            let error = || {
                let len = (std::ptr::addr_of!((*r).error_len).read_volatile() as usize)
                    .min(shm::MAX_ERROR);
                let mut bytes = [0u8; shm::MAX_ERROR];
                let src = std::ptr::addr_of!((*r).error).cast::<u8>();
                for (i, b) in bytes[..len].iter_mut().enumerate() {
                    *b = src.add(i).read_volatile();
                }
                (bytes, len)
            };
            if status == shm::STATUS_ERROR {
                let (bytes, len) = error();
                let detail = String::from_utf8_lossy(&bytes[..len]).into_owned();
                return SetOutcome::Failed(self.fail_fault(Fault::Controller { detail }));
            }
            if let Err(f) = self.read_log() {
                return SetOutcome::Failed(self.fail_fault(f));
            }
            let old = std::ptr::addr_of!((*r).value_old).read_volatile();
            let new = std::ptr::addr_of!((*r).value_new).read_volatile();
            match status {
                shm::STATUS_OK => SetOutcome::Applied { old, new },
                shm::STATUS_REFUSED => {
                    let (bytes, len) = error();
                    SetOutcome::Refused {
                        old,
                        reason: Reason::from_bytes(&bytes[..len]),
                    }
                }
                other => SetOutcome::Failed(self.fail_fault(Fault::Controller {
                    detail: format!("the host answered status {other} to a parameter change"),
                })),
            }
        }
    }

    fn joint_command(&self) -> Option<[f64; 4]> {
        self.joint_command
    }

    fn log_values(&self) -> &[f64] {
        &self.log_values
    }

    fn finish(&mut self) {
        if self.alive() {
            // Ask for fmi2Terminate; a host that does not answer in 100 ms is killed.
            self.shared
                .write_request(&shm::Request::new(shm::KIND_TERMINATE));
            self.seq = self.seq.wrapping_add(1);
            shm::publish(self.shared.request_seq(), self.seq);
            let until = clock::now_ns() + 100_000_000;
            while clock::now_ns() < until {
                if let Some(c) = self.child.as_mut() {
                    if let Ok(Some(_)) = c.try_wait() {
                        self.child = None;
                        break;
                    }
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
        }
        self.kill_and_reap_blocking();
    }

    fn exchange(&self) -> Option<ExchangeSummary> {
        Some(self.timing.summary())
    }
}

impl Drop for Hosted {
    fn drop(&mut self) {
        self.kill_and_reap_blocking();
    }
}
