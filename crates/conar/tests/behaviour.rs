//! Behavioural tests of the whole controller on synthetic frames.

mod common;

use common::*;
use conar::{Conar, ConarParams, LearningEvent, Readings, Variant};
use sensorimotor::{ContactKind, Controller};

/// Left side of the robot: sensors above the middle (sensor 0 is on the right).
const LEFT: std::ops::Range<usize> = 46..62;
const RIGHT: std::ops::Range<usize> = 5..21;

/// A chapter 4 controller under the printed readings, after `contacts` contacts.
fn trained_on(
    kind: ContactKind,
    side: std::ops::Range<usize>,
    colour: f64,
    contacts: usize,
) -> Conar {
    trained_under(Readings::Printed, kind, side, colour, contacts)
}

fn trained_under(
    readings: Readings,
    kind: ContactKind,
    side: std::ops::Range<usize>,
    colour: f64,
    contacts: usize,
) -> Conar {
    let params = ConarParams::with_readings(Variant::Punishment, readings);
    let mut brain = Conar::new(params, 7).unwrap();
    train(&mut brain, kind, side, colour, contacts);
    brain
}

fn train(
    brain: &mut Conar,
    kind: ContactKind,
    side: std::ops::Range<usize>,
    colour: f64,
    contacts: usize,
) {
    let sensors: Vec<usize> = side.clone().step_by(3).collect();
    for n in 0..contacts {
        // Approach, then touch at one of the side's sensors.
        for d in [0.6, 0.4, 0.2] {
            brain.step(&object_frame(side.clone(), d, colour));
        }
        let sensor = sensors[n % sensors.len()];
        brain.step(&with_contact(
            object_frame(side.clone(), 0.05, colour),
            kind,
            sensor,
        ));
    }
}

#[test]
fn repulsive_contacts_on_the_left_teach_a_right_turn_before_contact() {
    for readings in Readings::ALL {
        left_contacts_teach_a_right_turn(readings);
    }
}

fn left_contacts_teach_a_right_turn(readings: Readings) {
    let mut brain = trained_under(readings, ContactKind::Repulsive, LEFT, BLUE, 8);
    let command = brain.step(&object_frame(LEFT, 0.05, BLUE));
    assert!(
        command.direction_deg < -2.0,
        "turns right, away: {}",
        command.direction_deg
    );
    // Without a contact the command is eq. (7)'s learned direction itself.
    assert_eq!(brain.learned_direction(), command.direction_deg);
    let rr = brain.repulsion().outputs();
    let left_columns = brain.pi_wiring().contact_column(LEFT.start)
        ..=brain.pi_wiring().contact_column(LEFT.end - 1);
    assert!(
        left_columns.clone().any(|k| rr[k] > 0.1),
        "RR fires on the left: {rr:?}"
    );
    for (k, &y) in rr.iter().enumerate() {
        if !left_columns.contains(&k) {
            assert_eq!(y, 0.0, "RR column {k} stays quiet");
        }
    }
    // Nothing in view: nothing to avoid.
    let command = brain.step(&sensorimotor::SensorFrame::empty(SENSORS));
    assert!(
        command.direction_deg.abs() < 1e-9,
        "{}",
        command.direction_deg
    );
}

#[test]
fn repulsive_contacts_on_the_right_teach_a_left_turn() {
    for readings in Readings::ALL {
        let mut brain = trained_under(readings, ContactKind::Repulsive, RIGHT, BLUE, 8);
        let command = brain.step(&object_frame(RIGHT, 0.05, BLUE));
        assert!(
            command.direction_deg > 2.0,
            "{readings}: turns left, away: {}",
            command.direction_deg
        );
    }
}

#[test]
fn the_innate_gated_actuator_saturates_less_and_still_turns_away() {
    // The default reading of eq. (14) strengthens only the contact column's neuron, so many
    // contacts on one side leave the other columns' weights where they started: the network
    // saturates less than under the printed reading, and still turns away. (Each contact
    // column's own weights still spread over every reflex direction it met, so the turn
    // shrinks with many contacts under both readings.)
    let many = trained_under(Readings::Study, ContactKind::Repulsive, LEFT, BLUE, 60);
    let printed = trained_on(ContactKind::Repulsive, LEFT, BLUE, 60);
    let (study_weight, printed_weight) = (
        many.actuator().mean_weight(),
        printed.actuator().mean_weight(),
    );
    assert!(
        study_weight < printed_weight,
        "{study_weight} vs {printed_weight}"
    );
    let turn = |mut b: Conar| b.step(&object_frame(LEFT, 0.05, BLUE)).direction_deg;
    assert!(turn(many) < 0.0, "still turns right, away");
}

