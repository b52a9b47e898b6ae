//! One sub-segment ("piece") of the main track, as TORCS stores it, and its
//! local coordinates.
//!
//! Local coordinates follow TORCS: `to_start` is metres along a straight but
//! an *angle* from the piece start in a turn; `to_right` is the signed
//! distance from the right asphalt edge (positive towards the left).

use std::f64::consts::PI;

/// Shape of a piece.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PieceKind {
    /// Straight.
    Straight,
    /// Left (counter-clockwise) turn.
    Left,
    /// Right (clockwise) turn.
    Right,
}

/// Which side of the track.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// The right-hand side, seen in the driving direction.
    Right = 0,
    /// The left-hand side.
    Left = 1,
}

/// Where a piece lies relative to the start line (TORCS `raceInfo`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LapZone {
    /// Ends within the last 50 m of the lap.
    Last,
    /// Starts within the first 50 m of the lap.
    Start,
    /// Anywhere else.
    Normal,
}

/// Border, side and barrier of one side of one piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideGeom {
    /// Border (curb) width, metres (0: none).
    pub border_width: f64,
    /// Border surface index.
    pub border_surface: usize,
    /// Side width at the piece start, metres.
    pub side_start_width: f64,
    /// Side width at the piece end, metres.
    pub side_end_width: f64,
    /// Side surface index.
    pub side_surface: usize,
    /// Whether border and side continue the asphalt banking (`tangent`) or are level.
    pub banked: bool,
    /// Whether the border has TORCS's `curb` style (a raised strip whose
    /// height and roughness follow other rules; this model leaves both out).
    pub curb: bool,
    /// Barrier surface index.
    pub barrier_surface: usize,
    /// Unit normal of the barrier line, pointing into the track (world frame).
    pub barrier_normal: [f64; 2],
}

impl SideGeom {
    /// Distance from the asphalt edge to the barrier line at fraction `f` of the piece.
    pub fn barrier_offset(&self, f: f64) -> f64 {
        self.border_width
            + self.side_start_width
            + f * (self.side_end_width - self.side_start_width)
    }
}

/// One piece of the main track.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// Index of the segment (file entry) this piece belongs to.
    pub segment: usize,
    /// Shape.
    pub kind: PieceKind,
    /// Centre-line length, metres.
    pub length: f64,
    /// Distance of the piece start from the start line, metres.
    pub lg_from_start: f64,
    /// Centre-line radius (0 for straights).
    pub radius: f64,
    /// Radius of the right edge.
    pub radius_right: f64,
    /// Radius of the left edge.
    pub radius_left: f64,
    /// Heading change of a turn, radians (positive).
    pub arc: f64,
    /// Turn centre.
    pub center: [f64; 2],
    /// Start-right corner.
    pub start_right: [f64; 2],
    /// Heading at the start (TORCS `angle[ZS]`).
    pub heading: f64,
    /// Polar angle of the start corners seen from the centre (`angle[CS]`).
    pub center_angle: f64,
    /// Asphalt width.
    pub width: f64,
    /// Corner heights: start-left, start-right, end-left, end-right.
    pub z: [f64; 4],
    /// Asphalt surface index.
    pub surface: usize,
    /// Right and left sides.
    pub sides: [SideGeom; 2],
    /// Start/last-50-m flag for lap counting.
    pub zone: LapZone,
    /// `(cos, sin)` of `heading`, cached for straights.
    pub dir: [f64; 2],
    /// Turns: unit vectors from the centre to the start, middle and end of the piece.
    pub radial: [[f64; 2]; 3],
}

/// Wrap an angle to (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    // For |a| < 2π the remainder `a % 2π` is `a` itself, bit for bit (the
    // quotient truncates to 0 and fmod is exact, −0 included), so the call
    // is skipped there: the software fmod costs about 200 instructions on
    // the small angles the range finders and localisation wrap every tick.
    let mut a = if a.abs() < 2.0 * PI {
        a
    } else {
        a % (2.0 * PI)
    };
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// `atan2(s, c)` for `c > 0`: a short series when |s/c| is small (the usual
/// case inside a piece), the library call otherwise.
fn atan2_near_zero(s: f64, c: f64) -> f64 {
    if c > 0.0 && s.abs() < 0.1 * c {
        let x = s / c;
        let x2 = x * x;
        // atan x = x − x³/3 + x⁵/5 − …; error below 1e-14 for |x| < 0.1
        x * (1.0
            - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 * (1.0 / 7.0 - x2 * (1.0 / 9.0 - x2 / 11.0)))))
    } else {
        s.atan2(c)
    }
}

