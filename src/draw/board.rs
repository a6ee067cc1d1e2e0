//! A solution on its board as SVG: one animated document (SMIL, plays in any browser and in a
//! README), or one still document per frame.
//!
//! Every tile is a group (`class="tile"`) holding a rounded square and its label. In the
//! animation the group's `translate` runs through the tile's cells — it holds still, slides
//! during the first 80% of each of its moves and holds again — and the square's fill turns
//! green while the tile is on its goal cell and amber while it is not. The board pauses at the
//! start and at the end of every loop, and a bar under the board grows with the moves made.

use svg::Document;
use svg::node::element::{Animate, AnimateTransform, Group, Rectangle, Text};

use super::DrawError;
use super::palette::{INK, WALL};
use crate::puzzle::{Board, Cell, Move, Puzzle, TileId};

/// Fill of a tile on its goal cell.
pub const HOME: &str = "#a6d96a";
/// Fill of a tile elsewhere.
pub const AWAY: &str = "#fdd374";
/// Fill of the moving tile in a still frame.
pub const MOVING: &str = "#e78ac3";
/// Fill of an empty open cell.
const FLOOR: &str = "#eeeeee";

/// Timing of an animation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Seconds per move (one over the moves per second).
    pub seconds_per_move: f64,
    /// Seconds the board stands still at the start and at the end of each loop.
    pub hold: f64,
}

impl Default for Timing {
    fn default() -> Timing {
        Timing {
            seconds_per_move: 0.125,
            hold: 1.0,
        }
    }
}

const MARGIN: f64 = 10.0;
const TITLE_HEIGHT: f64 = 26.0;
const BAR_HEIGHT: f64 = 6.0;

/// Side of a cell: about 420 pixels for the longer side of the board, 8 to 64 per cell.
fn cell_size(board: &Board) -> f64 {
    (420 / board.rows().max(board.cols()).max(1)).clamp(8, 64) as f64
}

