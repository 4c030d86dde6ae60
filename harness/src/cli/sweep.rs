//! `harness sweep SPEC.toml [--out DIR] [--jobs N] [--shard I/N] [--resume]`,
//! `harness sweep merge SHARD.csv... --out FILE --spec SPEC.toml [--partial]`,
//! `harness sweep status DIR --spec SPEC.toml [--missing-shards N]` and
//! `harness sweep stage SPEC.toml --to DIR`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use harness::sweep::{self, shards, Shard, SweepSpec};

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The sweep description (TOML; see harness/README.md).
    pub spec: Option<PathBuf>,
    /// Output directory (default: results/sweep-NAME).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Parallel runs (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only slice I of N (0 <= I < N; runs with index % N == I), for job arrays.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Keep what an earlier, interrupted attempt wrote: a complete rows file
    /// of this spec is left as it is, and the finished runs of its journal
    /// (`.partial`) are not run again.
    #[arg(long)]
    pub resume: bool,
    /// SSP parameter set (.ssv) applied to every run (component --parameters-component) before the spec's `set`.
    #[arg(long, value_name = "FILE.ssv")]
    pub parameters: Option<PathBuf>,
    /// The component the --parameters file is for.
    #[arg(long, default_value = "robot")]
    pub parameters_component: String,
}

#[derive(clap::Subcommand)]
pub enum SweepCommand {
    /// Join shard CSVs into one, sorted by run; refuses duplicated, foreign or (unless --partial) missing runs.
    Merge {
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The merged CSV.
        #[arg(long)]
        out: PathBuf,
        /// The sweep's spec: every row is checked against it, every run must be present, the map is drawn beside --out.
        #[arg(long)]
        spec: Option<PathBuf>,
        /// Merge the runs that are there (the missing ones are named; the map has gaps).
        #[arg(long)]
        partial: bool,
    },
    /// Which runs of the spec the shard files in DIR hold: present, missing, duplicated; exits non-zero unless complete.
    Status {
        /// The folder of `shard-I-of-N.csv` files.
        dir: PathBuf,
        #[arg(long)]
        spec: PathBuf,
        /// Print only the shards of an N-way split that hold missing runs (comma-separated, for `sbatch --array`).
        #[arg(long, value_name = "N")]
        missing_shards: Option<usize>,
    },
    /// Copy the spec and its system (.ssp) once to a shared folder for a job array; prints the staged spec.
    Stage {
        spec: PathBuf,
        #[arg(long)]
        to: PathBuf,
    },
}

pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    match args.command {
        Some(SweepCommand::Merge {
            shards,
            out,
            spec,
            partial,
        }) => merge(&shards, &out, spec.as_deref(), partial),
        Some(SweepCommand::Status {
            dir,
            spec,
            missing_shards,
        }) => status(&dir, &spec, missing_shards),
        Some(SweepCommand::Stage { spec, to }) => {
            let staged = sweep::stage::stage(&spec, &to)?;
            println!("{}", staged.display());
            Ok(())
        }
        None => run_sweep(args),
    }
}

fn merge(
    paths: &[PathBuf],
    out: &Path,
    spec: Option<&Path>,
    partial: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let spec = spec.map(SweepSpec::load).transpose()?;
    let merged = shards::merge(paths, spec.as_ref(), partial)?;
    shards::write_atomic(out, &merged.text)?;
    println!(
        "merged {} rows from {} files into {}",
        merged.rows,
        paths.len(),
        out.display()
    );
    if !merged.missing.is_empty() {
        eprintln!(
            "harness: partial merge: {} of {} runs missing: {}",
            merged.missing.len(),
            merged.rows + merged.missing.len(),
            shards::describe_runs(&merged.missing, 20)
        );
    }
    if let Some(spec) = spec {
        let rows = sweep::read_rows(&spec, out)?;
        summarise(&spec, &rows);
        let map = out.with_extension("png");
        if spec.map.is_some() {
            sweep::map::draw_map(&spec, &rows, &map)?;
            println!("map: {}", map.display());
        }
    }
    Ok(())
}

fn status(
    dir: &Path,
    spec_path: &Path,
    missing_shards: Option<usize>,
) -> Result<(), Box<dyn std::error::Error>> {
    let spec = SweepSpec::load(spec_path)?;
    let st = shards::status(&spec, dir)?;
    if let Some(n) = missing_shards {
        if n == 0 {
            return Err("--missing-shards: N must be at least 1".into());
        }
        let list: Vec<String> = st.missing_shards(n).iter().map(|s| s.to_string()).collect();
        println!("{}", list.join(","));
        return Ok(());
    }
    println!(
        "sweep {}: {} runs; {} shard files in {}",
        spec.name,
        st.runs,
        st.files.len(),
        dir.display()
    );
    for (p, n) in &st.files {
        println!("  {} ({n} rows)", p.display());
    }
    println!("present: {} of {}", st.present.len(), st.runs);
    if st.missing.is_empty() {
        println!("missing: none");
    } else {
        println!(
            "missing: {} (runs {})",
            st.missing.len(),
            shards::describe_runs(&st.missing, 20)
        );
        let mut counts: Vec<usize> = st
            .files
            .iter()
            .chain(&st.journals)
            .filter_map(|(p, _)| {
                let name = p.file_name()?.to_str()?;
                shards::shard_of_file_name(
                    name.strip_suffix(shards::JOURNAL_SUFFIX).unwrap_or(name),
                )
            })
            .map(|s| s.count)
            .collect();
        counts.dedup();
        if let [n] = counts[..] {
            let list: Vec<String> = st.missing_shards(n).iter().map(|s| s.to_string()).collect();
            println!("missing shards (of {n}): {}", list.join(","));
        }
    }
    let dups = st.duplicated();
    if dups.is_empty() {
        println!("duplicated: none");
    } else {
        println!("duplicated: {}", dups.len());
        for (i, files) in dups.iter().take(20) {
            let f: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
            println!("  run {i}: {}", f.join(", "));
        }
    }
    for (p, why) in &st.rejected {
        println!("rejected: {why}");
        let _ = p;
    }
    for (p, n) in &st.journals {
        println!(
            "running or interrupted (not counted): {} ({n} finished runs)",
            p.display()
        );
    }
    if st.complete() {
        Ok(())
    } else {
        Err(format!(
            "sweep {} in {} is not complete ({} missing, {} duplicated, {} rejected files)",
            spec.name,
            dir.display(),
            st.missing.len(),
            dups.len(),
            st.rejected.len()
        )
        .into())
    }
}

