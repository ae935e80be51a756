use super::{FriqConfig, FriqLearner, FriqParams};
use crate::env::EnvSpec;
use crate::knowledge::{ExpertPlacement, advise, inject_with, teach};
use crate::rules::{ExpertBase, RuleBase};
use crate::run::{LearnError, Trainer};

/// One place where a run is assembled: parameters checked against the environment, the
/// corner rules of eq. 3, expert rules injected (HFRIQ), the learner and its trainer.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// use hfriq::learn::RunBuilder;
/// use hfriq::registry::preset;
/// let mut env = MountainCar::new();
/// let mut params = preset("friq-reference", env.spec()).unwrap();
/// params.episode.max_episodes = 3;
/// let mut trainer = RunBuilder::new(params, env.spec()).seed(0).build().unwrap();
/// assert_eq!(trainer.run(&mut env, &mut []).unwrap().rules, 29);
/// ```
#[derive(Debug, Clone)]
pub struct RunBuilder {
    params: FriqParams,
    env: String,
    state_dims: usize,
    actions: Vec<f64>,
    experts: Option<(ExpertBase, f64)>,
    initial: Option<RuleBase>,
    seed: u64,
    preset: Option<String>,
}

impl RunBuilder {
    /// A run of `params` on the environment described by `spec`, seed 0, no expert rules.
    pub fn new(params: FriqParams, spec: &EnvSpec) -> Self {
        Self {
            params,
            env: spec.name.clone(),
            state_dims: spec.observation.len(),
            actions: spec.actions.clone(),
            experts: None,
            initial: None,
            seed: 0,
            preset: None,
        }
    }

    /// Name the preset `params` are (the rule base records it, so that commands reading it
    /// later interpolate it as it was learned).
    pub fn preset(mut self, name: &str) -> Self {
        self.preset = Some(name.to_string());
        self
    }

    /// Inject `experts` before learning, with consequent `q_init` (the environment's own is
    /// `hfriq::registry::expert_q`).
    pub fn experts(mut self, experts: ExpertBase, q_init: f64) -> Self {
        self.experts = Some((experts, q_init));
        self
    }

    /// Start from `base` (a saved rule base) instead of the corner rules.
    pub fn starting_from(mut self, base: RuleBase) -> Self {
        self.initial = Some(base);
        self
    }

    /// The seed of every random stream of the run.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The parameters, unchecked.
    pub fn params(&self) -> &FriqParams {
        &self.params
    }

    /// The checked configuration.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming the first bad field.
    pub fn config(&self) -> Result<FriqConfig, LearnError> {
        self.params.clone().check(self.state_dims, &self.actions)
    }

    /// The learner, starting from the corner rules (or the base given) and the injected
    /// expert rules.
    ///
    /// # Errors
    /// A bad parameter; [`LearnError::Rules`] for a starting rule base of other dimensions
    /// than the parameters', an expert rule outside the ranges or a `q_init` that is not
    /// finite.
    pub fn learner(&self) -> Result<FriqLearner, LearnError> {
        let config = self.config()?;
        let mut initial = match &self.initial {
            Some(base) => {
                base.check_dimensions(&config.params().rules.dimensions)?;
                base.clone()
            }
            None => config.corner_rule_base(),
        };
        initial.set_env(Some(self.env.clone()));
        // The run's parameters are what the base learns with from here on, so a starting base
        // learned with a preset but continued with other parameters names none.
        initial.set_preset(self.preset.clone());
        let injection = config.params().injection.clone();
        let experts = self.experts.as_ref().map(|(experts, q_init)| (experts, *q_init));
        // Added rules go in before the learner is made; taught ones are fitted by its Q-function.
        if let (Some((experts, q)), ExpertPlacement::Rules) = (experts, injection.placement) {
            let reach = config.expert_reach();
            inject_with(&mut initial, experts, q, &injection, &self.actions, reach.as_deref())?;
        }
        let mut learner = FriqLearner::new(config, initial)?;
        match (experts, injection.placement, injection.advice) {
            (Some((experts, q)), ExpertPlacement::Taught, _) => {
                teach(learner.q_function_mut(), experts, q, &injection, &self.actions)?;
            }
            (Some((experts, _)), ExpertPlacement::Advised, Some(advice)) => {
                // An expert speaks over its cell and fades into the next: one grid step.
                let widths: Vec<f64> = learner.config().cell_half_widths().iter().map(|h| 2.0 * h).collect();
                advise(learner.q_function_mut(), experts, advice.bonus, &widths, &self.actions)?;
            }
            _ => {}
        }
        learner.merge_initial()?;
        Ok(learner)
    }

    /// The trainer of the run.
    ///
    /// # Errors
    /// As [`RunBuilder::learner`].
    pub fn build(&self) -> Result<Trainer<FriqLearner>, LearnError> {
        Ok(Trainer::new(self.learner()?, self.seed))
    }
}
