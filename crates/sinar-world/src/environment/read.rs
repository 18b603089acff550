//! Reading an environment: the text through serde into the raw file, then validation.

use super::error::{EnvironmentError, Source};
use super::model::Environment;
use super::raw::RawFile;
use super::validate::{Placement, validate};
use sensorimotor::Readings;
use std::path::Path;

impl Environment {
    /// Reads and validates an environment file; what it leaves out takes the default reading
    /// set's values.
    pub fn load(path: impl AsRef<Path>) -> Result<Environment, EnvironmentError> {
        Environment::load_with_readings(path, Readings::default())
    }

    /// Reads and validates an environment file; the robot's range and noise and the target
    /// removal it leaves out take the values of `readings`.
    pub fn load_with_readings(
        path: impl AsRef<Path>,
        readings: Readings,
    ) -> Result<Environment, EnvironmentError> {
        let path = path.as_ref();
        let source_name = path.display().to_string();
        let text = toml_locate::read_text(path).map_err(|e| EnvironmentError::Io {
            source_name: source_name.clone(),
            message: e.to_string(),
        })?;
        Environment::from_toml_str_with_readings(&text, &source_name, readings)
    }

    /// Parses and validates environment text; `source_name` names it in error messages.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Environment, EnvironmentError> {
        Environment::from_toml_str_with_readings(text, source_name, Readings::default())
    }

    /// [`Environment::from_toml_str`] with what the text leaves out taken from `readings`.
    pub fn from_toml_str_with_readings(
        text: &str,
        source_name: &str,
        readings: Readings,
    ) -> Result<Environment, EnvironmentError> {
        let source = Source::new(text, source_name);
        let raw: RawFile = toml::from_str(text).map_err(|e| source.toml_error(&e))?;
        validate(&source, raw, readings, &mut Placement::Refuse)
    }

    /// Parses and validates environment text for an editor: problems of placement (a robot
    /// outside the room or inside an object, a moving object touching something at the start,
    /// start poses missing or sharing a name) do not refuse it; they come back, in file order,
    /// beside the environment that holds them, to be fixed in the editor. Any other problem
    /// refuses the text as [`Environment::from_toml_str`] does.
    pub fn from_toml_str_for_editing(
        text: &str,
        source_name: &str,
    ) -> Result<(Environment, Vec<EnvironmentError>), EnvironmentError> {
        let source = Source::new(text, source_name);
        let raw: RawFile = toml::from_str(text).map_err(|e| source.toml_error(&e))?;
        let mut placement = Placement::Collect(Vec::new());
        let env = validate(&source, raw, Readings::default(), &mut placement)?;
        let Placement::Collect(problems) = placement else {
            unreachable!("collecting")
        };
        Ok((env, problems))
    }

    /// Re-validates after edits by writing the environment out and reading it back.
    pub fn check(&self) -> Result<(), EnvironmentError> {
        Environment::from_toml_str(&self.to_toml_string(), &self.source_name).map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROBOT_IN_A_BOX: &str = "size = [100, 100]\n\n[[start]]\nname = \"a\"\nx = 50\ny = 50\n\n[[object]]\nshape = \"disc\"\ncentre = [50, 50]\nradius = 10\n";

    #[test]
    fn an_editor_opens_a_robot_inside_an_object_and_is_told_why() {
        let strict = Environment::from_toml_str(ROBOT_IN_A_BOX, "box.toml").unwrap_err();
        let (env, problems) = Environment::from_toml_str_for_editing(ROBOT_IN_A_BOX, "box.toml")
            .expect("placement problems do not refuse the file");
        assert_eq!(problems, vec![strict.clone()]);
        assert!(
            strict
                .to_string()
                .contains("box.toml:5:5: field `start[0]`"),
            "{strict}"
        );
        assert_eq!((env.start_poses().len(), env.objects().len()), (1, 1));
        assert!(
            env.check().is_err(),
            "the environment still holds the problem"
        );
    }

    #[test]
    fn an_editor_still_refuses_what_it_cannot_hold() {
        for text in [
            "size = [100",
            "size = [0, 100]\n",
            &ROBOT_IN_A_BOX.replace("radius = 10", "radius = -1"),
        ] {
            assert!(
                Environment::from_toml_str_for_editing(text, "bad.toml").is_err(),
                "{text}"
            );
        }
    }
}
