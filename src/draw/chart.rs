//! Experiment charts (SVG via `plotters`): success rate against size with 95% intervals, and
//! moves against size on log–log axes.
//!
//! The input is a small set of named series, so any experiment — boards by size, maps or MAPF
//! by number of agents — can feed the same charts: [`RateChart`] takes points
//! `{x, rate, ci_low, ci_high}`, [`MovesChart`] points `{x, moves}` plus dashed reference
//! series with crosses on their points (a lower bound, a known optimum) and an optional
//! power-law line `c·x^k`.
//!
//! Layout: the chart on the left, a legend panel on the right with one entry per series in
//! series order. Points of different series at the same `x` are spread sideways a little
//! ("dodged") so that their error bars do not hide each other.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;

use super::palette::series_rgb;
use super::{DrawError, plot_error};

/// One point of a success-rate series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatePoint {
    /// Position on the x axis (board side, agents, ...).
    pub x: f64,
    /// Success rate in `[0, 1]`.
    pub rate: f64,
    /// Lower end of its 95% interval.
    pub ci_low: f64,
    /// Upper end of its 95% interval.
    pub ci_high: f64,
}

/// A named line of success rates.
#[derive(Debug, Clone, PartialEq)]
pub struct RateSeries {
    /// Legend entry (planner, weight, guide, ...).
    pub name: String,
    /// Points in increasing `x`.
    pub points: Vec<RatePoint>,
}

/// Success rate against size: one line per series, intervals as error bars.
#[derive(Debug, Clone, PartialEq)]
pub struct RateChart {
    /// Caption.
    pub title: String,
    /// Name of the x axis.
    pub x_label: String,
    /// The lines.
    pub series: Vec<RateSeries>,
}

/// One point of a moves series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovesPoint {
    /// Position on the x axis, positive.
    pub x: f64,
    /// Moves, positive.
    pub moves: f64,
}

/// A named line of move counts.
#[derive(Debug, Clone, PartialEq)]
pub struct MovesSeries {
    /// Legend entry.
    pub name: String,
    /// Points in increasing `x`.
    pub points: Vec<MovesPoint>,
}

/// A reference line `c·x^exponent` through the measured point of largest `x` (the last point of
/// the series that reaches furthest; the first such series on ties).
#[derive(Debug, Clone, PartialEq)]
pub struct PowerLaw {
    /// The exponent `k`.
    pub exponent: f64,
    /// Legend entry, e.g. `∝ n³`.
    pub name: String,
}

/// Moves against size on log–log axes.
#[derive(Debug, Clone, PartialEq)]
pub struct MovesChart {
    /// Caption.
    pub title: String,
    /// Name of the x axis.
    pub x_label: String,
    /// Name of the y axis.
    pub y_label: String,
    /// Measured lines (solid, with points).
    pub series: Vec<MovesSeries>,
    /// Reference lines such as a lower bound or the optimum (dashed).
    pub bounds: Vec<MovesSeries>,
    /// A power-law reference line (dotted grey).
    pub reference: Option<PowerLaw>,
}

/// Width and height of a chart in pixels.
pub const SIZE: (u32, u32) = (820, 460);
/// Width of the legend panel.
const LEGEND_WIDTH: u32 = 240;

/// The picture's size for a legend of `entries` lines: [`SIZE`], taller when the legend needs
/// it (the chart itself keeps [`SIZE`]'s height; the legend runs on below it).
fn picture_size(entries: usize) -> (u32, u32) {
    (SIZE.0, SIZE.1.max(46 + 22 * entries as u32 + 10))
}
const FONT: &str = "sans-serif";

/// Stroke kinds of legend entries.
#[derive(Debug, Clone, Copy)]
enum Stroke {
    Solid,
    Dashed,
    Dotted,
}

fn color(i: usize) -> RGBColor {
    let (r, g, b) = series_rgb(i);
    RGBColor(r, g, b)
}

const GREY: RGBColor = RGBColor(110, 110, 110);

/// The x range with some room on both sides (linear axis).
fn padded(xs: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let pad = if hi > lo { 0.08 * (hi - lo) } else { 1.0 };
    (lo - pad, hi + pad)
}

