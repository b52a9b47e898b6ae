//! Many seeds, one command: every learner trained on every seed (a few runs at a time,
//! each resumable), then one aggregate row per learner and track — laps finished out of
//! N seeds, median, best and interquartile range of the lap times, and how soon a first
//! selection lap was finished.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Mutex;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::episode_log::EpisodeLog;
use crate::laptimes::{LapResult, format_lap_time};
use crate::run_dir::files;

/// Seeds as `--seeds` takes them: `1-5`, `1,3,7` or a mix (`1-3,9`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SeedList(pub Vec<u64>);

impl FromStr for SeedList {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let mut seeds = Vec::new();
        for part in text.split(',').map(str::trim) {
            let number = |s: &str| {
                s.trim()
                    .parse::<u64>()
                    .map_err(|_| format!("{s:?} in {text:?} is not a seed (a whole number)"))
            };
            match part.split_once('-') {
                Some((a, b)) => {
                    let (a, b) = (number(a)?, number(b)?);
                    if a > b {
                        return Err(format!("{part:?}: a range runs from low to high"));
                    }
                    seeds.extend(a..=b);
                }
                None => seeds.push(number(part)?),
            }
        }
        seeds.dedup();
        if seeds.is_empty() {
            return Err("no seed given".to_owned());
        }
        Ok(Self(seeds))
    }
}

/// One finished run as the aggregate reads it.
#[derive(Debug, Clone)]
pub struct SeedRun {
    /// The learner's label (`NEAT`, `DDPG`, `ERL`, …).
    pub learner: String,
    /// The run's seed.
    pub seed: u64,
    /// Its run directory.
    pub dir: PathBuf,
}

/// The aggregate of one learner on one track over its seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AggregateRow {
    /// The learner.
    pub learner: String,
    /// The evaluation track.
    pub track: String,
    /// Seeds evaluated.
    pub seeds: usize,
    /// Seeds whose agent finished the lap.
    pub finished: usize,
    /// Median of the finished laps, s.
    pub median_s: Option<f64>,
    /// Fastest finished lap, s.
    pub best_s: Option<f64>,
    /// First quartile of the finished laps, s.
    pub q1_s: Option<f64>,
    /// Third quartile of the finished laps, s.
    pub q3_s: Option<f64>,
    /// Median over the seeds that finished one of the episodes after which a first
    /// selection lap (training track, from the grid) was finished.
    pub first_lap_episode: Option<f64>,
    /// Seeds that finished a selection lap during training.
    pub seeds_with_selection_lap: usize,
    /// Median wall-clock seconds of the runs.
    pub wall_clock_s: Option<f64>,
}

/// The `q`-quantile (0..=1) of sorted `values`, linearly interpolated (numpy's default).
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let pos = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    Some(sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64))
}

