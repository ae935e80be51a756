//! The comparison's learning curves: a panel per task, its learners drawn over one another,
//! the stop test's mean reward against environment steps (the table counts the steps to
//! the stop test).

use super::PlotError;
use super::style::{
    Axis, BLUE, BOLD, Entry, Frame, GREEN, GREY, INK, LABEL, MUTED, ORANGE, PURPLE, SKY, SMALL, Show, Swatch,
    VERMILION, fit, heading, heading_height, padded, render,
};
use crate::stats::quantile;
use plotters::style::text_anchor::HPos;
use plotters::style::{Color, RGBColor};

/// One run: its episodes' steps and rewards.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RewardCurve<'a> {
    /// Steps of every episode.
    pub steps: &'a [usize],
    /// Reward of every episode.
    pub rewards: &'a [f64],
    /// Whether its stop test passed.
    pub converged: bool,
}

/// One learner's runs on a task.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnerCurves<'a> {
    /// The learner (`friq`, `tile-sarsa`, …).
    pub learner: &'a str,
    /// Its runs.
    pub runs: Vec<RewardCurve<'a>>,
}

/// One task's learners and its stop test.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskCurves<'a> {
    /// The task (`gym-mountain-car`, …).
    pub task: &'a str,
    /// Its learners, each with a colour of its own (the same learner, the same colour in
    /// every panel).
    pub learners: Vec<LearnerCurves<'a>>,
    /// Episodes whose mean reward the stop test takes (1: each episode's own).
    pub window: usize,
    /// The mean reward the stop test must exceed (a dashed line), if known.
    pub min_reward: Option<f64>,
}

const WIDTH: f64 = 1100.0;
const COLUMNS: usize = 2;
const ROW_HEIGHT: f64 = 330.0;
/// Points along each panel's step axis.
const SAMPLES: usize = 240;
const COLOURS: [RGBColor; 7] = [BLUE, VERMILION, GREEN, ORANGE, PURPLE, SKY, GREY];

/// A run as a step function of environment steps: the step count at the end of each episode
/// and the mean reward of the last `window` episodes there (of fewer, before the first
/// `window`).
struct Trailing {
    ends: Vec<f64>,
    means: Vec<f64>,
}

impl Trailing {
    fn of(run: &RewardCurve<'_>, window: usize) -> Option<Self> {
        if !drawable(run) {
            return None;
        }
        let n = run.steps.len().min(run.rewards.len());
        let window = window.max(1);
        let (mut total, mut sum) = (0usize, 0.0);
        let (mut ends, mut means) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n {
            total += run.steps[i];
            sum += run.rewards[i];
            if i >= window {
                sum -= run.rewards[i - window];
            }
            ends.push(total as f64);
            means.push(sum / (i + 1).min(window) as f64);
        }
        Some(Self { ends, means })
    }

    /// The value after the episode that takes the run past `x` steps; past the run's last
    /// step, the last value (a converged run's greedy policy goes on as it stopped).
    fn at(&self, x: f64) -> f64 {
        let i = self.ends.partition_point(|&e| e < x).min(self.means.len() - 1);
        self.means[i]
    }

    fn total(&self) -> f64 {
        self.ends.last().copied().unwrap_or(0.0)
    }
}

