//! The puzzle file format (README, "Puzzle files"): reader and writer.

use std::cmp::Ordering;

use ahash::AHashMap;

use std::path::Path;

use super::board::{Board, Cell, TileId};
use super::{MAX_PUZZLE_BYTES, Puzzle};
use crate::text::{
    ParseError, ReadError, Token, end_column, read_text_limited, source_name, tokens,
};

/// A board block as read: its lines and tokens.
struct Block<'a> {
    lines: Vec<(usize, Vec<Token<'a>>, &'a str)>,
}

/// One parsed token of a board.
#[derive(Clone, Copy)]
enum RawCell<'a> {
    Wall,
    Blank,
    Label(&'a str),
}

fn classify<'a>(file: &str, line: usize, tok: Token<'a>) -> Result<RawCell<'a>, ParseError> {
    match tok.text {
        "." => Ok(RawCell::Blank),
        "#" => Ok(RawCell::Wall),
        text => {
            if let Some((offset, ch)) = text
                .chars()
                .enumerate()
                .find(|&(_, ch)| !(ch.is_alphanumeric() || ch == '_' || ch == '-'))
            {
                let hint = if text.chars().count() > 1 && (ch == '.' || ch == '#') {
                    let spaced: Vec<String> = text.chars().map(String::from).collect();
                    format!(
                        "; cells are separated by spaces or tabs: did you mean `{}`?",
                        spaced.join(" ")
                    )
                } else {
                    String::new()
                };
                return Err(ParseError::new(
                    file,
                    line,
                    tok.column + offset,
                    format!(
                        "invalid character `{ch}` in `{text}`: a cell is `.` (blank), `#` (wall) or a label of letters, digits, `_` and `-`{hint}"
                    ),
                ));
            }
            Ok(RawCell::Label(text))
        }
    }
}

/// Splits the text into blocks of consecutive non-empty lines, skipping comment lines.
fn blocks(text: &str) -> Vec<Block<'_>> {
    let mut out: Vec<Block<'_>> = Vec::new();
    let mut current: Option<Block<'_>> = None;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if trimmed.starts_with(';') {
            continue;
        }
        if trimmed.trim().is_empty() {
            if let Some(b) = current.take() {
                out.push(b);
            }
            continue;
        }
        current
            .get_or_insert_with(|| Block { lines: Vec::new() })
            .lines
            .push((i + 1, tokens(line), line));
    }
    out.extend(current);
    out
}

/// A block as a grid of raw cells, with the position of every cell for error messages.
struct Grid<'a> {
    rows: usize,
    cols: usize,
    cells: Vec<RawCell<'a>>,
    at: Vec<(usize, usize)>,
    first_line: usize,
}

fn grid<'a>(file: &str, block: &Block<'a>) -> Result<Grid<'a>, ParseError> {
    let (first_line, first_tokens, _) = &block.lines[0];
    let cols = first_tokens.len();
    let mut cells = Vec::new();
    let mut at = Vec::new();
    for (line, toks, raw) in &block.lines {
        if toks.len() != cols {
            let column = if toks.len() > cols {
                toks[cols].column
            } else {
                end_column(raw)
            };
            return Err(ParseError::new(
                file,
                *line,
                column,
                format!(
                    "ragged board: this row has {} cells but the first row (line {first_line}) has {cols}",
                    toks.len()
                ),
            ));
        }
        for tok in toks {
            cells.push(classify(file, *line, *tok)?);
            at.push((*line, tok.column));
        }
    }
    Ok(Grid {
        rows: block.lines.len(),
        cols,
        cells,
        at,
        first_line: *first_line,
    })
}

/// Order of labels in the default goal: numeric when every label is an integer, else by
/// string (README, "Puzzle files").
fn label_order(labels: &[&str]) -> Vec<usize> {
    let numbers: Option<Vec<i128>> = labels.iter().map(|l| l.parse::<i128>().ok()).collect();
    let mut order: Vec<usize> = (0..labels.len()).collect();
    match numbers {
        Some(n) => order.sort_by(|&a, &b| n[a].cmp(&n[b]).then_with(|| labels[a].cmp(labels[b]))),
        None => order.sort_by(|&a, &b| labels[a].cmp(labels[b])),
    }
    order
}

/// Lines that look like a `#` comment rather than a board row: the first token is `#` and
/// another is a word of two or more letters (`# my puzzle`). The parser reads such a line as a
/// wall and tiles; puzzle comments start with `;`. Returns `(line, text)` pairs, 1-based.
/// `O(length)`.
pub fn comment_like_rows(text: &str) -> Vec<(usize, &str)> {
    text.lines()
        .enumerate()
        .filter(|(_, line)| {
            let t = tokens(line);
            t.first().is_some_and(|f| f.text == "#")
                && t[1..]
                    .iter()
                    .any(|w| w.text.chars().count() >= 2 && w.text.chars().all(char::is_alphabetic))
        })
        .map(|(i, line)| (i + 1, line.trim()))
        .collect()
}

