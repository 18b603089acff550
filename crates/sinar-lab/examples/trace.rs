//! Scratch probe: one replicate's first phase, one robot, every iteration's controller internals
//! and world truths as a float32 .npy matrix (rows: iterations; columns listed in the .txt).
//!
//! cargo run --release -p sinar-lab --example trace -- SCRIPT REPLICATE OUT.npy

use conar::{Conar, ConarParams};
use sinar_lab::script::Script;
use sinar_proto::{ContactKind, Controller};
use sinar_world::{Environment, ObjectClass, World};
use std::io::Write;
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let script = Script::load(Path::new(&args[1])).unwrap();
    let replicate: usize = args[2].parse().unwrap();
    let out = &args[3];
    let envs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    let path = script.resolve_environment(0, &envs).unwrap();
    let env = Environment::load(&path).unwrap();
    let base = ConarParams::for_variant(sinar_lab::runner::variant_of(&script));
    let params = base
        .with_overrides(&script.controller_overrides(0), "", "script")
        .unwrap();
    let q = params.columns;
    let mut brain = Conar::new(params, script.seed_for(replicate, "controller/0")).unwrap();
    let phase = &script.phases[0];
    let pose = env.start_pose(script.start_pose(0, replicate, 0)).unwrap();
    let stream = format!("world/{}/0", phase.name);
    let mut world = World::new(&env, &[pose], script.seed_for(replicate, &stream)).unwrap();
    world.observe();
    let radius = world.robot_params().radius;
    let mut names = vec![
        "iteration",
        "x",
        "y",
        "heading",
        "contact",
        "sensor",
        "learned",
        "direction",
        "psi",
        "v",
        "dispersion",
        "acceptance",
        "rr_beta",
        "nearest_target",
    ]
    .into_iter()
    .map(String::from)
    .collect::<Vec<_>>();
    for k in 0..q {
        names.push(format!("pi_out{k}"));
    }
    for k in 0..q {
        names.push(format!("pi_proud{k}"));
    }
    for k in 0..q {
        names.push(format!("rr{k}"));
    }
    for k in 0..q {
        names.push(format!("ar{k}"));
    }
    for k in 0..q {
        names.push(format!("true{k}"));
    }
    for k in 0..q {
        names.push(format!("ci_yellow{k}"));
    }
    let cols = names.len();
    let mut data: Vec<f32> = Vec::new();
    let n = phase.iterations;
    for _ in 1..=n {
        let frame = world.frames()[0].clone();
        let command = brain.step(&frame);
        let robot = world.robots()[0].pose;
        let hits = world.scan(0).unwrap();
        let mut row = vec![0f32; cols];
        row[0] = frame.iteration as f32;
        row[1] = robot.x as f32;
        row[2] = robot.y as f32;
        row[3] = robot.heading_deg as f32;
        if let Some(c) = frame.contact {
            row[4] = match c.kind {
                ContactKind::Repulsive => 1.0,
                ContactKind::Attractive => 2.0,
            };
            row[5] = c.sensor.map_or(-1.0, |s| s as f32);
        } else {
            row[5] = -1.0;
        }
        row[6] = brain.learned_direction() as f32;
        row[7] = command.direction_deg as f32;
        let rc = brain.reasoning_control();
        row[8] = rc.psi as f32;
        row[9] = rc.v as f32;
        row[10] = brain.dispersion() as f32;
        row[11] = brain.acceptance() as f32;
        row[12] = brain.repulsion_beta() as f32;
        let p = robot.position();
        let mut nearest = f64::INFINITY;
        for o in world.objects() {
            if o.class() == ObjectClass::Attractive && o.is_present() {
                nearest = nearest.min(o.shape().disc_gap(p, radius));
            }
        }
        row[13] = nearest as f32;
        let pi = brain.proximity();
        let base = 14;
        for k in 0..q {
            row[base + k] = pi.outputs()[k] as f32;
            row[base + q + k] = pi.winners()[k].is_some_and(|j| pi.proud(k)[j]) as u8 as f32;
            row[base + 2 * q + k] = brain.repulsion().outputs()[k] as f32;
            row[base + 3 * q + k] = brain.attraction().outputs()[k] as f32;
            let group = brain.pi_wiring().group(k);
            let d = group
                .iter()
                .filter_map(|&s| hits[s].map(|h| h.distance - radius))
                .fold(f64::INFINITY, f64::min);
            row[base + 4 * q + k] = d as f32;
            let cg = brain.ci_wiring().group(k);
            let yellow = cg
                .iter()
                .filter(|&&s| (frame.colours[s] - 60.0 / 360.0).abs() < 1e-9)
                .count();
            row[base + 5 * q + k] = yellow as f32;
        }
        data.extend_from_slice(&row);
        world.step(&[command]);
    }
    let mut file = std::fs::File::create(out).unwrap();
    let header = format!(
        "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}), }}",
        n, cols
    );
    let mut header = header.into_bytes();
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(b' ');
    }
    header.push(b'\n');
    file.write_all(b"\x93NUMPY\x01\x00").unwrap();
    file.write_all(&(header.len() as u16).to_le_bytes())
        .unwrap();
    file.write_all(&header).unwrap();
    for v in &data {
        file.write_all(&v.to_le_bytes()).unwrap();
    }
    std::fs::write(format!("{out}.txt"), names.join("\n")).unwrap();
    std::fs::write(format!("{out}.controller.json"), brain.to_json()).unwrap();
}
