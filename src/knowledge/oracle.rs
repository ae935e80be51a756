//! What the right action is, known without any rule base: Mountain car's dynamics are known
//! and deterministic, so the fewest steps to the goal from every state can be computed by value
//! iteration on a fine grid, and each action judged by exact rollouts from the true state
//! (docs/results.md, *What "correct" means, judged without the base*).

use crate::env::MountainCar;
use crate::rules::ExpertBase;

/// The fine grid [`judge_mountain_car`] solves on (positions × velocities): a step of 0.004
/// in position and 0.0004 in velocity, against the observation grid's 0.205 and 0.028.
pub const ORACLE_GRID: (usize, usize) = (501, 351);

/// Judge every rule of a Mountain car expert base ([`MountainCarOracle::judge_holding`]):
/// its action held while the car stays within `half_widths` of the rule's state, against
/// each of `forces`, `tolerance` steps allowed.
pub fn judge_mountain_car(
    experts: &ExpertBase,
    forces: &[f64],
    half_widths: [f64; 2],
    tolerance: usize,
) -> Vec<Judgement> {
    let oracle = MountainCarOracle::solve(ORACLE_GRID.0, ORACLE_GRID.1);
    experts
        .rules
        .iter()
        .map(|rule| oracle.judge_holding(rule.state[0], rule.state[1], rule.action, forces, half_widths, tolerance))
        .collect()
}

/// The fewest steps to Mountain car's goal from every state, by value iteration on a fine
/// `(position, velocity)` grid with bilinear interpolation between its points; actions are then
/// judged by exact rollouts that follow the greedy policy of that table.
///
/// # Examples
/// ```
/// use hfriq::knowledge::MountainCarOracle;
/// let oracle = MountainCarOracle::solve(201, 161);
/// // At −0.885 moving right, pushing right for as long as the car stays in its grid cell
/// // reaches the goal far sooner than pushing left.
/// let forces = [-1.0, 0.0, 1.0];
/// let judged = oracle.judge_holding(-0.885, 0.014, 1.0, &forces, [0.1025, 0.014], 2);
/// assert!(judged.correct);
/// assert!(judged.steps[2].unwrap() + 50 < judged.steps[0].unwrap());
/// ```
#[derive(Debug, Clone)]
pub struct MountainCarOracle {
    positions: usize,
    velocities: usize,
    /// Steps to the goal at each grid point, position-major.
    steps: Vec<f64>,
}

/// The forces value iteration chooses among: Mountain car's three actions.
const FORCES: [f64; 3] = [-1.0, 0.0, 1.0];
/// The longest episode a rollout follows.
const MAX_ROLLOUT: usize = 5000;

impl MountainCarOracle {
    const X_LO: f64 = MountainCar::WALL;
    const X_HI: f64 = MountainCar::GOAL;
    const V_LO: f64 = -MountainCar::MAX_SPEED;
    const V_HI: f64 = MountainCar::MAX_SPEED;

    /// Solve on a grid of `positions × velocities` points over `[−1.5, 0.45] × [−0.07, 0.07]`
    /// (Gauss–Seidel sweeps until no value changes by more than 1e-9 steps).
    ///
    /// # Panics
    /// When either count is below 2.
    pub fn solve(positions: usize, velocities: usize) -> Self {
        assert!(positions >= 2 && velocities >= 2, "the oracle's grid needs two points a dimension");
        let mut oracle = Self { positions, velocities, steps: vec![0.0; positions * velocities] };
        // The successors of every grid point under every force, computed once.
        let mut successors = Vec::with_capacity(positions * velocities * FORCES.len());
        for i in 0..positions {
            for j in 0..velocities {
                let (x, v) = oracle.point(i, j);
                for force in FORCES {
                    let (x2, v2) = MountainCar::transition(x, v, force);
                    successors.push((x2 < MountainCar::GOAL).then(|| oracle.stencil(x2, v2)));
                }
            }
        }
        for _ in 0..100_000 {
            let mut change = 0.0f64;
            for (cell, options) in successors.chunks_exact(FORCES.len()).enumerate() {
                let best = options
                    .iter()
                    .map(|s| 1.0 + s.map_or(0.0, |s| oracle.at_stencil(&s)))
                    .fold(f64::INFINITY, f64::min);
                change = change.max((best - oracle.steps[cell]).abs());
                oracle.steps[cell] = best;
            }
            if change < 1e-9 {
                break;
            }
        }
        oracle
    }

