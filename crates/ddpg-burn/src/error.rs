//! Everything that can go wrong in this crate, typed.

use std::path::PathBuf;

use thiserror::Error;

/// A non-finite value appeared during training.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("training diverged at update {update}: {what} is {value}")]
pub struct Divergence {
    /// Which quantity: "critic loss", "actor loss" or "parameter of <network>".
    pub what: String,
    /// The offending value (NaN or ±inf).
    pub value: f32,
    /// Updates completed before this one.
    pub update: u64,
}

/// Errors of the DDPG agent.
#[derive(Debug, Error)]
pub enum DdpgError {
    /// Training produced a non-finite loss or parameter.
    #[error(transparent)]
    Diverged(#[from] Divergence),
    /// A rollback was requested but no good checkpoint exists yet.
    #[error("no good checkpoint to roll back to (checkpoint_every = {checkpoint_every})")]
    NoCheckpoint {
        /// The configured checkpoint period.
        checkpoint_every: u64,
    },
    /// A transition, observation or replacement actor had the wrong width or a non-finite
    /// value.
    #[error("bad {what}: {detail}")]
    BadInput {
        /// "observation", "action", "reward", "next observation", "replacement actor", or
        /// one of the first four of a demonstration ("demonstrated observation", …).
        what: &'static str,
        /// What was wrong with it.
        detail: String,
    },
    /// A replacement actor ([`Ddpg::replace_actor`](crate::Ddpg::replace_actor)) does not fit
    /// the critic and replay buffer.
    #[error(
        "replacement actor has obs_dim {new_obs}, act_dim {new_act}; this agent has {obs}, {act}"
    )]
    ActorShape {
        /// The replacement's observation width.
        new_obs: usize,
        /// The replacement's action width.
        new_act: usize,
        /// This agent's observation width.
        obs: usize,
        /// This agent's action width.
        act: usize,
    },
    /// Reading or writing a checkpoint file failed.
    #[error("checkpoint {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A checkpoint file could not be decoded.
    #[error("checkpoint {path}: {detail}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What part could not be decoded.
        detail: String,
    },
    /// A file that is not a ddpg-burn checkpoint (or one written before format 3).
    #[error(
        "checkpoint {path}: not a ddpg-burn checkpoint (it does not start with `DDPGCKPT`; \
         files written before format 3 have no header)"
    )]
    NotACheckpoint {
        /// The file.
        path: PathBuf,
    },
    /// A checkpoint of another format version.
    #[error("checkpoint {path}: format version {found}; this build reads version {expected}")]
    Version {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: u32,
        /// Version this build writes and reads.
        expected: u32,
    },
    /// A checkpoint shorter (or longer) than its header says: cut off while copied or
    /// written, or damaged.
    #[error("checkpoint {path}: truncated or damaged: {found} bytes, its header says {expected}")]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Length the header promises (or the header's own length).
        expected: u64,
        /// Length of the file.
        found: u64,
    },
    /// A checkpoint whose contents do not match its checksum: damaged on disk or in transit.
    #[error(
        "checkpoint {path}: damaged: CRC-32 of the contents is {computed:08x}, the header \
         says {stored:08x}"
    )]
    Checksum {
        /// The file.
        path: PathBuf,
        /// CRC-32 written in the header.
        stored: u32,
        /// CRC-32 of the contents as read.
        computed: u32,
    },
    /// A checkpoint was written for networks of another shape.
    #[error(
        "checkpoint {path} is for obs_dim {file_obs}, act_dim {file_act}; this agent has {obs}, {act}"
    )]
    Shape {
        /// The file.
        path: PathBuf,
        /// Observation width in the file.
        file_obs: usize,
        /// Action width in the file.
        file_act: usize,
        /// This agent's observation width.
        obs: usize,
        /// This agent's action width.
        act: usize,
    },
}
