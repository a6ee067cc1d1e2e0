//! MovingAI benchmark files (Sturtevant's grid maps and the MAPF scenarios of Stern et al.):
//! `.map` grids as boards of walls and blanks, `.scen` agent lists, and the puzzle a scenario's
//! first agents make on its map. The one reader of these formats: the sliding puzzle, `gen
//! --map` and MAPF all go through it.
//!
//! Coordinates in the files are `(x, y)` = (column, row), 0-based; cells here are row-major
//! indices `y * width + x`, as everywhere on a [`Board`].

use std::path::Path;

use super::Puzzle;
use super::board::{Board, Cell, TileId};
use crate::text::{ParseError, ReadError, read_text, source_name, tokens};

/// Largest map side accepted (rows and columns alike).
pub const MAX_SIDE: usize = 65_536;

/// A `.map` file's characters that are passable; every other character is blocked.
pub fn passable(ch: char) -> bool {
    matches!(ch, '.' | 'G' | 'S')
}

/// Parses a `.map` file: `type octile`, `height H`, `width W`, `map`, then H rows of W
/// characters (`.`, `G`, `S` passable; anything else blocked). The result is a board of
/// [`Cell::Wall`] and [`Cell::Blank`]. `O(H·W)`.
///
/// # Errors
/// A missing or malformed header line, a size of zero or above [`MAX_SIDE`], a row of the
/// wrong length, too few or too many rows — each located at its line and column.
///
/// # Example
/// ```
/// use sbp::puzzle::movingai::read_map;
/// use sbp::puzzle::Cell;
/// let b = read_map("type octile\nheight 2\nwidth 3\nmap\n..@\nG.T\n", "m.map").unwrap();
/// assert_eq!((b.rows(), b.cols()), (2, 3));
/// assert_eq!(b.at(0, 2), Cell::Wall);
/// assert_eq!(b.at(1, 0), Cell::Blank);
/// ```
pub fn read_map(text: &str, file: &str) -> Result<Board, ParseError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let err = |line, column, msg: String| ParseError::new(file, line, column, msg);
    let (rows, cols, map_line) = map_header(&mut lines, file)?;
    let mut cells = Vec::with_capacity(rows.saturating_mul(cols).min(text.len()));
    let mut last_line = map_line;
    for r in 0..rows {
        let (n, line) = lines.next().ok_or_else(|| {
            err(
                last_line + 1,
                1,
                format!("the map has {r} rows, but `height` says {rows}"),
            )
        })?;
        last_line = n;
        push_map_row(&mut cells, line, r, cols, |column, msg| err(n, column, msg))?;
    }
    if let Some((n, line)) = lines.find(|(_, l)| !l.trim().is_empty()) {
        let column = line.chars().take_while(|c| c.is_whitespace()).count() + 1;
        return Err(err(n, column, format!("more rows than `height` {rows}")));
    }
    Ok(Board::new(rows, cols, cells))
}

/// The `type`, `height`, `width` and `map` lines of a `.map` file: the height, the width and
/// the line number of `map`.
fn map_header<'t>(
    lines: &mut impl Iterator<Item = (usize, &'t str)>,
    file: &str,
) -> Result<(usize, usize, usize), ParseError> {
    let err = |line, column, msg: String| ParseError::new(file, line, column, msg);
    let mut header = |key: &str| -> Result<(usize, Option<String>), ParseError> {
        let (n, line) = lines
            .next()
            .ok_or_else(|| err(1, 1, format!("missing `{key}` line: the file ends early")))?;
        let t = tokens(line);
        match t.first() {
            Some(tok) if tok.text.eq_ignore_ascii_case(key) => Ok((
                n,
                t.get(1)
                    .map(|v| v.text.to_string())
                    .filter(|_| t.len() == 2),
            )),
            Some(tok) => Err(err(
                n,
                tok.column,
                format!("expected `{key}`, found `{}`", tok.text),
            )),
            None => Err(err(n, 1, format!("expected `{key}`, found an empty line"))),
        }
    };
    let (n, kind) = header("type")?;
    match kind.as_deref() {
        None => {
            return Err(err(
                n,
                1,
                "expected `type <name>` (e.g. `type octile`)".into(),
            ));
        }
        Some(k) if !k.eq_ignore_ascii_case("octile") => {
            return Err(err(
                n,
                6,
                format!("map type `{k}` is not supported: only `type octile` grids are read"),
            ));
        }
        Some(_) => {}
    }
    let mut size = |key: &str| -> Result<usize, ParseError> {
        let (n, value) = header(key)?;
        let value = value.ok_or_else(|| err(n, 1, format!("expected `{key} <number>`")))?;
        match value.parse::<usize>() {
            Ok(v) if (1..=MAX_SIDE).contains(&v) => Ok(v),
            _ => Err(err(
                n,
                key.len() + 2,
                format!("`{value}` is not a {key} between 1 and {MAX_SIDE}"),
            )),
        }
    };
    let rows = size("height")?;
    let cols = size("width")?;
    let (n, extra) = header("map")?;
    if extra.is_some() {
        return Err(err(n, 5, "nothing may follow `map` on its line".into()));
    }
    Ok((rows, cols, n))
}

