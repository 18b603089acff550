//! The family files (`rooms/*.toml`): the ranges a family draws from, read with serde
//! (`deny_unknown_fields`, so a misspelt range is refused rather than silently left at a
//! default) and checked for meaning (low ≤ high, passages wider than the robot), each error
//! naming the file, the line and the field.

use crate::error::RoomsError;
use serde::Deserialize;
use serde::de::DeserializeOwned;
use toml_locate::{Indices, Locator};

/// A closed range `[low, high]` of real numbers; a value is drawn uniformly from it.
pub type Span = [f64; 2];
/// A closed range `[low, high]` of counts.
pub type Count = [usize; 2];

/// Fields every family file has.
pub trait Common {
    fn attempts(&self) -> usize;
    fn min_passage(&self) -> f64;
    fn start_clearance(&self) -> f64;
    /// Checks of meaning beyond the shared ones.
    fn check(&self, c: &Checker) -> Result<(), RoomsError>;
}

macro_rules! common {
    ($t:ty) => {
        impl Common for $t {
            fn attempts(&self) -> usize {
                self.attempts
            }
            fn min_passage(&self) -> f64 {
                self.min_passage
            }
            fn start_clearance(&self) -> f64 {
                self.start_clearance
            }
            fn check(&self, c: &Checker) -> Result<(), RoomsError> {
                self.check_fields(c)
            }
        }
    };
}

/// Fig. 3.8 (ch. 3.7, 5.1, 5.3, 6.3): the rich training room.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RichSpec {
    /// Which family: read by `parse` to choose the struct.
    #[allow(dead_code)]
    pub family: String,
    pub attempts: usize,
    pub min_passage: f64,
    pub start_clearance: f64,
    pub width: Span,
    pub height: Span,
    pub thickness: Span,
    pub u_inner_width: Span,
    pub u_depth: Span,
    pub corner_leg: Span,
    pub rotation_jitter_deg: f64,
    pub obstacles: Count,
    pub barrier_probability: f64,
    pub rectangle_length: Span,
    pub rectangle_width: Span,
    pub disc_radius: Span,
    pub regular_radius: Span,
    pub regular_sides: Count,
    pub targets: Count,
    pub target_size: Span,
    pub target_gap: Span,
    pub touches_to_capture: u32,
    pub narrow_passages: usize,
    pub narrow_max: f64,
    pub heading_spread_deg: f64,
}

/// Fig. 3.6-3.7 (ch. 4, ch. 6.3's test): the large corridor.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorridorSpec {
    /// Which family: read by `parse` to choose the struct.
    #[allow(dead_code)]
    pub family: String,
    pub attempts: usize,
    pub min_passage: f64,
    pub start_clearance: f64,
    pub width: Span,
    pub height: Span,
    pub target_depth: Span,
    pub target_length: Span,
    pub target_centre: Span,
    pub start_x: [Span; 3],
    pub start_y: Span,
}

/// Ch. 6.2: the simple room.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimpleSpec {
    /// Which family: read by `parse` to choose the struct.
    #[allow(dead_code)]
    pub family: String,
    pub attempts: usize,
    pub min_passage: f64,
    pub start_clearance: f64,
    pub width: Span,
    pub height: Span,
    pub target_depth: Span,
    pub target_length: Span,
    pub opposite_walls_probability: f64,
    pub start_jitter: f64,
}

/// Ch. 6.4 (fig. 6.5-6.6): the maze.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MazeSpec {
    /// Which family: read by `parse` to choose the struct.
    #[allow(dead_code)]
    pub family: String,
    pub attempts: usize,
    pub min_passage: f64,
    pub start_clearance: f64,
    pub columns: Count,
    pub rows: Count,
    pub cell_width: Span,
    pub cell_height: Span,
    pub wall_thickness: Span,
    pub door_width: Span,
    pub min_piece: f64,
    pub extra_openings: Count,
    pub removed_wall_probability: f64,
    pub pillars: Count,
    pub pillar_radius: Span,
    pub targets: Count,
    pub target_size: Span,
    pub target_separation: f64,
}

/// Ch. 6.5 (fig. 6.7-6.8): the dynamic room.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicSpec {
    /// Which family: read by `parse` to choose the struct.
    #[allow(dead_code)]
    pub family: String,
    pub attempts: usize,
    pub min_passage: f64,
    pub start_clearance: f64,
    pub compartment_width: Span,
    pub height: Span,
    pub divider_thickness: Span,
    pub passage_width: Span,
    pub passage_centre: Span,
    pub obstacle_length: Span,
    pub obstacle_speed: f64,
    pub target_depth: Span,
    pub target_length: Span,
    pub target_centre: Span,
    pub target_wall_gap: Span,
    pub heading_spread_deg: f64,
}

