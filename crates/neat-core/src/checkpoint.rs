//! Checkpoints: the whole population state (config, generation, genomes, species,
//! counters, best genome and the generator's exact position) in one file, so a run
//! resumes exactly where it stopped.
//!
//! Format: a 24-byte header — the 8 bytes `NEATCKPT`, the format version (`u32`), the
//! payload's length (`u64`) and its CRC-32 (`u32`), all little-endian — then the state in
//! postcard (a compact, maintained serde format). A file of another kind, another
//! version, cut short or with a flipped bit is refused with an error that names the file
//! and says which. Written to a temporary file in the same directory, flushed, renamed
//! into place and the directory flushed, so a crash leaves the old file or the new one;
//! an error leaves no temporary file behind.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::config::Config;
use crate::genome::{Genome, GenomeKey};
use crate::reproduction::Reproduction;
use crate::rng::RngState;
use crate::species::SpeciesSet;

const MAGIC: &[u8; 8] = b"NEATCKPT";

/// Format version. Version 2 added the payload length and checksum to the header.
const VERSION: u32 = 2;

/// Magic, version, payload length and payload CRC-32.
const HEADER_LEN: usize = 8 + 4 + 8 + 4;

/// A checkpoint could not be written or read.
#[derive(Debug, Error)]
pub enum CheckpointError {
    /// The file could not be read or written.
    #[error("checkpoint {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The file does not start with `NEATCKPT`.
    #[error("checkpoint {path}: not a neat-core checkpoint (it does not start with `NEATCKPT`)")]
    BadMagic { path: PathBuf },
    /// Another format version.
    #[error("checkpoint {path}: format version {found}; this build reads version {expected}")]
    Version {
        path: PathBuf,
        found: u32,
        expected: u32,
    },
    /// Shorter (or longer) than its header says: cut off while copied or written, or damaged.
    #[error("checkpoint {path}: truncated or damaged: {found} bytes, its header says {expected}")]
    Truncated {
        path: PathBuf,
        expected: u64,
        found: u64,
    },
    /// The contents do not match the checksum: damaged on disk or in transit.
    #[error(
        "checkpoint {path}: damaged: CRC-32 of the contents is {computed:08x}, the header says {stored:08x}"
    )]
    Checksum {
        path: PathBuf,
        stored: u32,
        computed: u32,
    },
    /// The checksum matches but the contents do not decode (written by an incompatible build).
    #[error("checkpoint {path}: cannot decode: {source}")]
    Decode {
        path: PathBuf,
        source: postcard::Error,
    },
    /// The state could not be encoded.
    #[error("checkpoint {path}: cannot encode: {source}")]
    Encode {
        path: PathBuf,
        source: postcard::Error,
    },
}

/// Everything a [`crate::Population`] needs to continue a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PopulationState {
    pub config: Config,
    pub generation: usize,
    pub population: Vec<(GenomeKey, Genome)>,
    pub species: SpeciesSet,
    pub reproduction: Reproduction,
    pub best_genome: Option<Genome>,
    pub solved_at: Option<usize>,
    pub rng: RngState,
}

/// Writes `state` to `path` atomically (see the module docs).
pub fn save(path: &Path, state: &PopulationState) -> Result<(), CheckpointError> {
    let payload = postcard::to_stdvec(state).map_err(|source| CheckpointError::Encode {
        path: path.to_path_buf(),
        source,
    })?;
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    write_atomically(path, &bytes).map_err(|source| CheckpointError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads a state written by [`save`], checking magic, version, length and checksum in
/// that order.
pub fn load(path: &Path) -> Result<PopulationState, CheckpointError> {
    let path_buf = || path.to_path_buf();
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
        path: path_buf(),
        source,
    })?;
    let magic_len = bytes.len().min(MAGIC.len());
    if bytes[..magic_len] != MAGIC[..magic_len] {
        return Err(CheckpointError::BadMagic { path: path_buf() });
    }
    if bytes.len() < HEADER_LEN {
        return Err(CheckpointError::Truncated {
            path: path_buf(),
            expected: HEADER_LEN as u64,
            found: bytes.len() as u64,
        });
    }
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    let version = word(8);
    if version != VERSION {
        return Err(CheckpointError::Version {
            path: path_buf(),
            found: version,
            expected: VERSION,
        });
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    let payload = &bytes[HEADER_LEN..];
    if payload.len() as u64 != len {
        return Err(CheckpointError::Truncated {
            path: path_buf(),
            expected: HEADER_LEN as u64 + len,
            found: bytes.len() as u64,
        });
    }
    let (stored, computed) = (word(20), crc32fast::hash(payload));
    if stored != computed {
        return Err(CheckpointError::Checksum {
            path: path_buf(),
            stored,
            computed,
        });
    }
    postcard::from_bytes(payload).map_err(|source| CheckpointError::Decode {
        path: path_buf(),
        source,
    })
}

/// Writes `bytes` to a fresh temporary file beside `path`, flushes it, renames it over
/// `path` and flushes the directory. On any error the temporary file is removed (tempfile
/// deletes it when dropped) and `path` is untouched.
fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".neat-checkpoint-")
        .suffix(".tmp")
        .tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    // The rename is durable only once the directory entry is on disk.
    #[cfg(unix)]
    std::fs::File::open(dir)?.sync_all()?;
    Ok(())
}