/// Appends row `r` of a map (`cols` characters, a trailing `\r` ignored) to `cells`; `err`
/// locates a complaint at a column of the row's line.
fn push_map_row(
    cells: &mut Vec<Cell>,
    line: &str,
    r: usize,
    cols: usize,
    err: impl Fn(usize, String) -> ParseError,
) -> Result<(), ParseError> {
    let line = line.strip_suffix('\r').unwrap_or(line);
    let mut count = 0;
    for ch in line.chars() {
        count += 1;
        if count > cols {
            return Err(err(count, format!("row {r} is longer than `width` {cols}")));
        }
        cells.push(if passable(ch) {
            Cell::Blank
        } else {
            Cell::Wall
        });
    }
    if count < cols {
        return Err(err(
            count + 1,
            format!("row {r} has {count} characters, but `width` says {cols}"),
        ));
    }
    Ok(())
}

/// Reads and parses a `.map` file (`-` for standard input).
///
/// # Errors
/// I/O errors and the located errors of [`read_map`].
pub fn read_map_file(path: &Path) -> Result<Board, ReadError> {
    let text = read_text(path)?;
    Ok(read_map(&text, &source_name(path))?)
}

/// One agent of a `.scen` file.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenAgent {
    /// The bucket column (agents are grouped by difficulty in the pathfinding benchmarks).
    pub bucket: u64,
    /// Start `(x, y)`: column and row.
    pub start: (usize, usize),
    /// Goal `(x, y)`: column and row.
    pub goal: (usize, usize),
    /// The file's optimal length. It is *octile* (8-connected): not a 4-connected bound.
    pub octile_length: f64,
    /// 1-based line of the agent in its file, for messages.
    pub line: usize,
    /// `(width, height)` of the map as this line states it.
    pub size: (usize, usize),
    /// 1-based columns of the width, the start x and the goal x on the line, for messages.
    pub columns: [usize; 3],
}

/// A `.scen` file: the map it names, the map size it states, and its agents in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The file name, for messages.
    pub file: String,
    /// The map file named on the first agent line (empty when there are no agents).
    pub map_file: String,
    /// `(width, height)` as the first agent line states it.
    pub size: (usize, usize),
    /// Agents in file order; the MAPF convention takes the first N.
    pub agents: Vec<ScenAgent>,
}

