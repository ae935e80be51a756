use super::PlotError;
use crate::fri::FriError;
use crate::learn::QFunction;
use crate::rules::Dimension;

/// A plane through the state space: two state dimensions as axes, every other state
/// dimension fixed at a value, and a grid of cells over the two ranges.
///
/// # Examples
/// ```
/// use hfriq::plot::Plane;
/// use hfriq::rules::Dimension;
/// let dims = [Dimension::new("cos_theta", -1.0, 1.0), Dimension::new("sin_theta", -1.0, 1.0),
///             Dimension::new("velocity", -8.0, 8.0), Dimension::new("torque", -2.0, 2.0)];
/// let plane = Plane::new(&dims, Some("sin_theta"), Some("velocity"), &[("cos_theta".into(), 1.0)]).unwrap();
/// assert_eq!((plane.x(), plane.y()), (1, 2));
/// assert_eq!(plane.fixed().collect::<Vec<_>>(), [(0, 1.0)]);
/// assert!(Plane::new(&dims, Some("speed"), None, &[]).is_err());
/// assert!(Plane::new(&dims, Some("torque"), None, &[]).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Plane {
    x: usize,
    /// With an angle as x: the dimension of its sine (`x` is its cosine), the axis then the
    /// angle itself over [−π, π].
    x_sine: Option<usize>,
    y: usize,
    /// A whole state: the fixed values (the plane's own two coordinates are set per cell).
    state: Vec<f64>,
    /// Grid cells along x and y.
    cells: (usize, usize),
}

/// The two of at least two state dimensions with the most terms, in their order.
fn most_terms(states: &[Dimension]) -> (usize, usize) {
    let mut order: Vec<usize> = (0..states.len()).collect();
    // A stable sort keeps the earlier of equally many first.
    order.sort_by_key(|&k| std::cmp::Reverse(states[k].terms.len()));
    (order[0].min(order[1]), order[0].max(order[1]))
}

/// The angles among the state dimensions: pairs named `cos_X` and `sin_X` (Gymnasium's
/// Pendulum and Acrobot observe an angle so), as (cosine, sine, `X`).
pub fn angle_pairs(states: &[Dimension]) -> Vec<(usize, usize, String)> {
    states
        .iter()
        .enumerate()
        .filter_map(|(c, d)| {
            let name = d.name.strip_prefix("cos_")?;
            let s = states.iter().position(|e| e.name.strip_prefix("sin_") == Some(name))?;
            Some((c, s, name.to_string()))
        })
        .collect()
}

/// The index of the state dimension `name` among `dimensions` (the last is the action).
fn state_index(dimensions: &[Dimension], name: &str) -> Result<usize, PlotError> {
    let states = &dimensions[..dimensions.len().saturating_sub(1)];
    let available = states.iter().map(|d| d.name.as_str()).collect::<Vec<_>>().join(", ");
    if let Some(k) = states.iter().position(|d| d.name == name) {
        return Ok(k);
    }
    if dimensions.last().is_some_and(|d| d.name == name) {
        return Err(PlotError::ActionDimension { name: name.into(), available });
    }
    Err(PlotError::UnknownDimension { name: name.into(), available })
}

