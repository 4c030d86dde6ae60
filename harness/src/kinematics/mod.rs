//! What `harness kinematics` writes about the robot model (computed by
//! [`robot`]): the `--json` reports as serde structs ([`json`]), the
//! human-readable lines ([`text`]) and a singularity map's CSV and heat map
//! ([`map`]).

pub mod json;
pub mod map;
pub mod text;