/// Parses a `.scen` file: `version 1` (or `version 1.0`), then one agent a line with nine
/// tab- or space-separated fields `bucket map width height start_x start_y goal_x goal_y
/// optimal_length`. Empty lines are skipped. `O(length)`.
///
/// # Errors
/// A missing version line, a line with the wrong number of fields, a field that is not a
/// number, or a map size that differs from the one most agent lines state — located at that
/// line.
pub fn read_scen(text: &str, file: &str) -> Result<Scenario, ParseError> {
    let err = |line, column, msg: String| ParseError::new(file, line, column, msg);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    check_scen_version(lines.next(), file)?;
    let mut scen = Scenario {
        file: file.to_string(),
        map_file: String::new(),
        size: (0, 0),
        agents: Vec::new(),
    };
    for (n, line) in lines {
        let AgentLine { agent, map } = scen_agent(line, n, file)?;
        if scen.agents.is_empty() {
            scen.map_file = map.to_string();
        }
        scen.agents.push(agent);
    }
    // The size most lines state; the first line that states another is the one reported (so
    // that a wrong first agent line is reported at its own line, not at the next one).
    let mut counts: ahash::AHashMap<(usize, usize), usize> = ahash::AHashMap::new();
    for a in &scen.agents {
        *counts.entry(a.size).or_default() += 1;
    }
    if let Some(first) = scen.agents.first() {
        let common = counts
            .iter()
            .max_by_key(|&(size, &c)| (c, *size == first.size))
            .map_or(first.size, |(&size, _)| size);
        if let Some(odd) = scen.agents.iter().find(|a| a.size != common) {
            return Err(err(
                odd.line,
                odd.columns[0],
                format!(
                    "map size {}×{} (width×height) differs from the {}×{} the other agent lines state",
                    odd.size.0, odd.size.1, common.0, common.1
                ),
            ));
        }
        scen.size = common;
    }
    Ok(scen)
}

/// The first non-empty line of a `.scen` file must be `version 1` (or `version 1.0`).
fn check_scen_version(first: Option<(usize, &str)>, file: &str) -> Result<(), ParseError> {
    let err = |line, column, msg: String| ParseError::new(file, line, column, msg);
    let Some((n, l)) = first else {
        return Err(err(1, 1, "empty scenario: expected `version 1`".into()));
    };
    let t = tokens(l);
    if t.len() != 2 || t[0].text != "version" {
        return Err(err(n, 1, "expected `version 1` as the first line".into()));
    }
    if !matches!(t[1].text, "1" | "1.0") {
        return Err(err(
            n,
            t[1].column,
            format!("unsupported scenario version `{}` (expected 1)", t[1].text),
        ));
    }
    Ok(())
}

/// One agent line of a `.scen` file as read.
struct AgentLine<'l> {
    agent: ScenAgent,
    /// The map file it names.
    map: &'l str,
}

/// Agent line `n` of a `.scen` file.
fn scen_agent<'l>(line: &'l str, n: usize, file: &str) -> Result<AgentLine<'l>, ParseError> {
    let err = |line, column, msg: String| ParseError::new(file, line, column, msg);
    let t = tokens(line);
    if t.len() != 9 {
        let column = t
            .get(9)
            .map_or_else(|| crate::text::end_column(line), |t| t.column);
        return Err(err(
            n,
            column,
            format!(
                "expected 9 fields (bucket, map, width, height, start x, start y, goal x, goal y, optimal length), found {}",
                t.len()
            ),
        ));
    }
    let int = |k: usize, what: &str| -> Result<usize, ParseError> {
        t[k].text.parse::<usize>().map_err(|_| {
            err(
                n,
                t[k].column,
                format!("{what} `{}` is not a non-negative integer", t[k].text),
            )
        })
    };
    let bucket = t[0].text.parse::<u64>().map_err(|_| {
        err(
            n,
            t[0].column,
            format!("bucket `{}` is not a non-negative integer", t[0].text),
        )
    })?;
    let size = (int(2, "width")?, int(3, "height")?);
    let start = (int(4, "start x")?, int(5, "start y")?);
    let goal = (int(6, "goal x")?, int(7, "goal y")?);
    let octile_length = match t[8].text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => v,
        _ => {
            return Err(err(
                n,
                t[8].column,
                format!(
                    "optimal length `{}` is not a non-negative number",
                    t[8].text
                ),
            ));
        }
    };
    let agent = ScenAgent {
        bucket,
        start,
        goal,
        octile_length,
        line: n,
        size,
        columns: [t[2].column, t[4].column, t[6].column],
    };
    Ok(AgentLine {
        agent,
        map: t[1].text,
    })
}

