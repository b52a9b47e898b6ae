//! One car on one track, stepped one SCR control tick at a time, with TORCS's
//! race rules: the countdown, the 20/22 ms tick, barrier contacts, laps and
//! lap times, finishing, elimination and restarts.

use std::cell::Cell;
use std::sync::{Arc, Mutex, PoisonError, Weak};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use scr_proto::{Action, SensorFrame};

use crate::bot::{Bot, BotConfig, LineKind};
use crate::car::{BarrierContact, BarrierSurface, Car, CarParams, Controls};
use crate::race::{DistRaced, LapCounter, LapEvent, PHYSICS_DT, RaceClock, lap_time_limit};
use crate::sensors::{self, SensorAngles};
use crate::surface::{Ground, Surface};
use crate::track::{Pose, Track, TrackPosition};

/// Where the car starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// Pole position on TORCS's grid (25 m before the line, inside of the first turn).
    Grid,
    /// A random distance along the lap and a random lateral offset within the
    /// middle 60 % of the track, from a generator seeded with `seed`; every
    /// restart draws the next position of the same sequence.
    Random {
        /// The seed of the position sequence.
        seed: u64,
    },
    /// As [`Start::Random`], but under way: straight ahead at a random share (uniform
    /// in [0, 1)) of the speed the reference bot's profile allows there on the centre
    /// line, in gear, with no countdown, so that training meets every bend at the
    /// speeds a lap meets it with, not only the first one after the grid.
    Rolling {
        /// The seed of the position and speed sequence.
        seed: u64,
    },
    /// `dist` metres from the start line, `offset` metres left of the centre line.
    At {
        /// Distance from the start line, m.
        dist: f64,
        /// Lateral offset, m (+ = left).
        offset: f64,
    },
}

/// How the simulation runs a race.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Where the car starts, at creation and at every restart.
    pub start: Start,
    /// Run TORCS's countdown (about 1 s of a frozen car, curLapTime from −0.982 s).
    pub countdown: bool,
    /// Race length in laps; the race is over at the line after the last lap. `None`: endless.
    pub laps: Option<u32>,
    /// Eliminate the car when a lap lasts longer than 84.5 s + length/10 (TORCS rule;
    /// off like TORCS's `-nolaptime`).
    pub lap_time_limit: bool,
    /// Remove the car above 10 000 damage (off like `-nodamage`).
    pub damage_limit: bool,
    /// Range of the track and focus range finders, m (200; 100 for SCR 2009).
    pub sensor_range: f64,
}

impl Default for SimConfig {
    /// TORCS with no server flags: grid start, countdown, endless race, all rules on.
    fn default() -> Self {
        Self {
            start: Start::Grid,
            countdown: true,
            laps: None,
            lap_time_limit: true,
            damage_limit: true,
            sensor_range: 200.0,
        }
    }
}

/// What one control tick did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepOutcome {
    /// Simulated time at the new tick, s.
    pub time: f64,
    /// Length of the tick, s: 10 or 11 physics steps (0.020 or 0.022) as in TORCS.
    pub dt: f64,
    /// The lap time, if a timed lap ended in this tick.
    pub lap_time: Option<f64>,
    /// Corner-steps in contact with a barrier during the tick (0 = no contact).
    pub wall_contacts: u32,
    /// Damage added during the tick.
    pub damage: f64,
    /// The CG is off the asphalt (|trackPos| > 1) at the new tick.
    pub off_track: bool,
    /// The car has taken the chequered flag (this or an earlier tick).
    pub finished: bool,
    /// The car was eliminated (lap-time limit, damage, fuel).
    pub eliminated: bool,
    /// The race is over: a server would send `***shutdown***` now.
    pub race_over: bool,
    /// The action asked for a restart (`meta 1`); the world has been reset.
    pub restarted: bool,
}

/// Damage above which TORCS removes the car (race "max damage" default).
const MAX_DAMAGE: f64 = 10_000.0;
/// TORCS's console-mode batch, s: race-state changes show at its boundaries.
const BATCH: f64 = 2.0;
/// CG-to-barrier distance below which corners are checked every physics step, m:
/// half the body diagonal (2.5 m) plus more than a tick's travel at top speed.
const BARRIER_WATCH: f64 = 5.0;
/// Distance from the line within which laps are checked every physics step, m.
const LINE_WATCH: f64 = 60.0;

