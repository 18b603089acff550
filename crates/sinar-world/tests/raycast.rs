//! The grid traversal agrees with brute force on random worlds; rays against hand-computed cases.

mod common;

use common::*;
use proptest::prelude::*;
use sinar_world::{Environment, ObjectRef, Pose, Vec2, World};

/// A random room of rectangles, regular polygons, discs, concave polygons and one moving block,
/// with a start pose kept free in the corner.
fn random_env(seed: u64, n: usize) -> Environment {
    random_env_with(seed, n, "")
}

/// [`random_env`] with extra `[robot]` settings.
fn random_env_with(seed: u64, n: usize, robot: &str) -> Environment {
    let mut rng = Xs(seed | 1);
    let mut text =
        format!("size = [200, 150]\n[robot]\n{robot}\n[[start]]\nname = \"a\"\nx = 8\ny = 8\n");
    for k in 0..n {
        let (cx, cy) = (rng.range(40.0, 190.0), rng.range(40.0, 140.0));
        let class = if rng.next_f64() < 0.3 {
            "attractive"
        } else {
            "repulsive"
        };
        let body = match k % 4 {
            0 => format!(
                "shape = \"rectangle\"\ncentre = [{cx}, {cy}]\nsize = [{}, {}]\nrotation_deg = {}\n",
                rng.range(1.0, 30.0),
                rng.range(1.0, 30.0),
                rng.range(0.0, 360.0)
            ),
            1 => format!(
                "shape = \"regular\"\ncentre = [{cx}, {cy}]\nradius = {}\nsides = {}\nrotation_deg = {}\n",
                rng.range(1.0, 15.0),
                3 + (rng.next_f64() * 6.0) as usize,
                rng.range(0.0, 360.0)
            ),
            2 => format!(
                "shape = \"disc\"\ncentre = [{cx}, {cy}]\nradius = {}\n",
                rng.range(0.5, 12.0)
            ),
            _ => {
                // A concave arrow-head.
                let s = rng.range(3.0, 12.0);
                format!(
                    "shape = \"polygon\"\nvertices = [[{}, {}], [{}, {}], [{}, {}], [{}, {}]]\n",
                    cx - s,
                    cy - s,
                    cx + s,
                    cy,
                    cx - s,
                    cy + s,
                    cx - s * 0.3,
                    cy
                )
            }
        };
        text.push_str(&format!("[[object]]\n{body}class = \"{class}\"\n"));
    }
    // Overlapping random objects are fine for rays; a moving one must start clear, so it gets a
    // spot in the free corner.
    text.push_str("[[object]]\nshape = \"rectangle\"\ncentre = [8, 140]\nsize = [6, 6]\nmotion = { velocity = [0.3, -0.2] }\n");
    Environment::from_toml_str(&text, "random.toml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn grid_agrees_with_brute_force(seed in any::<u64>(), n in 0usize..40, steps in 0usize..30) {
        let env = random_env(seed, n);
        let mut w = World::new(&env, &[Pose::new(8.0, 8.0, 45.0)], seed).unwrap();
        // Move the moving block a little so the dynamic list is exercised after motion.
        for _ in 0..steps {
            w.step(&[sinar_world::MotorCommand::turn(3.0)]);
        }
        let mut rng = Xs(seed ^ 0xABCDEF);
        for _ in 0..200 {
            let origin = Vec2::new(rng.range(-20.0, 220.0), rng.range(-20.0, 170.0));
            let angle = rng.range(-180.0, 180.0);
            let max = rng.range(1.0, 300.0);
            let a = w.cast_ray(origin, angle, max, Some(0));
            let b = w.cast_brute_force(origin, angle, max, Some(0));
            match (a, b) {
                (None, None) => {}
                (Some(a), Some(b)) => prop_assert!((a.distance - b.distance).abs() < 1e-9, "{a:?} vs {b:?}"),
                (a, b) => prop_assert!(false, "grid {a:?} vs brute {b:?} from {origin:?} at {angle}"),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Sensing casts a robot's rays together (the fan); every hit must be the one a grid
    /// traversal per ray gives along the same direction, to the bit, for any field of view and
    /// ray count, with other robots around, after motion.
    #[test]
    fn fan_agrees_with_one_cast_per_ray(
        seed in any::<u64>(),
        n in 0usize..40,
        rays in 1usize..140,
        fov in prop_oneof![Just(180.0), 1.0f64..360.0],
        steps in 0usize..10,
    ) {
        let env = random_env_with(seed, n, &format!("rays = {rays}\nfov_deg = {fov}\nnoise_sigma = 0\n"));
        // Clear of every random object: their centres lie at x, y ≥ 40 and none reaches more
        // than 22 from its centre (a 30 × 30 rectangle's half-diagonal is 21.2).
        let spots = [(8.0, 8.0), (8.0, 30.0), (30.0, 8.0), (16.0, 16.0)];
        let poses: Vec<Pose> = spots.iter().map(|&(x, y)| Pose::new(x, y, 0.0)).collect();
        let mut w = World::new(&env, &poses, seed).unwrap();
        let mut rng = Xs(seed ^ 0x5EED);
        for robot in 0..poses.len() {
            // Random poses where free (refused ones keep the robot where it is).
            for _ in 0..20 {
                let pose = Pose::new(rng.range(4.0, 196.0), rng.range(4.0, 146.0), rng.range(-720.0, 720.0));
                if w.set_robot_pose(robot, pose).is_ok() {
                    break;
                }
            }
        }
        for step in 0..=steps {
            for robot in 0..poses.len() {
                let fan = w.scan(robot).unwrap();
                let reference = w.scan_per_ray(robot).unwrap();
                prop_assert_eq!((fan.len(), reference.len()), (rays, rays));
                for (k, (a, b)) in fan.iter().zip(&reference).enumerate() {
                    let same = match (a, b) {
                        (None, None) => true,
                        (Some(a), Some(b)) => a.distance.to_bits() == b.distance.to_bits()
                            && a.object == b.object
                            && a.hue.to_bits() == b.hue.to_bits(),
                        _ => false,
                    };
                    prop_assert!(same, "step {step} robot {robot} ray {k}: fan {a:?} vs per-ray {b:?}");
                }
            }
            w.step(&[sinar_world::MotorCommand::turn(7.0), sinar_world::MotorCommand::turn(-11.0)]);
        }
    }
}

#[test]
fn rays_hit_hand_computed_points() {
    let text = r#"
size = [100, 100]
[robot]
noise_sigma = 0
[[start]]
name = "a"
x = 10
y = 50
[[object]]
shape = "rectangle"
centre = [50, 50]
size = [10, 10]
[[object]]
shape = "disc"
centre = [50, 80]
radius = 5
[[object]]
shape = "polygon"
vertices = [[70, 10], [90, 10], [90, 30], [85, 30], [85, 15], [75, 15], [75, 30], [70, 30]]
"#;
    let env = Environment::from_toml_str(text, "hand.toml").unwrap();
    let w = World::new(&env, &[Pose::new(10.0, 50.0, 0.0)], 0).unwrap();
    let o = Vec2::new(10.0, 50.0);
    // Straight at the square's face x = 45.
    let h = w.cast_ray(o, 0.0, 200.0, Some(0)).unwrap();
    assert_eq!((h.distance, h.object), (35.0, ObjectRef::Object(0)));
    // Grazing the square's corner (45, 55).
    let corner = Vec2::new(45.0, 55.0) - o;
    let h = w.cast_ray(o, corner.angle_deg(), 200.0, Some(0)).unwrap();
    assert!((h.distance - corner.length()).abs() < 1e-9);
    // The disc: from (10, 80) along +x, the circle's near point x = 45.
    let h = w.cast_ray(Vec2::new(10.0, 80.0), 0.0, 200.0, None).unwrap();
    assert!((h.distance - 35.0).abs() < 1e-12);
    assert_eq!(h.object, ObjectRef::Object(1));
    // From inside the square: the exit face.
    let h = w
        .cast_ray(Vec2::new(50.0, 50.0), 90.0, 200.0, None)
        .unwrap();
    assert!((h.distance - 5.0).abs() < 1e-12);
    // Down into the U's notch (x 75..85): the notch floor y = 15, not the arms' tops.
    let h = w
        .cast_ray(Vec2::new(80.0, 60.0), -90.0, 200.0, None)
        .unwrap();
    assert!((h.distance - 45.0).abs() < 1e-12, "{h:?}");
    let h = w
        .cast_ray(Vec2::new(72.0, 60.0), -90.0, 200.0, None)
        .unwrap();
    assert!((h.distance - 30.0).abs() < 1e-12, "{h:?}");
    // Nothing within range.
    assert!(
        w.cast_ray(Vec2::new(10.0, 20.0), 180.0, 5.0, None)
            .is_none()
    );
    // The wall behind: the left wall's face x = 0.
    let h = w
        .cast_ray(Vec2::new(10.0, 20.0), 180.0, 50.0, None)
        .unwrap();
    assert_eq!((h.distance, h.object), (10.0, ObjectRef::Wall(3)));
}

/// A room of 100 × 100 with nothing in it and the robots' `[robot]` settings `robot`, exact
/// readings, radius 3 and range 50 (the rays reach 53 from a robot's centre).
fn empty_room(robot: &str, objects: &str) -> Environment {
    let text = format!(
        "size = [100, 100]\n[robot]\nradius = 3\nrange = 50\nnoise_sigma = 0\n{robot}\n\
         [[start]]\nname = \"a\"\nx = 50\ny = 50\n{objects}"
    );
    Environment::from_toml_str(&text, "room.toml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Whether the fan's hits are the per-ray casts' to the bit.
fn same_hits(w: &World, robot: usize) -> bool {
    let (fan, reference) = (w.scan(robot).unwrap(), w.scan_per_ray(robot).unwrap());
    fan.len() == w.robot_params().rays
        && fan.len() == reference.len()
        && fan.iter().zip(&reference).all(|(a, b)| match (a, b) {
            (None, None) => true,
            (Some(a), Some(b)) => {
                a.distance.to_bits() == b.distance.to_bits() && a.object == b.object
            }
            _ => false,
        })
}

/// An edge that ends just ahead of a robot's lateral axis is not "wholly behind" it, whichever
/// of its ends that is: seen from (50, 50) facing +x, the bottom of a box from (45, 60) to
/// (50 + 5·10⁻⁷, 60) and the top of one from (45, 40) to (50 + 5·10⁻⁷, 40) end 5·10⁻⁷ ahead of
/// the robot, and the rays abeam (+90° and −90°, the last and the first of 67 over 180°) meet
/// them 10 from the robot's centre. (A polygon's edges run round it one way, so the near end
/// is the first of one edge and the last of the other.)
#[test]
fn an_edge_ending_just_ahead_of_the_lateral_axis_is_seen_abeam() {
    let env = empty_room(
        "",
        "[[object]]\nshape = \"polygon\"\n\
         vertices = [[45, 60], [50.0000005, 60], [50.0000005, 62], [45, 62]]\n\
         [[object]]\nshape = \"polygon\"\n\
         vertices = [[45, 38], [50.0000005, 38], [50.0000005, 40], [45, 40]]\n",
    );
    let w = World::new(&env, &[Pose::new(50.0, 50.0, 0.0)], 0).unwrap();
    for (ray, what) in [(66, "the upper box's bottom"), (0, "the lower box's top")] {
        let hit = w.scan(0).unwrap()[ray].expect(what);
        assert!((hit.distance - 10.0).abs() < 1e-9, "{what}: {hit:?}");
    }
    assert!(same_hits(&w, 0));
}

/// Each robot's true ranges are its own: of two robots facing +x along y = 50, after a step
/// straight on the one that started at (80, 50) has the right wall 100 − x from its centre
/// straight ahead (its ray 33 of 67), and the one that started at (20, 50) has nothing within
/// its reach of 53 there (the other robot's body is about 57 away). Its ray report agrees.
#[test]
fn each_robot_has_its_own_true_ranges() {
    let env = empty_room("", "");
    let poses = [Pose::new(20.0, 50.0, 0.0), Pose::new(80.0, 50.0, 0.0)];
    let mut w = World::new(&env, &poses, 0).unwrap();
    w.step(&[sinar_world::MotorCommand::turn(0.0); 2]);
    let x = w.robots()[1].pose.x;
    assert!(x > 80.0 && x < 85.0, "{x}");
    assert_eq!(w.true_ranges(0)[33], f64::INFINITY);
    let ahead = w.true_ranges(1)[33];
    assert!((ahead - (100.0 - x)).abs() < 1e-9, "{ahead} with x = {x}");
    // The report of its rays says the same, with the frame's readings: the distance reading
    // is what lies beyond the radius, as a share of the range, (ahead − 3)/50.
    let report = w.ray_report(1).unwrap();
    assert_eq!(report.len(), 67);
    assert_eq!(report[33].range, Some(ahead));
    assert!((report[33].distance_reading - (ahead - 3.0) / 50.0).abs() < 1e-12);
    assert_eq!(report[33].distance_reading, w.frames()[1].distances[33]);
    // Ray 66 looks 90° left of the heading (0°): at 90° in the world.
    let last = &report[66];
    assert_eq!((last.index, last.angle_deg), (66, 90.0));
    assert!((last.world_angle_deg - (w.robots()[1].pose.heading_deg + 90.0)).abs() < 1e-12);
    assert!((last.world_angle_deg - 90.0).abs() < 1e-9, "{last:?}");
}

/// A small disc far ahead is not culled: radius 0.5, centre 40 ahead of a robot whose rays
/// reach 53, is seen 39.5 from the robot's centre (no ray reaches a disc whose centre lies
/// beyond 53 + 0.5 + 1, the reach plus its radius plus a unit of margin; 40 is well within).
#[test]
fn a_small_disc_far_ahead_is_seen() {
    let env = empty_room(
        "",
        "[[object]]\nshape = \"disc\"\ncentre = [90, 50]\nradius = 0.5\n",
    );
    let w = World::new(&env, &[Pose::new(50.0, 50.0, 0.0)], 0).unwrap();
    let hit = w.scan(0).unwrap()[33].expect("the small disc");
    assert!((hit.distance - 39.5).abs() < 1e-9, "{hit:?}");
    assert!(same_hits(&w, 0));
}

/// A fan whose rays reach round to straight behind (360°, rays at ±180°) is cast ray by ray,
/// as its table of pseudo-angles cannot wrap there: a robot straight behind, 7 away, and the
/// walls are seen as the per-ray casts see them, on both outermost rays.
#[test]
fn a_fan_all_the_way_round_sees_what_one_cast_per_ray_sees() {
    let env = empty_room("rays = 361\nfov_deg = 360", "");
    let poses = [Pose::new(50.0, 50.0, 0.0), Pose::new(43.0, 50.0, 0.0)];
    let w = World::new(&env, &poses, 0).unwrap();
    let scan = w.scan(0).unwrap();
    for ray in [0, 360] {
        let hit = scan[ray].expect("the robot behind");
        assert_eq!(hit.object, ObjectRef::Robot(1), "ray {ray}");
        assert!((hit.distance - 4.0).abs() < 1e-9, "ray {ray}: {hit:?}");
    }
    assert!(same_hits(&w, 0));
}

/// A robot set down far from where it last looked (40 units, beyond the 5.3 it may move before
/// its nearby edges are gathered again) sees the walls of its new place: facing the right wall
/// from (10, 50) it sees nothing within its reach of 53 straight ahead; from (90, 50) it sees
/// the wall 10 from its centre, as the per-ray casts do.
#[test]
fn a_robot_set_down_far_away_sees_its_new_place() {
    let env = empty_room("", "");
    let mut w = World::new(&env, &[Pose::new(10.0, 50.0, 0.0)], 0).unwrap();
    let ahead = |w: &World| w.scan(0).unwrap()[w.robot_params().rays / 2];
    assert!(ahead(&w).is_none(), "the right wall is 90 away");
    w.set_robot_pose(0, Pose::new(90.0, 50.0, 0.0)).unwrap();
    let hit = ahead(&w).expect("the right wall, 10 away");
    assert!((hit.distance - 10.0).abs() < 1e-9, "{hit:?}");
    assert!(same_hits(&w, 0));
}

/// A robot straight behind another whose rays cover 358°: its arc of directions passes the
/// wrap of the pseudo-angle at 180°, and the rays on both sides of it see the robot.
#[test]
fn a_robot_straight_behind_is_seen_on_both_sides_of_the_wrap() {
    let env = empty_room("rays = 359\nfov_deg = 358", "");
    let poses = [Pose::new(50.0, 50.0, 0.0), Pose::new(43.0, 50.0, 0.0)];
    let w = World::new(&env, &poses, 0).unwrap();
    let hits = w.scan(0).unwrap();
    // Ray k looks at −179° + k degrees. Robot 1's centre is 7 behind robot 0's; its disc of
    // radius 3 subtends asin(3/7) = 25.4° on either side of straight behind: rays at ±155° to
    // ±179° (0 to 24, and 334 to 358) meet it, those at ±154° (25 and 333) pass it.
    for k in (0..25).chain(334..359) {
        let h = hits[k].unwrap_or_else(|| panic!("ray {k} sees nothing"));
        assert_eq!(h.object, ObjectRef::Robot(1), "ray {k}");
    }
    for k in [25, 333] {
        assert_ne!(
            hits[k].map(|h| h.object),
            Some(ObjectRef::Robot(1)),
            "ray {k}"
        );
    }
    // At ±179°, 1° off the line of centres: 7·cos 1° − √(3² − (7·sin 1°)²)
    // = 6.99893 − 2.99751 = 4.00142.
    for k in [0, 358] {
        let d = hits[k].unwrap().distance;
        assert!((d - 4.00142).abs() < 1e-5, "ray {k} at {d}");
    }
    assert!(same_hits(&w, 0));
}

/// A wall 10⁻⁸ within the rays' reach (53) is seen: the edges the fan gathers are those within
/// the reach, not within a little less.
#[test]
fn a_wall_just_within_reach_is_seen() {
    let env = empty_room("", "");
    // The right wall's face x = 100 lies 100 − 47.00000001 = 52.99999999 straight ahead.
    let w = World::new(&env, &[Pose::new(47.000_000_01, 50.0, 0.0)], 0).unwrap();
    let hits = w.scan(0).unwrap();
    let ahead = hits[33].expect("the ray straight ahead sees the wall");
    assert!((ahead.distance - 52.999_999_99).abs() < 1e-12, "{ahead:?}");
    // The next ray, 180°/66 = 2.73° off, would meet the wall at 52.99999999 / cos 2.73° = 53.06:
    // beyond reach.
    assert!(hits[32].is_none() && hits[34].is_none());
    assert!(same_hits(&w, 0));
}

/// A robot in the corner at the world's origin, within a gathering margin of it (0.1 of the
/// reach, 5.3): its first cast gathers the edges near it all the same.
#[test]
fn a_robot_by_the_worlds_origin_sees_the_walls_on_its_first_cast() {
    let env = empty_room("", "");
    // At (3.5, 3.5), 4.95 from the origin, facing −x: straight ahead (ray 33) the left wall's
    // face x = 0 is 3.5 away; to the left (ray 66, −90° in the world), the bottom wall's y = 0,
    // also 3.5; to the right (ray 0, +y) the top wall is 96.5 away, beyond reach.
    let w = World::new(&env, &[Pose::new(3.5, 3.5, 180.0)], 0).unwrap();
    let hits = w.scan(0).unwrap();
    let ahead = hits[33].expect("the left wall straight ahead");
    assert_eq!(ahead.object, ObjectRef::Wall(3));
    for k in [33, 66] {
        let d = hits[k].unwrap().distance;
        assert!((d - 3.5).abs() < 1e-12, "ray {k} at {d}");
    }
    assert!(hits[0].is_none());
    assert!(same_hits(&w, 0));
}

/// Two bodies hit at exactly the same distance, one on the other: the lower index wins, in the
/// grid's cast, the reference and the fan alike. Two equal discs (the discs' path), and two
/// equal boxes, whose near faces the grid meets in the same cell, where it keeps the first
/// edge it met.
#[test]
fn of_two_bodies_hit_at_the_same_distance_the_first_wins() {
    let disc = "[[object]]\nshape = \"disc\"\ncentre = [80, 50]\nradius = 5\n";
    let square = "[[object]]\nshape = \"rectangle\"\ncentre = [80, 50]\nsize = [10, 10]\n";
    for body in [disc, square] {
        let env = empty_room("", &format!("{body}{body}"));
        // From (50, 50) along +x, both bodies' near point or face x = 75: 25 away.
        let w = World::new(&env, &[Pose::new(50.0, 50.0, 0.0)], 0).unwrap();
        let o = Vec2::new(50.0, 50.0);
        let first = (25.0, ObjectRef::Object(0));
        let h = w.cast_ray(o, 0.0, 53.0, Some(0)).unwrap();
        assert_eq!((h.distance, h.object), first, "{body}");
        let h = w.cast_brute_force(o, 0.0, 53.0, Some(0)).unwrap();
        assert_eq!((h.distance, h.object), first, "{body}");
        let h = w.scan(0).unwrap()[33].unwrap();
        assert_eq!((h.distance, h.object), first, "{body}");
    }
}

/// Step cost of one robot in `diverse` (release: `cargo test --release -p sinar-world --test
/// raycast -- --ignored --nocapture`).
#[test]
#[ignore]
fn step_cost() {
    let mut env = load("diverse");
    for sigma in [3.0, 0.0] {
        env.robot_params_mut().noise_sigma = sigma;
        let mut w = World::new(&env, &[env.start_poses()[0].pose()], 1).unwrap();
        let mut rng = Xs(99);
        let commands: Vec<_> = (0..1024)
            .map(|_| sinar_world::MotorCommand::turn(rng.range(-10.0, 10.0)))
            .collect();
        for c in &commands {
            w.step(std::slice::from_ref(c));
        }
        let n = 200_000;
        let t = std::time::Instant::now();
        for i in 0..n {
            w.step(std::slice::from_ref(&commands[i % commands.len()]));
        }
        let ns = t.elapsed().as_nanos() as f64 / n as f64;
        println!("diverse, 1 robot, 67 rays, noise sigma {sigma}: {ns:.0} ns/step");
        let p = w.robots()[0].pose;
        let t = std::time::Instant::now();
        let mut sink = 0.0;
        for i in 0..20_000 {
            for k in 0..67 {
                let a = p.heading_deg + i as f64 * 0.01 - 90.0 + k as f64 * 180.0 / 66.0;
                sink += w
                    .cast_ray(p.position(), a, 53.0, Some(0))
                    .map_or(0.0, |h| h.distance);
            }
        }
        let ns = t.elapsed().as_nanos() as f64 / 20_000.0;
        println!("  67 grid casts alone: {ns:.0} ns ({sink:.0})");
    }
}
