//! Learning curves as PNG (thesis Figures 16, 18, 22, 23): return per episode, its
//! rolling average and the maximum over the last 30 episodes; and several seeds of each
//! learner as a mean with a band across the seeds.
//!
//! Text is drawn with the DejaVu Sans font embedded from `assets/fonts` (pure Rust,
//! through `ab_glyph`): a plot never depends on the fonts a machine has installed.

use std::error::Error;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::laptimes::format_lap_time;

/// Episodes in the rolling average and the rolling maximum (thesis §4.1: "the last thirty").
pub const WINDOW: usize = 30;

/// The font family every chart asks for; [`register_font`] gives it the embedded font.
pub const FONT_FAMILY: &str = "sans-serif";

/// DejaVu Sans (Bitstream Vera licence, `assets/fonts/LICENSE-DejaVu.txt`).
const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// Why a chart could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The embedded font did not parse (a damaged `assets/fonts/DejaVuSans.ttf`).
    #[error("the embedded font assets/fonts/DejaVuSans.ttf is not a TrueType font")]
    Font,
    /// Drawing or writing the picture failed.
    #[error("cannot draw {path}: {message}")]
    Draw {
        /// The picture.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// Registers the embedded font as [`FONT_FAMILY`] (once per process); every chart of
/// this crate calls it before drawing text.
pub fn register_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT).is_ok()
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// One learner's rewards, in episode order.
#[derive(Debug, Clone)]
pub struct Curve {
    /// Legend label, e.g. `ERL`.
    pub label: String,
    /// Reward of each episode.
    pub rewards: Vec<f64>,
    /// Episodes to mark with a vertical line and a label (e.g. "NEAT → DDPG").
    pub marks: Vec<(usize, String)>,
    /// Finished selection laps from the grid: (episode, lap time in seconds), drawn as
    /// dots labelled with the time (the thesis's figures mark lap times as dots).
    pub laps: Vec<(usize, f64)>,
}

/// Several seeds of one learner, for [`seed_bands`].
#[derive(Debug, Clone)]
pub struct SeedCurves {
    /// Legend label, e.g. `ERL`.
    pub label: String,
    /// Each seed's reward per episode.
    pub seeds: Vec<Vec<f64>>,
    /// Episodes to mark with a vertical line and a label (e.g. the NEAT → DDPG switch).
    pub marks: Vec<(usize, String)>,
}

/// What the band around the seeds' mean spans, episode by episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Band {
    /// From the lowest to the highest seed.
    MinMax,
    /// From the first to the third quartile of the seeds (linear interpolation).
    Interquartile,
}

/// Mean over a trailing window of up to `window` values, one per input value.
pub fn rolling_mean(values: &[f64], window: usize) -> Vec<f64> {
    let mut sum = 0.0;
    values
        .iter()
        .enumerate()
        .map(|(i, v)| {
            sum += v;
            if i >= window {
                sum -= values[i - window];
            }
            sum / (i + 1).min(window) as f64
        })
        .collect()
}

