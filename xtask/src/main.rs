//! `cargo xtask dist | gen-md | check-md`.
//!
//! - `gen-md` writes each FMU folder's `FMI2.xml` and `FMI3.xml` (the
//!   modelDescription.xml of either standard) from its variable table.
//!   It also runs each FMU's reference scenario and writes its
//!   `reference/NAME.csv` (which the FMU crate's test reproduces).
//! - `check-md` fails if a committed modelDescription differs from the generated one.
//! - `dist` checks the committed files, builds every FMU's cdylib in release
//!   mode, checks its exported FMI symbols, and writes
//!   `dist/fmi2/NAME.fmu` (`binaries/linux64/NAME.so`) and
//!   `dist/fmi3/NAME.fmu` (`binaries/x86_64-linux/NAME.so`), each with its
//!   modelDescription.xml and `documentation/index.html`, then
//!   `dist/systems/knee_rotation.ssp` (written by `knee_system`).

mod fmus;
mod package;
#[cfg(test)]
mod round_trip;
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
    #[error("{fmu}: the table's modelName {found:?} differs from its modelIdentifier")]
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
    #[error("{fmu}: the reference scenario failed: {message}")]
    Reference { fmu: &'static str, message: String },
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
    if d.info.model_name != d.info.model_identifier {
        return Err(TaskError::NameMismatch {
            fmu: d.info.model_identifier,
            found: d.info.model_name,
        });
    }
    let wrap = |source| TaskError::Description {
        fmu: fmu.name(),
        source,
    };
    Ok([
        ("fmi2", d.fmi2_xml().map_err(wrap)?),
        ("fmi3", d.fmi3_xml().map_err(wrap)?),
    ])
}

/// `<folder>/FMI2.xml` or `<folder>/FMI3.xml`.
pub fn committed_path(root: &Path, fmu: &Fmu, standard: &str) -> PathBuf {
    root.join(fmu.folder)
        .join(format!("{}.xml", standard.to_uppercase()))
}

fn gen_md(root: &Path) -> Result<(), TaskError> {
    for fmu in FMUS {
        for (standard, xml) in generated(fmu)? {
            let path = committed_path(root, fmu, standard);
            let dir = path.parent().expect("has a parent");
            std::fs::create_dir_all(dir).map_err(io_err(dir))?;
            std::fs::write(&path, xml).map_err(io_err(&path))?;
            println!("wrote {}", path.display());
        }
        if let Some((file, run)) = fmu.reference {
            let path = root.join(fmu.folder).join(file);
            let csv = run()
                .map_err(|e| TaskError::Reference {
                    fmu: fmu.name(),
                    message: e.to_string(),
                })?
                .to_csv();
            let dir = path.parent().expect("has a parent");
            std::fs::create_dir_all(dir).map_err(io_err(dir))?;
            std::fs::write(&path, csv).map_err(io_err(&path))?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

pub fn check_md(root: &Path) -> Result<(), TaskError> {
    let mut stale = Vec::new();
    for fmu in FMUS {
        for (standard, xml) in generated(fmu)? {
            let path = committed_path(root, fmu, standard);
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
    target_dir(root)
        .join("release")
        .join("examples")
        .join(format!("lib{}.so", fmu.build.example))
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

/// Builds every FMU library (a cdylib example of its package).
fn build_all(root: &Path) -> Result<Vec<PathBuf>, TaskError> {
    for fmu in FMUS {
        let Build { package, example } = fmu.build;
        cargo_build(root, &["-p", package, "--example", example], fmu.name())?;
    }
    FMUS.iter()
        .map(|fmu| {
            let lib = library_path(root, fmu);
            if lib.is_file() {
                Ok(lib)
            } else {
                Err(TaskError::MissingLibrary {
                    fmu: fmu.name(),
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
        symbols::check(fmu.name(), lib)?;
        let d = (fmu.description)();
        let [(_, fmi2), (_, fmi3)] = generated(fmu)?;
        let html = d.html();
        for (standard, platform, xml) in
            [("fmi2", "linux64", &fmi2), ("fmi3", "x86_64-linux", &fmi3)]
        {
            let path = out.join(standard).join(format!("{}.fmu", fmu.name()));
            package::write_fmu(&path, fmu.name(), platform, xml, &html, lib)?;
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
        let mut names: Vec<_> = FMUS.iter().map(|f| f.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), FMUS.len());
        for fmu in FMUS {
            generated(fmu).unwrap();
        }
    }

    /// Every folder under `fmu/` with a committed `FMI2.xml` is in `FMUS`
    /// and every entry's folder has one: the list cannot miss an FMU.
    #[test]
    fn the_list_is_the_fmu_folders() {
        let root = workspace_root();
        let mut found = Vec::new();
        let mut dirs = vec![root.join("fmu")];
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() && !path.ends_with("target") {
                    dirs.push(path);
                } else if path.file_name().is_some_and(|n| n == "FMI2.xml") {
                    let folder = path.parent().unwrap().strip_prefix(&root).unwrap();
                    found.push(folder.to_string_lossy().into_owned());
                }
            }
        }
        found.sort();
        let mut listed: Vec<String> = FMUS.iter().map(|f| f.folder.to_string()).collect();
        listed.sort();
        assert_eq!(found, listed);
    }
}
