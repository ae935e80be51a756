//! # hfriq
//!
//! Fuzzy-rule-interpolation-based Q-learning (FRIQ-learning) and its heuristically accelerated
//! form with expert knowledge (HFRIQ-learning), after Tompa and Kovács, "Knowledge Base
//! Optimization of the HFRIQ-Learning".
//!
//! The crate is laid out by room:
//! - [`fri`]: FIVE interpolation (vague environment, scaled distance, Shepard conclusion).
//! - [`rules`]: rules with unique ids, the rule base, corner rules, file formats.
//! - [`env`](mod@env): the [`env::Environment`] trait, the reference Mountain car and the
//!   Gymnasium-exact classic-control environments.
//! - [`run`]: what every learner shares: the [`run::Learner`] trait, the [`run::Trainer`]
//!   (episode protocol, stop test, greedy check, interrupts), episode records and observers.
//! - [`learn`]: FRIQ: its parameters, the Q-function, the learning step and its parts
//!   (insertion test, consequent update), the run builder, checkpoints and run folders.
//! - [`registry`]: each environment hfriq ships, one file that owns all hfriq knows about it
//!   (its presets, expert preset and expert q, built-in expert base, units, Gymnasium id,
//!   baseline settings), and the `friq` preset of any other environment.
//! - [`knowledge`]: expert rules (HFRIQ) and the knowledge-base optimisation: injection, the
//!   expert bases of Table 1, gradient tuning, merging by eq. 28, the validation report.
//! - [`reduce`]: offline reduction of a learned rule base and its distillation into expert
//!   rules.
//! - [`plot`]: figures as SVG: the policy and value maps of a rule base, a run's and an
//!   experiment's learning curves, the validation plot of injected expert rules.
//! - [`experiment`]: run specs, named seeds, the parallel executor, Table 1, sweeps, the
//!   comparison, and an experiment's files: `runs.jsonl`, tables, figures.
//! - [`baseline`]: tile-coding Sarsa(λ), the learner FRIQ is compared with on the
//!   Gymnasium tasks, behind the same environments, protocol and stop test.
//! - [`seeds`]: every random stream derived from a seed and a name.
//! - [`stats`]: the mean, its confidence interval and quantiles, read by experiments and figures.
//!
//! Arrows run one way: `experiment` → `plot` → `registry` → `baseline`, `learn` → `run`;
//! `learn` → `knowledge` → `rules`, `fri`; `stats` is a leaf. The `hfriq` binary (`src/main.rs`, `src/cli/`) is
//! a thin layer of clap commands over it.

#![warn(missing_docs)]

pub mod baseline;
pub mod env;
pub mod experiment;
pub mod fri;
pub mod knowledge;
pub mod learn;
pub mod plot;
pub mod reduce;
pub mod registry;
pub mod rules;
pub mod run;
pub mod seeds;
pub mod stats;
pub mod suggest;

mod atomic;
mod csv_table;
mod input;
pub use atomic::{remove_stale_temporaries, without_temporary_path, write_atomic};
pub use input::{MAX_INPUT_BYTES, read_bounded, read_text_bounded};
