//! The repository's environments built into the app: in the page, its only files (the File
//! menu lists them); natively, a test checks them against the folder.

/// The repository's environments, as `environments/NAME.toml`: the page's own files (built in
/// natively too, where a test checks the list against the folder).
pub const BUNDLED: &[(&str, &str)] = &[
    (
        "environments/corridor.toml",
        include_str!("../../../environments/corridor.toml"),
    ),
    (
        "environments/diverse-inner.toml",
        include_str!("../../../environments/diverse-inner.toml"),
    ),
    (
        "environments/diverse.toml",
        include_str!("../../../environments/diverse.toml"),
    ),
    (
        "environments/dynamic.toml",
        include_str!("../../../environments/dynamic.toml"),
    ),
    (
        "environments/maze.toml",
        include_str!("../../../environments/maze.toml"),
    ),
    (
        "environments/multi.toml",
        include_str!("../../../environments/multi.toml"),
    ),
    (
        "environments/simple.toml",
        include_str!("../../../environments/simple.toml"),
    ),
];

#[cfg(test)]
mod tests {
    use super::BUNDLED;

    #[test]
    fn every_environment_of_the_repository_is_bundled_as_it_is() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../environments");
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".toml"))
            .map(|n| format!("environments/{n}"))
            .collect();
        names.sort();
        let bundled: Vec<&str> = BUNDLED.iter().map(|(p, _)| *p).collect();
        assert_eq!(bundled, names);
        for (path, text) in BUNDLED {
            let on_disk = std::fs::read_to_string(format!("{dir}/../{path}")).unwrap();
            assert_eq!(*text, on_disk, "{path}");
        }
    }
}
