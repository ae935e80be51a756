use crate::knowledge::RuleEditor;
use crate::learn::QFunction;

/// Traces below this are dropped: with γλ = 0.9 after about 90 steps.
const TRACE_FLOOR: f64 = 1e-4;

/// Replacing eligibility traces over indexed parameters, kept sparse: FRIQ(λ)'s over the
/// rules, the tile-coding baseline's over its features. Each TD update decays every trace
/// by γλ, sets the trace of each parameter that takes part in `(s, a)` to at least its weight
/// there (a rule's normalised weight, a tile's 1), and moves every traced parameter by the
/// update times its trace, so that a TD error reaches the parameters of the steps before it.
#[derive(Debug, Clone, PartialEq)]
pub struct EligibilityTraces {
    decay: f64,
    traces: Vec<f64>,
    /// The parameters whose trace is not zero.
    active: Vec<usize>,
}

impl EligibilityTraces {
    /// Traces of decay `gamma * lambda` over `len` parameters, all zero.
    pub fn new(gamma: f64, lambda: f64, len: usize) -> Self {
        Self { decay: gamma * lambda, traces: vec![0.0; len], active: Vec::new() }
    }

    /// Forget every trace (a new episode).
    pub fn clear(&mut self) {
        for &i in &self.active {
            self.traces[i] = 0.0;
        }
        self.active.clear();
    }

    /// A parameter appended (a rule inserted): decay every trace, then trace it at `trace`.
    pub fn push(&mut self, trace: f64) {
        self.traces.push(0.0);
        self.decay_all();
        self.mark(self.traces.len() - 1, trace);
    }

    /// Decay every trace, then trace the parameters whose weight in `weights` exceeds
    /// `threshold`.
    pub fn visit(&mut self, weights: &[f64], threshold: f64) {
        self.decay_all();
        for (i, &w) in weights.iter().enumerate() {
            if w > threshold {
                self.mark(i, w);
            }
        }
    }

    /// Decay every trace, then trace each of the binary features `features` at 1.
    pub fn visit_features(&mut self, features: &[usize]) {
        self.decay_all();
        for &i in features {
            self.mark(i, 1.0);
        }
    }

    /// Decay every trace, dropping the ones that fall below the floor.
    fn decay_all(&mut self) {
        let (decay, traces) = (self.decay, &mut self.traces);
        self.active.retain(|&i| {
            traces[i] *= decay;
            let keep = traces[i] >= TRACE_FLOOR;
            if !keep {
                traces[i] = 0.0;
            }
            keep
        });
    }

    fn mark(&mut self, i: usize, trace: f64) {
        if self.traces[i] == 0.0 {
            self.active.push(i);
        }
        self.traces[i] = self.traces[i].max(trace);
    }

    /// Each traced parameter and its trace.
    pub fn active(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.active.iter().map(|&i| (i, self.traces[i]))
    }

    /// Move each traced rule's consequent by `dq` times its trace, but `skip` (a rule just
    /// inserted, whose consequent already holds the update).
    ///
    /// # Errors
    /// The first rule whose consequent would not be finite, and that value (it keeps its old one).
    pub fn apply(&self, q: &mut QFunction, dq: f64, skip: Option<usize>) -> Result<(), (usize, f64)> {
        for (i, trace) in self.active().filter(|&(i, _)| Some(i) != skip) {
            let v = q.base().q(i) + dq * trace;
            if !v.is_finite() {
                return Err((i, v));
            }
            q.set_q(i, v);
        }
        Ok(())
    }

    /// The trace of parameter `i`.
    pub fn trace(&self, i: usize) -> f64 {
        self.traces[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traces_decay_replace_and_clear() {
        let mut t = EligibilityTraces::new(1.0, 0.5, 3);
        t.visit(&[0.8, 0.2, 0.0], 0.05);
        assert_eq!((t.trace(0), t.trace(1), t.trace(2)), (0.8, 0.2, 0.0));
        t.visit(&[0.3, 0.0, 0.7], 0.05);
        // Rule 0: max(0.8 · 0.5, 0.3); rule 1 decays; rule 2 is new.
        assert_eq!((t.trace(0), t.trace(1), t.trace(2)), (0.4, 0.1, 0.7));
        t.push(1.0);
        assert_eq!((t.trace(0), t.trace(3)), (0.2, 1.0));
        t.visit_features(&[1]);
        assert_eq!((t.trace(0), t.trace(1), t.trace(3)), (0.1, 1.0, 0.5));
        t.clear();
        assert!((0..4).all(|i| t.trace(i) == 0.0));
    }
}
