//! What the figures share: text sizes and colours, axes with readable ticks and units, markers,
//! legends, a colour bar, and a canvas that remembers where every text went, so that a label
//! is only put where no other text is.

use super::errors::{PlotError, draw_error};
use crate::rules::Dimension;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::FontTransform;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The font family of every text (the SVG viewer's sans-serif).
pub(crate) const FONT: &str = "sans-serif";
/// Text sizes, as plotters counts them (the SVG font size is 1/1.24 of it).
pub(crate) const TITLE: f64 = 20.0;
pub(crate) const SUBTITLE: f64 = 14.0;
pub(crate) const LABEL: f64 = 15.0;
pub(crate) const TICK: f64 = 13.0;
pub(crate) const SMALL: f64 = 12.0;

/// Text and axes.
pub(crate) const INK: RGBColor = RGBColor(33, 33, 33);
/// Notes and secondary lines.
pub(crate) const MUTED: RGBColor = RGBColor(100, 100, 100);
/// White, as a fill.
pub(crate) const WHITE_FILL: RGBColor = RGBColor(255, 255, 255);
/// Grid lines.
pub(crate) const FAINT: RGBColor = RGBColor(228, 228, 228);
/// The Okabe–Ito colours, told apart with every kind of colour vision.
pub(crate) const ORANGE: RGBColor = RGBColor(230, 159, 0);
pub(crate) const SKY: RGBColor = RGBColor(86, 180, 233);
pub(crate) const GREEN: RGBColor = RGBColor(0, 158, 115);
pub(crate) const YELLOW: RGBColor = RGBColor(240, 228, 66);
pub(crate) const BLUE: RGBColor = RGBColor(0, 114, 178);
pub(crate) const VERMILION: RGBColor = RGBColor(213, 94, 0);
pub(crate) const PURPLE: RGBColor = RGBColor(204, 121, 167);
pub(crate) const GREY: RGBColor = RGBColor(110, 110, 110);

/// One colour per action, in the actions' order: the first (`LEFT`) vermilion, the last
/// (`RIGHT`) blue, a middle one (`STOPPED`) grey, more from the Okabe–Ito set.
pub(crate) fn action_colours(n: usize) -> Vec<RGBColor> {
    match n {
        0 => Vec::new(),
        1 => vec![BLUE],
        2 => vec![VERMILION, BLUE],
        3 => vec![VERMILION, GREY, BLUE],
        4..=8 => [VERMILION, BLUE, GREEN, ORANGE, PURPLE, SKY, YELLOW, GREY].iter().copied().take(n).collect(),
        // More actions than distinct hues: they are ordered values (cart-pole's 21 forces), so
        // a diverging scale from vermilion (the lowest) through light grey to blue.
        _ => (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                if t < 0.5 { mix(VERMILION, LIGHT, t * 2.0) } else { mix(LIGHT, BLUE, t * 2.0 - 1.0) }
            })
            .collect(),
    }
}

/// The middle of the diverging action scale.
const LIGHT: RGBColor = RGBColor(225, 225, 225);

/// `a` moved toward `b` by `share`.
fn mix(a: RGBColor, b: RGBColor, share: f64) -> RGBColor {
    let one = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * share).round().clamp(0.0, 255.0) as u8;
    RGBColor(one(a.0, b.0), one(a.1, b.1), one(a.2, b.2))
}

/// `colour` mixed with white: `share` of the colour.
pub(crate) fn tint(colour: RGBColor, share: f64) -> RGBColor {
    let mix = |c: u8| (f64::from(c) * share + 255.0 * (1.0 - share)).round().clamp(0.0, 255.0) as u8;
    RGBColor(mix(colour.0), mix(colour.1), mix(colour.2))
}

/// The viridis colour map at `t` in [0, 1] (dark violet to yellow, even in lightness).
pub(crate) fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let at = t * (STOPS.len() - 1) as f64;
    let i = (at.floor() as usize).min(STOPS.len() - 2);
    let f = at - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// An axis label: the dimension's name and, where it is known, its unit in parentheses.
///
/// # Examples
/// ```
/// assert_eq!(hfriq::plot::axis_label("gym-cart-pole", "pole_angle"), "pole_angle (rad)");
/// assert_eq!(hfriq::plot::axis_label("custom", "x"), "x");
/// ```
pub fn axis_label(env: &str, dimension: &str) -> String {
    match crate::registry::unit_of(env, dimension) {
        Some(unit) => format!("{dimension} ({unit})"),
        None => dimension.to_string(),
    }
}

/// `value` of `dimension` with its unit: `0 rad/s`, `0.5` where the unit is not known.
pub(crate) fn with_unit(env: &str, dimension: &str, value: f64) -> String {
    let number = format_number(value, decimals_for(value));
    match crate::registry::unit_of(env, dimension) {
        Some(crate::registry::DIMENSIONLESS) | None => number,
        Some(unit) => format!("{number} {unit}"),
    }
}

/// The name of `value` on `dimension`: its linguistic term and the number (`LEFT (-1)`), or
/// the number alone.
pub(crate) fn value_name(dimension: &Dimension, value: f64) -> String {
    let number = format_number(value, decimals_for(value));
    match dimension.term_of(value) {
        Some((term, true)) => format!("{} ({number})", term.name),
        _ => number,
    }
}

