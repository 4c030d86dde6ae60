//! Shared helpers of the co-simulation tests: the test FMUs (built by
//! fmi_import's fixture helper) and systems written into temporary dirs.

// Each test binary uses a different part of the helpers.
#![allow(dead_code)]

#[path = "../../../fmi_import/tests/fixtures/mod.rs"]
pub mod fixtures;

use std::path::{Path, PathBuf};

pub fn fmu(name: &str) -> PathBuf {
    fixtures::fmu(name)
}

/// A fresh temporary directory for one test.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cosim_test_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// One component of a test system: (name, FMU name).
pub struct Comp<'a>(pub &'a str, pub &'a str);

/// One connection: (from comp, from var, to comp, to var, factor, offset).
pub struct Conn<'a>(
    pub &'a str,
    pub &'a str,
    pub &'a str,
    pub &'a str,
    pub f64,
    pub f64,
);

/// Writes `system.ssd` with the FMUs referenced by absolute path; `params`
/// are (component, name, type, value) inline parameter values.
pub fn write_ssd(
    dir: &Path,
    comps: &[Comp],
    conns: &[Conn],
    params: &[(&str, &str, &str, &str)],
    stop: f64,
) -> PathBuf {
    let mut x = String::from(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="test"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="test">
    <ssd:Elements>
"#,
    );
    for Comp(name, f) in comps {
        x.push_str(&format!("      <ssd:Component name=\"{name}\" source=\"{}\" type=\"application/x-fmu-sharedlibrary\">\n", fmu(f).display()));
        let mine: Vec<_> = params.iter().filter(|p| p.0 == *name).collect();
        if !mine.is_empty() {
            x.push_str("        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" name=\"p\"><ssv:Parameters>\n");
            for (_, n, t, v) in mine {
                x.push_str(&format!("          <ssv:Parameter name=\"{n}\"><ssv:{t} value=\"{v}\"/></ssv:Parameter>\n"));
            }
            x.push_str("        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n");
        }
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for Conn(a, av, b, bv, f, o) in conns {
        x.push_str(&format!("      <ssd:Connection startElement=\"{a}\" startConnector=\"{av}\" endElement=\"{b}\" endConnector=\"{bv}\">"));
        if *f != 1.0 || *o != 0.0 {
            x.push_str(&format!(
                "<ssc:LinearTransformation factor=\"{f}\" offset=\"{o}\"/>"
            ));
        }
        x.push_str("</ssd:Connection>\n");
    }
    x.push_str(&format!("    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{stop}\"/>\n</ssd:SystemStructureDescription>\n"));
    let path = dir.join("system.ssd");
    std::fs::write(&path, x).unwrap();
    path
}
