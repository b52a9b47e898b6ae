//! World point → track-local position: a TORCS-style walk from a hint piece,
//! and a uniform grid index for the first lookup (no full scans per query).

use super::piece::{Piece, PieceKind, wrap_pi};

/// Where a car (or any point with a heading) is on the track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPosition {
    /// World x of the point, metres.
    pub x: f64,
    /// World y, metres.
    pub y: f64,
    /// Yaw of the body at the point, radians CCW from +x.
    pub yaw: f64,
    /// Index of the main-track piece the point projects onto (use as the next hint).
    pub piece: usize,
    /// Index of the file segment that piece belongs to.
    pub segment: usize,
    /// Distance along the centre line from the start line, in [0, length).
    pub dist_from_start: f64,
    /// Metres along the centre line from the piece start.
    pub to_start: f64,
    /// Signed distance from the right asphalt edge (positive towards the left).
    pub to_right: f64,
    /// Signed distance from the left asphalt edge (positive towards the right).
    pub to_left: f64,
    /// Signed distance from the centre line, positive left (TORCS `toMiddle`).
    pub to_middle: f64,
    /// SCR `trackPos`: `to_middle / (width/2)`, +1 at the left edge, −1 at the right.
    pub track_pos: f64,
    /// SCR `angle`: track direction minus yaw, in (−π, π]; negative when the car points left of the track.
    pub angle: f64,
    /// Track heading (tangent) at the projection, radians.
    pub track_heading: f64,
    /// `|track_pos| <= 1`: the point is on the asphalt.
    pub on_track: bool,
}

/// TORCS's `RtTrackGlobal2Local` walk (mode MAIN): move to the previous or
/// next piece until the projection falls inside, never reversing direction.
/// Returns `(piece, to_start_local, to_right)`.
// Inlined into each lookup: four per physics step, and the call's cost is a
// sizeable share of a one-piece walk.
#[inline(always)]
pub fn walk(pieces: &[Piece], hint: usize, x: f64, y: f64) -> (usize, f64, f64) {
    let n = pieces.len();
    let mut i = if hint < n { hint } else { hint % n };
    let mut dir = 0i8;
    // Only the settled piece needs `to_right` (a square root in turns).
    for _ in 0..=n {
        let p = &pieces[i];
        let ts = p.along(x, y);
        let e = p.extent();
        if ts < 0.0 && dir < 1 {
            i = if i == 0 { n - 1 } else { i - 1 };
            dir = -1;
        } else if ts > e && dir > -1 {
            i = if i + 1 == n { 0 } else { i + 1 };
            dir = 1;
        } else {
            return (i, ts, p.lateral(x, y));
        }
    }
    let (ts, tr) = pieces[i].local(x, y);
    (i, ts, tr)
}

/// Fill a [`TrackPosition`] from a settled local position `(piece, to_start, to_right)`
/// (as [`walk`] returns it) and the world pose `[x, y, yaw]`.
pub fn position(
    pieces: &[Piece],
    length: f64,
    (piece, ts, tr): (usize, f64, f64),
    [x, y, yaw]: [f64; 3],
) -> TrackPosition {
    let p = &pieces[piece];
    let w = p.width;
    let to_start = p.metres(ts);
    let d = dist_from_start(p, length, to_start);
    let to_middle = tr - w / 2.0;
    let track_pos = to_middle / (w / 2.0);
    let heading = p.tangent(ts);
    TrackPosition {
        x,
        y,
        yaw,
        piece,
        segment: p.segment,
        dist_from_start: d,
        to_start,
        to_right: tr,
        to_left: w - tr,
        to_middle,
        track_pos,
        angle: wrap_pi(heading - yaw),
        track_heading: heading,
        on_track: track_pos.abs() <= 1.0,
    }
}

/// Distance from the start line, in [0, `length`), of a point `to_start`
/// metres into piece `p`.
pub fn dist_from_start(p: &Piece, length: f64, to_start: f64) -> f64 {
    let d = p.lg_from_start + to_start;
    if d >= length {
        d - length
    } else if d < 0.0 {
        d + length
    } else {
        d
    }
}

