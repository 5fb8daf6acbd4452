//! What the recorder tests share: a recording's messages, decoded.

use mcap::MessageStream;
use serde_json::Value;

/// Every message of an MCAP file: `(topic, schema name, log time, JSON)`.
pub fn messages(bytes: &[u8]) -> Vec<(String, String, u64, Value)> {
    MessageStream::new(bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            let schema = m
                .channel
                .schema
                .as_ref()
                .map(|s| s.name.clone())
                .unwrap_or_default();
            (
                m.channel.topic.clone(),
                schema,
                m.log_time,
                serde_json::from_slice(&m.data).unwrap(),
            )
        })
        .collect()
}
