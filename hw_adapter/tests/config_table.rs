//! Every configuration key, a bad value tried on it, and the message the
//! real loader gives: a complete configuration (every key present, valid)
//! with one value replaced at a time is loaded with `Config::from_file`.
//! The test fails if a key of the complete configuration has no bad value
//! tried, if a bad value is accepted, or if the README's table (between the
//! `config-errors` markers) differs from what this produces; run it with
//! `UPDATE_CONFIG_TABLE=1` to rewrite the table.

use std::path::PathBuf;

use hw_adapter::config::Config;

/// The complete, valid configuration: (section, key, value).
const BASE: &[(&str, &str, &str)] = &[
    ("loop", "period_s", "0.01"),
    ("loop", "fifo_priority", "80"),
    ("loop", "lock_memory", "true"),
    ("loop", "cpu", "1"),
    (
        "controller",
        "fmu",
        "\"dist/fmi2/AdmittanceController.fmu\"",
    ),
    ("controller", "isolation", "\"process\""),
    ("controller", "step_deadline_s", "0.01"),
    ("controller.parameters", "avoidance", "true"),
    ("reference", "pose", "[0.0, 0.75, 0.0, 0.0]"),
    ("reference", "wrench", "[0.0, 0.0, 0.0, 0.0]"),
    ("io", "backend", "\"robot\""),
    ("io", "sensor_ready_timeout_s", "1.0"),
    ("sim", "plant_fmu", "\"dist/fmi2/KneeRobot.fmu\""),
    ("sim", "leg_fmu", "\"dist/fmi2/PatientLeg.fmu\""),
    ("sim", "plant_parameter_set", "\"identified.ssv\""),
    ("sim.plant_parameters", "m_platform", "5.0"),
    ("sim.leg_parameters", "m_shank", "3.0"),
    (
        "drives",
        "newton_per_volt",
        "[28.4628, 28.4628, 28.4628, 246.6779]",
    ),
    ("safety", "voltage_limit", "9.51"),
    ("safety", "voltage_rate_limit", "500.0"),
    ("safety", "wrench_limit", "[200.0, 400.0, 40.0, 30.0]"),
    ("safety", "q_min", "[0.6537, 0.6474, 0.6502, 0.549]"),
    ("safety", "q_max", "[0.9337, 0.9274, 0.9302, 0.829]"),
    ("safety", "encoder_max_step", "[0.005, 0.005, 0.005, 0.005]"),
    ("safety", "hold_kp", "[27394.2, 27394.2, 27394.2, 255168.2]"),
    ("safety", "hold_kd", "[109.75, 109.75, 109.75, 17927.45]"),
    (
        "safety",
        "hold_gravity",
        "[-36.578, -29.916, -24.49, 231.922]",
    ),
    ("safety", "geometry", "\"paper\""),
    ("safety", "reset_tolerance_m", "0.002"),
    ("daqnavi", "library", "\"libbiodaq.so\""),
    ("daqnavi", "counter_device", "\"PCI-1784,BID#0\""),
    ("daqnavi", "ao_device", "\"PCI-1720,BID#0\""),
    ("daqnavi", "counter_channels", "[0, 1, 2, 3]"),
    ("daqnavi", "ao_channels", "[0, 1, 2, 3]"),
    (
        "daqnavi",
        "metres_per_count",
        "[2e-5, 2e-5, 2e-5, 2.325e-6]",
    ),
    ("daqnavi", "home_m", "[0.6537, 0.6474, 0.6502, 0.549]"),
    ("natnet", "server", "\"192.168.0.10\""),
    ("natnet", "command_port", "1510"),
    ("natnet", "data_port", "1511"),
    ("natnet", "local_address", "\"192.168.0.20\""),
    ("natnet", "multicast", "true"),
    ("natnet", "multicast_group", "\"239.255.42.99\""),
    ("natnet", "version", "\"auto\""),
    ("natnet", "fixed_body_id", "1"),
    ("natnet", "mobile_body_id", "2"),
    ("natnet", "fixed_origin_in_body", "[0.0, 0.0, 0.0]"),
    ("natnet", "mobile_origin_in_body", "[0.0, 0.0, 0.0]"),
    ("natnet", "max_age_s", "0.05"),
    ("netft", "address", "\"192.168.1.1\""),
    ("netft", "port", "49152"),
    ("netft", "counts_per_force", "1000000.0"),
    ("netft", "counts_per_torque", "1000000.0"),
    ("netft", "bias_on_start", "true"),
    (
        "netft",
        "rotation",
        "[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
    ),
    ("netft", "origin_in_platform", "[0.0, 0.0, 0.0]"),
    ("netft", "sign", "1.0"),
    ("netft", "max_age_s", "0.02"),
    ("netft", "max_sequence_gap", "10"),
    ("estop", "file", "\"/tmp/hw_adapter.estop\""),
    ("estop", "di_device", "\"PCI-1784,BID#0\""),
    ("estop", "di_port", "0"),
    ("estop", "di_bit", "0"),
    ("estop", "di_active_high", "false"),
    ("watchdog", "timeout_s", "0.05"),
    ("log", "flush_interval_s", "0.5"),
    ("log", "on_error", "\"stop\""),
    ("control", "enabled", "true"),
    ("control", "socket", "\"/run/hw_adapter/control.sock\""),
    ("control", "max_per_cycle", "4"),
    ("control", "parameter_file", "\"tunables.toml\""),
];

