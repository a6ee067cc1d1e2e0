//! Images of a field on a grid: the paper's figures, from data.
//!
//! Every board cell is one square: an open cell in the field is shaded by its potential (light
//! blue at the sink's 0, white at 1/2, light red at the source's 1) and carries a tooltip with
//! its coordinates and potential; a wall is a dark square; an open cell the field does not
//! reach is light grey. Each positive flow between two adjacent cells is an arrow across their
//! shared side, pointing downhill, its width proportional to the flow (flows under
//! [`MIN_ARROW_SHARE`] of the largest are too thin to see and are left out). The source is
//! ringed by a circle, the sink by a square; a legend below explains the shades and marks.

use svg::Document;
use svg::node::element::{
    Circle, Definitions, Group, LinearGradient, Polygon, Rectangle, Stop, Text, Title,
};

use super::DrawError;
use super::palette::{INK, OUTSIDE, SINK, SOURCE, WALL, hex, potential_rgb};

/// Arrows for flows below this share of the largest flow are not drawn.
pub const MIN_ARROW_SHARE: f64 = 0.01;

/// What one board cell shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shade {
    /// A wall.
    Wall,
    /// An open cell outside the field (not connected to the source).
    Outside,
    /// An open cell of the field at this potential.
    Potential(f64),
}

/// A positive flow from cell `from` to the adjacent cell `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrow {
    /// The uphill cell.
    pub from: usize,
    /// The downhill cell.
    pub to: usize,
    /// The flow `(V_from − V_to) / C`, positive.
    pub flow: f64,
}

/// A field on an R×C grid, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldPicture {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// One shade per cell, row-major.
    pub shades: Vec<Shade>,
    /// Text drawn in a cell (tile labels), one entry per cell.
    pub labels: Vec<Option<String>>,
    /// Every positive flow between adjacent cells of the field.
    pub arrows: Vec<Arrow>,
    /// The source cell (potential 1).
    pub source: usize,
    /// The sink cell (potential 0).
    pub sink: usize,
    /// The caption.
    pub title: String,
}

impl FieldPicture {
    /// The picture of per-cell `potentials` (`None` outside the field) on an R×C grid whose
    /// open cells are those where `open` holds; the flow between adjacent cells `a`, `b` of the
    /// field is `(V_a − V_b) / cost(a, b)`. No labels and no title.
    ///
    /// # Errors
    /// [`DrawError::BadValue`] for a potential vector of the wrong length, a potential that is
    /// not finite or lies on a wall, a cost that is not positive and finite, and a source or
    /// sink outside the grid or the field.
    ///
    /// # Complexity
    /// `O(R·C)`.
    ///
    /// # Example
    /// ```
    /// use sbp::draw::FieldPicture;
    /// // A 1×3 corridor from 1 down to 0: two arrows of flow 1/2 pointing right.
    /// let p = [Some(1.0), Some(0.5), Some(0.0)];
    /// let pic = FieldPicture::new(1, 3, |_| true, &p, |_, _| 1.0, 0, 2).unwrap();
    /// assert_eq!(pic.arrows.len(), 2);
    /// assert!(pic.arrows.iter().all(|a| a.to == a.from + 1 && a.flow == 0.5));
    /// assert_eq!(pic.to_svg().matches(r#"class="cell""#).count(), 3);
    /// ```
    pub fn new(
        rows: usize,
        cols: usize,
        open: impl Fn(usize) -> bool,
        potentials: &[Option<f64>],
        cost: impl Fn(usize, usize) -> f64,
        source: usize,
        sink: usize,
    ) -> Result<FieldPicture, DrawError> {
        let n = rows * cols;
        if potentials.len() != n {
            return Err(DrawError::BadValue(format!(
                "{} potentials on a {rows}×{cols} grid",
                potentials.len()
            )));
        }
        let mut shades = Vec::with_capacity(n);
        for (cell, p) in potentials.iter().enumerate() {
            shades.push(match (open(cell), p) {
                (false, None) => Shade::Wall,
                (false, Some(_)) => {
                    return Err(DrawError::BadValue(format!(
                        "a potential on the wall at {}",
                        cell_name(cell, cols)
                    )));
                }
                (true, None) => Shade::Outside,
                (true, Some(v)) if v.is_finite() => Shade::Potential(*v),
                (true, Some(v)) => {
                    return Err(DrawError::BadValue(format!(
                        "potential {v} at {}",
                        cell_name(cell, cols)
                    )));
                }
            });
        }
        for (role, cell) in [("source", source), ("sink", sink)] {
            if !matches!(shades.get(cell), Some(Shade::Potential(_))) {
                return Err(DrawError::BadValue(format!(
                    "a {role} outside the field (cell {cell})"
                )));
            }
        }
        let arrows = positive_flows(rows, cols, &shades, cost)?;
        Ok(FieldPicture {
            rows,
            cols,
            shades,
            labels: vec![None; n],
            arrows,
            source,
            sink,
            title: String::new(),
        })
    }

