//! fmi_import against FMUs from independent exporters (pythonfmu, pythonfmu3)
//! and the project's own C test FMUs.

mod fixtures;

use std::sync::Arc;

use fmi_import::{Error, Fmu, InstanceOptions, LogLevel, MemorySink, Status, StepEnd, Value};

fn options() -> (InstanceOptions, Arc<MemorySink>) {
    let sink = Arc::new(MemorySink::default());
    (
        InstanceOptions {
            log_sink: sink.clone(),
            log_level: LogLevel::Info,
            ..InstanceOptions::default()
        },
        sink,
    )
}

fn start(fmu: &Fmu, name: &str, opts: &InstanceOptions) -> fmi_import::Instance {
    let mut inst = fmu.instantiate(name, opts).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

#[test]
fn fmi2_feedthrough_every_type() {
    let fmu = Fmu::open(&fixtures::fmu("CFeedthrough2")).unwrap();
    let md = &fmu.model_description;
    assert_eq!(md.model_identifier(), Some("CFeedthrough2"));
    assert_eq!(md.variable("real_in").unwrap().unit.as_deref(), Some("m"));
    let (opts, _) = options();
    let mut inst = start(&fmu, "ft", &opts);
    let v = |n: &str| md.variable(n).unwrap().clone();
    for (inp, out, value) in [
        ("real_in", "real_out", Value::Real(-2.5e-3)),
        ("int_in", "int_out", Value::Integer(-123456)),
        ("bool_in", "bool_out", Value::Boolean(true)),
        (
            "string_in",
            "string_out",
            Value::String("héllo wörld".into()),
        ),
    ] {
        inst.set_value(&v(inp), &value).unwrap();
        inst.do_step(0.0, 0.1).unwrap();
        assert_eq!(inst.get_value(&v(out)).unwrap(), value, "{out}");
    }
    // Out-of-range integers are refused before reaching the FMU.
    assert!(inst
        .set_value(&v("int_in"), &Value::Integer(1 << 40))
        .is_err());
    inst.terminate().unwrap();
}

#[test]
fn fmi3_feedthrough_every_type() {
    let fmu = Fmu::open(&fixtures::fmu("CFeedthrough3")).unwrap();
    let md = fmu.model_description.clone();
    let (opts, _) = options();
    let mut inst = start(&fmu, "ft3", &opts);
    let cases = [
        ("float64", Value::Real(1.0 / 3.0)),
        // Exchanged as f32 through fmi3Get/SetFloat32: 0.1f32 comes back as itself.
        ("float32", Value::Float32(0.1)),
        ("int8", Value::Integer(-128)),
        ("uint8", Value::UInt(255)),
        ("int16", Value::Integer(-32768)),
        ("uint16", Value::UInt(65535)),
        ("int32", Value::Integer(i32::MIN.into())),
        ("uint32", Value::UInt(u32::MAX.into())),
        ("int64", Value::Integer(i64::MIN)),
        ("uint64", Value::UInt(1 << 63)),
        ("uint64", Value::UInt(u64::MAX)),
        ("boolean", Value::Boolean(true)),
        ("string", Value::String("ünïcode".into())),
    ];
    for (t, value) in &cases {
        let input = md.variable(&format!("{t}_in")).unwrap();
        let output = md.variable(&format!("{t}_out")).unwrap();
        inst.set_value(input, value).unwrap();
        assert_eq!(&inst.get_value(output).unwrap(), value, "{t}");
    }
    // A signed value within an unsigned type's range is taken exactly.
    let uint64_in = md.variable("uint64_in").unwrap();
    inst.set_value(uint64_in, &Value::Integer(7)).unwrap();
    assert_eq!(
        inst.get_value(md.variable("uint64_out").unwrap()).unwrap(),
        Value::UInt(7)
    );
    let uint8 = md.variable("uint8_in").unwrap();
    for bad in [
        Value::Integer(256),
        Value::Integer(-1),
        Value::UInt(u64::MAX),
    ] {
        let err = inst.set_value(uint8, &bad).unwrap_err().to_string();
        assert!(err.contains("uint8_in"), "{err}");
    }
    let err = inst
        .set_value(md.variable("int64_in").unwrap(), &Value::UInt(1 << 63))
        .unwrap_err()
        .to_string();
    assert!(err.contains("int64_in"), "{err}");
    // Arrays and scalars are not confused.
    let err = inst
        .set_value(
            md.variable("float64_in").unwrap(),
            &Value::Array(vec![Value::Real(1.0)]),
        )
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("float64_in") && err.contains("scalar"),
        "{err}"
    );
}

