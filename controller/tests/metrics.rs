//! MAE (16), MAPE (17), AVR (18) on a hand-made run with known answers.

use controller::metrics::{avoidance_periods, metrics, MetricsError, Period, RunView};

/// A 10-sample run with two avoidance periods:
/// samples 2..=4 (3 samples) and 7..=8 (2 samples).
#[allow(clippy::type_complexity)] // the columns of a RunView, as the test builds them
fn run() -> (
    Vec<f64>,
    Vec<[f64; 4]>,
    Vec<[f64; 4]>,
    Vec<[f64; 4]>,
    Vec<[i32; 4]>,
) {
    let n = 10;
    let time: Vec<f64> = (0..n).map(|j| j as f64 * 0.01).collect();
    let q_a = vec![[0.5, 1.0, 2.0, 0.8]; n];
    let mut q_d = q_a.clone();
    let mut d_iota = vec![[0; 4]; n];
    // Period 1: actuator 2 deviates by +1, +2, +3 mm; actuator 4 by -1 mm.
    for (k, j) in (2..=4).enumerate() {
        d_iota[j] = [0, 1, 0, -1];
        q_d[j][1] += 0.001 * (k + 1) as f64;
        q_d[j][3] -= 0.001;
    }
    // Period 2: actuator 1 deviates by 4 mm at both samples.
    for j in 7..=8 {
        d_iota[j] = [1, 0, 0, 0];
        q_d[j][0] += 0.004;
    }
    // tau: actuator 3 ramps by 2 N per sample everywhere, actuator 1 jumps
    // by 10 N at sample 7.
    let tau: Vec<[f64; 4]> = (0..n)
        .map(|j| [if j >= 7 { 10.0 } else { 0.0 }, 0.0, 2.0 * j as f64, 0.0])
        .collect();
    (time, q_a, q_d, tau, d_iota)
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
}

#[test]
fn periods_are_maximal_runs_of_nonzero_delta_iota() {
    let (_, _, _, _, d) = run();
    assert_eq!(
        avoidance_periods(&d),
        vec![Period { start: 2, len: 3 }, Period { start: 7, len: 2 }]
    );
    // A period running to the end of the record, and one at the start.
    let d = [[1, 0, 0, 0], [0; 4], [0, 0, 0, -2], [0, 0, 0, -1]];
    assert_eq!(
        avoidance_periods(&d),
        vec![Period { start: 0, len: 1 }, Period { start: 2, len: 2 }]
    );
    assert!(avoidance_periods(&[[0; 4]; 5]).is_empty());
}

#[test]
fn hand_made_run_gives_the_known_figures() {
    let (time, q_a, q_d, tau, d_iota) = run();
    let m = metrics(
        &RunView {
            time: Some(&time),
            q_a: &q_a,
            q_d: &q_d,
            tau: &tau,
            d_iota: &d_iota,
        },
        0.01,
    )
    .unwrap();
    assert_eq!(m.count, 2);
    close(m.total_duration_s, 0.05);

    let p1 = &m.periods[0];
    assert_eq!((p1.start, p1.samples), (2, 3));
    close(p1.duration_s, 0.03);
    assert_eq!(p1.start_time_s, Some(0.02));
    assert_eq!(p1.end_time_s, Some(0.04));
    // MAE per actuator: [0, mean(1,2,3) mm = 2 mm, 0, 1 mm]
    close(p1.mae_m_per_actuator[1], 0.002);
    close(p1.mae_m_per_actuator[3], 0.001);
    close(p1.mae_m, (0.002 + 0.001) / 4.0);
    // MAPE: 2 mm / 1.0 m = 0.2 %, 1 mm / 0.8 m = 0.125 %
    close(p1.mape_percent_per_actuator[1], 0.2);
    close(p1.mape_percent_per_actuator[3], 0.125);
    close(p1.mape_percent, (0.2 + 0.125) / 4.0);
    // AVR: actuator 3 changes 2 N every sample (incl. j = h against h-1).
    close(p1.avr_n_per_actuator[2], 2.0);
    close(p1.avr_n, 0.5);

    let p2 = &m.periods[1];
    close(p2.mae_m, 0.004 / 4.0);
    close(p2.mape_percent, 0.8 / 4.0);
    // AVR: actuator 1 jumps 10 N at j = 7 (vs sample 6), 0 at j = 8 -> 5 N;
    // actuator 3: 2 N -> total (5 + 2) / 4.
    close(p2.avr_n_per_actuator[0], 5.0);
    close(p2.avr_n, 7.0 / 4.0);

    // Mean over periods (headline) and the literal sums.
    close(m.mae_m.unwrap(), (0.00075 + 0.001) / 2.0);
    close(m.mae_m_summed, 0.00075 + 0.001);
    close(m.mape_percent.unwrap(), (0.08125 + 0.2) / 2.0);
    close(m.mape_percent_summed, 0.08125 + 0.2);
    close(m.avr_n.unwrap(), (0.5 + 1.75) / 2.0);
    close(m.avr_n_summed, 0.5 + 1.75);
}

