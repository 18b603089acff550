//! The file as serde reads it: every field that validation may blame keeps its byte span
//! (`toml::Spanned`), so that an error can name its line, column and field.

use super::model::{Motion, TargetRemoval};
use crate::palette::Colour;
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFile {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) size: Spanned<Vec<f64>>,
    /// Default: walls.
    pub(super) walls: Option<bool>,
    pub(super) target_removal: Option<TargetRemoval>,
    pub(super) robot: Option<RawRobot>,
    #[serde(default)]
    pub(super) start: Vec<Spanned<RawStart>>,
    #[serde(default)]
    pub(super) object: Vec<Spanned<RawObject>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRobot {
    pub(super) radius: Option<Spanned<f64>>,
    pub(super) speed: Option<Spanned<f64>>,
    pub(super) max_speed: Option<Spanned<f64>>,
    pub(super) range: Option<Spanned<f64>>,
    pub(super) noise_sigma: Option<Spanned<f64>>,
    pub(super) rays: Option<Spanned<i64>>,
    pub(super) fov_deg: Option<Spanned<f64>>,
    pub(super) max_turn_deg: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawStart {
    pub(super) name: Spanned<String>,
    pub(super) x: Spanned<f64>,
    pub(super) y: Spanned<f64>,
    #[serde(default)]
    pub(super) heading_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObject {
    pub(super) name: Option<String>,
    pub(super) shape: Spanned<String>,
    pub(super) centre: Option<Spanned<Vec<f64>>>,
    pub(super) size: Option<Spanned<Vec<f64>>>,
    pub(super) radius: Option<Spanned<f64>>,
    pub(super) sides: Option<Spanned<i64>>,
    pub(super) vertices: Option<Spanned<Vec<Vec<f64>>>>,
    pub(super) rotation_deg: Option<Spanned<f64>>,
    pub(super) class: Option<Spanned<String>>,
    pub(super) colour: Option<Spanned<Colour>>,
    pub(super) touches_to_capture: Option<Spanned<i64>>,
    pub(super) motion: Option<Spanned<Motion>>,
}