/// Reads and parses a `.scen` file (`-` for standard input).
///
/// # Errors
/// I/O errors and the located errors of [`read_scen`].
pub fn read_scen_file(path: &Path) -> Result<Scenario, ReadError> {
    let text = read_text(path)?;
    Ok(read_scen(&text, &source_name(path))?)
}

/// Why a scenario's agents do not make an instance on a map.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ScenarioError {
    /// The scenario states another map size than the map has.
    #[error(
        "{file}:{line}:{column}: the scenario is for a {w}×{h} map, but the map is {cols}×{rows} (width×height)"
    )]
    SizeMismatch {
        /// The scenario file.
        file: String,
        /// Line of the first agent (where the size is stated).
        line: usize,
        /// Column of its width.
        column: usize,
        /// Width the scenario states.
        w: usize,
        /// Height the scenario states.
        h: usize,
        /// The map's width.
        cols: usize,
        /// The map's height.
        rows: usize,
    },
    /// More agents were asked for than the scenario holds.
    #[error("{file}: {asked} agents asked for, but the scenario has {has}")]
    TooFewAgents {
        /// The scenario file.
        file: String,
        /// Agents asked for.
        asked: usize,
        /// Agents in the file.
        has: usize,
    },
    /// Zero agents were asked for.
    #[error("at least one agent is needed")]
    NoAgents,
    /// A start or goal is off the map or on a blocked cell.
    #[error("{file}:{line}:{column}: agent {agent}'s {what} x={x}, y={y} is {why}")]
    BadCell {
        /// The scenario file.
        file: String,
        /// Line of the agent.
        line: usize,
        /// Column of the cell's x.
        column: usize,
        /// Agent index (0-based, scenario order).
        agent: usize,
        /// `start` or `goal`.
        what: &'static str,
        /// Column.
        x: usize,
        /// Row.
        y: usize,
        /// `off the map` or `blocked`.
        why: &'static str,
    },
    /// Two agents share a start or a goal.
    #[error(
        "{file}:{line}:{column}: agents {first} and {second} have the same {what} x={x}, y={y}"
    )]
    Shared {
        /// The scenario file.
        file: String,
        /// Line of the later agent.
        line: usize,
        /// Column of the later agent's x.
        column: usize,
        /// The earlier agent.
        first: usize,
        /// The later agent.
        second: usize,
        /// `start` or `goal`.
        what: &'static str,
        /// Column.
        x: usize,
        /// Row.
        y: usize,
    },
    /// Every passable cell would hold an agent: nothing could move.
    #[error("{agents} agents fill all {open} passable cells: no agent could move")]
    NoBlank {
        /// Agents asked for.
        agents: usize,
        /// Passable cells of the map.
        open: usize,
    },
}

/// An instance of agents on a map: start and goal cells (row-major indices), agent `i` being
/// tile `i`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Agents {
    /// Start cell of each agent.
    pub starts: Vec<usize>,
    /// Goal cell of each agent.
    pub goals: Vec<usize>,
}

impl Agents {
    /// The tiles of `puzzle` as agents: agent `t` is tile `t`, from its start cell to its goal
    /// cell (the one conversion from a puzzle to starts and goals). `O(cells)`.
    ///
    /// # Panics
    /// When a tile is missing from the start or goal board (a `Puzzle` never has that).
    pub fn of_puzzle(puzzle: &Puzzle) -> Agents {
        let n = puzzle.tile_count() as TileId;
        let at = |board: &Board| -> Vec<usize> {
            (0..n)
                .map(|t| board.position(t).expect("every tile is on both boards"))
                .collect()
        };
        Agents {
            starts: at(&puzzle.start),
            goals: at(&puzzle.goal),
        }
    }
}

