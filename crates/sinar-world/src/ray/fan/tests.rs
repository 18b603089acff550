use super::*;
use crate::pose::Pose;
use crate::ray::primitives::ray_circle;
use crate::test_rng::Xs;

/// A fan of `rays` rays evenly over a field of view of `fov` degrees, centred ahead.
fn even_fan(fov: f64, rays: usize) -> RayFan {
    let angles: Vec<f64> = (0..rays)
        .map(|k| -fov / 2.0 + fov * k as f64 / (rays - 1) as f64)
        .collect();
    let rel = angles
        .iter()
        .map(|a: &f64| Vec2::new(a.to_radians().cos(), a.to_radians().sin()))
        .collect();
    RayFan::new(&angles, rel)
}

/// A viewpoint of reach 53 with a random heading, within `spread` of the world's origin.
fn random_viewpoint(rng: &mut Xs, spread: f64) -> Viewpoint {
    let heading = rng.range(-180.0, 180.0f64).to_radians();
    Viewpoint {
        origin: Vec2::new(rng.range(-spread, spread), rng.range(-spread, spread)),
        sin: heading.sin(),
        cos: heading.cos(),
        max_t: 53.0,
        ignore: None,
    }
}

/// The robots' arcs computed together give each robot the ranges [`RayFan::disc_ranges`]
/// gives it alone, or send it to `disc_ranges` exactly when that takes another way (the
/// origin near or inside the disc, or the disc across straight behind).
#[test]
fn robot_arcs_give_the_ranges_of_each_disc() {
    let mut rng = Xs(0x2545_F491_4F6C_DD1D);
    let fan = even_fan(180.0, 67);
    let mut arcs = RobotArcs::default();
    let (mut specials, mut plain) = (0, 0);
    for _ in 0..400 {
        // Robots around the origin, some touching it, some behind, of various radii.
        let robots: Vec<RobotState> = (0..37)
            .map(|_| RobotState {
                pose: Pose::new(rng.range(-60.0, 60.0), rng.range(-60.0, 60.0), 0.0),
                speed: 0.0,
                radius: 0.05 * 200f64.powf(rng.next_f64()),
            })
            .collect();
        let from = random_viewpoint(&mut rng, 3.0);
        let columns = RobotColumns::new(&robots, from.max_t);
        // Every robot (odd counts too, for the loop's remainder), not only the visible.
        let visible: Vec<usize> = (0..robots.len()).collect();
        fan.robot_arcs(&columns, &visible, &from, &mut arcs);
        for (i, &j) in visible.iter().enumerate() {
            let r = &robots[j];
            let p = r.pose.position() - from.origin;
            assert_eq!((arcs.x[i], arcs.y[i]), (p.x, p.y));
            let d_sq = p.length_sq();
            let (lo, hi) = disc_pseudo_angles(from.in_robot_frame(p), d_sq, r.radius);
            let other_way = d_sq <= 2.25 * r.radius * r.radius || !(lo > -2.0 && hi < 2.0);
            assert_eq!(arcs.special[i] != 0, other_way, "robot {j} at {p:?}");
            if other_way {
                specials += 1;
                continue;
            }
            plain += 1;
            assert_eq!(
                (arcs.lo[i].to_bits(), arcs.hi[i].to_bits()),
                (lo.to_bits(), hi.to_bits())
            );
            assert_eq!(
                [fan.rays_within(arcs.lo[i], arcs.hi[i]), 0..0],
                fan.disc_ranges(&from, p, r.radius)
            );
        }
    }
    assert!(
        specials > 100 && plain > 5000,
        "{specials} special, {plain} plain"
    );
}