#[test]
fn attractive_contacts_teach_a_turn_towards_the_target_colour() {
    // From chapter 4, PI learns only from repulsive contacts and AR's β = 1.1 exceeds what a
    // non-proud PI neuron (u = 0.06) plus a CI weight (at most 1) can reach: AR fires only where
    // collisions have taught PI the proximity pattern. Alone, attractive contacts teach nothing.
    let mut brain = trained_on(ContactKind::Attractive, LEFT, YELLOW, 8);
    assert_eq!(brain.proximity().proud_count(), 0);
    brain.step(&object_frame(LEFT, 0.05, YELLOW));
    assert!(brain.attraction().outputs().iter().all(|&y| y == 0.0));

    let mut brain = trained_on(ContactKind::Repulsive, LEFT, BLUE, 6);
    train(&mut brain, ContactKind::Attractive, LEFT, YELLOW, 8);
    let command = brain.step(&object_frame(LEFT, 0.05, YELLOW));
    assert!(
        command.direction_deg > 2.0,
        "turns left, towards: {}",
        command.direction_deg
    );
    assert!(brain.attraction().outputs().iter().any(|&y| y > 0.0));
    assert!(
        brain.repulsion().outputs().iter().all(|&y| y == 0.0),
        "yellow is not repulsive"
    );
    // The same place in blue is an obstacle: RR fires, AR keeps quiet, the turn is away.
    let command = brain.step(&object_frame(LEFT, 0.05, BLUE));
    assert!(brain.attraction().outputs().iter().all(|&y| y == 0.0));
    assert!(command.direction_deg < 0.0, "{}", command.direction_deg);
}

#[test]
fn the_actuator_saturates_under_repeated_contacts() {
    // Under the printed eq. (14) (every active input): the rule only strengthens and h(j, v)
    // reaches most neurons, so after many contacts the first layer is uniformly active and
    // eq. (7) tends to the mean of the w_j. This characterises the literal reading; the
    // default (innate-gated) reading is checked below.
    let few = trained_on(ContactKind::Repulsive, LEFT, BLUE, 8);
    let many = trained_on(ContactKind::Repulsive, LEFT, BLUE, 60);
    assert!(many.actuator().mean_weight() > 2.0 * few.actuator().mean_weight());
    let turn = |mut b: Conar| b.step(&object_frame(LEFT, 0.05, BLUE)).direction_deg;
    let (few_turn, many_turn) = (turn(few), turn(many));
    assert!(
        many_turn.abs() < few_turn.abs(),
        "{few_turn} vs {many_turn}"
    );
}

#[test]
fn contacts_fire_reflexes_instead_of_the_learned_turn() {
    let mut brain = Conar::new(ConarParams::original(), 1).unwrap();
    // A frontal repulsive contact just right of centre: a strong left reflex, at most 15°.
    let command = brain.step(&with_contact(
        object_frame(30..37, 0.0, BLUE),
        ContactKind::Repulsive,
        33,
    ));
    assert!(
        command.direction_deg > 8.0 && command.direction_deg <= 15.0,
        "{}",
        command.direction_deg
    );
    match brain.last_event() {
        Some(LearningEvent::Contact {
            column, sensor: 33, ..
        }) => assert_eq!(column, 33 * 25 / 67),
        other => panic!("{other:?}"),
    }
    // From chapter 4 a random extra of up to 50° goes the same way.
    let mut brain = Conar::new(ConarParams::punishment(), 1).unwrap();
    let mut turns = Vec::new();
    for _ in 0..50 {
        let c = brain.step(&with_contact(
            object_frame(30..37, 0.0, BLUE),
            ContactKind::Repulsive,
            33,
        ));
        turns.push(c.direction_deg);
    }
    assert!(turns.iter().all(|&t| t > 0.0 && t <= 65.0), "{turns:?}");
    assert!(turns.iter().any(|&t| t > 40.0), "{turns:?}");
}

