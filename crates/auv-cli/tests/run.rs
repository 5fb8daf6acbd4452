//! `auv run`: every built-in scenario recorded and read back; failure, interruption and
//! error paths; exit codes.

mod common;

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

use auv_core::scenario::{BUILTIN, Scenario};
use auv_record::topics;
use common::{Scratch, auv, check_messages, read, root, run_in, scratch, stderr, stdout};

/// Number of points of the scenario's output grid.
fn grid_size(s: &Scenario) -> usize {
    let t = s.spec().time;
    let step = t.step.expect("the built-in scenarios have an output grid");
    let n = ((t.end - t.start) / step).round() as usize;
    let last = t.start + n as f64 * step;
    n + 1 + usize::from(last < t.end - 1e-12 * step)
}

const SCHEMAS: [(&str, &str); 10] = [
    ("/tf", "foxglove.FrameTransform"),
    ("/auv/pose", "foxglove.PoseInFrame"),
    ("/auv/path", "foxglove.PosesInFrame"),
    ("/auv/reference_path", "foxglove.PosesInFrame"),
    ("/auv/events", "foxglove.Log"),
    ("/auv/state", "auv.State"),
    ("/auv/actuators", "auv.Actuators"),
    ("/auv/guidance", "auv.Guidance"),
    ("/auv/mission/path", "foxglove.PosesInFrame"),
    ("/auv/mission/waypoints", "foxglove.PosesInFrame"),
];

fn check_channels(rec: &common::Recording) {
    let topics: Vec<&str> = rec.channels.keys().map(String::as_str).collect();
    let mut expected = topics::ALL.to_vec();
    expected.sort_unstable();
    assert_eq!(topics, expected);
    for (topic, schema) in SCHEMAS {
        let (name, encoding, json, message_encoding) = &rec.channels[topic];
        assert_eq!(name, schema, "{topic}");
        assert_eq!(encoding, "jsonschema", "{topic}");
        assert_eq!(message_encoding, "json", "{topic}");
        assert_eq!(json["title"], *schema, "{topic}: schema title");
    }
}