/// The reference bot on `track`'s centre line, whose speed profile rolling starts draw
/// from, built once per track and shared while the track lives: a harness that starts
/// a simulation per episode would otherwise build it each time, at many times the cost
/// of the rest of a simulation's set-up.
fn centre_line_bot(track: &Arc<Track>) -> Arc<Bot> {
    static BUILT: Mutex<Vec<(Weak<Track>, Arc<Bot>)>> = Mutex::new(Vec::new());
    let mut built = BUILT.lock().unwrap_or_else(PoisonError::into_inner);
    built.retain(|(t, _)| t.strong_count() > 0);
    if let Some((_, bot)) = built
        .iter()
        .find(|(t, _)| std::ptr::eq(t.as_ptr(), Arc::as_ptr(track)))
    {
        return Arc::clone(bot);
    }
    let centre = BotConfig {
        line: LineKind::Centre,
        ..BotConfig::default()
    };
    let bot = Arc::new(Bot::with_config(track, centre));
    built.push((Arc::downgrade(track), Arc::clone(&bot)));
    bot
}

/// One car racing alone on one track.
#[derive(Debug, Clone)]
pub struct Simulation {
    track: Arc<Track>,
    config: SimConfig,
    rng: ChaCha8Rng,
    car: Car,
    clock: RaceClock,
    laps: LapCounter,
    dist_raced: DistRaced,
    angles: SensorAngles,
    /// The action held over the current tick.
    action: Action,
    /// Where the CG is, at the last tick.
    here: TrackPosition,
    /// Time of the last `ReManage`, which the next message's curLapTime reports.
    managed_time: f64,
    last_focus_time: f64,
    focus_due: bool,
    finished_at: Option<f64>,
    eliminated: bool,
    race_over: bool,
    wall_contacts: u64,
    time_off_track: f64,
    /// Distance from the CG to the nearer barrier line at the last tick, m.
    barrier_clearance: f64,
    /// The centre-line bot whose speed profile rolling starts draw from, fetched at the
    /// first rolling start ([`centre_line_bot`]).
    rolling_speeds: Option<Arc<Bot>>,
    /// The piece the last ground lookup found: the next lookup starts there.
    ground_hint: Cell<usize>,
}

impl Simulation {
    /// A race on `track` with `config`, waiting at the first robot call.
    pub fn new(track: impl Into<Arc<Track>>, config: SimConfig) -> Self {
        let track = track.into();
        let seed = match config.start {
            Start::Random { seed } | Start::Rolling { seed } => seed,
            _ => 0,
        };
        let pose = track.grid_pose(0);
        let car = Car::new(CarParams::trb1(), pose.x, pose.y, pose.yaw);
        let here = track.locate(pose.x, pose.y, pose.yaw);
        let length = track.length();
        let mut sim = Self {
            config,
            rng: ChaCha8Rng::seed_from_u64(seed),
            car,
            clock: RaceClock::countdown(),
            laps: LapCounter::new(length),
            dist_raced: DistRaced::new(length),
            angles: SensorAngles::default(),
            action: Action::default(),
            here,
            managed_time: 0.0,
            last_focus_time: f64::NEG_INFINITY,
            focus_due: false,
            finished_at: None,
            eliminated: false,
            race_over: false,
            wall_contacts: 0,
            time_off_track: 0.0,
            barrier_clearance: 0.0,
            ground_hint: Cell::new(here.piece),
            rolling_speeds: None,
            track,
        };
        sim.restart();
        sim
    }

    /// Restarts the race from `start` (a `Random` or `Rolling` start reseeds the
    /// sequence).
    pub fn reset(&mut self, start: Start) {
        if let Start::Random { seed } | Start::Rolling { seed } = start {
            self.rng = ChaCha8Rng::seed_from_u64(seed);
        }
        self.config.start = start;
        self.restart();
    }

