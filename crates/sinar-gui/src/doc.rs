//! The environment being edited: objects and start poses (the robots), undo/redo, geometry edits.
//!
//! The document keeps the loaded [`Environment`] for everything the editor does not touch (name,
//! walls, robot parameters) and builds a validated environment on demand with [`Doc::build`].
//! It also keeps the text of its file, so that a save writes the edits into that text, comments
//! and layout kept ([`crate::env_file`]). A file whose only problems are of placement (a robot
//! inside an object...) opens anyway, so that they can be fixed here ([`Doc::problem`]).

use crate::env_file;
use sinar_world::{
    Environment, EnvironmentError, ObjectClass, ObjectDef, ShapeDef, StartPose, Vec2,
};
use std::path::{Path, PathBuf};
use toml_locate::LocatedError;

/// Why the document does not build.
#[derive(Debug)]
pub enum BuildError {
    /// It does not validate.
    Invalid(EnvironmentError),
    /// Writing it out for the check failed (a bug, not the user's).
    Internal(String),
}

impl From<EnvironmentError> for BuildError {
    fn from(e: EnvironmentError) -> Self {
        BuildError::Invalid(e)
    }
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BuildError::Invalid(e) => e.fmt(f),
            BuildError::Internal(e) => f.write_str(e),
        }
    }
}

/// What is selected in the editor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// An object, by its index in the document.
    Object(usize),
    /// A start pose, i.e. a robot.
    Start(usize),
}

#[derive(Clone, Debug, PartialEq)]
struct Snapshot {
    objects: Vec<ObjectDef>,
    starts: Vec<StartPose>,
    size: [f64; 2],
}

/// An environment under edit.
pub struct Doc {
    base: Environment,
    /// The objects, in the file's order.
    pub objects: Vec<ObjectDef>,
    /// The robots' start poses.
    pub starts: Vec<StartPose>,
    /// The room's width and height.
    pub size: [f64; 2],
    /// The file the document was read from or last saved as; none for a new one.
    pub path: Option<PathBuf>,
    /// The text of the file the document was read from or last saved as.
    source: Option<String>,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    /// What was last loaded or saved: the document is modified while it differs from this
    /// (an edit undone back to it leaves nothing to save).
    saved: Snapshot,
}

/// An empty 150 × 100 room with one robot: what `sinar gui` opens without a file.
pub const EMPTY_ROOM: &str = r#"name = "untitled"
size = [150, 100]

[[start]]
name = "robot-0"
x = 20
y = 50
heading_deg = 0
"#;

impl Doc {
    /// The document of `env`, read from `path` (none for a new one), with an empty undo history.
    pub fn new(env: Environment, path: Option<PathBuf>) -> Self {
        let saved = Snapshot {
            objects: env.objects().to_vec(),
            starts: env.start_poses().to_vec(),
            size: env.size(),
        };
        Self {
            objects: saved.objects.clone(),
            starts: saved.starts.clone(),
            size: saved.size,
            base: env,
            path,
            source: None,
            undo: Vec::new(),
            redo: Vec::new(),
            saved,
        }
    }

    /// Whether the document differs from what was last loaded or saved.
    pub fn is_modified(&self) -> bool {
        self.objects != self.saved.objects
            || self.starts != self.saved.starts
            || self.size != self.saved.size
    }

    /// The default empty room.
    pub fn empty() -> Self {
        let env = Environment::from_toml_str(EMPTY_ROOM, "untitled.toml")
            .expect("the embedded empty room is valid");
        let mut doc = Self::new(env, None);
        doc.source = Some(EMPTY_ROOM.to_string());
        doc
    }

    /// The environment file at `path`. It is refused if it cannot be read or parsed, or holds a
    /// value the editor cannot show; problems of placement (a robot inside an object or outside
    /// the room, a moving object touching something) do not refuse it; they come back beside
    /// it, as the file's lines give them (later, [`Doc::problem`] says what is still wrong).
    pub fn open(path: &Path) -> Result<(Self, Vec<EnvironmentError>), String> {
        let name = path.display().to_string();
        let text = crate::disk::read_to_string(path)
            .map_err(|e| format!("{name}: cannot read the file: {e}"))?;
        let (env, problems) =
            Environment::from_toml_str_for_editing(&text, &name).map_err(|e| e.to_string())?;
        let mut doc = Self::new(env, Some(path.to_path_buf()));
        doc.source = Some(text);
        Ok((doc, problems))
    }