/// Maximum over a trailing window of up to `window` values, one per input value.
pub fn rolling_max(values: &[f64], window: usize) -> Vec<f64> {
    (0..values.len())
        .map(|i| {
            values[i.saturating_sub(window - 1)..=i]
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect()
}

/// `value` with `decimals` decimals, thousands separated by commas and a true minus sign:
/// `12,500`, `−3,000`, `0.25`.
pub fn format_number(value: f64, decimals: usize) -> String {
    let text = format!("{:.*}", decimals, value.abs());
    let (int, frac) = text.split_once('.').unwrap_or((&text, ""));
    let mut grouped = String::new();
    for (i, digit) in int.chars().enumerate() {
        if i > 0 && (int.len() - i).is_multiple_of(3) {
            grouped.push(',');
        }
        grouped.push(digit);
    }
    let negative = value < 0.0 && text.chars().any(|c| c.is_ascii_digit() && c != '0');
    let sign = if negative { "−" } else { "" };
    if frac.is_empty() {
        format!("{sign}{grouped}")
    } else {
        format!("{sign}{grouped}.{frac}")
    }
}

/// Decimals that tell apart ticks about `span / 10` apart: none for steps of 1 and more.
fn tick_decimals(span: f64) -> usize {
    let step = span / 10.0;
    if step.is_nan() || step <= 0.0 || step >= 1.0 {
        0
    } else {
        (-step.log10().floor()).clamp(0.0, 6.0) as usize
    }
}

/// The value range of the return axis and what lies beyond it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Bottom of the axis.
    pub lo: f64,
    /// Top of the axis.
    pub hi: f64,
    /// Raw returns outside the axis (drawn at its edge).
    pub cut: usize,
    /// The lowest and highest of them.
    pub cut_extremes: Option<(f64, f64)>,
}

/// The return axis for `series` (each learner's raw returns), `smooth` (lines that must
/// fit whole, such as the rolling means) and `peaks` (lines that must fit but for short
/// spikes, such as the rolling maxima). The axis spans the smooth lines, each learner's
/// raw returns from the 5th to the 95th percentile and the peak lines but for their
/// highest `WINDOW` values (a single lucky episode lifts a rolling maximum for `WINDOW`
/// episodes). The true extremes are kept when they lie within a quarter of that range
/// beyond it, so only values far from the rest are cut.
pub fn axis_range(series: &[&[f64]], smooth: &[&[f64]], peaks: &[&[f64]]) -> Range {
    let sorted = |values: &[f64]| {
        let mut v: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let mut inner: Option<(f64, f64)> = None;
    let mut outer: Option<(f64, f64)> = None;
    let widen = |r: &mut Option<(f64, f64)>, lo: f64, hi: f64| {
        *r = Some(r.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
    };
    for values in series {
        let v = sorted(values);
        let (Some(&min), Some(&max)) = (v.first(), v.last()) else {
            continue;
        };
        widen(&mut inner, quantile(&v, 0.05), quantile(&v, 0.95));
        widen(&mut outer, min, max);
    }
    for values in smooth {
        let v = sorted(values);
        if let (Some(&min), Some(&max)) = (v.first(), v.last()) {
            widen(&mut inner, min, max);
            widen(&mut outer, min, max);
        }
    }
    for values in peaks {
        let v = sorted(values);
        if let Some(&max) = v.last() {
            let kept = v[v.len() - 1 - WINDOW.min(v.len() - 1)];
            widen(&mut inner, kept, kept);
            widen(&mut outer, max, max);
        }
    }
    let (Some((mut lo, mut hi)), Some((min, max))) = (inner, outer) else {
        return Range {
            lo: 0.0,
            hi: 1.0,
            cut: 0,
            cut_extremes: None,
        };
    };
    let span = (hi - lo).max(f64::EPSILON);
    if min >= lo - 0.25 * span {
        lo = min;
    }
    if max <= hi + 0.25 * span {
        hi = max;
    }
    let pad = if hi > lo {
        0.04 * (hi - lo)
    } else {
        0.5_f64.max(hi.abs() * 0.1)
    };
    let (lo, hi) = (lo - pad, hi + pad);
    let outside: Vec<f64> = series
        .iter()
        .flat_map(|s| s.iter().copied())
        .filter(|v| v.is_finite() && (*v < lo || *v > hi))
        .collect();
    Range {
        lo,
        hi,
        cut: outside.len(),
        cut_extremes: (!outside.is_empty()).then(|| {
            outside
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                })
        }),
    }
}

const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
];

const SIZE: (u32, u32) = (1400, 800);
const LEGEND_WIDTH: u32 = 350;
const Y_LABELS: u32 = 95;
const X_LABELS: u32 = 55;
const MARGIN: u32 = 12;
/// Height of a row of labels above the chart (phase changes, one learner's laps).
const LANE: u32 = 46;
const GRID: RGBColor = RGBColor(225, 225, 225);

type Drawn = Result<(), Box<dyn Error>>;

fn font(size: u32) -> TextStyle<'static> {
    (FONT_FAMILY, size).into_font().color(&BLACK)
}