impl Piece {
    /// Recompute the cached direction vectors after the geometry changed.
    pub fn finish(&mut self) {
        self.dir = [self.heading.cos(), self.heading.sin()];
        let sign = match self.kind {
            PieceKind::Right => -1.0,
            _ => 1.0,
        };
        let at = |a: f64| [a.cos(), a.sin()];
        let c = self.center_angle;
        self.radial = [
            at(c),
            at(c + sign * 0.5 * self.arc),
            at(c + sign * self.arc),
        ];
    }

    /// Signed distance from the right asphalt edge of world point `(x, y)`.
    pub fn lateral(&self, x: f64, y: f64) -> f64 {
        match self.kind {
            PieceKind::Straight => {
                let dx = x - self.start_right[0];
                let dy = y - self.start_right[1];
                dy * self.dir[0] - dx * self.dir[1]
            }
            PieceKind::Left => self.radius_right - radius(x - self.center[0], y - self.center[1]),
            PieceKind::Right => radius(x - self.center[0], y - self.center[1]) - self.radius_right,
        }
    }

    /// TORCS local coordinates `(to_start, to_right)` of world point `(x, y)`.
    /// For turns, `to_start` is an angle in (−π + arc/2, π + arc/2].
    pub fn local(&self, x: f64, y: f64) -> (f64, f64) {
        match self.kind {
            PieceKind::Straight => {
                let dx = x - self.start_right[0];
                let dy = y - self.start_right[1];
                let [c, s] = self.dir;
                (dx * c + dy * s, dy * c - dx * s)
            }
            PieceKind::Left | PieceKind::Right => {
                let dx = x - self.center[0];
                let dy = y - self.center[1];
                let [mx, my] = self.radial[1];
                // polar angle of the point relative to the piece middle, in (−π, π]
                let rel = atan2_near_zero(mx * dy - my * dx, mx * dx + my * dy);
                let a2 = 0.5 * self.arc;
                let r = radius(dx, dy);
                if self.kind == PieceKind::Left {
                    (rel + a2, self.radius_right - r)
                } else {
                    (a2 - rel, r - self.radius_right)
                }
            }
        }
    }

    /// The `to_start` half of [`Piece::local`] alone (no square root): what
    /// a walk needs to decide whether a point falls inside the piece.
    pub fn along(&self, x: f64, y: f64) -> f64 {
        match self.kind {
            PieceKind::Straight => {
                let [c, s] = self.dir;
                (x - self.start_right[0]) * c + (y - self.start_right[1]) * s
            }
            PieceKind::Left | PieceKind::Right => {
                let dx = x - self.center[0];
                let dy = y - self.center[1];
                let [mx, my] = self.radial[1];
                let rel = atan2_near_zero(mx * dy - my * dx, mx * dx + my * dy);
                if self.kind == PieceKind::Left {
                    rel + 0.5 * self.arc
                } else {
                    0.5 * self.arc - rel
                }
            }
        }
    }

    /// Longitudinal extent of `to_start`: length for straights, arc for turns.
    pub fn extent(&self) -> f64 {
        match self.kind {
            PieceKind::Straight => self.length,
            _ => self.arc,
        }
    }

    /// Fraction of the piece covered at local `to_start`.
    pub fn fraction(&self, to_start: f64) -> f64 {
        let e = self.extent();
        if e > 0.0 { to_start / e } else { 0.0 }
    }

    /// Metres along the centre line from the piece start at local `to_start`.
    pub fn metres(&self, to_start: f64) -> f64 {
        match self.kind {
            PieceKind::Straight => to_start,
            _ => to_start * self.radius,
        }
    }

