//! What the policy sees: a few SCR sensors, scaled to roughly [−1, 1] (thesis §3.6, Table 2).

use scr_proto::{CLIENT_DEFAULT_ANGLES, SensorFrame};
use serde::{Deserialize, Serialize};

use crate::EnvError;

/// One input of the observation vector and how it is read from a [`SensorFrame`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Input {
    /// `angle` (rad, car heading against the track axis) divided by π.
    Angle,
    /// The range finder at this angle (degrees, −90 = left, +90 = right), divided by
    /// the sensor range. Off the track SCR reports −1, which becomes −1/range ≈ 0:
    /// "the edge is right here".
    Track {
        /// Sensor angle in degrees, within [−90, 90].
        degrees: f64,
    },
    /// `trackPos` as it is: 0 on the axis, +1 left edge, −1 right edge, beyond ±1 off track.
    TrackPos,
    /// `speedX` (km/h) divided by the speed scale.
    SpeedX,
    /// `speedY` (km/h) divided by the speed scale.
    SpeedY,
    /// `speedZ` (km/h) divided by the speed scale.
    SpeedZ,
    /// `rpm` (SCR units, limiter ≈ 9584) divided by 10 000.
    Rpm,
}

/// Which sensors form the observation and how they are scaled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObservationConfig {
    /// The inputs, in order; the observation has exactly this many values.
    pub inputs: Vec<Input>,
    /// Range-finder range in metres (200 for SCR 2010–2013, 100 for `-ver 2009`).
    pub track_range_m: f64,
    /// Speeds are divided by this (km/h); 300 puts the trb1's top speed near 1.
    pub speed_scale_kmh: f64,
}

impl ObservationConfig {
    /// The thesis's 12 inputs (Table 2): angle, 7 range finders from −90° to +90° every
    /// 30°, trackPos, speedX, speedY, speedZ.
    pub fn thesis() -> Self {
        let mut inputs = vec![Input::Angle];
        inputs.extend((0..7).map(|i| Input::Track {
            degrees: -90.0 + 30.0 * i as f64,
        }));
        inputs.extend([Input::TrackPos, Input::SpeedX, Input::SpeedY, Input::SpeedZ]);
        Self {
            inputs,
            track_range_m: 200.0,
            speed_scale_kmh: 300.0,
        }
    }

    /// Number of values in an observation.
    pub fn len(&self) -> usize {
        self.inputs.len()
    }

    /// Whether the observation is empty (a configuration error, but a valid question).
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }

    /// The 19 angles to send in the identification: every angle the inputs need, padded
    /// with the SCR sample clients' angles ([`CLIENT_DEFAULT_ANGLES`], which contain the
    /// thesis's seven) not already present, sorted from left (−90) to right.
    pub fn range_finder_angles(&self) -> Result<[f64; 19], EnvError> {
        let mut wanted: Vec<f64> = Vec::with_capacity(19);
        for input in &self.inputs {
            if let Input::Track { degrees } = *input {
                if !(-90.0..=90.0).contains(&degrees) {
                    return Err(EnvError::Config {
                        key: "observation.inputs.track.degrees",
                        value: degrees.to_string(),
                        why: "SCR range finders point within [-90, 90] degrees",
                    });
                }
                if !wanted.contains(&degrees) {
                    wanted.push(degrees);
                }
            }
        }
        if wanted.len() > 19 {
            return Err(EnvError::Config {
                key: "observation.inputs",
                value: format!("{} distinct track angles", wanted.len()),
                why: "SCR reports exactly 19 range finders",
            });
        }
        for angle in CLIENT_DEFAULT_ANGLES {
            if wanted.len() == 19 {
                break;
            }
            if !wanted.contains(&angle) {
                wanted.push(angle);
            }
        }
        wanted.sort_by(f64::total_cmp);
        let mut angles = [0.0; 19];
        angles.copy_from_slice(&wanted);
        Ok(angles)
    }
}

impl Default for ObservationConfig {
    fn default() -> Self {
        Self::thesis()
    }
}

/// An [`ObservationConfig`] resolved against the identification's 19 angles: turns a
/// [`SensorFrame`] into the observation vector without searching.
#[derive(Debug, Clone)]
pub struct Observer {
    /// Per input: what to read, and for range finders the index into `track`.
    reads: Vec<(Input, usize)>,
    track_range_m: f64,
    speed_scale_kmh: f64,
    angles: [f64; 19],
}

