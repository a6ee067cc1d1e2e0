//! The browser player: one self-contained HTML page that plays a sliding-puzzle solution or a
//! MAPF plan (no network, no external script).
//!
//! The page carries the board or map once and then the motion packed as base64:
//! - a puzzle solution as one byte per move when the board has at most 64 blanks (the blank a
//!   tile slides into, times four, plus the direction), else four bytes per move (tile id
//!   times four plus the direction);
//! - a plan as one byte per agent and step (stay, up, down, left, right) when every agent
//!   moves to a 4-neighbour or stays, else a 32-bit cell index per agent and step.
//!
//! So the file grows with the moves, not with frames. The writers stream to any
//! [`std::io::Write`]: nothing proportional to the solution is held beside the input.
//! The player itself (`player.html`, `player.js`, embedded with `include_str!`) draws on a
//! canvas; its controls are in `docs/guide.md` ("Browser player").
//!
//! - [`moves`]: reading a move list (a `--out-moves` file or the JSON of `sbp solve`).

pub mod moves;

use std::io::Write;

use base64::engine::general_purpose::STANDARD;
use base64::write::EncoderWriter;
use serde_json::json;

use crate::counting::CountingWriter;
use crate::mapf::Plan;
use crate::mapf::plan::cell32;
use crate::puzzle::{Board, Cell, Dir, Move, MoveError, Puzzle};

/// The page around the data.
const TEMPLATE: &str = include_str!("player.html");
/// The player script.
const SCRIPT: &str = include_str!("player.js");
/// Where the data and the script go in [`TEMPLATE`].
const MARKER: &str = "<!--SBP-DATA-->";
/// Boards with at most this many blanks get one byte per move.
pub const SLOT_BLANKS: usize = 64;

/// What can go wrong when writing a page.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// Writing failed.
    #[error("cannot write the page: {0}")]
    Io(#[from] std::io::Error),
    /// A move of the solution cannot be made on the board it reaches.
    #[error("move {} ({tile}{dir}) cannot be played: {error}", index + 1)]
    IllegalMove {
        /// 0-based index of the move.
        index: usize,
        /// The tile's label.
        tile: String,
        /// The move's direction letter.
        dir: char,
        /// Why not.
        error: MoveError,
    },
    /// A plan step does not place every agent on the map.
    #[error("plan step {step}: {why}")]
    BadStep {
        /// The step (0 = the starts).
        step: usize,
        /// What is wrong.
        why: String,
    },
    /// Starts and goals differ in number, or name cells off the map.
    #[error("{0}")]
    BadInstance(String),
}

/// A sliding-puzzle solution to put on a page.
#[derive(Debug, Clone)]
pub struct PuzzlePage<'a> {
    /// The puzzle (start board, goal board, labels).
    pub puzzle: &'a Puzzle,
    /// The moves from the start board (may be empty: the page is then for playing oneself).
    pub moves: &'a [Move],
    /// The heading (e.g. the file name).
    pub title: String,
    /// Cost figures shown beside the step counter, as (name, value).
    pub info: Vec<(String, String)>,
}

/// A MAPF plan to put on a page.
#[derive(Debug, Clone)]
pub struct PlanPage<'a> {
    /// The map: walls and open cells.
    pub map: &'a Board,
    /// The start cell of each agent (row-major).
    pub starts: &'a [usize],
    /// The goal cell of each agent.
    pub goals: &'a [usize],
    /// The plan: `steps[t][i]` is agent `i`'s cell at step `t`.
    pub plan: &'a Plan,
    /// The heading.
    pub title: String,
    /// Cost figures, as (name, value).
    pub info: Vec<(String, String)>,
}

/// What a page holds, for the command's report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PageSummary {
    /// Bytes written.
    pub bytes: u64,
    /// Steps of the timeline (moves of a solution, steps of a plan).
    pub steps: usize,
    /// Whether the last frame is the goal.
    pub ends_on_goal: bool,
    /// How the motion is packed: `slot` or `tile` (puzzles), `dir` or `cell` (plans).
    pub encoding: &'static str,
}

/// A direction's code in the page: U 0, D 1, L 2, R 3.
fn dir_code(d: Dir) -> u8 {
    match d {
        Dir::Up => 0,
        Dir::Down => 1,
        Dir::Left => 2,
        Dir::Right => 3,
    }
}