/// Ch. 6.6 (fig. 6.9-6.10): the room of several robots.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MultiSpec {
    /// Which family: read by `parse` to choose the struct.
    #[allow(dead_code)]
    pub family: String,
    pub attempts: usize,
    pub min_passage: f64,
    pub start_clearance: f64,
    pub width: Span,
    pub height: Span,
    pub centre_radius: Span,
    pub centre_jitter: f64,
    pub arms: Count,
    pub arm_thickness: Span,
    pub arm_length: Span,
    pub arm_gap: Span,
    pub extra_obstacles: Count,
    pub extra_radius: Span,
    pub targets: usize,
    pub corner_targets: Count,
    pub target_length: Span,
    pub target_depth: Span,
    pub heading_spread_deg: f64,
}

common!(RichSpec);
common!(CorridorSpec);
common!(SimpleSpec);
common!(MazeSpec);
common!(DynamicSpec);
common!(MultiSpec);

/// A family's ranges, one variant per figure.
#[derive(Clone, Debug)]
pub enum Spec {
    Rich(RichSpec),
    Corridor(CorridorSpec),
    Simple(SimpleSpec),
    Maze(MazeSpec),
    Dynamic(DynamicSpec),
    Multi(MultiSpec),
}

impl Spec {
    pub fn common(&self) -> &dyn Common {
        match self {
            Spec::Rich(s) => s,
            Spec::Corridor(s) => s,
            Spec::Simple(s) => s,
            Spec::Maze(s) => s,
            Spec::Dynamic(s) => s,
            Spec::Multi(s) => s,
        }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            Spec::Rich(_) => "rich",
            Spec::Corridor(_) => "corridor",
            Spec::Simple(_) => "simple",
            Spec::Maze(_) => "maze",
            Spec::Dynamic(_) => "dynamic",
            Spec::Multi(_) => "multi",
        }
    }
}

/// Reads a family file: its `family` key says which ranges it holds.
pub fn parse(text: &str, source_name: &str) -> Result<Spec, RoomsError> {
    let c = Checker {
        locator: Locator::new(text, Indices::FromZero).in_file(source_name),
    };
    #[derive(Deserialize)]
    struct Head {
        family: Option<String>,
    }
    let head: Head = toml::from_str::<toml::Table>(text)
        .map_err(|e| c.toml_error(&e))
        .and_then(|t| {
            toml::Value::Table(t)
                .try_into()
                .map_err(|e: toml::de::Error| c.toml_error(&e))
        })?;
    let Some(family) = head.family else {
        return Err(c.err(&["family"], "the file needs `family = \"...\"` (one of rich, corridor, simple, maze, dynamic, multi)"));
    };
    let spec = match family.as_str() {
        "rich" => Spec::Rich(c.read(text)?),
        "corridor" => Spec::Corridor(c.read(text)?),
        "simple" => Spec::Simple(c.read(text)?),
        "maze" => Spec::Maze(c.read(text)?),
        "dynamic" => Spec::Dynamic(c.read(text)?),
        "multi" => Spec::Multi(c.read(text)?),
        other => {
            return Err(c.err(
                &["family"],
                format!(
                    "unknown family {other:?}: use rich, corridor, simple, maze, dynamic or multi"
                ),
            ));
        }
    };
    let common = spec.common();
    if common.attempts() == 0 || common.attempts() > 1_000_000 {
        return Err(c.err(&["attempts"], "attempts must lie in 1..=1000000"));
    }
    // The robot of every generated room has the default radius (3, ch. 3): a passage must let
    // its 6-unit disc through with room to spare.
    let diameter = 2.0 * sinar_world::RobotParams::default().radius;
    if !(common.min_passage().is_finite() && common.min_passage() > diameter) {
        return Err(c.err(
            &["min_passage"],
            format!("min_passage must be wider than the robot's diameter {diameter}"),
        ));
    }
    c.positive("start_clearance", common.start_clearance())?;
    common.check(&c)?;
    Ok(spec)
}

/// Turns problems of a family file into errors at their line and field.
pub struct Checker<'a> {
    locator: Locator<'a>,
}

