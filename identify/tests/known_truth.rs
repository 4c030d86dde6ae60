//! Logs of the plant with a known drive, identified back.

mod common;

use common::*;
use identify::{identify, read_log, Options};

fn check_within(name: &str, e: &identify::Estimate, truth: f64, rel: f64) {
    let v = e
        .value
        .unwrap_or_else(|| panic!("{name} not identified: {:?}", e.note));
    assert!(e.identified);
    assert!(
        (v - truth).abs() <= rel * truth,
        "{name}: {v} vs truth {truth} (more than {} %)",
        rel * 100.0
    );
    let (lo, hi) = (e.low.unwrap(), e.high.unwrap());
    assert!(
        lo <= truth && truth <= hi,
        "{name}: interval {lo}..{hi} misses the truth {truth}"
    );
}

#[test]
fn coulomb_x1_5_and_viscous_x3_come_back_from_a_lab_folder() {
    let truth = drives(1.5, 3.0);
    let run = simulate(truth, 60.0);
    let dir = scratch("lab-truth").join("exp_a");
    write_lab(&run, &dir, &[500, 1700, 1701]);
    let log = read_log(&dir, None).unwrap();
    assert_eq!(log.counts.missing_ticks, 3);
    let id = identify(&[log], &Options::default()).unwrap();
    for (i, a) in id.actuators.iter().enumerate() {
        let d = truth.drive[i];
        eprintln!(
            "{}: {:?} {:?} {:?}",
            a.name, a.coulomb_n, a.viscous_n_s_per_m, a.breakaway_n
        );
        check_within(
            &format!("{} Coulomb", a.name),
            &a.coulomb_n,
            d.coulomb,
            0.10,
        );
        check_within(
            &format!("{} viscous", a.name),
            &a.viscous_n_s_per_m,
            d.damping,
            0.25,
        );
    }
    assert!(id.logs[0].skipped["missing"] >= 3);
}

#[test]
fn the_same_from_an_adapter_log_and_summary() {
    let truth = drives(1.5, 3.0);
    let run = simulate(truth, 60.0);
    let csv = scratch("adapter-truth").join("live.csv");
    write_adapter(&run, &csv);
    let log = read_log(&csv, None).unwrap();
    let id = identify(&[log], &Options::default()).unwrap();
    for (i, a) in id.actuators.iter().enumerate() {
        let d = truth.drive[i];
        check_within(
            &format!("{} Coulomb", a.name),
            &a.coulomb_n,
            d.coulomb,
            0.10,
        );
        check_within(
            &format!("{} viscous", a.name),
            &a.viscous_n_s_per_m,
            d.damping,
            0.25,
        );
    }
    assert_eq!(id.not_replayed.len(), 1, "{:?}", id.not_replayed);
}

#[test]
fn a_pure_viscous_drive_gives_coulomb_zero_within_its_interval() {
    let truth = drives(0.0, 3.0);
    let run = simulate(truth, 60.0);
    let dir = scratch("viscous").join("exp_v");
    write_lab(&run, &dir, &[]);
    let id = identify(
        &[read_log(&dir, None).unwrap()],
        &Options {
            no_replay: true,
            ..Default::default()
        },
    )
    .unwrap();
    for (i, a) in id.actuators.iter().enumerate() {
        let c = &a.coulomb_n;
        let (lo, hi) = (c.low.unwrap(), c.high.unwrap());
        eprintln!("{}: Coulomb {:?}", a.name, c);
        assert!(
            lo <= 0.0 && 0.0 <= hi,
            "{}: Coulomb interval {lo}..{hi} excludes 0",
            a.name
        );
        assert!(c.identified, "{}: {:?}", a.name, c.note);
        check_within(
            &format!("{} viscous", a.name),
            &a.viscous_n_s_per_m,
            truth.drive[i].damping,
            0.25,
        );
    }
}
