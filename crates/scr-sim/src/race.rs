//! Race control as TORCS's race engine does it: the 2 ms clock and its 20/22 ms
//! robot tick, the countdown, laps and lap times, finishing and the lap-time limit.
//!
//! Nothing here knows about the car or the track geometry: the world feeds in the
//! distance from the start line after every physics step.

/// The physics step, seconds (TORCS `RCM_MAX_DT_SIMU`).
pub const PHYSICS_DT: f64 = 0.002;
/// The nominal robot (SCR control) interval, seconds (TORCS `RCM_MAX_DT_ROBOTS`).
pub const ROBOT_DT: f64 = 0.02;
/// Simulated time at which the countdown begins (the car is frozen until 0).
const COUNTDOWN_START: f64 = -2.0;
/// The robot time TORCS sets before the countdown, so the first call is at −0.98 s.
const COUNTDOWN_LAST_ROBOT_TIME: f64 = -1.0;
/// Length of the zones before and after the line that TORCS flags LAST and START.
const LINE_ZONE: f64 = 50.0;

/// TORCS's race clock, with the exact floating-point arithmetic of `ReOneStep`.
///
/// The time grows by [`PHYSICS_DT`] each step and the robot is called when
/// `time − last_robot_time ≥ 0.02` in `f64`; since 0.002 is not exact in binary
/// the interval is sometimes 10 and sometimes 11 steps (20 or 22 ms).
#[derive(Debug, Clone, PartialEq)]
pub struct RaceClock {
    time: f64,
    last_robot_time: f64,
    prestart: bool,
}

impl RaceClock {
    /// A clock at the start of the countdown: time −2 s, first robot call at −0.98 s.
    pub fn countdown() -> Self {
        Self {
            time: COUNTDOWN_START,
            last_robot_time: COUNTDOWN_LAST_ROBOT_TIME,
            prestart: true,
        }
    }

    /// A clock of a race already running at time 0 (no countdown).
    pub fn running() -> Self {
        Self {
            time: 0.0,
            last_robot_time: 0.0,
            prestart: false,
        }
    }

    /// Simulated time, seconds (negative during the countdown).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// True during the countdown, when TORCS freezes the car and forces neutral.
    pub fn is_prestart(&self) -> bool {
        self.prestart
    }

    /// Opens one physics step: ends the countdown at the first step with time ≥ 0
    /// (time and robot time reset to exactly 0), then says whether the robot is
    /// called in this step (and if so records the call).
    pub fn begin_step(&mut self) -> bool {
        if self.prestart && self.time >= 0.0 {
            self.time = 0.0;
            self.last_robot_time = 0.0;
            self.prestart = false;
        }
        if self.time - self.last_robot_time >= ROBOT_DT {
            self.last_robot_time = self.time;
            true
        } else {
            false
        }
    }

    /// Closes one physics step.
    pub fn end_step(&mut self) {
        self.time += PHYSICS_DT;
    }
}

/// What a line crossing meant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LapEvent {
    /// The first crossing after the grid: lap 1 counted, no time recorded.
    FirstCrossing,
    /// A lap completed in this many seconds.
    Completed(f64),
}

/// Laps and lap times as TORCS's `ReManage` keeps them.
///
/// A lap counts when the car goes from the last 50 m of the lap to the first
/// 50 m; crossing back the other way is remembered so that no lap is counted
/// twice. The first crossing counts but records no time and does not reset the
/// lap clock, so the first recorded lap includes the run from the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LapCounter {
    track_length: f64,
    /// TORCS `car->_laps`: line crossings so far.
    crossings: u32,
    /// Backward crossings not yet cancelled by a forward one.
    backward: u32,
    /// Lap start time, stored in single precision as TORCS does (hence 1e-5 s jitter).
    lap_start: f32,
    last_lap_time: f64,
    best_lap_time: Option<f64>,
    lap_times: Vec<f64>,
    prev_dist: Option<f64>,
}

impl LapCounter {
    /// A counter for a track of this length, before the first crossing.
    pub fn new(track_length: f64) -> Self {
        Self {
            track_length,
            crossings: 0,
            backward: 0,
            lap_start: 0.0,
            last_lap_time: 0.0,
            best_lap_time: None,
            lap_times: Vec::new(),
            prev_dist: None,
        }
    }

    /// Feeds the distance from the start after a physics step at `time`.
    pub fn update(&mut self, dist_from_start: f64, time: f64) -> Option<LapEvent> {
        let prev = self.prev_dist.replace(dist_from_start)?;
        let near_end = self.track_length - LINE_ZONE;
        if prev > near_end && dist_from_start < LINE_ZONE {
            if self.backward > 0 {
                self.backward -= 1;
                return None;
            }
            self.crossings += 1;
            if self.crossings == 1 {
                return Some(LapEvent::FirstCrossing);
            }
            let lap = time - f64::from(self.lap_start);
            self.lap_start = time as f32;
            self.last_lap_time = lap;
            self.best_lap_time = Some(self.best_lap_time.map_or(lap, |b| b.min(lap)));
            self.lap_times.push(lap);
            return Some(LapEvent::Completed(lap));
        }
        if prev < LINE_ZONE && dist_from_start > near_end {
            self.backward += 1;
        }
        None
    }

    /// SCR `curLapTime` at `time`.
    pub fn cur_lap_time(&self, time: f64) -> f64 {
        time - f64::from(self.lap_start)
    }