impl Checker<'_> {
    fn read<T: DeserializeOwned>(&self, text: &str) -> Result<T, RoomsError> {
        toml::from_str(text).map_err(|e| self.toml_error(&e))
    }

    fn toml_error(&self, e: &toml::de::Error) -> RoomsError {
        self.locator.toml_error(e).into()
    }

    pub fn err(&self, keys: &[&str], message: impl Into<String>) -> RoomsError {
        let span = self.locator.key_span(keys).unwrap_or(0..0);
        self.locator.error_at(span, keys.join("."), message)
    }

    /// A range of positive numbers, low ≤ high.
    pub fn span(&self, key: &str, s: Span) -> Result<(), RoomsError> {
        if s.iter().all(|v| v.is_finite()) && s[0] > 0.0 && s[0] <= s[1] {
            Ok(())
        } else {
            Err(self.err(
                &[key],
                format!(
                    "[{}, {}] is not a range of positive numbers [low, high] with low <= high",
                    s[0], s[1]
                ),
            ))
        }
    }

    /// [`Checker::span`] of each named range.
    pub fn spans(&self, spans: &[(&str, Span)]) -> Result<(), RoomsError> {
        spans.iter().try_for_each(|&(key, s)| self.span(key, s))
    }

    /// A range of fractions in [0, 1].
    pub fn fraction_span(&self, key: &str, s: Span) -> Result<(), RoomsError> {
        if s.iter().all(|v| (0.0..=1.0).contains(v)) && s[0] <= s[1] {
            Ok(())
        } else {
            Err(self.err(
                &[key],
                format!(
                    "[{}, {}] is not a range of fractions within [0, 1] with low <= high",
                    s[0], s[1]
                ),
            ))
        }
    }

    pub fn count(&self, key: &str, s: Count, max: usize) -> Result<(), RoomsError> {
        if s[0] <= s[1] && s[1] <= max {
            Ok(())
        } else {
            Err(self.err(
                &[key],
                format!(
                    "[{}, {}] is not a range of counts [low, high] with low <= high <= {max}",
                    s[0], s[1]
                ),
            ))
        }
    }

    pub fn positive(&self, key: &str, x: f64) -> Result<(), RoomsError> {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(self.err(&[key], format!("{x} must be a positive number")))
        }
    }

    pub fn probability(&self, key: &str, x: f64) -> Result<(), RoomsError> {
        if (0.0..=1.0).contains(&x) {
            Ok(())
        } else {
            Err(self.err(&[key], format!("{x} is not a probability in [0, 1]")))
        }
    }

    pub fn at_least(&self, key: &str, s: Span, low: f64, why: &str) -> Result<(), RoomsError> {
        if s[0] >= low {
            Ok(())
        } else {
            Err(self.err(
                &[key],
                format!("the range must start at {low} or more: {why}"),
            ))
        }
    }
}

impl RichSpec {
    fn check_fields(&self, c: &Checker) -> Result<(), RoomsError> {
        c.spans(&[
            ("width", self.width),
            ("height", self.height),
            ("thickness", self.thickness),
            ("u_inner_width", self.u_inner_width),
            ("u_depth", self.u_depth),
            ("corner_leg", self.corner_leg),
            ("rectangle_length", self.rectangle_length),
            ("rectangle_width", self.rectangle_width),
            ("disc_radius", self.disc_radius),
            ("regular_radius", self.regular_radius),
            ("target_size", self.target_size),
            ("target_gap", self.target_gap),
        ])?;
        c.count("obstacles", self.obstacles, 100)?;
        c.count("targets", self.targets, 100)?;
        c.count("regular_sides", self.regular_sides, 1000)?;
        if self.regular_sides[0] < 3 {
            return Err(c.err(&["regular_sides"], "a regular polygon has 3 sides or more"));
        }
        c.at_least(
            "u_inner_width",
            self.u_inner_width,
            self.min_passage,
            "the robot must fit into the U",
        )?;
        c.at_least(
            "u_depth",
            self.u_depth,
            self.thickness[1] + self.min_passage,
            "the U's arms must reach beyond its base",
        )?;
        c.at_least(
            "corner_leg",
            self.corner_leg,
            self.thickness[1] + self.min_passage,
            "the corner's legs must reach beyond each other",
        )?;
        c.at_least(
            "target_gap",
            self.target_gap,
            self.min_passage,
            "a target stands free",
        )?;
        c.probability("barrier_probability", self.barrier_probability)?;
        c.positive("narrow_max", self.narrow_max - self.min_passage)
            .map_err(|_| c.err(&["narrow_max"], "narrow_max must exceed min_passage"))?;
        if self.touches_to_capture == 0 {
            return Err(c.err(&["touches_to_capture"], "at least 1 touch"));
        }
        Ok(())
    }
}

impl CorridorSpec {
    fn check_fields(&self, c: &Checker) -> Result<(), RoomsError> {
        c.spans(&[
            ("width", self.width),
            ("height", self.height),
            ("target_depth", self.target_depth),
            ("target_length", self.target_length),
        ])?;
        c.fraction_span("target_centre", self.target_centre)?;
        c.fraction_span("start_y", self.start_y)?;
        for s in self.start_x {
            c.fraction_span("start_x", s)?;
        }
        Ok(())
    }
}