    /// The same picture with this caption.
    #[must_use]
    pub fn with_title(mut self, title: impl Into<String>) -> FieldPicture {
        self.title = title.into();
        self
    }

    /// The same picture with `labels[cell]` written in the cells.
    ///
    /// # Panics
    /// When there is not one label entry per cell.
    #[must_use]
    pub fn with_labels(mut self, labels: Vec<Option<String>>) -> FieldPicture {
        assert_eq!(labels.len(), self.shades.len(), "one label entry per cell");
        self.labels = labels;
        self
    }

    /// The largest flow (0 without arrows).
    pub fn max_flow(&self) -> f64 {
        self.arrows.iter().map(|a| a.flow).fold(0.0, f64::max)
    }

    /// The arrows drawn: those of at least [`MIN_ARROW_SHARE`] of the largest flow.
    pub fn drawn_arrows(&self) -> impl Iterator<Item = &Arrow> {
        let cut = MIN_ARROW_SHARE * self.max_flow();
        self.arrows.iter().filter(move |a| a.flow >= cut)
    }

    /// Side of a cell in pixels: about 560 pixels for the longer side of the board, between 6
    /// and 56 per cell.
    pub fn cell_size(&self) -> f64 {
        (560 / self.rows.max(self.cols).max(1)).clamp(6, 56) as f64
    }

    /// The SVG document.
    ///
    /// # Complexity
    /// `O(R·C)`; about 120 bytes per cell and 100 per drawn arrow.
    pub fn to_svg(&self) -> String {
        let s = self.cell_size();
        let (board_w, board_h) = (self.cols as f64 * s, self.rows as f64 * s);
        let width = board_w
            .max(LEGEND_WIDTH)
            .max(super::text_width(&self.title, 15.0))
            + 2.0 * MARGIN;
        let top = MARGIN + TITLE_HEIGHT;
        let height = top + board_h + LEGEND_HEIGHT + MARGIN;
        let x0 = MARGIN + (width - 2.0 * MARGIN - board_w) / 2.0;
        let at = |cell: usize| {
            (
                x0 + (cell % self.cols) as f64 * s,
                top + (cell / self.cols) as f64 * s,
            )
        };
        let mut doc = Document::new()
            .set("width", width)
            .set("height", height)
            .set("viewBox", (0, 0, width, height))
            .set("font-family", "sans-serif")
            .add(potential_gradient())
            .add(
                Rectangle::new()
                    .set("width", "100%")
                    .set("height", "100%")
                    .set("fill", "white"),
            )
            .add(
                Text::new(self.title.as_str())
                    .set("class", "title")
                    .set("x", width / 2.0)
                    .set("y", MARGIN + 16.0)
                    .set("text-anchor", "middle")
                    .set("font-size", 15),
            );
        doc = doc.add(self.cells(s, &at));
        if s >= 14.0 && self.labels.iter().any(Option::is_some) {
            doc = doc.add(self.label_group(s, &at));
        }
        doc = doc.add(self.arrow_group(s, &at));
        doc = doc.add(marks(s, at(self.source), at(self.sink)));
        doc = doc.add(legend(
            x0.min(width - LEGEND_WIDTH - MARGIN).max(MARGIN),
            top + board_h + 14.0,
        ));
        doc.to_string()
    }

