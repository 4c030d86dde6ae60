//! `cargo bench -p robot`: ns per call (median over repetitions) of the hot
//! robot-model calls. Plain std::time, no framework.

use std::hint::black_box;
use std::time::Instant;

use robot::{Pose, Robot};

/// Median over `reps` batches of `batch` calls, in ns per call.
fn bench(name: &str, target_ns: Option<f64>, mut f: impl FnMut(usize)) -> f64 {
    // ROBOT_BENCH_ONLY=substring runs only the matching benchmarks (for profiling).
    if let Ok(only) = std::env::var("ROBOT_BENCH_ONLY") {
        if !name.contains(&only) {
            return f64::NAN;
        }
    }
    let (reps, batch) = (201, 2000);
    for i in 0..batch {
        f(i);
    }
    let mut per_call: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            for i in 0..batch {
                f(i);
            }
            t.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    let med = per_call[reps / 2];
    let p95 = per_call[reps * 95 / 100];
    let verdict = match target_ns {
        Some(t) if med <= t => format!("  (target < {t:.0} ns: met)"),
        Some(t) => format!("  (target < {t:.0} ns: MISSED)"),
        None => String::new(),
    };
    println!("{name:<44} median {med:>8.1} ns/call   p95 {p95:>8.1} ns{verdict}");
    med
}

fn main() {
    let r = Robot::paper();
    // A small fixed set of poses along the internal-external rotation.
    let poses: Vec<Pose> = (0..16)
        .map(|i| {
            let t = i as f64 / 15.0;
            Pose::new(
                0.02 * (t - 0.5),
                0.72 + 0.06 * t,
                (-5.0 + 10.0 * t).to_radians(),
                (-25.0 + 50.0 * t).to_radians(),
            )
        })
        .collect();
    let qs: Vec<_> = poses.iter().map(|x| r.ik(x).unwrap().q).collect();
    let d = 2f64.to_radians();
    let guesses: Vec<Pose> = poses
        .iter()
        .map(|x| x + Pose::new(0.01, -0.01, d, -d))
        .collect();
    let xdot = Pose::new(0.05, -0.03, 0.4, -0.6);
    let n = poses.len();

    println!("robot model benchmark ({} poses, paper geometry)", n);
    bench("ik", None, |i| {
        black_box(r.ik(black_box(&poses[i % n])).unwrap());
    });
    bench("ik + jacobian + omega (adjugate)", Some(1000.0), |i| {
        let x = black_box(&poses[i % n]);
        let ik = r.ik(x).unwrap();
        black_box(r.omega_from_ik(x, &ik));
    });
    bench("omega by null-space OTS (reference method)", None, |i| {
        black_box(r.omega_null_space(black_box(&poses[i % n])).unwrap());
    });
    bench("fk from a guess 1 cm / 2 deg away", Some(5000.0), |i| {
        black_box(
            r.fk(black_box(&qs[i % n]), black_box(&guesses[i % n]))
                .unwrap(),
        );
    });
    bench(
        "dynamics (Robot::dynamics, builds the model)",
        Some(2000.0),
        |i| {
            black_box(
                r.dynamics(black_box(&poses[i % n]), black_box(&xdot))
                    .unwrap(),
            );
        },
    );
    let model = r.dynamics_model();
    bench(
        "dynamics (DynamicsModel::dynamics, held)",
        Some(2000.0),
        |i| {
            black_box(
                model
                    .dynamics(black_box(&poses[i % n]), black_box(&xdot))
                    .unwrap(),
            );
        },
    );
    bench("dynamics_model (set-up)", None, |_| {
        black_box(black_box(&r).dynamics_model());
    });
    bench(
        "gravity_forces (DynamicsModel::gravity_forces, held)",
        None,
        |i| {
            black_box(model.gravity_forces(black_box(&poses[i % n])).unwrap());
        },
    );
    bench(
        "gravity_forces (Robot, builds the model first)",
        None,
        |i| {
            black_box(r.gravity_forces(black_box(&poses[i % n])).unwrap());
        },
    );
    bench("gravity_forces_ad (AD, the test oracle)", None, |i| {
        black_box(r.gravity_forces_ad(black_box(&poses[i % n])).unwrap());
    });
    if std::env::var_os("ROBOT_BENCH_PARTS").is_some() {
        let xa = [poses[3][0], poses[3][1], poses[3][2], poses[3][3]];
        let va = [xdot[0], xdot[1], xdot[2], xdot[3]];
        bench("  part: frames", None, |_| {
            black_box(robot::__bench::frames(black_box(&r)));
        });
        bench("  part: dual pass (incl. frames)", None, |_| {
            black_box(robot::__bench::dual(black_box(&r), black_box(xa)));
        });
        bench("  part: jet pass (incl. frames)", None, |_| {
            black_box(robot::__bench::jet(
                black_box(&r),
                black_box(xa),
                black_box(va),
            ));
        });
    }
    bench("actuator_bias (Jdot X')", None, |i| {
        black_box(
            r.actuator_bias(black_box(&poses[i % n]), black_box(&xdot))
                .unwrap(),
        );
    });
}
