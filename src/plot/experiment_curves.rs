//! An experiment's learning curves: a small panel per case, the cases of one group (I, II.x,
//! III.x) in one row, the median and inter-quartile band of steps per episode over its runs.

use super::PlotError;
use super::style::{
    Axis, BLUE, BOLD, Canvas, Entry, Frame, INK, LABEL, MUTED, SMALL, Show, Swatch, VERMILION, fit, heading,
    heading_height, render, text_height, text_width,
};
use crate::stats::quantile;
use plotters::style::Color;
use plotters::style::text_anchor::HPos;

/// One run's curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunCurve<'a> {
    /// Steps of every episode.
    pub steps: &'a [usize],
    /// Whether its stop test passed (its last episode is its converged policy's).
    pub converged: bool,
}

/// The runs of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseCurves<'a> {
    /// The case's label (`I`, `II.a`, … or a sweep point).
    pub case: &'a str,
    /// Its runs.
    pub runs: Vec<RunCurve<'a>>,
    /// The paper's episodes for the case, where it has a figure.
    pub paper_episodes: Option<f64>,
}

/// Panels per row at most.
const COLUMNS: usize = 4;
const WIDTH: f64 = 1100.0;
const ROW_HEIGHT: f64 = 200.0;

/// The cases in rows: by the part of the label before its first `.` (`I`, `II`, `III`) when
/// every label is a short `GROUP` or `GROUP.x`, otherwise in order; at most four a row. A
/// control `GROUP.0` (Table 1's II.0, no knowledge) sits beside the case before it (case I).
fn rows<'c, 'a>(cases: &'c [CaseCurves<'a>]) -> Vec<Vec<&'c CaseCurves<'a>>> {
    let short = |c: &str| c.len() <= 12 && c.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '.');
    let mut rows: Vec<Vec<&CaseCurves>> = Vec::new();
    if cases.iter().all(|c| short(c.case)) {
        let group = |c: &str| c.split('.').next().unwrap_or_default().to_string();
        for c in cases {
            match rows.last_mut() {
                Some(row) if (group(row[0].case) == group(c.case) || c.case.ends_with(".0")) && row.len() < COLUMNS => {
                    row.push(c);
                }
                _ => rows.push(vec![c]),
            }
        }
    } else {
        rows = cases.chunks(COLUMNS).map(|chunk| chunk.iter().collect()).collect();
    }
    rows
}