    fn cells(&self, s: f64, at: &impl Fn(usize) -> (f64, f64)) -> Group {
        let mut g = Group::new()
            .set("class", "cells")
            .set("stroke", "#ffffff")
            .set("stroke-width", if s >= 12.0 { 1.0 } else { 0.5 });
        for (cell, shade) in self.shades.iter().enumerate() {
            let (x, y) = at(cell);
            let rect = Rectangle::new()
                .set("x", round(x))
                .set("y", round(y))
                .set("width", s)
                .set("height", s);
            let name = cell_name(cell, self.cols);
            g = g.add(match *shade {
                Shade::Wall => rect
                    .set("class", "wall")
                    .set("fill", WALL)
                    .add(Title::new(format!("{name}: wall"))),
                Shade::Outside => rect
                    .set("class", "cell outside")
                    .set("fill", OUTSIDE)
                    .add(Title::new(format!("{name}: not connected to the source"))),
                Shade::Potential(p) => rect
                    .set("class", "cell")
                    .set("fill", hex(potential_rgb(p)))
                    .add(Title::new(format!("{name}: potential {p:.4}"))),
            });
        }
        g
    }

    fn label_group(&self, s: f64, at: &impl Fn(usize) -> (f64, f64)) -> Group {
        let mut g = Group::new()
            .set("class", "labels")
            .set("fill", INK)
            .set("font-size", round(0.36 * s))
            .set("text-anchor", "middle")
            .set("dominant-baseline", "central");
        for (cell, label) in self.labels.iter().enumerate() {
            if let Some(l) = label {
                let (x, y) = at(cell);
                g = g.add(
                    Text::new(l.as_str())
                        .set("x", round(x + s / 2.0))
                        .set("y", round(y + s / 2.0)),
                );
            }
        }
        g
    }

    fn arrow_group(&self, s: f64, at: &impl Fn(usize) -> (f64, f64)) -> Group {
        let max = self.max_flow();
        let mut g = Group::new().set("class", "flows").set("fill", INK);
        for a in self.drawn_arrows() {
            let (from, to) = (at(a.from), at(a.to));
            let centre = (
                f64::midpoint(from.0, to.0) + s / 2.0,
                f64::midpoint(from.1, to.1) + s / 2.0,
            );
            let d = ((to.0 - from.0) / s, (to.1 - from.1) / s);
            let points = arrow_points(centre, d, s, a.flow / max);
            g = g.add(Polygon::new().set("class", "flow").set("points", points));
        }
        g
    }
}

/// Every positive flow `(V_a − V_b) / cost(a, b)` between adjacent cells of the field,
/// oriented downhill. `O(R·C)`.
fn positive_flows(
    rows: usize,
    cols: usize,
    shades: &[Shade],
    cost: impl Fn(usize, usize) -> f64,
) -> Result<Vec<Arrow>, DrawError> {
    let mut arrows = Vec::new();
    for a in 0..rows * cols {
        let (r, c) = (a / cols, a % cols);
        let right = (c + 1 < cols).then_some(a + 1);
        let down = (r + 1 < rows).then_some(a + cols);
        for b in [right, down].into_iter().flatten() {
            let (Shade::Potential(va), Shade::Potential(vb)) = (shades[a], shades[b]) else {
                continue;
            };
            let w = cost(a, b);
            if !(w.is_finite() && w > 0.0) {
                return Err(DrawError::BadValue(format!(
                    "cost {w} between {} and {}",
                    cell_name(a, cols),
                    cell_name(b, cols)
                )));
            }
            let flow = (va - vb) / w;
            if flow > 0.0 {
                arrows.push(Arrow {
                    from: a,
                    to: b,
                    flow,
                });
            } else if flow < 0.0 {
                arrows.push(Arrow {
                    from: b,
                    to: a,
                    flow: -flow,
                });
            }
        }
    }
    Ok(arrows)
}

const MARGIN: f64 = 10.0;
const TITLE_HEIGHT: f64 = 26.0;
const LEGEND_WIDTH: f64 = 470.0;
const LEGEND_HEIGHT: f64 = 92.0;

