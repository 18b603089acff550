//! `Conar::step` allocates nothing after construction.

mod common;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn step_does_not_allocate() {
    use conar::{Conar, ConarParams, Variant};
    use sensorimotor::Controller;
    for variant in Variant::ALL {
        let mut frames = common::RandomFrames::new(4);
        let prepared: Vec<_> = (0..20_000).map(|_| frames.next_frame()).collect();
        let mut brain = Conar::new(ConarParams::for_variant(variant), 8).unwrap();
        let before = counting_alloc::allocations();
        let mut monotonies = 0;
        for frame in &prepared {
            monotonies += usize::from(brain.step(frame).monotony);
        }
        let after = counting_alloc::allocations();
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
