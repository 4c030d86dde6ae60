//! Every configuration value is checked when the file is loaded, before
//! anything is opened: finite, of the right sign, of a plausible magnitude,
//! and consistent with the others (limits inside the card's range, watchdog
//! times against the loop period, the reference inside the limits). A
//! rejected value is reported with its key, its value and what is allowed.
//!
//! What only the controller FMU knows (its `t_s`, its PD gains, its force
//! per volt) is checked against this file when the FMU is opened
//! (`session::check_controller`).

use std::f64::consts::FRAC_PI_2;
use std::net::{IpAddr, Ipv4Addr};
use std::path::Path;

use crate::config::{Backend, Config, ConfigError};

/// The analog output card's range (PCI-1720, V_Neg10To10).
pub const CARD_RANGE_V: f64 = 10.0;

/// A rejected value: its key, the value as given, and what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    pub field: String,
    pub value: String,
    pub allowed: String,
}

impl Invalid {
    pub fn new(field: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        Invalid {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    pub fn at(self, path: &Path) -> ConfigError {
        ConfigError::Invalid {
            path: path.into(),
            field: self.field,
            value: self.value,
            allowed: self.allowed,
        }
    }
}

type Check = Result<(), Invalid>;

/// Bounds of a real value; `open` ends exclude the bound itself.
#[derive(Clone, Copy)]
struct Range {
    lo: f64,
    lo_open: bool,
    hi: f64,
    hi_open: bool,
    unit: &'static str,
}

const fn closed(lo: f64, hi: f64, unit: &'static str) -> Range {
    Range {
        lo,
        lo_open: false,
        hi,
        hi_open: false,
        unit,
    }
}

const fn positive(hi: f64, unit: &'static str) -> Range {
    Range {
        lo: 0.0,
        lo_open: true,
        hi,
        hi_open: false,
        unit,
    }
}

impl Range {
    fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.lo_open {
                v > self.lo
            } else {
                v >= self.lo
            })
            && (if self.hi_open {
                v < self.hi
            } else {
                v <= self.hi
            })
    }
    fn text(&self) -> String {
        format!(
            "must be finite and in {}{}, {}{} {}",
            if self.lo_open { "(" } else { "[" },
            num(self.lo),
            num(self.hi),
            if self.hi_open { ")" } else { "]" },
            self.unit
        )
        .trim_end()
        .to_string()
    }
}