/// The panel names of the cases: for sweep points (`key=value,key=value`) the settings that
/// differ between the cases, with the settings every case shares; other labels as they are.
fn names(cases: &[CaseCurves<'_>]) -> (Vec<String>, Vec<String>) {
    if !cases.iter().any(|c| c.case.contains('=')) {
        return (cases.iter().map(|c| c.case.to_string()).collect(), Vec::new());
    }
    let parts: Vec<Vec<&str>> = cases.iter().map(|c| settings(c.case)).collect();
    let shared: Vec<String> =
        parts[0].iter().filter(|p| parts.iter().all(|q| q.contains(p))).map(|p| (*p).to_string()).collect();
    let names = parts
        .iter()
        .zip(cases)
        .map(|(p, c)| {
            let own: Vec<&str> = p.iter().copied().filter(|x| !shared.iter().any(|s| s == x)).collect();
            if own.is_empty() { c.case.to_string() } else { own.join(", ") }
        })
        .collect();
    (names, shared)
}

/// A sweep point's `key=value` settings: the label split at the commas outside its JSON
/// values.
fn settings(label: &str) -> Vec<&str> {
    let (mut parts, mut depth, mut quoted, mut start) = (Vec::new(), 0i32, false, 0);
    let mut escaped = false;
    for (i, c) in label.char_indices() {
        match c {
            _ if escaped => escaped = false,
            '\\' if quoted => escaped = true,
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                parts.push(&label[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&label[start..]);
    parts
}

/// Steps per episode of each case's runs: the median and the inter-quartile band, a panel per
/// case with shared axes, the paper's episodes (a dashed line) where `paper_episodes` is
/// given, and a tick on the episode axis where each converged run stopped. A run that has
/// stopped counts at its last episode's steps from then on (its converged greedy policy, as
/// it would go on); the figure says so. The episode axis ends at the longest converged run
/// (or the paper's figure, if later); runs that did not converge are cut there, and the
/// figure says how far they went.
///
/// # Errors
/// [`PlotError::NoData`] when no case has a run with an episode.
///
/// # Examples
/// ```
/// use hfriq::plot::{CaseCurves, RunCurve, experiment_curves_svg};
/// let (a, b) = ([1000, 600, 300, 300], [1000, 1000, 500, 250, 250]);
/// let runs = vec![RunCurve { steps: &a, converged: true }, RunCurve { steps: &b, converged: true }];
/// let svg = experiment_curves_svg(&[CaseCurves { case: "I", runs, paper_episodes: Some(29.0) }], "Table 1").unwrap();
/// assert!(svg.contains("median") && svg.contains("inter-quartile"));
/// ```
pub fn experiment_curves_svg(cases: &[CaseCurves<'_>], title: &str) -> Result<String, PlotError> {
    let cases: Vec<CaseCurves> = cases
        .iter()
        .map(|c| CaseCurves { runs: c.runs.iter().filter(|r| !r.steps.is_empty()).copied().collect(), ..c.clone() })
        .filter(|c| !c.runs.is_empty())
        .collect();
    if cases.is_empty() {
        return Err(PlotError::NoData("no runs with episodes to draw".into()));
    }
    let all = || cases.iter().flat_map(|c| c.runs.iter());
    let longest = all().map(|r| r.steps.len()).max().unwrap_or(1);
    let converged = all().filter(|r| r.converged).map(|r| r.steps.len()).max();
    let paper = cases.iter().filter_map(|c| c.paper_episodes).fold(0.0, f64::max).ceil() as usize;
    let data_end = converged.unwrap_or(longest);
    let horizon = data_end.max(paper).max(2);
    let why = match converged {
        _ if horizon > data_end => "the paper's largest figure",
        Some(_) => "the longest converged run",
        None => "the longest run (none converged)",
    };
    let cut = all().filter(|r| r.steps.len() > horizon).count();
    let max_steps = all().flat_map(|r| r.steps[..r.steps.len().min(horizon)].iter()).copied().max().unwrap_or(1);
    let mut range = format!("Episodes up to {horizon}, {why}");
    if cut > 0 {
        let runs = if cut == 1 { "run" } else { "runs" };
        range.push_str(&format!("; {cut} {runs} that did not converge went on to episode {longest}, cut here"));
    }
    range.push('.');
    let (names, shared) = names(&cases);
    let mut notes = vec![
        "Steps per episode over each case's runs. A run that has stopped counts at its last episode's steps from then on (its converged greedy policy).".to_string(),
        range,
    ];
    if !shared.is_empty() {
        notes.push(format!("Every case: {}.", shared.join(", ")));
    }
    let layout = rows(&cases);
    let mut entries = vec![
        Entry::new(Swatch::Line(BLUE, 2), "median of the runs"),
        Entry::new(Swatch::Band(BLUE), "inter-quartile range (25–75 %)"),
        Entry::new(Swatch::Tick(INK), "where a converged run stopped (one tick a run)"),
    ];
    if cases.iter().any(|c| c.paper_episodes.is_some()) {
        entries.push(Entry::new(Swatch::Dashed(VERMILION), "the paper's episodes"));
    }
    // The heading and about a row of legend.
    let header = heading_height(notes.len()) + 34.0;
    let height = header + layout.len() as f64 * ROW_HEIGHT + 50.0;
    render((WIDTH as u32, height.ceil() as u32), |canvas| {
        let top = heading(canvas, title, &notes)?;
        let top = canvas.legend_rows(&entries, (20.0, top), WIDTH - 40.0)? + 8.0;
        let x = Axis::integer(1.0, horizon as f64, "episode", 5);
        let y = Axis::integer(0.0, max_steps as f64 * 1.05, "steps per episode", 4);
        let (left, right) = (72.0, WIDTH - 16.0);
        let cell = (right - left) / COLUMNS as f64;
        for (r, row) in layout.iter().enumerate() {
            for (c, case) in row.iter().enumerate() {
                let (cx, cy) = (left + c as f64 * cell, top + r as f64 * ROW_HEIGHT);
                let frame = Frame {
                    x0: cx + 44.0,
                    y0: cy + 24.0,
                    x1: cx + cell - 14.0,
                    y1: cy + ROW_HEIGHT - 34.0,
                    x: x.clone(),
                    y: y.clone(),
                };
                let name = &names[cases.iter().position(|k| k.case == case.case).unwrap_or(0)];
                panel(canvas, &frame, case, name, horizon)?;
            }
        }
        let bottom = top + layout.len() as f64 * ROW_HEIGHT;
        let label_y = bottom + 4.0 + text_height(LABEL) / 2.0;
        canvas.text("episode", ((left + right) / 2.0, label_y), LABEL, HPos::Center, INK)?;
        let mid = (top + bottom) / 2.0;
        canvas.vertical_text("steps per episode", (8.0 + text_height(LABEL) / 2.0, mid), LABEL, INK)?;
        Ok(())
    })
}

/// One case's panel.
fn panel(
    canvas: &mut Canvas<'_>,
    frame: &Frame,
    case: &CaseCurves<'_>,
    name: &str,
    horizon: usize,
) -> Result<(), PlotError> {
    let runs = &case.runs;
    let not_converged = runs.iter().filter(|r| !r.converged).count();
    let mut about = format!("{} run{}", runs.len(), if runs.len() == 1 { "" } else { "s" });
    if not_converged > 0 {
        about.push_str(&format!(", {not_converged} not converged"));
    }
    if let Some(p) = case.paper_episodes {
        about.push_str(&format!("; paper {p}"));
    }
    // The name gets what the rest leaves, but at least half the width.
    let width = frame.x1 - frame.x0 + 40.0;
    let room = (width - text_width(&about, SMALL) - 8.0).max(width / 2.0);
    let name = fit(name, LABEL, room / BOLD);
    let title_y = frame.y0 - 12.0;
    let b = canvas.styled(&name, (frame.x0 - 40.0, title_y), LABEL, HPos::Left, INK, true)?;
    let rest = fit(&about, SMALL, frame.x1 - b.x1 - 8.0);
    if text_width(&rest, SMALL) > text_width("…", SMALL) {
        canvas.text(&rest, (b.x1 + 8.0, title_y), SMALL, HPos::Left, MUTED)?;
    }
    frame.grid(canvas)?;
    let (mut low, mut median, mut high) = (Vec::new(), Vec::new(), Vec::new());
    let mut at = Vec::with_capacity(runs.len());
    for e in 0..horizon {
        at.clear();
        at.extend(runs.iter().map(|r| r.steps[e.min(r.steps.len() - 1)] as f64));
        at.sort_by(f64::total_cmp);
        let x = (e + 1) as f64;
        low.push(frame.px(x, quantile(&at, 0.25)));
        median.push(frame.px(x, quantile(&at, 0.5)));
        high.push(frame.px(x, quantile(&at, 0.75)));
    }
    let band: Vec<(f64, f64)> = low.iter().copied().chain(high.iter().rev().copied()).collect();
    canvas.polygon(&band, BLUE.mix(0.22))?;
    canvas.line(&median, BLUE.into(), 2)?;
    for r in runs.iter().filter(|r| r.converged && r.steps.len() <= horizon) {
        let (x, _) = frame.px(r.steps.len() as f64, 0.0);
        canvas.line(&[(x, frame.y1), (x, frame.y1 - 9.0)], INK.mix(0.5), 1)?;
    }
    if let Some(p) = case.paper_episodes.filter(|&p| p >= frame.x.lo && p <= frame.x.hi) {
        let (x, _) = frame.px(p, 0.0);
        canvas.dashed((x, frame.y0), (x, frame.y1), VERMILION.into(), 2)?;
    }
    frame.axes(canvas, Show { x_ticks: true, y_ticks: true, x_label: false, y_label: false })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_cases_group_by_their_roman_number() {
        let labels = ["I", "II.0", "II.a", "II.b", "II.c", "II.d", "III.a", "III.b", "III.c", "III.d"];
        let cases: Vec<CaseCurves> =
            labels.iter().map(|c| CaseCurves { case: c, runs: vec![], paper_episodes: None }).collect();
        let grouped: Vec<Vec<&str>> = rows(&cases).iter().map(|r| r.iter().map(|c| c.case).collect()).collect();
        assert_eq!(
            grouped,
            [vec!["I", "II.0"], vec!["II.a", "II.b", "II.c", "II.d"], vec!["III.a", "III.b", "III.c", "III.d"]]
        );
        let sweep = ["max_episodes=3,tuning.eta=0.001", "max_episodes=3,tuning.eta=0.01"];
        let cases: Vec<CaseCurves> =
            sweep.iter().map(|c| CaseCurves { case: c, runs: vec![], paper_episodes: None }).collect();
        assert_eq!(rows(&cases).len(), 1);
    }

    #[test]
    fn sweep_points_are_named_by_the_settings_that_differ() {
        let labels = ["episode.max_episodes=60,tuning.eta=0.001", "episode.max_episodes=60,tuning.eta=0.01"];
        let cases: Vec<CaseCurves> =
            labels.iter().map(|c| CaseCurves { case: c, runs: vec![], paper_episodes: None }).collect();
        let (names, shared) = names(&cases);
        assert_eq!(names, ["tuning.eta=0.001", "tuning.eta=0.01"]);
        assert_eq!(shared, ["episode.max_episodes=60"]);
        let label = "merging.rates=[10.0,10.0,10.0],q_init=0.0,tuning.rule=\"a,b\"";
        assert_eq!(settings(label), ["merging.rates=[10.0,10.0,10.0]", "q_init=0.0", "tuning.rule=\"a,b\""]);
    }

    #[test]
    fn runs_that_never_converge_are_cut_and_said_to_be() {
        let long = vec![1000; 2000];
        let short = [1000, 500, 300, 300];
        let runs = vec![RunCurve { steps: &long, converged: false }, RunCurve { steps: &short, converged: true }];
        let svg = experiment_curves_svg(&[CaseCurves { case: "II.c", runs, paper_episodes: None }], "t").unwrap();
        assert!(
            svg.contains(
                "Episodes up to 4, the longest converged run; 1 run that did not converge went on to episode 2000"
            ),
            "{svg}"
        );
    }
}
