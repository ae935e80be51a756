use crate::knowledge::RuleEditor;
use crate::learn::QFunction;

/// Traces below this are dropped: with γλ = 0.9 after about 90 steps.
const TRACE_FLOOR: f64 = 1e-4;

/// Replacing eligibility traces over indexed parameters, kept sparse: FRIQ(λ)'s over the
/// rules, the tile-coding baseline's over its features. Each TD update decays every trace
/// by γλ, sets the trace of each parameter that takes part in `(s, a)` to at least its weight
/// there (a rule's normalised weight, a tile's 1), and moves every traced parameter by the
/// update times its trace, so that a TD error reaches the parameters of the steps before it.
///
/// Sparse traces ([`EligibilityTraces::new`]) keep a list of the traced parameters, for many
/// parameters of which few are traced (the tiles). Dense ones ([`EligibilityTraces::dense`])
/// pass over every parameter in one loop, for a rule base whose every rule takes a share of
/// every update (a weight threshold of 0). Both give every trace the same bits.
#[derive(Debug, Clone, PartialEq)]
pub struct EligibilityTraces {
    decay: f64,
    traces: Vec<f64>,
    /// The parameters whose trace is not zero, in the order they were traced (sparse only).
    active: Vec<usize>,
    dense: bool,
}

impl EligibilityTraces {
    /// Sparse traces of decay `gamma * lambda` over `len` parameters, all zero.
    pub fn new(gamma: f64, lambda: f64, len: usize) -> Self {
        Self { decay: gamma * lambda, traces: vec![0.0; len], active: Vec::new(), dense: false }
    }

    /// Dense traces of decay `gamma * lambda` over `len` parameters, all zero.
    pub fn dense(gamma: f64, lambda: f64, len: usize) -> Self {
        Self { dense: true, ..Self::new(gamma, lambda, len) }
    }

