//! One `[[object]]` table to its definition: its shape (the kind named once, then the fields
//! that kind takes), class, colour, capture count and motion, each failure reported at the span
//! of the field at fault.

use super::bounds::{
    MAX_ANGLE_DEG, MAX_COORDINATE, MAX_OBJECT_SIZE, MAX_VERTICES, MIN_OBJECT_SIZE, shown, within,
};
use super::error::{EnvironmentError, Source};
use super::model::{Motion, ObjectClass, ObjectDef, ShapeDef};
use super::raw::RawObject;
use crate::geometry::{Vec2, polygon_double_area, polygon_self_intersection};
use crate::math;
use crate::palette::{Colour, PALETTE};
use std::ops::Range;
use toml::Spanned;

/// The kinds of shape an object may have: its `shape` field, parsed once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ShapeKind {
    Polygon,
    Rectangle,
    Regular,
    Disc,
}

impl ShapeKind {
    /// Every kind, in the order an unknown one's error lists them.
    const ALL: [ShapeKind; 4] = [
        ShapeKind::Polygon,
        ShapeKind::Rectangle,
        ShapeKind::Regular,
        ShapeKind::Disc,
    ];

    fn name(self) -> &'static str {
        match self {
            ShapeKind::Polygon => "polygon",
            ShapeKind::Rectangle => "rectangle",
            ShapeKind::Regular => "regular",
            ShapeKind::Disc => "disc",
        }
    }

    /// The fields a shape of this kind takes (any other shape field is an error).
    fn fields(self) -> &'static [&'static str] {
        match self {
            ShapeKind::Polygon => &["vertices"],
            ShapeKind::Rectangle => &["centre", "size", "rotation_deg"],
            ShapeKind::Regular => &["centre", "radius", "sides", "rotation_deg"],
            ShapeKind::Disc => &["centre", "radius"],
        }
    }

    /// The kind `name` names, or why it is none (the message lists the kinds).
    fn parse(name: &str) -> Result<ShapeKind, String> {
        if let Some(kind) = Self::ALL.into_iter().find(|k| k.name() == name) {
            return Ok(kind);
        }
        let quoted: Vec<String> = Self::ALL
            .iter()
            .map(|k| format!("{:?}", k.name()))
            .collect();
        let (last, rest) = quoted.split_last().expect("there are kinds");
        Err(format!(
            "unknown shape {name:?}: use {} or {last}",
            rest.join(", ")
        ))
    }
}

