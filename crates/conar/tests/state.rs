//! Save, load, continue: bit-identical to a controller that was never saved.

mod common;

use common::RandomFrames;
use conar::params::{
    ActuatorLearningInputs, ActuatorLearningOutputs, BetaRecovery, InitialBeta, SensorGroups,
};
use conar::{Conar, ConarParams, StateError, Variant};
use sensorimotor::Controller;

/// Every variant, and the full variant under each reading switch that adds state or changes
/// how the network is built.
fn parameter_sets() -> Vec<(String, ConarParams)> {
    let mut sets: Vec<(String, ConarParams)> = Variant::ALL
        .into_iter()
        .map(|v| (v.to_string(), ConarParams::for_variant(v)))
        .collect();
    let mut per_neuron = ConarParams::full();
    per_neuron.wiring.groups = SensorGroups::PerNeuron;
    sets.push(("per-neuron groups".into(), per_neuron));
    let mut original = ConarParams::original();
    original.wiring.groups = SensorGroups::PerNeuron;
    sets.push(("per-neuron groups, chapter 3".into(), original));
    let mut beta = ConarParams::full();
    beta.repulsion.initial_beta = InitialBeta::Value { value: 1.1 };
    beta.punishment.beta_recovery = BetaRecovery::Exponential;
    beta.monotony.lambda_initial = 300.0;
    beta.monotony.lambda_bounds = [300.0, 8000.0];
    sets.push(("beta(0) = 1.1, exponential return".into(), beta));
    let mut innate = ConarParams::full();
    innate.actuator.learning_inputs = ActuatorLearningInputs::Innate;
    sets.push(("innate actuator inputs".into(), innate));
    let mut before = ConarParams::full();
    before.actuator.learning_inputs = ActuatorLearningInputs::ContactColumn;
    before.actuator.learning_outputs = ActuatorLearningOutputs::BeforeLearning;
    sets.push(("outputs before learning".into(), before));
    let mut extensions = ConarParams::full();
    extensions.extensions.symmetric_learning.enabled = true;
    extensions.extensions.monotony_memory.enabled = true;
    extensions.extensions.monotony_memory.keep_timer = true;
    extensions.extensions.evolved_control.enabled = true;
    sets.push(("all three extensions".into(), extensions));
    sets
}