/// The decimals that show `x` to 4 places without trailing zeros.
fn decimals_for(x: f64) -> usize {
    (0..4).find(|&d| ((x * 10f64.powi(d as i32)).round() - x * 10f64.powi(d as i32)).abs() < 1e-9).unwrap_or(4)
}

/// `x` with `decimals` decimals, and no minus sign on a zero.
///
/// # Examples
/// ```
/// assert_eq!(hfriq::plot::format_number(1000.0, 0), "1000");
/// assert_eq!(hfriq::plot::format_number(-0.0001, 2), "0.00");
/// assert_eq!(hfriq::plot::format_number(0.035, 3), "0.035");
/// assert_eq!(hfriq::plot::format_number(-1.7e308, 0), "-1.700e308");
/// ```
pub fn format_number(x: f64, decimals: usize) -> String {
    if x.abs() >= 1e15 {
        // Beyond the digits an f64 holds: in scientific notation.
        return format!("{x:.3e}");
    }
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// Ticks at round numbers (steps of 1, 2 or 5 times a power of ten) inside `[lo, hi]`, at
/// most `max_ticks + 1` of them, and the decimals their labels need (0 for integer steps).
///
/// # Examples
/// ```
/// let (ticks, decimals) = hfriq::plot::nice_ticks(0.0, 1000.0, 5);
/// assert_eq!((ticks, decimals), (vec![0.0, 200.0, 400.0, 600.0, 800.0, 1000.0], 0));
/// let (ticks, decimals) = hfriq::plot::nice_ticks(-0.07, 0.07, 7);
/// assert_eq!((ticks.len(), decimals), (7, 2));
/// ```
pub fn nice_ticks(lo: f64, hi: f64, max_ticks: usize) -> (Vec<f64>, usize) {
    use plotters::coord::ranged1d::Ranged;
    let span = hi - lo;
    if !(span.is_finite() && span > 1e-9 * lo.abs().max(hi.abs())) {
        return (vec![lo], decimals_for(lo));
    }
    // plotters' key points: 1, 2 or 5 times a power of ten apart, at most the points asked for.
    let ticks = plotters::coord::types::RangedCoordf64::from(lo..hi).key_points(max_ticks.max(1) + 1);
    let step = match ticks.as_slice() {
        [a, b, ..] if b > a => b - a,
        _ => span,
    };
    // At most 12: a label needs no more than f64 holds over a span of 1e-9 of its values.
    let decimals = (-(step * (1.0 + 1e-9)).log10().floor()).clamp(0.0, 12.0) as usize;
    (ticks, decimals)
}

/// `[lo, hi]` widened by `share` of its length on each side (so that points on the edges are
/// drawn whole); a single value is widened by one.
pub(crate) fn padded(lo: f64, hi: f64, share: f64) -> (f64, f64) {
    let span = hi - lo;
    let (a, b) = if span > 0.0 { (lo - span * share, hi + span * share) } else { (lo - 1.0, hi + 1.0) };
    // Values near the ends of f64 are drawn unpadded rather than out to infinity.
    if a.is_finite() && b.is_finite() { (a, b) } else { (lo, hi) }
}

/// An axis: its range, ticks and label.
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub ticks: Vec<f64>,
    decimals: usize,
    pub label: String,
    /// Whether values map by their logarithm.
    log: bool,
    /// Whether tick labels of a thousand and more read `20k`, `1M` (every such tick a whole
    /// number of its unit).
    compact: bool,
}

impl Axis {
    /// An axis over `[lo, hi]` with at most about `max_ticks` round ticks.
    pub fn continuous(lo: f64, hi: f64, label: impl Into<String>, max_ticks: usize) -> Self {
        // A span that is only rounding noise (a flat value surface) is drawn as a flat one.
        let (lo, hi) = if hi - lo > 1e-9 * lo.abs().max(hi.abs()) {
            (lo, hi)
        } else {
            let mid = lo + (hi - lo) / 2.0;
            padded(mid, mid, 0.0)
        };
        let (ticks, decimals) = nice_ticks(lo, hi, max_ticks);
        Self { lo, hi, ticks, decimals, label: label.into(), log: false, compact: false }
    }

