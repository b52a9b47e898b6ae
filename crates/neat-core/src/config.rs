//! The whole NEAT configuration, read from a neat-python INI file as it is.
//!
//! Sections `[NEAT]`, `[DefaultGenome]`, `[DefaultSpeciesSet]`, `[DefaultStagnation]` and
//! `[DefaultReproduction]`, every key neat-python 0.92 knows (plus 2.0's `seed` and
//! `time_constant_*`), 0.92's defaults, and an error naming section, key and value for
//! anything malformed or unknown. Other sections are left to the user's program.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::activations::Activation;
use crate::aggregations::Aggregation;
use crate::attributes::{
    BoolAttributeConfig, ChoiceAttributeConfig, FloatAttributeConfig, InitType,
};
use crate::ini::{Ini, IniError};
use crate::keys::NodeKey;

/// What went wrong reading a config.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read config file {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// An error inside a named file.
    #[error("{path}: {source}")]
    InFile {
        path: PathBuf,
        source: Box<ConfigError>,
    },
    /// The INI text is malformed.
    #[error(transparent)]
    Syntax(#[from] IniError),
    /// A required section is absent.
    #[error("section [{section}] not found")]
    MissingSection { section: String },
    /// A required key (one without a default) is absent.
    #[error("section [{section}]: missing key {key:?}")]
    MissingKey { section: String, key: String },
    /// A key neat-python does not know.
    #[error("section [{section}]: unknown key {key:?} (value {value:?})")]
    UnknownKey {
        section: String,
        key: String,
        value: String,
    },
    /// A value that does not convert or is out of range.
    #[error("section [{section}], key {key:?}: invalid value {value:?}: {reason}")]
    InvalidValue {
        section: String,
        key: String,
        value: String,
        reason: String,
    },
}

/// Which statistic of the population's fitnesses is compared with `fitness_threshold`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FitnessCriterion {
    /// The best fitness ≥ threshold.
    Max,
    /// The worst fitness ≥ threshold (neat-python 0.92/2.0: not minimisation).
    Min,
    /// The mean fitness ≥ threshold.
    Mean,
}

impl FitnessCriterion {
    /// Applies the statistic to a non-empty list of fitnesses.
    pub fn apply(self, fitnesses: &[f64]) -> f64 {
        match self {
            FitnessCriterion::Max => fitnesses.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            FitnessCriterion::Min => fitnesses.iter().copied().fold(f64::INFINITY, f64::min),
            FitnessCriterion::Mean => fitnesses.iter().sum::<f64>() / fitnesses.len() as f64,
        }
    }
}

/// `species_fitness_func`: how a species' fitness is summarised for stagnation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpeciesFitnessFunc {
    Max,
    Min,
    Mean,
    /// The upper median, `sorted[n / 2]`.
    Median,
    /// The average of the two middle values.
    Median2,
}

impl SpeciesFitnessFunc {
    /// Applies the summary to a non-empty list of fitnesses.
    pub fn apply(self, values: &[f64]) -> f64 {
        let sorted = || {
            let mut v = values.to_vec();
            v.sort_by(f64::total_cmp);
            v
        };
        match self {
            SpeciesFitnessFunc::Max => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            SpeciesFitnessFunc::Min => values.iter().copied().fold(f64::INFINITY, f64::min),
            SpeciesFitnessFunc::Mean => values.iter().sum::<f64>() / values.len() as f64,
            SpeciesFitnessFunc::Median => {
                let v = sorted();
                v[v.len() / 2]
            }
            SpeciesFitnessFunc::Median2 => {
                let v = sorted();
                let n = v.len();
                if n % 2 == 1 {
                    v[n / 2]
                } else {
                    (v[n / 2 - 1] + v[n / 2]) / 2.0
                }
            }
        }
    }
}

/// `initial_connection`: how the first genomes are wired.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum InitialConnection {
    /// No connections.
    Unconnected,
    /// One random input to every output (`fs_neat_nohidden`, alias `fs_neat`).
    FsNeatNoHidden,
    /// One random input to every hidden and output node.
    FsNeatHidden,
    /// Inputs→hidden→outputs; inputs→outputs only without hidden nodes (`full_nodirect`,
    /// alias `full`).
    FullNoDirect,
    /// Inputs→hidden→outputs and inputs→outputs.
    FullDirect,
    /// A random fraction of `FullNoDirect`'s connections (`partial_nodirect F`, alias `partial F`).
    PartialNoDirect(f64),
    /// A random fraction of `FullDirect`'s connections.
    PartialDirect(f64),
}