    /// Why the document is not a valid environment yet, and the object or robot at fault.
    pub fn problem(&self) -> Option<Problem> {
        let e = self.validate().err()?;
        let at = match &e {
            BuildError::Invalid(EnvironmentError::Invalid(LocatedError { field, .. })) => {
                selection_of_field(field)
            }
            BuildError::Invalid(EnvironmentError::Io { .. }) | BuildError::Internal(_) => None,
        };
        Some(Problem {
            message: e.to_string(),
            at,
        })
    }

    /// The environment's name (its `name` field, or the name it was given when read).
    pub fn name(&self) -> &str {
        self.base.name()
    }

    /// The environment as edited, validated (errors name the field at fault).
    pub fn build(&self) -> Result<Environment, String> {
        self.validate().map_err(|e| e.to_string())
    }

    /// [`Doc::build`] with the validation's own error, which names the field.
    pub fn validate(&self) -> Result<Environment, BuildError> {
        let mut env = self.base.clone();
        *env.objects_mut() = self.objects.clone();
        if env.start_poses() == self.starts.as_slice() && env.size() == self.size {
            env.check()?;
            return Ok(env);
        }
        let internal = |e: &dyn std::fmt::Display| BuildError::Internal(e.to_string());
        let text = env.to_toml_string();
        let mut table: toml::Table = toml::from_str(&text).map_err(|e| internal(&e))?;
        table.insert(
            "start".into(),
            toml::Value::try_from(&self.starts).map_err(|e| internal(&e))?,
        );
        table.insert(
            "size".into(),
            toml::Value::try_from(self.size).map_err(|e| internal(&e))?,
        );
        let text = toml::to_string(&table).map_err(|e| internal(&e))?;
        let name = self
            .path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "untitled.toml".into());
        Ok(Environment::from_toml_str(&text, &name)?)
    }

    /// Writes the environment into its file's text (see [`crate::env_file`]), atomically, and
    /// makes `path` the document's file. Whether the file's layout was kept (if not, the
    /// canonical text was written).
    pub fn save(&mut self, path: &Path) -> Result<bool, String> {
        let env = self.build()?;
        let written = self.write(&env, path)?;
        self.base = env;
        self.path = Some(path.to_path_buf());
        self.source = Some(written.text);
        self.saved = self.snapshot();
        Ok(written.kept_layout)
    }

    /// Writes `env` (this document's environment, changed, e.g. the live world) into the
    /// document's text at `path`, leaving the document as it is.
    pub fn write(&self, env: &Environment, path: &Path) -> Result<env_file::Written, String> {
        let written = env_file::write_into(self.source.as_deref(), env, path);
        crate::disk::write(path, written.text.as_bytes())
            .map_err(|e| format!("{}: cannot write the file: {e}", path.display()))?;
        Ok(written)
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            objects: self.objects.clone(),
            starts: self.starts.clone(),
            size: self.size,
        }
    }

    fn restore(&mut self, s: Snapshot) {
        self.objects = s.objects;
        self.starts = s.starts;
        self.size = s.size;
    }

    /// Call before an edit: remembers the state for undo.
    pub fn checkpoint(&mut self) {
        let s = self.snapshot();
        if self.undo.last() != Some(&s) {
            self.undo.push(s);
            if self.undo.len() > 200 {
                self.undo.remove(0);
            }
        }
        self.redo.clear();
    }

    /// Drops the last checkpoint if nothing changed since (e.g. a click without a drag).
    pub fn discard_unchanged_checkpoint(&mut self) {
        if self.undo.last() == Some(&self.snapshot()) {
            self.undo.pop();
        }
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is an undone edit to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Goes back to the state before the last edit.
    pub fn undo(&mut self) {
        if let Some(s) = self.undo.pop() {
            let now = self.snapshot();
            self.redo.push(now);
            self.restore(s);
        }
    }

    /// Makes the last undone edit again.
    pub fn redo(&mut self) {
        if let Some(s) = self.redo.pop() {
            let now = self.snapshot();
            self.undo.push(now);
            self.restore(s);
        }
    }

    /// The topmost object or robot under `p`.
    pub fn pick(&self, p: Vec2, robot_radius: f64) -> Option<Selection> {
        if let Some(i) = self
            .starts
            .iter()
            .rposition(|s| (Vec2::new(s.x, s.y) - p).length() <= robot_radius + 0.5)
        {
            return Some(Selection::Start(i));
        }
        self.objects
            .iter()
            .rposition(|o| o.shape.to_shape().contains(p))
            .map(Selection::Object)
    }

    /// A start name not used yet.
    pub fn fresh_start_name(&self) -> String {
        (0..)
            .map(|i| format!("robot-{i}"))
            .find(|n| self.starts.iter().all(|s| &s.name != n))
            .expect("infinitely many names")
    }

    /// Deletes the object or robot `sel` (an edit that can be undone).
    pub fn delete(&mut self, sel: Selection) {
        self.checkpoint();
        match sel {
            Selection::Object(i) if i < self.objects.len() => {
                self.objects.remove(i);
            }
            Selection::Start(i) if i < self.starts.len() => {
                self.starts.remove(i);
            }
            _ => {}
        }
    }
}

