//! Figures as SVG: what a learned rule base does (its greedy policy and its value over a
//! state plane), how a run and an experiment learned (steps, reward and rules per episode),
//! and what became of injected expert rules (the validation plot).
//!
//! Every figure has a title, labelled axes with units, a legend, integer ticks printed as
//! integers, and text placed so that no two labels overprint. Text is written as SVG `<text>`
//! elements (no font is read: widths are estimated from the characters), so a figure needs no
//! system font library to be made.
//!
//! - [`Plane`], [`greedy_grid`]: a state plane (two state dimensions, the others fixed) and
//!   the greedy action and value over a grid of it.
//! - [`policy_map_svg`], [`value_map_svg`]: the greedy action and `max_a Q` over the plane,
//!   with the rules on top.
//! - [`RunLog`], [`read_run_log`], [`run_curves_svg`]: a run's episodes (a `train --jsonl`
//!   log) as small multiples.
//! - [`CaseCurves`], [`experiment_curves_svg`]: an experiment's learning curves, a panel per
//!   case (median and inter-quartile band).
//! - [`TaskCurves`], [`comparison_curves_svg`]: a comparison of learners, a panel per task
//!   (their medians over one another, against environment steps).
//! - [`validation_svg`], [`most_moved_dimensions`]: the validation report's plot.
//! - [`ScalingSeries`], [`scaling_svg`]: a cost against a size, log-log (the benchmarks').
//!
//! Arrows: `experiment` → `plot` → `learn`, `knowledge`, `rules`.

mod comparison_curves;
mod errors;
mod experiment_curves;
mod plane;
mod policy;
mod run_curves;
mod scaling;
mod style;
mod validation;
mod value;

pub use comparison_curves::{LearnerCurves, RewardCurve, TaskCurves, comparison_curves_svg};
pub use errors::PlotError;
pub use experiment_curves::{CaseCurves, RunCurve, experiment_curves_svg};
pub use plane::{GreedyGrid, Plane, angle_pairs, greedy_grid};
pub use policy::policy_map_svg;
pub use run_curves::{
    RunLog, StopLine, parse_run_log, read_run_log, run_curves_svg, run_curves_svg_with, write_run_figures,
};
pub use scaling::{ScalingSeries, scaling_svg};
pub use style::{axis_label, format_number, nice_ticks};
pub use validation::{ValidationReport, most_moved_dimensions, validation_svg};
pub use value::value_map_svg;