#[test]
fn a_long_run_without_contacts_punishes_exactly_the_active_neurons() {
    let mut brain = Conar::new(ConarParams::punishment(), 11).unwrap();
    let frame = object_frame(LEFT, 0.05, BLUE);
    let touch = with_contact(frame.clone(), ContactKind::Repulsive, 55);
    let column = brain.pi_wiring().contact_column(55);
    // Contacts every 1000 iterations keep monotony away for 6000 iterations, long enough for
    // the inactive RR neurons' degree of activity to decay to its floor (0.1 = τ).
    for n in 0..6000 {
        let command = brain.step(if n % 1000 == 0 { &touch } else { &frame });
        assert!(!command.monotony);
    }
    let active: Vec<usize> = (0..22)
        .filter(|&k| brain.repulsion_activity()[k] > 0.1)
        .collect();
    assert!(active.contains(&column), "{active:?}");
    let before_rr: Vec<Vec<f64>> = (0..22)
        .map(|k| brain.repulsion().colour_weights(k).to_vec())
        .collect();
    let before_pi: Vec<Vec<f64>> = (0..22)
        .map(|k| brain.proximity().potentials(k).to_vec())
        .collect();
    let mut fired_at = None;
    for n in 0..3000 {
        if brain.step(&frame).monotony {
            fired_at = Some(n);
            break;
        }
    }
    // 999 quiet iterations after the last contact, then λ(0) = 2300 more.
    assert_eq!(
        fired_at,
        Some(2300 - 999),
        "monotony after λ quiet iterations"
    );
    for k in 0..22 {
        let rr = brain.repulsion().colour_weights(k);
        let pi = brain.proximity().potentials(k);
        if active.contains(&k) {
            assert!(
                rr.iter()
                    .zip(&before_rr[k])
                    .all(|(a, b)| a < b || *b == 0.0),
                "RR {k} weakened"
            );
            assert!(
                pi.iter().zip(&before_pi[k]).all(|(a, b)| a < b),
                "PI column {k} weakened"
            );
        } else {
            assert_eq!(rr, &before_rr[k][..], "RR {k} untouched");
            assert_eq!(pi, &before_pi[k][..], "PI column {k} untouched");
        }
    }
    assert_eq!(brain.repulsion_beta(), 2.5);
    assert!((brain.monotony().lambda() - 2760.0).abs() < 1e-9);
    // β returns to β0 over the following iterations.
    for _ in 0..800 {
        brain.step(&frame);
    }
    assert_eq!(brain.repulsion_beta(), 1.01);
}

#[test]
fn the_original_variant_never_detects_monotony() {
    let mut brain = Conar::new(ConarParams::original(), 2).unwrap();
    let frame = object_frame(LEFT, 0.5, BLUE);
    assert!((0..10_000).all(|_| !brain.step(&frame).monotony));
}

#[test]
fn disabled_outputs_are_zero_and_learning_goes_on() {
    let mut brain = trained_on(ContactKind::Repulsive, LEFT, BLUE, 8);
    let mut switches = brain.switches();
    switches.repulsion = false;
    brain.set_switches(switches);
    assert_eq!(
        brain.switches(),
        switches,
        "the switches in force are the ones set"
    );
    let command = brain.step(&object_frame(LEFT, 0.05, BLUE));
    assert!(brain.repulsion().outputs().iter().all(|&y| y == 0.0));
    assert_eq!(command.direction_deg, 0.0);
    let proud = brain.proximity().proud_count();
    brain.step(&with_contact(
        object_frame(20..30, 0.05, BLUE),
        ContactKind::Repulsive,
        25,
    ));
    assert!(brain.proximity().proud_count() > proud, "PI still learns");
    switches.repulsion = true;
    switches.proximity = false;
    brain.set_switches(switches);
    brain.step(&object_frame(LEFT, 0.05, BLUE));
    // Without PI, s = w_CI alone.
    let rr = brain.repulsion();
    for k in 0..22 {
        let c = brain.colour().winners()[k];
        assert_eq!(rr.sums()[k], rr.colour_weights(k)[c]);
    }
}

#[test]
fn parameters_change_between_iterations() {
    let mut brain = Conar::new(ConarParams::full(), 3).unwrap();
    let mut params = brain.params().clone();
    params.monotony.lambda_initial = 8000.0;
    params.reasoning_control.enabled = false;
    params.proximity.dispersion = 0.3;
    brain.set_params(params.clone()).unwrap();
    assert_eq!(brain.monotony().lambda(), 8000.0);
    assert_eq!(brain.dispersion(), 0.3);
    params.columns = 10;
    assert!(brain.set_params(params).is_err());
}

#[test]
fn reasoning_control_makes_pi_sparse_when_many_columns_are_active() {
    // Under the printed readings: ψ counts outputs above ȳ_a = 0.3 and g = 7 sensors per column.
    let mut brain = Conar::new(ConarParams::printed(Variant::Full), 5).unwrap();
    // A wall close on every side, and a collision taught to every column.
    let wall = object_frame(0..67, 0.1, BLUE);
    for s in (0..67).step_by(3) {
        brain.step(&with_contact(wall.clone(), ContactKind::Repulsive, s));
    }
    // Step until the control runs next (every third iteration) and watch that update.
    let runs = |b: &Conar| b.diagnostics().control_branches.iter().sum::<u64>();
    let before = runs(&brain);
    let mut dispersion_before = brain.dispersion();
    let mut strong_before = 0;
    while runs(&brain) == before {
        dispersion_before = brain.dispersion();
        brain.step(&wall);
        strong_before = brain
            .proximity()
            .outputs()
            .iter()
            .filter(|&&y| y > 0.3)
            .count();
    }
    assert!(strong_before > 12, "ψ = {strong_before} > ψ̄ = 0.55·22");
    assert_eq!(
        brain.reasoning_control().last_branch,
        Some(conar::reasoning_control::ControlBranch::ManyActive)
    );
    let expected = dispersion_before + 0.9 * (0.007 - dispersion_before);
    assert!((brain.dispersion() - expected).abs() < 1e-12);
    assert_eq!(brain.acceptance(), 0.2);
    // With ϕ and Θ low, the same input activates far fewer columns strongly.
    brain.step(&wall);
    let strong_after = brain
        .proximity()
        .outputs()
        .iter()
        .filter(|&&y| y > 0.3)
        .count();
    assert!(
        strong_after * 2 < strong_before,
        "{strong_before} -> {strong_after}"
    );
}

