//! Writing SSP 1.0: a system description as `SystemStructure.ssd` text and
//! as an `.ssp` archive with its FMUs under `resources/`.
//!
//! What is written is what [`super::load`] reads: components with their
//! connectors, connections with an optional linear factor, the per-component
//! steps and the base step, and a default experiment.
//!
//! The steps are written in the one form other SSP 1.0 tools read: the Open
//! Simulation Platform's annotations (libcosim), `<osp:StepSizeHint
//! value>` on each multi-rate component and `<osp:FixedStepAlgorithm
//! baseStepSize>` in the default experiment. SSP 1.0 itself has no
//! per-component step; tools without these annotations (FMPy, Ecos) step
//! every component at the base step.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::{OSP_ANNOTATION, OSP_NAMESPACE};
use crate::error::{CosimError, Result};
use crate::system::SystemSpec;

/// One component: its name in the system and its FMU's file name under `resources/`.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentDecl {
    pub name: String,
    pub fmu_file: String,
}

/// One connection of Real signals: from (component, variable) to
/// (component, variable), with the factor of a linear transformation.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub from: (String, String),
    pub to: (String, String),
    /// `None`: a plain connection; `Some(k)`: `to = k * from`.
    pub factor: Option<f64>,
}

impl Link {
    pub fn new(from: (&str, &str), to: (&str, &str), factor: Option<f64>) -> Link {
        Link {
            from: (from.0.to_string(), from.1.to_string()),
            to: (to.0.to_string(), to.1.to_string()),
            factor,
        }
    }
}

/// A one-level system of FMUs and Real connections.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemDescription {
    pub name: String,
    pub description: String,
    pub components: Vec<ComponentDecl>,
    pub links: Vec<Link>,
    /// Components that step at their own period (s).
    pub component_steps: Vec<(String, f64)>,
    pub start_time: f64,
    pub stop_time: f64,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl SystemDescription {
    /// The `SystemStructure.ssd` text, FMUs referenced under `resources/`,
    /// without a base step.
    pub fn ssd_text(&self) -> String {
        self.ssd_text_with(None)
    }

    /// The `SystemStructure.ssd` text with `base_step` (s) as the default
    /// experiment's fixed-step algorithm.
    pub fn ssd_text_with(&self, base_step: Option<f64>) -> String {
        let mut x = String::new();
        let _ = write!(
            x,
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="{name}"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:osp="{OSP_NAMESPACE}">
  <ssd:System name="{name}" description="{description}">
    <ssd:Elements>
"#,
            name = escape(&self.name),
            description = escape(&self.description)
        );
        for c in &self.components {
            let _ = writeln!(
                x,
                "      <ssd:Component name=\"{}\" source=\"resources/{}\" type=\"application/x-fmu-sharedlibrary\">\n        <ssd:Connectors>",
                escape(&c.name),
                escape(&c.fmu_file)
            );
            for l in &self.links {
                if l.from.0 == c.name {
                    let _ = writeln!(x, "          <ssd:Connector name=\"{}\" kind=\"output\"><ssc:Real/></ssd:Connector>", escape(&l.from.1));
                }
                if l.to.0 == c.name {
                    let _ = writeln!(x, "          <ssd:Connector name=\"{}\" kind=\"input\"><ssc:Real/></ssd:Connector>", escape(&l.to.1));
                }
            }
            x.push_str("        </ssd:Connectors>\n");
            if let Some((_, h)) = self.component_steps.iter().find(|(n, _)| n == &c.name) {
                let _ = writeln!(
                    x,
                    "        <ssd:Annotations>\n          <ssc:Annotation type=\"{OSP_ANNOTATION}\"><osp:StepSizeHint value=\"{h}\"/></ssc:Annotation>\n        </ssd:Annotations>"
                );
            }
            x.push_str("      </ssd:Component>\n");
        }
        x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
        for l in &self.links {
            let open = format!(
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"",
                escape(&l.from.0),
                escape(&l.from.1),
                escape(&l.to.0),
                escape(&l.to.1)
            );
            match l.factor {
                None => {
                    let _ = writeln!(x, "{open}/>");
                }
                Some(f) => {
                    let _ = writeln!(x, "{open}>\n        <ssc:LinearTransformation factor=\"{f}\"/>\n      </ssd:Connection>");
                }
            }
        }
        x.push_str("    </ssd:Connections>\n");
        let algorithm = base_step.map_or(String::new(), |h| {
            format!(
                "\n    <ssd:Annotations>\n      <ssc:Annotation type=\"{OSP_ANNOTATION}\"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{h}\"/></osp:Algorithm></ssc:Annotation>\n    </ssd:Annotations>\n  "
            )
        });
        let _ = writeln!(
            x,
            "  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"{}\" stopTime=\"{}\">{algorithm}</ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>",
            self.start_time, self.stop_time
        );
        x
    }

    /// Writes the `.ssp` archive `path` with the FMU files `fmus` (each
    /// stored under `resources/` by its file name), then loads it back
    /// through every SSP check before it replaces an older archive, so a
    /// failed write never leaves a broken system in place. The base step is
    /// the smallest default step of the FMUs.
    pub fn write_archive(&self, path: &Path, fmus: &[PathBuf]) -> Result<PathBuf> {
        let mut base_step: Option<f64> = None;
        for f in fmus {
            if !f.is_file() {
                return Err(CosimError::File {
                    path: f.clone(),
                    message: "missing".into(),
                });
            }
            let fmu = fmi_import::Fmu::open(f).map_err(|e| CosimError::File {
                path: f.clone(),
                message: e.to_string(),
            })?;
            let step = fmu
                .model_description
                .default_experiment
                .and_then(|d| d.step_size)
                .filter(|h| h.is_finite() && *h > 0.0);
            base_step = match (base_step, step) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            };
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir).map_err(|e| CosimError::File {
            path: dir.to_path_buf(),
            message: e.to_string(),
        })?;
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("system");
        let tmp = dir.join(format!(".{stem}.ssp.part"));
        let zerr = |e: zip::result::ZipError| CosimError::File {
            path: tmp.clone(),
            message: e.to_string(),
        };
        let ioerr = |e: std::io::Error| CosimError::File {
            path: tmp.clone(),
            message: e.to_string(),
        };
        {
            let file = std::fs::File::create(&tmp).map_err(ioerr)?;
            let mut z = zip::ZipWriter::new(file);
            let o = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated);
            z.start_file("SystemStructure.ssd", o).map_err(zerr)?;
            z.write_all(self.ssd_text_with(base_step).as_bytes())
                .map_err(ioerr)?;
            for f in fmus {
                let bytes = std::fs::read(f).map_err(|e| CosimError::File {
                    path: f.clone(),
                    message: e.to_string(),
                })?;
                let name = f.file_name().and_then(|n| n.to_str()).unwrap_or("fmu");
                z.start_file(format!("resources/{name}"), o).map_err(zerr)?;
                z.write_all(&bytes).map_err(ioerr)?;
            }
            z.finish().map_err(zerr)?;
        }
        let checked = dir.join(format!(".{stem}.check.ssp"));
        std::fs::rename(&tmp, &checked).map_err(|e| CosimError::File {
            path: checked.clone(),
            message: e.to_string(),
        })?;
        if let Err(e) = SystemSpec::open(&checked) {
            let _ = std::fs::remove_file(&checked);
            return Err(e);
        }
        std::fs::rename(&checked, path).map_err(|e| CosimError::File {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Ok(path.to_path_buf())
    }
}
