//! The real robot's backend: DAQNavi encoders and drives, NatNet motion
//! capture, Net F/T wrench, and the e-stop (digital input and/or file).

use std::path::PathBuf;
use std::time::Instant;

use crate::backend::{Backend, Reading};
use crate::config::Config;
use crate::daqnavi::DaqNavi;
use crate::natnet::NatNetClient;
use crate::netft::NetFtClient;
use crate::safety::Fault;

#[derive(Debug, thiserror::Error)]
pub enum RobotIoError {
    #[error("daqnavi: {0}")]
    Daq(#[from] crate::daqnavi::ffi::DaqError),
    #[error(transparent)]
    NatNet(#[from] crate::natnet::NatNetError),
    #[error(transparent)]
    NetFt(#[from] crate::netft::NetFtError),
    #[error("config: the robot backend needs [{0}]")]
    Missing(&'static str),
}

impl RobotIoError {
    /// The fault this setup error stands for in the summary.
    pub fn fault(&self) -> Fault {
        match self {
            RobotIoError::Daq(
                e @ (crate::daqnavi::ffi::DaqError::Load { .. }
                | crate::daqnavi::ffi::DaqError::Symbol { .. }
                | crate::daqnavi::ffi::DaqError::NoTable
                | crate::daqnavi::ffi::DaqError::MissingEntry { .. }),
            ) => Fault::VendorLibrary {
                detail: e.to_string(),
            },
            RobotIoError::Daq(e) => Fault::EncoderRead {
                detail: e.to_string(),
            },
            e => Fault::SensorSetup {
                detail: e.to_string(),
            },
        }
    }
}

/// The e-stop file: active while it exists.
pub struct EStopFile(pub Option<PathBuf>);

impl EStopFile {
    pub fn active(&self) -> bool {
        self.0.as_ref().is_some_and(|p| p.exists())
    }
}

pub struct RobotIo {
    daq: DaqNavi,
    mocap: NatNetClient,
    ft: NetFtClient,
    estop_file: EStopFile,
}

impl RobotIo {
    pub fn open(cfg: &Config) -> Result<RobotIo, RobotIoError> {
        let d = cfg
            .daqnavi
            .as_ref()
            .ok_or(RobotIoError::Missing("daqnavi"))?;
        let n = cfg.natnet.as_ref().ok_or(RobotIoError::Missing("natnet"))?;
        let f = cfg.netft.as_ref().ok_or(RobotIoError::Missing("netft"))?;
        let lib = if d.library.components().count() > 1 {
            cfg.resolve(&d.library)
        } else {
            d.library.clone()
        };
        let daq = DaqNavi::open(d, &lib, cfg.safety.encoder_max_step, &cfg.estop)?;
        let mocap = NatNetClient::connect(n)?;
        let ft = NetFtClient::start(f)?;
        Ok(RobotIo {
            daq,
            mocap,
            ft,
            estop_file: EStopFile(cfg.estop.file.as_ref().map(|p| cfg.resolve(p))),
        })
    }
}

impl Backend for RobotIo {
    fn name(&self) -> &'static str {
        "robot"
    }
    fn read(&mut self, _t: f64) -> Reading {
        let now = Instant::now();
        Reading {
            q_c: self.daq.read_encoders(),
            x_c: self.mocap.poll(now),
            f_c: self.ft.poll(now),
        }
    }
    fn read_before_start(&mut self) -> Option<Reading> {
        // Streams that are not yet flowing (the first NatNet frame or RDT
        // record after the start request) are what the start waits for.
        Some(self.read(0.0))
    }
    fn write(&mut self, volts: [f64; 4]) -> Result<(), Fault> {
        self.daq.write_volts(volts).map_err(|e| Fault::DriveWrite {
            detail: e.to_string(),
        })
    }
    fn drives_hardware(&self) -> bool {
        true
    }
    fn estop_active(&mut self) -> bool {
        self.daq.estop_input().unwrap_or(false) || self.estop_file.active()
    }
    fn statistics(&self) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        m.insert(
            "natnet_version".into(),
            self.mocap.version().to_string().into(),
        );
        m.insert("natnet_frames".into(), self.mocap.frames_received.into());
        m.insert(
            "natnet_malformed".into(),
            self.mocap.frames_malformed.into(),
        );
        m.insert("rdt_records".into(), self.ft.records_received.into());
        m.insert("rdt_lost".into(), self.ft.records_lost.into());
        m.insert("rdt_malformed".into(), self.ft.records_malformed.into());
        let (v, r) = self.daq.library_version();
        m.insert("daqnavi_version".into(), format!("0x{v:X}.{r}").into());
        m
    }
}
