//! Checkpoints: the whole population state (config, generation, genomes, species,
//! counters, best genome and the generator's exact position) in one file, so a run
//! resumes exactly where it stopped.
//!
//! Format: the 8 bytes `NEATCKPT`, a little-endian `u32` format version, then the state
//! in postcard (a compact, maintained serde format). Written to a temporary file in the
//! same directory and renamed into place, so a crash never leaves a half-written file.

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
const VERSION: u32 = 1;

/// A checkpoint could not be written or read.
#[derive(Debug, Error)]
pub enum CheckpointError {
    #[error("checkpoint {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("checkpoint {path}: not a neat-core checkpoint (bad magic bytes)")]
    BadMagic { path: PathBuf },
    #[error("checkpoint {path}: format version {found}, this build reads {expected}")]
    Version {
        path: PathBuf,
        found: u32,
        expected: u32,
    },
    #[error("checkpoint {path}: cannot decode: {source}")]
    Decode {
        path: PathBuf,
        source: postcard::Error,
    },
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

/// Writes `state` to `path` atomically (temporary file + rename).
pub fn save(path: &Path, state: &PopulationState) -> Result<(), CheckpointError> {
    let io = |source| CheckpointError::Io {
        path: path.to_path_buf(),
        source,
    };
    let body = postcard::to_stdvec(state).map_err(|source| CheckpointError::Encode {
        path: path.to_path_buf(),
        source,
    })?;
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{file_name}.{}.tmp", std::process::id()));
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(MAGIC)?;
        f.write_all(&VERSION.to_le_bytes())?;
        f.write_all(&body)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

/// Reads a state written by [`save`].
pub fn load(path: &Path) -> Result<PopulationState, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if bytes.len() < 12 || &bytes[..8] != MAGIC {
        return Err(CheckpointError::BadMagic {
            path: path.to_path_buf(),
        });
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version != VERSION {
        return Err(CheckpointError::Version {
            path: path.to_path_buf(),
            found: version,
            expected: VERSION,
        });
    }
    postcard::from_bytes(&bytes[12..]).map_err(|source| CheckpointError::Decode {
        path: path.to_path_buf(),
        source,
    })
}