/// A board's cells as the page reads them: -2 wall, -1 blank, else the tile id.
fn cell_codes(board: &Board) -> Vec<i64> {
    board
        .cells()
        .iter()
        .map(|c| match c {
            Cell::Wall => -2,
            Cell::Blank => -1,
            Cell::Tile(t) => i64::from(*t),
        })
        .collect()
}

/// JSON that is safe inside a `<script>` element (no `<` at all: `</script>` cannot occur).
fn script_json(value: &serde_json::Value) -> String {
    value.to_string().replace('<', "\\u003c")
}

/// Writes the page head, the meta block and opens nothing else.
fn write_head(out: &mut impl Write, meta: &serde_json::Value) -> std::io::Result<()> {
    let (head, _) = TEMPLATE
        .split_once(MARKER)
        .expect("the template has its marker");
    out.write_all(head.as_bytes())?;
    writeln!(
        out,
        "<script type=\"application/json\" id=\"sbp-meta\">{}</script>",
        script_json(meta)
    )
}

/// Writes the script and the rest of the page.
fn write_tail(out: &mut impl Write) -> std::io::Result<()> {
    let (_, tail) = TEMPLATE
        .split_once(MARKER)
        .expect("the template has its marker");
    writeln!(out, "<script>\n{SCRIPT}</script>")?;
    out.write_all(tail.as_bytes())
}

/// Streams a base64 block `<script type="application/octet-stream" id=ID>` whose bytes
/// `fill` produces; returns what `fill` returned.
fn write_block<W: Write, T, E: From<std::io::Error>>(
    out: &mut W,
    id: &str,
    fill: impl FnOnce(&mut dyn Write) -> Result<T, E>,
) -> Result<T, E> {
    write!(
        out,
        "<script type=\"application/octet-stream\" id=\"{id}\">"
    )?;
    let result = {
        let mut enc = EncoderWriter::new(&mut *out, &STANDARD);
        let r = {
            let mut buffered = std::io::BufWriter::with_capacity(1 << 16, &mut enc);
            let r = fill(&mut buffered)?;
            buffered.flush()?;
            r
        };
        enc.finish()?;
        r
    };
    writeln!(out, "</script>")?;
    Ok(result)
}

/// Writes the player page of a puzzle solution to `out`. The moves are replayed on the way
/// (the page is written only as far as they are legal). `O(cells + moves)` time; memory
/// `O(cells)` beside the input.
///
/// # Errors
/// [`ViewError::IllegalMove`] for the first move that cannot be made, I/O errors.
pub fn write_puzzle_page(
    out: &mut impl Write,
    page: &PuzzlePage<'_>,
) -> Result<PageSummary, ViewError> {
    let p = page.puzzle;
    let slot = p.blank_count() <= SLOT_BLANKS;
    let encoding = if slot { "slot" } else { "tile" };
    let meta = json!({
        "kind": "puzzle",
        "title": page.title,
        "rows": p.rows(),
        "cols": p.cols(),
        "labels": p.labels,
        "start": cell_codes(&p.start),
        "goal": cell_codes(&p.goal),
        "encoding": encoding,
        "info": page.info,
    });
    let mut out = CountingWriter::new(out);
    write_head(&mut out, &meta)?;
    let end = write_block(&mut out, "d-moves", |w| pack_moves(w, p, page.moves, slot))?;
    write_tail(&mut out)?;
    out.flush()?;
    Ok(PageSummary {
        bytes: out.bytes(),
        steps: page.moves.len(),
        ends_on_goal: p.is_goal(&end),
        encoding,
    })
}

/// Replays `moves` from the start and writes each packed (see the module documentation);
/// returns the final board.
fn pack_moves(
    w: &mut dyn Write,
    p: &Puzzle,
    moves: &[Move],
    slot: bool,
) -> Result<Board, ViewError> {
    let mut board = p.start.clone();
    // slot_of[cell]: which blank (in start order) is there, u8::MAX for none.
    let mut slot_of = vec![u8::MAX; board.cells().len()];
    if slot {
        for (k, b) in board.blanks().into_iter().enumerate() {
            slot_of[b] = k as u8;
        }
    }
    for (index, &mv) in moves.iter().enumerate() {
        let illegal = |error| ViewError::IllegalMove {
            index,
            tile: p
                .labels
                .get(mv.tile as usize)
                .cloned()
                .unwrap_or_else(|| format!("#{}", mv.tile)),
            dir: mv.dir.letter(),
            error,
        };
        let to = board.destination(mv).map_err(illegal)?;
        let from = board
            .position(mv.tile)
            .ok_or_else(|| illegal(MoveError::UnknownTile(mv.tile)))?;
        board.apply(mv).map_err(illegal)?;
        if slot {
            let k = slot_of[to];
            slot_of[from] = k;
            slot_of[to] = u8::MAX;
            w.write_all(&[k * 4 + dir_code(mv.dir)])?;
        } else {
            w.write_all(&(mv.tile * 4 + u32::from(dir_code(mv.dir))).to_le_bytes())?;
        }
    }
    Ok(board)
}

