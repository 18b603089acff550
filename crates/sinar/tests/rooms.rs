//! `sinar rooms`: draws a family's rooms as environment files and a contact sheet.

use std::process::Command;

#[test]
fn rooms_writes_files_that_parse_and_a_sheet() {
    let dir = std::env::temp_dir().join(format!("sinar-rooms-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_sinar"))
        .args(["rooms", "rich", "--count", "3", "--seed", "1", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 3, "{files:?}");
    for (i, f) in files.iter().enumerate() {
        assert!(f.ends_with(format!("rich-s1-{i:03}.toml")), "{f:?}");
        let env = sinar_world::Environment::load(f).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(env.start_poses().len(), 2);
    }
    let sheet = std::fs::read(dir.join("sheet.png")).unwrap();
    assert!(sheet.starts_with(b"\x89PNG"));

    // An unknown family and a broken family file are refused with the reason.
    let out = Command::new(env!("CARGO_BIN_EXE_sinar"))
        .args(["rooms", "cave", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown family"));
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "family = \"rich\"\nattempts = 5\nwidht = [1, 2]\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sinar"))
        .args(["rooms", "rich", "--family-file"])
        .arg(&bad)
        .arg("-o")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:3:1"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
