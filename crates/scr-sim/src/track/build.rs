//! [`TrackData`] → pieces: TORCS's inheritance rules, sub-segment split and
//! planar construction (`track4.cpp` : CreateSegRing / AddSides semantics).
//!
//! - A turn of nominal length `arc·(r + re)/2` gets `N = floor(L/step) + 1`
//!   pieces (or `profil steps`); spirals step the radius linearly from `r` to
//!   `re` inclusive and share one piece length `ℓ = arc / Σ 1/r_i`.
//! - Construction starts with the right edge at (0, 0), heading 0 (+x).
//! - Sides, borders and barriers inherit from the previous segment; the
//!   Main Track values are only the initial state.
//! - Elevation: sticky `grade`, sticky spline tangents, banking from `z`
//!   left/right or `banking start/end`, Hermite profile per piece.

use std::collections::HashMap;

use super::data::{Material, SegmentData, SegmentKind, SideData, TrackData};
use super::error::TrackError;
use super::piece::{LapZone, Piece, PieceKind, Side, SideGeom};

/// Output of [`build`].
#[derive(Debug)]
pub struct Built {
    /// Pieces in driving order.
    pub pieces: Vec<Piece>,
    /// Surface names, indexed by the pieces' surface indices.
    pub surface_names: Vec<String>,
    /// Surfaces, same order.
    pub materials: Vec<Material>,
    /// Track length (sum of piece lengths), metres.
    pub length: f64,
}

/// Running side/border/barrier state for one side.
#[derive(Debug, Clone)]
struct SideState {
    end_width: f64,
    start_width: f64,
    surface: String,
    banked: bool,
    border_width: f64,
    border_height: f64,
    border_style: String,
    border_surface: String,
    barrier_style: String,
    barrier_width: f64,
    barrier_height: f64,
    barrier_surface: String,
}

impl SideState {
    fn initial(d: &SideData, version: u32) -> SideState {
        let barrier_style = d.barrier_style.clone().unwrap_or_else(|| "fence".into());
        let barrier_width = if barrier_style == "fence" {
            0.0
        } else {
            d.barrier_width.unwrap_or(0.5)
        };
        SideState {
            end_width: d.side_width.unwrap_or(0.0),
            start_width: 0.0,
            surface: d.side_surface.clone().unwrap_or_else(|| "grass".into()),
            banked: d.side_banking.as_deref() == Some("tangent"),
            border_width: d.border_width.unwrap_or(0.0),
            border_height: d.border_height.unwrap_or(0.0),
            border_style: d.border_style.clone().unwrap_or_else(|| "plan".into()),
            border_surface: d.border_surface.clone().unwrap_or_else(|| "grass".into()),
            barrier_style,
            barrier_width,
            barrier_height: d
                .barrier_height
                .unwrap_or(if version >= 4 { 0.6 } else { 1.0 }),
            barrier_surface: d
                .barrier_surface
                .clone()
                .unwrap_or_else(|| "barrier".into()),
        }
    }

    /// Apply a segment's overrides (TORCS reads them at the segment's first piece).
    fn update(&mut self, d: &SideData, version: u32) {
        let sw = d.side_start_width.unwrap_or(self.end_width);
        let w = d.side_width.unwrap_or(sw);
        let ew = d.side_end_width.unwrap_or(w);
        self.start_width = sw;
        self.end_width = ew;
        if let Some(s) = &d.side_surface {
            self.surface = s.clone();
        }
        if let Some(w) = d.border_width {
            self.border_width = w;
        }
        // v3 resets the border height to 0 unless the segment sets it.
        self.border_height = d.border_height.unwrap_or(if version >= 4 {
            self.border_height
        } else {
            0.0
        });
        if let Some(s) = &d.border_style {
            self.border_style = s.clone();
        }
        if let Some(s) = &d.border_surface {
            self.border_surface = s.clone();
        }
        if version >= 4 {
            if let Some(s) = &d.barrier_surface {
                self.barrier_surface = s.clone();
            }
            if let Some(h) = d.barrier_height {
                self.barrier_height = h;
            }
            if let Some(s) = &d.barrier_style {
                self.barrier_style = s.clone();
            }
            self.barrier_width = if self.barrier_style == "fence" {
                0.0
            } else {
                d.barrier_width.unwrap_or(self.barrier_width)
            };
        }
    }
}

