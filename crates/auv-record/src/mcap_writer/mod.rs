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
//! full (see `benches/record_throughput.rs`). The tests read the files back with the `mcap`
//! crate's readers (and Python's `mcap`), every CRC checked.

mod chunk;
mod records;
mod summary;
mod writer;

pub(crate) use chunk::Chunk;
pub(crate) use writer::{McapWriter, WriterOptions};
