//! The pure renderer: one frame of a solution, as styled lines for a terminal of a given size.
//!
//! Layout, from the top: the status line, the board, the heat-map legend (when the heat map is
//! on and there is room) and the key line. The board is drawn
//!
//! - **full**: every cell a box of box-drawing characters, labels right-aligned inside;
//! - **compact**: when the full board does not fit, one text cell per board cell inside a
//!   single frame;
//! - not at all: when even the compact board does not fit, the screen says
//!   `terminal too small (need W×H, have w×h)`, word-wrapped to the width.
//!
//! No line is ever wider than the terminal and no more lines than its height are produced.
//!
//! Frame `i` shows the board after the first `i` moves. Its **moving tile** is the tile of
//! move `i` (the one that has just slid) for `i ≥ 1`, and the tile of the first move at frame
//! 0. It carries the mark `▸` and its own colour. With the heat map on, every open cell's
//! background is shaded by the moving tile's purpose field — the DHPF on the open cells with
//! the tile's cell as source (potential 1) and its goal cell as sink (0), unit costs, as if
//! the tile were alone on the board — and the target cell carries the mark `»`.

use std::time::Duration;

use super::style::{Color, HEAT_LEVELS, Line, Screen, Style, heat_level};
use crate::cell_field::heat_map;
use crate::puzzle::{Board, Cell, Move, Puzzle, TileId};
use crate::solution::{Phase, Planner, Status};

/// The narrowest screen the renderer draws a board on (the status line needs some room).
pub const MIN_WIDTH: usize = 24;

/// Mark of the moving tile (the first character of its cell).
pub const MOVING_MARK: char = '▸';

/// Mark of the moving tile's target in the heat map.
pub const TARGET_MARK: char = '»';

/// Fill of wall cells.
pub const WALL_FILL: char = '▒';

/// A terminal size in character cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

impl Size {
    /// A size of `width` columns and `height` rows.
    pub fn new(width: usize, height: usize) -> Size {
        Size { width, height }
    }

    /// A size nothing is too big for (plain-text frames are not bounded by a screen).
    pub const UNBOUNDED: Size = Size {
        width: usize::MAX,
        height: usize::MAX,
    };
}

/// What to show: one state of a solution.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// The puzzle (labels and goal).
    pub puzzle: &'a Puzzle,
    /// The board after the first `index` moves.
    pub board: &'a Board,
    /// All moves of the solution.
    pub moves: &'a [Move],
    /// Which part of the planner made each move (same length as `moves`).
    pub phases: &'a [Phase],
    /// How many moves have been made, `0..=moves.len()`.
    pub index: usize,
    /// The planner that produced the moves.
    pub planner: Planner,
    /// The outcome of the solve.
    pub status: Status,
}

impl Frame<'_> {
    /// The moving tile of this frame (see the module docs), `None` when there are no moves.
    pub fn moving_tile(&self) -> Option<TileId> {
        if self.index > 0 {
            self.moves.get(self.index - 1).map(|m| m.tile)
        } else {
            self.moves.first().map(|m| m.tile)
        }
    }
}

/// How to show it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "independent display toggles, each a key in the player"
)]
pub struct View {
    /// Shade the board by the moving tile's purpose field and mark its target.
    pub heat: bool,
    /// Playback is paused.
    pub paused: bool,
    /// Playback speed in moves per second.
    pub fps: f64,
    /// Time since the animation started, shown in the status line when present.
    pub elapsed: Option<Duration>,
    /// Use colours and attributes; without, every span is unstyled (plain-text frames).
    pub color: bool,
    /// Show the key line (interactive playback).
    pub keys: bool,
}

impl Default for View {
    fn default() -> View {
        View {
            heat: false,
            paused: false,
            fps: 8.0,
            elapsed: None,
            color: true,
            keys: true,
        }
    }
}

/// How the board was drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Boxed cells.
    Full,
    /// One text cell per board cell.
    Compact,
    /// Not drawn: the terminal is smaller than `need`.
    TooSmall {
        /// The smallest size that shows the compact board.
        need: Size,
        /// The size rendered for.
        have: Size,
    },
}

