//! `harness cache clean` on a scratch cache.

use std::fs::File;
use std::process::Command;
use std::time::{Duration, SystemTime};

#[test]
fn cache_clean_removes_old_and_least_recently_used_entries() {
    let cache = std::env::temp_dir().join(format!("harness-cli-cache-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&cache);
    for (name, bytes, days) in [("old-1", 10, 40), ("mid-2", 3_000_000, 2), ("new-3", 10, 0)] {
        let d = cache.join(name);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("modelDescription.xml"), vec![b' '; bytes]).unwrap();
        let t = SystemTime::now() - Duration::from_secs(days * 86_400 + 60);
        File::open(&d).unwrap().set_modified(t).unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_harness"))
        .args([
            "cache",
            "clean",
            "--max-age-days",
            "30",
            "--max-size-mb",
            "1",
        ])
        .env("FMI_IMPORT_CACHE", &cache)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("removed 2 unpacked archive(s)"), "{stdout}");
    assert!(!cache.join("old-1").exists() && !cache.join("mid-2").exists());
    assert!(cache.join("new-3").is_dir());
    let bad = Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(["cache", "clean", "--max-size-mb=-1"])
        .env("FMI_IMPORT_CACHE", &cache)
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--max-size-mb"));
    std::fs::remove_dir_all(&cache).unwrap();
}
