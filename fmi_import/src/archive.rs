//! Unpacking `.fmu` archives once into a cache directory keyed by content.
//!
//! The key is a 64-bit FNV-1a hash of the archive bytes plus its length: a
//! cache key, not a security measure. Extraction goes to a private temporary
//! directory that is renamed into place, so concurrent processes opening the
//! same FMU never see a half-written tree; the temporary directory is removed
//! on every error path.
//!
//! An archive is untrusted input: entries are streamed to disk (never held
//! whole in memory), and the unpacked size and the number of entries are
//! capped by [`ArchiveLimits`], so a zip bomb is refused by name before it
//! fills the disk. The cache itself is bounded by [`clean_cache`].

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use crate::error::{Error, Result};

/// Caps on what one archive may unpack to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArchiveLimits {
    /// Total bytes of all entries once unpacked.
    pub max_unpacked_bytes: u64,
    /// Number of entries (files and directories).
    pub max_entries: usize,
}

impl ArchiveLimits {
    /// 1 GiB and 100 000 entries: well above any FMU or SSP seen in practice
    /// (the largest tool-exported FMUs with embedded tables are a few hundred
    /// MB), far below what fills a disk.
    pub const DEFAULT: ArchiveLimits = ArchiveLimits {
        max_unpacked_bytes: 1 << 30,
        max_entries: 100_000,
    };

    /// [`ArchiveLimits::DEFAULT`], with `FMI_IMPORT_MAX_UNPACKED_BYTES` and
    /// `FMI_IMPORT_MAX_ENTRIES` overriding each cap where set to a number.
    pub fn from_env() -> ArchiveLimits {
        let read = |name: &str| std::env::var(name).ok().and_then(|s| s.trim().parse().ok());
        let d = ArchiveLimits::DEFAULT;
        ArchiveLimits {
            max_unpacked_bytes: read("FMI_IMPORT_MAX_UNPACKED_BYTES")
                .unwrap_or(d.max_unpacked_bytes),
            max_entries: read("FMI_IMPORT_MAX_ENTRIES")
                .map(|n: u64| n as usize)
                .unwrap_or(d.max_entries),
        }
    }
}

impl Default for ArchiveLimits {
    fn default() -> Self {
        ArchiveLimits::DEFAULT
    }
}

/// The directory unpacked FMUs are cached in: `$FMI_IMPORT_CACHE`, else
/// `$XDG_CACHE_HOME/fmi_import`, else `$HOME/.cache/fmi_import`, else the
/// system temporary directory.
pub fn cache_root() -> PathBuf {
    if let Some(dir) = std::env::var_os("FMI_IMPORT_CACHE") {
        return PathBuf::from(dir);
    }
    if let Some(dir) = std::env::var_os("XDG_CACHE_HOME") {
        return PathBuf::from(dir).join("fmi_import");
    }
    if let Some(home) = std::env::var_os("HOME") {
        return PathBuf::from(home).join(".cache").join("fmi_import");
    }
    std::env::temp_dir().join("fmi_import")
}

/// FNV-1a 64 and the length of a file, read in chunks.
fn content_key(path: &Path) -> std::io::Result<(u64, u64)> {
    let mut file = BufReader::with_capacity(1 << 16, File::open(path)?);
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut len = 0u64;
    let mut buf = [0u8; 1 << 16];
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            return Ok((h, len));
        }
        for &b in &buf[..n] {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        len += n as u64;
    }
}

/// Unpacks `fmu` (unless already cached) and returns the unpacked directory.
pub fn unpack(fmu: &Path, cache: &Path) -> Result<PathBuf> {
    unpack_archive(fmu, cache, "modelDescription.xml")
}

/// Unpacks any zip archive (an `.fmu`, an `.ssp`) that must hold `marker` at
/// its root, unless already cached; returns the unpacked directory. The caps
/// are [`ArchiveLimits::from_env`].
pub fn unpack_archive(fmu: &Path, cache: &Path, marker: &str) -> Result<PathBuf> {
    unpack_archive_with(fmu, cache, marker, &ArchiveLimits::from_env())
}