    /// A logarithmic axis over `[lo, hi]` of counts: ticks at 1, 2 and 5 times the powers of
    /// ten inside it (only the powers where that would give more than ten; round ticks as a
    /// linear axis has them where fewer than two would fit), labelled `500`, `20k`, `1M` when
    /// every tick of a thousand and more is a whole number of thousands or millions, in full
    /// otherwise. A `lo` that is not a positive number is 1, a `hi` not above `lo` (or not
    /// finite) ten times `lo`.
    pub fn log10(lo: f64, hi: f64, label: impl Into<String>) -> Self {
        let lo = if lo > 0.0 && lo.is_finite() { lo } else { 1.0 };
        let hi = if hi > lo && hi.is_finite() { hi } else { lo * 10.0 };
        let decades = (lo.log10().floor() as i32)..=(hi.log10().ceil() as i32);
        let within = |multiples: &[f64]| -> Vec<f64> {
            decades
                .clone()
                .flat_map(|k| multiples.iter().map(move |m| m * 10f64.powi(k)))
                .filter(|t| *t >= lo * (1.0 - 1e-9) && *t <= hi * (1.0 + 1e-9))
                .collect()
        };
        let (mut ticks, mut decimals) = (within(&[1.0, 2.0, 5.0]), 0);
        if ticks.len() > 10 {
            ticks = within(&[1.0]);
        } else if ticks.len() < 2 {
            // Less than a step of 1, 2, 5 wide: round ticks as a linear axis has them.
            (ticks, decimals) = nice_ticks(lo, hi, 4);
        }
        let compact = ticks.iter().all(|&t| match t.abs() {
            m if m >= 1e6 => (t / 1e6).fract() == 0.0,
            m if m >= 1e3 => (t / 1e3).fract() == 0.0,
            _ => true,
        });
        Self { lo, hi, ticks, decimals, label: label.into(), log: true, compact }
    }

    /// An axis of counts: ticks at integers only.
    pub fn integer(lo: f64, hi: f64, label: impl Into<String>, max_ticks: usize) -> Self {
        let mut axis = Self::continuous(lo, hi, label, max_ticks);
        if axis.decimals > 0 {
            axis.ticks.retain(|t| t.fract() == 0.0);
            axis.decimals = 0;
        }
        axis
    }

    /// A tick's label.
    pub fn format(&self, x: f64) -> String {
        match x.abs() {
            m if self.compact && m >= 1e6 => format!("{}M", format_number(x / 1e6, 0)),
            m if self.compact && m >= 1e3 => format!("{}k", format_number(x / 1e3, 0)),
            _ => format_number(x, self.decimals),
        }
    }

    /// Where `x` falls between `from` and `to` (pixels).
    fn map(&self, x: f64, from: f64, to: f64) -> f64 {
        let share = if self.log {
            (x.max(f64::MIN_POSITIVE).log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (x - self.lo) / (self.hi - self.lo)
        };
        from + share * (to - from)
    }
}

/// A box on the canvas (pixels; y grows downward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    /// The square of half-side `r` around `(x, y)`.
    pub fn around((x, y): (f64, f64), r: f64) -> Self {
        Self { x0: x - r, y0: y - r, x1: x + r, y1: y + r }
    }

    /// Whether the two boxes share some area.
    pub fn overlaps(&self, other: &Rect) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }

    /// Whether it lies inside `other`.
    pub fn inside(&self, other: &Rect) -> bool {
        self.x0 >= other.x0 && self.x1 <= other.x1 && self.y0 >= other.y0 && self.y1 <= other.y1
    }

    /// It widened by `by` on every side.
    pub fn grown(&self, by: f64) -> Self {
        Self { x0: self.x0 - by, y0: self.y0 - by, x1: self.x1 + by, y1: self.y1 + by }
    }
}

/// The width of one character, in ems of the SVG font size (a sans-serif's, rounded up).
fn char_width(c: char) -> f64 {
    match c {
        'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' | 'I' | '·' => 0.34,
        ' ' | '(' | ')' | '[' | ']' | 'f' | 't' | 'r' | '-' | '/' => 0.42,
        'm' | 'w' | 'M' | 'W' | '%' | '@' | '—' | '×' | '→' | '≤' | '≥' => 1.0,
        'A'..='Z' | '#' | '&' | '±' => 0.76,
        _ => 0.64,
    }
}

/// The width (pixels) a text of size `size` takes.
pub(crate) fn text_width(text: &str, size: f64) -> f64 {
    text.chars().map(char_width).sum::<f64>() * size / 1.24
}

/// How much wider a bold text is than a regular one (rounded up).
pub(crate) const BOLD: f64 = 1.15;

/// The height (pixels) of a line of text of size `size`.
pub(crate) fn text_height(size: f64) -> f64 {
    size / 1.24 * 1.2
}

/// The box of `text` drawn at `(x, y)`: vertically centred there, horizontally as `h` says.
pub(crate) fn text_box(text: &str, size: f64, (x, y): (f64, f64), h: HPos) -> Rect {
    let (w, half) = (text_width(text, size), text_height(size) / 2.0);
    let x0 = match h {
        HPos::Left => x,
        HPos::Center => x - w / 2.0,
        HPos::Right => x - w,
    };
    Rect { x0, y0: y - half, x1: x0 + w, y1: y + half }
}

/// `text` cut (with an ellipsis) to fit in `max_width` pixels at size `size`.
pub(crate) fn fit(text: &str, size: f64, max_width: f64) -> String {
    if text_width(text, size) <= max_width {
        return text.to_string();
    }
    let mut out = String::new();
    for c in text.chars() {
        let next = format!("{out}{c}…");
        if text_width(&next, size) > max_width {
            break;
        }
        out.push(c);
    }
    format!("{}…", out.trim_end())
}

/// Marker shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Marker {
    Circle,
    Square,
    Diamond,
    Triangle,
    Cross,
}

