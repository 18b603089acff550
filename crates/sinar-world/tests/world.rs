//! Behaviour of the world: sensors, motion, contacts, targets, moving obstacles, determinism.

mod common;

use common::*;
use sinar_world::{
    CONTACT_EPS, ContactKind, Environment, Event, EventKind, MotorCommand, ObjectRef, Pose,
    Presence, Vec2, World,
};

fn env(text: &str) -> Environment {
    Environment::from_toml_str(text, "test.toml").unwrap_or_else(|e| panic!("{e}"))
}

const EMPTY_ROOM: &str = r#"
size = [150, 100]
[robot]
range = 50
noise_sigma = 0
[[start]]
name = "a"
x = 100
y = 50
[[object]]
shape = "rectangle"
centre = [138, 50]
size = [8, 16]
class = "attractive"
"#;

/// Stop the robot: speed 0.28 − 1 clamps to 0.
fn stop() -> MotorCommand {
    MotorCommand {
        direction_deg: 0.0,
        velocity_delta: -1.0,
    }
}

#[test]
fn noise_free_readings_match_exact_distances() {
    let e = env(EMPTY_ROOM);
    let mut w = World::new(&e, &[Pose::new(100.0, 50.0, 0.0)], 7).unwrap();
    let f = w.observe()[0].clone();
    // Ray 33 looks straight ahead (+x) at the target's face at x = 134: 34 from the centre.
    assert!((f.distances[33] - (34.0 - 3.0) / 50.0).abs() < 1e-12);
    assert!((f.colours[33] - 60.0 / 360.0).abs() < 1e-12);
    // Ray 0 looks right (−y) at the bottom wall: 50 from the centre.
    assert!((f.distances[0] - (50.0 - 3.0) / 50.0).abs() < 1e-12);
    assert!((f.colours[0] - 240.0 / 360.0).abs() < 1e-12);
    // Every ray agrees with an independent slab computation against the room's walls.
    let angles = w.sensor_angles_deg().to_vec();
    for (i, a) in angles.iter().enumerate() {
        let d = Vec2::from_angle_deg(*a);
        let mut t = f64::INFINITY;
        if d.x > 0.0 {
            t = t.min((150.0 - 100.0) / d.x);
        }
        if d.x < 0.0 {
            t = t.min(-100.0 / d.x);
        }
        if d.y > 0.0 {
            t = t.min(50.0 / d.y);
        }
        if d.y < 0.0 {
            t = t.min(-50.0 / d.y);
        }
        // The target (x 134..142, y 42..58) is in front for small angles.
        let tx = 34.0 / d.x;
        let y_at = 50.0 + tx * d.y;
        if d.x > 0.0 && (42.0..=58.0).contains(&y_at) {
            t = t.min(tx);
        }
        let expected = if t > 53.0 { 1.0 } else { (t - 3.0) / 50.0 };
        assert!(
            (f.distances[i] - expected).abs() < 1e-9,
            "ray {i}: {} vs {expected}",
            f.distances[i]
        );
        if t > 53.0 {
            assert_eq!(f.colours[i], 0.0);
        }
    }
}