fn round(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// Where everything goes.
struct Frame {
    s: f64,
    width: f64,
    height: f64,
    cols: usize,
    left: f64,
    top: f64,
}

impl Frame {
    fn of(board: &Board, title: &str) -> Frame {
        let s = cell_size(board);
        let board_w = board.cols() as f64 * s;
        let width = board_w.max(super::text_width(title, 15.0)) + 2.0 * MARGIN;
        let top = MARGIN + TITLE_HEIGHT;
        Frame {
            s,
            width,
            height: top + board.rows() as f64 * s + 3.0 * BAR_HEIGHT + MARGIN,
            cols: board.cols(),
            left: (width - board_w) / 2.0,
            top,
        }
    }

    /// Top-left corner of a cell.
    fn at(&self, cell: usize) -> (f64, f64) {
        (
            round(self.left + (cell % self.cols) as f64 * self.s),
            round(self.top + (cell / self.cols) as f64 * self.s),
        )
    }

    fn document(&self, title: &str) -> Document {
        Document::new()
            .set("width", self.width)
            .set("height", self.height)
            .set("viewBox", (0, 0, self.width, self.height))
            .set("font-family", "sans-serif")
            .add(
                Rectangle::new()
                    .set("width", "100%")
                    .set("height", "100%")
                    .set("fill", "white"),
            )
            .add(
                Text::new(title)
                    .set("class", "title")
                    .set("x", self.width / 2.0)
                    .set("y", MARGIN + 16.0)
                    .set("text-anchor", "middle")
                    .set("font-size", 15),
            )
    }

    /// The floor and the walls.
    fn floor(&self, board: &Board) -> Group {
        let mut g = Group::new()
            .set("class", "floor")
            .set("stroke", "white")
            .set("stroke-width", 1);
        for (cell, &c) in board.cells().iter().enumerate() {
            let (x, y) = self.at(cell);
            let (class, fill) = if c == Cell::Wall {
                ("wall", WALL)
            } else {
                ("open", FLOOR)
            };
            g = g.add(
                Rectangle::new()
                    .set("class", class)
                    .set("x", x)
                    .set("y", y)
                    .set("width", self.s)
                    .set("height", self.s)
                    .set("fill", fill),
            );
        }
        g
    }

    /// A tile drawn at the origin (its group is translated to its cell).
    fn tile(&self, label: &str, fill: &str) -> (Rectangle, Text) {
        let s = self.s;
        let inset = (s * 0.05).max(1.0);
        let font = (0.42 * s).min(1.5 * s / label.chars().count().max(1) as f64);
        let rect = Rectangle::new()
            .set("x", round(inset))
            .set("y", round(inset))
            .set("width", round(s - 2.0 * inset))
            .set("height", round(s - 2.0 * inset))
            .set("rx", round(s * 0.12))
            .set("fill", fill)
            .set("stroke", "#555555")
            .set("stroke-width", 1);
        let text = Text::new(label)
            .set("x", round(s / 2.0))
            .set("y", round(s / 2.0))
            .set("font-size", round(font))
            .set("text-anchor", "middle")
            .set("dominant-baseline", "central")
            .set("fill", INK);
        (rect, text)
    }
}

fn join<T: std::fmt::Display>(items: impl Iterator<Item = T>) -> String {
    items.map(|x| x.to_string()).collect::<Vec<_>>().join(";")
}

/// The keyframes of one tile, `(time, cell)`: at 0 its start cell, then for each of its moves
/// the cell it leaves at the move's start and the cell it reaches 80% into the move, and at
/// `total` its last cell.
fn keyframes(
    puzzle: &Puzzle,
    moves: &[Move],
    tile: TileId,
    timing: Timing,
    total: f64,
) -> Result<Vec<(f64, usize)>, DrawError> {
    let mut board = puzzle.start.clone();
    let mut cell = board
        .position(tile)
        .ok_or_else(|| DrawError::BadValue(format!("tile {tile} is not on the board")))?;
    let mut frames = vec![(0.0, cell)];
    for (k, &mv) in moves.iter().enumerate() {
        board
            .apply(mv)
            .map_err(|e| DrawError::BadValue(format!("move {} ({e})", k + 1)))?;
        if mv.tile == tile {
            let start = timing.hold + k as f64 * timing.seconds_per_move;
            frames.push((start, cell));
            cell = board
                .position(tile)
                .expect("the tile is still on the board");
            frames.push((start + 0.8 * timing.seconds_per_move, cell));
        }
    }
    frames.push((total, cell));
    Ok(frames)
}

/// Key times of `times` on a loop of `total` seconds: in `[0, 1]`, non-decreasing, the first
/// 0, and — for interpolated animations (`pin_end`) — the last 1.
fn key_times(times: impl Iterator<Item = f64>, total: f64, pin_end: bool) -> String {
    let v: Vec<f64> = times.map(|t| (t / total).clamp(0.0, 1.0)).collect();
    let n = v.len();
    join(v.iter().enumerate().map(|(i, &t)| {
        if i == 0 {
            0.0
        } else if pin_end && i + 1 == n {
            1.0
        } else {
            (t * 1e5).round() / 1e5
        }
    }))
}

/// The solution `moves` of `puzzle` as an animated SVG that loops forever.
///
/// # Errors
/// [`DrawError::BadValue`] when the moves do not replay on the start board or the timing is
/// not positive and finite.
///
/// # Complexity
/// `O(tiles · moves)` time; the document grows by about 50 bytes per move.
pub fn animation_svg(
    puzzle: &Puzzle,
    moves: &[Move],
    timing: Timing,
    title: &str,
) -> Result<String, DrawError> {
    let ok = |x: f64| x.is_finite() && x > 0.0;
    if !(ok(timing.seconds_per_move) && ok(timing.hold)) {
        return Err(DrawError::BadValue(format!("the timing {timing:?}")));
    }
    let total = 2.0 * timing.hold + moves.len() as f64 * timing.seconds_per_move;
    let dur = format!("{}s", round(total));
    let f = Frame::of(&puzzle.start, title);
    let mut doc = f.document(title).add(f.floor(&puzzle.start));
    let mut tiles = Group::new().set("class", "tiles");
    for tile in 0..puzzle.labels.len() as TileId {
        let frames = keyframes(puzzle, moves, tile, timing, total)?;
        let (x, y) = f.at(frames[0].1);
        let home = |cell: usize| puzzle.goal.cell(cell) == Cell::Tile(tile);
        let fill = |cell: usize| if home(cell) { HOME } else { AWAY };
        let (mut rect, text) = f.tile(&puzzle.labels[tile as usize], fill(frames[0].1));
        let mut g = Group::new()
            .set("class", "tile")
            .set("transform", format!("translate({x},{y})"));
        if frames.len() > 2 {
            let values = join(frames.iter().map(|&(_, c)| {
                let (x, y) = f.at(c);
                format!("{x},{y}")
            }));
            g = g.add(
                AnimateTransform::new()
                    .set("attributeName", "transform")
                    .set("type", "translate")
                    .set("values", values)
                    .set(
                        "keyTimes",
                        key_times(frames.iter().map(|p| p.0), total, true),
                    )
                    .set("dur", dur.as_str())
                    .set("repeatCount", "indefinite"),
            );
            // The fill changes when a slide ends (the odd keyframes after the first).
            let changes: Vec<(f64, usize)> = std::iter::once(frames[0])
                .chain(
                    frames[1..frames.len() - 1]
                        .iter()
                        .skip(1)
                        .step_by(2)
                        .copied(),
                )
                .collect();
            rect = rect.add(
                Animate::new()
                    .set("attributeName", "fill")
                    .set("calcMode", "discrete")
                    .set("values", join(changes.iter().map(|&(_, c)| fill(c))))
                    .set(
                        "keyTimes",
                        key_times(changes.iter().map(|p| p.0), total, false),
                    )
                    .set("dur", dur.as_str())
                    .set("repeatCount", "indefinite"),
            );
        }
        tiles = tiles.add(g.add(rect).add(text));
    }
    doc = doc.add(tiles);
    doc = doc.add(progress_bar(&f, &puzzle.start, moves.len(), timing, total));
    Ok(doc.to_string())
}

/// The bar under the board: empty during the first hold, full after the last move.
fn progress_bar(f: &Frame, board: &Board, moves: usize, timing: Timing, total: f64) -> Rectangle {
    let full = board.cols() as f64 * f.s;
    let end = timing.hold + moves as f64 * timing.seconds_per_move;
    Rectangle::new()
        .set("class", "progress")
        .set("x", round(f.left))
        .set("y", round(f.top + board.rows() as f64 * f.s + BAR_HEIGHT))
        .set("height", BAR_HEIGHT)
        .set("width", round(full))
        .set("fill", "#7570b3")
        .add(
            Animate::new()
                .set("attributeName", "width")
                .set("values", format!("0;0;{};{}", round(full), round(full)))
                .set(
                    "keyTimes",
                    key_times([0.0, timing.hold, end, total].into_iter(), total, true),
                )
                .set("dur", format!("{}s", round(total)))
                .set("repeatCount", "indefinite"),
        )
}

/// One tile alone as an SVG document of `side × side` units on the floor colour: the rounded
/// square and its label as the frames draw them (the label left out below 12 units, where it
/// would not be legible). The GIF frames (`draw::movie`) are made of these.
pub fn tile_svg(label: &str, fill: &str, side: u32) -> String {
    let f = Frame {
        s: f64::from(side),
        width: f64::from(side),
        height: f64::from(side),
        cols: 1,
        left: 0.0,
        top: 0.0,
    };
    let (rect, text) = f.tile(label, fill);
    let mut doc = Document::new()
        .set("width", side)
        .set("height", side)
        .set("viewBox", (0, 0, side, side))
        .set("font-family", "sans-serif")
        .add(rect);
    if side >= 12 {
        doc = doc.add(text);
    }
    doc.to_string()
}

/// Fill of an empty open cell, `#eeeeee`.
pub const FLOOR_FILL: &str = FLOOR;

/// One still frame: `board` with every tile at its cell, `moving` in its own colour, and a
/// caption.
pub fn frame_svg(puzzle: &Puzzle, board: &Board, moving: Option<TileId>, caption: &str) -> String {
    let f = Frame::of(board, caption);
    let mut tiles = Group::new().set("class", "tiles");
    for (cell, &c) in board.cells().iter().enumerate() {
        let Cell::Tile(t) = c else { continue };
        let fill = if Some(t) == moving {
            MOVING
        } else if puzzle.goal.cell(cell) == c {
            HOME
        } else {
            AWAY
        };
        let (rect, text) = f.tile(&puzzle.labels[t as usize], fill);
        let (x, y) = f.at(cell);
        tiles = tiles.add(
            Group::new()
                .set("class", "tile")
                .set("transform", format!("translate({x},{y})"))
                .add(rect)
                .add(text),
        );
    }
    f.document(caption)
        .add(f.floor(board))
        .add(tiles)
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solution::Status;
    use crate::solve::{SolveOptions, solve};

    #[test]
    fn key_times_start_at_zero_end_at_one_and_never_fall() {
        let k = key_times([0.0, 0.5, 0.5, 2.0, 3.0].into_iter(), 3.0, true);
        assert_eq!(k, "0;0.16667;0.16667;0.66667;1");
        let k = key_times([0.0, 0.5, 2.0].into_iter(), 3.0, false);
        assert_eq!(k, "0;0.16667;0.66667");
    }

    #[test]
    fn every_tile_ends_on_its_goal_cell() {
        let p = Puzzle::read_file(std::path::Path::new("puzzles/8-1blank.txt")).unwrap();
        let sol = solve(&p, &SolveOptions::default());
        assert_eq!(sol.status, Status::Solved);
        let svg = animation_svg(&p, &sol.moves, Timing::default(), "8").unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let f = Frame::of(&p.start, "8");
        let tiles: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("tile"))
            .collect();
        assert_eq!(tiles.len(), 8);
        for g in tiles {
            let label = g
                .descendants()
                .find(|n| n.has_tag_name("text"))
                .and_then(|n| n.text())
                .unwrap()
                .trim();
            let goal = p.goal.position(p.tile(label).unwrap()).unwrap();
            let (gx, gy) = f.at(goal);
            let last = match g.children().find(|n| n.has_tag_name("animateTransform")) {
                Some(a) => a
                    .attribute("values")
                    .unwrap()
                    .rsplit(';')
                    .next()
                    .unwrap()
                    .to_string(),
                None => g.attribute("transform").unwrap().to_string(),
            };
            assert!(
                last.contains(&format!("{gx},{gy}")),
                "{label}: {last} vs {gx},{gy}"
            );
        }
    }

    #[test]
    fn moves_that_do_not_replay_are_an_error() {
        let p = Puzzle::read_file(std::path::Path::new("puzzles/8-1blank.txt")).unwrap();
        let sol = solve(&p, &SolveOptions::default());
        let mut moves = sol.moves.clone();
        moves.swap(0, 1);
        assert!(animation_svg(&p, &moves, Timing::default(), "t").is_err());
    }
}
