//! From the raw file to the model: every check of meaning (shapes, ranges, overlaps), each
//! failure reported at the span of the field at fault.

use super::bounds::{
    MAX_ANGLE_DEG, MAX_COORDINATE, MAX_NOISE_SIGMA, MAX_OBJECT_SIZE, MAX_RANGE, MAX_ROOM_SIDE,
    MAX_TURN_DEG, MAX_VERTICES, MIN_OBJECT_SIZE, MIN_ROOM_SIDE, ROBOT_RADIUS, shown, within,
};
use super::error::{EnvironmentError, Source};
use super::model::{
    Environment, ObjectClass, ObjectDef, RobotParams, ShapeDef, StartPose, TargetRemoval,
    WALL_NAMES, disc_inside_room, wall_shapes,
};
use super::raw::{RawFile, RawObject, RawRobot};
use crate::geometry::{Vec2, polygon_double_area, polygon_self_intersection};
use crate::math;
use crate::palette::{Colour, PALETTE};
use crate::shapes::{CONTACT_EPS, Shape};
use sinar_proto::Readings;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// What validation does with a problem of placement (a robot outside the room or inside an
/// object, a moving object that starts touching something, start poses missing or sharing a
/// name): refuse the file, or note the problem and go on, for an editor that opens such a file
/// so that it can be fixed there.
pub(super) enum Placement {
    Refuse,
    Collect(Vec<EnvironmentError>),
}

impl Placement {
    fn report(&mut self, problem: EnvironmentError) -> Result<(), EnvironmentError> {
        match self {
            Placement::Refuse => Err(problem),
            Placement::Collect(problems) => {
                problems.push(problem);
                Ok(())
            }
        }
    }
}

pub(super) fn validate(
    source: &Source,
    raw: RawFile,
    readings: Readings,
    placement: &mut Placement,
) -> Result<Environment, EnvironmentError> {
    let size = pair(
        source,
        &raw.size,
        "size",
        (MIN_ROOM_SIDE, MAX_ROOM_SIDE),
        &format!(
            "width and height must lie in [{MIN_ROOM_SIDE}, {MAX_ROOM_SIDE}] world units (the pictures draw 3 pixels per unit, at most 16384 pixels a side)"
        ),
    )?;

    let robot = robot_params(source, raw.robot, readings)?;

    let mut objects = Vec::with_capacity(raw.object.len());
    for (i, obj) in raw.object.iter().enumerate() {
        objects.push(object_def(source, i, obj)?);
    }
    let shapes: Vec<Shape> = objects.iter().map(|o| o.shape.to_shape()).collect();
    let has_walls = raw.walls.unwrap_or(true);
    let walls = if has_walls {
        wall_shapes(size).to_vec()
    } else {
        Vec::new()
    };

    // A moving object that starts overlapping something would never move: reject it.
    'moving: for (i, obj) in objects.iter().enumerate() {
        if obj.motion.is_none() {
            continue;
        }
        let span = raw.object[i]
            .get_ref()
            .motion
            .as_ref()
            .map_or(raw.object[i].span(), |m| m.span());
        for (j, other) in shapes.iter().enumerate() {
            if j != i && shapes[i].gap(other) < CONTACT_EPS {
                placement.report(source.err(
                    span.clone(),
                    format!("object[{i}].motion"),
                    format!("a moving object must start clear of every other object, but it touches object[{j}]"),
                ))?;
                continue 'moving;
            }
        }
        for (w, wall) in walls.iter().enumerate() {
            if shapes[i].gap(wall) < CONTACT_EPS {
                placement.report(source.err(
                    span.clone(),
                    format!("object[{i}].motion"),
                    format!(
                        "a moving object must start clear of the walls, but it touches the {} wall",
                        WALL_NAMES[w]
                    ),
                ))?;
                continue 'moving;
            }
        }
    }

    if raw.start.is_empty() {
        placement.report(source.err(
            0..0,
            "start",
            "the file needs at least one [[start]] pose",
        ))?;
    }
    let mut starts: Vec<StartPose> = Vec::with_capacity(raw.start.len());
    for (i, s) in raw.start.iter().enumerate() {
        let r = s.get_ref();
        let name = r.name.get_ref().clone();
        if starts.iter().any(|p| p.name == name) {
            placement.report(source.err(
                r.name.span(),
                format!("start[{i}].name"),
                format!("a start pose called {name:?} already exists"),
            ))?;
        }
        let (x, y) = (*r.x.get_ref(), *r.y.get_ref());
        if !(within(x, -MAX_COORDINATE, MAX_COORDINATE)
            && within(y, -MAX_COORDINATE, MAX_COORDINATE)
            && within(r.heading_deg, -MAX_ANGLE_DEG, MAX_ANGLE_DEG))
        {
            return Err(source.err(
                r.x.span(),
                format!("start[{i}]"),
                format!(
                    "x, y and heading_deg must be finite numbers, x and y within ±{MAX_COORDINATE} and heading_deg within ±{MAX_ANGLE_DEG}"
                ),
            ));
        }
        let c = Vec2::new(x, y);
        let rr = robot.radius;
        if !disc_inside_room(size, c, rr) {
            placement.report(source.err(
                r.x.span(),
                format!("start[{i}]"),
                format!("start pose {name:?} at ({x}, {y}) puts the robot (radius {rr}) outside the {}×{} room", size[0], size[1]),
            ))?;
        } else if let Some(j) = shapes.iter().position(|s| s.disc_gap(c, rr) < CONTACT_EPS) {
            placement.report(source.err(
                r.x.span(),
                format!("start[{i}]"),
                format!("start pose {name:?} at ({x}, {y}) puts the robot (radius {rr}) inside or against object[{j}]"),
            ))?;
        }
        starts.push(StartPose {
            name,
            x,
            y,
            heading_deg: r.heading_deg,
        });
    }

    Ok(Environment {
        source_name: source.name.to_string(),
        name: raw.name.unwrap_or_else(|| {
            Path::new(source.name).file_stem().map_or_else(
                || "unnamed".to_string(),
                |s| s.to_string_lossy().into_owned(),
            )
        }),
        description: raw.description.unwrap_or_default(),
        size,
        walls: has_walls,
        target_removal: raw
            .target_removal
            .unwrap_or(TargetRemoval::for_readings(readings)),
        robot,
        starts,
        objects,
    })
}

