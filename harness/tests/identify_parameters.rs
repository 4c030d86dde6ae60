//! `harness identify`'s identified.ssv is a parameter set the experiment
//! (and `--parameters` everywhere) applies to the KneeRobot: every name it
//! writes is one of the plant's parameters, with the identified value.

#[path = "../../identify/tests/common/mod.rs"]
mod common;

use harness::experiment::{Assignments, RunControl};

#[test]
fn identified_ssv_sets_the_experiment_robot() {
    let truth = common::drives(1.5, 3.0);
    let run = common::simulate(truth, 40.0);
    let dir = common::scratch("ssv").join("exp");
    common::write_lab(&run, &dir, &[]);
    let log = identify::read_log(&dir, None).unwrap();
    let opts = identify::Options {
        no_replay: true,
        ..Default::default()
    };
    let id = identify::identify(&[log], &opts).unwrap();
    let out = dir.parent().unwrap().join("out");
    identify::output::write_all(&id, &out, &[]).unwrap();
    let sets = cosim::ssp::parameter_assignments(&out.join("identified.ssv"), "robot").unwrap();
    assert!(sets.len() >= 8, "{sets:?}");
    let mut sys = knee_system::in_process_system().unwrap();
    let mut assign = Assignments::new(&mut sys, RunControl::default());
    for s in &sets {
        assign.apply(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    let robot = &sys.components[sys.component_index("robot").unwrap()];
    let bound = |name: String| {
        let vi = robot
            .variables()
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("robot.{name}"));
        match robot.parameters.iter().find(|(i, _, _)| *i == vi) {
            Some((_, fmi_import::Value::Real(x), _)) => *x,
            other => panic!("robot.{name} is not bound to a number: {other:?}"),
        }
    };
    for (i, a) in id.actuators.iter().enumerate() {
        let c = a.coulomb_n.value.unwrap();
        let d = bound(format!("actuator_coulomb{}", i + 1));
        assert!((d - c).abs() < 1e-5, "actuator {i}: {d} vs {c}");
        let b = a.viscous_n_s_per_m.value.unwrap();
        let d = bound(format!("actuator_damping{}", i + 1));
        assert!((d - b).abs() < 1e-5, "actuator {i}: {d} vs {b}");
    }
}