/// Draws the curves on one chart: faint raw returns, the rolling mean (thick) and the
/// rolling maximum (thin) per learner; phase changes as vertical lines; the finished
/// selection laps as dots above the chart, labelled with their times where the labels
/// fit; the legend beside the chart, with a note when raw returns are cut by the axis.
pub fn learning_curves(path: &Path, title: &str, curves: &[Curve]) -> Result<(), PlotError> {
    register_font()?;
    let drawn = (|| -> Drawn {
        let root = BitMapBackend::new(path, SIZE).into_drawing_area();
        draw_learning_curves(&root, title, curves)?;
        root.present()?;
        Ok(())
    })();
    drawn.map_err(|e| PlotError::Draw {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// Draws several seeds of each learner: per seed the rolling mean of `WINDOW` episodes,
/// then per episode the mean of those over the seeds (a thick line) and `band` across them
/// (shaded). Episodes that fewer than all seeds reached are drawn over the seeds that did.
pub fn seed_bands(
    path: &Path,
    title: &str,
    learners: &[SeedCurves],
    band: Band,
) -> Result<(), PlotError> {
    register_font()?;
    let drawn = (|| -> Drawn {
        let root = BitMapBackend::new(path, SIZE).into_drawing_area();
        draw_seed_bands(&root, title, learners, band)?;
        root.present()?;
        Ok(())
    })();
    drawn.map_err(|e| PlotError::Draw {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// A learner's lines over the seeds: mean, band low, band high; one value per episode.
fn across_seeds(seeds: &[Vec<f64>], band: Band) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let smoothed: Vec<Vec<f64>> = seeds.iter().map(|s| rolling_mean(s, WINDOW)).collect();
    let episodes = smoothed.iter().map(Vec::len).max().unwrap_or(0);
    let (mut mean, mut low, mut high) = (Vec::new(), Vec::new(), Vec::new());
    for e in 0..episodes {
        let mut at: Vec<f64> = smoothed.iter().filter_map(|s| s.get(e).copied()).collect();
        at.sort_by(f64::total_cmp);
        mean.push(at.iter().sum::<f64>() / at.len() as f64);
        let (l, h) = match band {
            Band::MinMax => (at[0], at[at.len() - 1]),
            Band::Interquartile => (quantile(&at, 0.25), quantile(&at, 0.75)),
        };
        low.push(l);
        high.push(h);
    }
    (mean, low, high)
}

/// Quantile `q` of sorted `values`, interpolating linearly between ranks.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let rank = q * (sorted.len() - 1) as f64;
    let (i, frac) = (rank.floor() as usize, rank.fract());
    match sorted.get(i + 1) {
        Some(next) => sorted[i] + frac * (next - sorted[i]),
        None => sorted[i],
    }
}

/// One entry of the legend panel.
enum Entry {
    Heading(String),
    Line {
        color: RGBAColor,
        width: u32,
        text: String,
    },
    Shade {
        color: RGBAColor,
        text: String,
    },
    Dot {
        color: RGBAColor,
        text: String,
    },
    Note(String),
}

/// The chart's frame: the legend on the right, the label lanes on top, the chart below.
struct Frame<DB: DrawingBackend> {
    lanes: DrawingArea<DB, Shift>,
    chart: DrawingArea<DB, Shift>,
    legend: DrawingArea<DB, Shift>,
    lane_count: u32,
}

fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    lane_count: u32,
) -> Result<Frame<DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let body = titled(root, title)?;
    let (width, _) = body.dim_in_pixel();
    let (plot, legend) = body.split_horizontally(width - LEGEND_WIDTH);
    let (lanes, chart) = plot.split_vertically(lane_count * LANE + 4);
    Ok(Frame {
        lanes,
        chart,
        legend,
        lane_count,
    })
}

/// Draws `title` centred at the top with room above it; returns the area below.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let (width, _) = root.dim_in_pixel();
    let style = font(26).pos(Pos::new(HPos::Center, VPos::Top));
    root.draw_text(title, &style, (width as i32 / 2, 12))?;
    Ok(root.split_vertically(50).1)
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordusize, plotters::coord::types::RangedCoordf64>,
>;

fn axes<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    episodes: usize,
    range: &Range,
    y_desc: &str,
) -> Result<Chart<'a, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(0..episodes, range.lo..range.hi)?;
    let decimals = tick_decimals(range.hi - range.lo);
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .x_desc("episode")
        .y_desc(y_desc)
        .axis_desc_style(font(17))
        .label_style(font(15))
        .x_label_formatter(&|x| format_number(*x as f64, 0))
        .y_label_formatter(&|y| format_number(*y, decimals))
        .draw()?;
    Ok(chart)
}

