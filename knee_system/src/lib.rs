//! The closed loop of the paper's knee-rotation experiment, wired once: as
//! `dist/systems/knee_rotation.ssp`, an SSP 1.0 archive of the project's
//! FMI 2 FMUs, and as the same system of the models those FMUs are built
//! from, linked into the program ([`in_process_system`]).
//!
//! Components `controller` (AdmittanceController), `robot` (KneeRobot) and
//! `leg` (PatientLeg), connected per the FMU interface spec: the robot's
//! sensor outputs to the controller, the controller's drive voltages
//! `u1..4` to the robot's actuator forces `tau1..4` through the servo
//! amplifiers' gain (an SSP LinearTransformation with the controller's
//! `forcePerVolt1..4`, so the +-9.5 V saturation acts on the plant as on the
//! real robot), the robot's true pose and velocity to the leg, the leg's
//! wrench to the robot. The FMUs' own defaults are the paper's parameters, so no values are
//! bound. The controller steps at its sample time `t_s` (a component-step
//! annotation), the plant and leg at the base step (the smallest default step).

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use admittance_controller::AdmittanceControllerFmu;
use cosim::ssp::{ComponentDecl, Link, SystemDescription};
use cosim::{ComponentModel, CosimError, InProcessModel, Result, SystemSpec};
use fmi_import::ModelDescription;
use fmu_export::Model;
use knee_robot::KneeRobotFmu;
use patient_leg::PatientLegFmu;

pub const CONTROLLER_FMU: &str = "AdmittanceController";
pub const ROBOT_FMU: &str = "KneeRobot";
pub const LEG_FMU: &str = "PatientLeg";
pub const STOP_TIME: f64 = 60.0;

/// The components: (name in the system, model name of its FMU).
pub const COMPONENTS: [(&str, &str); 3] = [
    ("controller", CONTROLLER_FMU),
    ("robot", ROBOT_FMU),
    ("leg", LEG_FMU),
];

const POSE: [&str; 4] = ["x", "z", "theta", "psi"];
const WRENCH: [&str; 4] = ["Fx", "Fz", "My", "Mz"];

/// Every connection of the loop; `force_per_volt` is the drive chain's N/V
/// gain per actuator (the controller's `forcePerVolt1..4`).
pub fn connections(force_per_volt: [f64; 4]) -> Vec<Link> {
    let mut c = Vec::new();
    for v in sensor_outputs() {
        c.push(Link::new(("robot", &v), ("controller", &v), None));
    }
    for ((i, tau), gain) in (1..=4).zip(drive_inputs()).zip(force_per_volt) {
        c.push(Link::new(
            ("controller", &format!("u{i}")),
            ("robot", &tau),
            Some(gain),
        ));
    }
    c.extend(plant_connections());
    c
}

/// The robot's measured signals, the controller's sensor inputs of the
/// same names: actuator lengths `q1_c..q4_c`, pose `x_c, z_c, theta_c,
/// psi_c`, wrench `Fx_c, Fz_c, My_c, Mz_c`.
pub fn sensor_outputs() -> [String; 12] {
    let mut names = (1..=4)
        .map(|i| format!("q{i}_c"))
        .chain(POSE.iter().map(|p| format!("{p}_c")))
        .chain(WRENCH.iter().map(|w| format!("{w}_c")));
    std::array::from_fn(|_| names.next().unwrap_or_default())
}

/// The robot's actuator force inputs `tau1..tau4` (N), which the
/// controller's drive voltages feed through the amplifiers' gain.
pub fn drive_inputs() -> [String; 4] {
    std::array::from_fn(|i| format!("tau{}", i + 1))
}

/// The connections between robot and leg: the robot's true pose and
/// velocity to the leg, the leg's wrench back to the robot.
pub fn plant_connections() -> Vec<Link> {
    let mut c = Vec::new();
    for p in POSE {
        c.push(Link::new(("robot", p), ("leg", p), None));
        let v = format!("{p}_dot");
        c.push(Link::new(("robot", &v), ("leg", &v), None));
    }
    for w in WRENCH {
        let v = format!("{w}_ext");
        c.push(Link::new(("leg", &v), ("robot", &v), None));
    }
    c
}

