//! Sequential ERL on the racing task, as the thesis ran it (§3.5): NEAT with the
//! Appendix C config for 30 generations of 30 genomes (900 episodes), the best genome
//! converted exactly into a layered actor with proxy nodes (erl-bridge), then DDPG with
//! Appendix B for the remaining 1600 episodes, the 2500 of the NEAT and DDPG baselines.
//!
//! The stages reuse the NEAT and DDPG trainers (parallel genome evaluation, checkpoints,
//! resume) in one run directory; what this module adds is the conversion in between and
//! the files that show it: `actor.txt` and `actor.dot` (the thesis's Figure 21) and, at
//! every DDPG checkpoint, `trained-genome.json`, the trained actor written back as a
//! genome (so `erl-racing eval` can drive an unfinished run).

use anyhow::{Context, Result, bail};
use burn::tensor::Device;
use ddpg_burn::{Ddpg, DdpgConfig};
use erl_bridge::{ConvertOptions, GenomeActor};
use neat_core::{Config, Genome};
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::drawing::write_drawing;
use crate::episode_log::EpisodeRecord;
use crate::genome_file;
use crate::policy::FrozenPolicy;
use crate::progress::Stage;
use crate::run_dir::{RunDir, files};
use crate::selection::selection_lap;
use crate::task::TaskPreset;
use crate::train::ddpg::{After, DdpgExperiment, train_actor};
use crate::train::learner::{Algorithm, Learner, learner_by_fields};
use crate::train::neat::NeatExperiment;
use crate::train::{DDPG_STAGE, Experiment, NEAT_STAGE, StageProgress};

/// A sequential ERL experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErlExperiment {
    /// Track, episodes of both stages together, seed, task.
    pub experiment: Experiment,
    /// The NEAT stage's neat-python INI config (the thesis's Appendix C by default).
    pub neat_ini: String,
    /// Generations of the NEAT stage (the thesis: 30).
    pub generations: u64,
    /// DDPG hyperparameters of the second stage (Appendix B).
    pub ddpg: DdpgConfig,
    /// How the genome becomes an actor (absent connections stay zero by default).
    pub convert: ConvertOptions,
    /// Widths of the hidden layers added to the handed-over genome before conversion
    /// (`erl_bridge::widen`, beyond the thesis: `--widen-actor`); none by default.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub widen: Vec<usize>,
    /// DDPG episodes between checkpoints.
    pub checkpoint_every: u64,
}

/// What an ERL run leaves: the genome NEAT evolved and the agent DDPG trained from it.
#[derive(Debug)]
pub struct ErlResult {
    /// The NEAT stage's best genome, the actor's starting point.
    pub evolved: Genome,
    /// The trained agent; `agent.actor()` is the trained converted genome.
    pub agent: Ddpg<GenomeActor>,
}

impl ErlExperiment {
    /// The thesis's ERL run: 30 × 30 NEAT episodes, then 1600 of DDPG.
    pub fn thesis(seed: u64) -> Self {
        Self {
            experiment: Experiment::thesis(seed),
            neat_ini: neat_core::config::THESIS_ERL_INI.to_owned(),
            generations: 30,
            ddpg: DdpgConfig::thesis().with_seed(seed),
            convert: ConvertOptions::default(),
            widen: Vec::new(),
            checkpoint_every: 50,
        }
    }

    /// The thesis's run shortened to `episodes` in all, keeping its split (900 of 2500
    /// to NEAT, at least one generation); at least one generation and one DDPG episode.
    pub fn with_episodes(mut self, episodes: u64) -> Result<Self> {
        let pop = self.pop_size()?;
        if episodes < pop + 1 {
            bail!(
                "erl needs at least {} episodes (one NEAT generation of {pop} genomes, then DDPG); got {episodes}",
                pop + 1
            );
        }
        let neat = (episodes * 900 / 2500).max(pop);
        self.generations = (neat / pop).max(1);
        self.experiment.episodes = episodes.max(self.generations * pop);
        Ok(self)
    }

    fn pop_size(&self) -> Result<u64> {
        let config = Config::from_str(&self.neat_ini).context("the ERL NEAT config")?;
        Ok((config.neat.pop_size as u64).max(1))
    }

    /// The NEAT stage as a NEAT experiment.
    pub fn neat_stage(&self) -> Result<NeatExperiment> {
        let mut experiment = self.experiment.clone();
        experiment.episodes = self.generations * self.pop_size()?;
        Ok(NeatExperiment {
            experiment,
            neat_ini: self.neat_ini.clone(),
            selection_laps: self.hands_over_best_lap(),
        })
    }

    /// Whether the NEAT stage drives a selection lap per generation and hands DDPG the
    /// genome of its fastest lap (task `laps`), instead of the genome of the highest
    /// training return (the thesis). The champion by return often cannot lap from the grid.
    pub fn hands_over_best_lap(&self) -> bool {
        self.experiment.task == TaskPreset::Laps
    }

    /// The DDPG stage as a DDPG experiment over the episodes NEAT left (`neat_episodes`).
    pub fn ddpg_stage(&self, neat_episodes: u64) -> DdpgExperiment {
        let mut experiment = self.experiment.clone();
        experiment.episodes = self.experiment.episodes.saturating_sub(neat_episodes);
        DdpgExperiment {
            experiment,
            ddpg: self.ddpg.clone(),
            checkpoint_every: self.checkpoint_every,
        }
    }
}

