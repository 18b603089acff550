//! `Conar::step` allocates nothing after construction.

mod common;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn step_does_not_allocate() {
    use conar::params::ActuatorLearningOutputs;
    use conar::{Conar, ConarParams, Variant};
    use sensorimotor::Controller;
    // Each variant, and the full one with eq. (14) learning from the outputs before the
    // contact's learning (a buffer of its own, kept from step to step).
    let mut before_learning = ConarParams::full();
    before_learning.actuator.learning_outputs = ActuatorLearningOutputs::BeforeLearning;
    let cases = Variant::ALL
        .map(|v| (v.to_string(), ConarParams::for_variant(v)))
        .into_iter()
        .chain([("full, before_learning".to_string(), before_learning)]);
    for (variant, params) in cases {
        let mut frames = common::RandomFrames::new(4);
        let prepared: Vec<_> = (0..20_000).map(|_| frames.next_frame()).collect();
        let mut brain = Conar::new(params, 8).unwrap();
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
