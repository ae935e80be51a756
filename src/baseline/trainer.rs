use super::{
    TileSarsa, TileSarsaParams,
    sarsa::{Acting, GreedyTiles},
};
use crate::env::{EnvSpec, Environment};
use crate::learn::{
    EpisodeProtocol, EpisodeRecord, EpisodeRunner, Flow, GreedyEvaluation, LearnError, Observer, RunSummary,
    evaluate_on_fresh_seeds, play_episode, run_episodes,
};
use std::collections::VecDeque;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Runs episodes of the [`TileSarsa`] baseline as [`crate::learn::Trainer`] runs FRIQ: the
/// same episode protocol (bootstrapping at a truncation, 0 at a terminal state), the same
/// seeding of the environment's first reset, the same stop test and episode records, so that
/// a comparison differs only in the learner.
///
/// # Examples
/// ```
/// use hfriq::baseline::{TileSarsaParams, TileSarsaTrainer};
/// use hfriq::env::{Environment, gym::GymMountainCar};
/// let mut env = GymMountainCar::new();
/// let mut params = hfriq::registry::baseline(env.spec()).unwrap();
/// params.max_episodes = 5;
/// let mut trainer = TileSarsaTrainer::new(params, env.spec(), 0).unwrap();
/// let summary = trainer.run(&mut env, &mut []).unwrap();
/// assert_eq!(summary.episodes, 5);
/// assert!(summary.rules > 0, "features in use");
/// ```
#[derive(Debug, Clone)]
pub struct TileSarsaTrainer {
    learner: TileSarsa,
    protocol: EpisodeProtocol,
    seed: u64,
    episode: usize,
    total_steps: usize,
    previous: Option<EpisodeRecord>,
    recent_rewards: VecDeque<f64>,
    converged: bool,
    /// The weights at the end of the previous episode (for `max_q_change`).
    snapshot: Vec<f64>,
    /// The last greedy evaluation of the stop test.
    evaluation: Option<GreedyEvaluation>,
    interrupt: Option<Arc<AtomicBool>>,
}

impl TileSarsaTrainer {
    /// A trainer of `params` for the environment `spec`; `seed` seeds the environment's
    /// first reset and the exploration stream.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming a field out of range or not matching `spec`.
    pub fn new(params: TileSarsaParams, spec: &EnvSpec, seed: u64) -> Result<Self, LearnError> {
        let config = params.check(spec.observation.len())?;
        let protocol = EpisodeProtocol::plain(config.params().max_steps);
        let learner = TileSarsa::new(config, crate::seeds::stream(seed, "exploration"));
        Ok(Self {
            snapshot: learner.weights().to_vec(),
            learner,
            protocol,
            seed,
            episode: 0,
            total_steps: 0,
            previous: None,
            recent_rewards: VecDeque::new(),
            evaluation: None,
            converged: false,
            interrupt: None,
        })
    }

    /// Let `flag` interrupt the run inside an episode (the next step returns
    /// [`LearnError::Interrupted`]).
    pub fn set_interrupt(&mut self, flag: Arc<AtomicBool>) {
        self.interrupt = Some(flag);
    }

    /// The learner.
    pub fn learner(&self) -> &TileSarsa {
        &self.learner
    }

    /// Whether the run is over: converged, or the episode budget spent.
    pub fn is_done(&self) -> bool {
        self.converged || self.is_last_episode()
    }

    /// Whether the episode just run is the budget's last.
    fn is_last_episode(&self) -> bool {
        self.episode >= self.learner.config().params().max_episodes
    }

    /// Run until the stop test passes or `max_episodes` have run, telling `observers`.
    ///
    /// # Errors
    /// [`LearnError::NotFinite`] naming episode and step; [`LearnError::Interrupted`].
    pub fn run(
        &mut self,
        env: &mut dyn Environment,
        observers: &mut [&mut dyn Observer],
    ) -> Result<RunSummary, LearnError> {
        Ok(run_episodes(self, env, observers, |_, _, _| Ok::<_, LearnError>(Flow::Continue))?.summary)
    }

    /// Run one learning episode and apply the stop test to it.
    ///
    /// # Errors
    /// As [`TileSarsaTrainer::run`].
    pub fn run_episode(&mut self, env: &mut dyn Environment) -> Result<EpisodeRecord, LearnError> {
        self.episode += 1;
        let episode = self.episode;
        let reset_seed = (episode == 1).then_some(self.seed);
        self.learner.begin_episode();
        let actions = env.spec().actions.clone();
        let mut agent = Acting {
            learner: &mut self.learner,
            actions: &actions,
            episode,
            step: 0,
            interrupt: self.interrupt.as_deref(),
        };
        let outcome = play_episode(env, &self.protocol, reset_seed, episode, &mut agent)?;
        self.total_steps += outcome.steps;
        let weights = self.learner.weights();
        let max_q_change = weights.iter().zip(&self.snapshot).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        self.snapshot.copy_from_slice(weights);
        let test = &self.learner.config().params().convergence;
        let features = self.learner.features_used();
        let (record, mut converged) =
            outcome.judge(episode, features, max_q_change, test, &mut self.previous, &mut self.recent_rewards);
        let min_reward = test.min_reward();
        if let Some(n) = test.greedy_check_due(converged, self.is_last_episode()) {
            // On a copy: a tile first seen here would otherwise take an index of the table.
            let mut probe = self.learner.clone();
            let mut greedy = GreedyTiles(&mut probe);
            let evaluation = evaluate_on_fresh_seeds(env, &self.protocol, self.seed, episode, n, &mut greedy)?;
            converged &= evaluation.solves(min_reward);
            self.evaluation = Some(evaluation);
        }
        self.converged = converged;
        Ok(record)
    }

    /// The summary of the episodes run so far (`rules`: the features in use).
    pub fn summary(&self) -> RunSummary {
        let last = self.previous.as_ref();
        RunSummary {
            episodes: self.episode,
            rules: self.learner.features_used(),
            converged: self.converged,
            final_steps: last.map_or(0, |r| r.steps),
            final_reward: last.map_or(0.0, |r| r.reward),
            total_steps: self.total_steps,
            evaluation: self.evaluation.clone(),
        }
    }
}

impl EpisodeRunner for TileSarsaTrainer {
    fn is_done(&self) -> bool {
        TileSarsaTrainer::is_done(self)
    }

    fn run_episode(&mut self, env: &mut dyn Environment) -> Result<EpisodeRecord, LearnError> {
        TileSarsaTrainer::run_episode(self, env)
    }

    fn summary(&self) -> RunSummary {
        TileSarsaTrainer::summary(self)
    }
}
