//! A session's iteration allocates nothing once its buffers have grown, with CONAR controllers
//! in-process: the events of an iteration go to reused buffers and the log into reserved room.

use conar::{Conar, ConarParams, Variant};
use sinar_session::Session;
use sinar_world::{Environment, Pose};
use std::path::PathBuf;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

fn load(name: &str) -> Environment {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../environments")
        .join(format!("{name}.toml"));
    Environment::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn session_steps_do_not_allocate_after_warm_up() {
    for (name, variant) in [("diverse", Variant::Full), ("multi", Variant::Punishment)] {
        let env = load(name);
        let poses: Vec<Pose> = env.start_poses().iter().map(|s| s.pose()).collect();
        let brains: Vec<Conar> = (0..poses.len())
            .map(|i| Conar::new(ConarParams::for_variant(variant), 40 + i as u64).unwrap())
            .collect();
        let mut session = Session::new(&env, &poses, brains, 4).unwrap();
        let mut events = 0;
        for _ in 0..2000 {
            events += session.step().unwrap().len();
        }
        session.reserve_log(100_000);
        let before = counting_alloc::allocations();
        for _ in 0..3000 {
            events += session.step().unwrap().len();
        }
        let after = counting_alloc::allocations();
        assert_eq!(
            after - before,
            0,
            "{name}: {} allocations in 3000 iterations",
            after - before
        );
        assert!(events > 0, "{name}: the robots met something");
        assert_eq!(session.log().len(), events);
    }
}
