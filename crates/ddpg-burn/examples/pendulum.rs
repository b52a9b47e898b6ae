//! DDPG on Pendulum-v1 with the thesis's networks: learning curve and wall time per seed.
//!
//! `cargo run -p ddpg-burn --release --example pendulum -- [steps] [seeds] [eval_every] [first_seed]
//! [--critic-action second|input] [--output-init paper|fan-in]`
//! (defaults 20000, 3, 2000, 0 and the crate's defaults). Prints
//! `seed,env_steps,eval_mean_return,wall_s` lines, then a summary. Evaluation: 10
//! deterministic episodes with the frozen actor.

use std::time::Instant;

use burn::tensor::Device;
use ddpg_burn::{
    ContinuousEnv, CriticAction, Ddpg, DdpgConfig, FrozenActor, MlpActor, OutputInit, Pendulum,
    THESIS_TEXT_BATCH_SIZE, evaluate, train,
};

/// Thesis settings with the text's batch size 64, as in the stable-baselines3 comparison.
fn config(seed: u64, base: &DdpgConfig) -> DdpgConfig {
    DdpgConfig {
        batch_size: THESIS_TEXT_BATCH_SIZE,
        ..base.clone().with_seed(seed)
    }
}

/// Positional integers, and the `--critic-action` / `--output-init` overrides.
fn parse_args() -> (Vec<u64>, DdpgConfig) {
    let mut base = DdpgConfig::thesis();
    let mut numbers = vec![];
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| panic!("{arg} needs a value"));
        match arg.as_str() {
            "--critic-action" => {
                base.critic_action = match value().as_str() {
                    "second" => CriticAction::SecondLayer,
                    "input" => CriticAction::Input,
                    other => panic!("--critic-action {other}: expected second or input"),
                }
            }
            "--output-init" => {
                base.output_init = match value().as_str() {
                    "paper" => OutputInit::Paper,
                    "fan-in" => OutputInit::FanIn,
                    other => panic!("--output-init {other}: expected paper or fan-in"),
                }
            }
            n => numbers.push(n.parse().expect("positional arguments are integers")),
        }
    }
    (numbers, base)
}

/// Mean return of `episodes` deterministic episodes with the frozen actor.
fn eval(agent: &Ddpg<MlpActor>, episodes: usize) -> f32 {
    let mut frozen = agent.actor().freeze();
    let returns = evaluate(&mut Pendulum::new(), episodes, 1_000_000, |o, a| {
        frozen.act(o, a)
    })
    .expect("pendulum cannot fail");
    returns.iter().sum::<f32>() / returns.len() as f32
}

/// The start states `(θ, θ̇)` of Gymnasium's Pendulum-v1 after `reset(seed = 1_000_000 + k)`,
/// k = 0..10: the evaluation episodes of `benches/peers/ddpg/sb3_pendulum.py`.
const SB3_EVAL_STARTS: [(f64, f64); 10] = [
    (-0.5612285966394461, -0.5829374809963694),
    (-1.0036084190448493, 0.9512656692846597),
    (-0.6134797586265583, 0.7067611687913444),
    (0.8690314536292627, 0.1605496803017592),
    (-2.451920570784608, -0.661218509034375),
    (2.2022296589279504, -0.18184911436477313),
    (-2.265740530538327, 0.3991961532317969),
    (1.4798164464155859, 0.9401112483494114),
    (1.6362927695262455, 0.5459345509650544),
    (0.056462143497068684, 0.12686413382898332),
];

/// Mean return from the stable-baselines3 script's evaluation start states.
fn eval_sb3_starts(agent: &Ddpg<MlpActor>) -> f32 {
    let mut frozen = agent.actor().freeze();
    let mut env = Pendulum::new();
    let mut total = 0.0;
    for (theta, theta_dot) in SB3_EVAL_STARTS {
        env.set_state(theta, theta_dot);
        let mut obs = vec![theta.cos() as f32, theta.sin() as f32, theta_dot as f32];
        let mut action = [0.0];
        loop {
            frozen.act(&obs, &mut action);
            let step = env.step(&action).expect("pendulum cannot fail");
            total += step.reward;
            if step.truncated {
                break;
            }
            obs = step.obs;
        }
    }
    total / SB3_EVAL_STARTS.len() as f32
}

const USAGE: &str = "\
DDPG on Pendulum-v1 with the thesis's networks: prints a learning curve
(seed,env_steps,eval_mean_return,wall_s lines, each evaluation 10 deterministic episodes
of the frozen actor), then a summary per seed.

usage: cargo run -p ddpg-burn --release --example pendulum -- [steps] [seeds] [eval_every] [first_seed]
           [--critic-action second|input] [--output-init paper|fan-in]
  defaults: 20000 steps, 3 seeds, evaluation every 2000 steps, first seed 0, the crate's
  default critic layout and output initialisation";

fn main() {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let (args, base) = parse_args();
    let steps = args.first().copied().unwrap_or(20_000);
    let seeds = args.get(1).copied().unwrap_or(3);
    let eval_every = args.get(2).copied().unwrap_or(2_000).max(1);
    let first_seed = args.get(3).copied().unwrap_or(0);
    println!(
        "# critic_action {:?}, output_init {:?}",
        base.critic_action, base.output_init
    );
    println!("seed,env_steps,eval_mean_return,wall_s");
    let mut finals = vec![];
    for seed in first_seed..first_seed + seeds {
        let mut agent = Ddpg::mlp(3, 1, config(seed, &base), &Device::flex());
        let mut env = Pendulum::new();
        let start = Instant::now();
        let mut train_time = 0.0;
        let mut done = 0;
        while done < steps {
            let chunk = eval_every.min(steps - done);
            let t = Instant::now();
            let log = train(&mut agent, &mut env, chunk, |_| {}).expect("training");
            train_time += t.elapsed().as_secs_f64();
            for d in &log.divergences {
                eprintln!("seed {seed}: {d} (rolled back)");
            }
            done += chunk;
            println!(
                "{seed},{done},{:.1},{:.2}",
                eval(&agent, 10),
                start.elapsed().as_secs_f64()
            );
        }
        let last = eval(&agent, 10);
        finals.push((
            seed,
            last,
            train_time,
            eval(&agent, 100),
            eval_sb3_starts(&agent),
        ));
    }
    println!(
        "\nseed | final eval return (10 episodes) | training wall time (s) \
         | 100 episodes | SB3 script's 10 start states"
    );
    for (seed, ret, secs, ret100, sb3) in &finals {
        println!("{seed} | {ret:.1} | {secs:.1} | {ret100:.1} | {sb3:.1}");
    }
    let mean = finals.iter().map(|f| f.1).sum::<f32>() / finals.len() as f32;
    println!("mean | {mean:.1} |");
}