/// `structural_mutation_surer`: `true`, `false` or `default` (= `single_structural_mutation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StructuralMutationSurer {
    True,
    False,
    Default,
}

/// What a network does with a node that has no enabled input: `orphan_nodes` in
/// `[DefaultGenome]`, a key of ours (neat-python ignores keys it does not know).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum OrphanNodes {
    /// `bias` (default): neat-python 2.0's fix of its issue #255, the node is a bias neuron
    /// and outputs `act(bias)`.
    #[default]
    Bias,
    /// `skip`: neat-python 0.92, the node is never evaluated, nor anything depending on it,
    /// and an output that is not evaluated reads 0.0. It changes the fitness landscape:
    /// with `bias`, a genome that lost every connection still scores (XOR: a constant 0.5
    /// earns 3.0 of 4), which is why 0.92 solves XOR more often than 2.0 (docs/neat.md).
    Skip,
}

/// `[NEAT]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NeatConfig {
    pub pop_size: usize,
    pub fitness_criterion: FitnessCriterion,
    pub fitness_threshold: f64,
    pub reset_on_extinction: bool,
    /// 0.92's default `False` (2.0 requires the key).
    pub no_fitness_termination: bool,
    /// neat-python 2.0's optional `seed`; [`crate::Population::from_config_seed`] uses it.
    pub seed: Option<u64>,
}

/// `[DefaultGenome]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenomeConfig {
    pub num_inputs: usize,
    pub num_outputs: usize,
    pub num_hidden: usize,
    pub feed_forward: bool,
    pub initial_connection: InitialConnection,
    pub compatibility_disjoint_coefficient: f64,
    pub compatibility_weight_coefficient: f64,
    pub conn_add_prob: f64,
    pub conn_delete_prob: f64,
    pub node_add_prob: f64,
    pub node_delete_prob: f64,
    pub single_structural_mutation: bool,
    pub structural_mutation_surer: StructuralMutationSurer,
    /// Older checkpoints have no such field: they read as the default.
    #[serde(default)]
    pub orphan_nodes: OrphanNodes,
    pub bias: FloatAttributeConfig,
    pub response: FloatAttributeConfig,
    pub activation: ChoiceAttributeConfig<Activation>,
    pub aggregation: ChoiceAttributeConfig<Aggregation>,
    pub weight: FloatAttributeConfig,
    pub enabled: BoolAttributeConfig,
}

impl GenomeConfig {
    /// Input pin keys `-1, -2, …, -num_inputs`.
    pub fn input_keys(&self) -> Vec<NodeKey> {
        (1..=self.num_inputs as NodeKey).map(|i| -i).collect()
    }

    /// Output node keys `0, 1, …, num_outputs − 1`.
    pub fn output_keys(&self) -> Vec<NodeKey> {
        (0..self.num_outputs as NodeKey).collect()
    }

    /// Whether `key` is an input pin.
    pub fn is_input(&self, key: NodeKey) -> bool {
        key < 0 && key >= -(self.num_inputs as NodeKey)
    }

    /// Whether `key` is an output node.
    pub fn is_output(&self, key: NodeKey) -> bool {
        key >= 0 && key < self.num_outputs as NodeKey
    }

    /// Whether the "surer" structural mutations are on.
    pub fn structural_mutation_surer(&self) -> bool {
        match self.structural_mutation_surer {
            StructuralMutationSurer::True => true,
            StructuralMutationSurer::False => false,
            StructuralMutationSurer::Default => self.single_structural_mutation,
        }
    }
}

/// `[DefaultSpeciesSet]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeciesSetConfig {
    pub compatibility_threshold: f64,
}

/// `[DefaultStagnation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StagnationConfig {
    pub species_fitness_func: SpeciesFitnessFunc,
    pub max_stagnation: usize,
    pub species_elitism: usize,
}

/// `[DefaultReproduction]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReproductionConfig {
    pub elitism: usize,
    pub survival_threshold: f64,
    /// 0.92's default 2 (2.0 uses 1).
    pub min_species_size: usize,
}

/// A complete configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub neat: NeatConfig,
    pub genome: GenomeConfig,
    pub species_set: SpeciesSetConfig,
    pub stagnation: StagnationConfig,
    pub reproduction: ReproductionConfig,
    /// Things neat-python would warn about (aliases with hidden nodes and the like).
    pub warnings: Vec<String>,
}