/// Every actuator weight, neuron by neuron.
fn actuator_weights(brain: &Conar) -> Vec<f64> {
    let a = brain.actuator();
    (0..a.directions().len())
        .flat_map(|j| a.weights_of(j).to_vec())
        .collect()
}

#[test]
fn a_contact_held_for_several_iterations_learns_once_under_first_iteration() {
    use conar::params::ContactLearning;
    let touch = || with_contact(object_frame(30..37, 0.0, BLUE), ContactKind::Repulsive, 33);
    let with = |learning| {
        let mut params = ConarParams::punishment();
        params.contact.learning = learning;
        Conar::new(params, 3).unwrap()
    };
    let mut once = with(ContactLearning::FirstIteration);
    let mut every = with(ContactLearning::EveryIteration);
    // One contact: both learn the same (eq. 14 draws nothing at random).
    once.step(&touch());
    every.step(&touch());
    let after_one = actuator_weights(&every);
    assert_eq!(actuator_weights(&once), after_one);
    // Four more iterations of the same contact: only `every` keeps learning, and both keep
    // firing the reflex away from the contact (a left turn for sensor 33, right of centre).
    for _ in 0..4 {
        let a = once.step(&touch());
        let b = every.step(&touch());
        assert!(
            a.direction_deg > 0.0 && b.direction_deg > 0.0,
            "{a:?} {b:?}"
        );
    }
    assert_eq!(actuator_weights(&once), after_one);
    assert_ne!(actuator_weights(&every), after_one);
    assert_eq!(once.diagnostics().repulsive_contacts, 5);
    assert_eq!(once.diagnostics().contacts_without_learning, 4);
    assert_eq!(every.diagnostics().contacts_without_learning, 0);
    // A contact-free iteration ends the run: the next contact learns again.
    once.step(&object_frame(30..37, 0.5, BLUE));
    once.step(&touch());
    assert_ne!(actuator_weights(&once), after_one);
    assert_eq!(once.diagnostics().contacts_without_learning, 4);
    // So does a contact of the other kind.
    let before = actuator_weights(&once);
    once.step(&with_contact(
        object_frame(30..37, 0.0, YELLOW),
        ContactKind::Attractive,
        33,
    ));
    assert_ne!(actuator_weights(&once), before);
    assert_eq!(once.diagnostics().contacts_without_learning, 4);
}

#[test]
fn nearness_inputs_are_the_complement_of_the_distance_readings() {
    use conar::params::ProximityInputs;
    // Readings that are exact in binary, so that 1 − (1 − d) = d bit for bit.
    let frame = |flip: bool| {
        let mut f = object_frame(10..40, 0.25, BLUE);
        for (i, d) in f.distances.iter_mut().enumerate() {
            let base = [0.0, 0.25, 0.5, 0.75, 1.0][i % 5];
            *d = if flip { 1.0 - base } else { base };
        }
        f
    };
    let mut nearness = ConarParams::full();
    nearness.proximity.inputs = ProximityInputs::Nearness;
    let mut near = Conar::new(nearness, 5).unwrap();
    let mut far = Conar::new(ConarParams::full(), 5).unwrap();
    for _ in 0..3 {
        near.step(&frame(true));
        far.step(&frame(false));
    }
    let touch = |flip| with_contact(frame(flip), ContactKind::Repulsive, 20);
    near.step(&touch(true));
    far.step(&touch(false));
    near.step(&frame(true));
    far.step(&frame(false));
    // The same weights met the same inputs: the same PI state and the same command.
    assert_eq!(near.introspect().pi_outputs, far.introspect().pi_outputs);
    assert_eq!(near.step(&frame(true)), far.step(&frame(false)));
    // And the default reads the distances as they are: the flipped frame is another input.
    let [mut flipped, mut unflipped] = [0, 1].map(|_| Conar::new(ConarParams::full(), 5).unwrap());
    flipped.step(&frame(true));
    unflipped.step(&frame(false));
    assert_ne!(
        flipped.introspect().pi_outputs,
        unflipped.introspect().pi_outputs
    );
}