/// What a legend entry shows beside its text.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A line of the colour and width.
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor),
    /// A translucent band of the colour, with its median line.
    Band(RGBColor),
    /// A filled box.
    Fill(RGBColor),
    /// A marker: shape, fill (none: hollow) and outline.
    Marker(Marker, Option<RGBColor>, RGBColor),
    /// A short vertical tick.
    Tick(RGBColor),
}

/// One legend entry.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub swatch: Swatch,
    pub text: String,
}

impl Entry {
    pub fn new(swatch: Swatch, text: impl Into<String>) -> Self {
        Self { swatch, text: text.into() }
    }
}

/// The width of a legend swatch and the gap after it.
const SWATCH: f64 = 24.0;
const SWATCH_GAP: f64 = 7.0;

/// A drawing surface that remembers where its texts are.
pub(crate) struct Canvas<'a> {
    area: DrawingArea<SVGBackend<'a>, Shift>,
    texts: Vec<Rect>,
    pub width: f64,
    pub height: f64,
}

/// Draw a figure of `size` pixels on a white canvas, as SVG text.
///
/// # Errors
/// What `draw` returns, or [`PlotError::Draw`].
pub(crate) fn render(
    size: (u32, u32),
    draw: impl FnOnce(&mut Canvas<'_>) -> Result<(), PlotError>,
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let area = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        area.fill(&WHITE).map_err(draw_error)?;
        let mut canvas = Canvas { area, texts: Vec::new(), width: f64::from(size.0), height: f64::from(size.1) };
        draw(&mut canvas)?;
        canvas.area.present().map_err(draw_error)?;
    }
    Ok(svg)
}

/// A point in whole pixels.
fn px((x, y): (f64, f64)) -> (i32, i32) {
    (x.round() as i32, y.round() as i32)
}

