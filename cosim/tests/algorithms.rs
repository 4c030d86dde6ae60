//! Master algorithms against systems with known solutions.

mod common;

use common::{temp_dir, write_ssd, Comp, Conn};
use cosim::{simulate, Algorithm, CosimError, RunOptions, SystemSpec};

/// x' = -k x split over two FMUs: an integrator (x' = u) and a gain
/// (u = -k x through CFeedthrough2's gain_out), k = 1, x(0) = 1.
fn decay_system(tag: &str) -> SystemSpec {
    let dir = temp_dir(tag);
    let ssd = write_ssd(
        &dir,
        &[Comp("int", "CIntegrator2"), Comp("gain", "CFeedthrough2")],
        &[
            Conn("int", "x", "gain", "real_in", 1.0, 0.0),
            Conn("gain", "gain_out", "int", "u", 1.0, 0.0),
        ],
        &[("gain", "gain", "Real", "-1")],
        1.0,
    );
    SystemSpec::open(&ssd).unwrap()
}

/// Two CFeedthrough2 in a loop through their gain outputs (a -> b -> a),
/// written to `dir`, with `params` as (component, name, type, value).
fn feedthrough_loop(dir: &std::path::Path, params: &[(&str, &str, &str, &str)]) -> SystemSpec {
    let ssd = write_ssd(
        dir,
        &[Comp("a", "CFeedthrough2"), Comp("b", "CFeedthrough2")],
        &[
            Conn("a", "gain_out", "b", "real_in", 1.0, 0.0),
            Conn("b", "gain_out", "a", "real_in", 1.0, 0.0),
        ],
        params,
        0.1,
    );
    SystemSpec::open(&ssd).unwrap()
}

/// The message of the error a run fails with.
fn run_error(sys: &SystemSpec, o: RunOptions) -> String {
    simulate(sys, o, &mut |_| {})
        .err()
        .unwrap()
        .error
        .to_string()
}

/// The decay system on a 0.01 s base step to t = 0.1 with the gain stepping
/// every 0.05 s: the gain's output and x at every base step.
fn held_gain_run(sys: &SystemSpec, algorithm: Algorithm) -> (Vec<f64>, Vec<f64>) {
    let gain = sys.component_index("gain").unwrap();
    let mut o = RunOptions::for_system(sys);
    o.algorithm = algorithm;
    o.step = 0.01;
    o.stop_time = 0.1;
    o.component_steps = vec![(gain, 0.05)];
    o.outputs = Some(vec![
        sys.resolve("gain.gain_out").unwrap(),
        sys.resolve("int.x").unwrap(),
    ]);
    let s = simulate(sys, o, &mut |_| {}).unwrap();
    (
        s.results.column("gain.gain_out").unwrap(),
        s.results.column("int.x").unwrap(),
    )
}

fn final_x(sys: &SystemSpec, algorithm: Algorithm, step: f64, steps: Vec<(usize, f64)>) -> f64 {
    let mut o = RunOptions::for_system(sys);
    o.algorithm = algorithm;
    o.step = step;
    o.stop_time = 1.0;
    o.component_steps = steps;
    o.outputs = Some(vec![sys.resolve("int.x").unwrap()]);
    let s = simulate(sys, o, &mut |_| {}).unwrap();
    *s.results.column("int.x").unwrap().last().unwrap()
}

#[test]
fn jacobi_and_gauss_seidel_follow_their_recurrences() {
    let sys = decay_system("recurrence");
    for (h, n) in [(0.1, 10), (0.01, 100)] {
        // Gauss-Seidel in connection order (int, then gain) is explicit Euler.
        let gs = final_x(&sys, Algorithm::GaussSeidel, h, vec![]);
        let euler = (1.0f64 - h).powi(n);
        assert!((gs - euler).abs() < 1e-12, "GS h={h}: {gs} vs {euler}");
        // Jacobi: the gain's output answers its input one step later,
        // x[k+1] = x[k] - h x[k-1], with x[-1] = x[0] from the initialization.
        let (mut prev, mut x) = (1.0f64, 1.0f64);
        for _ in 0..n {
            let next = x - h * prev;
            prev = x;
            x = next;
        }
        let j = final_x(&sys, Algorithm::Jacobi, h, vec![]);
        assert!((j - x).abs() < 1e-12, "Jacobi h={h}: {j} vs {x}");
    }
}

