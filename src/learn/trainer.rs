use super::episode::{Agent, EpisodeOutcome, EpisodeProtocol, EpisodeRun, Greedy, play_episode};
use super::evaluation::{GreedyEvaluation, evaluate_on_fresh_seeds};
use super::training_loop::{EpisodeRunner, Flow, RunOutcome, run_episodes};
use super::{EpisodeRecord, FriqLearner, LearnError, Observer, RunSummary};
use crate::env::{EnvSpec, Environment, StepOutcome};
use crate::fri::FriError;
use crate::rules::RuleId;
use rand::RngExt;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Runs episodes of a [`FriqLearner`] in an [`Environment`] until the stop test passes or the
/// episode budget is spent (docs/design.md §3).
///
/// Episode: `a = select(s)`; each step `s' = step(a)`, `a' = select(s')`,
/// `update(s, a, r, s', a')`, `s = s'`, `a = a'`; it ends at a terminal state, a truncation or
/// after `max_steps`. Observations are quantised by the observation grid before the learner
/// sees them (the start state only if `quantise_start`).
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// use hfriq::learn::{FriqLearner, Trainer};
/// use hfriq::registry::preset;
/// let mut env = MountainCar::new();
/// let mut params = preset("friq-reference", env.spec()).unwrap();
/// params.episode.max_episodes = 3;
/// let config = params.check_for(env.spec()).unwrap();
/// let initial = config.corner_rule_base();
/// let mut trainer = Trainer::new(FriqLearner::new(config, initial).unwrap(), 0);
/// let summary = trainer.run(&mut env, &mut []).unwrap();
/// assert_eq!(summary.episodes, 3);
/// assert_eq!(summary.rules, 29);
/// ```
#[derive(Debug, Clone)]
pub struct Trainer {
    learner: FriqLearner,
    protocol: EpisodeProtocol,
    seed: u64,
    exploration: Pcg64,
    episode: usize,
    total_steps: usize,
    previous: Option<EpisodeRecord>,
    snapshot: Vec<(RuleId, f64)>,
    converged: bool,
    recent_rewards: VecDeque<f64>,
    /// The last greedy evaluation of the stop test.
    evaluation: Option<GreedyEvaluation>,
    /// Set from outside (a signal handler) to end the run inside an episode.
    interrupt: Option<Arc<AtomicBool>>,
    /// The episode driven from outside, while one is under way.
    online: Option<EpisodeRun>,
}

impl Trainer {
    /// A trainer for `learner`; `seed` seeds the environment's first reset and the
    /// exploration stream.
    pub fn new(learner: FriqLearner, seed: u64) -> Self {
        let snapshot = snapshot(&learner);
        Self {
            protocol: EpisodeProtocol::of(learner.config()),
            learner,
            seed,
            exploration: crate::seeds::stream(seed, "exploration"),
            episode: 0,
            total_steps: 0,
            previous: None,
            snapshot,
            converged: false,
            recent_rewards: VecDeque::new(),
            evaluation: None,
            interrupt: None,
            online: None,
        }
    }

    /// Let `flag` interrupt the run inside an episode: the next step returns
    /// [`LearnError::Interrupted`], and the trainer is then mid-episode, to be dropped (resume
    /// from the last checkpoint between episodes).
    pub fn set_interrupt(&mut self, flag: Arc<AtomicBool>) {
        self.interrupt = Some(flag);
    }

    /// Whether the run is over: converged, or the episode budget spent.
    pub fn is_done(&self) -> bool {
        self.converged || self.episode >= self.learner.config().params().episode.max_episodes
    }

    /// Everything of the trainer's own state a checkpoint needs (the learner's rule base is
    /// saved beside it).
    pub fn state(&self) -> TrainerState {
        TrainerState {
            seed: self.seed,
            episode: self.episode,
            total_steps: self.total_steps,
            converged: self.converged,
            previous: self.previous.clone(),
            snapshot: self.snapshot.clone(),
            exploration: self.exploration.clone(),
            update_limit: self.learner.update_limit(),
            recent_rewards: self.recent_rewards.iter().copied().collect(),
            evaluation: self.evaluation.clone(),
        }
    }

