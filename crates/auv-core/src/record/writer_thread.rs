//! The MCAP writer on a thread of its own: the recording thread encodes messages into batches,
//! the writer thread frames them into chunks and compresses them.
//!
//! A batch is a byte buffer of records `[channel u16][sequence u32][log time u64][length u32]`
//! (little-endian) each followed by its JSON. Batches go to the writer thread through a
//! bounded channel ([`QUEUE_BATCHES`] deep) and come back empty for reuse, so memory is flat
//! (at most `QUEUE_BATCHES + 2` batches exist) and nothing is allocated per message.
//!
//! When the writer fails (a full disk), the thread stops and hands the error and the
//! [`Writer`] back; the recording thread sees it at its next batch, or when it joins.

use std::io::{Seek, Write};
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, channel, sync_channel};
use std::thread::JoinHandle;

use mcap::records::MessageHeader;
use mcap::{McapError, Writer};

use super::json::WriteJson;

/// Bytes of JSON gathered before a batch is handed over (1 MiB).
pub(crate) const BATCH_BYTES: usize = 1 << 20;
/// Batches in flight between the two threads.
const QUEUE_BATCHES: usize = 4;
/// Bytes of a record's header in a batch.
const HEADER: usize = 2 + 4 + 8 + 4;

/// The writer thread stopped on an error: the error, and the writer when it came back (it
/// finalizes the file when dropped).
pub(crate) struct Stopped<W: Write + Seek> {
    pub(crate) writer: Option<Box<Writer<W>>>,
    pub(crate) error: McapError,
}

/// What the thread returns: the writer, and the error that stopped it.
type Joined<W> = Option<(Box<Writer<W>>, Option<McapError>)>;

/// The handle of a writer thread.
pub(crate) struct WriterThread<W: Write + Seek> {
    batch: Vec<u8>,
    queue: Option<SyncSender<Vec<u8>>>,
    spare: Receiver<Vec<u8>>,
    handle: Option<JoinHandle<Joined<W>>>,
}

impl<W: Write + Seek + Send + 'static> WriterThread<W> {
    /// Moves `writer` to a new thread.
    ///
    /// # Errors
    /// The writer back, with the error, when the thread cannot be started.
    pub(crate) fn spawn(writer: Box<Writer<W>>) -> Result<Self, (Box<Writer<W>>, std::io::Error)> {
        let (queue, batches) = sync_channel::<Vec<u8>>(QUEUE_BATCHES);
        let (give_back, spare) = channel::<Vec<u8>>();
        // The writer follows through a channel once the thread exists, so that a failed spawn
        // leaves it here.
        let (hand, take) = channel::<Box<Writer<W>>>();
        let spawned = std::thread::Builder::new()
            .name("auv-mcap-writer".to_owned())
            .spawn(move || {
                let mut writer = take.recv().ok()?;
                for mut batch in batches {
                    if let Err(e) = write_batch(&mut writer, &batch) {
                        return Some((writer, Some(e)));
                    }
                    batch.clear();
                    // The recording thread may have stopped taking batches back: fine.
                    let _ = give_back.send(batch);
                }
                Some((writer, None))
            });
        match spawned {
            Ok(handle) => match hand.send(writer) {
                Ok(()) => Ok(Self {
                    batch: Vec::with_capacity(BATCH_BYTES + (64 << 10)),
                    queue: Some(queue),
                    spare,
                    handle: Some(handle),
                }),
                Err(back) => Err((back.0, std::io::Error::other("the writer thread ended"))),
            },
            Err(e) => Err((writer, e)),
        }
    }
}

