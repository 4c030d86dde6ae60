//! SSP loading: what is accepted, and errors that name component and variable.

mod common;

use common::{temp_dir, write_ssd, Comp, Conn};
use cosim::SystemSpec;

fn load_err(
    tag: &str,
    comps: &[Comp],
    conns: &[Conn],
    params: &[(&str, &str, &str, &str)],
) -> String {
    let dir = temp_dir(tag);
    let ssd = write_ssd(&dir, comps, conns, params, 1.0);
    let e = SystemSpec::open(&ssd).unwrap_err().to_string();
    std::fs::remove_dir_all(dir).unwrap();
    e
}

const TWO: [Comp; 2] = [Comp("src", "CSource2"), Comp("ft", "CFeedthrough2")];

#[test]
fn a_valid_system_loads_with_parameters_and_transformations() {
    let dir = temp_dir("valid");
    let ssd = write_ssd(
        &dir,
        &TWO,
        &[Conn("src", "y", "ft", "real_in", -2.0, 0.5)],
        &[
            ("src", "amplitude", "Real", "3"),
            ("ft", "gain", "Real", "4"),
        ],
        2.0,
    );
    let sys = SystemSpec::open(&ssd).unwrap();
    assert_eq!(sys.components.len(), 2);
    assert_eq!(sys.connections[0].factor, -2.0);
    assert_eq!(sys.stop_time, Some(2.0));
    assert_eq!(sys.components[0].parameters.len(), 1);
    assert_eq!(sys.step_size, Some(0.01));
}

#[test]
fn unknown_variable_is_named_with_its_component() {
    let e = load_err(
        "unknown",
        &TWO,
        &[Conn("src", "why", "ft", "real_in", 1.0, 0.0)],
        &[],
    );
    assert!(
        e.contains("component \"src\", variable \"why\"") && e.contains("no such variable"),
        "{e}"
    );
}

#[test]
fn unknown_component_is_named() {
    let e = load_err(
        "unknown_comp",
        &TWO,
        &[Conn("nobody", "y", "ft", "real_in", 1.0, 0.0)],
        &[],
    );
    assert!(
        e.contains("\"nobody\"") && e.contains("system.ssd: line"),
        "{e}"
    );
}

#[test]
fn wrong_type_is_an_error() {
    let e = load_err(
        "type",
        &TWO,
        &[Conn("src", "steps", "ft", "real_in", 1.0, 0.0)],
        &[],
    );
    assert!(
        e.contains("component \"ft\", variable \"real_in\"")
            && e.contains("is Real but its source src.steps is Integer"),
        "{e}"
    );
}

#[test]
fn wrong_causality_is_an_error() {
    let e = load_err(
        "causality_in",
        &TWO,
        &[Conn("src", "y", "ft", "real_out", 1.0, 0.0)],
        &[],
    );
    assert!(
        e.contains("variable \"real_out\"")
            && e.contains("has causality output and cannot be the end"),
        "{e}"
    );
    let e = load_err(
        "causality_out",
        &TWO,
        &[Conn("src", "amplitude", "ft", "real_in", 1.0, 0.0)],
        &[],
    );
    assert!(
        e.contains("variable \"amplitude\"")
            && e.contains("has causality parameter and cannot be the start"),
        "{e}"
    );
}

#[test]
fn two_sources_into_one_input_is_an_error() {
    let comps = [
        Comp("a", "CSource2"),
        Comp("b", "CSource2"),
        Comp("ft", "CFeedthrough2"),
    ];
    let e = load_err(
        "fanin",
        &comps,
        &[
            Conn("a", "y", "ft", "real_in", 1.0, 0.0),
            Conn("b", "y", "ft", "real_in", 1.0, 0.0),
        ],
        &[],
    );
    assert!(
        e.contains("variable \"real_in\"") && e.contains("two sources: a.y and b.y"),
        "{e}"
    );
}

#[test]
fn linear_transformation_on_integers_is_refused() {
    let comps = [Comp("a", "CFeedthrough2"), Comp("b", "CFeedthrough2")];
    let e = load_err(
        "lt_int",
        &comps,
        &[Conn("a", "int_out", "b", "int_in", 2.0, 0.0)],
        &[],
    );
    assert!(e.contains("linear transformation needs Real"), "{e}");
}

