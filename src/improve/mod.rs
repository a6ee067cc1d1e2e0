//! Shortening a sequential solution on any board (rectangles, walls, maps under sliding rules)
//! without changing where it ends.
//!
//! Three steps, each never lengthening the moves and each checked by a replay at the end:
//! - [`cancel_pairs`]: a move followed by its inverse is dropped (a stack, `O(moves)`);
//! - [`cut_cycles`]: every stretch that returns to a board state seen before is cut out
//!   (incremental Zobrist hashing of the states, `O(moves)` expected);
//! - windowed re-planning ([`window`]): a segment is replaced by a shortest sequence between
//!   its end states, found by A* confined to the cells the segment touches (and a margin
//!   around them), the segments tried first where the solution is furthest above the local
//!   bound (the Manhattan distance each moved tile covers within the segment).
//!
//! [`improve`] runs them in rounds until a deadline passes or a round gains nothing.

mod options;
pub mod window;

use std::time::Instant;

use ahash::AHashMap;

use crate::puzzle::{Board, Move};

use crate::solution::strip::tile_key;
pub use options::{ImproveOptions, MAX_IMPROVE_MOVES};

/// What [`improve`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct ImproveReport {
    /// Moves given.
    pub before: usize,
    /// Moves returned.
    pub after: usize,
    /// Moves removed by cancelling a move and its inverse.
    pub cancelled: usize,
    /// Moves removed by cutting cycles of board states.
    pub cycles_cut: usize,
    /// Moves removed by windowed re-planning.
    pub replanned: usize,
    /// Windows searched.
    pub windows: usize,
    /// Windows replaced by a shorter sequence.
    pub windows_improved: usize,
    /// Rounds of windowed re-planning run.
    pub rounds: usize,
}

/// Drops every move that is followed by its inverse (repeatedly: `a b b⁻¹ a⁻¹` goes entirely).
/// The result reaches the same board from any start the input is legal on.
///
/// # Complexity
/// `O(moves)` time and memory.
pub fn cancel_pairs(moves: &[Move]) -> Vec<Move> {
    let mut out: Vec<Move> = Vec::with_capacity(moves.len());
    for &m in moves {
        if out.last() == Some(&m.inverse()) {
            out.pop();
        } else {
            out.push(m);
        }
    }
    out
}

/// Moves of input [`cut_cycles`] remembers states for at a time: cycles within such a stretch
/// are found (the hash index then takes about 40 MB), longer ones that cross a stretch's end
/// are kept.
pub const CYCLE_CHUNK: usize = 1 << 20;

/// Cuts out every stretch of `moves` (played from `start`) that returns to a board state seen
/// before, keeping the first visit; states are remembered for [`CYCLE_CHUNK`] input moves at a
/// time, so a cycle is found when it starts and ends within one such stretch. Returns `None`
/// when a move is illegal. States are told apart by 64-bit Zobrist hashes, so [`improve`]
/// replays the result before trusting it.
///
/// # Complexity
/// `O(cells + moves)` expected time; `O(moves)` memory for the result, `O(CYCLE_CHUNK)` for
/// the states.
///
/// # Panics
/// Never for moves that replay; an illegal move ends the cut (`None`).
pub fn cut_cycles(start: &Board, moves: &[Move]) -> Option<Vec<Move>> {
    let mut board = start.clone();
    let mut hash = crate::solution::strip::board_hash(&board);
    let mut kept: Vec<Move> = Vec::with_capacity(moves.len());
    // Within a stretch starting at `base` kept moves: hashes[i] is the state after base + i
    // kept moves; index: hash -> i.
    let mut base = 0;
    let mut hashes = vec![hash];
    let mut index: AHashMap<u64, usize> = AHashMap::with_capacity(moves.len().min(CYCLE_CHUNK) + 1);
    index.insert(hash, 0);
    for (n, &mv) in moves.iter().enumerate() {
        if n > 0 && n % CYCLE_CHUNK == 0 {
            base = kept.len();
            hashes.clear();
            hashes.push(hash);
            index.clear();
            index.insert(hash, 0);
        }
        let from = board.position(mv.tile)?;
        board.apply(mv).ok()?;
        let to = board.position(mv.tile)?;
        hash ^= tile_key(mv.tile, from) ^ tile_key(mv.tile, to);
        if let Some(&i) = index.get(&hash) {
            while hashes.len() > i + 1 {
                let h = hashes.pop().expect("non-empty");
                index.remove(&h);
                kept.pop();
            }
        } else {
            kept.push(mv);
            hashes.push(hash);
            index.insert(hash, hashes.len() - 1);
        }
        debug_assert_eq!(kept.len(), base + hashes.len() - 1);
    }
    Some(kept)
}