impl Plane {
    /// The plane of the state dimensions named `x` and `y` of a rule base with `dimensions`
    /// (states, then the action): by default the two state dimensions with the most terms
    /// (rule positions), the earlier first on a tie and as x (with only `x` named, `y` is the
    /// first other one). Every other state dimension is fixed at the value
    /// `at` gives it, or the middle of its range. The grid is 200 × 180 cells (see
    /// [`Plane::with_cells`]).
    ///
    /// # Errors
    /// [`PlotError::UnknownDimension`] or [`PlotError::ActionDimension`] for a name that is
    /// not a state dimension, [`PlotError::SameDimension`], [`PlotError::AxisFixed`] for an
    /// `at` of one of the two axes, [`PlotError::OutOfRange`] for a value outside its range,
    /// [`PlotError::TooFewDimensions`].
    pub fn new(
        dimensions: &[Dimension],
        x: Option<&str>,
        y: Option<&str>,
        at: &[(String, f64)],
    ) -> Result<Self, PlotError> {
        let states = dimensions.len().saturating_sub(1);
        if states < 2 {
            return Err(PlotError::TooFewDimensions { found: states });
        }
        let angles = angle_pairs(&dimensions[..states]);
        let angle_named = |name: &str| angles.iter().find(|(_, _, a)| a == name).map(|&(c, s, _)| (c, s));
        // An angle's name (`theta` of cos_theta and sin_theta) as x draws the angle itself.
        let (x, x_sine) = match x.map(|name| (name, angle_named(name))) {
            Some((_, Some((c, s)))) => (Some(c), Some(s)),
            Some((name, None)) => (Some(state_index(dimensions, name)?), None),
            None => (None, None),
        };
        let in_pair = |k: usize| angles.iter().any(|&(c, s, _)| k == c || k == s);
        if let Some(name) = y.filter(|&name| angle_named(name).is_some()) {
            let velocity = (0..states).find(|&k| !in_pair(k)).map_or_else(String::new, |k| dimensions[k].name.clone());
            return Err(PlotError::AngleOnY { name: name.into(), velocity });
        }
        let y = y.map(|name| state_index(dimensions, name)).transpose()?;
        let (x, x_sine, y) = match (x, y) {
            (Some(x), Some(y)) => (x, x_sine, y),
            (Some(x), None) => (x, x_sine, (0..states).find(|&k| k != x && Some(k) != x_sine).unwrap_or(0)),
            (None, Some(y)) => (usize::from(y == 0), None, y),
            // By default an angle against the first dimension that is no angle (its velocity).
            (None, None) => match (angles.first(), (0..states).find(|&k| !in_pair(k))) {
                (Some(&(c, s, _)), Some(y)) => (c, Some(s), y),
                _ => {
                    let (x, y) = most_terms(&dimensions[..states]);
                    (x, None, y)
                }
            },
        };
        if x == y || x_sine == Some(y) {
            return Err(PlotError::SameDimension { name: dimensions[y].name.clone() });
        }
        let mut state: Vec<f64> = dimensions[..states].iter().map(|d| (d.lo + d.hi) / 2.0).collect();
        // The other angles at 0 (cos 1, sin 0): the middle of the (cos, sin) square is no angle.
        for &(c, s, _) in angles.iter().filter(|&&(c, _, _)| c != x) {
            if (dimensions[c].lo..=dimensions[c].hi).contains(&1.0)
                && (dimensions[s].lo..=dimensions[s].hi).contains(&0.0)
            {
                (state[c], state[s]) = (1.0, 0.0);
            }
        }
        for (name, value) in at {
            let k = state_index(dimensions, name)?;
            if k == x || k == y || Some(k) == x_sine {
                return Err(PlotError::AxisFixed { name: name.clone() });
            }
            let d = &dimensions[k];
            if !(d.lo..=d.hi).contains(value) {
                return Err(PlotError::OutOfRange { name: name.clone(), value: *value, lo: d.lo, hi: d.hi });
            }
            state[k] = *value;
        }
        Ok(Self { x, x_sine, y, state, cells: (200, 180) })
    }

    /// The x axis's range: the angle's [−π, π], or the dimension's.
    pub fn x_range(&self, dimensions: &[Dimension]) -> (f64, f64) {
        match self.x_sine {
            Some(_) => (-std::f64::consts::PI, std::f64::consts::PI),
            None => (dimensions[self.x].lo, dimensions[self.x].hi),
        }
    }

    /// The name of the x axis: the angle's (`theta`), or the dimension's.
    pub fn x_name(&self, dimensions: &[Dimension]) -> String {
        let name = &dimensions[self.x].name;
        match self.x_sine {
            Some(_) => name.strip_prefix("cos_").unwrap_or(name).to_string(),
            None => name.clone(),
        }
    }

    /// Whether the x axis is an angle drawn from its cosine and sine.
    pub fn x_is_angle(&self) -> bool {
        self.x_sine.is_some()
    }

    /// Where the state (or rule antecedent) `point` lies along x.
    pub fn x_of(&self, point: &[f64]) -> f64 {
        match self.x_sine {
            Some(s) => point[s].atan2(point[self.x]),
            None => point[self.x],
        }
    }

    /// Set the x coordinate `value` into `state`.
    fn set_x(&self, state: &mut [f64], value: f64) {
        match self.x_sine {
            Some(s) => (state[self.x], state[s]) = (value.cos(), value.sin()),
            None => state[self.x] = value,
        }
    }

