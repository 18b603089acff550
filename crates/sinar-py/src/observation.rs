//! A robot's frame as one flat vector, the observation of the Gymnasium and PettingZoo
//! environments: the distance readings, the colour readings, then the contact sensors (ch. 3.2:
//! as many of each as there are rays).

use sensorimotor::{Contact, ContactKind, SensorFrame};

/// Readings per ray in an observation: distance, colour, contact.
pub const CHANNELS: usize = 3;

/// What contact sensor `sensor` reads: +1 for a target's touch, −1 for a collision, 0 for none.
/// A contact behind the robot reaches no sensor (ch. 3.2: they cover −90°..+90°).
pub fn contact_reading(contact: Option<Contact>, sensor: usize) -> f32 {
    match contact {
        Some(Contact {
            kind,
            sensor: Some(s),
        }) if s == sensor => match kind {
            ContactKind::Attractive => 1.0,
            ContactKind::Repulsive => -1.0,
        },
        _ => 0.0,
    }
}

/// Writes `frame` into `out` (`CHANNELS` × rays long): distances, colours, contacts.
pub fn write_observation(frame: &SensorFrame, out: &mut [f32]) {
    let rays = frame.sensor_count();
    debug_assert_eq!(out.len(), CHANNELS * rays);
    let (distances, rest) = out.split_at_mut(rays);
    let (colours, contacts) = rest.split_at_mut(rays);
    for (o, v) in distances.iter_mut().zip(&frame.distances) {
        *o = *v as f32;
    }
    for (o, v) in colours.iter_mut().zip(&frame.colours) {
        *o = *v as f32;
    }
    contacts.fill(0.0);
    if let Some(Contact {
        sensor: Some(s), ..
    }) = frame.contact
    {
        contacts[s] = contact_reading(frame.contact, s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channels_follow_one_another_and_contacts_are_signed() {
        let mut frame = SensorFrame::empty(4);
        frame.distances = vec![0.1, 0.2, 0.3, 0.4];
        frame.colours[2] = 0.5;
        frame.contact = Some(Contact {
            kind: ContactKind::Repulsive,
            sensor: Some(3),
        });
        let mut out = [9.0f32; 12];
        write_observation(&frame, &mut out);
        assert_eq!(&out[..4], &[0.1, 0.2, 0.3, 0.4]);
        assert_eq!(&out[4..8], &[0.0, 0.0, 0.5, 0.0]);
        assert_eq!(&out[8..], &[0.0, 0.0, 0.0, -1.0]);
        frame.contact = Some(Contact {
            kind: ContactKind::Attractive,
            sensor: None,
        });
        write_observation(&frame, &mut out);
        assert_eq!(&out[8..], &[0.0; 4], "a contact behind reaches no sensor");
    }
}
