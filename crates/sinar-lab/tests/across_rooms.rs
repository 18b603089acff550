//! `sinar reproduce --rooms`: the experiments again in rooms drawn from the text, judged room by
//! room, with figures that follow from each room's own summary.

mod common;

use common::{repo, scratch};
use sinar_script::Metric;

use sinar_lab::across_rooms::RoomOptions;
use sinar_lab::reproduce::{ReproduceOptions, reproduce};
use sinar_lab::runner::RunOptions;
use sinar_lab::summary::ExperimentSummary;
use sinar_world::Environment;
use std::path::Path;

fn options(out: &Path) -> ReproduceOptions {
    ReproduceOptions {
        run: RunOptions {
            out_dir: out.to_path_buf(),
            environments_dir: repo().join("environments"),
            jobs: 2,
            resume: false,
            quiet: true,
            pictures: false,
        },
        experiments_dir: repo().join("experiments"),
        scale: 0.01,
        report: out.join("reproduction.md"),
        command: "test".into(),
        only: ["table-4.1", "table-5.1", "table-5.2", "table-6.2"]
            .map(String::from)
            .to_vec(),
        rooms: Some(RoomOptions {
            count: 2,
            seed: 2,
            replicates: 2,
        }),
        printed: false,
        controller: toml::Table::new(),
        rooms_only: false,
    }
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// A room's mean of `metric` in its experiment's reference phase, from its summary.json.
fn room_mean(out: &Path, experiment: &str, room: usize, metric: Metric) -> f64 {
    let path = out
        .join(format!("{experiment}.room-{room:02}"))
        .join("summary.json");
    let summary = ExperimentSummary::read(&path).unwrap();
    let values = &summary.main_phase().unwrap().metric(metric).unwrap().values;
    assert_eq!(values.len(), 2, "two runs per room");
    mean(values)
}

#[test]
fn every_experiment_runs_in_each_drawn_room_and_the_report_follows_from_their_summaries() {
    let out = scratch("across-rooms");
    reproduce(&options(&out)).unwrap();
    let report = std::fs::read_to_string(out.join("reproduction.md")).unwrap();
    let section = report
        .split("## Across generated rooms")
        .nth(1)
        .expect("an across-rooms section");

    // Claim 2 needs Tables 5.1 and 5.2, both run: it was judged in both rooms.
    let claim2 = section
        .lines()
        .find(|l| l.starts_with("| 2. "))
        .expect("claim 2's row");
    assert!(claim2.contains(" of 2 |"), "{claim2}");

    // With two rooms the median across rooms is the mean of the two rooms' means.
    let [a, b] = [0, 1].map(|k| room_mean(&out, "table-5.1", k, Metric::Collisions));
    let median = (a + b) / 2.0;
    let row = section
        .lines()
        .find(|l| l.starts_with("| 5.1 | collisions |"))
        .expect("Table 5.1's collisions row");
    assert!(
        row.contains(&format!("| {median:.1} [")),
        "{row} (rooms: {a}, {b})"
    );

    // A chapter 6 experiment trains in rich room k and is tested in corridor room k, each with
    // the robot of the room it stands in for (the default readings' range 70).
    for k in 0..2 {
        let folder = out.join("rooms").join(format!("table-6.2.room-{k:02}"));
        let train = Environment::load(folder.join("train.toml")).unwrap();
        let test = Environment::load(folder.join("test.toml")).unwrap();
        let bundled = Environment::load(repo().join("environments/corridor.toml")).unwrap();
        assert_eq!(test.robot_params(), bundled.robot_params());
        assert_eq!(test.robot_params().range, 70.0);
        assert!(
            train.objects().len() > test.objects().len(),
            "rich vs corridor"
        );
        assert_ne!(
            test.objects(),
            bundled.objects(),
            "a drawn corridor, not the bundled one"
        );
    }
    let first = std::fs::read(out.join("rooms/table-6.2.room-00/test.toml")).unwrap();
    let second = std::fs::read(out.join("rooms/table-6.2.room-01/test.toml")).unwrap();
    assert_ne!(first, second, "two rooms, two drawings");

    // The same command elsewhere draws the same rooms and writes the same section.
    let again = scratch("across-rooms-again");
    reproduce(&options(&again)).unwrap();
    let report_again = std::fs::read_to_string(again.join("reproduction.md")).unwrap();
    assert_eq!(
        report_again
            .split("## Across generated rooms")
            .nth(1)
            .map(|s| s.replace(again.to_str().unwrap(), "")),
        Some(section.replace(out.to_str().unwrap(), ""))
    );
    assert_eq!(
        std::fs::read(again.join("rooms/table-6.2.room-00/test.toml")).unwrap(),
        first
    );
    for dir in [out, again] {
        std::fs::remove_dir_all(dir).unwrap();
    }
}

/// `--controller` overrides reach every run, in the bundled rooms and in the drawn ones.
#[test]
fn controller_overrides_reach_every_run() {
    let out = scratch("across-rooms-overrides");
    let mut opts = options(&out);
    opts.only = vec!["table-5.2".into()];
    opts.rooms = Some(RoomOptions {
        count: 1,
        seed: 2,
        replicates: 1,
    });
    opts.controller = "extensions.symmetric_learning.enabled = true"
        .parse()
        .unwrap();
    sinar_lab::reproduce::reproduce(&opts).unwrap();
    // With `rooms_only`, the drawn rooms' runs alone, and the same bytes.
    let only = scratch("across-rooms-overrides-only");
    let mut rooms_only = ReproduceOptions {
        run: RunOptions {
            out_dir: only.clone(),
            ..opts.run.clone()
        },
        report: only.join("reproduction.md"),
        rooms_only: true,
        ..opts.clone()
    };
    sinar_lab::reproduce::reproduce(&rooms_only).unwrap();
    assert!(!only.join("table-5.2").exists(), "no bundled-room runs");
    let room_run = "table-5.2.room-00/run-000/events.csv";
    assert_eq!(
        std::fs::read(out.join(room_run)).unwrap(),
        std::fs::read(only.join(room_run)).unwrap()
    );
    rooms_only.rooms = None;
    assert!(sinar_lab::reproduce::reproduce(&rooms_only).is_err());
    for dir in ["table-5.2/run-000", "table-5.2.room-00/run-000"] {
        let state = std::fs::read_to_string(out.join(dir).join("controller.json")).unwrap();
        let state: serde_json::Value = serde_json::from_str(&state).unwrap();
        let brain = &state["controller"];
        assert_eq!(
            brain["params"]["extensions"]["symmetric_learning"]["enabled"], true,
            "{dir}"
        );
        let events = brain["diagnostics"]["extensions"]["symmetric_events"]
            .as_u64()
            .unwrap();
        assert!(events > 0, "{dir}: {events}");
    }
}