/// Where the board's cells are on the screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameGeometry {
    /// Full or compact.
    pub layout: Layout,
    /// Screen row of the board's first line (its top border).
    pub top: usize,
    /// Width of the label field (the longest label).
    pub label_width: usize,
}

impl FrameGeometry {
    /// Screen `(row, column)` of the mark character of board cell `(r, c)`; the label follows
    /// it, right-aligned in [`label_width`](Self::label_width) columns.
    pub fn mark(&self, r: usize, c: usize) -> (usize, usize) {
        match self.layout {
            Layout::Full => (self.top + 1 + 2 * r, 1 + c * (self.label_width + 3)),
            _ => (self.top + 1 + r, 1 + c * (self.label_width + 1)),
        }
    }

    /// Screen `(row, column)` of the last character of the label in board cell `(r, c)`.
    pub fn label_end(&self, r: usize, c: usize) -> (usize, usize) {
        let (y, x) = self.mark(r, c);
        (y, x + self.label_width)
    }
}

/// A rendered frame and where its board went.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The lines.
    pub screen: Screen,
    /// How the board was drawn.
    pub layout: Layout,
    /// Where the board's cells are, unless the terminal was too small.
    pub geometry: Option<FrameGeometry>,
}

/// The full and compact board sizes (width, height) for labels `label_width` wide.
fn board_sizes(rows: usize, cols: usize, label_width: usize) -> (Size, Size) {
    let full = Size::new(cols * (label_width + 3) + 1, 2 * rows + 1);
    let compact = Size::new(cols * (label_width + 1) + 3, rows + 2);
    (full, compact)
}

/// Renders one frame for a terminal of `size`.
///
/// # Complexity
/// `O(cells)`, plus one field solve on the board when the heat map is on.
pub fn render(frame: &Frame, view: &View, size: Size) -> Rendered {
    let puzzle = frame.puzzle;
    let (rows, cols) = (frame.board.rows(), frame.board.cols());
    let label_width = puzzle
        .labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(1)
        .max(1);
    let chrome = 1 + usize::from(view.keys);
    let (full, compact) = board_sizes(rows, cols, label_width);
    let fits = |b: Size| {
        size.width >= b.width.max(MIN_WIDTH) && size.height >= b.height.saturating_add(chrome)
    };
    let layout = if fits(full) {
        Layout::Full
    } else if fits(compact) {
        Layout::Compact
    } else {
        let need = Size::new(compact.width.max(MIN_WIDTH), compact.height + chrome);
        return Rendered {
            screen: too_small(need, size),
            layout: Layout::TooSmall { need, have: size },
            geometry: None,
        };
    };
    let board_h = if layout == Layout::Full {
        full.height
    } else {
        compact.height
    };
    let geometry = FrameGeometry {
        layout,
        top: 1,
        label_width,
    };
    let moving = frame.moving_tile();
    let heat = if view.heat {
        moving.and_then(|t| heat_map(puzzle, frame.board, t))
    } else {
        None
    };
    let target = if view.heat {
        moving.and_then(|t| puzzle.goal.position(t))
    } else {
        None
    };
    let painter = Painter {
        frame,
        view,
        label_width,
        moving,
        heat: heat.as_deref(),
        target,
    };
    let mut lines = vec![status_line(frame, view)];
    lines.extend(match layout {
        Layout::Full => painter.full_board(),
        _ => painter.compact_board(),
    });
    let room = size.height - chrome - board_h;
    if view.heat && room >= 1 {
        lines.push(legend_line(frame, view, moving, heat.is_some()));
    }
    if view.keys {
        lines.push(key_line(frame, view));
    }
    let screen = Screen {
        lines: lines.into_iter().map(|l| l.truncated(size.width)).collect(),
    };
    Rendered {
        screen,
        layout,
        geometry: Some(geometry),
    }
}

