//! The routing figure (the paper's Fig. 14): hops to delivery against the trial number, and
//! the histogram of hop counts, side by side (SVG via `plotters`).

use std::collections::BTreeMap;

use plotters::prelude::*;

use super::palette::series_rgb;
use super::{DrawError, plot_error};

/// Routing trials to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct HopPlot {
    /// Caption over both panels.
    pub title: String,
    /// Per trial, in trial order: the hops to delivery, `None` when the packet was not
    /// delivered.
    pub hops: Vec<Option<usize>>,
}

impl HopPlot {
    /// Delivered trials per hop count: the histogram's bins, one per hop count that occurs.
    pub fn histogram(&self) -> BTreeMap<usize, usize> {
        let mut h = BTreeMap::new();
        for &n in self.hops.iter().flatten() {
            *h.entry(n).or_insert(0) += 1;
        }
        h
    }
}

/// Size of the figure in pixels.
pub const SIZE: (u32, u32) = (960, 420);
const FONT: &str = "sans-serif";

/// The figure as an SVG document: on the left the hops of every delivered trial against its
/// number, on the right one bar per hop count that occurs, as high as the trials that needed
/// it.
///
/// # Errors
/// [`DrawError::Empty`] when no trial delivered its packet.
///
/// # Complexity
/// `O(trials)`.
pub fn hops_svg(plot: &HopPlot) -> Result<String, DrawError> {
    let bins = plot.histogram();
    let (Some((&lo, _)), Some((&hi, _))) = (bins.first_key_value(), bins.last_key_value()) else {
        return Err(DrawError::Empty("no packet was delivered".into()));
    };
    let most = bins.values().copied().max().unwrap_or(1);
    let trials = plot.hops.len();
    let (r, g, b) = series_rgb(0);
    let blue = RGBColor(r, g, b);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(&plot.title, (FONT, 17)).map_err(plot_error)?;
        let (left, right) = root.split_horizontally(SIZE.0 / 2);
        let mut per_trial = ChartBuilder::on(&left)
            .caption("hops per trial", (FONT, 14))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(52)
            .build_cartesian_2d(0usize..trials.max(1), 0usize..hi + hi.div_ceil(10).max(1))
            .map_err(plot_error)?;
        per_trial
            .configure_mesh()
            .x_desc("trial")
            .y_desc("hops to delivery")
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .light_line_style(WHITE)
            .draw()
            .map_err(plot_error)?;
        let delivered: Vec<(usize, usize)> = plot
            .hops
            .iter()
            .enumerate()
            .filter_map(|(i, h)| h.map(|h| (i + 1, h)))
            .collect();
        per_trial
            .draw_series(LineSeries::new(delivered, blue.stroke_width(1)))
            .map_err(plot_error)?;
        let mut hist = ChartBuilder::on(&right)
            .caption("histogram", (FONT, 14))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(52)
            .build_cartesian_2d(
                (lo..hi + 1).into_segmented(),
                0usize..most + most.div_ceil(10).max(1),
            )
            .map_err(plot_error)?;
        hist.configure_mesh()
            .x_desc("hops to delivery")
            .y_desc("trials")
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .light_line_style(WHITE)
            .draw()
            .map_err(plot_error)?;
        hist.draw_series(
            Histogram::vertical(&hist)
                .style(blue.filled())
                .margin(1)
                .data(bins.iter().map(|(&h, &n)| (h, n))),
        )
        .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_bar_per_hop_count_that_occurs() {
        let plot = HopPlot {
            title: "t".into(),
            hops: vec![Some(3), Some(5), None, Some(3), Some(9)],
        };
        let h = plot.histogram();
        assert_eq!(
            h.into_iter().collect::<Vec<_>>(),
            vec![(3, 2), (5, 1), (9, 1)]
        );
        let svg = hops_svg(&plot).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let (r, g, b) = series_rgb(0);
        let fill = format!("#{r:02X}{g:02X}{b:02X}");
        let bars = doc
            .descendants()
            .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some(fill.as_str()))
            .count();
        assert_eq!(bars, 3, "{svg}");
    }

    #[test]
    fn nothing_delivered_is_an_error() {
        let plot = HopPlot {
            title: "t".into(),
            hops: vec![None, None],
        };
        assert!(matches!(hops_svg(&plot), Err(DrawError::Empty(_))));
    }
}
