//! `harness experiment knee-rotation`: the paper's experiment, the
//! conventional and the complemented controller on the same patient, with
//! CSVs, report.json, report.md and Figures 9-13 in one directory.

use std::path::{Path, PathBuf};
use std::process::Command;

use harness::experiment::{self, cosim, Engine, Variant, VariantRun};

#[derive(clap::Args)]
pub struct Args {
    /// The experiment (only `knee-rotation`).
    pub name: String,
    /// Output directory.
    #[arg(long, default_value = "results/knee-rotation")]
    pub out: PathBuf,
    /// Simulated time per run in s (default: the system's 60 s).
    #[arg(long)]
    pub stop_time: Option<f64>,
    /// Parameter for both runs: comp.var=value (controller.*, robot.*, leg.*). Repeatable.
    #[arg(long = "set", value_name = "COMP.VAR=VALUE")]
    pub sets: Vec<String>,
    /// SSP parameter set (.ssv, e.g. `harness identify`'s identified.ssv) for both runs, applied to
    /// component --parameters-component before the --set values; the report names it.
    #[arg(long, value_name = "FILE.ssv")]
    pub parameters: Option<PathBuf>,
    /// The component the --parameters file is for.
    #[arg(long, default_value = "robot")]
    pub parameters_component: String,
    /// auto: the SSP co-simulation (built with `cargo xtask dist` if missing), else the same system
    /// with the FMUs' models in process; cosim: only the FMUs; in-process: only the models in process.
    #[arg(long, default_value = "auto")]
    pub engine: String,
    /// The SSP system to run.
    #[arg(long, default_value = "dist/systems/knee_rotation.ssp")]
    pub system: PathBuf,
    /// Controllers to run: conventional, complemented (published), and the options complemented_gate_c
    /// (ext_pin also gated on min Omega_c), complemented_slow_vd (v_d = 4 mm/s) and
    /// complemented_anti_chatter (the anti-chatter hysteresis, v_d = 10 mm/s).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "conventional,complemented,complemented_gate_c,complemented_slow_vd,complemented_anti_chatter"
    )]
    pub variants: Vec<String>,
    /// Do not try `cargo xtask dist` when the SSP is missing.
    #[arg(long)]
    pub no_build: bool,
}

fn variant(name: &str) -> Result<Variant, String> {
    Variant::from_label(name).ok_or_else(|| format!("unknown variant \"{name}\" (conventional, complemented, complemented_gate_c, complemented_slow_vd, complemented_anti_chatter)"))
}

/// The workspace root above the current directory (for `cargo xtask dist`).
fn workspace_root() -> Option<PathBuf> {
    let mut dir = std::env::current_dir().ok()?;
    loop {
        let toml = dir.join("Cargo.toml");
        if std::fs::read_to_string(&toml).is_ok_and(|t| t.contains("[workspace]")) {
            return Some(dir);
        }
        if !dir.pop() {
            return None;
        }
    }
}

fn build_dist(system: &Path) -> Result<(), String> {
    let root = workspace_root()
        .ok_or("no Cargo workspace above the current directory to build dist/ in")?;
    eprintln!(
        "harness: {} is missing; building it with `cargo xtask dist` in {}",
        system.display(),
        root.display()
    );
    let status = Command::new("cargo")
        .args(["xtask", "dist"])
        .current_dir(&root)
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("`cargo xtask dist` failed ({status})"));
    }
    if !system.exists() {
        return Err(format!(
            "`cargo xtask dist` ran but did not write {}",
            system.display()
        ));
    }
    Ok(())
}

pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    if args.name != "knee-rotation" {
        return Err(format!("unknown experiment \"{}\" (only knee-rotation)", args.name).into());
    }
    let mut args = args;
    if let Some(p) = &args.parameters {
        let mut sets = ::cosim::ssp::parameter_assignments(p, &args.parameters_component)?;
        sets.append(&mut args.sets);
        args.sets = sets;
    }
    let variants = args
        .variants
        .iter()
        .map(|v| variant(v))
        .collect::<Result<Vec<_>, _>>()?;
    let mut engine = match args.engine.as_str() {
        "in-process" => Engine::InProcess {
            reason: "--engine in-process".into(),
        },
        "cosim" | "auto" => {
            let ready = if args.system.exists() {
                Ok(())
            } else if args.no_build {
                Err(format!(
                    "{} does not exist (--no-build)",
                    args.system.display()
                ))
            } else {
                build_dist(&args.system)
            };
            match ready {
                Ok(()) => Engine::Cosim {
                    ssp: args.system.clone(),
                },
                Err(e) if args.engine == "auto" => Engine::InProcess { reason: e },
                Err(e) => return Err(e.into()),
            }
        }
        other => {
            return Err(format!("unknown engine \"{other}\" (auto, cosim, in-process)").into())
        }
    };

    let mut runs: Vec<VariantRun> = Vec::new();
    if let Engine::Cosim { ssp } = &engine {
        for &v in &variants {
            eprintln!("harness: co-simulating {} ({})", ssp.display(), v.label());
            match cosim::run_variant(ssp, v, &args.sets, args.stop_time) {
                Ok(r) => runs.push(r),
                Err(e) if args.engine == "auto" => {
                    eprintln!("harness: the co-simulation failed: {e}");
                    engine = Engine::InProcess {
                        reason: format!("the co-simulation of {} failed: {e}", ssp.display()),
                    };
                    runs.clear();
                    break;
                }
                Err(e) => return Err(e.into()),
            }
        }
    }
    if let Engine::InProcess { reason } = &engine {
        eprintln!("harness: NOTE: running the knee system IN PROCESS (the FMUs' models linked into harness, the SSP's wiring, the same master), not loading the FMUs: {reason}");
        for &v in &variants {
            runs.push(cosim::run_variant_in_process(
                v,
                &args.sets,
                args.stop_time,
            )?);
        }
    }
    let written = experiment::write_outputs(
        &runs,
        &engine,
        &args.sets,
        args.parameters.as_deref(),
        &args.out,
    )?;
    for r in &runs {
        let rep = &r.report;
        let lost = match rep.lost_control_time {
            Some(t) => format!(
                "LOST CONTROL at {t:.2} s ({})",
                rep.lost_control_reason.map_or("", |x| x.as_str())
            ),
            None => "control kept".into(),
        };
        let m = &rep.metrics;
        println!(
            "{:<20} {lost}; min true Omega {:.3} deg; {} avoidance periods; MAE {} mm, MAPE {} %, AVR {} N; {:.2} s wall",
            r.variant.label(),
            rep.min_true_omega_deg,
            m.count,
            m.mae_m.map_or("-".into(), |v| format!("{:.3}", v * 1e3)),
            m.mape_percent.map_or("-".into(), |v| format!("{v:.3}")),
            m.avr_n.map_or("-".into(), |v| format!("{v:.2}")),
            r.wall.as_secs_f64()
        );
    }
    if let Engine::InProcess { .. } = engine {
        println!(
            "(in-process: the FMUs' models linked into harness, not loaded as FMUs; see report.md)"
        );
    }
    println!("report: {}", written.markdown.display());
    println!("        {}", written.json.display());
    Ok(())
}
