//! `step` allocates nothing, also while the avoidance evaluates its eight
//! candidates (a counting global allocator in this test binary).

use controller::robot::Pose;
use controller::{Branch, Controller, Inputs, Params};

#[global_allocator]
static GLOBAL: alloc_count::CountingAllocator = alloc_count::CountingAllocator;

#[test]
fn step_does_not_allocate_with_avoidance_active() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let robot = ctl.robot().clone();
    let x = [0.0, 0.75, 0.0, (-12.0f64).to_radians()];
    let q = robot.ik(&Pose::from(x)).unwrap().q;
    let inputs = Inputs {
        x_r: x,
        f_r: [0.0; 4],
        f_c: [1.0, -2.0, 0.3, 5.0],
        x_c: x,
        q_c: [q[0], q[1], q[2], q[3]],
    };
    let mut bad = inputs;
    bad.f_c[0] = f64::NAN;
    let mut avoiding = 0;
    let ((), allocations) = alloc_count::count(|| {
        for _ in 0..100 {
            if ctl.step(&inputs).unwrap().avoidance.branch == Branch::Avoiding {
                avoiding += 1;
            }
            let _ = ctl.step(&bad);
        }
    });
    assert_eq!(allocations, 0, "step allocated");
    // The counter does see this thread's allocations.
    let ((), probe) = alloc_count::count(|| {
        std::hint::black_box(vec![0u8; 16]);
    });
    assert!(probe > 0);
    assert_eq!(
        avoiding, 100,
        "X_c held singular: every cycle evaluates the 8 candidates"
    );
}

#[test]
fn step_and_prime_do_not_allocate_with_all_conditioning_on() {
    let mut params = Params::default();
    let t = &mut params.tunable;
    t.wrench.cutoff_hz = [5.0, 5.0, 10.0, 10.0];
    t.wrench.bias = [0.1, -0.2, 0.01, 0.02];
    t.wrench.end_effector = controller::EndEffector {
        mass: 2.5,
        com: [0.01, 0.0, 0.08],
        sensor_origin: [0.0, 0.0, 0.05],
        sensor_rpy: [0.0, 0.1, 0.3],
    };
    t.wrench.force_limit = 200.0;
    t.wrench.moment_limit = 40.0;
    t.selected_axes = [true, true, false, true];
    t.anti_chatter.mode = controller::AntiChatterMode::Hysteresis;
    let mut ctl = Controller::new(params).unwrap();
    let x = [0.0, 0.75, 0.0, (-12.0f64).to_radians()];
    let q = ctl.robot().ik(&Pose::from(x)).unwrap().q;
    let inputs = Inputs {
        x_r: x,
        f_r: [0.0; 4],
        f_c: [1.0, -2.0, 0.3, 5.0],
        x_c: x,
        q_c: [q[0], q[1], q[2], q[3]],
    };
    let mut avoiding = 0;
    let ((), allocations) = alloc_count::count(|| {
        ctl.prime(&inputs).unwrap();
        for n in 0..100 {
            if n == 50 {
                ctl.tare();
            }
            if ctl.step(&inputs).unwrap().avoidance.branch == Branch::Avoiding {
                avoiding += 1;
            }
        }
    });
    assert_eq!(allocations, 0, "step allocated");
    assert_eq!(avoiding, 100);
}
