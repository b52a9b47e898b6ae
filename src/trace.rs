//! A lap as a driving picture (the thesis's Figures 24–25, §5.5): every step of one lap
//! from the grid, recorded for a trained agent or the reference bot, written as CSV and
//! drawn as a PNG. The picture has the track map with each driver's path coloured by
//! speed (braking drawn as a red halo, throttle pick-ups as green marks) and, against the
//! distance from the start line, where each driver sits across the road, its speed and
//! its pedal, the corners shaded: the racing line, the apexes and where the braking is
//! done (before or inside a corner) can be read off and compared.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use scr_env::{EnvConfig, RacingEnv, SimLink, Starts};
use scr_proto::SensorFrame;
use scr_sim::bot::Bot;
use scr_sim::track::{PieceKind, Track};
use scr_sim::world::{SimConfig, Simulation};
use serde::{Deserialize, Serialize};

use crate::laptimes::format_lap_time;
use crate::plot::{FONT_FAMILY, PlotError, format_number, register_font};
use crate::policy::Policy;

/// One control step of a lap, as `lap_trace` has always written it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TraceRow {
    /// Time into the current lap, s (the server's `curLapTime`).
    pub lap_time_s: f64,
    /// Distance along the track from the start line, m.
    pub dist_from_start_m: f64,
    /// Forward speed, km/h.
    pub speed_x_kmh: f64,
    /// Angle between the car and the track axis, rad.
    pub angle_rad: f64,
    /// Across the track: 0 on the axis, +1 on the left edge, −1 on the right edge.
    pub track_pos: f64,
    /// Steering, −1 (full right) to +1 (full left).
    pub steer: f64,
    /// Pedal: throttle above zero, brake below (the agents' second action).
    pub throttle_brake: f64,
}

/// A recorded lap.
#[derive(Debug, Clone, PartialEq)]
pub struct LapTrace {
    /// Who drove, as the picture names them (e.g. `ERL (best lap, episode 1,558)`, `Bot`).
    pub driver: String,
    /// Every step, in order.
    pub rows: Vec<TraceRow>,
    /// The lap time, if the lap was finished.
    pub lap_time_s: Option<f64>,
    /// How the lap ended (`lap finished` or why not).
    pub ended: String,
}

/// Drives `policy` for one lap from the grid of `track` on the embedded simulator, as the
/// thesis's evaluation does with the agent's training `trained` (held actions, gearbox:
/// [`crate::evaluate::lap_env`]), recording every step.
pub fn record_lap(
    driver: &str,
    track: &Track,
    trained: &EnvConfig,
    policy: &mut dyn Policy,
) -> Result<LapTrace, scr_env::EnvError> {
    let link = SimLink::new(track.clone(), SimConfig::default(), Starts::Configured);
    let mut env = RacingEnv::new(link, crate::evaluate::lap_env(trained))?;
    let mut policy = crate::policy::Held::new(policy, trained.action_repeat);
    let mut obs = env.reset(0)?;
    let mut rows = Vec::new();
    loop {
        let action = policy.act(&obs);
        let step = env.step(action)?;
        // The pedal as the environment applied it (clamped; NaN is no input).
        let [steer, pedal] = action.map(|v| {
            if v.is_nan() {
                0.0
            } else {
                f64::from(v.clamp(-1.0, 1.0))
            }
        });
        rows.push(row(&step.info.frame, steer, pedal));
        if let Some(stats) = step.info.episode {
            let lap_time_s = stats.lap_times.first().copied();
            let ended = match (lap_time_s, stats.end_reason) {
                (Some(_), _) => "lap finished".to_owned(),
                (None, Some(reason)) => reason.to_string(),
                (None, None) => "unknown".to_owned(),
            };
            return Ok(LapTrace {
                driver: driver.to_owned(),
                rows,
                lap_time_s,
                ended,
            });
        }
        obs = step.observation;
    }
}

/// Simulated seconds after which the bot's lap is given up.
const BOT_GIVE_UP_S: f64 = 400.0;

