//! Widening a genome without changing what it computes, so that DDPG trains the evolved
//! policy with an actor of DDPG's own capacity (beyond the thesis, which trains the
//! genome as it is: often 20–30 weights).
//!
//! [`widen`] adds hidden layers of new `tanh` nodes beside the genome's own: the first
//! takes every input, each next one every node of the one before, and the last feeds
//! every output. Their connections into the outputs start at exactly 0, so the widened
//! genome's outputs equal the genome's for every observation (the idea of Net2Net, Chen,
//! Goodfellow and Shlens 2016); the other new weights start as burn's and PyTorch's
//! default dense layer, uniform in ±1/√fan-in, so the new units differ from one another
//! and the first gradient step reaches them through the output weights.

use neat_core::attributes::FloatAttributeConfig;
use neat_core::config::GenomeConfig;
use neat_core::genome::NodeIndexer;
use neat_core::rng::NeatRng;
use neat_core::{Activation, Aggregation, ConnectionGene, Genome, NodeGene, NodeKey};

use crate::error::ConvertError;

/// `genome` with hidden layers of `widths` new nodes added (see the module docs); the
/// same genome for no widths. The draws come from `seed` alone, so a seed gives one
/// widened genome wherever it runs.
pub fn widen(
    genome: &Genome,
    config: &GenomeConfig,
    widths: &[usize],
    seed: u64,
) -> Result<Genome, ConvertError> {
    let mut out = genome.clone();
    if widths.is_empty() {
        return Ok(out);
    }
    if let Some(layer) = widths.iter().position(|&w| w == 0) {
        return Err(ConvertError::Widen(format!(
            "layer {} of the widening has 0 nodes; every added layer needs at least 1",
            layer + 1
        )));
    }
    in_bounds("bias", 0.0, &config.bias)?;
    in_bounds("response", 1.0, &config.response)?;
    in_bounds("weight", 0.0, &config.weight)?;
    let mut rng = NeatRng::seed_from_u64(seed);
    let mut indexer = NodeIndexer::new(config);
    indexer.reserve_for(genome);
    let mut previous: Vec<NodeKey> = config.input_keys();
    for &width in widths {
        let bound = 1.0 / (previous.len() as f64).sqrt();
        in_bounds("weight", bound, &config.weight)?;
        in_bounds("weight", -bound, &config.weight)?;
        let layer: Vec<NodeKey> = (0..width).map(|_| indexer.next_key()).collect();
        for &node in &layer {
            out.nodes.insert(
                node,
                NodeGene {
                    key: node,
                    bias: 0.0,
                    response: 1.0,
                    activation: Activation::Tanh,
                    aggregation: Aggregation::Sum,
                },
            );
            for &from in &previous {
                connect(&mut out, from, node, rng.uniform_range(-bound, bound));
            }
        }
        previous = layer;
    }
    for output in config.output_keys() {
        for &from in &previous {
            connect(&mut out, from, output, 0.0);
        }
    }
    Ok(out)
}

fn connect(genome: &mut Genome, from: NodeKey, to: NodeKey, weight: f64) {
    let key = (from, to);
    genome.connections.insert(
        key,
        ConnectionGene {
            key,
            weight,
            enabled: true,
        },
    );
}

/// New genes must be genes the config allows, or the widened genome would not validate.
fn in_bounds(what: &str, value: f64, attribute: &FloatAttributeConfig) -> Result<(), ConvertError> {
    if (attribute.min_value..=attribute.max_value).contains(&value) {
        Ok(())
    } else {
        Err(ConvertError::Widen(format!(
            "a new {what} of {value} is outside the config's [{}, {}]",
            attribute.min_value, attribute.max_value
        )))
    }
}

#[cfg(test)]
mod tests {
    use burn::tensor::{Device, Tensor, TensorData};
    use ddpg_burn::Actor;
    use neat_core::{Config, FeedForwardNetwork, Population};

    use super::*;
    use crate::{ConvertOptions, GenomeActor};

    fn evolved_genomes() -> (Config, Vec<Genome>) {
        let config = Config::thesis_erl();
        let mut pop = Population::new(config.clone(), 7);
        // A few generations of mutation give hidden nodes and skip connections.
        pop.run(
            |genomes, _| {
                for (i, (_, g)) in genomes.iter_mut().enumerate() {
                    g.fitness = Some(i as f64);
                }
            },
            5,
        )
        .unwrap();
        let genomes = pop.genomes().iter().map(|(_, g)| g.clone()).collect();
        (config, genomes)
    }

