//! The validation plot: where each injected expert rule was injected and where it ended, by
//! fate (confirmed, unverified, corrected, merged), in the plane of the two state dimensions in which the
//! rules moved most, with a table of the fates and how far each rule moved.

use super::PlotError;
use super::style::{
    Axis, Canvas, Entry, Frame, INK, MUTED, Marker, Rect, SMALL, Show, Swatch, action_colours, axis_label, fit,
    heading, padded, render, text_height, value_name,
};
use crate::knowledge::{ExpertFate, Fate, MOVED_RATE, report_summary};
use crate::rules::{Dimension, RuleBase};
use plotters::style::text_anchor::HPos;
use plotters::style::{Color, RGBColor};

/// The two state dimensions in which the injected rules of `rows` moved most: the largest
/// sums over the rules of each coordinate's shift as a share of its range (the first two
/// state dimensions when nothing moved). `dimensions` are the rule base's (the last is the
/// action, never chosen).
///
/// # Examples
/// ```
/// use hfriq::knowledge::{ExpertFate, Fate};
/// use hfriq::plot::most_moved_dimensions;
/// use hfriq::rules::{Dimension, RuleId};
/// let dims = [Dimension::new("cos_theta", -1.0, 1.0), Dimension::new("sin_theta", -1.0, 1.0),
///             Dimension::new("velocity", -8.0, 8.0), Dimension::new("torque", -2.0, 2.0)];
/// let row = ExpertFate { number: 1, id: RuleId(9), original: vec![1.0, 0.0, 0.0, 2.0],
///     tuned: vec![1.0, 0.01, 1.5, 2.0], tuned_action: 2.0, moved: 0.1, final_q: 10.0,
///     greedy_action: 2.0, fate: Fate::Corrected { moved: true, prefers: None } };
/// assert_eq!(most_moved_dimensions(&[row], &dims), (2, 1));
/// ```
pub fn most_moved_dimensions(rows: &[ExpertFate], dimensions: &[Dimension]) -> (usize, usize) {
    let states = dimensions.len().saturating_sub(1);
    let mut moved: Vec<(usize, f64)> = (0..states)
        .map(|k| {
            let length = dimensions[k].length();
            let shift = |r: &ExpertFate| match (r.tuned.get(k), r.original.get(k)) {
                (Some(t), Some(o)) => (t - o).abs() / length,
                _ => 0.0,
            };
            let sum = rows.iter().map(shift).sum::<f64>();
            (k, if sum.is_finite() { sum } else { 0.0 })
        })
        .collect();
    // Largest first; ties (nothing moved) keep the dimensions' order.
    moved.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    match moved.as_slice() {
        [(a, _), (b, _), ..] => (*a, *b),
        _ => (0, 1),
    }
}

/// How each fate ends its rule's track.
fn fate_marker(fate: &Fate) -> (Marker, bool) {
    match fate {
        Fate::Confirmed => (Marker::Circle, true),
        Fate::Unverified { .. } => (Marker::Square, true),
        Fate::Corrected { .. } => (Marker::Triangle, true),
        Fate::Merged { .. } => (Marker::Cross, false),
    }
}

const WIDTH: f64 = 1000.0;
const FRAME_LEFT: f64 = 92.0;
const FRAME_RIGHT: f64 = 600.0;
const SIDE_X: f64 = 632.0;
const SIDE_WIDTH: f64 = WIDTH - SIDE_X - 14.0;
/// Rules injected at one place are drawn this many pixels apart (their rings touch).
const DODGE: f64 = 14.0;
/// Rules injected closer than this (pixels) count as at one place.
const SAME_PLACE: f64 = 13.0;

