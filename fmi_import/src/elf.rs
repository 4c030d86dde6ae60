//! A check of an FMU binary's ELF header and extents before it is loaded.
//!
//! The dynamic loader maps a shared library's segments straight from the
//! file: a truncated `.so` (a cut-off download, a damaged archive) is mapped
//! past its end, and the first touch of a missing page kills the process with
//! SIGBUS instead of failing `dlopen`. Reading the header and checking that
//! every part the loader uses lies inside the file turns that into an error.

use std::io::Read;
use std::path::Path;

const EHDR_LEN: usize = 64;
const PHDR_LEN: u64 = 56;
const SHDR_LEN: u64 = 64;
const ET_DYN: u16 = 3;
const PT_LOAD: u32 = 1;
const PT_DYNAMIC: u32 = 2;

/// The ELF machine of this build (`e_machine`), `None` where unchecked.
fn expected_machine() -> Option<(u16, &'static str)> {
    if cfg!(target_arch = "x86_64") {
        Some((62, "x86-64"))
    } else if cfg!(target_arch = "aarch64") {
        Some((183, "AArch64"))
    } else {
        None
    }
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}
fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().expect("4 bytes"))
}
fn u64_at(b: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"))
}

/// Checks that `path` is a complete 64-bit little-endian ELF shared object
/// for this machine. The message says what is wrong.
pub fn check_shared_object(path: &Path) -> Result<(), String> {
    let mut file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let len = file.metadata().map_err(|e| e.to_string())?.len();
    let mut h = [0u8; EHDR_LEN];
    if len < EHDR_LEN as u64 {
        return Err(format!(
            "{len} bytes, shorter than an ELF header ({EHDR_LEN})"
        ));
    }
    file.read_exact(&mut h).map_err(|e| e.to_string())?;
    if &h[..4] != b"\x7fELF" {
        return Err("not an ELF file (bad magic number)".into());
    }
    if h[4] != 2 || h[5] != 1 {
        return Err("not a 64-bit little-endian ELF file".into());
    }
    let e_type = u16_at(&h, 16);
    if e_type != ET_DYN {
        return Err(format!("ELF type {e_type}, not a shared object ({ET_DYN})"));
    }
    let machine = u16_at(&h, 18);
    if let Some((want, name)) = expected_machine() {
        if machine != want {
            return Err(format!(
                "built for ELF machine {machine}, this process is {name} ({want})"
            ));
        }
    }
    let phoff = u64_at(&h, 32);
    let shoff = u64_at(&h, 40);
    let phentsize = u64::from(u16_at(&h, 54));
    let phnum = u64::from(u16_at(&h, 56));
    let shentsize = u64::from(u16_at(&h, 58));
    let shnum = u64::from(u16_at(&h, 60));
    let inside = |what: &str, off: u64, size: u64| -> Result<(), String> {
        match off.checked_add(size) {
            Some(end) if end <= len => Ok(()),
            _ => Err(format!(
                "truncated: the {what} ends at byte {}, the file has {len}",
                off.saturating_add(size)
            )),
        }
    };
    if phentsize != PHDR_LEN || phnum == 0 {
        return Err("no valid program header table".into());
    }
    inside("program header table", phoff, phnum * PHDR_LEN)?;
    if shoff != 0 {
        if shentsize != SHDR_LEN {
            return Err("invalid section header entry size".into());
        }
        inside("section header table", shoff, shnum * SHDR_LEN)?;
    }
    let mut table = vec![0u8; (phnum * PHDR_LEN) as usize];
    std::io::Seek::seek(&mut file, std::io::SeekFrom::Start(phoff)).map_err(|e| e.to_string())?;
    file.read_exact(&mut table).map_err(|e| e.to_string())?;
    for ph in table.chunks_exact(PHDR_LEN as usize) {
        let p_type = u32_at(ph, 0);
        if p_type == PT_LOAD || p_type == PT_DYNAMIC {
            let what = if p_type == PT_LOAD {
                "loadable segment"
            } else {
                "dynamic section"
            };
            inside(what, u64_at(ph, 8), u64_at(ph, 32))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("fmi_import-elf-{tag}-{}", std::process::id()))
    }

    /// Any shared library of this system: libc is always there.
    fn some_shared_object() -> Option<std::path::PathBuf> {
        let maps = std::fs::read_to_string("/proc/self/maps").ok()?;
        maps.lines()
            .filter_map(|l| l.split_whitespace().nth(5))
            .find(|p| p.contains("libc.so") || p.contains("libc-"))
            .map(Into::into)
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_complete_library_passes_and_a_truncated_copy_is_refused() {
        let lib = some_shared_object().expect("libc is mapped into every Linux process");
        check_shared_object(&lib).unwrap();
        let bytes = std::fs::read(&lib).unwrap();
        let cut = scratch("cut");
        std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
        let err = check_shared_object(&cut).unwrap_err();
        assert!(err.contains("truncated"), "{err}");
        std::fs::write(&cut, &bytes[..40]).unwrap();
        assert!(check_shared_object(&cut).unwrap_err().contains("shorter"));
        std::fs::write(&cut, b"#!/bin/sh\necho not a library\n".repeat(4)).unwrap();
        assert!(check_shared_object(&cut).unwrap_err().contains("magic"));
        let _ = std::fs::remove_file(&cut);
    }
}
