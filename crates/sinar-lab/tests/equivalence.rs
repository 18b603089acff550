//! Bit-identity of world + controller across performance work.
//!
//! Each case runs a session of world + CONAR for a few thousand iterations in a bundled
//! environment and hashes
//! every frame's f64 bits, every contact, every event, every command and every pose. The expected
//! fingerprints were recorded with the code before any optimisation: an optimisation that changes
//! a single bit of any output fails here. If the *model* is changed on purpose, re-record them
//! (`cargo test -p sinar-lab --test equivalence -- --nocapture` prints the new values) and say so
//! in the commit. The cases under the printed readings keep the bits recorded before the
//! default reading set changed.

use conar::{Conar, ConarParams, Readings, Variant};
use sensorimotor::{Command, SensorFrame};
use sinar_session::Session;
use sinar_world::{Environment, Event, EventKind, ObjectRef, Pose};
use std::path::PathBuf;

/// FNV-1a over 64-bit words: simple, stable across Rust versions.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn u64(&mut self, v: u64) {
        for b in v.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    fn frame(&mut self, f: &SensorFrame) {
        self.u64(f.iteration);
        for &d in &f.distances {
            self.f64(d);
        }
        for &c in &f.colours {
            self.f64(c);
        }
        match f.contact {
            None => self.u64(0),
            Some(c) => {
                self.u64(1 + c.kind as u64);
                self.u64(c.sensor.map_or(u64::MAX, |s| s as u64));
            }
        }
    }
    fn object(&mut self, o: ObjectRef) {
        let (tag, i) = match o {
            ObjectRef::Object(i) => (0, i),
            ObjectRef::Wall(i) => (1, i),
            ObjectRef::Robot(i) => (2, i),
        };
        self.u64(tag);
        self.u64(i as u64);
    }
    fn event(&mut self, e: &Event) {
        self.u64(e.iteration);
        self.u64(e.robot as u64);
        let (tag, sensor) = match e.kind {
            EventKind::RepulsiveContact { sensor } => (0, sensor),
            EventKind::AttractiveContact { sensor } => (1, sensor),
            EventKind::Capture => (2, None),
        };
        self.u64(tag);
        self.u64(sensor.map_or(u64::MAX, |s| s as u64));
        self.object(e.object);
        self.f64(e.position.0);
        self.f64(e.position.1);
    }
    fn command(&mut self, c: &Command) {
        self.f64(c.direction_deg);
        self.f64(c.velocity_delta);
        self.u64(u64::from(c.monotony));
    }
    fn pose(&mut self, p: Pose) {
        self.f64(p.x);
        self.f64(p.y);
        self.f64(p.heading_deg);
    }
}

fn load(name: &str, readings: Readings) -> Environment {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../environments")
        .join(format!("{name}.toml"));
    Environment::load_with_readings(&path, readings).unwrap_or_else(|e| panic!("{e}"))
}

/// One recorded case: its world, controllers, length and fingerprint.
struct Case {
    env: &'static str,
    variant: Variant,
    readings: Readings,
    robots: usize,
    iterations: u64,
    seed: u64,
    expected: u64,
}

/// Runs `iterations` of world + controllers (one per start pose used) and returns the
/// fingerprint.
fn fingerprint(case: &Case) -> u64 {
    let &Case {
        env: env_name,
        variant,
        readings,
        robots,
        iterations,
        seed,
        ..
    } = case;
    let env = load(env_name, readings);
    let poses: Vec<Pose> = env
        .start_poses()
        .iter()
        .take(robots)
        .map(|s| s.pose())
        .collect();
    assert_eq!(poses.len(), robots, "{env_name} has too few start poses");
    let brains: Vec<Conar> = (0..robots)
        .map(|r| {
            let params = ConarParams::with_readings(variant, readings);
            Conar::new(params, seed * 1000 + r as u64).unwrap()
        })
        .collect();
    let mut session = Session::new(&env, &poses, brains, seed).unwrap();
    let mut h = Fnv::new();
    let mut events = 0usize;
    for f in session.world().frames() {
        h.frame(f);
    }
    for _ in 0..iterations {
        session
            .step()
            .expect("in-process controllers never end a run");
        for c in session.commands() {
            h.command(c);
        }
        let world = session.world();
        for f in world.frames() {
            h.frame(f);
        }
        for e in world.events() {
            events += 1;
            h.event(e);
        }
        for r in world.robots() {
            h.pose(r.pose);
            h.f64(r.speed);
        }
    }
    for b in session.controllers() {
        h.f64(b.actuator().mean_weight());
        h.f64(b.monotony().lambda());
        h.u64(b.proximity().proud_count() as u64);
        h.u64(b.diagnostics().monotonies);
    }
    println!("{env_name} {variant} {readings}: {events} events");
    h.0
}

