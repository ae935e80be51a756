//! The policy map (the greedy action over a state plane), and the layout it shares with the
//! value map: the plane's frame, the grid drawn as merged boxes, the rules on top.

use super::PlotError;
use super::plane::{GreedyGrid, Plane, greedy_grid};
use super::style::{
    Axis, Canvas, Entry, Frame, INK, Marker, Show, Swatch, WHITE_FILL, action_colours, axis_label, heading, padded,
    render, tint, value_name, with_unit,
};
use crate::learn::QFunction;
use crate::rules::{RuleBase, RuleKind};
use plotters::style::RGBColor;
use std::collections::{BTreeMap, BTreeSet};

/// The size of a map figure.
pub(crate) const MAP_SIZE: (u32, u32) = (900, 660);
/// The left and right edges of a map's frame, and where its legend starts.
const FRAME_LEFT: f64 = 92.0;
const FRAME_RIGHT: f64 = 622.0;
pub(crate) const LEGEND_X: f64 = 652.0;
pub(crate) const LEGEND_WIDTH: f64 = 900.0 - 652.0 - 12.0;

/// The share of an action's colour in its region of the map (the rest is white, so that the
/// rules drawn on top stand out).
const REGION_TINT: f64 = 0.5;

/// The greedy action of `q` over `actions` on the grid of `plane`, coloured by action (the
/// first `LEFT` vermilion, a middle `STOPPED` grey, the last `RIGHT` blue), with every rule
/// drawn at its state (a square for a corner rule, a diamond for an expert rule, a circle for
/// a learned one); `env` names the units of the axes. Ties go to the first action.
///
/// # Errors
/// As [`greedy_grid`].
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// use hfriq::learn::QFunction;
/// use hfriq::plot::{Plane, policy_map_svg};
/// let env = MountainCar::new();
/// let config = hfriq::registry::preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
/// let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
/// let plane = Plane::new(q.base().dimensions(), None, None, &[]).unwrap().with_cells(40, 36);
/// let svg = policy_map_svg(&mut q, &env.spec().actions, &plane, "mountain-car", "Corner rules").unwrap();
/// assert!(svg.contains("greedy force") && svg.contains("velocity (m/step)"));
/// ```
pub fn policy_map_svg(
    q: &mut QFunction,
    actions: &[f64],
    plane: &Plane,
    env: &str,
    title: &str,
) -> Result<String, PlotError> {
    let grid = greedy_grid(q, actions, plane)?;
    let base = q.base();
    let dims = base.dimensions();
    let action_dim = &dims[dims.len() - 1];
    let colours: Vec<RGBColor> = action_colours(actions.len()).into_iter().map(|c| tint(c, REGION_TINT)).collect();
    render(MAP_SIZE, |canvas| {
        let frame = map_frame(canvas, base, plane, &grid, env, title)?;
        cells(canvas, &frame, base, plane, &grid, &grid.best, &colours)?;
        let kinds = rules(canvas, &frame, base, plane)?;
        frame.axes(canvas, Show::ALL)?;
        let entries: Vec<Entry> = actions
            .iter()
            .zip(&colours)
            .map(|(&a, &c)| Entry::new(Swatch::Fill(c), value_name(action_dim, a)))
            .chain(std::iter::once(Entry::new(Swatch::Fill(WHITE_FILL), "outside the rules' ranges")))
            .collect();
        let heading = format!("greedy {}", action_dim.name);
        let y = canvas.legend_column(Some(&heading), &entries, (LEGEND_X, frame.y0), LEGEND_WIDTH)?;
        rules_legend(canvas, &kinds, y + 14.0)?;
        Ok(())
    })
}

/// The heading of a map (title; the fixed dimensions; the grid and the rules) and its frame,
/// the two axes padded so that rules on the range edges are drawn whole.
pub(crate) fn map_frame(
    canvas: &mut Canvas<'_>,
    base: &RuleBase,
    plane: &Plane,
    grid: &GreedyGrid,
    env: &str,
    title: &str,
) -> Result<Frame, PlotError> {
    let dims = base.dimensions();
    let ((x_lo, x_hi), dy) = (plane.x_range(dims), &dims[plane.y()]);
    let mut lines = Vec::new();
    let fixed: Vec<String> =
        plane.fixed().map(|(k, v)| format!("{} = {}", dims[k].name, with_unit(env, &dims[k].name, v))).collect();
    if !fixed.is_empty() {
        lines.push(format!("the other state dimensions fixed at {}", fixed.join(", ")));
    }
    let placed = if plane.states() > 2 { "drawn where they lie in this plane" } else { "drawn at their state" };
    lines.push(format!("{} × {} grid of states; {} rules, {placed}", grid.nx, grid.ny, base.len()));
    let top = heading(canvas, title, &lines)?;
    let (xl, xh) = padded(x_lo, x_hi, 0.03);
    let (yl, yh) = padded(dy.lo, dy.hi, 0.03);
    let x_label = if plane.x_is_angle() {
        format!("{} (rad, from its cos and sin)", plane.x_name(dims))
    } else {
        axis_label(env, &dims[plane.x()].name)
    };
    Ok(Frame {
        x0: FRAME_LEFT,
        y0: top + 8.0,
        x1: FRAME_RIGHT,
        y1: canvas.height - 64.0,
        x: Axis::continuous(xl, xh, x_label, 8),
        y: Axis::continuous(yl, yh, axis_label(env, &dy.name), 8),
    })
}

