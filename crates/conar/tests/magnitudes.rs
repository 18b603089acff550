//! How much each learning and control rule moves the controller, not only in which direction.
//!
//! Every situation is built so that the thesis's equations can be worked out by hand: initial
//! weight ranges collapsed to one value (so that every neuron starts equal and ties go to the
//! lowest index), every sensor seeing the same object, contacts at sensor 0 (column 0). The
//! expected numbers are that arithmetic, written out next to each assertion; a parameter
//! swapped for another (η′ for η″, η·e_k/5 for η/5, φ for σ, ȳ_a for ȳ_b) changes them.

mod common;

use common::*;
use conar::{Conar, ConarParams, LearningEvent, Variant};
use sensorimotor::{ContactKind, Controller, SensorFrame};

/// Every sensor sees one object at `distance` with `colour`.
fn everywhere(distance: f64, colour: f64) -> SensorFrame {
    object_frame(0..SENSORS, distance, colour)
}

/// The same view, with a contact of `kind` at sensor 0 (contact column floor(0·q/m) = 0).
fn touching(distance: f64, colour: f64, kind: ContactKind) -> SensorFrame {
    with_contact(everywhere(distance, colour), kind, 0)
}

/// `variant` with every PI and CI weight starting at 0.5 and every AR, RR and actuator weight
/// at 0, so that the first learning event starts from known values.
fn even_start(variant: Variant) -> ConarParams {
    let mut p = ConarParams::for_variant(variant);
    p.proximity.weight_init = [0.5, 0.5];
    p.colour.weight_init = [0.5, 0.5];
    p.attraction.weight_init_max = 0.0;
    p.repulsion.weight_init_max = 0.0;
    p.actuator.weight_init_max = 0.0;
    p
}

fn close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() < 1e-9,
        "{what}: got {got}, want {want} (by hand)"
    );
}

/// Steps `brain` through `contacts` contacts of `kind` on a blue object at distance 0.2, each
/// followed by a quiet look at the same object, calling `check(n, brain)` after contact n.
fn contacts(
    brain: &mut Conar,
    kind: ContactKind,
    count: usize,
    mut check: impl FnMut(usize, &Conar),
) {
    for n in 1..=count {
        brain.step(&touching(0.2, BLUE, kind));
        check(n, brain);
        brain.step(&everywhere(0.2, BLUE));
    }
}

/// Eq. (13): w ← w + η′ (1 − w) on AR neuron 0's weight to the CI winner, η′ = 0.8 (§4.7).
/// From w = 0: 0 + 0.8·1 = 0.8; 0.8 + 0.8·0.2 = 0.96; 0.96 + 0.8·0.04 = 0.992. With RR's
/// η″ = 0.65 it would read 0.65, 0.8775, 0.957125.
#[test]
fn eq13_attraction_learns_at_eta_prime_0_8() {
    for variant in [Variant::Punishment, Variant::Full] {
        let mut brain = Conar::new(even_start(variant), 3).unwrap();
        let want = [0.8, 0.96, 0.992];
        contacts(&mut brain, ContactKind::Attractive, 3, |n, b| {
            // CI column 0's neurons are all at 0.5: the tie goes to neuron 0, which learns.
            close(
                b.attraction().colour_weights(0)[0],
                want[n - 1],
                "AR w_0[0]",
            );
            assert!(
                b.attraction().colour_weights(0)[1..]
                    .iter()
                    .all(|&w| w == 0.0)
            );
            assert!(b.repulsion().colour_weights(0).iter().all(|&w| w == 0.0));
        });
    }
}

/// Eq. (13) for RR, η″ = 0.65 (§4.7). From w = 0: 0.65; 0.65 + 0.65·0.35 = 0.8775;
/// 0.8775 + 0.65·0.1225 = 0.957125 (docs/model.md's 0.66, 0.88, 0.959 from 0.035).
#[test]
fn eq13_repulsion_learns_at_eta_second_0_65() {
    for variant in [Variant::Punishment, Variant::Full] {
        let mut brain = Conar::new(even_start(variant), 3).unwrap();
        let want = [0.65, 0.8775, 0.957125];
        contacts(&mut brain, ContactKind::Repulsive, 3, |n, b| {
            close(b.repulsion().colour_weights(0)[0], want[n - 1], "RR w_0[0]");
            assert!(b.attraction().colour_weights(0).iter().all(|&w| w == 0.0));
        });
    }
}

