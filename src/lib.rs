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
//! - [`learn`]: parameters and presets, the Q-function, the learning step and its parts
//!   (insertion test, consequent update), the episode protocol, the trainer, checkpoints.
//! - [`presets`]: the named parameter sets of each environment (Mountain car's reference and
//!   paper presets, the Gymnasium environments' `friq`).
//! - [`knowledge`]: expert rules (HFRIQ) and the knowledge-base optimisation: injection, the
//!   expert bases of Table 1, gradient tuning, merging by eq. 28, the validation report.
//! - [`reduce`]: offline reduction of a learned rule base and its distillation into expert
//!   rules.
//! - [`plot`]: figures as SVG: the policy and value maps of a rule base, a run's and an
//!   experiment's learning curves, the validation plot of injected expert rules.
//! - [`experiment`]: run specs, named seeds, the parallel executor, Table 1, sweeps,
//!   statistics, tables and learning curves.
//! - [`baseline`]: tile-coding Sarsa(λ), the learner FRIQ is compared with on the
//!   Gymnasium tasks, behind the same environments, protocol and stop test.
//! - [`seeds`]: every random stream derived from a seed and a name.
//!
//! Arrows run one way: `experiment` → `presets`, `plot`; `plot` → `learn`, `knowledge`;
//! `learn` → `knowledge` → `rules`, `fri`. The `hfriq` binary (`src/main.rs`, `src/cli/`) is
//! a thin layer of clap commands over it.

#![warn(missing_docs)]

pub mod baseline;
pub mod env;
pub mod experiment;
pub mod fri;
pub mod knowledge;
pub mod learn;
pub mod plot;
pub mod presets;
pub mod reduce;
pub mod rules;
pub mod seeds;
pub mod suggest;

mod atomic;
mod csv_table;
mod input;
pub use atomic::{remove_stale_temporaries, write_atomic};
pub use input::{MAX_INPUT_BYTES, read_bounded, read_text_bounded};
