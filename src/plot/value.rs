//! The value map: `max_a Q` over a state plane as a heat map with a colour bar.

use super::PlotError;
use super::plane::{Plane, greedy_grid};
use super::policy::{LEGEND_X, MAP_SIZE, cells, map_frame, rules, rules_legend};
use super::style::{Rect, Show, render, viridis};
use crate::learn::QFunction;

/// The colour bands of the heat map: each band a twentieth of the value range.
const BANDS: usize = 20;

/// `max_a Q(s, a)` of `q` over `actions` on the grid of `plane`, in 20 bands of the viridis
/// colour map (dark violet lowest, yellow highest) with a colour bar, and the rules drawn at
/// their states as on the policy map; `env` names the units of the axes.
///
/// # Errors
/// As [`greedy_grid`].
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// use hfriq::learn::QFunction;
/// use hfriq::plot::{Plane, value_map_svg};
/// let env = MountainCar::new();
/// let config = hfriq::registry::preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
/// let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
/// let plane = Plane::new(q.base().dimensions(), None, None, &[]).unwrap().with_cells(40, 36);
/// let svg = value_map_svg(&mut q, &env.spec().actions, &plane, "mountain-car", "Corner rules").unwrap();
/// assert!(svg.contains("max over force of Q"));
/// ```
pub fn value_map_svg(
    q: &mut QFunction,
    actions: &[f64],
    plane: &Plane,
    env: &str,
    title: &str,
) -> Result<String, PlotError> {
    let grid = greedy_grid(q, actions, plane)?;
    let finite = grid.value.iter().copied().filter(|v| v.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, f64::min);
    let hi = finite.fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(PlotError::NoData("the Q-function has no finite value on the plane".into()));
    }
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 1.0, hi + 1.0) };
    let band_of = |v: f64| (((v - lo) / (hi - lo) * BANDS as f64).floor().max(0.0) as usize).min(BANDS - 1);
    let class: Vec<usize> = grid.value.iter().map(|&v| band_of(v)).collect();
    let colours: Vec<_> = (0..BANDS).map(|b| viridis((b as f64 + 0.5) / BANDS as f64)).collect();
    let base = q.base();
    let action_name = &base.dimensions()[base.dimensions().len() - 1].name;
    render(MAP_SIZE, |canvas| {
        let frame = map_frame(canvas, base, plane, &grid, env, title)?;
        cells(canvas, &frame, base, plane, &grid, &class, &colours)?;
        let kinds = rules(canvas, &frame, base, plane)?;
        frame.axes(canvas, Show::ALL)?;
        let bar = Rect { x0: LEGEND_X, y0: frame.y0 + 22.0, x1: LEGEND_X + 22.0, y1: frame.y0 + 300.0 };
        canvas.colour_bar(bar, lo, hi, &colours, &format!("max over {action_name} of Q (return)"))?;
        rules_legend(canvas, &kinds, bar.y1 + 24.0)?;
        Ok(())
    })
}