/// Eq. (13) in chapter 3, where AR and RR share η = 0.4 (§3.6): 0.4; 0.4 + 0.4·0.6 = 0.64;
/// 0.64 + 0.4·0.36 = 0.784.
#[test]
fn eq13_chapter3_learns_at_eta_0_4() {
    for kind in [ContactKind::Attractive, ContactKind::Repulsive] {
        let mut brain = Conar::new(even_start(Variant::Original), 3).unwrap();
        let want = [0.4, 0.64, 0.784];
        contacts(&mut brain, kind, 3, |n, b| {
            let learned = match kind {
                ContactKind::Attractive => b.attraction(),
                ContactKind::Repulsive => b.repulsion(),
            };
            close(learned.colour_weights(0)[0], want[n - 1], "w_0[0]");
        });
    }
}

/// Eqs. (11)-(12) from chapter 4: the CI winner moves by η_j (x − w) with η_j(0) = 0.9, then
/// η_j ← 0.6 η_j; its acceptance becomes its distance before moving. Input: 3 sensors
/// (Study readings) reading blue = 2/3; weights 0.5, so every neuron is at √3·(1/6).
///   contact 1: m = √3/6 = 0.288675134595; w = 0.5 + 0.9·(1/6) = 0.65.
///   contact 2: m = √3·(2/3 − 0.65) = √3/60 = 0.0288675134595; w = 0.65 + 0.54/60 = 0.659.
///   contact 3: m = √3·(2/3 − 0.659) = √3·23/3000 = 0.0132790561914;
///              w = 0.659 + 0.324·23/3000 = 0.661484.
/// The other neurons keep 0.5 and m(0) = 50.
#[test]
fn eq12_colour_learning_moves_the_winner_and_narrows_its_acceptance() {
    let mut brain = Conar::new(even_start(Variant::Punishment), 3).unwrap();
    assert_eq!(brain.ci_wiring().per_column(), 3);
    let m = [
        3f64.sqrt() / 6.0,
        3f64.sqrt() / 60.0,
        3f64.sqrt() * 23.0 / 3000.0,
    ];
    let w = [0.65, 0.659, 0.661484];
    contacts(&mut brain, ContactKind::Attractive, 3, |n, b| {
        let ci = b.colour();
        close(ci.acceptances(0)[0], m[n - 1], "m_0");
        for &wi in ci.weights_of(0, 0) {
            close(wi, w[n - 1], "w_0");
        }
        assert!(ci.acceptances(0)[1..].iter().all(|&a| a == 50.0));
        assert!(ci.weights_of(0, 1).iter().all(|&x| x == 0.5));
    });
}

/// Eq. (12) in chapter 3, fixed η = 0.4: w = 0.5 + 0.4/6 = 0.5666…, then
/// 0.5666… + 0.4·(2/3 − 0.5666…) = 0.5666… + 0.04 = 0.6066…; m = √3/6, then √3·0.1.
#[test]
fn eq12_chapter3_colour_learning_at_fixed_eta_0_4() {
    let mut brain = Conar::new(even_start(Variant::Original), 3).unwrap();
    let w = [0.5 + 0.4 / 6.0, 0.5 + 0.4 / 6.0 + 0.04];
    let m = [3f64.sqrt() / 6.0, 3f64.sqrt() * 0.1];
    contacts(&mut brain, ContactKind::Attractive, 2, |n, b| {
        close(b.colour().weights_of(0, 0)[0], w[n - 1], "w_0");
        close(b.colour().acceptances(0)[0], m[n - 1], "m_0");
    });
}