/// Two numbers `[x, y]`, each in [`lo`, `hi`]; `what` says what they must be otherwise.
pub(super) fn pair(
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

/// Object `i` of the file, checked.
pub(super) fn object_def(
    source: &Source,
    i: usize,
    spanned: &Spanned<RawObject>,
) -> Result<ObjectDef, EnvironmentError> {
    let o = spanned.get_ref();
    let kind = ShapeKind::parse(o.shape.get_ref())
        .map_err(|message| source.err(o.shape.span(), format!("object[{i}].shape"), message))?;
    let table = Table {
        source,
        i,
        spanned,
        kind,
    };
    table.refuse_foreign_fields()?;
    let shape = table.shape()?;
    let class = table.class()?;
    Ok(ObjectDef {
        name: o.name.clone(),
        shape,
        class,
        colour: table.colour(class)?,
        touches_to_capture: table.touches_to_capture(class)?,
        motion: table.motion()?,
    })
}

/// An object's table with what its errors name: the file, the object's index and span, and
/// its shape's kind.
struct Table<'a, 's> {
    source: &'a Source<'s>,
    i: usize,
    spanned: &'a Spanned<RawObject>,
    kind: ShapeKind,
}

impl Table<'_, '_> {
    fn raw(&self) -> &RawObject {
        self.spanned.get_ref()
    }

    /// The field's path in errors: `object[3].radius`.
    fn field(&self, name: &str) -> String {
        format!("object[{}].{name}", self.i)
    }

    fn err(&self, span: Range<usize>, name: &str, message: impl Into<String>) -> EnvironmentError {
        self.source.err(span, self.field(name), message)
    }

    /// Refuses a shape field the kind does not take (a `radius` on a rectangle), rather than
    /// ignore what the author meant to say.
    fn refuse_foreign_fields(&self) -> Result<(), EnvironmentError> {
        let o = self.raw();
        let present: [(&str, Option<Range<usize>>); 6] = [
            ("centre", o.centre.as_ref().map(|s| s.span())),
            ("size", o.size.as_ref().map(|s| s.span())),
            ("radius", o.radius.as_ref().map(|s| s.span())),
            ("sides", o.sides.as_ref().map(|s| s.span())),
            ("vertices", o.vertices.as_ref().map(|s| s.span())),
            ("rotation_deg", o.rotation_deg.as_ref().map(|s| s.span())),
        ];
        let allowed = self.kind.fields();
        for (name, span) in present {
            if let Some(span) = span
                && !allowed.contains(&name)
            {
                return Err(self.err(
                    span,
                    name,
                    format!(
                        "a {} does not take `{name}` (it takes {})",
                        self.kind.name(),
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The field `name` the kind needs, or an error at the object's table.
    fn need<'v, T>(&self, value: &'v Option<T>, name: &str) -> Result<&'v T, EnvironmentError> {
        value.as_ref().ok_or_else(|| {
            self.err(
                self.spanned.span(),
                name,
                format!("a {} needs `{name}`", self.kind.name()),
            )
        })
    }

    fn shape(&self) -> Result<ShapeDef, EnvironmentError> {
        Ok(match self.kind {
            ShapeKind::Polygon => ShapeDef::Polygon {
                vertices: self.vertices()?,
            },
            ShapeKind::Rectangle => {
                let centre = self.centre()?;
                let size = pair(
                    self.source,
                    self.need(&self.raw().size, "size")?,
                    &self.field("size"),
                    (MIN_OBJECT_SIZE, MAX_OBJECT_SIZE),
                    &format!("width and height must lie in [{MIN_OBJECT_SIZE}, {MAX_OBJECT_SIZE}]"),
                )?;
                ShapeDef::Rectangle {
                    centre,
                    size,
                    rotation_deg: self.rotation()?,
                }
            }
            ShapeKind::Regular => {
                let centre = self.centre()?;
                let radius = self.radius()?;
                ShapeDef::Regular {
                    centre,
                    radius,
                    sides: self.sides()?,
                    rotation_deg: self.rotation()?,
                }
            }
            ShapeKind::Disc => ShapeDef::Disc {
                centre: self.centre()?,
                radius: self.radius()?,
            },
        })
    }

    fn centre(&self) -> Result<[f64; 2], EnvironmentError> {
        pair(
            self.source,
            self.need(&self.raw().centre, "centre")?,
            &self.field("centre"),
            (-MAX_COORDINATE, MAX_COORDINATE),
            &format!("coordinates must be finite and within ±{MAX_COORDINATE}"),
        )
    }

    fn radius(&self) -> Result<f64, EnvironmentError> {
        let r = self.need(&self.raw().radius, "radius")?;
        let v = *r.get_ref();
        if within(v, MIN_OBJECT_SIZE, MAX_OBJECT_SIZE) {
            return Ok(v);
        }
        Err(self.err(
            r.span(),
            "radius",
            format!(
                "radius {} is not allowed: it must lie in [{MIN_OBJECT_SIZE}, {MAX_OBJECT_SIZE}]",
                shown(v)
            ),
        ))
    }

    fn sides(&self) -> Result<usize, EnvironmentError> {
        let s = self.need(&self.raw().sides, "sides")?;
        if !(3..=1000).contains(s.get_ref()) {
            return Err(self.err(
                s.span(),
                "sides",
                format!("{} sides is not allowed: use 3 to 1000", s.get_ref()),
            ));
        }
        Ok(*s.get_ref() as usize)
    }

    fn rotation(&self) -> Result<f64, EnvironmentError> {
        match &self.raw().rotation_deg {
            Some(r) if !within(*r.get_ref(), -MAX_ANGLE_DEG, MAX_ANGLE_DEG) => Err(self.err(
                r.span(),
                "rotation_deg",
                format!(
                    "{} is not allowed: it must be a finite number within ±{MAX_ANGLE_DEG}",
                    shown(*r.get_ref())
                ),
            )),
            Some(r) => Ok(*r.get_ref()),
            None => Ok(0.0),
        }
    }

    /// A polygon's vertices: at most [`MAX_VERTICES`] of them, in range, at least three, no
    /// two edges crossing, and some area.
    fn vertices(&self) -> Result<Vec<[f64; 2]>, EnvironmentError> {
        let sv = self.need(&self.raw().vertices, "vertices")?;
        let bad = |message: String| self.err(sv.span(), "vertices", message);
        let given = sv.get_ref();
        if given.len() > MAX_VERTICES {
            return Err(bad(format!(
                "{} vertices is not allowed: a polygon has at most {MAX_VERTICES}",
                given.len()
            )));
        }
        let ok = |v: f64| within(v, -MAX_COORDINATE, MAX_COORDINATE);
        let mut vertices = Vec::with_capacity(given.len());
        for (k, p) in given.iter().enumerate() {
            match p.as_slice() {
                &[x, y] if ok(x) && ok(y) => vertices.push([x, y]),
                _ => {
                    return Err(bad(format!(
                        "vertex {k} must be two finite numbers [x, y] within ±{MAX_COORDINATE}"
                    )));
                }
            }
        }
        if vertices.len() < 3 {
            return Err(bad(format!(
                "a polygon needs at least 3 vertices, found {}",
                vertices.len()
            )));
        }
        let pts: Vec<Vec2> = vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
        if let Some((a, b)) = polygon_self_intersection(&pts) {
            return Err(bad(format!(
                "the polygon is self-intersecting: edge {a} (vertex {a} to {}) meets edge {b} (vertex {b} to {})",
                (a + 1) % pts.len(),
                (b + 1) % pts.len()
            )));
        }
        if polygon_double_area(&pts).abs() < 1e-12 {
            return Err(bad("the polygon has no area".into()));
        }
        Ok(vertices)
    }

    fn class(&self) -> Result<ObjectClass, EnvironmentError> {
        let Some(c) = &self.raw().class else {
            return Ok(ObjectClass::Repulsive);
        };
        match c.get_ref().as_str() {
            "repulsive" | "obstacle" => Ok(ObjectClass::Repulsive),
            "attractive" | "target" => Ok(ObjectClass::Attractive),
            other => Err(self.err(
                c.span(),
                "class",
                format!("unknown class {other:?}: use \"repulsive\" or \"attractive\""),
            )),
        }
    }

    /// The colour given, or the thesis's: blue obstacles, yellow targets.
    fn colour(&self, class: ObjectClass) -> Result<Colour, EnvironmentError> {
        let Some(c) = &self.raw().colour else {
            return Ok(Colour::Named(match class {
                ObjectClass::Repulsive => "blue".into(),
                ObjectClass::Attractive => "yellow".into(),
            }));
        };
        if c.get_ref().hue().is_none() {
            let names: Vec<&str> = PALETTE.iter().map(|(n, _)| *n).collect();
            return Err(self.err(
                c.span(),
                "colour",
                format!(
                    "{:?} is not a colour: give a hue in [0, 360) or one of {}",
                    c.get_ref(),
                    names.join(", ")
                ),
            ));
        }
        Ok(c.get_ref().clone())
    }

    fn touches_to_capture(&self, class: ObjectClass) -> Result<u32, EnvironmentError> {
        match &self.raw().touches_to_capture {
            None => Ok(1),
            Some(t) if class == ObjectClass::Repulsive => Err(self.err(
                t.span(),
                "touches_to_capture",
                "only attractive objects are captured",
            )),
            Some(t) if (1..=1_000_000).contains(t.get_ref()) => Ok(*t.get_ref() as u32),
            Some(t) => Err(self.err(
                t.span(),
                "touches_to_capture",
                format!("{} is not allowed: it must be at least 1", t.get_ref()),
            )),
        }
    }

    /// The motion given, finite and under 3 units per iteration.
    fn motion(&self) -> Result<Option<Motion>, EnvironmentError> {
        let Some(m) = &self.raw().motion else {
            return Ok(None);
        };
        let v = m.get_ref().velocity;
        if !(v[0].is_finite() && v[1].is_finite()) || math::hypot(v[0], v[1]) >= 3.0 {
            return Err(self.err(
                m.span(),
                "motion.velocity",
                "the velocity must be finite and shorter than 3 units per iteration",
            ));
        }
        Ok(Some(*m.get_ref()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_kinds_parse_and_an_unknown_one_lists_them() {
        for kind in ShapeKind::ALL {
            assert_eq!(ShapeKind::parse(kind.name()), Ok(kind));
        }
        assert_eq!(
            ShapeKind::parse("blob"),
            Err(
                "unknown shape \"blob\": use \"polygon\", \"rectangle\", \"regular\" or \"disc\""
                    .into()
            )
        );
    }
}
