//! Sequential and iterative ERL on a small continuous task: both finish, report every
//! episode in order, keep the converted topology through DDPG, and end with a policy
//! better than the best one they started from.

use std::convert::Infallible;

use burn::tensor::Device;
use ddpg_burn::{Actor, ContinuousEnv, DdpgConfig, FrozenActor, Step, evaluate};
use erl_bridge::schedule::iterative::{IterativeConfig, IterativeErl, Round};
use erl_bridge::schedule::sequential::{SequentialConfig, SequentialErl};
use erl_bridge::schedule::{EpisodeReport, Phase, genome_policy};
use erl_bridge::{ConvertOptions, GenomeActor};
use neat_core::{Config, FeedForwardNetwork, Genome, Population};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Track a moving target: observe two numbers in [−1, 1], act with `a ≈ 0.6 x − 0.4 y`;
/// reward `1 − (a − a*)²` per step, 10 steps an episode.
#[derive(Debug)]
struct Tracking {
    rng: ChaCha8Rng,
    obs: [f32; 2],
    steps: usize,
}

impl Tracking {
    fn new() -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(0),
            obs: [0.0; 2],
            steps: 0,
        }
    }

    fn draw(&mut self) -> Vec<f32> {
        self.obs = [
            self.rng.random_range(-1.0..1.0),
            self.rng.random_range(-1.0..1.0),
        ];
        self.obs.to_vec()
    }
}

impl ContinuousEnv for Tracking {
    type Error = Infallible;

    fn obs_dim(&self) -> usize {
        2
    }

    fn act_dim(&self) -> usize {
        1
    }

    fn reset(&mut self, seed: u64) -> Result<Vec<f32>, Infallible> {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
        self.steps = 0;
        Ok(self.draw())
    }

    fn step(&mut self, action: &[f32]) -> Result<Step, Infallible> {
        let target = 0.6 * self.obs[0] - 0.4 * self.obs[1];
        let reward = 1.0 - (action[0] - target).powi(2);
        self.steps += 1;
        Ok(Step {
            obs: self.draw(),
            reward,
            terminated: false,
            truncated: self.steps == 10,
        })
    }
}

fn neat_config() -> Config {
    let mut c = Config::thesis_erl();
    c.genome.num_inputs = 2;
    c.genome.num_outputs = 1;
    c.neat.pop_size = 10;
    c
}

fn ddpg_config() -> DdpgConfig {
    DdpgConfig {
        hidden: [32, 32],
        batch_size: 32,
        gamma: 0.5,
        tau: 0.02,
        lr_actor: 1e-3,
        lr_critic: 3e-3,
        learning_starts: 64,
        ou_steps: 0,
        checkpoint_every: 100,
        ..DdpgConfig::thesis().with_seed(3)
    }
}

const EVAL_EPISODES: usize = 8;

fn eval_genome(genome: &Genome, config: &Config) -> f32 {
    let mut net = FeedForwardNetwork::create(genome, config).unwrap();
    let returns = evaluate(
        &mut Tracking::new(),
        EVAL_EPISODES,
        10_000,
        genome_policy(&mut net),
    )
    .unwrap();
    returns.iter().sum::<f32>() / EVAL_EPISODES as f32
}

fn eval_actor(actor: &GenomeActor) -> f32 {
    let mut frozen = actor.to_frozen();
    let returns = evaluate(&mut Tracking::new(), EVAL_EPISODES, 10_000, |o, a| {
        frozen.act(o, a)
    })
    .unwrap();
    returns.iter().sum::<f32>() / EVAL_EPISODES as f32
}

/// The best policy of the initial population the run starts from (same config and seed).
fn best_initial(config: &Config, seed: u64) -> f32 {
    let pop = Population::new(config.clone(), seed);
    pop.genomes()
        .iter()
        .map(|(_, g)| eval_genome(g, config))
        .fold(f32::NEG_INFINITY, f32::max)
}

fn check_indices(log: &[EpisodeReport]) {
    for (i, e) in log.iter().enumerate() {
        assert_eq!(e.index, i, "episodes are reported in order, once each");
    }
}

#[test]
fn sequential_erl_improves_on_its_start() {
    let config = SequentialConfig {
        neat: neat_config(),
        generations: 3,
        ddpg: ddpg_config(),
        ddpg_episodes: 60,
        stall: None,
        convert: ConvertOptions::default(),
        seed: 11,
    };
    let start = best_initial(&config.neat, config.seed);
    let mut log = Vec::new();
    let mut run = SequentialErl::new(config.clone(), Device::flex());
    let evolved = run
        .run_neat(&mut Tracking::new(), &mut |e| log.push(*e))
        .unwrap()
        .clone();
    let neat_episodes = log.len();
    assert!(log.iter().all(|e| matches!(e.phase, Phase::Neat { .. })));
    assert!(neat_episodes >= 3 * 10 - 3, "{neat_episodes} NEAT episodes");
    run.convert().unwrap();
    let converted = eval_actor(run.agent().unwrap().actor());
    assert!(
        (converted - eval_genome(&evolved, &config.neat)).abs() < 1e-4,
        "conversion changed the policy"
    );
    let outcome = run.run(&mut Tracking::new(), |e| log.push(*e)).unwrap();
    check_indices(&log);
    assert_eq!(log.len(), neat_episodes + 60);
    assert!(log[neat_episodes..].iter().all(|e| e.phase == Phase::Ddpg));
    assert_eq!(outcome.episodes, log.len());

    let trained = outcome.agent.actor();
    let end = eval_actor(trained);
    println!("start {start:.3}, evolved {converted:.3}, trained {end:.3}");
    assert!(end > start, "ERL ended at {end}, started at {start}");
    assert!(
        end > converted,
        "DDPG ended at {end}, started from {converted}"
    );

    // Topology kept: same connections, and the written-back genome acts as the actor.
    let keys = |g: &Genome| g.connections.keys().copied().collect::<Vec<_>>();
    assert_eq!(keys(&outcome.trained), keys(&evolved));
    assert_ne!(
        outcome.trained.connections, outcome.evolved.connections,
        "training changed the weights"
    );
    assert!((eval_genome(&outcome.trained, &config.neat) - end).abs() < 1e-4);
    assert_eq!(trained.obs_dim(), 2);
}