/// The lanes' own coordinates: the same episode axis as the chart below (same margins and
/// label area), lanes numbered from the top.
fn lane_axes<'a, DB: DrawingBackend>(
    frame: &'a Frame<DB>,
    episodes: usize,
) -> Result<Chart<'a, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    Ok(ChartBuilder::on(&frame.lanes)
        .margin_left(MARGIN)
        .margin_right(MARGIN)
        .margin_top(2)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(0..episodes, 0.0..f64::from(frame.lane_count))?)
}

/// A text label at pixel `x` wanting `width` pixels, and its priority (lower first).
struct Label {
    x: i32,
    width: i32,
    text: String,
    priority: usize,
}

/// Chooses a row (0..rows) for each label so that no two labels of a row overlap; labels
/// are placed in priority order and the ones that fit nowhere are left out.
fn place_labels(labels: &[Label], rows: usize) -> Vec<Option<usize>> {
    let mut order: Vec<usize> = (0..labels.len()).collect();
    order.sort_by_key(|&i| (labels[i].priority, labels[i].x));
    let mut taken: Vec<Vec<(i32, i32)>> = vec![Vec::new(); rows];
    let mut placed = vec![None; labels.len()];
    for i in order {
        let (a, b) = (labels[i].x - 3, labels[i].x + labels[i].width + 3);
        if let Some(row) = (0..rows).find(|&r| taken[r].iter().all(|&(c, d)| b <= c || a >= d)) {
            taken[row].push((a, b));
            placed[i] = Some(row);
        }
    }
    placed
}

/// Phase changes: a vertical line in the chart, its label in the top lane (two rows).
fn draw_marks<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    lanes: &Chart<'_, DB>,
    range: &Range,
    marks: &[(usize, String, RGBColor)],
) -> Drawn
where
    DB::ErrorType: 'static,
{
    let style = font(14);
    let mut labels = Vec::new();
    for (i, (episode, text, color)) in marks.iter().enumerate() {
        chart.draw_series(DashedLineSeries::new(
            [(*episode, range.lo), (*episode, range.hi)],
            6,
            4,
            color.mix(0.6).stroke_width(1),
        ))?;
        let x = lanes.backend_coord(&(*episode, 0.0)).0;
        let (w, _) = lanes.plotting_area().estimate_text_size(text, &style)?;
        labels.push(Label {
            x: x + 4,
            width: w as i32,
            text: text.clone(),
            priority: i,
        });
    }
    let area = lanes.plotting_area().strip_coord_spec();
    let base_x = lanes.plotting_area().get_base_pixel().0;
    let top = lane_top(lanes, 0);
    for ((label, row), (_, _, color)) in labels.iter().zip(place_labels(&labels, 2)).zip(marks) {
        let Some(row) = row else { continue };
        let y = top + 4 + row as i32 * 20;
        area.draw_text(&label.text, &style.color(color), (label.x - base_x, y))?;
    }
    Ok(())
}

/// One learner's selection laps in lane `lane`: a dot per lap; labels above and below the
/// dots where they fit, the fastest lap's first, then the first lap, then by time.
fn draw_laps<DB: DrawingBackend>(
    lanes: &Chart<'_, DB>,
    lane: u32,
    label: &str,
    laps: &[(usize, f64)],
    color: RGBColor,
) -> Drawn
where
    DB::ErrorType: 'static,
{
    let area = lanes.plotting_area().strip_coord_spec();
    let base = lanes.plotting_area().get_base_pixel();
    let top = lane_top(lanes, lane);
    let dot_y = top + LANE as i32 / 2;
    let style = font(13).color(&color);
    // Whose laps: in the label column left of the lane.
    area.draw_text(
        &format!("{label} laps"),
        &style.pos(Pos::new(HPos::Right, VPos::Center)),
        (-10, dot_y),
    )?;
    let mut order: Vec<usize> = (0..laps.len()).collect();
    order.sort_by(|&a, &b| laps[a].1.total_cmp(&laps[b].1));
    let mut priority = vec![0; laps.len()];
    for (rank, &i) in order.iter().enumerate() {
        priority[i] = if rank == 0 {
            0
        } else if i == 0 {
            1
        } else {
            rank + 1
        };
    }
    let mut labels = Vec::new();
    for (i, &(episode, seconds)) in laps.iter().enumerate() {
        let x = lanes.backend_coord(&(episode, 0.0)).0 - base.0;
        area.draw(&Circle::new((x, dot_y), 4, color.filled()))?;
        let text = format_lap_time(seconds);
        let (w, _) = area.estimate_text_size(&text, &style)?;
        labels.push(Label {
            x: x - w as i32 / 2,
            width: w as i32,
            text,
            priority: priority[i],
        });
    }
    for (label, row) in labels.iter().zip(place_labels(&labels, 2)) {
        let Some(row) = row else { continue };
        let y = if row == 0 { dot_y - 20 } else { dot_y + 7 };
        area.draw_text(&label.text, &style, (label.x, y))?;
    }
    Ok(())
}

