//! A run's curves: steps, total reward and rule count per episode, as three panels over one
//! episode axis.

use super::PlotError;
use super::style::{
    Axis, BLUE, Canvas, Entry, Frame, Marker, Show, Swatch, VERMILION, WHITE_FILL, heading, padded, render, text_height,
};
use crate::run::{EpisodeRecord, RunSummary};
use serde::Deserialize;
use std::path::Path;

/// A run's log (`hfriq train --jsonl`, or `episodes.jsonl` of a run folder): its episodes
/// and, when the run came to its end, its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct RunLog {
    /// The episodes, in order.
    pub episodes: Vec<EpisodeRecord>,
    /// The summary line, when there is one (an interrupted run's log has none).
    pub summary: Option<RunSummary>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SummaryLine {
    summary: RunSummary,
}

/// Read a run's log from `text` (one JSON object a line: an episode, and at the end perhaps
/// a summary); `path` names it in errors.
///
/// # Errors
/// [`PlotError::Line`] naming the first line that is not an episode or a summary, an
/// episode out of order, or a line after the summary; [`PlotError::NoData`] for a log
/// without episodes.
///
/// # Examples
/// ```
/// use hfriq::plot::parse_run_log;
/// let text = "{\"episode\":1,\"steps\":1000,\"reward\":-10000.0,\"rules\":60,\"max_q_change\":282.8,\"reached_goal\":false}\n";
/// let log = parse_run_log(text, "run.jsonl".as_ref()).unwrap();
/// assert_eq!((log.episodes.len(), log.summary), (1, None));
/// let e = parse_run_log("{\"episode\":1}\n", "run.jsonl".as_ref()).unwrap_err().to_string();
/// assert!(e.starts_with("run.jsonl:1: "), "{e}");
/// ```
pub fn parse_run_log(text: &str, path: &Path) -> Result<RunLog, PlotError> {
    let mut log = RunLog { episodes: Vec::new(), summary: None };
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let error = |message: String| PlotError::Line { path: path.into(), line: i + 1, message };
        if log.summary.is_some() {
            return Err(error("a line after the summary line".into()));
        }
        let value: serde_json::Value = serde_json::from_str(line).map_err(|e| error(e.to_string()))?;
        if value.get("summary").is_some() {
            let s: SummaryLine = serde_json::from_value(value).map_err(|e| error(format!("summary: {e}")))?;
            log.summary = Some(s.summary);
            continue;
        }
        let record: EpisodeRecord =
            serde_json::from_value(value).map_err(|e| error(format!("not an episode or a summary: {e}")))?;
        let expected = log.episodes.len() + 1;
        if record.episode != expected {
            return Err(error(format!("episode {} where episode {expected} was due", record.episode)));
        }
        if !record.reward.is_finite() {
            return Err(error(format!("episode {}: reward {} is not a finite number", record.episode, record.reward)));
        }
        log.episodes.push(record);
    }
    if log.episodes.is_empty() {
        return Err(PlotError::NoData(format!("{}: no episodes", path.display())));
    }
    Ok(log)
}

/// Read a run's log from the file `path`.
///
/// # Errors
/// [`PlotError::File`] when it cannot be read, otherwise as [`parse_run_log`].
pub fn read_run_log(path: &Path) -> Result<RunLog, PlotError> {
    let text =
        crate::read_text_bounded(path).map_err(|e| PlotError::File { path: path.into(), message: e.to_string() })?;
    parse_run_log(&text, path)
}

/// The size of the figure.
const SIZE: (u32, u32) = (900, 700);
/// The moving average's window when the stop test names none (the Gymnasium presets').
const MOVING_WINDOW: usize = 20;

/// What the reward panel shows of the stop test: its window (the moving average's) and the
/// mean reward it asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopLine {
    /// Episodes of the moving average.
    pub window: usize,
    /// The mean reward the test asks to exceed, drawn as a dashed line.
    pub min_reward: f64,
}

impl StopLine {
    /// The line of a mean-reward stop test; `None` for the reference's, which asks no mean.
    pub fn of(test: &crate::run::Convergence) -> Option<Self> {
        match *test {
            crate::run::Convergence::MeanReward { window, min_reward, .. } => Some(Self { window, min_reward }),
            crate::run::Convergence::Reference { .. } => None,
        }
    }
}