/// Why a document is not a valid environment yet.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// What is wrong, in words.
    pub message: String,
    /// The object or robot at fault, where the problem is about one.
    pub at: Option<Selection>,
}

/// The object or robot a field of an environment error names (`start[2]`, `object[0].motion`).
fn selection_of_field(field: &str) -> Option<Selection> {
    let index = |rest: &str| rest.split(']').next()?.parse::<usize>().ok();
    if let Some(rest) = field.strip_prefix("start[") {
        index(rest).map(Selection::Start)
    } else if let Some(rest) = field.strip_prefix("object[") {
        index(rest).map(Selection::Object)
    } else {
        None
    }
}

/// A new object in the thesis's colours: obstacles blue, targets yellow.
pub fn new_object(shape: ShapeDef, class: ObjectClass) -> ObjectDef {
    ObjectDef {
        name: None,
        shape,
        class,
        colour: sinar_world::Colour::Named(
            match class {
                ObjectClass::Repulsive => "blue",
                ObjectClass::Attractive => "yellow",
            }
            .into(),
        ),
        touches_to_capture: 1,
        motion: None,
    }
}

/// The reference point of a shape: the centre, or a polygon's centroid.
pub fn centre(shape: &ShapeDef) -> Vec2 {
    match shape {
        ShapeDef::Rectangle { centre, .. }
        | ShapeDef::Regular { centre, .. }
        | ShapeDef::Disc { centre, .. } => Vec2::new(centre[0], centre[1]),
        ShapeDef::Polygon { .. } => shape.to_shape().centre(),
    }
}

/// Largest distance from the centre to the outline.
pub fn extent(shape: &ShapeDef) -> f64 {
    let c = centre(shape);
    match shape.to_shape() {
        sinar_world::Shape::Disc { radius, .. } => radius,
        sinar_world::Shape::Polygon { vertices } => vertices
            .iter()
            .map(|&v| (v - c).length())
            .fold(0.0, f64::max),
    }
}

/// The shape's rotation (0 for discs and free polygons).
pub fn rotation(shape: &ShapeDef) -> f64 {
    match shape {
        ShapeDef::Rectangle { rotation_deg, .. } | ShapeDef::Regular { rotation_deg, .. } => {
            *rotation_deg
        }
        _ => 0.0,
    }
}

/// `shape` rotated by `deg` about its centre.
pub fn rotated(shape: &ShapeDef, deg: f64) -> ShapeDef {
    let mut s = shape.clone();
    match &mut s {
        ShapeDef::Rectangle { rotation_deg, .. } | ShapeDef::Regular { rotation_deg, .. } => {
            *rotation_deg = tidy((*rotation_deg + deg).rem_euclid(360.0));
        }
        ShapeDef::Polygon { vertices } => {
            let c = centre(shape);
            for v in vertices.iter_mut() {
                let p = (Vec2::new(v[0], v[1]) - c).rotated_deg(deg) + c;
                *v = [tidy(p.x), tidy(p.y)];
            }
        }
        ShapeDef::Disc { .. } => {}
    }
    s
}

