//! `cargo xtask dist | gen-md | check-md`.
//!
//! - `gen-md` writes `modelDescription/<NAME>/fmi2|fmi3/modelDescription.xml`
//!   from the variable tables.
//! - `check-md` fails if a committed file differs from the generated one.
//! - `dist` checks the committed files, builds every FMU's cdylib in release
//!   mode, checks its exported FMI symbols, and writes
//!   `dist/fmi2/NAME.fmu` (`binaries/linux64/NAME.so`) and
//!   `dist/fmi3/NAME.fmu` (`binaries/x86_64-linux/NAME.so`), each with its
//!   modelDescription.xml and `documentation/index.html`, then
//!   `dist/systems/knee_rotation.ssp` (written by `knee_system`).

mod fmus;
mod package;
mod symbols;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use thiserror::Error;

use fmus::{Build, Fmu, FMUS};

#[derive(Debug, Error)]
pub enum TaskError {
    #[error("{fmu}: {source}")]
    Description {
        fmu: &'static str,
        source: model_description::WriteError,
    },
    #[error("{fmu}: the table's model name is {found:?}, the FMU list says {fmu:?}")]
    NameMismatch {
        fmu: &'static str,
        found: &'static str,
    },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("modelDescription files are out of date (run `cargo xtask gen-md`):\n{0}")]
    Stale(String),
    #[error("cargo build for {fmu} failed ({status})")]
    Build { fmu: &'static str, status: String },
    #[error("{fmu}: built library {path} not found")]
    MissingLibrary { fmu: &'static str, path: PathBuf },
    #[error("{fmu}: {path}: missing exported symbols: {missing}")]
    MissingSymbols {
        fmu: &'static str,
        path: PathBuf,
        missing: String,
    },
    #[error("{fmu}: cannot load {path}: {message}")]
    Load {
        fmu: &'static str,
        path: PathBuf,
        message: String,
    },
    #[error("{path}: zip: {source}")]
    Zip {
        path: PathBuf,
        source: zip::result::ZipError,
    },
    #[error("writing the system {system}: {message}")]
    System {
        system: &'static str,
        message: String,
    },
    #[error("usage: cargo xtask dist | gen-md | check-md")]
    Usage,
}

pub fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> TaskError + '_ {
    move |source| TaskError::Io {
        path: path.to_path_buf(),
        source,
    }
}

pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace root")
        .to_path_buf()
}

