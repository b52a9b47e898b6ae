//! Property tests: a converted genome computes what neat-core's network computes, the
//! layering keeps every dependency with the fewest proxies, and conversion round-trips.

#[path = "../examples/thesis_genome/mod.rs"]
mod thesis_genome;

use std::collections::BTreeSet;

use burn::module::{Module, ModuleMapper, Param};
use burn::tensor::{Device, Tensor, TensorData};
use ddpg_burn::{Actor, FrozenActor};
use erl_bridge::{
    AbsentConnections, ConvertError, ConvertOptions, GenomeActor, Layering, Unit, f32_error_bound,
};
use neat_core::config::GenomeConfig;
use neat_core::{
    Activation, Aggregation, Config, ConnectionGene, FeedForwardNetwork, Genome, NodeGene, NodeKey,
};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The tolerance. Where f32 itself cannot promise it (a deep genome whose
/// layers amplify rounding), the test allows the f32 forward error bound of that genome
/// and observation instead ([`erl_bridge::f32_error_bound`]), and nothing more.
const TOL: f64 = 1e-5;

/// The tolerance for each output of `genome` on `obs`: 1e-5, or the f32 bound if larger.
fn tolerances(genome: &Genome, gc: &GenomeConfig, obs: &[f32]) -> Vec<f64> {
    f32_error_bound(genome, gc, obs)
        .unwrap()
        .iter()
        .map(|b| TOL.max(b.error))
        .collect()
}

/// Activations whose f32 and f64 forms stay within the tolerance on moderate inputs
/// (inv, log, exp, square and cube amplify rounding without bound).
const HIDDEN: [Activation; 13] = [
    Activation::Tanh,
    Activation::Sigmoid,
    Activation::Relu,
    Activation::Identity,
    Activation::Clamped,
    Activation::Gauss,
    Activation::Sin,
    Activation::Abs,
    Activation::Hat,
    Activation::Elu,
    Activation::Lelu,
    Activation::Selu,
    Activation::Softplus,
];
const OUTPUT: [Activation; 4] = [
    Activation::Tanh,
    Activation::Sigmoid,
    Activation::Clamped,
    Activation::Hat,
];

/// A config with `inputs` inputs and `outputs` outputs (the thesis's NEAT ranges).
fn config(inputs: usize, outputs: usize) -> Config {
    let mut c = Config::thesis_neat();
    c.genome.num_inputs = inputs;
    c.genome.num_outputs = outputs;
    c
}

/// A random feed-forward genome: hidden nodes and outputs in a random order, links only
/// forward in that order (so skips over several layers are common), some disabled, some
/// hidden nodes dangling (no input, or feeding nothing).
fn random_genome(rng: &mut ChaCha8Rng, gc: &GenomeConfig) -> Genome {
    let mut g = Genome::empty(1);
    let n_hidden = rng.random_range(0..9usize);
    let mut hidden: BTreeSet<NodeKey> = BTreeSet::new();
    while hidden.len() < n_hidden {
        hidden.insert(rng.random_range(gc.num_outputs as NodeKey..400));
    }
    let mut order: Vec<NodeKey> = hidden.iter().copied().chain(gc.output_keys()).collect();
    for i in (1..order.len()).rev() {
        order.swap(i, rng.random_range(0..=i));
    }
    for &k in &order {
        let is_output = gc.is_output(k);
        let activation = if is_output {
            OUTPUT[rng.random_range(0..OUTPUT.len())]
        } else {
            HIDDEN[rng.random_range(0..HIDDEN.len())]
        };
        let response = if rng.random_bool(0.5) {
            1.0
        } else {
            rng.random_range(0.5..1.5)
        };
        g.nodes.insert(
            k,
            NodeGene {
                key: k,
                bias: rng.random_range(-2.0..2.0),
                response,
                activation,
                aggregation: Aggregation::Sum,
            },
        );
    }
    let density = rng.random_range(0.15..0.6);
    let inputs = gc.input_keys();
    for (pos, &t) in order.iter().enumerate() {
        let sources = inputs.iter().chain(&order[..pos]);
        for &s in sources {
            if rng.random_bool(density) {
                let weight = rng.random_range(-2.5..2.5);
                let enabled = rng.random_bool(0.85);
                g.connections.insert(
                    (s, t),
                    ConnectionGene {
                        key: (s, t),
                        weight,
                        enabled,
                    },
                );
            }
        }
    }
    g
}

fn neat_outputs(genome: &Genome, config: &Config, obs: &[f32]) -> Vec<f64> {
    let mut net = FeedForwardNetwork::create(genome, config).unwrap();
    net.activate_to_vec(&obs.iter().map(|&x| f64::from(x)).collect::<Vec<_>>())
        .unwrap()
}

fn actor_outputs(actor: &GenomeActor, obs: &[f32], batch: usize, device: &Device) -> Vec<f32> {
    let width = obs.len() / batch;
    let x = Tensor::<2>::from_data(TensorData::new(obs.to_vec(), [batch, width]), device);
    actor.forward(x).into_data().try_to_vec::<f32>().unwrap()
}

/// Checks that every dependency is carried, every proxy is needed, and none is doubled.
fn check_layering(l: &Layering, gc: &GenomeConfig) {
    let layers = l.layers();
    let depth = l.depth();
    assert_eq!(
        layers[0],
        gc.input_keys()
            .into_iter()
            .map(Unit::Node)
            .collect::<Vec<_>>()
    );
    assert_eq!(
        layers[depth].iter().map(|u| u.origin()).collect::<Vec<_>>(),
        gc.output_keys()
    );
    for (li, units) in layers.iter().enumerate() {
        let distinct: BTreeSet<Unit> = units.iter().copied().collect();
        assert_eq!(distinct.len(), units.len(), "layer {li} repeats a unit");
        for &u in units {
            match u {
                Unit::Node(k) => assert_eq!(l.layer_of(k), Some(li)),
                Unit::Proxy(v) => {
                    let lv = l.layer_of(v).expect("a proxy's origin is placed");
                    assert!(
                        lv < li,
                        "proxy of {v} in layer {li} but {v} is computed in {lv}"
                    );
                    let read_later = l
                        .edges()
                        .iter()
                        .any(|&(s, t)| s == v && l.layer_of(t).unwrap() > li);
                    assert!(
                        read_later || gc.is_output(v),
                        "proxy of {v} in layer {li} is not needed"
                    );
                }
            }
        }
    }
    for &(s, t) in l.edges() {
        let (ls, lt) = (l.layer_of(s).unwrap(), l.layer_of(t).unwrap());
        assert!(ls < lt, "edge {s}->{t} goes from layer {ls} to {lt}");
        for k in ls..lt {
            assert!(
                l.carrier(k, s).is_some(),
                "edge {s}->{t}: {s} is not carried in layer {k}"
            );
        }
    }
    // The fewest proxies: each node needs one per layer between its own and its last reader.
    let mut expected = 0;
    for (v, lv) in l.placed() {
        let mut last = l
            .edges()
            .iter()
            .filter(|e| e.0 == v)
            .map(|e| l.layer_of(e.1).unwrap() - 1)
            .max()
            .unwrap_or(lv);
        if gc.is_output(v) {
            last = depth;
        }
        expected += last.saturating_sub(lv);
    }
    assert_eq!(l.proxy_count(), expected);
    let p = l.parameter_count();
    assert_eq!(p.connection_weights, l.edges().len());
    assert_eq!(p.node_biases, l.placed().filter(|&(_, lv)| lv > 0).count());
}

/// Adds a small deterministic offset to every parameter (a stand-in for training).
struct Nudge(u32);

impl ModuleMapper for Nudge {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        self.0 += 1;
        let k = self.0 as f32;
        param.map(|t| {
            let shape = t.shape();
            let n = shape.num_elements();
            let offsets: Vec<f32> = (0..n)
                .map(|i| 0.01 * ((i as f32 * 0.7 + k).sin()))
                .collect();
            let device = t.device();
            t + Tensor::<1>::from_data(TensorData::new(offsets, [n]), &device).reshape(shape)
        })
    }
}