/// The board `moves` lead to from `start`, `None` when one is illegal. `O(cells + moves)`.
fn end_of(start: &Board, moves: &[Move]) -> Option<Board> {
    start.replay(moves).ok()
}

/// Shortens `moves` played from `start`: [`cancel_pairs`], [`cut_cycles`], then rounds of
/// windowed re-planning ([`window::replan`]) of growing window lengths until `options`'s
/// deadline passes or a whole sweep of lengths gains nothing. The result is never longer,
/// and it is replayed: it is returned only if it reaches the same board as `moves` (else
/// `moves` come back unchanged). Illegal input, a deadline already passed and a solution of
/// more than `options.max_moves` moves come back unchanged too.
///
/// # Complexity
/// The cheap steps `O(cells + moves)` per round; each window's search at most
/// `window_nodes` stored positions of at most `max_region` cells. Memory: a few copies of
/// the moves (8 bytes a move each) and the states of [`cut_cycles`].
pub fn improve(
    start: &Board,
    moves: &[Move],
    options: &ImproveOptions,
) -> (Vec<Move>, ImproveReport) {
    let mut report = ImproveReport {
        before: moves.len(),
        after: moves.len(),
        ..ImproveReport::default()
    };
    let out_of_time = || options.deadline.is_some_and(|d| Instant::now() >= d);
    if out_of_time() || moves.len() > options.max_moves {
        return (moves.to_vec(), report);
    }
    let Some(end) = end_of(start, moves) else {
        return (moves.to_vec(), report);
    };
    let cheap = Instant::now();
    let mut best = cancel_pairs(moves);
    report.cancelled = moves.len() - best.len();
    if let Some(cut) = cut_cycles(start, &best) {
        report.cycles_cut = best.len() - cut.len();
        best = cut;
    }
    // Every round ends with the cheap steps again and the result is replayed at the end, all
    // `O(moves)` and not interruptible: the windows stop early by what the cheap steps took
    // and half again (the replay), so that the improver returns by its deadline on long
    // solutions too (on the 2.6 M moves of a 100×100 board the cheap steps take about 0.3 s).
    let reserve = cheap.elapsed().mul_f64(1.5);
    let windows_until = options
        .deadline
        .map(|d| d.checked_sub(reserve).map_or(cheap, |w| w.max(cheap)));
    let out_of_time = || windows_until.is_some_and(|d| Instant::now() >= d);
    let options = &ImproveOptions {
        deadline: windows_until,
        ..*options
    };
    let lengths = [4usize, 8, 12, 16, 24, 32, 48, 64];
    let mut idle = 0;
    let mut li = 0;
    // Windows per round: grown while rounds end well before the deadline, so that a short
    // budget goes to the most wasteful windows first.
    let mut max_windows = if options.deadline.is_some() {
        256
    } else {
        usize::MAX
    };
    while !out_of_time() && idle < lengths.len() && !best.is_empty() {
        let length = lengths[li % lengths.len()];
        li += 1;
        report.rounds += 1;
        let before = best.len();
        let round = Instant::now();
        let (next, tried, improved) = window::replan(start, &best, length, max_windows, options);
        if let Some(d) = options.deadline {
            let per = round.elapsed().as_secs_f64() / tried.max(1) as f64;
            let left = d.saturating_duration_since(Instant::now()).as_secs_f64();
            max_windows = ((left / 4.0 / per.max(1e-7)) as usize).clamp(64, 1 << 22);
        } else {
            max_windows = usize::MAX;
        }
        report.windows += tried;
        report.windows_improved += improved;
        if improved == 0 {
            // Nothing replaced: the moves are as the cheap steps left them, which would only
            // cost `O(moves)` again.
            idle += 1;
            continue;
        }
        let mut next = cancel_pairs(&next);
        if let Some(cut) = cut_cycles(start, &next) {
            next = cut;
        }
        if next.len() < before {
            report.replanned += before - next.len();
            best = next;
            idle = 0;
        } else {
            idle += 1;
        }
    }
    if best.len() > moves.len() || end_of(start, &best).as_ref() != Some(&end) {
        return (moves.to_vec(), report);
    }
    report.after = best.len();
    (best, report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::{Dir, Puzzle};

    fn mv(tile: u32, dir: Dir) -> Move {
        Move { tile, dir }
    }

    #[test]
    fn a_passed_deadline_or_a_too_long_solution_comes_back_unchanged() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 8 .\n", "p").unwrap();
        let mut board = p.start.clone();
        // Round the 2×2 block twice: a cycle the cheap passes would cut entirely.
        let cycle = [(7, 8), (4, 7), (5, 4), (8, 5)];
        let mut moves = Vec::new();
        for _ in 0..6 {
            for &(from, to) in &cycle {
                moves.push(board.slide(from, to).unwrap());
            }
        }
        let (cut, _) = improve(&p.start, &moves, &ImproveOptions::default());
        assert!(cut.is_empty());
        let past = ImproveOptions {
            deadline: Some(Instant::now()),
            ..ImproveOptions::default()
        };
        assert_eq!(improve(&p.start, &moves, &past).0, moves);
        let short_cap = ImproveOptions {
            max_moves: moves.len() - 1,
            ..ImproveOptions::default()
        };
        let (out, report) = improve(&p.start, &moves, &short_cap);
        assert_eq!(out, moves);
        assert_eq!(report.after, moves.len());
    }

    #[test]
    fn nested_inverse_pairs_cancel() {
        let a = mv(0, Dir::Left);
        let b = mv(1, Dir::Up);
        assert_eq!(cancel_pairs(&[a, b, b.inverse(), a.inverse(), b]), vec![b]);
    }

    #[test]
    fn a_cycle_of_states_is_cut() {
        // 2×2 with one blank: four moves round the square return to the start state only
        // after 12; the cut keeps the shortest prefix that reaches each state.
        let p = Puzzle::parse("1 2\n3 .\n", "p").unwrap();
        let mut board = p.start.clone();
        let mut moves = Vec::new();
        // Turn the blank round the square three times: 12 moves, back to the start.
        let cycle = [(1, 3), (0, 1), (2, 0), (3, 2)];
        for _ in 0..3 {
            for &(from, to) in &cycle {
                moves.push(board.slide(from, to).unwrap());
            }
        }
        assert_eq!(board, p.start);
        assert_eq!(cut_cycles(&p.start, &moves).unwrap(), Vec::<Move>::new());
    }

    #[test]
    fn improve_shortens_a_detour_and_keeps_the_end() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 8 .\n", "p").unwrap();
        let mut board = p.start.clone();
        // The blank walks round the 2×2 block at the bottom right three times and back.
        let cycle = [(7, 8), (4, 7), (5, 4), (8, 5)];
        let mut moves = Vec::new();
        for _ in 0..2 {
            for &(from, to) in &cycle {
                moves.push(board.slide(from, to).unwrap());
            }
        }
        let (out, report) = improve(&p.start, &moves, &ImproveOptions::default());
        assert!(out.len() <= moves.len());
        assert_eq!(p.start.replay(&out).unwrap(), board);
        assert_eq!(report.after, out.len());
    }
}
