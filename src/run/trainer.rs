use super::episode::{EpisodeOutcome, EpisodeProtocol, EpisodeRun, play_episode};
use super::evaluation::GreedyEvaluation;
use super::learner::{Learner, Learning};
use super::training_loop::{EndReason, Flow, RunOutcome};
use super::{EpisodeRecord, LearnError, Observer, RunSummary};
use crate::env::{EnvSpec, Environment, StepOutcome};
use std::collections::VecDeque;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Runs episodes of a [`Learner`] in an [`Environment`] until the stop test passes or the
/// episode budget is spent (docs/design.md §3): the training loop of every learner, FRIQ's
/// ([`crate::learn::FriqLearner`]) and the baseline's ([`crate::baseline::TileSarsa`]).
///
/// Episode: `a = select(s)`; each step `s' = step(a)`, `a' = select(s')`,
/// `update(s, a, r, s', a')`, `s = s'`, `a = a'`; it ends at a terminal state, a truncation or
/// after `max_steps`. Observations are quantised by the observation grid before the learner
/// sees them (the start state only if `quantise_start`). After each episode the stop test
/// judges it, with greedy episodes on fresh seeds where the test asks for them.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// use hfriq::learn::FriqLearner;
/// use hfriq::run::Trainer;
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
pub struct Trainer<L: Learner> {
    pub(crate) learner: L,
    pub(crate) protocol: EpisodeProtocol,
    pub(crate) seed: u64,
    pub(crate) episode: usize,
    pub(crate) total_steps: usize,
    pub(crate) previous: Option<EpisodeRecord>,
    pub(crate) snapshot: L::Snapshot,
    pub(crate) converged: bool,
    pub(crate) recent_rewards: VecDeque<f64>,
    /// The last greedy evaluation of the stop test.
    pub(crate) evaluation: Option<GreedyEvaluation>,
    /// Set from outside (a signal handler) to end the run inside an episode.
    pub(crate) interrupt: Option<Arc<AtomicBool>>,
    /// The episode driven from outside, while one is under way.
    pub(crate) online: Option<EpisodeRun>,
}

impl<L: Learner> Trainer<L> {
    /// A trainer for `learner`; `seed` seeds the environment's first reset and the learner's
    /// streams ([`Learner::start`]).
    pub fn new(mut learner: L, seed: u64) -> Self {
        learner.start(seed);
        Self {
            protocol: learner.protocol(),
            snapshot: learner.snapshot(),
            learner,
            seed,
            episode: 0,
            total_steps: 0,
            previous: None,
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
        self.converged || self.episode >= self.learner.max_episodes()
    }

    /// The learner.
    pub fn learner(&self) -> &L {
        &self.learner
    }

    /// Give up the learner.
    pub fn into_learner(self) -> L {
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

    /// The training loop: run episodes until the stop test passes or `max_episodes` have
    /// run, telling `observers` of each, and after each call `after_episode` with the trainer
    /// and the environment as they stand (to checkpoint them, or to stop early).
    /// Returns why the run ended, with its summary; when `after_episode` stopped it, the
    /// observers hear no end.
    ///
    /// # Errors
    /// What `after_episode` returns, and the learning errors of [`Trainer::run`].
    ///
    /// # Examples
    /// ```
    /// use hfriq::env::{Environment, MountainCar};
    /// use hfriq::learn::FriqLearner;
    /// use hfriq::run::{EndReason, Flow, LearnError, Trainer};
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
        mut after_episode: impl FnMut(&Self, &dyn Environment, &EpisodeRecord) -> Result<Flow, E>,
    ) -> Result<RunOutcome, E> {
        while !self.is_done() {
            let record = self.run_episode(env)?;
            for o in observers.iter_mut() {
                o.on_episode(&record);
            }
            if after_episode(self, env, &record)? == Flow::Stop {
                return Ok(RunOutcome { reason: EndReason::Stopped, summary: self.summary() });
            }
        }
        let summary = self.summary();
        for o in observers.iter_mut() {
            o.on_end(&summary);
        }
        let reason = if summary.converged { EndReason::Converged } else { EndReason::EpisodeLimit };
        Ok(RunOutcome { reason, summary })
    }

    /// The summary of the episodes run so far.
    pub fn summary(&self) -> RunSummary {
        let last = self.previous.as_ref();
        RunSummary {
            episodes: self.episode,
            rules: self.learner.size(),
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
        let mut agent = Learning { learner: &mut self.learner, interrupt: self.interrupt.as_deref(), episode };
        let outcome = play_episode(env, &protocol, reset_seed, episode, &mut agent)?;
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
        let mut agent = Learning { learner: &mut self.learner, interrupt: self.interrupt.as_deref(), episode };
        let run = EpisodeRun::start(&protocol, episode, observation, &spec.actions, spec.terminal, &mut agent)?;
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
        let episode = self.episode;
        let mut agent = Learning { learner: &mut self.learner, interrupt: self.interrupt.as_deref(), episode };
        if !run.advance(&protocol, result, observation, &spec.actions, spec.terminal, &mut agent)? {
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
        self.learner.end_episode(actions, &outcome)?;
        self.total_steps += outcome.steps;
        let now = self.learner.snapshot();
        let max_q_change = L::max_change(&self.snapshot, &now);
        self.snapshot = now;
        let test = self.learner.convergence().clone();
        let size = self.learner.size();
        let (mut record, mut converged) =
            outcome.judge(episode, size, max_q_change, &test, &mut self.previous, &mut self.recent_rewards);
        let last = episode >= self.learner.max_episodes();
        if let (Some(env), Some(n)) = (env, test.greedy_check_due(converged, last)) {
            let evaluation = self.learner.evaluate_on_fresh_seeds(env, &self.protocol, self.seed, episode, n)?;
            converged &= evaluation.solves(test.min_reward());
            self.evaluation = Some(evaluation);
        }
        self.converged = converged;
        if converged && self.learner.after_convergence(actions)? {
            record.rules = self.learner.size();
        }
        Ok(record)
    }
}