/// Eqs. (19)-(20): the PI learning winner moves by η_i (x − w) with η_i(0) = 0.7, then
/// η_i ← 0.6 η_i; its potential moves by η̂ (0.6 − u) with η̂ = 0.7, u(0) = 0.06; it becomes
/// proud. Input 0.2 at every sensor, weights 0.5 (tie: neuron 0 learns; then it is the proud
/// neuron within O = 0.26 of the pattern: √3·0.09 = 0.156, √3·0.0522 = 0.090).
///   contact 1: w = 0.5 + 0.7·(0.2 − 0.5) = 0.29;     η = 0.42;   u = 0.06 + 0.7·0.54 = 0.438.
///   contact 2: w = 0.29 + 0.42·(−0.09) = 0.2522;     η = 0.252;  u = 0.438 + 0.7·0.162 = 0.5514.
///   contact 3: w = 0.2522 + 0.252·(−0.0522) = 0.2390456; η = 0.1512;
///              u = 0.5514 + 0.7·0.0486 = 0.58542.
#[test]
fn eqs19_20_proud_learning_rates_and_potential() {
    let mut brain = Conar::new(even_start(Variant::Punishment), 3).unwrap();
    let w = [0.29, 0.2522, 0.2390456];
    let eta = [0.42, 0.252, 0.1512];
    let u = [0.438, 0.5514, 0.58542];
    contacts(&mut brain, ContactKind::Repulsive, 3, |n, b| {
        let pi = b.proximity();
        for &wi in pi.weights_of(0, 0) {
            close(wi, w[n - 1], "w_0");
        }
        close(pi.learning_rates(0)[0], eta[n - 1], "eta_0");
        close(pi.potentials(0)[0], u[n - 1], "u_0");
        assert!(pi.proud(0)[0] && !pi.proud(0)[1]);
        // The others have not learned: η_j(0) = 0.7, u(0) = 0.06, w = 0.5.
        assert_eq!(pi.learning_rates(0)[1], 0.7);
        assert_eq!(pi.potentials(0)[1], 0.06);
        assert!(pi.weights_of(0, 1).iter().all(|&x| x == 0.5));
    });
    assert_eq!(brain.proximity().proud_count(), 1);
}

/// From chapter 4 PI learns from repulsive contacts only (§4.3): attractive ones leave u(0).
#[test]
fn eq20_attractive_contacts_leave_the_potentials() {
    let mut brain = Conar::new(even_start(Variant::Punishment), 3).unwrap();
    contacts(&mut brain, ContactKind::Attractive, 2, |_, b| {
        assert!(b.proximity().potentials(0).iter().all(|&u| u == 0.06));
        assert_eq!(b.proximity().proud_count(), 0);
    });
}

/// Eq. (14) under the innate activation (Study readings): only the contact's input i learns,
/// x_i = 1, w_ji ← w_ji + η y_j (1 − w_ji), η = 0.4, y_j = h(j, v) = exp(−(j − v)²/(2σ²)),
/// σ = r/5 = 6. A repulsive contact at sensor 0 (of m = 67) has v = 0·30/67 + 30/2 = 15 and
/// input i = q + 0 = 22 (RR's column 0).
///   j = 15 (index 14), y = 1:       0.4; 0.4 + 0.4·0.6 = 0.64; 0.64 + 0.4·0.36 = 0.784.
///   j = 9, 21 (indices 8, 20), y = e^(−36/72) = e^(−1/2) = 0.60653066:
///     w1 = 0.4·0.60653066 = 0.24261226; w2 = w1 + 0.24261226·(1 − w1) = 0.42636382;
///     w3 = w2 + 0.24261226·(1 − w2) = 0.56553499.
#[test]
fn eq14_actuator_learns_the_innate_activation() {
    let mut brain = Conar::new(even_start(Variant::Punishment), 3).unwrap();
    let q = brain.params().columns;
    assert_eq!(q, 22);
    let peak = [0.4, 0.64, 0.784];
    let flank = [0.2426122638850534, 0.426363817182676, 0.5655349901423674];
    contacts(&mut brain, ContactKind::Repulsive, 3, |n, b| {
        let a = b.actuator();
        close(a.weights_of(14)[q], peak[n - 1], "w_15,22");
        close(a.weights_of(8)[q], flank[n - 1], "w_9,22");
        close(a.weights_of(20)[q], flank[n - 1], "w_21,22");
        // Every other input stays at 0.
        for j in 0..a.neurons() {
            let w = a.weights_of(j);
            assert!(w[..q].iter().chain(&w[q + 1..]).all(|&x| x == 0.0));
        }
    });
}

