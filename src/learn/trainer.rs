use super::{EpisodeRecord, FriqLearner, LearnError, Observer, RunSummary};
use crate::env::Environment;
use crate::rules::RuleId;
use rand::RngExt;
use rand_pcg::Pcg64;

/// Runs episodes of a [`FriqLearner`] in an [`Environment`] until the stop test passes or the
/// episode budget is spent (SPEC §3).
///
/// Episode: `a = select(s)`; each step `s' = step(a)`, `a' = select(s')`,
/// `update(s, a, r, s', a')`, `s = s'`, `a = a'`; it ends at a terminal state, a truncation or
/// after `max_steps`. Observations are quantised by the observation grid before the learner
/// sees them (the start state only if `quantise_start`).
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// use hfriq::learn::{preset, FriqLearner, Trainer};
/// let mut env = MountainCar::new();
/// let mut params = preset("friq-reference", env.spec()).unwrap();
/// params.max_episodes = 3;
/// let config = params.check(2, &env.spec().actions).unwrap();
/// let initial = config.corner_rule_base();
/// let mut trainer = Trainer::new(FriqLearner::new(config, initial).unwrap(), 0);
/// let summary = trainer.run(&mut env, &mut []).unwrap();
/// assert_eq!(summary.episodes, 3);
/// assert_eq!(summary.rules, 29);
/// ```
pub struct Trainer {
    learner: FriqLearner,
    seed: u64,
    exploration: Pcg64,
    episode: usize,
    total_steps: usize,
    previous: Option<EpisodeRecord>,
    snapshot: Vec<(RuleId, f64)>,
    converged: bool,
}

impl Trainer {
    /// A trainer for `learner`; `seed` seeds the environment's first reset and the
    /// exploration stream.
    pub fn new(learner: FriqLearner, seed: u64) -> Self {
        let snapshot = snapshot(&learner);
        Self {
            learner,
            seed,
            exploration: crate::seeds::stream(seed, "exploration"),
            episode: 0,
            total_steps: 0,
            previous: None,
            snapshot,
            converged: false,
        }
    }

    /// The learner.
    pub fn learner(&self) -> &FriqLearner {
        &self.learner
    }

    /// Give up the learner.
    pub fn into_learner(self) -> FriqLearner {
        self.learner
    }

    /// Episodes run so far.
    pub fn episodes(&self) -> usize {
        self.episode
    }

    /// Run until the stop test passes or `max_episodes` have run, telling `observers`.
    ///
    /// # Errors
    /// [`LearnError::Interpolation`] or [`LearnError::NotFinite`] naming episode and step.
    pub fn run(
        &mut self,
        env: &mut dyn Environment,
        observers: &mut [&mut dyn Observer],
    ) -> Result<RunSummary, LearnError> {
        let max_episodes = self.learner.config().params().max_episodes;
        while !self.converged && self.episode < max_episodes {
            let record = self.run_episode(env)?;
            for o in observers.iter_mut() {
                o.on_episode(&record);
            }
        }
        let summary = self.summary();
        for o in observers.iter_mut() {
            o.on_end(&summary);
        }
        Ok(summary)
    }

    /// The summary of the episodes run so far.
    pub fn summary(&self) -> RunSummary {
        let last = self.previous.as_ref();
        RunSummary {
            episodes: self.episode,
            rules: self.learner.rule_base().len(),
            converged: self.converged,
            final_steps: last.map_or(0, |r| r.steps),
            final_reward: last.map_or(0.0, |r| r.reward),
            total_steps: self.total_steps,
        }
    }

