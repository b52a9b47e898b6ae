//! TORCS's shared surface table (`data/tracks/surfaces.xml`), built in.
//!
//! Track files include it through an external entity we do not follow, so
//! the values live here. Source: TORCS 1.3.7 `data/tracks/surfaces.xml`
//! (C) 1999 Eric Espie, GPL-2.0-or-later; friction, rolling resistance,
//! roughness, wavelength, damage and rebound copied as data, `None` where the
//! file leaves the TORCS default.

use super::data::Material;

/// A surface as written: `None` means "TORCS default".
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MaterialDef {
    /// `friction`.
    pub friction: Option<f64>,
    /// `rolling resistance`.
    pub rolling_resistance: Option<f64>,
    /// `roughness`.
    pub roughness: Option<f64>,
    /// `roughness wavelength`.
    pub roughness_wavelength: Option<f64>,
    /// `dammage`.
    pub damage: Option<f64>,
    /// `rebound`.
    pub rebound: Option<f64>,
}

impl MaterialDef {
    /// Fill in TORCS's defaults. `torcs_version` 3 tracks default the rebound to 1.0, version 4 to 0.5.
    pub fn resolve(&self, torcs_version: u32) -> Material {
        Material {
            friction: self.friction.unwrap_or(0.8),
            rolling_resistance: self.rolling_resistance.unwrap_or(0.001),
            roughness: self.roughness.unwrap_or(0.0),
            roughness_wavelength: self.roughness_wavelength.unwrap_or(1.0),
            damage: self.damage.unwrap_or(10.0),
            rebound: self
                .rebound
                .unwrap_or(if torcs_version >= 4 { 0.5 } else { 1.0 }),
        }
    }
}

/// The shared surface named `name`, if TORCS ships it.
pub fn shared(name: &str) -> Option<MaterialDef> {
    SHARED.iter().find(|(n, _)| *n == name).map(|(_, m)| *m)
}