/// The top of lane `lane` (0: the top one), in pixels of the lanes' plotting area.
fn lane_top<DB: DrawingBackend>(lanes: &Chart<'_, DB>, lane: u32) -> i32 {
    let total = lanes.y_range().end;
    let (_, y) = lanes.backend_coord(&(0, total - f64::from(lane)));
    y - lanes.plotting_area().get_base_pixel().1
}

/// The legend panel: each entry a row, long notes wrapped to the panel's width.
fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, entries: &[Entry]) -> Drawn
where
    DB::ErrorType: 'static,
{
    let (width, _) = area.dim_in_pixel();
    let mut y = 30;
    let text_x = 52;
    let style = font(15);
    for entry in entries {
        match entry {
            Entry::Heading(text) => {
                y += 6;
                area.draw_text(text, &font(17), (12, y))?;
                y += 24;
            }
            Entry::Line {
                color,
                width: w,
                text,
            } => {
                area.draw(&PathElement::new(
                    vec![(12, y + 8), (44, y + 8)],
                    color.stroke_width(*w),
                ))?;
                area.draw_text(text, &style, (text_x, y))?;
                y += 22;
            }
            Entry::Shade { color, text } => {
                area.draw(&Rectangle::new([(12, y + 1), (44, y + 15)], color.filled()))?;
                area.draw_text(text, &style, (text_x, y))?;
                y += 22;
            }
            Entry::Dot { color, text } => {
                area.draw(&Circle::new((28, y + 8), 4, color.filled()))?;
                area.draw_text(text, &style, (text_x, y))?;
                y += 22;
            }
            Entry::Note(text) => {
                y += 8;
                for line in wrap(area, text, &font(14), width as i32 - 24)? {
                    area.draw_text(&line, &font(14), (12, y))?;
                    y += 19;
                }
            }
        }
    }
    Ok(())
}

fn wrap<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle<'_>,
    width: i32,
) -> Result<Vec<String>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_owned()
        } else {
            format!("{line} {word}")
        };
        if !line.is_empty() && area.estimate_text_size(&candidate, style)?.0 as i32 > width {
            lines.push(std::mem::replace(&mut line, word.to_owned()));
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    Ok(lines)
}

/// The legend's note on cut values, if any were cut.
fn cut_note(range: &Range, total: usize) -> Option<Entry> {
    let (low, high) = range.cut_extremes?;
    let d = tick_decimals(range.hi - range.lo);
    let extremes = if low < range.lo && high > range.hi {
        format!("{} to {}", format_number(low, d), format_number(high, d))
    } else if high > range.hi {
        format!("up to {}", format_number(high, d))
    } else {
        format!("down to {}", format_number(low, d))
    };
    Some(Entry::Note(format!(
        "Axis cut: {} of {} raw returns lie beyond it ({extremes}) and are drawn at its edge.",
        format_number(range.cut as f64, 0),
        format_number(total as f64, 0),
    )))
}

/// Phase changes of all learners, each (episode, text) once, in the first learner's colour.
fn unique_marks<'a>(
    marks: impl Iterator<Item = (&'a [(usize, String)], RGBColor)>,
) -> Vec<(usize, String, RGBColor)> {
    let mut out: Vec<(usize, String, RGBColor)> = Vec::new();
    for (list, color) in marks {
        for (episode, text) in list {
            if !out.iter().any(|(e, t, _)| e == episode && t == text) {
                out.push((*episode, text.clone(), color));
            }
        }
    }
    out
}