/// Eq. (14) with AR's and RR's outputs as its inputs (`learning_inputs = "contact_column"`): a
/// repulsive contact at sensor 0 teaches only input i = q + 0 = 22, w_ji ← w_ji + η y_j x_i
/// (1 − w_ji), η = 0.4, at the innate peak j = 15 (index 14, y = 1). x_i is RR column 0's
/// output either before the contact's learning (`learning_outputs = "before_learning"`) or
/// after it (the default).
///   Before: at the first contact RR's weights are all 0, so RR is silent: x = 0 and w_15,22
///   stays 0. At the second, x is what the quiet look in between showed, x₀ (the same view,
///   nothing learned since): w_15,22 = 0 + 0.4·x₀.
///   After: RR w_0[0] = 0.65 has been learned and RR column 0 outputs x₁ > 0: w_15,22 =
///   0.4·x₁; at the second contact, with the output x₂ after its learning, w₁ + 0.4·x₂·(1 − w₁).
#[test]
fn eq14_learns_from_the_outputs_before_or_after_the_contacts_learning() {
    use conar::params::{ActuatorLearningInputs, ActuatorLearningOutputs};
    for when in [
        ActuatorLearningOutputs::BeforeLearning,
        ActuatorLearningOutputs::AfterLearning,
    ] {
        let mut p = even_start(Variant::Punishment);
        p.actuator.learning_inputs = ActuatorLearningInputs::ContactColumn;
        p.actuator.learning_outputs = when;
        let mut brain = Conar::new(p, 3).unwrap();
        let peak = |b: &Conar| b.actuator().weights_of(14)[22];
        brain.step(&touching(0.2, BLUE, ContactKind::Repulsive));
        let (x1, w1) = (brain.repulsion().outputs()[0], peak(&brain));
        brain.step(&everywhere(0.2, BLUE));
        let x0 = brain.repulsion().outputs()[0];
        brain.step(&touching(0.2, BLUE, ContactKind::Repulsive));
        let (x2, w2) = (brain.repulsion().outputs()[0], peak(&brain));
        assert!(
            x0 > 0.0 && x1 > 0.0,
            "RR column 0 fires once it has learned"
        );
        match when {
            ActuatorLearningOutputs::BeforeLearning => {
                assert_eq!(w1, 0.0, "w_15,22 after the first: RR was silent");
                close(w2, 0.4 * x0, "w_15,22 after the second");
            }
            ActuatorLearningOutputs::AfterLearning => {
                close(w1, 0.4 * x1, "w_15,22 after the first");
                close(w2, w1 + 0.4 * x2 * (1.0 - w1), "w_15,22 after the second");
            }
        }
        // Every other input of every neuron stays at 0.
        let a = brain.actuator();
        for j in 0..a.neurons() {
            let w = a.weights_of(j);
            assert!(w[..22].iter().chain(&w[23..]).all(|&x| x == 0.0));
        }
    }
}

/// Eqs. (11)-(12) on the colours of the contact's own frame: after a look at a blue object,
/// every colour reading changes to yellow (1/6) and a contact follows. CI's winner, all
/// weights 0.5 (the tie goes to neuron 0), moves by η_j(0) = 0.9 towards yellow: 0.5 + 0.9 ·
/// (1/6 − 0.5) = 0.2 (towards the blue seen before it would be 0.5 + 0.9·(1/6) = 0.65).
#[test]
fn eq12_learns_the_colour_of_the_contacts_frame_when_every_reading_changed() {
    let mut brain = Conar::new(even_start(Variant::Punishment), 3).unwrap();
    brain.step(&everywhere(0.2, BLUE));
    brain.step(&touching(0.2, YELLOW, ContactKind::Attractive));
    for &w in brain.colour().weights_of(0, 0) {
        close(w, 0.2, "CI w_0 of column 0");
    }
}

