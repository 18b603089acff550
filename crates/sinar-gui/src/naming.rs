//! How messages name things: objects by their name (or class, number and place), robots by
//! their start pose's name, coordinates rounded to a tenth; and what each message is about,
//! to highlight it.
//!
//! The world's and the environment's errors name objects as `object[3]` and print coordinates
//! in full (`(23.400000000000002, 45)`): right for a file, hard to read in a window. An error
//! about the document being edited cites no file line either: the text it was checked as is
//! the editor's, not the file's.

use crate::doc::{BuildError, Doc};
use crate::status::Subject;
use sinar_world::{EnvironmentError, ObjectClass, ObjectDef, StartPose, Vec2, World, WorldError};
use toml_locate::LocatedError;

/// A message and what it is about.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// The message.
    pub text: String,
    /// The objects and robots it is about (highlighted in the view).
    pub subjects: Vec<Subject>,
}

/// Why the document does not validate yet, if it does not: its objects and robots by name,
/// no file line.
pub fn document_problem(doc: &Doc) -> Option<Message> {
    match doc.validate() {
        Ok(_) => None,
        Err(BuildError::Invalid(e)) => {
            Some(Names::of_document(&doc.objects, &doc.starts).document_error(&e))
        }
        Err(BuildError::Internal(text)) => Some(Message {
            text,
            subjects: Vec::new(),
        }),
    }
}

/// `n` with its noun: "1 iteration", "2 iterations".
pub fn count(n: impl Into<u64>, one: &str, many: &str) -> String {
    let n = n.into();
    format!("{n} {}", if n == 1 { one } else { many })
}

/// `x` to a tenth, without a trailing `.0`.
pub fn round(x: f64) -> String {
    let r = (x * 10.0).round() / 10.0;
    let r = if r == 0.0 { 0.0 } else { r };
    if r.fract() == 0.0 {
        format!("{r:.0}")
    } else {
        format!("{r:.1}")
    }
}

/// `(x, y)` rounded.
pub fn point(p: Vec2) -> String {
    format!("({}, {})", round(p.x), round(p.y))
}

/// What the names come from: the objects' names, classes and centres, the robots' names.
pub struct Names<'a> {
    objects: Vec<(Option<&'a str>, ObjectClass, Vec2)>,
    robots: &'a [StartPose],
}

impl<'a> Names<'a> {
    /// The document's objects and robots.
    pub fn of_document(objects: &'a [ObjectDef], robots: &'a [StartPose]) -> Self {
        let objects = objects
            .iter()
            .map(|o| (o.name.as_deref(), o.class, o.shape.to_shape().centre()))
            .collect();
        Self { objects, robots }
    }

    /// The running world's objects; the robots named by `robots`, the starts they began at
    /// (robot `i` at start `i`).
    pub fn of_world(world: &'a World, robots: &'a [StartPose]) -> Self {
        let objects = world
            .objects()
            .iter()
            .map(|o| (o.name(), o.class(), o.shape().centre()))
            .collect();
        Self { objects, robots }
    }

    /// `obstacle "barrier"`, or `target 3 at (45, 80)` for an object without a name.
    pub fn object(&self, i: usize) -> String {
        let Some(&(name, class, centre)) = self.objects.get(i) else {
            return format!("object {i}");
        };
        let class = match class {
            ObjectClass::Repulsive => "obstacle",
            ObjectClass::Attractive => "target",
        };
        match name {
            Some(n) => format!("{class} \"{n}\""),
            None => format!("{class} {i} at {}", point(centre)),
        }
    }

    /// `robot "east"`, or `robot 2` if its start has no name here.
    pub fn robot(&self, i: usize) -> String {
        match self.robots.get(i) {
            Some(s) if !s.name.is_empty() => format!("robot \"{}\"", s.name),
            _ => format!("robot {i}"),
        }
    }

    /// A message of the world's (a move refused in the running world).
    pub fn world_error(&self, e: &WorldError) -> Message {
        let (text, subjects) = match e {
            WorldError::ObjectOverlapsRobot { object, robot } => (
                format!(
                    "{} cannot go there: it would overlap {}",
                    self.object(*object),
                    self.robot(*robot)
                ),
                vec![Subject::Object(*object), Subject::Robot(*robot)],
            ),
            WorldError::PoseOverlaps { robot, x, y, what } => {
                let (other, subject) = match what {
                    sinar_world::ObjectRef::Object(j) => {
                        (self.object(*j), Some(Subject::Object(*j)))
                    }
                    sinar_world::ObjectRef::Robot(j) => (self.robot(*j), Some(Subject::Robot(*j))),
                    // A wall is not ringed: the walls are the room's edge.
                    wall => (format!("the {wall}").replace("wall:", "wall "), None),
                };
                let mut subjects = vec![Subject::Robot(*robot)];
                subjects.extend(subject);
                (
                    format!(
                        "{} cannot go to {}: it would touch {other}",
                        self.robot(*robot),
                        point(Vec2::new(*x, *y))
                    ),
                    subjects,
                )
            }
            WorldError::PoseOutsideRoom { robot, x, y, .. } => (
                format!(
                    "{} cannot go to {}: outside the room",
                    self.robot(*robot),
                    point(Vec2::new(*x, *y))
                ),
                vec![Subject::Robot(*robot)],
            ),
            other => (self.rewrite(&other.to_string()), Vec::new()),
        };
        Message { text, subjects }
    }