impl Observer {
    /// Resolves `config`; fails when an angle is out of range or there are too many.
    pub fn new(config: &ObservationConfig) -> Result<Self, EnvError> {
        if config.is_empty() {
            return Err(EnvError::Config {
                key: "observation.inputs",
                value: "[]".into(),
                why: "an observation needs at least one input",
            });
        }
        for (key, value) in [
            ("observation.track_range_m", config.track_range_m),
            ("observation.speed_scale_kmh", config.speed_scale_kmh),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(EnvError::Config {
                    key,
                    value: value.to_string(),
                    why: "a scale must be positive and finite",
                });
            }
        }
        let angles = config.range_finder_angles()?;
        let reads = config
            .inputs
            .iter()
            .map(|&input| {
                let index = match input {
                    Input::Track { degrees } => {
                        angles.iter().position(|&a| a == degrees).unwrap_or(0)
                    }
                    _ => 0,
                };
                (input, index)
            })
            .collect();
        Ok(Self {
            reads,
            track_range_m: config.track_range_m,
            speed_scale_kmh: config.speed_scale_kmh,
            angles,
        })
    }

    /// The 19 range-finder angles this observer expects the server to use.
    pub fn angles(&self) -> &[f64; 19] {
        &self.angles
    }

    /// Number of values in an observation.
    pub fn len(&self) -> usize {
        self.reads.len()
    }

    /// Always false: [`Observer::new`] refuses empty configurations.
    pub fn is_empty(&self) -> bool {
        self.reads.is_empty()
    }

    /// Writes the observation of `frame` into `out` (cleared first).
    pub fn observe_into(&self, frame: &SensorFrame, out: &mut Vec<f32>) {
        out.clear();
        out.extend(self.reads.iter().map(|&(input, index)| {
            let value = match input {
                Input::Angle => frame.angle / std::f64::consts::PI,
                Input::Track { .. } => frame.track[index] / self.track_range_m,
                Input::TrackPos => frame.track_pos,
                Input::SpeedX => frame.speed_x / self.speed_scale_kmh,
                Input::SpeedY => frame.speed_y / self.speed_scale_kmh,
                Input::SpeedZ => frame.speed_z / self.speed_scale_kmh,
                Input::Rpm => frame.rpm / 10_000.0,
            };
            value as f32
        }));
    }

    /// The observation of `frame` as a new vector.
    pub fn observe(&self, frame: &SensorFrame) -> Vec<f32> {
        let mut out = Vec::with_capacity(self.len());
        self.observe_into(frame, &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_angles_are_the_customary_set() {
        let angles = ObservationConfig::thesis().range_finder_angles().unwrap();
        assert_eq!(angles, CLIENT_DEFAULT_ANGLES);
    }

    #[test]
    fn unusual_angles_are_placed_among_the_nineteen() {
        let config = ObservationConfig {
            inputs: vec![
                Input::Track { degrees: 7.5 },
                Input::Track { degrees: -90.0 },
            ],
            ..ObservationConfig::thesis()
        };
        let angles = config.range_finder_angles().unwrap();
        assert!(angles.contains(&7.5));
        assert!(angles.windows(2).all(|w| w[0] < w[1]), "{angles:?}");
        // The customary angle dropped to make room is the last one: 90.
        assert!(!angles.contains(&90.0));
    }

    #[test]
    fn out_of_range_angle_is_a_config_error() {
        let config = ObservationConfig {
            inputs: vec![Input::Track { degrees: 120.0 }],
            ..ObservationConfig::thesis()
        };
        let err = Observer::new(&config).unwrap_err();
        assert!(err.to_string().contains("120"), "{err}");
    }

    #[test]
    fn thesis_observation_reads_and_scales_the_right_sensors() {
        let observer = Observer::new(&ObservationConfig::thesis()).unwrap();
        let mut frame = SensorFrame {
            angle: std::f64::consts::FRAC_PI_2,
            track_pos: -0.5,
            speed_x: 150.0,
            speed_y: -30.0,
            speed_z: 3.0,
            ..SensorFrame::default()
        };
        for (i, t) in frame.track.iter_mut().enumerate() {
            *t = i as f64 * 10.0;
        }
        let obs = observer.observe(&frame);
        assert_eq!(obs.len(), 12);
        assert!((obs[0] - 0.5).abs() < 1e-6);
        // −90, −60, −30, 0, 30, 60, 90 are indices 0, 2, 4, 9, 14, 16, 18 of the customary set.
        let expected_idx = [0, 2, 4, 9, 14, 16, 18];
        for (k, idx) in expected_idx.iter().enumerate() {
            assert!(
                (obs[1 + k] - *idx as f32 * 10.0 / 200.0).abs() < 1e-6,
                "{obs:?}"
            );
        }
        assert_eq!(&obs[8..], &[-0.5, 0.5, -0.1, 0.01]);
    }
}