/// The mean of each episode's last `window` rewards, from the `window`-th episode on.
fn moving_average(values: &[f64], window: usize) -> Vec<(usize, f64)> {
    if window == 0 || values.len() < window {
        return Vec::new();
    }
    let mut sum: f64 = values[..window].iter().sum();
    let mut out = vec![(window, sum / window as f64)];
    for i in window..values.len() {
        sum += values[i] - values[i - window];
        out.push((i + 1, sum / window as f64));
    }
    out
}
/// Episode markers are drawn up to this many episodes (beyond, the line alone).
const MARKED_EPISODES: usize = 300;

/// Steps, total reward and rules at the end of each episode of `log`, three panels over one
/// episode axis; up to 300 episodes each point says whether its episode ended in a terminal
/// state (filled) or was cut at the step limit (hollow). The summary, if any, is said under
/// the title.
///
/// # Errors
/// [`PlotError::NoData`] for a log without episodes; [`PlotError::Draw`].
///
/// # Examples
/// ```
/// use hfriq::plot::{parse_run_log, run_curves_svg};
/// let text = "{\"episode\":1,\"steps\":1000,\"reward\":-10000.0,\"rules\":60,\"max_q_change\":282.8,\"reached_goal\":false}\n\
///             {\"episode\":2,\"steps\":400,\"reward\":-4000.0,\"rules\":64,\"max_q_change\":12.5,\"reached_goal\":true}\n";
/// let svg = run_curves_svg(&parse_run_log(text, "run.jsonl".as_ref()).unwrap(), "A run").unwrap();
/// assert!(svg.contains("steps") && svg.contains("total reward") && svg.contains("episode"));
/// ```
pub fn run_curves_svg(log: &RunLog, title: &str) -> Result<String, PlotError> {
    run_curves_svg_with(log, title, None)
}