/// `x > 0` and not NaN.
fn positive(x: f64) -> bool {
    x > 0.0
}

/// Hermite cubic of TORCS's `TrackSpline`.
fn spline(p0: f64, p1: f64, t0: f64, t1: f64, t: f64) -> f64 {
    let t2 = t * t;
    let t3 = t2 * t;
    (2.0 * t3 - 3.0 * t2 + 1.0) * p0
        + (-2.0 * t3 + 3.0 * t2) * p1
        + (t3 - 2.0 * t2 + t) * t0
        + (t3 - t2) * t1
}

/// The surfaces the pieces use, in order of first use.
struct SurfaceTable<'a> {
    data: &'a TrackData,
    names: Vec<String>,
    materials: Vec<Material>,
    index: HashMap<String, usize>,
}

impl SurfaceTable<'_> {
    /// The index of surface `name`, adding it on first use.
    fn id(&mut self, name: &str) -> Result<usize, TrackError> {
        if let Some(&i) = self.index.get(name) {
            return Ok(i);
        }
        let m = self
            .data
            .surfaces
            .get(name)
            .ok_or_else(|| TrackError::UnknownSurface {
                track: self.data.name.clone(),
                surface: name.to_string(),
            })?;
        self.names.push(name.to_string());
        self.materials.push(*m);
        self.index
            .insert(name.to_string(), self.materials.len() - 1);
        Ok(self.materials.len() - 1)
    }
}

/// A segment's shape: kind, nominal length, start and end radius, arc.
struct Shape {
    kind: PieceKind,
    length: f64,
    radius: f64,
    radius_end: f64,
    arc: f64,
}

/// Elevation carried from segment to segment: end heights, end tangents
/// and the sticky grade.
#[derive(Default)]
struct Elevation {
    zel: f64,
    zer: f64,
    etgtl: f64,
    etgtr: f64,
    grade: Option<f64>,
}

/// One segment's profile: its piece count and its edges' Hermite ends.
struct Profile {
    steps: usize,
    /// Start heights left and right.
    zs: [f64; 2],
    /// End heights left and right.
    ze: [f64; 2],
    /// Hermite tangents (start, end) of the left and the right edge.
    tangents: [(f64, f64); 2],
}

/// The running corners and heading where the next piece starts.
struct Pen {
    right: [f64; 2],
    left: [f64; 2],
    heading: f64,
}

