//! Property tests: any sequence of mutations and crossovers yields a valid genome
//! (outputs present, no dangling or cyclic connections in feed-forward mode, attributes
//! within bounds) whose network builds and gives finite outputs.

use neat_core::config::InitialConnection;
use neat_core::genome::NodeIndexer;
use neat_core::rng::NeatRng;
use neat_core::{Config, FeedForwardNetwork, Genome, feed_forward_layers};
use proptest::prelude::*;

fn config(which: u8, single: bool, surer: bool, init: u8) -> Config {
    let mut c = match which % 3 {
        0 => Config::thesis_neat(),
        1 => Config::thesis_erl(),
        _ => Config::xor(),
    };
    c.genome.single_structural_mutation = single;
    if surer {
        c.genome.structural_mutation_surer = neat_core::config::StructuralMutationSurer::True;
    }
    c.genome.initial_connection = match init % 5 {
        0 => c.genome.initial_connection,
        1 => InitialConnection::Unconnected,
        2 => InitialConnection::PartialDirect(0.5),
        3 => InitialConnection::FsNeatHidden,
        _ => InitialConnection::FullDirect,
    };
    c.genome.num_hidden = usize::from(init % 3);
    c
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn mutation_and_crossover_keep_genomes_valid(
        seed in any::<u64>(),
        which in 0u8..3,
        single in any::<bool>(),
        surer in any::<bool>(),
        init in 0u8..15,
        rounds in 1usize..40,
    ) {
        let config = config(which, single, surer, init);
        let gc = &config.genome;
        let mut rng = NeatRng::seed_from_u64(seed);
        let mut ix = NodeIndexer::new(gc);
        let mut pool: Vec<Genome> = (0..4).map(|k| Genome::new_initial(k, gc, &mut ix, &mut rng)).collect();
        for round in 0..rounds {
            let i = rng.below(pool.len());
            let j = rng.below(pool.len());
            pool[i].fitness = Some(rng.uniform());
            pool[j].fitness = Some(rng.uniform());
            let mut child = Genome::crossover(100 + round as u64, &pool[i], &pool[j], &mut rng);
            child.mutate(gc, &mut ix, &mut rng);
            prop_assert!(child.validate(gc).is_ok(), "{:?}", child.validate(gc));
            let mut net = FeedForwardNetwork::create(&child, &config).unwrap();
            // The compiled order is exactly the public layering, flattened.
            let enabled: Vec<_> = child.connections.values().filter(|c| c.enabled).map(|c| c.key).collect();
            let layers = feed_forward_layers(&gc.input_keys(), &gc.output_keys(), &enabled);
            prop_assert_eq!(net.evaluation_order().collect::<Vec<_>>(), layers.concat());
            let x: Vec<f64> = (0..gc.num_inputs).map(|k| (k as f64).cos()).collect();
            let out = net.activate_to_vec(&x).unwrap();
            prop_assert!(out.iter().all(|v| v.is_finite()));
            let slot = rng.below(pool.len());
            pool[slot] = child;
        }
        for g in &pool {
            prop_assert!(g.validate(gc).is_ok());
        }
    }
}