impl Canvas<'_> {
    /// Draw `text` at `(x, y)` (vertically centred), and remember its box.
    pub fn text(
        &mut self,
        text: &str,
        at: (f64, f64),
        size: f64,
        h: HPos,
        colour: RGBColor,
    ) -> Result<Rect, PlotError> {
        self.styled(text, at, size, h, colour, false)
    }

    /// Draw `text`, bold when `bold`.
    pub fn styled(
        &mut self,
        text: &str,
        at: (f64, f64),
        size: f64,
        h: HPos,
        colour: RGBColor,
        bold: bool,
    ) -> Result<Rect, PlotError> {
        let font = (FONT, size).into_font();
        let font = if bold { font.style(FontStyle::Bold) } else { font };
        let style = font.color(&colour).pos(Pos::new(h, VPos::Center));
        self.area.draw(&Text::new(text.to_string(), px(at), style)).map_err(draw_error)?;
        let mut b = text_box(text, size, at, h);
        if bold {
            let w = (b.x1 - b.x0) * BOLD;
            b.x0 = match h {
                HPos::Left => b.x0,
                HPos::Center => at.0 - w / 2.0,
                HPos::Right => at.0 - w,
            };
            b.x1 = b.x0 + w;
        }
        self.texts.push(b);
        Ok(b)
    }

    /// Draw `text` turned a quarter anticlockwise, centred at `(x, y)`.
    pub fn vertical_text(
        &mut self,
        text: &str,
        at: (f64, f64),
        size: f64,
        colour: RGBColor,
    ) -> Result<Rect, PlotError> {
        let style = (FONT, size)
            .into_font()
            .color(&colour)
            .pos(Pos::new(HPos::Center, VPos::Center))
            .transform(FontTransform::Rotate270);
        self.area.draw(&Text::new(text.to_string(), px(at), style)).map_err(draw_error)?;
        let (w, h) = (text_width(text, size), text_height(size));
        let b = Rect { x0: at.0 - h / 2.0, y0: at.1 - w / 2.0, x1: at.0 + h / 2.0, y1: at.1 + w / 2.0 };
        self.texts.push(b);
        Ok(b)
    }

    /// Whether no text drawn so far overlaps `r`.
    pub fn is_free(&self, r: &Rect) -> bool {
        !self.texts.iter().any(|t| t.overlaps(r))
    }

    /// A polyline.
    pub fn line(&self, points: &[(f64, f64)], colour: RGBAColor, width: u32) -> Result<(), PlotError> {
        let points: Vec<(i32, i32)> = points.iter().copied().map(px).collect();
        self.area.draw(&PathElement::new(points, colour.stroke_width(width))).map_err(draw_error)
    }

    /// A dashed straight line.
    pub fn dashed(&self, from: (f64, f64), to: (f64, f64), colour: RGBAColor, width: u32) -> Result<(), PlotError> {
        let element = DashedPathElement::new([px(from), px(to)], 5, 4, colour.stroke_width(width));
        self.area.draw(&element).map_err(draw_error)
    }

    /// A filled box between two corners.
    pub fn fill_rect(&self, a: (f64, f64), b: (f64, f64), colour: RGBAColor) -> Result<(), PlotError> {
        self.area.draw(&Rectangle::new([px(a), px(b)], colour.filled())).map_err(draw_error)
    }

    /// A box's outline.
    pub fn stroke_rect(&self, a: (f64, f64), b: (f64, f64), colour: RGBAColor, width: u32) -> Result<(), PlotError> {
        self.area.draw(&Rectangle::new([px(a), px(b)], colour.stroke_width(width))).map_err(draw_error)
    }

    /// A filled polygon.
    pub fn polygon(&self, points: &[(f64, f64)], colour: RGBAColor) -> Result<(), PlotError> {
        let points: Vec<(i32, i32)> = points.iter().copied().map(px).collect();
        self.area.draw(&Polygon::new(points, colour.filled())).map_err(draw_error)
    }

    /// A marker of half-size `r` at `at`: filled with `fill` (hollow without), outlined in `stroke`.
    pub fn marker(
        &self,
        shape: Marker,
        at: (f64, f64),
        r: f64,
        fill: Option<RGBColor>,
        stroke: RGBColor,
    ) -> Result<(), PlotError> {
        let (x, y) = at;
        let outline: Vec<(f64, f64)> = match shape {
            Marker::Circle => {
                let centre = px(at);
                let radius = r.round().max(1.0) as u32;
                if let Some(f) = fill {
                    self.area.draw(&Circle::new(centre, radius, f.filled())).map_err(draw_error)?;
                }
                return self.area.draw(&Circle::new(centre, radius, stroke.stroke_width(1))).map_err(draw_error);
            }
            Marker::Cross => {
                let s = stroke.stroke_width(2);
                for (a, b) in [((x - r, y - r), (x + r, y + r)), ((x - r, y + r), (x + r, y - r))] {
                    self.area.draw(&PathElement::new(vec![px(a), px(b)], s)).map_err(draw_error)?;
                }
                return Ok(());
            }
            Marker::Square => vec![(x - r, y - r), (x + r, y - r), (x + r, y + r), (x - r, y + r)],
            Marker::Diamond => {
                let r = r * 1.3;
                vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y)]
            }
            Marker::Triangle => {
                let r = r * 1.25;
                vec![(x, y - r), (x + r, y + r * 0.75), (x - r, y + r * 0.75)]
            }
        };
        if let Some(f) = fill {
            self.polygon(&outline, f.into())?;
        }
        let mut closed = outline.clone();
        closed.push(outline[0]);
        self.line(&closed, stroke.into(), 1)
    }

    /// A legend swatch whose left edge is at `x`, centred on `y`.
    pub fn swatch(&self, swatch: Swatch, (x, y): (f64, f64)) -> Result<(), PlotError> {
        let (left, right, mid) = (x, x + SWATCH, x + SWATCH / 2.0);
        match swatch {
            Swatch::Line(c, w) => self.line(&[(left, y), (right, y)], c.into(), w),
            Swatch::Dashed(c) => self.dashed((left, y), (right, y), c.into(), 2),
            Swatch::Band(c) => {
                self.fill_rect((left, y - 6.0), (right, y + 6.0), c.mix(0.25))?;
                self.line(&[(left, y), (right, y)], c.into(), 2)
            }
            Swatch::Fill(c) => {
                self.fill_rect((left + 2.0, y - 7.0), (right - 2.0, y + 7.0), c.into())?;
                self.stroke_rect((left + 2.0, y - 7.0), (right - 2.0, y + 7.0), MUTED.into(), 1)
            }
            Swatch::Marker(shape, fill, stroke) => self.marker(shape, (mid, y), 4.0, fill, stroke),
            Swatch::Tick(c) => self.line(&[(mid, y - 7.0), (mid, y + 7.0)], c.into(), 1),
        }
    }

    /// A legend as a column from `(x, y)`: an optional bold heading, then one entry a line,
    /// texts cut to `max_width`. Returns the y below it.
    pub fn legend_column(
        &mut self,
        heading: Option<&str>,
        entries: &[Entry],
        (x, mut y): (f64, f64),
        max_width: f64,
    ) -> Result<f64, PlotError> {
        let line = text_height(SMALL) + 5.0;
        if let Some(h) = heading {
            self.styled(&fit(h, SMALL, max_width / BOLD), (x, y + line / 2.0), SMALL, HPos::Left, INK, true)?;
            y += line;
        }
        for e in entries {
            let centre = y + line / 2.0;
            self.swatch(e.swatch, (x, centre))?;
            let text = fit(&e.text, SMALL, max_width - SWATCH - SWATCH_GAP);
            self.text(&text, (x + SWATCH + SWATCH_GAP, centre), SMALL, HPos::Left, INK)?;
            y += line;
        }
        Ok(y)
    }

    /// A legend as rows from `(x, y)`, entries side by side and wrapped at `max_width`.
    /// Returns the y below it.
    pub fn legend_rows(&mut self, entries: &[Entry], (x, y): (f64, f64), max_width: f64) -> Result<f64, PlotError> {
        let line = text_height(SMALL) + 6.0;
        let (mut cx, mut row) = (x, 0.0);
        for e in entries {
            let text = fit(&e.text, SMALL, max_width - SWATCH - SWATCH_GAP);
            let width = SWATCH + SWATCH_GAP + text_width(&text, SMALL) + 18.0;
            if cx > x && cx + width > x + max_width {
                cx = x;
                row += line;
            }
            let centre = y + row + line / 2.0;
            self.swatch(e.swatch, (cx, centre))?;
            self.text(&text, (cx + SWATCH + SWATCH_GAP, centre), SMALL, HPos::Left, INK)?;
            cx += width;
        }
        Ok(y + row + line)
    }

    /// Put `text` near `anchor`, where it overlaps no text drawn so far and none of
    /// `obstacles`, inside `bounds`: beside it first, farther away (with a leader line) when
    /// that is taken. Returns whether a place was found (the text is not drawn otherwise).
    pub fn place_label(
        &mut self,
        text: &str,
        size: f64,
        anchor: (f64, f64),
        obstacles: &[Rect],
        bounds: &Rect,
        colour: RGBColor,
    ) -> Result<bool, PlotError> {
        let (w, h) = (text_width(text, size), text_height(size));
        let (x, y) = anchor;
        for (ring, r) in [7.0, 13.0, 22.0, 34.0, 48.0].into_iter().enumerate() {
            // Right, left, above, below, then the diagonals.
            let d = r * 0.75;
            let candidates = [
                (x + r, y - h / 2.0),
                (x - r - w, y - h / 2.0),
                (x - w / 2.0, y - r - h),
                (x - w / 2.0, y + r),
                (x + d, y - d - h),
                (x + d, y + d),
                (x - d - w, y - d - h),
                (x - d - w, y + d),
            ];
            for (x0, y0) in candidates {
                let b = Rect { x0, y0, x1: x0 + w, y1: y0 + h };
                if b.inside(bounds) && self.is_free(&b) && !obstacles.iter().any(|o| o.overlaps(&b)) {
                    if ring >= 2 {
                        let near = (x.clamp(b.x0, b.x1), y.clamp(b.y0, b.y1));
                        self.line(&[anchor, near], MUTED.mix(0.8), 1)?;
                    }
                    self.text(text, (x0, y0 + h / 2.0), size, HPos::Left, colour)?;
                    return Ok(true);
                }
            }
        }
        Ok(false)
    }

    /// A vertical colour bar in `bar` (pixels) for values `[lo, hi]` split into `bands`
    /// (lowest at the bottom), its ticks on the right and `label` above it.
    pub fn colour_bar(
        &mut self,
        bar: Rect,
        lo: f64,
        hi: f64,
        bands: &[RGBColor],
        label: &str,
    ) -> Result<(), PlotError> {
        let n = bands.len().max(1) as f64;
        let step = (bar.y1 - bar.y0) / n;
        for (i, c) in bands.iter().enumerate() {
            let y1 = bar.y1 - step * i as f64;
            self.fill_rect((bar.x0, y1 - step), (bar.x1, y1), (*c).into())?;
        }
        self.stroke_rect((bar.x0, bar.y0), (bar.x1, bar.y1), INK.into(), 1)?;
        let axis = Axis::continuous(lo, hi, label, 6);
        let mut last: Option<Rect> = None;
        for &t in &axis.ticks {
            let y = bar.y1 - (t - axis.lo) / (axis.hi - axis.lo) * (bar.y1 - bar.y0);
            let text = axis.format(t);
            let b = text_box(&text, TICK, (bar.x1 + 9.0, y), HPos::Left);
            if last.is_some_and(|l| l.grown(2.0).overlaps(&b)) || !self.is_free(&b) {
                continue;
            }
            self.line(&[(bar.x1, y), (bar.x1 + 5.0, y)], INK.into(), 1)?;
            last = Some(self.text(&text, (bar.x1 + 9.0, y), TICK, HPos::Left, INK)?);
        }
        self.styled(label, (bar.x0, bar.y0 - 14.0), SMALL, HPos::Left, INK, true)?;
        Ok(())
    }
}

