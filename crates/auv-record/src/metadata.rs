//! The metadata records and the attachment of a recording: the scenario as run, and how the
//! run ended.

use std::borrow::Cow;
use std::collections::BTreeMap;

use auv_core::scenario::Scenario;
use mcap::Attachment;
use mcap::records::Metadata;

use crate::json::WriteJson;
use crate::messages;
use crate::outcome::{Outcome, error_kind};
use crate::recorder::RecordSummary;

/// Name of the metadata record holding the scenario.
pub const METADATA_SCENARIO: &str = "scenario";
/// Name of the metadata record holding the run's result.
pub const METADATA_RESULT: &str = "result";
/// Name of the attachment holding the scenario's TOML text.
pub const ATTACHMENT_SCENARIO: &str = "scenario.toml";

/// The `scenario` metadata record: the scenario as TOML (`toml`, its text) and JSON, the
/// version, the integrator settings, the time origin `origin` of the log times, and the
/// `extra` entries of the settings.
///
/// # Errors
/// The scenario cannot be encoded as JSON.
pub(crate) fn scenario(
    scenario: &Scenario,
    toml: &str,
    compensator_dim: usize,
    origin: f64,
    extra: &BTreeMap<String, String>,
) -> Result<Metadata, serde_json::Error> {
    let spec = scenario.spec();
    let mut m = BTreeMap::new();
    m.insert("name".to_owned(), spec.name.clone());
    m.insert("description".to_owned(), spec.description.clone());
    m.insert("toml".to_owned(), toml.to_owned());
    m.insert("json".to_owned(), serde_json::to_string(spec)?);
    m.insert(
        "auv_version".to_owned(),
        env!("CARGO_PKG_VERSION").to_owned(),
    );
    m.insert(
        "integrator".to_owned(),
        "RK45 (Dormand-Prince 5(4), scipy semantics)".to_owned(),
    );
    m.insert("rtol".to_owned(), spec.solver.rtol.to_string());
    m.insert("atol".to_owned(), spec.solver.atol.to_string());
    let opt = |v: Option<f64>| v.map_or_else(|| "auto".to_owned(), |v| v.to_string());
    m.insert("max_step".to_owned(), opt(spec.solver.max_step));
    m.insert("first_step".to_owned(), opt(spec.solver.first_step));
    m.insert(
        "max_steps".to_owned(),
        spec.solver
            .max_steps
            .map_or_else(|| "default".to_owned(), |n| n.to_string()),
    );
    m.insert(
        "singularity_margin".to_owned(),
        spec.solver.singularity_margin.to_string(),
    );
    m.insert("time_start".to_owned(), spec.time.start.to_string());
    m.insert("time_end".to_owned(), spec.time.end.to_string());
    m.insert("time_step".to_owned(), opt(spec.time.step));
    m.insert("compensator_dim".to_owned(), compensator_dim.to_string());
    m.insert(
        "log_time".to_owned(),
        format!("simulation time in ns; log time 0 is t = {origin}"),
    );
    m.insert(
        "world_frame".to_owned(),
        "ned: x north, y east, z down (book 3.1.1); enu is its z-up parent".to_owned(),
    );
    for (k, v) in extra {
        m.insert(k.clone(), v.clone());
    }
    Ok(Metadata {
        name: METADATA_SCENARIO.to_owned(),
        metadata: m,
    })
}

/// The `scenario.toml` attachment: the scenario's TOML text, at log time `ns`.
pub(crate) fn scenario_attachment(toml: String, ns: u64) -> Attachment<'static> {
    Attachment {
        log_time: ns,
        create_time: ns,
        name: ATTACHMENT_SCENARIO.to_owned(),
        media_type: "application/toml".to_owned(),
        data: Cow::Owned(toml.into_bytes()),
    }
}

/// The `result` metadata record: how the run ended at time `t`, its counters, and the
/// errors at the last sample.
pub(crate) fn result(outcome: &Outcome<'_>, t: f64, summary: &RecordSummary) -> Metadata {
    let mut m = BTreeMap::new();
    let status = match outcome {
        Outcome::Completed { .. } => "completed",
        Outcome::Failed { .. } => "failed",
        Outcome::Interrupted => "interrupted",
    };
    m.insert("status".to_owned(), status.to_owned());
    m.insert("message".to_owned(), summary.end_message.clone());
    m.insert("t_end".to_owned(), t.to_string());
    m.insert("samples".to_owned(), summary.samples.to_string());
    m.insert("messages".to_owned(), summary.messages.to_string());
    if let Some(stats) = outcome.stats() {
        m.insert("nfev".to_owned(), stats.nfev.to_string());
        m.insert("naccept".to_owned(), stats.naccept.to_string());
        m.insert("nreject".to_owned(), stats.nreject.to_string());
    }
    if let Outcome::Failed { error, .. } = outcome {
        m.insert("error".to_owned(), error.to_string());
        m.insert("error_kind".to_owned(), error_kind(error).to_owned());
    }
    if let Some(g) = summary.last.as_ref().and_then(|s| s.guidance) {
        // A line-of-sight run: its errors are the track errors.
        let e = g.errors;
        m.insert(
            "final_error".to_owned(),
            format!(
                "{{\"along_track\":{},\"cross_track\":{},\"vertical_track\":{}}}",
                e.along, e.cross, e.vertical
            ),
        );
        m.insert(
            "final_position_error".to_owned(),
            e.cross.hypot(e.vertical).to_string(),
        );
    } else if let Some(s) = &summary.last {
        let e = messages::errors(s);
        let mut json = Vec::new();
        e.write_json(&mut json);
        if let Ok(json) = String::from_utf8(json) {
            m.insert("final_error".to_owned(), json);
        }
        m.insert("final_position_error".to_owned(), e.position.to_string());
        m.insert("final_chained_error".to_owned(), e.chained_norm.to_string());
    }
    Metadata {
        name: METADATA_RESULT.to_owned(),
        metadata: m,
    }
}