/// Two numbers `[x, y]`, each in [`lo`, `hi`]; `what` says what they must be otherwise.
fn pair(
    source: &Source,
    v: &Spanned<Vec<f64>>,
    field: &str,
    (lo, hi): (f64, f64),
    what: &str,
) -> Result<[f64; 2], EnvironmentError> {
    match v.get_ref().as_slice() {
        &[a, b] if within(a, lo, hi) && within(b, lo, hi) => Ok([a, b]),
        &[a, b] => {
            let bad = if within(a, lo, hi) { b } else { a };
            Err(source.err(
                v.span(),
                field,
                format!("{} is not allowed: {what}", shown(bad)),
            ))
        }
        other => Err(source.err(
            v.span(),
            field,
            format!("expected two numbers [x, y], found {}", other.len()),
        )),
    }
}

fn robot_params(
    source: &Source,
    raw: Option<RawRobot>,
    readings: Readings,
) -> Result<RobotParams, EnvironmentError> {
    let mut p = RobotParams::for_readings(readings);
    let Some(raw) = raw else { return Ok(p) };
    let get = |v: &Option<Spanned<f64>>,
               field: &str,
               ok: &dyn Fn(f64) -> bool,
               why: &str,
               default: f64| {
        match v {
            None => Ok(default),
            Some(s) if s.get_ref().is_finite() && ok(*s.get_ref()) => Ok(*s.get_ref()),
            Some(s) => Err(source.err(
                s.span(),
                format!("robot.{field}"),
                format!("{} is not allowed: {why}", shown(*s.get_ref())),
            )),
        }
    };
    let (lo, hi) = ROBOT_RADIUS;
    p.radius = get(
        &raw.radius,
        "radius",
        &|x| (lo..=hi).contains(&x),
        &format!("the radius must lie in [{lo}, {hi}]"),
        p.radius,
    )?;
    p.max_speed = get(
        &raw.max_speed,
        "max_speed",
        &|x| x > 0.0,
        "must be positive",
        p.max_speed,
    )?;
    if p.max_speed >= p.radius {
        let span = raw
            .max_speed
            .as_ref()
            .or(raw.radius.as_ref())
            .map_or(0..0, |s| s.span());
        return Err(source.err(span, "robot.max_speed", format!(
            "max_speed {} must be below the radius {} (a faster robot could jump through thin obstacles)",
            p.max_speed, p.radius
        )));
    }
    let max = p.max_speed;
    p.speed = get(
        &raw.speed,
        "speed",
        &|x| (0.0..=max).contains(&x),
        "the speed must lie in [0, max_speed]",
        p.speed.min(max),
    )?;
    p.range = get(
        &raw.range,
        "range",
        &|x| x > 0.0 && x <= MAX_RANGE,
        &format!("the range must be positive and at most {MAX_RANGE}"),
        p.range,
    )?;
    p.noise_sigma = get(
        &raw.noise_sigma,
        "noise_sigma",
        &|x| (0.0..=MAX_NOISE_SIGMA).contains(&x),
        &format!("sigma must lie in [0, {MAX_NOISE_SIGMA}]"),
        p.noise_sigma,
    )?;
    p.fov_deg = get(
        &raw.fov_deg,
        "fov_deg",
        &|x| x > 0.0 && x <= 360.0,
        "the field of view must lie in (0, 360]",
        p.fov_deg,
    )?;
    if raw.max_turn_deg.is_some() {
        p.max_turn_deg = Some(get(
            &raw.max_turn_deg,
            "max_turn_deg",
            &|x| x > 0.0 && x <= MAX_TURN_DEG,
            &format!("must be positive and at most {MAX_TURN_DEG}"),
            0.0,
        )?);
    }
    if let Some(r) = &raw.rays {
        let n = *r.get_ref();
        if !(1..=4096).contains(&n) {
            return Err(source.err(
                r.span(),
                "robot.rays",
                format!("{n} rays is not allowed: use 1 to 4096"),
            ));
        }
        p.rays = n as usize;
    }
    Ok(p)
}

