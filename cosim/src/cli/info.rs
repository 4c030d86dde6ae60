//! `info FILE.fmu|SYSTEM.ssp`: what an FMU or a system holds, like `fmpy info`.

use std::fmt::Write as _;
use std::path::PathBuf;

use crate::SystemSpec;
use fmi_import::FmiVersion;

use crate::component::ComponentModel;

#[derive(clap::Args)]
pub struct Args {
    /// An FMU (.fmu) or an SSP system (.ssp, .ssd).
    pub file: PathBuf,
}

pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let sys = SystemSpec::open(&args.file)?;
    let mut out = String::new();
    if sys.single_fmu {
        describe(&mut out, sys.components[0].model.as_ref());
    } else {
        let _ = writeln!(out, "\nSystem {}\n", args.file.display());
        if let (Some(a), Some(b)) = (sys.start_time, sys.stop_time) {
            let _ = writeln!(out, "  Default Experiment  start {a} s, stop {b} s");
        }
        let _ = writeln!(out, "  Components          {}", sys.components.len());
        for c in &sys.components {
            let step = sys
                .component_steps
                .iter()
                .find(|(i, _)| sys.components[*i].name == c.name)
                .map(|(_, h)| format!(", step {h} s"))
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "    {:<18} {} (FMI {}){step}",
                c.name,
                c.model.location().display(),
                c.model.model_description().fmi_version_text
            );
        }
        let _ = writeln!(out, "\nConnections ({})\n", sys.connections.len());
        for c in &sys.connections {
            let lt = if c.factor != 1.0 || c.offset != 0.0 {
                format!("  (x {} + {})", c.factor, c.offset)
            } else {
                String::new()
            };
            let _ = writeln!(
                out,
                "  {} -> {}{lt}",
                sys.column_name(c.from.0, c.from.1),
                sys.column_name(c.to.0, c.to.1)
            );
        }
        for c in &sys.components {
            let _ = writeln!(out, "\n== Component {} ==", c.name);
            describe(&mut out, c.model.as_ref());
            if !c.parameters.is_empty() {
                let _ = writeln!(out, "\n  Parameter values bound by the system\n");
                for (vi, v, origin) in &c.parameters {
                    let _ = writeln!(out, "  {:<24} = {v}   ({origin})", c.variables()[*vi].name);
                }
            }
        }
    }
    print!("{out}");
    Ok(())
}