fn run_sweep(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let path = args
        .spec
        .ok_or("give a sweep spec (SPEC.toml), or `merge`, `status` or `stage`")?;
    let mut spec = SweepSpec::load(&path)?;
    if let Some(p) = &args.parameters {
        let mut set: Vec<(String, String)> =
            ::cosim::ssp::parameter_assignments(p, &args.parameters_component)?
                .into_iter()
                .filter_map(|a| {
                    a.split_once('=')
                        .map(|(k, v)| (k.to_string(), v.to_string()))
                })
                .collect();
        set.append(&mut spec.set);
        spec.set = set;
    }
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from(format!("results/sweep-{}", spec.name)));
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let name = shards::rows_file_name(args.shard);
    let rows_path = out.join(&name);
    let wanted = sweep::shard_runs(&spec, args.shard);

    if args.resume && rows_path.exists() {
        let rows = shards::read_rows_file(&spec, &rows_path)?;
        let have: Vec<usize> = rows.iter().map(|r| r.index).collect();
        if have == wanted {
            println!(
                "{}: complete ({} runs), nothing to run",
                rows_path.display(),
                rows.len()
            );
            return Ok(());
        }
        return Err(format!(
            "{}: holds {} rows, not the {} runs of this shard; remove it to run the shard again",
            rows_path.display(),
            rows.len(),
            wanted.len()
        )
        .into());
    }
    let in_shard = |i: usize| args.shard.is_none_or(|s| i % s.count == s.part);
    let (journal, reused) = shards::Journal::open(&spec, &rows_path, args.resume, &in_shard)?;
    let todo: Vec<usize> = wanted
        .iter()
        .copied()
        .filter(|i| reused.binary_search_by_key(i, |r| r.index).is_err())
        .collect();
    eprintln!(
        "harness: sweep {}: {} of {} runs on {jobs} threads{}",
        spec.name,
        todo.len(),
        spec.runs(),
        if reused.is_empty() {
            String::new()
        } else {
            format!(
                " ({} already in {})",
                reused.len(),
                shards::journal_path(&rows_path).display()
            )
        }
    );
    let tty = std::io::stderr().is_terminal();
    let started = std::time::Instant::now();
    let journal = Mutex::new((journal, None::<sweep::SweepError>));
    let results = sweep::run_runs(
        &spec,
        &todo,
        jobs,
        &|row| {
            let mut j = journal.lock().unwrap_or_else(|e| e.into_inner());
            if j.1.is_none() {
                if let Err(e) = j.0.push(row) {
                    j.1 = Some(e);
                }
            }
        },
        &|done, n| {
            if tty {
                eprint!("\r  {done}/{n} runs");
            }
        },
    );
    if tty {
        eprintln!();
    }
    let wall = started.elapsed().as_secs_f64();
    let (journal, journal_error) = journal.into_inner().unwrap_or_else(|e| e.into_inner());
    let mut computed = Vec::with_capacity(results.len());
    for r in results {
        // The finished runs stay in the journal for `--resume`.
        computed.push(r?);
    }
    if let Some(e) = journal_error {
        eprintln!("harness: warning: the journal could not be written: {e}");
    }
    let mut rows = reused;
    rows.extend(computed.iter().cloned());
    rows.sort_by_key(|r| r.index);
    sweep::write_rows(&spec, &rows, &rows_path)?;
    journal.remove()?;
    // Wall times vary between machines and runs: kept out of the rows.
    let mut timing = String::from("run,wall_time_s\n");
    for r in &computed {
        timing.push_str(&format!("{},{:.4}\n", r.index, r.wall_s));
    }
    let timing_path = out.join(format!("timing-{name}"));
    shards::write_atomic(&timing_path, &timing)?;
    let n = computed.len().max(1) as f64;
    let per_run: f64 = computed.iter().map(|r| r.wall_s).sum::<f64>() / n;
    println!("{} runs in {wall:.1} s wall ({jobs} threads): {per_run:.3} s per run on one thread, {:.3} s per run overall", computed.len(), wall / n);
    summarise(&spec, &rows);
    println!("rows: {}", rows_path.display());
    if args.shard.is_none() && spec.map.is_some() {
        let map = out.join("map.png");
        sweep::map::draw_map(&spec, &rows, &map)?;
        println!("map: {}", map.display());
    }
    Ok(())
}

fn summarise(spec: &SweepSpec, rows: &[sweep::Row]) {
    for axis in spec.grid.iter().map(|g| &g.name) {
        println!("loss-of-control rate by {axis}:");
        for (v, x, lost, n) in sweep::rates_by(spec, rows, axis) {
            println!(
                "  {:<20} {axis} = {x:<8.4} {lost:>3}/{n:<3} ({:.0} %)",
                v.label(),
                100.0 * lost as f64 / n as f64
            );
        }
    }
}