/// [`run_curves_svg`] with the reward panel showing the moving average over the stop test's
/// window and the mean it asks for (`stop`); without one, the moving average over 20
/// episodes. The greedy evaluation of the summary, if any, is said under the title.
///
/// # Errors
/// As [`run_curves_svg`].
pub fn run_curves_svg_with(log: &RunLog, title: &str, stop: Option<StopLine>) -> Result<String, PlotError> {
    let n = log.episodes.len();
    if n == 0 {
        return Err(PlotError::NoData("no episodes".into()));
    }
    let summary = match &log.summary {
        Some(s) if s.converged => format!(
            "converged after {} episodes with {} rules; last episode {} steps, reward {}",
            s.episodes, s.rules, s.final_steps, s.final_reward
        ),
        Some(s) => format!("the stop test did not pass within {} episodes; {} rules at the end", s.episodes, s.rules),
        None => format!("no summary line: the log ends after episode {n} (an interrupted run)"),
    };
    let mut notes = vec![summary];
    if let Some(e) = log.summary.as_ref().and_then(|s| s.evaluation.as_ref()) {
        notes.push(format!(
            "greedy on {} fresh seeds after episode {}: reward {:.1} ± {:.1}, {} of {} succeed",
            e.episodes, e.after_episode, e.mean_reward, e.sd_reward, e.successes, e.episodes
        ));
    }
    let window = stop.map_or(MOVING_WINDOW, |s| s.window.max(1));
    let rewards: Vec<f64> = log.episodes.iter().map(|e| e.reward).collect();
    let average = moving_average(&rewards, window);
    let marked = n <= MARKED_EPISODES;
    let line = if marked { "per episode" } else { "per episode (too many episodes to mark each)" };
    render(SIZE, |canvas| {
        let top = heading(canvas, title, &notes)?;
        let mut entries = vec![Entry::new(Swatch::Line(BLUE, 2), line)];
        if !average.is_empty() {
            entries.push(Entry::new(Swatch::Line(VERMILION, 2), format!("reward, mean of the last {window} episodes")));
        }
        if let Some(s) = stop {
            entries.push(Entry::new(Swatch::Dashed(VERMILION), format!("stop test: that mean above {}", s.min_reward)));
        }
        if marked {
            entries.push(Entry::new(
                Swatch::Marker(Marker::Circle, Some(BLUE), BLUE),
                "episode ended in a terminal state",
            ));
            entries.push(Entry::new(
                Swatch::Marker(Marker::Circle, Some(WHITE_FILL), BLUE),
                "episode cut at the step limit",
            ));
        }
        let top = canvas.legend_rows(&entries, (20.0, top), canvas.width - 40.0)? + 14.0;
        let (x_lo, x_hi) = if n > 1 { padded(1.0, n as f64, 0.02) } else { (0.5, 1.5) };
        let x = Axis::integer(x_lo, x_hi, "episode", 10);
        let bottom = canvas.height - 16.0 - text_height(super::style::LABEL) - text_height(super::style::TICK) - 12.0;
        let gap = 18.0;
        let height = (bottom - top - 2.0 * gap) / 3.0;
        let series: [(&str, Vec<f64>, bool); 3] = [
            ("steps", log.episodes.iter().map(|e| e.steps as f64).collect(), true),
            ("total reward", log.episodes.iter().map(|e| e.reward).collect(), false),
            ("rules", log.episodes.iter().map(|e| e.rules as f64).collect(), true),
        ];
        for (p, (label, values, counts)) in series.iter().enumerate() {
            let reward = p == 1;
            // The reward panel's range takes the stop test's line in.
            let line = stop.filter(|_| reward).map(|s| s.min_reward);
            let lo = values.iter().copied().chain(line).fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().chain(line).fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if *counts { (0f64.min(lo), hi) } else { (lo, hi) };
            let (lo, hi) = padded(lo, hi, 0.06);
            let y = if *counts { Axis::integer(lo, hi, *label, 6) } else { Axis::continuous(lo, hi, *label, 6) };
            let y0 = top + p as f64 * (height + gap);
            let frame = Frame { x0: 100.0, y0, x1: canvas.width - 30.0, y1: y0 + height, x: x.clone(), y };
            panel(canvas, &frame, log, values, marked, p == 2)?;
            if reward {
                let points: Vec<(f64, f64)> = average.iter().map(|&(i, v)| frame.px(i as f64, v)).collect();
                if points.len() > 1 {
                    canvas.line(&points, VERMILION.into(), 2)?;
                }
                if let Some(y) = line {
                    canvas.dashed(frame.px(x_lo, y), frame.px(x_hi, y), VERMILION.into(), 1)?;
                }
            }
        }
        Ok(())
    })
}

/// One panel: its grid, the line, the markers, its axes (the episode axis labelled on the
/// last panel only).
fn panel(
    canvas: &mut Canvas<'_>,
    frame: &Frame,
    log: &RunLog,
    values: &[f64],
    marked: bool,
    last: bool,
) -> Result<(), PlotError> {
    frame.grid(canvas)?;
    let points: Vec<(f64, f64)> = values.iter().enumerate().map(|(i, &v)| frame.px((i + 1) as f64, v)).collect();
    canvas.line(&points, BLUE.into(), 2)?;
    if marked {
        for (p, e) in points.iter().zip(&log.episodes) {
            let fill = if e.reached_goal { BLUE } else { WHITE_FILL };
            canvas.marker(Marker::Circle, *p, 2.5, Some(fill), BLUE)?;
        }
    }
    frame.axes(canvas, Show { x_ticks: last, y_ticks: true, x_label: last, y_label: true })
}

