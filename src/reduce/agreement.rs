use crate::learn::{FriqConfig, QFunction};
use crate::rules::RuleBase;
use crate::run::LearnError;

/// The share of probe states where two rule bases choose the same greedy action: the
/// observation grid's points when the configuration has one, otherwise 11 evenly spaced points
/// per state dimension across the rule ranges.
///
/// # Errors
/// [`LearnError`] when a rule or probe lies outside a universe.
pub fn policy_agreement(a: &RuleBase, b: &RuleBase, config: &FriqConfig, actions: &[f64]) -> Result<f64, LearnError> {
    let probes = probe_states(config);
    let mut qa = QFunction::new(a.clone(), config.five().clone())?;
    let mut qb = QFunction::new(b.clone(), config.five().clone())?;
    let mut same = 0usize;
    for s in &probes {
        if qa.best_action(s, actions)?.0 == qb.best_action(s, actions)?.0 {
            same += 1;
        }
    }
    Ok(same as f64 / probes.len().max(1) as f64)
}

fn probe_states(config: &FriqConfig) -> Vec<Vec<f64>> {
    let params = config.params();
    let axes: Vec<Vec<f64>> = match &params.episode.observation_grid {
        Some(grids) => grids.iter().map(|g| g.points.clone()).collect(),
        None => {
            let states = &params.rules.dimensions[..params.rules.dimensions.len() - 1];
            states.iter().map(|d| (0..=10).map(|i| d.lo + d.length() * f64::from(i) / 10.0).collect()).collect()
        }
    };
    axes.iter().fold(vec![Vec::new()], |acc, axis| {
        acc.iter()
            .flat_map(|prefix| {
                axis.iter().map(move |&x| {
                    let mut p = prefix.clone();
                    p.push(x);
                    p
                })
            })
            .collect()
    })
}
