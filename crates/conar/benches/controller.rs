//! `cargo bench -p conar`: one controller step per variant, on synthetic frames with a contact
//! now and then, with divan.

use conar::{Conar, ConarParams, Variant};
use sensorimotor::{Contact, ContactKind, Controller, SensorFrame};

fn main() {
    divan::main();
}

/// 512 frames: smooth random distance fields, two hues, a repulsive contact every 50th frame.
fn frames() -> Vec<SensorFrame> {
    let mut s = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..512u64)
        .map(|n| {
            let mut f = SensorFrame::empty(67);
            f.iteration = n + 1;
            let (centre, width) = (next() * 67.0, 3.0 + next() * 10.0);
            for i in 0..67 {
                let d = (i as f64 - centre) / width;
                f.distances[i] = (1.0 - (-d * d).exp() * next()).clamp(0.0, 1.0);
                f.colours[i] = if f.distances[i] < 1.0 {
                    240.0 / 360.0
                } else {
                    0.0
                };
            }
            if n % 50 == 49 {
                f.contact = Some(Contact {
                    kind: ContactKind::Repulsive,
                    sensor: Some(centre as usize),
                });
            }
            f
        })
        .collect()
}

#[divan::bench(args = ["original", "punishment", "full"])]
fn step(bencher: divan::Bencher, variant: &str) {
    let variant: Variant = variant.parse().unwrap();
    let frames = frames();
    let mut brain = Conar::new(ConarParams::for_variant(variant), 3).unwrap();
    let mut i = 0;
    bencher.bench_local(|| {
        i += 1;
        brain.step(&frames[i % frames.len()])
    });
}
