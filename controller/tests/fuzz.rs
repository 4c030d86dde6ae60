//! `step` never panics and never emits a non-finite output, whatever finite
//! (or non-finite) inputs arrive: seeded random inputs over wide ranges,
//! including poses far outside the workspace and degenerate ones.

use controller::{Controller, Inputs, Params, StepError};

use prng::SplitMix64 as Rng;

/// A non-finite, zero or extreme value in about one draw in eight, else `normal`.
fn special(r: &mut Rng, normal: f64) -> f64 {
    match r.below(40) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => 0.0,
        3 => 1e300,
        4 => -1e-300,
        _ => normal,
    }
}

#[test]
fn random_inputs_never_panic_nor_leak_non_finite_outputs() {
    for (seed, avoidance) in [(1u64, true), (2, false), (3, true)] {
        let mut p = Params::default();
        p.tunable.avoidance = avoidance;
        let mut ctl = Controller::new(p).unwrap();
        let mut rng = Rng::new(0x9E37_79B9_7F4A_7C15 ^ seed);
        let (mut ok, mut rejected) = (0, 0);
        for _ in 0..4000 {
            let near = rng.next_f64() < 0.7;
            let pose = |r: &mut Rng| {
                if near {
                    [
                        r.uniform(-0.05, 0.05),
                        r.uniform(0.7, 0.8),
                        r.uniform(-0.3, 0.3),
                        r.uniform(-0.7, 0.2),
                    ]
                } else {
                    [
                        r.uniform(-2.0, 2.0),
                        r.uniform(-1.0, 2.0),
                        r.uniform(-4.0, 4.0),
                        r.uniform(-4.0, 4.0),
                    ]
                }
            };
            let mut inp = Inputs {
                x_r: pose(&mut rng),
                f_r: [0.0; 4],
                f_c: [
                    rng.uniform(-50.0, 50.0),
                    rng.uniform(-50.0, 50.0),
                    rng.uniform(-20.0, 20.0),
                    rng.uniform(-30.0, 30.0),
                ],
                x_c: pose(&mut rng),
                q_c: [
                    rng.uniform(0.5, 1.0),
                    rng.uniform(0.5, 1.0),
                    rng.uniform(0.5, 1.0),
                    rng.uniform(0.4, 0.9),
                ],
            };
            if rng.next_f64() < 0.1 {
                let k = rng.below(4) as usize;
                inp.x_c[k] = special(&mut rng, inp.x_c[k]);
                inp.f_c[k] = special(&mut rng, inp.f_c[k]);
                inp.q_c[k] = special(&mut rng, inp.q_c[k]);
            }
            match ctl.step(&inp) {
                Ok(out) => {
                    ok += 1;
                    for v in out
                        .x_a
                        .iter()
                        .chain(&out.q_a)
                        .chain(&out.q_d)
                        .chain(&out.tau)
                        .chain(&out.u)
                    {
                        assert!(v.is_finite());
                    }
                    assert!(out.u.iter().all(|u| u.abs() <= 9.5));
                    assert!((0..=6).contains(&out.min_pair_c));
                }
                Err(StepError::NonFiniteInput { .. }) | Err(StepError::NonFiniteOutput { .. }) => {
                    rejected += 1
                }
            }
            if rng.next_f64() < 0.01 {
                ctl.reset();
            }
        }
        assert!(
            ok > 3000,
            "seed {seed}: only {ok} cycles completed ({rejected} rejected)"
        );
    }
}
