//! Track geometry with TORCS semantics.
//!
//! - [`import`]: TORCS track XML (loader versions 3 and 4) → [`TrackData`].
//! - [`data`]: our compact JSON track format; built-in tracks ship in it.
//! - [`build`]: segments → pieces (sub-segments), sides, barriers, elevation.
//! - [`locate`]: world point → distance from start, `trackPos`, `angle`.
//! - [`ray`]: the SCR range finders.
//! - [`grid`]: starting grid and lap-line crossing.
//! - [`builtin`]: e-track-2, e-track-5, alpine-1 and forza, compiled in.
//!
//! World frame: the construction frame of TORCS before its final shift —
//! the right edge of the first piece starts at (0, 0), heading +x.

pub mod build;
pub mod builtin;
pub mod data;
pub mod error;
pub mod grid;
pub mod import;
pub mod locate;
pub mod materials;
pub mod params;
pub mod piece;
pub mod ray;
pub mod units;

use std::path::Path;

pub use data::{Material, TrackData};
pub use error::TrackError;
pub use grid::{GridSpec, LapCrossing, Pose};
pub use locate::TrackPosition;
use piece::Banking;
pub use piece::{LapZone, Piece, PieceKind, Side};

use crate::surface::{Ground, Roughness, Surface};
use locate::PieceIndex;

/// SCR range-finder range (scr_server versions 2010–2013), metres.
pub const SENSOR_RANGE: f64 = 200.0;

/// A built track: pieces, surfaces, and a spatial index for lookups.
#[derive(Debug, Clone)]
pub struct Track {
    data: TrackData,
    pieces: Vec<Piece>,
    surface_names: Vec<String>,
    materials: Vec<Material>,
    length: f64,
    index: PieceIndex,
    /// Pieces of one segment with one shape merged (for fast ray casting).
    runs: Vec<Piece>,
    /// Run of each piece.
    run_of: Vec<usize>,
    /// Banking of each piece, for the ground lookups.
    banking: Vec<Banking>,
    /// Roughness of each surface, same order as `materials`.
    roughness: Vec<Roughness>,
}

/// What lies under a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Zone {
    /// The asphalt (main track).
    Asphalt,
    /// The border strip (curb) on a side.
    Border(Side),
    /// The side (run-off) area.
    Side(Side),
    /// Beyond the barrier line of a side (TORCS keeps the outermost surface).
    Beyond(Side),
}

/// Which line [`Track::outline`] traces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outline {
    /// The centre line.
    Centre,
    /// An asphalt edge.
    Edge(Side),
    /// A barrier line (outer edge of border + side).
    Barrier(Side),
}

/// The nearer barrier to a point, for wall collisions (TORCS `SimCarCollideXYScene`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarrierContact {
    /// Which barrier.
    pub side: Side,
    /// Signed distance to the barrier line, measured across the track:
    /// positive on the track side, negative = penetration depth.
    pub distance: f64,
    /// Unit normal of the barrier, pointing into the track.
    pub normal: [f64; 2],
    /// Barrier surface: friction, rebound and damage factors.
    pub material: Material,
}

impl Track {
    /// Build a track from our data format.
    pub fn from_data(data: TrackData) -> Result<Track, TrackError> {
        let built = build::build(&data)?;
        let index = PieceIndex::new(&built.pieces);
        let (runs, run_of) = ray::merge_runs(&built.pieces);
        let banking = built.pieces.iter().map(Banking::of).collect();
        let roughness = built
            .materials
            .iter()
            .map(|m| Roughness::from_file(m.roughness, m.roughness_wavelength))
            .collect();
        Ok(Track {
            data,
            pieces: built.pieces,
            surface_names: built.surface_names,
            materials: built.materials,
            length: built.length,
            index,
            runs,
            run_of,
            banking,
            roughness,
        })
    }

    /// Build a track from our JSON format; `file` names it in errors.
    pub fn from_json_str(json: &str, file: &str) -> Result<Track, TrackError> {
        Track::from_data(TrackData::from_json(json, file)?)
    }