/// The reference bot's lap from the grid of `track`, recorded the same way.
pub fn record_bot_lap(track: &Track) -> LapTrace {
    let config = SimConfig {
        laps: Some(1),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(track.clone(), config);
    let mut bot = Bot::new(track);
    let mut frame = SensorFrame::default();
    let mut rows = Vec::new();
    while !sim.is_race_over() && sim.time() < BOT_GIVE_UP_S {
        sim.sensors_into(&mut frame);
        let action = bot.drive(&frame);
        sim.step(&action);
        sim.sensors_into(&mut frame);
        rows.push(row(&frame, action.steer, action.accel - action.brake));
    }
    let lap_time_s = sim.lap_times().first().copied();
    LapTrace {
        driver: "Bot".to_owned(),
        rows,
        lap_time_s,
        ended: if lap_time_s.is_some() {
            "lap finished".to_owned()
        } else if sim.is_eliminated() {
            crate::laptimes::ELIMINATED.to_owned()
        } else {
            format!("gave up after {BOT_GIVE_UP_S:.0} simulated seconds")
        },
    }
}

fn row(f: &SensorFrame, steer: f64, pedal: f64) -> TraceRow {
    TraceRow {
        lap_time_s: f.cur_lap_time,
        dist_from_start_m: f.dist_from_start,
        speed_x_kmh: f.speed_x,
        angle_rad: f.angle,
        track_pos: f.track_pos,
        steer,
        throttle_brake: pedal,
    }
}

/// Writes the trace as CSV to `out`: a header, then a row per step, rounded as
/// `lap_trace` has always printed them (time to 0.01 s, distance and speed to 0.1, angle
/// and position to 0.001, the controls to 0.01).
pub fn write_csv_to(out: impl std::io::Write, trace: &LapTrace) -> Result<(), csv::Error> {
    let mut writer = csv::Writer::from_writer(out);
    let round = |v: f64, per: f64| (v * per).round() / per;
    for r in &trace.rows {
        writer.serialize(TraceRow {
            lap_time_s: round(r.lap_time_s, 100.0),
            dist_from_start_m: round(r.dist_from_start_m, 10.0),
            speed_x_kmh: round(r.speed_x_kmh, 10.0),
            angle_rad: round(r.angle_rad, 1000.0),
            track_pos: round(r.track_pos, 1000.0),
            steer: round(r.steer, 100.0),
            throttle_brake: round(r.throttle_brake, 100.0),
        })?;
    }
    writer.flush()?;
    Ok(())
}

/// Writes the trace as CSV ([`write_csv_to`]) into the file at `path`, atomically.
pub fn write_csv(path: &Path, trace: &LapTrace) -> anyhow::Result<()> {
    use anyhow::Context as _;
    let mut bytes = Vec::new();
    write_csv_to(&mut bytes, trace)?;
    crate::atomic::write_atomic(path, &bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// A corner of the track: where it starts and ends along the track, and its direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// Metres from the start line where it begins.
    pub start_m: f64,
    /// Where it ends.
    pub end_m: f64,
    /// `Left` or `Right`.
    pub kind: PieceKind,
    /// How far the road turns in it, rad.
    pub turn_rad: f64,
}

/// Radius above which a bend is driven flat out and not called a corner, m.
const CORNER_RADIUS_M: f64 = 300.0;
/// Turning less than this is not a corner, rad (20°).
const CORNER_TURN_RAD: f64 = 0.35;
/// Bends one way with less straight than this between them are one corner, m.
const CORNER_GAP_M: f64 = 40.0;

/// The corners of `track`, in order: runs of curved pieces turning one way, tighter than
/// 300 m in radius, less than 40 m apart, turning at least 20° in all.
pub fn corners(track: &Track) -> Vec<Corner> {
    let mut out: Vec<Corner> = Vec::new();
    let mut open: Option<Corner> = None;
    for p in track.pieces() {
        let curved = p.kind != PieceKind::Straight && p.radius < CORNER_RADIUS_M;
        match (&mut open, curved) {
            (Some(c), true) if c.kind == p.kind && p.lg_from_start - c.end_m < CORNER_GAP_M => {
                c.end_m = p.lg_from_start + p.length;
                c.turn_rad += p.arc.abs();
            }
            (_, false) => {}
            _ => {
                out.extend(open.take());
                if curved {
                    open = Some(Corner {
                        start_m: p.lg_from_start,
                        end_m: p.lg_from_start + p.length,
                        kind: p.kind,
                        turn_rad: p.arc.abs(),
                    });
                }
            }
        }
    }
    out.extend(open);
    out.retain(|c| c.turn_rad >= CORNER_TURN_RAD);
    out
}

/// Distance along the lap for each row, continuous: negative on the grid before the start
/// line, beyond the track's length after the finish.
pub fn lap_distance(rows: &[TraceRow], length: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(rows.len());
    let mut prev: Option<(f64, f64)> = None;
    for r in rows {
        let d = r.dist_from_start_m;
        let x = match prev {
            None if d > length / 2.0 => d - length,
            None => d,
            Some((raw, x)) => {
                let delta = (d - raw + length / 2.0).rem_euclid(length) - length / 2.0;
                x + delta
            }
        };
        prev = Some((d, x));
        out.push(x);
    }
    out
}

/// Picture size, pixels.
pub const SIZE: (u32, u32) = (1800, 1400);
/// Height of the maps' row, pixels.
const MAP_HEIGHT: u32 = 600;
const FIRST: RGBColor = RGBColor(31, 119, 180);
const SECOND: RGBColor = RGBColor(40, 40, 40);
const ASPHALT: RGBColor = RGBColor(222, 222, 222);
const EDGE: RGBColor = RGBColor(120, 120, 120);
const BRAKE: RGBColor = RGBColor(220, 30, 30);
const THROTTLE: RGBColor = RGBColor(20, 150, 40);
const LEFT_TURN: RGBColor = RGBColor(205, 225, 245);
const RIGHT_TURN: RGBColor = RGBColor(250, 225, 200);

type Drawn = Result<(), Box<dyn std::error::Error>>;

fn font(size: u32) -> TextStyle<'static> {
    (FONT_FAMILY, size).into_font().color(&BLACK)
}

/// Viridis-like colour of `t` in 0..1 (dark blue slow, yellow fast).
fn speed_color(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Draws `traces` (one or two; the first is the one in colour in the charts) on `track`
/// into the PNG at `path`.
pub fn draw(path: &Path, track: &Track, traces: &[LapTrace]) -> Result<(), PlotError> {
    register_font()?;
    let drawn = (|| -> Drawn {
        let root = BitMapBackend::new(path, SIZE).into_drawing_area();
        draw_on(&root, track, traces)?;
        root.present()?;
        Ok(())
    })();
    drawn.map_err(|e| PlotError::Draw {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

fn describe(trace: &LapTrace) -> String {
    match trace.lap_time_s {
        Some(t) => format!("{}: {}", trace.driver, format_lap_time(t)),
        None => format!("{}: no lap ({})", trace.driver, trace.ended),
    }
}

fn draw_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    track: &Track,
    traces: &[LapTrace],
) -> Drawn
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let names: Vec<String> = traces.iter().map(describe).collect();
    let body = root.titled(
        &format!("{} — {}", track.name(), names.join(" vs ")),
        font(26),
    )?;
    let (maps, charts) = body.split_vertically(MAP_HEIGHT);
    let corners = corners(track);
    let top_speed = traces
        .iter()
        .flat_map(|t| t.rows.iter().map(|r| r.speed_x_kmh))
        .fold(50.0_f64, f64::max);
    let top_speed = (top_speed / 50.0).ceil() * 50.0;
    let (maps, scale_area) = maps.split_vertically(MAP_HEIGHT - 70);
    let panels = maps.split_evenly((1, traces.len().max(1)));
    for (panel, trace) in panels.iter().zip(traces) {
        draw_map(panel, track, trace, &corners, top_speed)?;
    }
    draw_speed_scale(&scale_area, top_speed)?;
    draw_charts(&charts, track, traces, &corners)?;
    Ok(())
}

/// The map of one trace: asphalt, start line, corner numbers, the path coloured by speed,
/// braking as a red halo, throttle pick-ups as green triangles.
fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    track: &Track,
    trace: &LapTrace,
    corners: &[Corner],
    top_speed: f64,
) -> Drawn
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    area.draw_text(&describe(trace), &font(18), (16, 6))?;
    let half = track.width() / 2.0;
    let steps = (track.length() / 2.0).ceil() as usize;
    let edge = |side: f64| -> Vec<[f64; 2]> {
        (0..=steps)
            .map(|i| {
                let pose = track.pose_at(track.length() * i as f64 / steps as f64, side * half);
                [pose.x, pose.y]
            })
            .collect()
    };
    let (left, right) = (edge(1.0), edge(-1.0));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in left.iter().chain(&right) {
        (x0, x1, y0, y1) = (x0.min(p[0]), x1.max(p[0]), y0.min(p[1]), y1.max(p[1]));
    }
    let margin = 40.0;
    let top = 34.0;
    let scale = ((f64::from(w) - 2.0 * margin) / (x1 - x0).max(1.0))
        .min((f64::from(h) - top - margin) / (y1 - y0).max(1.0));
    let ox = (f64::from(w) - scale * (x1 - x0)) / 2.0;
    let oy = top + (f64::from(h) - top - margin - scale * (y1 - y0)) / 2.0;
    let px = |p: [f64; 2]| -> (i32, i32) {
        (
            (ox + (p[0] - x0) * scale).round() as i32,
            (oy + (y1 - p[1]) * scale).round() as i32,
        )
    };
    for i in 0..steps {
        area.draw(&Polygon::new(
            vec![px(left[i]), px(left[i + 1]), px(right[i + 1]), px(right[i])],
            ASPHALT.filled(),
        ))?;
    }
    for line in [&left, &right] {
        area.draw(&PathElement::new(
            line.iter().map(|&p| px(p)).collect::<Vec<_>>(),
            EDGE,
        ))?;
    }
    // The start line across the road.
    let [a, b] = [
        track.pose_at(0.0, half + 4.0),
        track.pose_at(0.0, -half - 4.0),
    ];
    area.draw(&PathElement::new(
        vec![px([a.x, a.y]), px([b.x, b.y])],
        BLACK.stroke_width(3),
    ))?;
    // Corner numbers outside each corner, clear of the road.
    let clear = half + 14.0 / scale;
    let mut taken: Vec<(i32, i32)> = Vec::new();
    for (n, c) in corners.iter().enumerate() {
        let outside = if c.kind == PieceKind::Left { -1.0 } else { 1.0 };
        let mid = track.pose_at((c.start_m + c.end_m) / 2.0, outside * clear);
        let (x, y) = px([mid.x, mid.y]);
        // Labels of corners close together would overlap: the first one stays.
        if taken
            .iter()
            .any(|&(a, b)| (a - x).abs() < 26 && (b - y).abs() < 16)
        {
            continue;
        }
        taken.push((x, y));
        area.draw_text(
            &format!("C{}", n + 1),
            &font(14).pos(Pos::new(HPos::Center, VPos::Center)),
            (x, y),
        )?;
    }
    let points: Vec<(i32, i32)> = trace
        .rows
        .iter()
        .map(|r| {
            let pose = track.pose_at(r.dist_from_start_m, r.track_pos * half);
            px([pose.x, pose.y])
        })
        .collect();
    let halo = (scale * 2.0).clamp(5.0, 9.0) as u32;
    let line = (scale * 1.0).clamp(2.0, 4.0) as u32;
    for (i, pair) in points.windows(2).enumerate() {
        if trace.rows[i + 1].throttle_brake < -0.05 {
            area.draw(&PathElement::new(pair.to_vec(), BRAKE.stroke_width(halo)))?;
        }
    }
    for (i, pair) in points.windows(2).enumerate() {
        let color = speed_color(trace.rows[i + 1].speed_x_kmh / top_speed);
        area.draw(&PathElement::new(pair.to_vec(), color.stroke_width(line)))?;
    }
    for i in pick_ups(&trace.rows) {
        let (x, y) = points[i];
        area.draw(&Polygon::new(
            vec![(x, y - 6), (x - 5, y + 4), (x + 5, y + 4)],
            THROTTLE.filled(),
        ))?;
    }
    Ok(())
}

/// Steps where the driver goes back to full throttle after at least a second of braking
/// or lifting.
pub fn pick_ups(rows: &[TraceRow]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut lifted = 0;
    for (i, r) in rows.iter().enumerate() {
        if r.throttle_brake >= 0.9 {
            if lifted >= 50 {
                out.push(i);
            }
            lifted = 0;
        } else if r.throttle_brake < 0.5 {
            lifted += 1;
        }
    }
    out
}

fn draw_speed_scale<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, top_speed: f64) -> Drawn
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let (x0, x1, y) = (40, (w as i32 - 40).min(900), 30);
    for x in x0..x1 {
        let t = f64::from(x - x0) / f64::from(x1 - x0);
        area.draw(&PathElement::new(vec![(x, y), (x, y + 16)], speed_color(t)))?;
    }
    area.draw_text("speed, km/h", &font(15), (x0, y - 22))?;
    let steps = (top_speed / 50.0) as i32;
    for k in 0..=steps {
        let x = x0 + (x1 - x0) * k / steps.max(1);
        area.draw(&PathElement::new(vec![(x, y + 16), (x, y + 21)], BLACK))?;
        area.draw_text(
            &format_number(f64::from(k * 50), 0),
            &font(13),
            (x - 10, y + 24),
        )?;
    }
    let x = x1 + 60;
    area.draw(&PathElement::new(
        vec![(x, y + 8), (x + 30, y + 8)],
        BRAKE.stroke_width(8),
    ))?;
    area.draw_text("braking", &font(15), (x + 38, y))?;
    area.draw(&Polygon::new(
        vec![(x + 150, y + 1), (x + 144, y + 13), (x + 156, y + 13)],
        THROTTLE.filled(),
    ))?;
    area.draw_text("back on full throttle", &font(15), (x + 164, y))?;
    area.draw(&Circle::new((x + 360, y + 8), 4, FIRST.filled()))?;
    area.draw_text(
        "apex (below: furthest inside in each corner)",
        &font(15),
        (x + 372, y),
    )?;
    Ok(())
}

