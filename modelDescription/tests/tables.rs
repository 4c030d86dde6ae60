//! The table rules, the GUID and the writers.

use model_description::units::{self, DEG_PER_RAD};
use model_description::{TableError, Variable};

/// A small table with the kinds of variable the writers handle: a Real
/// input shown in degrees, a tunable and a fixed parameter, a held output.
mod fixture {
    use model_description::units::{RADIAN, SECOND};
    use model_description::{
        variable_table, Capabilities, DefaultExperiment, FmuDescription, ModelInfo, Variable,
    };

    variable_table! {
        U = 1 => Variable::real("u", "Input angle").input().start_real(0.0)
            .unit_displayed(&RADIAN, "deg");
        TAU = 2 => Variable::real("tau", "Time constant").tunable().start_real(0.1)
            .unit(&SECOND).min(1e-6);
        N = 3 => Variable::integer("samples", "Samples per step").fixed().start_integer(1);
        Y = 4 => Variable::real("y", "Output, held between steps").output().discrete()
            .unit_displayed(&RADIAN, "deg");
    }

    pub fn description() -> FmuDescription {
        FmuDescription {
            info: ModelInfo {
                model_name: "Fixture",
                model_identifier: "Fixture",
                description: "Writer test table",
                author: "test",
                version: "0.1.0",
                license: "MIT OR Apache-2.0",
                default_experiment: DefaultExperiment {
                    start_time: 0.0,
                    stop_time: 1.0,
                    step_size: 0.01,
                },
                capabilities: Capabilities {
                    can_handle_variable_communication_step_size: true,
                    can_get_and_set_fmu_state: false,
                    can_serialize_fmu_state: false,
                },
            },
            variables: variables(),
        }
    }
}
use fixture as table;

#[test]
fn degree_factor_is_180_over_pi() {
    assert_eq!(DEG_PER_RAD, 180.0 / std::f64::consts::PI);
    assert_eq!(units::DEGREE.factor, DEG_PER_RAD);
    assert_eq!(units::DEGREE_UNIT.factor, std::f64::consts::PI / 180.0);
}

/// On a rotation each quantity's unit is the translation's times
/// `m^dm rad^drad` (m -> rad, N -> N.m, N/m -> N.m/rad, kg -> kg.m2, ...),
/// and every display unit is one its unit declares.
#[test]
fn axis_quantities_differ_between_translation_and_rotation_as_mechanics_says() {
    use units::AxisQuantity::*;
    for (q, dm, drad) in [
        (Position, -1, 1),
        (Velocity, -1, 1),
        (Force, 1, 0),
        (Stiffness, 2, -1),
        (Damping, 2, -1),
        (Inertia, 2, 0),
    ] {
        let (t, t_display) = q.unit(false);
        let (r, r_display) = q.unit(true);
        assert_eq!((t.kg, t.s, t.a, t.rad), (r.kg, r.s, r.a, 0), "{q:?}");
        assert_eq!((r.m - t.m, r.rad - t.rad), (dm, drad), "{q:?}");
        for (u, d) in [(t, t_display), (r, r_display)] {
            if let Some(d) = d {
                assert!(u.display_units.iter().any(|du| du.name == d), "{q:?}: {d}");
            }
        }
    }
    assert_eq!(Position.unit(true).1, Some("deg"));
    assert_eq!(Velocity.unit(true).1, Some("deg/s"));
}

#[test]
fn guid_is_deterministic_and_follows_the_content() {
    let a = table::description();
    assert_eq!(a.guid(), table::description().guid());
    let g = a.guid();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    assert_eq!(g.matches('-').count(), 4);
    let mut b = a.clone();
    b.variables[0].start = Some(model_description::Start::Real(0.5));
    assert_ne!(b.guid(), g, "a changed start value changes the GUID");
    let mut c = a.clone();
    c.variables[0].description = "another wording";
    assert_eq!(c.guid(), g, "descriptions do not change the interface");
}

#[test]
fn the_writers_are_deterministic_and_carry_the_guid() {
    let d = table::description();
    let x2 = d.fmi2_xml().unwrap();
    let x3 = d.fmi3_xml().unwrap();
    assert_eq!(x2, d.fmi2_xml().unwrap());
    assert!(x2.contains(&format!("guid=\"{}\"", d.guid())));
    assert!(x3.contains(&format!("instantiationToken=\"{}\"", d.guid())));
    assert!(x3.contains("<Float64 name=\"time\" valueReference=\"0\""));
    assert!(
        !x2.contains("name=\"time\""),
        "FMI 2.0 has no time variable (FMI Library rejects one without start)"
    );
    assert!(x2.contains("<DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/>"));
    // Outputs have no start; FMI 2.0 indices of outputs in ModelStructure.
    assert!(x2.contains("<Unknown index=\"4\" dependencies=\"\"/>"));
    assert!(x3.contains("<Output valueReference=\"4\" dependencies=\"\"/>"));
    let html = d.html();
    for v in &d.variables {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{} documented",
            v.name
        );
    }
}

