//! The MCAP writer of the recorder: chunks gathered uncompressed, each compressed by one zstd
//! call.
//!
//! The records are those of the [MCAP specification](https://mcap.dev/spec) (little-endian,
//! strings and byte arrays prefixed by their `u32` length, maps by their `u32` byte length):
//! the magic and the header; in the data section the schemas and channels, the chunks of
//! messages each followed by its message indexes, the metadata and the attachments, then the
//! data end with the CRC of everything before it; the summary section (schemas, channels,
//! statistics, chunk, attachment and metadata indexes), its summary offsets, and the footer
//! with the CRC of the summary.
//!
//! The `mcap` crate's writer sends every record of a chunk through a streaming zstd encoder
//! and a CRC, a dozen small writes per message; this one appends each message record to the
//! open chunk's buffer (one copy), and compresses and checksums the chunk once, when it is
//! full. On a 3600 s run at 100 Hz that is most of the recording's cost besides zstd and JSON
//! (docs/benchmarks.md, "MCAP recording"). Files are read back by the `mcap` crate's reader
//! (and Python's `mcap`) in the tests, CRCs checked.

use std::collections::BTreeMap;
use std::io::{self, Write};

use mcap::Attachment;
use mcap::records::{MessageHeader, Metadata};

/// Record opcodes of the MCAP specification.
mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const ATTACHMENT: u8 = 0x09;
    pub const ATTACHMENT_INDEX: u8 = 0x0A;
    pub const STATISTICS: u8 = 0x0B;
    pub const METADATA: u8 = 0x0C;
    pub const METADATA_INDEX: u8 = 0x0D;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

/// How the writer compresses and names itself.
#[derive(Debug, Clone)]
pub(crate) struct WriterOptions {
    /// zstd level (`0`: zstd's default).
    pub(crate) compression_level: u32,
    /// zstd worker threads for each chunk (`0`: on the writing thread).
    pub(crate) compression_threads: u32,
    /// Uncompressed bytes at which a chunk is closed.
    pub(crate) chunk_size: u64,
    /// The header's `library` field.
    pub(crate) library: String,
}

/// Little-endian encoding of the specification's field types into a byte buffer.
trait Put {
    fn u8(&mut self, v: u8);
    fn u16(&mut self, v: u16);
    fn u32(&mut self, v: u32);
    fn u64(&mut self, v: u64);
    /// A `u32` length, then the bytes.
    fn bytes32(&mut self, v: &[u8]);
    fn string(&mut self, v: &str) {
        self.bytes32(v.as_bytes());
    }
}

impl Put for Vec<u8> {
    fn u8(&mut self, v: u8) {
        self.push(v);
    }
    fn u16(&mut self, v: u16) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn bytes32(&mut self, v: &[u8]) {
        self.u32(len32(v.len()));
        self.extend_from_slice(v);
    }
}

/// A length as the specification's `u32` (saturating: no recorded string comes near 4 GiB).
fn len32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// Appends a map, prefixed by its byte length: `entry` writes one entry.
fn put_map<T>(
    buf: &mut Vec<u8>,
    items: impl IntoIterator<Item = T>,
    entry: impl Fn(&mut Vec<u8>, T),
) {
    let at = buf.len();
    buf.u32(0);
    for item in items {
        entry(buf, item);
    }
    let len = len32(buf.len() - at - 4);
    buf[at..at + 4].copy_from_slice(&len.to_le_bytes());
}

/// Builds a record in `buf` (cleared): opcode, a length patched after `body` wrote the rest.
fn record(buf: &mut Vec<u8>, opcode: u8, body: impl FnOnce(&mut Vec<u8>)) {
    buf.clear();
    buf.u8(opcode);
    buf.u64(0);
    body(buf);
    let len = (buf.len() - 9) as u64;
    buf[1..9].copy_from_slice(&len.to_le_bytes());
}

/// A chunk index entry (what the summary says of one chunk).
#[derive(Debug, Clone)]
struct ChunkIndex {
    start_time: u64,
    end_time: u64,
    offset: u64,
    length: u64,
    message_index_offsets: Vec<(u16, u64)>,
    message_index_length: u64,
    compressed_size: u64,
    uncompressed_size: u64,
}

/// An attachment index entry.
#[derive(Debug, Clone)]
struct AttachmentIndex {
    offset: u64,
    length: u64,
    log_time: u64,
    create_time: u64,
    data_size: u64,
    name: String,
    media_type: String,
}