/// A run folder's figures, written into `dir` atomically: `curves.svg` (steps, reward and
/// rules per episode of `episodes`, with the stop test's line) and `policy.svg` (the greedy
/// policy of `base`, interpolated by `five`, over the state plane a person reads).
///
/// # Errors
/// The figure that failed and why: [`PlotError::Write`] for a file that cannot be written,
/// otherwise a drawing error.
pub fn write_run_figures(
    dir: &Path,
    episodes: &[EpisodeRecord],
    summary: &RunSummary,
    base: &crate::rules::RuleBase,
    five: &crate::fri::Five,
    spec: &crate::env::EnvSpec,
    test: &crate::run::Convergence,
) -> Result<(), (std::path::PathBuf, PlotError)> {
    let write = |path: &Path, svg: String| {
        crate::write_atomic(path, svg.as_bytes())
            .map_err(|source| (path.to_path_buf(), PlotError::Write { path: path.to_path_buf(), source }))
    };
    let run = RunLog { episodes: episodes.to_vec(), summary: Some(summary.clone()) };
    let curves = dir.join("curves.svg");
    let svg = run_curves_svg_with(&run, &format!("Training run ({})", spec.name), StopLine::of(test))
        .map_err(|e| (curves.clone(), e))?;
    write(&curves, svg)?;
    let policy = dir.join("policy.svg");
    let in_policy = |e: PlotError| (policy.clone(), e);
    let plane = super::Plane::new(base.dimensions(), None, None, &[]).map_err(in_policy)?.with_cells(200, 180);
    let mut q = crate::learn::QFunction::new(base.clone(), five.clone()).map_err(|e| in_policy(PlotError::from(e)))?;
    let title = format!("Greedy policy after {} episodes ({} rules, {})", summary.episodes, base.len(), spec.name);
    let svg = super::policy_map_svg(&mut q, &spec.actions, &plane, &spec.name, &title).map_err(in_policy)?;
    write(&policy, svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn episode(n: usize, steps: usize) -> String {
        format!(
            "{{\"episode\":{n},\"steps\":{steps},\"reward\":{},\"rules\":{},\"max_q_change\":1.0,\"reached_goal\":{}}}",
            -(steps as f64),
            60 + n,
            steps < 1000
        )
    }

    #[test]
    fn a_log_reads_its_episodes_and_summary_and_names_a_bad_line() {
        let summary = "{\"summary\":{\"episodes\":2,\"rules\":62,\"converged\":true,\"final_steps\":400,\"final_reward\":-400.0,\"total_steps\":1400}}";
        let text = format!("{}\n{}\n{summary}\n", episode(1, 1000), episode(2, 400));
        let log = parse_run_log(&text, Path::new("a.jsonl")).unwrap();
        assert_eq!(log.episodes.len(), 2);
        assert_eq!(log.summary.as_ref().map(|s| s.rules), Some(62));
        let out_of_order = format!("{}\n{}\n", episode(1, 1000), episode(3, 400));
        let e = parse_run_log(&out_of_order, Path::new("a.jsonl")).unwrap_err().to_string();
        assert!(e.starts_with("a.jsonl:2: episode 3"), "{e}");
        let after = format!("{text}{}\n", episode(3, 300));
        let e = parse_run_log(&after, Path::new("a.jsonl")).unwrap_err().to_string();
        assert!(e.starts_with("a.jsonl:4: a line after the summary"), "{e}");
        let e = parse_run_log("not json\n", Path::new("a.jsonl")).unwrap_err().to_string();
        assert!(e.starts_with("a.jsonl:1: "), "{e}");
        assert!(matches!(parse_run_log("\n", Path::new("a.jsonl")), Err(PlotError::NoData(_))));
    }

    #[test]
    fn the_reward_panel_shows_the_moving_average_and_the_stop_line() {
        assert_eq!(moving_average(&[1.0, 2.0, 3.0, 4.0], 2), vec![(2, 1.5), (3, 2.5), (4, 3.5)]);
        assert!(moving_average(&[1.0], 2).is_empty());
        let text: Vec<String> = (1..=30).map(|n| episode(n, 1000 - 10 * n)).collect();
        let log = parse_run_log(&text.join("\n"), Path::new("a.jsonl")).unwrap();
        let stop = StopLine { window: 5, min_reward: -600.0 };
        let svg = run_curves_svg_with(&log, "t", Some(stop)).unwrap();
        assert!(
            svg.contains("mean of the last 5 episodes") && svg.contains("stop test: that mean above -600"),
            "{svg}"
        );
        assert!(run_curves_svg(&log, "t").unwrap().contains("mean of the last 20 episodes"));
    }

    #[test]
    fn one_episode_is_a_figure_too() {
        let log = parse_run_log(&episode(1, 1000), Path::new("a.jsonl")).unwrap();
        let svg = run_curves_svg(&log, "one").unwrap();
        assert!(svg.contains("no summary line"));
    }
}
