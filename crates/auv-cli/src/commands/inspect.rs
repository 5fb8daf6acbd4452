//! `auv inspect FILE.mcap`: channels, message counts, time range, scenario and result.

use std::collections::BTreeMap;
use std::fmt::Write;

use auv_record::{ATTACHMENT_SCENARIO, METADATA_RESULT, METADATA_SCENARIO};

use crate::args::InspectArgs;
use crate::error::CliError;
use crate::exit::ExitStatus;
use crate::printer::Printer;
use crate::reader;

#[derive(Default)]
struct Counts {
    messages: u64,
    first: Option<u64>,
    last: u64,
}

fn secs(ns: u64) -> String {
    format!("{:.3} s", ns as f64 * 1e-9)
}

/// Prints what the recording holds.
pub fn inspect(args: &InspectArgs) -> Result<ExitStatus, CliError> {
    let mut counts: BTreeMap<u16, Counts> = BTreeMap::new();
    let contents = reader::read(&args.file, |_, header, _| {
        let c = counts.entry(header.channel_id).or_default();
        c.messages += 1;
        c.first.get_or_insert(header.log_time);
        c.last = c.last.max(header.log_time);
        Ok(())
    })?;
    let size = std::fs::metadata(&args.file).map_or(0, |m| m.len());
    let mut out = String::new();
    let _ = writeln!(
        out,
        "file:      {} ({size} bytes; finalized, CRCs valid)",
        args.file.display()
    );
    let scenario = contents.metadata(METADATA_SCENARIO);
    if let Some(m) = scenario {
        let get = |k: &str| m.get(k).map_or("?", String::as_str);
        let _ = writeln!(out, "scenario:  {} — {}", get("name"), get("description"));
        let _ = writeln!(
            out,
            "recorded:  auv {}, {}, rtol = {}, atol = {}, output step = {}",
            get("auv_version"),
            get("integrator"),
            get("rtol"),
            get("atol"),
            get("time_step")
        );
        if let Some(src) = m.get("source") {
            let o = m.get("overrides").map_or("", String::as_str);
            let _ = writeln!(
                out,
                "source:    {src}{}",
                if o.is_empty() {
                    String::new()
                } else {
                    format!(" with --set {o}")
                }
            );
        }
    }
    if let Some(s) = &contents.statistics {
        let _ = writeln!(
            out,
            "time:      {} … {} (simulation time), {} messages",
            secs(s.message_start_time),
            secs(s.message_end_time),
            s.message_count
        );
    }
    let _ = writeln!(out, "channels:");
    let width = contents
        .channels
        .values()
        .map(|c| c.topic.len())
        .max()
        .unwrap_or(0);
    let schemas: Vec<String> = contents
        .channels
        .values()
        .map(|c| format!("{} ({})", c.schema, c.encoding))
        .collect();
    let swidth = schemas.iter().map(String::len).max().unwrap_or(0);
    for ((id, c), schema) in contents.channels.iter().zip(&schemas) {
        let n = counts.get(id);
        let range = n
            .and_then(|n| n.first.map(|f| format!("{} … {}", secs(f), secs(n.last))))
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "  {:width$}  {schema:swidth$}  {:>8} messages  {range}",
            c.topic,
            n.map_or(0, |n| n.messages),
        );
    }
    for (name, media, size) in &contents.attachments {
        let _ = writeln!(out, "attachment: {name} ({media}, {size} bytes)");
    }
    if let Some(r) = contents.metadata(METADATA_RESULT) {
        let get = |k: &str| r.get(k).map_or("?", String::as_str);
        let _ = writeln!(out, "result:    {}: {}", get("status"), get("message"));
        if let Some(e) = r.get("final_error") {
            let _ = writeln!(out, "final error: {e}");
        }
    } else {
        let _ = writeln!(out, "result:    (none recorded)");
    }
    if let Some(toml) = scenario.and_then(|m| m.get("toml")) {
        let _ = writeln!(
            out,
            "\nscenario TOML (also attached as {ATTACHMENT_SCENARIO}):"
        );
        for line in toml.lines() {
            let _ = writeln!(out, "  {line}");
        }
    }
    Printer::new(false).out(&out);
    Ok(ExitStatus::Success)
}
