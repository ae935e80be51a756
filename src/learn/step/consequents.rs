use crate::learn::{ConsequentUpdate, Evaluation, FriqConfig, QFunction, Shift, Weights};

/// The consequent update of a learning step: the rules whose normalised weight at (s, a)
/// exceeds a threshold move by the TD update, as [`ConsequentUpdate`] says, and with the
/// reference's [`UpdateLimit`] when it is on.
#[derive(Debug, Clone)]
pub struct ConsequentStep {
    update: ConsequentUpdate,
    threshold: f64,
    limit: UpdateLimit,
}

/// The reference's quirk (docs/design.md §2.5) as a value: consequent updates touch only the first
/// `rules` rules, the rule count taken at the most recent large TD update before a rule was
/// appended there. The count is kept whether or not the quirk is on (checkpoints carry it);
/// it limits updates only when it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UpdateLimit {
    rules: usize,
    on: bool,
}

impl UpdateLimit {
    /// A large TD update: the rules there now are the ones later updates touch.
    pub fn on_large_update(&mut self, rule_count: usize) {
        if self.on {
            self.rules = rule_count;
        }
    }

    /// Rule `index` was removed: the limit keeps pointing at the same rules.
    pub fn on_removed(&mut self, index: usize) {
        if index < self.rules {
            self.rules -= 1;
        }
    }

    /// How many rules an update may touch.
    pub fn rules(&self) -> usize {
        if self.on { self.rules } else { usize::MAX }
    }
}

impl ConsequentStep {
    /// The update `config` asks for, for a learner starting with `rule_count` rules.
    pub fn of(config: &FriqConfig, rule_count: usize) -> Self {
        let p = &config.params;
        Self {
            update: p.update.rule,
            threshold: p.update.weight_threshold,
            limit: UpdateLimit { rules: rule_count, on: p.update.update_limit },
        }
    }

    /// The reference quirk's limit.
    pub fn limit_mut(&mut self) -> &mut UpdateLimit {
        &mut self.limit
    }

    /// The quirk's rule count (a checkpoint keeps it).
    pub fn limit_count(&self) -> usize {
        self.limit.rules
    }

    /// Restore the quirk's rule count from a checkpoint, for a base of `rule_count` rules.
    pub fn restore_limit_count(&mut self, count: usize, rule_count: usize) {
        self.limit.rules = count.min(rule_count);
    }

    /// Spread `dq` over the rules near (s, a) with the weights of its evaluation `at`.
    ///
    /// # Errors
    /// The index of the first rule whose consequent would not be finite, and that value.
    pub fn apply(&self, at: Evaluation<'_>, dq: f64) -> Result<(), (usize, f64)> {
        let shift = self.shift(at.value(), dq);
        at.update(self.limit.rules(), self.threshold, shift)
    }

    /// Spread `dq` over the rules near (s, a), where `Q(s, a) = q_sa`, with its `weights`
    /// taken before rules moved.
    ///
    /// # Errors
    /// As [`ConsequentStep::apply`].
    pub fn apply_with(&self, q: &mut QFunction, weights: &Weights, q_sa: f64, dq: f64) -> Result<(), (usize, f64)> {
        q.update_with(weights, self.limit.rules(), self.threshold, self.shift(q_sa, dq))
    }

    fn shift(&self, q_sa: f64, dq: f64) -> Shift {
        match self.update {
            ConsequentUpdate::Reference => Shift::From { start: q_sa, dq },
            ConsequentUpdate::Eq4 => Shift::Own { dq },
        }
    }
}