/// [`unpack_archive`] with explicit caps.
pub fn unpack_archive_with(
    fmu: &Path,
    cache: &Path,
    marker: &str,
    limits: &ArchiveLimits,
) -> Result<PathBuf> {
    let (hash, len) = content_key(fmu).map_err(|source| Error::Io {
        path: fmu.to_path_buf(),
        source,
    })?;
    let stem = fmu.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
    let key = format!("{stem}-{hash:016x}-{len}");
    let target = cache.join(&key);
    if target.join(marker).is_file() {
        touch(&target);
        return Ok(target);
    }
    std::fs::create_dir_all(cache).map_err(|source| Error::Io {
        path: cache.to_path_buf(),
        source,
    })?;
    // Unique per call, not just per process: threads of one process (a test
    // binary, a parallel sweep) unpack the same archive at the same time, and
    // a shared temporary directory would let one rename another's half copy.
    static UNPACKS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = UNPACKS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = TempDir(cache.join(format!(".{key}.{}.{n}{TMP_SUFFIX}", std::process::id())));
    let _ = std::fs::remove_dir_all(&tmp.0);
    extract(fmu, &tmp.0, marker, limits)?;
    match std::fs::rename(&tmp.0, &target) {
        Ok(()) => {
            tmp.keep();
            Ok(target)
        }
        // Another process won the race: its copy is identical (the guard removes ours).
        Err(_) if target.join(marker).is_file() => Ok(target),
        Err(source) => Err(Error::Io {
            path: target,
            source,
        }),
    }
}

const TMP_SUFFIX: &str = ".tmp";

/// A temporary extraction directory, removed when dropped unless kept.
struct TempDir(PathBuf);

impl TempDir {
    fn keep(self) {
        std::mem::forget(self);
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Marks a cache entry as used now, so [`clean_cache`] removes the least
/// recently used first.
fn touch(dir: &Path) {
    if let Ok(f) = File::open(dir) {
        let _ = f.set_modified(SystemTime::now());
    }
}

fn extract(fmu: &Path, dest: &Path, marker: &str, limits: &ArchiveLimits) -> Result<()> {
    let bad = |message: String| Error::Archive {
        path: fmu.to_path_buf(),
        message,
    };
    let file = File::open(fmu).map_err(|source| Error::Io {
        path: fmu.to_path_buf(),
        source,
    })?;
    let mut zip = zip::ZipArchive::new(BufReader::new(file)).map_err(|e| bad(e.to_string()))?;
    if zip.len() > limits.max_entries {
        return Err(Error::ArchiveTooManyEntries {
            path: fmu.to_path_buf(),
            entries: zip.len(),
            limit: limits.max_entries,
        });
    }
    let too_large = || Error::ArchiveTooLarge {
        path: fmu.to_path_buf(),
        limit: limits.max_unpacked_bytes,
    };
    std::fs::create_dir_all(dest).map_err(|source| Error::Io {
        path: dest.to_path_buf(),
        source,
    })?;
    let mut written: u64 = 0;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| bad(e.to_string()))?;
        // enclosed_name refuses absolute paths and `..` (zip-slip).
        let Some(rel) = entry.enclosed_name() else {
            return Err(bad(format!(
                "entry \"{}\" has an unsafe path",
                entry.name()
            )));
        };
        let out = dest.join(rel);
        let io = |source| Error::Io {
            path: out.clone(),
            source,
        };
        if entry.is_dir() {
            std::fs::create_dir_all(&out).map_err(io)?;
            continue;
        }
        let remaining = limits.max_unpacked_bytes - written;
        // The declared size is checked first (cheap), the bytes actually
        // inflated second: a crafted header may understate the size.
        if entry.size() > remaining {
            return Err(too_large());
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(|source| Error::Io {
                path: parent.to_path_buf(),
                source,
            })?;
        }
        // Symlink entries are written as plain files holding the link text:
        // nothing outside `dest` is ever reachable through them.
        let mut sink = BufWriter::new(File::create(&out).map_err(io)?);
        let name = entry.name().to_string();
        let copied = std::io::copy(&mut (&mut entry).take(remaining + 1), &mut sink)
            .map_err(|e| bad(format!("entry \"{name}\": {e}")))?;
        if copied > remaining {
            return Err(too_large());
        }
        sink.flush().map_err(io)?;
        written += copied;
        #[cfg(unix)]
        if let Some(mode) = entry.unix_mode() {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(
                &out,
                std::fs::Permissions::from_mode(mode & 0o777 | 0o600),
            );
        }
    }
    if !dest.join(marker).is_file() {
        return Err(bad(format!("no {marker} at the archive's root")));
    }
    Ok(())
}

/// How far [`clean_cache`] trims the cache.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CachePolicy {
    /// Entries not used for longer than this are removed.
    pub max_age: Option<Duration>,
    /// After that, the least recently used entries are removed until the
    /// cache holds at most this many bytes.
    pub max_bytes: Option<u64>,
}