    /// Restarts the race from the configured start, as `meta 1` does.
    pub fn restart(&mut self) {
        let (Pose { x, y, yaw }, speed) = self.start_pose();
        let length = self.track.length();
        self.car = Car::rolling(CarParams::trb1(), x, y, yaw, speed);
        // A car under way would stand still through a countdown (the body is frozen
        // and the gear held in neutral), so a rolling start has none.
        let rolling = matches!(self.config.start, Start::Rolling { .. });
        self.clock = if self.config.countdown && !rolling {
            RaceClock::countdown()
        } else {
            RaceClock::running()
        };
        self.laps = LapCounter::new(length);
        self.dist_raced = DistRaced::new(length);
        // Until the client's first action the held one keeps a rolling car in its gear.
        self.action = Action {
            gear: if rolling {
                self.car.gear()
            } else {
                Action::default().gear
            },
            ..Action::default()
        };
        self.here = self.track.locate(x, y, yaw);
        self.managed_time = self.clock.time();
        self.last_focus_time = f64::NEG_INFINITY;
        self.focus_due = false;
        self.finished_at = None;
        self.eliminated = false;
        self.race_over = false;
        self.wall_contacts = 0;
        self.time_off_track = 0.0;
        self.barrier_clearance = 0.0;
        self.ground_hint.set(self.here.piece);
        // Run to the first robot call (t = −0.98 s with the countdown).
        while !self.clock.begin_step() {
            self.physics_step();
        }
        self.end_tick();
    }

    /// Where the next race starts, and at what speed (m/s).
    fn start_pose(&mut self) -> (Pose, f64) {
        match self.config.start {
            Start::Grid => (self.track.grid_pose(0), 0.0),
            Start::At { dist, offset } => (self.track.pose_at(dist, offset), 0.0),
            Start::Random { .. } => (self.random_pose().1, 0.0),
            Start::Rolling { .. } => {
                let (dist, pose) = self.random_pose();
                let share: f64 = self.rng.random_range(0.0..1.0);
                let track = &self.track;
                let profile = self
                    .rolling_speeds
                    .get_or_insert_with(|| centre_line_bot(track));
                (pose, share * profile.target_speed(dist))
            }
        }
    }

    /// A random distance along the lap and a pose across the middle 60 % of the road.
    fn random_pose(&mut self) -> (f64, Pose) {
        let dist = self.rng.random_range(0.0..self.track.length());
        let half = 0.5 * self.track.width();
        let offset = self.rng.random_range(-0.6..=0.6) * half;
        (dist, self.track.pose_at(dist, offset))
    }

    /// Sets the 19 range-finder angles, degrees (−90 = left), as a client's `init` does.
    pub fn set_angles(&mut self, degrees: [f64; 19]) {
        self.angles = SensorAngles::new(degrees);
    }

    /// Applies `action` for one control tick (10 or 11 physics steps) and
    /// stops at the next robot call. `meta 1` restarts the race instead.
    pub fn step(&mut self, action: &Action) -> StepOutcome {
        if action.is_restart() {
            self.restart();
            return StepOutcome {
                time: self.clock.time(),
                restarted: true,
                ..StepOutcome::default()
            };
        }
        self.action = *action;
        let mut steps = 0u32;
        let damage0 = self.car.damage();
        let contacts0 = self.wall_contacts;
        let mut lap_time = None;
        loop {
            if let Some(lap) = self.physics_step() {
                lap_time = Some(lap);
            }
            steps += 1;
            if self.clock.begin_step() {
                break;
            }
        }
        self.end_tick();
        let dt = f64::from(steps) * PHYSICS_DT;
        let off_track = self.here.track_pos.abs() > 1.0;
        if off_track {
            self.time_off_track += dt;
        }
        StepOutcome {
            time: self.clock.time(),
            dt,
            lap_time,
            wall_contacts: (self.wall_contacts - contacts0) as u32,
            damage: self.car.damage() - damage0,
            off_track,
            finished: self.finished_at.is_some(),
            eliminated: self.eliminated,
            race_over: self.race_over,
            restarted: false,
        }
    }

    /// One 2 ms physics step with the held action, then TORCS's `ReManage`.
    /// Returns a lap time if a timed lap ended.
    fn physics_step(&mut self) -> Option<f64> {
        let controls = self.controls();
        if self.clock.is_prestart() {
            self.car.substep_frozen(&controls);
        } else {
            let ground = HintedGround {
                track: &self.track,
                hint: &self.ground_hint,
            };
            self.car.substep(&controls, &ground);
            // No corner can reach a barrier within this tick when the CG is far
            // from both: half the body diagonal plus a tick's travel.
            if self.barrier_clearance < BARRIER_WATCH {
                self.collide_with_barriers();
            }
        }
        self.managed_time = self.clock.time();
        let lap = self.manage();
        self.clock.end_step();
        lap
    }