/// The bad values tried: (section, key, value). Several per key where the
/// rules differ (sign, finiteness, magnitude, consistency).
const BAD: &[(&str, &str, &str)] = &[
    ("loop", "period_s", "-0.01"),
    ("loop", "period_s", "nan"),
    ("loop", "period_s", "0.5"),
    ("loop", "fifo_priority", "120"),
    ("loop", "lock_memory", "\"yes\""),
    ("loop", "cpu", "4096"),
    ("controller", "fmu", "\"\""),
    ("controller", "isolation", "\"thread\""),
    ("controller", "step_deadline_s", "0.2"),
    ("controller", "step_deadline_s", "0.0"),
    ("controller.parameters", "avoidance", "nan"),
    ("controller.parameters", "t_s", "0.02"),
    ("reference", "pose", "[0.0, -0.75, 0.0, 0.0]"),
    ("reference", "pose", "[0.0, 0.75, nan, 0.0]"),
    ("reference", "wrench", "[0.0, 900.0, 0.0, 0.0]"),
    ("io", "backend", "\"fpga\""),
    ("io", "sensor_ready_timeout_s", "0.0"),
    ("sim", "plant_fmu", "\"\""),
    ("sim", "leg_fmu", "\"\""),
    ("sim", "plant_parameter_set", "\"\""),
    ("sim.plant_parameters", "m_platform", "inf"),
    ("sim.leg_parameters", "m_shank", "[1.0, 2.0]"),
    (
        "drives",
        "newton_per_volt",
        "[28.4628, -28.4628, 28.4628, 246.6779]",
    ),
    (
        "drives",
        "newton_per_volt",
        "[28.4628, 28.4628, 28.4628, 1e9]",
    ),
    ("safety", "voltage_limit", "10.0"),
    ("safety", "voltage_limit", "nan"),
    ("safety", "voltage_rate_limit", "-500.0"),
    ("safety", "voltage_rate_limit", "inf"),
    ("safety", "wrench_limit", "[200.0, 400.0, 40.0, -30.0]"),
    ("safety", "wrench_limit", "[200.0, inf, 40.0, 30.0]"),
    ("safety", "q_min", "[0.6537, 0.6474, nan, 0.549]"),
    ("safety", "q_max", "[0.9337, 0.9274, 0.9302, 0.5]"),
    ("safety", "encoder_max_step", "[0.005, 0.005, 0.005, 0.5]"),
    (
        "safety",
        "hold_kp",
        "[-27394.2, 27394.2, 27394.2, 255168.2]",
    ),
    ("safety", "hold_kp", "[nan, 27394.2, 27394.2, 255168.2]"),
    ("safety", "hold_kd", "[109.75, -109.75, 109.75, 17927.45]"),
    ("safety", "hold_gravity", "[nan, -29.916, -24.49, 231.922]"),
    (
        "safety",
        "hold_gravity",
        "[-36.578, -29.916, -24.49, 5000.0]",
    ),
    ("safety", "geometry", "\"no-such-robot.toml\""),
    ("safety", "reset_tolerance_m", "0.0"),
    ("safety", "reset_tolerance_m", "0.5"),
    ("daqnavi", "library", "\"\""),
    ("daqnavi", "counter_device", "\"\""),
    ("daqnavi", "ao_device", "\" \""),
    ("daqnavi", "counter_channels", "[0, 1, 1, 3]"),
    ("daqnavi", "ao_channels", "[0, 1, 2, 200]"),
    ("daqnavi", "metres_per_count", "[2e-5, 0.0, 2e-5, 2.325e-6]"),
    ("daqnavi", "home_m", "[0.6537, 0.6474, 0.6502, -0.549]"),
    ("daqnavi", "home_m", "[0.6437, 0.6474, 0.6502, 0.549]"),
    ("natnet", "server", "\"motive-pc\""),
    ("natnet", "command_port", "0"),
    ("natnet", "data_port", "70000"),
    ("natnet", "local_address", "\"192.168.0\""),
    ("natnet", "multicast", "1"),
    ("natnet", "multicast_group", "\"192.168.0.255\""),
    ("natnet", "version", "\"2.9\""),
    ("natnet", "fixed_body_id", "2"),
    ("natnet", "mobile_body_id", "\"two\""),
    ("natnet", "fixed_origin_in_body", "[0.0, 5.0, 0.0]"),
    ("natnet", "mobile_origin_in_body", "[0.0, nan, 0.0]"),
    ("natnet", "max_age_s", "0.005"),
    ("netft", "address", "\"\""),
    ("netft", "port", "0"),
    ("netft", "counts_per_force", "0.0"),
    ("netft", "counts_per_torque", "-1000000.0"),
    ("netft", "bias_on_start", "\"no\""),
    (
        "netft",
        "rotation",
        "[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]",
    ),
    ("netft", "origin_in_platform", "[0.0, 0.0, inf]"),
    ("netft", "sign", "0.5"),
    ("netft", "max_age_s", "2.0"),
    ("netft", "max_sequence_gap", "-1"),
    ("estop", "file", "\"\""),
    ("estop", "di_device", "\"\""),
    ("estop", "di_port", "300"),
    ("estop", "di_bit", "8"),
    ("estop", "di_active_high", "\"low\""),
    ("watchdog", "timeout_s", "0.02"),
    ("watchdog", "timeout_s", "0.5"),
    ("watchdog", "timeout_s", "0.055"),
    ("log", "flush_interval_s", "5.0"),
    ("log", "flush_interval_s", "0.015"),
    ("log", "on_error", "\"ignore\""),
    ("control", "enabled", "\"yes\""),
    ("control", "socket", "\"\""),
    ("control", "max_per_cycle", "0"),
    ("control", "max_per_cycle", "64"),
    ("control", "parameter_file", "\"\""),
];

