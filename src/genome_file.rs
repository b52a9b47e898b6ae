//! A genome as a JSON file a person can read and a run can load again (`best-genome.json`).
//!
//! Genes are written as lists: a genome's connections are keyed by `(from, to)` pairs,
//! which JSON object keys cannot be; each gene carries its own key, so the maps are
//! rebuilt from the lists on reading.

use std::path::Path;

use neat_core::genes::{ConnectionGene, NodeGene};
use neat_core::{Genome, GenomeKey};
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;

#[derive(Serialize, Deserialize)]
struct GenomeJson {
    key: GenomeKey,
    fitness: Option<f64>,
    nodes: Vec<NodeGene>,
    connections: Vec<ConnectionGene>,
}

/// What is wrong with a genome file, naming it.
#[derive(Debug, thiserror::Error)]
pub enum GenomeFileError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a genome in this format.
    #[error("{path}: not a genome file: {source}")]
    Format {
        /// The file.
        path: String,
        /// Where the JSON went wrong.
        source: serde_json::Error,
    },
    /// Two genes of the file have the same key.
    #[error("{path}: gene {gene} appears twice")]
    Duplicate {
        /// The file.
        path: String,
        /// The repeated key.
        gene: String,
    },
}

/// The genome as pretty JSON text.
pub fn to_json(genome: &Genome) -> String {
    let json = GenomeJson {
        key: genome.key,
        fitness: genome.fitness,
        nodes: genome.nodes.values().cloned().collect(),
        connections: genome.connections.values().cloned().collect(),
    };
    // Plain data with string-free keys: serialising cannot fail.
    serde_json::to_string_pretty(&json).unwrap_or_default()
}

/// Writes `genome` to `path` atomically.
pub fn write(path: &Path, genome: &Genome) -> std::io::Result<()> {
    write_atomic(path, to_json(genome).as_bytes())
}

/// Reads a genome written by [`write`].
pub fn read(path: &Path) -> Result<Genome, GenomeFileError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| GenomeFileError::Io {
        path: name.clone(),
        source,
    })?;
    let json: GenomeJson =
        serde_json::from_str(&text).map_err(|source| GenomeFileError::Format {
            path: name.clone(),
            source,
        })?;
    let mut genome = Genome {
        key: json.key,
        fitness: json.fitness,
        nodes: Default::default(),
        connections: Default::default(),
    };
    for node in json.nodes {
        let key = node.key;
        if genome.nodes.insert(key, node).is_some() {
            return Err(GenomeFileError::Duplicate {
                path: name,
                gene: format!("node {key}"),
            });
        }
    }
    for connection in json.connections {
        let key = connection.key;
        if genome.connections.insert(key, connection).is_some() {
            return Err(GenomeFileError::Duplicate {
                path: name,
                gene: format!("connection {key:?}"),
            });
        }
    }
    Ok(genome)
}

#[cfg(test)]
mod tests {
    use super::*;
    use neat_core::{Config, Population};

    #[test]
    fn a_genome_comes_back_as_it_was_written() {
        let population = Population::new(Config::thesis_erl(), 5);
        let (_, genome) = &population.genomes()[0];
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("g.json");
        write(&path, genome).unwrap();
        assert_eq!(&read(&path).unwrap(), genome);
    }

    #[test]
    fn a_broken_file_is_named_in_the_error() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("broken.json");
        std::fs::write(&path, "{\"key\": 1, \"nodes\": [").unwrap();
        let err = read(&path).unwrap_err().to_string();
        assert!(
            err.contains("broken.json") && err.contains("not a genome"),
            "{err}"
        );
    }
}