/// The thesis's Appendix A NEAT config (12 inputs, 2 outputs, pop 30).
pub const THESIS_NEAT_INI: &str = include_str!("../configs/thesis-neat.ini");
/// The thesis's Appendix C config for the NEAT phase of ERL.
pub const THESIS_ERL_INI: &str = include_str!("../configs/thesis-erl.ini");
/// neat-python's standard XOR example config (`examples/xor/config-feedforward`).
pub const XOR_INI: &str = include_str!("../configs/xor.ini");

impl Config {
    /// Reads and parses a neat-python INI file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ConfigError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str(&text).map_err(|e| ConfigError::InFile {
            path: path.to_path_buf(),
            source: Box::new(e),
        })
    }

    /// Parses neat-python INI text.
    #[allow(clippy::should_implement_trait)] // also implemented; this needs no import
    pub fn from_str(text: &str) -> Result<Self, ConfigError> {
        let ini = Ini::parse(text)?;
        let mut warnings = Vec::new();
        let neat = read_neat(&ini)?;
        let genome = read_genome(&ini, &mut warnings)?;
        let species_set = {
            let mut s = Section::open(&ini, "DefaultSpeciesSet", false)?;
            let c = SpeciesSetConfig {
                compatibility_threshold: s.float("compatibility_threshold", None)?,
            };
            s.finish()?;
            c
        };
        let stagnation = {
            let mut s = Section::open(&ini, "DefaultStagnation", false)?;
            let func = s.text("species_fitness_func", Some("mean"))?;
            let species_fitness_func = match func.as_str() {
                "max" => SpeciesFitnessFunc::Max,
                "min" => SpeciesFitnessFunc::Min,
                "mean" => SpeciesFitnessFunc::Mean,
                "median" => SpeciesFitnessFunc::Median,
                "median2" => SpeciesFitnessFunc::Median2,
                _ => {
                    return Err(s.invalid(
                        "species_fitness_func",
                        &func,
                        "expected max, min, mean, median or median2",
                    ));
                }
            };
            let c = StagnationConfig {
                species_fitness_func,
                max_stagnation: s.count("max_stagnation", Some(15))?,
                species_elitism: s.count("species_elitism", Some(0))?,
            };
            s.finish()?;
            c
        };
        let reproduction = {
            let mut s = Section::open(&ini, "DefaultReproduction", false)?;
            let c = ReproductionConfig {
                elitism: s.count("elitism", Some(0))?,
                survival_threshold: s.float("survival_threshold", Some(0.2))?,
                min_species_size: s.count("min_species_size", Some(2))?,
            };
            s.finish()?;
            c
        };
        Ok(Config {
            neat,
            genome,
            species_set,
            stagnation,
            reproduction,
            warnings,
        })
    }

    /// The thesis's Appendix A config (`configs/thesis-neat.ini`).
    pub fn thesis_neat() -> Self {
        Self::from_str(THESIS_NEAT_INI).expect("shipped thesis-neat.ini parses (tested)")
    }

    /// The thesis's Appendix C config (`configs/thesis-erl.ini`).
    pub fn thesis_erl() -> Self {
        Self::from_str(THESIS_ERL_INI).expect("shipped thesis-erl.ini parses (tested)")
    }

    /// neat-python's XOR example config (`configs/xor.ini`).
    pub fn xor() -> Self {
        Self::from_str(XOR_INI).expect("shipped xor.ini parses (tested)")
    }
}

impl FromStr for Config {
    type Err = ConfigError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Config::from_str(s)
    }
}

/// One section being read: tracks which keys were used so the rest can be reported.
struct Section {
    name: &'static str,
    items: BTreeMap<String, String>,
    used: BTreeSet<String>,
    /// `[NEAT]` uses configparser's `getboolean` (yes/no/on/off/1/0); the other
    /// sections accept only `true`/`false`.
    configparser_bools: bool,
}

impl Section {
    fn open(ini: &Ini, name: &'static str, configparser_bools: bool) -> Result<Self, ConfigError> {
        let items = ini
            .items(name)
            .ok_or_else(|| ConfigError::MissingSection {
                section: name.to_string(),
            })??;
        Ok(Self {
            name,
            items,
            used: BTreeSet::new(),
            configparser_bools,
        })
    }

