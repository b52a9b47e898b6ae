//! The names of the files a run directory holds: the one place they are spelt, so the
//! trainers, the agent reader and `docs/reproducing.md`'s listing (checked by
//! `tests/run_dir_listing.rs`) cannot drift apart.

/// The resolved experiment configuration.
pub const CONFIG: &str = "config.toml";
/// Algorithm, seed, git revision, sessions, machine, command line.
pub const MANIFEST: &str = "manifest.toml";
/// One row per training episode.
pub const EPISODES: &str = "episodes.csv";
/// One row per selection lap (see the `selection` module).
pub const EVALUATIONS: &str = "evaluations.csv";
/// The fastest selection lap so far: its episode and lap time.
pub const BEST_LAP: &str = "best.toml";

/// The NEAT population after the last generation (NEAT, ERL's NEAT stage).
pub const CHECKPOINT_NEAT: &str = "checkpoint.neat";
/// How far the NEAT stage got.
pub const PROGRESS_NEAT: &str = "progress-neat.toml";
/// The whole DDPG agent, replay buffer included (DDPG, ERL's DDPG stage).
pub const CHECKPOINT_DDPG: &str = "checkpoint.ddpg";
/// How far the DDPG stage got.
pub const PROGRESS_DDPG: &str = "progress-ddpg.toml";
/// Iterative ERL's population at the last finished round.
pub const CHECKPOINT_ITERATIVE: &str = "checkpoint.iterative";
/// Iterative ERL's finished rounds.
pub const PROGRESS_ITERATIVE: &str = "progress-iterative.toml";

/// NEAT's best genome so far (ERL: the genome DDPG starts from).
pub const BEST_GENOME: &str = "best-genome.json";
/// Its drawing.
pub const BEST_GENOME_DOT: &str = "best-genome.dot";
/// NEAT: the genome of the fastest selection lap.
pub const BEST_LAP_GENOME: &str = "best-lap-genome.json";
/// Its drawing.
pub const BEST_LAP_GENOME_DOT: &str = "best-lap-genome.dot";
/// DDPG: the agent of the fastest selection lap, without its replay buffer.
pub const BEST_DDPG: &str = "best.ddpg";
/// DDPG, ERL under the `laps` task: the agent at the best window of returns, which the
/// collapse guard ([`crate::train::collapse`]) restores.
pub const GOOD_DDPG: &str = "good.ddpg";
/// ERL: the converted actor's layers, proxies marked (thesis Figure 21).
pub const ACTOR_TXT: &str = "actor.txt";
/// ERL: the converted actor as a drawing.
pub const ACTOR_DOT: &str = "actor.dot";
/// ERL, iterative ERL: the trained actor written back as a genome.
pub const TRAINED_GENOME: &str = "trained-genome.json";
/// ERL, iterative ERL: the trained actor of the fastest selection lap, as a genome.
pub const BEST_TRAINED_GENOME: &str = "best-trained-genome.json";

/// The evaluation: one lap from the grid on each thesis track, as Markdown.
pub const LAPTIMES_MD: &str = "laptimes.md";
/// The same as CSV.
pub const LAPTIMES_CSV: &str = "laptimes.csv";
/// Reward per episode, stage changes and selection laps marked.
pub const LEARNING_CURVE: &str = "learning-curve.png";

/// `erl-racing trace`'s driving picture of a lap on `track` (its CSV: [`trace_csv`]).
pub fn trace_png(track: &str) -> String {
    format!("trace-{track}.png")
}

/// `erl-racing trace`'s lap on `track`, step by step.
pub fn trace_csv(track: &str) -> String {
    format!("trace-{track}.csv")
}

/// Iterative ERL: round `round`'s (1-based) evolved genome.
pub fn round_evolved(round: usize) -> String {
    format!("round-{round}-evolved.json")
}

/// Iterative ERL: round `round`'s (1-based) trained actor as a genome.
pub fn round_trained(round: usize) -> String {
    format!("round-{round}-trained.json")
}