/// Which tick labels and axis descriptions a frame draws.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Show {
    pub x_ticks: bool,
    pub y_ticks: bool,
    pub x_label: bool,
    pub y_label: bool,
}

impl Show {
    /// Everything.
    pub const ALL: Show = Show { x_ticks: true, y_ticks: true, x_label: true, y_label: true };
}

/// A plotting frame: a pixel box and the axes it maps.
#[derive(Debug, Clone)]
pub(crate) struct Frame {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
    pub x: Axis,
    pub y: Axis,
}

impl Frame {
    /// The pixel of data point `(x, y)`.
    pub fn px(&self, x: f64, y: f64) -> (f64, f64) {
        (self.x.map(x, self.x0, self.x1), self.y.map(y, self.y1, self.y0))
    }

    /// The frame's box.
    pub fn bounds(&self) -> Rect {
        Rect { x0: self.x0, y0: self.y0, x1: self.x1, y1: self.y1 }
    }

    /// Light grid lines at the ticks.
    pub fn grid(&self, canvas: &Canvas<'_>) -> Result<(), PlotError> {
        for &t in &self.x.ticks {
            let (x, _) = self.px(t, self.y.lo);
            canvas.line(&[(x, self.y0), (x, self.y1)], FAINT.into(), 1)?;
        }
        for &t in &self.y.ticks {
            let (_, y) = self.px(self.x.lo, t);
            canvas.line(&[(self.x0, y), (self.x1, y)], FAINT.into(), 1)?;
        }
        Ok(())
    }