/// The plant side of the loop: robot and leg and the connections between
/// them ([`plant_connections`]), with the robot's drive forces `tau1..4`
/// and its sensor outputs left open for a controller outside the system
/// (`hw_adapter`'s `sim` backend), each component's model from `resolve`
/// (an FMU, or [`in_process_model`]).
pub fn plant_system(
    resolve: &mut dyn FnMut(&cosim::ssp::Component) -> Result<Arc<dyn ComponentModel>>,
) -> Result<SystemSpec> {
    let description = SystemDescription {
        name: "knee_plant".into(),
        description: "The 3UPS+RPU knee rehabilitation robot with a simulated patient".into(),
        components: COMPONENTS
            .iter()
            .filter(|(name, _)| *name != "controller")
            .map(|(name, fmu)| ComponentDecl {
                name: name.to_string(),
                fmu_file: format!("{fmu}.fmu"),
            })
            .collect(),
        links: plant_connections(),
        component_steps: Vec::new(),
        start_time: 0.0,
        stop_time: STOP_TIME,
    };
    let ssd = cosim::ssp::parse(
        &description.ssd_text(),
        Path::new("in-process:knee_plant.ssd"),
        Path::new(""),
        Path::new("in-process:knee_plant.ssp"),
    )?;
    SystemSpec::from_ssd_with(&ssd, resolve)
}

/// The system: the controller stepped at `controller_step`, plant and leg
/// at the base step, 0 to [`STOP_TIME`].
pub fn description(controller_step: f64, force_per_volt: [f64; 4]) -> SystemDescription {
    SystemDescription {
        name: "knee_rotation".into(),
        description: "Complemented admittance control of the 3UPS+RPU knee rehabilitation robot with a simulated patient".into(),
        components: COMPONENTS
            .iter()
            .map(|(name, fmu)| ComponentDecl {
                name: name.to_string(),
                fmu_file: format!("{fmu}.fmu"),
            })
            .collect(),
        links: connections(force_per_volt),
        component_steps: vec![("controller".into(), controller_step)],
        start_time: 0.0,
        stop_time: STOP_TIME,
    }
}

/// The SystemStructure.ssd text, FMUs under `resources/`.
pub fn ssd_text(controller_step: f64, force_per_volt: [f64; 4]) -> String {
    description(controller_step, force_per_volt).ssd_text()
}

/// The controller's sample time `t_s` and drive gains `forcePerVolt1..4`,
/// the start values of its model description (`shown` names it in errors).
fn loop_constants(controller: &ModelDescription, shown: &Path) -> Result<(f64, [f64; 4])> {
    let start = |name: &str| {
        controller
            .variable(name)
            .and_then(|v| v.start_f64())
            .ok_or_else(|| CosimError::Variable {
                component: "controller".into(),
                variable: name.into(),
                message: format!(
                    "{} has no Real parameter {name} with a start value",
                    shown.display()
                ),
            })
    };
    Ok((
        start("t_s")?,
        [
            start("forcePerVolt1")?,
            start("forcePerVolt2")?,
            start("forcePerVolt3")?,
            start("forcePerVolt4")?,
        ],
    ))
}

/// Writes `<dist>/systems/knee_rotation.ssp` from `<dist>/fmi2/*.fmu`, then
/// loads it back through the SSP checks (every connection resolved and typed).
pub fn write_knee_rotation_ssp(dist: &Path) -> Result<PathBuf> {
    let fmus: Vec<PathBuf> = COMPONENTS
        .iter()
        .map(|(_, n)| dist.join("fmi2").join(format!("{n}.fmu")))
        .collect();
    for f in &fmus {
        if !f.is_file() {
            return Err(CosimError::File {
                path: f.clone(),
                message: "missing (build it with `cargo xtask dist`)".into(),
            });
        }
    }
    let controller = fmi_import::Fmu::open(&fmus[0]).map_err(|source| CosimError::Fmu {
        component: "controller".into(),
        file: fmus[0].clone(),
        source: Box::new(source.into()),
    })?;
    let (t_s, force_per_volt) = loop_constants(&controller.model_description, &fmus[0])?;
    description(t_s, force_per_volt)
        .write_archive(&dist.join("systems").join("knee_rotation.ssp"), &fmus)
}