#[test]
fn gauss_seidel_and_multi_rate_agree_with_jacobi_as_the_step_shrinks() {
    let sys = decay_system("converge");
    let gain = sys.component_index("gain").unwrap();
    let mut diffs = Vec::new();
    for h in [0.02, 0.01, 0.005, 0.0025] {
        let j = final_x(&sys, Algorithm::Jacobi, h, vec![]);
        let gs = final_x(&sys, Algorithm::GaussSeidel, h, vec![]);
        // Multi-rate: the gain every 4 base steps of h / 4 (slow component step h).
        let j_fine = final_x(&sys, Algorithm::Jacobi, h / 4.0, vec![]);
        let mr = final_x(&sys, Algorithm::Jacobi, h / 4.0, vec![(gain, h)]);
        let mr_gs = final_x(&sys, Algorithm::GaussSeidel, h / 4.0, vec![(gain, h)]);
        diffs.push(((gs - j).abs(), (mr - j_fine).abs(), (mr_gs - j_fine).abs()));
    }
    for w in diffs.windows(2) {
        // First-order methods: halving the step halves the difference.
        assert!(
            w[1].0 < 0.6 * w[0].0 && w[1].1 < 0.6 * w[0].1 && w[1].2 < 0.6 * w[0].2,
            "{diffs:?}"
        );
    }
    let last = diffs.last().unwrap();
    assert!(last.0 < 2e-3 && last.1 < 2e-3 && last.2 < 2e-3, "{diffs:?}");
}

#[test]
fn multi_rate_holds_the_slow_components_output_between_its_steps() {
    let sys = decay_system("hold");
    let gain = sys.component_index("gain").unwrap();
    let (u, x) = held_gain_run(&sys, Algorithm::Jacobi);
    // Rows at t = 0, 0.01, ..., 0.1. The gain reads x only at t = 0 and 0.05,
    // and its output is published at the end of its step: u = -x(0) until t = 0.1.
    assert!(u[..10].iter().all(|&v| v == -1.0), "{u:?}");
    assert!((u[10] + 0.95).abs() < 1e-12, "{u:?}");
    // The integrator steps every 0.01 s with that held input.
    for (i, xi) in x.iter().enumerate() {
        assert!((xi - (1.0 - 0.01 * i as f64)).abs() < 1e-12, "{x:?}");
    }
    // A slow step that is not a multiple of the base step is refused.
    let mut o = RunOptions::for_system(&sys);
    o.step = 0.01;
    o.component_steps = vec![(gain, 0.025)];
    let e = cosim::Master::new(&sys, o).err().unwrap().to_string();
    assert!(
        e.contains("\"gain\"") && e.contains("integer multiple"),
        "{e}"
    );
}

#[test]
fn multi_rate_gauss_seidel_uses_the_slow_components_fresh_output_at_once() {
    let sys = decay_system("gs_hold");
    let gain = sys.component_index("gain").unwrap();
    let int = sys.component_index("int").unwrap();
    let order = cosim::graph::component_order(&sys);
    assert!(order.iter().position(|&c| c == int) < order.iter().position(|&c| c == gain));
    let (u, x) = held_gain_run(&sys, Algorithm::GaussSeidel);
    // Tick 0: int steps with the initial u = -x(0) = -1, then gain reads the
    // fresh x(0.01) = 0.99 and its -0.99 is held by int over [0.01, 0.06).
    // Tick 5: int has reached x(0.05); gain then reads the fresh x(0.06).
    let mut expect = vec![1.0];
    let mut held = -1.0;
    for k in 0..10 {
        let next = expect[k] + 0.01 * held;
        expect.push(next);
        if k % 5 == 0 {
            held = -next;
        }
    }
    for (i, (xi, ei)) in x.iter().zip(&expect).enumerate() {
        assert!((xi - ei).abs() < 1e-12, "row {i}: {x:?} vs {expect:?}");
    }
    assert!(
        (u[1] + expect[1]).abs() < 1e-12 && (u[5] + expect[1]).abs() < 1e-12,
        "{u:?}"
    );
}