/// Position across the road, speed and pedal against the distance along the lap, both
/// drivers, the corners shaded.
fn draw_charts<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    track: &Track,
    traces: &[LapTrace],
    corners: &[Corner],
) -> Drawn
where
    DB::ErrorType: 'static,
{
    let length = track.length();
    let distances: Vec<Vec<f64>> = traces
        .iter()
        .map(|t| lap_distance(&t.rows, length))
        .collect();
    let x_lo = distances
        .iter()
        .filter_map(|d| d.first())
        .fold(0.0_f64, |a, &b| a.min(b));
    let x_hi = distances
        .iter()
        .filter_map(|d| d.last())
        .fold(length, |a, &b| a.max(b));
    let (legend, rest) = area.split_vertically(44);
    draw_chart_legend(&legend, traces)?;

    let heights = rest.dim_in_pixel().1;
    let (across, rest) = rest.split_vertically(heights * 36 / 100);
    let (speed, pedal) = rest.split_vertically(heights * 32 / 100);
    /// One chart: its area, axis title, value range, value of a row, whether the road's
    /// edges are drawn.
    struct Panel<'a, DB: DrawingBackend> {
        area: &'a DrawingArea<DB, Shift>,
        desc: &'static str,
        range: (f64, f64),
        value: fn(&TraceRow) -> f64,
        edges: bool,
    }
    let panels = [
        Panel {
            area: &across,
            desc: "across the road: left edge +1",
            range: (-1.3, 1.3),
            value: |r| r.track_pos,
            edges: true,
        },
        Panel {
            area: &speed,
            desc: "speed, km/h",
            range: (0.0, top_of(traces)),
            value: |r| r.speed_x_kmh,
            edges: false,
        },
        Panel {
            area: &pedal,
            desc: "pedal: throttle +, brake −",
            range: (-1.1, 1.1),
            value: |r| r.throttle_brake,
            edges: false,
        },
    ];
    let last = panels.len() - 1;
    for (k, p) in panels.into_iter().enumerate() {
        let (panel, desc, (lo, hi), value, edges) = (p.area, p.desc, p.range, p.value, p.edges);
        let mut chart = ChartBuilder::on(panel)
            .margin_right(20)
            .margin_top(8)
            .x_label_area_size(if k == last { 45 } else { 8 })
            .y_label_area_size(70)
            .build_cartesian_2d(x_lo..x_hi, lo..hi)?;
        for c in corners {
            let shade = if c.kind == PieceKind::Left {
                LEFT_TURN
            } else {
                RIGHT_TURN
            };
            chart.draw_series(std::iter::once(Rectangle::new(
                [(c.start_m, lo), (c.end_m, hi)],
                shade.filled(),
            )))?;
        }
        // Corner numbers over the shading of the top panel, where they fit.
        let mut label_end = i32::MIN / 2;
        for (n, c) in corners.iter().enumerate().filter(|_| k == 0) {
            let at = chart.backend_coord(&(c.start_m, hi));
            if at.0 - label_end > 4 {
                let text = format!("C{}", n + 1);
                label_end = at.0 + panel.estimate_text_size(&text, &font(13))?.0 as i32;
                chart.draw_series(std::iter::once(Text::new(
                    text,
                    (c.start_m, hi),
                    font(13).pos(Pos::new(HPos::Left, VPos::Top)),
                )))?;
            }
        }
        let decimals = if hi - lo < 10.0 { 1 } else { 0 };
        let y_format = |v: &f64| format_number(*v, decimals);
        let x_format = |v: &f64| format_number(*v, 0);
        let mut mesh = chart.configure_mesh();
        mesh.light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(230, 230, 230))
            .y_labels(if edges || k == last { 5 } else { 6 })
            .y_desc(desc)
            .axis_desc_style(font(15))
            .label_style(font(13))
            .y_label_formatter(&y_format)
            .x_label_formatter(&x_format);
        if k == last {
            mesh.x_desc("metres from the start line");
        } else {
            mesh.x_labels(0);
        }
        mesh.draw()?;
        if edges {
            for y in [-1.0, 1.0] {
                chart.draw_series(LineSeries::new(
                    [(x_lo, y), (x_hi, y)],
                    EDGE.stroke_width(2),
                ))?;
            }
        }
        for (i, trace) in traces.iter().enumerate().rev() {
            let (color, width) = style_of(i);
            let points = distances[i]
                .iter()
                .zip(&trace.rows)
                .map(|(&x, r)| (x, value(r).clamp(lo, hi)));
            chart.draw_series(LineSeries::new(points, color.stroke_width(width)))?;
            if edges {
                for a in apexes(&trace.rows, &distances[i], corners) {
                    let point = (distances[i][a], trace.rows[a].track_pos.clamp(lo, hi));
                    chart.draw_series(std::iter::once(Circle::new(point, 4, color.filled())))?;
                }
            }
        }
    }
    Ok(())
}

