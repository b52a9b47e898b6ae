//! `erl-racing drive`: the reference bot races laps on the embedded simulator, or on any
//! SCR server.

use scr_env::{EnvError, Link, Tick};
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

/// Races the built-in bot for `laps` laps from the start of whatever `link` drives on (a
/// real TORCS with scr_server, or `erl-racing serve`); `track` must be the server's
/// track, whose line and speeds the bot follows. Lap times come from the server's
/// `lastLapTime`, time off the asphalt from `trackPos` per 20-ms tick; the server's
/// frames carry no wall contacts, so none are counted. The race is closed at the end
/// (`meta 1`), leaving the server to the next client.
pub fn bot_race_on<L: Link>(mut link: L, track: &Track, laps: u32) -> Result<RaceReport, EnvError> {
    let mut bot = Bot::new(track);
    let mut frame = SensorFrame::default();
    link.set_angles(scr_proto::CLIENT_DEFAULT_ANGLES);
    link.reset(0, &mut frame)?;
    let limit = GIVE_UP_PER_LAP_S * f64::from(laps);
    let (mut lap_times, mut off_track_s, mut elapsed) = (Vec::new(), 0.0, 0.0);
    let mut last = frame.last_lap_time;
    let mut stopped = None;
    while lap_times.len() < laps as usize {
        if elapsed >= limit {
            stopped = Some(format!("gave up after {limit:.0} seconds"));
            break;
        }
        if link.step(&bot.drive(&frame), &mut frame)? == Tick::RaceOver {
            stopped = Some("the server ended the race".to_owned());
            break;
        }
        elapsed += 0.02;
        if frame.track_pos.abs() > 1.0 {
            off_track_s += 0.02;
        }
        if frame.last_lap_time != last && frame.last_lap_time > 0.0 {
            lap_times.push(frame.last_lap_time);
        }
        last = frame.last_lap_time;
    }
    link.close()?;
    Ok(RaceReport {
        track: track.name().to_owned(),
        lap_times,
        wall_contacts: 0,
        damage: frame.damage,
        off_track_s,
        stopped,
    })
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
