//! The extensions on hand-built frames: symmetric learning teaches the mirrored column, the
//! declarative memory detects a scripted cycle and stays quiet on an exploring path, and the
//! evolved control's genes reach PI.

mod common;

use common::*;
use conar::{Conar, ConarParams};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sensorimotor::{ContactKind, Controller, SensorFrame};

fn symmetric() -> ConarParams {
    let mut p = ConarParams::full();
    p.extensions.symmetric_learning.enabled = true;
    p
}

/// RR's colour weights of `column`.
fn rr_weights(brain: &Conar, column: usize) -> Vec<f64> {
    brain.repulsion().colour_weights(column).to_vec()
}

/// The weights of `column` that one step changed, as (index, before, after).
fn changed(before: &[f64], after: &[f64]) -> Vec<(usize, f64, f64)> {
    before
        .iter()
        .zip(after)
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .map(|(i, (&a, &b))| (i, a, b))
        .collect()
}

/// The frontal sensor, m − 1 − s = s at s = 33 of 67, is its own mirror image: a contact there
/// is counted and not mirrored. Its neighbour 34 is mirrored, at 66 − 34 = 32, which is on the
/// other side of the front and learns as a contact there would.
#[test]
fn only_the_frontal_sensors_contacts_are_not_mirrored() {
    let touch = |sensor| {
        let mut brain = Conar::new(symmetric(), 3).unwrap();
        brain.step(&with_contact(
            object_frame(28..40, 0.05, BLUE),
            ContactKind::Repulsive,
            sensor,
        ));
        let counts = brain.diagnostics().extensions.clone().unwrap();
        (
            counts.frontal_contacts_not_mirrored,
            counts.symmetric_events,
        )
    };
    assert_eq!(touch(33), (1, 0), "frontal");
    assert_eq!(touch(34), (0, 1), "mirrored at 32");
    assert_eq!(touch(32), (0, 1), "mirrored at 34");
}

#[test]
fn a_left_collision_teaches_the_mirrored_right_column() {
    // Sensor 56 is on the robot's left; its mirror image is sensor 66 − 56 = 10, on the right.
    let (sensor, mirrored) = (56, 10);
    for enabled in [false, true] {
        let mut params = symmetric();
        params.extensions.symmetric_learning.enabled = enabled;
        let mut brain = Conar::new(params, 3).unwrap();
        let column = brain.pi_wiring().contact_column(sensor);
        let mirror_column = brain.pi_wiring().contact_column(mirrored);
        assert_ne!(column, mirror_column);
        let before = (
            rr_weights(&brain, column),
            rr_weights(&brain, mirror_column),
        );
        let actuator_before = brain.actuator().clone();
        let frame = with_contact(
            object_frame(50..62, 0.05, BLUE),
            ContactKind::Repulsive,
            sensor,
        );
        brain.step(&frame);
        let after = (
            rr_weights(&brain, column),
            rr_weights(&brain, mirror_column),
        );
        // Eq. (13) with η = 0.65: the CI winner's weight moves to w + 0.65 (1 − w), one weight
        // per taught column.
        let taught = changed(&before.0, &after.0);
        assert_eq!(taught.len(), 1, "{taught:?}");
        let (_, w, w1) = taught[0];
        assert!((w1 - (w + 0.65 * (1.0 - w))).abs() < 1e-15);
        let mirrored_taught = changed(&before.1, &after.1);
        if enabled {
            assert_eq!(mirrored_taught.len(), 1, "{mirrored_taught:?}");
            let (_, w, w1) = mirrored_taught[0];
            assert!((w1 - (w + 0.65 * (1.0 - w))).abs() < 1e-15);
            let counts = brain.diagnostics().extensions.clone().unwrap();
            assert_eq!(counts.symmetric_events, 1);
        } else {
            assert!(mirrored_taught.is_empty());
            assert!(brain.diagnostics().extensions.is_none());
        }
        // The actuator learned for the mirrored column's RR input only with the extension on.
        let q = brain.params().columns;
        let moved = |input: usize| {
            (0..brain.actuator().neurons()).any(|j| {
                brain.actuator().weights_of(j)[input] != actuator_before.weights_of(j)[input]
            })
        };
        assert!(moved(q + column));
        assert_eq!(moved(q + mirror_column), enabled);
    }
}

