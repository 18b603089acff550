//! Every family draws valid, playable, reproducible rooms; the checker finds walled-off
//! targets, traps narrower than the robot and starts inside objects; the hand-drawn rooms of
//! `environments/` are held to the same rules.

use proptest::prelude::*;
use sinar_rooms::{Family, Rules, Unplayable, check_playable};
use sinar_world::{Environment, ObjectClass};

fn family(name: &str) -> Family {
    Family::bundled(name).expect("bundled family")
}

#[test]
fn same_seed_and_index_give_the_same_bytes_and_others_differ() {
    for name in Family::names() {
        let f = family(name);
        let a = f.generate(7, 3).unwrap();
        let b = f.generate(7, 3).unwrap();
        assert_eq!(a.toml, b.toml, "{name}");
        assert_eq!(a.name, format!("{name}-s7-003"));
        assert_ne!(
            a.toml,
            f.generate(8, 3).unwrap().toml,
            "{name}: seeds 7 and 8"
        );
        assert_ne!(
            a.toml,
            f.generate(7, 4).unwrap().toml,
            "{name}: indices 3 and 4"
        );
        assert!(a.toml.starts_with(&format!(
            "# A room drawn from the thesis's text: family {name:?}"
        )));
        assert!(a.toml.contains("seed 7, index 3"));
        // Written once and read back, the environment writes the same way again.
        let again = Environment::from_toml_str(
            &a.environment.to_toml_string(),
            a.environment.source_name(),
        )
        .unwrap();
        assert_eq!(again, a.environment);
    }
}

#[test]
fn rooms_carry_the_names_the_text_gives() {
    let starts = |name: &str| -> Vec<String> {
        let r = family(name).generate(1, 0).unwrap();
        r.environment
            .start_poses()
            .iter()
            .map(|s| s.name.clone())
            .collect()
    };
    assert_eq!(starts("rich"), ["east", "north-west"]);
    assert_eq!(starts("corridor"), ["left", "centre", "right"]);
    assert_eq!(starts("simple"), ["centre"]);
    assert_eq!(starts("maze"), ["start"]);
    assert_eq!(starts("dynamic"), ["west"]);
    assert_eq!(
        starts("multi"),
        ["south-west", "south-east", "north-east", "north-west"]
    );
}

fn check_family_room(name: &str, seed: u64) {
    let f = family(name);
    let room = f.generate(seed, 0).unwrap_or_else(|e| panic!("{e}"));
    let env = Environment::from_toml_str(&room.toml, &format!("{}.toml", room.name)).unwrap();
    assert_eq!(env, room.environment);
    check_playable(&env, &Rules::for_radius(3.0)).unwrap_or_else(|e| panic!("{}: {e}", room.name));
    let objects = env.objects();
    let targets: Vec<_> = objects
        .iter()
        .filter(|o| o.class == ObjectClass::Attractive)
        .collect();
    let named = |n: &str| objects.iter().any(|o| o.name.as_deref() == Some(n));
    match name {
        "rich" => {
            assert!(named("U") && named("corner"), "{}", room.name);
            assert!(targets.iter().all(|t| t.touches_to_capture == 2));
            assert!(targets.len() >= 4);
        }
        "corridor" | "simple" => {
            assert_eq!(objects.len(), 2);
            assert_eq!(targets.len(), 2);
        }
        "maze" => assert!((5..=6).contains(&targets.len())),
        "dynamic" => {
            let moving: Vec<_> = objects.iter().filter(|o| o.motion.is_some()).collect();
            assert_eq!(moving.len(), 1);
            let m = moving[0].motion.unwrap();
            assert_eq!(m.velocity, [0.0, 0.14]);
            assert!(m.bounce);
            assert_eq!(targets.len(), 2);
        }
        "multi" => assert_eq!(targets.len(), 7),
        _ => unreachable!(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 50, ..ProptestConfig::default() })]
    #[test]
    fn every_rich_room_is_valid_and_playable(seed in any::<u64>()) { check_family_room("rich", seed) }
    #[test]
    fn every_corridor_room_is_valid_and_playable(seed in any::<u64>()) { check_family_room("corridor", seed) }
    #[test]
    fn every_simple_room_is_valid_and_playable(seed in any::<u64>()) { check_family_room("simple", seed) }
    #[test]
    fn every_maze_room_is_valid_and_playable(seed in any::<u64>()) { check_family_room("maze", seed) }
    #[test]
    fn every_dynamic_room_is_valid_and_playable(seed in any::<u64>()) { check_family_room("dynamic", seed) }
    #[test]
    fn every_multi_room_is_valid_and_playable(seed in any::<u64>()) { check_family_room("multi", seed) }
}

const BOX: &str = r#"
size = [100, 60]
[[start]]
name = "a"
x = 20
y = 30
heading_deg = 0
"#;

