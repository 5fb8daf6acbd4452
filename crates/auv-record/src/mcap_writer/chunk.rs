//! A chunk of messages: filled uncompressed, compressed and checksummed once when full.

use std::io;

use mcap::records::MessageHeader;

use super::records::{Put, op};
use super::writer::WriterOptions;

/// The zstd compressor of `options` (one per thread that compresses chunks).
///
/// # Errors
/// zstd refusing the level or the worker count.
pub(super) fn compressor(options: &WriterOptions) -> io::Result<zstd::bulk::Compressor<'static>> {
    #[allow(clippy::cast_possible_wrap)]
    let level = options.compression_level as i32;
    let mut compressor = zstd::bulk::Compressor::new(level)?;
    if options.compression_threads > 0 {
        compressor.set_parameter(zstd::zstd_safe::CParameter::NbWorkers(
            options.compression_threads,
        ))?;
    }
    Ok(compressor)
}

/// One chunk: its message records (uncompressed), their index, and once compressed the
/// compressed records with the CRC of the uncompressed ones.
///
/// A chunk can be filled on one thread and compressed and written on another
/// ([`McapWriter::write_chunk`](super::McapWriter::write_chunk)); its buffers are kept for the
/// next chunk when cleared.
#[derive(Debug, Default)]
pub(crate) struct Chunk {
    pub(super) records: Vec<u8>,
    /// `(log time, offset in records)` of each message, by channel id.
    pub(super) index: Vec<Vec<(u64, u64)>>,
    /// The least and greatest log time of its messages.
    pub(super) bounds: Option<(u64, u64)>,
    pub(super) compressed: Vec<u8>,
    pub(super) crc: u32,
    is_compressed: bool,
}

impl Chunk {
    /// An empty chunk with room for `capacity` bytes of records.
    pub(crate) fn with_capacity(capacity: usize) -> Self {
        Self {
            records: Vec::with_capacity(capacity),
            ..Self::default()
        }
    }

    /// Bytes of message records so far.
    pub(crate) fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether the chunk holds no message.
    pub(crate) fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// Appends a message record whose data `write` appends to the buffer it is given.
    pub(crate) fn push_message(
        &mut self,
        header: &MessageHeader,
        write: impl FnOnce(&mut Vec<u8>),
    ) {
        let offset = self.records.len();
        let r = &mut self.records;
        r.u8(op::MESSAGE);
        r.u64(0);
        r.u16(header.channel_id);
        r.u32(header.sequence);
        r.u64(header.log_time);
        r.u64(header.publish_time);
        write(r);
        let len = (r.len() - offset - 9) as u64;
        r[offset + 1..offset + 9].copy_from_slice(&len.to_le_bytes());
        let channel = usize::from(header.channel_id);
        if self.index.len() <= channel {
            self.index.resize_with(channel + 1, Vec::new);
        }
        self.index[channel].push((header.log_time, offset as u64));
        let t = header.log_time;
        self.bounds = Some(self.bounds.map_or((t, t), |(a, b)| (a.min(t), b.max(t))));
        self.is_compressed = false;
    }

    /// Compresses the records (once) and takes their CRC.
    ///
    /// # Errors
    /// zstd failing.
    pub(crate) fn compress(
        &mut self,
        compressor: &mut zstd::bulk::Compressor<'_>,
    ) -> io::Result<()> {
        if self.is_compressed {
            return Ok(());
        }
        self.crc = crc32fast::hash(&self.records);
        self.compressed.clear();
        self.compressed
            .reserve(zstd::zstd_safe::compress_bound(self.records.len()));
        compressor.compress_to_buffer(self.records.as_slice(), &mut self.compressed)?;
        self.is_compressed = true;
        Ok(())
    }

    /// Empties the chunk, keeping its buffers.
    pub(crate) fn clear(&mut self) {
        self.records.clear();
        for entries in &mut self.index {
            entries.clear();
        }
        self.bounds = None;
        self.compressed.clear();
        self.is_compressed = false;
    }
}