    /// A trainer that continues from `state` with `learner` (rebuilt from the checkpoint's
    /// rule base): the rest of the run is the same as if it had never stopped.
    pub fn resume(mut learner: FriqLearner, state: TrainerState) -> Self {
        learner.set_update_limit(state.update_limit);
        Self {
            protocol: EpisodeProtocol::of(learner.config()),
            learner,
            seed: state.seed,
            exploration: state.exploration,
            episode: state.episode,
            total_steps: state.total_steps,
            previous: state.previous,
            snapshot: state.snapshot,
            converged: state.converged,
            recent_rewards: state.recent_rewards.into(),
            evaluation: state.evaluation,
            interrupt: None,
            online: None,
        }
    }

    /// The Q values of every action in `spec`'s environment at `observation`, as the learner
    /// sees it mid-episode (clipped and quantised as the parameters say).
    ///
    /// # Errors
    /// [`LearnError::Five`] for an observation outside the universes (with clipping off) or
    /// of the wrong length.
    pub fn action_values(&mut self, spec: &EnvSpec, observation: &[f64]) -> Result<Vec<f64>, LearnError> {
        let mut point = observation.to_vec();
        self.protocol.prepare(&mut point);
        point.push(0.0);
        let n = point.len();
        let q = self.learner.q_function_mut();
        spec.actions
            .iter()
            .map(|&a| {
                point[n - 1] = a;
                q.value(&point).map_err(LearnError::from)
            })
            .collect()
    }

    /// The greedy action index at `observation`, as the learner sees it mid-episode, and its
    /// Q value (the first of equal ones).
    ///
    /// # Errors
    /// As [`Trainer::action_values`].
    pub fn greedy_action(&mut self, spec: &EnvSpec, observation: &[f64]) -> Result<(usize, f64), LearnError> {
        let mut state = observation.to_vec();
        self.protocol.prepare(&mut state);
        Ok(self.learner.greedy(&state, &spec.actions)?)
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
        Ok(self.run_until(env, observers, |_, _, _| Ok::<_, LearnError>(Flow::Continue))?.summary)
    }