/// The message for a terminal smaller than `need`, word-wrapped to `have`.
fn too_small(need: Size, have: Size) -> Screen {
    let text = format!(
        "terminal too small (need {}×{}, have {}×{}) · q quits",
        need.width, need.height, have.width, have.height
    );
    let mut lines = Vec::new();
    let mut current = String::new();
    for word in text.split(' ') {
        let len = current.chars().count();
        if len > 0 && len + 1 + word.chars().count() > have.width {
            lines.push(std::mem::take(&mut current));
        }
        if !current.is_empty() {
            current.push(' ');
        }
        current.push_str(word);
    }
    lines.push(current);
    Screen {
        lines: lines
            .into_iter()
            .take(have.height)
            .map(|l| Line::plain(l).truncated(have.width))
            .collect(),
    }
}

/// Draws board cells.
struct Painter<'a> {
    frame: &'a Frame<'a>,
    view: &'a View,
    label_width: usize,
    moving: Option<TileId>,
    heat: Option<&'a [Option<f64>]>,
    target: Option<usize>,
}

impl Painter<'_> {
    fn style(&self, s: Style) -> Style {
        if self.view.color { s } else { Style::PLAIN }
    }

    fn border(&self) -> Style {
        self.style(Style::fg(Color::DarkGrey))
    }

    /// Style of a cell's interior.
    fn cell_style(&self, cell: usize) -> Style {
        let content = self.frame.board.cell(cell);
        let heat = self
            .heat
            .and_then(|h| h[cell])
            .map(|p| Color::Heat(heat_level(p)));
        let s = match (content, heat) {
            (Cell::Wall, _) => Style::fg(Color::DarkGrey),
            (Cell::Blank, None) => Style::PLAIN,
            (Cell::Blank, Some(h)) => Style::fg(Color::White).on(h).bold(),
            (Cell::Tile(t), None) if Some(t) == self.moving => {
                Style::fg(Color::White).on(Color::Magenta).bold()
            }
            (Cell::Tile(t), Some(h)) if Some(t) == self.moving => {
                Style::fg(Color::White).on(h).bold().reversed()
            }
            (Cell::Tile(_), None) if self.home(cell) => Style::fg(Color::Black).on(Color::Green),
            (Cell::Tile(_), None) => Style::fg(Color::Black).on(Color::Yellow),
            (Cell::Tile(_), Some(h)) if self.home(cell) => Style::fg(Color::Green).on(h).bold(),
            (Cell::Tile(_), Some(h)) => Style::fg(Color::Yellow).on(h).bold(),
        };
        self.style(s)
    }

    /// True when the tile in `cell` is where the goal wants it.
    fn home(&self, cell: usize) -> bool {
        self.frame.board.cell(cell) == self.frame.puzzle.goal.cell(cell)
    }

    /// The mark character and the label field of a cell (`label_width` characters).
    fn content(&self, cell: usize) -> (char, String) {
        let w = self.label_width;
        let board = self.frame.board;
        match board.cell(cell) {
            Cell::Wall => (WALL_FILL, WALL_FILL.to_string().repeat(w)),
            c => {
                let mark = if self.target == Some(cell) {
                    TARGET_MARK
                } else if matches!(c, Cell::Tile(t) if Some(t) == self.moving) {
                    MOVING_MARK
                } else {
                    ' '
                };
                let label = match c {
                    Cell::Tile(t) => self.frame.puzzle.labels[t as usize].as_str(),
                    _ => "",
                };
                (mark, format!("{label:>w$}"))
            }
        }
    }

    fn rule(&self, left: char, mid: char, right: char) -> Line {
        let cols = self.frame.board.cols();
        let seg = "─".repeat(self.label_width + 2);
        let mut text = String::new();
        text.push(left);
        for c in 0..cols {
            text.push_str(&seg);
            text.push(if c + 1 < cols { mid } else { right });
        }
        let mut l = Line::new();
        l.push(text, self.border());
        l
    }

    fn full_board(&self) -> Vec<Line> {
        let (rows, cols) = (self.frame.board.rows(), self.frame.board.cols());
        let mut lines = vec![self.rule('┌', '┬', '┐')];
        for r in 0..rows {
            let mut l = Line::new();
            for c in 0..cols {
                let cell = r * cols + c;
                l.push("│", self.border());
                let (mark, label) = self.content(cell);
                let pad = if self.frame.board.cell(cell) == Cell::Wall {
                    WALL_FILL
                } else {
                    ' '
                };
                l.push(format!("{mark}{label}{pad}"), self.cell_style(cell));
            }
            l.push("│", self.border());
            lines.push(l);
            lines.push(if r + 1 < rows {
                self.rule('├', '┼', '┤')
            } else {
                self.rule('└', '┴', '┘')
            });
        }
        lines
    }

    fn compact_board(&self) -> Vec<Line> {
        let (rows, cols) = (self.frame.board.rows(), self.frame.board.cols());
        let inner = cols * (self.label_width + 1) + 1;
        let mut top = Line::new();
        top.push(format!("┌{}┐", "─".repeat(inner)), self.border());
        let mut bottom = Line::new();
        bottom.push(format!("└{}┘", "─".repeat(inner)), self.border());
        let mut lines = vec![top];
        for r in 0..rows {
            let mut l = Line::new();
            l.push("│", self.border());
            for c in 0..cols {
                let cell = r * cols + c;
                let (mark, label) = self.content(cell);
                l.push(format!("{mark}{label}"), self.cell_style(cell));
            }
            l.push(" ", Style::PLAIN);
            l.push("│", self.border());
            lines.push(l);
        }
        lines.push(bottom);
        lines
    }
}