#[test]
fn saved_and_loaded_controllers_continue_bit_identically() {
    for (variant, params) in parameter_sets() {
        let mut frames = RandomFrames::new(9);
        let mut brain = Conar::new(params, 21).unwrap();
        for _ in 0..3000 {
            brain.step(&frames.next_frame());
        }
        let dir = std::env::temp_dir().join(format!(
            "conar-state-{}-{}",
            std::process::id(),
            variant.replace([' ', ',', '(', ')', '=', '.'], "_")
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("controller.json");
        brain.save(&path).unwrap();
        let mut loaded = Conar::load(&path).unwrap();
        assert_eq!(loaded, brain);
        for n in 0..10_000 {
            let frame = frames.next_frame();
            let a = brain.step(&frame);
            let b = loaded.step(&frame);
            assert_eq!(
                a.direction_deg.to_bits(),
                b.direction_deg.to_bits(),
                "{variant} iteration {n}"
            );
            assert_eq!(a.monotony, b.monotony);
        }
        assert_eq!(loaded, brain);
        assert!(brain.diagnostics().repulsive_contacts > 100);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// State files written before PI and CI kept squared distances carried the last reasoning's
/// distances (`pi.distance`, `ci.distance`); they still load, and the controller continues as
/// one never saved.
#[test]
fn state_files_with_the_former_distances_still_load() {
    let mut frames = RandomFrames::new(5);
    let mut brain = Conar::new(ConarParams::for_variant(Variant::Full), 4).unwrap();
    for _ in 0..2000 {
        brain.step(&frames.next_frame());
    }
    let mut state: serde_json::Value = serde_json::from_str(&brain.to_json()).unwrap();
    for repertoire in ["pi", "ci"] {
        let r = state["controller"][repertoire]
            .as_object_mut()
            .expect("a repertoire is an object");
        assert!(
            !r.contains_key("distance"),
            "{repertoire}: the distances are not saved"
        );
        r.insert("distance".into(), serde_json::json!(vec![0.25; 22 * 12]));
    }
    let mut loaded = Conar::from_json(&state.to_string(), "former.json").unwrap();
    for n in 0..3000 {
        let frame = frames.next_frame();
        let (a, b) = (brain.step(&frame), loaded.step(&frame));
        assert_eq!(
            a.direction_deg.to_bits(),
            b.direction_deg.to_bits(),
            "iteration {n}"
        );
    }
}

/// State files that spell the colour fields as the thesis does (`color`, `color_weights`,
/// `color_learning`) load as the same controller, and it continues as one never saved.
#[test]
fn state_files_with_the_thesis_spelling_color_still_load() {
    let mut frames = RandomFrames::new(6);
    let mut brain = Conar::new(ConarParams::for_variant(Variant::Full), 8).unwrap();
    for _ in 0..2000 {
        brain.step(&frames.next_frame());
    }
    let mut state: serde_json::Value = serde_json::from_str(&brain.to_json()).unwrap();
    let controller = &mut state["controller"];
    let respell = |object: &mut serde_json::Value, from: &str, to: &str| {
        let object = object.as_object_mut().expect("an object");
        let value = object
            .remove(from)
            .unwrap_or_else(|| panic!("`{from}` is saved"));
        object.insert(to.into(), value);
    };
    respell(&mut controller["params"], "colour", "color");
    respell(&mut controller["ar"], "colour_weights", "color_weights");
    respell(&mut controller["rr"], "colour_weights", "color_weights");
    respell(
        &mut controller["diagnostics"],
        "colour_learning",
        "color_learning",
    );
    let text = state.to_string();
    for key in ["\"colour\"", "colour_weights", "colour_learning"] {
        assert!(!text.contains(key), "{key} respelt");
    }
    let mut loaded = Conar::from_json(&text, "color.json").unwrap();
    assert_eq!(loaded, brain);
    for n in 0..3000 {
        let frame = frames.next_frame();
        let (a, b) = (brain.step(&frame), loaded.step(&frame));
        assert_eq!(
            a.direction_deg.to_bits(),
            b.direction_deg.to_bits(),
            "iteration {n}"
        );
    }
}

#[test]
fn the_same_seed_gives_the_same_controller_and_another_seed_differs() {
    let a = Conar::new(ConarParams::full(), 1).unwrap();
    let b = Conar::new(ConarParams::full(), 1).unwrap();
    let c = Conar::new(ConarParams::full(), 2).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn bad_state_files_are_refused_with_a_reason() {
    let brain = Conar::new(ConarParams::full(), 1).unwrap();
    let good = brain.to_json();
    let newer = good.replacen("\"version\":1", "\"version\":99", 1);
    assert!(matches!(
        Conar::from_json(&newer, "s.json"),
        Err(StateError::Version { found: 99, .. })
    ));
    let other = good.replacen("conar-state", "something-else", 1);
    assert!(matches!(
        Conar::from_json(&other, "s.json"),
        Err(StateError::Format { .. })
    ));
    let err = Conar::from_json(
        "{\"format\":\"conar-state\",\"version\":1,\"controller\":{}}",
        "s.json",
    )
    .unwrap_err();
    assert!(err.to_string().starts_with("s.json:1:"), "{err}");
    assert!(Conar::from_json("not json", "s.json").is_err());
    assert!(matches!(
        Conar::load(std::path::Path::new("/nonexistent/x.json")),
        Err(StateError::Io { .. })
    ));
}

#[test]
fn frames_of_the_wrong_shape_are_errors_not_panics() {
    let mut brain = Conar::new(ConarParams::full(), 1).unwrap();
    let short = sensorimotor::SensorFrame::empty(10);
    assert!(matches!(
        brain.try_step(&short),
        Err(conar::ConarError::SensorCount {
            expected: 67,
            got: 10
        })
    ));
    assert_eq!(brain.step(&short), sensorimotor::Command::default());
    // One list of the right length is not enough: 67 distances with 66 colours, and the
    // other way round (the count reported is the shorter).
    for (distances, colours) in [(67, 66), (66, 67)] {
        let mut frame = sensorimotor::SensorFrame::empty(67);
        frame.distances.truncate(distances);
        frame.colours.truncate(colours);
        assert_eq!(
            brain.try_step(&frame),
            Err(conar::ConarError::SensorCount {
                expected: 67,
                got: 66
            })
        );
    }
    let mut bad = sensorimotor::SensorFrame::empty(67);
    bad.contact = Some(sensorimotor::Contact {
        kind: sensorimotor::ContactKind::Repulsive,
        sensor: Some(67),
    });
    assert!(matches!(
        brain.try_step(&bad),
        Err(conar::ConarError::Frame(_))
    ));
}