#[test]
fn iterative_erl_reseeds_the_population_and_improves() {
    let config = IterativeConfig {
        neat: neat_config(),
        ddpg: ddpg_config(),
        rounds: vec![
            Round {
                generations: 2,
                ddpg_episodes: 100,
            },
            Round {
                generations: 2,
                ddpg_episodes: 100,
            },
        ],
        stall: None,
        convert: ConvertOptions::default(),
        seed: 5,
        keep_critic: false,
    };
    let start = best_initial(&config.neat, config.seed);
    let mut log = Vec::new();
    let mut run = IterativeErl::new(config.clone(), Device::flex());
    let env = &mut Tracking::new();
    let round0 = run
        .run_round(env, &mut |e| log.push(*e))
        .unwrap()
        .unwrap()
        .clone();
    // The trained actor is back in the population, as a genome with its trained weights.
    let same =
        |g: &Genome| g.nodes == round0.trained.nodes && g.connections == round0.trained.connections;
    assert!(
        run.population().genomes().iter().any(|(_, g)| same(g)),
        "trained genome not re-seeded"
    );
    assert_ne!(
        round0.trained.connections, round0.evolved.connections,
        "DDPG changed the weights"
    );
    let outcome = run.run(env, |e| log.push(*e)).unwrap();
    check_indices(&log);
    assert_eq!(outcome.rounds.len(), 2);
    assert_eq!(outcome.episodes, log.len());
    // Phases alternate NEAT, DDPG, NEAT, DDPG, with rounds numbered.
    let phases: Vec<(usize, &str)> =
        log.iter()
            .map(|e| (e.round, e.phase.name()))
            .fold(Vec::new(), |mut v, p| {
                if v.last() != Some(&p) {
                    v.push(p);
                }
                v
            });
    assert_eq!(
        phases,
        vec![(0, "neat"), (0, "ddpg"), (1, "neat"), (1, "ddpg")]
    );
    let end = eval_actor(outcome.agent.actor());
    println!(
        "start {start:.3}, round 0 evolved {:.3} trained {:.3}, round 1 evolved {:.3}, end {end:.3}",
        eval_genome(&round0.evolved, &config.neat),
        eval_genome(&round0.trained, &config.neat),
        eval_genome(&outcome.rounds[1].evolved, &config.neat)
    );
    assert!(
        end > start,
        "iterative ERL ended at {end}, started at {start}"
    );
}

#[test]
fn keep_critic_carries_the_agent_across_rounds() {
    let round = Round {
        generations: 1,
        ddpg_episodes: 4,
    };
    let run_two_rounds = |keep_critic: bool| {
        let config = IterativeConfig {
            neat: neat_config(),
            ddpg: ddpg_config(),
            rounds: vec![round; 2],
            stall: None,
            convert: ConvertOptions::default(),
            seed: 9,
            keep_critic,
        };
        let mut run = IterativeErl::new(config, Device::flex());
        let env = &mut Tracking::new();
        let mut steps = Vec::new();
        while run.run_round(env, &mut |_| {}).unwrap().is_some() {
            let agent = run.agent().unwrap();
            steps.push((agent.buffer().len(), agent.env_steps(), agent.updates()));
        }
        let last = run.rounds_done().last().unwrap().evolved.clone();
        (steps, last, run)
    };
    // Each DDPG episode of the tracking task is 10 steps.
    let per_round = 4 * 10;
    let (kept, evolved, run) = run_two_rounds(true);
    assert_eq!(kept[0].0, per_round);
    assert_eq!(kept[1].0, 2 * per_round, "buffer carried over");
    assert_eq!(kept[1].1, 2 * per_round as u64, "step counter carried over");
    assert!(kept[1].2 > kept[0].2, "updates carried over");
    // The kept agent acts with round 1's genome, not round 0's.
    let actor = run.agent().unwrap().actor();
    assert_eq!(actor.structure().template.connections, evolved.connections);

    let (fresh, _, _) = run_two_rounds(false);
    assert_eq!(fresh[0].0, per_round);
    assert_eq!(fresh[1].0, per_round, "a new agent starts an empty buffer");
    assert_eq!(fresh[1].1, per_round as u64);
    assert!(
        kept[1].2 > fresh[1].2,
        "the kept agent has updated for longer"
    );
}