const SEP: &str = " · ";

fn status_line(frame: &Frame, view: &View) -> Line {
    let st = |s: Style| if view.color { s } else { Style::PLAIN };
    let n = frame.moves.len();
    let mut l = Line::new();
    l.push(format!("move {}/{n}", frame.index), st(Style::PLAIN.bold()));
    l.push(SEP, Style::PLAIN);
    if frame.index == 0 {
        l.push(
            if n == 0 {
                "already at the goal"
            } else {
                "start"
            },
            Style::PLAIN,
        );
    } else {
        let m = frame.moves[frame.index - 1];
        l.push(
            format!("{}{}", frame.puzzle.labels[m.tile as usize], m.dir.letter()),
            st(Style::fg(Color::Magenta).bold()),
        );
        if let Some(&p) = frame.phases.get(frame.index - 1) {
            l.push(format!("{SEP}{}", p.describe()), Style::PLAIN);
        }
    }
    l.push(
        format!("{SEP}planner {}", frame.planner.name()),
        Style::PLAIN,
    );
    if let Some(e) = view.elapsed {
        l.push(format!("{SEP}{:.1}s", e.as_secs_f64()), Style::PLAIN);
    }
    if frame.index == n {
        l.push(SEP, Style::PLAIN);
        match frame.status {
            Status::Solved => l.push("solved", st(Style::fg(Color::Green).bold())),
            Status::Failed => l.push("not solved", st(Style::fg(Color::Red).bold())),
            Status::Unsolvable => l.push("unsolvable", st(Style::fg(Color::Red).bold())),
        }
    } else if view.keys {
        l.push(SEP, Style::PLAIN);
        if view.paused {
            l.push("paused", st(Style::fg(Color::Yellow).bold()));
        } else {
            l.push(format!("{} fps", fmt_fps(view.fps)), Style::PLAIN);
        }
    }
    let board = frame.board;
    let tiles = frame.puzzle.labels.len();
    let home = (0..board.cells().len())
        .filter(|&c| {
            matches!(board.cell(c), Cell::Tile(_)) && board.cell(c) == frame.puzzle.goal.cell(c)
        })
        .count();
    l.push(format!("{SEP}home {home}/{tiles}"), Style::PLAIN);
    l
}