    fn observations(n: usize) -> Vec<Vec<f64>> {
        let mut rng = NeatRng::seed_from_u64(3);
        (0..n)
            .map(|_| (0..12).map(|_| rng.uniform_range(-1.5, 1.5)).collect())
            .collect()
    }

    #[test]
    fn a_widened_genome_computes_exactly_what_the_genome_did() {
        let (config, genomes) = evolved_genomes();
        assert!(
            genomes.iter().any(|g| g.nodes.len() > 2),
            "some genomes have hidden nodes"
        );
        for genome in &genomes {
            let wide = widen(genome, &config.genome, &[16, 8], 1).unwrap();
            wide.validate(&config.genome).unwrap();
            assert_eq!(wide.nodes.len(), genome.nodes.len() + 24);
            let mut before = FeedForwardNetwork::create(genome, &config).unwrap();
            let mut after = FeedForwardNetwork::create(&wide, &config).unwrap();
            for obs in observations(20) {
                assert_eq!(
                    after.activate_to_vec(&obs).unwrap(),
                    before.activate_to_vec(&obs).unwrap()
                );
            }
        }
    }

    #[test]
    fn the_converted_widened_actor_trains_every_new_weight_and_starts_at_the_genome() {
        let (config, genomes) = evolved_genomes();
        let genome = &genomes[0];
        let wide = widen(genome, &config.genome, &[16, 8], 1).unwrap();
        let device = Device::flex();
        let actor =
            GenomeActor::from_genome(&wide, &config.genome, ConvertOptions::default(), &device)
                .unwrap();
        let plain =
            GenomeActor::from_genome(genome, &config.genome, ConvertOptions::default(), &device)
                .unwrap();
        let trained = |a: &GenomeActor| a.parameter_count().connection_weights;
        assert_eq!(
            trained(&actor),
            trained(&plain) + 12 * 16 + 16 * 8 + 8 * 2,
            "every new connection trains"
        );
        let obs: Vec<f32> = observations(8)
            .concat()
            .into_iter()
            .map(|x| x as f32)
            .collect();
        let run = |a: &GenomeActor| {
            a.forward(Tensor::from_data(
                TensorData::new(obs.clone(), [8, 12]),
                &device,
            ))
            .into_data()
            .try_to_vec::<f32>()
            .unwrap()
        };
        for (w, p) in run(&actor).iter().zip(run(&plain)) {
            assert!((w - p).abs() < 1e-6, "{w} vs {p}");
        }
        let back = actor.to_genome().unwrap();
        for (k, c) in &wide.connections {
            assert_eq!(
                back.connections.get(k),
                Some(c),
                "connection {k:?} comes back"
            );
        }
        assert_eq!(back.nodes, wide.nodes, "and every node");
    }

    #[test]
    fn a_seed_names_one_widening_and_no_widths_leave_the_genome() {
        let (config, genomes) = evolved_genomes();
        let g = &genomes[1];
        assert_eq!(widen(g, &config.genome, &[], 1).unwrap(), *g);
        let a = widen(g, &config.genome, &[10], 1).unwrap();
        assert_eq!(a, widen(g, &config.genome, &[10], 1).unwrap());
        assert_ne!(a, widen(g, &config.genome, &[10], 2).unwrap());
        let new_keys: Vec<NodeKey> = a
            .nodes
            .keys()
            .copied()
            .filter(|k| !g.nodes.contains_key(k))
            .collect();
        assert_eq!(new_keys.len(), 10);
        let max_old = g.nodes.keys().copied().max().unwrap();
        assert!(new_keys.iter().all(|&k| k > max_old), "fresh keys");
    }

    #[test]
    fn an_empty_layer_or_a_config_that_forbids_the_new_genes_is_refused() {
        let (mut config, genomes) = evolved_genomes();
        let err = widen(&genomes[0], &config.genome, &[8, 0], 1).unwrap_err();
        assert!(err.to_string().contains("layer 2"), "{err}");
        config.genome.response.min_value = 2.0;
        config.genome.response.max_value = 3.0;
        let err = widen(&genomes[0], &config.genome, &[8], 1).unwrap_err();
        assert!(err.to_string().contains("response of 1"), "{err}");
    }
}
