//! Reading a recording: every record in order, with chunk, data-section and summary CRCs
//! checked (a truncated or damaged file is an error).

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use mcap::parse_record;
use mcap::records::{MessageHeader, Record, Statistics};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use crate::error::CliError;

/// A channel of a recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelInfo {
    /// Its topic.
    pub topic: String,
    /// Its schema's name ("" without a schema).
    pub schema: String,
    /// Its schema's encoding.
    pub schema_encoding: String,
    /// Its message encoding.
    pub encoding: String,
}

/// Everything but the messages.
#[derive(Debug, Default)]
pub struct Contents {
    /// Channels by id.
    pub channels: BTreeMap<u16, ChannelInfo>,
    /// Metadata records, in order.
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
    /// Attachments: name, media type, size.
    pub attachments: Vec<(String, String, usize)>,
    /// The statistics record of the summary section.
    pub statistics: Option<Statistics>,
    /// Whether the file ended with a footer (it was finalized).
    pub finalized: bool,
}

impl Contents {
    /// The metadata record called `name`.
    pub fn metadata(&self, name: &str) -> Option<&BTreeMap<String, String>> {
        self.metadata
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, m)| m)
    }
}

/// Reads the recording at `path`, handing each message to `on_message` with its channel.
///
/// # Errors
/// A [`CliError`] when the file cannot be read, is not MCAP, is truncated or fails a CRC.
pub fn read(
    path: &Path,
    mut on_message: impl FnMut(&ChannelInfo, &MessageHeader, &[u8]) -> Result<(), CliError>,
) -> Result<Contents, CliError> {
    let what = || format!("cannot read the recording `{}`", path.display());
    let mut file = std::fs::File::open(path).map_err(|e| CliError::with_source(what(), e))?;
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true),
    );
    let mut schemas: BTreeMap<u16, (String, String)> = BTreeMap::new();
    let mut contents = Contents::default();
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| CliError::with_source(what(), e))? {
            LinearReadEvent::ReadRequest(n) => {
                let read = file
                    .read(reader.insert(n))
                    .map_err(|e| CliError::with_source(what(), e))?;
                reader.notify_read(read);
            }
            LinearReadEvent::Record { opcode, data } => {
                let record =
                    parse_record(opcode, data).map_err(|e| CliError::with_source(what(), e))?;
                match record {
                    Record::Schema { header, .. } => {
                        schemas.insert(header.id, (header.name, header.encoding));
                    }
                    Record::Channel(c) => {
                        let (schema, schema_encoding) =
                            schemas.get(&c.schema_id).cloned().unwrap_or_default();
                        contents.channels.insert(
                            c.id,
                            ChannelInfo {
                                topic: c.topic,
                                schema,
                                schema_encoding,
                                encoding: c.message_encoding,
                            },
                        );
                    }
                    Record::Message { header, data } => {
                        let channel =
                            contents.channels.get(&header.channel_id).ok_or_else(|| {
                                CliError::new(format!(
                                    "{}: a message on unknown channel {}",
                                    what(),
                                    header.channel_id
                                ))
                            })?;
                        on_message(channel, &header, &data)?;
                    }
                    Record::Metadata(m) => contents.metadata.push((m.name, m.metadata)),
                    Record::Attachment { header, data, .. } => {
                        contents
                            .attachments
                            .push((header.name, header.media_type, data.len()));
                    }
                    Record::Statistics(s) => contents.statistics = Some(s),
                    Record::Footer(_) => contents.finalized = true,
                    _ => {}
                }
            }
        }
    }
    if !contents.finalized {
        return Err(CliError::new(format!(
            "{}: the file has no footer (it was not finalized)",
            what()
        )));
    }
    Ok(contents)
}