    /// Import a TORCS track XML file; the track name is the file stem.
    pub fn from_torcs_xml(path: impl AsRef<Path>) -> Result<Track, TrackError> {
        Track::from_data(import_file(path.as_ref())?)
    }

    /// Import TORCS track XML text under the given track name.
    pub fn from_torcs_xml_str(xml: &str, name: &str) -> Result<Track, TrackError> {
        Track::from_data(import::import_torcs(xml, name, name)?)
    }

    /// A built-in track by name (see [`Track::builtin_names`]).
    pub fn builtin(name: &str) -> Result<Track, TrackError> {
        let json = builtin::json(name).ok_or_else(|| TrackError::UnknownBuiltin {
            name: name.to_string(),
            known: builtin::NAMES.join(", "),
        })?;
        Track::from_json_str(json, &format!("builtin:{name}"))
    }

    /// Names of the built-in tracks.
    pub fn builtin_names() -> &'static [&'static str] {
        builtin::NAMES
    }

    /// The source data (segment list, surfaces, attribution).
    pub fn data(&self) -> &TrackData {
        &self.data
    }

    /// Internal name, e.g. `e-track-2`.
    pub fn name(&self) -> &str {
        &self.data.name
    }

    /// Lap length (sum of piece lengths, as TORCS reports it), metres.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Asphalt width, metres.
    pub fn width(&self) -> f64 {
        self.data.main.width
    }

    /// All pieces, in driving order.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Name of file segment `i` (as in [`TrackPosition::segment`]).
    pub fn segment_name(&self, i: usize) -> &str {
        &self.data.segments[i].name
    }

    /// Surface material by index (as stored in pieces).
    pub fn material(&self, i: usize) -> Material {
        self.materials[i]
    }

    /// Surface name by index.
    pub fn surface_name(&self, i: usize) -> &str {
        &self.surface_names[i]
    }

    /// Locate a point with no prior knowledge (grid index, then TORCS walk).
    pub fn locate(&self, x: f64, y: f64, yaw: f64) -> TrackPosition {
        let hint = self.index.guess(&self.pieces, x, y);
        self.locate_from(hint, x, y, yaw)
    }

    /// Locate a point starting from a nearby piece, e.g. the last
    /// [`TrackPosition::piece`] of the same car: O(1) per call while moving.
    pub fn locate_from(&self, hint: usize, x: f64, y: f64, yaw: f64) -> TrackPosition {
        let local = locate::walk(&self.pieces, hint, x, y);
        locate::position(&self.pieces, self.length, local, [x, y, yaw])
    }

    /// [`TrackPosition::dist_from_start`] of `locate_from(hint, x, y, _)`,
    /// without the rest of the position.
    pub(crate) fn dist_from_start_from(&self, hint: usize, x: f64, y: f64) -> f64 {
        let (piece, ts, _) = locate::walk(&self.pieces, hint, x, y);
        let p = &self.pieces[piece];
        locate::dist_from_start(p, self.length, p.metres(ts))
    }

    /// World pose at `dist` metres from the start line and `lateral` metres
    /// left of the centre line, heading along the track.
    pub fn pose_at(&self, dist: f64, lateral: f64) -> Pose {
        let d = dist.rem_euclid(self.length);
        let i = self
            .pieces
            .partition_point(|p| p.lg_from_start <= d)
            .saturating_sub(1);
        self.pose_in_piece(
            i,
            d - self.pieces[i].lg_from_start,
            lateral + self.width() / 2.0,
        )
    }

    fn pose_in_piece(&self, i: usize, metres: f64, to_right: f64) -> Pose {
        let p = &self.pieces[i];
        let ts = match p.kind {
            PieceKind::Straight => metres,
            _ => metres / p.radius,
        };
        let [x, y] = p.global(ts, to_right);
        Pose {
            x,
            y,
            yaw: p.tangent(ts).rem_euclid(std::f64::consts::TAU),
        }
    }

    /// The start/finish line: its right and left asphalt-edge end points
    /// (distance 0 is the start of the first segment in the file).
    pub fn start_line(&self) -> [[f64; 2]; 2] {
        let p = &self.pieces[0];
        [p.global(0.0, 0.0), p.global(0.0, p.width)]
    }

    /// A line along the track at a lateral position, one point per piece
    /// start plus the lap end: `Edge(Right)` etc. For plots and checks.
    pub fn outline(&self, line: Outline) -> Vec<[f64; 2]> {
        let at = |p: &Piece, f: f64| {
            let ts = f * p.extent();
            let tr = match line {
                Outline::Centre => p.width / 2.0,
                Outline::Edge(Side::Right) => 0.0,
                Outline::Edge(Side::Left) => p.width,
                Outline::Barrier(Side::Right) => -p.sides[0].barrier_offset(f),
                Outline::Barrier(Side::Left) => p.width + p.sides[1].barrier_offset(f),
            };
            p.global(ts, tr)
        };
        let mut pts: Vec<[f64; 2]> = self.pieces.iter().map(|p| at(p, 0.0)).collect();
        if let Some(last) = self.pieces.last() {
            pts.push(at(last, 1.0));
        }
        pts
    }

    /// The grid layout of this track with TORCS's stock race-file values.
    pub fn grid_spec(&self) -> GridSpec {
        GridSpec::RACE_DEFAULT.with_track(&self.data.grid)
    }

    /// Starting pose of grid position `i` (0 = pole) with [`Track::grid_spec`].
    /// On e-track-2 the pole is 25 m before the line at trackPos +1/3.
    pub fn grid_pose(&self, i: usize) -> Pose {
        self.grid_pose_with(&self.grid_spec(), i)
    }

    /// Starting pose of grid position `i` for an explicit grid layout.
    pub fn grid_pose_with(&self, spec: &GridSpec, i: usize) -> Pose {
        let rows = spec.rows.max(1) as usize;
        let w = self.width();
        let pole = spec
            .pole_side
            .unwrap_or_else(|| grid::first_turn_side(self.pieces.iter().map(|p| p.kind)));
        let (a, b) = match pole {
            Side::Left => (w, -w),
            Side::Right => (0.0, w),
        };
        let start = self.length
            - (spec.distance_to_start
                + (i / rows) as f64 * spec.distance_between_columns
                + (i % rows) as f64 * spec.offset_within_column);
        let start = start.rem_euclid(self.length);
        let to_right = a + b * ((i % rows) + 1) as f64 / (rows + 1) as f64;
        let k = self
            .pieces
            .partition_point(|p| p.lg_from_start <= start)
            .saturating_sub(1);
        self.pose_in_piece(k, start - self.pieces[k].lg_from_start, to_right)
    }

    /// Lap zone of a piece (for [`Track::lap_crossing`]).
    pub fn lap_zone(&self, piece: usize) -> LapZone {
        self.pieces[piece].zone
    }

    /// Whether moving the CG from piece `prev` to piece `now` crosses the start line.
    pub fn lap_crossing(&self, prev: usize, now: usize) -> LapCrossing {
        grid::crossing(self.pieces[prev].zone, self.pieces[now].zone)
    }

    /// SCR range finder from a located pose: distance to the asphalt edge
    /// along `angle_deg` (negative = left of the car's heading, as scr_server),
    /// capped at 200 m; −1 when the car is off the asphalt (|trackPos| > 1).
    pub fn range_finder_at(&self, pos: &TrackPosition, angle_deg: f64) -> f64 {
        self.range_finder_max(pos, angle_deg, SENSOR_RANGE)
    }

    /// [`Track::range_finder_at`] with another range (100 m for `-ver 2009`).
    pub fn range_finder_max(&self, pos: &TrackPosition, angle_deg: f64, max: f64) -> f64 {
        if !pos.on_track {
            return -1.0;
        }
        let heading = pos.yaw - angle_deg.to_radians();
        ray::cast(
            &self.runs,
            self.run_of[pos.piece],
            [pos.x, pos.y],
            heading,
            max,
        )
    }

    /// SCR range finder for a world pose (locates it first).
    pub fn range_finder(&self, x: f64, y: f64, yaw: f64, angle_deg: f64) -> f64 {
        self.range_finder_at(&self.locate(x, y, yaw), angle_deg)
    }

    /// All track sensors at once: `out[k]` is the reading at `angles_deg[k]`.
    pub fn range_finders(&self, pos: &TrackPosition, angles_deg: &[f64], out: &mut [f64]) {
        for (o, &a) in out.iter_mut().zip(angles_deg) {
            *o = self.range_finder_at(pos, a);
        }
    }

    /// SCR focus sensor: five rays at `focus_deg − 2 … + 2`; all −1 when the
    /// request is outside [−90, 90] or the car is off track. (The once-per-second
    /// gating belongs to the server.)
    pub fn focus(&self, pos: &TrackPosition, focus_deg: f64) -> [f64; 5] {
        if !(-90.0..=90.0).contains(&focus_deg) {
            return [-1.0; 5];
        }
        std::array::from_fn(|k| self.range_finder_at(pos, focus_deg + k as f64 - 2.0))
    }

    /// What lies under a located point, and its surface index.
    pub fn zone_at(&self, pos: &TrackPosition) -> (Zone, usize) {
        zone_in(
            &self.pieces[pos.piece],
            pos.to_start,
            pos.to_right,
            pos.to_left,
        )
    }

    /// Road height at a located point (elevation, banking; curbs and
    /// roughness left out: see [`Track::roughness_at`]).
    pub fn height_at(&self, pos: &TrackPosition) -> f64 {
        self.height_in(pos.piece, pos.to_start, pos.to_right)
    }

    /// The surface roughness's share of the road height at a located point,
    /// metres: what `RtTrackHeightL` adds to [`Track::height_at`] there.
    pub fn roughness_at(&self, pos: &TrackPosition) -> f64 {
        let p = &self.pieces[pos.piece];
        let ts = match p.kind {
            PieceKind::Straight => pos.to_start,
            _ => pos.to_start / p.radius,
        };
        let (zone, s) = self.zone_at(pos);
        let rough = &self.roughness[s];
        if rough.is_smooth() {
            return 0.0;
        }
        self.roughness_in(p, rough, zone, ts, pos.to_start, pos.to_right)
    }

    /// TORCS's roughness term at a point of piece `p` in `zone`, whose
    /// surface has the roughness `rough` (not smooth): `tr` and `lg` are
    /// taken in the TORCS segment the point lies on (the main piece, or its
    /// border or side), as `RtTrackHeightL` takes them. `ts` is the local
    /// `to_start` (an angle in turns), `to_start` the same in metres along
    /// the centre line.
    fn roughness_in(
        &self,
        p: &Piece,
        rough: &Roughness,
        zone: Zone,
        ts: f64,
        to_start: f64,
        to_right: f64,
    ) -> f64 {
        let side = match zone {
            Zone::Asphalt => return rough.height(to_right, to_start),
            Zone::Border(side) | Zone::Side(side) | Zone::Beyond(side) => side,
        };
        let g = &p.sides[side as usize];
        // Which TORCS segment the point is in, by `zone_in`'s rules.
        let f = (to_start / p.length.max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
        let bw = g.border_width;
        let side_w = g.barrier_offset(f) - bw;
        let beyond = matches!(zone, Zone::Beyond(_));
        if beyond && side_w <= 0.0 && bw <= 0.0 {
            return rough.height(to_right, to_start);
        }
        let on_border = matches!(zone, Zone::Border(_)) || (beyond && side_w <= 0.0);
        if on_border && g.curb {
            return 0.0;
        }
        // Distance from the segment's right edge: the outer edge on the
        // right-hand side, the asphalt (or border) edge on the left.
        let tr = match (side, on_border) {
            (Side::Right, true) => to_right + bw,
            (Side::Right, false) => to_right + bw + side_w,
            (Side::Left, true) => to_right - p.width,
            (Side::Left, false) => to_right - p.width - bw,
        };
        let lg = match p.kind {
            PieceKind::Straight => ts,
            kind => {
                // The segment's own centre radius at its start width, as
                // `AddSides` sets it: outward of the asphalt edge on the
                // turn's outside, inward on its inside.
                let outside = (kind == PieceKind::Left) == (side == Side::Right);
                let (edge, sign) = match side {
                    Side::Right => (p.radius_right, if outside { 1.0 } else { -1.0 }),
                    Side::Left => (p.radius_left, if outside { 1.0 } else { -1.0 }),
                };
                let offset = if on_border {
                    bw / 2.0
                } else {
                    bw + g.side_start_width / 2.0
                };
                ts * (edge + sign * offset)
            }
        };
        rough.height(tr, lg)
    }

    /// [`Track::height_at`] from piece, metres from its start and `to_right`.
    #[inline]
    fn height_in(&self, piece: usize, to_start: f64, to_right: f64) -> f64 {
        let p = &self.pieces[piece];
        let ts = match p.kind {
            PieceKind::Straight => to_start,
            _ => to_start / p.radius,
        };
        p.height_banked(&self.banking[piece], ts, to_right)
    }

    /// Ground under `(x, y)` starting the search at `hint`; returns the piece for the next call.
    // Inlined into the ground's `surface_at` (four calls per physics step).
    #[inline(always)]
    pub fn surface_from(&self, hint: usize, x: f64, y: f64) -> (Surface, usize) {
        // The same walk and arithmetic as `locate_from`, `zone_at` and
        // `height_at`, without the fields the ground does not need.
        let (piece, ts, to_right) = locate::walk(&self.pieces, hint, x, y);
        let p = &self.pieces[piece];
        let to_start = p.metres(ts);
        let (zone, s) = zone_in(p, to_start, to_right, p.width - to_right);
        let m = self.materials[s];
        let height = self.height_in(piece, to_start, to_right);
        // Most of a lap is on smooth surfaces: test that here and leave the
        // segment arithmetic of a rough one out of line.
        let rough = &self.roughness[s];
        let (height, roughness) = if rough.is_smooth() {
            (height, 0.0)
        } else {
            // On the asphalt the segment is the piece itself.
            let r = if zone == Zone::Asphalt {
                rough.height(to_right, to_start)
            } else {
                self.roughness_in(p, rough, zone, ts, to_start, to_right)
            };
            // `+ 0.0` would turn a −0 height into +0: keep the heights
            // where the roughness term vanishes bit for bit.
            (if r == 0.0 { height } else { height + r }, r)
        };
        (
            Surface {
                friction: m.friction,
                rolling_resistance: m.rolling_resistance,
                height,
                roughness,
            },
            piece,
        )
    }

    /// The nearer barrier to a located point (TORCS TRACK-mode localisation).
    pub fn nearest_barrier(&self, pos: &TrackPosition) -> BarrierContact {
        self.barrier_in(pos.piece, pos.to_start, pos.to_right, pos.to_left)
    }

    /// [`Track::nearest_barrier`] for a world point, searching from `hint`.
    pub fn nearest_barrier_from(&self, hint: usize, x: f64, y: f64) -> BarrierContact {
        let (piece, ts, to_right) = locate::walk(&self.pieces, hint, x, y);
        let p = &self.pieces[piece];
        self.barrier_in(piece, p.metres(ts), to_right, p.width - to_right)
    }

    /// [`Track::nearest_barrier`] from piece, metres from its start and the
    /// distances to its edges.
    fn barrier_in(
        &self,
        piece: usize,
        to_start: f64,
        to_right: f64,
        to_left: f64,
    ) -> BarrierContact {
        let p = &self.pieces[piece];
        let f = (to_start / p.length.max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
        let right = to_right + p.sides[0].barrier_offset(f);
        let left = to_left + p.sides[1].barrier_offset(f);
        let (side, distance) = if right <= left {
            (Side::Right, right)
        } else {
            (Side::Left, left)
        };
        let g = &p.sides[side as usize];
        BarrierContact {
            side,
            distance,
            normal: g.barrier_normal,
            material: self.materials[g.barrier_surface],
        }
    }
}

/// What lies under a point of piece `p` at `to_start` metres from its start
/// and `to_right`/`to_left` from its edges, and its surface index.
fn zone_in(p: &Piece, to_start: f64, to_right: f64, to_left: f64) -> (Zone, usize) {
    let f = to_start / p.length.max(f64::MIN_POSITIVE);
    let (side, beyond) = if to_right < 0.0 {
        (Side::Right, -to_right)
    } else if to_left < 0.0 {
        (Side::Left, -to_left)
    } else {
        return (Zone::Asphalt, p.surface);
    };
    let g = &p.sides[side as usize];
    let side_w = g.barrier_offset(f.clamp(0.0, 1.0)) - g.border_width;
    if beyond <= g.border_width && g.border_width > 0.0 {
        (Zone::Border(side), g.border_surface)
    } else if beyond <= g.border_width + side_w && side_w > 0.0 {
        (Zone::Side(side), g.side_surface)
    } else if side_w > 0.0 {
        (Zone::Beyond(side), g.side_surface)
    } else if g.border_width > 0.0 {
        (Zone::Beyond(side), g.border_surface)
    } else {
        (Zone::Beyond(side), p.surface)
    }
}

impl Ground for Track {
    fn surface_at(&self, x: f64, y: f64) -> Surface {
        let hint = self.index.guess(&self.pieces, x, y);
        self.surface_from(hint, x, y).0
    }
}

/// Read and import a TORCS XML file (UTF-8, or Latin-1 as some older files are).
pub fn import_file(path: &Path) -> Result<TrackData, TrackError> {
    let bytes = std::fs::read(path).map_err(|source| TrackError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => e.into_bytes().iter().map(|&b| b as char).collect(),
    };
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    import::import_torcs(&text, &name, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::Track;

    /// The ground and barrier shortcuts against the full localisation they
    /// replace, along a wavy line across the track and its sides.
    #[test]
    fn shortcuts_match_the_full_localisation_bit_for_bit() {
        for name in ["alpine-1", "e-track-5"] {
            let t = Track::builtin(name).unwrap();
            let mut hint = 0;
            for k in 0..4000 {
                let d = k as f64 * t.length() / 4000.0;
                let lateral = 0.8 * t.width() * (k as f64 * 0.05).sin();
                let pose = t.pose_at(d, lateral);
                let (x, y) = (pose.x, pose.y);
                let pos = t.locate_from(hint, x, y, 0.0);
                let (surface, piece) = t.surface_from(hint, x, y);
                assert_eq!(piece, pos.piece);
                let (_, s) = t.zone_at(&pos);
                assert_eq!(surface.friction, t.material(s).friction);
                let rough = t.roughness_at(&pos);
                // (to_start in metres back to an angle: the last bit may differ)
                assert!((surface.roughness - rough).abs() < 1e-12);
                let smooth = surface.height - rough;
                assert!((smooth - t.height_at(&pos)).abs() < 1e-12);
                if rough == 0.0 {
                    assert_eq!(surface.height.to_bits(), t.height_at(&pos).to_bits());
                }
                let barrier = t.nearest_barrier_from(hint, x, y);
                assert_eq!(barrier, t.nearest_barrier(&pos));
                let dist = t.dist_from_start_from(hint, x, y);
                assert_eq!(dist.to_bits(), pos.dist_from_start.to_bits());
                hint = piece;
            }
        }
    }
}