fn check_genome(seed: u64, absent: AbsentConnections) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (n_in, n_out) = (rng.random_range(1..7usize), rng.random_range(1..4usize));
    let config = config(n_in, n_out);
    let gc = &config.genome;
    let genome = random_genome(&mut rng, gc);
    let device = Device::flex();
    let layering = Layering::of_genome(&genome, gc).unwrap();
    check_layering(&layering, gc);

    let actor = GenomeActor::from_genome(&genome, gc, ConvertOptions { absent }, &device).unwrap();
    assert_eq!((actor.obs_dim(), actor.act_dim()), (n_in, n_out));
    let batch = 4;
    let obs: Vec<f32> = (0..batch * n_in)
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    let ours = actor_outputs(&actor, &obs, batch, &device);
    let mut frozen = actor.to_frozen();
    for b in 0..batch {
        let x = &obs[b * n_in..(b + 1) * n_in];
        let want = neat_outputs(&genome, &config, x);
        let tol = tolerances(&genome, gc, x);
        let mut fast = vec![0.0f32; n_out];
        frozen.act(x, &mut fast);
        for o in 0..n_out {
            let got = f64::from(ours[b * n_out + o]);
            assert!(
                (got - want[o]).abs() <= tol[o],
                "seed {seed}: output {o}: burn {got}, neat {}, tolerance {:e}",
                want[o],
                tol[o]
            );
            let got = f64::from(fast[o]);
            assert!(
                (got - want[o]).abs() <= tol[o],
                "seed {seed}: output {o}: frozen {got}, neat {}, tolerance {:e}",
                want[o],
                tol[o]
            );
        }
    }

    // Untrained: the genome comes back bit for bit.
    let mut back = actor.to_genome().unwrap();
    back.fitness = genome.fitness;
    assert_eq!(back, genome, "seed {seed}");

    // "Trained": the genome written back computes what the actor computes.
    let trained = actor.clone().map(&mut Nudge(0));
    let ours = actor_outputs(&trained, &obs, batch, &device);
    let back = match trained.to_genome() {
        Ok(g) => g,
        // Two new connections that each close no cycle may close one together.
        Err(ConvertError::WouldCycle { .. }) if absent == AbsentConnections::Trainable => return,
        Err(e) => panic!("seed {seed}: {e}"),
    };
    assert_eq!(
        back.nodes.keys().collect::<Vec<_>>(),
        genome.nodes.keys().collect::<Vec<_>>()
    );
    if absent == AbsentConnections::Frozen {
        let kept: Vec<_> = back
            .connections
            .values()
            .map(|c| (c.key, c.enabled))
            .collect();
        let orig: Vec<_> = genome
            .connections
            .values()
            .map(|c| (c.key, c.enabled))
            .collect();
        assert_eq!(kept, orig, "topology kept");
    }
    let mut tol_back = Vec::with_capacity(batch * n_out);
    for b in 0..batch {
        let x = &obs[b * n_in..(b + 1) * n_in];
        let want = neat_outputs(&back, &config, x);
        let tol = tolerances(&back, gc, x);
        for o in 0..n_out {
            let got = f64::from(ours[b * n_out + o]);
            assert!(
                (got - want[o]).abs() <= tol[o],
                "seed {seed}: trained output {o}: burn {got}, back {}, tolerance {:e}",
                want[o],
                tol[o]
            );
        }
        tol_back.extend(tol);
    }
    // And converting the written-back genome again reproduces the trained actor (two f32
    // evaluations of one genome, each within its bound of the f64 one).
    let again = GenomeActor::from_genome(&back, gc, ConvertOptions { absent }, &device).unwrap();
    let twice = actor_outputs(&again, &obs, batch, &device);
    for ((a, b), tol) in twice.iter().zip(&ours).zip(&tol_back) {
        assert!(
            f64::from((a - b).abs()) <= 2.0 * tol,
            "seed {seed}: reconverted {a} vs trained {b}"
        );
    }
}