/// A uniform grid over the track: each cell lists the pieces whose area
/// (asphalt, sides and a margin) overlaps it.
#[derive(Debug, Clone)]
pub struct PieceIndex {
    min: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
}

const CELL: f64 = 10.0;
const MARGIN: f64 = 10.0;

impl PieceIndex {
    /// Index all pieces.
    pub fn new(pieces: &[Piece]) -> PieceIndex {
        let boxes: Vec<[f64; 4]> = pieces.iter().map(piece_box).collect();
        let mut min = [f64::INFINITY; 2];
        let mut max = [f64::NEG_INFINITY; 2];
        for b in &boxes {
            min = [min[0].min(b[0]), min[1].min(b[1])];
            max = [max[0].max(b[2]), max[1].max(b[3])];
        }
        let nx = (((max[0] - min[0]) / CELL).ceil() as usize).max(1);
        let ny = (((max[1] - min[1]) / CELL).ceil() as usize).max(1);
        let mut cells = vec![Vec::new(); nx * ny];
        for (i, b) in boxes.iter().enumerate() {
            let (x0, y0) = cell_of(min, b[0], b[1], nx, ny);
            let (x1, y1) = cell_of(min, b[2], b[3], nx, ny);
            for cy in y0..=y1 {
                for cx in x0..=x1 {
                    cells[cy * nx + cx].push(i as u32);
                }
            }
        }
        PieceIndex {
            min,
            cell: CELL,
            nx,
            ny,
            cells,
        }
    }

    /// The best starting piece for a walk to `(x, y)`: the candidate the point
    /// projects into with the smallest |to_middle|, else the nearest by overshoot.
    pub fn guess(&self, pieces: &[Piece], x: f64, y: f64) -> usize {
        let cx = (x - self.min[0]) / self.cell;
        let cy = (y - self.min[1]) / self.cell;
        let inside_grid =
            cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.nx && (cy as usize) < self.ny;
        let all: Vec<u32>;
        let candidates: &[u32] =
            if inside_grid && !self.cells[cy as usize * self.nx + cx as usize].is_empty() {
                &self.cells[cy as usize * self.nx + cx as usize]
            } else {
                all = (0..pieces.len() as u32).collect();
                &all
            };
        let mut best = (f64::INFINITY, 0usize);
        for &i in candidates {
            let p = &pieces[i as usize];
            let (ts, tr) = p.local(x, y);
            let e = p.extent();
            let over = if ts < 0.0 {
                p.metres(-ts)
            } else if ts > e {
                p.metres(ts - e)
            } else {
                0.0
            };
            let score = over * 4.0 + (tr - p.width / 2.0).abs();
            if score < best.0 {
                best = (score, i as usize);
            }
        }
        best.1
    }
}

fn cell_of(min: [f64; 2], x: f64, y: f64, nx: usize, ny: usize) -> (usize, usize) {
    let cx = (((x - min[0]) / CELL).floor().max(0.0) as usize).min(nx - 1);
    let cy = (((y - min[1]) / CELL).floor().max(0.0) as usize).min(ny - 1);
    (cx, cy)
}

/// Bounding box `[xmin, ymin, xmax, ymax]` of a piece with its sides and a margin.
fn piece_box(p: &Piece) -> [f64; 4] {
    let right = p.sides[0]
        .barrier_offset(0.0)
        .max(p.sides[0].barrier_offset(1.0))
        + MARGIN;
    let left = p.sides[1]
        .barrier_offset(0.0)
        .max(p.sides[1].barrier_offset(1.0))
        + MARGIN;
    let samples = match p.kind {
        PieceKind::Straight => 1,
        _ => ((p.arc.to_degrees() / 5.0).ceil() as usize).max(1),
    };
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for k in 0..=samples {
        let ts = p.extent() * k as f64 / samples as f64;
        for tr in [-right, p.width + left] {
            let [x, y] = p.global(ts, tr);
            b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
        }
    }
    b
}
