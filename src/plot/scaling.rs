//! A cost against a size, both on logarithmic axes: how a step's time grows with the rule
//! base (`cargo bench --bench hfriq -- step_cost`, drawn by `examples/step_cost_plot.rs`).

use super::PlotError;
use super::style::{
    Axis, BLUE, Entry, Frame, GREY, INK, ORANGE, Show, Swatch, VERMILION, heading, heading_height, render,
};
use plotters::style::Color;

/// One measured series: its name and its `(size, cost)` points, sizes increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingSeries<'a> {
    /// What was measured (`one learning step`).
    pub name: &'a str,
    /// `(size, cost)`, both positive.
    pub points: &'a [(f64, f64)],
}

const WIDTH: f64 = 760.0;
const HEIGHT: f64 = 520.0;

/// The series as lines with markers over log-log axes, with a dashed line of slope one
/// through each series' first point: where a series climbs above its line, the cost grows
/// faster than the size.
///
/// # Errors
/// [`PlotError::NoData`] when no series has a point with a positive size and cost.
///
/// # Examples
/// ```
/// use hfriq::plot::{ScalingSeries, scaling_svg};
/// let points = [(100.0, 2.2), (1000.0, 19.4), (10000.0, 151.0)];
/// let series = [ScalingSeries { name: "one step", points: &points }];
/// let svg = scaling_svg("Step cost", &["Mountain car".to_string()], "rules", "µs a step", &series).unwrap();
/// assert!(svg.contains("one step") && svg.contains("rules"));
/// ```
pub fn scaling_svg(
    title: &str,
    notes: &[String],
    x_label: &str,
    y_label: &str,
    series: &[ScalingSeries<'_>],
) -> Result<String, PlotError> {
    let usable = |&(x, y): &(f64, f64)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite();
    let series: Vec<(&str, Vec<(f64, f64)>)> = series
        .iter()
        .map(|s| (s.name, s.points.iter().copied().filter(usable).collect::<Vec<_>>()))
        .filter(|(_, p)| !p.is_empty())
        .collect();
    if series.is_empty() {
        return Err(PlotError::NoData("no point with a positive size and cost".into()));
    }
    let all = || series.iter().flat_map(|(_, p)| p.iter());
    let min = |f: fn(&(f64, f64)) -> f64| all().map(f).fold(f64::INFINITY, f64::min);
    let max = |f: fn(&(f64, f64)) -> f64| all().map(f).fold(0.0, f64::max);
    let (x_lo, x_hi) = (min(|p| p.0), max(|p| p.0));
    // The slope-one lines reach the largest size from each first point.
    let linear_hi = series.iter().map(|(_, p)| p[0].1 * x_hi / p[0].0).fold(0.0, f64::max);
    let (y_lo, y_hi) = (min(|p| p.1) / 1.5, max(|p| p.1).max(linear_hi) * 1.5);
    let colours = [BLUE, VERMILION, ORANGE, GREY];
    let mut entries: Vec<Entry> = series
        .iter()
        .enumerate()
        .map(|(k, (name, _))| Entry::new(Swatch::Line(colours[k % colours.len()], 2), *name))
        .collect();
    entries.push(Entry::new(Swatch::Dashed(INK), "cost in proportion to size (slope one)"));
    let header = heading_height(notes.len()) + 34.0;
    render((WIDTH as u32, (header + HEIGHT) as u32), |canvas| {
        let top = heading(canvas, title, notes)?;
        let top = canvas.legend_rows(&entries, (20.0, top), WIDTH - 40.0)? + 12.0;
        let frame = Frame {
            x0: 90.0,
            y0: top,
            x1: WIDTH - 30.0,
            y1: top + HEIGHT - 70.0,
            x: Axis::log10(x_lo / 1.3, x_hi * 1.3, x_label),
            y: Axis::log10(y_lo, y_hi, y_label),
        };
        frame.grid(canvas)?;
        for (k, (_, points)) in series.iter().enumerate() {
            let colour = colours[k % colours.len()];
            let (x0, c0) = points[0];
            canvas.dashed(frame.px(x0, c0), frame.px(x_hi, c0 * x_hi / x0), INK.mix(0.6), 1)?;
            let line: Vec<(f64, f64)> = points.iter().map(|&(x, y)| frame.px(x, y)).collect();
            canvas.line(&line, colour.into(), 2)?;
            for &p in &line {
                canvas.fill_rect((p.0 - 3.0, p.1 - 3.0), (p.0 + 3.0, p.1 + 3.0), colour.into())?;
            }
        }
        frame.axes(canvas, Show::ALL)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_needs_a_usable_point_and_names_every_series() {
        let none = [ScalingSeries { name: "empty", points: &[(0.0, 1.0), (10.0, f64::NAN)] }];
        assert!(matches!(scaling_svg("t", &[], "x", "y", &none), Err(PlotError::NoData(_))));
        let (a, b) = ([(10.0, 1.0), (100.0, 12.0)], [(10.0, 3.0)]);
        let two = [ScalingSeries { name: "first", points: &a }, ScalingSeries { name: "second", points: &b }];
        let svg = scaling_svg("t", &[], "rules", "µs", &two).unwrap();
        assert!(svg.contains("first") && svg.contains("second") && svg.contains("slope one"));
    }
}