fn draw_learning_curves<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    curves: &[Curve],
) -> Drawn
where
    DB::ErrorType: 'static,
{
    let episodes = curves
        .iter()
        .map(|c| c.rewards.len())
        .max()
        .unwrap_or(0)
        .max(1);
    let means: Vec<Vec<f64>> = curves
        .iter()
        .map(|c| rolling_mean(&c.rewards, WINDOW))
        .collect();
    let maxes: Vec<Vec<f64>> = curves
        .iter()
        .map(|c| rolling_max(&c.rewards, WINDOW))
        .collect();
    let raw: Vec<&[f64]> = curves.iter().map(|c| c.rewards.as_slice()).collect();
    let smooth: Vec<&[f64]> = means.iter().map(Vec::as_slice).collect();
    let peaks: Vec<&[f64]> = maxes.iter().map(Vec::as_slice).collect();
    let range = axis_range(&raw, &smooth, &peaks);
    let marks = unique_marks(
        curves
            .iter()
            .enumerate()
            .map(|(i, c)| (c.marks.as_slice(), PALETTE[i % PALETTE.len()])),
    );
    let lap_lanes: Vec<usize> = (0..curves.len())
        .filter(|&i| !curves[i].laps.is_empty())
        .collect();
    let mark_lane = u32::from(!marks.is_empty());
    let frame = frame(root, title, mark_lane + lap_lanes.len() as u32)?;
    let mut chart = axes(&frame.chart, episodes, &range, "return per episode")?;
    let clip = |v: f64| v.clamp(range.lo, range.hi);
    // Raw returns are the background: fainter when several learners share the chart.
    let raw_alpha = if curves.len() > 2 { 0.14 } else { 0.22 };
    for (i, curve) in curves.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let raw = curve.rewards.iter().map(|&v| clip(v)).enumerate();
        chart.draw_series(LineSeries::new(raw, color.mix(raw_alpha)))?;
    }
    for (i, _) in curves.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let max = maxes[i].iter().map(|&v| clip(v)).enumerate();
        chart.draw_series(LineSeries::new(max, color.mix(0.85).stroke_width(1)))?;
        let mean = means[i].iter().map(|&v| clip(v)).enumerate();
        chart.draw_series(LineSeries::new(mean, color.stroke_width(3)))?;
    }
    if frame.lane_count > 0 {
        let lanes = lane_axes(&frame, episodes)?;
        if !marks.is_empty() {
            draw_marks(&mut chart, &lanes, &range, &marks)?;
        }
        for (lane, &i) in lap_lanes.iter().enumerate() {
            draw_laps(
                &lanes,
                mark_lane + lane as u32,
                &curves[i].label,
                &curves[i].laps,
                PALETTE[i % PALETTE.len()],
            )?;
        }
    }
    let mut entries = Vec::new();
    for (i, curve) in curves.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        entries.push(Entry::Heading(curve.label.clone()));
        entries.push(Entry::Line {
            color: color.to_rgba(),
            width: 3,
            text: format!("mean of the last {WINDOW}"),
        });
        entries.push(Entry::Line {
            color: color.mix(0.85),
            width: 1,
            text: format!("max of the last {WINDOW}"),
        });
        entries.push(Entry::Line {
            color: color.mix(0.35),
            width: 1,
            text: "return of each episode".into(),
        });
        if let Some(&(episode, best)) = curve.laps.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
            entries.push(Entry::Dot {
                color: color.to_rgba(),
                text: format!(
                    "selection laps; best {} (ep. {})",
                    format_lap_time(best),
                    format_number(episode as f64, 0)
                ),
            });
        }
    }
    if !marks.is_empty() {
        entries.push(Entry::Note(
            "Dashed vertical lines: where the learner changes phase.".into(),
        ));
    }
    if lap_lanes.is_empty() {
        entries.push(Entry::Note("No selection lap was finished.".into()));
    } else {
        entries.push(Entry::Note(
            "Dots above the chart: finished selection laps from the grid, labelled with the lap time where the label fits.".into(),
        ));
    }
    let total = curves.iter().map(|c| c.rewards.len()).sum();
    entries.extend(cut_note(&range, total));
    draw_legend(&frame.legend, &entries)?;
    Ok(())
}

