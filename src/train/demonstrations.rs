//! The reference bot's driving as demonstrations for a DDPG stage (`--demonstrations`,
//! beyond the thesis; docs/tasks.md): DDPG from demonstrations (Večerík et al. 2017)
//! without its extra losses. The bot drives whole episodes of the training task from the
//! task's own starts, deciding as the learner does (every `action_repeat` ticks, through
//! the same gearbox), and every transition goes to [`Ddpg::demonstrate`], where the
//! stage's minibatches draw from it beside the replay buffer and nothing overwrites it.
//!
//! Why: a learner sees speed only where its own noisy driving survived it, and ours learn
//! to cruise (docs/tasks.md, "TD3's update"); the bot's transitions show the critic what
//! the track's speeds are worth on the bot's line.
//!
//! With `demonstration_noise` σ the bot's actions get Ornstein–Uhlenbeck noise (θ and μ of
//! Appendix B, σ given, no decay) and the noisy action it drove is what is stored: the
//! demonstrations then cover the bot's recoveries from where a learner strays, and cloning
//! regresses on the noise's mean, the bot's own action.
//!
//! The episodes are the same for a seed every time (their starts come from their own
//! stream of [`episode_seed`]), and a saved agent does not hold them, so a resumed stage
//! drives them again and learns from the same transitions.

use anyhow::{Context, Result};
use ddpg_burn::{Actor, Ddpg, DdpgConfig, OuNoise, Transition, seeded};
use scr_env::episode_seed;
use scr_sim::bot::Bot;

use crate::train::Experiment;

/// Mixed into the run's seed for the demonstrations' starts, so that they are not the
/// starts of the learner's own first episodes.
const STREAM: u64 = 0xDE40_0057_2A71_0001;
/// The stream of the demonstrations' noise (ddpg-burn's own streams are small numbers).
const NOISE_STREAM: u64 = 0xDE40;

/// What the bot's demonstrations hold.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstrated {
    /// Episodes driven.
    pub episodes: u64,
    /// Transitions stored (one per decision).
    pub transitions: u64,
    /// The laps the bot timed in them, s (a lap is timed from a crossing of the line).
    pub lap_times: Vec<f64>,
    /// Metres driven in them.
    pub distance_m: f64,
}

/// The reset seed of demonstration episode `k` of a run seeded `seed`.
pub fn demonstration_seed(seed: u64, k: u64) -> u64 {
    episode_seed(seed ^ STREAM, k)
}

/// Drives `exp.demonstrations` episodes of `exp`'s task with the reference bot of its
/// training track and stores each transition in `agent` (rewards scaled as the stage's
/// own are).
pub fn demonstrate<A: Actor>(exp: &Experiment, agent: &mut Ddpg<A>) -> Result<Demonstrated> {
    let track = crate::track_source::load(&exp.track)?;
    let template = Bot::new(&track);
    let mut env = exp.make_env()?;
    let scale = exp.task.reward_scale();
    let appendix_b = DdpgConfig::thesis();
    let mut noise = exp.demonstration_noise.map(|sigma| {
        let rng = seeded(exp.seed, NOISE_STREAM);
        OuNoise::new(2, appendix_b.ou_mu, appendix_b.ou_theta, sigma, 0, rng)
    });
    let mut shown = Demonstrated {
        episodes: 0,
        transitions: 0,
        lap_times: Vec::new(),
        distance_m: 0.0,
    };
    for k in 0..exp.demonstrations {
        let mut bot = template.clone();
        let mut obs = env.reset(demonstration_seed(exp.seed, k))?;
        if let Some(noise) = noise.as_mut() {
            noise.reset();
        }
        let stats = loop {
            let a = bot.drive(env.frame());
            let mut action = [a.steer as f32, (a.accel - a.brake) as f32];
            if let Some(noise) = noise.as_mut() {
                let mut n = [0.0; 2];
                noise.sample(&mut n);
                action = [0, 1].map(|i| (action[i] + n[i]).clamp(-1.0, 1.0));
            }
            let step = env.step(action)?;
            agent
                .demonstrate(&Transition {
                    obs: &obs,
                    action: &action,
                    reward: step.reward as f32 * scale,
                    next_obs: &step.observation,
                    terminated: step.terminated,
                })
                .with_context(|| format!("the bot's demonstration episode {k}"))?;
            shown.transitions += 1;
            if let Some(stats) = step.info.episode {
                break stats;
            }
            obs = step.observation;
        };
        shown.episodes += 1;
        shown.lap_times.extend(&stats.lap_times);
        shown.distance_m += stats.distance_m;
    }
    Ok(shown)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::TaskPreset;
    use burn::tensor::Device;
    use ddpg_burn::DdpgConfig;

    fn agent(exp: &Experiment) -> Ddpg<ddpg_burn::MlpActor> {
        Ddpg::mlp(
            exp.env.observation.len(),
            scr_env::ACTION_SIZE,
            DdpgConfig::thesis().with_seed(exp.seed),
            &Device::flex(),
        )
    }

    #[test]
    fn the_bot_demonstrates_laps_of_the_task_the_same_way_every_time() {
        let mut exp = Experiment::with_task(3, TaskPreset::Laps);
        exp.demonstrations = 2;
        let mut first = agent(&exp);
        let shown = demonstrate(&exp, &mut first).unwrap();
        let stored = first.demonstrations();
        assert_eq!(shown.episodes, 2);
        assert_eq!(shown.transitions as usize, stored.len());
        assert_eq!(first.env_steps(), 0, "the bot's steps are not the agent's");
        // 8000 ticks held 5 at a time are 1600 decisions: the bot stays on the road to the
        // step limit, driving more than a lap of e-track-2 (5.4 km) in each 160 s, and the
        // lap it times is about its lap with the learners' gearbox when it decides every
        // tick (136.6 s, docs/tasks.md).
        assert_eq!(shown.transitions, 2 * 1600, "{shown:?}");
        assert!(shown.distance_m > 2.0 * 5400.0, "{shown:?}");
        assert!(!shown.lap_times.is_empty(), "{shown:?}");
        assert!(shown.lap_times.iter().all(|&t| t < 145.0), "{shown:?}");

        let mut again = agent(&exp);
        demonstrate(&exp, &mut again).unwrap();
        assert_eq!(again.demonstrations(), first.demonstrations());
    }

    #[test]
    fn noisy_demonstrations_store_the_actions_driven_the_same_way_every_time() {
        let mut exp = Experiment::with_task(3, TaskPreset::Laps);
        exp.demonstrations = 1;
        let mut clean = agent(&exp);
        demonstrate(&exp, &mut clean).unwrap();
        exp.demonstration_noise = Some(0.1);
        let (mut noisy, mut again) = (agent(&exp), agent(&exp));
        let shown = demonstrate(&exp, &mut noisy).unwrap();
        demonstrate(&exp, &mut again).unwrap();
        assert_eq!(noisy.demonstrations(), again.demonstrations());
        assert_ne!(noisy.demonstrations(), clean.demonstrations());
        // With noise of σ 0.1 on its pedal and steering the bot still drives kilometres
        // (2.9 km here before it strays off the road).
        assert!(shown.distance_m > 1000.0, "{shown:?}");
    }

    #[test]
    fn demonstration_starts_are_their_own() {
        let own: Vec<u64> = (0..50).map(|k| episode_seed(1, k)).collect();
        assert!((0..50).all(|k| !own.contains(&demonstration_seed(1, k))));
        assert_ne!(demonstration_seed(1, 0), demonstration_seed(2, 0));
    }
}
