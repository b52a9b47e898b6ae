//! The thesis's evaluation (§4.1): one no-reset lap from the grid per track, on the
//! embedded simulator or on an SCR server's track.

use scr_env::{EndReason, EnvConfig, Link, RacingEnv, SimLink, Starts};
use scr_sim::track::Track;
use scr_sim::world::SimConfig;

use crate::drive::bot_race;
use crate::laptimes::LapResult;
use crate::policy::{Held, Policy};

/// The tracks of the thesis's Table 5, training track first.
pub const THESIS_TRACKS: [&str; 4] = ["e-track-2", "e-track-5", "alpine-1", "forza"];

/// Drives `policy` for one lap from the grid of `track` on the embedded simulator, as
/// it was trained to drive in `trained` ([`lap_env`]).
pub fn evaluation_lap(
    agent: &str,
    track: &Track,
    trained: &EnvConfig,
    policy: &mut dyn Policy,
) -> Result<LapResult, scr_env::EnvError> {
    let link = SimLink::new(track.clone(), SimConfig::default(), Starts::Configured);
    lap_on(agent, track.name(), link, trained, policy)
}

/// The environment of an evaluation lap for an agent trained in `trained`: the thesis's
/// lap rules (§4.1), with the training's gearbox, since the gearbox is part of how the
/// agent's pedal moves the car. The training's held actions are the policy's side
/// ([`Held`]).
pub fn lap_env(trained: &EnvConfig) -> EnvConfig {
    EnvConfig {
        action: trained.action.clone(),
        ..EnvConfig::evaluation_lap()
    }
}

/// Drives `policy` for one lap from the start of whatever `link` drives on (a real
/// server's own track, named `track` in the result), each action held for
/// `trained.action_repeat` ticks and shifted by `trained`'s gearbox, as in training.
pub fn lap_on<L: Link>(
    agent: &str,
    track: &str,
    link: L,
    trained: &EnvConfig,
    policy: &mut dyn Policy,
) -> Result<LapResult, scr_env::EnvError> {
    let mut env = RacingEnv::new(link, lap_env(trained))?;
    let mut policy = Held::new(policy, trained.action_repeat);
    let mut obs = env.reset(0)?;
    let stats = loop {
        let step = env.step(policy.act(&obs))?;
        if let Some(stats) = step.info.episode {
            break stats;
        }
        obs = step.observation;
    };
    let lap_time_s = stats.lap_times.first().copied();
    Ok(LapResult {
        agent: agent.to_owned(),
        track: track.to_owned(),
        lap_time_s,
        wall_contacts: stats.wall_contacts,
        off_track_s: stats.off_track_s,
        dnf_reason: match (lap_time_s, stats.end_reason) {
            (Some(_), _) => None,
            // The server ends a race early only by eliminating the car (TORCS: the
            // lap-time limit for a car that is too slow, or damage).
            (None, Some(EndReason::RaceOver)) => {
                Some("eliminated: too slow for the lap-time limit, or damaged".to_owned())
            }
            (None, Some(reason)) => Some(reason.to_string()),
            (None, None) => Some("unknown".to_owned()),
        },
        driver: None,
    })
}

/// The reference bot's lap from the grid of `track`, as a row of the same table.
pub fn bot_lap(track: &Track) -> LapResult {
    let report = bot_race(track, 1);
    LapResult {
        agent: "Bot".to_owned(),
        track: report.track,
        lap_time_s: report.lap_times.first().copied(),
        wall_contacts: report.wall_contacts as u32,
        off_track_s: report.off_track_s,
        dnf_reason: report.stopped,
        driver: Some("reference bot".to_owned()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// obs: [angle/π, 7 range finders/200 m, trackPos, speedX/300, …]: follow the axis,
    /// faster when the road ahead is free (scr-env's hand_driver rule).
    fn hand_driver(obs: &[f32]) -> [f32; 2] {
        let target = 60.0 + 190.0 * obs[4];
        [
            obs[0] * 10.0 - obs[8] * 0.3,
            ((target - obs[9] * 300.0) / 20.0).clamp(-1.0, 1.0),
        ]
    }

    #[test]
    fn a_car_that_only_brakes_does_not_finish_and_says_why() {
        let track = Track::builtin("e-track-5").unwrap();
        let mut parked = |_: &[f32]| [0.0_f32, -1.0_f32];
        let result = evaluation_lap("parked", &track, &EnvConfig::thesis(), &mut parked).unwrap();
        assert_eq!(result.lap_time_s, None);
        assert!(result.dnf_reason.is_some());
    }

    #[test]
    fn a_hand_written_controller_laps_the_oval() {
        let track = Track::builtin("e-track-5").unwrap();
        let mut driver = hand_driver;
        let result = evaluation_lap("hand", &track, &EnvConfig::thesis(), &mut driver).unwrap();
        let lap = result.lap_time_s.expect("the controller finishes a lap");
        // Slower than the bot (31.6 s), faster than a crawl; no wall touched.
        assert!(lap > 31.4 && lap < 120.0, "lap {lap}");
        assert_eq!(result.wall_contacts, 0);
    }

    #[test]
    fn the_lap_is_driven_with_the_gearbox_the_agent_trained_with() {
        let track = Track::builtin("e-track-5").unwrap();
        let lap = |gears: scr_env::GearShifter| {
            let mut trained = EnvConfig::thesis();
            trained.action.gears = gears;
            let mut driver = hand_driver;
            evaluation_lap("hand", &track, &trained, &mut driver)
                .unwrap()
                .lap_time_s
                .expect("the controller finishes a lap")
        };
        let (early, late) = (
            lap(scr_env::GearShifter::championship()),
            lap(scr_env::GearShifter::at_the_limiter()),
        );
        // 60.3 s and 58.8 s (scr-env's gear_shifter example): the gearbox reached the lap.
        assert!(
            late < early - 1.0,
            "limiter {late} s, championship {early} s"
        );
    }
}
