//! `auv scenarios`, `auv inspect`, `auv export`, `--help`.

mod common;

use auv_core::scenario::{BUILTIN, Scenario};
use common::{run_in, scratch, stderr, stdout};

#[test]
fn scenarios_lists_the_builtins_with_descriptions() {
    let out = run_in(&scratch("list"), &["scenarios"]);
    assert_eq!(out.status.code(), Some(0));
    let text = stdout(&out);
    assert_eq!(text.lines().count(), BUILTIN.len());
    for (name, _) in BUILTIN {
        let line = text.lines().find(|l| l.starts_with(name)).unwrap();
        let scenario = Scenario::builtin(name).unwrap();
        let description = &scenario.spec().description;
        assert!(line.ends_with(description.as_str()), "{line}");
    }
}

#[test]
fn scenarios_show_prints_a_scenario_that_runs() {
    let dir = scratch("show");
    let out = run_in(&dir, &["scenarios", "show", "book-4.3"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(stdout(&out), BUILTIN[0].1);
    std::fs::write(dir.join("my.toml"), stdout(&out)).unwrap();
    let out = run_in(
        &dir,
        &[
            "run",
            "my.toml",
            "--set",
            "time.end=0.5",
            "-o",
            "my.mcap",
            "-q",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let out = run_in(&dir, &["scenarios", "show", "book"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("several"));
}

#[test]
fn every_help_reads_with_an_example() {
    let dir = scratch("help");
    for args in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["scenarios", "--help"],
        vec!["scenarios", "show", "--help"],
        vec!["inspect", "--help"],
        vec!["export", "--help"],
        vec!["help", "run"],
    ] {
        let out = run_in(&dir, &args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        let text = stdout(&out);
        assert!(text.contains("Usage: auv"), "{args:?}: {text}");
        assert!(text.contains("Example"), "{args:?}: {text}");
    }
    let text = stdout(&run_in(&dir, &["run", "--help"]));
    for flag in ["--output", "--set", "--rtol", "--atol", "--rate", "--quiet"] {
        assert!(text.contains(flag), "{flag}");
    }
    let text = stdout(&run_in(&dir, &["--help"]));
    assert!(text.contains("Exit codes"));
    let out = run_in(&dir, &["--version"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(stdout(&out).contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn inspect_shows_channels_counts_scenario_and_result() {
    let dir = scratch("inspect");
    let out = run_in(
        &dir,
        &[
            "run",
            "book-4.4",
            "-o",
            "r.mcap",
            "--set",
            "time.end=1",
            "-q",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let out = run_in(&dir, &["inspect", "r.mcap"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    for needle in [
        "finalized, CRCs valid",
        "scenario:  book-4.4-dynamic-feedback",
        "0.000 s … 1.000 s",
        "attachment: scenario.toml",
        "result:    completed",
        "final error: {",
        "scenario TOML",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    let state = text
        .lines()
        .find(|l| l.trim_start().starts_with("/auv/state"))
        .unwrap();
    assert!(
        state.contains("auv.State (json)") && state.contains(" 101 messages"),
        "{state}"
    );
    // A truncated file is an error, not a partial report.
    let bytes = std::fs::read(dir.join("r.mcap")).unwrap();
    std::fs::write(dir.join("cut.mcap"), &bytes[..bytes.len() / 2]).unwrap();
    let out = run_in(&dir, &["inspect", "cut.mcap"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("cannot read the recording"),
        "{}",
        stderr(&out)
    );
    let out = run_in(&dir, &["inspect", "nope.mcap"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn export_writes_flat_csv_columns() {
    let dir = scratch("export");
    let out = run_in(
        &dir,
        &[
            "run",
            "book-4.3",
            "-o",
            "r.mcap",
            "--set",
            "time.end=1",
            "-q",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let out = run_in(&dir, &["export", "r.mcap", "--csv", "csv"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let state = std::fs::read_to_string(dir.join("csv/auv_state.csv")).unwrap();
    let mut lines = state.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "log_time_ns",
        "t",
        "q.x",
        "q.y",
        "q.z",
        "q.roll",
        "q.pitch",
        "q.yaw",
        "v.v_x",
        "x.x1",
        "u.u4",
        "reference.q.y",
        "error.x",
        "error.y",
        "error.position",
        "error.chained.x6",
        "error.input.u1",
    ] {
        assert!(header.contains(&col), "{col} in {header:?}");
    }
    assert_eq!(header[0], "log_time_ns");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 101);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let t = header.iter().position(|c| *c == "t").unwrap();
    assert_eq!(rows[100][t].parse::<f64>().unwrap(), 1.0);
    for f in ["tf.csv", "auv_pose.csv", "auv_events.csv"] {
        assert!(dir.join("csv").join(f).exists(), "{f}");
    }
    assert!(
        !dir.join("csv/auv_path.csv").exists(),
        "paths only with --paths"
    );
    let events = std::fs::read_to_string(dir.join("csv/auv_events.csv")).unwrap();
    assert!(events.lines().next().unwrap().contains("level"));
    let out = run_in(&dir, &["export", "r.mcap", "--csv", "csv2", "--paths"]);
    assert_eq!(out.status.code(), Some(0));
    let path = std::fs::read_to_string(dir.join("csv2/auv_path.csv")).unwrap();
    assert!(
        path.lines()
            .next()
            .unwrap()
            .starts_with("log_time_ns,message,pose,position.x")
    );
}

#[test]
fn the_foxglove_layout_plots_fields_that_exist() {
    let layout: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(common::root().join("examples/foxglove/auv-layout.json")).unwrap(),
    )
    .unwrap();
    let schemas = [
        ("/auv/state.", auv_record::schemas::STATE),
        ("/auv/actuators.", auv_record::schemas::ACTUATORS),
        ("/auv/guidance.", auv_record::schemas::GUIDANCE),
    ];
    let mut n = 0;
    for (id, panel) in layout["configById"].as_object().unwrap() {
        let Some(paths) = panel["paths"].as_array() else {
            continue;
        };
        for p in paths {
            let path = p["value"].as_str().unwrap();
            let (field, def) = schemas
                .iter()
                .find_map(|(prefix, def)| path.strip_prefix(prefix).map(|f| (f, def)))
                .unwrap_or_else(|| panic!("{id}: {path}"));
            let schema: serde_json::Value = serde_json::from_str(def.data).unwrap();
            let mut s = &schema;
            for part in field.split('.') {
                s = &s["properties"][part];
                assert!(s.is_object(), "{id}: {path} is not in {}", def.name);
            }
            assert_eq!(s["type"], "number", "{path}");
            n += 1;
        }
    }
    assert!(n >= 10);
    // Every topic the layout names is recorded.
    let topics = auv_record::topics::ALL;
    for t in layout["configById"]["3D!auv"]["topics"]
        .as_object()
        .unwrap()
        .keys()
    {
        assert!(topics.contains(&t.as_str()), "{t}");
    }
}
