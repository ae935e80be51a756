//! Train FRIQ-learning on Mountain car with the reference preset, then query the agent.
//!
//! `cargo run --release --example mountain_car`

use hfriq::env::{Environment, MountainCar};
use hfriq::learn::RunBuilder;
use hfriq::registry::preset;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut env = MountainCar::new();
    let spec = env.spec().clone();
    let mut trainer = RunBuilder::new(preset("friq-reference", &spec)?, &spec).seed(0).build()?;
    let summary = trainer.run(&mut env, &mut [])?;
    println!(
        "converged: {} after {} episodes with {} rules (last episode: {} steps, reward {})",
        summary.converged, summary.episodes, summary.rules, summary.final_steps, summary.final_reward
    );

    // Ask the learned Q-function what to do at the start state.
    let mut learner = trainer.into_learner();
    let (action, q) = learner.greedy(&[-0.5, 0.0], &spec.actions)?;
    println!("at the start state the agent pushes {} (Q = {q:.1})", spec.actions[action]);
    Ok(())
}