/// Sideways offsets of `k` series sharing x positions whose smallest gap is `gap`.
fn dodge(k: usize, gap: f64) -> impl Fn(usize) -> f64 {
    let step = if k > 1 { 0.25 * gap / k as f64 } else { 0.0 };
    move |i| (i as f64 - (k as f64 - 1.0) / 2.0) * step
}

/// The smallest gap between distinct x positions (1 for a single position).
fn min_gap(xs: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = xs.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    let gap = v
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    if gap.is_finite() { gap } else { 1.0 }
}

/// The distinct x positions, in increasing order: the x axis is labelled at the data.
fn distinct_xs(xs: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = xs.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// A linear axis with tick marks exactly at the given positions (plotters' own key-point
/// decorator on a linear `f64` axis does not accept a label formatter).
struct TicksAt {
    range: Range<f64>,
    ticks: Vec<f64>,
}

impl Ranged for TicksAt {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn map(&self, v: &f64, (lo, hi): (i32, i32)) -> i32 {
        let t = (v - self.range.start) / (self.range.end - self.range.start);
        (f64::from(lo) + t * f64::from(hi - lo)).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// Ticks 1, 2, 5 × 10^k inside `[lo, hi]` (only the powers of ten when those are too many).
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let pick = |mantissas: &[f64]| -> Vec<f64> {
        (a..=b)
            .flat_map(|k| mantissas.iter().map(move |m| m * 10f64.powi(k)))
            .filter(|&v| lo <= v && v <= hi)
            .collect()
    };
    let dense = pick(&[1.0, 2.0, 5.0]);
    if dense.len() <= 10 {
        dense
    } else {
        pick(&[1.0])
    }
}

/// Tick label of an x position: an integer when it is one (sizes, counts), else one decimal.
#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "plotters label formatters take `&f64`"
)]
fn x_tick(x: &f64) -> String {
    if (x - x.round()).abs() < 1e-9 {
        format!("{}", x.round())
    } else {
        format!("{x:.1}")
    }
}

/// A number of moves, short: `950`, `12k`, `3.4M`.
#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "plotters label formatters take `&f64`"
)]
fn moves_tick(y: &f64) -> String {
    let y = *y;
    if y >= 1e6 {
        format!("{}M", trim(y / 1e6))
    } else if y >= 1e4 {
        format!("{}k", trim(y / 1e3))
    } else {
        trim(y)
    }
}