/// The charts' legend: each driver's line and the turns' shading.
fn draw_chart_legend<DB: DrawingBackend>(
    legend: &DrawingArea<DB, Shift>,
    traces: &[LapTrace],
) -> Drawn
where
    DB::ErrorType: 'static,
{
    let mut x = 20;
    for (i, trace) in traces.iter().enumerate() {
        let (color, width) = style_of(i);
        legend.draw(&PathElement::new(
            vec![(x, 24), (x + 36, 24)],
            color.stroke_width(width),
        ))?;
        let text = describe(trace);
        legend.draw_text(&text, &font(16), (x + 44, 15))?;
        x += 60 + legend.estimate_text_size(&text, &font(16))?.0 as i32;
    }
    legend.draw(&Rectangle::new([(x, 16), (x + 24, 32)], LEFT_TURN.filled()))?;
    legend.draw_text("left turn", &font(16), (x + 30, 15))?;
    x += 120;
    legend.draw(&Rectangle::new(
        [(x, 16), (x + 24, 32)],
        RIGHT_TURN.filled(),
    ))?;
    legend.draw_text("right turn", &font(16), (x + 30, 15))?;
    Ok(())
}

/// The apex of each corner a driver went through: the step, within the corner or 20 m
/// either side of it, where the car was furthest to the inside.
pub fn apexes(rows: &[TraceRow], distance: &[f64], corners: &[Corner]) -> Vec<usize> {
    corners
        .iter()
        .filter_map(|c| {
            let inside = if c.kind == PieceKind::Left { 1.0 } else { -1.0 };
            (0..rows.len())
                .filter(|&i| distance[i] >= c.start_m - 20.0 && distance[i] <= c.end_m + 20.0)
                .max_by(|&a, &b| {
                    (inside * rows[a].track_pos).total_cmp(&(inside * rows[b].track_pos))
                })
        })
        .collect()
}

