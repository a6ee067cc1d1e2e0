//! Pictures as SVG: charts of experiments, images of fields on grids, animated solutions.
//!
//! - [`chart`]: success rate against size with 95% Wilson intervals, and moves against size on
//!   log–log axes with a power-law reference line (drawn with `plotters`' SVG backend).
//! - [`batch`]: turns batch statistics and records into the series those charts take.
//! - [`mapf`]: `sbp batch mapf` results as those charts' series (against the number of agents).
//! - [`hops`]: the routing figure (the paper's Fig. 14): hops per trial and their histogram.
//! - [`field`]: a field on a grid — cells shaded by potential, positive flows as arrows whose
//!   width grows with the flow, source and sink marked, walls drawn as walls.
//! - [`board`]: a solution on its board as an animated SVG, or one still SVG per move.
//! - [`raster`]: any of these SVGs as a PNG (`resvg`, with an embedded font).
//! - [`movie`]: a solution or a MAPF plan as an animated GIF (capped frames, stated size).
//!
//! Everything here is pure: data in, an SVG document (a `String`) or PNG/GIF bytes out. The
//! command line writes the files.

pub mod batch;
pub mod board;
pub mod chart;
pub mod field;
pub mod hops;
pub mod mapf;
pub mod movie;
mod palette;
pub mod raster;

pub use chart::{MovesChart, MovesPoint, MovesSeries, RateChart, RatePoint, RateSeries};
pub use field::FieldPicture;

/// What can go wrong when drawing.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DrawError {
    /// There is no data point to draw.
    #[error("nothing to draw: {0}")]
    Empty(String),
    /// A value that cannot be drawn (not finite, or not positive on a logarithmic axis).
    #[error("cannot draw {0}")]
    BadValue(String),
    /// The plotting library failed.
    #[error("cannot draw the chart: {0}")]
    Plot(String),
    /// Rendering or encoding a PNG or GIF failed.
    #[error("cannot render the picture: {0}")]
    Render(String),
}

/// A generous estimate of the width of `text` in pixels at `font_size` in a sans-serif font,
/// so that captions are never cut off.
fn text_width(text: &str, font_size: f64) -> f64 {
    text.chars().count() as f64 * 0.58 * font_size
}

/// Turns a plotters error into ours.
fn plot_error(e: impl std::fmt::Display) -> DrawError {
    DrawError::Plot(e.to_string())
}