/// Reads the runs' lap tables, selection laps and logs into one row per learner and track,
/// in the order learners and tracks first appear.
pub fn aggregate(runs: &[SeedRun]) -> Result<Vec<AggregateRow>> {
    struct Read {
        learner: String,
        laps: Vec<LapResult>,
        first_lap_episode: Option<u64>,
        wall_clock_s: Option<f64>,
    }
    let mut read = Vec::new();
    for run in runs {
        let path = run.dir.join(files::LAPTIMES_CSV);
        let laps: Vec<LapResult> = csv::Reader::from_path(&path)
            .and_then(|mut r| r.deserialize().collect())
            .with_context(|| format!("cannot read the lap table {}", path.display()))?;
        let first_lap_episode = crate::selection::finished_laps(&run.dir)?
            .first()
            .map(|&(episode, _)| episode);
        let log = EpisodeLog::read(&run.dir.join(files::EPISODES))?;
        read.push(Read {
            learner: run.learner.clone(),
            laps,
            first_lap_episode,
            wall_clock_s: log.last().map(|r| r.wall_clock_s),
        });
    }
    let mut order: Vec<(String, String)> = Vec::new();
    for r in &read {
        for lap in &r.laps {
            let key = (r.learner.clone(), lap.track.clone());
            if !order.contains(&key) {
                order.push(key);
            }
        }
    }
    let rows = order
        .into_iter()
        .map(|(learner, track)| {
            let mine: Vec<&Read> = read.iter().filter(|r| r.learner == learner).collect();
            let mut times: Vec<f64> = mine
                .iter()
                .filter_map(|r| r.laps.iter().find(|l| l.track == track))
                .filter_map(|l| l.lap_time_s)
                .collect();
            times.sort_by(f64::total_cmp);
            let mut firsts: Vec<f64> = mine
                .iter()
                .filter_map(|r| r.first_lap_episode.map(|e| e as f64))
                .collect();
            firsts.sort_by(f64::total_cmp);
            let mut clocks: Vec<f64> = mine.iter().filter_map(|r| r.wall_clock_s).collect();
            clocks.sort_by(f64::total_cmp);
            AggregateRow {
                seeds: mine
                    .iter()
                    .filter(|r| r.laps.iter().any(|l| l.track == track))
                    .count(),
                finished: times.len(),
                median_s: quantile(&times, 0.5),
                best_s: times.first().copied(),
                q1_s: quantile(&times, 0.25),
                q3_s: quantile(&times, 0.75),
                first_lap_episode: quantile(&firsts, 0.5),
                seeds_with_selection_lap: firsts.len(),
                wall_clock_s: quantile(&clocks, 0.5),
                learner,
                track,
            }
        })
        .collect();
    Ok(rows)
}

/// The aggregate as a Markdown table.
pub fn markdown(rows: &[AggregateRow]) -> String {
    let time = |t: Option<f64>| t.map_or_else(|| "–".to_owned(), format_lap_time);
    let mut out = String::new();
    out.push_str(
        "| Learner | Track | Laps finished | Median lap | Best lap | IQR | \
         First selection lap (median episode) | Median run time |\n",
    );
    out.push_str("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for r in rows {
        let iqr = match (r.q1_s, r.q3_s) {
            (Some(a), Some(b)) => format!("{}–{}", format_lap_time(a), format_lap_time(b)),
            _ => "–".to_owned(),
        };
        let first = r.first_lap_episode.map_or_else(
            || "never".to_owned(),
            |e| {
                format!(
                    "{e:.0} ({} of {} seeds)",
                    r.seeds_with_selection_lap, r.seeds
                )
            },
        );
        let clock = r
            .wall_clock_s
            .map_or_else(|| "–".to_owned(), |s| format!("{:.1} min", s / 60.0));
        let _ = writeln!(
            out,
            "| {} | {} | {} of {} | {} | {} | {} | {} | {} |",
            r.learner,
            r.track,
            r.finished,
            r.seeds,
            time(r.median_s),
            time(r.best_s),
            iqr,
            first,
            clock
        );
    }
    out
}

/// Writes `aggregate.md` and `aggregate.csv` into `dir`.
pub fn write(dir: &Path, rows: &[AggregateRow]) -> Result<()> {
    crate::atomic::write_atomic(&dir.join(files::AGGREGATE_MD), markdown(rows).as_bytes())?;
    let mut writer = csv::Writer::from_writer(Vec::new());
    for r in rows {
        writer.serialize(r)?;
    }
    let bytes = writer.into_inner().map_err(|e| e.into_error())?;
    crate::atomic::write_atomic(&dir.join(files::AGGREGATE_CSV), &bytes)?;
    Ok(())
}