    fn invalid(&self, key: &str, value: &str, reason: &str) -> ConfigError {
        ConfigError::InvalidValue {
            section: self.name.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    fn raw(&mut self, key: &str) -> Option<String> {
        self.used.insert(key.to_string());
        self.items.get(key).cloned()
    }

    fn missing(&self, key: &str) -> ConfigError {
        ConfigError::MissingKey {
            section: self.name.to_string(),
            key: key.to_string(),
        }
    }

    fn text(&mut self, key: &str, default: Option<&str>) -> Result<String, ConfigError> {
        match (self.raw(key), default) {
            (Some(v), _) => Ok(v),
            (None, Some(d)) => Ok(d.to_string()),
            (None, None) => Err(self.missing(key)),
        }
    }

    fn float(&mut self, key: &str, default: Option<f64>) -> Result<f64, ConfigError> {
        match (self.raw(key), default) {
            (Some(v), _) => parse_python_float(&v)
                .ok_or_else(|| self.invalid(key, &v, "expected a number (Python float())")),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(self.missing(key)),
        }
    }

    fn int(&mut self, key: &str, default: Option<i64>) -> Result<i64, ConfigError> {
        match (self.raw(key), default) {
            (Some(v), _) => parse_python_int(&v)
                .ok_or_else(|| self.invalid(key, &v, "expected an integer (Python int())")),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(self.missing(key)),
        }
    }

    /// A non-negative integer.
    fn count(&mut self, key: &str, default: Option<usize>) -> Result<usize, ConfigError> {
        let v = self.int(key, default.map(|d| d as i64))?;
        usize::try_from(v).map_err(|_| self.invalid(key, &v.to_string(), "must not be negative"))
    }

    fn boolean(&mut self, key: &str, default: Option<bool>) -> Result<bool, ConfigError> {
        let Some(v) = self.raw(key) else {
            return default.ok_or_else(|| self.missing(key));
        };
        let lower = v.to_lowercase();
        let parsed = if self.configparser_bools {
            match lower.as_str() {
                "1" | "yes" | "true" | "on" => Some(true),
                "0" | "no" | "false" | "off" => Some(false),
                _ => None,
            }
        } else {
            match lower.as_str() {
                "true" => Some(true),
                "false" => Some(false),
                _ => None,
            }
        };
        parsed.ok_or_else(|| {
            let expected = if self.configparser_bools {
                "expected true/false, yes/no, on/off or 1/0"
            } else {
                "expected True or False"
            };
            self.invalid(key, &v, expected)
        })
    }

    fn float_attribute(&mut self, name: &str) -> Result<FloatAttributeConfig, ConfigError> {
        let key = |s: &str| format!("{name}_{s}");
        let init_type_key = key("init_type");
        let init_type_raw = self.text(&init_type_key, Some("gaussian"))?;
        let lower = init_type_raw.to_lowercase();
        let init_type = if lower.contains("gauss") || lower.contains("normal") {
            InitType::Gaussian
        } else if lower.contains("uniform") {
            InitType::Uniform
        } else {
            return Err(self.invalid(
                &init_type_key,
                &init_type_raw,
                "expected gaussian, normal or uniform",
            ));
        };
        let c = FloatAttributeConfig {
            init_mean: self.float(&key("init_mean"), None)?,
            init_stdev: self.float(&key("init_stdev"), None)?,
            init_type,
            replace_rate: self.float(&key("replace_rate"), None)?,
            mutate_rate: self.float(&key("mutate_rate"), None)?,
            mutate_power: self.float(&key("mutate_power"), None)?,
            max_value: self.float(&key("max_value"), None)?,
            min_value: self.float(&key("min_value"), None)?,
        };
        if c.max_value < c.min_value {
            return Err(self.invalid(
                &key("max_value"),
                &c.max_value.to_string(),
                &format!("smaller than {name}_min_value = {}", c.min_value),
            ));
        }
        Ok(c)
    }

    fn choice_attribute<T: FromStr + Copy>(
        &mut self,
        name: &str,
        default_options: &str,
    ) -> Result<ChoiceAttributeConfig<T>, ConfigError> {
        let options_key = format!("{name}_options");
        let options_raw = self.text(&options_key, Some(default_options))?;
        // neat-python splits on single spaces (so two spaces make an empty option);
        // splitting on any whitespace is what the user meant.
        let mut options = Vec::new();
        for word in options_raw.split_whitespace() {
            let v = word.parse::<T>().map_err(|_| {
                self.invalid(
                    &options_key,
                    &options_raw,
                    &format!("unknown {name} function {word:?}"),
                )
            })?;
            options.push(v);
        }
        if options.is_empty() {
            return Err(self.invalid(&options_key, &options_raw, "no options given"));
        }
        let default_key = format!("{name}_default");
        let default_raw = self.text(&default_key, Some("random"))?;
        let default = match default_raw.to_lowercase().as_str() {
            "random" | "none" => None,
            _ => Some(default_raw.parse::<T>().map_err(|_| {
                self.invalid(
                    &default_key,
                    &default_raw,
                    &format!("unknown {name} function"),
                )
            })?),
        };
        Ok(ChoiceAttributeConfig {
            default,
            options,
            mutate_rate: self.float(&format!("{name}_mutate_rate"), None)?,
        })
    }

    /// Errors on the first key that was never asked for.
    fn finish(self) -> Result<(), ConfigError> {
        match self.items.iter().find(|(k, _)| !self.used.contains(*k)) {
            Some((k, v)) => Err(ConfigError::UnknownKey {
                section: self.name.to_string(),
                key: k.clone(),
                value: v.clone(),
            }),
            None => Ok(()),
        }
    }
}

fn read_neat(ini: &Ini) -> Result<NeatConfig, ConfigError> {
    let mut s = Section::open(ini, "NEAT", true)?;
    let pop_size = s.count("pop_size", None)?;
    if pop_size == 0 {
        return Err(s.invalid("pop_size", "0", "must be at least 1"));
    }
    let criterion = s.text("fitness_criterion", None)?;
    let fitness_criterion = match criterion.as_str() {
        "max" => FitnessCriterion::Max,
        "min" => FitnessCriterion::Min,
        "mean" => FitnessCriterion::Mean,
        _ => return Err(s.invalid("fitness_criterion", &criterion, "expected max, min or mean")),
    };
    let fitness_threshold = s.float("fitness_threshold", None)?;
    let reset_on_extinction = s.boolean("reset_on_extinction", None)?;
    let no_fitness_termination = s.boolean("no_fitness_termination", Some(false))?;
    let seed = match s.raw("seed") {
        None => None,
        Some(v) => Some(
            parse_python_int(&v)
                .and_then(|i| u64::try_from(i).ok())
                .ok_or_else(|| s.invalid("seed", &v, "expected a non-negative integer"))?,
        ),
    };
    s.finish()?;
    Ok(NeatConfig {
        pop_size,
        fitness_criterion,
        fitness_threshold,
        reset_on_extinction,
        no_fitness_termination,
        seed,
    })
}

fn read_genome(ini: &Ini, warnings: &mut Vec<String>) -> Result<GenomeConfig, ConfigError> {
    let mut s = Section::open(ini, "DefaultGenome", false)?;
    let num_inputs = s.count("num_inputs", None)?;
    let num_outputs = s.count("num_outputs", None)?;
    if num_outputs == 0 {
        return Err(s.invalid("num_outputs", "0", "must be at least 1"));
    }
    let num_hidden = s.count("num_hidden", None)?;
    let feed_forward = s.boolean("feed_forward", None)?;
    let initial_connection = read_initial_connection(&mut s, num_hidden, warnings)?;
    let surer_raw = s.text("structural_mutation_surer", Some("default"))?;
    let structural_mutation_surer = match surer_raw.to_lowercase().as_str() {
        "1" | "yes" | "true" | "on" => StructuralMutationSurer::True,
        "0" | "no" | "false" | "off" => StructuralMutationSurer::False,
        "default" => StructuralMutationSurer::Default,
        _ => {
            return Err(s.invalid(
                "structural_mutation_surer",
                &surer_raw,
                "expected true, false or default",
            ));
        }
    };
    let orphan_raw = s.text("orphan_nodes", Some("bias"))?;
    let orphan_nodes = match orphan_raw.to_lowercase().as_str() {
        "bias" => OrphanNodes::Bias,
        "skip" => OrphanNodes::Skip,
        _ => {
            return Err(s.invalid(
                "orphan_nodes",
                &orphan_raw,
                "expected bias (neat-python 2.0) or skip (0.92)",
            ));
        }
    };
    let enabled_default_raw = s.text("enabled_default", None)?;
    let enabled_default = match enabled_default_raw.to_lowercase().as_str() {
        "1" | "on" | "yes" | "true" => Some(true),
        "0" | "off" | "no" | "false" => Some(false),
        "random" | "none" => None,
        _ => {
            return Err(s.invalid(
                "enabled_default",
                &enabled_default_raw,
                "expected true, false or random",
            ));
        }
    };
    let genome = GenomeConfig {
        num_inputs,
        num_outputs,
        num_hidden,
        feed_forward,
        initial_connection,
        compatibility_disjoint_coefficient: s.float("compatibility_disjoint_coefficient", None)?,
        compatibility_weight_coefficient: s.float("compatibility_weight_coefficient", None)?,
        conn_add_prob: s.float("conn_add_prob", None)?,
        conn_delete_prob: s.float("conn_delete_prob", None)?,
        node_add_prob: s.float("node_add_prob", None)?,
        node_delete_prob: s.float("node_delete_prob", None)?,
        single_structural_mutation: s.boolean("single_structural_mutation", Some(false))?,
        structural_mutation_surer,
        orphan_nodes,
        bias: s.float_attribute("bias")?,
        response: s.float_attribute("response")?,
        activation: s.choice_attribute("activation", "sigmoid")?,
        aggregation: s.choice_attribute("aggregation", "sum")?,
        weight: s.float_attribute("weight")?,
        enabled: BoolAttributeConfig {
            default: enabled_default,
            mutate_rate: s.float("enabled_mutate_rate", None)?,
            rate_to_true_add: s.float("enabled_rate_to_true_add", Some(0.0))?,
            rate_to_false_add: s.float("enabled_rate_to_false_add", Some(0.0))?,
        },
    };
    // neat-python 2.0's per-node time constant (CTRNN only): accepted and checked, unused.
    for suffix in [
        "init_mean",
        "init_stdev",
        "replace_rate",
        "mutate_rate",
        "mutate_power",
        "max_value",
        "min_value",
    ] {
        s.float(&format!("time_constant_{suffix}"), Some(0.0))?;
    }
    s.text("time_constant_init_type", Some("gaussian"))?;
    s.finish()?;
    Ok(genome)
}

fn read_initial_connection(
    s: &mut Section,
    num_hidden: usize,
    warnings: &mut Vec<String>,
) -> Result<InitialConnection, ConfigError> {
    const KEY: &str = "initial_connection";
    let raw = s.text(KEY, Some("unconnected"))?;
    let mut words = raw.split_whitespace();
    let name = words.next().unwrap_or("");
    let fraction = if raw.contains("partial") {
        let (Some(f), None) = (words.next(), words.next()) else {
            return Err(s.invalid(
                KEY,
                &raw,
                "expected `partial_direct F` or `partial_nodirect F`",
            ));
        };
        let f = parse_python_float(f)
            .filter(|f| (0.0..=1.0).contains(f))
            .ok_or_else(|| s.invalid(KEY, &raw, "the fraction must be a number in [0, 1]"))?;
        Some(f)
    } else {
        if words.next().is_some() {
            return Err(s.invalid(KEY, &raw, "unexpected extra words"));
        }
        None
    };
    let alias = |alias: &str, meant: &str, other: &str, warnings: &mut Vec<String>| {
        if num_hidden > 0 {
            warnings.push(format!(
                "initial_connection = {alias} with hidden nodes means {meant}; write {meant} or {other} to say which"
            ));
        }
    };
    let conn = match (name, fraction) {
        ("unconnected", None) => InitialConnection::Unconnected,
        ("fs_neat_nohidden", None) => InitialConnection::FsNeatNoHidden,
        ("fs_neat", None) => {
            alias("fs_neat", "fs_neat_nohidden", "fs_neat_hidden", warnings);
            InitialConnection::FsNeatNoHidden
        }
        ("fs_neat_hidden", None) => InitialConnection::FsNeatHidden,
        ("full_nodirect", None) => InitialConnection::FullNoDirect,
        ("full", None) => {
            alias("full", "full_nodirect", "full_direct", warnings);
            InitialConnection::FullNoDirect
        }
        ("full_direct", None) => InitialConnection::FullDirect,
        ("partial_nodirect", Some(f)) => InitialConnection::PartialNoDirect(f),
        ("partial", Some(f)) => {
            alias("partial", "partial_nodirect", "partial_direct", warnings);
            InitialConnection::PartialNoDirect(f)
        }
        ("partial_direct", Some(f)) => InitialConnection::PartialDirect(f),
        _ => {
            return Err(s.invalid(
                KEY,
                &raw,
                "expected unconnected, fs_neat_nohidden, fs_neat, fs_neat_hidden, full_nodirect, \
                 full, full_direct, partial_nodirect F, partial F or partial_direct F",
            ));
        }
    };
    Ok(conn)
}

/// Python's `float()` on a stripped string: decimal or exponent notation, `inf`,
/// `infinity`, `nan` (any case), and `_` between digits.
fn parse_python_float(s: &str) -> Option<f64> {
    let cleaned = strip_digit_underscores(s.trim())?;
    cleaned.parse::<f64>().ok()
}

/// Python's `int()` on a string: optional sign, decimal digits, `_` between digits.
fn parse_python_int(s: &str) -> Option<i64> {
    let cleaned = strip_digit_underscores(s.trim())?;
    let digits = cleaned.trim_start_matches(['+', '-']);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    cleaned.parse::<i64>().ok()
}

fn strip_digit_underscores(s: &str) -> Option<String> {
    if !s.contains('_') {
        return Some(s.to_string());
    }
    let b = s.as_bytes();
    for (i, &c) in b.iter().enumerate() {
        if c == b'_' {
            let ok =
                i > 0 && i + 1 < b.len() && b[i - 1].is_ascii_digit() && b[i + 1].is_ascii_digit();
            if !ok {
                return None;
            }
        }
    }
    Some(s.replace('_', ""))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_configs_parse_with_their_values() {
        let a = Config::thesis_neat();
        assert_eq!(a.neat.pop_size, 30);
        assert_eq!(a.neat.fitness_threshold, 200_000.0);
        assert_eq!((a.genome.num_inputs, a.genome.num_outputs), (12, 2));
        assert_eq!(a.genome.initial_connection, InitialConnection::FullDirect);
        assert_eq!(a.genome.activation.default, Some(Activation::Tanh));
        assert_eq!(a.genome.enabled.mutate_rate, 0.15);
        assert_eq!(a.stagnation.species_fitness_func, SpeciesFitnessFunc::Max);
        assert_eq!(a.stagnation.max_stagnation, 10);
        assert_eq!(a.reproduction.elitism, 2);
        assert_eq!(a.reproduction.min_species_size, 2);
        assert!(!a.genome.single_structural_mutation);

        let c = Config::thesis_erl();
        assert_eq!(c.neat.fitness_threshold, 1e9);
        assert_eq!(c.genome.initial_connection, InitialConnection::FullNoDirect);
        assert_eq!(
            (c.genome.node_add_prob, c.genome.node_delete_prob),
            (0.7, 0.3)
        );
        assert_eq!(c.species_set.compatibility_threshold, 1.0);
        assert_eq!(c.stagnation.species_fitness_func, SpeciesFitnessFunc::Mean);
        assert_eq!(
            (c.genome.response.min_value, c.genome.response.max_value),
            (1.0, 1.0)
        );

        let x = Config::xor();
        assert_eq!(x.neat.pop_size, 150);
        assert_eq!(x.neat.fitness_threshold, 3.9);
        assert_eq!((x.genome.num_inputs, x.genome.num_outputs), (2, 1));
        assert_eq!(x.genome.activation.options, vec![Activation::Sigmoid]);
        assert!(x.warnings.is_empty());
    }

    fn with(key_line: &str, section: &str) -> Result<Config, ConfigError> {
        let mut out = String::new();
        for line in XOR_INI.lines() {
            out.push_str(line);
            out.push('\n');
            if line.trim() == format!("[{section}]") {
                out.push_str(key_line);
                out.push('\n');
            }
        }
        Config::from_str(&out)
    }

    fn replace(from: &str, to: &str) -> Result<Config, ConfigError> {
        assert!(XOR_INI.contains(from), "{from}");
        Config::from_str(&XOR_INI.replacen(from, to, 1))
    }

    #[test]
    fn unknown_keys_are_named_in_every_section() {
        for section in [
            "NEAT",
            "DefaultGenome",
            "DefaultSpeciesSet",
            "DefaultStagnation",
            "DefaultReproduction",
        ] {
            match with("bogus_key = 3", section) {
                Err(ConfigError::UnknownKey {
                    section: s,
                    key,
                    value,
                }) => {
                    assert_eq!(
                        (s.as_str(), key.as_str(), value.as_str()),
                        (section, "bogus_key", "3")
                    );
                }
                other => panic!("{section}: {other:?}"),
            }
        }
    }

    #[test]
    fn bool_dialects_differ_by_section_as_in_neat_python() {
        assert!(
            replace("reset_on_extinction   = False", "reset_on_extinction = yes")
                .unwrap()
                .neat
                .reset_on_extinction
        );
        let e = replace("feed_forward            = True", "feed_forward = yes").unwrap_err();
        assert!(
            matches!(e, ConfigError::InvalidValue { ref key, .. } if key == "feed_forward"),
            "{e}"
        );
    }

    #[test]
    fn inline_comments_are_part_of_the_value() {
        let e = replace("elitism            = 2", "elitism = 2  # two elites").unwrap_err();
        match e {
            ConfigError::InvalidValue {
                section,
                key,
                value,
                ..
            } => {
                assert_eq!(
                    (section.as_str(), key.as_str(), value.as_str()),
                    ("DefaultReproduction", "elitism", "2  # two elites")
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn ints_reject_floats_and_floats_accept_python_forms() {
        assert!(matches!(
            replace("pop_size              = 150", "pop_size = 150.0"),
            Err(ConfigError::InvalidValue { .. })
        ));
        let c = replace(
            "fitness_threshold     = 3.9",
            "fitness_threshold = 1_000e-3",
        )
        .unwrap();
        assert_eq!(c.neat.fitness_threshold, 1.0);
        let c = replace("fitness_threshold     = 3.9", "fitness_threshold = inf").unwrap();
        assert_eq!(c.neat.fitness_threshold, f64::INFINITY);
    }

    #[test]
    fn missing_keys_and_sections_and_defaults() {
        let e = replace("bias_mutate_rate        = 0.7\n", "").unwrap_err();
        assert!(
            matches!(e, ConfigError::MissingKey { ref section, ref key } if section == "DefaultGenome" && key == "bias_mutate_rate")
        );
        let e = replace("[DefaultStagnation]", "[Other]").unwrap_err();
        assert!(
            matches!(e, ConfigError::MissingSection { ref section } if section == "DefaultStagnation")
        );
        // Keys with defaults may be omitted: 0.92's defaults.
        let c = replace("species_fitness_func = max\n", "").unwrap();
        assert_eq!(c.stagnation.species_fitness_func, SpeciesFitnessFunc::Mean);
        let c = replace("elitism            = 2\n", "").unwrap();
        assert_eq!(c.reproduction.elitism, 0);
        assert!(!c.neat.no_fitness_termination);
    }

    #[test]
    fn initial_connection_forms() {
        let c = replace(
            "initial_connection      = full",
            "initial_connection = partial_direct 0.5",
        )
        .unwrap();
        assert_eq!(
            c.genome.initial_connection,
            InitialConnection::PartialDirect(0.5)
        );
        assert!(
            replace(
                "initial_connection      = full",
                "initial_connection = partial_direct 1.5"
            )
            .is_err()
        );
        assert!(
            replace(
                "initial_connection      = full",
                "initial_connection = partial_direct"
            )
            .is_err()
        );
        assert!(
            replace(
                "initial_connection      = full",
                "initial_connection = fully"
            )
            .is_err()
        );
        let c = replace("num_hidden              = 0", "num_hidden = 2").unwrap();
        assert_eq!(c.warnings.len(), 1, "full with hidden nodes warns");
    }

    #[test]
    fn options_and_surer_and_enabled_default() {
        let c = replace(
            "activation_options      = sigmoid",
            "activation_options = sigmoid  tanh\trelu",
        )
        .unwrap();
        assert_eq!(
            c.genome.activation.options,
            vec![Activation::Sigmoid, Activation::Tanh, Activation::Relu]
        );
        assert!(
            replace(
                "activation_options      = sigmoid",
                "activation_options = sigmoid tanhh"
            )
            .is_err()
        );
        assert_eq!(
            with("orphan_nodes = skip", "DefaultGenome")
                .unwrap()
                .genome
                .orphan_nodes,
            OrphanNodes::Skip
        );
        let e = with("orphan_nodes = zero", "DefaultGenome").unwrap_err();
        assert!(e.to_string().contains("orphan_nodes"), "{e}");
        let c = with("structural_mutation_surer = on", "DefaultGenome").unwrap();
        assert!(c.genome.structural_mutation_surer());
        assert!(with("structural_mutation_surer = maybe", "DefaultGenome").is_err());
        let c = replace("enabled_default         = True", "enabled_default = random").unwrap();
        assert_eq!(c.genome.enabled.default, None);
        let e = replace("weight_min_value        = -30", "weight_min_value = 31").unwrap_err();
        assert!(
            matches!(e, ConfigError::InvalidValue { ref key, .. } if key == "weight_max_value")
        );
    }

    #[test]
    fn neat_python_2_keys_are_accepted() {
        let c = with("seed = 42", "NEAT").unwrap();
        assert_eq!(c.neat.seed, Some(42));
        assert!(with("time_constant_init_mean = 1.0", "DefaultGenome").is_ok());
    }

    #[test]
    fn from_file_names_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.ini");
        std::fs::write(&p, "[NEAT]\npop_size = x\n").unwrap();
        let msg = Config::from_file(&p).unwrap_err().to_string();
        assert!(
            msg.contains("bad.ini") && msg.contains("pop_size") && msg.contains("\"x\""),
            "{msg}"
        );
        assert!(matches!(
            Config::from_file(dir.path().join("nope.ini")),
            Err(ConfigError::Io { .. })
        ));
    }
}