/// Build the pieces of a track.
pub fn build(data: &TrackData) -> Result<Built, TrackError> {
    if data.segments.is_empty() {
        return Err(TrackError::Empty(data.name.clone()));
    }
    let version = data.torcs_version;
    let w = data.main.width;
    if !w.is_finite() || w <= 0.0 {
        return Err(TrackError::BadSegment {
            track: data.name.clone(),
            segment: "Main Track".into(),
            message: format!("width must be positive, found {w}"),
        });
    }
    let global_step = data.main.profil_steps_length.unwrap_or(0.0);
    let mut surfaces = SurfaceTable {
        data,
        names: Vec::new(),
        materials: Vec::new(),
        index: HashMap::new(),
    };
    let mut sides = [
        SideState::initial(&data.main.right, version),
        SideState::initial(&data.main.left, version),
    ];
    let mut material = data.main.surface.clone();
    let mut pen = Pen {
        right: [0.0, 0.0],
        left: [0.0, w],
        heading: 0.0,
    };
    let mut elevation = Elevation::default();
    let mut total = 0.0f64;
    let mut pieces: Vec<Piece> = Vec::new();

    for (si, seg) in data.segments.iter().enumerate() {
        let bad = |message: String| TrackError::BadSegment {
            track: data.name.clone(),
            segment: seg.name.clone(),
            message,
        };
        if let Some(s) = &seg.surface {
            material = s.clone();
        }
        let surface = surfaces.id(&material)?;
        let shape = shape(seg).map_err(bad)?;
        let profile = profile(seg, &shape, w, global_step, &mut elevation);
        let (cur_length, cur_arc, dradius) = piece_steps(&shape, profile.steps);
        for (side, state) in sides.iter_mut().enumerate() {
            let d = if side == 0 { &seg.right } else { &seg.left };
            state.update(d, version);
        }
        let mut radius = shape.radius;
        let mut cur_arc = cur_arc;
        let n = profile.steps as f64;
        let [zsl, zsr] = profile.zs;
        let [zel, zer] = profile.ze;
        let [(t1l, t2l), (t1r, t2r)] = profile.tangents;
        let mut cur_zel = zsl;
        let mut cur_zer = zsr;
        for step in 0..profile.steps {
            let t = (step + 1) as f64 / n;
            let cur_zsl = cur_zel;
            let cur_zsr = cur_zer;
            cur_zel = spline(zsl, zel, t1l, t2l, t);
            cur_zer = spline(zsr, zer, t1r, t2r, t);
            if dradius != 0.0 {
                cur_arc = cur_length / radius;
            }
            let mut piece = Piece {
                segment: si,
                kind: shape.kind,
                length: cur_length,
                lg_from_start: total,
                radius: 0.0,
                radius_right: 0.0,
                radius_left: 0.0,
                arc: 0.0,
                center: [0.0, 0.0],
                start_right: pen.right,
                heading: pen.heading,
                center_angle: 0.0,
                width: w,
                z: [cur_zsl, cur_zsr, cur_zel, cur_zer],
                surface,
                sides: [SIDE_ZERO; 2],
                zone: LapZone::Normal,
                dir: [pen.heading.cos(), pen.heading.sin()],
                radial: [[0.0; 2]; 3],
            };
            lay_piece(&mut piece, &mut pen, radius, cur_arc);
            piece.finish();
            for (side, state) in sides.iter().enumerate() {
                piece.sides[side] = side_geom(state, step, n, &mut surfaces)?;
            }
            for side in [Side::Right, Side::Left] {
                piece.sides[side as usize].barrier_normal = barrier_normal(&piece, side);
            }
            total += piece.length;
            pieces.push(piece);
            if shape.kind != PieceKind::Straight {
                radius += dradius;
            }
        }
    }
    mark_lap_zones(&mut pieces, total);
    Ok(Built {
        pieces,
        surface_names: surfaces.names,
        materials: surfaces.materials,
        length: total,
    })
}

/// A segment's kind, nominal length (`arc·(r + re)/2` for turns), radii and arc.
fn shape(seg: &SegmentData) -> Result<Shape, String> {
    let shape = match seg.kind {
        SegmentKind::Str => Shape {
            kind: PieceKind::Straight,
            length: seg.lg.unwrap_or(0.0),
            radius: 0.0,
            radius_end: 0.0,
            arc: 0.0,
        },
        SegmentKind::Lft | SegmentKind::Rgt => {
            let r = seg.radius.unwrap_or(0.0);
            let re = seg.end_radius.unwrap_or(r);
            let arc = seg.arc_deg.unwrap_or(0.0).to_radians();
            if !positive(r) || !positive(re) {
                return Err(format!(
                    "turn radius must be positive (radius {r}, end radius {re})"
                ));
            }
            if !positive(arc) {
                return Err(format!("turn arc must be positive, found {arc} rad"));
            }
            let kind = if seg.kind == SegmentKind::Lft {
                PieceKind::Left
            } else {
                PieceKind::Right
            };
            Shape {
                kind,
                length: (r + re) / 2.0 * arc,
                radius: r,
                radius_end: re,
                arc,
            }
        }
    };
    if !shape.length.is_finite() || shape.length <= 0.0 {
        return Err(format!("length must be positive, found {}", shape.length));
    }
    Ok(shape)
}