    /// A validation error of the document being edited: the field by the names of what it
    /// is about, no file line (the text checked is the editor's, not the file's).
    pub fn document_error(&self, e: &EnvironmentError) -> Message {
        let EnvironmentError::Invalid(LocatedError { field, message, .. }) = e else {
            return Message {
                text: e.to_string(),
                subjects: Vec::new(),
            };
        };
        let mut subjects = Vec::new();
        let field = self.rewrite_collecting(field, &mut subjects);
        let message = self.rewrite_collecting(message, &mut subjects);
        subjects.dedup();
        Message {
            text: format!("{field}: {message}"),
            subjects,
        }
    }

    /// `text` with `object[i]`, `start[i]` and `robot[i]` named, numbers rounded.
    pub fn rewrite(&self, text: &str) -> String {
        self.rewrite_collecting(text, &mut Vec::new())
    }

    fn rewrite_collecting(&self, text: &str, subjects: &mut Vec<Subject>) -> String {
        let mut out = String::with_capacity(text.len());
        let mut rest = text;
        while let Some((before, kind, index, after)) = next_reference(rest) {
            out.push_str(&round_numbers(before));
            let (name, subject) = match kind {
                "object" => (self.object(index), Subject::Object(index)),
                _ => (self.robot(index), Subject::Robot(index)),
            };
            out.push_str(&name);
            subjects.push(subject);
            rest = after.strip_prefix('.').map_or(after, |a| {
                out.push_str(": ");
                a
            });
        }
        out.push_str(&round_numbers(rest));
        out
    }
}

/// The first `object[i]`, `start[i]` or `robot[i]` in `text`: what is before it, its kind
/// (`start` counts as `robot`), its index and what is after it.
fn next_reference(text: &str) -> Option<(&str, &'static str, usize, &str)> {
    let mut best: Option<(usize, &'static str, usize)> = None;
    for (word, kind) in [
        ("object[", "object"),
        ("start[", "robot"),
        ("robot[", "robot"),
    ] {
        let mut from = 0;
        while let Some(at) = text[from..].find(word).map(|k| k + from) {
            let digits = &text[at + word.len()..];
            let end = digits.find(']').unwrap_or(0);
            if let Ok(i) = digits[..end].parse::<usize>()
                && best.is_none_or(|b| at < b.0)
            {
                best = Some((at, kind, i));
                break;
            }
            from = at + word.len();
        }
    }
    let (at, kind, index) = best?;
    let close = at + text[at..].find(']')? + 1;
    Some((&text[..at], kind, index, &text[close..]))
}

/// Numbers with more than one decimal rounded to a tenth (`23.400000000000002` → `23.4`).
pub fn round_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
        if !starts_number {
            let c = text[i..].chars().next().unwrap_or(' ');
            out.push(c);
            i += c.len_utf8();
            continue;
        }
        let mut j = i;
        while j < bytes.len() && (bytes[j].is_ascii_digit() || bytes[j] == b'.') {
            j += 1;
        }
        let token = text[i..j].trim_end_matches('.');
        let decimals = token.split('.').nth(1).map_or(0, str::len);
        match token.parse::<f64>() {
            Ok(v) if decimals > 1 => out.push_str(&round(v)),
            _ => out.push_str(token),
        }
        out.push_str(&text[i + token.len()..j]);
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use sinar_world::Environment;

    fn diverse() -> Environment {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../environments/diverse.toml"
        );
        Environment::load(path).unwrap()
    }

    #[test]
    fn numbers_are_rounded_to_a_tenth() {
        assert_eq!(round(23.400000000000002), "23.4");
        assert_eq!(round(45.0), "45");
        assert_eq!(round(-0.04), "0");
        assert_eq!(
            round_numbers("at (23.400000000000002, 45) radius 3.5, 2x, v1.25"),
            "at (23.4, 45) radius 3.5, 2x, v1.25"
        );
    }

    #[test]
    fn errors_name_objects_and_robots() {
        let env = diverse();
        let names = Names::of_document(env.objects(), env.start_poses());
        assert_eq!(names.object(0), "obstacle \"barrier\"");
        assert_eq!(names.robot(0), "robot \"east\"");
        let m = names.world_error(&WorldError::ObjectOverlapsRobot {
            object: 0,
            robot: 1,
        });
        assert_eq!(
            m.text,
            "obstacle \"barrier\" cannot go there: it would overlap robot \"north-west\""
        );
        assert_eq!(m.subjects, vec![Subject::Object(0), Subject::Robot(1)]);
        let m = names.world_error(&WorldError::PoseOverlaps {
            robot: 0,
            x: 99.123456,
            y: 20.0,
            what: sinar_world::ObjectRef::Object(0),
        });
        assert_eq!(
            m.text,
            "robot \"east\" cannot go to (99.1, 20): it would touch obstacle \"barrier\""
        );
    }

    #[test]
    fn a_document_error_cites_no_line() {
        let mut doc = crate::doc::Doc::new(diverse(), None);
        doc.starts[1].x = 100.000000001;
        doc.starts[1].y = 20.0;
        let Err(crate::doc::BuildError::Invalid(e)) = doc.validate() else {
            panic!("the robot stands in the barrier");
        };
        assert!(e.to_string().starts_with("untitled.toml:"), "{e}");
        let names = Names::of_document(&doc.objects, &doc.starts);
        let m = names.document_error(&e);
        assert!(!m.text.contains("untitled.toml"), "{}", m.text);
        assert!(m.text.starts_with("robot \"north-west\""), "{}", m.text);
        assert!(m.text.contains("obstacle \"barrier\""), "{}", m.text);
        assert!(m.text.contains("(100, 20)"), "{}", m.text);
        assert_eq!(m.subjects, vec![Subject::Robot(1), Subject::Object(0)]);
    }
}
