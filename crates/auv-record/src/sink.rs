//! Where the recorder's messages go: the MCAP writer on the calling thread or on a thread of
//! its own, with the message counters and the file named in errors.

use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;

use crate::error::RecordError;
use crate::json::WriteJson;
use crate::mcap_writer::McapWriter;
use crate::writer_thread::{Stopped, WriterThread};

/// The MCAP writer itself, or a thread that owns it.
enum Backend<W: Write + Seek> {
    Direct(Box<McapWriter<W>>),
    Thread(Box<WriterThread<W>>),
    /// The writer thread failed and the writer did not come back.
    Lost,
}

/// The writer with its counters.
pub(crate) struct Sink<W: Write + Seek> {
    backend: Backend<W>,
    sequence: u32,
    /// Messages written so far, on all channels.
    pub(crate) messages: u64,
    file: Option<PathBuf>,
}

impl<W: Write + Seek> Sink<W> {
    /// A sink writing with `writer` on the calling thread; `file` names the output in errors.
    pub(crate) fn new(writer: McapWriter<W>, file: Option<&Path>) -> Self {
        Self {
            backend: Backend::Direct(Box::new(writer)),
            sequence: 0,
            messages: 0,
            file: file.map(Path::to_owned),
        }
    }

    /// The error of a failed write.
    pub(crate) fn error(&self, source: std::io::Error) -> RecordError {
        io_error(self.file.as_deref(), source)
    }

    /// The writer thread stopped on an error: keep the writer (it finalizes the file when
    /// dropped) and report the error.
    fn stopped(&mut self, stopped: Stopped<W>) -> RecordError {
        self.backend = stopped.writer.map_or(Backend::Lost, Backend::Direct);
        self.error(stopped.error)
    }

    /// The MCAP writer, taken back from its thread (every message handed over is written
    /// first).
    fn writer(&mut self) -> Result<&mut McapWriter<W>, RecordError> {
        match std::mem::replace(&mut self.backend, Backend::Lost) {
            Backend::Thread(thread) => match thread.join() {
                Ok(writer) => self.backend = Backend::Direct(writer),
                Err(stopped) => return Err(self.stopped(stopped)),
            },
            other => self.backend = other,
        }
        match &mut self.backend {
            Backend::Direct(writer) => Ok(writer),
            _ => Err(lost()),
        }
    }

    /// Runs `f` on the MCAP writer, taken back from its thread (records other than messages:
    /// schemas, channels, metadata, attachments, the summary).
    ///
    /// # Errors
    /// [`RecordError`] when the writer is lost or `f` fails.
    pub(crate) fn with_writer<T>(
        &mut self,
        f: impl FnOnce(&mut McapWriter<W>) -> std::io::Result<T>,
    ) -> Result<T, RecordError> {
        let done = f(self.writer()?);
        done.map_err(|e| self.error(e))
    }

    /// Writes a message on `channel_id` at log time `ns`.
    ///
    /// # Errors
    /// [`RecordError`] when writing fails.
    pub(crate) fn write(
        &mut self,
        channel_id: u16,
        ns: u64,
        msg: &(impl WriteJson + ?Sized),
    ) -> Result<(), RecordError> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: ns,
            publish_time: ns,
        };
        match &mut self.backend {
            Backend::Thread(thread) => {
                if let Err(stopped) = thread.write(&header, msg) {
                    return Err(self.stopped(stopped));
                }
            }
            Backend::Direct(writer) => {
                if let Err(e) = writer.write_message(&header, |b| msg.write_json(b)) {
                    return Err(self.error(e));
                }
            }
            Backend::Lost => return Err(lost()),
        }
        self.messages += 1;
        Ok(())
    }

    /// Finishes the file (see [`McapWriter::finish`]) and hands back the underlying writer.
    ///
    /// # Errors
    /// [`RecordError`] when writing fails.
    pub(crate) fn finish(&mut self) -> Result<W, RecordError> {
        self.with_writer(McapWriter::finish)?;
        let Backend::Direct(writer) = std::mem::replace(&mut self.backend, Backend::Lost) else {
            unreachable!("finish took the writer back from its thread")
        };
        writer.into_inner().ok_or_else(|| {
            self.error(std::io::Error::other(
                "the MCAP writer no longer holds its output",
            ))
        })
    }
}

/// A write to `file` (or to an unnamed writer) failed.
pub(crate) fn io_error(file: Option<&Path>, source: std::io::Error) -> RecordError {
    match file {
        Some(path) => RecordError::Io {
            path: path.to_owned(),
            source,
        },
        None => RecordError::Write { source },
    }
}

/// The error once the writer is gone (its thread failed without handing it back).
fn lost() -> RecordError {
    RecordError::Write {
        source: std::io::Error::other("the MCAP writer was lost when its thread failed"),
    }
}

impl<W: Write + Seek + Send + 'static> Sink<W> {
    /// Moves the writer to a thread of its own (see
    /// [`RecordSettings::writer_thread`](crate::RecordSettings::writer_thread)); if no thread
    /// can be started, the recording goes on without one.
    pub(crate) fn spawn_writer_thread(&mut self) {
        self.backend = match std::mem::replace(&mut self.backend, Backend::Lost) {
            Backend::Direct(writer) => match WriterThread::spawn(writer) {
                Ok(thread) => Backend::Thread(Box::new(thread)),
                Err((writer, _)) => Backend::Direct(writer),
            },
            other => other,
        };
    }
}