/// The zstd compressor of `options` (one per thread that compresses chunks).
///
/// # Errors
/// zstd refusing the level or the worker count.
fn compressor(options: &WriterOptions) -> io::Result<zstd::bulk::Compressor<'static>> {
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
/// ([`McapWriter::write_chunk`]); its buffers are kept for the next chunk when cleared.
#[derive(Debug, Default)]
pub(crate) struct Chunk {
    records: Vec<u8>,
    /// `(log time, offset in records)` of each message, by channel id.
    index: Vec<Vec<(u64, u64)>>,
    bounds: Option<(u64, u64)>,
    compressed: Vec<u8>,
    crc: u32,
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

/// The MCAP writer (see the [module documentation](self)).
///
/// Errors are the writer's I/O errors. After one, the file is incomplete; dropping the writer
/// then does not retry.
pub(crate) struct McapWriter<W: Write> {
    out: Option<W>,
    /// Bytes written so far (the offset of the next record).
    position: u64,
    /// CRC of the data section so far (from the magic on).
    data_crc: crc32fast::Hasher,
    /// The chunk [`write_message`](Self::write_message) fills.
    chunk: Chunk,
    chunk_size: usize,
    options: WriterOptions,
    compressor: zstd::bulk::Compressor<'static>,
    /// A record being built.
    scratch: Vec<u8>,
    /// The schema and channel records as written, repeated in the summary section.
    schemas: Vec<Vec<u8>>,
    channels: Vec<Vec<u8>>,
    chunk_indexes: Vec<ChunkIndex>,
    attachment_indexes: Vec<AttachmentIndex>,
    /// `(offset, length, name)` of each metadata record.
    metadata_indexes: Vec<(u64, u64, String)>,
    channel_counts: BTreeMap<u16, u64>,
    message_bounds: Option<(u64, u64)>,
    state: State,
}

/// Whether records may still be written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Open,
    /// The summary and footer are written (or the writer was taken out).
    Finished,
    /// A write failed: the file is incomplete and nothing more is written.
    Failed,
}

impl<W: Write> McapWriter<W> {
    /// Writes the magic and the header.
    ///
    /// # Errors
    /// An I/O error, or zstd refusing the level or the worker count.
    pub(crate) fn new(out: W, options: &WriterOptions) -> io::Result<Self> {
        let compressor = compressor(options)?;
        let chunk_size = usize::try_from(options.chunk_size).unwrap_or(usize::MAX);
        let mut w = Self {
            out: Some(out),
            position: 0,
            data_crc: crc32fast::Hasher::new(),
            chunk: Chunk::default(),
            chunk_size,
            options: options.clone(),
            compressor,
            scratch: Vec::with_capacity(1 << 12),
            schemas: Vec::new(),
            channels: Vec::new(),
            chunk_indexes: Vec::new(),
            attachment_indexes: Vec::new(),
            metadata_indexes: Vec::new(),
            channel_counts: BTreeMap::new(),
            message_bounds: None,
            state: State::Open,
        };
        w.emit_data(mcap::MAGIC)?;
        record(&mut w.scratch, op::HEADER, |b| {
            b.string("");
            b.string(&options.library);
        });
        w.emit_scratch()?;
        Ok(w)
    }

    /// Writes `bytes` to the data section.
    fn emit_data(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.data_crc.update(bytes);
        self.emit(bytes)
    }

    fn emit(&mut self, bytes: &[u8]) -> io::Result<()> {
        let out = match (self.state, self.out.as_mut()) {
            (State::Open, Some(out)) => out,
            (State::Failed, _) => {
                return Err(io::Error::other(
                    "the MCAP writer failed before; the file is incomplete",
                ));
            }
            _ => return Err(io::Error::other("the MCAP file is already finished")),
        };
        if let Err(e) = out.write_all(bytes) {
            self.state = State::Failed;
            return Err(e);
        }
        self.position += bytes.len() as u64;
        Ok(())
    }

    /// Writes the scratch record to the data section; returns its offset and length.
    fn emit_scratch(&mut self) -> io::Result<(u64, u64)> {
        let buf = std::mem::take(&mut self.scratch);
        let at = self.position;
        let written = self.emit_data(&buf);
        let len = buf.len() as u64;
        self.scratch = buf;
        written.map(|()| (at, len))
    }