#[test]
fn bad_parameter_bindings_name_component_and_variable() {
    let e = load_err("param_unknown", &TWO, &[], &[("ft", "gian", "Real", "1")]);
    assert!(e.contains("component \"ft\", variable \"gian\""), "{e}");
    let e = load_err(
        "param_output",
        &TWO,
        &[],
        &[("ft", "real_out", "Real", "1")],
    );
    assert!(
        e.contains("variable \"real_out\"") && e.contains("cannot be set"),
        "{e}"
    );
    let e = load_err(
        "param_type",
        &TWO,
        &[],
        &[("ft", "gain", "Boolean", "true")],
    );
    assert!(
        e.contains("variable \"gain\"") && e.contains("Real and cannot take"),
        "{e}"
    );
}

#[test]
fn missing_fmu_and_malformed_ssd() {
    let dir = temp_dir("missing");
    let path = dir.join("system.ssd");
    std::fs::write(
        &path,
        r#"<ssd:SystemStructureDescription version="1.0" name="t" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription">
  <ssd:System name="s"><ssd:Elements><ssd:Component name="ghost" source="resources/Ghost.fmu"/></ssd:Elements></ssd:System>
</ssd:SystemStructureDescription>"#,
    )
    .unwrap();
    let e = SystemSpec::open(&path).unwrap_err().to_string();
    assert!(
        e.contains("component \"ghost\"") && e.contains("Ghost.fmu"),
        "{e}"
    );
    std::fs::write(
        &path,
        "<ssd:SystemStructureDescription version=\"1.0\">\n<ssd:System>\n",
    )
    .unwrap();
    let e = SystemSpec::open(&path).unwrap_err().to_string();
    assert!(
        e.contains("system.ssd") && e.contains("malformed XML"),
        "{e}"
    );
    let e = SystemSpec::open(&dir.join("nothing.ssp"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("nothing.ssp") && e.contains("no such file"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn ssp_archive_with_ssv_parameter_file() {
    let dir = temp_dir("archive");
    let ssd = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="arch"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <ssd:System name="s">
    <ssd:Elements>
      <ssd:Component name="src" source="resources/CSource2.fmu">
        <ssd:Connectors><ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding source="resources/src.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="ft" source="resources/CFeedthrough2.fmu"/>
    </ssd:Elements>
    <ssd:Connections><ssd:Connection startElement="src" startConnector="y" endElement="ft" endConnector="real_in"/></ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.5"/>
</ssd:SystemStructureDescription>"#;
    let ssv = r#"<ssv:ParameterSet version="1.0" name="src" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssv:Parameters><ssv:Parameter name="amplitude"><ssv:Real value="2.5"/></ssv:Parameter></ssv:Parameters>
</ssv:ParameterSet>"#;
    let path = dir.join("arch.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let o = zip::write::SimpleFileOptions::default();
    use std::io::Write;
    z.start_file("SystemStructure.ssd", o).unwrap();
    z.write_all(ssd.as_bytes()).unwrap();
    z.start_file("resources/src.ssv", o).unwrap();
    z.write_all(ssv.as_bytes()).unwrap();
    for f in ["CSource2", "CFeedthrough2"] {
        z.start_file(format!("resources/{f}.fmu"), o).unwrap();
        z.write_all(&std::fs::read(common::fmu(f)).unwrap())
            .unwrap();
    }
    z.finish().unwrap();
    let sys = SystemSpec::open(&path).unwrap();
    assert_eq!(
        sys.components[0].parameters[0].1,
        fmi_import::Value::Real(2.5)
    );
    let s = cosim::simulate(&sys, cosim::RunOptions::for_system(&sys), &mut |_| {}).unwrap();
    let y = s.results.column("ft.real_out").unwrap();
    let peak = y.iter().cloned().fold(f64::MIN, f64::max);
    assert!((peak - 2.5).abs() < 1e-12, "{peak}");
    // A connector that the FMU does not have is an error.
    let bad = ssd.replace(r#"<ssd:Connector name="y""#, r#"<ssd:Connector name="yy""#);
    let fmus = common::fmu("CSource2").parent().unwrap().to_path_buf();
    let bad = bad
        .replace("resources/src.ssv", "src.ssv")
        .replace("resources/", &format!("{}/", fmus.display()));
    std::fs::write(dir.join("src.ssv"), ssv).unwrap();
    std::fs::write(dir.join("bad.ssd"), bad).unwrap();
    let e = SystemSpec::open(&dir.join("bad.ssd"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("component \"src\", variable \"yy\"") && e.contains("connector declared"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