/// A bound as a person writes it (derived bounds are rounded to 0.1 mV, 1 mN, ...).
fn num(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn real(field: &str, v: f64, r: Range) -> Check {
    if r.contains(v) {
        Ok(())
    } else {
        Err(Invalid::new(field, v, r.text()))
    }
}

fn reals(field: &str, v: &[f64], r: Range) -> Check {
    for (i, &x) in v.iter().enumerate() {
        real(&format!("{field}[{i}]"), x, r)?;
    }
    Ok(())
}

fn not_empty(field: &str, v: &str) -> Check {
    if v.trim().is_empty() {
        Err(Invalid::new(field, format!("{v:?}"), "must not be empty"))
    } else {
        Ok(())
    }
}

fn ip(field: &str, v: &str) -> Check {
    v.parse::<IpAddr>()
        .map(|_| ())
        .map_err(|_| Invalid::new(field, format!("{v:?}"), "must be an IP address"))
}

fn port(field: &str, v: u16) -> Check {
    if v == 0 {
        Err(Invalid::new(field, v, "must be a port in 1..=65535"))
    } else {
        Ok(())
    }
}

/// Whether `v` is a whole number of periods (within rounding of the text).
fn whole_periods(v: f64, period: f64) -> bool {
    let n = v / period;
    (n - n.round()).abs() < 1e-6 && n.round() >= 1.0
}

/// Checks every value of `cfg` (see the module documentation).
pub fn check(cfg: &Config) -> Check {
    let l = &cfg.r#loop;
    real("loop.period_s", l.period_s, closed(0.0005, 0.1, "s"))?;
    let period = l.period_s;
    if !(0..=99).contains(&l.fifo_priority) {
        return Err(Invalid::new(
            "loop.fifo_priority",
            l.fifo_priority,
            "must be 0 (SCHED_OTHER) or a SCHED_FIFO priority 1..=99",
        ));
    }
    if let Some(c) = l.cpu {
        if c >= libc::CPU_SETSIZE as usize {
            return Err(Invalid::new(
                "loop.cpu",
                c,
                format!("must be a CPU number below {}", libc::CPU_SETSIZE),
            ));
        }
    }

    let c = &cfg.controller;
    if c.fmu.as_os_str().is_empty() {
        return Err(Invalid::new("controller.fmu", "\"\"", "must name a .fmu"));
    }
    if let Some(d) = c.step_deadline_s {
        real(
            "controller.step_deadline_s",
            d,
            Range {
                lo: 0.0,
                lo_open: true,
                hi: 10.0 * period,
                hi_open: false,
                unit: "s (at most 10 loop periods)",
            },
        )?;
    }
    parameters("controller.parameters", &c.parameters)?;
    if let Some(t) = c.parameters.get("t_s") {
        let ts = t.as_float().or_else(|| t.as_integer().map(|i| i as f64));
        if ts.is_none_or(|ts| (ts - period).abs() > 1e-9 * period) {
            return Err(Invalid::new(
                "controller.parameters.t_s",
                toml_text(t),
                format!("must equal loop.period_s = {period} s (the controller steps once per loop cycle)"),
            ));
        }
    }

    let r = &cfg.reference;
    real("reference.pose[0]", r.pose[0], closed(-0.5, 0.5, "m (x)"))?;
    real("reference.pose[1]", r.pose[1], positive(2.0, "m (z)"))?;
    for i in 2..4 {
        real(
            &format!("reference.pose[{i}]"),
            r.pose[i],
            closed(-FRAC_PI_2, FRAC_PI_2, "rad"),
        )?;
    }

    let npv = &cfg.drives.newton_per_volt;
    reals("drives.newton_per_volt", npv, positive(10_000.0, "N/V"))?;

    let s = &cfg.safety;
    real(
        "safety.voltage_limit",
        s.voltage_limit,
        Range {
            lo: 0.0,
            lo_open: true,
            hi: CARD_RANGE_V,
            hi_open: true,
            unit: "V (inside the analog output card's +-10 V range)",
        },
    )?;
    // More than the card's whole span per cycle would make the limit void.
    let max_rate = 2.0 * CARD_RANGE_V / period;
    real(
        "safety.voltage_rate_limit",
        s.voltage_rate_limit,
        positive(max_rate, "V/s (20 V per loop period)"),
    )?;
    reals(
        "safety.wrench_limit",
        &s.wrench_limit[..2],
        positive(5000.0, "N"),
    )?;
    for i in 2..4 {
        real(
            &format!("safety.wrench_limit[{i}]"),
            s.wrench_limit[i],
            positive(500.0, "N m"),
        )?;
    }
    for (i, &w) in r.wrench.iter().enumerate() {
        let f = format!("reference.wrench[{i}]");
        if !w.is_finite() || w.abs() > s.wrench_limit[i] {
            return Err(Invalid::new(
                f,
                w,
                format!(
                    "must be finite and within safety.wrench_limit[{i}] = +-{}",
                    s.wrench_limit[i]
                ),
            ));
        }
    }
    reals("safety.q_min", &s.q_min, positive(2.0, "m"))?;
    reals("safety.q_max", &s.q_max, positive(2.0, "m"))?;
    for i in 0..4 {
        if s.q_min[i] >= s.q_max[i] {
            return Err(Invalid::new(
                format!("safety.q_max[{i}]"),
                s.q_max[i],
                format!("must be above safety.q_min[{i}] = {}", s.q_min[i]),
            ));
        }
    }
    reals(
        "safety.encoder_max_step",
        &s.encoder_max_step,
        positive(0.05, "m per cycle"),
    )?;
    // The hold's gains have the controller's sign (positive PD gains; the
    // FMU's own Kp/Kd are compared when it is opened): a negative gain
    // drives the robot away from the held pose.
    reals("safety.hold_kp", &s.hold_kp, positive(1e7, "N/m"))?;
    reals("safety.hold_kd", &s.hold_kd, positive(1e6, "N s/m"))?;
    if let Some(g) = &s.hold_gravity {
        for i in 0..4 {
            let most = npv[i] * s.voltage_limit;
            real(
                &format!("safety.hold_gravity[{i}]"),
                g[i],
                closed(
                    -most,
                    most,
                    "N (what the drive gives at safety.voltage_limit)",
                ),
            )?;
        }
    }
    if !matches!(s.geometry.as_str(), "paper" | "earlier")
        && !cfg.resolve(Path::new(&s.geometry)).is_file()
    {
        return Err(Invalid::new(
            "safety.geometry",
            format!("{:?}", s.geometry),
            "must be \"paper\", \"earlier\" or an existing robot TOML file",
        ));
    }
    real(
        "safety.reset_tolerance_m",
        s.reset_tolerance_m,
        positive(0.05, "m"),
    )?;

    real(
        "io.sensor_ready_timeout_s",
        cfg.io.sensor_ready_timeout_s,
        closed(period, 10.0, "s (one loop period to 10 s)"),
    )?;
    match cfg.io.backend {
        Backend::Sim if cfg.sim.is_none() => return Err(missing("sim", "sim")),
        Backend::Robot => {
            for (present, section) in [
                (cfg.daqnavi.is_some(), "daqnavi"),
                (cfg.natnet.is_some(), "natnet"),
                (cfg.netft.is_some(), "netft"),
            ] {
                if !present {
                    return Err(missing("robot", section));
                }
            }
        }
        Backend::Sim => {}
    }
    if let Some(sim) = &cfg.sim {
        parameters("sim.plant_parameters", &sim.plant_parameters)?;
        if sim
            .plant_parameter_set
            .as_ref()
            .is_some_and(|p| p.as_os_str().is_empty())
        {
            return Err(Invalid::new(
                "sim.plant_parameter_set",
                "\"\"",
                "must name an .ssv file",
            ));
        }
        parameters("sim.leg_parameters", &sim.leg_parameters)?;
        if sim.plant_fmu.as_os_str().is_empty() {
            return Err(Invalid::new("sim.plant_fmu", "\"\"", "must name a .fmu"));
        }
        if sim.leg_fmu.as_os_str().is_empty() {
            return Err(Invalid::new("sim.leg_fmu", "\"\"", "must name a .fmu"));
        }
    }

    if let Some(d) = &cfg.daqnavi {
        if d.library.as_os_str().is_empty() {
            return Err(Invalid::new(
                "daqnavi.library",
                "\"\"",
                "must name libbiodaq.so",
            ));
        }
        not_empty("daqnavi.counter_device", &d.counter_device)?;
        not_empty("daqnavi.ao_device", &d.ao_device)?;
        // bdaqctrl.h: MAX_CNTR_CH_COUNT 8, MAX_AO_CH_COUNT 128.
        let distinct = |c: &[i32; 4]| (0..4).all(|i| (i + 1..4).all(|j| c[i] != c[j]));
        if !distinct(&d.counter_channels)
            || d.counter_channels.iter().any(|&c| !(0..8).contains(&c))
        {
            return Err(Invalid::new(
                "daqnavi.counter_channels",
                format!("{:?}", d.counter_channels),
                "must be four distinct channels 0..=7",
            ));
        }
        if !distinct(&d.ao_channels) || d.ao_channels.iter().any(|&c| !(0..128).contains(&c)) {
            return Err(Invalid::new(
                "daqnavi.ao_channels",
                format!("{:?}", d.ao_channels),
                "must be four distinct channels 0..=127",
            ));
        }
        for (i, &m) in d.metres_per_count.iter().enumerate() {
            if !(m.is_finite() && m != 0.0 && m.abs() <= 1e-3) {
                return Err(Invalid::new(
                    format!("daqnavi.metres_per_count[{i}]"),
                    m,
                    "must be finite, non-zero (the sign sets the direction) and at most 1e-3 m per count",
                ));
            }
        }
        reals("daqnavi.home_m", &d.home_m, positive(2.0, "m"))?;
        // The counters are reset at the homing position: the first reading
        // is home_m, and outside the joint range it would latch joint_range
        // in the first cycle, for good.
        for i in 0..4 {
            let (lo, hi) = (s.q_min[i], s.q_max[i]);
            if !(lo..=hi).contains(&d.home_m[i]) {
                return Err(Invalid::new(
                    format!("daqnavi.home_m[{i}]"),
                    d.home_m[i],
                    format!(
                        "must lie within safety.q_min[{i}] = {lo} and safety.q_max[{i}] = {hi} m \
                         (the first reading is the homing position)"
                    ),
                ));
            }
        }
    }

    if let Some(n) = &cfg.natnet {
        ip("natnet.server", &n.server)?;
        port("natnet.command_port", n.command_port)?;
        port("natnet.data_port", n.data_port)?;
        ip("natnet.local_address", &n.local_address)?;
        match n.multicast_group.parse::<Ipv4Addr>() {
            Ok(g) if g.is_multicast() => {}
            _ => {
                return Err(Invalid::new(
                    "natnet.multicast_group",
                    format!("{:?}", n.multicast_group),
                    "must be an IPv4 multicast group (224.0.0.0/4), e.g. 239.255.42.99",
                ))
            }
        }
        if n.version != "auto" && crate::natnet::parse_version(&n.version).is_none() {
            return Err(Invalid::new(
                "natnet.version",
                format!("{:?}", n.version),
                "must be \"auto\" or 3.x / 4.x, e.g. \"4.1\"",
            ));
        }
        if n.fixed_body_id == n.mobile_body_id {
            return Err(Invalid::new(
                "natnet.mobile_body_id",
                n.mobile_body_id,
                format!(
                    "must differ from natnet.fixed_body_id = {}",
                    n.fixed_body_id
                ),
            ));
        }
        reals(
            "natnet.fixed_origin_in_body",
            &n.fixed_origin_in_body,
            closed(-1.0, 1.0, "m"),
        )?;
        reals(
            "natnet.mobile_origin_in_body",
            &n.mobile_origin_in_body,
            closed(-1.0, 1.0, "m"),
        )?;
        real(
            "natnet.max_age_s",
            n.max_age_s,
            closed(period, 1.0, "s (at least one loop.period_s)"),
        )?;
    }

    if let Some(f) = &cfg.netft {
        ip("netft.address", &f.address)?;
        port("netft.port", f.port)?;
        real(
            "netft.counts_per_force",
            f.counts_per_force,
            positive(1e9, "counts/N"),
        )?;
        real(
            "netft.counts_per_torque",
            f.counts_per_torque,
            positive(1e9, "counts/(N m)"),
        )?;
        let rot = &f.rotation;
        for (i, row) in rot.iter().enumerate() {
            reals(&format!("netft.rotation[{i}]"), row, closed(-1.0, 1.0, ""))?;
        }
        // A rotation: orthonormal rows, determinant +1.
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let det = rot[0][0] * (rot[1][1] * rot[2][2] - rot[1][2] * rot[2][1])
            - rot[0][1] * (rot[1][0] * rot[2][2] - rot[1][2] * rot[2][0])
            + rot[0][2] * (rot[1][0] * rot[2][1] - rot[1][1] * rot[2][0]);
        let orthonormal = (0..3).all(|i| {
            (0..3).all(|j| (dot(&rot[i], &rot[j]) - if i == j { 1.0 } else { 0.0 }).abs() < 1e-6)
        });
        if !orthonormal || (det - 1.0).abs() > 1e-6 {
            return Err(Invalid::new(
                "netft.rotation",
                format!("{rot:?}"),
                "must be a rotation matrix (orthonormal rows, determinant +1)",
            ));
        }
        reals(
            "netft.origin_in_platform",
            &f.origin_in_platform,
            closed(-1.0, 1.0, "m"),
        )?;
        if f.sign != 1.0 && f.sign != -1.0 {
            return Err(Invalid::new("netft.sign", f.sign, "must be 1.0 or -1.0"));
        }
        real(
            "netft.max_age_s",
            f.max_age_s,
            closed(period, 1.0, "s (at least one loop.period_s)"),
        )?;
        if f.max_sequence_gap > 10_000 {
            return Err(Invalid::new(
                "netft.max_sequence_gap",
                f.max_sequence_gap,
                "must be at most 10000 records",
            ));
        }
    }

    let e = &cfg.estop;
    if let Some(file) = &e.file {
        if file.as_os_str().is_empty() {
            return Err(Invalid::new("estop.file", "\"\"", "must name a file"));
        }
    }
    if let Some(dev) = &e.di_device {
        not_empty("estop.di_device", dev)?;
    }
    if !(0..=255).contains(&e.di_port) {
        return Err(Invalid::new(
            "estop.di_port",
            e.di_port,
            "must be a port 0..=255",
        ));
    }
    if !(0..=7).contains(&e.di_bit) {
        return Err(Invalid::new(
            "estop.di_bit",
            e.di_bit,
            "must be a bit 0..=7",
        ));
    }

    let w = &cfg.watchdog;
    real(
        "watchdog.timeout_s",
        w.timeout_s,
        closed(3.0 * period, 0.1, "s (3 loop periods to 0.1 s)"),
    )?;
    if !whole_periods(w.timeout_s, period) {
        return Err(Invalid::new(
            "watchdog.timeout_s",
            w.timeout_s,
            format!("must be a whole number of loop periods ({period} s)"),
        ));
    }
    real(
        "log.flush_interval_s",
        cfg.log.flush_interval_s,
        closed(period, 1.0, "s (one loop period to 1 s)"),
    )?;
    if !whole_periods(cfg.log.flush_interval_s, period) {
        return Err(Invalid::new(
            "log.flush_interval_s",
            cfg.log.flush_interval_s,
            format!("must be a whole number of loop periods ({period} s)"),
        ));
    }
    let c = &cfg.control;
    if !(1..=MAX_CHANGES_PER_CYCLE).contains(&c.max_per_cycle) {
        return Err(Invalid::new(
            "control.max_per_cycle",
            c.max_per_cycle,
            format!(
                "must be 1..={MAX_CHANGES_PER_CYCLE} (each change is one exchange with the \
                 controller inside the cycle's deadline)"
            ),
        ));
    }
    if let Some(p) = &c.socket {
        let len = p.as_os_str().len();
        if len == 0 || len > MAX_SOCKET_PATH {
            return Err(Invalid::new(
                "control.socket",
                format!("{:?}", p.display().to_string()),
                format!("must be a path of 1..={MAX_SOCKET_PATH} bytes (a Unix socket address)"),
            ));
        }
    }
    if c.parameter_file
        .as_ref()
        .is_some_and(|p| p.as_os_str().is_empty())
    {
        return Err(Invalid::new(
            "control.parameter_file",
            "\"\"",
            "must name a TOML file of NAME = value tunables",
        ));
    }
    Ok(())
}

/// The longest Unix socket path (sockaddr_un's sun_path holds 108 bytes
/// with the terminating NUL).
pub const MAX_SOCKET_PATH: usize = 107;

/// Most live parameter changes applied in one cycle.
pub const MAX_CHANGES_PER_CYCLE: usize = 16;

/// FMU parameter overrides: numbers (finite), booleans or strings.
fn parameters(table: &str, t: &toml::Table) -> Check {
    for (name, v) in t {
        let field = format!("{table}.{name}");
        match v {
            toml::Value::Float(x) if !x.is_finite() => {
                return Err(Invalid::new(field, x, "must be finite"));
            }
            toml::Value::Float(_)
            | toml::Value::Integer(_)
            | toml::Value::Boolean(_)
            | toml::Value::String(_) => {}
            other => {
                return Err(Invalid::new(
                    field,
                    toml_text(other),
                    "must be a number, a boolean or a string",
                ))
            }
        }
    }
    Ok(())
}

/// A TOML value as it would be written in the file.
fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => x.to_string(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) => format!("{s:?}"),
        toml::Value::Array(_) => "an array".into(),
        toml::Value::Table(_) => "a table".into(),
        toml::Value::Datetime(_) => "a date".into(),
    }
}

fn missing(backend: &str, section: &str) -> Invalid {
    Invalid::new(
        format!("[{section}]"),
        "(absent)",
        format!("backend `{backend}` needs a [{section}] section"),
    )
}
