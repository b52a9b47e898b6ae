//! Learning curves as PNG (thesis Figures 16, 18, 22, 23): reward per episode, its
//! rolling average and the maximum over the last 30 episodes.

use std::path::Path;

use plotters::prelude::*;

/// Episodes in the rolling average and the rolling maximum (thesis §4.1: "the last thirty").
pub const WINDOW: usize = 30;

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

const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
];

/// Draws the curves on one chart: faint raw rewards, the rolling mean (solid) and the
/// rolling maximum (dashed-looking thin line) per learner, the marks and the lap dots.
pub fn learning_curves(
    path: &Path,
    title: &str,
    curves: &[Curve],
) -> Result<(), Box<dyn std::error::Error>> {
    let episodes = curves
        .iter()
        .map(|c| c.rewards.len())
        .max()
        .unwrap_or(0)
        .max(1);
    // The axis spans the rolling curves, not the raw rewards: a single disastrous or
    // lucky episode would otherwise flatten every curve into a line (raw values beyond
    // it are clipped at the frame).
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| {
            rolling_mean(&c.rewards, WINDOW)
                .into_iter()
                .chain(rolling_max(&c.rewards, WINDOW))
        })
        .filter(|v| v.is_finite())
        .fold((0.0_f64, 1.0_f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 28))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(0..episodes, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("episode")
        .y_desc("reward per episode")
        .draw()?;
    for (i, curve) in curves.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let raw = curve.rewards.iter().map(|v| v.clamp(lo, hi)).enumerate();
        chart.draw_series(LineSeries::new(raw, color.mix(0.18)))?;
        let mean = rolling_mean(&curve.rewards, WINDOW).into_iter().enumerate();
        chart
            .draw_series(LineSeries::new(mean, color.stroke_width(3)))?
            .label(format!("{} (mean of {WINDOW})", curve.label))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3))
            });
        let max = rolling_max(&curve.rewards, WINDOW).into_iter().enumerate();
        chart
            .draw_series(LineSeries::new(max, color.mix(0.7).stroke_width(1)))?
            .label(format!("{} (max of {WINDOW})", curve.label))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.mix(0.7)));
        // Each learner's marks in its colour, its labels on their own row.
        let label_y = hi - (hi - lo) * 0.04 * (i as f64 + 0.5);
        for (episode, text) in &curve.marks {
            chart.draw_series(LineSeries::new(
                [(*episode, lo), (*episode, hi)],
                color.mix(0.6),
            ))?;
            chart.draw_series(std::iter::once(Text::new(
                text.clone(),
                (*episode, label_y),
                ("sans-serif", 14).into_font().color(&color),
            )))?;
        }
        // Lap dots on their own row below the labels, each with its time.
        let lap_y = hi - (hi - lo) * 0.04 * ((curves.len() + i) as f64 + 0.5);
        for &(episode, seconds) in &curve.laps {
            chart.draw_series(std::iter::once(Circle::new(
                (episode, lap_y),
                4,
                color.filled(),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                crate::laptimes::format_lap_time(seconds),
                (episode, lap_y),
                ("sans-serif", 12).into_font().color(&color),
            )))?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rolling_statistics_use_a_trailing_window() {
        let v = [1.0, 3.0, 2.0, 8.0, 0.0];
        assert_eq!(rolling_mean(&v, 2), vec![1.0, 2.0, 2.5, 5.0, 4.0]);
        assert_eq!(rolling_max(&v, 2), vec![1.0, 3.0, 3.0, 8.0, 8.0]);
        assert_eq!(rolling_max(&v, 30), vec![1.0, 3.0, 3.0, 8.0, 8.0]);
    }

    #[test]
    fn writes_a_png() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("curve.png");
        let curve = Curve {
            label: "ERL".into(),
            rewards: (0..100).map(|i| (i * i) as f64).collect(),
            marks: vec![(40, "NEAT → DDPG".into())],
            laps: vec![(60, 188.03)],
        };
        learning_curves(&path, "test", &[curve]).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert!(bytes.len() > 5_000, "a chart, not an empty image");
    }
}