#[test]
fn fmi3_early_return_and_terminate() {
    let fmu = Fmu::open(&fixtures::fmu("CStair3")).unwrap();
    let md = fmu.model_description.clone();
    let counter = md.variable("counter").unwrap().value_reference;
    let (mut opts, _) = options();

    // Without early return the FMU counts every event inside the step.
    let mut inst = start(&fmu, "s", &opts);
    let out = inst.do_step(0.0, 1.0).unwrap();
    assert_eq!(out.end, StepEnd::Completed);
    let mut c = [0];
    inst.get_integer(&[counter], &mut c).unwrap();
    assert_eq!(c[0], 4);

    opts.early_return_allowed = true;
    let mut inst = start(&fmu, "s_early", &opts);
    let out = inst.do_step(0.0, 1.0).unwrap();
    assert_eq!(out.end, StepEnd::EarlyReturn);
    assert!((out.last_successful_time - 0.25).abs() < 1e-12);
    inst.get_integer(&[counter], &mut c).unwrap();
    assert_eq!(c[0], 1);

    opts.early_return_allowed = false;
    let mut inst = fmu.instantiate("s_term", &opts).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.set_value(md.variable("max_count").unwrap(), &Value::Integer(2))
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    let out = inst.do_step(0.0, 0.3).unwrap();
    assert_eq!(out.end, StepEnd::Completed);
    let out = inst.do_step(0.3, 0.3).unwrap();
    assert_eq!(out.end, StepEnd::Terminate);
    assert!((out.last_successful_time - 0.5).abs() < 1e-12);
}

#[test]
fn fmi3_event_mode_updates_discrete_states_at_each_event() {
    let fmu = Fmu::open(&fixtures::fmu("CStair3")).unwrap();
    assert!(
        fmu.model_description
            .co_simulation
            .as_ref()
            .unwrap()
            .has_event_mode
    );
    let counter = fmu
        .model_description
        .variable("counter")
        .unwrap()
        .value_reference;
    let (mut opts, _) = options();
    opts.event_mode_used = true;
    opts.early_return_allowed = true;
    let mut inst = start(&fmu, "ev", &opts);
    let mut t = 0.0;
    let mut c = [0];
    for k in 1..=3 {
        let out = inst.do_step(t, 1.0 - t).unwrap();
        assert!(out.event_handling_needed);
        assert_eq!(out.end, StepEnd::EarlyReturn);
        assert!((out.last_successful_time - 0.25 * k as f64).abs() < 1e-12);
        // The counter steps up in fmi3UpdateDiscreteStates, which do_step ran.
        inst.get_integer(&[counter], &mut c).unwrap();
        assert_eq!(c[0], k);
        t = out.last_successful_time;
    }
    // The last event falls on the step's end: completed, handled after it.
    let out = inst.do_step(t, 1.0 - t).unwrap();
    assert_eq!(out.end, StepEnd::Completed);
    inst.get_integer(&[counter], &mut c).unwrap();
    assert_eq!(c[0], 4);
}

#[test]
fn resources_are_found_fmi2_and_fmi3() {
    let _py = fixtures::python_lock();
    let (opts, _) = options();
    for (name, expected) in [
        ("CResource2", 42.5),
        ("CResource3", -17.25),
        ("PyResource3", 7.75),
    ] {
        let fmu = Fmu::open(&fixtures::fmu(name)).unwrap();
        let vr = fmu
            .model_description
            .variable("value")
            .unwrap()
            .value_reference;
        let mut inst = start(&fmu, name, &opts);
        let mut v = [0.0];
        inst.get_real(&[vr], &mut v).unwrap();
        assert_eq!(v[0], expected, "{name}");
    }
}

