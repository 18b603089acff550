//! Environment files: every bundled file loads and round-trips; bad files get precise errors.

mod common;

use common::*;
use sinar_world::{Environment, EnvironmentError, World};

#[test]
fn every_bundled_environment_validates_and_round_trips() {
    let all = bundled();
    let names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "corridor",
            "diverse-inner",
            "diverse",
            "dynamic",
            "maze",
            "multi",
            "simple"
        ]
    );
    for (name, env) in &all {
        let text = env.to_toml_string();
        let again = Environment::from_toml_str(&text, env.source_name())
            .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(&again, env, "{name} round-trips");
        for s in env.start_poses() {
            World::new(env, &[s.pose()], 0).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}

#[test]
fn bundled_environments_have_the_described_contents() {
    let count = |name: &str| {
        let e = load(name);
        let targets = e
            .objects()
            .iter()
            .filter(|o| o.class == sinar_world::ObjectClass::Attractive)
            .count();
        (
            e.size(),
            e.objects().len() - targets,
            targets,
            e.start_poses().len(),
        )
    };
    assert_eq!(count("simple"), ([150.0, 100.0], 0, 2, 1));
    assert_eq!(count("corridor"), ([300.0, 125.0], 0, 2, 3));
    assert_eq!(count("maze"), ([400.0, 300.0], 6, 6, 1));
    assert_eq!(count("multi"), ([300.0, 200.0], 5, 7, 4));
    assert_eq!(count("diverse"), ([200.0, 150.0], 7, 4, 2));
    assert_eq!(count("diverse-inner"), ([200.0, 150.0], 7, 6, 2));
    for name in ["diverse", "diverse-inner"] {
        let diverse = load(name);
        assert!(
            diverse
                .objects()
                .iter()
                .filter(|o| o.class == sinar_world::ObjectClass::Attractive)
                .all(|o| o.touches_to_capture == 2)
        );
    }
    // diverse-inner keeps diverse's obstacles and start poses.
    let (a, b) = (load("diverse"), load("diverse-inner"));
    let obstacles = |e: &Environment| -> Vec<sinar_world::ObjectDef> {
        e.objects()
            .iter()
            .filter(|o| o.class == sinar_world::ObjectClass::Repulsive)
            .cloned()
            .collect()
    };
    assert_eq!(obstacles(&a), obstacles(&b));
    assert_eq!(a.start_poses(), b.start_poses());
    let dynamic = load("dynamic");
    let mover = dynamic
        .objects()
        .iter()
        .find(|o| o.motion.is_some())
        .unwrap();
    assert_eq!(mover.motion.unwrap().velocity, [0.0, 0.14]);
    // All four multi start poses can be used together.
    let multi = load("multi");
    World::new(&multi, &all_start_poses(&multi), 0).unwrap();
}

/// Parses `text` and returns the error's (line, field, message); the message must name the file.
fn error_of(text: &str) -> (usize, String, String) {
    match Environment::from_toml_str(text, "bad.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e @ EnvironmentError::Invalid { .. }) => {
            let shown = e.to_string();
            assert!(shown.starts_with("bad.toml:"), "{shown}");
            let EnvironmentError::Invalid(toml_locate::LocatedError {
                line,
                field,
                message,
                ..
            }) = e
            else {
                unreachable!()
            };
            assert!(
                shown.contains(&format!(":{line}:")) && shown.contains(&field),
                "{shown}"
            );
            (line, field, message)
        }
        Err(e) => panic!("{e}"),
    }
}

const START: &str = "size = [100, 100]\n[[start]]\nname = \"a\"\nx = 10\ny = 10\n";