/// Eq. (21), an RR neuron that never fires: e ← e − σ e, σ = 0.0005, from e(0) = 1:
/// 0.9995 after one iteration, 0.9995^10 = 0.995011235 after ten. (Nothing in view: s_k is at
/// most 0.06 + 0.07 < β0 = 1.01.)
#[test]
fn eq21_an_inactive_repulsion_neuron_decays_by_sigma() {
    let mut brain = Conar::new(ConarParams::punishment(), 3).unwrap();
    let quiet = SensorFrame::empty(SENSORS);
    brain.step(&quiet);
    for &e in brain.repulsion_activity() {
        close(e, 0.9995, "e after 1");
    }
    for _ in 1..10 {
        brain.step(&quiet);
    }
    for &e in brain.repulsion_activity() {
        close(e, 0.9950112350131177, "e after 10");
    }
}

/// Eq. (21), an RR neuron that fires every iteration (β0 = 0 makes any s_k > 0 fire; PI's
/// winners output u(0)·f = 0.06·1 on a pattern equal to their weights): e ← e + φ e, φ = 0.02:
/// 1.02 after one iteration, 1.02^10 = 1.21899442 after ten; 1.02^81 = 4.9729 < 5 but
/// 1.02^82 = 5.0724 is held at the cap 5.
#[test]
fn eq21_an_active_repulsion_neuron_grows_by_phi_up_to_the_cap() {
    let mut p = even_start(Variant::Punishment);
    p.repulsion.beta = 0.0;
    let mut brain = Conar::new(p, 3).unwrap();
    let seen = everywhere(0.5, BLUE);
    brain.step(&seen);
    assert!(brain.repulsion().outputs().iter().all(|&y| y > 0.001));
    for &e in brain.repulsion_activity() {
        close(e, 1.02, "e after 1");
    }
    for _ in 1..10 {
        brain.step(&seen);
    }
    for &e in brain.repulsion_activity() {
        close(e, 1.2189944199947573, "e after 10");
    }
    for _ in 10..81 {
        brain.step(&seen);
    }
    for &e in brain.repulsion_activity() {
        close(e, 4.972947939218325, "e after 81");
    }
    brain.step(&seen);
    assert!(brain.repulsion_activity().iter().all(|&e| e == 5.0));
}

