//! The integration tests, one binary: a module per subject, so the crate links once.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // tests may fail loudly

mod common;

mod baseline_comparison;
mod cli;
mod cli_env;
mod cli_inputs;
mod cli_outputs;
mod experiment_interrupt;
mod experiments;
mod expert_rules;
mod five_properties;
mod gym_fixtures;
mod gym_learning;
mod hfriq_that_works;
mod knowledge_optimisation;
mod loader_properties;
mod malformed_inputs;
mod numerical_guards;
mod plots;
mod reduction;
mod reference_examples;
mod reference_parity;
mod resume;
