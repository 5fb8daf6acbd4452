//! The MCAP writer on a thread of its own: the recording thread encodes messages straight
//! into a chunk, the writer thread compresses the chunk and writes it.
//!
//! Chunks go to the writer thread through a channel one chunk deep and come back empty for
//! reuse, so memory is flat (at most four chunks exist) and nothing is allocated per message.
//! When a full chunk finds the writer thread still busy with the one before, the recording
//! thread compresses it itself before handing it over: both threads share zstd's work and
//! chunks stay in order.
//!
//! When the writer fails (a full disk), the thread stops and hands the error and the
//! writer back; the recording thread sees it at its next chunk, or when it joins.

use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, TrySendError, channel, sync_channel};
use std::thread::JoinHandle;

use mcap::records::MessageHeader;

use crate::json::WriteJson;
use crate::mcap_writer::{Chunk, McapWriter as Writer};

/// The writer thread stopped on an error: the error, and the writer when it came back (it
/// finalizes the file when dropped).
pub(crate) struct Stopped<W: Write> {
    pub(crate) writer: Option<Box<Writer<W>>>,
    pub(crate) error: std::io::Error,
}

/// What the thread returns: the writer, and the error that stopped it.
type Joined<W> = Option<(Box<Writer<W>>, Option<std::io::Error>)>;

/// The handle of a writer thread.
pub(crate) struct WriterThread<W: Write> {
    chunk: Chunk,
    chunk_size: usize,
    /// This thread's compressor, like the writer's.
    compressor: zstd::bulk::Compressor<'static>,
    queue: Option<SyncSender<Chunk>>,
    spare: Receiver<Chunk>,
    handle: Option<JoinHandle<Joined<W>>>,
}

impl<W: Write + Send + 'static> WriterThread<W> {
    /// Moves `writer` to a new thread.
    ///
    /// # Errors
    /// The writer back, with the error, when the thread cannot be started.
    pub(crate) fn spawn(writer: Box<Writer<W>>) -> Result<Self, (Box<Writer<W>>, std::io::Error)> {
        let compressor = match writer.compressor() {
            Ok(c) => c,
            Err(e) => return Err((writer, e)),
        };
        let (queue, chunks) = sync_channel::<Chunk>(1);
        let (give_back, spare) = channel::<Chunk>();
        // The writer follows through a channel once the thread exists, so that a failed spawn
        // leaves it here.
        let (hand, take) = channel::<Box<Writer<W>>>();
        let spawned = std::thread::Builder::new()
            .name("auv-mcap-writer".to_owned())
            .spawn(move || {
                let mut writer = take.recv().ok()?;
                for mut chunk in chunks {
                    if let Err(e) = writer.write_chunk(&mut chunk) {
                        return Some((writer, Some(e)));
                    }
                    // The recording thread may have stopped taking chunks back: fine.
                    let _ = give_back.send(chunk);
                }
                Some((writer, None))
            });
        let chunk_size = writer.chunk_size();
        match spawned {
            Ok(handle) => match hand.send(writer) {
                Ok(()) => Ok(Self {
                    chunk: Chunk::with_capacity(capacity(chunk_size)),
                    chunk_size,
                    compressor,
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

/// Room for a chunk of `chunk_size` bytes and the message that crosses it.
fn capacity(chunk_size: usize) -> usize {
    chunk_size.min(64 << 20) + (64 << 10)
}

impl<W: Write> WriterThread<W> {
    /// Appends a message to the current chunk, handing the chunk over when it is full.
    ///
    /// # Errors
    /// When the writer thread has stopped on an error.
    pub(crate) fn write(
        &mut self,
        header: &MessageHeader,
        msg: &(impl WriteJson + ?Sized),
    ) -> Result<(), Stopped<W>> {
        self.chunk.push_message(header, |b| msg.write_json(b));
        if self.chunk.len() >= self.chunk_size {
            self.hand_over()?;
        }
        Ok(())
    }

    fn hand_over(&mut self) -> Result<(), Stopped<W>> {
        let next = match self.spare.try_recv() {
            Ok(chunk) => chunk,
            Err(TryRecvError::Empty | TryRecvError::Disconnected) => {
                Chunk::with_capacity(capacity(self.chunk_size))
            }
        };
        let full = std::mem::replace(&mut self.chunk, next);
        let Some(queue) = self.queue.as_ref() else {
            return Err(self.stopped_thread());
        };
        let sent = match queue.try_send(full) {
            Ok(()) => true,
            Err(TrySendError::Full(mut full)) => {
                // The writer thread is still busy: compress this chunk here meanwhile.
                if let Err(error) = full.compress(&mut self.compressor) {
                    return Err(Stopped {
                        writer: self.join_inner().ok(),
                        error,
                    });
                }
                self.queue.as_ref().is_some_and(|q| q.send(full).is_ok())
            }
            Err(TrySendError::Disconnected(_)) => false,
        };
        if sent {
            Ok(())
        } else {
            Err(self.stopped_thread())
        }
    }

    /// The thread stopped on an error: collect it.
    fn stopped_thread(&mut self) -> Stopped<W> {
        match self.join_inner() {
            Ok(writer) => Stopped {
                writer: Some(writer),
                error: std::io::Error::other("the MCAP writer thread stopped"),
            },
            Err(stopped) => stopped,
        }
    }

    /// Writes what is left, stops the thread and takes the writer back.
    ///
    /// # Errors
    /// The error that stopped the thread, with the writer.
    pub(crate) fn join(mut self) -> Result<Box<Writer<W>>, Stopped<W>> {
        self.drain()
    }

    /// Hands over the last chunk, then stops the thread and takes the writer back.
    fn drain(&mut self) -> Result<Box<Writer<W>>, Stopped<W>> {
        if !self.chunk.is_empty() {
            self.hand_over()?;
        }
        self.join_inner()
    }

    fn join_inner(&mut self) -> Result<Box<Writer<W>>, Stopped<W>> {
        self.queue = None;
        let lost = |what: &str| Stopped {
            writer: None,
            error: std::io::Error::other(format!("the MCAP writer thread {what}")),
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

impl<W: Write> Drop for WriterThread<W> {
    /// A recorder dropped without `finish` (an error or a panic on the recording thread) still
    /// writes every message it encoded: the thread drains its queue, and the writer it hands
    /// back finalizes the file when dropped here.
    fn drop(&mut self) {
        if self.handle.is_some() {
            drop(self.drain());
        }
    }
}