/// Moves per second, short: `8`, `1.5`, `0.25`.
pub fn fmt_fps(fps: f64) -> String {
    let s = format!("{fps:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn legend_line(frame: &Frame, view: &View, moving: Option<TileId>, shaded: bool) -> Line {
    let mut l = Line::new();
    let Some(t) = moving else {
        l.push("heat map: no tile moves", Style::PLAIN);
        return l;
    };
    let label = &frame.puzzle.labels[t as usize];
    if !shaded {
        if frame.board.position(t) == frame.puzzle.goal.position(t) {
            l.push(
                format!("heat map: {label} is on its target {TARGET_MARK}"),
                Style::PLAIN,
            );
        } else {
            l.push(
                format!("heat map: {label} cannot reach its target {TARGET_MARK}"),
                Style::PLAIN,
            );
        }
        return l;
    }
    l.push(
        format!("heat map · purpose field of {label} · target {TARGET_MARK}{label} = 0 "),
        Style::PLAIN,
    );
    if view.color {
        for level in 0..HEAT_LEVELS {
            l.push(" ", Style::PLAIN.on(Color::Heat(level)));
        }
    } else {
        l.push("cold…hot", Style::PLAIN);
    }
    l.push(format!(" 1 = {MOVING_MARK}{label}"), Style::PLAIN);
    l
}

fn key_line(frame: &Frame, view: &View) -> Line {
    let st = |s: Style| if view.color { s } else { Style::PLAIN };
    let at_end = frame.index == frame.moves.len();
    let keys: [(&str, &str); 5] = [
        (
            "space",
            if at_end {
                "replay"
            } else if view.paused {
                "play"
            } else {
                "pause"
            },
        ),
        ("←/→", "step"),
        ("+/−", "speed"),
        (
            "f",
            if view.heat {
                "heat map off"
            } else {
                "heat map"
            },
        ),
        ("q", "quit"),
    ];
    let mut l = Line::new();
    for (i, (k, what)) in keys.iter().enumerate() {
        if i > 0 {
            l.push(SEP, Style::PLAIN);
        }
        l.push(*k, st(Style::fg(Color::Cyan).bold()));
        l.push(format!(" {what}"), Style::PLAIN);
    }
    l
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Dir;

    /// 2×3 board `1 2 3 / 4 . 5` whose goal is `1 2 3 / 4 5 .`; one move: 5 left.
    fn puzzle() -> Puzzle {
        Puzzle::parse("1 2 3\n4 . 5\n", "t").unwrap()
    }

    fn walled() -> Puzzle {
        // A 3×4 board with a wall, tile 1 far from its target.
        Puzzle::parse(
            "7 2 3 4\n5 # 6 1\n8 9 10 .\n\n1 2 3 4\n5 # 6 7\n8 9 10 .\n",
            "t",
        )
        .unwrap()
    }

    struct Fixture {
        puzzle: Puzzle,
        board: Board,
        moves: Vec<Move>,
        phases: Vec<Phase>,
    }

    impl Fixture {
        fn new(puzzle: Puzzle, moves: Vec<Move>, index: usize) -> Fixture {
            let board = puzzle.start.replay(&moves[..index]).unwrap();
            let phases = vec![Phase::Serial; moves.len()];
            Fixture {
                puzzle,
                board,
                moves,
                phases,
            }
        }

        fn frame(&self, index: usize) -> Frame<'_> {
            Frame {
                puzzle: &self.puzzle,
                board: &self.board,
                moves: &self.moves,
                phases: &self.phases,
                index,
                planner: Planner::Hybrid,
                status: Status::Solved,
            }
        }
    }

    fn one_move() -> Fixture {
        let p = puzzle();
        let t5 = p.tile("5").unwrap();
        Fixture::new(
            p,
            vec![Move {
                tile: t5,
                dir: Dir::Left,
            }],
            0,
        )
    }

    fn assert_bounded(r: &Rendered, size: Size) {
        assert!(r.screen.lines.len() <= size.height, "{:?}", r.screen);
        for l in &r.screen.lines {
            assert!(
                l.width() <= size.width,
                "{:?} wider than {}",
                l.text(),
                size.width
            );
            assert!(!l.text().chars().any(char::is_control));
        }
    }

    #[test]
    fn full_board_when_it_fits() {
        let f = one_move();
        let size = Size::new(80, 24);
        let r = render(&f.frame(0), &View::default(), size);
        assert_eq!(r.layout, Layout::Full);
        assert_bounded(&r, size);
        let text = r.screen.to_plain_text();
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("move 0/1 · start · planner hybrid"));
        assert_eq!(lines[1], "┌───┬───┬───┐");
        assert_eq!(lines[2], "│ 1 │ 2 │ 3 │");
        assert_eq!(lines[3], "├───┼───┼───┤");
        assert_eq!(lines[4], "│ 4 │   │▸5 │");
        assert_eq!(lines[5], "└───┴───┴───┘");
        assert!(lines[6].contains("space pause") && lines[6].contains("q quit"));
        assert_eq!(lines.len(), 7);
    }

    #[test]
    fn compact_board_when_full_does_not_fit() {
        let f = one_move();
        // Full needs 13×5 + 2 lines, compact 9×4 + 2 (both at least MIN_WIDTH wide).
        let size = Size::new(30, 6);
        let r = render(&f.frame(0), &View::default(), size);
        assert_eq!(r.layout, Layout::Compact);
        assert_bounded(&r, size);
        let text = r.screen.to_plain_text();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[1], "┌───────┐");
        assert_eq!(lines[2], "│ 1 2 3 │");
        assert_eq!(lines[3], "│ 4  ▸5 │");
        assert_eq!(lines[4], "└───────┘");
        assert_eq!(lines.len(), 6);
    }

    #[test]
    fn too_small_says_so_and_stays_inside() {
        let f = one_move();
        for size in [Size::new(30, 5), Size::new(10, 3), Size::new(23, 40)] {
            let r = render(&f.frame(0), &View::default(), size);
            let Layout::TooSmall { need, have } = r.layout else {
                panic!("{size:?}: {:?}", r.layout)
            };
            assert_eq!(need, Size::new(MIN_WIDTH, 6));
            assert_eq!(have, size);
            assert!(r.geometry.is_none());
            assert_bounded(&r, size);
            let joined = r.screen.to_plain_text().replace('\n', " ");
            if size.width >= 20 {
                assert!(joined.contains("terminal too small"), "{joined}");
                assert!(joined.contains("(need 24×6,"), "{joined}");
            }
        }
        let r = render(&f.frame(0), &View::default(), Size::new(60, 1));
        assert_eq!(
            r.screen.to_plain_text(),
            "terminal too small (need 24×6, have 60×1) · q quits\n"
        );
        let r = render(&f.frame(0), &View::default(), Size::new(0, 0));
        assert!(r.screen.lines.is_empty());
    }

    #[test]
    fn large_board_falls_back_to_compact_on_a_small_terminal() {
        let p = Puzzle::read_file(std::path::Path::new("puzzles/99-2blank-10x10.txt")).unwrap();
        let f = Fixture::new(p, Vec::new(), 0);
        // Full: 10 × 5 + 1 = 51 wide, 21 high; compact 33 wide, 12 high.
        let full = render(&f.frame(0), &View::default(), Size::new(51, 23));
        assert_eq!(full.layout, Layout::Full);
        let compact = render(&f.frame(0), &View::default(), Size::new(50, 23));
        assert_eq!(compact.layout, Layout::Compact);
        let compact = render(&f.frame(0), &View::default(), Size::new(80, 22));
        assert_eq!(compact.layout, Layout::Compact);
        assert_bounded(&compact, Size::new(80, 22));
        let small = render(&f.frame(0), &View::default(), Size::new(32, 20));
        assert!(matches!(small.layout, Layout::TooSmall { need, .. } if need == Size::new(33, 14)));
    }

    #[test]
    fn tiles_are_coloured_by_state_and_the_moving_tile_is_highlighted() {
        let f = one_move();
        let size = Size::new(80, 24);
        for (layout_size, expect) in [(size, Layout::Full), (Size::new(30, 6), Layout::Compact)] {
            let r = render(&f.frame(0), &View::default(), layout_size);
            assert_eq!(r.layout, expect);
            let g = r.geometry.unwrap();
            let style = |row, col| {
                let (y, x) = g.label_end(row, col);
                r.screen.style_at(y, x).unwrap()
            };
            // 1..4 are home, 5 is the moving tile (not home), the blank is unstyled.
            for (row, col) in [(0, 0), (0, 1), (0, 2), (1, 0)] {
                assert_eq!(style(row, col).bg, Color::Green, "{expect:?} {row},{col}");
            }
            let moving = style(1, 2);
            assert_eq!(moving.bg, Color::Magenta);
            assert!(moving.bold);
            let (y, x) = g.mark(1, 2);
            assert_eq!(r.screen.char_at(y, x), Some(MOVING_MARK));
            assert_eq!(style(1, 1), Style::PLAIN);
        }
        // 5 left, 5 right, 4 right: the board is `1 2 3 / . 4 5`, 4 moved last (highlighted),
        // 5 is off its target (yellow), 1 home (green).
        let p = puzzle();
        let (t4, t5) = (p.tile("4").unwrap(), p.tile("5").unwrap());
        let mv = |tile, dir| Move { tile, dir };
        let moves = vec![mv(t5, Dir::Left), mv(t5, Dir::Right), mv(t4, Dir::Right)];
        let f = Fixture::new(p, moves, 3);
        let r = render(&f.frame(3), &View::default(), size);
        let g = r.geometry.unwrap();
        let (y, x) = g.label_end(1, 2);
        assert_eq!(r.screen.style_at(y, x).unwrap().bg, Color::Yellow);
        let (y, x) = g.label_end(1, 1);
        assert_eq!(r.screen.style_at(y, x).unwrap().bg, Color::Magenta);
        let (y, x) = g.label_end(0, 0);
        assert_eq!(r.screen.style_at(y, x).unwrap().bg, Color::Green);
    }

    #[test]
    fn status_line_names_the_move_phase_and_outcome() {
        let mut f = one_move();
        f.board = f.puzzle.start.replay(&f.moves).unwrap();
        f.phases = vec![Phase::Stepper];
        let view = View {
            elapsed: Some(Duration::from_millis(1300)),
            ..View::default()
        };
        let r = render(&f.frame(1), &view, Size::new(100, 24));
        let status = r.screen.lines[0].text();
        assert_eq!(
            status,
            "move 1/1 · 5L · field stepper · planner hybrid · 1.3s · solved · home 5/5"
        );
        assert!(
            r.screen
                .lines
                .last()
                .unwrap()
                .text()
                .contains("space replay")
        );
        let mut f = one_move();
        f.phases = vec![Phase::Search];
        let paused = View {
            paused: true,
            ..View::default()
        };
        let status = render(&f.frame(0), &paused, Size::new(100, 24))
            .screen
            .lines[0]
            .text();
        assert!(status.contains("paused"), "{status}");
        f.board = f.puzzle.start.replay(&f.moves).unwrap();
        assert!(
            render(&f.frame(1), &paused, Size::new(100, 24))
                .screen
                .lines[0]
                .text()
                .contains("5L · search")
        );
    }

    #[test]
    fn plain_view_has_no_styles_and_no_key_line() {
        let f = one_move();
        let view = View {
            color: false,
            keys: false,
            ..View::default()
        };
        let r = render(&f.frame(0), &view, Size::UNBOUNDED);
        assert_eq!(r.layout, Layout::Full);
        assert_eq!(r.screen.lines.len(), 6);
        for l in &r.screen.lines {
            assert!(l.spans.iter().all(|s| s.style == Style::PLAIN));
        }
        assert!(!r.screen.to_plain_text().contains("quit"));
    }

    /// The heat map: every open cell shaded, levels ordered like the potentials.
    #[test]
    fn heat_map_shades_follow_the_potentials_and_mark_the_target() {
        let p = walled();
        let t1 = p.tile("1").unwrap();
        // The tile 1 at (1, 3) slides down into the blank: the moving tile is 1, now at (2, 3).
        let f = Fixture::new(
            p,
            vec![Move {
                tile: t1,
                dir: Dir::Down,
            }],
            1,
        );
        let view = View {
            heat: true,
            ..View::default()
        };
        let size = Size::new(80, 24);
        for s in [size, Size::new(MIN_WIDTH, 8)] {
            let r = render(&f.frame(1), &view, s);
            assert_bounded(&r, s);
            let g = r.geometry.unwrap();
            let field = heat_map(&f.puzzle, &f.board, t1).unwrap();
            let cols = f.board.cols();
            let mut shaded: Vec<(f64, u8)> = Vec::new();
            for (cell, pot) in field.iter().enumerate() {
                let (y, x) = g.mark(cell / cols, cell % cols);
                let st = r.screen.style_at(y, x).unwrap();
                match pot {
                    None => {
                        assert_eq!(f.board.cell(cell), Cell::Wall);
                        assert!(!matches!(st.bg, Color::Heat(_)));
                    }
                    Some(pot) => {
                        let Color::Heat(level) = st.bg else {
                            panic!("cell {cell} not shaded: {st:?}")
                        };
                        shaded.push((*pot, level));
                    }
                }
            }
            assert_eq!(shaded.len(), 11);
            shaded.sort_by(|a, b| a.0.total_cmp(&b.0));
            for w in shaded.windows(2) {
                assert!(w[0].1 <= w[1].1, "shades not monotone: {shaded:?}");
            }
            // Source hottest, sink coldest, and the shades actually vary.
            assert_eq!(shaded.last().unwrap().1, HEAT_LEVELS - 1);
            assert_eq!(shaded[0].1, 0);
            // The target, (0, 0), is marked; the moving tile at (2, 3) is marked and reversed.
            let (y, x) = g.mark(0, 0);
            assert_eq!(r.screen.char_at(y, x), Some(TARGET_MARK));
            let (y, x) = g.mark(2, 3);
            assert_eq!(r.screen.char_at(y, x), Some(MOVING_MARK));
            assert!(r.screen.style_at(y, x).unwrap().reverse);
            // On the shades, the state is the label colour: 7 is off its target, 2 home.
            let (y, x) = g.label_end(0, 0);
            assert_eq!(r.screen.style_at(y, x).unwrap().fg, Color::Yellow);
            let (y, x) = g.label_end(0, 1);
            assert_eq!(r.screen.style_at(y, x).unwrap().fg, Color::Green);
        }
        // Without the heat map nothing is shaded and the target is not marked.
        let r = render(&f.frame(1), &View::default(), size);
        let g = r.geometry.unwrap();
        for row in 0..3 {
            for col in 0..4 {
                let (y, x) = g.mark(row, col);
                assert!(!matches!(
                    r.screen.style_at(y, x).unwrap().bg,
                    Color::Heat(_)
                ));
                if (row, col) != (2, 3) {
                    assert_ne!(r.screen.char_at(y, x), Some(TARGET_MARK));
                }
            }
        }
        // The legend line appears with the heat map.
        let r = render(&f.frame(1), &view, size);
        let n = r.screen.lines.len();
        assert!(r.screen.lines[n - 2].text().contains("purpose field"));
    }

    #[test]
    fn heat_map_of_a_tile_on_its_target_marks_it_without_shading() {
        let mut f = one_move();
        f.board = f.puzzle.start.replay(&f.moves).unwrap();
        let view = View {
            heat: true,
            ..View::default()
        };
        let r = render(&f.frame(1), &view, Size::new(80, 24));
        let g = r.geometry.unwrap();
        let (y, x) = g.mark(1, 1);
        assert_eq!(r.screen.char_at(y, x), Some(TARGET_MARK));
        for l in &r.screen.lines {
            assert!(
                l.spans
                    .iter()
                    .all(|s| !matches!(s.style.bg, Color::Heat(_)))
            );
        }
        let n = r.screen.lines.len();
        assert!(r.screen.lines[n - 2].text().contains("5 is on its target"));
    }

    #[test]
    fn hotter_cells_are_closer_to_the_tile_along_a_corridor() {
        // On a 1×5 line the potential falls linearly from the tile to its target.
        let p = Puzzle::parse("1 . . . .\n\n. . . . 1\n", "t").unwrap();
        let f = Fixture::new(p, vec![], 0);
        let field = heat_map(&f.puzzle, &f.board, 0).unwrap();
        let pots: Vec<f64> = field.iter().map(|p| p.unwrap()).collect();
        for (i, p) in pots.iter().enumerate() {
            assert!((p - (1.0 - i as f64 / 4.0)).abs() < 1e-9, "{pots:?}");
        }
        let levels: Vec<u8> = pots.iter().map(|&p| heat_level(p)).collect();
        assert_eq!(levels, vec![15, 11, 8, 4, 0]);
    }

    #[test]
    fn fps_is_short() {
        assert_eq!(fmt_fps(8.0), "8");
        assert_eq!(fmt_fps(1.5), "1.5");
        assert_eq!(fmt_fps(0.25), "0.25");
    }
}