/// The grid's cells, each coloured as `class` says (`colours[class[cell]]`), cells of one
/// class merged into boxes (runs along x, then runs of equal runs along y), and the outline
/// of the ranges.
pub(crate) fn cells(
    canvas: &Canvas<'_>,
    frame: &Frame,
    base: &RuleBase,
    plane: &Plane,
    grid: &GreedyGrid,
    class: &[usize],
    colours: &[RGBColor],
) -> Result<(), PlotError> {
    let dims = base.dimensions();
    let ((x_lo, x_hi), dy) = (plane.x_range(dims), &dims[plane.y()]);
    let x_edge = |i: usize| frame.px(x_lo + i as f64 / grid.nx as f64 * (x_hi - x_lo), 0.0).0;
    let y_edge = |j: usize| frame.px(0.0, dy.lo + j as f64 / grid.ny as f64 * dy.length()).1;
    // Open boxes: (first cell, last cell, class) -> first row.
    let mut open: BTreeMap<(usize, usize, usize), usize> = BTreeMap::new();
    let mut boxes: Vec<(usize, usize, usize, usize, usize)> = Vec::new();
    for j in 0..=grid.ny {
        let mut runs = Vec::new();
        if j < grid.ny {
            let row = &class[j * grid.nx..(j + 1) * grid.nx];
            let mut start = 0;
            for i in 1..=grid.nx {
                if i == grid.nx || row[i] != row[start] {
                    runs.push((start, i - 1, row[start]));
                    start = i;
                }
            }
        }
        let mut next = BTreeMap::new();
        for run in runs {
            let first_row = open.remove(&run).unwrap_or(j);
            next.insert(run, first_row);
        }
        for ((i0, i1, c), j0) in std::mem::replace(&mut open, next) {
            boxes.push((i0, i1, j0, j - 1, c));
        }
    }
    boxes.sort_unstable();
    for (i0, i1, j0, j1, c) in boxes {
        let colour = colours.get(c).copied().unwrap_or(INK);
        canvas.fill_rect((x_edge(i0), y_edge(j1 + 1)), (x_edge(i1 + 1), y_edge(j0)), colour.into())?;
    }
    canvas.stroke_rect((x_edge(0), y_edge(grid.ny)), (x_edge(grid.nx), y_edge(0)), INK.into(), 1)
}

/// How each kind of rule is drawn.
fn kind_marker(kind: RuleKind) -> (Marker, f64) {
    match kind {
        RuleKind::Corner => (Marker::Square, 4.0),
        RuleKind::Expert => (Marker::Diamond, 4.5),
        RuleKind::Learned => (Marker::Circle, 2.5),
    }
}

/// Every rule at its place in the plane (one marker per place and kind: the rules of one
/// state with different actions share it), learned ones first, expert ones on top. Returns
/// the rules of each kind.
pub(crate) fn rules(
    canvas: &Canvas<'_>,
    frame: &Frame,
    base: &RuleBase,
    plane: &Plane,
) -> Result<Vec<(RuleKind, usize)>, PlotError> {
    let mut counts = Vec::new();
    for kind in [RuleKind::Learned, RuleKind::Corner, RuleKind::Expert] {
        let (shape, r) = kind_marker(kind);
        let mut drawn = BTreeSet::new();
        let mut count = 0;
        for i in (0..base.len()).filter(|&i| base.kind(i) == kind) {
            count += 1;
            let point = base.antecedent(i);
            let at = frame.px(plane.x_of(&point), point[plane.y()]);
            if drawn.insert((at.0.round() as i64, at.1.round() as i64)) {
                let fill = if kind == RuleKind::Corner { None } else { Some(WHITE_FILL) };
                canvas.marker(shape, at, r, fill, INK)?;
            }
        }
        if count > 0 {
            counts.push((kind, count));
        }
    }
    Ok(counts)
}

/// The legend of the rule markers, from `y`.
pub(crate) fn rules_legend(canvas: &mut Canvas<'_>, kinds: &[(RuleKind, usize)], y: f64) -> Result<f64, PlotError> {
    let mut entries = Vec::new();
    for kind in [RuleKind::Corner, RuleKind::Expert, RuleKind::Learned] {
        if let Some((_, n)) = kinds.iter().find(|(k, _)| *k == kind) {
            let (shape, _) = kind_marker(kind);
            let fill = if kind == RuleKind::Corner { None } else { Some(WHITE_FILL) };
            let noun = if *n == 1 { "rule" } else { "rules" };
            entries.push(Entry::new(Swatch::Marker(shape, fill, INK), format!("{kind} {noun} ({n})")));
        }
    }
    canvas.legend_column(Some("rules"), &entries, (LEGEND_X, y), LEGEND_WIDTH)
}
