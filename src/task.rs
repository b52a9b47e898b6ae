//! The racing task as a named preset: what the policy sees, its reward, when an episode
//! ends, where it starts, and how many steps the DDPG stages may take.
//!
//! - [`TaskPreset::ThesisText`]: the thesis's text read literally (§4.1–4.2): random
//!   starts at rest, 1000-step episodes (20 s), rewards in km/h.
//! - [`TaskPreset::Laps`] (default): the thesis's evidence where its text contradicts it.
//!   Its Figures 16 and 18 mark laps of ~133 s and ~110 s *during* training, which 20-s
//!   episodes cannot hold, so episodes here last up to 8000 steps (160 s: a lap at
//!   1.25× our bot's pace), one in four starts from the grid as the evaluation lap does,
//!   and DDPG learns from rewards scaled to O(1) (`reward_scale`), with a step budget
//!   per DDPG stage so that long episodes do not multiply the cost. The reward drops the
//!   `|trackPos|` term, which pays for the centre line only, so racing lines can pay,
//!   and ends the episode when the car leaves the track, so that stopping never beats
//!   driving on. Each action is held for 5 ticks (100 ms), which is what the thesis's
//!   ~110-s laps in episodes of 1000 actions imply (`docs/tasks.md` has the measurements).

use scr_env::{EnvConfig, Starts};

use crate::train::collapse::CollapseRule;
use serde::{Deserialize, Serialize};

/// A named task; recorded in `config.toml` and chosen with `--task`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum TaskPreset {
    /// The thesis's text: random starts at rest, 1000-step episodes, raw rewards.
    /// Runs written before presets existed read back as this one.
    #[default]
    ThesisText,
    /// Laps in training: 8000-step episodes, one start in four from the grid, no
    /// `|trackPos|` penalty, an end on leaving the track, each action held for 5 ticks,
    /// DDPG rewards scaled by 1/100 and capped at a step budget per stage, ERL's NEAT
    /// stage handing over its fastest lap's genome.
    Laps,
}

/// Steps one episode may last under [`TaskPreset::Laps`]: 160 s, a lap of e-track-2 at
/// 1.25× the bot's 2:07.6.
pub const LAP_EPISODE_STEPS: u32 = 8000;

/// Ticks each action is held for under [`TaskPreset::Laps`]: a decision every 100 ms.
pub const LAP_ACTION_REPEAT: u32 = 5;

/// Ticks a DDPG stage may drive per episode of its count under [`TaskPreset::Laps`].
pub const LAP_DDPG_TICKS_PER_EPISODE: u64 = 1060;

/// The same, for `laps` runs whose `config.toml` records no budget (written before
/// 2026-12-22): the ticks per episode the `thesis-text` runs took.
pub const LEGACY_LAP_TICKS_PER_EPISODE: u64 = 530;

impl TaskPreset {
    /// The environment: observation, action mapping, reward, termination.
    pub fn env(self) -> EnvConfig {
        let mut env = EnvConfig::thesis();
        if self == TaskPreset::Laps {
            env.termination.max_steps = Some(LAP_EPISODE_STEPS);
            // The thesis's `|trackPos|` term pays the centre line only: traced agents held
            // it (median |trackPos| 0.04) at ~100 km/h while the bot uses the width
            // (±0.75). Leaving the track still costs 5× the speed.
            env.penalty.track_pos_coefficient = 0.0;
            // An episode ends when the car leaves the track. Driving on with a reward of
            // −4·v per step made stopping the best a weak agent could do: 1415 of 1560
            // DDPG-stage episodes of a laps ERL run ended "too slow", median 0.5 m driven.
            env.termination.off_track_limit = Some(1.0);
            // Each action is held for 5 ticks (100 ms). The thesis's DDPG lapped in ~110 s
            // during training (Figure 18) in episodes of "1000 actions" (§4.2): at least
            // 5.5 ticks an action, which SCR gives a client slower than its 10-ms answer
            // timeout (the server re-applies the last action). Per-tick decisions lapped
            // e-track-2 on DDPG's seed 1 not at all and ERL's on 0 of 5; held, 5 of 5 and
            // 2 of 5 (docs/tasks.md). `--action-repeat 1` decides every tick again.
            env.action_repeat = LAP_ACTION_REPEAT;
        }
        env
    }