impl CachePolicy {
    /// 30 days unused, 10 GiB in all.
    pub const DEFAULT: CachePolicy = CachePolicy {
        max_age: Some(Duration::from_secs(30 * 24 * 3600)),
        max_bytes: Some(10 << 30),
    };
}

/// What [`clean_cache`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CleanReport {
    /// Unpacked archives removed.
    pub removed: Vec<PathBuf>,
    /// Bytes freed (unpacked archives and abandoned temporary directories).
    pub freed_bytes: u64,
    /// Unpacked archives kept.
    pub kept: usize,
    /// Bytes the kept entries hold.
    pub kept_bytes: u64,
}

/// A temporary extraction directory older than this is abandoned (its process
/// died mid-extraction): an extraction that takes longer has hit the caps long before.
const ABANDONED_AFTER: Duration = Duration::from_secs(3600);

/// Trims the unpack cache at `root` to `policy`: abandoned temporary
/// directories first, then entries unused for longer than `max_age`, then the
/// least recently used until at most `max_bytes` remain. Only the cache's own
/// entries (directories) are touched; a missing cache is empty.
///
/// An entry in use by a running process may be removed: its loaded binary
/// stays mapped, but resources it reads later are gone, so run this while no
/// simulation uses the cache, or with a `max_age` longer than any run.
pub fn clean_cache(root: &Path, policy: &CachePolicy) -> Result<CleanReport> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    let mut report = CleanReport::default();
    let listing = match std::fs::read_dir(root) {
        Ok(l) => l,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(report),
        Err(e) => return Err(io(root)(e)),
    };
    let now = SystemTime::now();
    let mut entries = Vec::new();
    for item in listing {
        let item = item.map_err(io(root))?;
        let path = item.path();
        let meta = item.metadata().map_err(io(&path))?;
        if !meta.is_dir() {
            continue;
        }
        let age = meta
            .modified()
            .ok()
            .and_then(|m| now.duration_since(m).ok())
            .unwrap_or_default();
        let name = item.file_name().to_string_lossy().into_owned();
        let bytes = dir_size(&path);
        if name.starts_with('.') && name.ends_with(TMP_SUFFIX) {
            if age > ABANDONED_AFTER {
                std::fs::remove_dir_all(&path).map_err(io(&path))?;
                report.freed_bytes += bytes;
            }
            continue;
        }
        entries.push((age, bytes, path));
    }
    // Oldest (least recently used) first.
    entries.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut total: u64 = entries.iter().map(|e| e.1).sum();
    for (age, bytes, path) in entries {
        let expired = policy.max_age.is_some_and(|max| age > max);
        let over = policy.max_bytes.is_some_and(|max| total > max);
        if expired || over {
            std::fs::remove_dir_all(&path).map_err(io(&path))?;
            total -= bytes;
            report.freed_bytes += bytes;
            report.removed.push(path);
        } else {
            report.kept += 1;
            report.kept_bytes += bytes;
        }
    }
    Ok(report)
}

/// Bytes of the regular files under `dir` (symlinks not followed).
fn dir_size(dir: &Path) -> u64 {
    let mut total = 0;
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(listing) = std::fs::read_dir(&d) else {
            continue;
        };
        for item in listing.flatten() {
            let Ok(meta) = item.metadata() else { continue };
            if meta.is_dir() {
                stack.push(item.path());
            } else if meta.is_file() {
                total += meta.len();
            }
        }
    }
    total
}