impl Scenario {
    /// The first `n` agents as start and goal cells on `map`, checked: the sizes agree, every
    /// cell is on the map and passable, no two agents share a start or a goal. `O(n + cells)`.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the agent and its line.
    pub fn agents(&self, map: &Board, n: usize) -> Result<Agents, ScenarioError> {
        if n == 0 {
            return Err(ScenarioError::NoAgents);
        }
        if let Some(first) = self.agents.first()
            && self.size != (map.cols(), map.rows())
        {
            return Err(ScenarioError::SizeMismatch {
                file: self.file.clone(),
                line: first.line,
                column: first.columns[0],
                w: self.size.0,
                h: self.size.1,
                cols: map.cols(),
                rows: map.rows(),
            });
        }
        if n > self.agents.len() {
            return Err(ScenarioError::TooFewAgents {
                file: self.file.clone(),
                asked: n,
                has: self.agents.len(),
            });
        }
        let mut owner_start = vec![usize::MAX; map.cells().len()];
        let mut owner_goal = vec![usize::MAX; map.cells().len()];
        let mut out = Agents {
            starts: Vec::with_capacity(n),
            goals: Vec::with_capacity(n),
        };
        for (i, a) in self.agents[..n].iter().enumerate() {
            for (what, (x, y), column, owner) in [
                ("start", a.start, a.columns[1], &mut owner_start),
                ("goal", a.goal, a.columns[2], &mut owner_goal),
            ] {
                let bad = |why| ScenarioError::BadCell {
                    file: self.file.clone(),
                    line: a.line,
                    column,
                    agent: i,
                    what,
                    x,
                    y,
                    why,
                };
                if x >= map.cols() || y >= map.rows() {
                    return Err(bad("off the map"));
                }
                let cell = y * map.cols() + x;
                if map.cell(cell) == Cell::Wall {
                    return Err(bad("blocked"));
                }
                if owner[cell] != usize::MAX {
                    return Err(ScenarioError::Shared {
                        file: self.file.clone(),
                        line: a.line,
                        column,
                        first: owner[cell],
                        second: i,
                        what,
                        x,
                        y,
                    });
                }
                owner[cell] = i;
                if what == "start" {
                    out.starts.push(cell);
                } else {
                    out.goals.push(cell);
                }
            }
        }
        Ok(out)
    }
}

impl Agents {
    /// The sliding puzzle these agents make on `map`: tile `i` (label `i`) starts on
    /// `starts[i]` and belongs on `goals[i]`; every other passable cell is blank, in the start
    /// and in the goal. `O(cells)`.
    ///
    /// # Errors
    /// [`ScenarioError::NoBlank`] when the agents fill every passable cell and some agent is
    /// off its goal (agents all on their goals make a solved puzzle, blank or not).
    ///
    /// # Panics
    /// If a cell is off `map`, blocked or shared (what [`Scenario::agents`] checks).
    pub fn puzzle(&self, map: &Board) -> Result<Puzzle, ScenarioError> {
        let open = map.cells().len() - map.wall_count();
        // Agents all on their goals need no blank: the puzzle is solved as it stands.
        if self.starts.len() >= open && self.starts != self.goals {
            return Err(ScenarioError::NoBlank {
                agents: self.starts.len(),
                open,
            });
        }
        let place = |cells: &[usize]| {
            let mut b: Vec<Cell> = map.cells().to_vec();
            for (i, &c) in cells.iter().enumerate() {
                assert_eq!(b[c], Cell::Blank, "agent cells are passable and distinct");
                b[c] = Cell::Tile(i as TileId);
            }
            Board::new(map.rows(), map.cols(), b)
        };
        Ok(Puzzle {
            labels: (0..self.starts.len()).map(|i| i.to_string()).collect(),
            start: place(&self.starts),
            goal: place(&self.goals),
        })
    }
}