#[test]
fn fmu_error_mid_run_names_function_and_carries_the_fmu_message() {
    let fmu = Fmu::open(&fixtures::fmu("CSource2")).unwrap();
    let md = fmu.model_description.clone();
    let (opts, sink) = options();
    let mut inst = fmu.instantiate("src", &opts).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.set_value(md.variable("fail_time").unwrap(), &Value::Real(0.25))
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 0.25).unwrap();
    let err = inst.do_step(0.25, 0.25).unwrap_err();
    match &err {
        Error::Status {
            instance,
            function,
            status,
            message,
        } => {
            assert_eq!(instance, "src");
            assert_eq!(*function, "fmi2DoStep");
            assert_eq!(*status, Status::Error);
            // The FMU logs through the variadic FMI 2 logger with "%s": the shim formats it.
            assert!(
                message
                    .as_deref()
                    .unwrap_or("")
                    .contains("step to t=0.5 passes fail_time=0.25"),
                "{err}"
            );
        }
        other => panic!("unexpected error {other}"),
    }
    let records = sink.records.lock().unwrap();
    assert!(records.iter().any(|(inst, st, _, msg)| inst == "src"
        && *st == Status::Error
        && msg.contains("failing on purpose")));
}

#[test]
fn log_level_filters_messages() {
    let fmu = Fmu::open(&fixtures::fmu("CStair3")).unwrap();
    let md = fmu.model_description.clone();
    let sink = Arc::new(MemorySink::default());
    let opts = InstanceOptions {
        log_sink: sink.clone(),
        log_level: LogLevel::Warning,
        ..InstanceOptions::default()
    };
    let mut inst = fmu.instantiate("quiet", &opts).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.set_value(md.variable("max_count").unwrap(), &Value::Integer(1))
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.do_step(0.0, 1.0).unwrap().end, StepEnd::Terminate);
    // The FMU logged "max_count reached" with status OK: below the Warning level.
    assert!(sink.records.lock().unwrap().is_empty());
}

#[test]
fn fmu_state_round_trip() {
    let fmu = Fmu::open(&fixtures::fmu("CIntegrator2")).unwrap();
    let md = fmu.model_description.clone();
    let (u, x) = (
        md.variable("u").unwrap().value_reference,
        md.variable("x").unwrap().value_reference,
    );
    let (opts, _) = options();
    let mut inst = start(&fmu, "int", &opts);
    assert!(inst.can_get_set_state());
    inst.set_real(&[u], &[2.0]).unwrap();
    inst.do_step(0.0, 0.5).unwrap();
    let state = inst.get_fmu_state().unwrap();
    inst.do_step(0.5, 0.5).unwrap();
    let mut v = [0.0];
    inst.get_real(&[x], &mut v).unwrap();
    assert_eq!(v[0], 3.0);
    inst.set_fmu_state(&state).unwrap();
    inst.get_real(&[x], &mut v).unwrap();
    assert_eq!(v[0], 2.0);
    inst.free_fmu_state(state).unwrap();
}

#[test]
fn pythonfmu_dahlquist_fmi2_and_fmi3() {
    let _py = fixtures::python_lock();
    let (opts, _) = options();
    for name in ["PyDahlquist2", "PyDahlquist3"] {
        let fmu = Fmu::open(&fixtures::fmu(name)).unwrap();
        let x = fmu.model_description.variable("x").unwrap().value_reference;
        let de = fmu.model_description.default_experiment.clone().unwrap();
        assert_eq!(de.step_size, Some(0.05));
        let mut inst = start(&fmu, name, &opts);
        let h = 0.05;
        for i in 0..20 {
            inst.do_step(i as f64 * h, h).unwrap();
        }
        let mut v = [0.0];
        inst.get_real(&[x], &mut v).unwrap();
        let expected = (1.0f64 - h).powi(20);
        assert!(
            (v[0] - expected).abs() < 1e-12,
            "{name}: {} vs {expected}",
            v[0]
        );
        inst.terminate().unwrap();
    }
}

