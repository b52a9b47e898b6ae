//! DDPG on Pendulum-v1 with the thesis's networks: learning curve and wall time per seed.
//!
//! `cargo run -p ddpg-burn --release --example pendulum -- [steps] [seeds] [eval_every] [first_seed]`
//! (defaults 20000, 3, 2000, 0). Prints `seed,env_steps,eval_mean_return,wall_s` lines, then
//! a summary. Evaluation: 10 deterministic episodes with the frozen actor.

use std::time::Instant;

use burn::tensor::Device;
use ddpg_burn::{
    Ddpg, DdpgConfig, FrozenActor, MlpActor, Pendulum, THESIS_TEXT_BATCH_SIZE, evaluate, train,
};

/// Thesis settings with the text's batch size 64, as in the stable-baselines3 comparison.
fn config(seed: u64) -> DdpgConfig {
    DdpgConfig {
        batch_size: THESIS_TEXT_BATCH_SIZE,
        ..DdpgConfig::thesis().with_seed(seed)
    }
}

fn eval(agent: &Ddpg<MlpActor>) -> f32 {
    let mut frozen = agent.actor().freeze();
    let returns = evaluate(&mut Pendulum::new(), 10, 1_000_000, |o, a| frozen.act(o, a))
        .expect("pendulum cannot fail");
    returns.iter().sum::<f32>() / returns.len() as f32
}

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("arguments are integers"))
        .collect();
    let steps = args.first().copied().unwrap_or(20_000);
    let seeds = args.get(1).copied().unwrap_or(3);
    let eval_every = args.get(2).copied().unwrap_or(2_000).max(1);
    let first_seed = args.get(3).copied().unwrap_or(0);
    println!("seed,env_steps,eval_mean_return,wall_s");
    let mut finals = vec![];
    for seed in first_seed..first_seed + seeds {
        let mut agent = Ddpg::mlp(3, 1, config(seed), &Device::flex());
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
                eval(&agent),
                start.elapsed().as_secs_f64()
            );
        }
        let last = eval(&agent);
        finals.push((seed, last, train_time));
    }
    println!("\nseed | final eval return (10 episodes) | training wall time (s)");
    for (seed, ret, secs) in &finals {
        println!("{seed} | {ret:.1} | {secs:.1}");
    }
    let mean = finals.iter().map(|f| f.1).sum::<f32>() / finals.len() as f32;
    println!("mean | {mean:.1} |");
}