#[test]
fn collisions_on_one_side_teach_the_turn_for_the_other() {
    // Repulsive contacts on the left only. With symmetric learning an obstacle on the right,
    // never touched, makes the network turn away from it (left, positive); without, it does not.
    let turn_for_right_obstacle = |enabled: bool| {
        let mut params = symmetric();
        params.extensions.symmetric_learning.enabled = enabled;
        // No random extra, so both runs see the same frames for the same reasons.
        params.reflex.random_extra = false;
        let mut brain = Conar::new(params, 11).unwrap();
        for n in 0..30 {
            for d in [0.6, 0.4, 0.2] {
                brain.step(&object_frame(46..62, d, BLUE));
            }
            let sensor = 46 + (n * 3) % 16;
            brain.step(&with_contact(
                object_frame(46..62, 0.05, BLUE),
                ContactKind::Repulsive,
                sensor,
            ));
        }
        // The mirror image of rays 46..62 is 5..21.
        let right = brain
            .clone()
            .step(&object_frame(5..21, 0.2, BLUE))
            .direction_deg;
        // A corner: walls on both sides, touched on the left.
        let mut corner = brain.clone();
        let mut frame = object_frame(46..62, 0.05, BLUE);
        for i in 5..21 {
            frame.distances[i] = 0.05;
            frame.colours[i] = BLUE;
        }
        let before = corner
            .diagnostics()
            .contacts
            .repulsive_with_rr_firing_both_sides;
        corner.step(&with_contact(frame, ContactKind::Repulsive, 50));
        let both = corner
            .diagnostics()
            .contacts
            .repulsive_with_rr_firing_both_sides
            - before;
        let left = brain.step(&object_frame(46..62, 0.2, BLUE)).direction_deg;
        (right, left, both)
    };
    let without = turn_for_right_obstacle(false);
    let with = turn_for_right_obstacle(true);
    // (right obstacle, left obstacle): the taught left side turns right (negative) either way.
    assert!(without.1 < -1.0 && with.1 < -1.0, "{without:?} {with:?}");
    assert_eq!(
        without.0, 0.0,
        "the untaught side does not turn: {without:?}"
    );
    assert!(
        with.0 > 0.5,
        "taught by the mirror, it turns left: {with:?}"
    );
    // In a corner RR fires on both halves only once both have learned.
    assert_eq!((without.2, with.2), (0, 1));
}

fn memory_only() -> ConarParams {
    let mut p = ConarParams::full();
    p.extensions.monotony_memory.enabled = true;
    p
}

/// A frame of a few walls at random distances and colours, no contact.
fn place(rng: &mut impl Rng) -> SensorFrame {
    let mut frame = SensorFrame::empty(SENSORS);
    let mut ray = 0;
    while ray < SENSORS {
        let run = rng.random_range(4..16).min(SENSORS - ray);
        let d: f64 = rng.random_range(0.05..1.0);
        let c = if d < 0.95 { BLUE } else { 0.0 };
        for i in ray..ray + run {
            frame.distances[i] = d;
            frame.colours[i] = c;
        }
        ray += run;
    }
    frame
}

/// Runs `frames` through a controller; returns the iterations of its monotonies.
fn monotonies(params: ConarParams, frames: impl Iterator<Item = SensorFrame>) -> (Conar, Vec<u64>) {
    let mut brain = Conar::new(params, 5).unwrap();
    let mut at = Vec::new();
    for (n, mut frame) in frames.enumerate() {
        frame.iteration = n as u64 + 1;
        if brain.step(&frame).monotony {
            at.push(frame.iteration);
        }
    }
    (brain, at)
}

#[test]
fn the_memory_detects_a_scripted_cycle_before_the_timer() {
    // Ten places in turn, 60 iterations each: a lap of 600 iterations without a contact.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let places: Vec<SensorFrame> = (0..10).map(|_| place(&mut rng)).collect();
    let lap = |n: usize| places[(n / 60) % 10].clone();
    let (brain, by_memory) = monotonies(memory_only(), (0..2300).map(lap));
    let (_, by_timer) = monotonies(ConarParams::full(), (0..2300).map(lap));
    assert_eq!(
        by_timer,
        Vec::<u64>::new(),
        "λ(0) = 2300 quiet iterations are not over yet"
    );
    // Lap 1 stores the places. From lap 2 on (iteration 601) each arrival, looked at on the
    // next multiple of 25, is a revisit: the places of lap 2 arrive at 601, 661, 721, ...; the
    // 12th revisit is place 1 of lap 3, arriving at 1261 and looked at in iteration 1275.
    // A monotony restarts the count: 12 arrivals later (1261 + 12·60 = 1981) is the next,
    // looked at in iteration 2000.
    assert_eq!(
        by_memory,
        vec![1275, 2000],
        "{:?}",
        brain.diagnostics().extensions
    );
    let counts = brain.diagnostics().extensions.clone().unwrap();
    assert_eq!(
        (counts.monotonies_by_memory, counts.monotonies_by_timer),
        (2, 0)
    );
    assert_eq!(counts.memory_stored, 10);
    assert_eq!(brain.memory().unwrap().patterns.len(), 10);
}

#[test]
fn the_memory_stays_quiet_on_an_exploring_path_where_the_timer_fires() {
    // A new place every 60 iterations for 10,000 iterations, never a contact: the timer fires
    // after 2301, 2301 + 2761 and 5062 + 3313 quiet iterations; the memory sees nothing twice.
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let path: Vec<SensorFrame> = (0..10_000 / 60 + 1).map(|_| place(&mut rng)).collect();
    let explore = |n: usize| path[n / 60].clone();
    let (_, by_timer) = monotonies(ConarParams::full(), (0..10_000).map(explore));
    assert_eq!(by_timer, vec![2301, 5062, 8375]);
    let (brain, by_memory) = monotonies(memory_only(), (0..10_000).map(explore));
    assert_eq!(by_memory, Vec::<u64>::new());
    let counts = brain.diagnostics().extensions.clone().unwrap();
    // Two random places can look alike; never as many as a cycle takes.
    assert!(counts.memory_revisits < 12, "{counts:?}");
    assert_eq!(counts.memory_looks, 10_000 / 25);
    // With the timer kept beside the memory, the timer's monotonies come back.
    let mut both = memory_only();
    both.extensions.monotony_memory.keep_timer = true;
    let (_, by_either) = monotonies(both, (0..10_000).map(explore));
    assert_eq!(by_either, by_timer);
}