/// The recorded cases: under the printed readings (bits from before the default reading set
/// changed) and under the default set.
const CASES: &[Case] = &[
    Case {
        env: "simple",
        variant: Variant::Full,
        readings: Readings::Printed,
        robots: 1,
        iterations: 4000,
        seed: 1,
        expected: 0xeb636ca0e1351708,
    },
    Case {
        env: "simple",
        variant: Variant::Original,
        readings: Readings::Printed,
        robots: 1,
        iterations: 4000,
        seed: 2,
        expected: 0xc32e1f64a53c69a4,
    },
    Case {
        env: "simple",
        variant: Variant::Punishment,
        readings: Readings::Printed,
        robots: 1,
        iterations: 4000,
        seed: 3,
        expected: 0xd576d90042d63be9,
    },
    Case {
        env: "corridor",
        variant: Variant::Full,
        readings: Readings::Printed,
        robots: 1,
        iterations: 4000,
        seed: 4,
        expected: 0xe69dbe8a650dd53c,
    },
    Case {
        env: "diverse",
        variant: Variant::Full,
        readings: Readings::Printed,
        robots: 1,
        iterations: 4000,
        seed: 5,
        expected: 0x0b057a24196bb74b,
    },
    Case {
        env: "diverse",
        variant: Variant::Punishment,
        readings: Readings::Printed,
        robots: 1,
        iterations: 4000,
        seed: 6,
        expected: 0xd84ecefa13ae1292,
    },
    Case {
        env: "maze",
        variant: Variant::Full,
        readings: Readings::Printed,
        robots: 1,
        iterations: 4000,
        seed: 7,
        expected: 0xacb130a6b17cac9d,
    },
    Case {
        env: "dynamic",
        variant: Variant::Full,
        readings: Readings::Printed,
        robots: 1,
        iterations: 4000,
        seed: 8,
        expected: 0x89aa548c48628ead,
    },
    Case {
        env: "multi",
        variant: Variant::Full,
        readings: Readings::Printed,
        robots: 4,
        iterations: 3000,
        seed: 9,
        expected: 0x39bff2c888ffbd7c,
    },
    Case {
        env: "multi",
        variant: Variant::Original,
        readings: Readings::Printed,
        robots: 4,
        iterations: 2000,
        seed: 10,
        expected: 0xddc4c93ab5b4bf79,
    },
    Case {
        env: "simple",
        variant: Variant::Full,
        readings: Readings::Study,
        robots: 1,
        iterations: 4000,
        seed: 1,
        expected: 0xde49d1a20a1bc436,
    },
    Case {
        env: "simple",
        variant: Variant::Original,
        readings: Readings::Study,
        robots: 1,
        iterations: 4000,
        seed: 2,
        expected: 0x2bcdf92dcc531d26,
    },
    Case {
        env: "corridor",
        variant: Variant::Punishment,
        readings: Readings::Study,
        robots: 1,
        iterations: 4000,
        seed: 3,
        expected: 0x9687934bf4cf579a,
    },
    Case {
        env: "corridor",
        variant: Variant::Full,
        readings: Readings::Study,
        robots: 1,
        iterations: 4000,
        seed: 4,
        expected: 0xe6889d0901482622,
    },
    Case {
        env: "diverse-inner",
        variant: Variant::Full,
        readings: Readings::Study,
        robots: 1,
        iterations: 4000,
        seed: 5,
        expected: 0xa65b4f47038c5572,
    },
    Case {
        env: "diverse-inner",
        variant: Variant::Punishment,
        readings: Readings::Study,
        robots: 1,
        iterations: 4000,
        seed: 6,
        expected: 0x28d6142b4df46669,
    },
    Case {
        env: "maze",
        variant: Variant::Full,
        readings: Readings::Study,
        robots: 1,
        iterations: 4000,
        seed: 7,
        expected: 0x5a3d11cb87721ab1,
    },
    Case {
        env: "dynamic",
        variant: Variant::Full,
        readings: Readings::Study,
        robots: 1,
        iterations: 4000,
        seed: 8,
        expected: 0x6965aaaa27fd90e2,
    },
    Case {
        env: "multi",
        variant: Variant::Full,
        readings: Readings::Study,
        robots: 4,
        iterations: 3000,
        seed: 9,
        expected: 0x9e7d8696736535b3,
    },
];

#[test]
fn world_and_controller_outputs_are_bit_identical_to_the_recorded_fingerprints() {
    let mut failures = Vec::new();
    for case in CASES {
        let got = fingerprint(case);
        let Case {
            env,
            variant,
            readings,
            robots,
            expected,
            ..
        } = case;
        println!("{env} {variant} {readings} x{robots}: {got:#018x}");
        if got != *expected {
            failures.push(format!(
                "{env} {variant} {readings} x{robots}: got {got:#018x}, expected {expected:#018x}"
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "fingerprints changed:\n{}",
        failures.join("\n")
    );
}
