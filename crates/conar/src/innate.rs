//! Innate repertoire: the reflexes fired by a contact (ch. 3.5, 4.5).
//!
//! A contact at sensor s_i activates actuator neurons around v, computed so that a frontal
//! repulsive contact gives a strong turn away, a lateral one a weak turn, and the other way round
//! for attractive contacts.

use sensorimotor::ContactKind;

/// The most activated actuator neuron v for a contact at sensor `sensor` of `sensors` (ch. 3.5):
/// attractive: v = s_i·r/m; repulsive: v = s_i·r/m + r/2 if s_i/m < 1/2, else s_i·r/m − r/2.
pub fn innate_neuron(
    kind: ContactKind,
    sensor: usize,
    sensors: usize,
    actuator_neurons: usize,
) -> f64 {
    let s = sensor as f64;
    let m = sensors as f64;
    let r = actuator_neurons as f64;
    let v = s * r / m;
    match kind {
        ContactKind::Attractive => v,
        ContactKind::Repulsive if s / m < 0.5 => v + r / 2.0,
        ContactKind::Repulsive => v - r / 2.0,
    }
}

/// The side the reflex turns to: +1 (left, counter-clockwise) or −1 (right). Away from a
/// repulsive contact, towards an attractive one; sensor 0 is on the robot's right.
pub fn reflex_side(kind: ContactKind, sensor: usize, sensors: usize) -> f64 {
    let on_right = (sensor as f64) / (sensors as f64) < 0.5;
    match (kind, on_right) {
        (ContactKind::Repulsive, true) | (ContactKind::Attractive, false) => 1.0,
        (ContactKind::Repulsive, false) | (ContactKind::Attractive, true) => -1.0,
    }
}

/// Ch. 4.5: "The direction adjustment can be 50° higher for reflexes (this additional factor is
/// randomly generated)". `unit` is a uniform draw in [0, 1): the extra is unit·max in the
/// reflex's own direction.
pub fn reflex_with_extra(innate_turn: f64, side: f64, unit: f64, max_extra: f64) -> f64 {
    innate_turn + side * unit * max_extra
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::ActuatorNetwork;
    use crate::params::ActuatorParams;
    use rand::SeedableRng;

    fn reflex(kind: ContactKind, sensor: usize) -> f64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut net = ActuatorNetwork::new(2, &ActuatorParams::default(), &mut rng);
        net.drive_innate(innate_neuron(kind, sensor, 67, 30), 30.0 / 5.0)
    }

    #[test]
    fn innate_neuron_follows_the_printed_rules() {
        assert_eq!(innate_neuron(ContactKind::Attractive, 0, 67, 30), 0.0);
        assert!(
            (innate_neuron(ContactKind::Attractive, 33, 67, 30) - 33.0 * 30.0 / 67.0).abs() < 1e-12
        );
        assert_eq!(innate_neuron(ContactKind::Repulsive, 0, 67, 30), 15.0);
        assert!(
            (innate_neuron(ContactKind::Repulsive, 33, 67, 30) - (33.0 * 30.0 / 67.0 + 15.0)).abs()
                < 1e-12
        );
        assert!(
            (innate_neuron(ContactKind::Repulsive, 34, 67, 30) - (34.0 * 30.0 / 67.0 - 15.0)).abs()
                < 1e-12
        );
        assert!(
            (innate_neuron(ContactKind::Repulsive, 66, 67, 30) - (66.0 * 30.0 / 67.0 - 15.0)).abs()
                < 1e-12
        );
    }

    #[test]
    fn repulsive_reflexes_turn_away_strongest_at_the_front() {
        // Front, just right of centre: a strong left turn; just left of centre: a strong right.
        let front_right = reflex(ContactKind::Repulsive, 33);
        let front_left = reflex(ContactKind::Repulsive, 34);
        assert!(front_right > 8.0, "{front_right}");
        assert!(front_left < -8.0, "{front_left}");
        // Side contacts turn away, weakly.
        let right = reflex(ContactKind::Repulsive, 10);
        let left = reflex(ContactKind::Repulsive, 56);
        assert!(right > 0.0 && right < front_right, "{right}");
        assert!(left < 0.0 && left > front_left, "{left}");
        // Never more than 15° without the random extra.
        for s in 0..67 {
            assert!(reflex(ContactKind::Repulsive, s).abs() <= 15.0);
        }
    }

    #[test]
    fn attractive_reflexes_turn_towards_strongest_at_the_side() {
        let right = reflex(ContactKind::Attractive, 3);
        let left = reflex(ContactKind::Attractive, 63);
        let front = reflex(ContactKind::Attractive, 33);
        assert!(right < -8.0, "{right}");
        assert!(left > 8.0, "{left}");
        assert!(front.abs() < 1.5, "{front}");
    }

    /// With an even number of sensors (66), sensor 33 is at s/m = 1/2 exactly, which is not
    /// the right half (s/m < 1/2): the reflex's side is the left half's, as v's rule is
    /// (v = 33·30/66 − 30/2 = 15 − 15 = 0, a turn to the right).
    #[test]
    fn the_middle_sensor_of_an_even_count_is_on_the_left() {
        assert_eq!(innate_neuron(ContactKind::Repulsive, 33, 66, 30), 0.0);
        assert_eq!(reflex_side(ContactKind::Repulsive, 33, 66), -1.0);
        assert_eq!(reflex_side(ContactKind::Attractive, 33, 66), 1.0);
        assert_eq!(reflex_side(ContactKind::Repulsive, 32, 66), 1.0);
    }

    #[test]
    fn the_random_extra_goes_the_reflexes_way() {
        assert_eq!(reflex_side(ContactKind::Repulsive, 10, 67), 1.0);
        assert_eq!(reflex_side(ContactKind::Repulsive, 40, 67), -1.0);
        assert_eq!(reflex_side(ContactKind::Attractive, 10, 67), -1.0);
        assert_eq!(reflex_side(ContactKind::Attractive, 40, 67), 1.0);
        assert_eq!(reflex_with_extra(10.0, 1.0, 0.5, 50.0), 35.0);
        assert_eq!(reflex_with_extra(-10.0, -1.0, 0.999, 50.0), -10.0 - 49.95);
    }
}
