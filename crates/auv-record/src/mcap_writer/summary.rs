//! The index of the data section, gathered as records are written, and the summary section
//! and footer written from it.

use std::collections::BTreeMap;

use super::records::{Put, len32, op, put_map, record};

/// A chunk index entry (what the summary says of one chunk).
#[derive(Debug, Clone)]
pub(super) struct ChunkIndex {
    pub(super) start_time: u64,
    pub(super) end_time: u64,
    pub(super) offset: u64,
    pub(super) length: u64,
    pub(super) message_index_offsets: Vec<(u16, u64)>,
    pub(super) message_index_length: u64,
    pub(super) compressed_size: u64,
    pub(super) uncompressed_size: u64,
}

/// An attachment index entry.
#[derive(Debug, Clone)]
pub(super) struct AttachmentIndex {
    pub(super) offset: u64,
    pub(super) length: u64,
    pub(super) log_time: u64,
    pub(super) create_time: u64,
    pub(super) data_size: u64,
    pub(super) name: String,
    pub(super) media_type: String,
}

/// What the summary section repeats or indexes of the data section.
#[derive(Debug, Default)]
pub(super) struct SummaryIndex {
    /// The schema records as written.
    pub(super) schemas: Vec<Vec<u8>>,
    /// The channel records as written.
    pub(super) channels: Vec<Vec<u8>>,
    chunks: Vec<ChunkIndex>,
    attachments: Vec<AttachmentIndex>,
    /// `(offset, length, name)` of each metadata record.
    metadata: Vec<(u64, u64, String)>,
    channel_counts: BTreeMap<u16, u64>,
    message_bounds: Option<(u64, u64)>,
}

impl SummaryIndex {
    /// Counts `n` more messages on `channel`.
    pub(super) fn count_messages(&mut self, channel: u16, n: u64) {
        *self.channel_counts.entry(channel).or_default() += n;
    }

    /// Adds a chunk, widening the time range of the messages.
    pub(super) fn add_chunk(&mut self, chunk: ChunkIndex) {
        let (start, end) = (chunk.start_time, chunk.end_time);
        self.message_bounds = Some(
            self.message_bounds
                .map_or((start, end), |(lo, hi)| (lo.min(start), hi.max(end))),
        );
        self.chunks.push(chunk);
    }

    /// Adds an attachment.
    pub(super) fn add_attachment(&mut self, attachment: AttachmentIndex) {
        self.attachments.push(attachment);
    }

    /// Adds the metadata record `name` at `offset`, `length` bytes long.
    pub(super) fn add_metadata(&mut self, offset: u64, length: u64, name: String) {
        self.metadata.push((offset, length, name));
    }

    /// The summary section starting at file offset `summary_start`: the schema, channel,
    /// statistics, chunk index, attachment index and metadata index groups, their summary
    /// offsets, the footer (with the CRC of all of it) and the closing magic.
    pub(super) fn section(&self, summary_start: u64) -> Vec<u8> {
        let mut summary = Vec::new();
        let mut offsets: Vec<(u8, u64, u64)> = Vec::new();
        let mut group = |summary: &mut Vec<u8>, opcode: u8, write: &mut dyn FnMut(&mut Vec<u8>)| {
            let start = summary.len();
            write(summary);
            if summary.len() > start {
                offsets.push((
                    opcode,
                    summary_start + start as u64,
                    (summary.len() - start) as u64,
                ));
            }
        };
        let mut rec = Vec::new();
        group(&mut summary, op::SCHEMA, &mut |s| {
            for r in &self.schemas {
                s.extend_from_slice(r);
            }
        });
        group(&mut summary, op::CHANNEL, &mut |s| {
            for r in &self.channels {
                s.extend_from_slice(r);
            }
        });
        let (start, end) = self.message_bounds.unwrap_or((0, 0));
        group(&mut summary, op::STATISTICS, &mut |s| {
            record(&mut rec, op::STATISTICS, |b| {
                b.u64(self.channel_counts.values().sum());
                b.u16(u16::try_from(self.schemas.len()).unwrap_or(u16::MAX));
                b.u32(len32(self.channels.len()));
                b.u32(len32(self.attachments.len()));
                b.u32(len32(self.metadata.len()));
                b.u32(len32(self.chunks.len()));
                b.u64(start);
                b.u64(end);
                put_map(b, &self.channel_counts, |b, (id, n)| {
                    b.u16(*id);
                    b.u64(*n);
                });
            });
            s.extend_from_slice(&rec);
        });
        group(&mut summary, op::CHUNK_INDEX, &mut |s| {
            for c in &self.chunks {
                record(&mut rec, op::CHUNK_INDEX, |b| {
                    b.u64(c.start_time);
                    b.u64(c.end_time);
                    b.u64(c.offset);
                    b.u64(c.length);
                    put_map(b, &c.message_index_offsets, |b, (id, at)| {
                        b.u16(*id);
                        b.u64(*at);
                    });
                    b.u64(c.message_index_length);
                    b.string("zstd");
                    b.u64(c.compressed_size);
                    b.u64(c.uncompressed_size);
                });
                s.extend_from_slice(&rec);
            }
        });
        group(&mut summary, op::ATTACHMENT_INDEX, &mut |s| {
            for a in &self.attachments {
                record(&mut rec, op::ATTACHMENT_INDEX, |b| {
                    b.u64(a.offset);
                    b.u64(a.length);
                    b.u64(a.log_time);
                    b.u64(a.create_time);
                    b.u64(a.data_size);
                    b.string(&a.name);
                    b.string(&a.media_type);
                });
                s.extend_from_slice(&rec);
            }
        });
        group(&mut summary, op::METADATA_INDEX, &mut |s| {
            for (offset, length, name) in &self.metadata {
                record(&mut rec, op::METADATA_INDEX, |b| {
                    b.u64(*offset);
                    b.u64(*length);
                    b.string(name);
                });
                s.extend_from_slice(&rec);
            }
        });
        let summary_offset_start = summary_start + summary.len() as u64;
        for (opcode, start, length) in offsets {
            record(&mut rec, op::SUMMARY_OFFSET, |b| {
                b.u8(opcode);
                b.u64(start);
                b.u64(length);
            });
            summary.extend_from_slice(&rec);
        }
        // The footer's CRC covers the summary section, the offsets and the footer up to it.
        summary.u8(op::FOOTER);
        summary.u64(8 + 8 + 4);
        summary.u64(summary_start);
        summary.u64(summary_offset_start);
        let crc = crc32fast::hash(&summary);
        summary.u32(crc);
        summary.extend_from_slice(mcap::MAGIC);
        summary
    }
}
