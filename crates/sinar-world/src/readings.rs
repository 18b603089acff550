//! A sensor's reading of what its ray met (ch. 3.2): the normalised distance, and which
//! contact sensor a touch at a bearing fires.

/// Distance reading of a ray whose true hit is at `hit` (from the centre) plus `noise`:
/// clamp((hit + noise − radius)/range, 0, 1).
pub fn distance_reading(hit: f64, noise: f64, radius: f64, range: f64) -> f64 {
    ((hit + noise - radius) / range).clamp(0.0, 1.0)
}

/// The contact sensor nearest a bearing (degrees from the heading), or `None` when the bearing
/// lies outside the field of view (a rear contact).
pub fn sensor_for_bearing(bearing_deg: f64, rays: usize, fov_deg: f64) -> Option<usize> {
    let half = fov_deg / 2.0;
    if bearing_deg.abs() > half + 1e-12 {
        return None;
    }
    if rays <= 1 {
        return Some(0);
    }
    let step = fov_deg / (rays - 1) as f64;
    Some((((bearing_deg + half) / step).round().max(0.0) as usize).min(rays - 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bearings_map_to_the_nearest_sensor() {
        assert_eq!(sensor_for_bearing(-90.0, 67, 180.0), Some(0));
        assert_eq!(sensor_for_bearing(0.0, 67, 180.0), Some(33));
        assert_eq!(sensor_for_bearing(90.0, 67, 180.0), Some(66));
        assert_eq!(sensor_for_bearing(1.0, 67, 180.0), Some(33));
        assert_eq!(sensor_for_bearing(2.0, 67, 180.0), Some(34));
        assert_eq!(sensor_for_bearing(90.5, 67, 180.0), None);
        assert_eq!(sensor_for_bearing(-135.0, 67, 180.0), None);
    }

    #[test]
    fn the_edge_of_the_field_of_view_is_inclusive_and_one_ray_is_sensor_0() {
        // The tolerance is part of the field: half + 1e-12 = 90 + 1e-12 is not beyond it, so
        // a touch there is sensor (90 + 1e-12 + 90)/(180/66) = 66.0000…, rounded 66.
        assert_eq!(sensor_for_bearing(90.0 + 1e-12, 67, 180.0), Some(66));
        assert_eq!(sensor_for_bearing(-(90.0 + 1e-12), 67, 180.0), Some(0));
        // One ray: every bearing inside the field (|b| ≤ 30/2 = 15) is sensor 0, none outside.
        assert_eq!(sensor_for_bearing(10.0, 1, 30.0), Some(0));
        assert_eq!(sensor_for_bearing(-15.0, 1, 30.0), Some(0));
        assert_eq!(sensor_for_bearing(20.0, 1, 30.0), None);
    }

    #[test]
    fn readings_clamp() {
        assert_eq!(distance_reading(53.0, 0.0, 3.0, 50.0), 1.0);
        assert_eq!(distance_reading(28.0, 0.0, 3.0, 50.0), 0.5);
        assert_eq!(distance_reading(3.5, -5.0, 3.0, 50.0), 0.0);
        assert_eq!(distance_reading(52.0, 5.0, 3.0, 50.0), 1.0);
    }
}