    /// World position of local `(to_start, to_right)`.
    pub fn global(&self, to_start: f64, to_right: f64) -> [f64; 2] {
        match self.kind {
            PieceKind::Straight => {
                let [c, s] = self.dir;
                [
                    self.start_right[0] + to_start * c - to_right * s,
                    self.start_right[1] + to_start * s + to_right * c,
                ]
            }
            PieceKind::Left => {
                let th = self.center_angle + to_start;
                let r = self.radius_right - to_right;
                [self.center[0] + r * th.cos(), self.center[1] + r * th.sin()]
            }
            PieceKind::Right => {
                let th = self.center_angle - to_start;
                let r = self.radius_right + to_right;
                [self.center[0] + r * th.cos(), self.center[1] + r * th.sin()]
            }
        }
    }

    /// Track heading (tangent direction) at local `to_start`.
    pub fn tangent(&self, to_start: f64) -> f64 {
        match self.kind {
            PieceKind::Straight => self.heading,
            PieceKind::Left => self.heading + to_start,
            PieceKind::Right => self.heading - to_start,
        }
    }

    /// Heading at the piece end.
    pub fn end_heading(&self) -> f64 {
        self.tangent(self.extent())
    }

    /// Road height at local `(to_start, to_right)`: linear along the right
    /// edge, banking linear along the piece; beyond the edges the border and
    /// side either continue the banking or stay level.
    pub fn height(&self, to_start: f64, to_right: f64) -> f64 {
        self.height_banked(&Banking::of(self), to_start, to_right)
    }

    /// [`Piece::height`] with the piece's banking computed beforehand.
    pub(crate) fn height_banked(&self, bank: &Banking, to_start: f64, to_right: f64) -> f64 {
        let f = self.fraction(to_start).clamp(0.0, 1.0);
        let [_, zsr, _, zer] = self.z;
        let w = self.width;
        let tan_bank = match bank.tan_constant {
            Some(t) => t,
            None => (bank.start + f * (bank.end - bank.start)).tan(),
        };
        let z_right = zsr + f * (zer - zsr);
        if to_right < 0.0 {
            let banked = self.sides[Side::Right as usize].banked;
            z_right + if banked { to_right * tan_bank } else { 0.0 }
        } else if to_right > w {
            let banked = self.sides[Side::Left as usize].banked;
            let z_left = z_right + w * tan_bank;
            z_left
                + if banked {
                    (to_right - w) * tan_bank
                } else {
                    0.0
                }
        } else {
            z_right + to_right * tan_bank
        }
    }
}

/// A piece's banking angles at its start and end, radians (positive: left
/// edge higher), precomputed for the ground lookups of every physics step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Banking {
    start: f64,
    end: f64,
    /// `tan` of the banking when it is the same all along the piece (most
    /// pieces): then `start + f·(end − start)` is `start` for every `f`, bit
    /// for bit. Left out for a −0 start, where `−0 + 0` would flip the sign.
    tan_constant: Option<f64>,
}

impl Banking {
    /// The banking of `p`.
    pub(crate) fn of(p: &Piece) -> Banking {
        let [zsl, zsr, zel, zer] = p.z;
        let start = (zsl - zsr).atan2(p.width);
        let end = (zel - zer).atan2(p.width);
        let constant = start == end && !(start == 0.0 && start.is_sign_negative());
        Banking {
            start,
            end,
            tan_constant: constant.then(|| start.tan()),
        }
    }
}

