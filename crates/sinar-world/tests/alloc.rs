//! After warm-up, a step allocates nothing on the heap (design: reuse internal buffers).

mod common;

use common::*;
use sinar_world::{Command, World};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_do_not_allocate_after_warm_up() {
    for name in ["diverse", "dynamic", "multi", "maze"] {
        let env = load(name);
        let poses = all_start_poses(&env);
        let mut world = World::new(&env, &poses, 9).unwrap();
        let mut rng = Xs(77);
        let commands: Vec<Vec<Command>> = (0..4000)
            .map(|_| {
                (0..poses.len())
                    .map(|_| Command::turn(rng.range(-15.0, 15.0)))
                    .collect()
            })
            .collect();
        world.observe();
        for c in &commands[..2000] {
            world.step(c);
        }
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        for c in &commands[2000..] {
            world.step(c);
        }
        let after = ALLOCATIONS.load(Ordering::Relaxed);
        assert_eq!(
            after - before,
            0,
            "{name}: {} allocations in 2000 steps",
            after - before
        );
    }
}
