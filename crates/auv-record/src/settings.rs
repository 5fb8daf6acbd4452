//! The settings of a recording.

use std::collections::BTreeMap;

/// Poses a path message may carry per recorded sample, on average (per path): path messages
/// wait until the samples since the last one have earned their length, so the paths cost
/// O(1) per sample however long the run.
pub const PATH_POSES_PER_SAMPLE: f64 = 4.0;

/// Default target size of a chunk before compression (1 MiB): see
/// [`RecordSettings::chunk_size`].
pub const CHUNK_SIZE: u64 = 1 << 20;

/// Settings of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordSettings {
    /// Least simulated time between two `/auv/path` messages, in seconds (default `0.5`).
    /// A path message also waits until it fits the budget of [`PATH_POSES_PER_SAMPLE`], so
    /// on long runs the paths update about every `path_max_poses / 8` to `/ 4` samples.
    pub path_period: f64,
    /// Most poses kept in a path message (default `500`); older poses are decimated evenly.
    pub path_max_poses: usize,
    /// Least simulated time between two `/auv/scene` messages, in seconds (default `0.1`).
    /// The scene is drawn again only when it changes (a fin turns, the active leg switches,
    /// the current's arrow falls behind the vehicle); the last sample is always drawn.
    pub scene_period: f64,
    /// zstd compression level (default `1`, the fastest positive level; `0` means zstd's own
    /// default, 3). Higher levels make smaller files for more CPU time (see
    /// `benches/record_throughput.rs`, `AUV_BENCH_ZSTD_LEVEL`).
    pub compression_level: u32,
    /// zstd worker threads for each chunk (default `0`: a chunk is compressed in one call on
    /// the thread that compresses it). Workers help only with chunks of several MiB; the
    /// [`writer_thread`](Self::writer_thread) already shares the compression between two
    /// threads.
    pub compression_threads: u32,
    /// Whether the MCAP writer runs on a thread of its own (default `true`): the recording
    /// thread encodes the messages into a chunk, the writer thread compresses, checksums and
    /// writes each full chunk, and a chunk that fills while the writer thread is still busy is
    /// compressed by the recording thread itself. It applies to [`Recorder::create`] and
    /// [`Recorder::new_threaded`]; [`Recorder::new`] always writes on the calling thread. At
    /// most four chunks exist, so memory stays flat.
    ///
    /// [`Recorder::create`]: crate::Recorder::create
    /// [`Recorder::new_threaded`]: crate::Recorder::new_threaded
    /// [`Recorder::new`]: crate::Recorder::new
    pub writer_thread: bool,
    /// Target size of a chunk before compression, in bytes (default [`CHUNK_SIZE`]; a chunk
    /// closes with the first message that reaches it). Smaller chunks let the two threads
    /// take turns more evenly and use less memory; larger ones compress a little better. A
    /// reader seeking into the file decompresses one chunk.
    pub chunk_size: u64,
    /// Extra entries of the `scenario` metadata record (e.g. the command line).
    pub metadata: BTreeMap<String, String>,
}

impl Default for RecordSettings {
    fn default() -> Self {
        Self {
            path_period: 0.5,
            path_max_poses: 500,
            scene_period: 0.1,
            compression_level: 1,
            compression_threads: 0,
            writer_thread: true,
            chunk_size: CHUNK_SIZE,
            metadata: BTreeMap::new(),
        }
    }
}