fn render(replace: Option<(&str, &str, &str)>) -> String {
    let mut sections: Vec<&str> = Vec::new();
    for (s, _, _) in BASE {
        if !sections.contains(s) {
            sections.push(s);
        }
    }
    let mut text = String::new();
    for s in sections {
        text.push_str(&format!("[{s}]\n"));
        let mut replaced = false;
        for (sec, key, value) in BASE.iter().filter(|(sec, _, _)| *sec == s) {
            let value = match replace {
                Some((rs, rk, rv)) if rs == *sec && rk == *key => {
                    replaced = true;
                    rv
                }
                _ => value,
            };
            text.push_str(&format!("{key} = {value}\n"));
        }
        if let Some((rs, rk, rv)) = replace {
            if rs == s && !replaced {
                text.push_str(&format!("{rk} = {rv}\n"));
            }
        }
    }
    text
}

fn dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("config-table");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The loader's message with the file name replaced and TOML's source
/// excerpt folded into one line.
fn message(path: &std::path::Path, e: &str) -> String {
    let shown = path.display().to_string();
    let lines: Vec<&str> = e
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty()
                && !l.starts_with('|')
                && !l.chars().next().is_some_and(|c| c.is_ascii_digit())
        })
        .collect();
    lines.join(" ").replace(&shown, "FILE").replace('|', "\\|")
}