/// Replaces every cell token equal to `label` by `.` (padded with spaces to the token's width,
/// so columns in messages stay those of the file): `--blank 0` for files that write the blank
/// as `0`. Comment lines are left alone. `O(length)`.
pub fn with_blank_label(text: &str, label: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for full in text.split_inclusive('\n') {
        let line = full.strip_suffix('\n').unwrap_or(full);
        let newline = &full[line.len()..];
        if line.trim_start().starts_with(';') {
            out.push_str(full);
            continue;
        }
        let mut rest = line;
        let mut pos = 0;
        for tok in tokens(line) {
            let byte = line
                .char_indices()
                .nth(tok.column - 1)
                .map_or(line.len(), |(b, _)| b);
            out.push_str(&line[pos..byte]);
            if tok.text == label {
                out.push('.');
                out.extend(std::iter::repeat_n(' ', tok.text.chars().count() - 1));
            } else {
                out.push_str(tok.text);
            }
            pos = byte + tok.text.len();
        }
        rest = &rest[pos..];
        out.push_str(rest);
        out.push_str(newline);
    }
    out
}

/// Parses a puzzle file: a start board and an optional goal board.
///
/// # Errors
/// Every problem is reported with file, line and column: no board, a third board, ragged
/// rows, invalid tokens, duplicate labels, no blank, and a goal with another shape, other
/// walls or other labels.
///
/// # Example
/// ```
/// let p = sbp::puzzle::Puzzle::parse("1 2\n3 .\n", "p.txt").unwrap();
/// assert_eq!((p.rows(), p.cols(), p.blank_count()), (2, 2, 1));
/// assert!(p.is_goal(&p.start));
/// ```
pub fn parse(text: &str, file: &str) -> Result<Puzzle, ParseError> {
    let blocks = blocks(text);
    if blocks.is_empty() {
        return Err(ParseError::new(
            file,
            1,
            1,
            "no board: expected rows of cells (`.` blank, `#` wall, labels)",
        ));
    }
    if blocks.len() > 2 {
        let (line, toks, _) = &blocks[2].lines[0];
        return Err(ParseError::new(
            file,
            *line,
            toks[0].column,
            "a third board: a file holds a start board and at most one goal board",
        ));
    }
    let start = grid(file, &blocks[0])?;
    let names = start_labels(file, &start)?;
    let order = label_order(&names);
    let mut id_of: AHashMap<&str, TileId> = AHashMap::new();
    let mut labels = Vec::with_capacity(names.len());
    for (id, &k) in order.iter().enumerate() {
        id_of.insert(names[k], id as TileId);
        labels.push(names[k].to_string());
    }
    let to_cell = |raw: &RawCell<'_>| match raw {
        RawCell::Wall => Cell::Wall,
        RawCell::Blank => Cell::Blank,
        RawCell::Label(l) => Cell::Tile(id_of[l]),
    };
    let start_board = Board::new(
        start.rows,
        start.cols,
        start.cells.iter().map(to_cell).collect(),
    );
    let goal_board = match blocks.get(1) {
        None => default_goal(&start_board, labels.len()),
        Some(block) => {
            let goal = grid(file, block)?;
            check_goal(file, &start, &goal, &names)?;
            Board::new(
                goal.rows,
                goal.cols,
                goal.cells.iter().map(to_cell).collect(),
            )
        }
    };
    Ok(Puzzle {
        labels,
        start: start_board,
        goal: goal_board,
    })
}

