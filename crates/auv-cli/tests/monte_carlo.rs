//! `auv monte-carlo`: the table, the CSV, determinism, exit codes.

mod common;

use common::{run_in, scratch, stderr, stdout};

fn study(dir: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "monte-carlo",
        "book-6.1-tracking-redesign",
        "--runs",
        "6",
        "--set",
        "time.end=2",
        "-q",
    ];
    args.extend_from_slice(extra);
    run_in(dir, &args)
}

#[test]
fn compare_nominal_prints_both_studies_and_writes_the_csv() {
    let dir = scratch("mc");
    let out = study(
        &dir,
        &["--compare-nominal", "--csv", "runs.csv", "--threads", "2"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let table = stdout(&out);
    assert!(table.contains("median |e|"), "{table}");
    assert!(
        table
            .lines()
            .any(|l| l.starts_with("book-6.1-tracking-redesign "))
    );
    assert!(
        table
            .lines()
            .any(|l| l.starts_with("book-6.1-tracking-redesign-nominal"))
    );
    assert!(table.contains("robust / nominal"));
    let csv = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 12, "{csv}");
    assert!(lines[0].starts_with("scenario,run,x0"));
    let columns = lines[0].split(',').count();
    assert!(lines[1..].iter().all(|l| l.split(',').count() == columns));
    // Same seed, other thread count: the same table.
    let again = study(&dir, &["--compare-nominal", "--threads", "1"]);
    assert_eq!(stdout(&again), table);
}

#[test]
fn bad_studies_exit_2_with_a_message() {
    let dir = scratch("mc-bad");
    let out = run_in(
        &dir,
        &[
            "monte-carlo",
            "book-4.3",
            "--runs",
            "2",
            "--compare-nominal",
            "-q",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("no robust terms"), "{}", stderr(&out));
    let out = study(&dir, &["--mass-spread", "1.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("mass_spread"), "{}", stderr(&out));
    let out = run_in(&dir, &["monte-carlo", "book-4.3", "--runs", "0"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn failed_runs_exit_1_and_are_counted() {
    let dir = scratch("mc-fail");
    // Yaw spread across ψ = π/2 (cos ψ cos θ = 0) from a start near it.
    let out = run_in(
        &dir,
        &[
            "monte-carlo",
            "book-4.4",
            "--runs",
            "8",
            "--set",
            "time.end=1",
            "--set",
            "initial.chained=[0.0, 8.0, 1.0, 0.0, 0.0, 0.0]",
            "--spread-attitude",
            "0.5",
            "-q",
        ],
    );
    let table = stdout(&out);
    let row = table.lines().nth(1).unwrap_or_default().to_owned();
    let failed: usize = row
        .split_whitespace()
        .nth(2)
        .and_then(|f| f.parse().ok())
        .unwrap_or(usize::MAX);
    assert!(failed > 0 && failed < 8, "{table}{}", stderr(&out));
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn sigint_stops_the_study_and_keeps_its_table_and_csv() {
    // Runs whose step size collapses (10⁶ m from the reference on the 6-DOF model): without
    // Ctrl-C reaching them, the study would take many minutes.
    let dir = scratch("mc-sigint");
    let out = common::interrupted_after_a_while(
        &dir,
        &[
            "monte-carlo",
            "remus100-4.3",
            "--runs",
            "4",
            "--threads",
            "2",
            "--set",
            "reference.origin=[-1e6,0,1]",
            "--csv",
            "runs.csv",
            "-q",
        ],
    );
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("interrupted; 0 of 4 runs completed"),
        "{}",
        stderr(&out)
    );
    assert!(stdout(&out).contains("median |e|"));
    let csv = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(csv.contains("interrupted"), "{csv}");
}