    /// The training loop ([`run_episodes`]) over this trainer: run episodes until the stop
    /// test passes or `max_episodes` have run, telling `observers` of each, and after each
    /// call `after_episode` with the trainer and the environment as they stand (to checkpoint
    /// them, or to stop early).
    /// Returns why the run ended, with its summary; when `after_episode` stopped it, the
    /// observers hear no end.
    ///
    /// # Errors
    /// What `after_episode` returns, and the learning errors of [`Trainer::run`].
    ///
    /// # Examples
    /// ```
    /// use hfriq::env::{Environment, MountainCar};
    /// use hfriq::learn::{EndReason, Flow, FriqLearner, LearnError, Trainer};
    /// use hfriq::registry::preset;
    /// let mut env = MountainCar::new();
    /// let config = preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
    /// let base = config.corner_rule_base();
    /// let mut trainer = Trainer::new(FriqLearner::new(config, base).unwrap(), 0);
    /// let outcome = trainer.run_until(&mut env, &mut [], |t, _, _| {
    ///     Ok::<_, LearnError>(if t.episodes() == 3 { Flow::Stop } else { Flow::Continue })
    /// });
    /// assert_eq!(outcome.unwrap().reason, EndReason::Stopped);
    /// assert_eq!(trainer.episodes(), 3);
    /// ```
    pub fn run_until<E: From<LearnError>>(
        &mut self,
        env: &mut dyn Environment,
        observers: &mut [&mut dyn Observer],
        after_episode: impl FnMut(&Trainer, &dyn Environment, &EpisodeRecord) -> Result<Flow, E>,
    ) -> Result<RunOutcome, E> {
        run_episodes(self, env, observers, after_episode)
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
            evaluation: self.evaluation.clone(),
        }
    }

    /// Run one learning episode and apply the stop test to it.
    ///
    /// # Errors
    /// As [`Trainer::run`].
    pub fn run_episode(&mut self, env: &mut dyn Environment) -> Result<EpisodeRecord, LearnError> {
        let (episode, reset_seed) = self.begin_episode();
        let protocol = self.protocol.clone();
        let outcome = play_episode(env, &protocol, reset_seed, episode, &mut Learning(self))?;
        let actions = env.spec().actions.clone();
        self.finish_episode(outcome, &actions, Some(env))
    }

    /// Count a new episode and tell the learner; returns its number and the seed of its
    /// environment reset (the run's seed for the first episode, then none).
    fn begin_episode(&mut self) -> (usize, Option<u64>) {
        self.online = None;
        self.episode += 1;
        self.learner.begin_episode(self.episode);
        (self.episode, if self.episode == 1 { Some(self.seed) } else { None })
    }

    /// Start an episode driven from outside (a loop of the caller's, such as a Python
    /// agent's) in the environment `spec` describes, at `observation`, the environment's
    /// reset, as [`Trainer::run_episode`] would;
    /// returns the action index to take. [`Trainer::online_step`] then takes each step.
    ///
    /// # Errors
    /// As [`Trainer::run_episode`].
    ///
    /// # Examples
    /// ```
    /// use hfriq::env::{Environment, MountainCar, StepOutcome};
    /// use hfriq::learn::RunBuilder;
    /// use hfriq::registry::preset;
    /// let mut env = MountainCar::new();
    /// let params = preset("friq-reference", env.spec()).unwrap();
    /// let (mut driven, mut own) = (RunBuilder::new(params.clone(), env.spec()).build().unwrap(),
    ///                              RunBuilder::new(params, env.spec()).build().unwrap());
    /// let mut obs = [0.0; 2];
    /// env.reset(Some(0), &mut obs);
    /// let spec = env.spec().clone();
    /// let mut action = driven.start_online_episode(&spec, &obs).unwrap();
    /// let record = loop {
    ///     let result: StepOutcome = env.step(action, &mut obs);
    ///     match driven.online_step(&spec, result, &obs).unwrap() {
    ///         Some(record) => break record,
    ///         None => action = driven.online_action().unwrap(),
    ///     }
    /// };
    /// // The same episode as the trainer's own loop gives.
    /// assert_eq!(record, own.run_episode(&mut MountainCar::new()).unwrap());
    /// ```
    pub fn start_online_episode(&mut self, spec: &EnvSpec, observation: &[f64]) -> Result<usize, LearnError> {
        let (episode, _) = self.begin_episode();
        let protocol = self.protocol.clone();
        let run =
            EpisodeRun::start(&protocol, episode, observation, &spec.actions, spec.terminal, &mut Learning(self))?;
        let action = run.action();
        self.online = Some(run);
        Ok(action)
    }

    /// The action index of the episode driven from outside, for its current state; `None`
    /// when no such episode is under way.
    pub fn online_action(&self) -> Option<usize> {
        self.online.as_ref().map(EpisodeRun::action)
    }

    /// One step of the episode driven from outside: the `result` of the action
    /// [`Trainer::online_action`] gave, and the new `observation`. Returns the episode's
    /// record once it has ended (the stop test applied), `None` while it goes on.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `online` when no episode is under way; as
    /// [`Trainer::run_episode`].
    pub fn online_step(
        &mut self,
        spec: &EnvSpec,
        result: StepOutcome,
        observation: &[f64],
    ) -> Result<Option<EpisodeRecord>, LearnError> {
        let Some(mut run) = self.online.take() else {
            return Err(LearnError::param("online", "no episode under way: start one first"));
        };
        let protocol = self.protocol.clone();
        if !run.advance(&protocol, result, observation, &spec.actions, spec.terminal, &mut Learning(self))? {
            self.online = Some(run);
            return Ok(None);
        }
        // No environment of its own here: the window decides alone (the greedy check needs
        // episodes that hfriq drives).
        self.finish_episode(run.outcome(), &spec.actions, None).map(Some)
    }

    /// End the learner's episode over `actions` and apply the stop test to what it gave; its
    /// greedy check runs only with an environment, `env`.
    fn finish_episode(
        &mut self,
        outcome: EpisodeOutcome,
        actions: &[f64],
        env: Option<&mut dyn Environment>,
    ) -> Result<EpisodeRecord, LearnError> {
        let episode = self.episode;
        self.learner.end_episode(actions)?;
        self.total_steps += outcome.steps;
        let now = snapshot(&self.learner);
        let max_q_change = max_change(&self.snapshot, &now);
        self.snapshot = now;
        let test = self.learner.config().params().convergence.clone();
        let rules = self.learner.rule_base().len();
        let (mut record, mut converged) =
            outcome.judge(episode, rules, max_q_change, &test, &mut self.previous, &mut self.recent_rewards);
        let last = episode >= self.learner.config().params().episode.max_episodes;
        if let (Some(env), Some(n)) = (env, test.greedy_check_due(converged, last)) {
            // On a copy: its state cache then stays the learner's own.
            let (protocol, mut probe) = (self.protocol.clone(), self.learner.q_function().clone());
            let mut greedy = Greedy(&mut probe);
            let evaluation = evaluate_on_fresh_seeds(env, &protocol, self.seed, episode, n, &mut greedy)?;
            converged &= evaluation.solves(test.min_reward());
            self.evaluation = Some(evaluation);
        }
        self.converged = converged;
        if converged && self.learner.prune_converged(actions)? > 0 {
            record.rules = self.learner.rule_base().len();
        }
        Ok(record)
    }
}