    /// SCR `lastLapTime`: 0 until a lap has been timed.
    pub fn last_lap_time(&self) -> f64 {
        self.last_lap_time
    }

    /// The fastest timed lap.
    pub fn best_lap_time(&self) -> Option<f64> {
        self.best_lap_time
    }

    /// Every timed lap, in order (the first includes the run from the grid).
    pub fn lap_times(&self) -> &[f64] {
        &self.lap_times
    }

    /// Line crossings (TORCS `_laps`): 1 after the first crossing, N+1 after N timed laps.
    pub fn crossings(&self) -> u32 {
        self.crossings
    }

    /// Laps completed and timed.
    pub fn laps_completed(&self) -> u32 {
        self.crossings.saturating_sub(1)
    }
}

/// SCR `distRaced`: the distance from the start line accumulated tick by tick,
/// unwrapping jumps of more than 100 m as the line crossings they are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistRaced {
    track_length: f64,
    prev: Option<f64>,
    total: f64,
}

impl DistRaced {
    /// Zero, for a track of this length.
    pub fn new(track_length: f64) -> Self {
        Self {
            track_length,
            prev: None,
            total: 0.0,
        }
    }

    /// Feeds one tick's distance from the start; the first tick adds 0.
    pub fn update(&mut self, dist_from_start: f64) -> f64 {
        if let Some(prev) = self.prev {
            let mut delta = dist_from_start - prev;
            if delta > 100.0 {
                delta -= self.track_length;
            } else if delta < -100.0 {
                delta += self.track_length;
            }
            self.total += delta;
        }
        self.prev = Some(dist_from_start);
        self.total
    }

    /// The distance so far, metres.
    pub fn total(&self) -> f64 {
        self.total
    }
}

/// TORCS's lap-time limit (`ReRaceRules`): a car whose current lap lasts longer
/// than 84.5 s + track length / 10 m/s is eliminated.
pub fn lap_time_limit(track_length: f64) -> f64 {
    84.5 + track_length / 10.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs the clock and returns the curLapTime of the first `n` robot calls as the
    /// server reports it (the value from the step before the call).
    fn reported_times(mut clock: RaceClock, n: usize) -> Vec<f64> {
        let mut out = Vec::with_capacity(n);
        let mut last_managed = clock.time();
        while out.len() < n {
            if clock.begin_step() {
                out.push(last_managed);
            }
            last_managed = clock.time();
            clock.end_step();
        }
        out
    }

    #[test]
    fn countdown_reports_minus_0_982_then_jumps_to_0_018() {
        let t = reported_times(RaceClock::countdown(), 52);
        assert!((t[0] + 0.982).abs() < 1e-9, "{}", t[0]);
        assert!((t[48] + 0.022).abs() < 1e-9, "{}", t[48]);
        assert!((t[49] - 0.018).abs() < 1e-9, "{}", t[49]);
        assert!((t[50] - 0.038).abs() < 1e-9, "{}", t[50]);
    }

    #[test]
    fn ticks_are_20_or_22_ms() {
        let t = reported_times(RaceClock::running(), 2000);
        let mut n22 = 0;
        for w in t.windows(2) {
            let d = w[1] - w[0];
            assert!((d - 0.020).abs() < 1e-9 || (d - 0.022).abs() < 1e-9, "{d}");
            if (d - 0.022).abs() < 1e-9 {
                n22 += 1;
            }
        }
        assert!(n22 > 100 && n22 < 1900, "{n22} ticks of 22 ms");
    }

    #[test]
    fn first_crossing_counts_without_time_and_later_ones_time_the_lap() {
        let mut laps = LapCounter::new(1000.0);
        assert_eq!(laps.update(990.0, 1.0), None);
        assert_eq!(laps.update(1.0, 1.5), Some(LapEvent::FirstCrossing));
        assert!((laps.cur_lap_time(2.0) - 2.0).abs() < 1e-12);
        assert_eq!(laps.update(500.0, 20.0), None);
        assert_eq!(laps.update(995.0, 40.0), None);
        assert_eq!(laps.update(2.0, 41.0), Some(LapEvent::Completed(41.0)));
        assert_eq!(laps.laps_completed(), 1);
        assert_eq!(laps.last_lap_time(), 41.0);
        assert!(laps.cur_lap_time(41.5) - 0.5 < 1e-5);
    }

    #[test]
    fn backing_over_the_line_does_not_count_twice() {
        let mut laps = LapCounter::new(1000.0);
        laps.update(990.0, 0.0);
        laps.update(1.0, 1.0);
        laps.update(998.0, 2.0); // backwards
        assert_eq!(laps.update(3.0, 3.0), None);
        assert_eq!(laps.crossings(), 1);
    }

    #[test]
    fn dist_raced_unwraps_the_line() {
        let mut d = DistRaced::new(1000.0);
        assert_eq!(d.update(975.0), 0.0);
        d.update(999.0);
        assert!((d.update(4.0) - 29.0).abs() < 1e-9);
        assert!((d.update(1.0) - 26.0).abs() < 1e-9);
    }

    #[test]
    fn lap_time_limits_match_torcs() {
        assert!((lap_time_limit(5380.5) - 622.55).abs() < 1e-9);
        assert!((lap_time_limit(1621.7) - 246.67).abs() < 1e-9);
    }
}