#[test]
fn initialization_reaches_the_fixed_point_of_an_algebraic_loop() {
    // a.gain_out = 0.5 a.in + 1, b likewise, in a loop: the fixed point is 2.
    let dir = temp_dir("loop");
    let sys = feedthrough_loop(
        &dir,
        &[
            ("a", "gain", "Real", "0.5"),
            ("a", "offset", "Real", "1"),
            ("b", "gain", "Real", "0.5"),
            ("b", "offset", "Real", "1"),
        ],
    );
    let mut o = RunOptions::for_system(&sys);
    o.step = 0.05;
    let s = simulate(&sys, o.clone(), &mut |_| {}).unwrap();
    let a = s.results.column("a.gain_out").unwrap();
    let b = s.results.column("b.gain_out").unwrap();
    assert!(
        (a[0] - 2.0).abs() < 1e-9 && (b[0] - 2.0).abs() < 1e-9,
        "{} {}",
        a[0],
        b[0]
    );
    assert!(
        s.init_iterations > 5,
        "a loop needs several passes, took {}",
        s.init_iterations
    );
    // Gauss-Seidel cannot order a loop through direct feedthrough: it is reported.
    o.algorithm = Algorithm::GaussSeidel;
    let e = cosim::Master::new(&sys, o.clone()).err().unwrap();
    match &e {
        CosimError::AlgebraicLoop(path) => assert!(
            path.contains("a.gain_out") && path.contains("b.real_in"),
            "{path}"
        ),
        other => panic!("{other}"),
    }
    // A loop without a fixed point (gain 2) is reported as diverging.
    let sys = feedthrough_loop(
        &dir,
        &[
            ("a", "gain", "Real", "2"),
            ("a", "offset", "Real", "1"),
            ("b", "gain", "Real", "1"),
        ],
    );
    let mut o = RunOptions::for_system(&sys);
    o.max_init_iterations = 50;
    let e = run_error(&sys, o);
    assert!(e.contains("did not reach a fixed point after 50"), "{e}");
}

#[test]
fn initial_outputs_propagate_along_a_chain_with_transformations() {
    let dir = temp_dir("chain");
    let ssd = write_ssd(
        &dir,
        &[
            Comp("c", "CFeedthrough2"),
            Comp("b", "CFeedthrough2"),
            Comp("a", "CFeedthrough2"),
        ],
        // a -> b -> c, declared backwards so the order must come from the graph.
        &[
            Conn("a", "gain_out", "b", "real_in", -2.0, 0.5),
            Conn("b", "real_out", "c", "real_in", 1.0, 0.0),
        ],
        &[("a", "offset", "Real", "3")],
        0.1,
    );
    let sys = SystemSpec::open(&ssd).unwrap();
    assert_eq!(cosim::graph::component_order(&sys), vec![2, 1, 0]);
    let s = simulate(&sys, RunOptions::for_system(&sys), &mut |_| {}).unwrap();
    let c = s.results.column("c.real_out").unwrap();
    assert_eq!(c[0], -2.0 * 3.0 + 0.5);
    assert_eq!(
        s.init_iterations, 2,
        "a chain in connection order settles in one pass plus a check"
    );
}

#[test]
fn every_fmi2_type_crosses_connections() {
    let dir = temp_dir("types");
    let ssd = write_ssd(
        &dir,
        &[Comp("a", "CFeedthrough2"), Comp("b", "CFeedthrough2")],
        &[
            Conn("a", "real_out", "b", "real_in", 1.0, 0.0),
            Conn("a", "int_out", "b", "int_in", 1.0, 0.0),
            Conn("a", "bool_out", "b", "bool_in", 1.0, 0.0),
            Conn("a", "string_out", "b", "string_in", 1.0, 0.0),
        ],
        &[
            ("a", "real_in", "Real", "1.25"),
            ("a", "int_in", "Integer", "-7"),
            ("a", "bool_in", "Boolean", "true"),
            ("a", "string_in", "String", "hi"),
        ],
        0.1,
    );
    let sys = SystemSpec::open(&ssd).unwrap();
    let s = simulate(&sys, RunOptions::for_system(&sys), &mut |_| {}).unwrap();
    assert_eq!(s.results.column("b.real_out").unwrap()[0], 1.25);
    assert_eq!(s.results.column("b.int_out").unwrap()[0], -7.0);
    assert_eq!(s.results.column("b.bool_out").unwrap()[0], 1.0);
}

