//! Options against the avoid/return chatter of Algorithm 1 (not in the
//! paper; off by default).
//!
//! Under a sustained push the admittance holds `X_a` on the `Omega_lim`
//! boundary (the gate `ext_pin` toggles), so `minOmega_a > Omega_lim` holds
//! every other cycle. As printed, the returning branch then undoes the
//! avoidance as soon as the measured pose is clear, which drives `X_c` back
//! below `Omega_lim`, and the avoiding branch starts over: a limit cycle of
//! avoid / return runs through the whole push, each unit of Δι moving the
//! limb's force by `Kp v_d t_s` and each reversal adding the derivative
//! term's jump `Kd 2 v_d`.
//!
//! - [`AntiChatterMode::Hysteresis`]: the returning branch needs
//!   `minOmega_a > Omega_lim + band` and `minOmega_c > Omega_lim + band`,
//!   i.e. the reference and the measured pose must be clear of the
//!   threshold by a band before the avoidance is undone. The avoiding
//!   branch is unchanged (`minOmega_c < Omega_lim`), so the protection is
//!   the published one.
//! - [`AntiChatterMode::Dwell`]: the returning branch waits until no
//!   avoiding move was made for `dwell_cycles` cycles.

use crate::params::{finite, ParamError};

/// Largest accepted hysteresis band (deg): Omega_ij lies in [0, 90].
pub const MAX_BAND_DEG: f64 = 45.0;
/// Largest accepted dwell (cycles): ten minutes at 100 Hz.
pub const MAX_DWELL_CYCLES: u32 = 60_000;

/// Which rule, if any, holds back the returning branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AntiChatterMode {
    /// Algorithm 1 as published.
    #[default]
    Off,
    /// Return only while `minOmega_a` and `minOmega_c` > `Omega_lim + band_deg`.
    Hysteresis,
    /// Return only after `dwell_cycles` cycles without an avoiding move.
    Dwell,
}

impl AntiChatterMode {
    pub const ALL: [AntiChatterMode; 3] = [
        AntiChatterMode::Off,
        AntiChatterMode::Hysteresis,
        AntiChatterMode::Dwell,
    ];

    /// The name used in parameter files and commands.
    pub fn label(self) -> &'static str {
        match self {
            AntiChatterMode::Off => "off",
            AntiChatterMode::Hysteresis => "hysteresis",
            AntiChatterMode::Dwell => "dwell",
        }
    }

    /// The FMU's Integer code (0 off, 1 hysteresis, 2 dwell).
    pub fn code(self) -> i32 {
        match self {
            AntiChatterMode::Off => 0,
            AntiChatterMode::Hysteresis => 1,
            AntiChatterMode::Dwell => 2,
        }
    }

    pub fn from_code(code: i32) -> Option<AntiChatterMode> {
        AntiChatterMode::ALL.into_iter().find(|m| m.code() == code)
    }

    pub fn from_label(s: &str) -> Option<AntiChatterMode> {
        AntiChatterMode::ALL.into_iter().find(|m| m.label() == s)
    }
}

/// Default hysteresis band (deg).
pub const DEFAULT_BAND_DEG: f64 = 0.5;
/// Default dwell (cycles).
pub const DEFAULT_DWELL_CYCLES: u32 = 50;

/// The anti-chatter option: the rule and both rules' settings (each kept
/// while another rule is selected, so switching back restores it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AntiChatter {
    pub mode: AntiChatterMode,
    /// Hysteresis band above `Omega_lim` (deg), `(0, 45]`.
    pub band_deg: f64,
    /// Dwell after an avoiding move (cycles), `1..=60000`.
    pub dwell_cycles: u32,
}

impl Default for AntiChatter {
    fn default() -> Self {
        AntiChatter {
            mode: AntiChatterMode::Off,
            band_deg: DEFAULT_BAND_DEG,
            dwell_cycles: DEFAULT_DWELL_CYCLES,
        }
    }
}

impl AntiChatter {
    /// The published algorithm.
    pub const OFF: AntiChatter = AntiChatter {
        mode: AntiChatterMode::Off,
        band_deg: DEFAULT_BAND_DEG,
        dwell_cycles: DEFAULT_DWELL_CYCLES,
    };

    pub fn validate(&self) -> Result<(), ParamError> {
        let name = "anti_chatter_band";
        if !(finite(name, self.band_deg)? > 0.0 && self.band_deg <= MAX_BAND_DEG) {
            return Err(ParamError::OutOfRange {
                name,
                value: self.band_deg,
                min: 0.0,
                max: MAX_BAND_DEG,
            });
        }
        if self.dwell_cycles == 0 || self.dwell_cycles > MAX_DWELL_CYCLES {
            return Err(ParamError::OutOfRange {
                name: "anti_chatter_dwell",
                value: f64::from(self.dwell_cycles),
                min: 1.0,
                max: f64::from(MAX_DWELL_CYCLES),
            });
        }
        Ok(())
    }

    /// Whether the returning branch may run this cycle (`min_omega_c`:
    /// `minOmega_c`, `None` without a valid measured pose).
    #[inline]
    pub fn allows_return(
        &self,
        min_omega_a: f64,
        min_omega_c: f64,
        omega_lim_deg: f64,
        cycles_since_avoiding: u32,
    ) -> bool {
        match self.mode {
            AntiChatterMode::Off => min_omega_a > omega_lim_deg,
            AntiChatterMode::Hysteresis => {
                let clear = omega_lim_deg + self.band_deg;
                min_omega_a > clear && min_omega_c > clear
            }
            AntiChatterMode::Dwell => {
                min_omega_a > omega_lim_deg && cycles_since_avoiding >= self.dwell_cycles
            }
        }
    }
}
