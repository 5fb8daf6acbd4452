//! Helpers of the CLI tests: run the binary, read a recording back with the `mcap` crate
//! (all CRCs checked), validate JSON against a jsonschema.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use serde_json::Value;

/// The `auv` binary.
pub fn auv() -> Command {
    Command::new(env!("CARGO_BIN_EXE_auv"))
}

/// `auv args` started in `dir`, sent SIGINT after 1.5 s (it must still be running then), and
/// waited for: its output, or a panic (after killing it) if it is still running 10 s after
/// the signal.
pub fn interrupted_after_a_while(dir: &Path, args: &[&str]) -> Output {
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let mut child = auv()
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    assert!(
        child.try_wait().unwrap().is_none(),
        "ended before the signal"
    );
    let signalled = Instant::now();
    let pid = child.id().to_string();
    let kill = Command::new("kill").args(["-INT", &pid]).status().unwrap();
    assert!(kill.success());
    while child.try_wait().unwrap().is_none() {
        if signalled.elapsed() > Duration::from_secs(10) {
            let _ = child.kill();
            panic!("still running 10 s after the signal");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

/// A fresh scratch directory for one test, removed when the test passes (kept for a look when
/// it fails).
pub fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("auv-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

/// See [`scratch`].
pub struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `auv` with `args` in `dir`.
pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    auv().args(args).current_dir(dir).output().unwrap()
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A message of a recording.
#[derive(Debug, Clone)]
pub struct Msg {
    pub topic: String,
    pub log_time: u64,
    pub publish_time: u64,
    pub json: Value,
}

/// A recording, read linearly with every CRC validated.
#[derive(Debug, Default)]
pub struct Recording {
    /// topic → (schema name, schema encoding, schema JSON, message encoding).
    pub channels: BTreeMap<String, (String, String, Value, String)>,
    pub messages: Vec<Msg>,
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    pub attachments: BTreeMap<String, (String, Vec<u8>)>,
    pub statistics: Option<mcap::records::Statistics>,
    pub footer: bool,
}

impl Recording {
    /// The messages on `topic`.
    pub fn on(&self, topic: &str) -> Vec<&Msg> {
        self.messages.iter().filter(|m| m.topic == topic).collect()
    }
}

/// Reads and checks a recording: CRCs (chunks, data section, summary section), footer,
/// summary section (via `mcap::Summary::read`), JSON of every message.
pub fn read(path: &Path) -> Recording {
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .read_to_end(&mut bytes)
        .unwrap();
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true),
    );
    let mut schemas: BTreeMap<u16, (String, String, Value)> = BTreeMap::new();
    let mut channels: BTreeMap<u16, String> = BTreeMap::new();
    let mut rec = Recording::default();
    let mut cursor = std::io::Cursor::new(&bytes);
    while let Some(event) = reader.next_event() {
        match event.expect("a valid MCAP file") {
            LinearReadEvent::ReadRequest(n) => {
                let k = cursor.read(reader.insert(n)).unwrap();
                reader.notify_read(k);
            }
            LinearReadEvent::Record { opcode, data } => {
                match mcap::parse_record(opcode, data).expect("a valid record") {
                    Record::Schema { header, data } => {
                        let v: Value = serde_json::from_slice(&data).expect("schema is JSON");
                        schemas.insert(header.id, (header.name, header.encoding, v));
                    }
                    Record::Channel(c) => {
                        let (n, e, v) = schemas[&c.schema_id].clone();
                        rec.channels
                            .insert(c.topic.clone(), (n, e, v, c.message_encoding.clone()));
                        channels.insert(c.id, c.topic);
                    }
                    Record::Message { header, data } => {
                        let json: Value = serde_json::from_slice(&data).expect("message is JSON");
                        rec.messages.push(Msg {
                            topic: channels[&header.channel_id].clone(),
                            log_time: header.log_time,
                            publish_time: header.publish_time,
                            json,
                        });
                    }
                    Record::Metadata(m) => {
                        rec.metadata.insert(m.name, m.metadata);
                    }
                    Record::Attachment { header, data, .. } => {
                        rec.attachments
                            .insert(header.name, (header.media_type, data.into_owned()));
                    }
                    Record::Statistics(s) => rec.statistics = Some(s),
                    Record::Footer(_) => rec.footer = true,
                    _ => {}
                }
            }
        }
    }
    assert!(rec.footer, "no footer");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary readable")
        .expect("a summary section");
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(stats.message_count, rec.messages.len() as u64);
    assert_eq!(summary.channels.len(), rec.channels.len());
    assert!(!summary.chunk_indexes.is_empty());
    assert!(!summary.metadata_indexes.is_empty());
    assert!(!summary.attachment_indexes.is_empty());
    // The indexed reader path too: every chunk streams.
    let mut indexed = 0;
    for ci in &summary.chunk_indexes {
        for m in summary.stream_chunk(&bytes, ci).unwrap() {
            m.unwrap();
            indexed += 1;
        }
    }
    assert_eq!(indexed, rec.messages.len());
    rec
}

/// Checks `v` against the jsonschema subset the schemas use (type, properties, required,
/// items, oneOf/const, minimum, maximum); returns the first violation.
pub fn validate(schema: &Value, v: &Value, at: &str) -> Result<(), String> {
    if let Some(one_of) = schema.get("oneOf").and_then(Value::as_array)
        && !one_of.iter().any(|s| s.get("const") == Some(v))
    {
        return Err(format!("{at}: {v} is none of the oneOf constants"));
    }
    if let Some(t) = schema.get("type").and_then(Value::as_str) {
        let ok = match t {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "number" => v.is_number(),
            "integer" => v.is_u64() || v.is_i64(),
            "boolean" => v.is_boolean(),
            _ => true,
        };
        if !ok {
            return Err(format!("{at}: {v} is not of type {t}"));
        }
    }
    if let (Some(min), Some(x)) = (schema.get("minimum").and_then(Value::as_f64), v.as_f64())
        && x < min
    {
        return Err(format!("{at}: {x} < minimum {min}"));
    }
    if let (Some(max), Some(x)) = (schema.get("maximum").and_then(Value::as_f64), v.as_f64())
        && x > max
    {
        return Err(format!("{at}: {x} > maximum {max}"));
    }
    if let Some(req) = schema.get("required").and_then(Value::as_array) {
        for r in req {
            let r = r.as_str().unwrap();
            if v.get(r).is_none() {
                return Err(format!("{at}: required field `{r}` is missing"));
            }
        }
    }
    if let (Some(props), Some(obj)) = (
        schema.get("properties").and_then(Value::as_object),
        v.as_object(),
    ) {
        for (k, x) in obj {
            let s = props
                .get(k)
                .ok_or_else(|| format!("{at}: field `{k}` is not in the schema"))?;
            validate(s, x, &format!("{at}.{k}"))?;
        }
    }
    if let (Some(items), Some(arr)) = (schema.get("items"), v.as_array()) {
        for (i, x) in arr.iter().enumerate() {
            validate(items, x, &format!("{at}[{i}]"))?;
        }
    }
    Ok(())
}

/// Validates every message of `rec` against its channel's schema, and checks that log times
/// never decrease (within each channel and in file order) and equal the publish times and
/// the messages' `timestamp`.
pub fn check_messages(rec: &Recording) {
    let mut last: BTreeMap<&str, u64> = BTreeMap::new();
    for m in &rec.messages {
        let (_, _, schema, _) = &rec.channels[&m.topic];
        validate(schema, &m.json, &m.topic).unwrap();
        let prev = last.entry(&m.topic).or_insert(0);
        assert!(m.log_time >= *prev, "{}: log time goes back", m.topic);
        *prev = m.log_time;
        assert_eq!(m.log_time, m.publish_time);
        let ns =
            |ts: &Value| ts["sec"].as_u64().unwrap() * 1_000_000_000 + ts["nsec"].as_u64().unwrap();
        // A scene update has no timestamp of its own: its entities carry it.
        let stamps: Vec<&Value> = match m.json["entities"].as_array() {
            Some(entities) => entities.iter().map(|e| &e["timestamp"]).collect(),
            None => vec![&m.json["timestamp"]],
        };
        for ts in stamps {
            assert_eq!(ns(ts), m.log_time, "{}: timestamp ≠ log time", m.topic);
        }
    }
    let times: Vec<u64> = rec.messages.iter().map(|m| m.log_time).collect();
    assert!(
        times.windows(2).all(|w| w[0] <= w[1]),
        "log times go back in file order"
    );
}