    /// `NAME=VALUE` as a name and a number.
    ///
    /// # Errors
    /// [`PlotError::Setting`] when it is not one.
    pub fn parse_setting(text: &str) -> Result<(String, f64), PlotError> {
        let (name, value) = text.split_once('=').ok_or_else(|| PlotError::Setting(text.into()))?;
        let value: f64 = value.trim().parse().map_err(|_| PlotError::Setting(text.into()))?;
        if !value.is_finite() {
            return Err(PlotError::Setting(text.into()));
        }
        Ok((name.trim().to_string(), value))
    }

    /// The same plane with a grid of `nx` × `ny` cells (at least 2 × 2).
    #[must_use]
    pub fn with_cells(mut self, nx: usize, ny: usize) -> Self {
        self.cells = (nx.max(2), ny.max(2));
        self
    }

    /// The index of the x axis's dimension.
    pub fn x(&self) -> usize {
        self.x
    }

    /// The index of the y axis's dimension.
    pub fn y(&self) -> usize {
        self.y
    }

    /// Grid cells along x and y.
    pub fn cells(&self) -> (usize, usize) {
        self.cells
    }

    /// The other state dimensions and the values they are fixed at.
    pub fn fixed(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.state.iter().copied().enumerate().filter(|&(k, _)| k != self.x && k != self.y && Some(k) != self.x_sine)
    }

    /// The number of state dimensions.
    pub fn states(&self) -> usize {
        self.state.len()
    }
}

/// The greedy action and its value at the centre of each cell of a plane's grid, row by row
/// from the lowest y (cell `(i, j)` at index `j * nx + i`).
#[derive(Debug, Clone, PartialEq)]
pub struct GreedyGrid {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// The index of the greedy action (ties to the first).
    pub best: Vec<usize>,
    /// `max_a Q(s, a)`.
    pub value: Vec<f64>,
}

