//! Every iteration of one replicate's first phase (robot 0), as a float32 `.npy` matrix for
//! numpy: the pose, the contact, the learned and sent directions, the reasoning control's state,
//! and per PI column the winner's output, whether it is proud, RR's and AR's outputs, the true
//! distance to the nearest object the column's sensors see, and how many of its colour sensors
//! see the target colour. The column names go to `OUT.txt`, the controller's final state to
//! `OUT.controller.json`. A researcher's probe for "which neuron fired, why, how far from what";
//! the run summaries carry the same figures aggregated (`sinar_lab::probe`).
//!
//! ```sh
//! cargo run --release -p sinar-lab --example trace -- experiments/table-5.2.toml 0 out.npy
//! ```

use conar::Conar;
use sensorimotor::ContactKind;
use sinar_lab::probe::nearest_in_view;
use sinar_script::plan::ScriptPlan;
use sinar_script::script::Script;
use std::io::Write;
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, script, replicate, out] = &args[..] else {
        return Err("usage: trace SCRIPT REPLICATE OUT.npy".into());
    };
    let script = Script::load(Path::new(script))?;
    let replicate: usize = replicate.parse()?;
    let environments = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    let plan = ScriptPlan::new(&script, &environments)?;
    let brain = plan.new_controller(0, replicate, 0)?;
    let q = brain.params().columns;
    let mut session = plan.session(0, replicate, &[0], vec![brain])?;
    let mut names: Vec<String> = [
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
    .map(String::from)
    .to_vec();
    for prefix in ["pi_out", "pi_proud", "rr", "ar", "true", "ci_yellow"] {
        names.extend((0..q).map(|k| format!("{prefix}{k}")));
    }
    let iterations = script.phases[0].iterations as usize;
    let mut data: Vec<f32> = Vec::with_capacity(iterations * names.len());
    let yellow = sinar_world::palette::TARGET_HUE / 360.0;
    // The frame the controller answers and its true ranges, kept across the step that answers it.
    let mut frame = session.world().frames()[0].clone();
    let mut ranges: Vec<f64> = Vec::new();
    for _ in 0..iterations {
        frame.clone_from(&session.world().frames()[0]);
        ranges.clear();
        ranges.extend_from_slice(session.world().true_ranges(0));
        session.step().map_err(|e| e.to_string())?;
        let world = session.world();
        let brain: &Conar = &session.controllers()[0];
        let pose = world.robots()[0].pose;
        let radius = world.robot_params().radius;
        let (contact, sensor) = match frame.contact {
            Some(c) => (
                match c.kind {
                    ContactKind::Repulsive => 1.0,
                    ContactKind::Attractive => 2.0,
                },
                c.sensor.map_or(-1.0, |s| s as f64),
            ),
            None => (0.0, -1.0),
        };
        let control = brain.reasoning_control();
        let row = [
            frame.iteration as f64,
            pose.x,
            pose.y,
            pose.heading_deg,
            contact,
            sensor,
            brain.learned_direction(),
            brain.direction(),
            control.psi as f64,
            control.v as f64,
            brain.dispersion(),
            brain.acceptance(),
            brain.repulsion_beta(),
            world.nearest_target_gap(0),
        ];
        let pi = brain.proximity();
        let mut push =
            |values: &mut dyn Iterator<Item = f64>| data.extend(values.map(|v| v as f32));
        push(&mut row.into_iter());
        push(&mut pi.outputs().iter().copied());
        push(
            &mut (0..q)
                .map(|k| f64::from(u8::from(pi.winners()[k].is_some_and(|j| pi.proud(k)[j])))),
        );
        push(&mut brain.repulsion().outputs().iter().copied());
        push(&mut brain.attraction().outputs().iter().copied());
        push(&mut (0..q).map(|k| nearest_in_view(brain, &ranges, radius, k)));
        push(&mut (0..q).map(|k| {
            brain
                .ci_wiring()
                .group(k)
                .iter()
                .filter(|&&s| frame.colours[s] == yellow)
                .count() as f64
        }));
    }
    write_npy(out, iterations, names.len(), &data)?;
    std::fs::write(format!("{out}.txt"), names.join("\n"))?;
    let brain: &Conar = &session.controllers()[0];
    std::fs::write(format!("{out}.controller.json"), brain.to_json())?;
    Ok(())
}

/// A little-endian float32 matrix in numpy's `.npy` format (version 1.0).
fn write_npy(path: &str, rows: usize, cols: usize, data: &[f32]) -> std::io::Result<()> {
    let mut header =
        format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({rows}, {cols}), }}")
            .into_bytes();
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(b' ');
    }
    header.push(b'\n');
    let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
    file.write_all(b"\x93NUMPY\x01\x00")?;
    file.write_all(&(header.len() as u16).to_le_bytes())?;
    file.write_all(&header)?;
    for v in data {
        file.write_all(&v.to_le_bytes())?;
    }
    file.flush()
}
