//! Runs the controller FMU live at 100 Hz against the robot's I/O or the
//! plant FMU in real time.
//!
//! The loop (`runner`) reads the sensors through one `Backend` (`sim`, or
//! `robot_io` over `daqnavi` + `natnet` + `netft`), lets the `safety` layer
//! judge every reading and command, steps the controller FMU (`controller`
//! over `model` / `fmu`), writes the drives and logs the cycle (`csvlog`).
//! `live` takes parameter changes from the control socket to the loop.
//! `loopback` holds the wire-format test servers (NatNet, RDT) that the tests
//! and the `hw_adapter loopback` command use.

pub mod backend;
pub mod config;
pub mod controller;
pub mod csvlog;
pub mod daqnavi;
pub mod fmu;
pub mod isolation;
pub mod live;
pub mod loopback;
pub mod model;
pub mod natnet;
pub mod netft;
pub mod robot_io;
pub mod rt;
pub mod runner;
pub mod safety;
pub mod session;
pub mod sim;
pub mod udp;
pub mod validate;
pub mod watchdog;