#[test]
fn every_builtin_scenario_records_a_valid_file() {
    let dir = scratch("builtin");
    for (name, toml) in BUILTIN {
        let out = run_in(&dir, &["run", name]);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", stderr(&out));
        let line = stdout(&out);
        assert!(line.contains("completed at t = "), "{line}");
        assert!(line.contains("nfev"), "{line}");
        // The 6-DOF runs also report sideslip, sway/heave and the inner loop's tracking.
        let remus = name.starts_with("remus100");
        assert_eq!(line.contains("sideslip"), remus, "{line}");
        let path = dir.join(format!("{name}.mcap"));
        assert!(line.contains(&format!("{name}.mcap")), "{line}");
        let rec = read(&path);
        check_channels(&rec);
        check_messages(&rec);

        let scenario = Scenario::builtin(name).unwrap();
        let n = grid_size(&scenario);
        let states = rec.on("/auv/state");
        assert_eq!(states.len(), n, "{name}: one state per output time");
        assert_eq!(rec.on("/auv/pose").len(), n);
        let tracking = scenario.spec().reference.is_some();
        let guided = scenario.spec().mission.is_some();
        // enu → ned once, then ned → auv (and ned → auv_reference when tracking) per sample.
        assert_eq!(rec.on("/tf").len(), 1 + n * (1 + usize::from(tracking)));
        let tf0 = &rec.on("/tf")[0].json;
        assert_eq!(
            (
                tf0["parent_frame_id"].as_str(),
                tf0["child_frame_id"].as_str()
            ),
            (Some("enu"), Some("ned"))
        );
        assert!(!rec.on("/auv/path").is_empty());
        assert_eq!(rec.on("/auv/reference_path").is_empty(), !tracking);
        for p in rec.on("/auv/path") {
            assert!(p.json["poses"].as_array().unwrap().len() <= 501);
        }
        // The last path ends at the last pose.
        let last_path = rec.on("/auv/path").last().unwrap().json["poses"].clone();
        let last_pose = &rec.on("/auv/pose").last().unwrap().json["pose"];
        assert_eq!(last_path.as_array().unwrap().last().unwrap(), last_pose);

        // Grid times: the state's t matches its log time.
        let t0 = scenario.spec().time.start;
        for s in &states {
            let t = s.json["t"].as_f64().unwrap();
            assert!((s.log_time as f64 * 1e-9 - (t - t0.min(0.0))).abs() < 1e-9);
            assert_eq!(s.json["reference"].is_object(), tracking);
            // A line-of-sight run has no chained form: its errors are on /auv/guidance.
            assert_eq!(s.json["error"]["y"].is_number(), !guided, "{name}");
            assert_eq!(s.json["x"].is_object(), !guided, "{name}");
        }
        for topic in ["/auv/mission/path", "/auv/mission/waypoints"] {
            assert_eq!(rec.on(topic).len(), usize::from(guided), "{name}: {topic}");
        }
        if guided {
            let planned = &rec.on("/auv/mission/path")[0].json["poses"];
            assert!(planned.as_array().unwrap().len() > 100, "{name}");
        }
        let guidance = rec.on("/auv/guidance");
        assert_eq!(guidance.len(), if guided { n } else { 0 }, "{name}");
        for g in &guidance {
            assert!(g.json["cross_track"].is_number() && g.json["segment"].is_u64());
        }
        let t_end = states.last().unwrap().json["t"].as_f64().unwrap();
        assert!((t_end - scenario.spec().time.end).abs() < 1e-9);

        // The run's end last; before it, only leg switches (INFO) and saturation onsets.
        let events = rec.on("/auv/events");
        let (end, others) = events.split_last().unwrap();
        assert_eq!(end.json["level"], 2);
        assert!(
            end.json["message"]
                .as_str()
                .unwrap()
                .contains("run completed")
        );
        for e in others {
            let m = e.json["message"].as_str().unwrap();
            assert!(
                m.starts_with("leg ") || m.starts_with("actuators saturated"),
                "{name}: {m}"
            );
        }
        assert_eq!(
            rec.on("/auv/mission/scene").len(),
            usize::from(guided),
            "{name}"
        );
        assert!(!rec.on("/auv/scene").is_empty(), "{name}");

        let meta = &rec.metadata["scenario"];
        assert_eq!(meta["name"], *name);
        assert_eq!(meta["toml"], *toml);
        assert_eq!(meta["auv_version"], env!("CARGO_PKG_VERSION"));
        for k in ["rtol", "atol", "integrator", "time_step", "json", "source"] {
            assert!(meta.contains_key(k), "metadata {k}");
        }
        let spec: serde_json::Value = serde_json::from_str(&meta["json"]).unwrap();
        assert_eq!(spec["name"], *name);
        let result = &rec.metadata["result"];
        assert_eq!(result["status"], "completed");
        assert_eq!(result["samples"], n.to_string());
        assert!(result["nfev"].parse::<usize>().unwrap() > 0);
        let (media, data) = &rec.attachments["scenario.toml"];
        assert_eq!(media, "application/toml");
        assert_eq!(std::str::from_utf8(data).unwrap(), *toml);
        // The attachment is a scenario again.
        Scenario::from_toml_str(std::str::from_utf8(data).unwrap()).unwrap();
    }
}

#[test]
fn set_rate_and_tolerances_change_the_run() {
    let dir = scratch("set");
    let out = run_in(
        &dir,
        &[
            "run",
            "book-4.3",
            "-o",
            "short.mcap",
            "--set",
            "time.end=2",
            "--rate",
            "20",
            "--rtol",
            "1e-8",
            "--atol",
            "1e-11",
            "--quiet",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).is_empty(), "--quiet prints nothing");
    let rec = read(&dir.join("short.mcap"));
    check_messages(&rec);
    assert_eq!(rec.on("/auv/state").len(), 41);
    let meta = &rec.metadata["scenario"];
    assert_eq!(meta["rtol"], "0.00000001");
    assert_eq!(meta["atol"], "0.00000000001");
    assert_eq!(meta["time_end"], "2");
    assert!(meta["overrides"].contains("time.end=2"));
}