impl<W: Write + Seek> WriterThread<W> {
    /// Appends a message to the current batch, handing the batch over when it is full.
    ///
    /// # Errors
    /// When the writer thread has stopped on an error.
    pub(crate) fn write(
        &mut self,
        header: &MessageHeader,
        msg: &(impl WriteJson + ?Sized),
    ) -> Result<(), Stopped<W>> {
        let start = self.batch.len();
        self.batch.extend_from_slice(&[0; HEADER]);
        msg.write_json(&mut self.batch);
        let len = u32::try_from(self.batch.len() - start - HEADER).unwrap_or(u32::MAX);
        let h = &mut self.batch[start..start + HEADER];
        h[0..2].copy_from_slice(&header.channel_id.to_le_bytes());
        h[2..6].copy_from_slice(&header.sequence.to_le_bytes());
        h[6..14].copy_from_slice(&header.log_time.to_le_bytes());
        h[14..18].copy_from_slice(&len.to_le_bytes());
        if self.batch.len() >= BATCH_BYTES {
            self.hand_over()?;
        }
        Ok(())
    }

    fn hand_over(&mut self) -> Result<(), Stopped<W>> {
        let next = match self.spare.try_recv() {
            Ok(buf) => buf,
            Err(TryRecvError::Empty | TryRecvError::Disconnected) => {
                Vec::with_capacity(BATCH_BYTES + (64 << 10))
            }
        };
        let full = std::mem::replace(&mut self.batch, next);
        let sent = self.queue.as_ref().is_some_and(|q| q.send(full).is_ok());
        if sent {
            return Ok(());
        }
        // The thread stopped on an error: collect it.
        match self.join_inner() {
            Ok(writer) => Err(Stopped {
                writer: Some(writer),
                error: McapError::Io(std::io::Error::other("the MCAP writer thread stopped")),
            }),
            Err(stopped) => Err(stopped),
        }
    }

    /// Writes what is left, stops the thread and takes the writer back.
    ///
    /// # Errors
    /// The error that stopped the thread, with the writer.
    pub(crate) fn join(mut self) -> Result<Box<Writer<W>>, Stopped<W>> {
        self.drain()
    }

    /// Hands over the last batch, then stops the thread and takes the writer back.
    fn drain(&mut self) -> Result<Box<Writer<W>>, Stopped<W>> {
        if !self.batch.is_empty() {
            self.hand_over()?;
        }
        self.join_inner()
    }

    fn join_inner(&mut self) -> Result<Box<Writer<W>>, Stopped<W>> {
        self.queue = None;
        let lost = |what: &str| Stopped {
            writer: None,
            error: McapError::Io(std::io::Error::other(format!(
                "the MCAP writer thread {what}"
            ))),
        };
        let Some(handle) = self.handle.take() else {
            return Err(lost("was already stopped"));
        };
        match handle.join() {
            Ok(Some((writer, None))) => Ok(writer),
            Ok(Some((writer, Some(error)))) => Err(Stopped {
                writer: Some(writer),
                error,
            }),
            Ok(None) => Err(lost("never received the writer")),
            Err(_) => Err(lost("panicked")),
        }
    }
}

impl<W: Write + Seek> Drop for WriterThread<W> {
    /// A recorder dropped without `finish` (an error or a panic on the recording thread) still
    /// writes every message it encoded: the thread drains its queue, and the writer it hands
    /// back finalizes the file when dropped here.
    fn drop(&mut self) {
        if self.handle.is_some() {
            drop(self.drain());
        }
    }
}

/// Writes the records of one batch.
fn write_batch<W: Write + Seek>(writer: &mut Writer<W>, batch: &[u8]) -> Result<(), McapError> {
    let mut at = 0;
    while at + HEADER <= batch.len() {
        let h = &batch[at..at + HEADER];
        let channel_id = u16::from_le_bytes([h[0], h[1]]);
        let sequence = u32::from_le_bytes([h[2], h[3], h[4], h[5]]);
        let log_time = u64::from_le_bytes([h[6], h[7], h[8], h[9], h[10], h[11], h[12], h[13]]);
        let len = u32::from_le_bytes([h[14], h[15], h[16], h[17]]) as usize;
        let data = &batch[at + HEADER..at + HEADER + len];
        writer.write_to_known_channel(
            &MessageHeader {
                channel_id,
                sequence,
                log_time,
                publish_time: log_time,
            },
            data,
        )?;
        at += HEADER + len;
    }
    Ok(())
}
