//! Every bundled environment renders, and its pictures land where `SINAR_RENDER_DIR` says
//! (default: the system temp directory) for a look.

use sinar_render::{ContactMark, RenderOptions, Scene, render_environment};
use sinar_world::{Environment, EventKind, MotorCommand, World};
use std::path::PathBuf;

#[test]
fn every_bundled_environment_renders() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    let out = std::env::var_os("SINAR_RENDER_DIR").map_or_else(
        || std::env::temp_dir().join("sinar-render-bundled"),
        PathBuf::from,
    );
    std::fs::create_dir_all(&out).unwrap();
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let env = Environment::load(&path).unwrap();
        let scene = render_environment(&env, RenderOptions::default()).unwrap();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        scene.save_png(out.join(format!("{name}.png"))).unwrap();
        assert!(scene.pixmap().width() >= 450);
        count += 1;

        // A short run drawn like the batch runner's final.png.
        let poses: Vec<_> = env.start_poses().iter().map(|s| s.pose()).collect();
        let poses = if name == "multi" {
            poses
        } else {
            poses[..1].to_vec()
        };
        let mut world = World::new(&env, &poses, 1).unwrap();
        let mut trail = Vec::new();
        let mut marks = Vec::new();
        for i in 0..3000u32 {
            let turn = if i % 200 < 20 { 4.0 } else { 0.0 };
            world.step(&vec![MotorCommand::turn(turn); poses.len()]);
            let p = world.robots()[0].pose;
            trail.push((p.x, p.y));
            for e in world.events() {
                match e.kind {
                    EventKind::RepulsiveContact { .. } => {
                        marks.push((e.position.0, e.position.1, ContactMark::Repulsive))
                    }
                    EventKind::AttractiveContact { .. } => {
                        marks.push((e.position.0, e.position.1, ContactMark::Attractive))
                    }
                    EventKind::Capture => {}
                }
            }
        }
        let mut scene = Scene::for_world(&world, RenderOptions::default()).unwrap();
        scene
            .draw_world(&world)
            .draw_trajectory(&trail)
            .draw_contacts(&marks);
        scene.save_png(out.join(format!("{name}-run.png"))).unwrap();
    }
    assert_eq!(count, 7);
}