/// The two generated modelDescription.xml texts of an FMU.
pub fn generated(fmu: &Fmu) -> Result<[(&'static str, String); 2], TaskError> {
    let d = (fmu.description)();
    if d.info.model_name != fmu.name || d.info.model_identifier != fmu.name {
        return Err(TaskError::NameMismatch {
            fmu: fmu.name,
            found: d.info.model_name,
        });
    }
    let wrap = |source| TaskError::Description {
        fmu: fmu.name,
        source,
    };
    Ok([
        ("fmi2", d.fmi2_xml().map_err(wrap)?),
        ("fmi3", d.fmi3_xml().map_err(wrap)?),
    ])
}

pub fn committed_path(root: &Path, fmu: &str, standard: &str) -> PathBuf {
    root.join("modelDescription")
        .join(fmu)
        .join(standard)
        .join("modelDescription.xml")
}

fn gen_md(root: &Path) -> Result<(), TaskError> {
    for fmu in FMUS {
        for (standard, xml) in generated(fmu)? {
            let path = committed_path(root, fmu.name, standard);
            let dir = path.parent().expect("has a parent");
            std::fs::create_dir_all(dir).map_err(io_err(dir))?;
            std::fs::write(&path, xml).map_err(io_err(&path))?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

pub fn check_md(root: &Path) -> Result<(), TaskError> {
    let mut stale = Vec::new();
    for fmu in FMUS {
        for (standard, xml) in generated(fmu)? {
            let path = committed_path(root, fmu.name, standard);
            match std::fs::read_to_string(&path) {
                Ok(text) if text == xml => {}
                Ok(_) => stale.push(format!("  {} differs from the table", path.display())),
                Err(e) => stale.push(format!("  {}: {e}", path.display())),
            }
        }
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(TaskError::Stale(stale.join("\n")))
    }
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// The built library of an FMU.
fn library_path(root: &Path, fmu: &Fmu) -> PathBuf {
    let release = target_dir(root).join("release");
    match fmu.build {
        Build::Package { lib, .. } => release.join(format!("lib{lib}.so")),
        Build::Example { example, .. } => release.join("examples").join(format!("lib{example}.so")),
    }
}

fn cargo_build(root: &Path, args: &[&str], what: &'static str) -> Result<(), TaskError> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let status = std::process::Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release"])
        .args(args)
        .status()
        .map_err(io_err(root))?;
    if status.success() {
        Ok(())
    } else {
        Err(TaskError::Build {
            fmu: what,
            status: status.to_string(),
        })
    }
}

/// Builds every FMU library: all packages in one cargo invocation (one
/// feature resolution, so shared crates compile once), then the examples.
fn build_all(root: &Path) -> Result<Vec<PathBuf>, TaskError> {
    let mut args: Vec<&str> = Vec::new();
    for fmu in FMUS {
        if let Build::Package { package, .. } = fmu.build {
            args.extend(["-p", package]);
        }
    }
    if !args.is_empty() {
        args.push("--lib");
        cargo_build(root, &args, "the FMU packages")?;
    }
    for fmu in FMUS {
        if let Build::Example { package, example } = fmu.build {
            cargo_build(root, &["-p", package, "--example", example], fmu.name)?;
        }
    }
    FMUS.iter()
        .map(|fmu| {
            let lib = library_path(root, fmu);
            if lib.is_file() {
                Ok(lib)
            } else {
                Err(TaskError::MissingLibrary {
                    fmu: fmu.name,
                    path: lib,
                })
            }
        })
        .collect()
}

fn dist(root: &Path) -> Result<(), TaskError> {
    check_md(root)?;
    let out = root.join("dist");
    let libs = build_all(root)?;
    for (fmu, lib) in FMUS.iter().zip(&libs) {
        symbols::check(fmu.name, lib)?;
        let d = (fmu.description)();
        let [(_, fmi2), (_, fmi3)] = generated(fmu)?;
        let html = d.html();
        for (standard, platform, xml) in
            [("fmi2", "linux64", &fmi2), ("fmi3", "x86_64-linux", &fmi3)]
        {
            let path = out.join(standard).join(format!("{}.fmu", fmu.name));
            package::write_fmu(&path, fmu.name, platform, xml, &html, lib)?;
            println!("wrote {}", path.display());
        }
    }
    // Systems of the packaged FMUs (SSP archives), written by knee_system
    // that runs them, so the SSP layout is defined in one place.
    let ssp = knee_system::write_knee_rotation_ssp(&out).map_err(|e| TaskError::System {
        system: "knee_rotation.ssp",
        message: e.to_string(),
    })?;
    println!("wrote {}", ssp.display());
    Ok(())
}

fn main() -> ExitCode {
    let root = workspace_root();
    let task = std::env::args().nth(1);
    let result = match task.as_deref() {
        Some("dist") => dist(&root),
        Some("gen-md") => gen_md(&root),
        Some("check-md") => {
            check_md(&root).map(|_| println!("modelDescription files are up to date"))
        }
        _ => Err(TaskError::Usage),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_model_descriptions_are_up_to_date() {
        if let Err(e) = check_md(&workspace_root()) {
            panic!("{e}");
        }
    }

    #[test]
    fn fmu_names_are_unique_and_match_their_tables() {
        let mut names: Vec<_> = FMUS.iter().map(|f| f.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), FMUS.len());
        for fmu in FMUS {
            generated(fmu).unwrap();
        }
    }
}