fn draw_seed_bands<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    learners: &[SeedCurves],
    band: Band,
) -> Drawn
where
    DB::ErrorType: 'static,
{
    let lines: Vec<_> = learners
        .iter()
        .map(|l| across_seeds(&l.seeds, band))
        .collect();
    let episodes = lines.iter().map(|l| l.0.len()).max().unwrap_or(0).max(1);
    let smooth: Vec<&[f64]> = lines
        .iter()
        .flat_map(|(m, l, h)| [m.as_slice(), l.as_slice(), h.as_slice()])
        .collect();
    let range = axis_range(&[], &smooth, &[]);
    let marks = unique_marks(
        learners
            .iter()
            .enumerate()
            .map(|(i, l)| (l.marks.as_slice(), PALETTE[i % PALETTE.len()])),
    );
    let mark_lane = u32::from(!marks.is_empty());
    let frame = frame(root, title, mark_lane)?;
    let mut chart = axes(
        &frame.chart,
        episodes,
        &range,
        &format!("return per episode, mean of the last {WINDOW}"),
    )?;
    for (i, (_, low, high)) in lines.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let outline: Vec<(usize, f64)> = low
            .iter()
            .copied()
            .enumerate()
            .chain(high.iter().copied().enumerate().rev())
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            outline,
            color.mix(0.2).filled(),
        )))?;
    }
    for (i, (mean, _, _)) in lines.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart.draw_series(LineSeries::new(
            mean.iter().copied().enumerate(),
            color.stroke_width(3),
        ))?;
    }
    if !marks.is_empty() {
        let lanes = lane_axes(&frame, episodes)?;
        draw_marks(&mut chart, &lanes, &range, &marks)?;
    }
    let band_text = match band {
        Band::MinMax => "lowest to highest seed",
        Band::Interquartile => "interquartile range of the seeds",
    };
    let mut entries = Vec::new();
    for (i, learner) in learners.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let n = learner.seeds.len();
        entries.push(Entry::Heading(format!(
            "{} ({n} seed{})",
            learner.label,
            if n == 1 { "" } else { "s" }
        )));
        entries.push(Entry::Line {
            color: color.to_rgba(),
            width: 3,
            text: "mean over the seeds".into(),
        });
        entries.push(Entry::Shade {
            color: color.mix(0.2),
            text: band_text.into(),
        });
    }
    entries.push(Entry::Note(format!(
        "Each seed is first smoothed over its last {WINDOW} episodes."
    )));
    if !marks.is_empty() {
        entries.push(Entry::Note(
            "Dashed vertical lines: where the learner changes phase.".into(),
        ));
    }
    draw_legend(&frame.legend, &entries)?;
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn rolling_statistics_use_a_trailing_window() {
        let v = [1.0, 3.0, 2.0, 8.0, 0.0];
        assert_eq!(rolling_mean(&v, 2), vec![1.0, 2.0, 2.5, 5.0, 4.0]);
        assert_eq!(rolling_max(&v, 2), vec![1.0, 3.0, 3.0, 8.0, 8.0]);
        assert_eq!(rolling_max(&v, 30), vec![1.0, 3.0, 3.0, 8.0, 8.0]);
    }

    #[test]
    fn numbers_have_thousands_separators_and_no_stray_decimals() {
        assert_eq!(format_number(12500.0, 0), "12,500");
        assert_eq!(format_number(-3000.0, 0), "−3,000");
        assert_eq!(format_number(1234567.0, 0), "1,234,567");
        assert_eq!(format_number(999.0, 0), "999");
        assert_eq!(format_number(0.25, 2), "0.25");
        assert_eq!(format_number(-0.0001, 0), "0");
        assert_eq!(tick_decimals(30_000.0), 0);
        assert_eq!(tick_decimals(10.0), 0);
        assert_eq!(tick_decimals(2.0), 1);
        assert_eq!(tick_decimals(0.2), 2);
    }

    #[test]
    fn a_single_outlier_does_not_set_the_range_and_is_counted() {
        let mut v: Vec<f64> = (0..200).map(|i| f64::from(i % 50)).collect();
        v[120] = 10_000.0;
        let max = rolling_max(&v, WINDOW);
        let range = axis_range(&[&v], &[], &[&max]);
        assert!(range.hi < 60.0, "{range:?}");
        assert!(range.lo <= 0.0 && range.lo > -5.0, "{range:?}");
        assert_eq!(range.cut, 1);
        assert_eq!(range.cut_extremes, Some((10_000.0, 10_000.0)));
        // Without the outlier everything fits and nothing is cut.
        v[120] = 49.0;
        let range = axis_range(&[&v], &[], &[&max]);
        assert!(range.hi >= 49.0);
        assert_eq!(range.cut, 0);
        // The smooth lines always fit, however far out.
        let range = axis_range(&[&v], &[&[-500.0]], &[]);
        assert!(range.lo < -500.0);
    }

    #[test]
    fn labels_that_would_overlap_go_to_another_row_or_are_left_out() {
        let label = |x, priority| Label {
            x,
            width: 40,
            text: String::new(),
            priority,
        };
        let labels = [label(0, 2), label(20, 0), label(30, 1), label(100, 3)];
        let placed = place_labels(&labels, 2);
        // The first priority takes row 0; the next overlapping one row 1; the third
        // overlaps both and is left out; the far one fits in row 0.
        assert_eq!(placed, vec![None, Some(0), Some(1), Some(0)]);
    }

    #[test]
    fn bands_span_the_seeds() {
        let seeds = vec![vec![0.0; 40], vec![10.0; 40], vec![20.0; 30]];
        let (mean, low, high) = across_seeds(&seeds, Band::MinMax);
        assert_eq!(mean.len(), 40);
        assert_eq!((mean[0], low[0], high[0]), (10.0, 0.0, 20.0));
        // Beyond the short seed: the two that reached it.
        assert_eq!((mean[35], low[35], high[35]), (5.0, 0.0, 10.0));
        let (_, low, high) = across_seeds(&seeds, Band::Interquartile);
        assert_eq!((low[0], high[0]), (5.0, 15.0));
    }

    /// The picture's pixels as RGB rows.
    pub(crate) fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb, "{path:?}");
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    fn curve() -> Curve {
        Curve {
            label: "ERL".into(),
            rewards: (0..300).map(|i| f64::from(i * i)).collect(),
            marks: vec![(100, "NEAT → DDPG".into())],
            laps: vec![(150, 188.03), (160, 187.5), (250, 170.0)],
        }
    }

    /// The text comes from the embedded font, never from a system lookup, so a machine
    /// without fonts (run it with `FONTCONFIG_FILE=/dev/null`) still gets a title: dark
    /// pixels in the band at the top of the picture where the title is centred. With
    /// plotters' `ttf` text and no font, drawing failed ("No such font: sans-serif").
    #[test]
    fn draws_text_with_no_system_font() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("curve.png");
        learning_curves(&path, "Learning curve with embedded text", &[curve()]).unwrap();
        let (w, h, px) = read_png(&path);
        assert_eq!((w, h), SIZE);
        let dark_in = |x0: u32, x1: u32, y0: u32, y1: u32| {
            (y0..y1)
                .flat_map(|y| (x0..x1).map(move |x| (x, y)))
                .filter(|&(x, y)| {
                    let i = ((y * w + x) * 3) as usize;
                    px[i..i + 3].iter().all(|&c| c < 100)
                })
                .count()
        };
        let title = dark_in(w / 2 - 200, w / 2 + 200, 0, 36);
        assert!(title > 300, "{title} dark pixels in the title band");
        // The corners of the title band stay white: the text is where the title is.
        assert_eq!(dark_in(0, 100, 0, 36), 0);
    }

    #[test]
    fn writes_seed_bands() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bands.png");
        let learner = SeedCurves {
            label: "DDPG".into(),
            seeds: (0..3)
                .map(|s| (0..200).map(|i| f64::from(i * (s + 1))).collect())
                .collect(),
            marks: vec![],
        };
        seed_bands(&path, "bands", &[learner], Band::MinMax).unwrap();
        let (w, h, px) = read_png(&path);
        assert_eq!((w, h), SIZE);
        // The band's pale blue fills pixels (neither white nor grey).
        let shaded = px
            .chunks(3)
            .filter(|p| p[2] > 200 && p[0] < 230 && p[0] > 150 && p[2] > p[0] + 15)
            .count();
        assert!(shaded > 2_000, "{shaded} shaded pixels");
    }
}
