//! Identify every experiment of `shared/data/robot-logs/drive/` (or the
//! folder in `IDENTIFY_BENCH_DATA`) and print the wall times: reading,
//! preparation + fit + validation, and the whole. Target: under 20 s wall
//! on 2 cores.

use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let root = std::env::var_os("IDENTIFY_BENCH_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/robot-logs/drive")
        });
    let root = if root.is_dir() {
        root
    } else {
        PathBuf::from("/work/shared/data/robot-logs/drive")
    };
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("controller.toml").is_file())
        .collect();
    dirs.sort();
    let t0 = Instant::now();
    let logs: Vec<_> = dirs
        .iter()
        .map(|d| identify::read_log(d, None).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    let t_read = t0.elapsed();
    let t1 = Instant::now();
    let id =
        identify::identify(&logs, &identify::Options::default()).unwrap_or_else(|e| panic!("{e}"));
    let t_fit = t1.elapsed();
    let total = t0.elapsed();
    let ticks: usize = id.logs.iter().map(|l| l.ticks).sum();
    println!(
        "identify_all: {} experiments, {} ticks ({})",
        logs.len(),
        ticks,
        root.display()
    );
    println!("  read        {:8.3} s", t_read.as_secs_f64());
    println!("  identify    {:8.3} s  (prepare, fit, bootstrap, per-experiment/day fits, holdout, 3 x replay)", t_fit.as_secs_f64());
    println!(
        "  total wall  {:8.3} s  (target < 20 s on 2 cores)",
        total.as_secs_f64()
    );
    for a in &id.actuators {
        let v = |e: &identify::Estimate| match (e.value, e.low, e.high) {
            (Some(v), Some(l), Some(h)) => format!("{v:.2} [{l:.2},{h:.2}]"),
            (_, Some(l), Some(h)) => format!("n.i. [{l:.2},{h:.2}]"),
            _ => "n.i.".into(),
        };
        println!(
            "  {}: Fc {} b {} Fs {} m {} F0 {}",
            a.name,
            v(&a.coulomb_n),
            v(&a.viscous_n_s_per_m),
            v(&a.breakaway_n),
            v(&a.reflected_mass_kg),
            v(&a.offset_n)
        );
    }
    println!("  replay rms identified {:?}", id.replay_rms.identified);
    println!("  replay rms defaults   {:?}", id.replay_rms.defaults);
    println!("  replay rms no Coulomb {:?}", id.replay_rms.no_coulomb);
    println!(
        "  holdout force rms     {:?} (defaults {:?})",
        id.holdout.identified_rms_n, id.holdout.defaults_rms_n
    );
}