/// The labels of the start board in reading order, checked: no duplicates, at least one blank,
/// fewer than `TileId::MAX` labels.
fn start_labels<'a>(file: &str, start: &Grid<'a>) -> Result<Vec<&'a str>, ParseError> {
    let mut first_seen: AHashMap<&str, usize> = AHashMap::new();
    let mut names: Vec<&str> = Vec::new();
    for (k, cell) in start.cells.iter().enumerate() {
        if let RawCell::Label(l) = cell {
            if let Some(&prev) = first_seen.get(l) {
                let (pl, pc) = start.at[prev];
                let (line, column) = start.at[k];
                return Err(ParseError::new(
                    file,
                    line,
                    column,
                    format!("duplicate label `{l}` (first at line {pl}, column {pc})"),
                ));
            }
            first_seen.insert(l, k);
            names.push(l);
        }
    }
    if !start.cells.iter().any(|c| matches!(c, RawCell::Blank)) {
        let zero = start
            .cells
            .iter()
            .position(|c| matches!(c, RawCell::Label("0")));
        let (line, column, hint) = match zero {
            Some(k) => (
                start.at[k].0,
                start.at[k].1,
                " (`0` here is a tile label; if it is meant as the blank, write `.` or pass `--blank 0`)",
            ),
            None => (start.first_line, 1, ""),
        };
        return Err(ParseError::new(
            file,
            line,
            column,
            format!("the start board has no blank `.`: no tile could move{hint}"),
        ));
    }
    if names.len() >= TileId::MAX as usize {
        return Err(ParseError::new(
            file,
            start.first_line,
            1,
            format!(
                "{} labels: at most {} are supported",
                names.len(),
                TileId::MAX - 1
            ),
        ));
    }
    Ok(names)
}

/// The goal board must have the start board's shape and walls and hold every start label
/// (`names`) exactly once.
fn check_goal(
    file: &str,
    start: &Grid<'_>,
    goal: &Grid<'_>,
    names: &[&str],
) -> Result<(), ParseError> {
    if goal.rows != start.rows || goal.cols != start.cols {
        return Err(ParseError::new(
            file,
            goal.first_line,
            1,
            format!(
                "the goal is {}×{} but the start board is {}×{}",
                goal.rows, goal.cols, start.rows, start.cols
            ),
        ));
    }
    let known: ahash::AHashSet<&str> = names.iter().copied().collect();
    let mut seen: AHashMap<&str, usize> = AHashMap::new();
    for (k, (s, g)) in start.cells.iter().zip(&goal.cells).enumerate() {
        let (line, column) = goal.at[k];
        let err = |msg: String| ParseError::new(file, line, column, msg);
        match (s, g) {
            (RawCell::Wall, RawCell::Wall) => {}
            (RawCell::Wall, _) => {
                return Err(err(
                    "the start board has a wall here; the goal must too".into()
                ));
            }
            (_, RawCell::Wall) => {
                return Err(err(
                    "a wall in the goal where the start board has none".into()
                ));
            }
            (_, RawCell::Label(l)) => {
                if !known.contains(l) {
                    return Err(err(format!(
                        "label `{l}` does not appear in the start board"
                    )));
                }
                if let Some(&prev) = seen.get(l) {
                    let (pl, pc) = goal.at[prev];
                    return Err(err(format!(
                        "duplicate label `{l}` in the goal (first at line {pl}, column {pc})"
                    )));
                }
                seen.insert(l, k);
            }
            _ => {}
        }
    }
    if let Some(missing) = names.iter().find(|l| !seen.contains_key(*l)) {
        return Err(ParseError::new(
            file,
            goal.first_line,
            1,
            format!("the goal has no tile `{missing}` (every start label must appear once)"),
        ));
    }
    Ok(())
}

/// The default goal for `start`: tiles in id order (ascending labels) row-major over the
/// non-wall cells, blanks in the last cells.
pub fn default_goal(start: &Board, tiles: usize) -> Board {
    let mut next = 0usize;
    let cells = start
        .cells()
        .iter()
        .map(|c| match c {
            Cell::Wall => Cell::Wall,
            _ if next < tiles => {
                next += 1;
                Cell::Tile((next - 1) as TileId)
            }
            _ => Cell::Blank,
        })
        .collect();
    Board::new(start.rows(), start.cols(), cells)
}

/// Writes a board in the file format, columns aligned.
pub fn write_board(board: &Board, labels: &[String]) -> String {
    let token = |c: Cell| -> &str {
        match c {
            Cell::Wall => "#",
            Cell::Blank => ".",
            Cell::Tile(t) => &labels[t as usize],
        }
    };
    let width = board
        .cells()
        .iter()
        .map(|&c| token(c).chars().count())
        .max()
        .unwrap_or(1);
    let mut out = String::new();
    for r in 0..board.rows() {
        let row: Vec<String> = (0..board.cols())
            .map(|c| format!("{:>width$}", token(board.at(r, c))))
            .collect();
        out.push_str(&row.join(" "));
        out.push('\n');
    }
    out
}

/// Compares two labels as the default goal orders them.
pub fn compare_labels(a: &str, b: &str) -> Ordering {
    match (a.parse::<i128>(), b.parse::<i128>()) {
        (Ok(x), Ok(y)) => x.cmp(&y).then_with(|| a.cmp(b)),
        _ => a.cmp(b),
    }
}