/// The memory's counts in the diagnostics are its looks' own. A controller with the memory on
/// is shown jittered views of 8 places (each distance moved by up to ±0.15, no contact); a
/// memory alone is shown the frames the controller looked at (every 25th iteration) and told
/// of the controller's monotonies, as the controller tells its own. Both count the same looks,
/// stored patterns, recognitions, revisits and recalls that settled on another pattern than
/// the probe's nearest, and each count is above 0.
#[test]
fn the_memorys_counts_are_those_of_its_looks() {
    use conar::memory::DeclarativeMemory;
    let params = memory_only();
    let memory_params = &params.extensions.monotony_memory;
    let mut brain = Conar::new(params.clone(), 5).unwrap();
    let mut alone = DeclarativeMemory::new(memory_params.units(SENSORS), memory_params);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let places: Vec<SensorFrame> = (0..8).map(|_| place(&mut rng)).collect();
    let mut expected = [0u64; 5];
    for n in 1..=4000u64 {
        let mut frame = places[(n as usize / 100) % 8].clone();
        for d in &mut frame.distances {
            *d = (*d + rng.random_range(-0.15..0.15)).clamp(0.0, 1.0);
        }
        frame.iteration = n;
        let monotony = brain.step(&frame).monotony;
        if n.is_multiple_of(u64::from(memory_params.period)) {
            let (look, _) = alone.look(&frame.distances, &frame.colours, n, memory_params);
            let found = [
                true,
                look.stored,
                look.recognised,
                look.revisit,
                look.recall_moved,
            ];
            for (count, found) in expected.iter_mut().zip(found) {
                *count += u64::from(found);
            }
        }
        if monotony {
            alone.contact();
        }
    }
    let c = brain.diagnostics().extensions.clone().unwrap();
    let counted = [
        c.memory_looks,
        c.memory_stored,
        c.memory_recognitions,
        c.memory_revisits,
        c.memory_recall_moved,
    ];
    assert_eq!(
        counted, expected,
        "looks, stored, recognised, revisits, moved"
    );
    assert_eq!(expected[0], 4000 / 25);
    assert!(expected.iter().all(|&n| n > 0), "{expected:?}");
}

#[test]
fn the_evolved_control_sets_each_column_apart() {
    let mut params = ConarParams::full();
    params.extensions.evolved_control.enabled = true;
    let mut brain = Conar::new(params.clone(), 8).unwrap();
    let evolved = brain.evolved_control().unwrap();
    assert_eq!(evolved.population.len(), 20);
    assert_eq!(evolved.acceptance, vec![0.63; 22]);
    // Θ(n) and ϕ(n) reported are the means over the columns: Θ̂ = 0.63 and ϕ̂ = 0.4 in each.
    assert!(
        (brain.acceptance() - 0.63).abs() < 1e-12,
        "{}",
        brain.acceptance()
    );
    assert!(
        (brain.dispersion() - 0.4).abs() < 1e-12,
        "{}",
        brain.dispersion()
    );
    // Drive PI into the risky branch: train RR on near walls all round, then show them.
    let mut frames = RandomFrames::new(4);
    for _ in 0..20_000 {
        brain.step(&frames.next_frame());
    }
    let counts = brain.diagnostics().extensions.clone().unwrap();
    let risky = brain.diagnostics().control_branches[0];
    assert!(risky > 0, "the random frames reach ψ > ψ̄");
    assert!(counts.evaluations > 0, "{counts:?}");
    // Each individual is evaluated over 30 iterations; when all 20 have a fitness the
    // generation ends, is recorded, and is counted. So the evaluations started are 20 per
    // generation ended, plus those of the generation under way: the ones with a fitness and
    // the one being evaluated.
    let evolved = brain.evolved_control().unwrap();
    assert!(counts.generations > 0, "{counts:?}");
    assert_eq!(evolved.history.len() as u64, counts.generations);
    assert_eq!(evolved.generation, counts.generations);
    let under_way =
        evolved.fitness.iter().flatten().count() + usize::from(evolved.evaluation.is_some());
    assert_eq!(
        counts.evaluations,
        20 * counts.generations + under_way as u64
    );
    // Without the extension, the same seed's population stream is not drawn: the reflexes'
    // random extras are those of the plain controller until the genes change PI.
    let plain = Conar::new(ConarParams::full(), 8).unwrap();
    assert!(plain.evolved_control().is_none());
    params.reasoning_control.enabled = false;
    assert!(
        params
            .validate()
            .unwrap_err()
            .contains("extensions.evolved_control needs reasoning_control.enabled")
    );
}
