//! Colours: a hue in degrees (the colour sensors read hue/360) or a name from a small palette.

use serde::{Deserialize, Serialize};

/// The named colours an environment file may use, with their hues in degrees.
///
/// The thesis's pictures use blue obstacles, yellow targets and green robots (ch. 3.6).
pub const PALETTE: &[(&str, f64)] = &[
    ("red", 0.0),
    ("orange", 30.0),
    ("yellow", 60.0),
    ("lime", 90.0),
    ("green", 120.0),
    ("teal", 150.0),
    ("cyan", 180.0),
    ("azure", 210.0),
    ("blue", 240.0),
    ("violet", 270.0),
    ("magenta", 300.0),
    ("pink", 330.0),
];

/// Hue of obstacles and walls (blue).
pub const OBSTACLE_HUE: f64 = 240.0;
/// Hue of targets (yellow).
pub const TARGET_HUE: f64 = 60.0;
/// Hue of robots as other robots see them (green).
pub const ROBOT_HUE: f64 = 120.0;

/// A colour as written in a file: a palette name or a hue number in [0, 360).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Colour {
    /// A hue in degrees, [0, 360).
    Hue(f64),
    /// A name from [`PALETTE`] (case-insensitive).
    Named(String),
}

impl Colour {
    /// The hue in degrees, or `None` for an unknown name or a hue outside [0, 360).
    pub fn hue(&self) -> Option<f64> {
        match self {
            Colour::Hue(h) => (h.is_finite() && (0.0..360.0).contains(h)).then_some(*h),
            Colour::Named(name) => hue_of_name(name),
        }
    }
}

/// The hue of a palette colour (case-insensitive).
pub fn hue_of_name(name: &str) -> Option<f64> {
    PALETTE
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|&(_, h)| h)
}

/// The palette name of a hue, if it has one.
pub fn name_of_hue(hue: f64) -> Option<&'static str> {
    PALETTE.iter().find(|&&(_, h)| h == hue).map(|&(n, _)| n)
}