#[test]
fn open_uses_the_cache_and_instances_share_the_library() {
    let a = Fmu::open(&fixtures::fmu("CFeedthrough2")).unwrap();
    let b = Fmu::open(&fixtures::fmu("CFeedthrough2")).unwrap();
    assert_eq!(a.dir, b.dir);
    let (opts, _) = options();
    let i1 = a.instantiate("one", &opts).unwrap();
    let i2 = a.instantiate("two", &opts).unwrap();
    assert_eq!((i1.name(), i2.name()), ("one", "two"));
}

fn unpacked_copy(name: &str, tag: &str) -> std::path::PathBuf {
    let src = Fmu::open(&fixtures::fmu(name)).unwrap().dir;
    let dst = std::env::temp_dir().join(format!("fmi_import_test_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dst);
    copy_dir(&src, &dst);
    dst
}

fn copy_dir(src: &std::path::Path, dst: &std::path::Path) {
    std::fs::create_dir_all(dst).unwrap();
    for e in std::fs::read_dir(src).unwrap() {
        let e = e.unwrap();
        let to = dst.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to);
        } else {
            std::fs::copy(e.path(), &to).unwrap();
        }
    }
}

#[test]
fn missing_binary_names_the_binary_and_platform() {
    let dir = unpacked_copy("CFeedthrough3", "nobin");
    std::fs::remove_dir_all(dir.join("binaries")).unwrap();
    let fmu = Fmu::open(&dir).unwrap();
    let err = fmu
        .instantiate("x", &InstanceOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("x86_64-linux") && err.contains("CFeedthrough3.so"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn truncated_binary_is_refused_before_loading_not_by_sigbus() {
    let dir = unpacked_copy("CFeedthrough2", "cutbin");
    let so = dir.join("binaries/linux64/CFeedthrough2.so");
    let bytes = std::fs::read(&so).unwrap();
    std::fs::write(&so, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let fmu = Fmu::open(&dir).unwrap();
    let err = fmu
        .instantiate("x", &InstanceOptions::default())
        .unwrap_err();
    assert!(
        matches!(&err, Error::BadBinary { binary, message } if binary == &so && message.contains("truncated")),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn malformed_model_description_names_file_and_line() {
    let dir = unpacked_copy("CFeedthrough2", "badxml");
    let md = dir.join("modelDescription.xml");
    let text = std::fs::read_to_string(&md).unwrap().replace(
        "causality=\"output\" variability=\"continuous\" description=\"real_in\"",
        "causality=\"outptu\"",
    );
    std::fs::write(&md, text).unwrap();
    let err = Fmu::open(&dir).unwrap_err().to_string();
    assert!(
        err.contains("modelDescription.xml") && err.contains("line 9") && err.contains("outptu"),
        "{err}"
    );
    std::fs::write(
        &md,
        "<fmiModelDescription fmiVersion=\"2.0\"><ModelVariables>",
    )
    .unwrap();
    let err = Fmu::open(&dir).unwrap_err().to_string();
    assert!(err.contains("malformed XML"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_file_is_an_error_naming_it() {
    let err = Fmu::open("does/not/exist.fmu".as_ref())
        .unwrap_err()
        .to_string();
    assert!(err.contains("does/not/exist.fmu"), "{err}");
}

#[test]
fn only_once_per_process_is_enforced() {
    let dir = unpacked_copy("CIntegrator2", "once");
    let md = dir.join("modelDescription.xml");
    let text = std::fs::read_to_string(&md).unwrap();
    std::fs::write(
        &md,
        text.replace(
            "canGetAndSetFMUstate=\"true\"",
            "canGetAndSetFMUstate=\"true\" canBeInstantiatedOnlyOncePerProcess=\"true\"",
        ),
    )
    .unwrap();
    let fmu = Fmu::open(&dir).unwrap();
    let (opts, _) = options();
    let first = fmu.instantiate("first", &opts).unwrap();
    let err = fmu.instantiate("second", &opts).unwrap_err();
    assert!(matches!(err, Error::OnlyOncePerProcess { .. }), "{err}");
    drop(first);
    fmu.instantiate("third", &opts).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}