    /// The frame's outline, tick marks, and what `show` asks of tick labels and axis labels
    /// (a tick label that would touch the one before it is left out).
    pub fn axes(&self, canvas: &mut Canvas<'_>, show: Show) -> Result<(), PlotError> {
        canvas.stroke_rect((self.x0, self.y0), (self.x1, self.y1), INK.into(), 1)?;
        let tick_y = self.y1 + 6.0 + text_height(TICK) / 2.0;
        let mut last: Option<Rect> = None;
        for &t in &self.x.ticks {
            let (x, _) = self.px(t, self.y.lo);
            canvas.line(&[(x, self.y1), (x, self.y1 + 4.0)], INK.into(), 1)?;
            if show.x_ticks {
                let text = self.x.format(t);
                let b = text_box(&text, TICK, (x, tick_y), HPos::Center);
                if last.is_none_or(|l| !l.grown(3.0).overlaps(&b)) && canvas.is_free(&b) {
                    last = Some(canvas.text(&text, (x, tick_y), TICK, HPos::Center, INK)?);
                }
            }
        }
        let mut widest: f64 = 0.0;
        let mut last: Option<Rect> = None;
        for &t in &self.y.ticks {
            let (_, y) = self.px(self.x.lo, t);
            canvas.line(&[(self.x0 - 4.0, y), (self.x0, y)], INK.into(), 1)?;
            if show.y_ticks {
                let text = self.y.format(t);
                let b = text_box(&text, TICK, (self.x0 - 7.0, y), HPos::Right);
                if last.is_none_or(|l| !l.grown(1.0).overlaps(&b)) && canvas.is_free(&b) {
                    last = Some(canvas.text(&text, (self.x0 - 7.0, y), TICK, HPos::Right, INK)?);
                    widest = widest.max(b.x1 - b.x0);
                }
            }
        }
        if show.x_label {
            let y = self.y1 + 6.0 + text_height(TICK) + 6.0 + text_height(LABEL) / 2.0;
            let text = fit(&self.x.label, LABEL, self.x1 - self.x0);
            canvas.text(&text, ((self.x0 + self.x1) / 2.0, y), LABEL, HPos::Center, INK)?;
        }
        if show.y_label {
            let x = self.x0 - 7.0 - widest - 6.0 - text_height(LABEL) / 2.0;
            let text = fit(&self.y.label, LABEL, self.y1 - self.y0);
            canvas.vertical_text(&text, (x, (self.y0 + self.y1) / 2.0), LABEL, INK)?;
        }
        Ok(())
    }
}

/// The y below the title and `lines` lines under it, as [`heading`] draws them.
pub(crate) fn heading_height(lines: usize) -> f64 {
    14.0 + text_height(TITLE) + 4.0 + lines as f64 * (text_height(SUBTITLE) + 2.0) + 6.0
}