/// The picture formats a `.dot` drawing is also rendered to, when Graphviz is installed.
pub const DRAWING_PICTURES: [&str; 2] = ["svg", "png"];

/// Every file a run may write, as `docs/reproducing.md` lists them (`<r>` for a round
/// number); the drawings' pictures ([`DRAWING_PICTURES`]) come on top.
pub const ALL: [&str; 28] = [
    CONFIG,
    MANIFEST,
    EPISODES,
    CHECKPOINT_NEAT,
    PROGRESS_NEAT,
    CHECKPOINT_DDPG,
    PROGRESS_DDPG,
    CHECKPOINT_ITERATIVE,
    PROGRESS_ITERATIVE,
    BEST_GENOME,
    BEST_GENOME_DOT,
    BEST_LAP_GENOME,
    BEST_LAP_GENOME_DOT,
    ACTOR_TXT,
    ACTOR_DOT,
    TRAINED_GENOME,
    "round-<r>-evolved.json",
    "round-<r>-trained.json",
    EVALUATIONS,
    BEST_LAP,
    BEST_DDPG,
    GOOD_DDPG,
    BEST_TRAINED_GENOME,
    LAPTIMES_MD,
    LAPTIMES_CSV,
    LEARNING_CURVE,
    "trace-<track>.png",
    "trace-<track>.csv",
];

/// A study's lap times per learner and track (`erl-racing compare --seeds`), as Markdown.
pub const AGGREGATE_MD: &str = "aggregate.md";
/// The same as CSV.
pub const AGGREGATE_CSV: &str = "aggregate.csv";
/// A study's learning curves: each learner's seeds as a mean and a band.
pub const LEARNING_CURVES: &str = "learning-curves.png";

/// The files a study directory holds beside its run directories, as
/// `docs/reproducing.md` lists them.
pub const STUDY: [&str; 3] = [AGGREGATE_MD, AGGREGATE_CSV, LEARNING_CURVES];

/// Whether `name` is a file [`ALL`] lists (rounds, traces and pictures of drawings included).
pub fn is_listed(name: &str) -> bool {
    let rounds = |suffix: &str| {
        name.strip_prefix("round-")
            .and_then(|rest| rest.strip_suffix(suffix))
            .is_some_and(|n| n.parse::<usize>().is_ok_and(|n| n >= 1))
    };
    if rounds("-evolved.json") || rounds("-trained.json") {
        return true;
    }
    // A track name is any non-empty name (`trace --track`).
    let traced = [".png", ".csv"].iter().any(|ext| {
        name.strip_prefix("trace-")
            .and_then(|rest| rest.strip_suffix(ext))
            .is_some_and(|track| !track.is_empty())
    });
    if traced {
        return true;
    }
    let drawing = DRAWING_PICTURES.iter().any(|ext| {
        name.strip_suffix(ext)
            .and_then(|stem| stem.strip_suffix('.'))
            .is_some_and(|stem| ALL.contains(&format!("{stem}.dot").as_str()))
    });
    drawing || ALL.contains(&name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn listed_names_include_rounds_and_pictures_and_nothing_else() {
        assert!(is_listed("episodes.csv"));
        assert!(is_listed(&round_trained(3)));
        assert!(is_listed(&round_evolved(1)));
        assert!(!is_listed("round-0-trained.json"));
        assert!(!is_listed("round-x-trained.json"));
        assert!(is_listed("actor.svg") && is_listed("best-lap-genome.png"));
        assert!(!is_listed("episodes.png"));
        assert!(is_listed(&trace_png("forza")) && is_listed(&trace_csv("e-track-2")));
        assert!(!is_listed("trace-.png") && !is_listed("trace-forza.svg"));
        assert!(is_listed(GOOD_DDPG));
        assert!(!is_listed(".episodes.csv.tmp"));
    }
}