/// `shape` resized so that its resize handle lies at `p`.
pub fn resized(shape: &ShapeDef, p: Vec2, press: Vec2) -> ShapeDef {
    let c = centre(shape);
    let mut s = shape.clone();
    match &mut s {
        ShapeDef::Rectangle {
            size, rotation_deg, ..
        } => {
            let local = (p - c).rotated_deg(-*rotation_deg);
            *size = [
                tidy((2.0 * local.x.abs()).max(1.0)),
                tidy((2.0 * local.y.abs()).max(1.0)),
            ];
        }
        ShapeDef::Regular { radius, .. } | ShapeDef::Disc { radius, .. } => {
            *radius = tidy((p - c).length().max(0.5));
        }
        ShapeDef::Polygon { vertices } => {
            let from = (press - c).length();
            if from > 1e-6 {
                let k = ((p - c).length() / from).max(0.05);
                for v in vertices.iter_mut() {
                    let q = (Vec2::new(v[0], v[1]) - c) * k + c;
                    *v = [tidy(q.x), tidy(q.y)];
                }
            }
        }
    }
    s
}

/// Where the resize handle of a shape is drawn.
pub fn resize_handle(shape: &ShapeDef) -> Vec2 {
    let c = centre(shape);
    match shape {
        ShapeDef::Rectangle {
            size, rotation_deg, ..
        } => c + Vec2::new(size[0] / 2.0, size[1] / 2.0).rotated_deg(*rotation_deg),
        ShapeDef::Regular {
            radius,
            rotation_deg,
            ..
        } => c + Vec2::from_angle_deg(*rotation_deg) * *radius,
        ShapeDef::Disc { radius, .. } => c + Vec2::new(*radius, 0.0),
        ShapeDef::Polygon { vertices } => vertices
            .iter()
            .map(|v| Vec2::new(v[0], v[1]))
            .max_by(|a, b| (*a - c).length().total_cmp(&(*b - c).length()))
            .unwrap_or(c),
    }
}

/// Where the rotation handle of a shape is drawn (none for discs).
pub fn rotate_handle(shape: &ShapeDef) -> Option<Vec2> {
    if matches!(shape, ShapeDef::Disc { .. }) {
        return None;
    }
    Some(centre(shape) + Vec2::from_angle_deg(rotation(shape) + 90.0) * (extent(shape) + 6.0))
}

/// Rounds away binary noise so that edited files stay readable (1e-9 of a unit).
pub fn tidy(x: f64) -> f64 {
    let r = (x * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

/// Snaps a coordinate to the grid when `grid > 0`.
pub fn snap(x: f64, grid: f64) -> f64 {
    if grid > 0.0 {
        tidy((x / grid).round() * grid)
    } else {
        tidy(x)
    }
}

/// `p` on the nearest point of a grid `grid` units wide.
pub fn snap_point(p: Vec2, grid: f64) -> Vec2 {
    Vec2::new(snap(p.x, grid), snap(p.y, grid))
}

/// `obj` moved so that its centre goes from `origin_centre` by `delta`, snapped.
pub fn moved(obj: &ShapeDef, delta: Vec2, grid: f64) -> ShapeDef {
    let c = centre(obj);
    let target = snap_point(c + delta, grid);
    let mut s = obj.clone();
    s.translate([target.x - c.x, target.y - c.y]);
    if let ShapeDef::Polygon { vertices } = &mut s {
        for v in vertices.iter_mut() {
            *v = [tidy(v[0]), tidy(v[1])];
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undoing_every_edit_leaves_the_document_unmodified() {
        let mut doc = Doc::empty();
        assert!(!doc.is_modified());
        doc.checkpoint();
        doc.size = [200.0, 100.0];
        doc.checkpoint();
        doc.starts[0].x = 30.0;
        assert!(doc.is_modified());
        doc.undo();
        assert!(doc.is_modified(), "one edit left");
        doc.undo();
        assert!(!doc.is_modified(), "back to the file");
        doc.redo();
        assert!(doc.is_modified());
    }

    #[test]
    fn a_save_is_the_new_unmodified_state() {
        let dir = std::env::temp_dir().join(format!("sinar-doc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("room.toml");
        let mut doc = Doc::empty();
        doc.checkpoint();
        doc.size = [200.0, 100.0];
        doc.save(&path).unwrap();
        assert!(!doc.is_modified());
        doc.undo();
        assert!(doc.is_modified(), "the saved file has the edit");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
