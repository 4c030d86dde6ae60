//! `harness identify`'s identified.ssv is a parameter set the experiment
//! (and `--parameters` everywhere) applies to the KneeRobot: every name it
//! writes is one of the plant's parameters, with the identified value.

#[path = "../../identify/tests/common/mod.rs"]
mod common;

use harness::experiment::ExperimentConfig;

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
    let mut cfg = ExperimentConfig::paper();
    for s in &sets {
        cfg.set_from_text(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    for (i, a) in id.actuators.iter().enumerate() {
        let d = cfg.robot.drives.drive[i];
        let c = a.coulomb_n.value.unwrap();
        assert!(
            (d.coulomb - c).abs() < 1e-5,
            "actuator {i}: {} vs {c}",
            d.coulomb
        );
        let b = a.viscous_n_s_per_m.value.unwrap();
        assert!(
            (d.damping - b).abs() < 1e-5,
            "actuator {i}: {} vs {b}",
            d.damping
        );
    }
}
