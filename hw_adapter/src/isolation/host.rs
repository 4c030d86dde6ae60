//! `hw_adapter host-controller`: the child process that hosts the
//! controller FMU. It opens the FMU from the same configuration file,
//! reports its log columns, then answers one step request per cycle (and
//! the live parameter changes before it) through the shared region until
//! TERMINATE. It owns no card, sensor or
//! file: whatever the FMU does here, the loop in the parent keeps the
//! drives safe.

use std::os::fd::RawFd;
use std::path::Path;
use std::sync::atomic::Ordering;

use crate::backend::{Reading, SensorValue};
use crate::config::{Config, ReferenceConfig};
use crate::controller::{Controller, SetResult};
use crate::isolation::shm::{self, Shared};
use crate::rt::clock;

/// The host wakes this long before the next request is due and spins...
const EARLY_NS: i64 = 300_000;
/// ...until this long after it (then it sleeps on the futex).
const LATE_NS: i64 = 700_000;

/// Serves the parent until TERMINATE; an error is reported through the
/// region when possible and returned.
pub fn serve(config: &Path, fd: RawFd) -> Result<(), String> {
    // Ctrl-C reaches the whole process group: the parent decides, the host
    // must not die of it (that would read as a crash).
    // SAFETY: setting a signal disposition to SIG_IGN has no preconditions.
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_IGN);
        libc::signal(libc::SIGUSR1, libc::SIG_IGN);
    }
    let shared = Shared::open(fd).map_err(|e| format!("shared region: {e}"))?;
    let fail = |text: String| {
        // SAFETY: the error field is MAX_ERROR bytes inside the mapping; the
        // parent reads it only after host_state becomes FAILED.
        unsafe {
            let r = shared.response();
            let n = shm::write_bytes(
                std::ptr::addr_of_mut!((*r).error).cast(),
                shm::MAX_ERROR,
                text.as_bytes(),
            );
            std::ptr::addr_of_mut!((*r).error_len).write_volatile(n);
        }
        shm::publish(shared.host_state(), shm::HOST_FAILED);
        text
    };
    let cfg = Config::from_file(config).map_err(|e| fail(e.to_string()))?;
    // Real-time rights one step below the loop, best effort.
    let prio = (cfg.r#loop.fifo_priority - 1).max(0);
    let rt = crate::rt::setup(cfg.r#loop.lock_memory, prio, None);
    for w in &rt.warnings {
        eprintln!("hw_adapter host-controller: warning: {w}");
    }
    let mut ctl =
        crate::session::open_controller_in_process(&cfg).map_err(|e| fail(e.to_string()))?;
    let names: Vec<String> = ctl
        .log_columns()
        .iter()
        .map(|c| c.trim_start_matches("controller.").to_string())
        .collect();
    let text = names.join("\n");
    let values = ctl.log_values();
    if values.len() > shm::MAX_LOG || text.len() > shm::MAX_NAMES {
        return Err(fail(format!(
            "the controller logs {} values ({} bytes of names); the shared region holds {} ({} bytes)",
            values.len(),
            text.len(),
            shm::MAX_LOG,
            shm::MAX_NAMES
        )));
    }
    // SAFETY: setup and response are inside the mapping; the parent reads
    // them only after host_state becomes READY.
    unsafe {
        let s = shared.setup();
        let n = shm::write_bytes(
            std::ptr::addr_of_mut!((*s).names).cast(),
            shm::MAX_NAMES,
            text.as_bytes(),
        );
        std::ptr::addr_of_mut!((*s).names_len).write_volatile(n);
        std::ptr::addr_of_mut!((*s).n_varying).write_volatile(ctl.varying_len() as u32);
        write_log(shared.response(), values);
    }
    shm::publish(shared.host_state(), shm::HOST_READY);

    // Waking a sleeping process costs tens of microseconds (more on a VM,
    // whose idle vCPU must be woken too). The requests come once a period,
    // so the host sleeps until just before the next one is due and spins
    // for it; a request that comes later than that is waited for on the
    // futex.
    let period_ns = (cfg.r#loop.period_s * 1e9).round() as i64;
    let mut expected: Option<i64> = None;
    let mut seen = shared.request_seq().load(Ordering::Acquire);
    loop {
        let seq = shared.request_seq().load(Ordering::Acquire);
        if seq == seen {
            match expected.take() {
                Some(due) => {
                    clock::sleep_until(due - EARLY_NS, || false);
                    while shared.request_seq().load(Ordering::Acquire) == seen
                        && clock::now_ns() < due + LATE_NS
                    {
                        std::hint::spin_loop();
                    }
                }
                None => {
                    shm::futex_wait(shared.request_seq(), seen, None);
                }
            }
            continue;
        }
        seen = seq;
        let arrived = clock::now_ns();
        let req = shared.read_request();
        // A parameter change comes right before the cycle's step: spin for
        // that at once; after a step the next request is a period away.
        expected = Some(if req.kind == shm::KIND_SET_PARAMETER {
            arrived
        } else {
            arrived + period_ns
        });
        match req.kind {
            shm::KIND_STEP => step(&shared, &mut ctl, &req),
            shm::KIND_SET_PARAMETER => set_parameter(&shared, &mut ctl, &req),
            shm::KIND_TERMINATE => {
                ctl.terminate();
                // SAFETY: the response block is ours until response_seq moves.
                unsafe {
                    std::ptr::addr_of_mut!((*shared.response()).status)
                        .write_volatile(shm::STATUS_OK)
                };
                shm::publish(shared.response_seq(), seq);
                return Ok(());
            }
            other => {
                let text = format!(
                    "unknown request kind {other} (protocol version {})",
                    shm::VERSION
                );
                // SAFETY: as above.
                unsafe { write_error(shared.response(), &text) };
            }
        }
        shm::publish(shared.response_seq(), seq);
    }
}

fn step(shared: &Shared, ctl: &mut Controller, req: &shm::Request) {
    let a = &req.args;
    let four = |i: usize| [a[i], a[i + 1], a[i + 2], a[i + 3]];
    let reference = ReferenceConfig {
        pose: four(0),
        wrench: four(4),
    };
    let reading = Reading {
        f_c: SensorValue::ok(four(8)),
        x_c: SensorValue::ok(four(12)),
        q_c: SensorValue::ok(four(16)),
    };
    let t0 = clock::now_ns();
    let result = ctl.step(req.t, req.h, &reference, &reading);
    let step_ns = clock::now_ns() - t0;
    let r = shared.response();
    // SAFETY: the response block is the host's to write until it publishes
    // response_seq; every pointer is a field inside the mapping.
    unsafe {
        std::ptr::addr_of_mut!((*r).step_ns).write_volatile(step_ns.max(0) as u64);
        match result {
            Ok(u) => {
                std::ptr::addr_of_mut!((*r).u).write_volatile(u);
                match ctl.joint_command() {
                    Some(q) => {
                        std::ptr::addr_of_mut!((*r).q_d).write_volatile(q);
                        std::ptr::addr_of_mut!((*r).q_d_valid).write_volatile(1);
                    }
                    None => std::ptr::addr_of_mut!((*r).q_d_valid).write_volatile(0),
                }
                write_log(r, ctl.log_values());
                std::ptr::addr_of_mut!((*r).status).write_volatile(shm::STATUS_OK);
            }
            Err(e) => write_error(r, &e.to_string()),
        }
    }
}

fn set_parameter(shared: &Shared, ctl: &mut Controller, req: &shm::Request) {
    let result = ctl.set_parameter(req.vr, req.args[0]);
    let r = shared.response();
    // SAFETY: the response block is the host's to write until it publishes
    // response_seq; every pointer is a field inside the mapping.
    unsafe {
        match result {
            Ok(SetResult::Applied { old, new }) => {
                std::ptr::addr_of_mut!((*r).value_old).write_volatile(old);
                std::ptr::addr_of_mut!((*r).value_new).write_volatile(new);
                std::ptr::addr_of_mut!((*r).error_len).write_volatile(0);
                std::ptr::addr_of_mut!((*r).status).write_volatile(shm::STATUS_OK);
            }
            Ok(SetResult::Refused { old, reason }) => {
                std::ptr::addr_of_mut!((*r).value_old).write_volatile(old);
                std::ptr::addr_of_mut!((*r).value_new).write_volatile(old);
                let n = shm::write_bytes(
                    std::ptr::addr_of_mut!((*r).error).cast(),
                    shm::MAX_ERROR,
                    reason.to_string().as_bytes(),
                );
                std::ptr::addr_of_mut!((*r).error_len).write_volatile(n);
                std::ptr::addr_of_mut!((*r).status).write_volatile(shm::STATUS_REFUSED);
            }
            Err(e) => write_error(r, &e.to_string()),
        }
        // The parameter columns of the log carry the value from now on.
        write_log(r, ctl.log_values());
    }
}

/// # Safety
/// `r` points to the response block, which the caller may write.
unsafe fn write_log(r: *mut shm::Response, values: &[f64]) {
    let n = values.len().min(shm::MAX_LOG);
    // SAFETY: the caller's contract; i < n <= MAX_LOG.
    unsafe {
        let log = std::ptr::addr_of_mut!((*r).log).cast::<f64>();
        for (i, &v) in values[..n].iter().enumerate() {
            log.add(i).write_volatile(v);
        }
        std::ptr::addr_of_mut!((*r).n_log).write_volatile(n as u32);
    }
}

/// # Safety
/// As `write_log`.
unsafe fn write_error(r: *mut shm::Response, text: &str) {
    // SAFETY: the caller's contract; the error field has MAX_ERROR bytes.
    unsafe {
        let n = shm::write_bytes(
            std::ptr::addr_of_mut!((*r).error).cast(),
            shm::MAX_ERROR,
            text.as_bytes(),
        );
        std::ptr::addr_of_mut!((*r).error_len).write_volatile(n);
        std::ptr::addr_of_mut!((*r).q_d_valid).write_volatile(0);
        std::ptr::addr_of_mut!((*r).status).write_volatile(shm::STATUS_ERROR);
    }
}