    /// Where episodes on the embedded simulator start.
    pub fn starts(self) -> Starts {
        self.starts_rolling(false)
    }

    /// The preset's starts, the non-grid ones under way if `rolling` (`--rolling-starts`,
    /// `laps` only: `thesis-text` starts at rest by its definition).
    pub fn starts_rolling(self, rolling: bool) -> Starts {
        match self {
            TaskPreset::ThesisText => Starts::Random,
            TaskPreset::Laps => Starts::Mixed {
                grid_every: 4,
                at_speed: rolling,
            },
        }
    }

    /// The factor DDPG's rewards are multiplied by before they are stored (the logged
    /// returns stay in km/h). Raw per-step rewards reach ~200, so Q-values reach ~2·10⁴
    /// at γ = 0.99; scaled by 1/100 they stay near the critic's initial range.
    pub fn reward_scale(self) -> f32 {
        match self {
            TaskPreset::ThesisText => 1.0,
            TaskPreset::Laps => 0.01,
        }
    }

    /// Ticks a DDPG stage may drive per episode of its count (`None`: no limit), for new
    /// runs. With episodes of up to 8000 steps, the thesis's episode counts alone could
    /// cost 10× the ticks of its 1000-step episodes, so `laps` caps a stage at a budget:
    /// 1060 ticks per episode (DDPG's 2500 episodes: 2.65 M ticks; ERL's 1600: 1.70 M),
    /// twice what the `thesis-text` runs took. At 530 (until 2026-12-22) the fastest
    /// selection lap of every DDPG run came in its last 10 % and twice the budget laps
    /// e-track-2 15 % faster at the median (docs/tasks.md); the thesis's own DDPG drove at
    /// least 3.9 M ticks in its last 700 episodes (Figure 18).
    pub fn ddpg_ticks_per_episode(self) -> Option<u64> {
        match self {
            TaskPreset::ThesisText => None,
            TaskPreset::Laps => Some(LAP_DDPG_TICKS_PER_EPISODE),
        }
    }

    /// The per-episode budget of runs whose `config.toml` records none: `laps` runs
    /// written before the budget was recorded took [`LEGACY_LAP_TICKS_PER_EPISODE`].
    pub fn unrecorded_ticks_per_episode(self) -> Option<u64> {
        match self {
            TaskPreset::ThesisText => None,
            TaskPreset::Laps => Some(LEGACY_LAP_TICKS_PER_EPISODE),
        }
    }

    /// Ticks after which a DDPG stage checkpoints (and drives a selection lap) whatever
    /// its episode count, for a checkpoint every `every` episodes (`None`: by episodes
    /// only): as many as `every` episodes of the `thesis-text` runs' 530 ticks, so that a
    /// stage of few long episodes is still selected from and guarded as often as before.
    pub fn checkpoint_ticks(self, every: u64) -> Option<u64> {
        match self {
            TaskPreset::ThesisText => None,
            TaskPreset::Laps => Some(every * LEGACY_LAP_TICKS_PER_EPISODE),
        }
    }

    /// The DDPG stages' collapse guard (`None`: none, as in the thesis).
    pub fn collapse_rule(self) -> Option<CollapseRule> {
        match self {
            TaskPreset::ThesisText => None,
            TaskPreset::Laps => Some(CollapseRule::default()),
        }
    }