fn style_of(i: usize) -> (RGBColor, u32) {
    if i == 0 { (FIRST, 2) } else { (SECOND, 1) }
}

fn top_of(traces: &[LapTrace]) -> f64 {
    let top = traces
        .iter()
        .flat_map(|t| t.rows.iter().map(|r| r.speed_x_kmh))
        .fold(50.0_f64, f64::max);
    (top / 50.0).ceil() * 50.0 + 10.0
}

/// The lap from the grid of `track` driven by the agent `pick` names in the run `run`,
/// named as the picture shows it (`ERL (best lap, episode 1,558)`).
pub fn record_agent_lap(
    run: &Path,
    track: &Track,
    pick: crate::saved_agent::Pick,
) -> anyhow::Result<LapTrace> {
    use anyhow::Context as _;
    let agent = crate::saved_agent::SavedAgent::open_pick(run, pick)?;
    let driver = format!(
        "{} ({})",
        agent.label(),
        crate::saved_agent::driver(run, pick)?
    );
    let mut policy = agent.policy()?;
    let trained = crate::saved_agent::stored_experiment(run)?.env;
    record_lap(&driver, track, &trained, policy.as_mut())
        .with_context(|| format!("the lap of {}", run.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_is_continuous_across_the_start_line() {
        let at = |d| TraceRow {
            lap_time_s: 0.0,
            dist_from_start_m: d,
            speed_x_kmh: 0.0,
            angle_rad: 0.0,
            track_pos: 0.0,
            steer: 0.0,
            throttle_brake: 0.0,
        };
        let rows = [at(975.0), at(990.0), at(5.0), at(500.0), at(995.0), at(3.0)];
        assert_eq!(
            lap_distance(&rows, 1000.0),
            [-25.0, -10.0, 5.0, 500.0, 995.0, 1003.0]
        );
    }

    #[test]
    fn the_short_track_has_its_six_corners() {
        // e-track-5 is a peanut: four left-handers and the two right-handers of its waist.
        let track = Track::builtin("e-track-5").unwrap();
        let corners = corners(&track);
        let kinds: Vec<PieceKind> = corners.iter().map(|c| c.kind).collect();
        use PieceKind::{Left, Right};
        assert_eq!(kinds, [Left, Right, Left, Left, Right, Left], "{corners:?}");
        // A lap turns through one full circle, the right-handers counted against it.
        let net: f64 = corners
            .iter()
            .map(|c| {
                if c.kind == Left {
                    c.turn_rad
                } else {
                    -c.turn_rad
                }
            })
            .sum();
        assert!((net - std::f64::consts::TAU).abs() < 0.2, "{net}");
        assert!(corners.windows(2).all(|w| w[0].end_m <= w[1].start_m));
    }

    /// The bot's lap of the short track, drawn: the picture has the right size and, along the
    /// path the bot drove, the speed colours (not the grey road, not white).
    #[test]
    fn draws_the_bots_lap_with_coloured_pixels_along_the_path() {
        let track = Track::builtin("e-track-5").unwrap();
        let trace = record_bot_lap(&track);
        assert!(trace.lap_time_s.is_some(), "{}", trace.ended);
        assert!(trace.rows.len() > 1000);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trace.png");
        draw(&path, &track, std::slice::from_ref(&trace)).unwrap();
        let (w, h, px) = crate::plot::tests::read_png(&path);
        assert_eq!((w, h), SIZE);
        let colourful = |x: u32, y: u32| {
            let i = ((y * w + x) * 3) as usize;
            let (r, g, b) = (px[i], px[i + 1], px[i + 2]);
            r.max(g).max(b) - r.min(g).min(b) > 60
        };
        // In the map (the top row, above the speed scale) only the path is in colour:
        // the road is grey, the labels black.
        let in_map = (0..MAP_HEIGHT - 30)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|&(x, y)| colourful(x, y))
            .count();
        assert!(in_map > 3_000, "{in_map} coloured pixels on the map");
        // The CSV has a row per step.
        let csv = dir.path().join("trace.csv");
        write_csv(&csv, &trace).unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        assert_eq!(text.lines().count(), trace.rows.len() + 1);
        assert!(text.starts_with(
            "lap_time_s,dist_from_start_m,speed_x_kmh,angle_rad,track_pos,steer,throttle_brake\n"
        ));
    }
}