/// The validation plot of the report `rows` of `base`: in the plane of the state dimensions
/// `axes` (see [`most_moved_dimensions`]), each injected rule's place of injection (a ring
/// in its action's colour), a line to where it ended when it moved, and its fate there (a
/// dot if confirmed, a square if unverified, a triangle if corrected, a cross where it was merged, with a dotted
/// line to the rule it went into); rules injected at one state are drawn side by side. A
/// table beside it gives each rule's fate and its largest move in % of a range; `env` names
/// the units.
///
/// # Errors
/// [`PlotError::NoData`] without rows; [`PlotError::SameDimension`] or
/// [`PlotError::TooFewDimensions`] for axes that are not two state dimensions.
pub fn validation_svg(
    rows: &[ExpertFate],
    base: &RuleBase,
    actions: &[f64],
    axes: (usize, usize),
    env: &str,
    title: &str,
) -> Result<String, PlotError> {
    let dims = base.dimensions();
    let n = dims.len();
    let (kx, ky) = axes;
    if rows.is_empty() {
        return Err(PlotError::NoData("the rule base has no injected expert rules".into()));
    }
    if kx + 1 >= n || ky + 1 >= n {
        return Err(PlotError::TooFewDimensions { found: n.saturating_sub(1) });
    }
    if kx == ky {
        return Err(PlotError::SameDimension { name: dims[kx].name.clone() });
    }
    if let Some(r) = rows.iter().find(|r| r.original.len() != n || r.tuned.len() != n) {
        return Err(PlotError::NoData(format!(
            "R#{} has {} coordinates where the rule base has {n} dimensions",
            r.number,
            r.original.len()
        )));
    }
    let action_dim = &dims[n - 1];
    let palette = action_colours(actions.len());
    let colour_of = |a: f64| {
        let nearest = (0..actions.len()).min_by(|&i, &j| (actions[i] - a).abs().total_cmp(&(actions[j] - a).abs()));
        nearest.map_or(INK, |i| palette[i])
    };
    let term = |a: f64| match action_dim.term_of(a) {
        Some((t, true)) => t.name.clone(),
        _ => value_name(action_dim, a),
    };
    let line = text_height(SMALL) + 3.0;
    let table_rows = rows.len() as f64 + 4.0;
    let side = 2.0 * 22.0 + (actions.len() + 6) as f64 * (text_height(SMALL) + 5.0) + table_rows * line + 90.0;
    let height = (130.0 + side).max(660.0);
    let (mx, my) = most_moved_dimensions(rows, dims);
    let how =
        if (mx, my) == axes || (my, mx) == axes { "the dimensions in which the rules moved most" } else { "as asked" };
    let lines = [
        format!("{} × {}, {how}; {}", dims[kx].name, dims[ky].name, report_summary(rows)),
        format!(
            "A rule counts as moved when a coordinate left 1/{MOVED_RATE} ({:.1} %) of its range around where it was injected.",
            100.0 / MOVED_RATE
        ),
    ];
    render((WIDTH as u32, height.ceil() as u32), |canvas| {
        let top = heading(canvas, title, &lines)?;
        let (dx, dy) = (&dims[kx], &dims[ky]);
        let (xl, xh) = padded(dx.lo, dx.hi, 0.04);
        let (yl, yh) = padded(dy.lo, dy.hi, 0.04);
        let frame = Frame {
            x0: FRAME_LEFT,
            y0: top + 8.0,
            x1: FRAME_RIGHT,
            y1: canvas.height - 64.0,
            x: Axis::continuous(xl, xh, axis_label(env, &dx.name), 8),
            y: Axis::continuous(yl, yh, axis_label(env, &dy.name), 8),
        };
        frame.grid(canvas)?;
        let (a, b) = (frame.px(dx.lo, dy.lo), frame.px(dx.hi, dy.hi));
        canvas.stroke_rect((a.0, b.1), (b.0, a.1), MUTED.mix(0.9), 1)?;
        frame.axes(canvas, Show::ALL)?;
        let (tracks, groups) = tracks(rows, &frame, kx, ky);
        let mut obstacles = Vec::new();
        for (row, t) in rows.iter().zip(&tracks) {
            let c = colour_of(row.original[n - 1]);
            if let Fate::Merged { into, .. } = row.fate
                && let Some(i) = base.index_of(into)
            {
                let to = frame.px(base.coordinate(i, kx), base.coordinate(i, ky));
                canvas.dashed(t.end, to, MUTED.mix(0.9), 1)?;
            }
            if distance(t.start, t.end) > 2.0 {
                canvas.line(&[t.start, t.end], c.into(), 2)?;
            }
            canvas.marker(Marker::Circle, t.start, 6.5, None, c)?;
            let (shape, filled) = fate_marker(&row.fate);
            canvas.marker(shape, t.end, 3.5, filled.then_some(c), c)?;
            obstacles.push(Rect::around(t.start, 8.0));
            obstacles.push(Rect::around(t.end, 6.0));
        }
        let mut left_out = 0;
        for group in &groups {
            let mut numbers: Vec<usize> = group.iter().map(|&i| rows[i].number).collect();
            numbers.sort_unstable();
            let numbers: Vec<String> = numbers.iter().map(usize::to_string).collect();
            let text = format!("R#{}", numbers.join(", "));
            let (x0, x1) = group.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                (lo.min(tracks[i].start.0), hi.max(tracks[i].start.0))
            });
            let anchor = ((x0 + x1) / 2.0, tracks[group[0]].start.1);
            let bounds = frame.bounds();
            if !canvas.place_label(&text, SMALL, anchor, &obstacles, &bounds, INK)? {
                left_out += 1;
            }
        }
        side_panel(canvas, rows, dims, actions, &palette, &term, top + 8.0, left_out)
    })
}