#[test]
fn a_period_at_the_first_sample_averages_the_differences_it_has() {
    let q_a = vec![[1.0; 4]; 3];
    let q_d = vec![[1.001, 1.0, 1.0, 1.0]; 3];
    let tau = vec![[0.0; 4], [4.0, 0.0, 0.0, 0.0], [4.0, 0.0, 0.0, 0.0]];
    let d = vec![[1, 0, 0, 0]; 3];
    let m = metrics(
        &RunView {
            time: None,
            q_a: &q_a,
            q_d: &q_d,
            tau: &tau,
            d_iota: &d,
        },
        0.01,
    )
    .unwrap();
    // Differences at j = 1, 2: 4 and 0 -> 2 N on actuator 1.
    close(m.periods[0].avr_n_per_actuator[0], 2.0);
    assert_eq!(m.periods[0].start_time_s, None);
}

#[test]
fn no_avoidance_gives_no_figures_and_bad_runs_are_errors() {
    let q = vec![[1.0; 4]; 4];
    let d = vec![[0; 4]; 4];
    let m = metrics(
        &RunView {
            time: None,
            q_a: &q,
            q_d: &q,
            tau: &q,
            d_iota: &d,
        },
        0.01,
    )
    .unwrap();
    assert_eq!(m.count, 0);
    assert_eq!(m.mae_m, None);
    assert_eq!(m.mae_m_summed, 0.0);

    let short = vec![[1.0; 4]; 3];
    assert!(matches!(
        metrics(
            &RunView {
                time: None,
                q_a: &q,
                q_d: &short,
                tau: &q,
                d_iota: &d
            },
            0.01
        ),
        Err(MetricsError::LengthMismatch {
            column: "q_d",
            len: 3,
            expected: 4
        })
    ));
    let mut nan = q.clone();
    nan[2][1] = f64::NAN;
    assert!(matches!(
        metrics(
            &RunView {
                time: None,
                q_a: &q,
                q_d: &q,
                tau: &nan,
                d_iota: &d
            },
            0.01
        ),
        Err(MetricsError::NonFinite {
            column: "tau",
            index: 2,
            actuator: 2,
            ..
        })
    ));
    let zero = vec![[0.0; 4]; 4];
    let active = vec![[1, 0, 0, 0]; 4];
    assert!(matches!(
        metrics(
            &RunView {
                time: None,
                q_a: &zero,
                q_d: &q,
                tau: &q,
                d_iota: &active
            },
            0.01
        ),
        Err(MetricsError::ZeroQa {
            index: 0,
            actuator: 1
        })
    ));
    assert!(matches!(
        metrics(
            &RunView {
                time: None,
                q_a: &q,
                q_d: &q,
                tau: &q,
                d_iota: &d
            },
            0.0
        ),
        Err(MetricsError::BadSampleTime(_))
    ));
}