/// Learning by punishment (ch. 4.6), eqs. (22)-(23) of ch. 4: on a monotony each RR neuron k
/// with e_k > τ = 0.1 scales PI column k's potentials and its own CI weights by 1 − ρ_k,
/// ρ_k = η e_k / 5, η = 0.45; then β = β1 = 2.5, falling by η_β β0 = 0.002·1.01 = 0.00202 per
/// iteration.
///
/// Setup: e(0) = 4, λ held at 3, one repulsive contact at sensor 0 (RR w_0[0] = 0.65, PI u_0 of
/// column 0 = 0.438, as in the tests above), then nothing in view. No RR neuron fires (s_k at
/// most 0.06 + 0.65 with a CI winner whose weight is 0 here), so e_k = 4·0.9995^n after n
/// iterations. The timer counts 1, 2, 3, 4 > λ on iterations 2-5: a monotony at iteration 5,
/// e = 4·0.9995^5 = 4·0.99750249875 = 3.990009995, ρ = 0.09·e = 0.35910089955:
///   PI u_0 of column 0: 0.438·(1 − ρ) = 0.28071380600; the other potentials 0.06·(1 − ρ)
///   = 0.03845394603; RR w_0[0] = 0.65·(1 − ρ) = 0.41658441529.
/// (With ρ = η/5 = 0.09 they would be 0.39858 and 0.5915.)
/// A second monotony at iteration 9: e = 4·0.9995^9 = 3.98203595803, ρ′ = 0.35838323622:
///   u_0 = 0.28071380600·(1 − ρ′) = 0.18011068375; others 0.02467269640;
///   RR w_0[0] = 0.26728754438.
#[test]
fn punishment_rate_is_eta_times_activity_over_five() {
    let mut p = even_start(Variant::Punishment);
    p.repulsion_activity.initial = 4.0;
    p.monotony.lambda_initial = 3.0;
    p.monotony.lambda_bounds = [3.0, 3.0];
    let mut brain = Conar::new(p, 3).unwrap();
    let ar_before: Vec<Vec<f64>> = (0..22)
        .map(|k| brain.attraction().colour_weights(k).to_vec())
        .collect();
    brain.step(&touching(0.2, BLUE, ContactKind::Repulsive));
    close(
        brain.repulsion().colour_weights(0)[0],
        0.65,
        "RR w_0[0] learned",
    );
    close(brain.proximity().potentials(0)[0], 0.438, "u_0 learned");
    let quiet = SensorFrame::empty(SENSORS);
    for _ in 2..5 {
        assert!(!brain.step(&quiet).monotony);
    }
    assert!(brain.step(&quiet).monotony, "a monotony at iteration 5");
    for &e in brain.repulsion_activity() {
        close(e, 3.990009995001251, "e_k at the monotony");
    }
    // Every e_k is above τ: all 22 columns are punished.
    assert!(matches!(
        brain.last_event(),
        Some(LearningEvent::Monotony {
            punished_columns: 22,
            ..
        })
    ));
    let check = |b: &Conar, u0: f64, u: f64, w0: f64| {
        close(b.proximity().potentials(0)[0], u0, "PI u_0 of column 0");
        for (k, column) in (0..22).map(|k| (k, b.proximity().potentials(k))) {
            for &uj in &column[usize::from(k == 0)..] {
                close(uj, u, "other PI potentials");
            }
        }
        close(b.repulsion().colour_weights(0)[0], w0, "RR w_0[0]");
        assert!(
            b.repulsion().colour_weights(0)[1..]
                .iter()
                .all(|&w| w == 0.0)
        );
        // AR is not punished.
        for (k, before) in ar_before.iter().enumerate() {
            assert_eq!(b.attraction().colour_weights(k), &before[..]);
        }
    };
    check(
        &brain,
        0.2807138059970507,
        0.038453946026993244,
        0.41658441529242685,
    );
    assert_eq!(brain.repulsion_beta(), 2.5);
    // β recovers linearly: 2.5 − 0.00202, then 2.5 − 2·0.00202.
    brain.step(&quiet);
    close(brain.repulsion_beta(), 2.49798, "β one iteration later");
    brain.step(&quiet);
    close(brain.repulsion_beta(), 2.49596, "β two iterations later");
    brain.step(&quiet);
    assert!(
        brain.step(&quiet).monotony,
        "a second monotony at iteration 9"
    );
    for &e in brain.repulsion_activity() {
        close(e, 3.9820359580314864, "e_k at the second monotony");
    }
    check(
        &brain,
        0.18011068375139896,
        0.024672696404301225,
        0.26728754437992996,
    );
    assert_eq!(brain.diagnostics().monotonies, 2, "two monotonies counted");
}

/// Punishment's strict threshold: neurons at e_k = τ = 0.1 (the floor of eq. 21) are not
/// punished; β = β1 all the same.
#[test]
fn punishment_spares_neurons_at_tau() {
    let mut p = even_start(Variant::Punishment);
    p.repulsion_activity.initial = 0.1;
    p.monotony.lambda_initial = 3.0;
    let mut brain = Conar::new(p, 3).unwrap();
    let quiet = SensorFrame::empty(SENSORS);
    for _ in 0..3 {
        brain.step(&quiet);
    }
    assert!(brain.step(&quiet).monotony);
    assert!(brain.repulsion_activity().iter().all(|&e| e == 0.1));
    for k in 0..22 {
        assert!(brain.proximity().potentials(k).iter().all(|&u| u == 0.06));
    }
    assert_eq!(brain.repulsion_beta(), 2.5);
}