#[test]
fn noise_has_the_configured_sigma() {
    let text = EMPTY_ROOM.replace("noise_sigma = 0", "noise_sigma = 3");
    let e = env(&text);
    // Facing the left wall from 30 away: ray 33 reads (30 + noise − 3)/50, never clamped at 3σ.
    let mut w = World::new(&e, &[Pose::new(30.0, 50.0, 180.0)], 11).unwrap();
    w.step(&[stop()]);
    let mut samples = Vec::new();
    for _ in 0..4000 {
        let f = &w.step(&[stop()])[0];
        samples.push(f.distances[33] * 50.0 + 3.0 - 30.0);
    }
    let n = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / n;
    let sd = (samples.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(mean.abs() < 0.25, "mean {mean}");
    assert!((sd - 3.0).abs() < 0.25, "sd {sd}");
}

#[test]
fn a_blocked_robot_stays_and_feels_one_contact_per_iteration() {
    let e = env(EMPTY_ROOM);
    // Heading straight at the left wall from 3.5 away: the second move would touch it.
    let mut w = World::new(&e, &[Pose::new(3.5, 50.0, 180.0)], 1).unwrap();
    let f = w.step(&[MotorCommand::default()])[0].clone();
    assert_eq!(f.contact, None);
    assert!((w.robots()[0].pose.x - 3.22).abs() < 1e-12);
    for it in 2..10 {
        let f = w.step(&[MotorCommand::default()])[0].clone();
        let c = f.contact.expect("pressed against the wall");
        assert_eq!(c.kind, ContactKind::Repulsive);
        assert_eq!(c.sensor, Some(33), "head-on contact is the middle sensor");
        assert_eq!(w.events().len(), 1);
        let ev = w.events()[0];
        assert_eq!(ev.iteration, it);
        assert_eq!(ev.object, ObjectRef::Wall(3));
        assert!(
            (w.robots()[0].pose.x - 3.22).abs() < 1e-12,
            "the robot does not move"
        );
    }
    // Sliding along the wall at 95°: the touched point is the wall's point nearest the attempted
    // centre, (0, y + 0.28 sin 95°), and its bearing is seen from where the robot stays.
    let mut w = World::new(&e, &[Pose::new(3.1, 50.0, 95.0)], 1).unwrap();
    let mut contact = None;
    for _ in 0..20 {
        let before = w.robots()[0].pose;
        if let Some(c) = w.step(&[MotorCommand::default()])[0].contact {
            contact = Some((c, before));
            break;
        }
    }
    let (c, at) = contact.expect("the wall blocks the move");
    let touched_y = at.y + 0.28 * 95f64.to_radians().sin();
    let bearing = (touched_y - at.y).atan2(-at.x).to_degrees() - 95.0;
    let expected = ((bearing + 90.0) / (180.0 / 66.0)).round() as usize;
    assert!(bearing > 75.0 && bearing < 85.0, "{bearing}");
    assert_eq!(c.sensor, Some(expected));
}

#[test]
fn rear_contacts_have_no_sensor() {
    // A robot moving along a disc obstacle that it touches from behind is impossible with forward
    // motion alone, but a moving obstacle can hit a robot from behind.
    let text = r#"
size = [100, 100]
[robot]
noise_sigma = 0
speed = 0
[[start]]
name = "a"
x = 50
y = 50
heading_deg = 0
[[object]]
shape = "rectangle"
centre = [40, 50]
size = [4, 4]
motion = { velocity = [0.5, 0] }
"#;
    let e = env(text);
    let mut w = World::new(&e, &[e.start_pose("a").unwrap()], 1).unwrap();
    let mut found = None;
    for _ in 0..40 {
        w.step(&[MotorCommand::default()]);
        if let Some(ev) = w.events().first() {
            found = Some(*ev);
            break;
        }
    }
    let ev = found.expect("the moving block reaches the robot");
    assert_eq!(ev.kind, EventKind::RepulsiveContact { sensor: None });
    assert_eq!(ev.object, ObjectRef::Object(0));
    // It bounced: now it moves away.
    assert_eq!(w.objects()[0].motion().unwrap().velocity, [-0.5, 0.0]);
}

#[test]
fn robots_never_overlap_anything_on_long_random_walks() {
    for (name, e) in bundled() {
        let poses = all_start_poses(&e);
        let mut w = World::new(&e, &poses, 3).unwrap();
        let mut rng = Xs(0x9E3779B97F4A7C15 ^ name.len() as u64);
        let mut contacts = 0usize;
        let mut captures = 0usize;
        let commands_len = poses.len();
        let mut commands = vec![MotorCommand::default(); commands_len];
        for step in 0..20_000 {
            for c in commands.iter_mut() {
                c.direction_deg = if rng.next_f64() < 0.1 {
                    rng.range(-40.0, 40.0)
                } else {
                    rng.range(-2.0, 2.0)
                };
                c.velocity_delta = if rng.next_f64() < 0.01 {
                    rng.range(-0.3, 0.5)
                } else {
                    0.0
                };
            }
            w.step(&commands);
            for ev in w.events() {
                match ev.kind {
                    EventKind::Capture => captures += 1,
                    _ => contacts += 1,
                }
            }
            let robots = w.robots();
            for (i, r) in robots.iter().enumerate() {
                let c = r.pose.position();
                for (k, o) in w
                    .objects()
                    .iter()
                    .enumerate()
                    .filter(|(_, o)| o.is_present())
                {
                    let gap = o.shape().disc_gap(c, r.radius);
                    assert!(
                        gap >= CONTACT_EPS * 0.5,
                        "{name}: step {step}: robot {i} overlaps object {k} (gap {gap})"
                    );
                }
                for (k, o) in w.walls().iter().enumerate() {
                    assert!(
                        o.shape().disc_gap(c, r.radius) > 0.0,
                        "{name}: step {step}: robot {i} in wall {k}"
                    );
                }
                for (j, o) in robots.iter().enumerate().skip(i + 1) {
                    let gap = (o.pose.position() - c).length() - r.radius - o.radius;
                    assert!(gap > 0.0, "{name}: step {step}: robots {i} and {j} overlap");
                }
            }
        }
        assert!(
            contacts > 10,
            "{name}: a random walk should bump into things ({contacts})"
        );
        let _ = captures;
    }
}

fn capture_order_world(n_targets: usize) -> World {
    let mut text = String::from(
        "size = [200, 100]\n[robot]\nnoise_sigma = 0\n[[start]]\nname = \"a\"\nx = 100\ny = 90\n",
    );
    for k in 0..n_targets {
        text.push_str(&format!(
            "[[object]]\nshape = \"rectangle\"\ncentre = [{}, 20]\nsize = [8, 8]\nclass = \"attractive\"\n",
            20 + 35 * k
        ));
    }
    let e = env(&text);
    World::new(&e, &[Pose::new(100.0, 90.0, 0.0)], 1).unwrap()
}

/// Drives the robot into target `k` (teleporting next to it) until it is captured.
fn capture(w: &mut World, k: usize) -> Vec<Event> {
    let c = w.objects()[k].shape().centre();
    // Just above the target, heading down: 4 (half size) + 3 (radius) + a little.
    w.set_robot_pose(0, Pose::new(c.x, c.y + 7.1, -90.0))
        .unwrap();
    let mut events = Vec::new();
    for _ in 0..10 {
        // Make sure the robot has a speed (an earlier stop may have left it at 0).
        w.step(&[MotorCommand {
            direction_deg: 0.0,
            velocity_delta: 0.28,
        }]);
        events.extend_from_slice(w.events());
        if events.iter().any(|e| e.kind == EventKind::Capture) {
            break;
        }
    }
    // Step back into the open so reappearing targets are free.
    w.set_robot_pose(0, Pose::new(100.0, 90.0, 0.0)).unwrap();
    w.step(&[stop()]);
    events
}

fn present(w: &World) -> Vec<usize> {
    w.objects()
        .iter()
        .enumerate()
        .filter(|(_, o)| o.is_present())
        .map(|(i, _)| i)
        .collect()
}

#[test]
fn two_targets_alternate() {
    let mut w = capture_order_world(2);
    assert_eq!(present(&w), vec![0, 1]);
    let ev = capture(&mut w, 0);
    assert!(matches!(
        ev[0].kind,
        EventKind::AttractiveContact { sensor: Some(33) }
    ));
    assert_eq!(ev.last().unwrap().kind, EventKind::Capture);
    assert_eq!(ev.last().unwrap().object, ObjectRef::Object(0));
    assert_eq!(present(&w), vec![1]);
    capture(&mut w, 1);
    assert_eq!(
        present(&w),
        vec![0],
        "the other reappears, not the one just captured"
    );
    capture(&mut w, 0);
    assert_eq!(present(&w), vec![1]);
}

#[test]
fn five_targets_reappear_except_the_last_captured() {
    let mut w = capture_order_world(5);
    for k in [2, 0, 4, 1] {
        capture(&mut w, k);
    }
    assert_eq!(present(&w), vec![3]);
    capture(&mut w, 3);
    assert_eq!(present(&w), vec![0, 1, 2, 4], "all but the fifth come back");
    for k in [4, 0, 2] {
        capture(&mut w, k);
    }
    assert_eq!(present(&w), vec![1]);
    capture(&mut w, 1);
    assert_eq!(
        present(&w),
        vec![0, 2, 3, 4],
        "the earlier last one returns; never more than four"
    );
}

/// A 200 × 100 room with two small targets low on the left and right; the left one needs
/// `first_touches` touches.
fn two_targets(first_touches: u32) -> Environment {
    env(&format!(
        r#"
size = [200, 100]
[robot]
noise_sigma = 0
[[start]]
name = "a"
x = 100
y = 90
[[object]]
shape = "rectangle"
centre = [30, 20]
size = [8, 8]
class = "attractive"
touches_to_capture = {first_touches}
[[object]]
shape = "rectangle"
centre = [150, 20]
size = [8, 8]
class = "attractive"
"#
    ))
}

#[test]
fn targets_need_their_touches() {
    let e = two_targets(2);
    let mut w = World::new(&e, &[Pose::new(100.0, 90.0, 0.0)], 1).unwrap();
    let ev = capture(&mut w, 0);
    let touches = ev
        .iter()
        .filter(|e| matches!(e.kind, EventKind::AttractiveContact { .. }))
        .count();
    assert_eq!(touches, 2, "captured on the second touch");
    assert_eq!(w.objects()[0].presence(), Presence::Captured);
    assert_eq!(w.objects()[0].touches(), 0);
    // A captured target is neither seen nor touched.
    let hit = w
        .cast_ray(Vec2::new(30.0, 50.0), -90.0, 100.0, None)
        .unwrap();
    assert_eq!(hit.object, ObjectRef::Wall(0));
    capture(&mut w, 1);
    assert_eq!(present(&w), vec![0]);
}

/// [`EMPTY_ROOM`] with a second target far from the first, so that a capture does not end the
/// round (a lone target comes back at once).
fn two_target_room(removal: &str) -> String {
    format!(
        "target_removal = \"{removal}\"\n{EMPTY_ROOM}[[object]]\nshape = \"disc\"\n\
         centre = [20, 20]\nradius = 4\nclass = \"attractive\"\n"
    )
}

/// The capturing frame's colour straight ahead (ray 33) and whether the target is present then
/// and one iteration later, for a robot pressed against a one-touch target.
fn capture_frame(removal: &str) -> (f64, bool, bool) {
    let text = two_target_room(removal);
    let e = env(&text);
    // Facing the target at (138, 50), 0.2 short of touching it: the next move touches.
    let mut w = World::new(&e, &[Pose::new(130.8, 50.0, 0.0)], 1).unwrap();
    w.observe();
    let frame = w.step(&[MotorCommand::default()])[0].clone();
    assert!(w.events().iter().any(|e| e.kind == EventKind::Capture));
    assert!(matches!(frame.contact, Some(c) if c.kind == ContactKind::Attractive));
    let present_in_frame = w.objects()[0].is_present();
    w.step(&[stop()]);
    (
        frame.colours[33],
        present_in_frame,
        w.objects()[0].is_present(),
    )
}

#[test]
fn the_capturing_frame_shows_the_target_when_it_is_removed_after_the_frame() {
    let yellow = 60.0 / 360.0;
    let (colour, _, later) = capture_frame("after_frame");
    assert_eq!(
        colour, yellow,
        "the frame of the touch sees what it touches"
    );
    assert!(!later, "gone from the next iteration");
    let (colour, present, later) = capture_frame("before_frame");
    assert_eq!(
        colour,
        240.0 / 360.0,
        "removed first: the ray sees the wall behind"
    );
    assert!(!present && !later);
}

#[test]
fn a_target_waiting_for_removal_takes_no_more_touches() {
    // Two robots touch one target in the same iteration: one capture, not two.
    let text = two_target_room("after_frame");
    let e = env(&text);
    let mut w = World::new(
        &e,
        &[Pose::new(130.8, 50.0, 0.0), Pose::new(145.2, 50.0, 180.0)],
        1,
    )
    .unwrap();
    w.step(&[MotorCommand::default(), MotorCommand::default()]);
    let captures = w
        .events()
        .iter()
        .filter(|e| e.kind == EventKind::Capture)
        .count();
    let touches = w
        .events()
        .iter()
        .filter(|e| matches!(e.kind, EventKind::AttractiveContact { .. }))
        .count();
    assert_eq!((captures, touches), (1, 2));
}

#[test]
fn a_waiting_target_appears_once_its_area_is_free() {
    // Two robots: robot 1 stands where target 0 will reappear when robot 0 captures target 1.
    let e = two_targets(1);
    let mut w = World::new(
        &e,
        &[Pose::new(100.0, 90.0, 0.0), Pose::new(100.0, 60.0, 0.0)],
        1,
    )
    .unwrap();
    let halt = [stop(), stop()];
    // Robot 0 captures target 0.
    w.set_robot_pose(0, Pose::new(30.0, 27.1, -90.0)).unwrap();
    let go = [MotorCommand::default(), stop()];
    while w.objects()[0].is_present() {
        w.step(&go);
    }
    // Robot 1 parks on target 0's area; robot 0 captures target 1.
    w.set_robot_pose(1, Pose::new(30.0, 20.0, 0.0)).unwrap();
    w.set_robot_pose(0, Pose::new(150.0, 27.1, -90.0)).unwrap();
    let go = [MotorCommand::default(), stop()];
    while w.objects()[1].is_present() {
        w.step(&go);
    }
    assert_eq!(w.objects()[0].presence(), Presence::Waiting);
    w.step(&halt);
    assert_eq!(
        w.objects()[0].presence(),
        Presence::Waiting,
        "still occupied"
    );
    w.set_robot_pose(1, Pose::new(100.0, 60.0, 0.0)).unwrap();
    w.step(&halt);
    assert_eq!(w.objects()[0].presence(), Presence::Present);
    assert_eq!(w.objects()[1].presence(), Presence::Captured);
}

#[test]
fn robot_robot_contacts_are_felt_by_both() {
    let text = r#"
size = [100, 100]
[robot]
range = 50
noise_sigma = 0
[[start]]
name = "a"
x = 50
y = 50
"#;
    let e = env(text);
    // Robot 0 heads east towards robot 1, 6.2 apart (gap 0.2 < speed 0.28).
    let mut w = World::new(
        &e,
        &[Pose::new(50.0, 50.0, 0.0), Pose::new(56.2, 50.0, 90.0)],
        1,
    )
    .unwrap();
    let frames = w.step(&[MotorCommand::default(), stop()]).to_vec();
    assert_eq!(frames[0].contact.unwrap().sensor, Some(33));
    // Robot 1 faces north; the hit comes from its left (bearing +90°): sensor 66.
    assert_eq!(frames[1].contact.unwrap().sensor, Some(66));
    assert_eq!(w.events().len(), 2);
    assert_eq!(w.events()[0].object, ObjectRef::Robot(1));
    assert_eq!(w.events()[1].object, ObjectRef::Robot(0));
    assert_eq!(w.events()[1].robot, 1);
    // Robots see each other as green.
    assert!((frames[0].colours[33] - 120.0 / 360.0).abs() < 1e-12);
    assert!((frames[0].distances[33] - (3.2 - 3.0) / 50.0).abs() < 1e-12);
}

#[test]
fn the_moving_obstacle_reverses_between_its_bounds() {
    let e = load("dynamic");
    let mut w = World::new(&e, &all_start_poses(&e), 5).unwrap();
    let mover = w
        .objects()
        .iter()
        .position(|o| o.motion().is_some())
        .unwrap();
    let y0 = w.objects()[mover].shape().centre().y;
    assert!(
        (y0 - 75.0).abs() < 1e-9,
        "starts at the centre of the passage"
    );
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut reversals = 0;
    let mut last_vy = 0.14;
    for _ in 0..2000 {
        w.step(&[stop()]);
        let o = &w.objects()[mover];
        let y = o.shape().centre().y;
        lo = lo.min(y);
        hi = hi.max(y);
        let vy = o.motion().unwrap().velocity[1];
        assert!((vy.abs() - 0.14).abs() < 1e-12);
        if vy != last_vy {
            reversals += 1;
            last_vy = vy;
        }
    }
    // The dividers leave the 20-high obstacle 45..105: its centre lies in 55..95.
    assert!((94.85..=95.0).contains(&hi), "top {hi}");
    assert!((55.0..55.15).contains(&lo), "bottom {lo}");
    assert!(reversals >= 6, "reversals {reversals}");
}

fn run_walk(
    e: &Environment,
    seed: u64,
    steps: usize,
) -> (Vec<sinar_world::SensorFrame>, Vec<Event>) {
    let poses = all_start_poses(e);
    let mut w = World::new(e, &poses, seed).unwrap();
    let mut frames = w.observe().to_vec();
    let mut events = Vec::new();
    let mut rng = Xs(12345);
    let mut commands = vec![MotorCommand::default(); poses.len()];
    for _ in 0..steps {
        for c in &mut commands {
            c.direction_deg = rng.range(-20.0, 20.0);
        }
        frames.extend_from_slice(w.step(&commands));
        events.extend(w.drain_events());
    }
    (frames, events)
}

#[test]
fn same_seed_same_run_different_seed_different_readings() {
    let e = load("diverse");
    let (f1, e1) = run_walk(&e, 42, 3000);
    let (f2, e2) = run_walk(&e, 42, 3000);
    assert_eq!(f1, f2);
    assert_eq!(e1, e2);
    assert!(!e1.is_empty());
    let (f3, _) = run_walk(&e, 43, 3000);
    assert_ne!(f1, f3);
}

#[test]
fn grid_edits_follow_dragged_objects() {
    let e = env(EMPTY_ROOM);
    let mut w = World::new(&e, &[Pose::new(100.0, 50.0, 0.0)], 1).unwrap();
    let before = w
        .cast_ray(Vec2::new(100.0, 50.0), 0.0, 100.0, Some(0))
        .unwrap();
    assert!((before.distance - 34.0).abs() < 1e-12);
    w.set_object_position(0, 120.0, 50.0).unwrap();
    let after = w
        .cast_ray(Vec2::new(100.0, 50.0), 0.0, 100.0, Some(0))
        .unwrap();
    assert!((after.distance - 16.0).abs() < 1e-12);
    assert!(
        w.set_object_position(0, 100.0, 50.0).is_err(),
        "cannot drop it on the robot"
    );
}

#[test]
fn world_new_rejects_overlapping_poses() {
    let e = env(EMPTY_ROOM);
    assert!(World::new(&e, &[Pose::new(136.0, 50.0, 0.0)], 1).is_err());
    assert!(World::new(&e, &[Pose::new(1.0, 50.0, 0.0)], 1).is_err());
    let err = World::new(
        &e,
        &[Pose::new(50.0, 50.0, 0.0), Pose::new(53.0, 50.0, 0.0)],
        1,
    )
    .unwrap_err();
    assert!(err.to_string().contains("robot[0]"), "{err}");
}

#[test]
fn a_vertex_passed_at_a_grazing_angle_is_felt_by_a_sensor() {
    // Found in a batch run: a robot moving almost parallel to the hexagon's lower edge touched
    // its vertex at a bearing just over 90° from the attempted centre. Measured from where the
    // robot stays, the vertex is in front, so a contact sensor fires and a reflex can follow.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../environments/diverse.toml");
    let e = sinar_world::Environment::load(&path).unwrap();
    let mut w = World::new(&e, &[Pose::new(138.454, 44.657, 353.64)], 1).unwrap();
    let f = w.step(&[MotorCommand::default()])[0].clone();
    let c = f.contact.expect("the hexagon blocks the move");
    assert_eq!(c.kind, ContactKind::Repulsive);
    assert!(c.sensor.is_some_and(|s| s > 60), "{c:?}");
}

/// Sensing reuses each robot's list of nearby edges while the robot stays close to where it was
/// gathered; at every step of a walk in every bundled room, and after objects are dragged, the
/// noise-free readings are those of a fresh scan (which gathers anew).
#[test]
fn reused_nearby_edges_give_the_readings_of_a_fresh_scan() {
    for (name, mut e) in bundled() {
        e.robot_params_mut().noise_sigma = 0.0;
        let poses = all_start_poses(&e);
        let mut w = World::new(&e, &poses, 5).unwrap();
        let params = w.robot_params().clone();
        let (radius, range) = (params.radius, params.range);
        let mut rng = Xs(0xD1B5_4A32_D192_ED03 ^ name.len() as u64);
        let commands_len = poses.len();
        for step in 0..1_500 {
            let commands: Vec<MotorCommand> = (0..commands_len)
                .map(|_| MotorCommand {
                    direction_deg: rng.range(-12.0, 12.0),
                    velocity_delta: rng.range(-0.1, 0.2),
                })
                .collect();
            if step % 100 == 99 {
                // Drag an object far (the grid is rebuilt), where it fits: robots whose nearby
                // edges were gathered before must see it arrive.
                let k = step / 100 % w.objects().len().max(1);
                let dx = if step / 100 % 2 == 0 { 30.0 } else { -30.0 };
                let _ = w
                    .move_object(k, dx, 10.0)
                    .or_else(|_| w.move_object(k, -dx, -10.0));
            }
            let frames = w.step(&commands).to_vec();
            // A target captured this step was sensed and has left since (`after_frame`).
            if w.events().iter().any(|e| e.kind == EventKind::Capture) {
                continue;
            }
            for (i, frame) in frames.iter().enumerate() {
                let scan = w.scan(i).unwrap();
                for (k, hit) in scan.iter().enumerate() {
                    let (d, c) = hit.map_or((1.0, 0.0), |h| {
                        (
                            ((h.distance - radius) / range).clamp(0.0, 1.0),
                            h.hue / 360.0,
                        )
                    });
                    let at = format!("{name}: step {step}, robot {i}, ray {k}");
                    assert_eq!(frame.distances[k].to_bits(), d.to_bits(), "{at}");
                    assert_eq!(frame.colours[k].to_bits(), c.to_bits(), "{at}");
                }
            }
        }
    }
}

/// A robot is placed only where the room has room for it: not outside the room (with or
/// without walls), not inside or against an object, not on another robot.
#[test]
fn robots_are_placed_only_inside_the_room_and_clear_of_everything() {
    use sinar_world::WorldError;
    let room = env(EMPTY_ROOM);
    let open = env(&EMPTY_ROOM.replace("[robot]", "walls = false\n[robot]"));
    for e in [&room, &open] {
        for (x, y) in [(-100.0, -100.0), (1.0, 50.0), (75.0, 99.0), (160.0, 50.0)] {
            let err = World::new(e, &[Pose::new(x, y, 0.0)], 0).unwrap_err();
            assert!(
                matches!(err, WorldError::PoseOutsideRoom { robot: 0, .. }),
                "{err}"
            );
            assert!(
                err.to_string().contains("not inside the 150×100 room"),
                "{err}"
            );
        }
    }
    let inside_target = World::new(&room, &[Pose::new(138.0, 50.0, 0.0)], 0).unwrap_err();
    assert!(
        matches!(
            inside_target,
            WorldError::PoseOverlaps {
                what: ObjectRef::Object(0),
                ..
            }
        ),
        "{inside_target}"
    );
    // Touching the room's edge is inside; without walls nothing is there to touch.
    World::new(&open, &[Pose::new(3.0, 50.0, 0.0)], 0).unwrap();
    let mut w = World::new(
        &room,
        &[Pose::new(50.0, 50.0, 0.0), Pose::new(20.0, 20.0, 0.0)],
        0,
    )
    .unwrap();
    assert!(matches!(
        w.set_robot_pose(0, Pose::new(200.0, 50.0, 0.0)),
        Err(WorldError::PoseOutsideRoom { robot: 0, .. })
    ));
    assert!(matches!(
        w.set_robot_pose(0, Pose::new(21.0, 20.0, 0.0)),
        Err(WorldError::PoseOverlaps {
            what: ObjectRef::Robot(1),
            ..
        })
    ));
    assert_eq!(w.robots()[0].pose, Pose::new(50.0, 50.0, 0.0));
}

/// The object a placement runs into is the one it overlaps most deeply, ties to the lower index,
/// and touching (a gap of 0) counts. Two 8 × 16 rectangles, object 0 over x ∈ [46, 54] and
/// object 1 over x ∈ [58, 66], both over y ∈ [42, 58]; a robot of radius 3 at y = 50:
///   x = 56.5: gaps 2.5 − 3 = −0.5 to object 0 and 1.5 − 3 = −1.5 to object 1: object 1.
///   x = 55.5: gaps 1.5 − 3 = −1.5 and 2.5 − 3 = −0.5: object 0.
///   x = 56:   gaps 2 − 3 = −1 to both, a tie: object 0.
///   x = 43:   a gap of 46 − 43 − 3 = 0 to object 0's left face: touching, so object 0.
#[test]
fn a_placement_names_the_deepest_overlap_and_touching_counts() {
    use sinar_world::WorldError;
    let room = env(r#"
size = [150, 100]
[robot]
range = 50
noise_sigma = 0
[[start]]
name = "a"
x = 100
y = 50
[[object]]
shape = "rectangle"
centre = [50, 50]
size = [8, 16]
class = "repulsive"
[[object]]
shape = "rectangle"
centre = [62, 50]
size = [8, 16]
class = "repulsive"
"#);
    let mut w = World::new(&room, &[Pose::new(100.0, 50.0, 0.0)], 0).unwrap();
    for (x, object) in [(56.5, 1), (55.5, 0), (56.0, 0), (43.0, 0)] {
        match w.set_robot_pose(0, Pose::new(x, 50.0, 0.0)) {
            Err(WorldError::PoseOverlaps { what, .. }) => {
                assert_eq!(what, ObjectRef::Object(object), "at x = {x}");
            }
            other => panic!("at x = {x}: {other:?}"),
        }
    }
    // A gap of 46 − 42.9 − 3 = 0.1 is clear.
    w.set_robot_pose(0, Pose::new(42.9, 50.0, 0.0)).unwrap();
}

/// The same rule among robots (radius 3, so robots overlap below 6 apart): robots 1 and 2 at
/// x = 20 and 31, y = 20; robot 0 put at
///   x = 26:   6 − 6 = 0 from robot 1 (touching), 5 − 6 = −1 from robot 2: robot 2.
///   x = 25.5: 5.5 − 6 = −0.5 from both, a tie: robot 1.
///   x = 25:   −1 from robot 1, 0 from robot 2: robot 1.
#[test]
fn a_placement_names_the_deepest_robot_overlap() {
    use sinar_world::WorldError;
    let room = env(EMPTY_ROOM);
    let poses = [
        Pose::new(100.0, 50.0, 0.0),
        Pose::new(20.0, 20.0, 0.0),
        Pose::new(31.0, 20.0, 0.0),
    ];
    let mut w = World::new(&room, &poses, 0).unwrap();
    for (x, robot) in [(26.0, 2), (25.5, 1), (25.0, 1)] {
        match w.set_robot_pose(0, Pose::new(x, 20.0, 0.0)) {
            Err(WorldError::PoseOverlaps { what, .. }) => {
                assert_eq!(what, ObjectRef::Robot(robot), "at x = {x}");
            }
            other => panic!("at x = {x}: {other:?}"),
        }
    }
}
