//! Which FMU, and which of its FMI functions, the simulation process was in
//! when it crashed or called `exit()`.
//!
//! Once the system is instantiated, the child notes the address range each
//! FMU binary is mapped at (`/proc/self/maps`) and where its FMI functions
//! start (`dlsym`). A handler for the crash signals (SIGSEGV, SIGBUS, SIGFPE,
//! SIGILL, SIGABRT) and an `atexit` handler take a backtrace, find the
//! innermost frame inside an FMU binary and the outermost frame of that
//! binary's run of frames (the FMI function the importer called), and store
//! the component's index and the function's in the ledger; the crash
//! handler then restores the default action and returns, so the process
//! dies of the same signal as it would have. Linux with glibc only (its
//! `backtrace`); elsewhere nothing is noted and the report names the FMUs.

use std::ffi::{c_int, c_void, CString};
use std::sync::atomic::{AtomicPtr, Ordering};
use std::sync::OnceLock;

use super::ledger::Ledger;
use crate::SystemSpec;

/// The FMI functions a report can name, both standards.
pub const FUNCTIONS: &[&str] = &[
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2DoStep",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetBooleanStatus",
    "fmi2CancelStep",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi3InstantiateCoSimulation",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3DoStep",
    "fmi3EnterStepMode",
    "fmi3UpdateDiscreteStates",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetOutputDerivatives",
];

/// An FMU binary's mapping: [start, end), the first component using it,
/// and its FMI functions' addresses (sorted) with their `FUNCTIONS` index.
struct Binary {
    start: usize,
    end: usize,
    component: u32,
    functions: Vec<(usize, u32)>,
}

static BINARIES: OnceLock<Vec<Binary>> = OnceLock::new();
static LEDGER: AtomicPtr<Ledger> = AtomicPtr::new(std::ptr::null_mut());

#[cfg(all(target_os = "linux", target_env = "gnu"))]
extern "C" {
    // glibc's <execinfo.h>.
    fn backtrace(buffer: *mut *mut c_void, size: c_int) -> c_int;
}