/// `row,col` of a cell.
fn cell_name(cell: usize, cols: usize) -> String {
    format!("{},{}", cell / cols, cell % cols)
}

fn round(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// The outline of an arrow centred at `c` pointing along the unit vector `d`, for cells of side
/// `s`, at `share` of the largest flow: 0.5·s long in all, a shaft `0.2·s·share` wide and a
/// head a little wider than the shaft (a thin triangle on the thinnest shafts).
fn arrow_points(c: (f64, f64), d: (f64, f64), s: f64, share: f64) -> String {
    let n = (-d.1, d.0);
    let len = 0.5 * s;
    let head = 0.2 * s;
    let w = 0.2 * s * share;
    let hw = 0.9 * w + 0.05 * s;
    let outline = [
        (-len / 2.0, -w / 2.0),
        (len / 2.0 - head, -w / 2.0),
        (len / 2.0 - head, -hw),
        (len / 2.0, 0.0),
        (len / 2.0 - head, hw),
        (len / 2.0 - head, w / 2.0),
        (-len / 2.0, w / 2.0),
    ];
    outline
        .iter()
        .map(|&(along, across)| {
            let x = c.0 + along * d.0 + across * n.0;
            let y = c.1 + along * d.1 + across * n.1;
            format!("{},{}", round(x), round(y))
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The colour ramp of [`potential_rgb`] as an SVG gradient (the ramp is piecewise linear with
/// a knee at 1/2, so three stops reproduce it exactly).
fn potential_gradient() -> Definitions {
    let stop = |offset: &str, p: f64| {
        Stop::new()
            .set("offset", offset)
            .set("stop-color", hex(potential_rgb(p)))
    };
    Definitions::new().add(
        LinearGradient::new()
            .set("id", "potential")
            .add(stop("0", 0.0))
            .add(stop("0.5", 0.5))
            .add(stop("1", 1.0)),
    )
}

/// The circle on the source and the square on the sink.
fn marks(s: f64, source: (f64, f64), sink: (f64, f64)) -> Group {
    let stroke = (s / 12.0).max(1.5);
    Group::new()
        .set("class", "marks")
        .set("fill", "none")
        .set("stroke-width", round(stroke))
        .add(
            Circle::new()
                .set("class", "source")
                .set("cx", round(source.0 + s / 2.0))
                .set("cy", round(source.1 + s / 2.0))
                .set("r", round(0.5 * s - stroke))
                .set("stroke", SOURCE),
        )
        .add(
            Rectangle::new()
                .set("class", "sink")
                .set("x", round(sink.0 + stroke))
                .set("y", round(sink.1 + stroke))
                .set("width", round(s - 2.0 * stroke))
                .set("height", round(s - 2.0 * stroke))
                .set("stroke", SINK),
        )
}

/// The legend: the potential ramp with its ends named, then the marks.
fn legend(x: f64, y: f64) -> Group {
    let text = |x: f64, y: f64, t: &str| {
        Text::new(t)
            .set("x", round(x))
            .set("y", round(y))
            .set("font-size", 12)
            .set("fill", INK)
    };
    let bar_w = 260.0;
    let mut g = Group::new().set("class", "legend");
    g = g
        .add(text(x, y + 12.0, "potential"))
        .add(
            Rectangle::new()
                .set("x", x + 62.0)
                .set("y", y + 2.0)
                .set("width", bar_w)
                .set("height", 12)
                .set("fill", "url(#potential)")
                .set("stroke", INK)
                .set("stroke-width", 0.5),
        )
        .add(text(x + 62.0, y + 28.0, "0 (sink)"))
        .add(text(x + 62.0 + bar_w - 58.0, y + 28.0, "1 (source)"));
    let row = y + 50.0;
    let k = 14.0;
    g = g
        .add(
            Circle::new()
                .set("cx", x + k / 2.0)
                .set("cy", row - 4.0)
                .set("r", k / 2.0 - 1.0)
                .set("fill", "none")
                .set("stroke", SOURCE)
                .set("stroke-width", 2),
        )
        .add(text(x + k + 4.0, row, "source"))
        .add(
            Rectangle::new()
                .set("x", x + 70.0)
                .set("y", row - 11.0)
                .set("width", k)
                .set("height", k)
                .set("fill", "none")
                .set("stroke", SINK)
                .set("stroke-width", 2),
        )
        .add(text(x + 70.0 + k + 4.0, row, "sink"))
        .add(
            Rectangle::new()
                .set("x", x + 125.0)
                .set("y", row - 11.0)
                .set("width", k)
                .set("height", k)
                .set("fill", WALL),
        )
        .add(text(x + 125.0 + k + 4.0, row, "wall"))
        .add(Polygon::new().set("fill", INK).set(
            "points",
            arrow_points((x + 200.0, row - 4.0), (1.0, 0.0), 28.0, 1.0),
        ))
        .add(text(x + 218.0, row, "positive flow, width ∝ flow"));
    g.add(text(
        x,
        row + 22.0,
        &format!(
            "arrows for flows of at least {}% of the largest",
            MIN_ARROW_SHARE * 100.0
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1×4 corridor with unit costs: potentials 1, 2/3, 1/3, 0; three equal flows.
    fn corridor() -> FieldPicture {
        let p: Vec<Option<f64>> = (0..4).map(|i| Some(1.0 - f64::from(i) / 3.0)).collect();
        FieldPicture::new(1, 4, |_| true, &p, |_, _| 1.0, 0, 3).unwrap()
    }

    #[test]
    fn flows_point_downhill_with_ohms_law() {
        let f = corridor();
        assert_eq!(f.arrows.len(), 3);
        for (i, a) in f.arrows.iter().enumerate() {
            assert_eq!((a.from, a.to), (i, i + 1));
            assert!((a.flow - 1.0 / 3.0).abs() < 1e-12);
        }
        // Reversed potentials reverse every arrow; costs divide the flow.
        let p: Vec<Option<f64>> = (0..4).map(|i| Some(f64::from(i) / 3.0)).collect();
        let f = FieldPicture::new(1, 4, |_| true, &p, |_, _| 2.0, 3, 0).unwrap();
        for a in &f.arrows {
            assert_eq!(a.from, a.to + 1);
            assert!((a.flow - 1.0 / 6.0).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        let ok = vec![Some(1.0), Some(0.0)];
        assert!(FieldPicture::new(1, 3, |_| true, &ok, |_, _| 1.0, 0, 1).is_err());
        let nan = vec![Some(f64::NAN), Some(0.0)];
        assert!(FieldPicture::new(1, 2, |_| true, &nan, |_, _| 1.0, 0, 1).is_err());
        assert!(FieldPicture::new(1, 2, |c| c == 0, &ok, |_, _| 1.0, 0, 1).is_err());
        assert!(FieldPicture::new(1, 2, |_| true, &ok, |_, _| 0.0, 0, 1).is_err());
        let hole = vec![Some(1.0), None];
        assert!(FieldPicture::new(1, 2, |_| true, &hole, |_, _| 1.0, 0, 1).is_err());
        assert!(FieldPicture::new(1, 2, |_| true, &ok, |_, _| 1.0, 0, 5).is_err());
    }

    #[test]
    fn svg_has_a_cell_per_open_cell_and_an_arrow_per_drawn_flow() {
        // 2×3 with a wall at (0, 1) and an open cell (1, 2) outside the field.
        let p = vec![Some(1.0), None, None, Some(0.5), Some(0.0), None];
        let f = FieldPicture::new(2, 3, |c| c != 1 && c != 2, &p, |_, _| 1.0, 0, 4)
            .unwrap()
            .with_labels(vec![Some("a&b".into()), None, None, None, None, None]);
        let svg = f.to_svg();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let class = |c: &str| {
            doc.descendants()
                .filter(|n| n.attribute("class") == Some(c))
                .count()
        };
        assert_eq!(class("cell"), 3);
        assert_eq!(class("cell outside"), 1);
        assert_eq!(class("wall"), 2);
        assert_eq!(class("flow"), 2);
        assert_eq!(class("source") + class("sink"), 2);
        assert!(svg.contains("a&amp;b"));
    }
}