/// Where a rule's track starts and ends on the canvas.
#[derive(Debug, Clone, Copy)]
struct Track {
    start: (f64, f64),
    end: (f64, f64),
}

fn distance(a: (f64, f64), b: (f64, f64)) -> f64 {
    ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
}

/// The tracks of the rules, and the groups of rules injected at one place, whose tracks are
/// set side by side around the group's middle.
fn tracks(rows: &[ExpertFate], frame: &Frame, kx: usize, ky: usize) -> (Vec<Track>, Vec<Vec<usize>>) {
    let mut tracks: Vec<Track> = rows
        .iter()
        .map(|r| Track { start: frame.px(r.original[kx], r.original[ky]), end: frame.px(r.tuned[kx], r.tuned[ky]) })
        .collect();
    let groups = groups(&tracks);
    for group in &groups {
        let m = group.len() as f64;
        let middle = group.iter().map(|&i| tracks[i].start.0).sum::<f64>() / m;
        for (k, &i) in group.iter().enumerate() {
            let shift = middle + (k as f64 - (m - 1.0) / 2.0) * DODGE - tracks[i].start.0;
            tracks[i].start.0 += shift;
            tracks[i].end.0 += shift;
        }
    }
    (tracks, groups)
}

/// The tracks in groups that start at one place (within [`SAME_PLACE`] pixels of the
/// group's first), each group in the order of the starts along x.
fn groups(tracks: &[Track]) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for i in 0..tracks.len() {
        let near = |g: &Vec<usize>| distance(tracks[i].start, tracks[g[0]].start) < SAME_PLACE;
        match groups.iter_mut().find(|g| near(g)) {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    for g in &mut groups {
        g.sort_by(|&a, &b| tracks[a].start.0.total_cmp(&tracks[b].start.0).then(a.cmp(&b)));
    }
    groups
}

/// The legend (actions, fates, lines) and the table of fates beside the plot.
#[allow(clippy::too_many_arguments)]
fn side_panel(
    canvas: &mut Canvas<'_>,
    rows: &[ExpertFate],
    dims: &[Dimension],
    actions: &[f64],
    palette: &[RGBColor],
    term: &dyn Fn(f64) -> String,
    top: f64,
    left_out: usize,
) -> Result<(), PlotError> {
    let action_dim = &dims[dims.len() - 1];
    let entries: Vec<Entry> = actions
        .iter()
        .zip(palette)
        .map(|(&a, &c)| Entry::new(Swatch::Marker(Marker::Circle, Some(c), c), value_name(action_dim, a)))
        .collect();
    let y =
        canvas.legend_column(Some(&format!("injected {}", action_dim.name)), &entries, (SIDE_X, top), SIDE_WIDTH)?;
    let marks = [
        Entry::new(Swatch::Marker(Marker::Circle, None, INK), "where it was injected"),
        Entry::new(Swatch::Line(INK, 2), "moved to where it ended"),
        Entry::new(Swatch::Marker(Marker::Circle, Some(INK), INK), "confirmed"),
        Entry::new(Swatch::Marker(Marker::Square, Some(INK), INK), "unverified (on its own word)"),
        Entry::new(Swatch::Marker(Marker::Triangle, Some(INK), INK), "corrected"),
        Entry::new(Swatch::Marker(Marker::Cross, None, INK), "merged (where it was merged)"),
        Entry::new(Swatch::Dashed(MUTED), "into the rule it went into"),
    ];
    let note = "rules injected at one place are set side by side";
    let y = canvas.legend_column(Some("fate"), &marks, (SIDE_X, y + 10.0), SIDE_WIDTH)?;
    let y = y + text_height(SMALL) / 2.0 + 2.0;
    canvas.text(&fit(note, SMALL, SIDE_WIDTH), (SIDE_X, y), SMALL, HPos::Left, MUTED)?;
    let line = text_height(SMALL) + 3.0;
    let (c1, c2, c3) = (SIDE_X, SIDE_X + 40.0, SIDE_X + SIDE_WIDTH - 112.0);
    let mut y = y + 26.0;
    canvas.styled("R#", (c1, y), SMALL, HPos::Left, INK, true)?;
    canvas.styled("fate", (c2, y), SMALL, HPos::Left, INK, true)?;
    canvas.styled("largest move", (c3, y), SMALL, HPos::Left, INK, true)?;
    canvas.line(&[(c1, y + line / 2.0), (SIDE_X + SIDE_WIDTH, y + line / 2.0)], MUTED.into(), 1)?;
    y += line + 2.0;
    for r in rows {
        let (k, share) = r.largest_move(dims);
        let moved = if share < 0.005 { "0".to_string() } else { format!("{share:.2} % {}", dims[k].name) };
        canvas.text(&r.number.to_string(), (c1, y), SMALL, HPos::Left, INK)?;
        canvas.text(&fit(&r.fate.describe(term), SMALL, c3 - c2 - 6.0), (c2, y), SMALL, HPos::Left, INK)?;
        canvas.text(&fit(&moved, SMALL, SIDE_X + SIDE_WIDTH - c3), (c3, y), SMALL, HPos::Left, INK)?;
        y += line;
    }
    y += 6.0;
    let mut notes =
        vec!["largest move: the largest shift of one".to_string(), "coordinate, in % of its range".to_string()];
    if left_out > 0 {
        notes.push(format!("{left_out} label(s) left out of the plot for lack of room"));
    }
    for note in notes {
        canvas.text(&fit(&note, SMALL, SIDE_WIDTH), (SIDE_X, y), SMALL, HPos::Left, MUTED)?;
        y += line;
    }
    Ok(())
}

/// The validation report of a rule base's injected expert rules, in its three files: the
/// Markdown table, its CSV, and the plot in the plane of the two state dimensions in which
/// the rules moved most. `hfriq train --report`, `hfriq report` and Python's
/// `Agent.write_report` all write this.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    /// One row per injected expert rule.
    pub rows: Vec<ExpertFate>,
    /// The report as Markdown.
    pub markdown: String,
    /// Its rows as CSV.
    pub csv: String,
    /// The validation plot.
    pub svg: String,
}