/// Elevation and banking of the segment ends, then its profile: the number
/// of pieces and the edges' end tangents. Updates the carried elevation.
fn profile(
    seg: &SegmentData,
    shape: &Shape,
    w: f64,
    global_step: f64,
    carried: &mut Elevation,
) -> Profile {
    let wi2 = w / 2.0;
    let length = shape.length;
    let mut zsl = carried.zel;
    let mut zsr = carried.zer;
    zsl = seg.z_start_left.unwrap_or(zsl);
    zsr = seg.z_start_right.unwrap_or(zsr);
    let mut zel = seg.z_end_left.unwrap_or(carried.zel);
    let mut zer = seg.z_end_right.unwrap_or(carried.zer);
    carried.grade = seg.grade.or(carried.grade);
    let zs = match seg.z_start {
        Some(z) => {
            zsl = z;
            zsr = z;
            z
        }
        None => (zsl + zsr) / 2.0,
    };
    let ze = if let Some(z) = seg.z_end {
        zel = z;
        zer = z;
        z
    } else if let Some(g) = carried.grade {
        zs + length * g
    } else {
        (zel + zer) / 2.0
    };
    let bank_s = seg
        .banking_start_deg
        .map_or((zsl - zsr).atan2(w), f64::to_radians);
    let bank_e = seg
        .banking_end_deg
        .map_or((zel - zer).atan2(w), f64::to_radians);
    zsl = zs + bank_s.tan() * wi2;
    zsr = zs - bank_s.tan() * wi2;
    zel = ze + bank_e.tan() * wi2;
    zer = ze - bank_e.tan() * wi2;
    carried.zel = zel;
    carried.zer = zer;

    let mut stgtl = carried.etgtl;
    let mut stgtr = carried.etgtr;
    let mut etgtl = carried.etgtl;
    let mut etgtr = carried.etgtr;
    let steps: usize;
    if seg.profil.as_deref().unwrap_or("spline") == "spline" {
        let mut n = seg.profil_steps.unwrap_or(1.0) as i64;
        if n == 1 {
            let step = seg.profil_steps_length.unwrap_or(global_step);
            n = if step > 0.0 {
                (length / step) as i64 + 1
            } else {
                1
            };
        }
        steps = n.clamp(1, 100_000) as usize;
        stgtl = seg.profil_start_tangent_left.unwrap_or(stgtl);
        etgtl = seg.profil_end_tangent_left.unwrap_or(etgtl);
        stgtr = seg.profil_start_tangent_right.unwrap_or(stgtr);
        etgtr = seg.profil_end_tangent_right.unwrap_or(etgtr);
        if let Some(t) = seg.profil_start_tangent {
            stgtl = t;
            stgtr = t;
        }
        if let Some(t) = seg.profil_end_tangent {
            etgtl = t;
            etgtr = t;
        }
    } else {
        steps = 1;
        stgtl = (zel - zsl) / length;
        etgtl = stgtl;
        stgtr = (zer - zsr) / length;
        etgtr = stgtr;
    }
    carried.etgtl = etgtl;
    carried.etgtr = etgtr;
    Profile {
        steps,
        zs: [zsl, zsr],
        ze: [zel, zer],
        tangents: [
            (stgtl * length, etgtl * length),
            (stgtr * length, etgtr * length),
        ],
    }
}

/// Piece length, arc and radius step (harmonic-mean rule for spirals).
fn piece_steps(shape: &Shape, steps: usize) -> (f64, f64, f64) {
    let n = steps as f64;
    let cur_arc = shape.arc / n;
    let mut cur_length = shape.length / n;
    let mut dradius = (shape.radius_end - shape.radius) / n;
    if shape.radius_end != shape.radius && steps != 1 {
        dradius = (shape.radius_end - shape.radius) / (n - 1.0);
        let mut turned = 0.0;
        let mut r = shape.radius;
        for _ in 0..steps {
            turned += cur_length / r;
            r += dradius;
        }
        cur_length *= shape.arc / turned;
    }
    (cur_length, cur_arc, dradius)
}