/// Names and values of `data/tracks/surfaces.xml`, in file order.
pub const SHARED: &[(&str, MaterialDef)] = &[
    (
        "asphalt-lines",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt-l-left",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt-l-right",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt-l-both",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt-pits",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.05),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "concrete2",
        MaterialDef {
            friction: Some(1.0),
            rolling_resistance: Some(0.002),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "concrete",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.0035),
            roughness: None,
            roughness_wavelength: None,
            damage: None,
            rebound: None,
        },
    ),
    (
        "concrete3",
        MaterialDef {
            friction: Some(0.7),
            rolling_resistance: Some(0.003),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "concrete4",
        MaterialDef {
            friction: Some(1.1),
            rolling_resistance: Some(0.0015),
            roughness: None,
            roughness_wavelength: None,
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-concrete4-concrete-l1",
        MaterialDef {
            friction: Some(0.9),
            rolling_resistance: Some(0.002),
            roughness: None,
            roughness_wavelength: None,
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-concrete4-concrete-l1p",
        MaterialDef {
            friction: Some(0.9),
            rolling_resistance: Some(0.002),
            roughness: None,
            roughness_wavelength: None,
            damage: None,
            rebound: None,
        },
    ),
    (
        "concrete-pits",
        MaterialDef {
            friction: Some(1.1),
            rolling_resistance: Some(0.05),
            roughness: None,
            roughness_wavelength: None,
            damage: None,
            rebound: None,
        },
    ),
    (
        "grass",
        MaterialDef {
            friction: Some(0.4),
            rolling_resistance: Some(0.01),
            roughness: Some(0.05),
            roughness_wavelength: Some(0.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "sand",
        MaterialDef {
            friction: Some(0.6),
            rolling_resistance: Some(0.1),
            roughness: Some(0.03),
            roughness_wavelength: Some(4.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "dirt",
        MaterialDef {
            friction: Some(0.9),
            rolling_resistance: Some(0.006),
            roughness: Some(0.02),
            roughness_wavelength: Some(4.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "dirt-b",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.006),
            roughness: Some(0.04),
            roughness_wavelength: Some(8.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "barrier",
        MaterialDef {
            friction: Some(0.0),
            rolling_resistance: None,
            roughness: Some(0.03),
            roughness_wavelength: Some(4.0),
            damage: Some(10.0),
            rebound: None,
        },
    ),
    (
        "barrier2",
        MaterialDef {
            friction: Some(0.0),
            rolling_resistance: None,
            roughness: Some(0.03),
            roughness_wavelength: Some(4.0),
            damage: Some(10.0),
            rebound: None,
        },
    ),
    (
        "barrier-turn",
        MaterialDef {
            friction: Some(0.4),
            rolling_resistance: None,
            roughness: Some(0.03),
            roughness_wavelength: Some(4.0),
            damage: Some(10.0),
            rebound: None,
        },
    ),
    (
        "barrier-grille",
        MaterialDef {
            friction: Some(0.4),
            rolling_resistance: None,
            roughness: Some(0.03),
            roughness_wavelength: Some(4.0),
            damage: Some(10.0),
            rebound: None,
        },
    ),
    (
        "asphalt2-lines",
        MaterialDef {
            friction: Some(1.4),
            rolling_resistance: Some(0.0012),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt2-l-left",
        MaterialDef {
            friction: Some(1.4),
            rolling_resistance: Some(0.0012),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt2-l-right",
        MaterialDef {
            friction: Some(1.4),
            rolling_resistance: Some(0.0012),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt2-l-both",
        MaterialDef {
            friction: Some(1.4),
            rolling_resistance: Some(0.0012),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "curb-5cm-r",
        MaterialDef {
            friction: Some(1.4),
            rolling_resistance: Some(0.0025),
            roughness: Some(0.05),
            roughness_wavelength: Some(0.3),
            damage: None,
            rebound: None,
        },
    ),
    (
        "curb-5cm-l",
        MaterialDef {
            friction: Some(1.4),
            rolling_resistance: Some(0.0025),
            roughness: Some(0.05),
            roughness_wavelength: Some(0.3),
            damage: None,
            rebound: None,
        },
    ),
    (
        "curb-l",
        MaterialDef {
            friction: Some(1.4),
            rolling_resistance: Some(0.0025),
            roughness: Some(0.005),
            roughness_wavelength: Some(0.3),
            damage: None,
            rebound: None,
        },
    ),
    (
        "wall",
        MaterialDef {
            friction: Some(0.05),
            rolling_resistance: None,
            roughness: None,
            roughness_wavelength: None,
            damage: None,
            rebound: None,
        },
    ),
    (
        "wall2",
        MaterialDef {
            friction: Some(0.1),
            rolling_resistance: None,
            roughness: None,
            roughness_wavelength: None,
            damage: None,
            rebound: None,
        },
    ),
    (
        "tire-wall",
        MaterialDef {
            friction: Some(1.0),
            rolling_resistance: None,
            roughness: None,
            roughness_wavelength: None,
            damage: Some(1.0),
            rebound: Some(0.1),
        },
    ),
    (
        "grass5",
        MaterialDef {
            friction: Some(0.4),
            rolling_resistance: Some(0.01),
            roughness: Some(0.05),
            roughness_wavelength: Some(0.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "grass3",
        MaterialDef {
            friction: Some(0.4),
            rolling_resistance: Some(0.01),
            roughness: Some(0.05),
            roughness_wavelength: Some(0.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "tar-grass3-l",
        MaterialDef {
            friction: Some(1.0),
            rolling_resistance: Some(0.005),
            roughness: Some(0.01),
            roughness_wavelength: Some(0.2),
            damage: None,
            rebound: None,
        },
    ),
    (
        "tar-grass3-r",
        MaterialDef {
            friction: Some(1.0),
            rolling_resistance: Some(0.005),
            roughness: Some(0.01),
            roughness_wavelength: Some(0.2),
            damage: None,
            rebound: None,
        },
    ),
    (
        "tar-sand",
        MaterialDef {
            friction: Some(1.0),
            rolling_resistance: Some(0.01),
            roughness: Some(0.01),
            roughness_wavelength: Some(0.2),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt2",
        MaterialDef {
            friction: Some(1.25),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "road1",
        MaterialDef {
            friction: Some(1.1),
            rolling_resistance: Some(0.002),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "road1-pits",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.05),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "road1-asphalt",
        MaterialDef {
            friction: Some(1.1),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "asphalt-road1",
        MaterialDef {
            friction: Some(1.1),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-road1",
        MaterialDef {
            friction: Some(1.0),
            rolling_resistance: Some(0.002),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-road1-l2",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.002),
            roughness: Some(0.005),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-road1-l2p",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.002),
            roughness: Some(0.005),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "grass6",
        MaterialDef {
            friction: Some(0.4),
            rolling_resistance: Some(0.015),
            roughness: Some(0.05),
            roughness_wavelength: Some(0.8),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-road1-grass6",
        MaterialDef {
            friction: Some(0.7),
            rolling_resistance: Some(0.005),
            roughness: Some(0.02),
            roughness_wavelength: Some(1.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-road1-grass6-l2",
        MaterialDef {
            friction: Some(0.7),
            rolling_resistance: Some(0.005),
            roughness: Some(0.03),
            roughness_wavelength: Some(1.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-road1-gravel-l2",
        MaterialDef {
            friction: Some(0.7),
            rolling_resistance: Some(0.05),
            roughness: Some(0.01),
            roughness_wavelength: Some(0.3),
            damage: None,
            rebound: None,
        },
    ),
    (
        "gravel",
        MaterialDef {
            friction: Some(0.6),
            rolling_resistance: Some(0.15),
            roughness: Some(0.03),
            roughness_wavelength: Some(0.1),
            damage: None,
            rebound: None,
        },
    ),
    (
        "sand3",
        MaterialDef {
            friction: Some(0.6),
            rolling_resistance: Some(0.12),
            roughness: Some(0.03),
            roughness_wavelength: Some(4.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-road1-sand3",
        MaterialDef {
            friction: Some(0.9),
            rolling_resistance: Some(0.01),
            roughness: Some(0.01),
            roughness_wavelength: Some(4.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-road1-sand3-l2",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.01),
            roughness: Some(0.02),
            roughness_wavelength: Some(4.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "grass7",
        MaterialDef {
            friction: Some(0.4),
            rolling_resistance: Some(0.015),
            roughness: Some(0.05),
            roughness_wavelength: Some(0.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt-l1",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt-l1p",
        MaterialDef {
            friction: Some(1.2),
            rolling_resistance: Some(0.001),
            roughness: Some(0.0),
            roughness_wavelength: Some(1.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt-grass7",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.005),
            roughness: Some(0.03),
            roughness_wavelength: Some(1.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt-grass7-l1",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.005),
            roughness: Some(0.03),
            roughness_wavelength: Some(1.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt-grass6",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.005),
            roughness: Some(0.03),
            roughness_wavelength: Some(1.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt-grass6-l1",
        MaterialDef {
            friction: Some(0.8),
            rolling_resistance: Some(0.005),
            roughness: Some(0.03),
            roughness_wavelength: Some(1.5),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt-sand3",
        MaterialDef {
            friction: Some(1.0),
            rolling_resistance: Some(0.01),
            roughness: Some(0.01),
            roughness_wavelength: Some(4.0),
            damage: None,
            rebound: None,
        },
    ),
    (
        "b-asphalt-sand3-l1",
        MaterialDef {
            friction: Some(1.0),
            rolling_resistance: Some(0.01),
            roughness: Some(0.01),
            roughness_wavelength: Some(4.0),
            damage: None,
            rebound: None,
        },
    ),
];