/// Runs `jobs` of `work` at a time on as many threads, in order of `work`, and returns
/// every result in that order (a failed item does not stop the others).
pub fn run_in_parallel<T: Send, R: Send>(
    work: Vec<T>,
    jobs: usize,
    run: impl Fn(T) -> R + Sync,
) -> Vec<R> {
    let count = work.len();
    let queue = Mutex::new(work.into_iter().enumerate());
    let results = Mutex::new((0..count).map(|_| None).collect::<Vec<Option<R>>>());
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, count.max(1)) {
            scope.spawn(|| {
                loop {
                    let next = queue.lock().map(|mut q| q.next()).ok().flatten();
                    let Some((i, item)) = next else { break };
                    let result = run(item);
                    if let Ok(mut slots) = results.lock() {
                        slots[i] = Some(result);
                    }
                }
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .map(|r| r.expect("every item ran"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_lists_read_ranges_and_lists() {
        assert_eq!("1-5".parse::<SeedList>().unwrap().0, vec![1, 2, 3, 4, 5]);
        assert_eq!("1,3, 7".parse::<SeedList>().unwrap().0, vec![1, 3, 7]);
        assert_eq!("1-2,9".parse::<SeedList>().unwrap().0, vec![1, 2, 9]);
        assert!(
            "5-1"
                .parse::<SeedList>()
                .unwrap_err()
                .contains("low to high")
        );
        assert!("x".parse::<SeedList>().unwrap_err().contains("\"x\""));
    }

    #[test]
    fn quantiles_interpolate_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), Some(2.5));
        assert_eq!(quantile(&v, 0.25), Some(1.75));
        assert_eq!(quantile(&v, 1.0), Some(4.0));
        assert_eq!(quantile(&[7.0], 0.25), Some(7.0));
        assert_eq!(quantile(&[], 0.5), None);
    }

    #[test]
    fn parallel_runs_keep_the_order_and_every_result() {
        let out = run_in_parallel((0..7).collect(), 2, |i: u64| i * 10);
        assert_eq!(out, vec![0, 10, 20, 30, 40, 50, 60]);
    }

    fn lap(agent: &str, track: &str, t: Option<f64>) -> LapResult {
        LapResult {
            agent: agent.into(),
            track: track.into(),
            lap_time_s: t,
            wall_contacts: 0,
            off_track_s: 0.0,
            dnf_reason: t.is_none().then(|| "stuck off the track".into()),
            driver: None,
        }
    }

    #[test]
    fn aggregate_counts_finished_laps_and_takes_medians() {
        let root = tempfile::tempdir().unwrap();
        let mut runs = Vec::new();
        for (seed, time, first) in [
            (1, Some(130.0), Some(300)),
            (2, None, None),
            (3, Some(150.0), Some(100)),
        ] {
            let dir = root.path().join(format!("erl-seed{seed}"));
            std::fs::create_dir_all(&dir).unwrap();
            crate::laptimes::write(
                &dir,
                &[lap("ERL", "e-track-2", time), lap("ERL", "forza", None)],
            )
            .unwrap();
            let mut evals =
                String::from("episode,lap_time_s,wall_contacts,off_track_s,dnf_reason\n");
            if let Some(e) = first {
                writeln!(evals, "{e},{},0,0.0,", time.unwrap()).unwrap();
            }
            std::fs::write(dir.join("evaluations.csv"), evals).unwrap();
            std::fs::write(
                dir.join("episodes.csv"),
                "episode,phase,return,steps,distance_m,laps,best_lap_s,wall_contacts,off_track_s,end_reason,wall_clock_s\n\
                 0,ddpg,1.0,10,1.0,0,,0,0.0,too slow,60.0\n",
            )
            .unwrap();
            runs.push(SeedRun {
                learner: "ERL".into(),
                seed,
                dir,
            });
        }
        let rows = aggregate(&runs).unwrap();
        assert_eq!(rows.len(), 2);
        let e2 = &rows[0];
        assert_eq!(
            (e2.track.as_str(), e2.seeds, e2.finished),
            ("e-track-2", 3, 2)
        );
        assert_eq!(e2.median_s, Some(140.0));
        assert_eq!(e2.best_s, Some(130.0));
        assert_eq!(e2.first_lap_episode, Some(200.0));
        assert_eq!(e2.seeds_with_selection_lap, 2);
        assert_eq!(rows[1].finished, 0);
        let table = markdown(&rows);
        assert!(
            table.contains("| ERL | e-track-2 | 2 of 3 | 2:20.0 | 2:10.0 |"),
            "{table}"
        );
        assert!(
            table.contains("| ERL | forza | 0 of 3 | – | – | – | 200 (2 of 3 seeds)"),
            "{table}"
        );
    }
}