#[test]
fn a_walled_off_target_is_found() {
    // A wall from the bottom to the top at x = 60: the target behind it cannot be reached.
    let text = format!(
        "{BOX}\n[[object]]\nname = \"wall\"\nshape = \"rectangle\"\ncentre = [60, 30]\nsize = [6, 60]\n\n\
         [[object]]\nname = \"target\"\nshape = \"disc\"\ncentre = [85, 30]\nradius = 4\nclass = \"attractive\"\n"
    );
    let env = Environment::from_toml_str(&text, "walled.toml").unwrap();
    let e = check_playable(&env, &Rules::for_radius(3.0)).unwrap_err();
    assert!(matches!(e, Unplayable::Unreachable { .. }), "{e}");
    assert!(e.to_string().contains("(target)"), "{e}");
    // With a door of 12 in the wall, it is reached.
    let text = text.replace(
        "centre = [60, 30]\nsize = [6, 60]",
        "centre = [60, 24]\nsize = [6, 48]",
    );
    let env = Environment::from_toml_str(&text, "door.toml").unwrap();
    check_playable(&env, &Rules::for_radius(3.0)).unwrap();
}

#[test]
fn a_gap_narrower_than_the_robot_is_refused() {
    // A wall leaving a 5-unit slot at the top: narrower than the robot's 6-unit disc.
    let text = format!(
        "{BOX}\n[[object]]\nname = \"wall\"\nshape = \"rectangle\"\ncentre = [60, 27.5]\nsize = [6, 55]\n"
    );
    let env = Environment::from_toml_str(&text, "slot.toml").unwrap();
    let e = check_playable(&env, &Rules::for_radius(3.0)).unwrap_err();
    assert!(matches!(e, Unplayable::NarrowGap { .. }), "{e}");
    assert!(e.to_string().contains("the top wall"), "{e}");
    // Even a checker without the passage rule finds the target behind the slot unreachable.
    let text = format!(
        "{text}\n[[object]]\nshape = \"disc\"\ncentre = [85, 30]\nradius = 4\nclass = \"attractive\"\n"
    );
    let env = Environment::from_toml_str(&text, "slot.toml").unwrap();
    let rules = Rules {
        min_passage: 0.0,
        ..Rules::for_radius(3.0)
    };
    assert!(matches!(
        check_playable(&env, &rules),
        Err(Unplayable::Unreachable { .. })
    ));
}

#[test]
fn a_start_against_an_object_or_a_wall_is_refused() {
    let text = format!(
        "{BOX}\n[[object]]\nname = \"post\"\nshape = \"disc\"\ncentre = [27.5, 30]\nradius = 4\n"
    );
    let env = Environment::from_toml_str(&text, "post.toml").unwrap();
    let e = check_playable(&env, &Rules::for_radius(3.0)).unwrap_err();
    assert!(matches!(e, Unplayable::StartBlocked { .. }), "{e}");
    let text = BOX.replace("x = 20", "x = 3.5");
    let env = Environment::from_toml_str(&text, "wall.toml").unwrap();
    let e = check_playable(&env, &Rules::for_radius(3.0)).unwrap_err();
    assert!(e.to_string().contains("left wall"), "{e}");
}

/// The hand-drawn rooms under the same rules. diverse-inner, simple and dynamic meet them all;
/// the others break only the passage rule (every target is still reachable from every start):
/// - diverse.toml: its "target in the U" stands 4 from the U's base (the robot can touch it
///   but not pass behind it);
/// - corridor.toml: its targets stand 6 from the end walls, neither flush nor 8 apart;
/// - multi.toml: its pocket targets stand 5.66 from the south and north arms (its corner
///   targets 7 from the walls);
/// - maze.toml: its corner targets stand 7 from the walls.
#[test]
fn the_hand_drawn_rooms_meet_the_rules_or_say_which_they_break() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../environments");
    let rules = Rules::for_radius(3.0);
    for (file, expect) in [
        ("diverse-inner.toml", None),
        ("diverse.toml", Some("narrow")),
        ("simple.toml", None),
        ("dynamic.toml", None),
        ("corridor.toml", Some("narrow")),
        ("multi.toml", Some("narrow")),
        ("maze.toml", Some("narrow")),
    ] {
        let env = Environment::load(format!("{dir}/{file}")).unwrap();
        let got = check_playable(&env, &rules);
        match (expect, &got) {
            (None, Ok(_)) => {}
            (Some("narrow"), Err(Unplayable::NarrowGap { .. })) => {}
            _ => panic!("{file}: {got:?}"),
        }
        // Every one of them lets the robot reach every target: only the passage rule is broken.
        let loose = Rules {
            min_passage: 0.0,
            ..rules
        };
        check_playable(&env, &loose).unwrap_or_else(|e| panic!("{file}: {e}"));
    }
}