/// `path` as a `file:` URI (RFC 8089), percent-encoding what is not unreserved.
pub fn file_uri(path: &Path) -> String {
    let s = path.to_string_lossy();
    let mut out = String::from("file://");
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;
    use zip::write::SimpleFileOptions;

    #[test]
    fn uri_encodes_spaces() {
        assert_eq!(
            file_uri(Path::new("/a b/resources")),
            "file:///a%20b/resources"
        );
    }

    fn scratch(tag: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("fmi_import-archive-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A zip with `modelDescription.xml` and `files` (name, size in bytes of zeros).
    fn archive(dir: &Path, files: &[(&str, usize)]) -> PathBuf {
        let path = dir.join("a.fmu");
        let mut zip = zip::ZipWriter::new(File::create(&path).unwrap());
        let opts =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", opts).unwrap();
        zip.write_all(b"<fmiModelDescription/>").unwrap();
        let zeros = vec![0u8; 1 << 20];
        for (name, size) in files {
            zip.start_file(*name, opts).unwrap();
            let mut left = *size;
            while left > 0 {
                let n = left.min(zeros.len());
                zip.write_all(&zeros[..n]).unwrap();
                left -= n;
            }
        }
        zip.finish().unwrap();
        path
    }

    fn cache_is_empty(cache: &Path) -> bool {
        std::fs::read_dir(cache).map_or(true, |mut d| d.next().is_none())
    }

    #[test]
    fn an_archive_over_the_size_cap_is_refused_and_leaves_nothing() {
        let dir = scratch("bomb");
        // 64 MiB of zeros deflate to ~64 kB: a small zip bomb.
        let fmu = archive(&dir, &[("resources/zeros.bin", 64 << 20)]);
        assert!(std::fs::metadata(&fmu).unwrap().len() < 1 << 20);
        let cache = dir.join("cache");
        let limits = ArchiveLimits {
            max_unpacked_bytes: 16 << 20,
            max_entries: 10,
        };
        let err = unpack_archive_with(&fmu, &cache, "modelDescription.xml", &limits).unwrap_err();
        assert!(
            matches!(err, Error::ArchiveTooLarge { limit, .. } if limit == 16 << 20),
            "{err}"
        );
        assert!(err.to_string().contains("a.fmu"), "{err}");
        assert!(cache_is_empty(&cache), "temporary directory left behind");
        // Under a cap that fits, the same archive unpacks.
        let big = ArchiveLimits {
            max_unpacked_bytes: 65 << 20,
            max_entries: 10,
        };
        let out = unpack_archive_with(&fmu, &cache, "modelDescription.xml", &big).unwrap();
        assert_eq!(
            std::fs::metadata(out.join("resources/zeros.bin"))
                .unwrap()
                .len(),
            64 << 20
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn too_many_entries_are_refused_by_name() {
        let dir = scratch("entries");
        let names: Vec<String> = (0..20).map(|i| format!("resources/f{i}")).collect();
        let files: Vec<(&str, usize)> = names.iter().map(|n| (n.as_str(), 1)).collect();
        let fmu = archive(&dir, &files);
        let cache = dir.join("cache");
        let limits = ArchiveLimits {
            max_unpacked_bytes: 1 << 20,
            max_entries: 10,
        };
        let err = unpack_archive_with(&fmu, &cache, "modelDescription.xml", &limits).unwrap_err();
        assert!(
            matches!(
                err,
                Error::ArchiveTooManyEntries {
                    entries: 21,
                    limit: 10,
                    ..
                }
            ),
            "{err}"
        );
        assert!(cache_is_empty(&cache));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_failed_extraction_removes_its_temporary_directory() {
        let dir = scratch("nomarker");
        let fmu = archive(&dir, &[("resources/x", 10)]);
        let cache = dir.join("cache");
        let err = unpack_archive_with(&fmu, &cache, "SystemStructure.ssd", &ArchiveLimits::DEFAULT)
            .unwrap_err();
        assert!(err.to_string().contains("SystemStructure.ssd"), "{err}");
        assert!(cache_is_empty(&cache));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn clean_cache_removes_expired_then_least_recently_used() {
        let dir = scratch("clean");
        let cache = dir.join("cache");
        let mk = |name: &str, bytes: usize, age_s: u64| {
            let d = cache.join(name);
            std::fs::create_dir_all(&d).unwrap();
            std::fs::write(d.join("f"), vec![1u8; bytes]).unwrap();
            let t = SystemTime::now() - Duration::from_secs(age_s);
            File::open(&d).unwrap().set_modified(t).unwrap();
        };
        mk("old", 100, 100 * 24 * 3600);
        mk("lru", 1000, 3600);
        mk("recent", 1000, 10);
        mk(".abandoned.1.0.tmp", 50, 2 * 3600);
        mk(".running.1.1.tmp", 50, 10);
        let report = clean_cache(
            &cache,
            &CachePolicy {
                max_age: Some(Duration::from_secs(30 * 24 * 3600)),
                max_bytes: Some(1500),
            },
        )
        .unwrap();
        let removed: Vec<_> = report
            .removed
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(removed, ["old", "lru"]);
        assert_eq!(report.freed_bytes, 100 + 1000 + 50);
        assert_eq!((report.kept, report.kept_bytes), (1, 1000));
        assert!(cache.join("recent").is_dir());
        assert!(!cache.join(".abandoned.1.0.tmp").exists());
        assert!(cache.join(".running.1.1.tmp").exists());
        // A missing cache is empty, not an error.
        assert_eq!(
            clean_cache(&dir.join("none"), &CachePolicy::DEFAULT).unwrap(),
            CleanReport::default()
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