/// The greedy action and value of `q` over the actions `actions` at every cell of `plane`.
///
/// # Errors
/// [`PlotError::Interpolation`] when the plane's dimensions are not the rule base's or a
/// state lies outside the interpolator's universes; [`PlotError::NoData`] without actions.
pub fn greedy_grid(q: &mut QFunction, actions: &[f64], plane: &Plane) -> Result<GreedyGrid, PlotError> {
    if actions.is_empty() {
        return Err(PlotError::NoData("no actions to choose from".into()));
    }
    let dims = q.base().dimensions().to_vec();
    if dims.len() != plane.states() + 1 {
        return Err(FriError::DimensionMismatch { expected: dims.len() - 1, found: plane.states() }.into());
    }
    let (nx, ny) = plane.cells;
    let ((x_lo, x_hi), dy) = (plane.x_range(&dims), &dims[plane.y]);
    let mut state = plane.state.clone();
    let (mut best, mut value) = (Vec::with_capacity(nx * ny), Vec::with_capacity(nx * ny));
    for j in 0..ny {
        state[plane.y] = dy.lo + (j as f64 + 0.5) / ny as f64 * dy.length();
        for i in 0..nx {
            plane.set_x(&mut state, x_lo + (i as f64 + 0.5) / nx as f64 * (x_hi - x_lo));
            let (a, v) = q.best_action(&state, actions)?;
            best.push(a);
            value.push(v);
        }
    }
    Ok(GreedyGrid { nx, ny, best, value })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::{Environment, MountainCar};
    use crate::registry::preset;
    use crate::rules::RuleKind;

    fn mountain_car() -> (QFunction, Vec<f64>) {
        let env = MountainCar::new();
        let config = preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
        let q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
        (q, env.spec().actions.clone())
    }

    #[test]
    fn the_default_plane_is_that_of_the_dimensions_with_most_terms() {
        let env = crate::env::CartPole::new();
        let params = preset("friq-reference", env.spec()).unwrap();
        let plane = Plane::new(&params.rules.dimensions, None, None, &[]).unwrap();
        // cart_velocity has three terms, pole_angle nine, the others two.
        assert_eq!((plane.x(), plane.y()), (1, 2));
        let (q, _) = mountain_car();
        let plane = Plane::new(q.base().dimensions(), None, None, &[]).unwrap();
        assert_eq!((plane.x(), plane.y()), (0, 1));
    }

    #[test]
    fn the_grid_follows_the_rules() {
        let (mut q, actions) = mountain_car();
        // RIGHT is worth more everywhere right of the middle, LEFT everywhere else.
        for (p, a, value) in [(0.3, 1.0, 100.0), (-1.3, -1.0, 100.0)] {
            q.push(RuleKind::Learned, &[p, 0.0, a], value, None).unwrap();
        }
        let plane = Plane::new(q.base().dimensions(), None, None, &[]).unwrap().with_cells(20, 4);
        let grid = greedy_grid(&mut q, &actions, &plane).unwrap();
        assert_eq!((grid.nx, grid.ny, grid.best.len()), (20, 4, 80));
        // The row next above velocity 0, where the two rules are.
        let row = &grid.best[2 * 20..3 * 20];
        assert_eq!(row[19], 2, "far right: RIGHT");
        assert_eq!(row[1], 0, "near the left edge (beside the corners): LEFT");
        assert!(grid.value.iter().all(|v| *v > 0.0));
    }

    #[test]
    fn an_angle_observed_as_cos_and_sin_is_drawn_as_the_angle() {
        let spec = crate::registry::make("gym-acrobot").unwrap().spec().clone();
        let params = preset("friq-dense", &spec).unwrap();
        let dims = &params.rules.dimensions;
        assert_eq!(angle_pairs(&dims[..6]).iter().map(|p| p.2.as_str()).collect::<Vec<_>>(), ["theta1", "theta2"]);
        let plane = Plane::new(dims, None, None, &[]).unwrap();
        assert!(plane.x_is_angle());
        assert_eq!((plane.x_name(dims), dims[plane.y()].name.as_str()), ("theta1".to_string(), "velocity1"));
        // The other link straight (cos 1, sin 0), the other velocity at 0.
        assert_eq!(plane.fixed().collect::<Vec<_>>(), [(2, 1.0), (3, 0.0), (5, 0.0)]);
        assert!((plane.x_of(&[0.0, 1.0, 1.0, 0.0, 0.0, 0.0]) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let on_y = Plane::new(dims, Some("velocity1"), Some("theta2"), &[]).unwrap_err().to_string();
        assert!(
            on_y.starts_with("'theta2' is an angle drawn from its cosine and sine, along x only: pass --x theta2"),
            "{on_y}"
        );
        let named = Plane::new(dims, Some("theta2"), Some("velocity2"), &[]).unwrap();
        assert_eq!((named.x(), named.y(), named.x_name(dims)), (2, 5, "theta2".to_string()));
        // The raw plane stays: cos against sin.
        let raw = Plane::new(dims, Some("cos_theta1"), Some("sin_theta1"), &[]).unwrap();
        assert!(!raw.x_is_angle());
        let cfg = params.check_for(&spec).unwrap();
        let mut q = QFunction::new(cfg.corner_rule_base(), cfg.five().clone()).unwrap();
        let grid = greedy_grid(&mut q, &spec.actions, &plane.with_cells(8, 4)).unwrap();
        assert_eq!(grid.best.len(), 32);
    }

    #[test]
    fn bad_names_and_values_are_named() {
        let (q, _) = mountain_car();
        let dims = q.base().dimensions();
        let e = Plane::new(dims, Some("speed"), None, &[]).unwrap_err().to_string();
        assert!(e.contains("'speed'") && e.contains("position, velocity"), "{e}");
        let e = Plane::new(dims, Some("force"), None, &[]).unwrap_err().to_string();
        assert!(e.contains("action dimension"), "{e}");
        let e = Plane::new(dims, Some("position"), Some("position"), &[]).unwrap_err().to_string();
        assert!(e.contains("both axes"), "{e}");
        assert!(matches!(Plane::parse_setting("velocity"), Err(PlotError::Setting(_))));
        assert!(matches!(Plane::parse_setting("velocity=fast"), Err(PlotError::Setting(_))));
        assert_eq!(Plane::parse_setting(" velocity = 0.01").unwrap(), ("velocity".into(), 0.01));
        let e = Plane::new(dims, None, None, &[("velocity".into(), 0.0)]).unwrap_err().to_string();
        assert!(e.contains("velocity"), "{e}");
    }
}