/// Reading and writing puzzles in the file format.
impl Puzzle {
    /// Parses puzzle text (see [`parse()`]).
    ///
    /// # Errors
    /// Located parse errors.
    pub fn parse(text: &str, file: &str) -> Result<Puzzle, ParseError> {
        parse(text, file)
    }

    /// Reads and parses a puzzle file (`-` for standard input), at most
    /// [`MAX_PUZZLE_BYTES`] long.
    ///
    /// # Errors
    /// I/O errors, a file above the limit, and located parse errors.
    pub fn read_file(path: &Path) -> Result<Puzzle, ReadError> {
        let text = read_text_limited(path, MAX_PUZZLE_BYTES)?;
        Ok(parse(&text, &source_name(path))?)
    }

    /// A puzzle from a start board with the default goal (labels `1..=n` by tile id).
    pub fn with_default_goal(start: Board, labels: Vec<String>) -> Puzzle {
        let goal = default_goal(&start, labels.len());
        Puzzle {
            labels,
            start,
            goal,
        }
    }

    /// The puzzle in the file format; the goal block is written when `with_goal` holds.
    pub fn to_text(&self, with_goal: bool) -> String {
        let mut out = write_board(&self.start, &self.labels);
        if with_goal {
            out.push('\n');
            out.push_str(&write_board(&self.goal, &self.labels));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> ParseError {
        parse(text, "p.txt").unwrap_err()
    }

    #[test]
    fn default_goal_orders_numbers_numerically() {
        let p = parse("10 2\n1 .\n", "p").unwrap();
        assert_eq!(p.labels, vec!["1", "2", "10"]);
        assert_eq!(write_board(&p.goal, &p.labels), " 1  2\n10  .\n");
    }

    #[test]
    fn zero_is_a_label_not_a_blank() {
        let p = parse("0 1\n2 .\n", "p").unwrap();
        assert_eq!(p.tile_count(), 3);
        assert_eq!(p.blank_count(), 1);
    }

    #[test]
    fn string_labels_and_explicit_goal() {
        let p = parse("; letters\nb a\n. c\n\na b\nc .\n", "p").unwrap();
        assert_eq!(p.labels, vec!["a", "b", "c"]);
        assert_eq!(write_board(&p.goal, &p.labels), "a b\nc .\n");
    }

    #[test]
    fn walls_stay_in_the_default_goal() {
        let p = parse("2 # 1\n. . 3\n", "p").unwrap();
        assert_eq!(write_board(&p.goal, &p.labels), "1 # 2\n3 . .\n");
    }

    #[test]
    fn errors_have_line_and_column() {
        let e = err("1 2 3\n4 5\n");
        assert_eq!((e.line, e.column), (2, 4));
        assert!(e.message.contains("ragged"));
        let e = err("1 2\n3 4 .\n");
        assert_eq!((e.line, e.column), (2, 5));
        let e = err("1 2\n2 .\n");
        assert_eq!((e.line, e.column), (2, 1));
        assert!(
            e.message
                .contains("duplicate label `2` (first at line 1, column 3)")
        );
        let e = err("1 2\n3 4\n");
        assert!(e.message.contains("no blank"));
        let e = err("1 2\n3 .\n\n1 2\n4 .\n");
        assert_eq!((e.line, e.column), (5, 1));
        assert!(e.message.contains("does not appear"));
        let e = err("1 2\n3 .\n\n1 2\n. .\n");
        assert!(e.message.contains("no tile `3`"));
        let e = err("1 #\n3 .\n\n1 3\n# .\n");
        assert_eq!((e.line, e.column), (4, 3));
        let e = err("1 2\n3 .\n\n1 2 3 .\n");
        assert!(e.message.contains("the goal is 1×4"));
        let e = err("1 2\n3 .\n\n1 2\n3 .\n\n1 2\n3 .\n");
        assert_eq!(e.line, 7);
        assert!(e.message.contains("third board"));
        let e = err("1 2\n3 a*b\n");
        assert_eq!((e.line, e.column), (2, 4));
        let e = err("; nothing\n\n");
        assert!(e.message.contains("no board"));
        let e = err("1 1\n3 .\n\n1 2\n3 .\n");
        assert!(e.message.contains("duplicate"));
        let e = err("1 2\n3 .\n\n1 1\n3 .\n");
        assert!(e.message.contains("duplicate label `1` in the goal"));
    }

    #[test]
    fn round_trip_through_the_writer() {
        let text = "; c\n 7  . 12\n 1  #  3\n\n 1  3  7\n12  #  .\n";
        let p = parse(text, "p").unwrap();
        let again = parse(&p.to_text(true), "p").unwrap();
        assert_eq!(again.start, p.start);
        assert_eq!(again.goal, p.goal);
    }
}