    /// The commands the physics sees: the held action, with TORCS's overrides
    /// for finished and eliminated cars.
    fn controls(&self) -> Controls {
        let a = &self.action;
        let mut c = Controls {
            accel: a.accel,
            brake: a.brake,
            steer: a.steer,
            gear: a.gear,
            clutch: a.clutch,
        };
        if self.eliminated {
            let towards_edge = if self.here.track_pos >= 0.0 {
                0.1
            } else {
                -0.1
            };
            c = Controls {
                accel: 0.0,
                brake: 0.1,
                steer: towards_edge,
                gear: 0,
                clutch: 0.0,
            };
        } else if self.finished_at.is_some() {
            c.accel = c.accel.min(0.2);
            if self.car.speed_x_kmh() / 3.6 > 30.0 {
                c.brake = c.brake.max(0.05);
            }
        }
        c
    }

    /// Barrier contact of the four body corners: each corner beyond a barrier
    /// line gets the car's collision response, every physics step it stays out.
    fn collide_with_barriers(&mut self) {
        let hint = self.here.piece;
        for point in self.car.corners_world() {
            let barrier = self.track.nearest_barrier_from(hint, point.0, point.1);
            if barrier.distance < 0.0 {
                let contact = BarrierContact {
                    point,
                    normal: (barrier.normal[0], barrier.normal[1]),
                    penetration: -barrier.distance,
                };
                let surface = BarrierSurface {
                    friction: barrier.material.friction,
                    rebound: barrier.material.rebound,
                    damage: barrier.material.damage,
                };
                self.car.collide(&contact, &surface);
                self.wall_contacts += 1;
            }
        }
    }

    /// Lap counting and the race rules after a physics step.
    fn manage(&mut self) -> Option<f64> {
        if self.clock.is_prestart() {
            return None;
        }
        let time = self.clock.time();
        let mut lap_time = None;
        // Localising every 2 ms is only needed near the line: a tick moves the car
        // by at most ~2 m, so outside ±60 m the counter cannot miss a crossing.
        let d = self.here.dist_from_start;
        if !(LINE_WATCH..self.track.length() - LINE_WATCH).contains(&d) {
            let (x, y, _) = self.car.pose();
            let dist = self.track.dist_from_start_from(self.here.piece, x, y);
            if let Some(LapEvent::Completed(t)) = self.laps.update(dist, time) {
                lap_time = Some(t);
            }
        }
        if self.finished_at.is_none() && self.config.laps.is_some_and(|n| self.laps.crossings() > n)
        {
            self.finished_at = Some(time);
        }
        if !self.eliminated && self.finished_at.is_none() {
            let too_slow = self.config.lap_time_limit
                && self.laps.cur_lap_time(time) > lap_time_limit(self.track.length());
            let broken = self.config.damage_limit && self.car.damage() > MAX_DAMAGE;
            let dry = self.car.fuel() <= 0.0;
            self.eliminated = too_slow || broken || dry;
        }
        if let Some(t) = self.finished_at
            && (time / BATCH).floor() > (t / BATCH).floor()
        {
            self.race_over = true;
        }
        if self.eliminated && self.car.speed_x_kmh().abs() < 3.6 {
            self.race_over = true;
        }
        lap_time
    }

    /// What scr_server does at each robot call, before it sends the message.
    fn end_tick(&mut self) {
        let (x, y, yaw) = self.car.pose();
        self.here = self.track.locate_from(self.here.piece, x, y, yaw);
        self.dist_raced.update(self.here.dist_from_start);
        self.barrier_clearance = self.track.nearest_barrier(&self.here).distance;
        let time = self.clock.time();
        let f = self.action.focus;
        self.focus_due = !self.clock.is_prestart()
            && (-90.0..=90.0).contains(&f)
            && time - self.last_focus_time >= 1.0;
        if self.focus_due {
            self.last_focus_time = time;
        }
    }

