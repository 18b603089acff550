//! From the raw file to the model: every check of meaning (shapes, ranges, overlaps), each
//! failure reported at the span of the field at fault.

use super::bounds::{
    MAX_ANGLE_DEG, MAX_COORDINATE, MAX_NOISE_SIGMA, MAX_RANGE, MAX_ROOM_SIDE, MAX_TURN_DEG,
    MIN_ROOM_SIDE, ROBOT_RADIUS, shown, within,
};
use super::error::{EnvironmentError, Source};
use super::model::{
    Environment, ObjectDef, RobotParams, StartPose, TargetRemoval, WALL_NAMES, disc_inside_room,
    wall_shapes,
};
use super::object::{object_def, pair};
use super::raw::{RawFile, RawObject, RawRobot, RawStart};
use crate::geometry::Vec2;
use crate::shapes::{CONTACT_EPS, Shape};
use sensorimotor::Readings;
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
    let objects = raw
        .object
        .iter()
        .enumerate()
        .map(|(i, obj)| object_def(source, i, obj))
        .collect::<Result<Vec<_>, _>>()?;
    let has_walls = raw.walls.unwrap_or(true);
    let room = Room {
        size,
        shapes: objects.iter().map(|o| o.shape.to_shape()).collect(),
        walls: if has_walls {
            wall_shapes(size).to_vec()
        } else {
            Vec::new()
        },
    };
    check_moving_objects(source, &raw.object, &objects, &room, placement)?;
    let starts = start_poses(source, &raw.start, robot.radius, &room, placement)?;
    Ok(Environment {
        source_name: source.name.to_string(),
        name: raw.name.unwrap_or_else(|| file_stem(source.name)),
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

/// What the placements are checked against: the room's size, its objects' shapes (by index)
/// and its walls (none without walls).
struct Room {
    size: [f64; 2],
    shapes: Vec<Shape>,
    walls: Vec<Shape>,
}

/// The name of an environment whose file gives none.
fn file_stem(source: &str) -> String {
    Path::new(source).file_stem().map_or_else(
        || "unnamed".to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// A moving object that starts overlapping something would never move: each is reported, at
/// its first contact.
fn check_moving_objects(
    source: &Source,
    raw: &[Spanned<RawObject>],
    objects: &[ObjectDef],
    room: &Room,
    placement: &mut Placement,
) -> Result<(), EnvironmentError> {
    for (i, obj) in objects.iter().enumerate() {
        if obj.motion.is_none() {
            continue;
        }
        let span = raw[i]
            .get_ref()
            .motion
            .as_ref()
            .map_or(raw[i].span(), |m| m.span());
        if let Some(problem) = first_contact(i, room) {
            placement.report(source.err(span, format!("object[{i}].motion"), problem))?;
        }
    }
    Ok(())
}

/// What object `i` touches at the start, another object before the walls, if anything.
fn first_contact(i: usize, room: &Room) -> Option<String> {
    let shape = &room.shapes[i];
    if let Some(j) =
        (0..room.shapes.len()).find(|&j| j != i && shape.gap(&room.shapes[j]) < CONTACT_EPS)
    {
        return Some(format!(
            "a moving object must start clear of every other object, but it touches object[{j}]"
        ));
    }
    let w = room
        .walls
        .iter()
        .position(|wall| shape.gap(wall) < CONTACT_EPS)?;
    Some(format!(
        "a moving object must start clear of the walls, but it touches the {} wall",
        WALL_NAMES[w]
    ))
}

/// The start poses, at least one, each named once and standing clear in the room.
fn start_poses(
    source: &Source,
    raw: &[Spanned<RawStart>],
    radius: f64,
    room: &Room,
    placement: &mut Placement,
) -> Result<Vec<StartPose>, EnvironmentError> {
    if raw.is_empty() {
        placement.report(source.err(
            0..0,
            "start",
            "the file needs at least one [[start]] pose",
        ))?;
    }
    let mut starts: Vec<StartPose> = Vec::with_capacity(raw.len());
    for (i, s) in raw.iter().enumerate() {
        let r = s.get_ref();
        let name = r.name.get_ref().clone();
        if starts.iter().any(|p| p.name == name) {
            placement.report(source.err(
                r.name.span(),
                format!("start[{i}].name"),
                format!("a start pose called {name:?} already exists"),
            ))?;
        }
        let start = start_pose(source, i, r)?;
        if let Some(problem) = misplaced(&start, radius, room) {
            placement.report(source.err(r.x.span(), format!("start[{i}]"), problem))?;
        }
        starts.push(start);
    }
    Ok(starts)
}

/// Start pose `i` with its numbers in range (where it stands is checked apart, so that an
/// editor can open a file whose robot stands in the wrong place).
fn start_pose(source: &Source, i: usize, r: &RawStart) -> Result<StartPose, EnvironmentError> {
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
    Ok(StartPose {
        name: r.name.get_ref().clone(),
        x,
        y,
        heading_deg: r.heading_deg,
    })
}

/// Why a robot of `radius` cannot start at `start`: outside the room, or inside or against an
/// object (the first, by index).
fn misplaced(start: &StartPose, radius: f64, room: &Room) -> Option<String> {
    let (name, x, y, size) = (&start.name, start.x, start.y, room.size);
    let c = Vec2::new(x, y);
    if !disc_inside_room(size, c, radius) {
        return Some(format!(
            "start pose {name:?} at ({x}, {y}) puts the robot (radius {radius}) outside the {}×{} room",
            size[0], size[1]
        ));
    }
    let j = room
        .shapes
        .iter()
        .position(|s| s.disc_gap(c, radius) < CONTACT_EPS)?;
    Some(format!(
        "start pose {name:?} at ({x}, {y}) puts the robot (radius {radius}) inside or against object[{j}]"
    ))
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