fn table() -> String {
    let mut out = String::from("| key | bad value tried | message |\n|---|---|---|\n");
    for (i, &(s, k, v)) in BAD.iter().enumerate() {
        let p = dir().join(format!("bad-{i}.toml"));
        std::fs::write(&p, render(Some((s, k, v)))).unwrap();
        let e = match Config::from_file(&p) {
            Ok(_) => panic!("{s}.{k} = {v} was accepted"),
            Err(e) => e.to_string(),
        };
        out.push_str(&format!(
            "| `{s}.{k}` | `{}` | {} |\n",
            v.replace('|', "\\|"),
            message(&p, &e)
        ));
    }
    out
}

#[test]
fn the_complete_configuration_is_valid() {
    let p = dir().join("complete.toml");
    std::fs::write(&p, render(None)).unwrap();
    let cfg = Config::from_file(&p).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(cfg.watchdog.timeout_s, 0.05);
}

/// The keys of a loaded configuration as the loader's schema has them
/// (serialised back), FMU parameter tables counted as one key each.
fn schema_keys(v: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Object(m) if !prefix.ends_with("parameters") => {
            for (k, v) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                schema_keys(v, &p, out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

#[test]
fn every_key_of_the_schema_is_in_the_complete_configuration_and_has_a_bad_value() {
    let p = dir().join("complete-keys.toml");
    std::fs::write(&p, render(None)).unwrap();
    let cfg = Config::from_file(&p).unwrap();
    let mut keys = Vec::new();
    schema_keys(&serde_json::to_value(&cfg).unwrap(), "", &mut keys);
    let keys: Vec<String> = keys
        .into_iter()
        .filter(|k| k != "base_dir" && k != "source")
        .collect();
    assert!(keys.len() > 60, "{keys:?}");
    let tried = |key: &str| {
        BAD.iter().any(|(s, k, _)| {
            let full = format!("{s}.{k}");
            full == key || (key.ends_with("parameters") && s == &key)
        })
    };
    for key in &keys {
        let in_base = BASE.iter().any(|(s, k, _)| {
            format!("{s}.{k}") == *key || (key.ends_with("parameters") && s == key)
        });
        assert!(in_base, "the complete configuration lacks {key}");
        assert!(tried(key), "no bad value tried for {key}");
    }
}

#[test]
fn every_bad_value_names_its_key_and_the_readme_table_is_current() {
    let t = table();
    for ((s, k, _), line) in BAD.iter().zip(t.lines().skip(2)) {
        let msg = line.rsplit(" | ").next().unwrap_or("");
        let section = s.split('.').next().unwrap();
        assert!(
            msg.contains(k) || msg.contains(section) || msg.contains("line"),
            "{s}.{k}: the message names neither the key nor its place: {msg}"
        );
    }
    let readme = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let (begin, end) = (
        "<!-- config-errors:begin -->\n",
        "<!-- config-errors:end -->",
    );
    let block = |text: &str| {
        let a = text
            .find(begin)
            .expect("README has the config-errors markers")
            + begin.len();
        let b = text
            .find(end)
            .expect("README has the config-errors end marker");
        (a, b)
    };
    let mut text = std::fs::read_to_string(&readme).unwrap();
    if std::env::var_os("UPDATE_CONFIG_TABLE").is_some() {
        let (a, b) = block(&text);
        text = format!("{}{t}{}", &text[..a], &text[b..]);
        std::fs::write(&readme, &text).unwrap();
    }
    let (a, b) = block(&text);
    assert_eq!(
        &text[a..b],
        t,
        "hw_adapter/README.md's config table is stale: rerun with UPDATE_CONFIG_TABLE=1"
    );
}
