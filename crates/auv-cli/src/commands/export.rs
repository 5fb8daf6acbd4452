//! `auv export FILE.mcap --csv DIR`: one CSV file per channel, with flat columns.
//!
//! The file is read twice (once for the columns, once for the rows), so memory stays flat
//! however long the recording.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::args::ExportArgs;
use crate::error::CliError;
use crate::exit::ExitStatus;
use crate::printer::Printer;
use crate::reader::{self, ChannelInfo};

const PATH_SCHEMA: &str = "foxglove.PosesInFrame";

/// Flattens a JSON value into `(column, cell)` pairs: objects by `a.b`, arrays by `a.0`.
fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, String)>) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_owned()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        Value::Object(m) => {
            for (k, v) in m {
                flatten(&key(k), v, out);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                flatten(&key(&i.to_string()), v, out);
            }
        }
        Value::Null => out.push((prefix.to_owned(), String::new())),
        Value::String(s) => out.push((prefix.to_owned(), csv_escape(s))),
        other => out.push((prefix.to_owned(), other.to_string())),
    }
}

fn csv_escape(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// The rows of one message: one row, or one per pose of a path.
fn rows(
    channel: &ChannelInfo,
    data: &[u8],
    seq: u64,
) -> Result<Vec<Vec<(String, String)>>, CliError> {
    let v: Value = serde_json::from_slice(data).map_err(|e| {
        CliError::with_source(format!("a message on {} is not JSON", channel.topic), e)
    })?;
    if channel.schema == PATH_SCHEMA {
        let poses = v
            .get("poses")
            .and_then(Value::as_array)
            .cloned()
            .unwrap_or_default();
        return Ok(poses
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let mut row = vec![
                    ("message".to_owned(), seq.to_string()),
                    ("pose".to_owned(), i.to_string()),
                ];
                flatten("", p, &mut row);
                row
            })
            .collect());
    }
    let mut row = Vec::new();
    flatten("", &v, &mut row);
    Ok(vec![row])
}

fn file_name(topic: &str) -> String {
    let name: String = topic
        .trim_start_matches('/')
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{}.csv", if name.is_empty() { "channel" } else { &name })
}

struct Table {
    columns: Vec<String>,
    index: BTreeMap<String, usize>,
    out: Option<BufWriter<File>>,
    path: PathBuf,
    rows: u64,
    messages: u64,
}

/// Writes the CSV files.
pub fn export(args: &ExportArgs) -> Result<ExitStatus, CliError> {
    let wanted = |c: &ChannelInfo| c.encoding == "json" && (args.paths || c.schema != PATH_SCHEMA);
    // Pass 1: the columns of each channel, in order of first appearance.
    let mut tables: BTreeMap<String, Table> = BTreeMap::new();
    reader::read(&args.file, |channel, _, data| {
        if !wanted(channel) {
            return Ok(());
        }
        let table = tables
            .entry(channel.topic.clone())
            .or_insert_with(|| Table {
                columns: vec!["log_time_ns".to_owned()],
                index: BTreeMap::new(),
                out: None,
                path: args.csv.join(file_name(&channel.topic)),
                rows: 0,
                messages: 0,
            });
        table.messages += 1;
        for row in rows(channel, data, table.messages)? {
            for (k, _) in row {
                if !table.index.contains_key(&k) {
                    table.index.insert(k.clone(), table.columns.len());
                    table.columns.push(k);
                }
            }
        }
        Ok(())
    })?;
    std::fs::create_dir_all(&args.csv)
        .map_err(|e| CliError::with_source(format!("cannot create `{}`", args.csv.display()), e))?;
    let io = |p: &Path, e| CliError::with_source(format!("cannot write `{}`", p.display()), e);
    for t in tables.values_mut() {
        let file = File::create(&t.path).map_err(|e| io(&t.path, e))?;
        let mut w = BufWriter::new(file);
        writeln!(
            w,
            "{}",
            t.columns
                .iter()
                .map(|c| csv_escape(c))
                .collect::<Vec<_>>()
                .join(",")
        )
        .map_err(|e| io(&t.path, e))?;
        t.out = Some(w);
        t.messages = 0;
    }
    // Pass 2: the rows.
    let mut cells: Vec<String> = Vec::new();
    reader::read(&args.file, |channel, header, data| {
        let Some(t) = tables.get_mut(&channel.topic) else {
            return Ok(());
        };
        t.messages += 1;
        for row in rows(channel, data, t.messages)? {
            cells.clear();
            cells.resize(t.columns.len(), String::new());
            cells[0] = header.log_time.to_string();
            for (k, v) in row {
                if let Some(&i) = t.index.get(&k) {
                    cells[i] = v;
                }
            }
            if let Some(w) = t.out.as_mut() {
                writeln!(w, "{}", cells.join(",")).map_err(|e| io(&t.path, e))?;
            }
            t.rows += 1;
        }
        Ok(())
    })?;
    let mut report = String::new();
    for t in tables.values_mut() {
        if let Some(mut w) = t.out.take() {
            w.flush().map_err(|e| io(&t.path, e))?;
        }
        report.push_str(&format!(
            "{}: {} rows, {} columns\n",
            t.path.display(),
            t.rows,
            t.columns.len()
        ));
    }
    Printer::new(false).out(&report);
    Ok(ExitStatus::Success)
}
