//! The largest and smallest sizes an environment may hold, from what the world and the pictures
//! can handle; validation refuses anything beyond them with the bound in the message.

/// The longest side of a room, world units. Pictures are drawn at 3 pixels per unit with a
/// 5-unit margin and may be at most 16,384 pixels a side (`sinar-render`), so a room of up to
/// 5,451 units can be drawn; the bound leaves room for that. The bundled rooms are at most 400.
pub const MAX_ROOM_SIDE: f64 = 5_000.0;
/// The shortest side of a room: below a unit no robot of the default radius fits, and the wall
/// geometry of a smaller room is all rounding.
pub const MIN_ROOM_SIDE: f64 = 1.0;
/// The largest coordinate (object centres and vertices, start poses), in absolute value: twice
/// the largest room, so that every computation on positions stays far from overflow and keeps
/// about 10 significant digits below a unit.
pub const MAX_COORDINATE: f64 = 2.0 * MAX_ROOM_SIDE;
/// The smallest size of an object (a radius, a rectangle's side): smaller ones are below the
/// contact tolerance of the geometry in effect.
pub const MIN_OBJECT_SIZE: f64 = 1e-3;
/// The largest size of an object (a radius, a rectangle's side).
pub const MAX_OBJECT_SIZE: f64 = 2.0 * MAX_ROOM_SIDE;
/// The range of a robot's radius.
pub const ROBOT_RADIUS: (f64, f64) = (0.01, 100.0);
/// The largest sensor range: the diagonal of the largest room is about 7,071.
pub const MAX_RANGE: f64 = 2.0 * MAX_ROOM_SIDE;
/// The largest noise sigma: readings lie in [0, 1], so noise beyond this leaves nothing of them.
pub const MAX_NOISE_SIGMA: f64 = 10.0;
/// The largest angle (rotations, headings), degrees, in absolute value: ten turns.
pub const MAX_ANGLE_DEG: f64 = 3_600.0;
/// The largest turn per iteration, degrees.
pub const MAX_TURN_DEG: f64 = 360.0;
/// The most vertices of a polygon.
pub const MAX_VERTICES: usize = 10_000;

/// Whether `v` is finite and lies in [`lo`, `hi`].
pub(super) fn within(v: f64, lo: f64, hi: f64) -> bool {
    v.is_finite() && (lo..=hi).contains(&v)
}

/// A number as a message shows it: plainly, or in scientific notation when it is very large or
/// very small (`1e308`, not 309 digits).
pub(super) fn shown(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