fn trim(x: f64) -> String {
    let s = format!("{x:.1}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn check_finite(what: &str, values: impl Iterator<Item = f64>) -> Result<(), DrawError> {
    for v in values {
        if !v.is_finite() {
            return Err(DrawError::BadValue(format!("{what} {v}")));
        }
    }
    Ok(())
}

/// The success-rate chart as an SVG document.
///
/// # Errors
/// [`DrawError::Empty`] without any point; [`DrawError::BadValue`] for a value that is not
/// finite, a rate outside `[0, 1]` or an interval that does not contain its rate.
///
/// # Complexity
/// `O(points)`.
///
/// # Example
/// ```
/// use sbp::draw::{RateChart, RatePoint, RateSeries};
/// let point = RatePoint { x: 3.0, rate: 1.0, ci_low: 0.96, ci_high: 1.0 };
/// let chart = RateChart {
///     title: "success rate".into(),
///     x_label: "board side n".into(),
///     series: vec![RateSeries { name: "hybrid".into(), points: vec![point] }],
/// };
/// let svg = sbp::draw::chart::rate_svg(&chart).unwrap();
/// assert!(svg.starts_with("<svg") && svg.contains("hybrid"));
/// ```
pub fn rate_svg(chart: &RateChart) -> Result<String, DrawError> {
    let points = || chart.series.iter().flat_map(|s| s.points.iter());
    if points().next().is_none() {
        return Err(DrawError::Empty(format!("`{}` has no points", chart.title)));
    }
    check_finite(
        "a value",
        points().flat_map(|p| [p.x, p.rate, p.ci_low, p.ci_high]),
    )?;
    if let Some(p) = points().find(|p| {
        !(0.0 <= p.ci_low && p.ci_low <= p.rate && p.rate <= p.ci_high && p.ci_high <= 1.0)
    }) {
        return Err(DrawError::BadValue(format!(
            "the rate {} with interval {}–{} at x = {}",
            p.rate, p.ci_low, p.ci_high, p.x
        )));
    }
    let (x0, x1) = padded(points().map(|p| p.x));
    let offset = dodge(chart.series.len(), min_gap(points().map(|p| p.x)));
    let mut svg = String::new();
    {
        let dims = picture_size(chart.series.len());
        let root = SVGBackend::with_string(&mut svg, dims).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (left, side) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
        let (area, _) = left.split_vertically(SIZE.1);
        let mut ch = ChartBuilder::on(&area)
            .caption(&chart.title, (FONT, 17))
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(62)
            .build_cartesian_2d(
                TicksAt {
                    range: x0..x1,
                    ticks: distinct_xs(points().map(|p| p.x)),
                },
                -0.03f64..1.03,
            )
            .map_err(plot_error)?;
        ch.configure_mesh()
            .x_desc(&chart.x_label)
            .y_desc("success rate (95% Wilson interval)")
            .x_label_formatter(&x_tick)
            .y_labels(11)
            .y_label_formatter(&|v| format!("{:.0}%", 100.0 * v))
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .light_line_style(WHITE)
            .draw()
            .map_err(plot_error)?;
        for (i, s) in chart.series.iter().enumerate() {
            let c = color(i);
            let dx = offset(i);
            let at = |p: &RatePoint| (p.x + dx, p.rate);
            ch.draw_series(LineSeries::new(s.points.iter().map(at), c.stroke_width(2)))
                .map_err(plot_error)?;
            ch.draw_series(s.points.iter().map(|p| {
                ErrorBar::new_vertical(p.x + dx, p.ci_low, p.rate, p.ci_high, c.stroke_width(1), 8)
            }))
            .map_err(plot_error)?;
            ch.draw_series(s.points.iter().map(|p| Circle::new(at(p), 3, c.filled())))
                .map_err(plot_error)?;
        }
        let entries: Vec<(String, RGBColor, Stroke)> = chart
            .series
            .iter()
            .enumerate()
            .map(|(i, s)| (s.name.clone(), color(i), Stroke::Solid))
            .collect();
        draw_legend(&side, &entries)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The smallest and largest value.
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    })
}

/// The points of `c·x^k` from `lo` to `hi` (evenly spaced on a log axis), `c` chosen so the
/// line passes through the measured point of largest `x`; `None` without measured points.
fn power_line(law: &PowerLaw, series: &[MovesSeries], lo: f64, hi: f64) -> Option<Vec<(f64, f64)>> {
    let anchor = series
        .iter()
        .filter_map(|s| s.points.last())
        .reduce(|a, b| if b.x > a.x { b } else { a })?;
    let c = anchor.moves / anchor.x.powf(law.exponent);
    Some(
        (0..=40)
            .map(|i| {
                let x = lo * (hi / lo).powf(f64::from(i) / 40.0);
                (x, c * x.powf(law.exponent))
            })
            .collect(),
    )
}

/// A moves chart needs a measured point, and every point (bounds included) finite and
/// positive on its logarithmic axes.
fn check_moves_points(chart: &MovesChart) -> Result<(), DrawError> {
    let measured = || chart.series.iter().flat_map(|s| s.points.iter());
    let all = || measured().chain(chart.bounds.iter().flat_map(|s| s.points.iter()));
    if measured().next().is_none() {
        return Err(DrawError::Empty(format!("`{}` has no points", chart.title)));
    }
    if let Some(p) =
        all().find(|p| !(p.x.is_finite() && p.x > 0.0 && p.moves.is_finite() && p.moves > 0.0))
    {
        return Err(DrawError::BadValue(format!(
            "{} moves at x = {} on logarithmic axes",
            p.moves, p.x
        )));
    }
    Ok(())
}