#[test]
fn early_return_is_completed_by_the_master() {
    let sys = SystemSpec::open(&common::fmu("CStair3")).unwrap();
    let run = |early: bool, event_mode: bool| {
        let mut o = RunOptions::for_system(&sys);
        o.step = 0.4;
        o.stop_time = 2.0;
        o.early_return = early;
        o.instance.event_mode_used = event_mode;
        simulate(&sys, o, &mut |_| {})
            .unwrap()
            .results
            .column("counter")
            .unwrap()
    };
    let (plain, early) = (run(false, false), run(true, false));
    assert_eq!(plain, vec![0.0, 1.0, 3.0, 4.0, 6.0, 8.0]);
    assert_eq!(early, plain);
    // With FMI 3 event mode the master's event handling gives the same counts.
    assert_eq!(run(true, true), plain);
}

#[test]
fn a_component_can_end_the_run() {
    let mut sys = SystemSpec::open(&common::fmu("CStair3")).unwrap();
    sys.set_from_text("max_count=3").unwrap();
    let mut o = RunOptions::for_system(&sys);
    o.step = 0.1;
    let s = simulate(&sys, o, &mut |_| {}).unwrap();
    let (who, at) = s.terminated_by.clone().unwrap();
    assert_eq!(who, "CStair3");
    assert!((at - 0.75).abs() < 1e-12);
    assert_eq!(*s.results.column("counter").unwrap().last().unwrap(), 3.0);
}

#[test]
fn a_failing_run_keeps_its_rows_and_names_component_and_time() {
    let mut sys = SystemSpec::open(&common::fmu("CSource2")).unwrap();
    sys.set_from_text("fail_time=0.3").unwrap();
    let mut o = RunOptions::for_system(&sys);
    o.step = 0.1;
    let f = simulate(&sys, o, &mut |_| {}).err().unwrap();
    let e = f.error.to_string();
    assert!(
        e.contains("t = 0.3")
            && e.contains("\"CSource2\"")
            && e.contains("fmi2DoStep")
            && e.contains("fail_time=0.3"),
        "{e}"
    );
    assert_eq!(
        f.results.time().collect::<Vec<_>>(),
        vec![0.0, 0.1, 0.2, 0.30000000000000004]
    );
}

#[test]
fn csv_inputs_drive_unconnected_inputs() {
    let dir = temp_dir("input");
    let sys = SystemSpec::open(&common::fmu("CFeedthrough2")).unwrap();
    let csv = dir.join("in.csv");
    std::fs::write(&csv, "time,real_in,int_in\n0,0,1\n1,10,5\n").unwrap();
    let mut o = RunOptions::for_system(&sys);
    o.step = 0.25;
    o.input = Some(cosim::input::InputTable::load(&csv, &sys).unwrap());
    let s = simulate(&sys, o, &mut |_| {}).unwrap();
    // Continuous Real inputs are interpolated, discrete Integer inputs held.
    // Outputs recorded at t are those after the inputs applied at the previous point.
    let r = s.results.column("real_out").unwrap();
    let i = s.results.column("int_out").unwrap();
    assert_eq!(r[0], 0.0);
    assert_eq!(r[2], 2.5);
    assert_eq!(i[1], 1.0);
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "time,real_out\n0,1\n").unwrap();
    let e = cosim::input::InputTable::load(&bad, &sys)
        .unwrap_err()
        .to_string();
    assert!(e.contains("real_out") && e.contains("not an input"), "{e}");
}

#[test]
fn fmi2_outputs_feed_fmi3_inputs_of_other_widths() {
    let dir = temp_dir("mixed");
    let ssd = write_ssd(
        &dir,
        &[Comp("a", "CFeedthrough2"), Comp("b", "CFeedthrough3")],
        &[
            Conn("a", "real_out", "b", "float32_in", 1.0, 0.0),
            Conn("a", "gain_out", "b", "float64_in", 4.0, -1.0),
            Conn("a", "int_out", "b", "int32_in", 1.0, 0.0),
            Conn("a", "int_out", "b", "int8_in", 1.0, 0.0),
            Conn("a", "bool_out", "b", "boolean_in", 1.0, 0.0),
            Conn("a", "string_out", "b", "string_in", 1.0, 0.0),
        ],
        &[
            ("a", "real_in", "Real", "0.5"),
            ("a", "int_in", "Integer", "-5"),
            ("a", "bool_in", "Boolean", "true"),
            ("a", "string_in", "String", "x"),
        ],
        0.2,
    );
    let sys = SystemSpec::open(&ssd).unwrap();
    let s = simulate(&sys, RunOptions::for_system(&sys), &mut |_| {}).unwrap();
    let last = |n: &str| *s.results.column(n).unwrap().last().unwrap();
    assert_eq!(last("b.float32_out"), 0.5);
    assert_eq!(last("b.float64_out"), 4.0 * 0.5 - 1.0);
    assert_eq!(last("b.int32_out"), -5.0);
    assert_eq!(last("b.int8_out"), -5.0);
    assert_eq!(last("b.boolean_out"), 1.0);
    // Out of range for the destination type: an error naming the variable and time.
    let mut sys = SystemSpec::open(&ssd).unwrap();
    sys.set_from_text("a.int_in=300").unwrap();
    let e = run_error(&sys, RunOptions::for_system(&sys));
    assert!(
        e.contains("\"b\"") && e.contains("int8_in") && e.contains("t = 0"),
        "{e}"
    );
}