#[test]
fn wrong_type_names_line_and_field() {
    let (line, field, message) = error_of(&format!(
        "{START}[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = \"big\"\n"
    ));
    assert_eq!((line, field.as_str()), (9, "object[0].radius"));
    assert!(message.contains("invalid type"), "{message}");
    let (line, field, _) = error_of("size = [100, \"x\"]\n");
    assert_eq!((line, field.as_str()), (1, "size"));
    let (line, field, _) = error_of(&format!("{START}[robot]\nrays = 2.5\n"));
    assert_eq!((line, field.as_str()), (7, "robot.rays"));
}

#[test]
fn unknown_key_names_line_and_field() {
    let (line, field, message) = error_of(&format!(
        "{START}[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = 3\ncolor = \"red\"\n"
    ));
    assert_eq!((line, field.as_str()), (10, "object[0].color"));
    assert!(message.contains("unknown field `color`"), "{message}");
    let (line, field, _) = error_of(&format!("gravity = 9.8\n{START}"));
    assert_eq!((line, field.as_str()), (1, "gravity"));
    let (line, field, _) = error_of(&format!(
        "{START}[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = 3\nmotion = {{ velocity = [0, 1], bouncy = true }}\n"
    ));
    assert_eq!((line, field.as_str()), (10, "object[0].motion.bouncy"));
}

#[test]
fn self_intersecting_polygon_is_rejected() {
    let (line, field, message) = error_of(&format!(
        "{START}[[object]]\nshape = \"polygon\"\nvertices = [[40, 40], [60, 60], [60, 40], [40, 60]]\n"
    ));
    assert_eq!((line, field.as_str()), (8, "object[0].vertices"));
    assert!(message.contains("self-intersecting"), "{message}");
}

#[test]
fn start_pose_inside_an_object_is_rejected() {
    let text = "size = [100, 100]\n[[start]]\nname = \"a\"\nx = 50\ny = 50\n[[object]]\nshape = \"rectangle\"\ncentre = [52, 50]\nsize = [4, 4]\n";
    let (line, field, message) = error_of(text);
    assert_eq!((line, field.as_str()), (4, "start[0]"));
    assert!(message.contains("object[0]"), "{message}");
    let (_, field, message) =
        error_of("size = [100, 100]\n[[start]]\nname = \"a\"\nx = 1\ny = 50\n");
    assert_eq!(field, "start[0]");
    assert!(message.contains("outside"), "{message}");
}

#[test]
fn negative_radius_and_other_bad_values_are_rejected() {
    let (line, field, message) = error_of(&format!(
        "{START}[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = -2\n"
    ));
    assert_eq!((line, field.as_str()), (9, "object[0].radius"));
    assert!(message.contains("[0.001, 10000]"), "{message}");
    let (line, field, _) = error_of(&format!("{START}[robot]\nradius = -3\n"));
    assert_eq!((line, field.as_str()), (7, "robot.radius"));
    let (_, field, _) = error_of(&format!("{START}[robot]\nmax_speed = 5\n"));
    assert_eq!(field, "robot.max_speed");
    let (_, field, _) = error_of(&format!("{START}[[object]]\nshape = \"star\"\n"));
    assert_eq!(field, "object[0].shape");
    let (_, field, message) = error_of(&format!(
        "{START}[[object]]\nshape = \"rectangle\"\ncentre = [50, 50]\nsize = [4, 4]\nradius = 3\n"
    ));
    assert_eq!(field, "object[0].radius");
    assert!(message.contains("does not take"), "{message}");
    let (_, field, _) = error_of(&format!(
        "{START}[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = 3\ncolour = \"mauve\"\n"
    ));
    assert_eq!(field, "object[0].colour");
    let (_, field, _) = error_of(&format!(
        "{START}[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = 3\ncolour = 400\n"
    ));
    assert_eq!(field, "object[0].colour");
    let (_, field, message) = error_of(&format!(
        "{START}[[object]]\nshape = \"rectangle\"\ncentre = [50, 50]\n"
    ));
    assert_eq!(field, "object[0].size");
    assert!(message.contains("needs"), "{message}");
    let (_, field, _) = error_of("size = [100, 100]\n");
    assert_eq!(field, "start");
    let (line, field, message) = error_of("[[start]]\nname = \"a\"\nx = 10\ny = 10\n");
    assert!(
        field.contains("size") && message.contains("missing"),
        "{line} {field} {message}"
    );
    let (_, field, _) = error_of(&format!(
        "{START}[[object]]\nshape = \"rectangle\"\ncentre = [50, 50]\nsize = [4, 4]\ntouches_to_capture = 2\n"
    ));
    assert_eq!(field, "object[0].touches_to_capture");
    let (_, _, message) = error_of("size = [100, 100\n");
    assert!(!message.is_empty());
}