/// The moves chart as an SVG document (log–log axes).
///
/// # Errors
/// [`DrawError::Empty`] without any measured point; [`DrawError::BadValue`] for a value that is
/// not finite and positive (logarithmic axes).
///
/// # Complexity
/// `O(points)`.
pub fn moves_svg(chart: &MovesChart) -> Result<String, DrawError> {
    check_moves_points(chart)?;
    let measured = || chart.series.iter().flat_map(|s| s.points.iter());
    let all = || measured().chain(chart.bounds.iter().flat_map(|s| s.points.iter()));
    let (xlo, xhi) = span(all().map(|p| p.x));
    let reference = chart
        .reference
        .as_ref()
        .and_then(|law| Some((law, power_line(law, &chart.series, xlo, xhi)?)));
    let (ylo, yhi) = span(
        all()
            .map(|p| p.moves)
            .chain(reference.iter().flat_map(|(_, l)| l.iter().map(|p| p.1))),
    );
    let (x0, x1) = (xlo / 1.15, xhi * 1.15);
    let (y0, y1) = (ylo / 1.6, yhi * 1.6);
    let log_gap = min_gap(all().map(|p| p.x.ln()));
    let offset = dodge(chart.series.len(), log_gap);
    let mut svg = String::new();
    {
        let entries = chart.series.len() + chart.bounds.len() + usize::from(reference.is_some());
        let dims = picture_size(entries);
        let root = SVGBackend::with_string(&mut svg, dims).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (left, side) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
        let (area, _) = left.split_vertically(SIZE.1);
        let mut ch = ChartBuilder::on(&area)
            .caption(&chart.title, (FONT, 17))
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(62)
            .build_cartesian_2d(
                (x0..x1)
                    .log_scale()
                    .with_key_points(distinct_xs(all().map(|p| p.x))),
                (y0..y1).log_scale().with_key_points(log_ticks(y0, y1)),
            )
            .map_err(plot_error)?;
        ch.configure_mesh()
            .x_desc(&chart.x_label)
            .y_desc(&chart.y_label)
            .x_label_formatter(&x_tick)
            .y_label_formatter(&moves_tick)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .light_line_style(WHITE)
            .draw()
            .map_err(plot_error)?;
        let mut entries = Vec::new();
        for (i, s) in chart.series.iter().enumerate() {
            let c = color(i);
            let f = offset(i).exp();
            let at = |p: &MovesPoint| (p.x * f, p.moves);
            ch.draw_series(LineSeries::new(s.points.iter().map(at), c.stroke_width(2)))
                .map_err(plot_error)?;
            ch.draw_series(s.points.iter().map(|p| Circle::new(at(p), 3, c.filled())))
                .map_err(plot_error)?;
            entries.push((s.name.clone(), c, Stroke::Solid));
        }
        for (j, s) in chart.bounds.iter().enumerate() {
            let c = color(chart.series.len() + j);
            let pts: Vec<(f64, f64)> = s.points.iter().map(|p| (p.x, p.moves)).collect();
            ch.draw_series(DashedLineSeries::new(pts.clone(), 8, 5, c.stroke_width(2)))
                .map_err(plot_error)?;
            // Crosses mark the points, so that a bound at a single size shows too.
            ch.draw_series(pts.into_iter().map(|p| Cross::new(p, 4, c.stroke_width(2))))
                .map_err(plot_error)?;
            entries.push((s.name.clone(), c, Stroke::Dashed));
        }
        if let Some((law, line)) = reference {
            ch.draw_series(DashedLineSeries::new(line, 2, 4, GREY.stroke_width(2)))
                .map_err(plot_error)?;
            entries.push((law.name.clone(), GREY, Stroke::Dotted));
        }
        draw_legend(&side, &entries)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The legend panel: one line sample and name per entry, from the top.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(String, RGBColor, Stroke)],
) -> Result<(), DrawError> {
    let style = TextStyle::from((FONT, 13).into_font()).color(&BLACK);
    for (k, (name, c, stroke)) in entries.iter().enumerate() {
        let y = 46 + 22 * k as i32;
        let (x0, x1) = (4, 34);
        let (dash, gap) = match stroke {
            Stroke::Solid => (30, 0),
            Stroke::Dashed => (10, 5),
            Stroke::Dotted => (3, 4),
        };
        let mut x = x0;
        while x < x1 {
            let end = (x + dash).min(x1);
            area.draw(&PathElement::new(vec![(x, y), (end, y)], c.stroke_width(2)))
                .map_err(plot_error)?;
            x = end + gap.max(1);
        }
        match stroke {
            Stroke::Solid => area.draw(&Circle::new(((x0 + x1) / 2, y), 3, c.filled())),
            Stroke::Dashed => area.draw(&Cross::new(((x0 + x1) / 2, y), 4, c.stroke_width(2))),
            Stroke::Dotted => Ok(()),
        }
        .map_err(plot_error)?;
        area.draw(&Text::new(name.clone(), (x1 + 8, y - 7), style.clone()))
            .map_err(plot_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rate_point(x: f64, rate: f64) -> RatePoint {
        RatePoint {
            x,
            rate,
            ci_low: (rate - 0.1).max(0.0),
            ci_high: (rate + 0.1).min(1.0),
        }
    }

    fn texts(svg: &str) -> Vec<String> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or_default().trim().to_string())
            .collect()
    }

    #[test]
    fn rate_chart_names_its_axes_and_every_series() {
        let chart = RateChart {
            title: "t".into(),
            x_label: "board side n".into(),
            series: vec![
                RateSeries {
                    name: "field".into(),
                    points: vec![rate_point(3.0, 1.0), rate_point(4.0, 0.5)],
                },
                RateSeries {
                    name: "hybrid".into(),
                    points: vec![rate_point(3.0, 1.0), rate_point(4.0, 1.0)],
                },
            ],
        };
        let svg = rate_svg(&chart).unwrap();
        let t = texts(&svg);
        for want in [
            "board side n",
            "success rate (95% Wilson interval)",
            "field",
            "hybrid",
            "50%",
            "100%",
        ] {
            assert!(t.iter().any(|x| x == want), "{want} missing from {t:?}");
        }
    }

    #[test]
    fn bad_rates_and_empty_charts_are_errors() {
        let mut chart = RateChart {
            title: "t".into(),
            x_label: "x".into(),
            series: vec![],
        };
        assert!(matches!(rate_svg(&chart), Err(DrawError::Empty(_))));
        chart.series.push(RateSeries {
            name: "s".into(),
            points: vec![RatePoint {
                x: 1.0,
                rate: 0.5,
                ci_low: 0.6,
                ci_high: 0.7,
            }],
        });
        assert!(matches!(rate_svg(&chart), Err(DrawError::BadValue(_))));
        let moves = MovesChart {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![MovesSeries {
                name: "s".into(),
                points: vec![MovesPoint { x: 2.0, moves: 0.0 }],
            }],
            bounds: vec![],
            reference: None,
        };
        assert!(matches!(moves_svg(&moves), Err(DrawError::BadValue(_))));
    }

    #[test]
    fn moves_chart_marks_bounds_even_at_a_single_size() {
        let series = |name: &str, points: &[(f64, f64)]| MovesSeries {
            name: name.into(),
            points: points
                .iter()
                .map(|&(x, moves)| MovesPoint { x, moves })
                .collect(),
        };
        let chart = MovesChart {
            title: "t".into(),
            x_label: "board side n".into(),
            y_label: "mean moves".into(),
            series: vec![series("hybrid", &[(4.0, 114.0)])],
            bounds: vec![series("optimum", &[(4.0, 53.0)])],
            reference: Some(PowerLaw {
                exponent: 3.0,
                name: "∝ n³".into(),
            }),
        };
        let svg = moves_svg(&chart).unwrap();
        let t = texts(&svg);
        for want in [
            "board side n",
            "mean moves",
            "hybrid",
            "optimum",
            "∝ n³",
            "4",
            "50",
            "100",
        ] {
            assert!(t.iter().any(|x| x == want), "{want} missing from {t:?}");
        }
        // The bound's cross: two strokes on the chart and two in the legend.
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let (r, g, b) = series_rgb(1);
        let stroke = format!("#{r:02X}{g:02X}{b:02X}");
        let strokes = doc
            .descendants()
            .filter(|n| n.has_tag_name("line") && n.attribute("stroke") == Some(stroke.as_str()))
            .count();
        assert_eq!(strokes, 4);
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(x_tick(&4.0), "4");
        assert_eq!(x_tick(&12f64.sqrt()), "3.5");
        assert_eq!(
            log_ticks(15.0, 900.0),
            vec![20.0, 50.0, 100.0, 200.0, 500.0]
        );
        assert_eq!(log_ticks(3.0, 3e6).len(), 6);
        assert_eq!(moves_tick(&950.0), "950");
        assert_eq!(moves_tick(&12000.0), "12k");
        assert_eq!(moves_tick(&3_400_000.0), "3.4M");
    }
}
