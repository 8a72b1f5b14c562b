//! Why a recording could not be written.

use std::path::PathBuf;

/// A recording that could not be written; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// the file could not be created, written or closed
    #[error("cannot write the recording `{}`: {source}", .path.display())]
    Io {
        /// the recording's path
        path: PathBuf,
        /// the underlying IO error
        #[source]
        source: std::io::Error,
    },
    /// the MCAP writer refused a record
    #[error("cannot write the recording `{}`: {source}", .path.display())]
    Mcap {
        /// the recording's path
        path: PathBuf,
        /// the MCAP writer's error
        #[source]
        source: mcap::McapError,
    },
    /// a message could not be encoded as JSON
    #[error("cannot encode a `{topic}` message of the recording `{}`: {source}", .path.display())]
    Json {
        /// the recording's path
        path: PathBuf,
        /// the topic of the message
        topic: &'static str,
        /// the JSON encoder's error
        #[source]
        source: serde_json::Error,
    },
    /// the [`RecordMeta`](super::RecordMeta) is inconsistent
    #[error("invalid metadata for the recording `{}`: {reason}", .path.display())]
    InvalidMeta {
        /// the recording's path
        path: PathBuf,
        /// what is wrong
        reason: String,
    },
    /// a [`Frame`](super::Frame) does not fit the metadata or the previous frame
    #[error("invalid frame at t = {time} s for the recording `{}`: {reason}", .path.display())]
    InvalidFrame {
        /// the recording's path
        path: PathBuf,
        /// the frame's time [s]
        time: f64,
        /// what is wrong
        reason: String,
    },
}

impl RecordError {
    /// An MCAP error, unwrapped to [`RecordError::Io`] when it is an IO error.
    pub(crate) fn mcap(path: &std::path::Path, source: mcap::McapError) -> Self {
        match source {
            mcap::McapError::Io(source) => Self::Io { path: path.to_path_buf(), source },
            source => Self::Mcap { path: path.to_path_buf(), source },
        }
    }
}