fn describe(out: &mut String, model: &dyn ComponentModel) {
    let md = model.model_description();
    let cs = md.co_simulation.as_ref();
    let _ = writeln!(out, "\nModel Info\n");
    let rows = [
        ("FMI Version", md.fmi_version_text.clone()),
        (
            "FMI Type",
            if md.has_model_exchange {
                "Co-Simulation, Model Exchange".into()
            } else {
                "Co-Simulation".into()
            },
        ),
        ("Model Name", md.model_name.clone()),
        (
            "Model Identifier",
            cs.map(|c| c.model_identifier.clone()).unwrap_or_default(),
        ),
        (
            if md.fmi_version == FmiVersion::V2 {
                "GUID"
            } else {
                "Instantiation Token"
            },
            md.instantiation_token.clone(),
        ),
        ("Description", md.description.clone().unwrap_or_default()),
        (
            "Platform",
            if model.fmu().is_none() {
                "in process (linked into this program)".to_string()
            } else if model.fmu().is_some_and(|f| f.binary_path().is_file()) {
                fmi_import::platform_dir(md.fmi_version).to_string()
            } else {
                format!(
                    "none for {} (binary missing)",
                    fmi_import::platform_dir(md.fmi_version)
                )
            },
        ),
        ("Variables", md.variables.len().to_string()),
        (
            "Generation Tool",
            md.generation_tool.clone().unwrap_or_default(),
        ),
        (
            "Can Get/Set State",
            cs.map(|c| c.can_get_and_set_fmu_state.to_string())
                .unwrap_or_default(),
        ),
    ];
    for (k, v) in rows {
        let _ = writeln!(out, "  {k:<20} {v}");
    }
    if let Some(de) = &md.default_experiment {
        let _ = writeln!(out, "\nDefault Experiment\n");
        let show = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_else(|| "-".into());
        let _ = writeln!(out, "  {:<20} {}", "Start Time", show(de.start_time));
        let _ = writeln!(out, "  {:<20} {}", "Stop Time", show(de.stop_time));
        let _ = writeln!(out, "  {:<20} {}", "Step Size", show(de.step_size));
        let _ = writeln!(out, "  {:<20} {}", "Tolerance", show(de.tolerance));
    }
    let _ = writeln!(out, "\nVariables\n");
    // Aliases: FMI 3 <Alias> elements, FMI 2 variables sharing a value
    // reference and type with an earlier one.
    let mut first_of = std::collections::HashMap::new();
    for v in &md.variables {
        let kind = (v.value_reference, v.var_type);
        first_of.entry(kind).or_insert(v.name.as_str());
    }
    // A dimension given by a variable shows that variable's name (`[n,n]`).
    let name_of_vr = |vr: u32| {
        md.variables
            .iter()
            .find(|p| p.value_reference == vr && p.alias_of.is_none())
            .map_or_else(|| format!("vr{vr}"), |p| p.name.clone())
    };
    let rows: Vec<[String; 8]> = md
        .variables
        .iter()
        .map(|v| {
            let of = v.alias_of.as_deref().or_else(|| {
                first_of
                    .get(&(v.value_reference, v.var_type))
                    .copied()
                    .filter(|n| *n != v.name)
            });
            let alias = of.map_or(String::new(), |o| format!(" (alias of {o})"));
            let dims: Vec<String> = v
                .dimensions
                .iter()
                .map(|d| match d {
                    fmi_import::model_description::Dimension::Fixed(n) => n.to_string(),
                    fmi_import::model_description::Dimension::Variable(vr) => name_of_vr(*vr),
                })
                .collect();
            let type_name = if dims.is_empty() {
                v.var_type.xml_name(md.fmi_version).to_string()
            } else {
                format!(
                    "{}[{}]",
                    v.var_type.xml_name(md.fmi_version),
                    dims.join(",")
                )
            };
            // A scalar number's start is shown whole (a UInt64 has 20
            // digits); long strings, binaries and array starts are shortened.
            let start = v.start.clone().unwrap_or_default();
            let whole = !v.is_array && (v.var_type.is_real() || v.var_type.is_integer());
            let start = if !whole && start.chars().count() > 14 {
                format!("{}…", start.chars().take(13).collect::<String>())
            } else {
                start
            };
            [
                v.name.clone(),
                type_name,
                v.causality.as_str().to_string(),
                v.variability.as_str().to_string(),
                v.initial.map(|i| i.as_str()).unwrap_or("").to_string(),
                start,
                v.unit.clone().unwrap_or_default(),
                v.description.clone().unwrap_or_default() + &alias,
            ]
        })
        .collect();
    // Columns as wide as their widest entry (at least as the header's).
    let header = [
        "Name",
        "Type",
        "Causality",
        "Variability",
        "Initial",
        "Start",
        "Unit",
        "Description",
    ];
    let minimum = [28, 10, 20, 11, 10, 14, 8, 0];
    let width: Vec<usize> = (0..7)
        .map(|k| {
            rows.iter()
                .map(|r| r[k].chars().count())
                .chain([minimum[k], header[k].len()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |out: &mut String, cells: [&str; 8]| {
        out.push(' ');
        for (k, c) in cells.iter().enumerate().take(7) {
            let _ = write!(out, " {c:<w$}", w = width[k]);
        }
        let _ = writeln!(out, " {}", cells[7]);
    };
    line(out, header);
    for r in &rows {
        line(
            out,
            [
                r[0].as_str(),
                r[1].as_str(),
                r[2].as_str(),
                r[3].as_str(),
                r[4].as_str(),
                r[5].as_str(),
                r[6].as_str(),
                r[7].as_str(),
            ],
        );
    }
}