    /// Fills every SCR sensor as scr_server computes it at this tick.
    pub fn sensors_into(&self, frame: &mut SensorFrame) {
        let here = &self.here;
        frame.angle = here.angle;
        frame.cur_lap_time = self.laps.cur_lap_time(self.managed_time);
        frame.damage = self.car.damage();
        frame.dist_from_start = here.dist_from_start;
        frame.dist_raced = self.dist_raced.total();
        frame.fuel = self.car.fuel();
        frame.gear = self.car.gear();
        frame.last_lap_time = self.laps.last_lap_time();
        frame.opponents = [self.config.sensor_range; 36];
        frame.race_pos = 1;
        frame.rpm = self.car.rpm();
        frame.speed_x = self.car.speed_x_kmh();
        frame.speed_y = self.car.speed_y_kmh();
        frame.speed_z = self.car.speed_z_kmh();
        frame.track_pos = here.track_pos;
        frame.wheel_spin_vel = self.car.wheel_spin_vel();
        // scr_server: CG height minus RtTrackHeightL under the CG, roughness included.
        frame.z = self.car.z() - self.track.roughness_at(here);
        let range = self.config.sensor_range;
        sensors::track_edges(&self.track, here, &self.angles, range, &mut frame.track);
        if self.focus_due {
            sensors::focus(
                &self.track,
                here,
                self.action.focus,
                range,
                &mut frame.focus,
            );
        } else {
            frame.focus = [-1.0; 5];
        }
    }

    /// Every SCR sensor at this tick, as a new frame (see [`Simulation::sensors_into`]).
    pub fn sensors(&self) -> SensorFrame {
        let mut frame = SensorFrame::default();
        self.sensors_into(&mut frame);
        frame
    }

    /// The track.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// A shared handle to the track.
    pub fn track_arc(&self) -> Arc<Track> {
        Arc::clone(&self.track)
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The car.
    pub fn car(&self) -> &Car {
        &self.car
    }

    /// Where the CG is on the track at this tick.
    pub fn location(&self) -> &TrackPosition {
        &self.here
    }

    /// Simulated race time, s (negative during the countdown).
    pub fn time(&self) -> f64 {
        self.clock.time()
    }

    /// SCR `curLapTime` at this tick.
    pub fn cur_lap_time(&self) -> f64 {
        self.laps.cur_lap_time(self.managed_time)
    }

    /// Laps completed and timed (the first crossing after the grid does not count).
    pub fn laps_completed(&self) -> u32 {
        self.laps.laps_completed()
    }

    /// Every lap time so far, in order; the first includes the run from the grid.
    pub fn lap_times(&self) -> &[f64] {
        self.laps.lap_times()
    }

    /// SCR `lastLapTime` (0 before the first timed lap).
    pub fn last_lap_time(&self) -> f64 {
        self.laps.last_lap_time()
    }

    /// The fastest timed lap.
    pub fn best_lap_time(&self) -> Option<f64> {
        self.laps.best_lap_time()
    }

    /// SCR `distRaced`, m.
    pub fn dist_raced(&self) -> f64 {
        self.dist_raced.total()
    }

    /// Corner-steps in barrier contact since the start.
    pub fn wall_contacts(&self) -> u64 {
        self.wall_contacts
    }

    /// Time with the CG off the asphalt since the start, s (sampled per tick).
    pub fn time_off_track(&self) -> f64 {
        self.time_off_track
    }

    /// The car has finished the configured number of laps.
    pub fn is_finished(&self) -> bool {
        self.finished_at.is_some()
    }

    /// The car was eliminated.
    pub fn is_eliminated(&self) -> bool {
        self.eliminated
    }

    /// The race is over.
    pub fn is_race_over(&self) -> bool {
        self.race_over
    }
}

/// The track as the car's ground, each lookup starting from the piece the
/// previous one found (the four wheels and consecutive steps are neighbours).
struct HintedGround<'a> {
    track: &'a Track,
    hint: &'a Cell<usize>,
}

impl Ground for HintedGround<'_> {
    fn surface_at(&self, x: f64, y: f64) -> Surface {
        let (surface, piece) = self.track.surface_from(self.hint.get(), x, y);
        self.hint.set(piece);
        surface
    }
}