#[test]
fn a_shortened_last_step_is_refused_for_fixed_step_fmus() {
    let src = fmi_import::Fmu::open(&common::fmu("CSource2")).unwrap().dir;
    let dir = temp_dir("fixedstep").join("CSourceFixed.fmu");
    copy_dir(&src, &dir);
    let md = dir.join("modelDescription.xml");
    let text = std::fs::read_to_string(&md).unwrap();
    std::fs::write(
        &md,
        text.replace(
            "canHandleVariableCommunicationStepSize=\"true\"",
            "canHandleVariableCommunicationStepSize=\"false\"",
        ),
    )
    .unwrap();
    let sys = SystemSpec::open(&dir).unwrap();
    let mut o = RunOptions::for_system(&sys);
    o.step = 0.1;
    o.stop_time = 0.25;
    let e = cosim::Master::new(&sys, o.clone())
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("cannot handle variable communication step sizes"),
        "{e}"
    );
    o.stop_time = 0.3;
    assert_eq!(simulate(&sys, o, &mut |_| {}).unwrap().steps, 3);
}

fn copy_dir(src: &std::path::Path, dst: &std::path::Path) {
    std::fs::create_dir_all(dst).unwrap();
    for e in std::fs::read_dir(src).unwrap() {
        let e = e.unwrap();
        let to = dst.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to);
        } else {
            std::fs::copy(e.path(), &to).unwrap();
        }
    }
}

/// The master stepped one communication point at a time gives the rows
/// `simulate` records, for both algorithms with a multi-rate component;
/// `step_until` stops on the grid; stepping before initialization or past
/// the end is refused by name.
#[test]
fn a_stepped_master_gives_the_rows_of_a_run() {
    let sys = decay_system("stepped");
    let gain = sys.component_index("gain").unwrap();
    let int = sys.component_index("int").unwrap();
    let x_vi = sys.resolve("int.x").unwrap().1;
    let u_vi = sys.resolve("gain.gain_out").unwrap().1;
    for algorithm in [Algorithm::Jacobi, Algorithm::GaussSeidel] {
        let (u, x) = held_gain_run(&sys, algorithm);
        let mut o = RunOptions::for_system(&sys);
        o.algorithm = algorithm;
        o.step = 0.01;
        o.stop_time = 0.1;
        o.component_steps = vec![(gain, 0.05)];
        let mut m = cosim::Master::new(&sys, o).unwrap();
        let e = m.step().unwrap_err().to_string();
        assert!(e.contains("initialize"), "{e}");
        m.initialize().unwrap();
        let read = |m: &cosim::Master| {
            (
                m.value(gain, u_vi).unwrap().as_f64(),
                m.value(int, x_vi).unwrap().as_f64(),
            )
        };
        assert_eq!(read(&m), (u[0], x[0]));
        for k in 1..=4 {
            let t = m.step().unwrap();
            assert!((t - 0.01 * k as f64).abs() < 1e-15);
            assert_eq!(read(&m), (u[k], x[k]), "{algorithm:?} point {k}");
        }
        // Between two points: stops at the one before.
        let t = m.step_until(0.0765).unwrap();
        assert!((t - 0.07).abs() < 1e-15 && m.steps_taken() == 7, "{t}");
        assert_eq!(read(&m), (u[7], x[7]));
        assert!(!m.finished());
        let t = m.step_until(1.0).unwrap();
        assert_eq!((t, m.steps_taken()), (0.1, 10));
        assert_eq!(read(&m), (u[10], x[10]));
        assert!(m.finished() && m.terminated_by().is_none());
        let e = m.step().unwrap_err().to_string();
        assert!(e.contains("ended at t = 0.1"), "{e}");
        // Unpublished variables have no value; the component answers itself.
        let k_vi = sys.resolve("gain.gain").unwrap().1;
        assert!(m.value(gain, k_vi).is_none());
        let vr = sys.components[gain].variables()[k_vi].value_reference;
        let mut k = [0.0];
        cosim::Component::get_real(m.component_mut(gain), &[vr], &mut k).unwrap();
        assert_eq!(k[0], -1.0);
        m.terminate();
    }
}