impl SimpleSpec {
    fn check_fields(&self, c: &Checker) -> Result<(), RoomsError> {
        c.spans(&[
            ("width", self.width),
            ("height", self.height),
            ("target_depth", self.target_depth),
            ("target_length", self.target_length),
        ])?;
        c.probability(
            "opposite_walls_probability",
            self.opposite_walls_probability,
        )?;
        c.probability("start_jitter", self.start_jitter)
    }
}

impl MazeSpec {
    fn check_fields(&self, c: &Checker) -> Result<(), RoomsError> {
        c.spans(&[
            ("cell_width", self.cell_width),
            ("cell_height", self.cell_height),
            ("wall_thickness", self.wall_thickness),
            ("door_width", self.door_width),
            ("pillar_radius", self.pillar_radius),
            ("target_size", self.target_size),
        ])?;
        c.count("columns", self.columns, 40)?;
        c.count("rows", self.rows, 40)?;
        if self.columns[0] * self.rows[0] < self.targets[1] + 1 {
            return Err(c.err(
                &["columns"],
                "the smallest grid needs a cell for the start and one for each target",
            ));
        }
        c.count("extra_openings", self.extra_openings, 1000)?;
        c.count("pillars", self.pillars, 1000)?;
        c.count("targets", self.targets, 1000)?;
        c.at_least(
            "door_width",
            self.door_width,
            self.min_passage,
            "the robot must pass a door",
        )?;
        let inner = self.wall_thickness[1] + self.door_width[1] + 2.0 * self.min_piece;
        c.at_least(
            "cell_width",
            self.cell_width,
            inner,
            "a door and its two wall pieces must fit on a cell's side",
        )?;
        c.at_least(
            "cell_height",
            self.cell_height,
            inner,
            "a door and its two wall pieces must fit on a cell's side",
        )?;
        if self.min_piece.is_nan() || self.min_piece < self.min_passage {
            return Err(c.err(
                &["min_piece"],
                "a wall piece beside a door must be at least min_passage long (else the door leaves a gap too narrow at the corner)",
            ));
        }
        c.probability("removed_wall_probability", self.removed_wall_probability)?;
        c.positive("target_separation", self.target_separation)
    }
}

impl DynamicSpec {
    fn check_fields(&self, c: &Checker) -> Result<(), RoomsError> {
        c.spans(&[
            ("compartment_width", self.compartment_width),
            ("height", self.height),
            ("divider_thickness", self.divider_thickness),
            ("passage_width", self.passage_width),
            ("obstacle_length", self.obstacle_length),
            ("target_depth", self.target_depth),
            ("target_length", self.target_length),
        ])?;
        c.fraction_span("passage_centre", self.passage_centre)?;
        c.fraction_span("target_centre", self.target_centre)?;
        if !(self.target_wall_gap[0] >= 0.0 && self.target_wall_gap[0] <= self.target_wall_gap[1]) {
            return Err(c.err(
                &["target_wall_gap"],
                "a range [low, high] with 0 <= low <= high",
            ));
        }
        c.at_least(
            "passage_width",
            self.passage_width,
            self.obstacle_length[1] + 2.0 * self.min_passage,
            "with the obstacle at the centre, the robot must pass on either side",
        )?;
        if !(self.obstacle_speed > 0.0 && self.obstacle_speed < 3.0) {
            return Err(c.err(&["obstacle_speed"], "a speed in (0, 3)"));
        }
        Ok(())
    }
}

impl MultiSpec {
    fn check_fields(&self, c: &Checker) -> Result<(), RoomsError> {
        c.spans(&[
            ("width", self.width),
            ("height", self.height),
            ("centre_radius", self.centre_radius),
            ("arm_thickness", self.arm_thickness),
            ("arm_length", self.arm_length),
            ("arm_gap", self.arm_gap),
            ("extra_radius", self.extra_radius),
            ("target_length", self.target_length),
            ("target_depth", self.target_depth),
        ])?;
        c.count("arms", self.arms, 4)?;
        c.count("extra_obstacles", self.extra_obstacles, 100)?;
        c.count("corner_targets", self.corner_targets, 4)?;
        if self.corner_targets[0] > self.targets {
            return Err(c.err(&["corner_targets"], "more corner targets than targets"));
        }
        c.at_least(
            "arm_gap",
            self.arm_gap,
            self.min_passage,
            "the robot must pass between an arm and the centre",
        )?;
        Ok(())
    }
}