/// The planar geometry of one piece from the pen's corners and heading;
/// moves the pen to the piece's end.
fn lay_piece(piece: &mut Piece, pen: &mut Pen, radius: f64, cur_arc: f64) {
    let w = piece.width;
    let wi2 = w / 2.0;
    let [xr, yr] = pen.right;
    let [xl, yl] = pen.left;
    let alf = pen.heading;
    let cur_length = piece.length;
    let (nxr, nyr, nxl, nyl);
    match piece.kind {
        PieceKind::Straight => {
            let [c, s] = piece.dir;
            nxr = xr + cur_length * c;
            nyr = yr + cur_length * s;
            nxl = xl + cur_length * c;
            nyl = yl + cur_length * s;
        }
        PieceKind::Left => {
            let inner = radius - wi2;
            piece.radius = radius;
            piece.radius_right = radius + wi2;
            piece.radius_left = inner;
            piece.arc = cur_arc;
            let cx = xl - inner * alf.sin();
            let cy = yl + inner * alf.cos();
            piece.center = [cx, cy];
            piece.center_angle = alf - std::f64::consts::FRAC_PI_2;
            pen.heading += cur_arc;
            let alf = pen.heading;
            nxl = cx + inner * alf.sin();
            nyl = cy - inner * alf.cos();
            nxr = cx + (inner + w) * alf.sin();
            nyr = cy - (inner + w) * alf.cos();
        }
        PieceKind::Right => {
            let inner = radius - wi2;
            piece.radius = radius;
            piece.radius_right = inner;
            piece.radius_left = radius + wi2;
            piece.arc = cur_arc;
            let cx = xr + inner * alf.sin();
            let cy = yr - inner * alf.cos();
            piece.center = [cx, cy];
            piece.center_angle = alf + std::f64::consts::FRAC_PI_2;
            pen.heading -= cur_arc;
            let alf = pen.heading;
            nxl = cx - (inner + w) * alf.sin();
            nyl = cy + (inner + w) * alf.cos();
            nxr = cx - inner * alf.sin();
            nyr = cy + inner * alf.cos();
        }
    }
    pen.right = [nxr, nyr];
    pen.left = [nxl, nyl];
}

/// One side of piece `step` of `n` of a segment: border, side (its width
/// stepped linearly along the segment) and barrier.
fn side_geom(
    state: &SideState,
    step: usize,
    n: f64,
    surfaces: &mut SurfaceTable<'_>,
) -> Result<SideGeom, TrackError> {
    let k = (state.end_width - state.start_width) / n;
    let sw = state.start_width + step as f64 * k;
    let ew = state.start_width + (step + 1) as f64 * k;
    Ok(SideGeom {
        border_width: state.border_width,
        border_surface: surfaces.id(&state.border_surface)?,
        side_start_width: sw,
        side_end_width: ew,
        side_surface: surfaces.id(&state.surface)?,
        banked: state.banked,
        curb: state.border_style == "curb",
        barrier_surface: surfaces.id(&state.barrier_surface)?,
        barrier_normal: [0.0, 0.0],
    })
}

/// TORCS's lap flags: LAST if a piece ends within the last 50 m of the lap,
/// START if it starts within the first 50 m.
fn mark_lap_zones(pieces: &mut [Piece], total: f64) {
    for p in pieces {
        p.zone = if p.lg_from_start + p.length > total - 50.0 {
            LapZone::Last
        } else if p.lg_from_start < 50.0 {
            LapZone::Start
        } else {
            LapZone::Normal
        };
    }
}

const SIDE_ZERO: SideGeom = SideGeom {
    border_width: 0.0,
    border_surface: 0,
    side_start_width: 0.0,
    side_end_width: 0.0,
    side_surface: 0,
    banked: false,
    curb: false,
    barrier_surface: 0,
    barrier_normal: [0.0, 0.0],
};

/// Normal of the outermost edge's chord, pointing into the track (as TORCS).
fn barrier_normal(p: &Piece, side: Side) -> [f64; 2] {
    let g = &p.sides[side as usize];
    let (a, b) = match side {
        Side::Right => (
            p.global(0.0, -g.barrier_offset(0.0)),
            p.global(p.extent(), -g.barrier_offset(1.0)),
        ),
        Side::Left => (
            p.global(0.0, p.width + g.barrier_offset(0.0)),
            p.global(p.extent(), p.width + g.barrier_offset(1.0)),
        ),
    };
    let sign = if side == Side::Left { -1.0 } else { 1.0 };
    let n = [-(b[1] - a[1]) * sign, (b[0] - a[0]) * sign];
    let len = n[0].hypot(n[1]);
    if len > 0.0 {
        [n[0] / len, n[1] / len]
    } else {
        let h = p.heading;
        [-h.sin() * sign, h.cos() * sign]
    }
}