impl Learner for ErlExperiment {
    const ALGORITHM: Algorithm = Algorithm::Erl;

    learner_by_fields!();

    fn neat_ini_mut(&mut self) -> Option<&mut String> {
        Some(&mut self.neat_ini)
    }

    fn ddpg_mut(&mut self) -> Option<&mut DdpgConfig> {
        Some(&mut self.ddpg)
    }

    fn widen_mut(&mut self) -> Option<&mut Vec<usize>> {
        Some(&mut self.widen)
    }

    fn set_episodes(&mut self, episodes: u64) -> Result<()> {
        *self = self.clone().with_episodes(episodes)?;
        Ok(())
    }

    fn stages(&self) -> Result<Vec<Stage>> {
        let neat_episodes = self.neat_stage()?.experiment.episodes;
        Ok(vec![
            Stage::new(NEAT_STAGE.name, "NEAT", neat_episodes),
            Stage::new(
                DDPG_STAGE.name,
                "DDPG",
                self.experiment.episodes.saturating_sub(neat_episodes),
            ),
        ])
    }
}

/// Runs (or resumes) both stages in `dir`.
pub fn train(
    dir: &RunDir,
    exp: &ErlExperiment,
    mut on_episode: impl FnMut(&EpisodeRecord),
) -> Result<ErlResult> {
    let neat = exp.neat_stage()?;
    let champion = crate::train::neat::train(dir, &neat, &mut on_episode)?;
    let best_lap = dir.file(files::BEST_LAP_GENOME);
    let evolved = if exp.hands_over_best_lap() && best_lap.exists() {
        genome_file::read(&best_lap)?
    } else {
        champion
    };
    let neat_done = StageProgress::load(dir, NEAT_STAGE)?
        .context("the NEAT stage finished without writing its progress")?;
    let config = Config::from_str(&exp.neat_ini)?;
    // The widening's draws come from the run's seed, so a resumed run rebuilds the same
    // actor for its checkpoint's weights.
    let widened = erl_bridge::widen(&evolved, &config.genome, &exp.widen, exp.experiment.seed)
        .context("cannot widen the evolved genome (--widen-actor)")?;
    let actor = GenomeActor::from_genome(&widened, &config.genome, exp.convert, &Device::flex())
        .context("cannot convert the evolved genome into an actor")?;
    let layering = &actor.structure().layering;
    let mut description = erl_bridge::describe(layering, &widened);
    if !exp.widen.is_empty() {
        description.insert_str(
            0,
            &format!(
                "The evolved genome widened by hidden layers of {:?} new nodes, whose \
                 connections into the outputs start at 0 (--widen-actor); the drawing shows \
                 the genome as evolved.\n",
                exp.widen
            ),
        );
    }
    write_atomic(&dir.file(files::ACTOR_TXT), description.as_bytes())?;
    // A widened actor has thousands of edges, too many to draw; the evolved genome's
    // own conversion is the picture that says something.
    let drawn = if exp.widen.is_empty() {
        erl_bridge::to_dot(layering, &evolved)
    } else {
        let own = GenomeActor::from_genome(&evolved, &config.genome, exp.convert, &Device::flex())
            .context("cannot convert the evolved genome into an actor")?;
        erl_bridge::to_dot(&own.structure().layering, &evolved)
    };
    write_drawing(&dir.file(files::ACTOR_DOT), &drawn)?;
    let after = After {
        episodes: neat_done.episodes_done,
        wall_clock_s: neat_done.wall_clock_s,
    };
    let write_trained = |agent: &Ddpg<GenomeActor>| -> Result<Genome> {
        let trained = agent
            .actor()
            .to_genome()
            .context("cannot write the trained actor back as a genome")?;
        genome_file::write(&dir.file(files::TRAINED_GENOME), &trained)?;
        Ok(trained)
    };
    // The handed-over genome is the DDPG stage's agent at step 0: if it holds the run's
    // fastest lap so far, it is the best trained agent until DDPG beats it. Written once,
    // before the stage's first checkpoint, so a resume never overwrites a later best.
    if exp.hands_over_best_lap()
        && best_lap.exists()
        && !dir.file(files::BEST_TRAINED_GENOME).exists()
        && StageProgress::load(dir, DDPG_STAGE)?.is_none()
    {
        genome_file::write(&dir.file(files::BEST_TRAINED_GENOME), &evolved)?;
    }
    let track = crate::track_source::load(&exp.experiment.track)?;
    let on_checkpoint = |agent: &Ddpg<GenomeActor>, episode: u64| -> Result<()> {
        let trained = write_trained(agent)?;
        let mut policy = FrozenPolicy(agent.actor().to_frozen());
        selection_lap(
            dir,
            &track,
            episode,
            &mut policy,
            &exp.experiment.env,
            || {
                Ok(genome_file::write(
                    &dir.file(files::BEST_TRAINED_GENOME),
                    &trained,
                )?)
            },
        )?;
        Ok(())
    };
    let agent = train_actor(
        dir,
        &exp.ddpg_stage(neat_done.episodes_done),
        Ddpg::new(actor, exp.ddpg.clone()),
        after,
        files::BEST_TRAINED_GENOME,
        on_episode,
        on_checkpoint,
    )?;
    write_trained(&agent)?;
    Ok(ErlResult { evolved, agent })
}
