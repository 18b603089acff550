//! Writing an environment back as TOML: the file's layout, every robot parameter spelt out.

use super::model::{Environment, ObjectDef, StartPose, TargetRemoval};
use serde::Serialize;

#[derive(Serialize)]
struct FileOut<'a> {
    name: &'a str,
    #[serde(skip_serializing_if = "str::is_empty")]
    description: &'a str,
    size: [f64; 2],
    walls: bool,
    #[serde(skip_serializing_if = "TargetRemoval::is_default")]
    target_removal: TargetRemoval,
    robot: RobotOut<'a>,
    start: &'a [StartPose],
    object: &'a [ObjectDef],
}

#[derive(Serialize)]
struct RobotOut<'a> {
    radius: f64,
    speed: f64,
    max_speed: f64,
    range: f64,
    noise_sigma: f64,
    rays: usize,
    fov_deg: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_turn_deg: &'a Option<f64>,
}

impl Environment {
    /// The environment as TOML text; parsing it back gives an equal environment.
    pub fn to_toml_string(&self) -> String {
        let out = FileOut {
            name: &self.name,
            description: &self.description,
            size: self.size,
            walls: self.walls,
            target_removal: self.target_removal,
            robot: RobotOut {
                radius: self.robot.radius,
                speed: self.robot.speed,
                max_speed: self.robot.max_speed,
                range: self.robot.range,
                noise_sigma: self.robot.noise_sigma,
                rays: self.robot.rays,
                fov_deg: self.robot.fov_deg,
                max_turn_deg: &self.robot.max_turn_deg,
            },
            start: &self.starts,
            object: &self.objects,
        };
        toml::to_string(&out).unwrap_or_else(|e| format!("# cannot serialise: {e}\n"))
    }
}