/// Eqs. (22)-(25) of ch. 5, every third iteration, q = 22: ψ̄ = 0.55·22 = 12.1, v̄ = 0.93·22
/// = 20.46, ȳ_a = ȳ_b = 0.04 (Study readings), ϕ(0) = ϕ̂ = 0.4, Θ(0) = Θ̂ = 0.63.
///
/// Iterations 1-6, every sensor at 0.5 = the PI weights: every winner outputs 0.06·e^0 = 0.06,
/// above ȳ_a, so ψ = 22 > ψ̄ (many active): ϕ ← ϕ + α1 (ϕ̃ − ϕ), α1 = 0.9, ϕ̃ = 0.007;
/// Θ = Θ̃ = 0.2.
///   iteration 3: ϕ = 0.4 + 0.9·(0.007 − 0.4) = 0.0463.
///   iteration 6: ϕ = 0.0463 + 0.9·(0.007 − 0.0463) = 0.01093.
/// Iterations 7-12, nothing in view: outputs 0.06·exp(−0.75/ϕ) ≈ 0 < ȳ_b, v = 22 > v̄ (few
/// active): ϕ ← ϕ + α2 (ϕ̂ − ϕ), α2 = 0.03; Θ ← Θ + β1 (Θ̂ − Θ), β1 = 0.08.
///   iteration 9:  ϕ = 0.01093 + 0.03·0.38907 = 0.0226021;   Θ = 0.2 + 0.08·0.43 = 0.2344.
///   iteration 12: ϕ = 0.0226021 + 0.03·0.3773979 = 0.033924037;
///                 Θ = 0.2344 + 0.08·0.3956 = 0.266048.
/// Iterations 13-15 with ȳ_a = 0.07 and ȳ_b = 0.001 on the 0.5 view: outputs 0.06 give ψ = 0
/// and v = 0 (ordinary): ϕ ← ϕ + α3 (ϕ̂ − ϕ), α3 = 0.4; Θ = Θ̂.
///   iteration 15: ϕ = 0.033924037 + 0.4·0.366075963 = 0.1803544222; Θ = 0.63.
/// (ȳ_a and ȳ_b swapped, iteration 15 would count ψ = 22 and take the first branch.)
#[test]
fn eqs22_25_reasoning_control_moves_dispersion_and_acceptance() {
    let mut brain = Conar::new(even_start(Variant::Full), 3).unwrap();
    let seen = everywhere(0.5, BLUE);
    let quiet = SensorFrame::empty(SENSORS);
    let mut expect = |frame: &SensorFrame, phi: f64, theta: f64, when: &str| {
        for _ in 0..2 {
            brain.step(frame);
        }
        let before = (brain.dispersion(), brain.acceptance());
        brain.step(frame);
        close(brain.dispersion(), phi, &format!("ϕ at {when}"));
        close(brain.acceptance(), theta, &format!("Θ at {when}"));
        before
    };
    // Between control iterations ϕ and Θ hold: the first two iterations see ϕ̂ and Θ̂.
    let held = expect(&seen, 0.0463, 0.2, "iteration 3");
    assert_eq!(held, (0.4, 0.63));
    let held = expect(&seen, 0.01093, 0.2, "iteration 6");
    close(held.0, 0.0463, "ϕ held between updates");
    expect(&quiet, 0.0226021, 0.2344, "iteration 9");
    expect(&quiet, 0.033924037, 0.266048, "iteration 12");
    let mut p = brain.params().clone();
    p.reasoning_control.y_a = 0.07;
    p.reasoning_control.y_b = 0.001;
    brain.set_params(p).unwrap();
    let mut expect = |frame: &SensorFrame, phi: f64, theta: f64| {
        for _ in 0..3 {
            brain.step(frame);
        }
        close(brain.dispersion(), phi, "ϕ at iteration 15");
        close(brain.acceptance(), theta, "Θ at iteration 15");
    };
    expect(&seen, 0.1803544222, 0.63);
}