/// The learning curves of a comparison: a panel per task, with, for each learner, the
/// median over its runs of the stop test's mean reward against environment steps (a
/// logarithmic axis: runs that pass the test at step counts far apart stay readable) and
/// the inter-quartile band; a dashed line at the stop test's minimum, and a
/// tick where each converged run stopped. A run that has stopped counts at its last value
/// from then on. Each panel's step axis ends at its longest converged run (its longest run
/// when none converged).
///
/// # Errors
/// [`PlotError::NoData`] when no task has a run with an episode.
///
/// # Examples
/// ```
/// use hfriq::plot::{LearnerCurves, RewardCurve, TaskCurves, comparison_curves_svg};
/// let (steps, rewards) = ([200, 150, 120], [-200.0, -150.0, -120.0]);
/// let run = RewardCurve { steps: &steps, rewards: &rewards, converged: true };
/// let task = TaskCurves {
///     task: "gym-mountain-car",
///     learners: vec![LearnerCurves { learner: "friq-dense", runs: vec![run] }],
///     window: 2,
///     min_reward: Some(-150.0),
/// };
/// let svg = comparison_curves_svg(&[task], "FRIQ against tile coding").unwrap();
/// assert!(svg.contains("friq-dense") && svg.contains("environment steps"));
/// ```
pub fn comparison_curves_svg(tasks: &[TaskCurves<'_>], title: &str) -> Result<String, PlotError> {
    let tasks: Vec<&TaskCurves> =
        tasks.iter().filter(|t| t.learners.iter().any(|l| l.runs.iter().any(drawable))).collect();
    if tasks.is_empty() {
        return Err(PlotError::NoData("no runs with episodes to draw".into()));
    }
    let mut learners: Vec<&str> = Vec::new();
    for l in tasks.iter().flat_map(|t| &t.learners).filter(|l| l.runs.iter().any(drawable)) {
        if !learners.contains(&l.learner) {
            learners.push(l.learner);
        }
    }
    let colour = |learner: &str| COLOURS[learners.iter().position(|l| *l == learner).unwrap_or(0) % COLOURS.len()];
    let mut entries: Vec<Entry> = learners.iter().map(|l| Entry::new(Swatch::Line(colour(l), 2), *l)).collect();
    entries.extend([
        Entry::new(Swatch::Band(GREY), "inter-quartile range (25–75 %)"),
        Entry::new(Swatch::Dashed(INK), "the stop test's minimum"),
        Entry::new(Swatch::Tick(INK), "where a converged run stopped"),
    ]);
    let notes = vec![
        "Each learner's median over its runs of the stop test's mean reward (the mean of its window of episodes), against environment steps on a logarithmic axis.".to_string(),
        "A run that has stopped counts at its last value from then on; each panel ends at its longest converged run (its longest run when none converged).".to_string(),
    ];
    let rows = tasks.len().div_ceil(COLUMNS);
    // The heading and about a row of legend.
    let header = heading_height(notes.len()) + 34.0;
    let height = header + rows as f64 * ROW_HEIGHT + 30.0;
    render((WIDTH as u32, height.ceil() as u32), |canvas| {
        let top = heading(canvas, title, &notes)?;
        let top = canvas.legend_rows(&entries, (20.0, top), WIDTH - 40.0)? + 8.0;
        let cell = (WIDTH - 20.0) / COLUMNS as f64;
        for (k, task) in tasks.iter().enumerate() {
            let (cx, cy) = (10.0 + (k % COLUMNS) as f64 * cell, top + (k / COLUMNS) as f64 * ROW_HEIGHT);
            panel(canvas, task, (cx, cy), cell, &colour)?;
        }
        Ok(())
    })
}

/// One task's panel in the cell at `(cx, cy)`, `width` wide.
fn panel(
    canvas: &mut super::style::Canvas<'_>,
    task: &TaskCurves<'_>,
    (cx, cy): (f64, f64),
    width: f64,
    colour: &dyn Fn(&str) -> RGBColor,
) -> Result<(), PlotError> {
    let curves: Vec<(&str, Vec<(Trailing, bool)>)> = task
        .learners
        .iter()
        .map(|l| {
            (l.learner, l.runs.iter().filter_map(|r| Some((Trailing::of(r, task.window)?, r.converged))).collect())
        })
        .collect();
    let all = || curves.iter().flat_map(|(_, runs)| runs.iter());
    let converged_end = all().filter(|(_, c)| *c).map(|(t, _)| t.total()).fold(0.0, f64::max);
    let hi = if converged_end > 0.0 { converged_end } else { all().map(|(t, _)| t.total()).fold(0.0, f64::max) };
    let lo = all().map(|(t, _)| t.ends[0]).fold(f64::INFINITY, f64::min).max(1.0);
    let hi = hi.max(lo * 2.0);
    let xs: Vec<f64> = (0..SAMPLES).map(|i| lo * (hi / lo).powf(i as f64 / (SAMPLES - 1) as f64)).collect();
    // Quartiles of every learner at every sample.
    let bands: Vec<(&str, Vec<[f64; 3]>)> = curves
        .iter()
        .filter(|(_, runs)| !runs.is_empty())
        .map(|(learner, runs)| {
            let mut at = Vec::with_capacity(runs.len());
            let q = xs
                .iter()
                .map(|&x| {
                    at.clear();
                    at.extend(runs.iter().map(|(t, _)| t.at(x)));
                    at.sort_by(f64::total_cmp);
                    [quantile(&at, 0.25), quantile(&at, 0.5), quantile(&at, 0.75)]
                })
                .collect();
            (*learner, q)
        })
        .collect();
    let values = bands.iter().flat_map(|(_, q)| q.iter().flat_map(|v| [v[0], v[2]])).chain(task.min_reward);
    let (y_lo, y_hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (y_lo, y_hi) = padded(y_lo, y_hi, 0.05);
    let frame = Frame {
        x0: cx + 64.0,
        y0: cy + 30.0,
        x1: cx + width - 16.0,
        y1: cy + ROW_HEIGHT - 56.0,
        x: Axis::log10(lo, hi, "environment steps"),
        y: Axis::continuous(y_lo, y_hi, format!("mean reward of the last {}", episodes(task.window)), 5),
    };
    let title_y = frame.y0 - 14.0;
    let name = fit(task.task, LABEL, (frame.x1 - frame.x0) / 2.0 / BOLD);
    let b = canvas.styled(&name, (frame.x0, title_y), LABEL, HPos::Left, INK, true)?;
    if let Some(min_reward) = task.min_reward {
        let about = format!("stop test: mean of {} above {min_reward}", episodes(task.window));
        let about = fit(&about, SMALL, frame.x1 - b.x1 - 8.0);
        canvas.text(&about, (b.x1 + 8.0, title_y), SMALL, HPos::Left, MUTED)?;
    }
    frame.grid(canvas)?;
    for (learner, q) in &bands {
        let band: Vec<(f64, f64)> = xs
            .iter()
            .zip(q)
            .map(|(&x, v)| frame.px(x, v[0]))
            .chain(xs.iter().zip(q).rev().map(|(&x, v)| frame.px(x, v[2])))
            .collect();
        canvas.polygon(&band, colour(learner).mix(0.14))?;
    }
    if let Some(min_reward) = task.min_reward {
        canvas.dashed(frame.px(lo, min_reward), frame.px(hi, min_reward), INK.into(), 1)?;
    }
    for (learner, q) in &bands {
        let median: Vec<(f64, f64)> = xs.iter().zip(q).map(|(&x, v)| frame.px(x, v[1])).collect();
        canvas.line(&median, colour(learner).into(), 2)?;
    }
    for (learner, runs) in &curves {
        for (t, _) in runs.iter().filter(|(_, converged)| *converged) {
            let (x, _) = frame.px(t.total(), y_lo);
            canvas.line(&[(x, frame.y1), (x, frame.y1 - 9.0)], colour(learner).mix(0.8), 1)?;
        }
    }
    frame.axes(canvas, Show::ALL)
}

/// Whether a run has episodes with their rewards.
fn drawable(run: &RewardCurve<'_>) -> bool {
    !run.steps.is_empty() && !run.rewards.is_empty()
}

fn episodes(window: usize) -> String {
    if window == 1 { "1 episode".into() } else { format!("{window} episodes") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_reads_as_its_trailing_mean_at_the_episode_under_way() {
        let (steps, rewards) = ([100, 100, 50], [-100.0, -100.0, -50.0]);
        let t = Trailing::of(&RewardCurve { steps: &steps, rewards: &rewards, converged: true }, 2).unwrap();
        assert_eq!(t.ends, [100.0, 200.0, 250.0]);
        assert_eq!(t.means, [-100.0, -100.0, -75.0]);
        assert_eq!(
            (t.at(1.0), t.at(100.0), t.at(101.0), t.at(240.0), t.at(10_000.0)),
            (-100.0, -100.0, -100.0, -75.0, -75.0)
        );
        assert!(Trailing::of(&RewardCurve { steps: &[], rewards: &[], converged: false }, 2).is_none());
    }

    #[test]
    fn every_learner_is_named_once_and_a_comparison_without_episodes_is_refused() {
        let (a, ra) = ([200, 120], [-200.0, -120.0]);
        let learners = |name| LearnerCurves {
            learner: name,
            runs: vec![RewardCurve { steps: &a, rewards: &ra, converged: true }],
        };
        let tasks: Vec<TaskCurves> = ["gym-mountain-car", "gym-acrobot"]
            .into_iter()
            .map(|task| TaskCurves {
                task,
                learners: vec![learners("friq-dense"), learners("tile-sarsa")],
                window: 1,
                min_reward: Some(-150.0),
            })
            .collect();
        let svg = comparison_curves_svg(&tasks, "t").unwrap();
        assert_eq!(svg.matches(">\nfriq-dense\n<").count(), 1, "one legend entry");
        assert_eq!(svg.matches(">\ngym-acrobot\n<").count(), 1);
        let empty = TaskCurves {
            task: "x",
            learners: vec![LearnerCurves { learner: "l", runs: vec![] }],
            window: 1,
            min_reward: None,
        };
        assert!(matches!(comparison_curves_svg(&[empty], "t"), Err(PlotError::NoData(_))));
        let no_rewards = RewardCurve { steps: &a, rewards: &[], converged: true };
        let unrewarded = TaskCurves {
            task: "x",
            learners: vec![LearnerCurves { learner: "l", runs: vec![no_rewards] }],
            window: 1,
            min_reward: None,
        };
        assert!(matches!(comparison_curves_svg(&[unrewarded], "t"), Err(PlotError::NoData(_))));
    }
}
