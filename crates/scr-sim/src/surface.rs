//! The seam between the track and the car: what a tyre touches.

/// The ground under one contact point, as TORCS's `tTrackSurface` gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Coulomb friction coefficient µ of the surface (TORCS `friction`).
    pub friction: f64,
    /// Rolling resistance coefficient (TORCS `rollingResistance`).
    pub rolling_resistance: f64,
    /// Height of the ground at that point, metres.
    pub height: f64,
}

/// Anything the car can drive on: the track, or an endless flat test ground.
pub trait Ground {
    /// The surface at world position `(x, y)` in metres.
    fn surface_at(&self, x: f64, y: f64) -> Surface;
}

/// An endless flat plane of one surface: the ground of the fidelity tests
/// (launch, braking, coast-down and steady cornering need no track).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatGround(pub Surface);

impl Ground for FlatGround {
    fn surface_at(&self, _x: f64, _y: f64) -> Surface {
        self.0
    }
}