type Cached<M> = OnceLock<std::result::Result<Arc<InProcessModel<M>>, String>>;

/// The in-process model of `M`, described once per process.
fn cached<M: Model>(cell: &'static Cached<M>) -> Result<Arc<dyn ComponentModel>> {
    let model = cell.get_or_init(|| {
        InProcessModel::<M>::new()
            .map(Arc::new)
            .map_err(|e| e.to_string())
    });
    match model {
        Ok(m) => Ok(m.clone()),
        Err(message) => Err(CosimError::Component {
            component: M::description().info.model_name.to_string(),
            message: message.clone(),
        }),
    }
}

static CONTROLLER: Cached<AdmittanceControllerFmu> = OnceLock::new();
static ROBOT: Cached<KneeRobotFmu> = OnceLock::new();
static LEG: Cached<PatientLegFmu> = OnceLock::new();

/// The model an FMU of the loop is made from, linked into this program.
pub fn in_process_model(fmu_name: &str) -> Result<Arc<dyn ComponentModel>> {
    match fmu_name {
        CONTROLLER_FMU => cached(&CONTROLLER),
        ROBOT_FMU => cached(&ROBOT),
        LEG_FMU => cached(&LEG),
        other => Err(CosimError::Component {
            component: other.to_string(),
            message: format!(
                "not a model of the knee system ({CONTROLLER_FMU}, {ROBOT_FMU}, {LEG_FMU})"
            ),
        }),
    }
}

/// The knee-rotation system with its three models in process: the SSD
/// that [`write_knee_rotation_ssp`] writes, read back through the same
/// parser and checks, each component resolved to the model its FMU is
/// built from. Run through the master it gives the numbers of the FMUs.
pub fn in_process_system() -> Result<SystemSpec> {
    let controller = in_process_model(CONTROLLER_FMU)?;
    let (t_s, force_per_volt) =
        loop_constants(controller.model_description(), controller.location())?;
    let origin = Path::new("in-process:knee_rotation.ssp");
    let ssd = cosim::ssp::parse(
        &description(t_s, force_per_volt).ssd_text(),
        Path::new("in-process:knee_rotation.ssd"),
        Path::new(""),
        origin,
    )?;
    SystemSpec::from_ssd_with(&ssd, &mut |c| {
        let stem = Path::new(&c.source)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default();
        in_process_model(stem)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ssd_text_parses_with_every_connection() {
        let text = ssd_text(0.01, [28.4628, 28.4628, 28.4628, 246.6779]);
        let ssd = cosim::ssp::parse(
            &text,
            Path::new("knee.ssd"),
            Path::new("/dist"),
            Path::new("knee.ssp"),
        )
        .unwrap();
        assert_eq!(
            ssd.components
                .iter()
                .map(|c| c.name.as_str())
                .collect::<Vec<_>>(),
            ["controller", "robot", "leg"]
        );
        assert_eq!(ssd.connections.len(), 12 + 4 + 8 + 4);
        assert_eq!(ssd.stop_time, Some(60.0));
        assert_eq!(ssd.component_steps, vec![("controller".to_string(), 0.01)]);
        // Every input has exactly one source.
        let mut ends: Vec<_> = ssd
            .connections
            .iter()
            .map(|c| (c.end_element.clone(), c.end_connector.clone()))
            .collect();
        ends.sort();
        let n = ends.len();
        ends.dedup();
        assert_eq!(ends.len(), n);
        // The drives: volts times the amplifier gain become actuator forces.
        for (i, gain) in (1..=4).zip([28.4628, 28.4628, 28.4628, 246.6779]) {
            let c = ssd
                .connections
                .iter()
                .find(|c| c.end_element == "robot" && c.end_connector == format!("tau{i}"))
                .unwrap();
            assert_eq!(
                (c.start_element.as_str(), c.start_connector.as_str()),
                ("controller", format!("u{i}").as_str())
            );
            assert_eq!(c.factor, gain);
        }
    }
}