/// `(x, y)` of a row-major cell on a board with `cols` columns.
pub fn xy(cell: usize, cols: usize) -> (usize, usize) {
    (cell % cols, cell / cols)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MAP: &str = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\nS..T\n";

    #[test]
    fn map_cells_follow_the_characters() {
        let b = read_map(MAP, "m").unwrap();
        assert_eq!(b.wall_count(), 3);
        assert_eq!(b.at(1, 1), Cell::Wall);
        assert_eq!(b.at(2, 0), Cell::Blank);
        assert_eq!(b.at(2, 3), Cell::Wall);
    }

    #[test]
    fn map_errors_are_located() {
        let short_row = "type octile\nheight 2\nwidth 3\nmap\n...\n..\n";
        let e = read_map(short_row, "m").unwrap_err();
        assert_eq!((e.line, e.column), (6, 3), "{e}");
        let long_row = "type octile\nheight 1\nwidth 2\nmap\n...\n";
        let e = read_map(long_row, "m").unwrap_err();
        assert_eq!((e.line, e.column), (5, 3), "{e}");
        let missing = "type octile\nheight 2\nwidth 3\nmap\n...\n";
        let e = read_map(missing, "m").unwrap_err();
        assert_eq!(e.line, 6, "{e}");
        let extra = "type octile\nheight 1\nwidth 1\nmap\n.\n.\n";
        let e = read_map(extra, "m").unwrap_err();
        assert_eq!(e.line, 6, "{e}");
        let bad_size = "type octile\nheight 0\nwidth 3\nmap\n";
        assert_eq!(read_map(bad_size, "m").unwrap_err().line, 2);
        let swapped = "type octile\nwidth 3\nheight 1\nmap\n...\n";
        let e = read_map(swapped, "m").unwrap_err();
        assert!(e.message.contains("expected `height`"), "{e}");
        assert_eq!(read_map("", "m").unwrap_err().line, 1);
    }

    #[test]
    fn scen_agents_become_a_puzzle() {
        let map = read_map(MAP, "m").unwrap();
        let scen = read_scen(
            "version 1\n0\tm.map\t4\t3\t0\t2\t3\t0\t3.4\n0\tm.map\t4\t3\t1\t0\t0\t0\t1\n",
            "s",
        )
        .unwrap();
        assert_eq!(scen.agents.len(), 2);
        let agents = scen.agents(&map, 2).unwrap();
        assert_eq!(agents.starts, vec![8, 1]);
        assert_eq!(agents.goals, vec![3, 0]);
        let p = agents.puzzle(&map).unwrap();
        assert_eq!(p.start.cell(8), Cell::Tile(0));
        assert_eq!(p.goal.cell(3), Cell::Tile(0));
        assert_eq!(p.labels, vec!["0", "1"]);
        assert_eq!(p.blank_count(), 7);
    }

    #[test]
    fn scen_errors_are_reported() {
        let map = read_map(MAP, "m").unwrap();
        let e = read_scen("version 1\n0 m 4 3 0 2 3\n", "s").unwrap_err();
        assert_eq!(e.line, 2);
        let e = read_scen("version 1\n0 m 4 3 x 2 3 0 1\n", "s").unwrap_err();
        assert_eq!((e.line, e.column), (2, 9));
        assert!(read_scen("version 2\n", "s").is_err());
        let blocked = read_scen("version 1\n0 m 4 3 1 1 0 0 1\n", "s").unwrap();
        assert!(matches!(
            blocked.agents(&map, 1),
            Err(ScenarioError::BadCell { why: "blocked", .. })
        ));
        let shared = read_scen("version 1\n0 m 4 3 0 0 1 0 1\n0 m 4 3 2 0 1 0 1\n", "s").unwrap();
        assert!(matches!(
            shared.agents(&map, 2),
            Err(ScenarioError::Shared { what: "goal", .. })
        ));
        assert!(matches!(
            shared.agents(&map, 3),
            Err(ScenarioError::TooFewAgents { .. })
        ));
        let other = read_scen("version 1\n0 m 5 3 0 0 1 0 1\n", "s").unwrap();
        assert!(matches!(
            other.agents(&map, 1),
            Err(ScenarioError::SizeMismatch { .. })
        ));
    }

    #[test]
    fn bundled_maps_and_scenarios_parse_and_agree() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps");
        let mut maps = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "map") {
                continue;
            }
            maps += 1;
            let map = read_map_file(&path).unwrap();
            let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
            let scen =
                read_scen_file(&path.with_file_name(format!("scen/{stem}-random-1.scen"))).unwrap();
            assert_eq!(scen.map_file, format!("{stem}.map"));
            let all = scen.agents(&map, scen.agents.len()).unwrap();
            assert!(all.puzzle(&map).is_ok());
        }
        assert_eq!(maps, 5);
    }
}