fn with(v: Variable) -> model_description::FmuDescription {
    let mut d = table::description();
    d.variables.push(v);
    d
}

#[test]
fn table_mistakes_are_named() {
    use model_description::units::RADIAN;
    let dup = with(
        Variable::real("u", "again")
            .input()
            .start_real(0.0)
            .with_vr(50),
    );
    assert!(matches!(
        dup.validate(),
        Err(TableError::DuplicateName { name: "u", .. })
    ));
    let vr = with(Variable::real("w", "w").input().start_real(0.0).with_vr(1));
    assert!(matches!(
        vr.validate(),
        Err(TableError::DuplicateValueReference { vr: 1, .. })
    ));
    let nostart = with(Variable::real("w", "w").input().with_vr(50));
    assert!(matches!(
        nostart.validate(),
        Err(TableError::MissingStart { name: "w", .. })
    ));
    let du = with(
        Variable::real("w", "w")
            .input()
            .start_real(0.0)
            .unit_displayed(&RADIAN, "grad")
            .with_vr(50),
    );
    assert!(matches!(
        du.validate(),
        Err(TableError::UnknownDisplayUnit {
            display: "grad",
            ..
        })
    ));
    let range = with(
        Variable::real("w", "w")
            .tunable()
            .start_real(5.0)
            .max(1.0)
            .with_vr(50),
    );
    assert!(matches!(
        range.validate(),
        Err(TableError::StartOutOfRange { .. })
    ));
    let nan = with(
        Variable::real("w", "w")
            .tunable()
            .start_real(f64::NAN)
            .with_vr(50),
    );
    assert!(matches!(nan.validate(), Err(TableError::NotFinite { .. })));
    let time = with(
        Variable::real("w", "w")
            .tunable()
            .start_real(0.0)
            .with_vr(0),
    );
    assert!(matches!(
        time.validate(),
        Err(TableError::ReservedValueReference { .. })
    ));
    let dep = with(
        Variable::real("w", "w")
            .output()
            .depends_on(&[table::TAU])
            .with_vr(50),
    );
    assert!(matches!(
        dep.validate(),
        Err(TableError::DependencyNotInput { vr: 2, .. })
    ));
    let unit_int = with(
        Variable::integer("n", "n")
            .tunable()
            .start_integer(1)
            .unit(&RADIAN)
            .with_vr(50),
    );
    assert!(matches!(
        unit_int.validate(),
        Err(TableError::AttributeOnNonReal { .. })
    ));
    assert!(
        unit_int.fmi2_xml().is_err(),
        "the writers refuse an invalid table"
    );
}

#[test]
fn illegal_combinations_are_named_and_every_problem_is_reported() {
    use model_description::{Initial, Variability};
    // An input with initial="exact" (inputs take none), a tunable output
    // (outputs are discrete or continuous) and a parameter without start:
    // three problems, all reported.
    let mut input = Variable::real("u_exact", "input with an initial")
        .input()
        .start_real(0.0)
        .with_vr(60);
    input.initial = Some(Initial::Exact);
    let mut output = Variable::real("y_tunable", "tunable output")
        .output()
        .with_vr(61);
    output.variability = Variability::Tunable;
    let mut param = Variable::real("p", "parameter without start")
        .tunable()
        .with_vr(62);
    param.start = None;
    let mut d = table::description();
    d.variables.extend([input, output, param]);
    let Err(TableError::Several { problems, .. }) = d.validate() else {
        panic!("expected several problems: {:?}", d.validate());
    };
    assert_eq!(problems.len(), 3, "{problems:#?}");
    let text: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
    assert!(
        text[0].contains("\"u_exact\"")
            && text[0].contains("initial=\"exact\" is not allowed with causality=\"input\""),
        "{}",
        text[0]
    );
    assert!(
        text[1].contains("\"y_tunable\"")
            && text[1].contains("causality=\"output\" with variability=\"tunable\" is not allowed"),
        "{}",
        text[1]
    );
    assert!(matches!(
        problems[2],
        TableError::MissingStart { name: "p", .. }
    ));
    let all = d.validate().unwrap_err().to_string();
    assert!(
        all.contains("3 problems") && all.contains("u_exact") && all.contains("\"p\""),
        "{all}"
    );
    // The unchanged table has none.
    assert_eq!(table::description().problems(), vec![]);
}