    /// The grid point `(i, j)`.
    fn point(&self, i: usize, j: usize) -> (f64, f64) {
        let x = Self::X_LO + (Self::X_HI - Self::X_LO) * i as f64 / (self.positions - 1) as f64;
        let v = Self::V_LO + (Self::V_HI - Self::V_LO) * j as f64 / (self.velocities - 1) as f64;
        (x, v)
    }

    /// The four grid points around `(x, v)` and their bilinear weights.
    fn stencil(&self, x: f64, v: f64) -> ([usize; 4], [f64; 4]) {
        let fx = ((x - Self::X_LO) / (Self::X_HI - Self::X_LO) * (self.positions - 1) as f64)
            .clamp(0.0, (self.positions - 1) as f64);
        let fv = ((v - Self::V_LO) / (Self::V_HI - Self::V_LO) * (self.velocities - 1) as f64)
            .clamp(0.0, (self.velocities - 1) as f64);
        let i = (fx.floor() as usize).min(self.positions - 2);
        let j = (fv.floor() as usize).min(self.velocities - 2);
        let (a, b) = (fx - i as f64, fv - j as f64);
        let at = |i: usize, j: usize| i * self.velocities + j;
        (
            [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)],
            [(1.0 - a) * (1.0 - b), a * (1.0 - b), (1.0 - a) * b, a * b],
        )
    }

    fn at_stencil(&self, (cells, weights): &([usize; 4], [f64; 4])) -> f64 {
        cells.iter().zip(weights).map(|(&c, w)| self.steps[c] * w).sum()
    }

    /// The table's estimate of the fewest steps to the goal from `(x, v)`, the goal itself 0.
    pub fn estimate(&self, x: f64, v: f64) -> f64 {
        if x >= MountainCar::GOAL {
            return 0.0;
        }
        self.at_stencil(&self.stencil(x, v))
    }

    /// The table's one-step look-ahead cost of `force` at `(x, v)`.
    fn look_ahead(&self, x: f64, v: f64, force: f64) -> f64 {
        let (x2, v2) = MountainCar::transition(x, v, force);
        1.0 + self.estimate(x2, v2)
    }

    /// The exact number of steps to the goal from `(x, v)` when the first step takes
    /// `first_force` and every later one the table's greedy force; `None` when the goal is
    /// not reached within 5 000 steps.
    pub fn rollout(&self, x: f64, v: f64, first_force: f64) -> Option<usize> {
        let (mut x, mut v) = MountainCar::transition(x, v, first_force);
        for steps in 1..=MAX_ROLLOUT {
            if x >= MountainCar::GOAL {
                return Some(steps);
            }
            (x, v) = MountainCar::transition(x, v, self.greedy(x, v));
        }
        None
    }

    /// The exact number of steps to the goal from `(x, v)` when `force` is held while the car
    /// stays within `half_widths` of `(x, v)` (a rule's cell on an observation grid: half a
    /// grid step each way) and the table's greedy force is taken after; `None` when the goal is
    /// not reached within 5 000 steps. This judges a state → action rule as a learner on a
    /// grid uses it: for every step in its cell, not for one step.
    pub fn rollout_holding(&self, x: f64, v: f64, force: f64, half_widths: [f64; 2]) -> Option<usize> {
        let (x0, v0) = (x, v);
        let inside = |x: f64, v: f64| (x - x0).abs() <= half_widths[0] && (v - v0).abs() <= half_widths[1];
        let (mut x, mut v) = (x, v);
        for steps in 0..MAX_ROLLOUT {
            if x >= MountainCar::GOAL {
                return Some(steps);
            }
            if steps > 0 && !inside(x, v) {
                return self.rollout(x, v, self.greedy(x, v)).map(|rest| steps + rest);
            }
            (x, v) = MountainCar::transition(x, v, force);
        }
        None
    }

    /// The table's greedy force at `(x, v)`.
    pub fn greedy(&self, x: f64, v: f64) -> f64 {
        FORCES.into_iter().min_by(|&a, &b| self.look_ahead(x, v, a).total_cmp(&self.look_ahead(x, v, b))).unwrap_or(0.0)
    }

    /// [`rollout`](Self::rollout) for each of `forces`.
    pub fn action_steps(&self, x: f64, v: f64, forces: &[f64]) -> Vec<Option<usize>> {
        forces.iter().map(|&f| self.rollout(x, v, f)).collect()
    }

    /// Whether `force` at `(x, v)` reaches the goal within `tolerance` steps of the best of
    /// `forces`, each taken for one step ([`rollout`](Self::rollout)), with the steps of each.
    pub fn judge(&self, x: f64, v: f64, force: f64, forces: &[f64], tolerance: usize) -> Judgement {
        judgement(force, forces, tolerance, |f| self.rollout(x, v, f))
    }

    /// [`judge`](Self::judge) with each action held as in
    /// [`rollout_holding`](Self::rollout_holding).
    pub fn judge_holding(
        &self,
        x: f64,
        v: f64,
        force: f64,
        forces: &[f64],
        half_widths: [f64; 2],
        tolerance: usize,
    ) -> Judgement {
        judgement(force, forces, tolerance, |f| self.rollout_holding(x, v, f, half_widths))
    }
}

