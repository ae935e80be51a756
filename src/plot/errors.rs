use crate::fri::FriError;
use std::path::PathBuf;
use thiserror::Error;

/// Errors of making a figure.
#[derive(Debug, Error)]
#[allow(missing_docs)] // the variant docs name the fields
pub enum PlotError {
    /// A dimension name that the rule base does not have among its state dimensions.
    #[error("unknown dimension '{name}' (the state dimensions: {available})")]
    UnknownDimension { name: String, available: String },
    /// An angle drawn from its cosine and sine, named for the y axis.
    #[error(
        "'{name}' is an angle drawn from its cosine and sine, along x only: pass --x {name} (and a --y such as {velocity})"
    )]
    AngleOnY { name: String, velocity: String },
    /// The action dimension named where a state dimension is needed.
    #[error("'{name}' is the action dimension; a plane is of two state dimensions ({available})")]
    ActionDimension { name: String, available: String },
    /// The two axes of a plane are one dimension.
    #[error("both axes are '{name}': a plane needs two different state dimensions")]
    SameDimension { name: String },
    /// A rule base with fewer than two state dimensions.
    #[error("a plane needs two state dimensions; the rule base has {found}")]
    TooFewDimensions { found: usize },
    /// A value given to one of the plane's own axes.
    #[error("'{name}' is an axis of the plane; only the other state dimensions are fixed")]
    AxisFixed { name: String },
    /// A value for a dimension that lies outside its range.
    #[error("{name} = {value} lies outside its range [{lo}, {hi}]")]
    OutOfRange { name: String, value: f64, lo: f64, hi: f64 },
    /// A `NAME=VALUE` setting that is not one.
    #[error("'{0}': expected NAME=VALUE with a number, e.g. velocity=0")]
    Setting(String),
    /// Nothing to draw.
    #[error("{0}")]
    NoData(String),
    /// A file that cannot be read.
    #[error("{path}: {message}")]
    File { path: PathBuf, message: String },
    /// A line of a JSONL log that is not an episode or a summary.
    #[error("{path}:{line}: {message}")]
    Line { path: PathBuf, line: usize, message: String },
    /// The Q-function cannot be evaluated on the plane (a rule base of another environment).
    #[error("{0}")]
    Interpolation(#[from] FriError),
    /// A figure that cannot be written.
    #[error("{}: {source}", path.display())]
    Write { path: PathBuf, source: std::io::Error },
    /// The SVG backend failed (it writes into memory, so this does not happen for finite data).
    #[error("drawing: {0}")]
    Draw(String),
}

/// A drawing error as [`PlotError::Draw`].
pub(crate) fn draw_error(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}