/// Every ray that [`ray_circle`] says meets a disc lies in the disc's ranges, for fans of
/// closely spaced rays (so that rays graze the discs' edges) seen from every side, near
/// and far discs, and discs around the directions where the pseudo-angle's rate is lowest.
#[test]
fn disc_ranges_hold_every_ray_that_meets_the_disc() {
    let mut rng = Xs(0x9E37_79B9_7F4A_7C15);
    for (fov, rays) in [(180.0, 67), (180.0, 2001), (358.0, 3001), (40.0, 801)] {
        let fan = even_fan(fov, rays);
        assert!(fan.usable);
        for _ in 0..3000 {
            let from = random_viewpoint(&mut rng, 5.0);
            // Log-uniform: small far discs leave the bound the least slack.
            let radius = 0.01 * 600f64.powf(rng.next_f64());
            let distance = rng.range(0.0, 62.0);
            let bearing = rng.range(-180.0, 180.0f64).to_radians();
            let p = Vec2::new(bearing.cos(), bearing.sin()) * distance;
            if fan.disc_missed(&from, p, radius) {
                continue;
            }
            let ranges = fan.disc_ranges(&from, p, radius);
            let pr = from.in_robot_frame(p);
            let d_sq = p.length_sq();
            let around = d_sq <= 2.25 * radius * radius;
            let (lo, hi) = disc_pseudo_angles(pr, d_sq, radius);
            let centre = from.origin + p;
            for k in 0..rays {
                let dir = fan.direction(k, from.sin, from.cos);
                if ray_circle(from.origin, dir, centre, radius).is_some() {
                    assert!(
                        ranges.iter().any(|r| r.contains(&k)),
                        "ray {k} of {rays} meets the disc at {p:?} (radius {radius}), \
                         outside {ranges:?}"
                    );
                    // The bounds themselves, before the table rounds them out.
                    // (Or a turn of 4 away: bounds may pass ±2, where it wraps.)
                    let v = pseudo_angle(fan.rel[k]);
                    assert!(
                        around || [v - 4.0, v, v + 4.0].iter().any(|u| (lo..=hi).contains(u)),
                        "ray {k} at pseudo-angle {v} outside [{lo}, {hi}]"
                    );
                }
            }
        }
    }
}

/// An edge ahead gets the rays of its own arc, rounded out to the table's bins, and no more (a
/// wider range would change no hit, but every ray in it costs an exact test).
#[test]
fn an_edge_ahead_gets_only_the_rays_of_its_arc() {
    let fan = even_fan(180.0, 67);
    // Ray k looks at −90° + k·180°/66 (2.727° apart), ray 33 straight ahead. The edge from
    // (10, −1) to (10, 1) spans the pseudo-angles ∓1/11 = ∓0.0909 (y / (|x| + |y|)). Rays 31
    // and 35 (∓5.45°) lie at ∓0.0872, inside it; rays 30 and 36 (∓8.18°) at ∓0.1257, outside.
    // Widened by the slack and rounded out to bins of 4/1024, the arc runs from −0.09375 (the
    // bottom of bin 488, as (2 − 0.0909)·256 = 488.7) to 0.09375 (the top of bin 535): still
    // rays 31 to 35.
    let (a, b) = (Vec2::new(10.0, -1.0), Vec2::new(10.0, 1.0));
    assert_eq!(fan.rays_between(a, b), [31..36, 0..0]);
    // Seen the other way round (clockwise), the same arc.
    assert_eq!(fan.rays_between(b, a), [31..36, 0..0]);
    // A disc's rays from the same bounds.
    assert_eq!(fan.rays_within(-1.0 / 11.0, 1.0 / 11.0), 31..36);
}

/// A disc's tangent segment: through the centre, perpendicular to the line of sight, half as
/// long as D·tan(asin(r/D)) = r·D/√(D² − r²), widened by 10⁻⁶ of itself and 10⁻⁹. A disc of
/// radius 3 at (10, 0): 3·10/√91 = 3.1448545 either side, from (10, −3.14486) to (10, 3.14486).
#[test]
fn a_discs_tangent_segment_subtends_the_disc() {
    let (a, b) = super::discs::tangent_segment(Vec2::new(10.0, 0.0), 100.0, 3.0);
    let half = 30.0 / 91f64.sqrt();
    assert!((half - 3.1448545).abs() < 1e-7);
    for (end, y) in [(a, -half), (b, half)] {
        assert!((end.x - 10.0).abs() < 1e-12, "{end:?}");
        assert!(
            (end.y - y).abs() < 1e-5 && end.y.abs() > half.abs(),
            "{end:?}"
        );
    }
}