#[test]
fn a_singularity_exits_1_with_a_valid_file_up_to_it() {
    let dir = scratch("singular");
    let fixture = root().join("tests/scenarios/singular-compensator.toml");
    let out = run_in(&dir, &["run", fixture.to_str().unwrap(), "-o", "s.mcap"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(err.contains("singularity `zeta1_zero`"), "{err}");
    assert!(err.contains("s.mcap"), "{err}");
    assert!(stdout(&out).contains("ended early at t = "));
    let rec = read(&dir.join("s.mcap"));
    check_channels(&rec);
    check_messages(&rec);
    let states = rec.on("/auv/state");
    let scenario = Scenario::from_toml_str(&std::fs::read_to_string(&fixture).unwrap()).unwrap();
    assert!(!states.is_empty() && states.len() < grid_size(&scenario));
    let events = rec.on("/auv/events");
    let last = events.last().unwrap();
    assert_eq!(last.json["level"], 4, "ERROR");
    let msg = last.json["message"].as_str().unwrap();
    assert!(msg.contains("zeta1_zero"), "{msg}");
    // The event is at the singularity, after the last output time.
    assert!(last.log_time >= states.last().unwrap().log_time);
    let result = &rec.metadata["result"];
    assert_eq!(result["status"], "failed");
    assert_eq!(result["error_kind"], "zeta1_zero");
    assert_eq!(result["samples"], states.len().to_string());
}

fn wait_for_samples(path: &Path, child: &mut std::process::Child) {
    let start = Instant::now();
    // Chunks are written every ~1 MiB: wait until the file has data (or 20 s).
    while std::fs::metadata(path).map_or(0, |m| m.len()) < 200_000 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before the signal"
        );
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no data after 60 s"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn interrupt_with(signal: &str, name: &str) {
    let dir = scratch(name);
    let path = dir.join("long.mcap");
    let mut child = auv()
        .args([
            "run",
            "book-4.3",
            "-o",
            "long.mcap",
            "--set",
            "time.end=100000",
            "--set",
            "time.step=0.1",
        ])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_samples(&path, &mut child);
    let pid = child.id().to_string();
    let status = std::process::Command::new("kill")
        .args([signal, &pid])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert!(stderr(&out).contains("interrupted"), "{}", stderr(&out));
    assert!(stdout(&out).contains("interrupted at t = "));
    let rec = read(&path);
    check_channels(&rec);
    check_messages(&rec);
    let states = rec.on("/auv/state");
    assert!(states.len() > 100 && states.len() < 1_000_001);
    let last = rec.on("/auv/events").last().unwrap().json.clone();
    assert_eq!(last["level"], 3, "WARNING");
    assert_eq!(rec.metadata["result"]["status"], "interrupted");
    assert_eq!(rec.metadata["result"]["samples"], states.len().to_string());
}

#[test]
fn sigint_mid_run_leaves_a_valid_file() {
    interrupt_with("-INT", "sigint");
}

#[test]
fn sigterm_mid_run_leaves_a_valid_file() {
    interrupt_with("-TERM", "sigterm");
}

#[test]
fn sigint_while_no_sample_is_due_still_stops_the_run_and_leaves_a_valid_file() {
    // 10⁶ m from its reference, the 6-DOF vehicle is commanded absurd speeds and its step
    // size collapses: after a second the run is still short of its first output time after
    // t = 0, and would take minutes to fail. Ctrl-C must stop it there, not at a next sample.
    let dir = scratch("sigint-stalled");
    let path = dir.join("stalled.mcap");
    let out = common::interrupted_after_a_while(
        &dir,
        &[
            "run",
            "remus100-4.3",
            "-o",
            "stalled.mcap",
            "--set",
            "reference.origin=[-1e6,0,1]",
        ],
    );
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert!(stderr(&out).contains("interrupted"), "{}", stderr(&out));
    let rec = read(&path);
    check_channels(&rec);
    check_messages(&rec);
    let states = rec.on("/auv/state");
    assert!(states.len() <= 1, "{} samples", states.len());
    assert_eq!(rec.metadata["result"]["status"], "interrupted");
    assert_eq!(rec.metadata["result"]["samples"], states.len().to_string());
}

/// Runs a built-in scenario with `from` replaced by `to`: the output, the scenario file and its
/// scratch directory (which holds the file while the caller reads it).
fn bad_scenario(name: &str, from: &str, to: &str) -> (std::process::Output, PathBuf, Scratch) {
    let dir = scratch(name);
    let text = BUILTIN[0].1;
    assert!(text.contains(from));
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let out = run_in(&dir, &["run", path.to_str().unwrap(), "-o", "x.mcap"]);
    assert!(!dir.join("x.mcap").exists(), "no file for a bad scenario");
    (out, path, dir)
}

fn line_of(path: &Path, needle: &str) -> usize {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .position(|l| l.contains(needle))
        .unwrap()
        + 1
}

/// `err` says `path:line: key` with the line of one of `needles`.
fn located(err: &str, path: &Path, needles: &[&str], key: &str) {
    let ok = needles.iter().any(|n| {
        let l = line_of(path, n);
        err.contains(&format!("{}:{l}: {key}", path.display()))
    });
    assert!(ok, "{err}");
}

#[test]
fn malformed_toml_exits_2_naming_file_and_line() {
    let (out, path, _dir) = bad_scenario("malformed", "end = 10.0", "end = 10.0.0");
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.starts_with("auv: error: "), "{err}");
    assert!(err.contains("invalid float"), "{err}");
    // The core locates errors inside a tagged or typed table at the table's header and names
    // the table rather than the key: accept the value's line or its table's.
    located(&err, &path, &["end = 10.0.0", "[time]"], "time");
}

