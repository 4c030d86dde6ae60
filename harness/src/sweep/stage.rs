//! Staging a sweep for a job array: its spec and its system copied once to a
//! shared folder, so every task reads the same inputs however long the
//! array waits in the queue and whatever is rebuilt meanwhile.

use std::path::{Path, PathBuf};

use super::{shards::write_atomic, SweepError, SweepSpec};

/// The staged spec's file name.
pub const STAGED_SPEC: &str = "spec.toml";

fn io(path: &Path, e: std::io::Error) -> SweepError {
    SweepError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Whether `line` (before any table header) sets the top-level `system` key.
fn sets_system(line: &str) -> bool {
    let t = line.trim_start();
    ["system", "\"system\"", "'system'"].iter().any(|k| {
        t.strip_prefix(k)
            .is_some_and(|r| r.trim_start().starts_with('='))
    })
}

fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Copies `spec_path` to `to/spec.toml` and its system (a `.ssp` archive,
/// which carries its FMUs) to `to/`, the staged spec's `system` naming the
/// copy by its absolute path. Refuses a folder that is already staged
/// (reuse it as it is, or remove it to start a new sweep). Returns the
/// staged spec's path.
pub fn stage(spec_path: &Path, to: &Path) -> Result<PathBuf, SweepError> {
    let spec = SweepSpec::load(spec_path)?;
    let text = std::fs::read_to_string(spec_path).map_err(|e| io(spec_path, e))?;
    let staged = to.join(STAGED_SPEC);
    if staged.exists() {
        return Err(SweepError::Io {
            path: staged,
            message: "already staged: resume with this spec, or remove the folder to stage anew"
                .into(),
        });
    }
    std::fs::create_dir_all(to).map_err(|e| io(to, e))?;
    let to_abs = std::fs::canonicalize(to).map_err(|e| io(to, e))?;
    let Some(system) = &spec.system else {
        write_atomic(&staged, &text)?;
        return Ok(staged);
    };
    if system.extension().and_then(|e| e.to_str()) != Some("ssp") {
        return Err(SweepError::Spec {
            file: spec_path.display().to_string(),
            field: "system".into(),
            message: format!(
                "{}: only a .ssp archive can be staged (it carries its FMUs)",
                system.display()
            ),
        });
    }
    let name = system
        .file_name()
        .expect("a path with an extension has a file name");
    let copy = to_abs.join(name);
    let tmp = to_abs.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::copy(system, &tmp).map_err(|e| io(system, e))?;
    std::fs::rename(&tmp, &copy).map_err(|e| io(&copy, e))?;

    let copy_text = copy
        .to_str()
        .ok_or_else(|| io(&copy, std::io::Error::other("path is not UTF-8")))?;
    let mut out = format!("system = {}\n", toml_string(copy_text));
    let mut top_level = true;
    for line in text.lines() {
        if line.trim_start().starts_with('[') {
            top_level = false;
        }
        if top_level && sets_system(line) {
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    // The staged spec must be the same sweep but for the system's path.
    let reread = SweepSpec::parse(&out, &staged.display().to_string())?;
    let mut expected = spec.clone();
    expected.system = Some(copy.clone());
    if reread != expected {
        return Err(SweepError::Spec {
            file: spec_path.display().to_string(),
            field: "system".into(),
            message: "could not be rewritten to the staged copy (write it on one line as system = \"PATH\")".into(),
        });
    }
    write_atomic(&staged, &out)?;
    Ok(staged)
}