#[test]
fn every_size_is_bounded_and_the_message_gives_the_bound() {
    use sinar_world::environment::bounds;
    let start = |size: &str| format!("size = {size}\n[[start]]\nname = \"a\"\nx = 10\ny = 10\n");
    for size in [
        "[1e308, 100]",
        "[1e15, 100]",
        "[100, 5001]",
        "[0.5, 100]",
        "[100, -1]",
        "[nan, 100]",
        "[100, inf]",
    ] {
        let (line, field, message) = error_of(&start(size));
        assert_eq!((line, field.as_str()), (1, "size"), "{size}: {message}");
        assert!(message.contains("[1, 5000]"), "{size}: {message}");
    }
    // The largest room allowed is drawn (the pictures' limit is what the bound rests on).
    assert!(
        Environment::from_toml_str(
            &start(&format!("[{0}, {0}]", bounds::MAX_ROOM_SIDE)),
            "big.toml"
        )
        .is_ok()
    );
    let cases = [
        (
            "[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = 1e300\n",
            "object[0].radius",
            "10000",
        ),
        (
            "[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = 1e-9\n",
            "object[0].radius",
            "0.001",
        ),
        (
            "[[object]]\nshape = \"disc\"\ncentre = [1e200, 50]\nradius = 1\n",
            "object[0].centre",
            "10000",
        ),
        (
            "[[object]]\nshape = \"rectangle\"\ncentre = [50, 50]\nsize = [1e12, 1]\n",
            "object[0].size",
            "10000",
        ),
        (
            "[[object]]\nshape = \"rectangle\"\ncentre = [50, 50]\nsize = [4, 4]\nrotation_deg = -inf\n",
            "object[0].rotation_deg",
            "3600",
        ),
        (
            "[[object]]\nshape = \"polygon\"\nvertices = [[0, 0], [1e300, 0], [0, 1]]\n",
            "object[0].vertices",
            "10000",
        ),
        ("[robot]\nrange = 1e308\n", "robot.range", "10000"),
        ("[robot]\nradius = 1e9\n", "robot.radius", "100"),
        ("[robot]\nnoise_sigma = 1e9\n", "robot.noise_sigma", "10"),
        ("[robot]\nmax_turn_deg = 1e9\n", "robot.max_turn_deg", "360"),
        (
            "[robot]\nmax_speed = nan\n",
            "robot.max_speed",
            "NaN is not allowed",
        ),
        (
            "[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = 3\nmotion = { velocity = [1e300, 0] }\n",
            "object[0].motion.velocity",
            "3 units",
        ),
    ];
    for (tail, wanted, bound) in cases {
        let (_, field, message) = error_of(&format!("{START}{tail}"));
        assert_eq!(field, wanted, "{tail}: {message}");
        assert!(message.contains(bound), "{tail}: {message}");
    }
    let (_, field, message) = error_of(
        "size = [100, 100]\n[[start]]\nname = \"a\"\nx = 10\ny = 10\nheading_deg = 1e300\n",
    );
    assert_eq!(field, "start[0]");
    assert!(message.contains("3600"), "{message}");
}