#[test]
fn unknown_key_exits_2_naming_it() {
    let (out, path, _dir) = bad_scenario(
        "unknown",
        "amplitude = 1.0",
        "amplitude = 1.0\nampltude = 2.0",
    );
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    let line = line_of(&path, "ampltude");
    assert!(
        err.contains(&format!(
            "{}:{line}: reference.ampltude: unknown field",
            path.display()
        )),
        "{err}"
    );
}

#[test]
fn wrong_type_exits_2_naming_it() {
    let (out, path, _dir) = bad_scenario("type", "end = 10.0", "end = \"ten\"");
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    located(&err, &path, &["\"ten\"", "[time]"], "time");
    assert!(err.contains("invalid type: string \"ten\""), "{err}");
}

#[test]
fn out_of_range_value_exits_2_naming_it() {
    let (out, path, _dir) = bad_scenario("range", "step = 0.01", "step = -0.01");
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    let line = line_of(&path, "step = -0.01");
    assert!(
        err.contains(&format!(
            "{}:{line}: time.step: -0.01 is invalid",
            path.display()
        )),
        "{err}"
    );
}

#[test]
fn bad_overrides_exit_2_naming_the_set() {
    let dir = scratch("badset");
    for (set, needle) in [
        ("time.end=abc", "--set time.end=abc: time"),
        (
            "reference.ampl=1",
            "--set reference.ampl=1: reference.ampl: unknown field",
        ),
        (
            "time.step=-1",
            "--set time.step=-1: time.step: -1 is invalid",
        ),
        ("novalue", "--set novalue: expected KEY.PATH=VALUE"),
    ] {
        let out = run_in(&dir, &["run", "book-4.3", "--set", set]);
        assert_eq!(out.status.code(), Some(2), "{set}");
        assert!(stderr(&out).contains(needle), "{set}: {}", stderr(&out));
    }
    let out = run_in(&dir, &["run", "book-4.3", "--rate", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--rate 0"), "{}", stderr(&out));
}

#[test]
fn unwritable_output_exits_2_with_a_clear_message() {
    let dir = scratch("unwritable");
    let out = run_in(&dir, &["run", "book-4.3", "-o", "/proc/nope/x.mcap"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out)
            .contains("auv: error: cannot write `/proc/nope/x.mcap`: No such file or directory"),
        "{}",
        stderr(&out)
    );
    let out = run_in(&dir, &["run", "book-4.3", "-o", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("is a directory"), "{}", stderr(&out));
}

#[test]
fn missing_scenarios_and_bad_usage_exit_2() {
    let dir = scratch("missing");
    let out = run_in(&dir, &["run", "nosuch.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("cannot read the scenario `nosuch.toml`"));
    assert!(stderr(&out).contains("caused by: No such file"));
    let out = run_in(&dir, &["run", "nosuch"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("neither a scenario file nor a built-in"));
    let out = run_in(&dir, &["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run_in(&dir, &["run"]);
    assert_eq!(out.status.code(), Some(2));
}