/// Distance from a turn's centre. `f64::hypot` guards against overflow that track-sized
/// coordinates (metres, below 10⁶) cannot reach, and costs a tenth of a tick on twisty
/// tracks; the plain square root differs from it only in the last bit.
#[inline]
fn radius(dx: f64, dy: f64) -> f64 {
    (dx * dx + dy * dy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::{PI, Piece, Side, atan2_near_zero, wrap_pi};
    use crate::track::Track;

    /// Points around every piece of the banked, curvy built-in tracks: on the
    /// asphalt, on the sides, and before, inside and after the piece.
    fn probes(p: &Piece) -> Vec<[f64; 2]> {
        let e = p.extent();
        let mut out = Vec::new();
        for f in [-0.3, 0.0, 0.01, 0.5, 0.99, 1.0, 1.3] {
            for tr in [-9.0, -0.5, 0.0, 0.3 * p.width, p.width, p.width + 4.0] {
                out.push(p.global(f * e, tr));
            }
        }
        out
    }

    fn tracks() -> Vec<Track> {
        ["alpine-1", "e-track-2", "forza"]
            .iter()
            .map(|n| Track::builtin(n).unwrap())
            .collect()
    }

    #[test]
    fn along_and_lateral_are_the_halves_of_local_bit_for_bit() {
        for t in tracks() {
            for p in t.pieces() {
                for [x, y] in probes(p) {
                    let (ts, tr) = p.local(x, y);
                    assert_eq!(p.along(x, y).to_bits(), ts.to_bits(), "{x} {y}");
                    assert_eq!(p.lateral(x, y).to_bits(), tr.to_bits(), "{x} {y}");
                }
            }
        }
    }

    /// The road height as it was computed before the banking was cached.
    fn height_uncached(p: &Piece, to_start: f64, to_right: f64) -> f64 {
        let f = p.fraction(to_start).clamp(0.0, 1.0);
        let [zsl, zsr, zel, zer] = p.z;
        let w = p.width;
        let bank_s = (zsl - zsr).atan2(w);
        let bank_e = (zel - zer).atan2(w);
        let tan_bank = (bank_s + f * (bank_e - bank_s)).tan();
        let z_right = zsr + f * (zer - zsr);
        if to_right < 0.0 {
            let banked = p.sides[Side::Right as usize].banked;
            z_right + if banked { to_right * tan_bank } else { 0.0 }
        } else if to_right > w {
            let banked = p.sides[Side::Left as usize].banked;
            z_right
                + w * tan_bank
                + if banked {
                    (to_right - w) * tan_bank
                } else {
                    0.0
                }
        } else {
            z_right + to_right * tan_bank
        }
    }

    #[test]
    fn cached_banking_gives_the_uncached_height_bit_for_bit() {
        let mut banked = 0;
        for t in tracks() {
            for p in t.pieces() {
                banked += usize::from(p.z[0] != p.z[1]);
                for [x, y] in probes(p) {
                    let (ts, tr) = p.local(x, y);
                    let want = height_uncached(p, ts, tr);
                    assert_eq!(p.height(ts, tr).to_bits(), want.to_bits(), "{ts} {tr}");
                }
            }
        }
        assert!(banked > 10, "the probes must cover banked pieces");
    }

    /// `wrap_pi` as it was written before its fmod shortcut.
    fn wrap_pi_full(a: f64) -> f64 {
        let mut a = a % (2.0 * PI);
        if a > PI {
            a -= 2.0 * PI;
        } else if a <= -PI {
            a += 2.0 * PI;
        }
        a
    }

    #[test]
    fn wrap_pi_shortcut_matches_the_full_remainder_bit_for_bit() {
        let tau = 2.0 * PI;
        let mut probes = vec![
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            f64::MIN_POSITIVE,
            PI,
            -PI,
            tau,
            -tau,
            3.0 * PI,
            1e6,
            -1e6,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
        ];
        for &c in &[PI, -PI, tau, -tau, 0.0] {
            let mut x = c;
            for _ in 0..64 {
                probes.extend([x, x.next_up(), x.next_down()]);
                x = x.next_up();
            }
        }
        for k in -200_000..200_000 {
            probes.push(k as f64 * 1.37e-4);
            probes.push(k as f64 * 3.1e-11);
        }
        for a in probes {
            assert_eq!(wrap_pi(a).to_bits(), wrap_pi_full(a).to_bits(), "{a:e}");
        }
        assert!(wrap_pi(f64::NAN).is_nan());
    }

    #[test]
    fn short_atan2_matches_the_library() {
        for k in -2000..=2000 {
            let a = k as f64 * 0.0016; // −3.2 … 3.2 rad: series and fall-back
            let (s, c) = a.sin_cos();
            let r = 3.7;
            let got = atan2_near_zero(r * s, r * c);
            assert!((got - (r * s).atan2(r * c)).abs() < 1e-13, "{a}: {got}");
        }
    }
}