impl ValidationReport {
    /// The report of `base` (interpolated by `five`, with the action set `actions`) of the
    /// environment `env`, titled `title`.
    ///
    /// # Errors
    /// [`PlotError::NoData`] for a rule base with no injected expert rules;
    /// [`PlotError::Interpolation`] when the rule base cannot be evaluated.
    pub fn of(
        base: &RuleBase,
        five: &crate::fri::Five,
        actions: &[f64],
        env: &str,
        title: &str,
    ) -> Result<Self, PlotError> {
        let rows = crate::knowledge::validation_report(base, five, actions)?;
        if rows.is_empty() {
            return Err(PlotError::NoData("the rule base has no injected expert rules to report on".into()));
        }
        let names: Vec<String> = base.dimensions().iter().map(|d| d.name.clone()).collect();
        let axes = most_moved_dimensions(&rows, base.dimensions());
        let svg = validation_svg(&rows, base, actions, axes, env, title)?;
        let markdown = crate::knowledge::report_markdown(&rows, base.dimensions(), title);
        let csv = crate::knowledge::report_csv(&rows, &names);
        Ok(Self { rows, markdown, csv, svg })
    }

    /// The files a report written to `out` takes: the Markdown there, and its CSV and SVG
    /// beside it (`.csv`, `.svg`).
    pub fn files(out: &std::path::Path) -> [std::path::PathBuf; 3] {
        [out.to_path_buf(), out.with_extension("csv"), out.with_extension("svg")]
    }

    /// Write the Markdown to `out` and the CSV and SVG beside it ([`ValidationReport::files`]),
    /// each atomically.
    ///
    /// # Errors
    /// The first write that fails, naming its file; an `out` that is one of its own siblings,
    /// ending in `.csv` or `.svg` (`InvalidInput`).
    pub fn write(&self, out: &std::path::Path) -> Result<(), (std::path::PathBuf, std::io::Error)> {
        let [markdown, csv, svg] = Self::files(out);
        // The CSV or SVG would be written over the Markdown.
        if csv == markdown || svg == markdown {
            let reason = "the report's Markdown goes here, its CSV and SVG beside it: name a .md file";
            return Err((markdown, std::io::Error::new(std::io::ErrorKind::InvalidInput, reason)));
        }
        for (path, text) in [(markdown, &self.markdown), (csv, &self.csv), (svg, &self.svg)] {
            crate::write_atomic(&path, text.as_bytes()).map_err(|e| (path, e))?;
        }
        Ok(())
    }
}