/// The verdict on `force` among `forces`, each rolled out by `steps_with`.
fn judgement(force: f64, forces: &[f64], tolerance: usize, steps_with: impl Fn(f64) -> Option<usize>) -> Judgement {
    let steps: Vec<Option<usize>> = forces.iter().map(|&f| steps_with(f)).collect();
    let best = steps.iter().flatten().copied().min();
    // The rule's own action is usually one of those just rolled out.
    let own = match forces.iter().position(|&f| f == force) {
        Some(j) => steps[j],
        None => steps_with(force),
    };
    let correct = match (own, best) {
        (Some(own), Some(best)) => own <= best + tolerance,
        _ => false,
    };
    Judgement { correct, steps, own }
}

/// The oracle's verdict on one state → action rule.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Judgement {
    /// The action reaches the goal within the tolerance of the best action.
    pub correct: bool,
    /// Steps to the goal for each action judged among (`None`: not within 5 000 steps).
    pub steps: Vec<Option<usize>>,
    /// Steps to the goal with the rule's own action.
    pub own: Option<usize>,
}

impl Judgement {
    /// The index of the action with the fewest steps (the first of equals).
    pub fn best(&self) -> Option<usize> {
        let fewest = self.steps.iter().flatten().min()?;
        self.steps.iter().position(|s| s.as_ref() == Some(fewest))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One solve for the tests (a second or two unoptimised).
    fn oracle() -> &'static MountainCarOracle {
        static ORACLE: std::sync::OnceLock<MountainCarOracle> = std::sync::OnceLock::new();
        ORACLE.get_or_init(|| MountainCarOracle::solve(251, 201))
    }

    #[test]
    fn the_start_is_about_a_hundred_steps_from_the_goal() {
        // The classic minimum from (−0.5, 0) is a little over 100 steps.
        let o = oracle();
        let best = o.action_steps(-0.5, 0.0, &FORCES).into_iter().flatten().min().unwrap();
        assert!((95..=130).contains(&best), "{best}");
        assert!((o.estimate(-0.5, 0.0) - best as f64).abs() < 5.0);
    }

    #[test]
    fn an_action_held_through_a_cell_is_judged_by_where_it_leads() {
        let o = oracle();
        let cell = [0.1025, 0.014];
        // Swinging left from the bottom, push left to gain height.
        assert!(o.judge_holding(-0.475, -0.014, -1.0, &FORCES, cell, 2).correct);
        assert!(!o.judge_holding(-0.475, -0.014, 1.0, &FORCES, cell, 2).correct);
        // Moving right slowly at −0.885: push right; at 0.14 the car cannot climb, so turn back.
        assert_eq!(o.judge_holding(-0.885, 0.014, 1.0, &FORCES, cell, 2).best(), Some(2));
        assert_eq!(o.judge_holding(0.14, 0.014, 1.0, &FORCES, cell, 2).best(), Some(0));
        // One step of another action changes little: the plain judgement often ties.
        let once = o.judge(-0.5, 0.03, -1.0, &FORCES, 2);
        assert!(once.correct, "{once:?}");
    }

    #[test]
    fn a_state_at_the_goal_costs_nothing_and_one_step_away_costs_one() {
        let o = oracle();
        assert_eq!(o.estimate(0.45, 0.0), 0.0);
        assert_eq!(o.rollout(0.44, 0.03, 1.0), Some(1));
    }
}
