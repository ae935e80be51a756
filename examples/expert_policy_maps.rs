//! How an expert base steers Mountain car's learning, episode by episode (docs/results.md):
//! train with the `friq-reference` preset from an expert file and print, after each episode,
//! its steps, the rule count, the greedy action at every cell of the 10 × 6 observation grid
//! and the first expert rules' consequents.
//!
//! ```sh
//! cargo run --release --example expert_policy_maps -- experts/mountain_car/fragment.rules 20
//! ```
//!
//! The map has a row per velocity (0.07 at the top) and a column per position (−1.5 on the
//! left), rows separated by `|`: an expert's cell shows `L`/`0`/`R` while its action is the
//! greedy one and `*` where another action has taken over; the other cells `l`/`o`/`r`.
use hfriq::env::{Environment, MountainCar};
use hfriq::learn::RunBuilder;
use hfriq::registry::{self, preset};
use hfriq::rules::{ExpertSchema, RuleKind, load_expert_rules};
use std::error::Error;

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(file), Some(episodes)) = (args.get(1), args.get(2)) else {
        return Err("usage: expert_policy_maps FILE.rules EPISODES".into());
    };
    let episodes: usize = episodes.parse()?;
    let mut env = MountainCar::new();
    let params = preset("friq-reference", env.spec())?;
    let schema = ExpertSchema { dimensions: &params.rules.dimensions, actions: &env.spec().actions };
    let experts = load_expert_rules(std::path::Path::new(file), schema)?;
    let grid = params.episode.observation_grid.clone().ok_or("the preset has no observation grid")?;
    let spec = env.spec().clone();
    let mut trainer = RunBuilder::new(params, &spec).experts(experts.clone(), registry::expert_q(&spec)).build()?;
    for _ in 0..episodes {
        let record = trainer.run_episode(&mut env)?;
        let mut map = String::new();
        for &v in grid[1].points.iter().rev() {
            for &x in &grid[0].points {
                let q = trainer.action_values(&spec, &[x, v])?;
                // Ties go to the first action, as the learner's do.
                let best = (0..q.len()).fold(0, |b, a| if q[a] > q[b] { a } else { b });
                let letter = ["L", "0", "R"][best];
                map += &match experts.rules.iter().find(|e| e.state == [x, v]) {
                    Some(e) if spec.actions[best] == e.action => letter.to_string(),
                    Some(_) => "*".to_string(),
                    None => letter.to_lowercase().replace('0', "o"),
                };
            }
            map.push('|');
        }
        let base = trainer.learner().rule_base();
        let expert_q: Vec<i64> =
            (0..base.len()).filter(|&i| base.kind(i) == RuleKind::Expert).map(|i| base.q(i).round() as i64).collect();
        println!(
            "{:3} {:4} {:3} {map} {:?}",
            record.episode,
            record.steps,
            base.len(),
            &expert_q[..expert_q.len().min(8)]
        );
    }
    Ok(())
}
