//! The writer: the data section record by record, then the summary section.

use std::collections::BTreeMap;
use std::io::{self, Write};

use mcap::Attachment;
use mcap::records::{MessageHeader, Metadata};

use super::chunk::{Chunk, compressor};
use super::records::{Put, len32, op, put_map, record};
use super::summary::{AttachmentIndex, ChunkIndex, SummaryIndex};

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

/// Whether records may still be written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Open,
    /// The summary and footer are written (or the writer was taken out).
    Finished,
    /// A write failed: the file is incomplete and nothing more is written.
    Failed,
}

/// The MCAP writer (see the [module documentation](super)).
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
    /// What the summary section will hold.
    summary: SummaryIndex,
    state: State,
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
            summary: SummaryIndex::default(),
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

    /// Writes `bytes` to the output, unless the writer is finished or failed before.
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
        let id = u16::try_from(self.summary.schemas.len() + 1).map_err(io::Error::other)?;
        record(&mut self.scratch, op::SCHEMA, |b| {
            b.u16(id);
            b.string(name);
            b.string(encoding);
            b.bytes32(data);
        });
        self.summary.schemas.push(self.scratch.clone());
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
        let id = u16::try_from(self.summary.channels.len() + 1).map_err(io::Error::other)?;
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
        self.summary.channels.push(self.scratch.clone());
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
            self.summary.count_messages(channel, entries.len() as u64);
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
        self.summary.add_chunk(ChunkIndex {
            start_time,
            end_time,
            offset,
            length,
            message_index_offsets,
            message_index_length: self.position - index_start,
            compressed_size,
            uncompressed_size,
        });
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
        self.summary
            .add_metadata(offset, length, metadata.name.clone());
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
        self.summary.add_attachment(AttachmentIndex {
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
        let summary = self.summary.section(self.position);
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
