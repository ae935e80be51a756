use super::RuleEditor;
use super::{TunedConsequents, TuningParams};
use crate::fri::FriError;
use crate::rules::RuleKind;

/// Halvings of a tuning step tried before it is given up.
const MAX_HALVINGS: u32 = 8;

// The step of `GradientTuning::step`, documented there.
fn tune<E: RuleEditor + ?Sized>(
    q: &mut E,
    point: &[f64],
    td: f64,
    params: &TuningParams,
) -> Result<Vec<usize>, FriError> {
    let gradient = q.gradient(point)?;
    let not_finite = gradient
        .d_consequent
        .iter()
        .enumerate()
        .chain(gradient.d_antecedent.iter().flat_map(|column| column.iter().enumerate()));
    if let Some((index, &value)) = not_finite.into_iter().find(|(_, v)| !v.is_finite()) {
        return Err(FriError::NotFiniteGradient { index, value });
    }
    let lengths: Vec<f64> = q.base().dimensions().iter().map(|d| d.length()).collect();
    let target = q.value(point)? + td;
    let mut steps: Vec<RuleStep> = Vec::new();
    for (i, &w) in gradient.d_consequent.iter().enumerate() {
        if w <= params.weight_threshold {
            continue;
        }
        let dq = if params.consequents == TunedConsequents::Gradient { 2.0 * params.eta * td * w } else { 0.0 };
        let dx: Vec<f64> = if q.base().kind(i) == RuleKind::Corner {
            vec![0.0; lengths.len()]
        } else {
            lengths
                .iter()
                .enumerate()
                .map(|(k, &length)| {
                    let limit = params.max_step * length;
                    (2.0 * params.eta * td * gradient.d_antecedent[k][i]).clamp(-limit, limit)
                })
                .collect()
        };
        if dq != 0.0 || dx.iter().any(|&s| s != 0.0) {
            steps.push(RuleStep { index: i, x0: q.base().antecedent(i), q0: q.base().q(i), dx, dq });
        }
    }
    // A step whose first-order change of Q(point) passes the target overshoots however FIVE
    // bends, so it starts scaled to land on the target (with a small TD error and a steep
    // rule, the clamped full step can be thousands of times too long for the halvings).
    let predicted: f64 = steps
        .iter()
        .map(|s| {
            let slope: f64 = s.dx.iter().enumerate().map(|(k, &dx)| dx * gradient.d_antecedent[k][s.index]).sum();
            s.dq * gradient.d_consequent[s.index] + slope
        })
        .sum();
    let mut scale = if predicted.abs() > td.abs() { td.abs() / predicted.abs() } else { 1.0 };
    for _ in 0..=MAX_HALVINGS {
        for s in &steps {
            for (k, (&x, &dx)) in s.x0.iter().zip(&s.dx).enumerate() {
                q.set_coordinate(s.index, k, x + scale * dx)?;
            }
            q.set_q(s.index, s.q0 + scale * s.dq);
        }
        if (target - q.value(point)?).abs() <= td.abs() {
            return Ok(steps.iter().map(|s| s.index).collect());
        }
        scale /= 2.0;
    }
    for s in &steps {
        for (k, &x) in s.x0.iter().enumerate() {
            q.set_coordinate(s.index, k, x)?;
        }
        q.set_q(s.index, s.q0);
    }
    Ok(Vec::new())
}

/// One rule's part of a tuning step: where it was, and its full step.
struct RuleStep {
    index: usize,
    x0: Vec<f64>,
    q0: f64,
    dx: Vec<f64>,
    dq: f64,
}

/// Gradient tuning as one part of the learning step (paper 3.1), built once from its
/// parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GradientTuning {
    params: TuningParams,
}

impl GradientTuning {
    /// Tuning with `params` (checked by the learner's parameters).
    pub fn new(params: TuningParams) -> Self {
        Self { params }
    }

    /// Its parameters.
    pub fn params(&self) -> &TuningParams {
        &self.params
    }

    /// Whether the tuned rules' consequents take the learner's consequent update (the
    /// gradient step then moves antecedents only).
    pub fn leaves_consequents_to_learner(&self) -> bool {
        self.params.consequents == TunedConsequents::Update
    }

    /// One gradient step on the rules near `point` that shrinks the TD error `td` for a fixed
    /// target `Q(point) + td` (paper eq. 13–16 with the sign that reduces it; docs/design.md §6.1):
    /// `x += 2 eta td dQ(point)/dx` for each antecedent coordinate (and, with
    /// [`TunedConsequents::Gradient`], the consequent) of every rule whose normalised weight
    /// exceeds the threshold. Corner rules keep their antecedents; moved antecedents stay inside
    /// their ranges and move at most `max_step` of their dimension's length.
    ///
    /// FIVE is far from linear near a rule, so a full step can overshoot the target. A step whose
    /// linear prediction passes the target is first shortened to land on it; then the step is
    /// halved until the TD error is no larger than before (at most 8 times), and dropped if it
    /// never is. Returns the indices of the rules that moved.
    ///
    /// # Errors
    /// [`FriError`] when `point` lies outside a universe.
    ///
    /// # Examples
    /// ```
    /// use hfriq::env::{Environment, MountainCar};
    /// use hfriq::knowledge::{GradientTuning, TunedConsequents, TuningParams};
    /// use hfriq::learn::QFunction;
    /// use hfriq::registry::preset;
    /// use hfriq::rules::RuleKind;
    /// let env = MountainCar::new();
    /// let config = preset("paper", env.spec()).unwrap().check_for(env.spec()).unwrap();
    /// let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
    /// q.push(RuleKind::Learned, &[-0.5, 0.0, 1.0], 100.0, None).unwrap();
    /// let point = [-0.45, 0.01, 1.0];
    /// let before = q.value(&point).unwrap();
    /// let target = 0.0;
    /// let params = TuningParams { consequents: TunedConsequents::Gradient, ..TuningParams::default() };
    /// GradientTuning::new(params).step(&mut q, &point, target - before).unwrap();
    /// assert!((q.value(&point).unwrap() - target).abs() < (before - target).abs());
    /// ```
    pub fn step<E: RuleEditor + ?Sized>(&self, q: &mut E, point: &[f64], td: f64) -> Result<Vec<usize>, FriError> {
        tune(q, point, td, &self.params)
    }
}
