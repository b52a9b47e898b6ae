//! The off-road probe of `torcs-reference/offroad-grass-e-track-2.csv`, with
//! its exact control law (`torcs-reference/README.md`): on e-track-2's
//! first straight, a launch on the asphalt, then a coast in neutral and a
//! run at throttle 0.4 with the car held on the right-hand grass border.
//! And the figures that compare a run of it with TORCS's recording: mean
//! acceleration on the grass, how much the rear wheels' spin changes from
//! tick to tick, the spread of the spin difference and of the ride height.

use scr_proto::{Action, SensorFrame};

/// Where the probe is, by `distRaced`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProbePhase {
    /// A: launch on the asphalt, `distRaced` < 250 m.
    Launch,
    /// B: coast in neutral onto the grass, 250 ≤ `distRaced` < 420 m.
    Coast,
    /// C: throttle 0.4 on the grass, 420 ≤ `distRaced` < 580 m.
    Throttle,
}

impl ProbePhase {
    /// The phase at `dist_raced` metres, `None` once the probe is over.
    pub fn at(dist_raced: f64) -> Option<ProbePhase> {
        if dist_raced < 250.0 {
            Some(ProbePhase::Launch)
        } else if dist_raced < 420.0 {
            Some(ProbePhase::Coast)
        } else if dist_raced < 580.0 {
            Some(ProbePhase::Throttle)
        } else {
            None
        }
    }

    /// The recording's `phase` letter.
    pub fn letter(self) -> &'static str {
        match self {
            ProbePhase::Launch => "A",
            ProbePhase::Coast => "B",
            ProbePhase::Throttle => "C",
        }
    }
}

/// The probe's control law; `None` once `distRaced` reaches 580 m.
pub fn drive(frame: &SensorFrame) -> Option<Action> {
    let phase = ProbePhase::at(frame.dist_raced)?;
    let v = frame.speed_x;
    let target = if phase == ProbePhase::Launch {
        -0.5
    } else {
        -1.8
    };
    // Unclamped: the server clamps the steering to [−1, 1].
    let steer = 10.0 * frame.angle / std::f64::consts::PI - 0.3 * (frame.track_pos - target);
    let (accel, gear) = match phase {
        ProbePhase::Launch => {
            let gear = if v < 50.0 {
                1
            } else if v < 80.0 {
                2
            } else {
                3
            };
            (if v < 110.0 { 1.0 } else { 0.0 }, gear)
        }
        ProbePhase::Coast => (0.0, 0),
        ProbePhase::Throttle => (0.4, if v < 50.0 { 1 } else { 2 }),
    };
    Some(Action {
        accel,
        brake: 0.0,
        gear,
        steer,
        clutch: 0.0,
        ..Action::default()
    })
}

/// What the comparison reads of one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeTick {
    /// The phase by `distRaced`.
    pub phase: ProbePhase,
    /// `curLapTime`, s.
    pub time: f64,
    /// `speedX`, km/h.
    pub speed_x: f64,
    /// `trackPos`.
    pub track_pos: f64,
    /// `z`, m.
    pub z: f64,
    /// `wheelSpinVel` FR, FL, RR, RL, rad/s.
    pub wheel_spin: [f64; 4],
}

impl ProbeTick {
    /// The tick of a sensor frame (`None` once the probe is over).
    pub fn of(frame: &SensorFrame) -> Option<ProbeTick> {
        Some(ProbeTick {
            phase: ProbePhase::at(frame.dist_raced)?,
            time: frame.cur_lap_time,
            speed_x: frame.speed_x,
            track_pos: frame.track_pos,
            z: frame.z,
            wheel_spin: frame.wheel_spin_vel,
        })
    }
}

/// The rows of `offroad-grass-e-track-2.csv`; `file` names it in errors.
pub fn read_recording(text: &str, file: &str) -> Result<Vec<ProbeTick>, String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| format!("{file}: empty"))?
        .split(',')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("{file}: no column {name:?}"))
    };
    let cols = [
        "distRaced",
        "curLapTime",
        "speedX",
        "trackPos",
        "z",
        "ws0",
        "ws1",
        "ws2",
        "ws3",
    ]
    .map(col);
    let mut at = [0usize; 9];
    for (a, c) in at.iter_mut().zip(cols) {
        *a = c?;
    }
    let mut ticks = Vec::new();
    for (n, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        let mut v = [0.0; 9];
        for (k, &c) in at.iter().enumerate() {
            let field = fields.get(c).copied().unwrap_or("");
            v[k] = field.parse().map_err(|_| {
                format!(
                    "{file}: line {}: column {:?}: bad number {field:?}",
                    n + 2,
                    header[c]
                )
            })?;
        }
        if let Some(phase) = ProbePhase::at(v[0]) {
            ticks.push(ProbeTick {
                phase,
                time: v[1],
                speed_x: v[2],
                track_pos: v[3],
                z: v[4],
                wheel_spin: [v[5], v[6], v[7], v[8]],
            });
        }
    }
    Ok(ticks)
}

/// The figures of one phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseFigures {
    /// Ticks in the phase.
    pub ticks: usize,
    /// Mean longitudinal acceleration, m/s²: the change of `speedX` from
    /// the phase's first tick to its last over the time between them.
    pub mean_accel: f64,
    /// Mean |change of the rear wheels' spin| from one tick to the next,
    /// rad/s (both rear wheels).
    pub rear_spin_step: f64,
    /// Standard deviation of rear minus front mean wheel spin, rad/s.
    pub spin_difference_spread: f64,
    /// Standard deviation of `z`, m.
    pub z_spread: f64,
}

/// The figures of `phase` over a run's ticks.
pub fn phase_figures(ticks: &[ProbeTick], phase: ProbePhase) -> Option<PhaseFigures> {
    let t: Vec<&ProbeTick> = ticks.iter().filter(|k| k.phase == phase).collect();
    let (first, last) = (t.first()?, t.last()?);
    if t.len() < 3 || last.time <= first.time {
        return None;
    }
    let mean_accel = (last.speed_x - first.speed_x) / 3.6 / (last.time - first.time);
    let steps: Vec<f64> = t
        .windows(2)
        .flat_map(|w| [2, 3].map(|i| (w[1].wheel_spin[i] - w[0].wheel_spin[i]).abs()))
        .collect();
    let difference: Vec<f64> = t
        .iter()
        .map(|k| {
            let s = k.wheel_spin;
            0.5 * (s[2] + s[3]) - 0.5 * (s[0] + s[1])
        })
        .collect();
    let z: Vec<f64> = t.iter().map(|k| k.z).collect();
    Some(PhaseFigures {
        ticks: t.len(),
        mean_accel,
        rear_spin_step: mean(&steps),
        spin_difference_spread: spread(&difference),
        z_spread: spread(&z),
    })
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

/// Population standard deviation.
fn spread(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len().max(1) as f64).sqrt()
}