    /// Adds a schema (ids from 1, in order) and writes it to the data section.
    ///
    /// # Errors
    /// An I/O error.
    pub(crate) fn add_schema(
        &mut self,
        name: &str,
        encoding: &str,
        data: &[u8],
    ) -> io::Result<u16> {
        let id = u16::try_from(self.schemas.len() + 1).map_err(io::Error::other)?;
        record(&mut self.scratch, op::SCHEMA, |b| {
            b.u16(id);
            b.string(name);
            b.string(encoding);
            b.bytes32(data);
        });
        self.schemas.push(self.scratch.clone());
        self.emit_scratch()?;
        Ok(id)
    }

    /// Adds a channel (ids from 1, in order) and writes it to the data section.
    ///
    /// # Errors
    /// An I/O error.
    pub(crate) fn add_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        message_encoding: &str,
        metadata: &BTreeMap<String, String>,
    ) -> io::Result<u16> {
        let id = u16::try_from(self.channels.len() + 1).map_err(io::Error::other)?;
        record(&mut self.scratch, op::CHANNEL, |b| {
            b.u16(id);
            b.u16(schema_id);
            b.string(topic);
            b.string(message_encoding);
            put_map(b, metadata, |b, (k, v)| {
                b.string(k);
                b.string(v);
            });
        });
        self.channels.push(self.scratch.clone());
        self.emit_scratch()?;
        Ok(id)
    }

    /// Appends a message whose data `write` appends to the open chunk (which is written when
    /// it reaches the chunk size).
    ///
    /// # Errors
    /// An I/O error when the chunk is written.
    pub(crate) fn write_message(
        &mut self,
        header: &MessageHeader,
        write: impl FnOnce(&mut Vec<u8>),
    ) -> io::Result<()> {
        self.chunk.push_message(header, write);
        if self.chunk.len() >= self.chunk_size {
            self.close_chunk()?;
        }
        Ok(())
    }

    /// The chunk size of the options.
    pub(crate) fn chunk_size(&self) -> usize {
        self.chunk_size
    }

    /// A compressor like this writer's, for another thread that compresses chunks
    /// ([`Chunk::compress`]) before they are written here.
    ///
    /// # Errors
    /// zstd failing to set it up.
    pub(crate) fn compressor(&self) -> io::Result<zstd::bulk::Compressor<'static>> {
        compressor(&self.options)
    }

    /// Writes the open chunk (nothing if empty).
    fn close_chunk(&mut self) -> io::Result<()> {
        let mut chunk = std::mem::take(&mut self.chunk);
        let written = self.write_chunk(&mut chunk);
        self.chunk = chunk;
        written
    }

    /// Writes `chunk` (compressing it first unless it is) and its message indexes, then
    /// clears it; an empty chunk writes nothing. Chunks must come in the order of their
    /// messages; the messages given to [`write_message`](Self::write_message) before are
    /// written first.
    ///
    /// # Errors
    /// An I/O error, or zstd failing.
    pub(crate) fn write_chunk(&mut self, chunk: &mut Chunk) -> io::Result<()> {
        if chunk.is_empty() {
            return Ok(());
        }
        if !self.chunk.is_empty() {
            self.close_chunk()?;
        }
        chunk.compress(&mut self.compressor)?;
        let (start_time, end_time) = chunk.bounds.unwrap_or((0, 0));
        let uncompressed_size = chunk.records.len() as u64;
        let compressed_size = chunk.compressed.len() as u64;
        let offset = self.position;
        record(&mut self.scratch, op::CHUNK, |b| {
            b.u64(start_time);
            b.u64(end_time);
            b.u64(uncompressed_size);
            b.u32(chunk.crc);
            b.string("zstd");
            b.u64(compressed_size);
        });
        // The length field counts the compressed records that follow the header.
        let len = (self.scratch.len() - 9) as u64 + compressed_size;
        self.scratch[1..9].copy_from_slice(&len.to_le_bytes());
        self.emit_scratch()?;
        self.emit_data(&chunk.compressed)?;
        let length = self.position - offset;

        let index_start = self.position;
        let mut message_index_offsets = Vec::new();
        for (channel, entries) in chunk.index.iter().enumerate() {
            if entries.is_empty() {
                continue;
            }
            let channel = u16::try_from(channel).map_err(io::Error::other)?;
            message_index_offsets.push((channel, self.position));
            *self.channel_counts.entry(channel).or_default() += entries.len() as u64;
            record(&mut self.scratch, op::MESSAGE_INDEX, |b| {
                b.u16(channel);
                b.u32(len32(entries.len() * 16));
                for &(t, at) in entries {
                    b.u64(t);
                    b.u64(at);
                }
            });
            self.emit_scratch()?;
        }
        self.chunk_indexes.push(ChunkIndex {
            start_time,
            end_time,
            offset,
            length,
            message_index_offsets,
            message_index_length: self.position - index_start,
            compressed_size,
            uncompressed_size,
        });
        self.message_bounds = Some(
            self.message_bounds
                .map_or((start_time, end_time), |(lo, hi)| {
                    (lo.min(start_time), hi.max(end_time))
                }),
        );
        chunk.clear();
        Ok(())
    }

    /// Writes a metadata record (after closing the open chunk: metadata is not chunked).
    ///
    /// # Errors
    /// An I/O error.
    pub(crate) fn write_metadata(&mut self, metadata: &Metadata) -> io::Result<()> {
        self.close_chunk()?;
        record(&mut self.scratch, op::METADATA, |b| {
            b.string(&metadata.name);
            put_map(b, &metadata.metadata, |b, (k, v)| {
                b.string(k);
                b.string(v);
            });
        });
        let (offset, length) = self.emit_scratch()?;
        self.metadata_indexes
            .push((offset, length, metadata.name.clone()));
        Ok(())
    }

    /// Writes an attachment (after closing the open chunk), with the CRC of its fields.
    ///
    /// # Errors
    /// An I/O error.
    pub(crate) fn attach(&mut self, attachment: &Attachment<'_>) -> io::Result<()> {
        self.close_chunk()?;
        record(&mut self.scratch, op::ATTACHMENT, |b| {
            b.u64(attachment.log_time);
            b.u64(attachment.create_time);
            b.string(&attachment.name);
            b.string(&attachment.media_type);
            b.u64(attachment.data.len() as u64);
            b.extend_from_slice(&attachment.data);
            let crc = crc32fast::hash(&b[9..]);
            b.u32(crc);
        });
        let (offset, length) = self.emit_scratch()?;
        self.attachment_indexes.push(AttachmentIndex {
            offset,
            length,
            log_time: attachment.log_time,
            create_time: attachment.create_time,
            data_size: attachment.data.len() as u64,
            name: attachment.name.clone(),
            media_type: attachment.media_type.clone(),
        });
        Ok(())
    }

    /// Closes the open chunk, writes the data end, the summary section and the footer. Later
    /// calls do nothing.
    ///
    /// # Errors
    /// An I/O error.
    pub(crate) fn finish(&mut self) -> io::Result<()> {
        match self.state {
            State::Open => {}
            State::Finished => return Ok(()),
            State::Failed => {
                return Err(io::Error::other(
                    "the MCAP writer failed before; the file is incomplete",
                ));
            }
        }
        self.close_chunk()?;
        let crc = self.data_crc.clone().finalize();
        record(&mut self.scratch, op::DATA_END, |b| b.u32(crc));
        self.emit_scratch()?;

        let summary_start = self.position;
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
                b.u32(len32(self.attachment_indexes.len()));
                b.u32(len32(self.metadata_indexes.len()));
                b.u32(len32(self.chunk_indexes.len()));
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
            for c in &self.chunk_indexes {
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
            for a in &self.attachment_indexes {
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
            for (offset, length, name) in &self.metadata_indexes {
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
        self.emit(&summary)?;
        if let Some(out) = self.out.as_mut()
            && let Err(e) = out.flush()
        {
            self.state = State::Failed;
            return Err(e);
        }
        self.state = State::Finished;
        Ok(())
    }

    /// The underlying writer (call [`finish`](Self::finish) first for a complete file).
    pub(crate) fn into_inner(mut self) -> Option<W> {
        self.state = State::Finished;
        self.out.take()
    }
}

impl<W: Write> Drop for McapWriter<W> {
    /// A writer dropped without [`finish`](Self::finish) still finalizes the file (unless it
    /// failed before).
    fn drop(&mut self) {
        if self.state == State::Open {
            let _ = self.finish();
        }
    }
}
