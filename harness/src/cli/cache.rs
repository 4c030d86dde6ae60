//! `harness cache clean`: trims the unpack cache of FMUs and SSP systems.

use std::time::Duration;

use fmi_import::archive::{cache_root, clean_cache, CachePolicy};

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub action: Action,
}

#[derive(clap::Subcommand)]
pub enum Action {
    /// Remove unpacked archives unused for `--max-age-days`, then the least
    /// recently used beyond `--max-size-mb`, and abandoned temporary folders.
    Clean {
        /// Entries not used for this many days are removed.
        #[arg(long, default_value_t = 30.0)]
        max_age_days: f64,
        /// The cache is trimmed to at most this many megabytes (10^6 bytes).
        #[arg(long, default_value_t = 10_000.0)]
        max_size_mb: f64,
    },
}

pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let Action::Clean {
        max_age_days,
        max_size_mb,
    } = args.action;
    for (name, v) in [
        ("--max-age-days", max_age_days),
        ("--max-size-mb", max_size_mb),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(format!("{name} {v}: must be a finite number >= 0").into());
        }
    }
    let root = cache_root();
    let policy = CachePolicy {
        max_age: Some(Duration::from_secs_f64(max_age_days * 86_400.0)),
        max_bytes: Some((max_size_mb * 1e6) as u64),
    };
    let report = clean_cache(&root, &policy)?;
    println!(
        "{}: removed {} unpacked archive(s), freed {:.1} MB; kept {} ({:.1} MB)",
        root.display(),
        report.removed.len(),
        report.freed_bytes as f64 / 1e6,
        report.kept,
        report.kept_bytes as f64 / 1e6
    );
    Ok(())
}