fn object_def(
    source: &Source,
    i: usize,
    spanned: &Spanned<RawObject>,
) -> Result<ObjectDef, EnvironmentError> {
    let o = spanned.get_ref();
    let f = |name: &str| format!("object[{i}].{name}");
    let kind = o.shape.get_ref().as_str();
    let allowed: &[&str] = match kind {
        "polygon" => &["vertices"],
        "rectangle" => &["centre", "size", "rotation_deg"],
        "regular" => &["centre", "radius", "sides", "rotation_deg"],
        "disc" => &["centre", "radius"],
        other => {
            return Err(source.err(
                o.shape.span(),
                f("shape"),
                format!("unknown shape {other:?}: use \"polygon\", \"rectangle\", \"regular\" or \"disc\""),
            ));
        }
    };
    let present: [(&str, Option<Range<usize>>); 6] = [
        ("centre", o.centre.as_ref().map(|s| s.span())),
        ("size", o.size.as_ref().map(|s| s.span())),
        ("radius", o.radius.as_ref().map(|s| s.span())),
        ("sides", o.sides.as_ref().map(|s| s.span())),
        ("vertices", o.vertices.as_ref().map(|s| s.span())),
        ("rotation_deg", o.rotation_deg.as_ref().map(|s| s.span())),
    ];
    for (name, span) in &present {
        if let Some(span) = span
            && !allowed.contains(name)
        {
            return Err(source.err(
                span.clone(),
                f(name),
                format!(
                    "a {kind} does not take `{name}` (it takes {})",
                    allowed.join(", ")
                ),
            ));
        }
    }
    let need = |name: &str, has: bool| {
        if has {
            Ok(())
        } else {
            Err(source.err(spanned.span(), f(name), format!("a {kind} needs `{name}`")))
        }
    };
    let centre = || -> Result<[f64; 2], EnvironmentError> {
        need("centre", o.centre.is_some())?;
        pair(
            source,
            o.centre.as_ref().expect("checked"),
            &f("centre"),
            (-MAX_COORDINATE, MAX_COORDINATE),
            &format!("coordinates must be finite and within ±{MAX_COORDINATE}"),
        )
    };
    let radius = || -> Result<f64, EnvironmentError> {
        need("radius", o.radius.is_some())?;
        let r = o.radius.as_ref().expect("checked");
        let v = *r.get_ref();
        if within(v, MIN_OBJECT_SIZE, MAX_OBJECT_SIZE) {
            Ok(v)
        } else {
            Err(source.err(
                r.span(),
                f("radius"),
                format!(
                    "radius {} is not allowed: it must lie in [{MIN_OBJECT_SIZE}, {MAX_OBJECT_SIZE}]",
                    shown(v)
                ),
            ))
        }
    };
    let rotation = || -> Result<f64, EnvironmentError> {
        match &o.rotation_deg {
            Some(r) if !within(*r.get_ref(), -MAX_ANGLE_DEG, MAX_ANGLE_DEG) => Err(source.err(
                r.span(),
                f("rotation_deg"),
                format!(
                    "{} is not allowed: it must be a finite number within ±{MAX_ANGLE_DEG}",
                    shown(*r.get_ref())
                ),
            )),
            Some(r) => Ok(*r.get_ref()),
            None => Ok(0.0),
        }
    };
    let shape = match kind {
        "polygon" => {
            need("vertices", o.vertices.is_some())?;
            let sv = o.vertices.as_ref().expect("checked");
            if sv.get_ref().len() > MAX_VERTICES {
                return Err(source.err(
                    sv.span(),
                    f("vertices"),
                    format!(
                        "{} vertices is not allowed: a polygon has at most {MAX_VERTICES}",
                        sv.get_ref().len()
                    ),
                ));
            }
            let mut vertices = Vec::with_capacity(sv.get_ref().len());
            let ok = |v: f64| within(v, -MAX_COORDINATE, MAX_COORDINATE);
            for (k, p) in sv.get_ref().iter().enumerate() {
                match p.as_slice() {
                    &[x, y] if ok(x) && ok(y) => vertices.push([x, y]),
                    _ => {
                        return Err(source.err(
                            sv.span(),
                            f("vertices"),
                            format!(
                                "vertex {k} must be two finite numbers [x, y] within ±{MAX_COORDINATE}"
                            ),
                        ));
                    }
                }
            }
            if vertices.len() < 3 {
                return Err(source.err(
                    sv.span(),
                    f("vertices"),
                    format!(
                        "a polygon needs at least 3 vertices, found {}",
                        vertices.len()
                    ),
                ));
            }
            let pts: Vec<Vec2> = vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
            if let Some((a, b)) = polygon_self_intersection(&pts) {
                return Err(source.err(sv.span(), f("vertices"), format!(
                    "the polygon is self-intersecting: edge {a} (vertex {a} to {}) meets edge {b} (vertex {b} to {})",
                    (a + 1) % pts.len(),
                    (b + 1) % pts.len()
                )));
            }
            if polygon_double_area(&pts).abs() < 1e-12 {
                return Err(source.err(sv.span(), f("vertices"), "the polygon has no area"));
            }
            ShapeDef::Polygon { vertices }
        }
        "rectangle" => {
            let c = centre()?;
            need("size", o.size.is_some())?;
            let s = o.size.as_ref().expect("checked");
            let size = pair(
                source,
                s,
                &f("size"),
                (MIN_OBJECT_SIZE, MAX_OBJECT_SIZE),
                &format!("width and height must lie in [{MIN_OBJECT_SIZE}, {MAX_OBJECT_SIZE}]"),
            )?;
            ShapeDef::Rectangle {
                centre: c,
                size,
                rotation_deg: rotation()?,
            }
        }
        "regular" => {
            let c = centre()?;
            let r = radius()?;
            need("sides", o.sides.is_some())?;
            let s = o.sides.as_ref().expect("checked");
            if !(3..=1000).contains(s.get_ref()) {
                return Err(source.err(
                    s.span(),
                    f("sides"),
                    format!("{} sides is not allowed: use 3 to 1000", s.get_ref()),
                ));
            }
            ShapeDef::Regular {
                centre: c,
                radius: r,
                sides: *s.get_ref() as usize,
                rotation_deg: rotation()?,
            }
        }
        _ => ShapeDef::Disc {
            centre: centre()?,
            radius: radius()?,
        },
    };

    let class = match &o.class {
        None => ObjectClass::Repulsive,
        Some(c) => match c.get_ref().as_str() {
            "repulsive" | "obstacle" => ObjectClass::Repulsive,
            "attractive" | "target" => ObjectClass::Attractive,
            other => {
                return Err(source.err(
                    c.span(),
                    f("class"),
                    format!("unknown class {other:?}: use \"repulsive\" or \"attractive\""),
                ));
            }
        },
    };
    let colour = match &o.colour {
        None => Colour::Named(match class {
            ObjectClass::Repulsive => "blue".into(),
            ObjectClass::Attractive => "yellow".into(),
        }),
        Some(c) => {
            if c.get_ref().hue().is_none() {
                let names: Vec<&str> = PALETTE.iter().map(|(n, _)| *n).collect();
                return Err(source.err(
                    c.span(),
                    f("colour"),
                    format!(
                        "{:?} is not a colour: give a hue in [0, 360) or one of {}",
                        c.get_ref(),
                        names.join(", ")
                    ),
                ));
            }
            c.get_ref().clone()
        }
    };
    let touches_to_capture = match &o.touches_to_capture {
        None => 1,
        Some(t) if class == ObjectClass::Repulsive => {
            return Err(source.err(
                t.span(),
                f("touches_to_capture"),
                "only attractive objects are captured",
            ));
        }
        Some(t) if (1..=1_000_000).contains(t.get_ref()) => *t.get_ref() as u32,
        Some(t) => {
            return Err(source.err(
                t.span(),
                f("touches_to_capture"),
                format!("{} is not allowed: it must be at least 1", t.get_ref()),
            ));
        }
    };
    let motion = match &o.motion {
        None => None,
        Some(m) => {
            let v = m.get_ref().velocity;
            if !(v[0].is_finite() && v[1].is_finite()) || math::hypot(v[0], v[1]) >= 3.0 {
                return Err(source.err(
                    m.span(),
                    f("motion.velocity"),
                    "the velocity must be finite and shorter than 3 units per iteration",
                ));
            }
            Some(*m.get_ref())
        }
    };
    Ok(ObjectDef {
        name: o.name.clone(),
        shape,
        class,
        colour,
        touches_to_capture,
        motion,
    })
}