/// A trainer's state between episodes, as a checkpoint stores it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainerState {
    /// The run's seed.
    pub seed: u64,
    /// Episodes run.
    pub episode: usize,
    /// Steps run.
    pub total_steps: usize,
    /// Whether the stop test has passed.
    pub converged: bool,
    /// The last episode's record (the stop test compares with it).
    pub previous: Option<EpisodeRecord>,
    /// Consequents at the end of the last episode, by rule id.
    pub snapshot: Vec<(RuleId, f64)>,
    /// The exploration stream, where it stands.
    pub exploration: Pcg64,
    /// The reference quirk's update limit.
    pub update_limit: usize,
    /// The rewards of the stop test's window, oldest first.
    #[serde(default)]
    pub recent_rewards: Vec<f64>,
    /// The last greedy evaluation of the stop test.
    #[serde(default)]
    pub evaluation: Option<GreedyEvaluation>,
}

/// The trainer as an episode agent: epsilon-greedy selection, learner updates.
struct Learning<'a>(&'a mut Trainer);

impl Agent for Learning<'_> {
    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        let t = &mut *self.0;
        let epsilon = t.learner.config().params().episode.epsilon;
        let (greedy, value) = t.learner.greedy(state, actions)?;
        if epsilon > 0.0 && t.exploration.random::<f64>() < epsilon {
            let a = t.exploration.random_range(0..actions.len());
            let mut point = state.to_vec();
            point.push(actions[a]);
            return Ok((a, t.learner.q_function_mut().value(&point)?));
        }
        Ok((greedy, value))
    }

    fn learn(&mut self, state: &[f64], action: f64, reward: f64, q_next: f64) -> Result<(), LearnError> {
        super::check_interrupt(self.0.interrupt.as_deref(), self.0.episode)?;
        self.0.learner.update(state, action, reward, q_next).map(|_| ())
    }
}

fn snapshot(learner: &FriqLearner) -> Vec<(RuleId, f64)> {
    let base = learner.rule_base();
    let mut v: Vec<(RuleId, f64)> = base.ids().iter().copied().zip(base.consequents().iter().copied()).collect();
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

impl EpisodeRunner for Trainer {
    fn is_done(&self) -> bool {
        Trainer::is_done(self)
    }

    fn run_episode(&mut self, env: &mut dyn Environment) -> Result<EpisodeRecord, LearnError> {
        Trainer::run_episode(self, env)
    }

    fn summary(&self) -> RunSummary {
        Trainer::summary(self)
    }
}