    /// The NEAT config (neat-python INI text) for this task. The thesis's
    /// `fitness_threshold` ends a run once one genome earns it; for 1000-step episodes it
    /// is out of reach (200 000 = 200 km/h for every step), and `laps` multiplies it by
    /// its episodes' 8× length so that it stays so, instead of ending NEAT after 2000
    /// steps at 100 km/h.
    pub fn neat_ini(self, ini: &str) -> String {
        let factor = match self {
            TaskPreset::ThesisText => return ini.to_owned(),
            TaskPreset::Laps => f64::from(LAP_EPISODE_STEPS) / 1000.0,
        };
        let mut out = String::with_capacity(ini.len() + 100);
        for line in ini.lines() {
            let threshold = line
                .split_once('=')
                .filter(|(key, _)| key.trim() == "fitness_threshold")
                .and_then(|(_, value)| value.trim().parse::<f64>().ok());
            match threshold {
                Some(value) => {
                    out.push_str(&format!(
                        "# task `laps`: the thesis's {value} × {factor} (episodes {factor}× longer)\n"
                    ));
                    out.push_str(&format!("fitness_threshold     = {}\n", value * factor));
                }
                None => {
                    out.push_str(line);
                    out.push('\n');
                }
            }
        }
        out
    }

    /// The name `--task` takes.
    pub fn name(self) -> &'static str {
        match self {
            TaskPreset::ThesisText => "thesis-text",
            TaskPreset::Laps => "laps",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_text_is_the_thesis_and_laps_holds_a_lap() {
        assert_eq!(TaskPreset::ThesisText.env(), EnvConfig::thesis());
        assert_eq!(TaskPreset::ThesisText.starts(), Starts::Random);
        assert_eq!(TaskPreset::ThesisText.ddpg_ticks_per_episode(), None);
        assert_eq!(TaskPreset::ThesisText.unrecorded_ticks_per_episode(), None);
        assert_eq!(TaskPreset::ThesisText.checkpoint_ticks(50), None);
        let laps = TaskPreset::Laps.env();
        assert_eq!(laps.termination.max_steps, Some(8000));
        assert_eq!(laps.penalty.track_pos_coefficient, 0.0);
        assert_eq!(laps.termination.off_track_limit, Some(1.0));
        assert_eq!(EnvConfig::thesis().termination.off_track_limit, None);
        assert_eq!(laps.action_repeat, 5, "a decision every 100 ms");
        assert_eq!(
            EnvConfig::thesis().action_repeat,
            1,
            "the thesis's every tick"
        );
        let thesis = EnvConfig::thesis().penalty;
        assert_eq!(
            laps.penalty.out_of_track_coefficient,
            thesis.out_of_track_coefficient
        );
        assert_eq!(
            laps.penalty.collision_coefficient,
            thesis.collision_coefficient
        );
        assert_eq!(TaskPreset::Laps.ddpg_ticks_per_episode(), Some(1060));
        assert_eq!(TaskPreset::Laps.unrecorded_ticks_per_episode(), Some(530));
        assert_eq!(
            TaskPreset::Laps.checkpoint_ticks(50),
            Some(26_500),
            "checkpoints as often as before the budget doubled"
        );
    }

    #[test]
    fn laps_keeps_the_fitness_threshold_out_of_reach() {
        let thesis = neat_core::config::THESIS_NEAT_INI;
        assert_eq!(TaskPreset::ThesisText.neat_ini(thesis), thesis);
        let laps = neat_core::Config::from_str(&TaskPreset::Laps.neat_ini(thesis)).unwrap();
        let text = neat_core::Config::from_str(thesis).unwrap();
        assert_eq!(
            laps.neat.fitness_threshold,
            8.0 * text.neat.fitness_threshold
        );
        assert_eq!(laps.neat.pop_size, text.neat.pop_size);
        assert_eq!(laps.genome, text.genome);
    }

    #[test]
    fn presets_read_and_write_by_name() {
        #[derive(Serialize, Deserialize)]
        struct Doc {
            #[serde(default)]
            task: TaskPreset,
        }
        let doc: Doc = toml::from_str("task = \"laps\"").unwrap();
        assert_eq!(doc.task, TaskPreset::Laps);
        let old: Doc = toml::from_str("").unwrap();
        assert_eq!(old.task, TaskPreset::ThesisText);
        for p in [TaskPreset::ThesisText, TaskPreset::Laps] {
            let text = toml::to_string(&Doc { task: p }).unwrap();
            assert!(text.contains(p.name()), "{text}");
        }
    }
}