/// The address range of the file `path` in this process's mappings.
fn mapped_range(maps: &str, path: &std::path::Path) -> Option<(usize, usize)> {
    let path = path.to_str()?;
    let mut range: Option<(usize, usize)> = None;
    for line in maps.lines() {
        if !line.ends_with(path) {
            continue;
        }
        let (lo, hi) = line.split_whitespace().next()?.split_once('-')?;
        let (lo, hi) = (
            usize::from_str_radix(lo, 16).ok()?,
            usize::from_str_radix(hi, 16).ok()?,
        );
        range = Some(range.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
    }
    range
}

/// Notes where each FMU binary of `sys` is and installs the handlers; for
/// the simulation process, once the system is instantiated. `ledger` must
/// outlive the process (it does: the process ends with `_exit`).
pub fn arm(sys: &SystemSpec, ledger: &Ledger) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        let maps = std::fs::read_to_string("/proc/self/maps").unwrap_or_default();
        let mut binaries: Vec<Binary> = Vec::new();
        let mut seen = Vec::new();
        for (ci, c) in sys.components.iter().enumerate() {
            let Some(fmu) = c.model.fmu() else { continue };
            let Ok(path) = std::fs::canonicalize(fmu.binary_path()) else {
                continue;
            };
            if seen.contains(&path) {
                continue;
            }
            let Some((start, end)) = mapped_range(&maps, &path) else {
                continue;
            };
            seen.push(path.clone());
            binaries.push(Binary {
                start,
                end,
                component: ci as u32,
                functions: functions_of(&path),
            });
        }
        let _ = BINARIES.set(binaries);
        LEDGER.store(ledger as *const Ledger as *mut Ledger, Ordering::Release);
        // The first backtrace loads the unwinder: not in a signal handler.
        let mut frames = [std::ptr::null_mut(); 4];
        // SAFETY: `frames` has room for the 4 entries asked for.
        unsafe { backtrace(frames.as_mut_ptr(), 4) };
        install_handlers();
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    let _ = (sys, ledger);
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn functions_of(path: &std::path::Path) -> Vec<(usize, u32)> {
    use std::os::unix::ffi::OsStrExt;
    let Ok(cpath) = CString::new(path.as_os_str().as_bytes()) else {
        return Vec::new();
    };
    // SAFETY: RTLD_NOLOAD only returns a handle to a library already loaded
    // (the FMU binary, loaded by the importer), running no initialiser; the
    // handle is closed below, which drops only the reference taken here.
    let handle = unsafe { libc::dlopen(cpath.as_ptr(), libc::RTLD_NOW | libc::RTLD_NOLOAD) };
    if handle.is_null() {
        return Vec::new();
    }
    let mut out = Vec::new();
    for (i, name) in FUNCTIONS.iter().enumerate() {
        let Ok(cname) = CString::new(*name) else {
            continue;
        };
        // SAFETY: `handle` is live; dlsym only looks the name up.
        let p = unsafe { libc::dlsym(handle, cname.as_ptr()) };
        if !p.is_null() {
            out.push((p as usize, i as u32));
        }
    }
    // SAFETY: the handle from dlopen above, closed once.
    unsafe { libc::dlclose(handle) };
    out.sort_unstable();
    out
}

/// From a backtrace (innermost first): the component whose binary holds
/// the innermost frame in an FMU, and the FMI function at the outer end of
/// that binary's run of frames. No allocation: called in a signal handler.
fn locate(frames: &[usize]) -> Option<(u32, Option<u32>)> {
    let binaries = BINARIES.get()?;
    let inside = |pc: usize| binaries.iter().position(|b| (b.start..b.end).contains(&pc));
    let (first, bi) = frames
        .iter()
        .enumerate()
        .find_map(|(i, &pc)| inside(pc).map(|b| (i, b)))?;
    let b = &binaries[bi];
    let outer = frames[first..]
        .iter()
        .take_while(|&&pc| (b.start..b.end).contains(&pc))
        .last()
        .copied()?;
    // A return address lies after its call: the function starting at or
    // below `outer - 1` is the one that made the call.
    let function = b
        .functions
        .iter()
        .take_while(|(addr, _)| *addr <= outer.wrapping_sub(1))
        .last()
        .map(|(_, f)| *f);
    Some((b.component, function))
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn note_backtrace() {
    let mut frames = [std::ptr::null_mut::<c_void>(); 64];
    // SAFETY: `frames` has room for the 64 entries asked for. backtrace is
    // not formally async-signal-safe; its unwinder was loaded in `arm`, and
    // a crashing process has nothing left to protect.
    let n = unsafe { backtrace(frames.as_mut_ptr(), frames.len() as c_int) };
    let mut pcs = [0usize; 64];
    for (pc, f) in pcs.iter_mut().zip(&frames[..n.max(0) as usize]) {
        *pc = *f as usize;
    }
    let ledger = LEDGER.load(Ordering::Acquire);
    if ledger.is_null() {
        return;
    }
    if let Some((component, function)) = locate(&pcs[..n.max(0) as usize]) {
        // SAFETY: LEDGER points at the ledger of `arm`, alive until the
        // process ends.
        unsafe { (*ledger).note_culprit(component, function) };
    }
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
extern "C" fn on_crash(_sig: c_int, _info: *mut libc::siginfo_t, _ctx: *mut c_void) {
    note_backtrace();
    // SA_RESETHAND restored the default action: returning re-executes the
    // faulting instruction (or abort() raises again) and the process dies
    // of the same signal.
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
extern "C" fn on_exit() {
    note_backtrace();
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn install_handlers() {
    const ALT_STACK: usize = 256 * 1024;
    // SAFETY: a fresh anonymous mapping for the alternate signal stack (an
    // FMU overflowing its stack faults on the guard page, where the handler
    // could not run), checked against MAP_FAILED and never unmapped; the
    // sigaction structures are fully initialised before use; atexit takes a
    // plain extern "C" function.
    unsafe {
        let stack = libc::mmap(
            std::ptr::null_mut(),
            ALT_STACK,
            libc::PROT_READ | libc::PROT_WRITE,
            libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
            -1,
            0,
        );
        if stack != libc::MAP_FAILED {
            let ss = libc::stack_t {
                ss_sp: stack,
                ss_flags: 0,
                ss_size: ALT_STACK,
            };
            libc::sigaltstack(&ss, std::ptr::null_mut());
        }
        for sig in [
            libc::SIGSEGV,
            libc::SIGBUS,
            libc::SIGFPE,
            libc::SIGILL,
            libc::SIGABRT,
        ] {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_crash as extern "C" fn(c_int, *mut libc::siginfo_t, *mut c_void)
                as libc::sighandler_t;
            sa.sa_flags = libc::SA_SIGINFO | libc::SA_ONSTACK | libc::SA_RESETHAND;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
        libc::atexit(on_exit);
    }
}

/// The names of the components sharing the binary of component `first`.
pub fn component_names(sys: &SystemSpec, first: usize) -> Vec<String> {
    let binary = |i: usize| {
        sys.components
            .get(i)
            .and_then(|c| c.model.fmu())
            .map(|f| f.binary_path())
    };
    let Some(target) = binary(first) else {
        return Vec::new();
    };
    (0..sys.components.len())
        .filter(|&i| binary(i).as_ref() == Some(&target))
        .map(|i| sys.components[i].name.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_innermost_fmu_frame_names_the_binary_and_its_outermost_the_function() {
        let _ = BINARIES.set(vec![
            Binary {
                start: 0x1000,
                end: 0x2000,
                component: 0,
                functions: vec![(0x1100, 15), (0x1400, 7)],
            },
            Binary {
                start: 0x5000,
                end: 0x6000,
                component: 2,
                functions: vec![(0x5100, 35)],
            },
        ]);
        // libc frames, then component 2's model code and its fmi3DoStep,
        // then the importer.
        assert_eq!(
            locate(&[0x9000, 0x9100, 0x5800, 0x5120, 0x7000]),
            Some((2, Some(35)))
        );
        // The crash right in fmi2DoStep's code, called by the importer.
        assert_eq!(locate(&[0x1180, 0x7000]), Some((0, Some(15))));
        // A frame below every known function: the binary, not the function.
        assert_eq!(locate(&[0x1050, 0x7000]), Some((0, None)));
        assert_eq!(locate(&[0x9000, 0x7000]), None);
        assert_eq!(FUNCTIONS[15], "fmi2DoStep");
        assert_eq!(FUNCTIONS[35], "fmi3DoStep");
    }
}
