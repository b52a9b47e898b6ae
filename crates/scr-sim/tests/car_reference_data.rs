//! Checks the TORCS figures the fidelity tests compare against
//! (`scr_sim::car::fidelity::reference`) against the recorded CSVs in
//! `../shared/torcs-reference`, when they are present, and compares the
//! launch against the recording tick by tick.

use scr_sim::car::fidelity::{self, FORZA_ROAD, reference as torcs};
use std::path::PathBuf;

fn reference_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/torcs-reference"
    ));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: {} not found", dir.display());
        None
    }
}

/// Rows of a CSV file as (header → value) lookups; the files have no quoting.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: PathBuf) -> Self {
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let header = lines
            .next()
            .unwrap_or_default()
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(str::to_owned).collect())
            .collect();
        Self { header, rows }
    }

    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }

    fn num(&self, row: &[String], name: &str) -> f64 {
        row[self.col(name)]
            .parse()
            .unwrap_or_else(|_| panic!("{name} not a number"))
    }

    fn select(&self, key: &str, value: &str) -> Vec<&Vec<String>> {
        let k = self.col(key);
        self.rows.iter().filter(|r| r[k] == value).collect()
    }
}

#[test]
fn launch_figures_are_those_of_the_recording() {
    let Some(dir) = reference_dir() else { return };
    let t = Table::read(dir.join("accel-launch.csv"));
    let first = |f: &dyn Fn(&Vec<String>) -> bool| t.rows.iter().find(|r| f(r)).expect("reached");
    let t100 = t.num(first(&|r| t.num(r, "speedX") >= 100.0), "curLapTime");
    let t200 = t.num(first(&|r| t.num(r, "speedX") >= 200.0), "curLapTime");
    let v400 = t.num(first(&|r| t.num(r, "distRaced") >= 400.0), "speedX");
    let v1000 = t.num(first(&|r| t.num(r, "distRaced") >= 1000.0), "speedX");
    assert!((t100 - torcs::LAUNCH_0_100_S).abs() < 0.03, "0-100 {t100}");
    assert!((t200 - torcs::LAUNCH_0_200_S).abs() < 0.03, "0-200 {t200}");
    assert!((v400 - torcs::LAUNCH_V400_KMH).abs() < 1.0, "v400 {v400}");
    assert!(
        (v1000 - torcs::LAUNCH_V1000_KMH).abs() < 1.0,
        "v1000 {v1000}"
    );
}

#[test]
fn braking_distances_are_those_of_the_recording() {
    let Some(dir) = reference_dir() else { return };
    let t = Table::read(dir.join("braking.csv"));
    for (run, want) in [
        ("from200", torcs::BRAKE_200_M),
        ("from100", torcs::BRAKE_100_M),
    ] {
        let rows: Vec<_> = t
            .select("run", run)
            .into_iter()
            .filter(|r| r[t.col("phase")] == "brake")
            .collect();
        let start = t.num(rows[0], "distRaced");
        let stop = rows
            .iter()
            .find(|r| t.num(r, "speedX") <= 0.05)
            .expect("stops");
        let d = t.num(stop, "distRaced") - start;
        assert!((d - want).abs() < 1.5, "{run}: {d} m");
    }
}

#[test]
fn coastdown_speeds_are_those_of_the_recording() {
    let Some(dir) = reference_dir() else { return };
    let t = Table::read(dir.join("coastdown.csv"));
    for (run, want) in [
        ("top_gear", torcs::COAST_6TH_KMH),
        ("neutral", torcs::COAST_NEUTRAL_KMH),
    ] {
        let rows: Vec<_> = t
            .select("run", run)
            .into_iter()
            .filter(|r| r[t.col("phase")] == "coast")
            .collect();
        let t0 = t.num(rows[0], "curLapTime");
        for (k, w) in want.iter().enumerate() {
            let at = t0 + 5.0 * (k + 1) as f64;
            let row = rows
                .iter()
                .find(|r| t.num(r, "curLapTime") >= at - 0.011)
                .expect("long enough");
            let v = t.num(row, "speedX");
            assert!((v - w).abs() < 1.0, "{run} after {} s: {v}", 5 * (k + 1));
        }
    }
}

#[test]
fn cornering_figures_are_those_of_the_recording() {
    let Some(dir) = reference_dir() else { return };
    let t = Table::read(dir.join("cornering.csv"));
    let t4: Vec<_> = t
        .select("lap", "2")
        .into_iter()
        .filter(|r| (925.0..=1130.0).contains(&t.num(r, "distFromStart")))
        .collect();
    let mean = |name: &str| t4.iter().map(|r| t.num(r, name)).sum::<f64>() / t4.len() as f64;
    assert!(
        (mean("speedX") - torcs::CORNER_MEAN_KMH).abs() < 0.5,
        "speedX {}",
        mean("speedX")
    );
    assert!(
        (mean("speedY") - torcs::CORNER_SPEED_Y_KMH).abs() < 1.5,
        "speedY {}",
        mean("speedY")
    );
}

#[test]
fn the_launch_speed_trace_follows_the_recording_second_by_second() {
    let Some(dir) = reference_dir() else { return };
    let t = Table::read(dir.join("accel-launch.csv"));
    let ours = fidelity::launch(FORZA_ROAD).trace;
    for second in 1..=19 {
        let at = f64::from(second);
        let theirs = t
            .rows
            .iter()
            .find(|r| t.num(r, "curLapTime") >= at)
            .map(|r| (t.num(r, "curLapTime"), t.num(r, "speedX")))
            .expect("recording is long enough");
        let (time, v) = ours
            .iter()
            .find(|(time, _, _)| *time >= theirs.0 - 1e-9)
            .map(|&(time, v, _)| (time, v))
            .expect("our run is long enough");
        let ratio = v / theirs.1;
        assert!(
            (0.9..=1.1).contains(&ratio),
            "at {time:.2} s: ours {v:.1} km/h, TORCS {:.1} km/h at {:.3} s",
            theirs.1,
            theirs.0
        );
    }
}