/// The title and the lines under it, cut to the canvas width; returns the y below them.
pub(crate) fn heading(canvas: &mut Canvas<'_>, title: &str, lines: &[String]) -> Result<f64, PlotError> {
    let width = canvas.width - 40.0;
    let mut y = 14.0 + text_height(TITLE) / 2.0;
    canvas.styled(&fit(title, TITLE, width / BOLD), (20.0, y), TITLE, HPos::Left, INK, true)?;
    y += text_height(TITLE) / 2.0 + 4.0;
    for line in lines {
        y += text_height(SUBTITLE) / 2.0 + 1.0;
        canvas.text(&fit(line, SUBTITLE, width), (20.0, y), SUBTITLE, HPos::Left, MUTED)?;
        y += text_height(SUBTITLE) / 2.0 + 1.0;
    }
    Ok(y + 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn many_actions_get_an_ordered_scale_of_distinct_colours() {
        let colours = action_colours(21);
        assert_eq!((colours[0], colours[10], colours[20]), (VERMILION, LIGHT, BLUE));
        for pair in colours.windows(2) {
            assert_ne!(pair[0], pair[1]);
        }
        // Every channel comes closer to the middle's up to it, and goes away from it after.
        let away = |c: RGBColor| [c.0.abs_diff(LIGHT.0), c.1.abs_diff(LIGHT.1), c.2.abs_diff(LIGHT.2)];
        for (i, pair) in colours.windows(2).enumerate() {
            let (a, b) = (away(pair[0]), away(pair[1]));
            let closer = (0..3).all(|k| b[k] <= a[k]);
            let farther = (0..3).all(|k| b[k] >= a[k]);
            assert!(if i < 10 { closer } else { farther }, "{i}: {a:?} {b:?}");
        }
    }

    #[test]
    fn a_span_of_rounding_noise_gets_one_tick_and_a_printable_label() {
        let (ticks, d) = nice_ticks(1234.5678, 1234.5678 + 2e-13, 5);
        assert_eq!((ticks, d), (vec![1234.5678], 4));
        let axis = Axis::continuous(1234.5678, 1234.5678 + 2e-13, "q", 5);
        assert!(axis.hi - axis.lo > 1.0 && axis.ticks.len() >= 2, "{:?}", axis.ticks);
        let (lo, hi) = padded(-1.7e308, 1.7e308, 0.05);
        assert!(lo.is_finite() && hi.is_finite());
    }

    #[test]
    fn ticks_are_round_inside_the_range_and_integers_print_as_integers() {
        let (ticks, d) = nice_ticks(1.0, 29.0, 6);
        assert_eq!((ticks.clone(), d), (vec![5.0, 10.0, 15.0, 20.0, 25.0], 0));
        assert!(ticks.iter().all(|t| format_number(*t, d).chars().all(|c| c.is_ascii_digit())));
        let (ticks, d) = nice_ticks(-1.56, 0.56, 8);
        assert_eq!(d, 1);
        assert!(ticks.iter().all(|&t| (-1.56..=0.56).contains(&t)), "{ticks:?}");
        assert_eq!(
            ticks.iter().map(|&t| format_number(t, d)).collect::<Vec<_>>(),
            ["-1.5", "-1.0", "-0.5", "0.0", "0.5"]
        );
        let (ticks, d) = nice_ticks(-0.0735, 0.0735, 8);
        assert_eq!(
            ticks.iter().map(|&t| format_number(t, d)).collect::<Vec<_>>(),
            ["-0.06", "-0.04", "-0.02", "0.00", "0.02", "0.04", "0.06"]
        );
        let axis = Axis::integer(1.0, 3.0, "episode", 8);
        assert_eq!(axis.ticks, [1.0, 2.0, 3.0]);
        assert_eq!(axis.format(2.0), "2");
    }

    #[test]
    fn a_log_axis_ticks_at_one_two_and_five_and_maps_decades_evenly() {
        let axis = Axis::log10(300.0, 30_000.0, "environment steps");
        assert_eq!(axis.ticks, [500.0, 1000.0, 2000.0, 5000.0, 10_000.0, 20_000.0]);
        assert_eq!(
            axis.ticks.iter().map(|&t| axis.format(t)).collect::<Vec<_>>(),
            ["500", "1k", "2k", "5k", "10k", "20k"]
        );
        let (a, b, c) = (axis.map(300.0, 0.0, 100.0), axis.map(3000.0, 0.0, 100.0), axis.map(30_000.0, 0.0, 100.0));
        assert!((a - 0.0).abs() < 1e-9 && (b - 50.0).abs() < 1e-9 && (c - 100.0).abs() < 1e-9, "{a} {b} {c}");
        let wide = Axis::log10(10.0, 2e6, "environment steps");
        assert_eq!(wide.ticks, [10.0, 100.0, 1000.0, 10_000.0, 100_000.0, 1e6]);
        assert_eq!(wide.format(1e6), "1M");
        let narrow = Axis::log10(300.0, 450.0, "environment steps");
        assert_eq!(narrow.ticks, [300.0, 350.0, 400.0, 450.0]);
        let mixed = Axis::log10(1100.0, 2500.0, "steps");
        assert_eq!(mixed.ticks.iter().map(|&t| mixed.format(t)).collect::<Vec<_>>(), ["1500", "2000", "2500"]);
        assert_eq!(Axis::log10(10.0, f64::INFINITY, "steps").hi, 100.0);
        let tiny = Axis::log10(1.0, 1.5, "x");
        assert_eq!(tiny.ticks.iter().map(|&t| tiny.format(t)).collect::<Vec<_>>(), ["1.0", "1.2", "1.4"]);
    }

    #[test]
    fn a_placed_label_never_overlaps_another_text_or_an_obstacle() {
        let svg = render((300, 200), |canvas| {
            let bounds = Rect { x0: 0.0, y0: 0.0, x1: 300.0, y1: 200.0 };
            let obstacle = Rect::around((150.0, 100.0), 5.0);
            let mut placed = 0;
            for k in 0..12 {
                if canvas.place_label(&format!("R#{k}"), SMALL, (150.0, 100.0), &[obstacle], &bounds, INK)? {
                    placed += 1;
                }
            }
            assert!(placed >= 8, "{placed}");
            for (i, a) in canvas.texts.iter().enumerate() {
                assert!(!a.overlaps(&obstacle));
                assert!(a.inside(&bounds));
                for b in &canvas.texts[i + 1..] {
                    assert!(!a.overlaps(b), "{a:?} {b:?}");
                }
            }
            Ok(())
        })
        .unwrap();
        assert!(svg.contains("R#0"));
    }

    #[test]
    fn long_texts_are_cut_to_fit() {
        let cut = fit("max_episodes=3,tuning.eta=0.001,merging.rates=[10.0, 10.0, 10.0]", SMALL, 120.0);
        assert!(text_width(&cut, SMALL) <= 120.0 && cut.ends_with('…'), "{cut}");
        assert_eq!(fit("II.a", SMALL, 120.0), "II.a");
    }

    #[test]
    fn viridis_runs_from_violet_to_yellow() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), RGBColor(68, 1, 84));
    }
}