/// The point (1, y) ahead whose pseudo-angle y / (1 + |y|) is `v` (|v| < 1): y = v / (1 − |v|).
fn ahead_at(v: f64) -> Vec2 {
    let p = Vec2::new(1.0, v / (1.0 - v.abs()));
    assert!((pseudo_angle(p) - v).abs() < 1e-15);
    p
}

/// The slack reaches across a bin's boundary, below an arc and above it: an edge whose lower
/// end lies 10⁻⁷ above the top of ray 31's bin (bin 489, as ray 31, at −5.45°, has the
/// pseudo-angle −0.08717 and (2 − 0.08717)·256 = 489.7; the bin ends at −2 + 490/256 =
/// −0.0859375) starts its range with ray 31: the bottom of the arc, less twice the slack of
/// 10⁻⁷, falls in bin 489. (Grown by the slack instead, it would fall in bin 490, and the
/// range would start at ray 32.)
#[test]
fn the_slack_widens_an_arc_across_a_bins_boundary() {
    let fan = even_fan(180.0, 67);
    let lo = -2.0 + 490.0 / 256.0 + 1e-7;
    let a = ahead_at(lo);
    let b = Vec2::new(10.0, 1.0);
    assert_eq!(fan.rays_between(a, b), [31..36, 0..0]);
    // A disc's bounds, the same way.
    assert_eq!(fan.rays_within(lo, 1.0 / 11.0), 31..36);
    // And above the upper end: 10⁻⁷ below the bottom of ray 35's bin (+0.08717, bin 534,
    // which begins at −2 + 534/256 = 0.0859375), the top of the arc plus twice the slack falls
    // in bin 534, whose last ray is 35.
    let hi = -2.0 + 534.0 / 256.0 - 1e-7;
    assert_eq!(
        fan.rays_between(Vec2::new(10.0, -1.0), ahead_at(hi)),
        [31..36, 0..0]
    );
    assert_eq!(fan.rays_within(-1.0 / 11.0, hi), 31..36);
}

/// An edge with an end straight behind, at the top of the pseudo-angles (2), gets every ray up
/// to the last: the top of the arc falls in the table's last bin, not one past it.
#[test]
fn an_edge_from_straight_behind_gets_the_rays_up_to_the_last() {
    let fan = even_fan(180.0, 67);
    // Clockwise from (−1, 0), straight behind (2), to (1, 5), at 5/6 = 0.8333 (78.7°). The
    // bottom falls in bin 725 ((2 + 0.8333)·256 = 725.3), which starts at 0.83203: ray 61
    // (76.4°, at 0.8048) lies below it, ray 62 (79.1°, at 0.8384) above. The top, 2 plus the
    // slack, would be bin 1024 ((2 + 2)·256): the last bin, 1023, ends at 2 and holds every ray.
    let (a, b) = (Vec2::new(-1.0, 0.0), Vec2::new(1.0, 5.0));
    assert_eq!(fan.rays_between(a, b), [62..67, 0..0]);
}

/// A disc's bounds around the direction where the pseudo-angle changes slowest (45°, half a
/// unit per radian) are its half-angle shrunk by that rate, not grown: they hold the disc's
/// tangent directions with little to spare.
#[test]
fn a_disc_at_45_degrees_gets_bounds_just_outside_its_tangents() {
    // Radius 1, centre 10 away at 45° (pseudo-angle 0.5): tan α = 1/√99 = 0.10050 and
    // |sin 2θ| = 1, so the half-width is 0.10050 / (1 + 1 − 2·0.10050) = 0.05587: the bounds
    // are 0.44413 and 0.55587. The tangent directions, 45° ∓ asin(1/10) = 39.26° and 50.74°,
    // lie at 0.44975 and 0.55025 (tan θ / (1 + tan θ)), 0.0056 inside either bound.
    let p = Vec2::new(1.0, 1.0) * (10.0 / 2f64.sqrt());
    let (lo, hi) = disc_pseudo_angles(p, 100.0, 1.0);
    assert!(
        (lo - 0.44413).abs() < 1e-5 && (hi - 0.55587).abs() < 1e-5,
        "[{lo}, {hi}]"
    );
}