/// A component's request to terminate ends a stepped run at its time.
#[test]
fn a_stepped_master_ends_where_a_component_asks() {
    let mut sys = SystemSpec::open(&common::fmu("CStair3")).unwrap();
    sys.set_from_text("max_count=3").unwrap();
    let mut o = RunOptions::for_system(&sys);
    o.step = 0.1;
    let mut m = cosim::Master::new(&sys, o).unwrap();
    m.initialize().unwrap();
    let t = m.step_until(f64::INFINITY).unwrap();
    assert!((t - 0.75).abs() < 1e-12, "{t}");
    assert_eq!(m.terminated_by().map(|(c, _)| c), Some("CStair3"));
    assert!(m.finished() && m.step().is_err());
}

/// Two CArrays3 in a chain: a's y (Float64[n]) into b's u, a's structural
/// parameter n bound by the system. Arrays go through the Float64 lane
/// element by element, recorded as `comp.y[i]`; a size mismatch is refused
/// by name before anything runs.
#[test]
fn arrays_are_exchanged_and_recorded_element_by_element() {
    let dir = temp_dir("arrays");
    let ssd = write_ssd(
        &dir,
        &[Comp("a", "CArrays3"), Comp("b", "CArrays3")],
        &[Conn("a", "y", "b", "u", 2.0, 1.0)],
        &[],
        0.1,
    );
    let mut sys = SystemSpec::open(&ssd).unwrap();
    sys.set_all_from_text(&["a.u=[1, 2, 3]".into(), "a.gain=10".into()])
        .unwrap();
    let mut o = RunOptions::for_system(&sys);
    o.step = 0.1;
    o.stop_time = 0.2;
    o.algorithm = Algorithm::GaussSeidel;
    o.outputs = Some(vec![
        sys.resolve("a.y").unwrap(),
        sys.resolve("b.x").unwrap(),
        sys.resolve("b.counts").unwrap(),
        sys.resolve("b.M").unwrap(),
    ]);
    let s = simulate(&sys, o.clone(), &mut |_| {}).unwrap();
    let names: Vec<&str> = s.results.columns.iter().map(String::as_str).collect();
    assert_eq!(
        names,
        [
            "a.y[1]",
            "a.y[2]",
            "a.y[3]",
            "b.x[1]",
            "b.x[2]",
            "b.x[3]",
            "b.counts[1]",
            "b.counts[2]",
            "b.M[1,1]",
            "b.M[1,2]",
            "b.M[1,3]",
            "b.M[2,1]",
            "b.M[2,2]",
            "b.M[2,3]"
        ]
    );
    let col = |n: &str| s.results.column(n).unwrap();
    // a.y = 10 (u + x), x' = u: at t = 0.1, x = 0.1 u.
    assert_eq!(col("a.y[3]")[1], 10.0 * (3.0 + 0.1 * 3.0));
    // b integrates 2 a.y + 1 over each step (Gauss-Seidel: a's new y).
    let u_b = |t: usize| 2.0 * col("a.y[2]")[t] + 1.0;
    assert_eq!(col("b.x[2]")[1], 0.1 * u_b(1));
    assert_eq!(col("b.M[2,3]")[2], 23.0 + 2.0);
    assert_eq!(col("b.counts[1]")[2], 2.0);

    // Resized: a.n = 2 makes a.y two elements, b.u still has three.
    sys.set_all_from_text(&["a.u=[1, 2]".into(), "a.n=2".into()])
        .unwrap();
    let e = simulate(&sys, o, &mut |_| {})
        .err()
        .unwrap()
        .error
        .to_string();
    assert!(
        e.contains("\"b\"") && e.contains("\"u\"") && e.contains("3 elements") && e.contains("a.y"),
        "{e}"
    );
}