    /// Run one learning episode and apply the stop test to it.
    ///
    /// # Errors
    /// As [`Trainer::run`].
    pub fn run_episode(&mut self, env: &mut dyn Environment) -> Result<EpisodeRecord, LearnError> {
        self.episode += 1;
        let episode = self.episode;
        let actions = env.spec().actions.clone();
        let params = self.learner.config().params().clone();
        let n = env.spec().observation.len();
        let mut state = vec![0.0; n];
        let mut next = vec![0.0; n];
        env.reset(
            if episode == 1 { Some(self.seed) } else { None },
            &mut state,
        );
        check_observation(&state, episode, 0)?;
        if params.quantise_start {
            self.learner.config().quantise(&mut state);
        }
        let interpolation = |step: usize| {
            move |source| LearnError::Interpolation {
                episode,
                step,
                source,
            }
        };
        let mut action = self.select(&state, &actions).map_err(interpolation(0))?.0;
        let (mut steps, mut reward, mut reached_goal) = (0, 0.0, false);
        for step in 1..=params.max_steps {
            let outcome = env.step(action, &mut next);
            check_observation(&next, episode, step)?;
            self.learner.config().quantise(&mut next);
            let (next_action, q_next) =
                self.select(&next, &actions).map_err(interpolation(step))?;
            let report = self
                .learner
                .update(&state, actions[action], outcome.reward, q_next)
                .map_err(|e| match e {
                    LearnError::Five(source) => LearnError::Interpolation {
                        episode,
                        step,
                        source,
                    },
                    other => other,
                })?;
            if !report.dq.is_finite() {
                return Err(LearnError::NotFinite {
                    episode,
                    step,
                    what: format!("TD update dQ = {}", report.dq),
                });
            }
            steps = step;
            reward += outcome.reward;
            state.copy_from_slice(&next);
            action = next_action;
            if outcome.terminated || outcome.truncated {
                reached_goal = outcome.terminated;
                break;
            }
        }
        self.total_steps += steps;
        let now = snapshot(&self.learner);
        let max_q_change = max_change(&self.snapshot, &now);
        self.snapshot = now;
        let record = EpisodeRecord {
            episode,
            steps,
            reward,
            rules: self.learner.rule_base().len(),
            max_q_change,
            reached_goal,
        };
        self.converged = self.previous.as_ref().is_some_and(|prev| {
            prev.rules == record.rules
                && prev.steps == record.steps
                && prev.reward == record.reward
                && record.reward > params.convergence.min_reward
                && record.max_q_change < params.convergence.max_q_change
        });
        self.previous = Some(record.clone());
        Ok(record)
    }

    /// Greedy action, or with probability epsilon a uniformly random one.
    fn select(
        &mut self,
        state: &[f64],
        actions: &[f64],
    ) -> Result<(usize, f64), crate::fri::FriError> {
        let epsilon = self.learner.config().params().epsilon;
        let (greedy, value) = self.learner.greedy(state, actions)?;
        if epsilon > 0.0 && self.exploration.random::<f64>() < epsilon {
            let a = self.exploration.random_range(0..actions.len());
            let mut point = state.to_vec();
            point.push(actions[a]);
            return Ok((a, self.learner.q_function_mut().value(&point)?));
        }
        Ok((greedy, value))
    }
}

fn check_observation(obs: &[f64], episode: usize, step: usize) -> Result<(), LearnError> {
    match obs.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(LearnError::NotFinite {
            episode,
            step,
            what: format!("observation[{k}] = {}", obs[k]),
        }),
    }
}

fn snapshot(learner: &FriqLearner) -> Vec<(RuleId, f64)> {
    let base = learner.rule_base();
    let mut v: Vec<(RuleId, f64)> = base
        .ids()
        .iter()
        .copied()
        .zip(base.consequents().iter().copied())
        .collect();
    v.sort_by_key(|&(id, _)| id);
    v
}

/// Largest |q change| over rules present in both snapshots (both sorted by id).
fn max_change(before: &[(RuleId, f64)], after: &[(RuleId, f64)]) -> f64 {
    let (mut i, mut j, mut max) = (0, 0, 0.0f64);
    while i < before.len() && j < after.len() {
        match before[i].0.cmp(&after[j].0) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => {
                max = max.max((after[j].1 - before[i].1).abs());
                i += 1;
                j += 1;
            }
        }
    }
    max
}