// proptest draws the seed from which each case builds its random genome and inputs.
// Its own generator is fixed so CI is repeatable; `PROPTEST_RNG_SEED=<n>` runs other
// cases (proptest reads it only when the config leaves the seed at its default).
fn repeatable() -> ProptestConfig {
    let fixed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x05EE_DE71);
    ProptestConfig {
        cases: 96,
        rng_seed: proptest::test_runner::RngSeed::Fixed(fixed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A random run's find: six layers deep, f32 rounding at node 345 (selu, 2.5e-7) grows
/// through `sin(5z)` at node 99 (slope 5) and two more layers to 1.18e-5 at output 1.
/// A plain f32 evaluation in neat-core's own order lands on the same value, so it is
/// f32, not the conversion: the error stays within the f32 bound, which here exceeds 1e-5.
#[test]
fn deep_genome_misses_1e_5_only_within_its_f32_bound() {
    let seed = 8_283_924_026_828_103_273;
    check_genome(seed, AbsentConnections::Trainable);
    check_genome(seed, AbsentConnections::Frozen);

    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (n_in, n_out) = (rng.random_range(1..7usize), rng.random_range(1..4usize));
    let config = config(n_in, n_out);
    let genome = random_genome(&mut rng, &config.genome);
    let x: Vec<f32> = (0..n_in).map(|_| rng.random_range(-1.0..1.0)).collect();
    let actor = GenomeActor::from_genome(
        &genome,
        &config.genome,
        ConvertOptions::default(),
        &Device::flex(),
    )
    .unwrap();
    let got = f64::from(actor_outputs(&actor, &x, 1, &Device::flex())[1]);
    let want = neat_outputs(&genome, &config, &x)[1];
    let bound = f32_error_bound(&genome, &config.genome, &x).unwrap()[1];
    assert_eq!(bound.value, want);
    let err = (got - want).abs();
    assert!(err > TOL, "the case no longer misses 1e-5: {err:e}");
    assert!(
        err <= bound.error,
        "error {err:e} above the f32 bound {:e}",
        bound.error
    );
}

proptest! {
    #![proptest_config(repeatable())]

    #[test]
    fn converted_genomes_match_neat_core(seed in any::<u64>()) {
        check_genome(seed, AbsentConnections::Frozen);
    }

    #[test]
    fn trainable_absent_connections_round_trip(seed in any::<u64>()) {
        check_genome(seed, AbsentConnections::Trainable);
    }
}

#[test]
fn thesis_sized_genome_has_one_hidden_layer_of_five_with_two_proxies() {
    let genome = erl_bridge_test_genome();
    let config = Config::thesis_erl();
    let l = Layering::of_genome(&genome, &config.genome).unwrap();
    assert_eq!(l.widths(), vec![5, 2]);
    assert_eq!(l.proxy_count(), 2);
}

fn erl_bridge_test_genome() -> Genome {
    thesis_genome::thesis_shaped_genome()
}

#[test]
fn non_sum_aggregation_is_refused_by_name() {
    let mut genome = erl_bridge_test_genome();
    genome.nodes.get_mut(&65).unwrap().aggregation = Aggregation::Product;
    let err = GenomeActor::from_genome(
        &genome,
        &Config::thesis_erl().genome,
        ConvertOptions::default(),
        &Device::flex(),
    )
    .unwrap_err();
    assert_eq!(
        err,
        ConvertError::Aggregation {
            node: 65,
            aggregation: Aggregation::Product
        }
    );
    assert_eq!(
        err.to_string(),
        "node 65 aggregates with `product`; only `sum` maps to a dense layer"
    );
}

#[test]
fn unbounded_activations_match_within_relative_tolerance() {
    // inv, log, exp, square, cube: exact formulas, compared relative to the value.
    let config = config(2, 1);
    for act in [
        Activation::Inv,
        Activation::Log,
        Activation::Exp,
        Activation::Square,
        Activation::Cube,
    ] {
        let mut g = Genome::empty(1);
        g.nodes.insert(
            0,
            NodeGene {
                key: 0,
                bias: 0.2,
                response: 1.0,
                activation: Activation::Tanh,
                aggregation: Aggregation::Sum,
            },
        );
        g.nodes.insert(
            9,
            NodeGene {
                key: 9,
                bias: 0.3,
                response: 0.8,
                activation: act,
                aggregation: Aggregation::Sum,
            },
        );
        for (k, w) in [
            ((-1, 9), 0.7),
            ((-2, 9), -0.4),
            ((9, 0), 0.25),
            ((-2, 0), 1.0),
        ] {
            g.connections.insert(
                k,
                ConnectionGene {
                    key: k,
                    weight: w,
                    enabled: true,
                },
            );
        }
        let actor = GenomeActor::from_genome(
            &g,
            &config.genome,
            ConvertOptions::default(),
            &Device::flex(),
        )
        .unwrap();
        for x in [[0.5f32, -0.5], [0.9, 0.1], [-0.3, 0.6]] {
            let want = neat_outputs(&g, &config, &x)[0];
            let got = f64::from(actor_outputs(&actor, &x, 1, &Device::flex())[0]);
            assert!((got - want).abs() <= TOL, "{act}: burn {got}, neat {want}");
        }
    }
}

#[test]
fn cyclic_genome_is_refused() {
    let config = config(1, 1);
    let mut g = erl_bridge_test_genome();
    g.connections.clear();
    g.nodes.retain(|&k, _| k == 0 || k == 65);
    for k in [(-1, 65), (65, 0), (0, 65)] {
        g.connections.insert(
            k,
            ConnectionGene {
                key: k,
                weight: 1.0,
                enabled: true,
            },
        );
    }
    let err = GenomeActor::from_genome(
        &g,
        &config.genome,
        ConvertOptions::default(),
        &Device::flex(),
    )
    .unwrap_err();
    assert!(matches!(err, ConvertError::Cycle { .. }), "{err}");
}

#[test]
fn the_0_92_orphan_rule_is_refused() {
    let mut config = neat_core::Config::thesis_neat().genome;
    let genome = thesis_genome::thesis_shaped_genome();
    assert!(Layering::of_genome(&genome, &config).is_ok());
    config.orphan_nodes = neat_core::OrphanNodes::Skip;
    assert!(matches!(
        Layering::of_genome(&genome, &config),
        Err(ConvertError::OrphanNodesSkip)
    ));
}