/// Text that is not ASCII, in a key or before one, is located like any other (the field and
/// the column count characters), not a panic.
#[test]
fn non_ascii_text_is_located() {
    let diverse = std::fs::read_to_string(environments_dir().join("diverse.toml")).unwrap();
    let line = diverse.lines().position(|l| l.starts_with("size")).unwrap() + 1;
    let text = diverse.replacen("size", "é=,[}size", 1);
    let (at, field, message) = error_of(&text);
    assert_eq!((at, field.as_str()), (line, "é"), "{message}");
    let (at, field, message) = error_of(&format!("{START}[robot]\nrayś = 3\n"));
    assert_eq!((at, field.as_str()), (7, "robot.rayś"), "{message}");
    let e = Environment::from_toml_str(&format!("{START}[robot]\nrays = \"é\"\n"), "bad.toml")
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "bad.toml:7:8: field `robot.rays`: invalid type: string \"é\", expected i64"
    );
}

#[test]
fn io_errors_name_the_file() {
    let e = Environment::load("/nonexistent/none.toml").unwrap_err();
    assert!(e.to_string().contains("/nonexistent/none.toml"));
}

#[test]
fn a_file_that_is_not_utf8_is_an_error_naming_its_line() {
    let path = std::env::temp_dir().join(format!("sinar-not-utf8-{}.toml", std::process::id()));
    std::fs::write(&path, b"size = [100, 100]\nname = \"caf\xe9\"\n").unwrap();
    let shown = Environment::load(&path).unwrap_err().to_string();
    std::fs::remove_file(&path).unwrap();
    assert!(
        shown.contains(&path.display().to_string()) && shown.contains("line 2, column 12"),
        "{shown}"
    );
}

#[test]
fn the_documented_example_is_valid() {
    let doc = std::fs::read_to_string(environments_dir().join("../docs/environments.md")).unwrap();
    let start = doc.find("```toml\n").expect("an example") + "```toml\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let env = Environment::from_toml_str(&doc[start..end], "docs/environments.md")
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(env.objects().len(), 7);
    assert_eq!(env.start_poses().len(), 2);
    let poses: Vec<_> = env.start_poses().iter().map(|s| s.pose()).collect();
    let mut w = World::new(&env, &poses, 0).unwrap();
    for _ in 0..500 {
        w.step(&[
            sinar_world::MotorCommand::turn(1.0),
            sinar_world::MotorCommand::turn(-1.0),
        ]);
    }
}

#[test]
fn what_a_file_leaves_out_follows_the_reading_set_and_what_it_says_wins() {
    use sensorimotor::Readings;
    use sinar_world::TargetRemoval;
    let bare = "size = [50, 50]\n[[start]]\nname = \"a\"\nx = 25\ny = 25\n";
    let study = Environment::from_toml_str(bare, "bare.toml").unwrap();
    let printed =
        Environment::from_toml_str_with_readings(bare, "bare.toml", Readings::Printed).unwrap();
    let params = |e: &Environment| (e.robot_params().range, e.robot_params().noise_sigma);
    assert_eq!(params(&study), (70.0, 6.0));
    assert_eq!(study.target_removal(), TargetRemoval::AfterFrame);
    assert_eq!(params(&printed), (50.0, 3.0));
    assert_eq!(printed.target_removal(), TargetRemoval::BeforeFrame);
    let explicit = format!("target_removal = \"after_frame\"\n{bare}[robot]\nrange = 40\n");
    let e =
        Environment::from_toml_str_with_readings(&explicit, "e.toml", Readings::Printed).unwrap();
    assert_eq!(
        (e.robot_params().range, e.robot_params().noise_sigma),
        (40.0, 3.0)
    );
    assert_eq!(e.target_removal(), TargetRemoval::AfterFrame);
    // Written out, a world read under the printed set keeps its values under the default set.
    let again = Environment::from_toml_str(&printed.to_toml_string(), "again.toml").unwrap();
    assert_eq!(params(&again), (50.0, 3.0));
    assert_eq!(again.target_removal(), TargetRemoval::BeforeFrame);
}
