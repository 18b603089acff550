//! After warm-up, a step allocates nothing on the heap (design: reuse internal buffers).

mod common;

use common::*;
use sinar_world::{MotorCommand, World};

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

/// The start poses of `env`, then robots on a lattice wherever they fit, up to `count`.
fn crowd(env: &sinar_world::Environment, count: usize) -> Vec<sinar_world::Pose> {
    let mut poses = all_start_poses(env);
    let [w, h] = env.size();
    let step = 9.0;
    let mut y = step;
    while y < h && poses.len() < count {
        let mut x = step;
        while x < w && poses.len() < count {
            poses.push(sinar_world::Pose::new(x, y, x + y));
            if World::new(env, &poses, 0).is_err() {
                poses.pop();
            }
            x += step;
        }
        y += step;
    }
    poses
}

#[test]
fn steps_do_not_allocate_after_warm_up() {
    // "diverse" also with a crowd: from 16 robots on, collisions go through a grid of centres.
    for (name, robots) in [
        ("diverse", 0),
        ("dynamic", 0),
        ("multi", 0),
        ("maze", 0),
        ("diverse", 40),
    ] {
        let env = load(name);
        let poses = crowd(&env, robots.max(all_start_poses(&env).len()));
        let mut world = World::new(&env, &poses, 9).unwrap();
        let mut rng = Xs(77);
        let commands: Vec<Vec<MotorCommand>> = (0..4000)
            .map(|_| {
                (0..poses.len())
                    .map(|_| MotorCommand::turn(rng.range(-15.0, 15.0)))
                    .collect()
            })
            .collect();
        world.observe();
        for c in &commands[..2000] {
            world.step(c);
        }
        let before = counting_alloc::allocations();
        for c in &commands[2000..] {
            world.step(c);
        }
        let after = counting_alloc::allocations();
        assert_eq!(
            after - before,
            0,
            "{name}: {} allocations in 2000 steps",
            after - before
        );
    }
}