/// Writes the player page of a MAPF plan to `out`: the map once, the starts and goals, then
/// the steps packed (see the module documentation). The plan is drawn as it is (the page is
/// a viewer, not a validator: use [`crate::mapf::validate`] for that), but every step must
/// place every agent on a cell of the map. `O(cells + T·N)` time, `O(cells + N)` memory beside
/// the input.
///
/// # Errors
/// [`ViewError::BadInstance`] when starts and goals differ in number or lie off the map,
/// [`ViewError::BadStep`] for a step with the wrong number of agents or a cell off the map,
/// I/O errors.
#[expect(
    clippy::too_many_lines,
    reason = "the page is written in document order: header, packed steps, player"
)]
pub fn write_plan_page(
    out: &mut impl Write,
    page: &PlanPage<'_>,
) -> Result<PageSummary, ViewError> {
    let map = page.map;
    let cells = map.cells().len();
    let n = page.starts.len();
    if page.goals.len() != n {
        return Err(ViewError::BadInstance(format!(
            "{n} starts but {} goals",
            page.goals.len()
        )));
    }
    if let Some(&c) = page.starts.iter().chain(page.goals).find(|&&c| c >= cells) {
        return Err(ViewError::BadInstance(format!(
            "cell {c} is off the {}×{} map",
            map.cols(),
            map.rows()
        )));
    }
    let at_rest: Vec<u32>;
    let steps: Vec<&[u32]> = if page.plan.steps.is_empty() {
        at_rest = page.starts.iter().map(|&c| cell32(c)).collect();
        vec![&at_rest]
    } else {
        page.plan.steps.iter().map(Vec::as_slice).collect()
    };
    for (t, s) in steps.iter().enumerate() {
        if s.len() != n {
            return Err(ViewError::BadStep {
                step: t,
                why: format!("{} agents, the instance has {n}", s.len()),
            });
        }
        if let Some(i) = s.iter().position(|&c| c as usize >= cells) {
            return Err(ViewError::BadStep {
                step: t,
                why: format!("agent {i} is off the map"),
            });
        }
    }
    let is = |cells: &[u32], of: &[usize]| cells.iter().map(|&c| c as usize).eq(of.iter().copied());
    let dir = is(steps[0], page.starts)
        && steps.windows(2).all(|w| {
            w[0].iter().zip(w[1]).all(|(&a, &b)| {
                a == b || Dir::between(a as usize, b as usize, map.cols()).is_some()
            })
        });
    let encoding = if dir { "dir" } else { "cell" };
    let meta = json!({
        "kind": "plan",
        "title": page.title,
        "rows": map.rows(),
        "cols": map.cols(),
        "agents": n,
        "steps": steps.len(),
        "starts": page.starts,
        "goals": page.goals,
        "encoding": encoding,
        "info": page.info,
    });
    let mut out = CountingWriter::new(out);
    write_head(&mut out, &meta)?;
    write_block::<_, _, std::io::Error>(&mut out, "d-map", |w| {
        let walls: Vec<u8> = map
            .cells()
            .iter()
            .map(|c| u8::from(*c == Cell::Wall))
            .collect();
        w.write_all(&walls)
    })?;
    write_block::<_, _, std::io::Error>(&mut out, "d-steps", |w| {
        if dir {
            let mut row = vec![0u8; n];
            for pair in steps.windows(2) {
                for (k, (&a, &b)) in pair[0].iter().zip(pair[1]).enumerate() {
                    row[k] = if a == b {
                        0
                    } else {
                        Dir::between(a as usize, b as usize, map.cols())
                            .map_or(0, |d| 1 + dir_code(d))
                    };
                }
                w.write_all(&row)?;
            }
        } else {
            for s in &steps {
                for &c in *s {
                    w.write_all(&c.to_le_bytes())?;
                }
            }
        }
        Ok(())
    })?;
    write_tail(&mut out)?;
    out.flush()?;
    let last = steps[steps.len() - 1];
    Ok(PageSummary {
        bytes: out.bytes(),
        steps: steps.len() - 1,
        ends_on_goal: is(last, page.goals),
        encoding,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use base64::Engine as _;

    fn page_of(p: &Puzzle, moves: &[Move]) -> (String, PageSummary) {
        let mut buf = Vec::new();
        let s = write_puzzle_page(
            &mut buf,
            &PuzzlePage {
                puzzle: p,
                moves,
                title: "t</script>".into(),
                info: vec![],
            },
        )
        .unwrap();
        (String::from_utf8(buf).unwrap(), s)
    }

    fn block(html: &str, id: &str) -> Vec<u8> {
        let open = format!("id=\"{id}\">");
        let at = html.find(&open).unwrap() + open.len();
        let end = at + html[at..].find("</script>").unwrap();
        STANDARD.decode(&html[at..end]).unwrap()
    }

    #[test]
    fn puzzle_moves_pack_one_byte_each_and_replay() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 . 8\n", "t").unwrap();
        let moves = [Move {
            tile: p.tile("8").unwrap(),
            dir: Dir::Left,
        }];
        let (html, s) = page_of(&p, &moves);
        assert!(s.ends_on_goal);
        assert_eq!(s.encoding, "slot");
        assert_eq!(s.bytes as usize, html.len());
        assert_eq!(block(&html, "d-moves"), vec![2]); // blank 0, L
        // The title's `</script>` is escaped inside the JSON block.
        assert_eq!(html.matches("</script>").count(), 3);
        assert!(!html.contains("http://") && !html.contains("https://"));
    }

    #[test]
    fn an_illegal_move_is_named() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 . 8\n", "t").unwrap();
        let moves = [Move {
            tile: p.tile("1").unwrap(),
            dir: Dir::Down,
        }];
        let mut buf = Vec::new();
        let e = write_puzzle_page(
            &mut buf,
            &PuzzlePage {
                puzzle: &p,
                moves: &moves,
                title: String::new(),
                info: vec![],
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("move 1 (1D)"), "{e}");
    }

    #[test]
    fn plans_pack_directions_or_cells() {
        let map = Board::new(2, 3, vec![Cell::Blank; 6]);
        let plan = Plan {
            steps: vec![vec![0, 5], vec![1, 5], vec![2, 4]],
        };
        let mut buf = Vec::new();
        let s = write_plan_page(
            &mut buf,
            &PlanPage {
                map: &map,
                starts: &[0, 5],
                goals: &[2, 4],
                plan: &plan,
                title: String::new(),
                info: vec![],
            },
        )
        .unwrap();
        let html = String::from_utf8(buf).unwrap();
        assert_eq!((s.encoding, s.steps, s.ends_on_goal), ("dir", 2, true));
        // step 1: agent 0 right (4), agent 1 stays (0); step 2: right (4), left (3).
        assert_eq!(block(&html, "d-steps"), vec![4, 0, 4, 3]);
        assert_eq!(block(&html, "d-map"), vec![0; 6]);
        let jump = Plan {
            steps: vec![vec![0, 5], vec![2, 5]],
        };
        let mut buf = Vec::new();
        let s = write_plan_page(
            &mut buf,
            &PlanPage {
                map: &map,
                starts: &[0, 5],
                goals: &[2, 4],
                plan: &jump,
                title: String::new(),
                info: vec![],
            },
        )
        .unwrap();
        assert_eq!((s.encoding, s.ends_on_goal), ("cell", false));
        let words = block(&String::from_utf8(buf).unwrap(), "d-steps");
        assert_eq!(words.len(), 4 * 4);
    }

    #[test]
    fn a_step_with_a_missing_agent_is_an_error() {
        let map = Board::new(1, 3, vec![Cell::Blank; 3]);
        let plan = Plan {
            steps: vec![vec![0, 2], vec![1]],
        };
        let e = write_plan_page(
            &mut Vec::new(),
            &PlanPage {
                map: &map,
                starts: &[0, 2],
                goals: &[0, 2],
                plan: &plan,
                title: String::new(),
                info: vec![],
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("plan step 1"), "{e}");
    }
}
