//! `Conar::step` allocates nothing after construction.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts calls.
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
fn step_does_not_allocate() {
    use conar::{Conar, ConarParams, Variant};
    use sinar_proto::Controller;
    for variant in Variant::ALL {
        let mut frames = common::RandomFrames::new(4);
        let prepared: Vec<_> = (0..20_000).map(|_| frames.next_frame()).collect();
        let mut brain = Conar::new(ConarParams::for_variant(variant), 8).unwrap();
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let mut monotonies = 0;
        for frame in &prepared {
            monotonies += usize::from(brain.step(frame).monotony);
        }
        let after = ALLOCATIONS.load(Ordering::Relaxed);
        assert_eq!(
            after - before,
            0,
            "{variant}: {} allocations in 20,000 steps",
            after - before
        );
        assert!(brain.diagnostics().repulsive_contacts > 0);
        let _ = monotonies;
    }
}
