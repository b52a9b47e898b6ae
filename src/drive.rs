//! `erl-racing drive`: the reference bot races laps on the embedded simulator.

use scr_proto::SensorFrame;
use scr_sim::bot::Bot;
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation};

/// The outcome of a bot race on one track.
#[derive(Debug, Clone, PartialEq)]
pub struct RaceReport {
    /// Track name.
    pub track: String,
    /// Every timed lap, in order (the first starts on the grid, 25 m before the line).
    pub lap_times: Vec<f64>,
    /// Barrier contacts during the race.
    pub wall_contacts: u64,
    /// Damage at the end.
    pub damage: f64,
    /// Simulated seconds spent off the asphalt.
    pub off_track_s: f64,
    /// Why the race stopped early, if it did.
    pub stopped: Option<String>,
}

/// Simulated time after which a race that has not finished is given up, s per lap.
const GIVE_UP_PER_LAP_S: f64 = 400.0;

/// Races the built-in bot for `laps` laps from the grid on `track`.
pub fn bot_race(track: &Track, laps: u32) -> RaceReport {
    let config = SimConfig {
        laps: Some(laps),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(track.clone(), config);
    let mut bot = Bot::new(track);
    let mut frame = SensorFrame::default();
    let limit = GIVE_UP_PER_LAP_S * f64::from(laps);
    while !sim.is_race_over() && sim.time() < limit {
        sim.sensors_into(&mut frame);
        sim.step(&bot.drive(&frame));
    }
    let stopped = if sim.is_eliminated() {
        Some("eliminated (lap-time limit or damage)".to_owned())
    } else if !sim.is_finished() {
        Some(format!("gave up after {limit:.0} simulated seconds"))
    } else {
        None
    };
    RaceReport {
        track: track.name().to_owned(),
        lap_times: sim.lap_times().to_vec(),
        wall_contacts: sim.wall_contacts(),
        damage: sim.car().damage(),
        off_track_s: sim.time_off_track(),
        stopped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bot_finishes_two_laps_of_the_oval_and_the_second_is_faster() {
        let track = Track::builtin("e-track-5").unwrap();
        let report = bot_race(&track, 2);
        assert_eq!(report.stopped, None);
        assert_eq!(report.lap_times.len(), 2);
        // The first lap starts at rest on the grid; the second is a flying lap.
        assert!(
            report.lap_times[1] < report.lap_times[0],
            "{:?}",
            report.lap_times
        );
    }
}
