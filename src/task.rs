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
//!   per DDPG stage so that long episodes do not multiply the cost.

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
    /// Laps in training: 8000-step episodes, one start in four from the grid, DDPG
    /// rewards scaled by 1/100 and capped at a step budget per stage.
    Laps,
}

/// Steps one episode may last under [`TaskPreset::Laps`]: 160 s, a lap of e-track-2 at
/// 1.25× the bot's 2:07.6.
pub const LAP_EPISODE_STEPS: u32 = 8000;

impl TaskPreset {
    /// The environment: observation, action mapping, reward, termination.
    pub fn env(self) -> EnvConfig {
        let mut env = EnvConfig::thesis();
        if self == TaskPreset::Laps {
            env.termination.max_steps = Some(LAP_EPISODE_STEPS);
        }
        env
    }

    /// Where episodes on the embedded simulator start.
    pub fn starts(self) -> Starts {
        match self {
            TaskPreset::ThesisText => Starts::Random,
            TaskPreset::Laps => Starts::Mixed { grid_every: 4 },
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

    /// Environment steps a DDPG stage of `episodes` episodes may take at most (`None`:
    /// no limit). With episodes of up to 8000 steps, the thesis's episode counts alone
    /// could cost 10× the steps of its 1000-step episodes; the budget keeps a stage at
    /// the steps the thesis-text runs took (ERL's 1600 DDPG episodes: 0.5–0.85 M;
    /// DDPG's 2500: 2.0 M), i.e. 530 steps per episode.
    pub fn ddpg_step_budget(self, episodes: u64) -> Option<u64> {
        match self {
            TaskPreset::ThesisText => None,
            TaskPreset::Laps => Some(episodes * 530),
        }
    }

    /// The DDPG stages' collapse guard (`None`: none, as in the thesis).
    pub fn collapse_rule(self) -> Option<CollapseRule> {
        match self {
            TaskPreset::ThesisText => None,
            TaskPreset::Laps => Some(CollapseRule::default()),
        }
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
        assert_eq!(TaskPreset::ThesisText.ddpg_step_budget(1600), None);
        let laps = TaskPreset::Laps.env();
        assert_eq!(laps.termination.max_steps, Some(8000));
        assert_eq!(laps.penalty, EnvConfig::thesis().penalty);
        assert_eq!(TaskPreset::Laps.ddpg_step_budget(1600), Some(848_000));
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
