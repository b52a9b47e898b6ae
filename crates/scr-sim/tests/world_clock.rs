//! The race clock against recorded TORCS runs: every curLapTime of a standing
//! lap, tick by tick, including the countdown and the 20/22 ms pattern.

use std::path::PathBuf;

use scr_sim::race::RaceClock;

fn shared(rel: &str) -> Option<PathBuf> {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/")).join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipping: {} not found", p.display());
        None
    }
}

/// curLapTime of the first `n` robot calls, as the server reports them.
fn clock_times(n: usize) -> Vec<f64> {
    let mut clock = RaceClock::countdown();
    let mut out = Vec::with_capacity(n);
    let mut managed = clock.time();
    while out.len() < n {
        if clock.begin_step() {
            out.push(managed);
        }
        managed = clock.time();
        clock.end_step();
    }
    out
}

#[test]
fn standing_lap_cur_lap_times_match_torcs_tick_by_tick() {
    let Some(path) = shared("torcs-reference/cornering.csv") else {
        return;
    };
    let text = std::fs::read_to_string(&path).unwrap();
    let recorded: Vec<f64> = text
        .lines()
        .skip(1)
        .filter(|l| l.starts_with("1,"))
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    assert!(recorded.len() > 1500, "{} rows", recorded.len());
    let ours = clock_times(recorded.len());
    for (i, (r, o)) in recorded.iter().zip(&ours).enumerate() {
        // The file prints 6 significant digits.
        assert!((r - o).abs() <= 6e-4, "tick {}: TORCS {r}, ours {o}", i + 1);
    }
}

#[test]
fn first_200_messages_match_the_capture() {
    let Some(path) = shared("scr-captures/sensors-first-200.txt") else {
        return;
    };
    let text = std::fs::read_to_string(&path).unwrap();
    let recorded: Vec<f64> = text
        .lines()
        .filter_map(|l| l.split("(curLapTime ").nth(1))
        .map(|s| s.split(')').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(recorded.len(), 200);
    let ours = clock_times(200);
    for (i, (r, o)) in recorded.iter().zip(&ours).enumerate() {
        assert!(
            (r - o).abs() <= 6e-4,
            "message {}: TORCS {r}, ours {o}",
            i + 1
        );
    }
}