    /// Forget every trace (a new episode).
    pub fn clear(&mut self) {
        if self.dense {
            self.traces.fill(0.0);
            return;
        }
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
        if self.dense {
            // Decay, drop below the floor and trace each parameter in one pass.
            let (decay, n) = (self.decay, weights.len().min(self.traces.len()));
            let (head, tail) = self.traces.split_at_mut(n);
            for (t, &w) in head.iter_mut().zip(weights) {
                let v = decayed(*t, decay);
                // `v.max(w)` for the finite, non-negative traces and weights here, as a
                // select the compiler vectorises.
                *t = if w > threshold && w > v { w } else { v };
            }
            tail.iter_mut().for_each(|t| *t = decayed(*t, decay));
            return;
        }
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

    /// Trace each of the binary features `features` at 1, the traces already decayed for this
    /// step ([`EligibilityTraces::apply_to_and_decay`] of the step before, or a new episode's).
    pub fn mark_features(&mut self, features: &[usize]) {
        for &i in features {
            self.mark(i, 1.0);
        }
    }

    /// Decay every trace, dropping the ones that fall below the floor.
    fn decay_all(&mut self) {
        let (decay, traces) = (self.decay, &mut self.traces);
        if self.dense {
            traces.iter_mut().for_each(|t| *t = decayed(*t, decay));
            return;
        }
        self.active.retain(|&i| {
            traces[i] = decayed(traces[i], decay);
            traces[i] != 0.0
        });
    }

    fn mark(&mut self, i: usize, trace: f64) {
        if self.traces[i] == 0.0 && !self.dense {
            self.active.push(i);
        }
        self.traces[i] = self.traces[i].max(trace);
    }

    /// Each traced parameter and its trace: in the order they were traced (sparse), or of
    /// their indices (dense).
    pub fn active(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        let dense = self.dense.then(|| self.traces.iter().copied().enumerate().filter(|&(_, t)| t != 0.0));
        let sparse = (!self.dense).then(|| self.active.iter().map(|&i| (i, self.traces[i])));
        dense.into_iter().flatten().chain(sparse.into_iter().flatten())
    }

    /// Move each traced rule's consequent by `dq` times its trace, but `skip` (a rule just
    /// inserted, whose consequent already holds the update).
    ///
    /// # Errors
    /// The first rule whose consequent would not be finite, and that value (it keeps its old one).
    pub fn apply(&self, q: &mut QFunction, dq: f64, skip: Option<usize>) -> Result<(), (usize, f64)> {
        if self.dense {
            let consequents = q.consequents_mut();
            debug_assert_eq!(consequents.len(), self.traces.len(), "a trace for every rule");
            let n = consequents.len().min(self.traces.len());
            let (consequents, traces) = (&mut consequents[..n], &self.traces[..n]);
            // Branch-free passes the compiler vectorises: the check, then the moves. A rule
            // with no trace keeps its bits (a −0 too); a non-finite move anywhere falls to the
            // ordered loop below, which reports the first.
            let finite = consequents.iter().zip(traces).fold(true, |ok, (&c, &t)| ok & (c + dq * t).is_finite());
            if finite {
                let kept = skip.filter(|&i| i < n).map(|i| (i, consequents[i]));
                self.apply_to(consequents, dq);
                if let Some((i, c)) = kept {
                    consequents[i] = c;
                }
                return Ok(());
            }
        }
        for (i, trace) in self.active().filter(|&(i, _)| Some(i) != skip) {
            let v = q.base().q(i) + dq * trace;
            if !v.is_finite() {
                return Err((i, v));
            }
            q.set_q(i, v);
        }
        Ok(())
    }

    /// Move each traced parameter of `values` by `step` times its trace (sparse traces, in
    /// the order they were traced; dense, in index order, as a select the compiler
    /// vectorises, so that a parameter with no trace keeps its bits, a −0 too): the
    /// tile-coding baseline's weight update, and the moves of [`EligibilityTraces::apply`]
    /// once it has found them all finite.
    pub fn apply_to(&self, values: &mut [f64], step: f64) {
        if self.dense {
            for (v, &t) in values.iter_mut().zip(&self.traces) {
                *v = if t != 0.0 { *v + step * t } else { *v };
            }
            return;
        }
        for &i in &self.active {
            values[i] += step * self.traces[i];
        }
    }

    /// [`EligibilityTraces::apply_to`], then the decay of every trace that the next step's
    /// [`EligibilityTraces::visit_features`] would make, in the same pass over the traced
    /// parameters (sparse traces; for [`EligibilityTraces::mark_features`] next). The same bits
    /// as the two passes: each value moves by the trace it has now, and each trace decays by
    /// the same product, only a step sooner.
    pub fn apply_to_and_decay(&mut self, values: &mut [f64], step: f64) {
        if self.dense {
            self.apply_to(values, step);
            self.decay_all();
            return;
        }
        let (decay, traces) = (self.decay, &mut self.traces);
        self.active.retain(|&i| {
            values[i] += step * traces[i];
            traces[i] = decayed(traces[i], decay);
            traces[i] != 0.0
        });
    }

    /// The trace of parameter `i`.
    pub fn trace(&self, i: usize) -> f64 {
        self.traces[i]
    }
}

/// `trace * decay`, or 0 below the floor.
#[inline(always)]
fn decayed(trace: f64, decay: f64) -> f64 {
    let v = trace * decay;
    if v >= TRACE_FLOOR { v } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_traces_give_the_bits_of_sparse_ones() {
        use rand::RngExt;
        let mut rng = crate::seeds::stream(3, "test/traces");
        let (mut sparse, mut dense) = (EligibilityTraces::new(1.0, 0.9, 40), EligibilityTraces::dense(1.0, 0.9, 40));
        for step in 0..300 {
            if step % 37 == 36 {
                sparse.push(0.7);
                dense.push(0.7);
            }
            let n = sparse.traces.len();
            let weights: Vec<f64> =
                (0..n).map(|_| if rng.random::<f64>() < 0.3 { rng.random::<f64>() } else { 0.0 }).collect();
            sparse.visit(&weights, 0.0);
            dense.visit(&weights, 0.0);
            assert_eq!(sparse.traces, dense.traces, "step {step}");
            let mut by_index: Vec<(usize, f64)> = sparse.active().collect();
            by_index.sort_by_key(|&(i, _)| i);
            assert_eq!(by_index, dense.active().collect::<Vec<_>>());
        }
        sparse.clear();
        dense.clear();
        assert_eq!(sparse.traces, dense.traces);
    }

    #[test]
    fn dense_and_sparse_traces_move_the_consequents_alike() {
        use rand::RngExt;
        let spec = crate::registry::make("gym-mountain-car").unwrap().spec().clone();
        let config = crate::registry::preset("friq-dense", &spec).unwrap().check_for(&spec).unwrap();
        let mut q_sparse = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
        let mut q_dense = q_sparse.clone();
        let n = q_sparse.base().len();
        let mut rng = crate::seeds::stream(4, "test/traces-apply");
        let (mut sparse, mut dense) = (EligibilityTraces::new(1.0, 0.9, n), EligibilityTraces::dense(1.0, 0.9, n));
        for step in 0..200 {
            let weights: Vec<f64> =
                (0..n).map(|_| if rng.random::<f64>() < 0.3 { rng.random::<f64>() } else { 0.0 }).collect();
            sparse.visit(&weights, 0.0);
            dense.visit(&weights, 0.0);
            let dq = rng.random::<f64>() * 2.0 - 1.0;
            let skip = (step % 50 == 7).then_some(step % n);
            sparse.apply(&mut q_sparse, dq, skip).unwrap();
            dense.apply(&mut q_dense, dq, skip).unwrap();
            assert_eq!(q_sparse.base().consequents(), q_dense.base().consequents(), "step {step}");
        }
        // A move that is not finite names the first traced rule and writes nothing before it.
        let before = q_dense.base().consequents().to_vec();
        let first = dense.active().next().unwrap().0;
        assert_eq!(dense.apply(&mut q_dense, f64::INFINITY, None), Err((first, f64::INFINITY)));
        assert_eq!(q_dense.base().consequents(), &before[..]);
        // One that overflows at a later rule: the traced rules before it move, it and the
        // rest keep their values, as in index order.
        let traced: Vec<(usize, f64)> = dense.active().collect();
        let (late, trace) = traced[traced.len() / 2];
        q_dense.set_q(late, f64::MAX);
        let dq = 1e300 / trace;
        let v = f64::MAX + dq * trace;
        assert_eq!(dense.apply(&mut q_dense, dq, None), Err((late, v)));
        let after = q_dense.base().consequents();
        for &(i, t) in &traced {
            let expected = if i < late {
                before[i] + dq * t
            } else if i == late {
                f64::MAX
            } else {
                before[i]
            };
            assert_eq!(after[i], expected, "rule {i}");
        }
    }

    #[test]
    fn apply_to_moves_each_traced_value_by_the_step_times_its_trace() {
        let (mut sparse, mut dense) = (EligibilityTraces::new(1.0, 0.5, 4), EligibilityTraces::dense(1.0, 0.5, 4));
        for t in [&mut sparse, &mut dense] {
            t.visit_features(&[2, 0]);
            t.visit_features(&[2]);
        }
        let (mut a, mut b) = ([1.0, -0.0, 3.0, 4.0], [1.0, -0.0, 3.0, 4.0]);
        sparse.apply_to(&mut a, 2.0);
        dense.apply_to(&mut b, 2.0);
        // Rule 0 traced at 0.5, rule 2 at 1; the others keep their bits.
        assert_eq!(a, [2.0, -0.0, 5.0, 4.0]);
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
    }

    #[test]
    fn applying_then_decaying_in_one_pass_gives_the_bits_of_the_two_passes() {
        use rand::RngExt;
        let mut rng = crate::seeds::stream(5, "test/fused-traces");
        let (mut two, mut fused) = (EligibilityTraces::new(0.99, 0.9, 64), EligibilityTraces::new(0.99, 0.9, 64));
        let (mut a, mut b) = (vec![0.0; 64], vec![0.0; 64]);
        for step in 0..400 {
            if step % 97 == 0 {
                two.clear();
                fused.clear();
            }
            let features: Vec<usize> = (0..4).map(|_| rng.random_range(0..64)).collect();
            let td = rng.random::<f64>() - 0.5;
            two.visit_features(&features);
            two.apply_to(&mut a, td);
            fused.mark_features(&features);
            fused.apply_to_and_decay(&mut b, td);
            assert_eq!(
                a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
        }
        assert!(a.iter().filter(|x| **x != 0.0).count() > 32, "most values moved");
    }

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
